//! Rigid panelled bodies for validation and the `airfoil` command: a NACA 00TT
//! foil with cosine spacing, a section from a coordinate file, a circle and an
//! ellipse.
//!
//! Each shape is stored once in its own local frame and placed by the rigid
//! coordinates `Q = [x_pivot, y_pivot, α]`: a local point ξ sits at
//! `X_pivot + R(α)(ξ − ξ_pivot)`, with `R(α)` the counter-clockwise rotation
//! (α is the mathematical angle; for a foil flying towards −x with its nose on
//! the left, nose-up incidence is −α). The Jacobian of a point is
//! `[x̂, ŷ, ẑ × (x − X_pivot)]`.
//!
//! Nodes run clockwise from node 0, the trailing edge (for a foil: TE → lower
//! surface → LE → upper surface → TE), as [`BodyGeometry`] requires. The
//! circle and the ellipse start at their +x end, which plays the trailing edge
//! for a body moving towards −x.

use std::f64::consts::PI;

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::{BodyGeometry, CoordinateSection, GeometryError, NacaSection};
use crate::check;

/// Smallest panel count a rigid shape accepts.
pub const MIN_RIGID_PANELS: usize = 8;

/// A rigid closed shape in its local frame, with the pivot of its rotation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidShape {
    /// Closed clockwise node loop (last node equals the first), local frame, m.
    local_nodes: Vec<Vector2<f64>>,
    /// The point the rigid coordinates place and rotate about, local frame, m.
    pivot: Vector2<f64>,
}

impl RigidShape {
    /// A symmetric NACA section of chord `chord` with its leading edge at the
    /// local origin and the chord along +x. `n_panels` (even, at least
    /// [`MIN_RIGID_PANELS`]) are cosine-spaced, `n_panels / 2` on each side,
    /// clustered at the leading and trailing edges. The pivot lies on the chord
    /// at `pivot_fraction · chord` from the leading edge.
    pub fn naca(
        section: NacaSection,
        chord: f64,
        n_panels: usize,
        pivot_fraction: f64,
    ) -> Result<Self, GeometryError> {
        check_foil(chord, n_panels, pivot_fraction)?;
        let m = n_panels / 2;
        let station = |i: usize| {
            let x = 0.5 * (1.0 - (PI * i as f64 / m as f64).cos());
            (chord * x, chord * section.half_thickness(x))
        };
        let mut nodes = Vec::with_capacity(n_panels + 1);
        for i in (0..=m).rev() {
            let (x, y) = station(i);
            nodes.push(Vector2::new(x, -y));
        }
        for i in 1..=m {
            let (x, y) = station(i);
            nodes.push(Vector2::new(x, y));
        }
        // The closed trailing edge: the two end nodes are the same point exactly.
        nodes[0] = Vector2::new(chord, 0.0);
        nodes[n_panels] = nodes[0];
        Ok(Self {
            local_nodes: nodes,
            pivot: Vector2::new(pivot_fraction * chord, 0.0),
        })
    }

    /// A section read from coordinates (see [`CoordinateSection`]), scaled to
    /// chord `chord` with its leading edge at the local origin and the chord
    /// along +x, re-panelled with `n_panels` (even, at least
    /// [`MIN_RIGID_PANELS`]) cosine-spaced panels, half on each side. The pivot
    /// lies on the chord at `pivot_fraction · chord` from the leading edge.
    pub fn section(
        section: &CoordinateSection,
        chord: f64,
        n_panels: usize,
        pivot_fraction: f64,
    ) -> Result<Self, GeometryError> {
        check_foil(chord, n_panels, pivot_fraction)?;
        Ok(Self {
            local_nodes: section.nodes(chord, n_panels)?,
            pivot: Vector2::new(pivot_fraction * chord, 0.0),
        })
    }

    /// A circle of radius `radius` about the local origin (the pivot), with
    /// `n_panels` equal panels.
    pub fn circle(radius: f64, n_panels: usize) -> Result<Self, GeometryError> {
        check::positive("radius", radius)?;
        Self::ellipse(radius, radius, n_panels)
    }

    /// An ellipse with semi-axes `semi_x` along x and `semi_y` along y about the
    /// local origin (the pivot). Nodes are equally spaced in the parametric
    /// angle, which clusters them at the ends of the major axis.
    pub fn ellipse(semi_x: f64, semi_y: f64, n_panels: usize) -> Result<Self, GeometryError> {
        check::positive("semi_x", semi_x)?;
        check::positive("semi_y", semi_y)?;
        check_panels(n_panels)?;
        let mut nodes: Vec<_> = (0..=n_panels)
            .map(|k| {
                let tau = 2.0 * PI * k as f64 / n_panels as f64;
                Vector2::new(semi_x * tau.cos(), -semi_y * tau.sin())
            })
            .collect();
        nodes[n_panels] = nodes[0];
        Ok(Self {
            local_nodes: nodes,
            pivot: Vector2::zeros(),
        })
    }

    /// Number of panels.
    pub fn n_panels(&self) -> usize {
        self.local_nodes.len() - 1
    }

    /// The closed node loop in the local frame.
    pub fn local_nodes(&self) -> &[Vector2<f64>] {
        &self.local_nodes
    }

    /// The pivot in the local frame.
    pub fn pivot(&self) -> Vector2<f64> {
        self.pivot
    }

    /// Inertial position of a local point for rigid coordinates `q`.
    pub fn place(&self, q: &[f64; 3], local: Vector2<f64>) -> Vector2<f64> {
        let (s, c) = q[2].sin_cos();
        let r = local - self.pivot;
        Vector2::new(q[0] + c * r.x - s * r.y, q[1] + s * r.x + c * r.y)
    }

    /// The panelled body placed at rigid coordinates `q = [x_pivot, y_pivot, α]`.
    pub fn geometry(&self, q: &[f64; 3]) -> Result<BodyGeometry, GeometryError> {
        check::finite_slice("q", q)?;
        let origin = Vector2::new(q[0], q[1]);
        let nodes: Vec<_> = self.local_nodes.iter().map(|p| self.place(q, *p)).collect();
        let jacobian = nodes
            .iter()
            .map(|p| {
                let r = p - origin;
                vec![Vector2::x(), Vector2::y(), Vector2::new(-r.y, r.x)]
            })
            .collect();
        BodyGeometry::from_nodes(nodes, jacobian, vec![])
    }
}

/// The chord, an even panel count and the pivot of a foil.
fn check_foil(chord: f64, n_panels: usize, pivot_fraction: f64) -> Result<(), GeometryError> {
    check::positive("chord", chord)?;
    check_panels(n_panels)?;
    check::ensure(
        n_panels % 2 == 0,
        "panels",
        n_panels,
        "a foil needs an even panel count (half on each side)",
    )?;
    check::ensure(
        pivot_fraction.is_finite() && pivot_fraction.abs() <= 100.0,
        "pivot",
        pivot_fraction,
        "must be finite, within ±100 chords of the leading edge",
    )?;
    Ok(())
}

fn check_panels(n_panels: usize) -> Result<(), GeometryError> {
    check::ensure(
        n_panels >= MIN_RIGID_PANELS,
        "panels",
        n_panels,
        format!("must be at least {MIN_RIGID_PANELS}"),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn naca_foil_is_closed_clockwise_and_has_its_area() {
        let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 200, 0.25).unwrap();
        let g = shape.geometry(&[0.0, 0.0, 0.0]).unwrap();
        // Area = ∫ 2 y_t dx = 10 t (0.2969·2/3 − 0.1260/2 − 0.3516/3 + 0.2843/4
        // − 0.1036/5) c² = 0.08171 c² for the closed-TE NACA 0012; the inscribed
        // polygon of 200 cosine-spaced panels is within 1e-4 of it.
        let exact = 1.2 * (0.2969 * 2.0 / 3.0 - 0.063 - 0.3516 / 3.0 + 0.2843 / 4.0 - 0.1036 / 5.0);
        assert!(
            g.area() < exact && exact - g.area() < 1e-4,
            "{} vs {exact}",
            g.area()
        );
        // The pivot (quarter chord) sits at the origin, the leading edge at −c/4.
        assert!((g.nodes[100] - Vector2::new(-0.25, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn rotation_jacobian_matches_finite_differences() {
        let shape = RigidShape::naca(NacaSection::naca0012(), 2.0, 20, 0.3).unwrap();
        let q = [0.4, -0.2, 0.3];
        let h = 1e-6;
        let g0 = shape.geometry(&q).unwrap();
        let g1 = shape.geometry(&[q[0], q[1], q[2] + h]).unwrap();
        for k in 0..g0.nodes.len() {
            let fd = (g1.nodes[k] - g0.nodes[k]) / h;
            assert!((fd - g0.node_jacobian[k][2]).norm() < 1e-5);
        }
    }

    #[test]
    fn bad_shapes_name_the_parameter() {
        let e = RigidShape::naca(NacaSection::naca0012(), 1.0, 6, 0.25).unwrap_err();
        assert!(e.to_string().contains("`panels`"), "{e}");
        let e = RigidShape::naca(NacaSection::naca0012(), 1.0, 41, 0.25).unwrap_err();
        assert!(e.to_string().contains("even"), "{e}");
        let e = RigidShape::ellipse(1.0, -0.1, 40).unwrap_err();
        assert!(e.to_string().contains("`semi_y`"), "{e}");
        let e = RigidShape::circle(1.0, 40)
            .unwrap()
            .geometry(&[f64::NAN, 0.0, 0.0])
            .unwrap_err();
        assert!(e.to_string().contains("`q[0]`"), "{e}");
    }
}
