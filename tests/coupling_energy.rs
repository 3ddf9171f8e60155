//! Work–energy balance in vacuum: the actuators' work ∫ Σ Q_i q̇_i dt equals the
//! change of kinetic and spring energy plus what the tail dampers dissipate.

use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use biofish::dynamics::{mass_matrix, Workspace};

/// Kinetic energy ½ Q̇ᵀ M Q̇ plus the tail springs' ½ K q².
fn mechanical_energy(s: &Simulation) -> f64 {
    let v = s.vehicle();
    let model = v.model();
    let mut ws = Workspace::new(&model);
    let (q, qd) = s.coordinates();
    let m = mass_matrix(&model, &mut ws, q.as_slice()).unwrap();
    let kinetic = 0.5 * qd.dot(&(&m * qd));
    let springs: f64 = v
        .tail_coords()
        .enumerate()
        .map(|(k, i)| 0.5 * v.tail_stiffness[k] * q[i] * q[i])
        .sum();
    kinetic + springs
}

/// Power dissipated by the tail dampers, Σ D q̇².
fn damper_power(s: &Simulation) -> f64 {
    let v = s.vehicle();
    let (_, qd) = s.coordinates();
    v.tail_coords()
        .enumerate()
        .map(|(k, i)| v.tail_damping[k] * qd[i] * qd[i])
        .sum()
}

/// Residual of the balance over 2 s of undulation at time step `dt` (trapezoidal
/// quadrature of the powers), and the work done.
fn residual(dt: f64) -> (f64, f64) {
    let mut s = Simulation::new(SimConfig {
        dt,
        fluid_density: 0.0,
        ..SimConfig::default()
    })
    .unwrap();
    s.command(SpineCommand::Undulate {
        amplitude: 0.5,
        frequency: 1.0,
    })
    .unwrap();
    let e0 = mechanical_energy(&s);
    let (mut work, mut dissipated) = (0.0, 0.0);
    let (mut p0, mut d0) = (s.outputs().power, damper_power(&s));
    while s.time() < 2.0 - 1e-9 {
        s.step().unwrap();
        let (p1, d1) = (s.outputs().power, damper_power(&s));
        work += 0.5 * dt * (p0 + p1);
        dissipated += 0.5 * dt * (d0 + d1);
        (p0, d0) = (p1, d1);
    }
    (work - (mechanical_energy(&s) - e0) - dissipated, work)
}

#[test]
fn actuator_work_balances_energy_and_dissipation_in_vacuum() {
    let (r1, work) = residual(0.004);
    let (r2, _) = residual(0.002);
    let (r3, _) = residual(0.001);
    eprintln!("work {work:.5} J; residuals {r1:.2e}, {r2:.2e}, {r3:.2e} J");
    assert!(work > 0.1, "the undulation does work ({work} J)");
    // The residual is the integrators' and the quadrature's error: it must fall
    // at least as Δt² and be a small fraction of the work.
    assert!(r3.abs() < 1e-4 * work.max(1.0), "{r3}");
    assert!(
        (r1 / r2).abs().log2() > 1.8 && (r2 / r3).abs().log2() > 1.8,
        "{r1} {r2} {r3}"
    );
}
