//! Point loads map to generalised forces by virtual work (τ_j = F·∂p/∂q_j +
//! n·∂φ/∂q_j), gravity as point loads equals the closed-form gravity torques, and
//! the model's energy matches the closed-form pendulum energy.

use biofish::body::Vehicle;
use biofish::dynamics::{energy, generalised_force, PointLoad, Workspace};
use biofish::validation::DoublePendulum;
use nalgebra::Vector2;

#[test]
fn gravity_as_point_loads_gives_the_closed_form_gravity_torques() {
    let p = DoublePendulum::default();
    let model = p.model();
    let mut ws = Workspace::new(&model);
    for q in [[0.3f64, -0.5], [1.2, 2.5], [-2.9, 0.4]] {
        // Bar centres from the closed-form geometry: θ1 from the downward vertical.
        let c1 = 0.5 * Vector2::new(q[0].sin(), -q[0].cos());
        let c2 = 2.0 * c1 + 0.5 * Vector2::new((q[0] + q[1]).sin(), -(q[0] + q[1]).cos());
        let w = Vector2::new(0.0, -p.g);
        let loads = [
            PointLoad {
                body: 0,
                point: c1,
                force: w * p.m1,
                moment: 0.0,
            },
            PointLoad {
                body: 1,
                point: c2,
                force: w * p.m2,
                moment: 0.0,
            },
        ];
        let tau = generalised_force(&model, &mut ws, &q, &loads).unwrap();
        let g = p.gravity(&Vector2::from(q));
        // The equations of motion carry +g on the left: the applied force is −g.
        assert!(
            (tau[0] + g.x).abs() < 1e-12 && (tau[1] + g.y).abs() < 1e-12,
            "{tau}"
        );
        let qd = [0.4, -0.9];
        let (k, u) = energy(&model, &mut ws, &q, &qd).unwrap();
        let exact = p.energy(&Vector2::from(q), &Vector2::from(qd));
        assert!((k + u - exact).abs() < 1e-12);
    }
}

#[test]
fn generalised_force_is_the_virtual_work_of_a_load_on_the_floating_vehicle() {
    let v = Vehicle::default();
    let model = v.model();
    let mut ws = Workspace::new(&model);
    let n = v.n_coords();
    let q: Vec<f64> = (0..n).map(|i| 0.3 * ((i as f64) * 1.7).sin()).collect();
    // A force and a moment on link 12, applied at a point 2 cm off its centre line.
    let link = 11;
    let local = Vector2::new(0.01, 0.02);
    let point_of = |q: &[f64]| {
        let p = v.chain.joint_points(q)[link];
        let a = v.chain.link_angles(q)[link];
        let (s, c) = a.sin_cos();
        (
            p + Vector2::new(c * local.x - s * local.y, s * local.x + c * local.y),
            a,
        )
    };
    let (point, _) = point_of(&q);
    let load = PointLoad {
        body: v.link_body(link),
        point,
        force: Vector2::new(1.3, -0.7),
        moment: 0.25,
    };
    let tau = generalised_force(&model, &mut ws, &q, &[load]).unwrap();
    let h = 1e-6;
    for j in 0..n {
        let mut qp = q.clone();
        let mut qm = q.clone();
        qp[j] += h;
        qm[j] -= h;
        let ((pp, ap), (pm, am)) = (point_of(&qp), point_of(&qm));
        let work = load.force.dot(&(pp - pm)) / (2.0 * h) + load.moment * (ap - am) / (2.0 * h);
        // Central differences of smooth trigonometric kinematics: error ~1e-11.
        assert!(
            (tau[j] - work).abs() < 1e-8,
            "coordinate {j}: {} vs {work}",
            tau[j]
        );
    }
    // Joints outboard of the loaded link feel nothing.
    for j in v.link_body(link) + 1..n {
        assert_eq!(tau[j], 0.0);
    }
}
