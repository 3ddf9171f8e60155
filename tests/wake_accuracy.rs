//! A coupled run with the wake treecode, and one with the default wake
//! settings (fast sums and far-wake amalgamation), follow the direct full-wake
//! run (force and moment histories, final pose) and are bit-identical between
//! runs and thread counts.

use biofish::coupling::{Deviation, Maneuver, Outputs, SimConfig};
use biofish::hydro::{Amalgamation, TreecodeParams, WakeSummation};

/// The treecode at its defaults but for every wake size (by default wakes
/// below `direct_below` sources are summed directly).
fn treecode() -> WakeSummation {
    WakeSummation::Treecode(TreecodeParams {
        direct_below: 0,
        ..TreecodeParams::default()
    })
}

fn run(
    maneuver: Maneuver,
    wake: WakeSummation,
    amalgamation: Option<Amalgamation>,
    duration: f64,
) -> Vec<Outputs> {
    let base = SimConfig {
        wake,
        amalgamation,
        ..SimConfig::default()
    };
    maneuver.run(base, duration).unwrap()
}

/// 1.5 s of the fast start at the seed's Δt = 2.5 ms (600 vortices, the
/// C-start's first stroke). Measured: loads 3e-9 (force) and 6e-9 (moment)
/// relative RMS, pose 1e-10 m and 2e-10 rad, i.e. the treecode's ~1e-7 velocity
/// error barely reaches the body; the tolerances leave a factor of ~100. The
/// full 10 s, 12 s and 4 s cases are in docs/performance.md.
///
/// The default settings, with the far wake amalgamated (600 → 123 vortices
/// here), measured 3.8e-5 (force and moment) and 2 µm; asserted with a
/// factor of 3–8 (the issue allows 1 % and 1 cm).
#[test]
fn treecode_follows_the_direct_sum_in_a_fast_start() {
    let direct = run(Maneuver::FastStart, WakeSummation::Direct, None, 1.5);
    let tree = run(Maneuver::FastStart, treecode(), None, 1.5);
    let d = Deviation::between(&tree, &direct);
    println!("treecode: {d:?}");
    assert!(d.force < 3e-7 && d.moment < 6e-7, "{d:?}");
    assert!(d.position < 1e-8 && d.heading < 2e-8, "{d:?}");
    let default = SimConfig::default();
    let fast = run(Maneuver::FastStart, default.wake, default.amalgamation, 1.5);
    let d = Deviation::between(&fast, &direct);
    println!(
        "default settings ({} vortices of {}): {d:?}",
        fast.last().unwrap().n_wake,
        direct.last().unwrap().n_wake
    );
    assert!(fast.last().unwrap().n_wake < direct.last().unwrap().n_wake);
    assert!(d.force < 3e-4 && d.moment < 1.2e-4, "{d:?}");
    assert!(d.position < 1e-5 && d.heading < 1e-5, "{d:?}");
}

/// The treecode at every size, and the default settings (below
/// `direct_below` the wake's vortices summed on each other pair by pair,
/// sequentially, beside the parallel sums of the body's sources).
#[test]
fn treecode_runs_are_bit_identical_for_one_and_two_threads() {
    let run_in = |threads: usize, wake: WakeSummation| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let a = Some(Amalgamation::default());
                run(Maneuver::Turn, wake, a, 1.0)
            })
    };
    let bits = |h: &[Outputs]| -> Vec<u64> {
        h.iter()
            .flat_map(|o| [o.x, o.y, o.theta, o.force_x, o.force_y, o.moment])
            .map(f64::to_bits)
            .collect()
    };
    for wake in [treecode(), WakeSummation::default()] {
        let (one, two, again) = (run_in(1, wake), run_in(2, wake), run_in(2, wake));
        // More than two of the treecode's leaves of 32 (75 measured).
        let n = one.last().unwrap().n_wake;
        assert!(n > 64, "{n}");
        assert_eq!(bits(&one), bits(&two), "{wake:?}");
        assert_eq!(bits(&two), bits(&again), "{wake:?}");
    }
}
