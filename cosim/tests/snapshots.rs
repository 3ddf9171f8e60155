//! `--snapshots EVERY` sets BioFish.fmu's snapshot parameters on every
//! instance that has them: one file `OUT/<instance>.snapshots.jsonl` each.

mod common;

use common::{biofish_fmu, current_fmu, message, run_with};

#[test]
fn every_biofish_instance_writes_its_own_snapshot_file() {
    let d = tempfile::tempdir().unwrap();
    let text = format!(
        r#"return {{
  fmus = {{
    {{ name = "fish", path = "{f}", parameters = {{ dt = 0.01 }} }},
    {{ name = "twin", path = "{f}", parameters = {{ dt = 0.01 }} }},
    {{ name = "sea", path = "{c}" }},
  }},
  step = 0.05, stop = 0.2, record = {{ "fish.x" }},
}}"#,
        f = biofish_fmu(),
        c = current_fmu()
    );
    run_with(&text, d.path(), Some(0.05)).unwrap();
    for name in ["fish", "twin"] {
        let file = d.path().join(format!("{name}.snapshots.jsonl"));
        let lines = std::fs::read_to_string(&file).unwrap().lines().count();
        // A header and the snapshots at t = 0, 0.05, 0.1, 0.15 (and 0.2).
        assert!(lines >= 5, "{}: {lines} lines", file.display());
    }
    assert!(!d.path().join("sea.snapshots.jsonl").exists());
    let only_sea = format!(
        r#"return {{ fmus = {{ {{ name = "sea", path = "{}" }} }}, step = 0.1, stop = 0.2 }}"#,
        current_fmu()
    );
    let m = message(run_with(&only_sea, d.path(), Some(0.05)));
    assert!(m.contains("--snapshots: no FMU of the system has the parameters snapshot_interval and snapshot_file"), "{m}");
}
