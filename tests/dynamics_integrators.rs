//! Each time integrator converges at its nominal order, the free double
//! pendulum's energy drifts as each scheme's theory predicts, and the linearly
//! implicit midpoint rule stays stable on the stiff tail in water where RK4 diverges.

use biofish::body::{flat_plate_added_mass, vehicle_stage, Vehicle};
use biofish::control::SpineSchedule;
use biofish::dynamics::{forward_dynamics, Integrator, Workspace};
use biofish::validation::DoublePendulum;
use nalgebra::{DMatrix, DVector, Vector2};

/// Integrates the free (τ = 0) double pendulum from `q0` at rest; returns the
/// final state and the largest energy error.
fn free_pendulum(
    integ: Integrator,
    q0: [f64; 2],
    dt: f64,
    t_end: f64,
) -> (DVector<f64>, DVector<f64>, f64) {
    let p = DoublePendulum::default();
    let model = p.model();
    let mut ws = Workspace::new(&model);
    let mut q = DVector::from_vec(q0.to_vec());
    let mut qd = DVector::zeros(2);
    let energy = |q: &DVector<f64>, qd: &DVector<f64>| {
        p.energy(&Vector2::new(q[0], q[1]), &Vector2::new(qd[0], qd[1]))
    };
    let e0 = energy(&q, &qd);
    let mut drift = 0.0f64;
    let steps = (t_end / dt).round() as usize;
    // The last stage's acceleration, the prediction of the next step (none
    // before the first), as the coupled step carries it.
    let mut last: Option<DVector<f64>> = None;
    for k in 0..steps {
        let mut stage_qdd = None;
        (q, qd) = integ
            .step_predicted(k as f64 * dt, dt, &q, &qd, last.as_ref(), |s| {
                let qdd = forward_dynamics(
                    &model,
                    &mut ws,
                    s.q.as_slice(),
                    s.qd.as_slice(),
                    &[0.0; 2],
                    None,
                )?;
                stage_qdd = Some(qdd.clone());
                Ok::<_, biofish::dynamics::DynamicsError>(qdd)
            })
            .unwrap();
        last = stage_qdd;
        drift = drift.max((energy(&q, &qd) - e0).abs());
    }
    (q, qd, drift)
}

/// A large swing: both bars well beyond the linear range.
const LARGE: [f64; 2] = [1.0, 0.5];
/// A small swing (≈ 2 s period), where energy errors show their secular trend.
const SMALL: [f64; 2] = [0.3, 0.2];

#[test]
fn each_integrator_converges_at_its_order_on_the_double_pendulum() {
    // Reference: RK4 at Δt = 1e-4 (its error ≈ 1e-14, far below the errors measured).
    let (q_ref, _, _) = free_pendulum(Integrator::Rk4, LARGE, 1e-4, 2.0);
    for integ in Integrator::ALL {
        let errors: Vec<f64> = [0.004, 0.002, 0.001]
            .iter()
            .map(|&dt| (free_pendulum(integ, LARGE, dt, 2.0).0 - &q_ref).amax())
            .collect();
        let observed = (errors[1] / errors[2]).log2();
        eprintln!(
            "{:>20}: errors {errors:?}, order {observed:.2}",
            integ.name()
        );
        // In the asymptotic range the ratio of successive errors is 2^p within
        // a few per cent; ±0.25 on the order allows the next term.
        assert!(
            (observed - integ.order() as f64).abs() < 0.25,
            "{}: observed order {observed}",
            integ.name()
        );
    }
}

#[test]
fn energy_drift_of_the_free_double_pendulum() {
    // 20 s (10 periods) of the small swing, E₀ = −18.36 J.
    let drift = |integ, dt, t| free_pendulum(integ, SMALL, dt, t).2;
    for integ in Integrator::ALL {
        let (d2, d1) = (drift(integ, 2e-3, 20.0), drift(integ, 1e-3, 20.0));
        let order = (d2 / d1).log2();
        eprintln!(
            "{:>20}: max |E − E0| = {d2:.3e} J (Δt 2 ms), {d1:.3e} J (Δt 1 ms), order {order:.2}",
            integ.name()
        );
        // The energy error falls at least at the scheme's order (for the explicit
        // Runge–Kutta schemes faster: Heun's energy error per step is O(Δt⁴)).
        assert!(
            order > integ.order() as f64 - 0.3,
            "{}: {order}",
            integ.name()
        );
    }
    // Explicit Euler pumps energy in: the error doubles from 10 s to 20 s.
    let (e10, e20) = (
        drift(Integrator::ExplicitEuler, 1e-3, 10.0),
        drift(Integrator::ExplicitEuler, 1e-3, 20.0),
    );
    assert!(e20 > 1.8 * e10 && e20 > 0.1, "{e10} {e20}");
    // Semi-implicit Euler is symplectic only for a constant mass matrix; with
    // M(q) it drifts too, but 30 times less than explicit Euler here.
    assert!(drift(Integrator::SemiImplicitEuler, 1e-3, 20.0) < e20 / 30.0);
    // Second order: micro-joules; fourth order: round-off level.
    assert!(drift(Integrator::Heun, 1e-3, 20.0) < 1e-5);
    assert!(drift(Integrator::LinearlyImplicitMidpoint, 1e-3, 20.0) < 1e-6);
    // The predicted midpoint places its stage with the last step's
    // acceleration, O(Δt) off: still second order, ~35 times the drift.
    assert!(drift(Integrator::PredictedMidpoint, 1e-3, 20.0) < 2e-6);
    assert!(drift(Integrator::Rk4, 1e-3, 20.0) < 1e-10);
}

/// The vehicle in water, its tail loaded by the thin-plate added mass, the tail
/// root ramped to 30°: the tail's stiff modes (≈ 1 kHz) at Δt = 2.5 ms.
/// How the stiff-tail run failed: the coordinates grew past 1000 rad (or became
/// NaN) at time `t`, or a solver refused the state.
#[derive(Debug)]
enum TailFailure {
    Diverged { t: f64, amax: f64 },
    Solver(String),
}

fn tail_in_water(integ: Integrator, dt: f64, t_end: f64) -> Result<DVector<f64>, TailFailure> {
    let v = Vehicle::default();
    let model = v.model();
    let mut ws = Workspace::new(&model);
    let n = v.n_coords();
    let s = v.chain.joint_arc_lengths();
    let tail = v.tail_coords();
    let hinges = &s[tail.start - 3..tail.end - 3];
    let ma_tail = flat_plate_added_mass(1.0, hinges, 1000.0, 0.1217);
    let mut added = DMatrix::zeros(n, n);
    added
        .view_mut((tail.start, tail.start), (tail.len(), tail.len()))
        .copy_from(&ma_tail);
    let mut schedule = SpineSchedule::straight(&v.chain).unwrap();
    schedule
        .command_tail_root(0.0, 30f64.to_radians(), 0.5)
        .unwrap();
    let zero = DVector::zeros(n);
    let (mut q, mut qd) = (DVector::zeros(n), DVector::zeros(n));
    for k in 0..(t_end / dt).round() as usize {
        (q, qd) = integ
            .step(k as f64 * dt, dt, &q, &qd, |st| {
                let (_, _, qdd) = schedule.eval(st.t);
                vehicle_stage(&v, &model, &mut ws, st, &qdd, &zero, Some(&added)).map(|s| s.qdd)
            })
            .map_err(|e| TailFailure::Solver(e.to_string()))?;
        if q.amax().is_nan() || q.amax() >= 1e3 {
            return Err(TailFailure::Diverged {
                t: k as f64 * dt,
                amax: q.amax(),
            });
        }
    }
    Ok(q)
}

/// The largest |tail joint angle| of the vehicle's coordinates `q`, rad.
fn largest_tail_angle(q: &DVector<f64>) -> f64 {
    let v = Vehicle::default();
    v.tail_coords().map(|i| q[i].abs()).fold(0.0, f64::max)
}

/// The stiff-tail run's final error with `integ` at Δt = 2.5, 1.25 and
/// 0.625 ms (largest |coordinate| difference) against the default integrator
/// at a sixteenth of 2.5 ms.
fn tail_errors(integ: Integrator) -> Vec<f64> {
    let reference =
        tail_in_water(Integrator::LinearlyImplicitMidpoint, 0.0025 / 16.0, 1.0).unwrap();
    [0.0025, 0.00125, 0.000625]
        .iter()
        .map(|&dt| (tail_in_water(integ, dt, 1.0).unwrap() - &reference).amax())
        .collect()
}

#[test]
fn implicit_midpoint_is_stable_on_the_stiff_tail_where_rk4_diverges() {
    // RK4's stability limit |λΔt| ≲ 2.8 is far below the tail's ≈ 1 kHz modes at
    // Δt = 2.5 ms: the joint angles must blow up (not merely fail to solve).
    match tail_in_water(Integrator::Rk4, 0.0025, 0.5) {
        Err(TailFailure::Diverged { t, amax }) => {
            println!("RK4 on the stiff tail: max |q| = {amax:.3e} at t = {t} s")
        }
        Err(TailFailure::Solver(e)) => panic!("RK4 stopped without diverging: {e}"),
        Ok(q) => panic!("RK4 stayed bounded at the seed's step: {q}"),
    }
    let q = tail_in_water(Integrator::LinearlyImplicitMidpoint, 0.0025, 1.0).unwrap();
    // The tail follows its root: bounded joint angles of the order of the 30° command.
    let tail_max = largest_tail_angle(&q);
    assert!(tail_max < 0.5, "{tail_max}");
    // And second-order convergence on this stiff problem.
    let e = tail_errors(Integrator::LinearlyImplicitMidpoint);
    let order = (e[1] / e[2]).log2();
    eprintln!("stiff tail, implicit midpoint: errors {e:?}, order {order:.2}");
    assert!(order > 1.7, "observed order {order}");
}

#[test]
fn implicit_midpoint_conserves_a_stiff_oscillators_energy_and_damps_a_damped_one() {
    // m q̈ = −k q − d q̇ with ωΔt = 10, far beyond any explicit scheme's limit.
    // For a linear system the scheme is exactly the implicit midpoint rule:
    // energy is conserved to round-off without damping, and decays monotonically with it.
    let (m, k) = (1e-4f64, 1e4f64);
    let dt = 10.0 / (k / m).sqrt();
    for d in [0.0, 0.05] {
        let stiffness = DVector::from_element(1, k);
        let damping = DVector::from_element(1, d);
        let (mut q, mut v) = (DVector::from_element(1, 0.01), DVector::zeros(1));
        let energy =
            |q: &DVector<f64>, v: &DVector<f64>| 0.5 * m * v[0] * v[0] + 0.5 * k * q[0] * q[0];
        let e0 = energy(&q, &v);
        let mut last = e0;
        for step in 0..10_000 {
            (q, v) = Integrator::LinearlyImplicitMidpoint
                .step(step as f64 * dt, dt, &q, &v, |s| {
                    let mut mass = DMatrix::from_element(1, 1, m);
                    let mut force = DVector::from_element(1, -k * s.q[0] - d * s.qd[0]);
                    if let Some(imp) = &s.implicit {
                        imp.apply(&stiffness, &damping, &mut mass, &mut force);
                    }
                    Ok::<_, ()>(DVector::from_element(1, force[0] / mass[(0, 0)]))
                })
                .unwrap();
            let e = energy(&q, &v);
            if d == 0.0 {
                // Round-off accumulates as a random walk: ≈ √N·1e-15 relative.
                assert!((e - e0).abs() < 1e-10 * e0, "step {step}: {e} vs {e0}");
            } else {
                assert!(e <= last * (1.0 + 1e-14), "energy grew at step {step}");
            }
            last = e;
        }
        if d > 0.0 {
            assert!(last < 1e-3 * e0, "{last}");
        }
    }
}

/// One step of `integ` on `m q̈ = −k q − d q̇`, the springs and dampers given to
/// the scheme's implicit part (as the vehicle's tail is).
fn oscillator_step(
    integ: Integrator,
    (m, k, d): (f64, f64, f64),
    t: f64,
    dt: f64,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> (DVector<f64>, DVector<f64>) {
    let (stiffness, damping) = (DVector::from_element(1, k), DVector::from_element(1, d));
    integ
        .step(t, dt, q, v, |s| {
            let mut mass = DMatrix::from_element(1, 1, m);
            let mut force = DVector::from_element(1, -k * s.q[0] - d * s.qd[0]);
            if let Some(imp) = &s.implicit {
                imp.apply(&stiffness, &damping, &mut mass, &mut force);
            }
            Ok::<_, ()>(DVector::from_element(1, force[0] / mass[(0, 0)]))
        })
        .unwrap()
}

#[test]
fn one_stage_linearly_implicit_schemes_converge_at_their_order_on_a_damped_oscillator() {
    // m q̈ + d q̇ + k q = 0 from q = 1 at rest, underdamped (ζ = 0.1, ω₀ = 2π):
    // q(t) = e^(−ζω₀t) (cos ω_d t + ζω₀/ω_d sin ω_d t).
    let (m, k, d) = (
        1.0,
        (2.0 * std::f64::consts::PI).powi(2),
        0.4 * std::f64::consts::PI,
    );
    let (w0, zeta) = ((k / m).sqrt(), d / (2.0 * (k * m).sqrt()));
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let t_end = 1.0;
    let exact =
        (-zeta * w0 * t_end).exp() * ((wd * t_end).cos() + zeta * w0 / wd * (wd * t_end).sin());
    // The linearly implicit Euler is first order; the start-evaluated midpoint
    // is the implicit midpoint rule on a linear system, second order there.
    for (integ, order) in [
        (Integrator::LinearlyImplicitEuler, 1.0),
        (Integrator::LinearlyImplicitMidpointStart, 2.0),
    ] {
        let errors: Vec<f64> = [0.004, 0.002, 0.001]
            .iter()
            .map(|&dt| {
                let (mut q, mut v) = (DVector::from_element(1, 1.0), DVector::zeros(1));
                for n in 0..(t_end / dt).round() as usize {
                    (q, v) = oscillator_step(integ, (m, k, d), n as f64 * dt, dt, &q, &v);
                }
                (q[0] - exact).abs()
            })
            .collect();
        let observed = (errors[1] / errors[2]).log2();
        eprintln!(
            "{:>24}: errors {errors:?}, order {observed:.3}",
            integ.name()
        );
        // Asymptotic range: 2^p within a few per cent (see the pendulum test).
        assert!(
            (observed - order).abs() < 0.1,
            "{}: {observed}",
            integ.name()
        );
    }
}

#[test]
fn linearly_implicit_euler_is_l_stable_on_a_stiff_spring() {
    // Backward Euler on m q̈ = −k q: in the energy norm (ωq, q̇) the step is
    // (I − Δt A)⁻¹ with A = ω·[[0, 1], [−1, 0]] skew, a normal matrix, so the
    // energy falls by exactly 1/(1 + (ωΔt)²) every step: no growth at any
    // Δt and, as ωΔt → ∞, the stiff mode is gone in one step (L-stability).
    let (m, k) = (1e-4f64, 1e4f64);
    let w = (k / m).sqrt();
    for wdt in [1.0, 10.0, 1e3, 1e6] {
        let dt = wdt / w;
        let (mut q, mut v) = (
            DVector::from_element(1, 0.01),
            DVector::from_element(1, 0.3),
        );
        let energy =
            |q: &DVector<f64>, v: &DVector<f64>| 0.5 * m * v[0] * v[0] + 0.5 * k * q[0] * q[0];
        for n in 0..20 {
            let e = energy(&q, &v);
            (q, v) = oscillator_step(
                Integrator::LinearlyImplicitEuler,
                (m, k, 0.0),
                n as f64 * dt,
                dt,
                &q,
                &v,
            );
            let ratio = energy(&q, &v) / e;
            let expected = 1.0 / (1.0 + wdt * wdt);
            // q̇ₙ₊₁ = q̇ + Δt a cancels all but 1/(ωΔt)² of q̇: round-off
            // grows as (ωΔt)²·1e-16.
            let tolerance = 1e-12 + 1e-15 * wdt * wdt;
            assert!(
                (ratio - expected).abs() <= tolerance * expected,
                "ωΔt = {wdt}, step {n}: energy ratio {ratio}, expected {expected}"
            );
            if energy(&q, &v) < 1e-300 {
                break;
            }
        }
    }
    // The start-evaluated midpoint is only A-stable: the undamped stiff mode
    // keeps its energy (to round-off) at ωΔt = 1000.
    let dt = 1e3 / w;
    let (mut q, mut v) = (DVector::from_element(1, 0.01), DVector::zeros(1));
    let e0 = 0.5 * k * 1e-4;
    for n in 0..1000 {
        (q, v) = oscillator_step(
            Integrator::LinearlyImplicitMidpointStart,
            (m, k, 0.0),
            n as f64 * dt,
            dt,
            &q,
            &v,
        );
    }
    let e = 0.5 * m * v[0] * v[0] + 0.5 * k * q[0] * q[0];
    assert!((e - e0).abs() < 1e-10 * e0, "{e} vs {e0}");
}

#[test]
fn linearly_implicit_euler_is_stable_on_the_stiff_tail_and_first_order() {
    let q = tail_in_water(Integrator::LinearlyImplicitEuler, 0.0025, 1.0).unwrap();
    let tail_max = largest_tail_angle(&q);
    assert!(tail_max < 0.5, "{tail_max}");
    // Against the default at a sixteenth of the step: first order.
    let e = tail_errors(Integrator::LinearlyImplicitEuler);
    let order = (e[1] / e[2]).log2();
    eprintln!("stiff tail, linearly implicit Euler: errors {e:?}, order {order:.2}");
    // Measured: 4.7e-5, 1.8e-5, 7.4e-6 rad, ratios 2.7 and 2.4: at least first
    // order (the stiff modes' start-up transient, damped out by the L-stable
    // step, adds a part that falls faster), and small against the 0.5 rad tail.
    assert!(order > 0.9 && order < 2.0, "observed order {order}");
    assert!(e[0] < 1e-4, "{e:?}");
}
