//! User-facing parameters of a coupled run: one flat struct, SI units.

use serde::{Deserialize, Serialize};

use super::CouplingError;
use crate::check::{self, InvalidParameter};
use crate::dynamics::Integrator;
use crate::geometry::MIN_SKIN_PANELS;
use crate::hydro::{Amalgamation, NearBody, WakeSummation};

/// Smallest and largest internal time step, s.
pub const MIN_DT: f64 = 1e-5;
pub const MAX_DT: f64 = 0.05;
/// Largest initial speed, and largest ambient current, m/s.
pub const MAX_SPEED: f64 = 50.0;

/// How fluid loads and structure are coupled in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CouplingScheme {
    /// The fluid's added-mass matrix is solved together with the structure
    /// (the default; stable for any mass ratio).
    AddedMassImplicit,
    /// The seed's explicit staggered scheme (its ref. 23): loads lag one step.
    /// Unstable once the added mass exceeds the structural mass; kept for comparison.
    Explicit,
}

/// Skin-friction drag added to the inviscid loads.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "model")]
pub enum DragModel {
    /// No friction: the seed's inviscid model.
    Paper,
    /// ITTC-57 friction line on the wetted length times a form factor.
    Ittc57 {
        /// Form factor k on the flat-plate friction (>= 1).
        form_factor: f64,
        /// Kinematic viscosity of the fluid, m²/s.
        kinematic_viscosity: f64,
    },
}

/// Parameters of a coupled run. Unknown fields are an error when loaded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Vehicle mass, kg (seed: 10).
    pub mass: f64,
    /// Yaw inertia about the centre of mass, kg·m² (seed: 0.5).
    pub inertia: f64,
    /// Centre of mass behind the leading edge, as a fraction of chord (seed: 0.12).
    pub com_fraction: f64,
    /// Body length, m.
    pub chord: f64,
    /// Span that turns 2-D loads per unit span into forces, m. 0.1217 m makes the
    /// 10 kg NACA 0012 vehicle neutrally buoyant in water.
    pub span: f64,
    /// Fluid density, kg/m³.
    pub fluid_density: f64,
    /// Number of surface panels.
    pub panels: usize,
    /// Internal time step, s.
    pub dt: f64,
    /// Torsional stiffness of each tail joint, N·m/rad.
    pub tail_stiffness: f64,
    /// Torsional damping of each tail joint, N·m·s/rad.
    pub tail_damping: f64,
    /// Initial forward speed, m/s.
    pub initial_speed: f64,
    /// Initial heading (body pitch) in the inertial frame, rad.
    pub initial_heading: f64,
    /// Initial position of the leading edge, m.
    pub initial_x: f64,
    /// Initial position of the leading edge, m.
    pub initial_y: f64,
    /// Skin-friction model.
    pub drag: DragModel,
    /// Fluid–structure coupling scheme.
    pub coupling: CouplingScheme,
    /// Natural frequency of the servo that makes the actuated joints follow
    /// joint-angle setpoints, rad/s (critically damped).
    pub servo_frequency: f64,
    /// Time integrator of the structure. The default, the extrapolated
    /// midpoint (one flow solve a step, second order), and the other linearly
    /// implicit schemes treat the stiff tail springs implicitly; the explicit
    /// schemes (explicit and semi-implicit Euler, Heun, RK4) are unstable with the
    /// default tail (modes up to ~600 Hz) at any practical dt and are kept for
    /// soft tails and comparison.
    pub integrator: Integrator,
    /// How the wake is summed: the treecode (default) or `direct`, the O(N_w²)
    /// reference (see `hydro::treecode` and docs/performance.md).
    pub wake: WakeSummation,
    /// Far-wake amalgamation, distances in m (see `hydro::Amalgamation`; on
    /// by default, docs/performance.md gives what it costs in accuracy);
    /// `None` keeps every shed vortex. In a file: `amalgamation = false`,
    /// `true` or a table of its fields.
    #[serde(with = "crate::hydro::amalgamation_setting")]
    pub amalgamation: Option<Amalgamation>,
    /// What happens to a wake vortex convected into the body (see
    /// `hydro::near_body`): `reflect` (the default) moves it back out and
    /// logs the event, `error` stops the run. In a file or a mission table:
    /// `near_body = "reflect"` or `"error"`.
    pub near_body: NearBody,
    /// Uniform ambient current at the start, inertial x, m/s (default 0). It
    /// stays steady unless changed by `Simulation::set_current`; the vehicle
    /// starts at `initial_speed` through the water, i.e. with the current added.
    pub current_u: f64,
    /// Uniform ambient current at the start, inertial y, m/s (default 0).
    pub current_v: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            mass: 10.0,
            inertia: 0.5,
            com_fraction: 0.12,
            chord: 1.0,
            span: 0.1217,
            fluid_density: 1000.0,
            panels: 40,
            dt: 0.0025,
            tail_stiffness: 80.0,
            tail_damping: 2.6,
            initial_speed: 1.14,
            initial_heading: 0.0,
            initial_x: 0.0,
            initial_y: 0.0,
            drag: DragModel::Paper,
            coupling: CouplingScheme::AddedMassImplicit,
            servo_frequency: 40.0,
            integrator: Integrator::default(),
            wake: WakeSummation::default(),
            amalgamation: Some(Amalgamation::default()),
            near_body: NearBody::default(),
            current_u: 0.0,
            current_v: 0.0,
        }
    }
}

impl SimConfig {
    /// Checks every field; the error names the field and its limit.
    pub fn validate(&self) -> Result<(), CouplingError> {
        let positive = [
            ("mass", self.mass),
            ("inertia", self.inertia),
            ("chord", self.chord),
            ("span", self.span),
            ("dt", self.dt),
            ("servo_frequency", self.servo_frequency),
        ];
        for (name, value) in positive {
            check::positive(name, value)?;
        }
        let non_negative = [
            ("fluid_density", self.fluid_density),
            ("tail_stiffness", self.tail_stiffness),
            ("tail_damping", self.tail_damping),
            ("initial_speed", self.initial_speed),
        ];
        for (name, value) in non_negative {
            check::non_negative(name, value)?;
        }
        for (name, value) in [
            ("initial_heading", self.initial_heading),
            ("initial_x", self.initial_x),
            ("initial_y", self.initial_y),
            ("current_u", self.current_u),
            ("current_v", self.current_v),
        ] {
            check::finite(name, value)?;
        }
        check_current(self.current_u, self.current_v)?;
        // Bounds that keep a run meaningful: at least 20 steps per convective time
        // of the default vehicle, at most 1e5 steps per simulated second.
        if !(MIN_DT..=MAX_DT).contains(&self.dt) {
            return Err(invalid(
                "dt",
                self.dt,
                &format!("must lie in [{MIN_DT}, {MAX_DT}] s"),
            ));
        }
        if self.initial_speed > MAX_SPEED {
            return Err(invalid(
                "initial_speed",
                self.initial_speed,
                &format!("must be at most {MAX_SPEED} m/s"),
            ));
        }
        if !(self.com_fraction > 0.0 && self.com_fraction < 1.0) {
            return Err(invalid(
                "com_fraction",
                self.com_fraction,
                "must lie in (0, 1)",
            ));
        }
        check::ensure(
            self.panels >= MIN_SKIN_PANELS,
            "panels",
            self.panels,
            format!("must be at least {MIN_SKIN_PANELS}"),
        )?;
        if let DragModel::Ittc57 {
            form_factor,
            kinematic_viscosity,
        } = self.drag
        {
            check::at_least("drag.form_factor", form_factor, 1.0)?;
            check::positive("drag.kinematic_viscosity", kinematic_viscosity)?;
        }
        Ok(())
    }
}

/// A current is at most [`MAX_SPEED`] in magnitude.
pub(crate) fn check_current(u: f64, v: f64) -> Result<(), CouplingError> {
    let speed = u.hypot(v);
    if speed > MAX_SPEED {
        return Err(invalid(
            "current",
            speed,
            &format!("its speed must be at most {MAX_SPEED} m/s"),
        ));
    }
    Ok(())
}

fn invalid(name: &'static str, value: f64, limit: &str) -> CouplingError {
    InvalidParameter::new(name, value, limit).into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        SimConfig::default().validate().unwrap();
    }

    #[test]
    fn unknown_field_is_an_error() {
        let e = serde_json::from_str::<SimConfig>(r#"{"mass": 3.0, "colour": "red"}"#).unwrap_err();
        assert!(e.to_string().contains("colour"), "{e}");
    }

    #[test]
    fn bad_values_name_the_field() {
        let c = SimConfig {
            dt: -1.0,
            ..SimConfig::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("`dt`"));
        let c = SimConfig {
            mass: f64::NAN,
            ..SimConfig::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("`mass`"));
    }
}
