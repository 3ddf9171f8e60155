//! A mission in a steady ambient current: the mission table's `current_u`,
//! `current_v` put the run in the current, guidance sees it in its state, and
//! the water carries the vehicle by U t.

use biofish::mission::{run_mission, RunOptions};
use biofish::scripting::{Limits, MissionSource, ModuleRoot, Pilot};

fn fly(current: &str) -> biofish::mission::MissionSummary {
    let text = format!(
        "return {{ duration = 1.0, dt = 0.02, sample_time = 0.1, {current}
           waypoints = {{ {{0, 0}}, {{10, 0}} }},
           guidance = {{ update = function(self, state)
             assert(state.current_u == 0.0, 'current_u ' .. state.current_u)
             assert(state.current_v == 0.0 or state.current_v == 0.3, 'current_v ' .. state.current_v)
           end }} }}"
    );
    let source = MissionSource::Text {
        name: "current.lua".into(),
        text,
    };
    let (mission, mut pilot) =
        Pilot::load_with(source, vec![ModuleRoot::Shipped], Limits::default()).unwrap();
    let out = std::env::temp_dir().join(format!(
        "biofish-current-{}-{}",
        std::process::id(),
        current.len()
    ));
    let options = RunOptions {
        out_dir: out.clone(),
        plots: false,
        snapshots: None,
    };
    let report = run_mission(&mission, &mut pilot, &options, &mut ()).unwrap();
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|c| *c == "current_v").unwrap();
    let last: Vec<&str> = csv.lines().last().unwrap().split(',').collect();
    let expected = if current.is_empty() { 0.0 } else { 0.3 };
    assert_eq!(last[col].parse::<f64>().unwrap(), expected);
    std::fs::remove_dir_all(out).ok();
    report.summary
}

#[test]
fn a_mission_current_carries_the_vehicle_and_guidance_sees_it() {
    let still = fly("");
    let moving = fly("current_v = 0.3,");
    assert!(still.script_fault.is_none(), "{:?}", still.script_fault);
    assert!(moving.script_fault.is_none(), "{:?}", moving.script_fault);
    // Straight and coasting, the vehicle is still water's seen from the moving
    // frame: 0.3 m/s × 1 s further in y, to round-off.
    let drift = moving.final_y - still.final_y;
    println!("drift {drift:.12} m");
    assert!((drift - 0.3).abs() < 1e-9, "{drift}");
    assert!((moving.final_x - still.final_x).abs() < 1e-9);
}
