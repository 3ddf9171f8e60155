//! The one-stage integrators on the coupled problem (docs/performance.md, "One
//! flow solve a step"): on the first second of the fast start they converge at
//! first order towards the default, and at the seed's Δt their force and moment
//! histories differ from it by over ten times the default's own Δt error.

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
fn one_stage_schemes_converge_at_first_order_towards_the_default() {
    let reference = thin(run(Integrator::LinearlyImplicitMidpoint, 0.00125));
    let own = Deviation::between(
        &run(Integrator::LinearlyImplicitMidpoint, 0.0025),
        &reference,
    );
    eprintln!("default at 2.5 ms: {own:?}");
    for integrator in [
        Integrator::LinearlyImplicitEuler,
        Integrator::LinearlyImplicitMidpointStart,
    ] {
        let coarse = Deviation::between(&run(integrator, 0.0025), &reference);
        let fine = Deviation::between(&thin(run(integrator, 0.00125)), &reference);
        let ratio = coarse.position / fine.position;
        eprintln!(
            "{}: 2.5 ms {coarse:?}, 1.25 ms {fine:?}, position ratio {ratio:.2}",
            integrator.name()
        );
        // First order: halving Δt halves the final position's error, within
        // the next term (measured 2.03 for the linearly implicit Euler; the
        // force history's ratio, 3.7, is still pre-asymptotic over this
        // first second of the C-start).
        assert!(
            (1.6..2.6).contains(&ratio),
            "{}: {ratio}",
            integrator.name()
        );
        // The default's own Δt error is an order of magnitude smaller in the
        // force and moment histories (measured 26–28× and 23–24×).
        assert!(
            coarse.force > 10.0 * own.force && coarse.moment > 10.0 * own.moment,
            "{}: {coarse:?} against the default's {own:?}",
            integrator.name()
        );
    }
}
