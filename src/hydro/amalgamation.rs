//! Far-wake amalgamation: neighbouring vortices far from the body merge into one.
//!
//! The wake is shed one vortex a step, a few millimetres apart, far closer than
//! the core radius; far downstream that resolution no longer matters to the
//! body. Two neighbours along the wake (consecutive in shedding order, so the
//! doublet chain of the body problem stays a chain) merge when
//!
//! - both lie farther than [`Amalgamation::min_distance`] from the body's centre,
//! - their separation is below [`Amalgamation::ratio`] times the nearer one's
//!   distance from it (the far wake is resolved in proportion to its distance,
//!   as a treecode resolves far clusters), and
//! - their circulations have the same sign (or one is zero).
//!
//! The merged vortex carries Γ = Γ_a + Γ_b at the Γ-weighted centroid and the
//! Γ-weighted mean velocity. For same-sign pairs the weights are positive, so
//! the centroid lies between the two and the total circulation (Kelvin's
//! theorem) and its first moment Σ Γ x (the wake's impulse) are both conserved,
//! to round-off; mixed-sign pairs, whose centroid would leave the segment and
//! whose |Γ|-weighted centroid would change the impulse, are never merged.
//! Each vortex merges at most once a pass, so the wake coarsens gradually.
//! A wake of length L then holds about ln(L / min_distance) / ratio vortices
//! beyond `min_distance` instead of growing by one a step.
//!
//! The defaults (1 m, 0.05) keep the 20 s default mission near 300 vortices
//! instead of 8 000 and cost under 0.1 % RMS in force and moment and under
//! 1 mm in the final pose on the reference maneuvers (docs/performance.md).
//!
//! Compare BEM-2D (Willis & Moored), which lumps the wake older than four
//! cycles into one element at the |Γ|-weighted centroid: that keeps the total
//! circulation but not the first moment of a mixed-sign wake.

use crate::check;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::{HydroError, PointVortex};

/// Parameters of the far-wake amalgamation, m (defaults for a 1 m body).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Amalgamation {
    /// Distance from the body's centre within which no vortex merges, m
    /// (default 1: about half a body length behind the tail of the 1 m vehicle).
    pub min_distance: f64,
    /// Largest separation of a merging pair, as a fraction of its distance
    /// from the body's centre (default 0.05).
    pub ratio: f64,
}

impl Default for Amalgamation {
    fn default() -> Self {
        Self {
            min_distance: 1.0,
            ratio: 0.05,
        }
    }
}

impl Amalgamation {
    /// Checks every field; the error names the field and its limit.
    pub fn validate(&self) -> Result<(), HydroError> {
        check::ensure(
            self.min_distance.is_finite() && self.min_distance > 0.0,
            "amalgamation.min_distance",
            self.min_distance,
            "must be finite and > 0",
        )?;
        check::ensure(
            self.ratio.is_finite() && self.ratio > 0.0 && self.ratio < 1.0,
            "amalgamation.ratio",
            self.ratio,
            "must lie in (0, 1)",
        )?;
        Ok(())
    }

    /// One pass over the wake (oldest first) with its velocities; merges pairs
    /// of neighbours as described in the module documentation, in place.
    /// The newest vortex never merges. Returns the number of merges.
    pub fn apply(
        &self,
        centre: &Vector2<f64>,
        vortices: &mut Vec<PointVortex>,
        velocities: &mut Vec<Vector2<f64>>,
    ) -> usize {
        debug_assert_eq!(vortices.len(), velocities.len());
        let n = vortices.len();
        if n < 3 {
            return 0;
        }
        let min2 = self.min_distance * self.min_distance;
        let ratio2 = self.ratio * self.ratio;
        let (mut w, mut merged, mut i) = (0, 0, 0);
        while i < n {
            let a = vortices[i];
            if i + 2 < n {
                let b = vortices[i + 1];
                let da = (a.position - centre).norm_squared();
                let db = (b.position - centre).norm_squared();
                let sep = (a.position - b.position).norm_squared();
                if a.gamma * b.gamma >= 0.0 && da.min(db) > min2 && sep < ratio2 * da.min(db) {
                    let g = a.gamma + b.gamma;
                    let (pos, vel) = if g != 0.0 {
                        (
                            (a.gamma * a.position + b.gamma * b.position) / g,
                            (a.gamma * velocities[i] + b.gamma * velocities[i + 1]) / g,
                        )
                    } else {
                        (
                            0.5 * (a.position + b.position),
                            0.5 * (velocities[i] + velocities[i + 1]),
                        )
                    };
                    vortices[w] = PointVortex {
                        position: pos,
                        gamma: g,
                    };
                    velocities[w] = vel;
                    w += 1;
                    i += 2;
                    merged += 1;
                    continue;
                }
            }
            vortices[w] = a;
            velocities[w] = velocities[i];
            w += 1;
            i += 1;
        }
        vortices.truncate(w);
        velocities.truncate(w);
        merged
    }
}

/// Serde form of an optional [`Amalgamation`] in a configuration: `false`
/// (off), `true` (on at the defaults) or a table of its fields (on). A missing
/// or null entry is off here; the configuration's own default decides when
/// the key is absent. Use with `#[serde(with = "…::amalgamation_setting")]`.
pub mod setting {
    use serde::de::{self, MapAccess, Visitor};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::Amalgamation;

    /// `false` for `None`, the table of fields for `Some`.
    pub fn serialize<S: Serializer>(
        value: &Option<Amalgamation>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        match value {
            Some(a) => a.serialize(serializer),
            None => serializer.serialize_bool(false),
        }
    }

    /// A bool, a table of fields or null.
    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Option<Amalgamation>, D::Error> {
        struct Setting;
        impl<'de> Visitor<'de> for Setting {
            type Value = Option<Amalgamation>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("true, false or a table of amalgamation parameters")
            }
            fn visit_bool<E: de::Error>(self, on: bool) -> Result<Self::Value, E> {
                Ok(on.then(Amalgamation::default))
            }
            fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(None)
            }
            fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(None)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
                d.deserialize_any(Setting)
            }
            fn visit_map<M: MapAccess<'de>>(self, map: M) -> Result<Self::Value, M::Error> {
                Amalgamation::deserialize(de::value::MapAccessDeserializer::new(map)).map(Some)
            }
        }
        deserializer.deserialize_any(Setting)
    }
}
