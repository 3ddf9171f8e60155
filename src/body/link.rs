//! Mass properties of the vehicle's rigid parts.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::BodyError;

/// One link of the camber-line chain (vertebra or tail segment).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// Joint-to-joint length, m.
    pub length: f64,
    /// kg.
    pub mass: f64,
    /// Centre of mass along the link from its proximal joint, m.
    pub com: f64,
    /// Rotational inertia about its centre of mass, kg·m².
    pub inertia: f64,
}

/// The floating base: payload and ballast carried rigidly in the body frame,
/// whose origin is the nose (joint 1). It has no skin: the fluid sees only the links.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseBody {
    /// kg.
    pub mass: f64,
    /// Centre of mass in body axes from the nose, m.
    pub com: Vector2<f64>,
    /// Rotational inertia about its centre of mass, kg·m².
    pub inertia: f64,
}

pub(crate) fn positive(field: String, value: f64) -> Result<(), BodyError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BodyError::field(field, value, "must be finite and > 0"))
    }
}

pub(crate) fn finite(field: String, value: f64) -> Result<(), BodyError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(BodyError::field(field, value, "must be finite"))
    }
}

impl Link {
    pub(crate) fn validate(&self, i: usize) -> Result<(), BodyError> {
        positive(format!("links[{i}].length"), self.length)?;
        positive(format!("links[{i}].mass"), self.mass)?;
        positive(format!("links[{i}].inertia"), self.inertia)?;
        finite(format!("links[{i}].com"), self.com)
    }
}

impl BaseBody {
    pub(crate) fn validate(&self) -> Result<(), BodyError> {
        positive("base.mass".into(), self.mass)?;
        positive("base.inertia".into(), self.inertia)?;
        finite("base.com[0]".into(), self.com.x)?;
        finite("base.com[1]".into(), self.com.y)
    }
}
