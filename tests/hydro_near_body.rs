//! The near-body rule (`hydro::near_body`): a wake vortex that the convection
//! step puts inside the body is mirrored back out, a chain panel of the wake
//! that crosses the body has its potential's jump removed, and a run in which
//! neither happens is bit for bit the run of the strict mode.
//!
//! The scene: a NACA 0012 of unit chord (40 panels) flies at unit speed along
//! −x (Δt = 0.01 s, ρ = 1000 kg/m³, core radius δ = 0.02 m) at zero incidence
//! through a vortex pair: Γ = 0.05 m²/s placed 0.35 chord ahead of the leading
//! edge, −Γ fifty chords below it, so the total circulation is zero and the
//! symmetric foil alone would feel no side force. The doublet chain from the
//! wake to Γ and on to −Γ runs straight down through the foil's path.

mod common;

use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use biofish::geometry::BodyGeometry;
use biofish::hydro::near_body::CLEARANCE;
use biofish::hydro::{
    Flow, FlowParams, FlowSolver, HydroError, NearBody, NearBodyEvent, NearBodyStage, PointVortex,
};
use common::{plunge_pitch_bend, DeformingFoil};
use nalgebra::Vector2;

const DT: f64 = 0.01;
const GAMMA: f64 = 0.05;
const RHO: f64 = 1000.0;

struct Run {
    flow: Flow,
    /// The side and drag force of each step's solution, N/m.
    force: Vec<Vector2<f64>>,
    /// max |Γ_b + Γ_w| over the committed steps.
    kelvin: f64,
    /// Each committed step's moved vortices, with the distance of the new
    /// position from the surface and whether it is outside the body.
    moved: Vec<(NearBodyEvent, f64, bool)>,
    error: Option<(usize, HydroError)>,
}

/// The foil flying through the pair with Γ at `at`, for `steps` steps.
fn fly(mode: NearBody, at: Vector2<f64>, steps: usize) -> Run {
    let foil = DeformingFoil::new(0.12, 40);
    let params = FlowParams {
        near_body: mode,
        density: RHO,
        ..FlowParams::default()
    };
    let pair = vec![
        PointVortex {
            position: at - Vector2::new(0.0, 50.0),
            gamma: -GAMMA,
        },
        PointVortex {
            position: at,
            gamma: GAMMA,
        },
    ];
    let mut flow = Flow::with_wake(params, pair).unwrap();
    let mut solver = FlowSolver::new();
    let mut run = Run {
        flow: flow.clone(),
        force: vec![],
        kelvin: 0.0,
        moved: vec![],
        error: None,
    };
    for step in 1..=steps {
        let t = step as f64 * DT;
        let geom = foil.geometry(&[-t, 0.0, 0.0, 0.0, 0.0]);
        let qd = [-1.0, 0.0, 0.0, 0.0, 0.0];
        let sol = solver.solve(&flow, &geom, &qd, DT).unwrap();
        run.force
            .push(Vector2::new(sol.load_rest[0], sol.load_rest[1]));
        let before = flow.near_body_events().len();
        if let Err(e) = solver.advance(&mut flow, &geom, &sol, DT) {
            run.error = Some((step, e));
            break;
        }
        for e in &flow.near_body_events()[before..] {
            if e.stage == NearBodyStage::Corrected {
                run.moved
                    .push((*e, distance(&geom, &e.to), !inside(&geom, &e.to)));
            }
        }
        let total = flow.bound_circulation() + flow.wake_circulation();
        run.kelvin = run.kelvin.max(total.abs());
    }
    run.flow = flow;
    run
}

/// Distance of `p` from the body's outline.
fn distance(geom: &BodyGeometry, p: &Vector2<f64>) -> f64 {
    geom.nodes
        .windows(2)
        .map(|w| {
            let ab = w[1] - w[0];
            let s = ((p - w[0]).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            (p - (w[0] + s * ab)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether `p` lies inside the body (winding of the outline about it).
fn inside(geom: &BodyGeometry, p: &Vector2<f64>) -> bool {
    let winding: f64 = geom
        .nodes
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0] - p, w[1] - p);
            a.perp(&b).atan2(a.dot(&b))
        })
        .sum();
    winding.abs() > std::f64::consts::PI
}

/// |F_n − ½(F_{n−1} + F_{n+1})| for the step n (1-based): the force's
/// roughness at that step.
fn roughness(force: &[Vector2<f64>], n: usize) -> f64 {
    let i = n - 1;
    (force[i] - 0.5 * (force[i - 1] + force[i + 1])).norm()
}

fn count(flow: &Flow, stage: NearBodyStage) -> usize {
    flow.near_body_events()
        .iter()
        .filter(|e| e.stage == stage)
        .count()
}

/// Γ placed 1 cm below the chord line: the foil's lower surface overtakes
/// it at the 7 % chord at step 46 (0.3 mm deep after the predictor, 0.2 mm
/// after the corrector).
const INTO_THE_FOIL: Vector2<f64> = Vector2::new(-0.6, -0.01);

#[test]
fn a_vortex_driven_into_the_foil_is_mirrored_out_and_kelvin_holds_through_the_event() {
    let run = fly(NearBody::Reflect, INTO_THE_FOIL, 200);
    assert!(run.error.is_none(), "{:?}", run.error);
    let delta = run.flow.params().core_radius;
    println!(
        "max |Γ_b + Γ_w| = {:.1e}; {} corrected, {} predicted positions moved",
        run.kelvin,
        run.moved.len(),
        count(&run.flow, NearBodyStage::Predicted)
    );
    // Kelvin: the rule moves no circulation, so the total stays zero to
    // round-off of the 0.05 m²/s in the wake.
    assert!(run.kelvin <= 1e-14 * GAMMA * 100.0, "{}", run.kelvin);
    assert!(!run.moved.is_empty(), "the vortex must enter the foil");
    for (e, d, outside) in &run.moved {
        let (lo, hi) = (
            e.depth.max(CLEARANCE * delta),
            4.0 * e.depth.max(CLEARANCE * delta),
        );
        println!(
            "step {}: vortex {} {:.2} mm deep put {:.2} mm outside ({:.2} mm moved)",
            e.step,
            e.index,
            1e3 * e.depth,
            1e3 * d,
            1e3 * (e.to - e.from).norm()
        );
        assert!(*outside, "{e:?}");
        // Mirrored across the nearest panel, at least CLEARANCE·δ out; the
        // fallback doubles the distance at most twice. The nearest panel of
        // the new position may be another one, so the distance is at most
        // that along the normal.
        assert!(*d <= hi * (1.0 + 1e-9), "{d} > {hi}");
        assert!(*d >= 0.5 * lo, "{d} < {lo} / 2");
    }
    // The force in the event's step and the next: no rougher than in the
    // steps before, when the vortex approached the surface (the strict mode
    // computes those steps identically), and within the range of the forces
    // of that approach. The event moved Γ by d ≈ 5 mm: a change of the fluid
    // impulse of ρΓd = 0.26 N·s/m, 26 N/m spread over one step.
    let n = run.moved[0].0.step as usize;
    let approach = (n - 10)..n;
    let rough = approach
        .clone()
        .map(|k| roughness(&run.force, k))
        .fold(0.0, f64::max);
    let peak = approach
        .map(|k| run.force[k - 1].norm())
        .fold(0.0, f64::max);
    let impulse = RHO * GAMMA * (run.moved[0].0.to - run.moved[0].0.from).norm();
    println!(
        "event at step {n}: |F| {:.1}, {:.1} N/m (approach up to {peak:.1}); roughness {:.1}, {:.1} \
         N/m (approach up to {rough:.1}); ρΓd/Δt = {:.1} N/m",
        run.force[n - 1].norm(),
        run.force[n].norm(),
        roughness(&run.force, n),
        roughness(&run.force, n + 1),
        impulse / DT
    );
    for k in [n, n + 1] {
        assert!(run.force[k - 1].norm() <= peak, "step {k}");
        assert!(roughness(&run.force, k) <= rough, "step {k}");
    }
}

#[test]
fn the_strict_mode_stops_with_vortex_inside_body_naming_the_vortex() {
    let strict = fly(NearBody::Error, INTO_THE_FOIL, 200);
    let reflect = fly(NearBody::Reflect, INTO_THE_FOIL, 200);
    let first = reflect.flow.near_body_events()[0];
    match &strict.error {
        Some((step, HydroError::VortexInsideBody { index, x, y })) => {
            println!("step {step}: vortex {index} at ({x}, {y})");
            assert_eq!(*step as u64, first.step);
            // Vortex 1 is Γ (index 0 is its partner far below).
            assert_eq!(*index, 1);
        }
        other => panic!("{other:?}"),
    }
    let message = strict.error.unwrap().1.to_string();
    assert!(message.contains("wake vortex 1 "), "{message}");
    // Before the event's step both modes compute the same forces, bit for
    // bit (in that step the solve already sees the predicted position moved).
    let n = first.step as usize;
    assert_eq!(first.stage, NearBodyStage::Predicted);
    assert_eq!(strict.force.len(), n);
    for (a, b) in strict.force[..n - 1].iter().zip(&reflect.force) {
        assert_eq!(
            (a.x.to_bits(), a.y.to_bits()),
            (b.x.to_bits(), b.y.to_bits())
        );
    }
}

#[test]
fn a_chain_panel_through_the_foil_leaves_the_force_smooth() {
    // Γ 0.1 chord above the chord line passes over the foil; the chain panel
    // from it down to −Γ crosses the foil from the leading edge's arrival to
    // the trailing edge's departure.
    let at = Vector2::new(-0.6, 0.1);
    let reflect = fly(NearBody::Reflect, at, 150);
    let strict = fly(NearBody::Error, at, 150);
    assert!(reflect.error.is_none() && strict.error.is_none());
    let crossings = count(&reflect.flow, NearBodyStage::Crossing);
    assert!(crossings > 50, "{crossings}");
    assert_eq!(reflect.moved.len(), 0);
    // After the impulsive start (steps 1–3), the largest roughness of the force.
    let worst = |r: &Run| (4..149).map(|k| roughness(&r.force, k)).fold(0.0, f64::max);
    let peak = |r: &Run| r.force[3..].iter().fold(0.0f64, |m, f| m.max(f.norm()));
    println!(
        "{crossings} crossings; force roughness {:.3} N/m with the rule, {:.1} N/m without; \
         peak |F| {:.1} / {:.1} N/m",
        worst(&reflect),
        worst(&strict),
        peak(&reflect),
        peak(&strict)
    );
    // Without the rule the chain's jump of Γ enters the surface potential
    // where it crosses, and dφ/dt sees ρΓ/Δt = 5 kPa as the crossing moves
    // along the foil: the force jumps by hundreds of N/m. With it the force
    // of the passing vortex (Γ U ρ = 50 N/m scale) is smooth to 1 N/m.
    assert!(worst(&strict) > 100.0);
    assert!(worst(&reflect) < 1.0);
    assert!(peak(&reflect) < 0.2 * peak(&strict));
    assert!(reflect.kelvin <= 1e-14);
}

#[test]
fn a_run_without_an_event_is_bitwise_the_run_of_the_strict_mode() {
    let foil = DeformingFoil::new(0.12, 40);
    let flows = [NearBody::Reflect, NearBody::Error].map(|mode| {
        let params = FlowParams {
            near_body: mode,
            ..FlowParams::default()
        };
        let mut flow = Flow::new(params).unwrap();
        let mut solver = FlowSolver::new();
        let mut potentials = vec![];
        for step in 1..=300 {
            let (q, qd, _) = plunge_pitch_bend(step as f64 * 0.02);
            let geom = foil.geometry(&q);
            let sol = solver.solve(&flow, &geom, &qd, 0.02).unwrap();
            potentials.extend(sol.potential.iter().map(|p| p.to_bits()));
            solver.advance(&mut flow, &geom, &sol, 0.02).unwrap();
        }
        (flow, potentials)
    });
    let [(reflect, pr), (strict, ps)] = flows;
    assert!(reflect.near_body_events().is_empty());
    assert_eq!(pr, ps);
    let bits = |f: &Flow| -> Vec<u64> {
        f.vortices()
            .iter()
            .flat_map(|v| [v.position.x, v.position.y, v.gamma])
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&reflect), bits(&strict));
    // And the saved state of a run without events has no trace of the rule.
    let json = serde_json::to_string(&reflect).unwrap();
    assert!(!json.contains("near_body\":["), "{}", &json[..200]);
}

#[test]
fn a_vehicle_turn_without_an_event_is_bitwise_the_strict_run() {
    let outputs = [NearBody::Reflect, NearBody::Error].map(|near_body| {
        let mut sim = Simulation::new(SimConfig {
            near_body,
            ..SimConfig::default()
        })
        .unwrap();
        sim.command(SpineCommand::TailRoot {
            angle: 0.5,
            ramp_time: 0.5,
        })
        .unwrap();
        for _ in 0..400 {
            sim.step().unwrap();
        }
        let events = sim.flow().unwrap().near_body_events().len();
        (format!("{:?}", sim.outputs()), events)
    });
    assert_eq!(outputs[0].1, 0);
    assert_eq!(outputs[0].0, outputs[1].0);
}

#[test]
fn the_setting_reads_from_a_config_file_and_a_bad_value_is_named() {
    let config: SimConfig = toml::from_str("near_body = \"error\"").unwrap();
    assert_eq!(config.near_body, NearBody::Error);
    assert_eq!(SimConfig::default().near_body, NearBody::Reflect);
    let e = toml::from_str::<SimConfig>("near_body = \"bounce\"")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bounce") && e.contains("reflect"), "{e}");
}
