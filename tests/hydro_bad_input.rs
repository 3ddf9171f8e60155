//! Bad input to the flow solver gives a clear error naming the parameter and
//! its limit, never a panic.

use biofish::geometry::{BodyGeometry, NacaSection, RigidShape};
use biofish::hydro::{Flow, FlowParams, FlowSolver, MIN_PANELS};
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};
use nalgebra::Vector2;

fn foil() -> BodyGeometry {
    RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.25)
        .unwrap()
        .geometry(&[0.0, 0.0, 0.0])
        .unwrap()
}

fn message<T, E: std::fmt::Display>(r: Result<T, E>) -> String {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_time_steps_and_velocities_name_the_parameter() {
    let flow = Flow::new(FlowParams::default()).unwrap();
    let mut s = FlowSolver::new();
    let g = foil();
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let m = message(s.solve(&flow, &g, &[-1.0, 0.0, 0.0], dt));
        assert!(m.contains("`dt`") && m.contains("> 0"), "{m}");
    }
    let m = message(s.solve(&flow, &g, &[-1.0, 0.0], 0.01));
    assert!(m.contains("`qdot`") && m.contains("(3)"), "{m}");
    let m = message(s.solve(&flow, &g, &[-1.0, f64::NAN, 0.0], 0.01));
    assert!(m.contains("`qdot[1]`") && m.contains("finite"), "{m}");
}

#[test]
fn bad_flow_parameters_name_the_field() {
    for (p, name) in [
        (
            FlowParams {
                density: 0.0,
                ..FlowParams::default()
            },
            "`density`",
        ),
        (
            FlowParams {
                core_radius: f64::NAN,
                ..FlowParams::default()
            },
            "`core_radius`",
        ),
        (
            FlowParams {
                shed_fraction: 1.5,
                ..FlowParams::default()
            },
            "`shed_fraction`",
        ),
    ] {
        let m = message(Flow::new(p));
        assert!(m.contains(name), "{m}");
    }
    let e =
        serde_json::from_str::<FlowParams>(r#"{"density": 1.0, "viscosity": 2.0}"#).unwrap_err();
    assert!(e.to_string().contains("viscosity"));
}

#[test]
fn too_few_panels_and_a_self_intersecting_body_are_rejected() {
    let flow = Flow::new(FlowParams::default()).unwrap();
    let mut s = FlowSolver::new();
    // A square: 4 panels, below the documented minimum.
    let nodes = vec![
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, -1.0),
        Vector2::new(-1.0, 0.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(1.0, 0.0),
    ];
    let jac = vec![vec![Vector2::x()]; 5];
    let g = BodyGeometry::from_nodes(nodes, jac, vec![]).unwrap();
    let m = message(s.solve(&flow, &g, &[1.0], 0.01));
    assert!(
        m.contains("`panels`") && m.contains(&MIN_PANELS.to_string()),
        "{m}"
    );

    // A foil whose upper surface is folded through the lower one.
    let mut g = foil();
    let mut nodes = g.nodes.clone();
    nodes[30].y = -0.2;
    nodes[31].y = -0.2;
    g = BodyGeometry::from_nodes(nodes, g.node_jacobian.clone(), vec![]).unwrap();
    let m = message(s.solve(&flow, &g, &[-1.0, 0.0, 0.0], 0.01));
    assert!(m.contains("`geom`") && m.contains("intersect"), "{m}");

    let m = message(RigidShape::naca(NacaSection::naca0012(), 1.0, 4, 0.25));
    assert!(m.contains("`panels`") && m.contains("at least 8"), "{m}");
}

#[test]
fn committing_a_mismatched_solution_is_an_error_and_leaves_the_flow_alone() {
    let mut flow = Flow::new(FlowParams::default()).unwrap();
    let mut s = FlowSolver::new();
    let g = foil();
    let sol = s.solve(&flow, &g, &[-1.0, 0.0, 0.0], 0.01).unwrap();
    let before = flow.clone();
    let m = message(s.advance(&mut flow, &g, &sol, 0.02));
    assert!(m.contains("`dt`"), "{m}");
    let steady = s
        .solve_steady(&FlowParams::default(), &g, &[-1.0, 0.0, 0.0])
        .unwrap();
    let m = message(s.advance(&mut flow, &g, &steady, 0.01));
    assert!(m.contains("`sol`"), "{m}");
    assert_eq!(flow, before);
}

#[test]
fn bad_airfoil_cases_name_the_parameter() {
    for (case, name) in [
        (
            AirfoilCase {
                foil: RigidFoil {
                    dt: 0.0,
                    ..RigidFoil::default()
                },
                ..AirfoilCase::default()
            },
            "`dt`",
        ),
        (
            AirfoilCase {
                foil: RigidFoil {
                    speed: f64::NAN,
                    ..RigidFoil::default()
                },
                ..AirfoilCase::default()
            },
            "`speed`",
        ),
        (
            AirfoilCase {
                foil: RigidFoil {
                    panels: 5,
                    ..RigidFoil::default()
                },
                ..AirfoilCase::default()
            },
            "`panels`",
        ),
        (
            AirfoilCase {
                motion: AirfoilMotion::Plunge,
                foil: RigidFoil {
                    reduced_frequency: 0.0,
                    ..RigidFoil::default()
                },
                ..AirfoilCase::default()
            },
            "`reduced_frequency`",
        ),
    ] {
        let m = message(case.run(|_, _| {}));
        assert!(m.contains(name), "{m}");
    }
}
