//! The floating 16-link vehicle: forward and inverse dynamics are mutually
//! inverse at random states, M is symmetric positive definite, and with no
//! external force a vehicle wiggling its spine by Eq. 1 keeps its linear
//! momentum zero, its centre of mass fixed and its angular momentum conserved.

use biofish::body::{vehicle_stage, Vehicle};
use biofish::control::SpineSchedule;
use biofish::dynamics::{
    bias_forces, forward_dynamics, hybrid_dynamics, inverse_dynamics, mass_matrix, momentum,
    Integrator, Workspace,
};
use nalgebra::{DMatrix, DVector};

/// A small deterministic generator (xorshift64*), uniform in [−1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.next()).collect()
    }
}

#[test]
fn forward_and_inverse_dynamics_are_mutually_inverse_at_random_states() {
    let v = Vehicle::default();
    let model = v.model();
    let mut ws = Workspace::new(&model);
    let n = v.n_coords();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..50 {
        let mut q = rng.vec(n, 1.0);
        q[0] *= 5.0;
        q[1] *= 5.0;
        q[2] *= 3.0;
        let qd = rng.vec(n, 2.0);
        let qdd = rng.vec(n, 10.0);
        let f = DVector::from_vec(rng.vec(n, 3.0));
        let tau = inverse_dynamics(&model, &mut ws, &q, &qd, &qdd, Some(&f)).unwrap();
        let back = forward_dynamics(&model, &mut ws, &q, &qd, tau.as_slice(), Some(&f)).unwrap();
        // M spans 5e-7 kg·m² (the trailing-edge link) to 10 kg (the base): cond(M)
        // ≈ 2e7, so the worst-case round-off is eps·cond·|q̈| ≈ 4e-8. Observed errors
        // are 1e-11…3e-10 on |q̈|∞ = 10; the bound asserted is 1e-10 per unit of |q̈|∞.
        let scale = qdd.iter().fold(1.0f64, |a, b| a.max(b.abs()));
        let err = (&back - DVector::from_vec(qdd.clone())).amax();
        assert!(err < 1e-10 * scale, "ABA ∘ RNEA error {err}");
        // CRBA + Cholesky agrees with ABA.
        let m = mass_matrix(&model, &mut ws, &q).unwrap();
        let h = bias_forces(&model, &mut ws, &q, &qd).unwrap();
        let alt = m.clone().cholesky().unwrap().solve(&(&tau + &f - h));
        assert!((alt - &back).amax() < 1e-10 * scale);
        // M symmetric positive definite.
        assert!((&m - m.transpose()).amax() == 0.0);
        let eig = m.symmetric_eigenvalues();
        assert!(eig.min() > 0.0, "λ_min = {}", eig.min());
    }
}

#[test]
fn hybrid_dynamics_agrees_with_forward_dynamics_given_its_torques() {
    // Prescribe q̈ on the spine, solve the rest; feeding the returned torques to
    // forward dynamics must reproduce the whole q̈.
    let v = Vehicle::default();
    let model = v.model();
    let mut ws = Workspace::new(&model);
    let n = v.n_coords();
    let mut rng = Rng(42);
    for _ in 0..20 {
        let q = rng.vec(n, 0.8);
        let qd = rng.vec(n, 1.5);
        let f = DVector::from_vec(rng.vec(n, 2.0));
        let passive = v.passive_torques(&q, &qd);
        let prescribed: Vec<(usize, f64)> =
            v.actuated_coords().map(|i| (i, 5.0 * rng.next())).collect();
        // Same conditioning as above: 1e-10 per unit of the largest acceleration.
        let sol =
            hybrid_dynamics(&model, &mut ws, &q, &qd, &prescribed, &passive, &f, None).unwrap();
        let mut tau = passive.clone();
        for (&(i, a), t) in prescribed.iter().zip(&sol.torques) {
            tau[i] += t;
            assert_eq!(sol.qdd[i], a);
        }
        let qdd = forward_dynamics(&model, &mut ws, &q, &qd, tau.as_slice(), Some(&f)).unwrap();
        let scale = sol.qdd.amax().max(1.0);
        assert!((qdd - &sol.qdd).amax() < 1e-10 * scale);
        // With an extra SPD mass on the free rows, the equation of motion holds
        // with M + M_extra.
        let mut extra = DMatrix::<f64>::zeros(n, n);
        for i in v.tail_coords() {
            extra[(i, i)] = 0.01;
        }
        extra[(0, 0)] = 5.0;
        extra[(1, 1)] = 5.0;
        let sol2 = hybrid_dynamics(
            &model,
            &mut ws,
            &q,
            &qd,
            &prescribed,
            &passive,
            &f,
            Some(&extra),
        )
        .unwrap();
        let m = mass_matrix(&model, &mut ws, &q).unwrap() + &extra;
        let h = bias_forces(&model, &mut ws, &q, &qd).unwrap();
        let mut applied = &passive + &f - h;
        for (&(i, _), t) in prescribed.iter().zip(&sol2.torques) {
            applied[i] += t;
        }
        assert!((m * &sol2.qdd - applied).amax() < 1e-10 * scale.max(sol2.qdd.amax()));
    }
}

/// Integrates the free-floating vehicle in vacuum from rest, spine prescribed by
/// `schedule`, the tail either passive or held straight; returns the largest
/// drift of the centre of mass, |linear momentum| and |angular momentum|.
fn wiggle(
    v: &Vehicle,
    schedule: &SpineSchedule,
    tail_held: bool,
    dt: f64,
    t_end: f64,
    integrator: Integrator,
) -> (f64, f64, f64) {
    let model = v.model();
    let mut ws = Workspace::new(&model);
    let n = v.n_coords();
    let mut q = DVector::zeros(n);
    let mut qd = DVector::zeros(n);
    let c0 = v.centre_of_mass(q.as_slice());
    let zero = DVector::zeros(n);
    let (mut dc, mut dp, mut dl) = (0.0f64, 0.0f64, 0.0f64);
    let steps = (t_end / dt).round() as usize;
    for step in 0..steps {
        let t = step as f64 * dt;
        let (q1, qd1) = integrator
            .step(t, dt, &q, &qd, |s| {
                let (_, _, qdd) = schedule.eval(s.t);
                if tail_held {
                    let mut prescribed: Vec<(usize, f64)> = v.actuated_coords().zip(qdd).collect();
                    prescribed.extend(v.tail_coords().map(|i| (i, 0.0)));
                    let passive = DVector::zeros(n);
                    hybrid_dynamics(
                        &model,
                        &mut ws,
                        s.q.as_slice(),
                        s.qd.as_slice(),
                        &prescribed,
                        &passive,
                        &zero,
                        None,
                    )
                    .map(|sol| sol.qdd)
                } else {
                    vehicle_stage(v, &model, &mut ws, s, &qdd, &zero, None).map(|sol| sol.qdd)
                }
            })
            .unwrap();
        q = q1;
        qd = qd1;
        let c = v.centre_of_mass(q.as_slice());
        let (p, l) = momentum(&model, &mut ws, q.as_slice(), qd.as_slice(), &c).unwrap();
        dc = dc.max((c - c0).norm());
        dp = dp.max(p.norm());
        dl = dl.max(l.abs());
    }
    (dc, dp, dl)
}

fn wiggle_schedule(v: &Vehicle) -> SpineSchedule {
    let mut s = SpineSchedule::straight(&v.chain).unwrap();
    s.command_tail_root(0.0, 0.6, 0.5).unwrap();
    s.command_leading(0.1, -0.3, 0.6).unwrap();
    s.command_tail_root(0.5, -0.6, 0.5).unwrap();
    s.command_leading(0.7, 0.2, 0.5).unwrap();
    s
}

#[test]
fn wiggling_in_vacuum_conserves_momentum_and_keeps_the_centre_of_mass() {
    let v = Vehicle::default();
    let s = wiggle_schedule(&v);
    let (dc, dp, dl) = wiggle(&v, &s, true, 5e-4, 1.2, Integrator::Rk4);
    eprintln!("tail held, RK4 dt 5e-4: |Δc| {dc:.3e} m, |p| {dp:.3e}, |L| {dl:.3e}");
    assert!(dc < 1e-10 && dp < 1e-10 && dl < 1e-10);
}

#[test]
fn passive_tail_in_vacuum_conserves_momentum_at_second_order() {
    // The tail swings on its stiff springs (dry modes up to kHz), handled by the
    // linearly implicit midpoint rule. Linear and angular momentum are not exact
    // invariants of that scheme: their drift must fall as Δt².
    let v = Vehicle::default();
    let s = wiggle_schedule(&v);
    let integ = Integrator::LinearlyImplicitMidpoint;
    let (dc1, dp1, dl1) = wiggle(&v, &s, false, 2e-3, 1.2, integ);
    let (dc2, dp2, dl2) = wiggle(&v, &s, false, 1e-3, 1.2, integ);
    eprintln!("passive tail, Δt 2e-3: |Δc| {dc1:.3e}, |p| {dp1:.3e}, |L| {dl1:.3e}");
    eprintln!("passive tail, Δt 1e-3: |Δc| {dc2:.3e}, |p| {dp2:.3e}, |L| {dl2:.3e}");
    assert!(dc2 < 1e-6 && dp2 < 1e-4, "{dc2} {dp2}");
    for (a, b) in [(dc1, dc2), (dp1, dp2), (dl1, dl2)] {
        let order = (a / b).log2();
        assert!(order > 1.7, "observed order {order}");
    }
}

#[test]
fn soft_passive_tail_in_vacuum_keeps_the_centre_of_mass_with_rk4() {
    // Soft undamped tail springs (0.5 N·m/rad): the dry tail modes stay below
    // ≈ 160 Hz, so RK4 at Δt = 0.125 ms resolves them and its O(Δt⁴) error leaves
    // the invariants at round-off level.
    let v = Vehicle::from_totals(10.0, 0.5, 0.12, 1.0, 0.5, 0.0).unwrap();
    let s = wiggle_schedule(&v);
    let (dc, dp, dl) = wiggle(&v, &s, false, 1.25e-4, 1.2, Integrator::Rk4);
    eprintln!("soft passive tail, RK4 dt 1.25e-4: |Δc| {dc:.3e} m, |p| {dp:.3e}, |L| {dl:.3e}");
    assert!(dc < 1e-10 && dp < 1e-10 && dl < 1e-10);
}
