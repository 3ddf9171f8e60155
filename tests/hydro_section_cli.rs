//! `biofish airfoil --section FILE` flies a section from a coordinate file
//! (the shipped von Mises), runs a pitch ramp, and rejects bad files with an
//! error naming the file and the line.

mod cli_support;

use cli_support::biofish;

const VON_MISES: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/reference-data/u2diif-pitch-vonmises/von_mises.txt"
);

fn column(csv: &std::path::Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<_> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn section_file_steady_and_ramp() {
    let dir = std::env::temp_dir().join(format!("biofish-section-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let steady = dir.join("steady.csv");
    let out = biofish(&[
        "airfoil",
        "--motion",
        "steady",
        "--alpha-deg",
        "5",
        "--section",
        VON_MISES,
        "--panels",
        "120",
        "--csv",
        steady.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The 8.4 % section: C_L ≈ 2π (1 + 0.77 t/c) sin α (within 1.5 % at 120 panels).
    let cl = column(&steady, "cl")[0];
    let thick = 2.0 * std::f64::consts::PI * (1.0 + 0.77 * 0.084) * 5f64.to_radians().sin();
    assert!((cl / thick - 1.0).abs() < 0.015, "{cl} vs {thick}");
    let ramp = dir.join("ramp.csv");
    let out = biofish(&[
        "airfoil",
        "--motion",
        "ramp",
        "--pitch-amplitude-deg",
        "5",
        "--pivot",
        "0.5",
        "--section",
        VON_MISES,
        "--panels",
        "60",
        "--dt",
        "0.05",
        "--duration",
        "2",
        "--csv",
        ramp.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The default ramp time is 1.5 c/U: the incidence rises smoothly to 5° by then.
    let (t, alpha) = (column(&ramp, "t"), column(&ramp, "alpha_deg"));
    for (t, a) in t.iter().zip(&alpha) {
        let tau = (t / 1.5).min(1.0);
        assert!(
            (a - 5.0 * tau * tau * (3.0 - 2.0 * tau)).abs() < 1e-9,
            "{t}: {a}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_section_files_name_file_and_line() {
    let dir = std::env::temp_dir().join(format!("biofish-badsection-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string(VON_MISES).unwrap();
    let mut lines: Vec<&str> = good.lines().collect();
    lines[7] = "   0.851308  oops";
    let bad = dir.join("bad.dat");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let bad = bad.to_str().unwrap();
    let out = biofish(&[
        "airfoil",
        "--motion",
        "steady",
        "--section",
        bad,
        "--csv",
        "/dev/null",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("{bad}:8:")) && err.contains("oops"),
        "{err}"
    );
    let out = biofish(&[
        "airfoil",
        "--motion",
        "steady",
        "--section",
        "/no/such.dat",
        "--csv",
        "/dev/null",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such.dat"));
    // --section replaces --naca; both is an error, as is a bad ramp time.
    let out = biofish(&[
        "airfoil",
        "--motion",
        "steady",
        "--naca",
        "0012",
        "--section",
        VON_MISES,
        "--csv",
        "/dev/null",
    ]);
    assert!(!out.status.success());
    let out = biofish(&[
        "airfoil",
        "--motion",
        "ramp",
        "--ramp-time",
        "0",
        "--csv",
        "/dev/null",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--ramp-time"));
    std::fs::remove_dir_all(&dir).ok();
}
