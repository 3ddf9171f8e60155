//! On fmi2Discard every FMU is rolled back with its FMU state and the step
//! is retried with half the step, down to `rollback.min_step`; each retry is
//! logged. CurrentModel's test hook discards, after `discard_after`, every
//! step longer than `discard_max_step`, so the path is deterministic.

mod common;

use common::{biofish_fmu, csv, current_fmu, message, run};

fn system(rollback: &str, extra_fmu: &str, extra_connection: &str) -> String {
    format!(
        r#"return {{
  fmus = {{
    {{ name = "sea", path = "{cm}", start = {{ power = 2 }},
       parameters = {{ discard_after = 0.5, discard_max_step = 0.03 }} }},
    {extra_fmu}
  }},
  connections = {{ {extra_connection} }},
  step = 0.1, stop = 0.7, {rollback}
  record = {{ "sea.energy" }},
}}"#,
        cm = current_fmu()
    )
}

#[test]
fn a_discarded_step_is_retried_with_halves_until_accepted() {
    let d = tempfile::tempdir().unwrap();
    let outcome = run(&system("rollback = { min_step = 0.01 },", "", ""), d.path()).unwrap();
    // Up to 0.5: whole steps. 0.5 → 0.6 and 0.6 → 0.7: 0.1 and 0.05 are
    // discarded, 0.025 accepted, four quarter steps each.
    let (_, rows) = csv(d.path());
    let times: Vec<f64> = rows
        .iter()
        .map(|r| (r[0] * 1000.0).round() / 1000.0)
        .collect();
    let mut expected: Vec<f64> = (0..=5).map(|k| k as f64 / 10.0).collect();
    for k in 1..=8 {
        expected.push(((0.5 + 0.025 * k as f64) * 1000.0).round() / 1000.0);
    }
    assert_eq!(times, expected);
    // Each discarded attempt is one retry: 0.1 and 0.05 in each of the two
    // halves [0.5, 0.55], [0.55, 0.6], ...: per 0.1 interval, 1 + 2 = 3.
    assert_eq!(outcome.retries.len(), 6, "{:#?}", outcome.retries);
    assert!(
        outcome.retries[0].starts_with("t = 0.5: sea discarded a step of 0.1 s"),
        "{}",
        outcome.retries[0]
    );
    assert!(
        outcome.retries[0].contains("longer than discard_max_step"),
        "{}",
        outcome.retries[0]
    );
    // The battery integrates exactly whatever the steps: energy = 2 t.
    for r in &rows {
        assert!((r[1] - 2.0 * r[0]).abs() < 1e-12, "{r:?}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["retries"].as_array().unwrap().len(), 6);
    assert_eq!(summary["status"], "completed");
}

#[test]
fn without_rollback_or_below_the_floor_a_discard_stops_the_run() {
    let d = tempfile::tempdir().unwrap();
    let m = message(run(&system("", "", ""), d.path()));
    assert!(
        m.starts_with("sea: fmi2DoStep returned fmi2Discard at t = 0.5"),
        "{m}"
    );
    assert!(m.contains("(no `rollback` in the system file)"), "{m}");
    assert_eq!(csv(d.path()).1.len(), 6, "rows up to t = 0.5 are kept");
    let m = message(run(
        &system("rollback = { min_step = 0.04 },", "", ""),
        d.path(),
    ));
    assert!(
        m.starts_with(
            "sea: fmi2DoStep returned fmi2Discard at t = 0.5 with the smallest step 0.04 s"
        ),
        "{m}"
    );
}

#[test]
fn biofish_rolls_back_with_the_others() {
    // BioFish refuses a step that does not start at its own time, so a run
    // that continues after the retries proves its state was restored too.
    let d = tempfile::tempdir().unwrap();
    let fish = format!(
        r#"{{ name = "fish", path = "{}", parameters = {{ dt = 0.025 }} }},"#,
        biofish_fmu()
    );
    let outcome = run(
        &system(
            "rollback = { min_step = 0.01 },",
            &fish,
            r#"{ from = "fish.y", to = "sea.y" }"#,
        ),
        d.path(),
    )
    .unwrap();
    assert_eq!(outcome.retries.len(), 6);
    assert!((outcome.end_time - 0.7).abs() < 1e-12);
}

#[test]
fn rollback_needs_every_fmu_to_get_and_set_its_state() {
    // CurrentModel repackaged with canGetAndSetFMUstate="false".
    let d = tempfile::tempdir().unwrap();
    let source = std::fs::File::open(current_fmu()).unwrap();
    let mut archive = zip::ZipArchive::new(source).unwrap();
    let stateless = d.path().join("Stateless.fmu");
    let mut out = zip::ZipWriter::new(std::fs::File::create(&stateless).unwrap());
    for i in 0..archive.len() {
        let mut f = archive.by_index(i).unwrap();
        let name = f.name().to_string();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut f, &mut bytes).unwrap();
        if name == "modelDescription.xml" {
            bytes = String::from_utf8(bytes)
                .unwrap()
                .replace(
                    "canGetAndSetFMUstate=\"true\"",
                    "canGetAndSetFMUstate=\"false\"",
                )
                .into_bytes();
        }
        if name.ends_with('/') {
            out.add_directory(name, zip::write::SimpleFileOptions::default())
                .unwrap();
        } else {
            out.start_file(name, zip::write::SimpleFileOptions::default())
                .unwrap();
            std::io::Write::write_all(&mut out, &bytes).unwrap();
        }
    }
    out.finish().unwrap();
    let text = format!(
        r#"return {{ fmus = {{ {{ name = "sea", path = "{}" }} }}, step = 0.1, stop = 0.2, rollback = {{ min_step = 0.01 }} }}"#,
        stateless.display()
    );
    let m = message(run(&text, d.path()));
    assert!(
        m.contains("system.lua: rollback: rollback (min_step 0.01) needs canGetAndSetFMUstate from every FMU; sea (Stateless.fmu) do not declare it"),
        "{m}"
    );
}
