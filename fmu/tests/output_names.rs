//! One name per quantity: the command line's mission CSV, the Lua `state` table
//! and BioFish.fmu's outputs carry the output schema's names, and under one name
//! the three read the same value of the same mission at the same time.

use std::collections::BTreeMap;
use std::path::PathBuf;

use biofish::mission::{run_mission, RunObserver, RunOptions};
use biofish::outputs::{Kind, OUTPUTS};
use biofish::scripting::{LogEntry, Mission, MissionSource, ModuleRoot, Pilot};
use biofish_fmu::instance::{Instance, InstantiateArgs};
use biofish_fmu::logger::Logger;
use biofish_fmu::variables::{vr_of, Type, VARIABLES};
use biofish_fmu::{model_description, Status};

/// Steers once at t = 0; at every sample it logs each state field (arrays as
/// `name[i]`) and keeps its command, so the outputs it sees are the ones recorded.
const MISSION: &str = r#"
local G = { first = true }
function G:update(s)
  local lines = {}
  for k, v in pairs(s) do
    if type(v) == "number" then
      lines[#lines + 1] = k .. "=" .. (math.type(v) == "integer" and tostring(v) or string.format("%.17g", v))
    elseif type(v) == "boolean" then
      lines[#lines + 1] = k .. "=" .. tostring(v)
    elseif type(v) == "table" and #v > 0 and type(v[1]) == "number" then
      for i, x in ipairs(v) do lines[#lines + 1] = string.format("%s[%d]=%.17g", k, i, x) end
    end
  end
  table.sort(lines)
  biofish.log(table.concat(lines, " "))
  if self.first then
    self.first = false
    return { tail_root = 0.2, ramp_time = 0.5 }
  end
end
return { name = "names", duration = 0.1, sample_time = 0.05, dt = 0.01,
         waypoints = { {0, 0}, {10, 1} }, guidance = G }
"#;

const T: f64 = 0.05;

struct Logs(Vec<LogEntry>);

impl RunObserver for Logs {
    fn log(&mut self, entry: &LogEntry) {
        self.0.push(entry.clone());
    }
}

fn mission_file() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biofish-output-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("names.lua");
    std::fs::write(&file, MISSION).unwrap();
    file
}

/// The CLI's CSV row at `T` and the Lua state logged at `T`, by name.
fn cli_and_lua(file: &PathBuf) -> (BTreeMap<String, f64>, BTreeMap<String, String>) {
    let (mission, mut pilot): (Mission, Pilot) = Pilot::load_with(
        MissionSource::File(file.clone()),
        vec![ModuleRoot::Shipped],
        Default::default(),
    )
    .unwrap();
    let out_dir = file.parent().unwrap().join("out");
    let mut logs = Logs(Vec::new());
    let options = RunOptions {
        out_dir,
        plots: false,
        snapshots: None,
    };
    let report = run_mission(&mission, &mut pilot, &options, &mut logs).unwrap();
    assert!(report.summary.script_fault.is_none());
    let text = std::fs::read_to_string(&report.csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let row = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .find(|r| (r[0] - T).abs() < 1e-9)
        .unwrap();
    let csv = header.into_iter().zip(row).collect();
    let entry = logs.0.iter().find(|e| (e.t - T).abs() < 1e-9).unwrap();
    let lua = entry
        .message
        .split(' ')
        .map(|kv| {
            let (k, v) = kv.split_once('=').unwrap();
            (k.to_string(), v.to_string())
        })
        .collect();
    (csv, lua)
}

/// The FMU's outputs at `T`, flying the same mission, by name.
fn fmu(file: &PathBuf) -> BTreeMap<String, f64> {
    let guid = model_description::guid();
    let mut inst = Instance::instantiate(
        InstantiateArgs {
            name: Some("names"),
            fmu_type: 1,
            guid: Some(&guid),
            resource_location: None,
        },
        Logger::silent(),
    )
    .unwrap();
    let script = file.to_str().unwrap();
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    // The mission's dt is the vehicle's business: the FMU's parameter sets it.
    assert_eq!(inst.set_real(&[vr_of("dt").unwrap()], &[0.01]), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        inst.set_string(&[vr_of("mission_script").unwrap()], &[script]),
        Status::Ok
    );
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(inst.do_step(0.0, T), Status::Ok);
    let mut values = BTreeMap::new();
    for (vr, v) in VARIABLES.iter().enumerate().filter(|(_, v)| v.is_output()) {
        let vr = vr as u32;
        let x = match v.ty() {
            Type::Real => {
                let mut x = [0.0];
                assert_eq!(inst.get_real(&[vr], &mut x), Status::Ok);
                x[0]
            }
            _ => {
                let mut n = [0];
                assert_eq!(inst.get_integer(&[vr], &mut n), Status::Ok);
                f64::from(n[0])
            }
        };
        values.insert(v.name.to_string(), x);
    }
    values
}

fn close(a: f64, b: f64) -> bool {
    // Identical loops; the FMU's sub-steps land on t + h and may differ from
    // dt in the last bits, which five steps do not amplify beyond this.
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn the_cli_csv_the_lua_state_and_the_fmu_share_names_and_values() {
    let file = mission_file();
    let (csv, lua) = cli_and_lua(&file);
    let fmu = fmu(&file);
    let mut compared = 0;
    for spec in OUTPUTS {
        for i in 0..spec.len {
            let name = spec.element_name(i);
            let in_csv = csv.get(&name);
            assert_eq!(in_csv.is_some(), spec.sinks.csv, "{name} in the CSV");
            assert_eq!(lua.contains_key(&name), spec.sinks.lua, "{name} in Lua");
            assert_eq!(fmu.contains_key(&name), spec.sinks.fmu, "{name} in the FMU");
            let Some(&x) = in_csv else { continue };
            if let Some(text) = lua.get(&name) {
                let seen = match spec.kind {
                    Kind::Boolean => f64::from(u8::from(text == "true")),
                    Kind::Index => text.parse::<f64>().unwrap() - 1.0,
                    Kind::Real | Kind::Integer => text.parse().unwrap(),
                };
                assert!(close(x, seen), "{name}: CSV {x}, Lua {text}");
                compared += 1;
            }
            if let Some(&y) = fmu.get(&name) {
                assert!(close(x, y), "{name}: CSV {x}, FMU {y}");
                compared += 1;
            }
        }
    }
    // Nothing beyond the schema (Lua's mission context aside).
    let lua_extra: Vec<&String> = lua
        .keys()
        .filter(|k| {
            let base = k.split('[').next().unwrap();
            biofish::outputs::spec(base).is_none() && base != "sample_time"
        })
        .collect();
    assert!(lua_extra.is_empty(), "{lua_extra:?}");
    assert_eq!(csv.len(), biofish::outputs::Record::Mission.columns().len());
    assert!(compared > 60, "{compared} values compared");
    // The mission did act: the tail root is on its way to 0.2 rad.
    assert!(csv["tail_root_angle"] > 1e-4, "{}", csv["tail_root_angle"]);
    assert_eq!(fmu["waypoint_index"], 1.0);
}
