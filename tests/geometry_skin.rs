//! The deforming NACA 0012 skin over the link chain is the analytic section when straight, stays watertight, smooth and area-preserving when bent, is mirror- and rigid-motion-equivariant, and its Jacobian is the derivative of the node positions.

use biofish::geometry::{
    build_skin, BodyGeometry, GeometryError, LinkChain, NacaSection, SkinParams, MIN_SKIN_PANELS,
    N_BASE,
};
use nalgebra::Vector2;
use std::f64::consts::PI;

fn chain() -> LinkChain {
    LinkChain::default_vehicle()
}

fn params(panels: usize) -> SkinParams {
    SkinParams {
        panels,
        ..SkinParams::default()
    }
}

fn straight(chain: &LinkChain) -> Vec<f64> {
    vec![0.0; chain.n_coords()]
}

/// Generalised coordinates of a travelling wave of link angles
/// `θ_i = α(s_i) sin(2π (s_i / λ − φ))`, λ = one chord, with the amplitude
/// growing from 0.1 rad at the nose to 0.5 rad at the tail (s_i = link midpoint).
fn travelling_wave(chain: &LinkChain, phase: f64) -> Vec<f64> {
    let s = chain.joint_arc_lengths();
    let total = chain.total_length();
    let mut q = vec![0.0; chain.n_coords()];
    q[0] = 0.3;
    q[1] = -0.2;
    q[2] = 0.05;
    let mut previous = 0.0;
    for i in 0..chain.n_links() {
        let mid = 0.5 * (s[i] + s[i + 1]) / total;
        let theta = (0.1 + 0.4 * mid) * (2.0 * PI * (mid - phase)).sin();
        q[3 + i] = theta - previous;
        previous = theta;
    }
    q
}

/// Distance from `p` to the polyline `curve`.
fn distance_to_polyline(p: Vector2<f64>, curve: &[Vector2<f64>]) -> f64 {
    curve
        .windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let u = ((p - w[0]).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (w[0] + d * u - p).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Turning angle (rad) at every interior node: the angle between the panel
/// arriving at node k and the panel leaving it, for k = 1..N−1.
fn turning_angles(g: &BodyGeometry) -> Vec<f64> {
    g.tangents
        .windows(2)
        .map(|w| w[0].perp(&w[1]).atan2(w[0].dot(&w[1])))
        .collect()
}

/// Whether segments p0→p1 and r0→r1 cross, solving p0 + a(p1−p0) = r0 + b(r1−r0)
/// for a, b ∈ [0, 1] (parallel segments are treated as not crossing).
fn segments_cross(p0: Vector2<f64>, p1: Vector2<f64>, r0: Vector2<f64>, r1: Vector2<f64>) -> bool {
    let (u, v, w) = (p1 - p0, r1 - r0, r0 - p0);
    let det = u.perp(&v);
    if det == 0.0 {
        return false;
    }
    let a = w.perp(&v) / det;
    let b = w.perp(&u) / det;
    (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)
}

/// Winding number of the closed loop `nodes` around `p`.
fn winding_number(nodes: &[Vector2<f64>], p: Vector2<f64>) -> f64 {
    nodes
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0] - p, w[1] - p);
            a.perp(&b).atan2(a.dot(&b))
        })
        .sum::<f64>()
        / (2.0 * PI)
}

/// Checks the watertight properties of a skin: closed loop, no two non-adjacent
/// panels crossing, and every outward normal pointing out of the enclosed region.
fn assert_watertight(g: &BodyGeometry) {
    let n = g.n_panels();
    assert_eq!(g.nodes[0], g.nodes[n], "loop not closed");
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            assert!(
                !segments_cross(g.nodes[i], g.nodes[i + 1], g.nodes[j], g.nodes[j + 1]),
                "panels {i} and {j} cross"
            );
        }
    }
    // A point just inside each panel is enclosed once, one just outside not at all
    // (a clockwise loop has winding number −1 inside).
    for k in 0..n {
        let eps = 1e-3 * g.lengths[k];
        let inside = winding_number(&g.nodes, g.control_points[k] - g.normals[k] * eps);
        let outside = winding_number(&g.nodes, g.control_points[k] + g.normals[k] * eps);
        assert!(
            (inside + 1.0).abs() < 1e-9,
            "panel {k}: inside winding {inside}"
        );
        assert!(outside.abs() < 1e-9, "panel {k}: outside winding {outside}");
    }
}

#[test]
fn straight_chain_nodes_lie_on_the_naca_0012_section() {
    let chain = chain();
    let section = NacaSection::naca0012();
    // The analytic section, densely sampled with x = u² to resolve the nose.
    let upper: Vec<Vector2<f64>> = (0..=20_000)
        .map(|i| {
            let x = (i as f64 / 20_000.0).powi(2);
            Vector2::new(x, section.half_thickness(x))
        })
        .collect();
    for panels in [40, 160] {
        let g = build_skin(&chain, &straight(&chain), &params(panels)).unwrap();
        let worst = g
            .nodes
            .iter()
            .map(|p| distance_to_polyline(Vector2::new(p.x, p.y.abs()), &upper))
            .fold(0.0, f64::max);
        // The skin spline interpolates ≥ 97 stations per side (measured 3.5e-8 c
        // at 40 panels, 1.5e-8 c at 160). The bound 1e-7 c leaves room for the
        // dense reference polyline's own chord error (≈ 1e-8 c at the nose) and
        // is 1e-4 of the nose radius: a misplaced node would exceed it at once.
        println!("{panels} panels: nodes off the section by at most {worst:.2e} c");
        assert!(
            worst < 1e-7,
            "{panels} panels: off the section by {worst:e}"
        );
        // LE at the nose, TE at one chord, and the two sides mirror each other.
        assert_eq!(g.nodes[panels / 2], Vector2::zeros());
        assert!((g.nodes[0] - Vector2::new(1.0, 0.0)).norm() < 1e-15);
        for k in 0..=panels {
            let m = g.nodes[panels - k];
            assert!((g.nodes[k] - Vector2::new(m.x, -m.y)).norm() < 1e-15);
        }
    }
}

/// Area of the closed-TE NACA 0012 (last coefficient −0.1036):
/// `2 · 5t ∫₀¹ y(x) dx = 10 t (0.2969·2/3 − 0.1260/2 − 0.3516/3 + 0.2843/4 − 0.1036/5)`
/// = 0.081706 c². (The often quoted 0.0822 c² is the open-TE section, −0.1015.)
#[test]
fn area_converges_to_the_analytic_naca_0012_area() {
    let t = 0.12;
    let exact =
        10.0 * t * (0.2969 * 2.0 / 3.0 - 0.1260 / 2.0 - 0.3516 / 3.0 + 0.2843 / 4.0 - 0.1036 / 5.0);
    let chain = chain();
    let errors: Vec<f64> = [20, 40, 80, 160, 320]
        .iter()
        .map(|&n| {
            let g = build_skin(&chain, &straight(&chain), &params(n)).unwrap();
            let e = (exact - g.area()) / exact;
            println!(
                "N = {n:4}: area = {:.7} c², relative error {e:.3e}",
                g.area()
            );
            e
        })
        .collect();
    // An inscribed polygon always has less area, and the deficit falls like N⁻²
    // (each doubling divides it by ≈ 4; ≥ 3 allows for the stations' own error).
    for w in errors.windows(2) {
        assert!(w[0] > 0.0 && w[1] > 0.0);
        assert!(w[0] / w[1] > 3.0, "convergence ratio {}", w[0] / w[1]);
    }
    assert!(errors[1] < 5e-3, "40 panels: {}", errors[1]);
    assert!(errors[4] < 1e-4, "320 panels: {}", errors[4]);
}

#[test]
fn travelling_wave_keeps_the_skin_watertight_smooth_and_its_area() {
    let chain = chain();
    let p = params(40);
    let rest = build_skin(&chain, &straight(&chain), &p).unwrap();
    let rest_turn = turning_angles(&rest)
        .iter()
        .map(|a| a.abs())
        .fold(0.0, f64::max);
    let mut worst_area: f64 = 0.0;
    let mut worst_turn: f64 = 0.0;
    for step in 0..16 {
        let q = travelling_wave(&chain, step as f64 / 16.0);
        let g = build_skin(&chain, &q, &p).unwrap();
        assert_watertight(&g);
        worst_area = worst_area.max((g.area() / rest.area() - 1.0).abs());
        // Away from the TE corner (nodes 1 and N−1 excluded), the bent skin turns
        // at most 10 % more per node than the straight one does at its nose.
        let turns = turning_angles(&g);
        let inner = &turns[1..turns.len() - 1];
        let worst = inner.iter().map(|a| a.abs()).fold(0.0, f64::max);
        worst_turn = worst_turn.max(worst);
        assert!(
            worst < 1.1 * rest_turn,
            "phase {step}: turning {worst} vs {rest_turn}"
        );
    }
    // By the tube formula the enclosed area is ∫ 2 y_t |c′| ds whatever the
    // bending; it changes only through the camber spline's stretch between
    // joints (|c′| − 1 = O(q²)) and the panelling, measured < 0.5 %.
    println!("largest relative area change over the wave: {worst_area:.3e}");
    println!("largest turning angle: {worst_turn:.4} rad bent, {rest_turn:.4} rad straight");
    assert!(worst_area < 5e-3, "{worst_area}");
}

/// A kink (a corner at a joint) keeps a finite turning angle however fine the
/// panelling; a smooth skin's turning angle halves when the panels are halved.
/// The nose (within 0.05 c) and the TE corner (within 0.02 c) are left out so
/// that the body and tail, where the joints are, set the maximum.
#[test]
fn bent_skin_has_no_kinks_at_the_joints() {
    let chain = chain();
    let q = travelling_wave(&chain, 0.3);
    let max_turn = |n: usize| {
        let g = build_skin(&chain, &q, &params(n)).unwrap();
        let nose = Vector2::new(q[0], q[1]);
        let te = g.nodes[0];
        turning_angles(&g)
            .iter()
            .enumerate()
            .filter(|(i, _)| {
                let p = g.nodes[i + 1];
                (p - nose).norm() > 0.05 && (p - te).norm() > 0.02
            })
            .map(|(_, a)| a.abs())
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (max_turn(200), max_turn(400));
    println!("max turning angle on body and tail: {coarse:.4e} (N=200), {fine:.4e} (N=400)");
    assert!(fine / coarse < 0.6, "ratio {}", fine / coarse);
}

#[test]
fn mirrored_coordinates_give_the_mirrored_skin_exactly() {
    let chain = chain();
    let p = params(40);
    let q = travelling_wave(&chain, 0.37);
    let mut qm = q.clone();
    for (j, v) in qm.iter_mut().enumerate() {
        if j != 0 {
            *v = -*v;
        }
    }
    let g = build_skin(&chain, &q, &p).unwrap();
    let gm = build_skin(&chain, &qm, &p).unwrap();
    let n = g.n_panels();
    // Reflection swaps the sides: node k of the mirror is node N−k reflected.
    for k in 0..=n {
        let r = g.nodes[n - k];
        assert_eq!(gm.nodes[k], Vector2::new(r.x, -r.y), "node {k}");
        // Node velocities mirror too (what a symmetric motion's zero lift needs):
        // ∂/∂x0 reflects, ∂/∂y0 and every angle column reflect with a sign.
        for (j, (a, b)) in gm.node_jacobian[k]
            .iter()
            .zip(&g.node_jacobian[n - k])
            .enumerate()
        {
            let expected = if j == 0 {
                Vector2::new(b.x, -b.y)
            } else {
                Vector2::new(-b.x, b.y)
            };
            assert_eq!(*a, expected, "node {k}, column {j}");
        }
    }
    for k in 0..n {
        assert_eq!(gm.link_of_panel[k], g.link_of_panel[n - 1 - k]);
    }
}

#[test]
fn base_coordinates_move_the_skin_rigidly() {
    let chain = chain();
    let p = params(40);
    let q = travelling_wave(&chain, 0.1);
    let g = build_skin(&chain, &q, &p).unwrap();
    let (dx, dy, dth) = (1.7, -0.4, 0.9);
    let mut q2 = q.clone();
    q2[0] += dx;
    q2[1] += dy;
    q2[2] += dth;
    let g2 = build_skin(&chain, &q2, &p).unwrap();
    let nose = Vector2::new(q[0], q[1]);
    let (c, s) = (dth.cos(), dth.sin());
    for (a, b) in g.nodes.iter().zip(&g2.nodes) {
        let r = a - nose;
        let expected =
            nose + Vector2::new(dx, dy) + Vector2::new(c * r.x - s * r.y, s * r.x + c * r.y);
        // Round-off of O(100) floating-point operations on O(1) numbers.
        assert!((b - expected).norm() < 1e-13, "{}", (b - expected).norm());
    }
    assert_eq!(g.link_of_panel, g2.link_of_panel);
}

/// The nodes with `Q[j]` moved by `dq`.
fn nodes_with(
    chain: &LinkChain,
    q: &[f64],
    p: &SkinParams,
    j: usize,
    dq: f64,
) -> Vec<Vector2<f64>> {
    let mut qq = q.to_vec();
    qq[j] += dq;
    build_skin(chain, &qq, p).unwrap().nodes
}

#[test]
fn jacobian_matches_finite_differences_of_the_nodes() {
    let chain = chain();
    let p = params(40);
    let q = travelling_wave(&chain, 0.6);
    let g = build_skin(&chain, &q, &p).unwrap();
    // A 4th-order stencil at h = 1e-4: truncation ≈ h⁴|p⁽⁵⁾|/30 ≈ 1e-17,
    // round-off ≈ (18/12) ε |p| / h ≈ 3e-12 per component (measured 7e-12).
    // The Jacobian is analytic, so the stencil's round-off is the whole
    // difference; the 3e-11 bound fails for the central difference at
    // h = 1e-5 that the joint columns once were (4.2e-11).
    let h = 1e-4;
    let nodes_at = |j: usize, dq: f64| nodes_with(&chain, &q, &p, j, dq);
    let mut worst: f64 = 0.0;
    for j in 0..chain.n_coords() {
        let (p2, p1, m1, m2) = (
            nodes_at(j, 2.0 * h),
            nodes_at(j, h),
            nodes_at(j, -h),
            nodes_at(j, -2.0 * h),
        );
        for k in 0..=g.n_panels() {
            let fd = (-p2[k] + p1[k] * 8.0 - m1[k] * 8.0 + m2[k]) / (12.0 * h);
            worst = worst.max((g.node_jacobian[k][j] - fd).norm());
        }
    }
    println!("largest Jacobian error: {worst:.3e}");
    assert!(worst < 3e-11, "{worst}");
    // The control-point Jacobian is the mean of its nodes'.
    let qdot: Vec<f64> = (0..chain.n_coords())
        .map(|j| 0.1 * j as f64 - 0.5)
        .collect();
    let v = g.control_point_velocity(7, &qdot);
    let va: Vector2<f64> = (0..qdot.len())
        .map(|j| (g.node_jacobian[7][j] + g.node_jacobian[8][j]) * (0.5 * qdot[j]))
        .sum();
    assert!((v - va).norm() < 1e-14);
}

/// The joint columns are the exact derivative of the shape: the error of a
/// central difference against them falls as h² (truncation h²|p‴|/6, four
/// times smaller per halving) down to its round-off. A Jacobian off by δ
/// would leave a floor of δ instead; an approximation of order h² at a fixed
/// step (the old central difference) a floor of its own truncation.
#[test]
fn joint_columns_are_the_exact_derivative_of_the_shape() {
    let chain = chain();
    let p = params(40);
    let q = travelling_wave(&chain, 0.23);
    let g = build_skin(&chain, &q, &p).unwrap();
    let error = |h: f64| -> f64 {
        let mut worst: f64 = 0.0;
        for j in N_BASE + 1..chain.n_coords() {
            let (plus, minus) = (
                nodes_with(&chain, &q, &p, j, h),
                nodes_with(&chain, &q, &p, j, -h),
            );
            for k in 0..=g.n_panels() {
                let fd = (plus[k] - minus[k]) / (2.0 * h);
                worst = worst.max((g.node_jacobian[k][j] - fd).norm());
            }
        }
        worst
    };
    let errors: Vec<f64> = [8e-3, 4e-3, 2e-3, 1e-3].into_iter().map(error).collect();
    println!("central difference against the joint columns, h = 8, 4, 2, 1 mrad: {errors:?}");
    // Pure h² truncation gives 4; the h⁴ term shifts it by a few per cent at
    // these steps, round-off (≈ ε/h ≈ 2e-13) by far less.
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.9..4.1).contains(&ratio), "{errors:?}");
    }
    // And at h = 1e-5 the two agree to the difference's own error budget.
    assert!(error(1e-5) < 1e-10);
}

/// Node k is the same surface point from step to step: its displacement over a
/// time step of a travelling wave is the Jacobian times Q̇ to second order in dt.
#[test]
fn nodes_follow_the_motion_given_by_the_jacobian() {
    let chain = chain();
    let p = params(40);
    // Wave of period 1 s sampled at t = 0.3 s; Q̇ by a central difference with
    // dt_q = 1e-6 s (error ~1e-12).
    let q_at = |t: f64| travelling_wave(&chain, t);
    let dt_q = 1e-6;
    let qdot: Vec<f64> = q_at(0.3 + dt_q)
        .iter()
        .zip(q_at(0.3 - dt_q))
        .map(|(a, b)| (a - b) / (2.0 * dt_q))
        .collect();
    let g = build_skin(&chain, &q_at(0.3), &p).unwrap();
    let mut errors = Vec::new();
    for dt in [4e-3, 2e-3, 1e-3] {
        let plus = build_skin(&chain, &q_at(0.3 + dt), &p).unwrap();
        let minus = build_skin(&chain, &q_at(0.3 - dt), &p).unwrap();
        let worst = (0..=g.n_panels())
            .map(|k| {
                let v: Vector2<f64> = g.node_jacobian[k]
                    .iter()
                    .zip(&qdot)
                    .map(|(j, qd)| j * *qd)
                    .sum();
                ((plus.nodes[k] - minus.nodes[k]) / (2.0 * dt) - v).norm()
            })
            .fold(0.0, f64::max);
        errors.push(worst);
    }
    println!(
        "node velocity error for dt = 4, 2, 1 ms: {:.3e} {:.3e} {:.3e} m/s",
        errors[0], errors[1], errors[2]
    );
    // A smooth path: the central-difference error falls as dt² (÷4 per halving;
    // > 3 allows for the sub-leading terms). A node jumping between surface
    // points would leave an O(1/dt) error instead.
    for w in errors.windows(2) {
        assert!(w[0] / w[1] > 3.0, "{errors:?}");
    }
    assert!(errors[2] < 1e-3, "{errors:?}");
}

#[test]
fn panels_are_carried_by_the_links_under_them() {
    let chain = chain();
    let g = build_skin(&chain, &travelling_wave(&chain, 0.2), &params(40)).unwrap();
    let n = g.n_panels();
    assert_eq!(g.link_of_panel.len(), n);
    // Nose panels on the head link, TE panels on the last link; link index
    // falls monotonically along the lower side (TE → LE) and rises along the upper.
    assert_eq!(g.link_of_panel[n / 2 - 1], 0);
    assert_eq!(g.link_of_panel[n / 2], 0);
    assert_eq!(g.link_of_panel[0], 15);
    assert_eq!(g.link_of_panel[n - 1], 15);
    for k in 0..n / 2 - 1 {
        assert!(g.link_of_panel[k] >= g.link_of_panel[k + 1]);
        assert!(g.link_of_panel[n - 1 - k] >= g.link_of_panel[n - 2 - k]);
    }
}

#[test]
fn sharp_bend_at_a_tail_joint_is_a_self_intersection_error() {
    let chain = chain();
    let mut q = straight(&chain);
    q[3 + 8] = 1.6; // joint 9, in the tail: links of 0.04 c
    let Err(e) = build_skin(&chain, &q, &params(40)) else {
        panic!("a 1.6 rad tail joint was accepted");
    };
    assert!(matches!(e, GeometryError::SelfIntersection { .. }), "{e}");
    assert!(
        e.to_string().contains("`q`") && e.to_string().contains("folds"),
        "{e}"
    );
}

#[test]
fn coiled_chain_touching_itself_is_a_self_intersection_error() {
    // 0.6 rad per joint coils 9.6 rad over the chain: the tail sweeps back
    // across the body while no joint is bent enough to fold the skin.
    let chain = chain();
    let mut q = straight(&chain);
    for qi in &mut q[3..] {
        *qi = 0.6;
    }
    let Err(e) = build_skin(&chain, &q, &params(40)) else {
        panic!("a coiled chain was accepted");
    };
    assert!(matches!(e, GeometryError::SelfIntersection { .. }), "{e}");
    assert!(e.to_string().contains("panels"), "{e}");
}

#[test]
fn bad_inputs_give_errors_naming_the_parameter() {
    let chain = chain();
    let q = straight(&chain);
    for panels in [0, MIN_SKIN_PANELS - 2, 41, 100_001] {
        let e = build_skin(&chain, &q, &params(panels)).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("panels") && text.contains("even"), "{text}");
    }
    let e = build_skin(&chain, &q[..10], &params(40)).unwrap_err();
    assert!(
        e.to_string().contains("`q`") && e.to_string().contains("19"),
        "{e}"
    );
    let mut bad = q.clone();
    bad[7] = f64::NAN;
    let e = build_skin(&chain, &bad, &params(40)).unwrap_err();
    assert!(e.to_string().contains("Q[7]"), "{e}");
    let p = SkinParams {
        section: NacaSection { thickness: -0.1 },
        panels: 40,
    };
    assert!(build_skin(&chain, &q, &p)
        .unwrap_err()
        .to_string()
        .contains("thickness"));
}

/// A skin says it was checked for crossings, so the flow solver does not
/// test it again; the mark follows the nodes: folding a checked skin's
/// nodes afterwards voids it, and the solver then finds the crossing with
/// its own error naming the problem.
#[test]
fn a_checked_skin_is_trusted_only_while_its_nodes_are_unchanged() {
    use biofish::hydro::{Flow, FlowParams, FlowSolver};
    let chain = chain();
    let q = travelling_wave(&chain, 0.3);
    let g = build_skin(&chain, &q, &params(40)).unwrap();
    assert!(g.checked_simple());
    assert!(g.clone().checked_simple());
    let flow = Flow::new(FlowParams::default()).unwrap();
    let mut solver = FlowSolver::new();
    let mut qd = vec![0.0; chain.n_coords()];
    qd[0] = 0.5;
    solver.solve(&flow, &g, &qd, 0.0025).unwrap();

    // The same nodes through `from_nodes` carry no mark.
    let plain = BodyGeometry::from_nodes(g.nodes.clone(), g.node_jacobian.clone(), vec![]).unwrap();
    assert!(!plain.checked_simple());

    // Two upper-surface nodes pulled through the lower surface.
    let mut folded = g.clone();
    let n = folded.n_panels();
    let lower_y = folded.nodes[n / 4].y;
    for k in [3 * n / 4, 3 * n / 4 + 1] {
        folded.nodes[k].y = lower_y - 0.05;
    }
    assert!(!folded.checked_simple());
    let e = solver
        .solve(&flow, &folded, &qd, 0.0025)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`geom`") && e.contains("intersect"), "{e}");
}
