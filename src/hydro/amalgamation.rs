//! Far-wake amalgamation: neighbouring vortices far from the body merge into
//! one, and so do neighbours whose merge changes the flow negligibly.
//!
//! The wake is shed one vortex a step, a few millimetres apart, far closer than
//! the core radius; far downstream that resolution no longer matters to the
//! body. Two neighbours along the wake (consecutive in shedding order, so the
//! doublet chain of the body problem stays a chain) merge by one of two rules.
//!
//! **Far rule** (exact in Γ and Σ Γ x). They merge when
//!
//! - both lie farther than [`Amalgamation::min_distance`] from the body's
//!   bounding box,
//! - their separation is below [`Amalgamation::ratio`] times the nearer one's
//!   distance from that box (the far wake is resolved in proportion to its
//!   distance from the body, as a treecode resolves far clusters), and
//! - their circulations have the same sign (or one is zero).
//!
//! The merged vortex carries Γ = Γ_a + Γ_b at the Γ-weighted centroid and the
//! Γ-weighted mean velocity. For same-sign pairs the weights are positive, so
//! the centroid lies between the two and the total circulation (Kelvin's
//! theorem) and its first moment Σ Γ x (the wake's impulse) are both conserved,
//! to round-off. Mixed-sign pairs are left to the second rule: their centroid
//! would leave the segment (and go to infinity as Γ_a + Γ_b → 0), and their
//! |Γ|-weighted centroid would change the impulse by 2|Γ_weak|/(1 + s)·d
//! (s = |Γ_weak/Γ_strong|), physically.
//!
//! The distance is measured from the box, not from a centre, so that the rule
//! means the same for a body of any length and shape: a pair merging at a
//! distance r from the box is at least r from every panel, and its merge
//! (which keeps Γ and Σ Γ x) changes the velocity there by a quadrupole,
//! below |Γ_a Γ_b/(Γ_a + Γ_b)| d²/(2π r³) ≤ (ratio²/4)·|Γ_a + Γ_b|/(2π r) for
//! a separation d < ratio·r: 1/1600 of the pair's own velocity there at the
//! default ratio.
//!
//! **Negligible rule** (anywhere but the newest vortex, any signs). A pair
//! whose weaker vortex has
//!
//! ```text
//! |Γ_weak| < ε · Γ_ref,   Γ_ref = max_k |μ_k| + Σ_j |Γ_j|,   ε = Amalgamation::negligible (1e-12)
//! ```
//!
//! with μ_k the body's surface potential of the step (the flow's own potential
//! scale, which the caller passes) and Σ|Γ_j| the wake's, merges into one
//! vortex Γ_a + Γ_b **at the stronger one's position, with its velocity**.
//! Its effect is bounded exactly, whatever the distance: the merge removes
//! Γ_weak from x_weak and adds it at x_strong (separation d), so
//!
//! - the potential changes anywhere by Γ_weak·α/2π, α the angle the segment
//!   subtends there (|α| < π away from the segment; the chain's branch cut
//!   moves only across the triangle of the removed node and its neighbours),
//!   i.e. by less than |Γ_weak|/2 < ε Γ_ref/2;
//! - the blob velocity changes anywhere by less than
//!   min(2 max|K_δ|, d max|∇K_δ|)·|Γ_weak| = |Γ_weak| min(1/(2πδ), d/(2πδ²)),
//!   and at a distance r ≫ d by |Γ_weak| d/(2πr²) (a dipole);
//! - the first moment Σ Γ x changes by |Γ_weak| d, the least any point of the
//!   segment gives (at distance t·d from x_strong it is (|Γ_weak| + t|Γ_a + Γ_b|)d);
//! - Σ Γ is conserved to round-off, as by the far rule.
//!
//! Every merge removes a vortex, so a run of S steps makes fewer than S of
//! them and the potential moves by less than S ε Γ_ref,max/2 in all (8000
//! steps: 4e-9 of Γ_ref). A vortex whose circulation is below 1e-12 of the
//! flow's potential scale is a round-off residue: a straight, mirror-symmetric
//! glide sheds |Γ| ~ 1e-16 m²/s of alternating sign each step (μ ~ 0.1 m²/s),
//! which the far rule never merges; this rule collapses such a wake to a few
//! vortices, a pair of them a step. A swimming body's shed vortices carry
//! 1e-4–1e-2 of Γ_ref, 8 orders and more above the threshold, so its reverse
//! Kármán street, mixed signs included, merges by the far rule only (a vortex
//! shed exactly at a zero crossing of Γ may fall under ε Γ_ref and merge: by
//! the bounds above that changes nothing above 1e-12 of the flow). A wake
//! that is all round-off behind a body whose own potential is round-off too
//! (nothing moves) has no scale to be negligible against, and stays as it is.
//!
//! Each vortex merges at most once a pass, so the wake coarsens gradually.
//! A wake of length L then holds about ln(L / min_distance) / ratio vortices
//! beyond `min_distance` instead of growing by one a step.
//!
//! The defaults (0.1 m, 0.05, 1e-12) keep the 20 s default mission near 130
//! vortices instead of 8 000 and cost under 0.05 % RMS in force and moment and
//! under 0.2 mm in the final pose on the reference maneuvers
//! (docs/performance.md).
//!
//! Compare BEM-2D (Willis & Moored), which lumps the wake older than four
//! cycles into one element at the |Γ|-weighted centroid: that keeps the total
//! circulation but not the first moment of a mixed-sign wake.

use crate::check;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::{HydroError, PointVortex};

/// The axis-aligned bounding box of a body, m: the far rule's distances are
/// measured from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyBox {
    /// The lower-left corner (least x and y of the body's nodes).
    pub lo: Vector2<f64>,
    /// The upper-right corner (greatest x and y).
    pub hi: Vector2<f64>,
}

impl BodyBox {
    /// The centre of the box.
    pub fn centre(&self) -> Vector2<f64> {
        0.5 * (self.lo + self.hi)
    }

    /// The squared distance from `p` to the box (0 inside it).
    pub fn distance_squared(&self, p: &Vector2<f64>) -> f64 {
        let dx = (self.lo.x - p.x).max(p.x - self.hi.x).max(0.0);
        let dy = (self.lo.y - p.y).max(p.y - self.hi.y).max(0.0);
        dx * dx + dy * dy
    }
}

/// Parameters of the far-wake amalgamation, m (defaults for a 1 m body).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Amalgamation {
    /// Distance from the body's bounding box within which no vortex merges by
    /// the far rule, m (default 0.1: a tenth of the 1 m vehicle's length).
    pub min_distance: f64,
    /// Largest separation of a pair merging by the far rule, as a fraction of
    /// the nearer one's distance from the body's bounding box (default 0.05).
    pub ratio: f64,
    /// Largest circulation of the weaker vortex of a pair that merges
    /// anywhere and whatever the signs, as a fraction of the flow's
    /// potential scale (the body's largest |μ| plus the wake's Σ|Γ|):
    /// default 1e-12 ([`Amalgamation::NEGLIGIBLE`]); 0 turns the rule off.
    pub negligible: f64,
    /// Where the far rule's distances are measured from: the body's bounding
    /// box (the default) or its centre (`"centre"` in a config file), the
    /// former default, for results made with that rule.
    pub from: DistanceFrom,
}

/// The point set the far rule measures distances from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DistanceFrom {
    /// The body's bounding box: the same meaning for a body of any length.
    #[default]
    Box,
    /// The centre of the body's bounding box: `min_distance` must then
    /// exceed half the body's length (1 m for the 1 m vehicle was the
    /// former default).
    Centre,
}

impl Default for Amalgamation {
    fn default() -> Self {
        Self {
            min_distance: 0.1,
            ratio: 0.05,
            negligible: Self::NEGLIGIBLE,
            from: DistanceFrom::Box,
        }
    }
}

impl Amalgamation {
    /// The default [`Amalgamation::negligible`]: 1e-12 of the flow's
    /// potential scale, ten thousand times the round-off of a solve's
    /// circulations and eight orders below a swimming body's shed vortices.
    pub const NEGLIGIBLE: f64 = 1e-12;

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
        check::ensure(
            self.negligible.is_finite() && (0.0..=1e-6).contains(&self.negligible),
            "amalgamation.negligible",
            self.negligible,
            "must lie in [0, 1e-6]",
        )?;
        Ok(())
    }

    /// One pass over the wake (oldest first) with its velocities; merges pairs
    /// of neighbours as described in the module documentation, in place.
    /// `body` is the body's bounding box (a point body: both corners at
    /// the point). `potential_scale` is the body's largest |μ| of the step (0 if none);
    /// the negligible rule measures circulations against it plus the wake's
    /// Σ|Γ|. The newest vortex never merges. Returns the number of merges.
    pub fn apply(
        &self,
        body: &BodyBox,
        potential_scale: f64,
        vortices: &mut Vec<PointVortex>,
        velocities: &mut Vec<Vector2<f64>>,
    ) -> usize {
        debug_assert_eq!(vortices.len(), velocities.len());
        let n = vortices.len();
        if n < 3 {
            return 0;
        }
        let min2 = self.min_distance * self.min_distance;
        let centre = body.centre();
        let distance2 = |p: &Vector2<f64>| match self.from {
            DistanceFrom::Box => body.distance_squared(p),
            DistanceFrom::Centre => (p - centre).norm_squared(),
        };
        let ratio2 = self.ratio * self.ratio;
        let wake_abs: f64 = vortices.iter().map(|v| v.gamma.abs()).sum();
        let negligible = self.negligible * (potential_scale.abs() + wake_abs);
        let (mut w, mut merged, mut i) = (0, 0, 0);
        while i < n {
            let a = vortices[i];
            if i + 2 < n {
                let b = vortices[i + 1];
                let (da, db) = (distance2(&a.position), distance2(&b.position));
                let sep = (a.position - b.position).norm_squared();
                let g = a.gamma + b.gamma;
                let merge =
                    if a.gamma * b.gamma >= 0.0 && da.min(db) > min2 && sep < ratio2 * da.min(db) {
                        // Far rule: the Γ-weighted centroid.
                        Some(if g != 0.0 {
                            (
                                (a.gamma * a.position + b.gamma * b.position) / g,
                                (a.gamma * velocities[i] + b.gamma * velocities[i + 1]) / g,
                            )
                        } else {
                            (
                                0.5 * (a.position + b.position),
                                0.5 * (velocities[i] + velocities[i + 1]),
                            )
                        })
                    } else if a.gamma.abs().min(b.gamma.abs()) < negligible {
                        // Negligible rule: at the stronger one (the older on a tie).
                        Some(if b.gamma.abs() > a.gamma.abs() {
                            (b.position, velocities[i + 1])
                        } else {
                            (a.position, velocities[i])
                        })
                    } else {
                        None
                    };
                if let Some((pos, vel)) = merge {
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
