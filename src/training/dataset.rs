//! From a data folder's `samples.csv` to the data set of Eq. 40 or Eq. 42, and
//! the record of a training written beside the network.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::lm::{train, Dataset, TrainReport, TrainSettings};
use super::navigation::{AxesTrial, NavigationNetwork};
use super::store::{read_manifest, read_samples, Manifest};
use super::TrainingError;
use crate::control::Mlp;

/// Which network.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    /// θ_TEroot,i+1 = f(θ_TEroot,i, K_root, Δȳ) (Eq. 40).
    Navigation,
    /// θmax = h(ΔV, V) (Eq. 42).
    Acceleration,
}

impl Law {
    /// `navigation` or `acceleration`, the data folder's kind.
    pub fn kind(self) -> &'static str {
        match self {
            Law::Navigation => "navigation",
            Law::Acceleration => "acceleration",
        }
    }

    /// The samples.csv columns of the inputs and of the output, and the names
    /// the network file gives them.
    pub fn columns(
        self,
    ) -> (
        &'static [&'static str],
        &'static str,
        &'static [&'static str],
        &'static str,
    ) {
        match self {
            Law::Navigation => (
                &["theta_root", "k_root", "dy_bar_course"],
                "theta_root_next",
                &["theta_root", "k_root", "dy_bar"],
                "theta_root_next",
            ),
            Law::Acceleration => (
                &["delta_v", "speed"],
                "theta_max",
                &["delta_v", "speed"],
                "theta_max",
            ),
        }
    }
}

/// The data set of `law` from `dir/samples.csv` (navigation samples grouped by case).
pub fn dataset(law: Law, dir: &Path) -> Result<Dataset, TrainingError> {
    dataset_of(law, dir, None)
}

/// The navigation data set of `network`: the samples at its ΔT, with Δȳ in its axes.
pub fn navigation_dataset(
    dir: &Path,
    network: NavigationNetwork,
) -> Result<Dataset, TrainingError> {
    dataset_of(Law::Navigation, dir, Some(network))
}

fn dataset_of(
    law: Law,
    dir: &Path,
    network: Option<NavigationNetwork>,
) -> Result<Dataset, TrainingError> {
    let manifest = read_manifest(dir)?;
    if manifest.kind != law.kind() {
        return Err(TrainingError::Data {
            path: dir.join("manifest.json"),
            message: format!("holds {} data, not {}", manifest.kind, law.kind()),
        });
    }
    let path = dir.join("samples.csv");
    let (header, rows) = read_samples(&path)?;
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| TrainingError::Data {
                path: path.clone(),
                message: format!("no column `{name}`"),
            })
    };
    let (mut inputs, output, mut input_names, output_name) = law.columns();
    let mut keep: Box<dyn Fn(&[f64]) -> bool> = Box::new(|_| true);
    let dy;
    if let Some(net) = network {
        // Eq. 40's Δȳ in the network's axes, at its ΔT only.
        let (column, name) = net.axes.dy_column();
        dy = [
            [inputs[0], inputs[1], column],
            [input_names[0], input_names[1], name],
        ];
        (inputs, input_names) = (&dy[0], &dy[1]);
        let interval = col("interval")?;
        keep = Box::new(move |r| (r[interval] - net.interval).abs() < 1e-9);
    }
    let mut data = select_samples(&header, &rows, inputs, output, |r| keep(r)).map_err(|name| {
        TrainingError::Data {
            path: path.clone(),
            message: format!("no column `{name}`"),
        }
    })?;
    if let (true, Some(net)) = (data.targets.is_empty(), network) {
        return Err(TrainingError::Data {
            path,
            message: format!("no samples at interval {} s", net.interval),
        });
    }
    data.input_names = input_names.iter().map(|s| s.to_string()).collect();
    data.output_names = vec![output_name.to_string()];
    Ok(data)
}

/// The rows of a `samples.csv` (`header`, `rows`) that `keep` accepts as a data
/// set: the columns `inputs` in, `output` out, named after them, grouped by
/// the `case` column. `Err` names a column the header lacks.
pub fn select_samples(
    header: &[String],
    rows: &[Vec<f64>],
    inputs: &[&str],
    output: &str,
    keep: impl Fn(&[f64]) -> bool,
) -> Result<Dataset, String> {
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| name.to_string())
    };
    let ins: Vec<usize> = inputs.iter().map(|c| col(c)).collect::<Result<_, _>>()?;
    let (out, case) = (col(output)?, col("case")?);
    let rows: Vec<&Vec<f64>> = rows.iter().filter(|r| keep(r)).collect();
    Ok(Dataset {
        inputs: rows
            .iter()
            .map(|r| ins.iter().map(|&i| r[i]).collect())
            .collect(),
        targets: rows.iter().map(|r| vec![r[out]]).collect(),
        groups: rows.iter().map(|r| r[case] as usize).collect(),
        input_names: inputs.iter().map(|s| s.to_string()).collect(),
        output_names: vec![output.to_string()],
    })
}

/// What `biofish train` writes beside a network (`NAME.training.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingRecord {
    /// Which law.
    pub law: Law,
    /// The data folder's manifest (the simulation settings of the samples).
    pub data: Manifest,
    /// The training settings.
    pub settings: TrainSettings,
    /// The outcome, with the split of every sample.
    pub report: TrainReport,
    /// A navigation network's ΔT and Δȳ axes (none: every sample, velocity axes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<NavigationNetwork>,
    /// The axes tried for it and their errors (the lowest validation rms ships).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub axes_trials: Vec<AxesTrial>,
}

/// Trains `law` on the data in `dir`.
pub fn train_law(
    law: Law,
    dir: &Path,
    settings: &TrainSettings,
) -> Result<(Mlp, TrainingRecord), TrainingError> {
    let data = dataset(law, dir)?;
    let (mut mlp, report) = train(&data, settings)?;
    mlp.description = match law {
        Law::Navigation => "navigation law, Galls & Rediniotis 2007 Eq. 40: theta_root_next = f(theta_root, K_root, dy_bar); rad, Eq. 38 and 36 (velocity axes)".into(),
        Law::Acceleration => "acceleration law, Galls & Rediniotis 2007 Eq. 42: theta_max = h(dV, V); rad, m/s".into(),
    };
    let record = TrainingRecord {
        law,
        data: read_manifest(dir)?,
        settings: settings.clone(),
        report,
        navigation: None,
        axes_trials: Vec::new(),
    };
    Ok((mlp, record))
}

/// Trains the navigation network for one ΔT and Δȳ axes on the data in `dir`.
pub fn train_navigation(
    dir: &Path,
    network: NavigationNetwork,
    settings: &TrainSettings,
) -> Result<(Mlp, TrainingRecord), TrainingError> {
    let data = navigation_dataset(dir, network)?;
    let (mut mlp, report) = train(&data, settings)?;
    mlp.description = format!(
        "navigation law, Galls & Rediniotis 2007 Eq. 40, sampled every dT = {} s: theta_root_next = f(theta_root, K_root, dy_bar); rad, Eq. 38 and 36 ({} axes)",
        network.interval,
        network.axes.name()
    );
    let record = TrainingRecord {
        law: Law::Navigation,
        data: read_manifest(dir)?,
        settings: settings.clone(),
        report,
        navigation: Some(network),
        axes_trials: Vec::new(),
    };
    Ok((mlp, record))
}
