//! `biofish maneuver`: results and plots are written, a run that fails keeps
//! what it wrote and names the time and the cause, and bad input is refused.

use std::path::PathBuf;
use std::process::Command;

fn biofish() -> Command {
    Command::new(env!("CARGO_BIN_EXE_biofish"))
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
        let out = biofish()
            .args(["maneuver", "turn", "--duration", "0.05", "--config"])
            .arg(&config)
            .args(extra)
            .arg("--csv")
            .arg(&csv)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&csv).unwrap();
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
