//! The acceleration training grid (the seed's Fig. 12): the C-start +θmax,
//! −θmax, +θmax/2, 0 over ΔTa from t = 0, from a straight glide at the starting
//! speed V, then a coast. Each case records ΔV = V_steady − V, V_steady the
//! mean speed over the last `average` s of the coast, and the speed at the end
//! of the maneuver (t = ΔTa). The network of Eq. 42 is trained on these the
//! other way round: θmax = h(ΔV, V).

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::history::{run, History};
use super::store::Experiment;
use super::TrainingError;
use crate::check;
use crate::control::FAST_START_LIMIT_DEG;
use crate::coupling::{SimConfig, SpineCommand};

/// Settings of the acceleration grid (the manifest's `settings`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccelerationSettings {
    /// Internal time step, s (seed: 0.0025).
    pub dt: f64,
    /// Surface panels (seed: 40).
    pub panels: usize,
    /// ΔTa, the whole C-start, s (seed: 2.0).
    pub dta: f64,
    /// Coast after the maneuver, s.
    pub coast: f64,
    /// The steady speed is the mean over this last part of the coast, s.
    pub average: f64,
    /// The θmax levels, degrees (seed: 20…80 by 20).
    pub theta_max_deg: Vec<f64>,
    /// The starting speeds, m/s (seed: 0.12…1.67 c/s by about 0.82, c = 1 m;
    /// default 16 levels over the same range, which the network needs to reach
    /// the seed's error, docs/training.md).
    pub initial_speeds: Vec<f64>,
}

impl Default for AccelerationSettings {
    fn default() -> Self {
        Self {
            dt: 0.0025,
            panels: 40,
            dta: 2.0,
            coast: 2.0,
            average: 0.5,
            theta_max_deg: vec![20.0, 40.0, 60.0, 80.0],
            initial_speeds: (0..16)
                .map(|k| 0.12 + (1.67 - 0.12) * k as f64 / 15.0)
                .collect(),
        }
    }
}

impl AccelerationSettings {
    /// Checks the settings; the error names the field.
    pub fn validate(&self) -> Result<(), TrainingError> {
        check::positive("dta", self.dta)?;
        check::positive("average", self.average)?;
        check::at_least("coast", self.coast, self.average)?;
        for (name, levels) in [
            ("theta_max_deg", &self.theta_max_deg),
            ("initial_speeds", &self.initial_speeds),
        ] {
            check::ensure(!levels.is_empty(), name, "[]", "at least one level")?;
        }
        for a in &self.theta_max_deg {
            check::in_range("theta_max_deg", *a, 0.0, FAST_START_LIMIT_DEG)?;
        }
        for v in &self.initial_speeds {
            check::non_negative("initial_speeds", *v)?;
        }
        self.config(0.0)
            .validate()
            .map_err(|e| TrainingError::Train(e.to_string()))
    }

    /// The simulation settings of a case starting at `speed`: the defaults, without amalgamation.
    pub fn config(&self, speed: f64) -> SimConfig {
        SimConfig {
            dt: self.dt,
            panels: self.panels,
            initial_speed: speed,
            // The seed keeps every shed vortex: no far-wake amalgamation, so the
            // grids do not change with that default.
            amalgamation: None,
            integrator: super::GRID_INTEGRATOR,
            ..SimConfig::default()
        }
    }

    /// (θmax in rad, V in m/s) of case `index` (V varies fastest).
    pub fn case(&self, index: usize) -> (f64, f64) {
        let n = self.initial_speeds.len();
        (
            self.theta_max_deg[index / n].to_radians(),
            self.initial_speeds[index % n],
        )
    }
}

/// What one acceleration case records.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccelerationRecord {
    /// The case's index in the grid.
    pub case: usize,
    /// θmax, rad.
    pub theta_max: f64,
    /// Starting speed V, m/s.
    pub speed: f64,
    /// Speed at the end of the maneuver (t = ΔTa), m/s.
    pub speed_end: f64,
    /// Mean speed over the last `average` s of the coast, m/s.
    pub speed_steady: f64,
    /// ΔV = speed_steady − speed, m/s.
    pub delta_v: f64,
    /// Per-step history.
    pub history: History,
    /// Why the simulation stopped early, if it did (no sample then).
    pub error: Option<String>,
}

/// Columns of the acceleration `samples.csv`, in order.
pub const ACCELERATION_COLUMNS: [&str; 6] = [
    "case",
    "theta_max",
    "speed",
    "speed_end",
    "speed_steady",
    "delta_v",
];

/// The acceleration grid as an [`Experiment`].
#[derive(Clone, Debug, PartialEq)]
pub struct AccelerationGrid {
    /// Its settings (validated).
    pub settings: AccelerationSettings,
}

impl AccelerationGrid {
    /// A grid from validated settings.
    pub fn new(settings: AccelerationSettings) -> Result<Self, TrainingError> {
        settings.validate()?;
        Ok(Self { settings })
    }
}

impl Experiment for AccelerationGrid {
    const KIND: &'static str = "acceleration";
    type Record = AccelerationRecord;

    fn settings(&self) -> Value {
        serde_json::to_value(&self.settings).expect("settings serialise")
    }

    fn n_cases(&self) -> usize {
        self.settings.theta_max_deg.len() * self.settings.initial_speeds.len()
    }

    fn run_case(&self, case: usize) -> AccelerationRecord {
        let s = &self.settings;
        let (theta_max, speed) = s.case(case);
        let command = SpineCommand::CStart {
            theta_max,
            duration: s.dta,
        };
        let (history, mut error) = run(s.config(speed), &[(0.0, command)], s.dta + s.coast);
        let end = history.index_at(s.dta);
        let from = history.index_at(s.dta + s.coast - s.average);
        let last = history.index_at(s.dta + s.coast);
        let (speed_end, speed_steady) = match (end, from, last) {
            (Some(e), Some(f), Some(l)) if error.is_none() => {
                let window = &history.speed[f..=l];
                (
                    history.speed[e],
                    window.iter().sum::<f64>() / window.len() as f64,
                )
            }
            _ => {
                error.get_or_insert_with(|| "the history does not reach the coast".into());
                (0.0, 0.0)
            }
        };
        AccelerationRecord {
            case,
            theta_max,
            speed,
            speed_end,
            speed_steady,
            delta_v: speed_steady - speed,
            history,
            error,
        }
    }

    fn columns(&self) -> Vec<String> {
        ACCELERATION_COLUMNS.iter().map(|c| c.to_string()).collect()
    }

    fn rows(&self, r: &AccelerationRecord) -> Vec<Vec<f64>> {
        if r.error.is_some() {
            return vec![];
        }
        vec![vec![
            r.case as f64,
            r.theta_max,
            r.speed,
            r.speed_end,
            r.speed_steady,
            r.delta_v,
        ]]
    }
}
