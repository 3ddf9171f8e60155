//! A coupled run with the wake treecode follows the direct full-wake run (force
//! and moment histories, final pose) and is bit-identical between runs and
//! thread counts.

use biofish::coupling::{Deviation, Maneuver, Outputs, SimConfig};
use biofish::hydro::{TreecodeParams, WakeSummation};

/// The treecode at its defaults but for every wake size (by default wakes
/// below 1000 vortices are summed directly).
fn treecode() -> WakeSummation {
    WakeSummation::Treecode(TreecodeParams {
        direct_below: 0,
        ..TreecodeParams::default()
    })
}

fn run(maneuver: Maneuver, wake: WakeSummation, duration: f64) -> Vec<Outputs> {
    let base = SimConfig {
        wake,
        ..SimConfig::default()
    };
    maneuver.run(base, duration).unwrap()
}

/// 1.5 s of the fast start at the seed's Δt = 2.5 ms (600 vortices, the
/// C-start's first stroke). Measured: loads 3e-9 (force) and 6e-9 (moment)
/// relative RMS, pose 1e-10 m and 2e-10 rad, i.e. the treecode's ~1e-7 velocity
/// error barely reaches the body; the tolerances leave a factor of ~100. The
/// full 10 s, 12 s and 4 s cases are in docs/performance.md.
#[test]
fn treecode_follows_the_direct_sum_in_a_fast_start() {
    let direct = run(Maneuver::FastStart, WakeSummation::Direct, 1.5);
    let tree = run(Maneuver::FastStart, treecode(), 1.5);
    let d = Deviation::between(&tree, &direct);
    println!("{d:?}");
    assert!(d.force < 3e-7 && d.moment < 6e-7, "{d:?}");
    assert!(d.position < 1e-8 && d.heading < 2e-8, "{d:?}");
}

#[test]
fn treecode_runs_are_bit_identical_for_one_and_two_threads() {
    let run_in = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(Maneuver::Turn, treecode(), 1.0))
    };
    let (one, two, again) = (run_in(1), run_in(2), run_in(2));
    let bits = |h: &[Outputs]| -> Vec<u64> {
        h.iter()
            .flat_map(|o| [o.x, o.y, o.theta, o.force_x, o.force_y, o.moment])
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(bits(&two), bits(&again));
}
