//! Spine shape kinematics follow the seed's Eq. 1 with exact time derivatives,
//! the C-start passes +θmax, −θmax, +θmax/2, 0 at the quarters of ΔTa, and
//! commands beyond ±60° (navigation) or ±80° (fast start) are errors.

use biofish::body::BodyError;
use biofish::control::{fifth_order_ramp, SpineSchedule, SpineShape};
use biofish::geometry::LinkChain;

fn schedule() -> SpineSchedule {
    SpineSchedule::straight(&LinkChain::default_vehicle()).unwrap()
}

#[test]
fn link_angles_follow_eq1_between_s1_and_s2() {
    let chain = LinkChain::default_vehicle();
    let shape = SpineShape::new(&chain, 0.12, 0.5).unwrap();
    let (le, te) = (0.1, -0.6);
    let (q, _, _) = shape.joints((le, 0.0, 0.0), (te, 0.0, 0.0));
    let mut theta = 0.0;
    for (i, qi) in q.iter().enumerate() {
        theta += qi;
        let s = 0.05 + 0.1 * i as f64;
        let u: f64 = ((s - 0.12) / (0.5 - 0.12)).clamp(0.0, 1.0);
        // Eq. 1 written out.
        let eq1 = le + (te - le) * (10.0 - 15.0 * u + 6.0 * u * u) * u.powi(3);
        assert!((theta - eq1).abs() < 1e-14, "link {}", i + 1);
    }
    // Default s1, s2: the head carries θ_LE and link 6 θ_TE = θ_TEroot.
    let shape = SpineShape::for_chain(&chain).unwrap();
    let (q, _, _) = shape.joints((le, 0.0, 0.0), (te, 0.0, 0.0));
    assert!((q[0] - le).abs() < 1e-15);
    assert!((q.iter().sum::<f64>() - te).abs() < 1e-15);
    let w = shape.weights();
    for (i, wi) in w.iter().enumerate() {
        assert!((wi - fifth_order_ramp(0.2 * i as f64).0).abs() < 1e-14);
    }
}

#[test]
fn joint_rates_and_accelerations_are_exact_derivatives() {
    let mut s = schedule();
    s.command_tail_root(0.1, 0.5, 0.5).unwrap();
    s.command_leading(0.2, -0.2, 0.7).unwrap();
    s.command_tail_root(0.4, -0.3, 0.5).unwrap(); // retargeted mid-ramp
    let h = 1e-5;
    for i in 0..60 {
        // Off the segment starts, where the jerk (not the acceleration) jumps.
        let t = 0.0131 + 0.017 * i as f64;
        let (_, qd, qdd) = s.eval(t);
        let (qp, qdp, _) = s.eval(t + h);
        let (qm, qdm, _) = s.eval(t - h);
        for j in 0..6 {
            // Central differences, error O(h²)·|q'''| ≲ 1e-10·1e3; round-off 1e-16/h.
            let fd = (qp[j] - qm[j]) / (2.0 * h);
            let fdd = (qdp[j] - qdm[j]) / (2.0 * h);
            assert!(
                (qd[j] - fd).abs() < 1e-7,
                "t = {t}, joint {j}: {} vs {fd}",
                qd[j]
            );
            assert!(
                (qdd[j] - fdd).abs() < 1e-6,
                "t = {t}, joint {j}: {} vs {fdd}",
                qdd[j]
            );
        }
    }
}

#[test]
fn retargeting_mid_ramp_keeps_angle_rate_and_acceleration_continuous() {
    let mut s = schedule();
    s.command_tail_root(0.0, 0.8, 1.0).unwrap();
    let before = s.tail_root(0.4);
    s.command_tail_root(0.4, -0.5, 0.6).unwrap();
    let after = s.tail_root(0.4);
    assert!((before.0 - after.0).abs() < 1e-14);
    assert!((before.1 - after.1).abs() < 1e-12);
    assert!((before.2 - after.2).abs() < 1e-11);
    let end = s.tail_root(1.0);
    assert!((end.0 + 0.5).abs() < 1e-12 && end.1.abs() < 1e-9);
    assert_eq!(s.tail_root(5.0), (-0.5, 0.0, 0.0));
}

#[test]
fn c_start_sequence_and_timing() {
    let mut s = schedule();
    let theta_max = 80f64.to_radians();
    // The seed's acceleration case 1: start at 0.25 s, ΔTa = 2 s.
    s.command_c_start(0.25, theta_max, 2.0).unwrap();
    let expect = [
        (0.25, 0.0),
        (0.75, theta_max),
        (1.25, -theta_max),
        (1.75, theta_max / 2.0),
        (2.25, 0.0),
    ];
    for (t, angle) in expect {
        let (a, v, acc) = s.tail_root(t);
        assert!((a - angle).abs() < 1e-12, "t = {t}: {a}");
        assert!(v.abs() < 1e-9 && acc.abs() < 1e-7, "at rest at t = {t}");
    }
    // In between, the ramp is Eq. 1's polynomial in time.
    let (a, _, _) = s.tail_root(1.0);
    assert!((a - (theta_max - 2.0 * theta_max * 0.5)).abs() < 1e-12);
    let (q, _, _) = s.eval(0.75);
    assert!((q.iter().sum::<f64>() - theta_max).abs() < 1e-12);
}

#[test]
fn limits_are_errors_naming_the_angle() {
    let mut s = schedule();
    let e = s
        .command_tail_root(0.0, 61f64.to_radians(), 0.5)
        .unwrap_err();
    assert!(matches!(e, BodyError::JointLimit { limit_deg, .. } if limit_deg == 60.0));
    assert!(e.to_string().contains("tail_root"), "{e}");
    assert!(s.command_tail_root(0.0, -60f64.to_radians(), 0.5).is_ok());
    let e = s
        .command_c_start(0.0, -81f64.to_radians(), 2.0)
        .unwrap_err();
    assert!(
        e.to_string().contains("theta_max") && e.to_string().contains("80"),
        "{e}"
    );
    assert!(s.command_c_start(0.0, 80f64.to_radians(), 2.0).is_ok());
    let e = s.command_leading(0.0, 1.2, 0.5).unwrap_err();
    assert!(e.to_string().contains("leading_edge"), "{e}");
    let e = s.command_tail_root(0.0, f64::NAN, 0.5).unwrap_err();
    assert!(e.to_string().contains("tail_root"), "{e}");
    let e = s.command_tail_root(0.0, 0.1, 0.0).unwrap_err();
    assert!(e.to_string().contains("ramp_time"), "{e}");
    let e = s.command_c_start(0.0, 0.1, -2.0).unwrap_err();
    assert!(e.to_string().contains("duration"), "{e}");
    let chain = LinkChain::default_vehicle();
    let e = SpineShape::new(&chain, 0.1, 0.58).unwrap_err();
    assert!(e.to_string().contains("s2"), "{e}");
    let e = SpineShape::new(&chain, -0.1, 0.5).unwrap_err();
    assert!(e.to_string().contains("s1"), "{e}");
}

#[test]
fn schedules_serialize_and_evaluate_identically() {
    let mut s = schedule();
    s.command_c_start(0.3, 0.9, 2.0).unwrap();
    let json = serde_json::to_string(&s).unwrap();
    let back: SpineSchedule = serde_json::from_str(&json).unwrap();
    for i in 0..50 {
        let t = 0.05 * i as f64;
        assert_eq!(s.eval(t), back.eval(t));
    }
}
