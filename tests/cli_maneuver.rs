//! `biofish maneuver`: results and plots are written, a run that fails keeps
//! what it wrote and names the time and the cause, and bad input is refused.

use std::path::PathBuf;
use std::process::Command;

fn biofish() -> Command {
    Command::new(env!("CARGO_BIN_EXE_biofish"))
}

/// Runs `cmd`, which must succeed, and returns the CSV it wrote to `csv`.
fn csv_of(cmd: &mut Command, csv: &std::path::Path) -> String {
    let out = cmd.arg("--csv").arg(csv).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read_to_string(csv).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biofish-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_turn_writes_the_columns_and_the_plots() {
    let dir = scratch("turn");
    let csv = dir.join("turn.csv");
    let out = biofish()
        .args([
            "maneuver",
            "turn",
            "--duration",
            "0.3",
            "--dt",
            "0.01",
            "--csv",
        ])
        .arg(&csv)
        .arg("--plot")
        .arg(dir.join("plots"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let mut required = vec![
        "t",
        "x",
        "y",
        "theta",
        "u",
        "v",
        "omega",
        "speed",
        "tail_root_angle",
    ];
    let joints: Vec<String> = (1..=6)
        .flat_map(|i| [format!("spine_angle[{i}]"), format!("joint_torque[{i}]")])
        .chain((1..=10).map(|i| format!("tail_angle[{i}]")))
        .collect();
    required.extend(joints.iter().map(String::as_str));
    required.extend(["power", "gamma_total", "wake_vortices"]);
    // The same columns as the schema's vehicle CSV, in its order.
    assert_eq!(header, biofish::outputs::Record::Vehicle.columns());
    for c in required {
        assert!(header.contains(&c), "column {c} missing from {header:?}");
    }
    assert_eq!(
        text.lines().count(),
        1 + 31,
        "header and one row per step from t = 0"
    );
    for plot in [
        "trajectory.svg",
        "tail_root.svg",
        "torque6.svg",
        "speed.svg",
    ] {
        let svg = std::fs::read_to_string(dir.join("plots").join(plot)).unwrap();
        assert!(svg.contains("<svg"), "{plot}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_run_that_folds_its_tail_stops_with_the_time_and_keeps_its_results() {
    // No tail springs: the C-start whips the free tail until the skin folds.
    let dir = scratch("fold");
    let config = dir.join("floppy.json");
    std::fs::write(&config, r#"{"tail_stiffness": 0.0, "tail_damping": 0.0}"#).unwrap();
    let csv = dir.join("cstart.csv");
    let out = biofish()
        .args([
            "maneuver",
            "cstart",
            "--dt",
            "0.005",
            "--duration",
            "3",
            "--config",
        ])
        .arg(&config)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("intersects itself at t = "), "{stderr}");
    let rows: Vec<f64> = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(rows.len() > 20, "the rows before the fault are kept");
    let t_fail: f64 = stderr
        .split("at t = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (rows.last().unwrap() - t_fail).abs() < 0.0051,
        "{} vs {t_fail}",
        rows.last().unwrap()
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_input_is_refused_with_the_parameter_named() {
    let dir = scratch("bad");
    let csv = dir.join("x.csv");
    let out = biofish()
        .args(["maneuver", "cruise", "--dt=-1", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("`dt`"));
    let config = dir.join("bad.toml");
    std::fs::write(&config, "mass = 3.0\ncolour = \"red\"\n").unwrap();
    let out = biofish()
        .args(["maneuver", "cruise", "--config"])
        .arg(&config)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("colour"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn config_file_values_are_not_overwritten_by_options_left_unset() {
    // Regression: unset options used to replace the file's dt and initial speed.
    let dir = scratch("precedence");
    let config = dir.join("c.json");
    std::fs::write(&config, r#"{"dt": 0.01, "initial_speed": 0.3}"#).unwrap();
    let csv = dir.join("t.csv");
    let run = |extra: &[&str]| {
        let text = csv_of(
            biofish()
                .args(["maneuver", "turn", "--duration", "0.05", "--config"])
                .arg(&config)
                .args(extra),
            &csv,
        );
        let row: Vec<f64> = text
            .lines()
            .nth(2)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        (
            row[0],
            text.lines()
                .nth(1)
                .unwrap()
                .split(',')
                .nth(4)
                .unwrap()
                .parse::<f64>()
                .unwrap(),
        )
    };
    let (t1, u0) = run(&[]);
    assert_eq!((t1, u0), (0.01, 0.3), "the file's dt and initial speed");
    let (t1, _) = run(&["--dt", "0.005"]);
    assert_eq!(t1, 0.005, "an option given on the command line wins");
    std::fs::remove_dir_all(dir).unwrap();
}

/// (t, speed) rows of a `biofish maneuver cruise` run with `--drag drag`.
fn cruise(dir: &std::path::Path, drag: &str, duration: f64) -> Vec<(f64, f64)> {
    let text = csv_of(
        biofish()
            .args(["maneuver", "cruise", "--dt", "0.01", "--drag", drag])
            .args(["--duration", &duration.to_string()]),
        &dir.join(format!("cruise-{drag}.csv")),
    );
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let (t, speed) = (col("t"), col("speed"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            (v[t], v[speed])
        })
        .collect()
}

#[test]
fn ittc_drag_slows_a_coasting_vehicle_at_the_friction_line_rate() {
    // Coasting straight from 1.14 m/s with the tail passive. Inviscid (`paper`),
    // the speed changes only by the start transient; with `ittc` the skin
    // friction of docs/references.md, "Skin friction", decelerates it at
    //   dV/dt ≈ −½ρ S C_f k V² / (m + m_a,surge),
    // S = 2.03 c × span (the wetted area), C_f = 0.075/(log10 Re − 2)² at
    // Re = V c/ν, k = 1.25, m = 10 kg, m_a,surge ≈ ρπ(t/2)² span (1.38 kg).
    // The potential flow over the section is faster than V, so the wall slip —
    // and the measured deceleration — exceed the flat-plate estimate.
    let dir = scratch("drag");
    let duration = 2.0;
    let paper = cruise(&dir, "paper", duration);
    let ittc = cruise(&dir, "ittc", duration);
    assert_eq!(paper.len(), ittc.len());
    let (rho, span, chord, nu, k, m) = (1000.0, 0.1217, 1.0, 1.0e-6, 1.25, 10.0);
    let wetted = 2.03 * chord * span;
    let added = rho * std::f64::consts::PI * 0.06f64.powi(2) * span;
    // The speed lost to friction: the estimate integrated along the ITTC run.
    let mut estimate = 0.0;
    for w in ittc.windows(2) {
        let v = w[0].1;
        let cf = biofish::coupling::ittc57(v * chord / nu);
        estimate += (w[1].0 - w[0].0) * 0.5 * rho * wetted * cf * k * v * v / (m + added);
    }
    let lost = paper.last().unwrap().1 - ittc.last().unwrap().1;
    println!(
        "coasting {duration} s: paper {:.4} → {:.4} m/s, ittc → {:.4} m/s; friction took {lost:.4} m/s, flat-plate estimate {estimate:.4} m/s (ratio {:.3})",
        paper[0].1,
        paper.last().unwrap().1,
        ittc.last().unwrap().1,
        lost / estimate
    );
    // Friction only ever slows: the ITTC run is never faster than the inviscid one.
    for (p, i) in paper.iter().zip(&ittc).skip(1) {
        assert!(i.1 < p.1, "t = {}: ittc {} vs paper {}", p.0, i.1, p.1);
    }
    // Measured: 0.158 m/s lost against the estimate's 0.137 (ratio 1.15); the
    // bound admits twice that excess, and no less than the flat plate.
    assert!(
        (1.0..1.3).contains(&(lost / estimate)),
        "speed lost {lost} m/s vs estimate {estimate} m/s"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
