//! The camber line as a chain of rigid links.
//!
//! Generalised coordinates, shared by geometry, hydro and dynamics:
//!
//! ```text
//! Q = [x0, y0, θ, q1, …, qn]      (n = number of links, default 16)
//! ```
//!
//! - `(x0, y0)`: the leading edge (the nose, the pivot of joint 1) in the inertial frame, m;
//! - `θ`: the body pitch, the orientation of the body frame, rad;
//! - `q_i = θ_i − θ_(i−1)`, with `θ_0 = 0`: joint angles, rad. Link angles `θ_i` are
//!   measured from the body frame's x axis, so the inertial angle of link i is
//!   `θ + Σ_{k≤i} q_k`. Joints 1–6 are actuated (joint 1 sets the head link against the
//!   body frame), joints 7–16 are the tail's springs and dampers.
//!
//! Link i runs from joint point i−1 to joint point i along its own direction; joint
//! point 0 is the nose and joint point n the trailing edge.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::GeometryError;
use crate::check;

/// Number of base coordinates `(x0, y0, θ)` at the front of `Q`.
pub const N_BASE: usize = 3;
/// Number of actuated joints (the spine).
pub const N_ACTUATED: usize = 6;

/// Link lengths of the camber line, nose to trailing edge, m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkChain {
    /// Link lengths, m, nose first.
    pub lengths: Vec<f64>,
}

impl LinkChain {
    /// Uniform links: `n_body` actuated links share `body_fraction` of the chord,
    /// `n_tail` tail links share the rest.
    pub fn uniform(
        chord: f64,
        body_fraction: f64,
        n_body: usize,
        n_tail: usize,
    ) -> Result<Self, GeometryError> {
        check::positive("chord", chord)?;
        check::between("body_fraction", body_fraction, 0.0, 1.0)?;
        check::ensure(
            n_body > 0 && n_tail > 0,
            "links",
            format_args!("{n_body} body, {n_tail} tail"),
            "at least one body link and one tail link",
        )?;
        let body = chord * body_fraction / n_body as f64;
        let tail = chord * (1.0 - body_fraction) / n_tail as f64;
        let mut lengths = vec![body; n_body];
        lengths.extend(std::iter::repeat_n(tail, n_tail));
        Ok(Self { lengths })
    }

    /// The default vehicle chain: 6 actuated links over the front 60 % of a 1 m
    /// chord, 10 tail links over the rest.
    pub fn default_vehicle() -> Self {
        Self::uniform(1.0, 0.6, N_ACTUATED, 10).expect("default chain is valid")
    }

    /// A chain from explicit lengths, validated.
    pub fn from_lengths(lengths: Vec<f64>) -> Result<Self, GeometryError> {
        check::ensure(!lengths.is_empty(), "lengths", "[]", "at least one link")?;
        for (i, &l) in lengths.iter().enumerate() {
            check::positive(format!("lengths[{i}]"), l)?;
        }
        Ok(Self { lengths })
    }

    /// Number of links.
    pub fn n_links(&self) -> usize {
        self.lengths.len()
    }

    /// Length of the generalised-coordinate vector `Q`.
    pub fn n_coords(&self) -> usize {
        N_BASE + self.n_links()
    }

    /// Total camber-line length (the chord when all joints are straight).
    pub fn total_length(&self) -> f64 {
        self.lengths.iter().sum()
    }

    /// Arc length along the camber line at each joint point, 0 at the nose.
    pub fn joint_arc_lengths(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(self.n_links() + 1);
        let mut acc = 0.0;
        s.push(acc);
        for l in &self.lengths {
            acc += l;
            s.push(acc);
        }
        s
    }

    /// Inertial link angles `θ + Σ_{k≤i} q_k` from `Q`.
    pub fn link_angles(&self, q: &[f64]) -> Vec<f64> {
        assert_eq!(q.len(), self.n_coords(), "Q has the wrong length");
        let mut angle = q[2];
        q[N_BASE..]
            .iter()
            .map(|qi| {
                angle += qi;
                angle
            })
            .collect()
    }

    /// Joint points (nose, joints 2…n, trailing edge) in the inertial frame from `Q`.
    pub fn joint_points(&self, q: &[f64]) -> Vec<Vector2<f64>> {
        let angles = self.link_angles(q);
        let mut p = Vector2::new(q[0], q[1]);
        let mut points = Vec::with_capacity(self.n_links() + 1);
        points.push(p);
        for (l, a) in self.lengths.iter().zip(&angles) {
            p += *l * Vector2::new(a.cos(), a.sin());
            points.push(p);
        }
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_chain_ends_one_chord_behind_the_nose() {
        let chain = LinkChain::default_vehicle();
        let mut q = vec![0.0; chain.n_coords()];
        q[0] = 2.0;
        q[1] = -1.0;
        let p = chain.joint_points(&q);
        assert!((p[16] - Vector2::new(3.0, -1.0)).norm() < 1e-14);
        assert!((chain.total_length() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn joint_angles_accumulate_along_the_chain() {
        let chain = LinkChain::default_vehicle();
        let mut q = vec![0.0; chain.n_coords()];
        q[2] = 0.1;
        q[3] = 0.2;
        q[4] = -0.05;
        let a = chain.link_angles(&q);
        assert!((a[0] - 0.3).abs() < 1e-15);
        assert!((a[15] - 0.25).abs() < 1e-15);
    }

    #[test]
    fn bad_lengths_name_the_parameter() {
        let e = LinkChain::from_lengths(vec![0.1, -0.2]).unwrap_err();
        assert!(e.to_string().contains("lengths"));
        let e = LinkChain::uniform(1.0, 1.5, 6, 10).unwrap_err();
        assert!(e.to_string().contains("body_fraction"));
    }
}
