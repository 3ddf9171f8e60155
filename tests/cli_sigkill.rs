//! A mission run killed with SIGKILL leaves `trajectory.csv` readable up to its
//! last complete row: the CSV writer flushes every row as it is written
//! (`biofish::io::CsvWriter`), so only a row being written at the instant of
//! the kill can be cut short, and every row before it parses.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use biofish::mission::csv_columns;

/// Rows to wait for before the kill (the default mission writes 8001).
const ROWS_BEFORE_KILL: usize = 40;
/// A run that has not written them after this long is broken.
const PATIENCE: Duration = Duration::from_secs(300);

fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.lines().count())
        .unwrap_or(0)
}

#[test]
fn a_killed_run_leaves_every_complete_row_readable() {
    let out = std::env::temp_dir().join(format!("biofish-sigkill-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let csv = out.join("trajectory.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_biofish"))
        .args(["run", "--no-plots", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while lines(&csv) < ROWS_BEFORE_KILL + 1 {
        assert!(start.elapsed() < PATIENCE, "no rows written");
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let columns = csv_columns();
    let mut rows = text.split_inclusive('\n');
    assert_eq!(
        rows.next(),
        Some(format!("{}\n", columns.join(",")).as_str())
    );
    let complete: Vec<&str> = rows.filter(|r| r.ends_with('\n')).collect();
    assert!(
        complete.len() >= ROWS_BEFORE_KILL,
        "{} rows",
        complete.len()
    );
    let mut last_t = f64::NEG_INFINITY;
    for (i, row) in complete.iter().enumerate() {
        let values: Vec<f64> = row
            .trim_end()
            .split(',')
            .map(|v| v.parse().unwrap_or_else(|e| panic!("row {i}: {v}: {e}")))
            .collect();
        assert_eq!(values.len(), columns.len(), "row {i}");
        assert!(values[0] > last_t, "row {i}: time goes back");
        last_t = values[0];
    }
    // The run was killed mid-way: no summary, and fewer rows than a whole run.
    assert!(!out.join("summary.json").exists());
    assert!(complete.len() < 8001);
}
