//! An ambient current: a run in a steady current is the still-water run seen
//! from a frame moving with the water (Galilean invariance); a body held still
//! in an accelerating current feels the Froude–Krylov plus added-mass force
//! (ρA + m_a) dU/dt; Kelvin's theorem holds in a time-varying current.

use biofish::coupling::{Outputs, SimConfig, Simulation, SpineCommand};
use biofish::geometry::RigidShape;
use biofish::hydro::{integrate_loads, Flow, FlowParams, FlowSolver, WakeSummation};
use nalgebra::Vector2;
use std::f64::consts::PI;

const STEPS: usize = 150;

fn swim(config: SimConfig) -> (Simulation, Vec<Outputs>) {
    let mut sim = Simulation::new(config).unwrap();
    sim.command(SpineCommand::Undulate {
        amplitude: 0.35,
        frequency: 1.5,
    })
    .unwrap();
    let mut out = vec![sim.outputs().clone()];
    for _ in 0..STEPS {
        sim.step().unwrap();
        out.push(sim.outputs().clone());
    }
    (sim, out)
}

fn config(current: (f64, f64), wake: WakeSummation) -> SimConfig {
    SimConfig {
        dt: 0.01,
        initial_speed: 0.8,
        initial_heading: 0.4,
        current_u: current.0,
        current_v: current.1,
        wake,
        ..SimConfig::default()
    }
}

/// Compares the still-water run with the run in the current (u, v), shifted
/// back by U t; returns the worst force, moment and position differences.
fn galilean(wake: WakeSummation) {
    let u = Vector2::new(0.3, -0.2);
    let (still, a) = swim(config((0.0, 0.0), wake));
    let (moving, b) = swim(config((u.x, u.y), wake));
    let f_scale = a
        .iter()
        .fold(0.0f64, |m, o| m.max(o.force_x.hypot(o.force_y)));
    let m_scale = a.iter().fold(0.0f64, |m, o| m.max(o.moment.abs()));
    let (mut df, mut dm, mut dx, mut dq) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (p, q) in a.iter().zip(&b) {
        df = df.max((p.force_x - q.force_x).hypot(p.force_y - q.force_y) / f_scale);
        dm = dm.max((p.moment - q.moment).abs() / m_scale);
        dx = dx.max((p.x + u.x * q.t - q.x).hypot(p.y + u.y * q.t - q.y));
        dq = dq.max((p.theta - q.theta).abs());
        for i in 0..6 {
            dq = dq.max((p.joint_torques[i] - q.joint_torques[i]).abs() / 1e3);
        }
    }
    // The velocity through the water is the same.
    let (p, q) = (a.last().unwrap(), b.last().unwrap());
    let (s, c) = p.theta.sin_cos();
    let water = Vector2::new(q.u * c - q.v * s, q.u * s + q.v * c) - u;
    let still_v = Vector2::new(p.u * c - p.v * s, p.u * s + p.v * c);
    let dv = (water - still_v).norm();
    // The wake too, vortex by vortex. The committed flow is the one solved at
    // the start of the last step: its vortices stand at t − Δt.
    let t = moving.time() - moving.dt();
    let (wa, wb) = (still.flow().unwrap(), moving.flow().unwrap());
    assert_eq!(wa.n_wake(), wb.n_wake());
    let mut dw = 0.0f64;
    let g_scale = wa.max_shed_circulation();
    let mut dg = 0.0f64;
    for (p, q) in wa.vortices().iter().zip(wb.vortices()) {
        dw = dw.max((p.position + u * t - q.position).norm());
        dg = dg.max((p.gamma - q.gamma).abs() / g_scale);
    }
    println!(
        "{wake:?}: force {df:.1e}, moment {dm:.1e} (relative), position {dx:.1e} m, \
         heading/torque {dq:.1e}, velocity {dv:.1e} m/s, wake {dw:.1e} m, circulation {dg:.1e}"
    );
    println!("max |F| {f_scale:.2} N, {} vortices", wa.n_wake());
    assert!(
        f_scale > 1.0 && wa.n_wake() > 50,
        "the run must swim and shed"
    );
    // Round-off: both runs do the same arithmetic on numbers that differ by
    // the shift U t (|x| ~ 1 m, so ~1e-16 m each) and by the current in the
    // boundary condition; the pressure's differences of nearly equal
    // potentials over Δt amplify that to ~1e-12 of the force, and the
    // coupled loop carries it over 150 steps. 1e-9 leaves a wide margin above
    // that and is far below any physical effect of the current.
    assert!(df < 1e-9 && dm < 1e-9, "force {df:e}, moment {dm:e}");
    assert!(dx < 1e-9 && dw < 1e-9, "position {dx:e}, wake {dw:e}");
    assert!(dq < 1e-9 && dv < 1e-9 && dg < 1e-9, "{dq:e} {dv:e} {dg:e}");
}

#[test]
fn a_steady_current_is_still_water_seen_from_a_moving_frame_direct_sum() {
    galilean(WakeSummation::Direct);
}

#[test]
fn a_steady_current_is_still_water_seen_from_a_moving_frame_default_treecode() {
    galilean(WakeSummation::default());
}

/// Polygon area by the shoelace formula.
fn area(nodes: &[Vector2<f64>]) -> f64 {
    0.5 * nodes
        .windows(2)
        .map(|w| w[0].x * w[1].y - w[1].x * w[0].y)
        .sum::<f64>()
        .abs()
}

#[test]
fn an_accelerating_current_pushes_a_body_held_still_with_froude_krylov_plus_added_mass() {
    // An ellipse (semi-axes a along x, b) held still, the current along its
    // axis U(t) = U0 + α t: by symmetry no circulation, so the force is
    // F = (ρA + m_xx) α (Froude–Krylov: the pressure gradient −ρα that
    // accelerates the water; added mass: the rate of the current's potential
    // about the body), plus the steady ½|∇φ|² part, U² F₁, which the panel
    // method's discretisation leaves non-zero (d'Alembert's paradox holds
    // only in the limit). Exact: ρπab + ρπb².
    let (a, b) = (0.5, 0.25);
    let shape = RigidShape::ellipse(a, b, 160).unwrap();
    let geom = shape.geometry(&[0.0, 0.0, 0.0]).unwrap();
    let params = FlowParams {
        wake_summation: WakeSummation::Direct,
        ..FlowParams::default()
    };
    let rho = params.density;
    let force = |p: &[f64]| integrate_loads(&geom, p, &[0.0; 3], &[], Vector2::zeros()).unwrap();
    let mut solver = FlowSolver::new();
    // F₁: the force of a steady unit current.
    let still = Flow::new(params.clone()).unwrap();
    let unit = Vector2::new(1.0, 0.0);
    let sol = solver
        .solve_in_current(&still, &geom, &[0.0; 3], 0.01, unit)
        .unwrap();
    let f1 = force(&sol.pressure_rest).force.x;
    let m_xx = sol.added_mass[(0, 0)];
    let discrete = rho * area(&geom.nodes) + m_xx;
    let exact = rho * PI * (a * b + b * b);

    let (u0, alpha, dt) = (0.2, 0.8, 0.01);
    let mut flow = Flow::new(params).unwrap();
    let mut worst = 0.0f64;
    let mut gamma = 0.0f64;
    for step in 0..60 {
        let u = Vector2::new(u0 + alpha * step as f64 * dt, 0.0);
        let sol = solver
            .solve_in_current(&flow, &geom, &[0.0; 3], dt, u)
            .unwrap();
        let loads = force(&sol.pressure_rest);
        if step > 0 {
            let fk = loads.force.x - u.x * u.x * f1;
            worst = worst.max((fk / (discrete * alpha) - 1.0).abs());
            assert!(loads.force.y.abs() < 1e-9 * discrete * alpha);
        }
        gamma = gamma.max(sol.gamma_bound.abs());
        solver.advance(&mut flow, &geom, &sol, dt).unwrap();
    }
    println!(
        "(ρA + m_xx) = {discrete:.4} kg/m discrete, {exact:.4} exact (ratio {:.5}); \
         force against it: worst relative error {worst:.1e}; max |Γ_b| {gamma:.1e}",
        discrete / exact
    );
    // The solver's force is exactly (ρA + M_a) α plus U² F₁ for this
    // symmetric, non-lifting flow (backward differences are exact for a
    // linear ramp): round-off.
    assert!(worst < 1e-9, "{worst:e}");
    // And the discrete coefficient is the analytic one to the panel method's
    // accuracy (hydro_added_mass.rs: 1 % on ellipses).
    assert!((discrete / exact - 1.0).abs() < 0.01);
    assert!(gamma < 1e-10, "a symmetric flow must not lift: {gamma:e}");
}

#[test]
fn kelvin_holds_in_a_time_varying_cross_current() {
    // Bookkeeping of the wake (docs/references.md, "Kelvin's theorem"): a
    // uniform current carries no vorticity, so body plus wake circulation
    // stays zero while the current turns and gusts under a swimming vehicle.
    let mut sim = Simulation::new(config((0.0, 0.0), WakeSummation::default())).unwrap();
    sim.command(SpineCommand::Undulate {
        amplitude: 0.35,
        frequency: 1.5,
    })
    .unwrap();
    let mut worst = 0.0f64;
    for step in 1..=200 {
        let t = step as f64 * 0.01;
        sim.set_current(0.3 * (2.0 * t).sin(), -0.4 + 0.2 * (3.0 * t).cos())
            .unwrap();
        sim.step().unwrap();
        let flow = sim.flow().unwrap();
        let total = flow.bound_circulation() + flow.wake_circulation();
        worst = worst.max(total.abs() / flow.max_shed_circulation());
    }
    println!("max |Γ_b + Γ_w| / max |Γ_shed| = {worst:.1e} over 200 steps");
    assert!(sim.flow().unwrap().max_shed_circulation() > 1e-3);
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn a_bad_current_is_refused_naming_it() {
    let mut sim = Simulation::new(config((0.0, 0.0), WakeSummation::default())).unwrap();
    let e = sim.set_current(f64::NAN, 0.0).unwrap_err().to_string();
    assert!(e.contains("current_u"), "{e}");
    let e = sim.set_current(40.0, 40.0).unwrap_err().to_string();
    assert!(e.contains("current"), "{e}");
    let e = Simulation::new(config((0.0, f64::INFINITY), WakeSummation::default()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("current_v"), "{e}");
    // The refused value changed nothing.
    sim.step().unwrap();
    assert_eq!(sim.current(), Vector2::zeros());
}

/// Drift of a vehicle, at rest in the water, under a cross current ramped
/// smoothly from 0 to 0.4 m/s over 0.5 s: (vy − U, heading) at 1 s.
fn drift(com_fraction: f64, mass: f64) -> (f64, f64) {
    let mut sim = Simulation::new(SimConfig {
        dt: 0.01,
        initial_speed: 0.0,
        com_fraction,
        mass,
        ..SimConfig::default()
    })
    .unwrap();
    for k in 1..=100 {
        let s = (k as f64 * 0.01 / 0.5).min(1.0);
        sim.set_current(0.0, 0.4 * s * s * (3.0 - 2.0 * s)).unwrap();
        sim.step().unwrap();
    }
    let o = sim.outputs();
    let (s, c) = o.theta.sin_cos();
    (s * o.u + c * o.v - o.current_v, o.theta)
}

#[test]
fn a_vehicle_like_the_water_it_displaces_drifts_with_an_accelerating_current() {
    // A body of the water's density whose centre of mass is the centroid of
    // the water it displaces is a parcel of that water: the pressure gradient
    // that accelerates the current (Froude–Krylov) and the added-mass force
    // accelerate it exactly with the water, so it never moves through it and
    // sheds nothing. NACA 0012: area 0.08171 c², centroid at 0.4179 c
    // (the thickness polynomial integrated; the 40-panel skin differs at
    // 1e-3). The residual is that and the panel method's discretisation:
    // 1 % of the current bounds the slip (measured 0.1 %), 0.01 rad the yaw
    // (measured 0.007, against 0.17 for the default vehicle below).
    let span = SimConfig::default().span;
    let (slip, heading) = drift(0.4179, 1000.0 * 0.08171 * span);
    println!("water parcel: slip {slip:.2e} m/s, heading {heading:.2e} rad");
    assert!(
        slip.abs() < 0.004 && heading.abs() < 0.01,
        "{slip} {heading}"
    );
    // The default vehicle carries its mass at 12 % chord, ahead of the
    // centroid: the pressure gradient's resultant acts behind the centre of
    // mass and turns it (like buoyancy on a bottom-heavy hull), so it yaws
    // and lags the water.
    let (slip, heading) = drift(0.12, 10.0);
    println!("default vehicle: slip {slip:.2e} m/s, heading {heading:.2e} rad");
    assert!(slip < -0.04 && heading < -0.1, "{slip} {heading}");
}
