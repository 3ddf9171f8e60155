//! The FMU's parameters: [`SimConfig`] plus what the FMU flattens out of it
//! (the drag model's enumeration and its coefficients) and the mission script.

use biofish::check::{self, InvalidParameter};
use biofish::coupling::{CouplingScheme, DragModel, SimConfig};
use biofish::dynamics::Integrator;
use serde::{Deserialize, Serialize};

use crate::error::FmuError;

/// Enumeration value of `drag_model`.
pub const DRAG_PAPER: i32 = 1;
pub const DRAG_ITTC57: i32 = 2;
/// Enumeration value of `coupling`.
pub const COUPLING_ADDED_MASS_IMPLICIT: i32 = 1;
pub const COUPLING_EXPLICIT: i32 = 2;
/// Enumeration values of `integrator`, in the order of [`INTEGRATORS`] (from 1).
pub const INTEGRATORS: [Integrator; 9] = [
    Integrator::ExplicitEuler,
    Integrator::SemiImplicitEuler,
    Integrator::Heun,
    Integrator::Rk4,
    Integrator::LinearlyImplicitMidpoint,
    Integrator::LinearlyImplicitEuler,
    Integrator::LinearlyImplicitMidpointStart,
    Integrator::PredictedMidpoint,
    Integrator::ExtrapolatedMidpoint,
];

/// Every parameter value of one instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Every `SimConfig` field but `drag` and `coupling`, which the fields below set.
    pub config: SimConfig,
    pub drag_model: i32,
    /// ITTC-57 form factor (used when `drag_model` = ittc57).
    pub drag_form_factor: f64,
    /// Kinematic viscosity, m²/s (used when `drag_model` = ittc57).
    pub drag_kinematic_viscosity: f64,
    pub coupling: i32,
    /// Structural time integrator: position in [`INTEGRATORS`] plus one.
    pub integrator: i32,
    /// Lua mission script in the FMU's resources; "" for none.
    pub mission_script: String,
    /// Interval of the body-and-wake snapshots, s; 0 records none.
    #[serde(default)]
    pub snapshot_interval: f64,
    /// The snapshot file (relative paths from the process's working
    /// directory); "" records none.
    #[serde(default)]
    pub snapshot_file: String,
}

impl Default for Parameters {
    /// The library's defaults throughout, the internal step included: the seed's
    /// Δt = 2.5 ms. With the far wake amalgamated its cost stays bounded, so the
    /// 20 s default experiment takes seconds of CPU at this step
    /// (docs/performance.md, "Defaults"); `dt` = 0.01 is for quick plumbing runs.
    fn default() -> Self {
        let config = SimConfig::default();
        let (drag_model, drag_form_factor, drag_kinematic_viscosity) = match config.drag {
            DragModel::Paper => (DRAG_PAPER, 1.25, 1.0e-6),
            DragModel::Ittc57 {
                form_factor,
                kinematic_viscosity,
            } => (DRAG_ITTC57, form_factor, kinematic_viscosity),
        };
        let coupling = match config.coupling {
            CouplingScheme::AddedMassImplicit => COUPLING_ADDED_MASS_IMPLICIT,
            CouplingScheme::Explicit => COUPLING_EXPLICIT,
        };
        let integrator = INTEGRATORS
            .iter()
            .position(|&i| i == config.integrator)
            .map_or(0, |i| i as i32 + 1);
        Self {
            config,
            drag_model,
            drag_form_factor,
            drag_kinematic_viscosity,
            coupling,
            integrator,
            mission_script: String::new(),
            snapshot_interval: 0.0,
            snapshot_file: String::new(),
        }
    }
}

impl Parameters {
    /// The simulation's configuration; the error names the parameter and its limit.
    pub fn to_config(&self) -> Result<SimConfig, FmuError> {
        let mut config = self.config.clone();
        config.drag = match self.drag_model {
            DRAG_PAPER => DragModel::Paper,
            DRAG_ITTC57 => DragModel::Ittc57 {
                form_factor: self.drag_form_factor,
                kinematic_viscosity: self.drag_kinematic_viscosity,
            },
            other => {
                return Err(InvalidParameter::new(
                    "drag_model",
                    other,
                    format!("must be {DRAG_PAPER} (paper) or {DRAG_ITTC57} (ittc57)"),
                )
                .into())
            }
        };
        config.coupling = match self.coupling {
            COUPLING_ADDED_MASS_IMPLICIT => CouplingScheme::AddedMassImplicit,
            COUPLING_EXPLICIT => CouplingScheme::Explicit,
            other => {
                return Err(InvalidParameter::new(
                    "coupling",
                    other,
                    format!(
                        "must be {COUPLING_ADDED_MASS_IMPLICIT} (added_mass_implicit) or {COUPLING_EXPLICIT} (explicit)"
                    ),
                )
                .into())
            }
        };
        config.integrator = usize::try_from(self.integrator - 1)
            .ok()
            .and_then(|i| INTEGRATORS.get(i).copied())
            .ok_or_else(|| {
                InvalidParameter::new(
                    "integrator",
                    self.integrator,
                    format!("must be 1 to {}", INTEGRATORS.len()),
                )
            })?;
        // The drag coefficients are checked even while unused, so that a bad
        // value is reported when it is set, not when the model is switched.
        check::at_least("drag_form_factor", self.drag_form_factor, 1.0)?;
        check::positive("drag_kinematic_viscosity", self.drag_kinematic_viscosity)?;
        check::ensure(
            self.snapshot_interval.is_finite() && self.snapshot_interval >= 0.0,
            "snapshot_interval",
            self.snapshot_interval,
            "must be finite and >= 0 s (0: no snapshots)",
        )?;
        config.validate()?;
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_give_the_library_defaults_and_the_seeds_time_step() -> Result<(), FmuError> {
        let config = Parameters::default().to_config()?;
        assert_eq!(config, SimConfig::default());
        assert_eq!(config.dt, 0.0025);
        Ok(())
    }

    #[test]
    fn bad_enumeration_values_name_the_parameter() {
        let p = Parameters {
            drag_model: 7,
            ..Parameters::default()
        };
        assert!(p
            .to_config()
            .unwrap_err()
            .to_string()
            .contains("`drag_model` = 7"));
        let p = Parameters {
            coupling: 0,
            ..Parameters::default()
        };
        assert!(p
            .to_config()
            .unwrap_err()
            .to_string()
            .contains("`coupling` = 0"));
    }

    #[test]
    fn a_negative_snapshot_interval_names_the_parameter() {
        let p = Parameters {
            snapshot_interval: -0.1,
            ..Parameters::default()
        };
        assert!(p
            .to_config()
            .unwrap_err()
            .to_string()
            .contains("`snapshot_interval` = -0.1"));
    }

    #[test]
    fn ittc57_carries_its_coefficients() {
        let p = Parameters {
            drag_model: DRAG_ITTC57,
            drag_form_factor: 1.3,
            ..Parameters::default()
        };
        let c = p.to_config().unwrap();
        assert_eq!(
            c.drag,
            DragModel::Ittc57 {
                form_factor: 1.3,
                kinematic_viscosity: 1.0e-6
            }
        );
    }
}
