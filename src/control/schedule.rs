//! Spine command schedules: θ_LE(t) and θ_TE(t) as piecewise quintic profiles,
//! turned into joint angles by Eq. 1 ([`SpineShape`]).
//!
//! - a tail-root command ramps θ_TE = θ_TEroot to a new angle over ΔT with the
//!   fifth-order ramp in time (from rest it is exactly Eq. 1's polynomial in
//!   `(t − t0)/ΔT`; from a moving start the quintic matches the current angle,
//!   rate and acceleration so nothing jumps);
//! - the C-start sequence (acceleration maneuver) ramps θ_TE to +θmax, −θmax,
//!   +θmax/2 and 0, each over ΔTa/4 (the seed's case 1: ΔTa = 2 s, +θmax at
//!   0.5 s into the maneuver, −θmax at 1.0 s, done at 2.0 s).
//!
//! Limits: navigation commands |θ| ≤ 60°, the fast start |θmax| ≤ 80°. A target
//! beyond its limit is an error ([`BodyError::JointLimit`]); nothing is clamped.
//!
//! ## Reference
//! Galls & Rediniotis, AIAA J. 45(5) 2007, Eq. 1, Figs. 10, 12 and 17.

use serde::{Deserialize, Serialize};

use super::ramp::QuinticSegment;
use super::spine::{SpineShape, SpineState};
use crate::body::BodyError;
use crate::check;
use crate::geometry::LinkChain;

/// Navigation limit of the tail-root (and head) angle, degrees: the seed's ±60°.
/// The one definition of this limit: the Lua commands, the spine drive, the
/// FMU's joint-angle inputs and the CLI all use it (or [`NAVIGATION_LIMIT`]).
pub const NAVIGATION_LIMIT_DEG: f64 = 60.0;
/// [`NAVIGATION_LIMIT_DEG`] in radians: π/3 correctly rounded (one ulp above
/// `60f64.to_radians()`, so a value that passes in degrees passes here; the
/// FMU declares it as the joint-angle inputs' range).
pub const NAVIGATION_LIMIT: f64 = std::f64::consts::FRAC_PI_3;
/// Fast-start limit of θmax, degrees.
pub const FAST_START_LIMIT_DEG: f64 = 80.0;
/// [`FAST_START_LIMIT_DEG`] in radians.
pub const FAST_START_LIMIT: f64 = FAST_START_LIMIT_DEG.to_radians();

/// An angle in time: `initial` until the first segment, then piecewise quintics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AngleProfile {
    /// The angle before the first segment, rad.
    pub initial: f64,
    /// The ramps, in time order.
    pub segments: Vec<QuinticSegment>,
}

impl AngleProfile {
    /// A profile holding `angle` for ever.
    pub fn constant(angle: f64) -> Self {
        Self {
            initial: angle,
            segments: Vec::new(),
        }
    }

    /// `(θ, θ̇, θ̈)` at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self.segments.iter().rev().find(|s| s.t0 <= t) {
            Some(s) => s.eval(t),
            None => (self.initial, 0.0, 0.0),
        }
    }

    /// From `t` on, ramp from the current state to `target` over `duration`;
    /// later segments are dropped.
    fn retarget(&mut self, t: f64, target: f64, duration: f64) {
        let start = self.eval(t);
        self.segments.retain(|s| s.t0 < t);
        self.segments
            .push(QuinticSegment::new(t, duration, start, target));
    }

    /// Appends a ramp starting where the last one ends.
    fn then(&mut self, target: f64, duration: f64) {
        let t0 = self
            .segments
            .last()
            .map(|s| s.end_time())
            .expect("then() follows a retarget()");
        let start = self.eval(t0);
        self.segments
            .push(QuinticSegment::new(t0, duration, start, target));
    }
}

/// The actuated spine's command: the bend shape and θ_LE(t), θ_TE(t).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpineSchedule {
    /// The Eq. 1 bend between s1 and s2.
    pub shape: SpineShape,
    /// θ_LE(t), the head angle.
    pub leading: AngleProfile,
    /// θ_TE(t), the tail-root angle.
    pub trailing: AngleProfile,
}

fn check_limit(
    name: &str,
    angle: f64,
    limit_deg: f64,
    maneuver: &'static str,
) -> Result<(), BodyError> {
    check::finite(name, angle)?;
    if angle.abs() > limit_deg.to_radians() * (1.0 + 1e-12) {
        return Err(BodyError::JointLimit {
            name: name.into(),
            value_deg: angle.to_degrees(),
            limit_deg,
            maneuver,
        });
    }
    Ok(())
}

fn check_duration(name: &str, value: f64) -> Result<(), BodyError> {
    check::positive(name, value)?;
    Ok(())
}

fn check_time(t: f64) -> Result<(), BodyError> {
    check::finite("t", t)?;
    Ok(())
}

impl SpineSchedule {
    /// A straight spine held with the default Eq. 1 shape of `chain`.
    pub fn straight(chain: &LinkChain) -> Result<Self, BodyError> {
        Ok(Self::with_shape(SpineShape::for_chain(chain)?))
    }

    /// A straight spine with a given shape.
    pub fn with_shape(shape: SpineShape) -> Self {
        Self {
            shape,
            leading: AngleProfile::constant(0.0),
            trailing: AngleProfile::constant(0.0),
        }
    }

    /// Joint angles, rates and accelerations q1…q6 at `t`.
    pub fn eval(&self, t: f64) -> SpineState {
        self.shape
            .joints(self.leading.eval(t), self.trailing.eval(t))
    }

    /// The tail-root deflection θ_TEroot = θ_TE and its derivatives at `t`.
    pub fn tail_root(&self, t: f64) -> (f64, f64, f64) {
        self.trailing.eval(t)
    }

    /// Navigation: from `t`, ramp θ_TEroot to `angle` (|angle| ≤ 60°) over `ramp_time`.
    pub fn command_tail_root(
        &mut self,
        t: f64,
        angle: f64,
        ramp_time: f64,
    ) -> Result<(), BodyError> {
        check_time(t)?;
        check_limit("tail_root", angle, NAVIGATION_LIMIT_DEG, "navigation")?;
        check_duration("ramp_time", ramp_time)?;
        self.trailing.retarget(t, angle, ramp_time);
        Ok(())
    }

    /// From `t`, ramp the head angle θ_LE to `angle` (|angle| ≤ 60°) over `ramp_time`.
    pub fn command_leading(&mut self, t: f64, angle: f64, ramp_time: f64) -> Result<(), BodyError> {
        check_time(t)?;
        check_limit("leading_edge", angle, NAVIGATION_LIMIT_DEG, "navigation")?;
        check_duration("ramp_time", ramp_time)?;
        self.leading.retarget(t, angle, ramp_time);
        Ok(())
    }

    /// The C-start from `t`: θ_TEroot → +θmax, −θmax, +θmax/2, 0, each over
    /// `duration`/4 (|θmax| ≤ 80°).
    pub fn command_c_start(
        &mut self,
        t: f64,
        theta_max: f64,
        duration: f64,
    ) -> Result<(), BodyError> {
        check_time(t)?;
        check_limit("theta_max", theta_max, FAST_START_LIMIT_DEG, "fast-start")?;
        check_duration("duration", duration)?;
        let quarter = duration / 4.0;
        self.trailing.retarget(t, theta_max, quarter);
        self.trailing.then(-theta_max, quarter);
        self.trailing.then(theta_max / 2.0, quarter);
        self.trailing.then(0.0, quarter);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limits_in_radians_are_the_limits_in_degrees() {
        assert!((NAVIGATION_LIMIT.to_degrees() - NAVIGATION_LIMIT_DEG).abs() < 1e-12);
        assert!(NAVIGATION_LIMIT >= NAVIGATION_LIMIT_DEG.to_radians());
        assert!((FAST_START_LIMIT.to_degrees() - FAST_START_LIMIT_DEG).abs() < 1e-12);
    }
}
