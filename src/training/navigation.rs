//! The navigation training grid (the seed's Fig. 10) and its reduction to the
//! inputs of Eqs. 36–40.
//!
//! Each case starts undeformed at `initial_speed` and ramps the tail root to
//! θ_(i−1) over ΔT4 from t = 0, to θ_i over ΔT4 from t = ΔT4, and to θ_(i+1)
//! over ΔT4 from t_i = 2 ΔT4, then holds it until t_i + ΔT3. The last ramp
//! lasts ΔT4 whatever the sampling interval, as the shipped navigation law
//! ramps every command over ΔT4; the response is sampled at several ΔT from
//! ΔT4 to ΔT3 inside that last interval, the range the seed says the law may be
//! sampled at. One sample per (case, ΔT):
//!
//! - K_root = (θ_i − θ_(i−1)) c / (V ΔT4), V the speed at t_i (Eq. 38);
//! - Δx̄, Δȳ: the centre of mass's displacement from t_i to t_i + ΔT in local
//!   axes at t_i, divided by V ΔT (Eq. 36), in body axes (the heading θ) and in
//!   velocity axes (the course), which the shipped law uses;
//! - Δθ_prev = θ(t_i) − θ(t_(i−1)) (Eq. 37 as written) and Δθ = θ(t_i + ΔT) − θ(t_i),
//!   the pitch change over the predicted interval (the one Fig. 11 relates to θ_(i+1)).

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::history::{run, History};
use super::store::Experiment;
use super::TrainingError;
use crate::check;
use crate::coupling::{SimConfig, SpineCommand};

/// Settings of the navigation grid (the manifest's `settings`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationSettings {
    /// Internal time step, s (seed: 0.0025).
    pub dt: f64,
    /// Surface panels (seed: 40).
    pub panels: usize,
    /// Starting speed, m/s (seed: 1.14 c/s with c = 1 m).
    pub initial_speed: f64,
    /// ΔT4, s (seed: 0.5).
    pub dt4: f64,
    /// ΔT3, s (seed: 1.5).
    pub dt3: f64,
    /// The levels each of θ_(i−1), θ_i, θ_(i+1) takes, degrees.
    pub angles_deg: Vec<f64>,
    /// The intervals ΔT after t_i at which the response is sampled, s (each in [ΔT4, ΔT3]).
    pub sample_intervals: Vec<f64>,
}

impl Default for NavigationSettings {
    fn default() -> Self {
        Self {
            dt: 0.0025,
            panels: 40,
            initial_speed: 1.14,
            dt4: 0.5,
            dt3: 1.5,
            angles_deg: (-3..=3).map(|k| 20.0 * k as f64).collect(),
            sample_intervals: vec![0.5, 0.75, 1.0, 1.25, 1.5],
        }
    }
}

impl NavigationSettings {
    /// Checks the settings; the error names the field.
    pub fn validate(&self) -> Result<(), TrainingError> {
        check::positive("dt4", self.dt4)?;
        check::at_least("dt3", self.dt3, self.dt4)?;
        check::ensure(
            !self.angles_deg.is_empty(),
            "angles_deg",
            "[]",
            "at least one level",
        )?;
        for a in &self.angles_deg {
            check::in_range("angles_deg", *a, -60.0, 60.0)?;
        }
        check::ensure(
            !self.sample_intervals.is_empty(),
            "sample_intervals",
            "[]",
            "at least one interval",
        )?;
        for s in &self.sample_intervals {
            check::in_range("sample_intervals", *s, self.dt4, self.dt3)?;
        }
        self.config()
            .validate()
            .map_err(|e| TrainingError::Train(e.to_string()))
    }

    /// The simulation settings of every case: the defaults, without amalgamation.
    pub fn config(&self) -> SimConfig {
        SimConfig {
            dt: self.dt,
            panels: self.panels,
            initial_speed: self.initial_speed,
            // The seed keeps every shed vortex: no far-wake amalgamation, so the
            // grids do not change with that default.
            amalgamation: None,
            integrator: super::GRID_INTEGRATOR,
            ..SimConfig::default()
        }
    }

    /// (θ_(i−1), θ_i, θ_(i+1)) of case `index`, rad (θ_(i+1) varies fastest).
    pub fn angles(&self, index: usize) -> [f64; 3] {
        let n = self.angles_deg.len();
        let level = |k: usize| self.angles_deg[k % n].to_radians();
        [level(index / (n * n)), level(index / n), level(index)]
    }
}

/// One reduced sample: a case seen at one ΔT (SI units, rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationSample {
    /// ΔT, s.
    pub interval: f64,
    /// θ_TEroot,i−1, rad.
    pub theta_root_prev: f64,
    /// θ_TEroot,i, rad.
    pub theta_root: f64,
    /// θ_TEroot,i+1, rad.
    pub theta_root_next: f64,
    /// V at t_i, m/s.
    pub speed: f64,
    /// V at t_i + ΔT, m/s.
    pub speed_next: f64,
    /// K_root (Eq. 38).
    pub k_root: f64,
    /// Δx̄ in body axes (Eq. 36).
    pub dx_bar: f64,
    /// Δȳ in body axes (Eq. 36).
    pub dy_bar: f64,
    /// Δx̄ in velocity axes.
    pub dx_bar_course: f64,
    /// Δȳ in velocity axes.
    pub dy_bar_course: f64,
    /// θ(t_i) − θ(t_i−1), rad (Eq. 37).
    pub dtheta_prev: f64,
    /// θ(t_i + ΔT) − θ(t_i), rad.
    pub dtheta: f64,
}

/// Columns of the navigation `samples.csv`, in order.
pub const NAVIGATION_COLUMNS: [&str; 14] = [
    "case",
    "interval",
    "theta_root_prev",
    "theta_root",
    "theta_root_next",
    "speed",
    "speed_next",
    "k_root",
    "dx_bar",
    "dy_bar",
    "dx_bar_course",
    "dy_bar_course",
    "dtheta_prev",
    "dtheta",
];

impl NavigationSample {
    /// The row of `samples.csv` for case `case`.
    pub fn row(&self, case: usize) -> Vec<f64> {
        vec![
            case as f64,
            self.interval,
            self.theta_root_prev,
            self.theta_root,
            self.theta_root_next,
            self.speed,
            self.speed_next,
            self.k_root,
            self.dx_bar,
            self.dy_bar,
            self.dx_bar_course,
            self.dy_bar_course,
            self.dtheta_prev,
            self.dtheta,
        ]
    }
}

/// What one navigation case records.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationRecord {
    /// The case's index in the grid.
    pub case: usize,
    /// Commanded θ_(i−1), θ_i, θ_(i+1), rad.
    pub angles: [f64; 3],
    /// The sample times t_(i−1), t_i, s.
    pub t_prev: f64,
    /// t_i, s.
    pub t_i: f64,
    /// The samples, one per ΔT (none if the simulation failed before).
    pub samples: Vec<NavigationSample>,
    /// Per-step history.
    pub history: History,
    /// Why the simulation stopped early, if it did.
    pub error: Option<String>,
}

/// The navigation grid as an [`Experiment`].
#[derive(Clone, Debug, PartialEq)]
pub struct NavigationGrid {
    /// Its settings (validated).
    pub settings: NavigationSettings,
}

impl NavigationGrid {
    /// A grid from validated settings.
    pub fn new(settings: NavigationSettings) -> Result<Self, TrainingError> {
        settings.validate()?;
        Ok(Self { settings })
    }
}

impl Experiment for NavigationGrid {
    const KIND: &'static str = "navigation";
    type Record = NavigationRecord;

    fn settings(&self) -> Value {
        serde_json::to_value(&self.settings).expect("settings serialise")
    }

    fn n_cases(&self) -> usize {
        self.settings.angles_deg.len().pow(3)
    }

    fn run_case(&self, case: usize) -> NavigationRecord {
        let s = &self.settings;
        let angles = s.angles(case);
        let commands: Vec<(f64, SpineCommand)> = angles
            .iter()
            .enumerate()
            .map(|(k, &angle)| {
                let cmd = SpineCommand::TailRoot {
                    angle,
                    ramp_time: s.dt4,
                };
                (k as f64 * s.dt4, cmd)
            })
            .collect();
        let (t_prev, t_i) = (s.dt4, 2.0 * s.dt4);
        let (history, error) = run(s.config(), &commands, t_i + s.dt3);
        let samples = s
            .sample_intervals
            .iter()
            .filter_map(|&interval| {
                sample(
                    &history,
                    angles,
                    (t_prev, t_i),
                    interval,
                    s.config().chord / s.dt4,
                )
            })
            .collect();
        NavigationRecord {
            case,
            angles,
            t_prev,
            t_i,
            samples,
            history,
            error,
        }
    }

    fn columns(&self) -> Vec<String> {
        NAVIGATION_COLUMNS.iter().map(|c| c.to_string()).collect()
    }

    fn rows(&self, record: &NavigationRecord) -> Vec<Vec<f64>> {
        record.samples.iter().map(|s| s.row(record.case)).collect()
    }
}

/// The sample at `t_i + interval`, if the history reaches it.
fn sample(
    h: &History,
    angles: [f64; 3],
    (t_prev, t_i): (f64, f64),
    interval: f64,
    chord_over_dt4: f64,
) -> Option<NavigationSample> {
    let (p, i, n) = (
        h.index_at(t_prev)?,
        h.index_at(t_i)?,
        h.index_at(t_i + interval)?,
    );
    let v = h.speed[i];
    let (dx, dy) = (h.x[n] - h.x[i], h.y[n] - h.y[i]);
    let local = |angle: f64| {
        let (s, c) = angle.sin_cos();
        (
            (c * dx + s * dy) / (v * interval),
            (-s * dx + c * dy) / (v * interval),
        )
    };
    let (dx_bar, dy_bar) = local(h.theta[i]);
    let (dx_bar_course, dy_bar_course) = local(h.course[i]);
    Some(NavigationSample {
        interval,
        theta_root_prev: angles[0],
        theta_root: angles[1],
        theta_root_next: angles[2],
        speed: v,
        speed_next: h.speed[n],
        k_root: (angles[1] - angles[0]) * chord_over_dt4 / v,
        dx_bar,
        dy_bar,
        dx_bar_course,
        dy_bar_course,
        dtheta_prev: h.theta[i] - h.theta[p],
        dtheta: h.theta[n] - h.theta[i],
    })
}

/// The axes Δȳ of Eq. 36 is measured in: those of the velocity at t_i (the
/// course) or of the body (its heading θ at t_i).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axes {
    /// x along the velocity (`dy_bar_course` in `samples.csv`, input `dy_bar`).
    Velocity,
    /// x along the body's heading (`dy_bar` in `samples.csv`, input `dy_bar_body`).
    Body,
}

impl Axes {
    /// `velocity` or `body`.
    pub fn name(self) -> &'static str {
        match self {
            Axes::Velocity => "velocity",
            Axes::Body => "body",
        }
    }

    /// The `samples.csv` column of Δȳ, and the name the network gives its input.
    pub fn dy_column(self) -> (&'static str, &'static str) {
        match self {
            Axes::Velocity => ("dy_bar_course", "dy_bar"),
            Axes::Body => ("dy_bar", "dy_bar_body"),
        }
    }
}

/// Which navigation network: Eq. 40 for one sampling interval ΔT, with Δȳ in
/// `axes`. The law samples the path at a fixed ΔT, and the same (θ_i, K_root,
/// Δȳ) needs a different θ_i+1 at another ΔT, so each ΔT has its own network
/// (docs/training.md: one network for every ΔT cannot go below 10.7° rms).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationNetwork {
    /// ΔT, s: the samples trained on, and the `sample_time` the network serves.
    pub interval: f64,
    /// The axes of Δȳ.
    pub axes: Axes,
}

impl NavigationNetwork {
    /// The network's file name under `lua/ann/`, `navigation_dt{ΔT}.json`
    /// (ΔT as Lua's `%g` writes it: 0.5, 0.75, 1, 1.25, 1.5), which
    /// `guidance.ann_navigation` loads for its `sample_time`.
    pub fn file_name(&self) -> String {
        format!("navigation_dt{}.json", self.interval)
    }

    /// The file of its training record beside it.
    pub fn record_name(&self) -> String {
        format!("navigation_dt{}.training.json", self.interval)
    }
}

/// One Δȳ axes tried for a navigation network, with its errors (the axes with
/// the lower validation rms ships).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxesTrial {
    /// The axes.
    pub axes: Axes,
    /// Errors on the training set.
    pub train: super::SetError,
    /// Errors on the validation set (the criterion).
    pub validation: super::SetError,
    /// Errors on the test set.
    pub test: super::SetError,
}

/// The navigation networks of the data in `dir`, one per sampling interval of
/// its grid: for each ΔT, Eq. 40 trained with Δȳ in velocity and in body axes
/// (same split and settings), the lower validation rms kept (velocity on a
/// tie); each record lists both trials. What `biofish train navigation` and
/// `biofish reproduce` ship.
pub fn train_navigation_networks(
    dir: &std::path::Path,
    settings: &super::TrainSettings,
) -> Result<Vec<(crate::control::Mlp, super::TrainingRecord)>, TrainingError> {
    train_navigation_networks_in(dir, settings, &[Axes::Velocity, Axes::Body])
}

/// [`train_navigation_networks`] with the Δȳ axes tried limited to `axes`.
pub fn train_navigation_networks_in(
    dir: &std::path::Path,
    settings: &super::TrainSettings,
    axes: &[Axes],
) -> Result<Vec<(crate::control::Mlp, super::TrainingRecord)>, TrainingError> {
    let manifest = super::read_manifest(dir)?;
    if manifest.kind != NavigationGrid::KIND {
        return Err(TrainingError::Data {
            path: dir.join("manifest.json"),
            message: format!("holds {} data, not navigation", manifest.kind),
        });
    }
    let grid: NavigationSettings =
        serde_json::from_value(manifest.settings).map_err(|e| TrainingError::Data {
            path: dir.join("manifest.json"),
            message: format!("not navigation settings: {e}"),
        })?;
    let mut out = Vec::new();
    for &interval in &grid.sample_intervals {
        let mut best: Option<(crate::control::Mlp, super::TrainingRecord)> = None;
        let mut trials = Vec::new();
        for &axes in axes {
            let network = NavigationNetwork { interval, axes };
            let (mlp, record) = super::train_navigation(dir, network, settings)?;
            let r = &record.report;
            trials.push(AxesTrial {
                axes,
                train: r.train,
                validation: r.validation,
                test: r.test,
            });
            if best
                .as_ref()
                .is_none_or(|b| r.validation.rms < b.1.report.validation.rms)
            {
                best = Some((mlp, record));
            }
        }
        let (mlp, mut record) =
            best.ok_or_else(|| TrainingError::Train("no Δȳ axes to try".into()))?;
        record.axes_trials = trials;
        out.push((mlp, record));
    }
    Ok(out)
}

/// Writes each network and its training record into `dir` under
/// [`NavigationNetwork::file_name`] and [`NavigationNetwork::record_name`];
/// returns the network files.
pub fn write_navigation_networks(
    dir: &std::path::Path,
    networks: &[(crate::control::Mlp, super::TrainingRecord)],
) -> Result<Vec<std::path::PathBuf>, TrainingError> {
    std::fs::create_dir_all(dir).map_err(|e| super::error::file_error(dir, e))?;
    let mut files = Vec::new();
    for (mlp, record) in networks {
        let network = record.navigation.ok_or_else(|| {
            TrainingError::Train("a navigation record without its interval and axes".into())
        })?;
        let file = dir.join(network.file_name());
        let text = serde_json::to_string_pretty(mlp).expect("a network serialises") + "\n";
        super::write_atomic(&file, &text)?;
        let rec = serde_json::to_string_pretty(record).expect("a record serialises") + "\n";
        super::write_atomic(&dir.join(network.record_name()), &rec)?;
        files.push(file);
    }
    Ok(files)
}
