//! The integrators with one flow solve a step on the coupled problem, on the
//! first second of the fast start. The one-stage schemes (docs/performance.md,
//! "One flow solve a step") converge at first order towards the default, and at
//! the seed's Δt their force and moment histories differ from it by over ten
//! times the default's own Δt error; the extrapolated midpoint ("One flow solve
//! a step, second order") stays within a small factor of that error.

use biofish::coupling::{Deviation, Maneuver, Outputs, SimConfig};
use biofish::dynamics::Integrator;

fn run(integrator: Integrator, dt: f64) -> Vec<Outputs> {
    run_for(integrator, dt, 1.0)
}

/// The fast start's first `duration` seconds.
fn run_for(integrator: Integrator, dt: f64, duration: f64) -> Vec<Outputs> {
    let base = SimConfig {
        dt,
        integrator,
        ..SimConfig::default()
    };
    Maneuver::FastStart.run(base, duration).unwrap()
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

/// RMS of the second difference of `f` over the history, relative to the RMS
/// of `f`: a step-to-step alternation of relative amplitude ε adds 4ε.
fn roughness(history: &[Outputs], f: impl Fn(&Outputs) -> f64) -> f64 {
    let v: Vec<f64> = history.iter().map(f).collect();
    let second: f64 = v
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).powi(2))
        .sum();
    let all: f64 = v.iter().map(|x| x * x).sum();
    (second / (v.len() - 2) as f64).sqrt() / (all / v.len() as f64).sqrt()
}

/// The extrapolated midpoint adds no step-to-step alternation to the loads:
/// its force and moment histories are as smooth as the implicit midpoint's.
/// Extrapolating the circulatory rates from the last two records themselves
/// (rather than from their means, module docs of `coupling::extrapolation`)
/// amplified the solve's own odd–even wobble: 3–4 times the implicit
/// midpoint's roughness on the fast start's first 3 s (the wobble grows
/// after the C-start's first half), against 1.0–1.1 times with the means.
#[test]
fn the_extrapolated_midpoint_adds_no_step_to_step_alternation() {
    let implicit = run_for(Integrator::LinearlyImplicitMidpoint, 0.0025, 3.0);
    let extrapolated = run_for(Integrator::ExtrapolatedMidpoint, 0.0025, 3.0);
    let parts: [(&str, fn(&Outputs) -> f64); 3] = [
        ("force_x", |o| o.force_x),
        ("force_y", |o| o.force_y),
        ("moment", |o| o.moment),
    ];
    for (name, f) in parts {
        let (ours, reference) = (roughness(&extrapolated, f), roughness(&implicit, f));
        eprintln!("{name}: roughness {ours:.3e}, the implicit midpoint's {reference:.3e}");
        assert!(
            ours < 1.3 * reference,
            "{name}: {ours:e} against {reference:e}"
        );
    }
}
