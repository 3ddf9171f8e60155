//! The hostile-script corpus (`tests/hostile/*.lua`) run through `biofish run`:
//! every script that misbehaves is disabled with its `file:line: message`,
//! the vehicle flies on under the fallback command to the end of the run and
//! every file is written; a script that misbehaves while loading is refused
//! with its `file:line: message`. Nothing hangs.
//!
//! Each script states what it does and what is expected in its first lines:
//! `-- expect: a|b` (the fault contains one of the alternatives, or `none`), or
//! `-- expect-load: a` (the load fails with it). The same corpus runs through
//! BioFish.fmu in `tests/python/test_hostile.py`.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use biofish::mission::csv_columns;

/// Simulated time of each run, s.
const DURATION: &str = "0.3";
/// A run still going after this long is a hang (a run takes about a second).
const HANG: Duration = Duration::from_secs(120);

enum Expect {
    None,
    Fault(Vec<String>),
    Load(Vec<String>),
}

fn corpus() -> Vec<(PathBuf, Expect)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hostile");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lua"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let line = |key: &str| {
                text.lines()
                    .find_map(|l| l.strip_prefix(key))
                    .map(|v| v.trim().split('|').map(str::to_string).collect::<Vec<_>>())
            };
            let expect = match (line("-- expect:"), line("-- expect-load:")) {
                (Some(v), None) if v == ["none"] => Expect::None,
                (Some(v), None) => Expect::Fault(v),
                (None, Some(v)) => Expect::Load(v),
                _ => panic!(
                    "{}: needs one `-- expect:` or `-- expect-load:` line",
                    path.display()
                ),
            };
            assert!(
                text.starts_with("-- hostile: "),
                "{}: first line `-- hostile: what it does`",
                path.display()
            );
            (path, expect)
        })
        .collect()
}

/// Runs `biofish run` and returns (success, stderr), failing on a hang.
fn run(mission: &Path, out: &Path) -> (bool, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_biofish"))
        .args(["run", "--no-plots", "--duration", DURATION, "--out"])
        .arg(out)
        .arg(mission)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.success(), err);
        }
        if start.elapsed() > HANG {
            let _ = child.kill();
            panic!("{}: biofish run hangs", mission.display());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A script that exhausts its instruction budget on an idle machine may hit the
/// per-call wall-clock watchdog first on a loaded one: both limits contain it.
fn budget_or_watchdog(words: &[String], fault: &str) -> bool {
    words.iter().any(|w| w == "instruction budget") && fault.contains("(watchdog)")
}

fn located_at(text: &str, file: &str) -> bool {
    text.split(&format!("{file}:")).skip(1).any(|rest| {
        rest.split(':')
            .next()
            .is_some_and(|n| n.parse::<u32>().is_ok())
    })
}

#[test]
fn every_hostile_script_is_contained_and_the_run_completes() {
    let out_root = std::env::temp_dir().join(format!("biofish-hostile-{}", std::process::id()));
    let columns = csv_columns();
    let ok_col = columns.iter().position(|c| c == "script_ok").unwrap();
    let t_col = columns.iter().position(|c| c == "t").unwrap();
    let corpus = corpus();
    assert!(corpus.len() >= 20, "{} hostile scripts", corpus.len());
    for (path, expect) in &corpus {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let out = out_root.join(name.trim_end_matches(".lua"));
        let (success, stderr) = run(path, &out);
        if let Expect::Load(words) = expect {
            assert!(!success, "{name}: the load should fail");
            assert!(
                words.iter().any(|w| stderr.contains(w.as_str())) && located_at(&stderr, &name),
                "{name}: {stderr}"
            );
            continue;
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let fault = summary["script_fault"].as_str();
        match expect {
            Expect::None => {
                assert!(success && fault.is_none(), "{name}: {fault:?} {stderr}")
            }
            Expect::Fault(words) => {
                let fault = fault.unwrap_or_else(|| panic!("{name}: not disabled"));
                assert!(
                    words.iter().any(|w| fault.contains(w.as_str()))
                        || budget_or_watchdog(words, fault),
                    "{name}: {fault}"
                );
                assert!(located_at(fault, &name), "{name}: no file:line in {fault}");
                assert!(!success, "{name}: a fault exits non-zero");
            }
            Expect::Load(_) => unreachable!(),
        }
        assert!(summary["simulation_error"].is_null(), "{name}: {summary}");
        // The run reached its end and every row of the CSV is complete.
        let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
        let rows: Vec<Vec<&str>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert!(rows.iter().all(|r| r.len() == columns.len()), "{name}");
        let last = rows.last().unwrap();
        let t_end: f64 = last[t_col].parse().unwrap();
        assert!((t_end - 0.3).abs() < 1e-6, "{name}: ended at t = {t_end}");
        let expected_ok = if matches!(expect, Expect::None) {
            1.0
        } else {
            0.0
        };
        assert_eq!(last[ok_col].parse::<f64>().unwrap(), expected_ok, "{name}");
    }
}
