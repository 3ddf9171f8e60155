//! With zero fluid density the coupled run is the vacuum multibody model, bit for
//! bit, and a vehicle started at rest keeps its centre of mass.

use biofish::control::SpineSchedule;
use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use biofish::dynamics::{hybrid_dynamics, impose_rates, Stage, Workspace};
use biofish::geometry::{N_ACTUATED, N_BASE};
use nalgebra::{DMatrix, DVector};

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

#[test]
fn zero_density_reproduces_the_vacuum_multibody_results_exactly() {
    let config = vacuum();
    let mut sim = Simulation::new(config.clone()).unwrap();
    let vehicle = sim.vehicle().clone();
    let model = vehicle.model();
    let mut ws = Workspace::new(&model);
    let (q0, qd0) = sim.coordinates();
    let (mut q, mut qd) = (q0.clone(), qd0.clone());
    let mut schedule = SpineSchedule::straight(&vehicle.chain).unwrap();
    let (mut t, mut commanded, mut moved) = (0.0, false, 0.0f64);
    let a = N_BASE..N_BASE + N_ACTUATED;
    for _ in 0..200 {
        if !commanded && t >= START - 1e-9 {
            sim.command(SpineCommand::CStart {
                theta_max: 1.3,
                duration: 0.8,
            })
            .unwrap();
            schedule.command_c_start(t, 1.3, 0.8).unwrap();
            commanded = true;
        }
        sim.step().unwrap();
        // The multibody model alone: prescribed spine, tail springs, no fluid.
        let (qn, mut qdn) = config
            .integrator
            .step(t, DT, &q, &qd, |s: &Stage| {
                let (_, _, qdd) = schedule.eval(s.t);
                let prescribed: Vec<(usize, f64)> = a.clone().zip(qdd).collect();
                let mut tau = vehicle.passive_torques(s.q.as_slice(), s.qd.as_slice());
                let n = s.q.len();
                let mut extra = DMatrix::zeros(n, n);
                let f_ext = DVector::zeros(n);
                if let Some(imp) = &s.implicit {
                    imp.apply(
                        &vehicle.stiffness_diagonal(),
                        &vehicle.damping_diagonal(),
                        &mut extra,
                        &mut tau,
                    );
                }
                hybrid_dynamics(
                    &model,
                    &mut ws,
                    s.q.as_slice(),
                    s.qd.as_slice(),
                    &prescribed,
                    &tau,
                    &f_ext,
                    Some(&extra),
                )
                .map(|h| h.qdd)
            })
            .unwrap();
        t += DT;
        let mut qn = qn;
        let (qa, qda, _) = schedule.eval(t);
        let before = vehicle.centre_of_mass(qn.as_slice());
        qn.as_mut_slice()[a.clone()].copy_from_slice(&qa);
        let shift = before - vehicle.centre_of_mass(qn.as_slice());
        qn[0] += shift.x;
        qn[1] += shift.y;
        let rates: Vec<(usize, f64)> = a.clone().zip(qda).collect();
        impose_rates(&model, &mut ws, qn.as_slice(), &mut qdn, &rates, None).unwrap();
        (q, qd) = (qn, qdn);
        let (qs, qds) = sim.coordinates();
        assert_eq!(qs, &q, "Q differs at t = {t}");
        assert_eq!(qds, &qd, "Q̇ differs at t = {t}");
        moved = moved.max(sim.outputs().tail_root.abs());
    }
    assert!(moved > 0.5, "the spine moved ({moved})");
}

/// Largest drift of the centre of mass of a vehicle started at rest in vacuum
/// during a C-start.
fn com_drift(dt: f64) -> (f64, f64) {
    let mut sim = Simulation::new(SimConfig {
        initial_speed: 0.0,
        dt,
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
    // the motion: this violent C-start (1.3 rad in 0.2 s) moves it 0.2 mm at 2.5 ms.
    let (d1, turned) = com_drift(0.005);
    let (d2, _) = com_drift(0.0025);
    eprintln!("CoM drift {d1:.3e} m at dt 0.005, {d2:.3e} m at dt 0.0025");
    assert!(d2 < 5e-4, "{d2}");
    assert!(
        (d1 / d2).log2() > 1.7,
        "observed order {}",
        (d1 / d2).log2()
    );
    // Shape changes still reorient a free body (zero angular momentum, not zero angle).
    assert!(turned > 0.05, "{turned}");
}
