//! A mission script cannot escape its sandbox or its budgets: a failing script is
//! disabled with `file:line: message` and the vehicle falls back to a straight spine.

mod scripting_support;

use biofish::coupling::SpineCommand;
use biofish::scripting::{fallback_command, Limits, ScriptError, HOOK_INTERVAL};
use scripting_support::*;

const WAYPOINTS: &str = "waypoints = { {0, 0}, {10, 0} }";

/// A mission whose guidance runs `body` as its update function.
fn mission_with_update(body: &str) -> String {
    format!(
        "local G = {{}}\n\
         function G:update(state)\n\
         {body}\n\
         end\n\
         return {{ duration = 5, {WAYPOINTS}, guidance = G }}\n"
    )
}

/// Runs the first sample and returns the command and the fault.
fn first_update(
    tag: &str,
    body: &str,
    limits: Limits,
) -> (Option<SpineCommand>, Option<String>, Vec<String>) {
    let dir = temp_dir(tag);
    write_files(&dir, &[("mission.lua", &mission_with_update(body))]);
    let (_, mut pilot) = load(&dir, limits).unwrap_or_else(|e| panic!("{e}"));
    let cmd = pilot.update(&state(0.0, 0.0, 0.0, 0.0, 1.0));
    let log = pilot.take_log().into_iter().map(|e| e.message).collect();
    (cmd, pilot.fault().map(str::to_string), log)
}

#[test]
fn io_os_load_loadfile_dofile_debug_package_are_absent() {
    let (_, pilot) = load_mission(
        "sandbox-globals",
        &format!(
            "for _, name in ipairs({{'io', 'os', 'load', 'loadfile', 'dofile', 'debug', \
             'package', 'collectgarbage', 'coroutine'}}) do\n\
               assert(_G[name] == nil, name .. ' is reachable')\n\
             end\n\
             return {{ duration = 1, {WAYPOINTS}, guidance = {{ update = function() end }} }}"
        ),
    );
    assert!(pilot.fault().is_none());
}

#[test]
fn require_reads_only_from_the_module_roots() {
    let base = temp_dir("sandbox-require");
    let root = base.join("root");
    write_files(
        &base,
        &[
            ("secret.lua", "return { leaked = true }"),
            ("root/mission.lua", "return require('..secret')"),
        ],
    );
    let e = load(&root, Limits::default()).unwrap_err().to_string();
    assert!(e.contains("'..secret' is not a module name"), "{e}");
    assert!(e.contains("mission.lua:1:"), "{e}");
    write_files(&root, &[("mission.lua", "return require('secret')")]);
    let e = load(&root, Limits::default()).unwrap_err().to_string();
    assert!(e.contains("module 'secret' not found"), "{e}");
    write_files(
        &root,
        &[("mission.lua", "return biofish.ann.load('../net.json')")],
    );
    let e = load(&root, Limits::default()).unwrap_err().to_string();
    assert!(e.contains("no `..`"), "{e}");
}

#[test]
fn a_syntax_error_fails_at_load_time_with_file_and_line() {
    let dir = temp_dir("sandbox-syntax");
    write_files(
        &dir,
        &[(
            "mission.lua",
            "return {\n  duration = 5,\n  waypoints = {{0,0} {1,0}},\n}\n",
        )],
    );
    let e = load(&dir, Limits::default()).unwrap_err();
    assert!(matches!(e, ScriptError::Load(_)), "{e:?}");
    let text = e.to_string();
    assert!(text.contains("mission.lua:3:"), "{text}");
}

#[test]
fn a_syntax_error_in_a_required_module_names_the_module_file() {
    let dir = temp_dir("sandbox-module-syntax");
    write_files(
        &dir,
        &[
            ("mission.lua", "return require('bad.law')"),
            ("bad/law.lua", "local M = {}\n\nfunction M.new(\nreturn M\n"),
        ],
    );
    let text = load(&dir, Limits::default()).unwrap_err().to_string();
    assert!(text.contains("bad/law.lua:4:"), "{text}");
}

#[test]
fn a_runtime_error_disables_the_script_with_file_and_line_and_falls_back_once() {
    let dir = temp_dir("sandbox-runtime");
    write_files(
        &dir,
        &[(
            "mission.lua",
            &mission_with_update("  if state.t > 0.4 then\n    error('lost the path')\n  end\n  return { tail_root = 0.2 }"),
        )],
    );
    let (_, mut pilot) = load(&dir, Limits::default()).unwrap();
    assert!(matches!(
        pilot.update(&state(0.0, 0.0, 0.0, 0.0, 1.0)),
        Some(SpineCommand::TailRoot { angle, .. }) if angle == 0.2
    ));
    assert_eq!(pilot.update(&state(0.25, 0.3, 0.0, 0.0, 1.0)), None);
    assert_eq!(
        pilot.update(&state(0.5, 0.5, 0.0, 0.0, 1.0)),
        Some(fallback_command())
    );
    let fault = pilot.fault().unwrap().to_string();
    assert!(fault.contains("mission.lua:4: lost the path"), "{fault}");
    for k in 3..10 {
        assert_eq!(
            pilot.update(&state(0.5 * k as f64, 0.0, 0.0, 0.0, 1.0)),
            None
        );
    }
    // The path is still tracked for the host after the fault.
    pilot.update(&state(5.0, 3.0, -0.25, 0.0, 1.0));
    assert_eq!(pilot.cross_track_error(), -0.25);
}

#[test]
fn an_error_raised_in_a_rust_function_carries_the_calling_line() {
    let (_, fault, _) = first_update(
        "sandbox-rust-error",
        "  local p = biofish.path.new({ {0, 0} })\n  return nil",
        Limits::default(),
    );
    let fault = fault.unwrap();
    assert!(
        fault.contains("mission.lua:3:") && fault.contains("at least 2 waypoints"),
        "{fault}"
    );
}

#[test]
fn a_runaway_loop_is_stopped_within_its_instruction_budget() {
    let budget = 1_000_000;
    let limits = Limits {
        instructions_per_call: budget,
        ..Limits::default()
    };
    let (cmd, fault, log) = first_update(
        "sandbox-runaway",
        "  local i = 0\n  while true do\n    i = i + 1\n    if i % 10000 == 0 then biofish.log(i) end\n  end",
        limits,
    );
    assert_eq!(cmd, Some(fallback_command()));
    let fault = fault.unwrap();
    assert!(
        fault.contains("instruction budget of 1000000 exceeded"),
        "{fault}"
    );
    assert!(
        fault.contains("mission.lua:4:")
            || fault.contains("mission.lua:5:")
            || fault.contains("mission.lua:6:"),
        "{fault}"
    );
    // Every iteration executes at least 3 VM instructions (add, test, jump), so
    // a loop held to the budget counts to at most budget/3; one that ran at all
    // to a good part of it: at least a tenth of that.
    let last: i64 = log
        .iter()
        .filter_map(|m| m.parse().ok())
        .max()
        .expect("the loop logged");
    assert!(
        last <= budget / 3,
        "ran {last} iterations on a budget of {budget}"
    );
    assert!(last >= budget / 30, "stopped after only {last} iterations");
    assert!(HOOK_INTERVAL as i64 * 10 <= budget);
}

#[test]
fn a_runaway_loop_while_loading_is_a_load_error() {
    let dir = temp_dir("sandbox-runaway-load");
    write_files(&dir, &[("mission.lua", "while true do end")]);
    let e = load(&dir, Limits::default()).unwrap_err().to_string();
    assert!(
        e.contains("mission.lua:1: instruction budget of 20000000 exceeded"),
        "{e}"
    );
}

#[test]
fn a_memory_bomb_is_stopped_at_the_memory_limit() {
    let limit = 8 << 20;
    let limits = Limits {
        memory: limit,
        ..Limits::default()
    };
    let (cmd, fault, log) = first_update(
        "sandbox-bomb",
        "  local hoard = {}\n  while true do\n    hoard[#hoard + 1] = string.rep('x', 1 << 20) .. #hoard\n    biofish.log(#hoard)\n  end",
        limits,
    );
    assert_eq!(cmd, Some(fallback_command()));
    let fault = fault.unwrap();
    assert!(fault.contains("memory limit of 8 MiB exceeded"), "{fault}");
    assert!(fault.contains("mission.lua:"), "{fault}");
    // Each kept string is 1 MiB, so no more than 8 fit under the limit.
    let kept: usize = log.iter().filter_map(|m| m.parse().ok()).max().unwrap_or(0);
    assert!(kept < 8, "kept {kept} MiB under an 8 MiB limit");
}

#[test]
fn a_single_huge_allocation_is_refused() {
    let (cmd, fault, _) = first_update(
        "sandbox-huge",
        "  local s = string.rep('x', 1 << 30)\n  return { tail_root = 0.1 }",
        Limits::default(),
    );
    assert_eq!(cmd, Some(fallback_command()));
    let fault = fault.unwrap();
    assert!(
        fault.contains("mission.lua:") && fault.contains("memory limit of 32 MiB"),
        "{fault}"
    );
}

#[test]
fn an_invalid_command_disables_the_script_naming_the_limit() {
    let (cmd, fault, _) = first_update(
        "sandbox-command",
        "  return { tail_root = 2.0 }",
        Limits::default(),
    );
    assert_eq!(cmd, Some(fallback_command()));
    let fault = fault.unwrap();
    assert!(
        fault.contains("mission.lua:2:") && fault.contains("±60°"),
        "{fault}"
    );
}

#[test]
fn unknown_vehicle_fields_are_errors_naming_the_field() {
    let dir = temp_dir("sandbox-unknown-field");
    write_files(
        &dir,
        &[(
            "mission.lua",
            &format!("return {{ duration = 5, {WAYPOINTS}, guidance = {{ update = function() end }}, masss = 3 }}"),
        )],
    );
    let e = load(&dir, Limits::default()).unwrap_err().to_string();
    assert!(e.contains("masss"), "{e}");
    write_files(
        &dir,
        &[(
            "mission.lua",
            &format!(
                "return {{ duration = -5, {WAYPOINTS}, guidance = {{ update = function() end }} }}"
            ),
        )],
    );
    let e = load(&dir, Limits::default()).unwrap_err().to_string();
    assert!(e.contains("`duration`"), "{e}");
}

#[test]
fn pilots_share_no_globals() {
    let (_, mut a) = load_mission(
        "sandbox-pilot-a",
        &format!(
            "shared = 'a'\nreturn {{ duration = 5, {WAYPOINTS}, guidance = {{ update = function() \
             assert(shared == 'a') return {{ tail_root = 0.1 }} end }} }}"
        ),
    );
    let (_, mut b) = load_mission(
        "sandbox-pilot-b",
        &format!(
            "return {{ duration = 5, {WAYPOINTS}, guidance = {{ update = function() \
             assert(shared == nil, 'saw another pilot') return {{ tail_root = -0.1 }} end }} }}"
        ),
    );
    let s = state(0.0, 0.0, 0.0, 0.0, 1.0);
    assert!(a.update(&s).is_some() && b.update(&s).is_some());
    assert!(
        a.fault().is_none() && b.fault().is_none(),
        "{:?} {:?}",
        a.fault(),
        b.fault()
    );
}

#[test]
fn guidance_runs_on_simulation_time_samples_even_when_time_goes_back() {
    let (_, mut pilot) = load_mission(
        "sandbox-schedule",
        &format!(
            "return {{ duration = 5, sample_time = 0.5, {WAYPOINTS}, guidance = {{ update = \
             function(self, s) return {{ tail_root = s.t / 10 }} end }} }}"
        ),
    );
    let calls: Vec<bool> = [0.0, 0.25, 0.4999999999, 0.5, 0.75, 1.3, 1.4, 1.5, 0.2, 0.3]
        .iter()
        .map(|&t| pilot.update(&state(t, 0.0, 0.0, 0.0, 1.0)).is_some())
        .collect();
    assert_eq!(
        calls,
        [true, false, true, false, false, true, false, true, true, false]
    );
}
