//! Jacobi and Gauss–Seidel are first-order accurate in the communication
//! step: on two integrators coupled into the oscillator a' = −b, b' = a
//! (exact a = cos t, b = sin t), halving the step halves the error. The
//! transfer semantics are pinned exactly on a chain, and a loop is named.

mod common;

use common::{csv, current_fmu, message, run};

/// Two CurrentModel batteries: each integrates its `power` input exactly
/// over a step with the input held, so the coupling alone makes the error.
fn oscillator(step: f64, algorithm: &str, order: &str) -> String {
    format!(
        r#"return {{
  fmus = {{
    {{ name = "a", path = "{cm}", parameters = {{ initial_energy = 1.0 }} }},
    {{ name = "b", path = "{cm}" }},
  }},
  connections = {{
    {{ from = "b.energy", to = "a.power", factor = -1 }},
    {{ from = "a.energy", to = "b.power" }},
  }},
  step = {step}, stop = 1, algorithm = "{algorithm}", {order}
  record = {{ "a.energy", "b.energy" }},
}}"#,
        cm = current_fmu()
    )
}

/// |(a, b)(1) − (cos 1, sin 1)|.
fn error_at_one(step: f64, algorithm: &str) -> f64 {
    let d = tempfile::tempdir().unwrap();
    let order = if algorithm == "gauss_seidel" {
        "order = { \"a\", \"b\" },"
    } else {
        ""
    };
    run(&oscillator(step, algorithm, order), d.path()).unwrap();
    let (_, rows) = csv(d.path());
    let last = rows.last().unwrap();
    assert!((last[0] - 1.0).abs() < 1e-12, "ends at {}", last[0]);
    (last[1] - 1f64.cos()).hypot(last[2] - 1f64.sin())
}

#[test]
fn jacobi_and_gauss_seidel_are_first_order_in_the_communication_step() {
    for algorithm in ["jacobi", "gauss_seidel"] {
        let steps = [0.04, 0.02, 0.01, 0.005];
        let errors: Vec<f64> = steps.iter().map(|&h| error_at_one(h, algorithm)).collect();
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!("{algorithm}: errors {errors:?}, observed orders {orders:?}");
        // First order: the ratio of errors tends to 2 (order 1); the h² term
        // of the error makes the coarsest pairs deviate by a few per cent.
        for p in &orders {
            assert!((p - 1.0).abs() < 0.03, "{algorithm}: orders {orders:?}");
        }
        // The error constant: explicit Euler's (Jacobi) and symplectic
        // Euler's (Gauss–Seidel) global error at t = 1 is about h/2·|..| ≤ h.
        assert!(
            errors[3] < 0.004 && errors[3] > 0.001,
            "{algorithm}: {errors:?}"
        );
    }
}

/// a integrates a constant power 1 (a = t); b integrates a's energy.
fn chain(algorithm: &str) -> String {
    format!(
        r#"return {{
  fmus = {{
    {{ name = "b", path = "{cm}" }},
    {{ name = "a", path = "{cm}", start = {{ power = 1 }} }},
  }},
  connections = {{ {{ from = "a.energy", to = "b.power" }} }},
  step = 0.1, stop = 1, algorithm = "{algorithm}",
  record = {{ "a.energy", "b.energy" }},
}}"#,
        cm = current_fmu()
    )
}

#[test]
fn jacobi_transfers_after_all_steps_and_gauss_seidel_after_each_fmu_in_connection_order() {
    let n = 10.0;
    let h: f64 = 0.1;
    for (algorithm, expected) in [
        // b's power over step k is a(t_k) = k h (the previous transfer):
        // b(1) = h² Σ_{k<n} k = h² n(n − 1)/2.
        ("jacobi", h * h * n * (n - 1.0) / 2.0),
        // a steps first (the derived order, although b is listed first), so b
        // sees a(t_{k+1}): b(1) = h² n(n + 1)/2.
        ("gauss_seidel", h * h * n * (n + 1.0) / 2.0),
    ] {
        let d = tempfile::tempdir().unwrap();
        run(&chain(algorithm), d.path()).unwrap();
        let (_, rows) = csv(d.path());
        let last = rows.last().unwrap();
        assert!(
            (last[1] - 1.0).abs() < 1e-12,
            "{algorithm}: a(1) = {}",
            last[1]
        );
        assert!(
            (last[2] - expected).abs() < 1e-12,
            "{algorithm}: b(1) = {}, expected {expected}",
            last[2]
        );
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.path().join("summary.json")).unwrap())
                .unwrap();
        if algorithm == "gauss_seidel" {
            assert_eq!(summary["order"], serde_json::json!(["a", "b"]));
        }
    }
}

#[test]
fn a_gauss_seidel_loop_is_named_unless_an_order_is_declared() {
    let d = tempfile::tempdir().unwrap();
    let m = message(run(&oscillator(0.1, "gauss_seidel", ""), d.path()));
    assert!(
        m.contains("system.lua: algorithm: gauss_seidel: the connections form a loop a -> b -> a"),
        "{m}"
    );
    assert!(m.contains("declare `order"), "{m}");
    // The declared order breaks it, and the other order gives another run.
    let reversed = error_at_one_order("order = { \"b\", \"a\" },");
    let forward = error_at_one(0.01, "gauss_seidel");
    assert!(
        reversed != forward && reversed < 0.01,
        "{reversed} {forward}"
    );
}

fn error_at_one_order(order: &str) -> f64 {
    let d = tempfile::tempdir().unwrap();
    run(&oscillator(0.01, "gauss_seidel", order), d.path()).unwrap();
    let (_, rows) = csv(d.path());
    let last = rows.last().unwrap();
    (last[1] - 1f64.cos()).hypot(last[2] - 1f64.sin())
}
