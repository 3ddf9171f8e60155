//! The `on_step(t, sys)` callback runs at every communication point in the
//! sandbox: it reads outputs, sets inputs and tunable parameters (not fixed
//! ones), records derived columns, stops the run, and fails with `file:line`.

mod common;

use common::{csv, current_fmu, message, run};

fn system(on_step: &str) -> String {
    format!(
        r#"return {{
  fmus = {{ {{ name = "sea", path = "{}" }} }},
  step = 0.25, stop = 1,
  record = {{ "sea.energy", "sea.current_v" }},
  derived = {{ "twice" }},
  on_step = {on_step},
}}"#,
        current_fmu()
    )
}

#[test]
fn a_callback_sets_inputs_and_tunable_parameters_and_records_derived_columns() {
    let d = tempfile::tempdir().unwrap();
    // power = 4 W from t = 0.5 (energy 4·(t − 0.5) after), a cross-current
    // of 0.7 m/s switched on at t = 0.75 (zone covers y = 0).
    let on_step = r#"function(t, sys)
    if t >= 0.5 then sys:set("sea.power", 4) end
    if t >= 0.75 then sys:set("sea.zone_v", 0.7); sys:set("sea.zone_y_min", -1); sys:set("sea.zone_y_max", 1) end
    sys:record("twice", 2 * sys:get("sea.energy"))
  end"#;
    let outcome = run(&system(on_step), d.path()).unwrap();
    assert_eq!(outcome.steps, 4);
    let (header, rows) = csv(d.path());
    assert_eq!(header, ["time", "sea.energy", "sea.current_v", "twice"]);
    let expected = [
        [0.0, 0.0, 0.0, 0.0],
        [0.25, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        // The row at t shows the step's end, before the callback acts at t:
        // the zone switched on at 0.75 shows from the row at 1.0.
        [0.75, 1.0, 0.0, 2.0],
        [1.0, 2.0, 0.7, 4.0],
    ];
    assert_eq!(rows, expected);
}

#[test]
fn a_callback_cannot_change_a_fixed_parameter_and_its_errors_carry_the_line() {
    let d = tempfile::tempdir().unwrap();
    let m = message(run(
        &system(r#"function(t, sys) sys:set("sea.battery_capacity", 1) end"#),
        d.path(),
    ));
    assert!(
        m.starts_with("on_step at t = 0: system.lua:6: sea.battery_capacity is a fixed parameter of sea (CurrentModel.fmu): only inputs and tunable parameters change while stepping"),
        "{m}"
    );
    let m = message(run(
        &system(r#"function(t, sys) sys:record("thrice", 1) end"#),
        d.path(),
    ));
    assert!(
        m.contains("system.lua:6: \"thrice\" is not in `derived` (twice)"),
        "{m}"
    );
    let m = message(run(
        &system(r#"function(t, sys) return sys:get("sea.nothing") end"#),
        d.path(),
    ));
    assert!(
        m.contains("system.lua:6: no variable \"nothing\" in sea (CurrentModel.fmu)"),
        "{m}"
    );
    let m = message(run(
        &system("function(t, sys) while true do end end"),
        d.path(),
    ));
    assert!(
        m.contains("system.lua:6:") && m.contains("instruction budget"),
        "{m}"
    );
}

#[test]
fn a_callback_stops_the_run() {
    let d = tempfile::tempdir().unwrap();
    let outcome = run(
        &system(r#"function(t, sys) if t >= 0.5 then sys:stop("enough") end end"#),
        d.path(),
    )
    .unwrap();
    assert_eq!(outcome.stopped.as_deref(), Some("enough"));
    assert_eq!(outcome.end_time, 0.5);
    assert_eq!(csv(d.path()).1.len(), 3);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "stopped");
}
