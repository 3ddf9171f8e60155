//! A bad system file or a bad FMU stops the master with a message naming the
//! key of the system file, the FMU instance and what is wrong.

mod common;

use common::{biofish_fmu, current_fmu, load, message, run};

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn malformed_system_files_name_the_key() {
    let d = dir();
    let cases = [
        ("return 3", "system.lua: (return value): a system file returns a table, not a integer"),
        ("return {", "system.lua: (evaluation): system.lua:1:"),
        ("return { step = 0.1, stop = 1 }", "system.lua: fmus: missing"),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, stop = 1 }",
            "system.lua: step: missing",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = -1, stop = 1 }",
            "system.lua: step: must be > 0, not -1",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = 0.1, stop = 1, algoritm = 'jacobi' }",
            "system.lua: algoritm: unknown key",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = 0.1, stop = 1, algorithm = 'rk4' }",
            "system.lua: algorithm: \"rk4\" is not \"jacobi\" or \"gauss_seidel\"",
        ),
        (
            "return { fmus = { { name = 'a.b', path = 'x.fmu' } }, step = 0.1, stop = 1 }",
            "system.lua: fmus[1].name: \"a.b\" must be letters",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' }, { name = 'a', path = 'y.fmu' } }, step = 0.1, stop = 1 }",
            "system.lua: fmus[2].name: \"a\" is the name of an earlier FMU",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = 0.1, stop = 1, connections = { { from = 'a.x', to = 'a.y' }, { from = 'a.x', to = 'y' } } }",
            "system.lua: connections[2].to: \"y\" is not \"instance.variable\"",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = 0.1, stop = 1, connections = { { from = 'a.x', to = 'a.y', factr = 2 } } }",
            "system.lua: connections[1].factr: unknown key",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = 0.1, stop = 1, order = { 'a', 'b' } }",
            "system.lua: order: must name every FMU once (a), not a, b",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = 0.1, stop = 1, rollback = { min_step = 0.5 } }",
            "system.lua: rollback.min_step: must not exceed step = 0.1, not 0.5",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu', parameters = { k = {} } } }, step = 0.1, stop = 1 }",
            "system.lua: fmus[1].parameters[\"k\"]: must be a number, boolean or string, not a table",
        ),
        (
            "return { fmus = { { name = 'a', path = 'x.fmu' } }, step = 0.1, stop = 1, on_step = 3 }",
            "system.lua: on_step: must be a function, not a integer",
        ),
        (
            "while true do end",
            "instruction budget",
        ),
    ];
    for (text, expected) in cases {
        let m = message(load(text, d.path()).map(drop));
        assert!(
            m.contains(expected),
            "{text}\n  gave: {m}\n  expected: {expected}"
        );
    }
}

fn fish_and_current(connection: &str) -> String {
    format!(
        r#"return {{
  fmus = {{
    {{ name = "fish", path = "{}", parameters = {{ dt = 0.01 }} }},
    {{ name = "sea", path = "{}" }},
  }},
  connections = {{ {connection} }},
  step = 0.05, stop = 0.1,
}}"#,
        biofish_fmu(),
        current_fmu()
    )
}

#[test]
fn a_missing_variable_a_causality_or_type_mismatch_names_the_connection_and_the_fmu() {
    let d = dir();
    let cases = [
        (
            r#"{ from = "sea.current_u", to = "fish.joint_angle[7]" }"#,
            r#"system.lua: connections[1].to: no variable "joint_angle[7]" in fish (BioFish.fmu)"#,
        ),
        (
            r#"{ from = "sea.current_u", to = "fish.x" }"#,
            "system.lua: connections[1].to: x is an output of fish (BioFish.fmu), not an input",
        ),
        (
            r#"{ from = "fish.dt", to = "sea.y" }"#,
            "system.lua: connections[1].from: dt is a parameter of fish (BioFish.fmu), not an output",
        ),
        (
            r#"{ from = "fish.wake_vortices", to = "sea.y" }"#,
            "system.lua: connections[1].to: type mismatch: fish.wake_vortices is Integer, sea.y is Real",
        ),
        (
            r#"{ from = "fish.y", to = "sea.y" }, { from = "fish.x", to = "sea.y" }"#,
            "system.lua: connections[2].to: sea.y is already fed by connections[1]",
        ),
        (
            r#"{ from = "fsh.y", to = "sea.y" }"#,
            "system.lua: connections[1].from: no FMU instance \"fsh\" (the instances are fish, sea)",
        ),
    ];
    for (connection, expected) in cases {
        let m = message(run(&fish_and_current(connection), d.path()));
        assert!(
            m.contains(expected),
            "{connection}\n  gave: {m}\n  expected: {expected}"
        );
    }
}

#[test]
fn parameters_and_start_values_are_checked_against_the_fmu() {
    let d = dir();
    let text = |fmu: &str| {
        format!(
            r#"return {{ fmus = {{ {{ name = "sea", path = "{}", {fmu} }} }}, step = 0.1, stop = 0.2 }}"#,
            current_fmu()
        )
    };
    let cases = [
        (
            r#"parameters = { tide = 1 }"#,
            r#"fmus[1].parameters["tide"]: no variable "tide" in sea (CurrentModel.fmu)"#,
        ),
        (
            r#"parameters = { y = 1 }"#,
            r#"fmus[1].parameters["y"]: y is an input of sea (CurrentModel.fmu); `parameters` takes parameters"#,
        ),
        (
            r#"start = { zone_v = 1 }"#,
            r#"fmus[1].start["zone_v"]: zone_v is a parameter of sea (CurrentModel.fmu); `start` takes inputs"#,
        ),
        (
            r#"parameters = { zone_v = "fast" }"#,
            r#"fmus[1].parameters["zone_v"]: zone_v is Real, not "fast""#,
        ),
    ];
    for (fmu, expected) in cases {
        let m = message(run(&text(fmu), d.path()));
        assert!(
            m.contains(expected),
            "{fmu}\n  gave: {m}\n  expected: {expected}"
        );
    }
}

#[test]
fn an_fmu_that_fails_to_load_is_named_with_the_reason() {
    let d = dir();
    let text = |path: &str| {
        format!(
            r#"return {{ fmus = {{ {{ name = "broken", path = "{path}" }} }}, step = 0.1, stop = 0.2 }}"#
        )
    };
    let m = message(run(&text("missing.fmu"), d.path()));
    assert!(m.starts_with("broken ("), "{m}");
    assert!(
        m.contains("missing.fmu): cannot load the FMU: no such file"),
        "{m}"
    );
    let junk = d.path().join("junk.fmu");
    std::fs::write(&junk, b"not a zip archive").unwrap();
    let m = message(run(&text("junk.fmu"), d.path()));
    assert!(
        m.contains("broken (") && m.contains("junk.fmu): cannot load the FMU: "),
        "{m}"
    );
}

#[test]
fn an_fmu_error_stops_the_run_with_its_message_and_keeps_the_rows_written() {
    let d = dir();
    // The callback sets a non-finite input at t = 0.3: the C FMU refuses it.
    let text = format!(
        r#"return {{
  fmus = {{ {{ name = "sea", path = "{}", start = {{ power = 1 }} }} }},
  step = 0.1, stop = 1,
  record = {{ "sea.energy" }},
  on_step = function(t, sys) if t > 0.25 then sys:set("sea.y", 0/0) end end,
}}"#,
        current_fmu()
    );
    let m = message(run(&text, d.path()));
    assert!(
        m.starts_with("on_step at t = 0.3: system.lua:5: sea: fmi2SetReal of y returned fmi2Error"),
        "{m}"
    );
    assert!(m.contains("is not finite"), "{m}");
    let (header, rows) = common::csv(d.path());
    assert_eq!(header, ["time", "sea.energy"]);
    // t = 0, 0.1, 0.2 were written; the row of t = 0.3 was not.
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[2], [0.2, 0.2]);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(summary["error"].as_str().unwrap().contains("not finite"));
}

#[test]
fn an_error_at_initialization_names_the_instance_and_its_log_message() {
    let d = dir();
    let text = format!(
        r#"return {{ fmus = {{ {{ name = "battery", path = "{}", parameters = {{ battery_capacity = 0 }} }} }}, step = 0.1, stop = 1 }}"#,
        current_fmu()
    );
    let m = message(run(&text, d.path()));
    assert_eq!(
        m,
        "battery: fmi2ExitInitializationMode returned fmi2Error at t = 0: battery_capacity must be > 0, not 0"
    );
}

#[test]
fn the_command_line_exits_non_zero_with_the_message() {
    let d = dir();
    let file = d.path().join("bad.lua");
    std::fs::write(&file, "return { fmus = {}, step = 0.1, stop = 1 }").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_biofish-cosim"))
        .arg(&file)
        .arg("--out")
        .arg(d.path().join("out"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.lua: fmus: must list at least one FMU"),
        "{err}"
    );
}
