//! On the 16-link vehicle skin swimming with a travelling wave of link angles,
//! Kelvin's theorem holds to round-off and the added-mass matrix is symmetric
//! positive semi-definite, with equal θ and q1 columns.

use biofish::geometry::{build_skin, LinkChain, SkinParams};
use biofish::hydro::{Flow, FlowParams, FlowSolver};

/// Q and Q̇ of the vehicle gliding at unit speed towards −x (nose first) with a
/// wave θ_i = a(s) sin(ωt − 2π s/λ) of link angles, growing towards the tail.
fn swim(chain: &LinkChain, t: f64) -> (Vec<f64>, Vec<f64>) {
    let (w, lambda) = (4.0, 1.0);
    let s = chain.joint_arc_lengths();
    let n = chain.n_links();
    let mut q = vec![-t, 0.0, 0.0];
    let mut qd = vec![-1.0, 0.0, 0.0];
    let (mut prev, mut prev_d) = (0.0, 0.0);
    for i in 0..n {
        let mid = 0.5 * (s[i] + s[i + 1]);
        let a = 0.05 + 0.25 * mid * mid;
        let phase = w * t - 2.0 * std::f64::consts::PI * mid / lambda;
        let (th, thd) = (a * phase.sin(), a * w * phase.cos());
        q.push(th - prev);
        qd.push(thd - prev_d);
        (prev, prev_d) = (th, thd);
    }
    (q, qd)
}

#[test]
fn kelvin_and_added_mass_on_the_swimming_vehicle() {
    let chain = LinkChain::default_vehicle();
    let params = SkinParams::default();
    let mut flow = Flow::new(FlowParams::default()).unwrap();
    let mut solver = FlowSolver::new();
    let dt = 0.01;
    let mut worst: f64 = 0.0;
    for step in 1..=150 {
        let t = step as f64 * dt;
        let (q, qd) = swim(&chain, t);
        let geom = build_skin(&chain, &q, &params).unwrap();
        let sol = solver.solve(&flow, &geom, &qd, dt).unwrap();
        if step % 50 == 0 {
            let m = &sol.added_mass;
            let scale = m.amax();
            assert_eq!(m, &m.transpose());
            let eig = m.clone().symmetric_eigen().eigenvalues;
            assert!(eig.min() > -1e-9 * scale, "step {step}: {eig}");
            // θ and q1 both rotate the head link, and with it the whole body.
            for k in 0..m.ncols() {
                assert!(
                    (m[(2, k)] - m[(3, k)]).abs() < 1e-6 * scale,
                    "step {step}, column {k}"
                );
            }
            println!(
                "step {step}: added-mass asymmetry before symmetrising {:.1e}",
                sol.added_mass_asymmetry
            );
        }
        solver.advance(&mut flow, &geom, &sol, dt).unwrap();
        let total = flow.bound_circulation() + flow.wake_circulation();
        worst = worst.max(total.abs() / flow.max_shed_circulation());
    }
    println!("max |Γ_b + Γ_w| / max |Γ_shed| = {worst:.2e}");
    assert!(flow.max_shed_circulation() > 1e-4);
    assert!(worst < 1e-12, "{worst}");
}
