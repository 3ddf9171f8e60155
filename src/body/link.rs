//! Mass properties of the vehicle's rigid parts.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::BodyError;
use crate::check;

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

impl Link {
    pub(crate) fn validate(&self, i: usize) -> Result<(), BodyError> {
        check::positive(format!("links[{i}].length"), self.length)?;
        check::positive(format!("links[{i}].mass"), self.mass)?;
        check::positive(format!("links[{i}].inertia"), self.inertia)?;
        check::finite(format!("links[{i}].com"), self.com)?;
        Ok(())
    }
}

impl BaseBody {
    pub(crate) fn validate(&self) -> Result<(), BodyError> {
        check::positive("base.mass", self.mass)?;
        check::positive("base.inertia", self.inertia)?;
        check::finite("base.com[0]", self.com.x)?;
        check::finite("base.com[1]", self.com.y)?;
        Ok(())
    }
}
