//! A resumable folder of simulated cases: `manifest.json` (the experiment and its
//! settings), one `cases/NNNN.json` per finished case, and `samples.csv`, the
//! reduced samples of every finished case in case order.
//!
//! Each case file is written to a temporary name and renamed into place, so a
//! case file is either whole or absent: an interrupted run loses at most the cases
//! in flight, and a rerun computes only the missing ones. The manifest pins the
//! settings; a rerun with any setting changed is refused with the fields that
//! differ, so cases of two settings never mix. Cases are independent and
//! deterministic, so a resumed folder equals an uninterrupted one byte for byte.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::error::file_error;
use super::TrainingError;
use crate::io::CsvWriter;

/// The tag in a manifest's `format` field.
pub const MANIFEST_FORMAT: &str = "biofish-training-data-1";

/// A grid of independent simulated cases.
pub trait Experiment: Sync {
    /// `navigation` or `acceleration`.
    const KIND: &'static str;
    /// What one case records.
    type Record: Serialize + DeserializeOwned + Send;
    /// The settings, as written to the manifest.
    fn settings(&self) -> Value;
    /// Number of cases.
    fn n_cases(&self) -> usize;
    /// Runs case `index` (deterministic). A simulation failure is part of the
    /// record, not an error: the case is finished either way.
    fn run_case(&self, index: usize) -> Self::Record;
    /// Columns of `samples.csv`.
    fn columns(&self) -> Vec<String>;
    /// The reduced samples of one case, rows of `columns()`.
    fn rows(&self, record: &Self::Record) -> Vec<Vec<f64>>;
}

/// `manifest.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`MANIFEST_FORMAT`].
    pub format: String,
    /// The experiment, `navigation` or `acceleration`.
    pub kind: String,
    /// Number of cases of the grid.
    pub cases: usize,
    /// The settings every case was made with.
    pub settings: Value,
}

/// What a generation did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Generated {
    /// Cases in the grid.
    pub cases: usize,
    /// Cases computed by this call (the others were already in the folder).
    pub computed: usize,
}

/// The file of case `index` under `dir`.
pub fn case_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("cases").join(format!("{index:04}.json"))
}

/// Writes `text` to `path` atomically: a temporary file beside it, then a rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), TrainingError> {
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(|e| file_error(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| file_error(path, e))
}

/// Checks `dir`'s manifest against `exp`'s settings, or writes it if there is none.
pub fn open<E: Experiment>(exp: &E, dir: &Path) -> Result<(), TrainingError> {
    let cases = dir.join("cases");
    std::fs::create_dir_all(&cases).map_err(|e| file_error(&cases, e))?;
    let path = dir.join("manifest.json");
    let manifest = Manifest {
        format: MANIFEST_FORMAT.into(),
        kind: E::KIND.into(),
        cases: exp.n_cases(),
        settings: exp.settings(),
    };
    if path.exists() {
        let old = read_manifest(dir)?;
        if old.kind != manifest.kind {
            return Err(TrainingError::Data {
                path,
                message: format!(
                    "holds {} cases, not {} cases; use another folder",
                    old.kind, manifest.kind
                ),
            });
        }
        let differences = differences(&old.settings, &manifest.settings);
        if !differences.is_empty() {
            return Err(TrainingError::SettingsChanged {
                dir: dir.to_path_buf(),
                kind: old.kind,
                differences: differences.join(", "),
            });
        }
        return Ok(());
    }
    let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
    write_atomic(&path, &text)
}

/// Reads `dir/manifest.json`.
pub fn read_manifest(dir: &Path) -> Result<Manifest, TrainingError> {
    let path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&path).map_err(|e| file_error(&path, e))?;
    let m: Manifest = serde_json::from_str(&text).map_err(|e| TrainingError::Data {
        path: path.clone(),
        message: e.to_string(),
    })?;
    if m.format != MANIFEST_FORMAT {
        return Err(TrainingError::Data {
            path,
            message: format!("format {:?}, expected {MANIFEST_FORMAT:?}", m.format),
        });
    }
    Ok(m)
}

/// `field: old → new` for every settings field that differs.
fn differences(old: &Value, new: &Value) -> Vec<String> {
    match (old.as_object(), new.as_object()) {
        (Some(a), Some(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter()
                .filter(|k| a.get(*k) != b.get(*k))
                .map(|k| {
                    let show = |v: Option<&Value>| v.map_or("absent".into(), Value::to_string);
                    format!("{k}: {} → {}", show(a.get(k)), show(b.get(k)))
                })
                .collect()
        }
        _ if old != new => vec![format!("{old} → {new}")],
        _ => vec![],
    }
}

/// Reads a finished case, `None` if it is not there.
pub fn read_case<E: Experiment>(
    dir: &Path,
    index: usize,
) -> Result<Option<E::Record>, TrainingError> {
    let path = case_path(dir, index);
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| TrainingError::Data {
                path,
                message: format!("not a finished case ({e}); delete it to recompute it"),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(file_error(&path, e)),
    }
}

/// Runs every case of `exp` that `dir` does not hold yet on `jobs` threads
/// (0: rayon's default), calling `progress(done, total)` after each finished
/// case, then writes `samples.csv`. Stops at the first file error; cases
/// finished before it are kept.
pub fn generate<E: Experiment>(
    exp: &E,
    dir: &Path,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Generated, TrainingError> {
    open(exp, dir)?;
    let n = exp.n_cases();
    let missing: Vec<usize> = (0..n).filter(|&i| !case_path(dir, i).exists()).collect();
    let done = AtomicUsize::new(n - missing.len());
    progress(done.load(Ordering::SeqCst), n);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| TrainingError::Train(format!("thread pool: {e}")))?;
    pool.install(|| {
        missing.par_iter().try_for_each(|&i| {
            let record = exp.run_case(i);
            let text = serde_json::to_string(&record).expect("a record serialises");
            write_atomic(&case_path(dir, i), &text)?;
            progress(done.fetch_add(1, Ordering::SeqCst) + 1, n);
            Ok::<(), TrainingError>(())
        })
    })?;
    write_samples(exp, dir)?;
    Ok(Generated {
        cases: n,
        computed: missing.len(),
    })
}

/// Writes `dir/samples.csv` from the case files (atomically).
pub fn write_samples<E: Experiment>(exp: &E, dir: &Path) -> Result<(), TrainingError> {
    let path = dir.join("samples.csv");
    let tmp = dir.join(format!("samples.csv.tmp{}", std::process::id()));
    {
        let mut csv = CsvWriter::create(&tmp, &exp.columns())?;
        for i in 0..exp.n_cases() {
            let Some(record) = read_case::<E>(dir, i)? else {
                return Err(TrainingError::Data {
                    path: case_path(dir, i),
                    message: "missing".into(),
                });
            };
            for row in exp.rows(&record) {
                csv.row(&row)?;
            }
        }
    }
    std::fs::rename(&tmp, &path).map_err(|e| file_error(&path, e))
}

/// Reads a samples CSV: its header and rows.
pub fn read_samples(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), TrainingError> {
    let text = std::fs::read_to_string(path).map_err(|e| file_error(path, e))?;
    let bad = |message: String| TrainingError::Data {
        path: path.to_path_buf(),
        message,
    };
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| bad("empty".into()))?
        .split(',')
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for (n, line) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
        let row = row.map_err(|e| bad(format!("line {}: {e}", n + 2)))?;
        if row.len() != header.len() {
            return Err(bad(format!(
                "line {}: {} values for {} columns",
                n + 2,
                row.len(),
                header.len()
            )));
        }
        rows.push(row);
    }
    Ok((header, rows))
}
