//! The extrapolated midpoint on the coupled problem (docs/performance.md,
//! "One flow solve a step, second order"): one skin build and one flow solve
//! a step, and on the first second of the fast start it stays as close to
//! the default as the default's own Δt error, where the one-stage schemes
//! (`tests/coupling_one_stage.rs`) are ten times farther off.

use biofish::coupling::{Deviation, Maneuver, Outputs, SimConfig};
use biofish::dynamics::Integrator;

fn run(integrator: Integrator, dt: f64) -> Vec<Outputs> {
    let base = SimConfig {
        dt,
        integrator,
        ..SimConfig::default()
    };
    Maneuver::FastStart.run(base, 1.0).unwrap()
}

/// Every other sample: the 1.25 ms run at the 2.5 ms run's times.
fn thin(history: Vec<Outputs>) -> Vec<Outputs> {
    history.into_iter().step_by(2).collect()
}

#[test]
fn the_extrapolated_midpoint_is_as_accurate_as_the_default_and_converges() {
    let reference = thin(run(Integrator::LinearlyImplicitMidpoint, 0.00125));
    let own = Deviation::between(
        &run(Integrator::LinearlyImplicitMidpoint, 0.0025),
        &reference,
    );
    let coarse = Deviation::between(&run(Integrator::ExtrapolatedMidpoint, 0.0025), &reference);
    let fine = Deviation::between(
        &thin(run(Integrator::ExtrapolatedMidpoint, 0.00125)),
        &reference,
    );
    eprintln!("default at 2.5 ms: {own:?}");
    eprintln!("extrapolated midpoint: 2.5 ms {coarse:?}, 1.25 ms {fine:?}");
    // Within a small factor of the default's own Δt error in the force and
    // moment histories and the final position (measured 1.74, 0.84 and 1.73
    // times it; the one-stage schemes are 23–28 times off in force).
    for (what, ours, default) in [
        ("force", coarse.force, own.force),
        ("moment", coarse.moment, own.moment),
        ("position", coarse.position, own.position),
    ] {
        assert!(
            ours < 3.5 * default,
            "{what}: {ours:e} against the default's {default:e}"
        );
    }
    // Halving Δt brings it closer to the reference (measured 0.43 and 0.56
    // of the 2.5 ms deviation in force and moment; the reference's own error
    // bounds how close it can come).
    assert!(
        fine.force < 0.6 * coarse.force,
        "{fine:?} against {coarse:?}"
    );
    assert!(
        fine.moment < 0.8 * coarse.moment,
        "{fine:?} against {coarse:?}"
    );
}
