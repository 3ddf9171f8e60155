//! Parameters of the flow solver: a plain struct, SI units, documented defaults.

use serde::{Deserialize, Serialize};

use super::{Amalgamation, HydroError, NearBody, WakeSummation};
use crate::check::{self, InvalidParameter};

/// Fluid and wake-model parameters. Unknown fields are an error when loaded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlowParams {
    /// Fluid density ρ, kg/m³ (default 1000, water).
    pub density: f64,
    /// Core radius δ of the desingularised (Krasny-blob) wake vortices, m
    /// (default 0.02, i.e. 2 % of the default 1 m chord). The induced velocity of a
    /// vortex Γ at distance r is Γ r / (2π (r² + δ²)). It should exceed the spacing of
    /// the shed vortices (≈ U Δt) so that the discrete sheet rolls up smoothly.
    pub core_radius: f64,
    /// Length of the element shed over a step (a uniform vortex sheet attached to
    /// the trailing edge, Basu & Hancock's shed element), as a fraction of the path
    /// of the trailing edge over that step (default 1). When committed, its
    /// circulation becomes one vortex at its midpoint.
    pub shed_fraction: f64,
    /// How the wake's self-induced velocity and its potential at the body are
    /// summed (default: the treecode at its default parameters, see
    /// [`super::treecode`]). States saved without this field load with the default.
    pub wake_summation: WakeSummation,
    /// Far-wake amalgamation (see [`Amalgamation`]); `None` keeps every shed vortex.
    pub amalgamation: Option<Amalgamation>,
    /// What the wake's convection does with a vortex it puts inside the body
    /// (see [`super::near_body`]): `Reflect` (the default) moves it back out
    /// and logs the event, `Error` stops with
    /// [`HydroError::VortexInsideBody`]. States saved without this field load
    /// with the default.
    pub near_body: NearBody,
}

impl Default for FlowParams {
    fn default() -> Self {
        Self {
            density: 1000.0,
            core_radius: 0.02,
            shed_fraction: 1.0,
            wake_summation: WakeSummation::default(),
            amalgamation: None,
            near_body: NearBody::default(),
        }
    }
}

impl FlowParams {
    /// Checks every field; the error names the field and its limit.
    pub fn validate(&self) -> Result<(), HydroError> {
        check::positive("density", self.density)?;
        check::positive("core_radius", self.core_radius)?;
        if !(self.shed_fraction.is_finite()
            && self.shed_fraction > 0.0
            && self.shed_fraction <= 1.0)
        {
            return Err(InvalidParameter::new(
                "shed_fraction",
                self.shed_fraction,
                "must lie in (0, 1]",
            )
            .into());
        }
        self.wake_summation.validate()?;
        if let Some(a) = &self.amalgamation {
            a.validate()?;
        }
        Ok(())
    }
}
