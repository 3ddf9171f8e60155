//! `biofish airfoil` writes the documented CSV, conserves circulation in it,
//! and rejects bad options with an error naming them.

mod cli_support;

use cli_support::biofish;

#[test]
fn impulsive_run_writes_the_documented_columns() {
    let dir = std::env::temp_dir().join(format!("biofish-airfoil-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("impulsive.csv");
    let out = biofish(&[
        "airfoil",
        "--motion",
        "impulsive",
        "--alpha-deg",
        "4",
        "--panels",
        "40",
        "--dt",
        "0.05",
        "--duration",
        "2",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<_> = lines.next().unwrap().split(',').collect();
    for col in ["t", "cl", "ct", "cm", "gamma_bound", "gamma_wake", "n_wake"] {
        assert!(header.contains(&col), "missing {col} in {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 40);
    let last = rows.last().unwrap();
    assert_eq!(last[col("n_wake")], 40.0);
    // Kelvin in the output (a bookkeeping check: zero by construction of the shed
    // vortex, docs/references.md), and a lifting foil (Cl > 0 at positive incidence).
    for r in &rows {
        assert!((r[col("gamma_bound")] + r[col("gamma_wake")]).abs() < 1e-12);
    }
    assert!(last[col("cl")] > 0.3 && last[col("gamma_bound")] < 0.0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_options_name_the_parameter() {
    let out = biofish(&[
        "airfoil",
        "--motion",
        "plunge",
        "--dt",
        "-0.1",
        "--csv",
        "/dev/null",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--dt"));
    let out = biofish(&[
        "airfoil",
        "--motion",
        "steady",
        "--naca",
        "2412",
        "--csv",
        "/dev/null",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("`naca`"));
    let out = biofish(&[
        "airfoil",
        "--motion",
        "steady",
        "--panels",
        "6",
        "--csv",
        "/dev/null",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("`panels`"));
}
