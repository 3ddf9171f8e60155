//! `biofish train-data` and `biofish train` from the command line.

mod cli_support;

use cli_support::biofish;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "biofish-cli-training-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn train_data_refuses_a_folder_made_with_other_settings() {
    let dir = tmp("refuse");
    std::fs::create_dir_all(dir.join("cases")).unwrap();
    // The shipped navigation data's manifest (Δt = 2.5 ms), asked for at 0.05 s.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join("docs/reproduction/data/navigation/manifest.json"),
        dir.join("manifest.json"),
    )
    .unwrap();
    let out = biofish(&[
        "train-data",
        "navigation",
        "--out",
        dir.to_str().unwrap(),
        "--dt",
        "0.05",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("other settings") && err.contains("dt: 0.0025 → 0.05"),
        "{err}"
    );
    // Nothing was computed into it.
    assert_eq!(std::fs::read_dir(dir.join("cases")).unwrap().count(), 0);
    // A bad setting is named before anything runs.
    let out = biofish(&[
        "train-data",
        "acceleration",
        "--out",
        dir.to_str().unwrap(),
        "--dt",
        "1",
    ]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("dt"),
        "{out:?}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn train_rebuilds_the_shipped_navigation_networks() {
    let dir = tmp("train");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let nets = dir.join("ann");
    let data = root.join("docs/reproduction/data/navigation");
    let out = biofish(&[
        "train",
        "navigation",
        "--data",
        data.to_str().unwrap(),
        "--out",
        nets.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("validation failures") && stdout.contains("test"),
        "{stdout}"
    );
    // The same data and default settings give the shipped files byte for byte:
    // one network and one record per sampling interval.
    for dt in ["0.5", "0.75", "1", "1.25", "1.5"] {
        for f in [
            format!("navigation_dt{dt}.json"),
            format!("navigation_dt{dt}.training.json"),
        ] {
            let shipped = std::fs::read(root.join("lua/ann").join(&f)).unwrap();
            assert_eq!(std::fs::read(nets.join(&f)).unwrap(), shipped, "{f}");
        }
    }
    assert_eq!(std::fs::read_dir(&nets).unwrap().count(), 10);
    let net = dir.join("navigation.json");
    // Acceleration data are not navigation data.
    let acc = root.join("docs/reproduction/data/acceleration");
    let out = biofish(&[
        "train",
        "navigation",
        "--data",
        acc.to_str().unwrap(),
        "--out",
        net.to_str().unwrap(),
    ]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("holds acceleration data, not navigation"),
        "{out:?}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
