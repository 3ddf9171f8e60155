//! One output schema: the committed generated files (docs/outputs.md, the LuaLS
//! `biofish.State` stub) are what the schema generates, the Lua state table holds
//! exactly the schema's Lua outputs, and the layering that keeps one home for
//! each piece holds (`io` knows no simulation, `scripting` writes no files).

mod scripting_support;

use std::path::{Path, PathBuf};

use biofish::outputs::{markdown_table, OUTPUTS};
use biofish::scripting::{state_stub, CONTEXT};
use scripting_support::*;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(repo(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn the_committed_output_table_is_the_schema() {
    assert!(
        read("docs/outputs.md").contains(&markdown_table()),
        "docs/outputs.md: the output table is stale: run `cargo xtask docs` and commit it"
    );
}

#[test]
fn the_committed_lua_state_stub_is_the_schema() {
    assert!(
        read("lua/types/biofish.lua").contains(&state_stub()),
        "lua/types/biofish.lua: the biofish.State class is stale: run `cargo xtask docs` and commit it"
    );
}

#[test]
fn the_lua_state_table_holds_the_schema_outputs_and_the_context() {
    let (_, mut pilot) = load_mission(
        "schema-lua-keys",
        "return { duration = 5, waypoints = { {0, 0}, {4, 0} },\n\
         guidance = { update = function(self, s)\n\
           local keys = {}\n\
           for k, v in pairs(s) do keys[#keys + 1] = k .. '=' .. type(v) end\n\
           table.sort(keys)\n\
           biofish.log(table.concat(keys, ' '))\n\
         end } }",
    );
    pilot.update(&state(0.0, 0.0, 0.0, 0.0, 1.0));
    let logged = pilot.take_log().pop().unwrap().message;
    let mut seen: Vec<&str> = logged.split(' ').collect();
    seen.sort();
    let mut expected: Vec<String> = OUTPUTS
        .iter()
        .filter(|s| s.sinks.lua)
        .map(|s| {
            let ty = match (s.is_indexed(), s.kind) {
                (true, _) => "table",
                (false, biofish::outputs::Kind::Boolean) => "boolean",
                _ => "number",
            };
            format!("{}={ty}", s.name)
        })
        .chain(CONTEXT.iter().map(|(name, ty, _)| {
            let ty = if *ty == "number" {
                "number"
            } else if *ty == "biofish.Path" {
                "userdata"
            } else {
                "table"
            };
            format!("{name}={ty}")
        }))
        .collect();
    expected.sort();
    assert_eq!(seen, expected);
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(sources(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files
}

fn importers(dir: &str, module: &str) -> Vec<String> {
    let needle = format!("crate::{module}");
    sources(&repo(dir))
        .into_iter()
        .filter(|f| {
            // Code, not the comments that point to a module.
            std::fs::read_to_string(f)
                .unwrap()
                .lines()
                .any(|l| !l.trim_start().starts_with("//") && l.contains(&needle))
        })
        .map(|f| f.display().to_string())
        .collect()
}

#[test]
fn io_knows_no_simulation_and_scripting_writes_no_results_files() {
    assert!(
        importers("src/io", "coupling").is_empty(),
        "{:?}",
        importers("src/io", "coupling")
    );
    for module in ["io", "mission"] {
        let found = importers("src/scripting", module);
        assert!(
            found.is_empty(),
            "scripting uses crate::{module}: {found:?}"
        );
    }
}
