//! `biofish validate pendulum` writes the prescribed-motion torques (RNEA) and
//! the forward-dynamics round trip as CSV with SVG plots beside, and the round
//! trip reproduces the prescribed angles.

use std::process::Command;

fn dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("biofish-validate-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `biofish validate pendulum` with `args` and the CSV path.
fn validate(args: &[&str], csv: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_biofish"))
        .args(["validate", "pendulum"])
        .args(args)
        .arg("--csv")
        .arg(csv)
        .output()
        .unwrap()
}

fn parse(path: &std::path::Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn validate_pendulum_writes_torques_and_round_trip_with_plots() {
    let d = dir();
    let csv = d.join("pendulum.csv");
    let out = validate(&[], &csv);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = parse(&csv);
    assert_eq!(header, "t,q1,q2,tau1,tau2");
    assert_eq!(rows.len(), 1201);
    assert!((rows[1200][0] - 3.0).abs() < 1e-12);
    // τ(0) of the closed form on this motion (docs/references.md, "Double
    // compound pendulum"; not a published value).
    assert!((rows[0][3] + 0.257686).abs() < 1e-6 && (rows[0][4] - 0.950738).abs() < 1e-6);
    for svg in ["pendulum_angles.svg", "pendulum_torques.svg"] {
        assert!(std::fs::read_to_string(d.join(svg))
            .unwrap()
            .starts_with("<svg"));
    }

    let back = d.join("roundtrip.csv");
    let out = validate(&["--from-torques"], &back);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, replay) = parse(&back);
    assert_eq!(header, "t,q1,q2");
    assert_eq!(replay.len(), rows.len());
    // The default second-order scheme at Δt = 2.5 ms: 1.47e-5 rad measured (a
    // regression value, docs/references.md); asserted within twice that.
    let worst = replay
        .iter()
        .zip(&rows)
        .map(|(a, b)| (a[1] - b[1]).abs().max((a[2] - b[2]).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 3e-5, "{worst}");
    for svg in ["roundtrip_angles.svg", "roundtrip_error.svg"] {
        assert!(d.join(svg).exists());
    }
}

#[test]
fn validate_pendulum_rejects_a_bad_time_step() {
    let out = validate(&["--dt", "-1"], &dir().join("bad.csv"));
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`dt`"), "{err}");
}
