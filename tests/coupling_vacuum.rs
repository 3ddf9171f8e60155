//! With zero fluid density the production `Simulation` is a free multibody system
//! in vacuum: no fluid load, the spine on its schedule exactly, linear and angular
//! momentum conserved, the centre of mass of a vehicle at rest kept; and as the
//! density falls to zero the fluid path converges to it linearly in ρ.
//!
//! The momentum invariants are theory (docs/references.md, "Invariants"): with no
//! external force a free-floating chain keeps its linear momentum and its angular
//! momentum however its shape changes.

use biofish::control::SpineSchedule;
use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use biofish::dynamics::{momentum, Integrator, Workspace};
use biofish::geometry::{N_ACTUATED, N_BASE};
use nalgebra::Vector2;

const DT: f64 = 0.005;
const START: f64 = 0.05;

fn vacuum() -> SimConfig {
    SimConfig {
        fluid_density: 0.0,
        dt: DT,
        initial_speed: 0.3,
        ..SimConfig::default()
    }
}

/// Linear momentum and angular momentum about the centre of mass of `sim`'s state.
fn momenta(sim: &Simulation) -> (Vector2<f64>, f64) {
    let vehicle = sim.vehicle();
    let model = vehicle.model();
    let (q, qd) = sim.coordinates();
    let com = vehicle.centre_of_mass(q.as_slice());
    momentum(
        &model,
        &mut Workspace::new(&model),
        q.as_slice(),
        qd.as_slice(),
        &com,
    )
    .unwrap()
}

/// A C-start in vacuum for 1 s at step `dt` with `integrator`: the largest
/// departure of the spine from its schedule, of the linear and of the angular
/// momentum from their initial values, and the largest tail-root angle.
fn vacuum_c_start(dt: f64, integrator: Integrator) -> (f64, f64, f64, f64) {
    let mut sim = Simulation::new(SimConfig {
        dt,
        integrator,
        ..vacuum()
    })
    .unwrap();
    let vehicle = sim.vehicle().clone();
    let mut schedule = SpineSchedule::straight(&vehicle.chain).unwrap();
    let (p0, l0) = momenta(&sim);
    // Started at 0.3 m/s, straight and not turning: p = m v, L = 0.
    assert!((p0.norm() - 10.0 * 0.3).abs() < 1e-12, "{p0}");
    let (mut commanded, mut moved) = (false, 0.0f64);
    let (mut dp, mut dl) = (0.0f64, 0.0f64);
    let mut spine = 0.0f64;
    let a = N_BASE..N_BASE + N_ACTUATED;
    while sim.time() < 1.0 - 1e-9 {
        if !commanded && sim.time() >= START - 1e-9 {
            sim.command(SpineCommand::CStart {
                theta_max: 1.3,
                duration: 0.8,
            })
            .unwrap();
            schedule.command_c_start(sim.time(), 1.3, 0.8).unwrap();
            commanded = true;
        }
        sim.step().unwrap();
        let o = sim.outputs();
        // No fluid: no wake, no fluid force or moment.
        assert_eq!(o.n_wake, 0);
        assert_eq!((o.force_x, o.force_y, o.moment), (0.0, 0.0, 0.0));
        // The prescribed spine holds exactly at the end of each step.
        let (qa, qda, _) = schedule.eval(sim.time());
        let (q, qd) = sim.coordinates();
        for (k, i) in a.clone().enumerate() {
            spine = spine.max((q[i] - qa[k]).abs()).max((qd[i] - qda[k]).abs());
        }
        let (p, l) = momenta(&sim);
        dp = dp.max((p - p0).norm());
        dl = dl.max((l - l0).abs());
        moved = moved.max(o.tail_root.abs());
    }
    eprintln!("vacuum C-start, {}, dt {dt}: spine error {spine:.2e}, |Δp| {dp:.3e} kg·m/s, |ΔL| {dl:.3e} kg·m²/s, tail root up to {moved:.3} rad", integrator.name());
    (spine, dp, dl, moved)
}

#[test]
fn zero_density_is_the_free_multibody_system_in_vacuum() {
    // The impulse that imposes the spine's rates keeps the momentum, but the
    // integrator keeps it only to its order (the momentum is Q-dependent in
    // Q̇), so the drift must fall as Δt². Measured at Δt = 5 ms → 2.5 ms,
    // against p = 3 kg·m/s; bounds 2× the 2.5 ms drift:
    // - the implicit midpoint: |Δp| 1.12e-2 → 2.89e-3 kg·m/s (order 1.95),
    //   |ΔL| 1.11e-4 → 3.20e-5 kg·m²/s (order 1.80);
    // - the extrapolated midpoint (the default; with no fluid, the predicted
    //   midpoint's step): |Δp| 1.22e-1 → 3.05e-2 (order 2.00), |ΔL| 1.96e-3 →
    //   5.27e-4 (order 1.90). Its one stage is placed with the last step's
    //   acceleration, which the C-start's onset makes stale: ten times the
    //   two-stage drift, in a case without the added mass that slows a body
    //   in water.
    for (integrator, dp_max, dl_max) in [
        (Integrator::LinearlyImplicitMidpoint, 6e-3, 6.4e-5),
        (Integrator::ExtrapolatedMidpoint, 6.1e-2, 1.1e-3),
    ] {
        let (spine, dp1, dl1, moved) = vacuum_c_start(DT, integrator);
        let (_, dp2, dl2, _) = vacuum_c_start(DT / 2.0, integrator);
        assert!(moved > 1.0, "the C-start bent the spine ({moved} rad)");
        assert!(spine == 0.0, "spine off its schedule by {spine}");
        let (op, ol) = ((dp1 / dp2).log2(), (dl1 / dl2).log2());
        eprintln!("observed orders: linear momentum {op:.2}, angular momentum {ol:.2}");
        assert!(op > 1.7 && ol > 1.6, "orders {op}, {ol}");
        assert!(dp2 < dp_max, "linear momentum drifted by {dp2} of 3 kg·m/s");
        assert!(dl2 < dl_max, "angular momentum drifted by {dl2} kg·m²/s");
    }
}

/// Largest drift of the centre of mass of a vehicle started at rest in vacuum
/// during a C-start.
fn com_drift(dt: f64, integrator: Integrator) -> (f64, f64) {
    let mut sim = Simulation::new(SimConfig {
        initial_speed: 0.0,
        dt,
        integrator,
        ..vacuum()
    })
    .unwrap();
    let c0 = (sim.outputs().x, sim.outputs().y);
    sim.command(SpineCommand::CStart {
        theta_max: 1.3,
        duration: 0.8,
    })
    .unwrap();
    let (mut drift, mut turned): (f64, f64) = (0.0, 0.0);
    while sim.time() < 1.0 {
        sim.step().unwrap();
        let o = sim.outputs();
        drift = drift.max((o.x - c0.0).hypot(o.y - c0.1));
        turned = turned.max(o.theta.abs());
        assert_eq!(o.n_wake, 0);
        assert_eq!((o.force_x, o.force_y, o.moment), (0.0, 0.0, 0.0));
    }
    (drift, turned)
}

#[test]
fn a_vehicle_started_at_rest_in_vacuum_keeps_its_centre_of_mass() {
    // No external force: the centre of mass stays put. The time integrator keeps
    // that only to its own order (the CoM is a nonlinear function of Q, and the
    // spine's exact kinematics are imposed at the end of every step, by an impulse
    // that keeps the momentum), so the drift must fall as Δt² and stay small against
    // the motion: this violent C-start (1.3 rad in 0.2 s) moves it 0.2 mm at 2.5 ms
    // with the implicit midpoint, 1.98 mm with the extrapolated midpoint (7.84 mm
    // at 5 ms; its stale prediction at the onset, as for the momentum above).
    let mut turned = 0.0;
    for (integrator, max) in [
        (Integrator::LinearlyImplicitMidpoint, 5e-4),
        (Integrator::ExtrapolatedMidpoint, 4e-3),
    ] {
        let (d1, t) = com_drift(0.005, integrator);
        let (d2, _) = com_drift(0.0025, integrator);
        turned = t;
        eprintln!(
            "{}: CoM drift {d1:.3e} m at dt 0.005, {d2:.3e} m at dt 0.0025",
            integrator.name()
        );
        assert!(d2 < max, "{d2}");
        assert!(
            (d1 / d2).log2() > 1.7,
            "observed order {}",
            (d1 / d2).log2()
        );
    }
    // Shape changes still reorient a free body (zero angular momentum, not zero angle).
    assert!(turned > 0.05, "{turned}");
}

/// Final coordinates of a short C-start at fluid density `rho`.
fn c_start_at_density(rho: f64) -> Vec<f64> {
    let mut sim = Simulation::new(SimConfig {
        fluid_density: rho,
        dt: 0.01,
        ..vacuum()
    })
    .unwrap();
    sim.command(SpineCommand::CStart {
        theta_max: 1.0,
        duration: 0.8,
    })
    .unwrap();
    for _ in 0..30 {
        sim.step().unwrap();
    }
    sim.coordinates().0.iter().copied().collect()
}

#[test]
fn a_vanishing_density_converges_linearly_to_the_vacuum_run() {
    // Every fluid load (added mass, pressure, friction) is proportional to ρ, so
    // the fluid path at small ρ differs from the vacuum path (ρ = 0, no flow
    // solved at all) by O(ρ): halving ρ halves the difference.
    let vac = c_start_at_density(0.0);
    let diff = |rho: f64| {
        c_start_at_density(rho)
            .iter()
            .zip(&vac)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (d1, d2) = (diff(1e-3), diff(5e-4));
    eprintln!(
        "max |Q(ρ) − Q(0)|: {d1:.3e} at ρ = 1e-3, {d2:.3e} at 5e-4, ratio {:.3}",
        d1 / d2
    );
    // Measured 1.88e-5 m at ρ = 1e-3 kg/m³ (the fluid path is really taken) and
    // a ratio of 2.000 to three decimals.
    assert!(d1 > 0.0 && d1 < 4e-5, "{d1}");
    assert!((d1 / d2 - 2.0).abs() < 0.01, "ratio {}", d1 / d2);
}
