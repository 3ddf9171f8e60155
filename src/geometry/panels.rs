//! A closed panelled body at one instant, with the sensitivity of every point
//! to the generalised coordinates.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::GeometryError;
use crate::check::InvalidParameter;

/// Straight panels between nodes ordered clockwise in the usual airfoil sense:
/// from the trailing edge along the lower surface to the leading edge and back
/// along the upper surface (TE → LE → TE). The last node equals the first, so
/// `nodes.len() == n_panels + 1`. Normals point out of the body into the fluid.
/// `Default` is the empty body (no nodes), a buffer for
/// [`super::SkinBuilder::build_into`] to fill.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct BodyGeometry {
    /// Panel end points, clockwise, the last equal to the first.
    pub nodes: Vec<Vector2<f64>>,
    /// Panel midpoints.
    pub control_points: Vec<Vector2<f64>>,
    /// Outward unit normals, into the fluid.
    pub normals: Vec<Vector2<f64>>,
    /// Unit tangents, from node k to node k+1.
    pub tangents: Vec<Vector2<f64>>,
    /// Panel lengths, m.
    pub lengths: Vec<f64>,
    /// `node_jacobian[k][j]` = ∂(node k)/∂Q_j.
    pub node_jacobian: Vec<Vec<Vector2<f64>>>,
    /// `jacobian[k][j]` = ∂(control point k)/∂Q_j; the velocity of control
    /// point k is Σ_j jacobian[k][j] Q̇_j.
    pub jacobian: Vec<Vec<Vector2<f64>>>,
    /// The link each panel's control point is carried by (for load transfer);
    /// empty when the body is not a link chain.
    pub link_of_panel: Vec<usize>,
    /// Fingerprint of `nodes` when their builder checked that no two
    /// non-adjacent panels meet ([`BodyGeometry::checked_simple`]); `None`
    /// when nobody did. Not saved: a deserialised body is checked again.
    #[serde(skip)]
    simple: Option<u64>,
}

/// A hash of the nodes' bits (FNV-1a over the coordinates): any change to a
/// node after the check changes it, so a stale mark is never trusted.
fn fingerprint(nodes: &[Vector2<f64>]) -> u64 {
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    nodes
        .iter()
        .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
        .fold(0xcbf2_9ce4_8422_2325, |h, bits| {
            (h ^ bits).wrapping_mul(PRIME)
        })
}

impl BodyGeometry {
    /// Builds panels from a closed node loop (last node == first) and the
    /// node sensitivities. Rejects degenerate panels and a wrong orientation.
    pub fn from_nodes(
        nodes: Vec<Vector2<f64>>,
        node_jacobian: Vec<Vec<Vector2<f64>>>,
        link_of_panel: Vec<usize>,
    ) -> Result<Self, GeometryError> {
        let mut geom = Self {
            nodes,
            node_jacobian,
            link_of_panel,
            ..Self::default()
        };
        geom.update_panels()?;
        Ok(geom)
    }

    /// Recomputes the panels (control points, normals, tangents, lengths and
    /// the control points' Jacobian) from `nodes` and `node_jacobian` in
    /// place, reusing the vectors' storage, so that a builder refilling one
    /// body step after step does not allocate; the checks and the arithmetic
    /// are those of [`BodyGeometry::from_nodes`], which calls it. Clears the
    /// crossing check's mark.
    pub(crate) fn update_panels(&mut self) -> Result<(), GeometryError> {
        self.simple = None;
        let nodes = &self.nodes;
        let node_jacobian = &self.node_jacobian;
        let n = nodes.len().saturating_sub(1);
        let invalid = |limit: String| -> GeometryError {
            InvalidParameter::new("nodes", format_args!("{} nodes", nodes.len()), limit).into()
        };
        if n < 3 {
            return Err(invalid("a closed loop needs at least 4 nodes".into()));
        }
        if node_jacobian.len() != nodes.len() {
            return Err(invalid(format!(
                "node_jacobian has {} rows",
                node_jacobian.len()
            )));
        }
        if nodes.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(invalid("every node must be finite".into()));
        }
        let control_points = &mut self.control_points;
        let normals = &mut self.normals;
        let tangents = &mut self.tangents;
        let lengths = &mut self.lengths;
        control_points.clear();
        normals.clear();
        tangents.clear();
        lengths.clear();
        // The rows are kept and overwritten: no allocation once sized.
        self.jacobian.resize_with(n, Vec::new);
        let mut signed_area = 0.0;
        for (k, row) in self.jacobian.iter_mut().enumerate() {
            let (a, b) = (nodes[k], nodes[k + 1]);
            let d = b - a;
            let l = d.norm();
            if l.is_nan() || l <= 0.0 {
                return Err(invalid(format!("panel {k} has zero length")));
            }
            let t = d / l;
            control_points.push(0.5 * (a + b));
            tangents.push(t);
            // Clockwise loop: the outward normal is the tangent turned by +90°.
            normals.push(Vector2::new(-t.y, t.x));
            lengths.push(l);
            row.clear();
            row.extend(
                node_jacobian[k]
                    .iter()
                    .zip(&node_jacobian[k + 1])
                    .map(|(ja, jb)| 0.5 * (ja + jb)),
            );
            signed_area += a.x * b.y - b.x * a.y;
        }
        if signed_area >= 0.0 {
            return Err(invalid(
                "nodes must run clockwise (TE → lower → LE → upper → TE)".into(),
            ));
        }
        Ok(())
    }

    /// Records that the caller has checked the nodes as they are now for
    /// self-intersection (closed segments, touching counts: at least as
    /// strict as the flow solver's own test), so the solver need not repeat
    /// it. Only the builders in this module tree may say so.
    pub(crate) fn mark_simple(&mut self) {
        self.simple = Some(fingerprint(&self.nodes));
    }

    /// Whether the nodes, exactly as they are now, were checked not to
    /// intersect themselves when the body was built (O(N), against the
    /// O(N²) test). A body built by [`super::SkinBuilder`] says so; one from
    /// [`BodyGeometry::from_nodes`], deserialised, or whose nodes changed
    /// since, does not.
    pub fn checked_simple(&self) -> bool {
        self.simple == Some(fingerprint(&self.nodes))
    }

    /// Number of panels.
    pub fn n_panels(&self) -> usize {
        self.lengths.len()
    }

    /// The mean of the control points: the reference (p = 0) of the ambient
    /// pressure of an accelerating current, which moves with the body.
    pub(crate) fn mean_control_point(&self) -> Vector2<f64> {
        let n = self.control_points.len();
        self.control_points
            .iter()
            .fold(Vector2::zeros(), |s, c| s + c)
            / n as f64
    }

    /// Number of generalised coordinates the Jacobian spans.
    pub fn n_coords(&self) -> usize {
        self.node_jacobian.first().map_or(0, Vec::len)
    }

    /// Velocity of control point k for generalised velocities `qdot`.
    pub fn control_point_velocity(&self, k: usize, qdot: &[f64]) -> Vector2<f64> {
        self.jacobian[k].iter().zip(qdot).map(|(j, v)| j * *v).sum()
    }

    /// Enclosed area (positive).
    pub fn area(&self) -> f64 {
        -0.5 * self
            .nodes
            .windows(2)
            .map(|w| w[0].x * w[1].y - w[1].x * w[0].y)
            .sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A unit circle, clockwise, translating with Q = (x, y).
    fn circle(n: usize) -> BodyGeometry {
        let nodes: Vec<_> = (0..=n)
            .map(|k| {
                let a = -2.0 * PI * k as f64 / n as f64;
                Vector2::new(a.cos(), a.sin())
            })
            .collect();
        let jac = vec![vec![Vector2::x(), Vector2::y()]; n + 1];
        BodyGeometry::from_nodes(nodes, jac, vec![]).unwrap()
    }

    #[test]
    fn circle_normals_point_outwards_and_area_converges() {
        let g = circle(64);
        for (c, n) in g.control_points.iter().zip(&g.normals) {
            assert!((c.normalize() - n).norm() < 1e-12);
        }
        // Inscribed polygon area: (n/2) sin(2π/n).
        let exact = 32.0 * (2.0 * PI / 64.0).sin();
        assert!((g.area() - exact).abs() < 1e-12);
        let v = g.control_point_velocity(3, &[2.0, -1.0]);
        assert_eq!(v, Vector2::new(2.0, -1.0));
    }

    #[test]
    fn counter_clockwise_loop_is_rejected() {
        let g = circle(16);
        let mut nodes = g.nodes.clone();
        nodes.reverse();
        let e = BodyGeometry::from_nodes(nodes, g.node_jacobian.clone(), vec![]).unwrap_err();
        assert!(e.to_string().contains("clockwise"));
    }
}
