//! Waypoint paths: straight segments between waypoints, the along-track and
//! cross-track distance of the vehicle, and waypoint switching.
//!
//! The path is the polyline through the waypoints (the seed's "linear
//! interpolation through the x and y coordinates of the waypoints", Fig. 9).
//! For the active segment k from waypoint p_k to p_(k+1), with path angle
//! α_k = atan2(y_(k+1) − y_k, x_(k+1) − x_k), a point p has
//!
//! ```text
//! along-track  s = (x − x_k) cos α_k + (y − y_k) sin α_k
//! cross-track  e = −(x − x_k) sin α_k + (y − y_k) cos α_k    (> 0: left of the path)
//! ```
//!
//! Waypoint p_(k+1) is reached, and segment k+1 becomes active, either when the
//! vehicle enters its circle of acceptance |p − p_(k+1)| ≤ R, or when the
//! along-track distance passes s ≥ L_k − margin (L_k the segment length). The
//! along-track rule never misses a waypoint; the circle rule can, when the
//! vehicle passes wider than R, and then keeps steering to it.
//!
//! ## Reference
//! T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! Wiley 2011, §10.3.2 (along-track and cross-track errors, circle of acceptance).

use serde::{Deserialize, Serialize};

use super::ControlError;
use crate::check::{self, InvalidParameter};

/// When the vehicle is taken to have reached the waypoint it is heading for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", deny_unknown_fields)]
pub enum Switching {
    /// Inside a circle of `radius` (m) about the waypoint.
    CircleOfAcceptance {
        /// Radius of the circle, m.
        radius: f64,
    },
    /// When the along-track distance comes within `margin` (m) of the segment's end.
    AlongTrack {
        /// Distance before the segment's end, m.
        margin: f64,
    },
}

impl Default for Switching {
    /// A circle of acceptance of one body length (1 m).
    fn default() -> Self {
        Switching::CircleOfAcceptance { radius: 1.0 }
    }
}

impl Switching {
    fn validate(&self) -> Result<(), ControlError> {
        match *self {
            Switching::CircleOfAcceptance { radius } => check::positive("switching.radius", radius),
            Switching::AlongTrack { margin } => check::non_negative("switching.margin", margin),
        }?;
        Ok(())
    }
}

/// One straight piece of the path, from waypoint `index` to waypoint `index + 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Index of the waypoint the segment starts at (0-based).
    pub index: usize,
    /// The start waypoint, m.
    pub start: [f64; 2],
    /// The end waypoint, m.
    pub end: [f64; 2],
}

/// Where a point lies against a segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Distance along the segment from its start, m (negative behind it).
    pub along_track: f64,
    /// Signed distance from the segment's line, m, positive to the left.
    pub cross_track: f64,
}

impl Segment {
    /// Length, m.
    pub fn length(&self) -> f64 {
        (self.end[0] - self.start[0]).hypot(self.end[1] - self.start[1])
    }

    /// Path angle α_k, rad, in the inertial frame.
    pub fn course(&self) -> f64 {
        (self.end[1] - self.start[1]).atan2(self.end[0] - self.start[0])
    }

    /// Along-track and cross-track distance of `p` (see the module docs).
    pub fn project(&self, p: [f64; 2]) -> Projection {
        let (s, c) = self.course().sin_cos();
        let (dx, dy) = (p[0] - self.start[0], p[1] - self.start[1]);
        Projection {
            along_track: dx * c + dy * s,
            cross_track: -dx * s + dy * c,
        }
    }

    /// The point at along-track distance `s` on the segment's line.
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        let (sn, c) = self.course().sin_cos();
        [self.start[0] + s * c, self.start[1] + s * sn]
    }
}

/// A waypoint path with its active segment.
#[derive(Clone, Debug, PartialEq)]
pub struct PathTracker {
    waypoints: Vec<[f64; 2]>,
    switching: Switching,
    active: usize,
    finished: bool,
}

impl PathTracker {
    /// At least two waypoints, all finite, consecutive ones distinct.
    pub fn new(waypoints: Vec<[f64; 2]>, switching: Switching) -> Result<Self, ControlError> {
        if waypoints.len() < 2 {
            return Err(InvalidParameter::new(
                "waypoints",
                format!("{} point(s)", waypoints.len()),
                "a path needs at least 2 waypoints",
            )
            .into());
        }
        for (i, w) in waypoints.iter().enumerate() {
            check::ensure(
                w[0].is_finite() && w[1].is_finite(),
                format!("waypoints[{}]", i + 1),
                format_args!("{{{}, {}}}", w[0], w[1]),
                "must be finite",
            )?;
        }
        for (i, pair) in waypoints.windows(2).enumerate() {
            if (pair[1][0] - pair[0][0]).hypot(pair[1][1] - pair[0][1]) < 1e-9 {
                return Err(InvalidParameter::new(
                    format!("waypoints[{}]", i + 2),
                    format!("{{{}, {}}}", pair[1][0], pair[1][1]),
                    "must differ from the waypoint before it",
                )
                .into());
            }
        }
        switching.validate()?;
        Ok(Self {
            waypoints,
            switching,
            active: 0,
            finished: false,
        })
    }

    /// The waypoints, m.
    pub fn waypoints(&self) -> &[[f64; 2]] {
        &self.waypoints
    }

    /// The switching rule.
    pub fn switching(&self) -> Switching {
        self.switching
    }

    /// The active segment (the last one once the path is finished).
    pub fn segment(&self) -> Segment {
        self.segment_at(self.active)
    }

    fn segment_at(&self, index: usize) -> Segment {
        Segment {
            index,
            start: self.waypoints[index],
            end: self.waypoints[index + 1],
        }
    }

    /// Index (0-based) of the waypoint being steered to: the end of the active segment.
    pub fn waypoint_index(&self) -> usize {
        self.active + 1
    }

    /// True once the last waypoint has been reached.
    pub fn finished(&self) -> bool {
        self.finished
    }

    /// Projection of `p` on the active segment.
    pub fn project(&self, p: [f64; 2]) -> Projection {
        self.segment().project(p)
    }

    /// Advances the active segment past every waypoint that `p` has reached.
    /// Returns true if the active waypoint changed.
    pub fn update(&mut self, p: [f64; 2]) -> bool {
        let before = (self.active, self.finished);
        while !self.finished && self.reached(p) {
            if self.active + 2 < self.waypoints.len() {
                self.active += 1;
            } else {
                self.finished = true;
            }
        }
        before != (self.active, self.finished)
    }

    fn reached(&self, p: [f64; 2]) -> bool {
        let seg = self.segment();
        match self.switching {
            Switching::CircleOfAcceptance { radius } => {
                (p[0] - seg.end[0]).hypot(p[1] - seg.end[1]) <= radius
            }
            Switching::AlongTrack { margin } => seg.project(p).along_track >= seg.length() - margin,
        }
    }

    /// The point `distance` (m, ≥ 0) ahead of `p`'s projection along the path,
    /// carried over onto the following segments and extended beyond the last
    /// waypoint along the last segment.
    pub fn lookahead_point(&self, p: [f64; 2], distance: f64) -> [f64; 2] {
        let mut seg = self.segment();
        let mut s = seg.project(p).along_track.max(0.0) + distance.max(0.0);
        while s > seg.length() && seg.index + 2 < self.waypoints.len() {
            s -= seg.length();
            seg = self.segment_at(seg.index + 1);
        }
        seg.point_at(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<[f64; 2]> {
        vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
    }

    #[test]
    fn cross_track_is_positive_to_the_left_of_the_path() {
        let seg = Segment {
            index: 0,
            start: [1.0, 1.0],
            end: [1.0, 5.0],
        };
        // Heading north, a point to the west is on the left.
        let p = seg.project([0.0, 3.0]);
        assert!((p.along_track - 2.0).abs() < 1e-15);
        assert!((p.cross_track - 1.0).abs() < 1e-15);
    }

    #[test]
    fn circle_of_acceptance_switches_inside_the_radius_only() {
        let sw = Switching::CircleOfAcceptance { radius: 0.5 };
        let mut t = PathTracker::new(square(), sw).unwrap();
        assert!(!t.update([3.4, 0.0]));
        assert_eq!(t.waypoint_index(), 1);
        assert!(t.update([3.6, 0.1]));
        assert_eq!(t.waypoint_index(), 2);
        assert!(t.update([4.0, 4.0]));
        assert!(t.update([0.2, 4.0]));
        assert!(t.finished());
        assert_eq!(t.waypoint_index(), 3);
    }

    #[test]
    fn along_track_switches_at_the_perpendicular_even_far_off_the_path() {
        let sw = Switching::AlongTrack { margin: 0.0 };
        let mut t = PathTracker::new(square(), sw).unwrap();
        assert!(!t.update([3.99, -3.0]));
        assert!(t.update([4.01, -3.0]));
        assert_eq!(t.segment().index, 1);
    }

    #[test]
    fn lookahead_carries_over_corners() {
        let t = PathTracker::new(square(), Switching::default()).unwrap();
        let q = t.lookahead_point([3.0, 0.5], 2.0);
        assert!(
            (q[0] - 4.0).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12,
            "{q:?}"
        );
        // Beyond the last waypoint: along the last segment's line.
        let mut t = t;
        t.update([4.0, 0.0]);
        t.update([4.0, 4.0]);
        let q = t.lookahead_point([1.0, 4.0], 3.0);
        assert!(
            (q[0] + 2.0).abs() < 1e-12 && (q[1] - 4.0).abs() < 1e-12,
            "{q:?}"
        );
    }

    #[test]
    fn bad_paths_name_the_waypoint() {
        let e = PathTracker::new(vec![[0.0, 0.0]], Switching::default()).unwrap_err();
        assert!(e.to_string().contains("waypoints"), "{e}");
        let e = PathTracker::new(vec![[0.0, 0.0], [0.0, 0.0]], Switching::default()).unwrap_err();
        assert!(e.to_string().contains("waypoints[2]"), "{e}");
        let e =
            PathTracker::new(square(), Switching::CircleOfAcceptance { radius: -1.0 }).unwrap_err();
        assert!(e.to_string().contains("switching.radius"), "{e}");
    }
}
