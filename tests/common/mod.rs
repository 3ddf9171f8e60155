//! Shared fixtures of the hydro tests.

use biofish::geometry::{BodyGeometry, NacaSection, RigidShape};
use nalgebra::Vector2;

/// A NACA 00TT foil of unit chord that moves rigidly and deforms, with
/// Q = [x_pivot, y_pivot, α, κ, β]: a local point (ξ, η) of the undeformed foil
/// (pivot at the quarter chord) goes to (ξ, η (1 + β) + κ ξ²), then is rotated
/// by α about the pivot and placed at (x_pivot, y_pivot). κ bends the camber
/// line (antisymmetric), β makes the section breathe (symmetric).
pub struct DeformingFoil {
    shape: RigidShape,
}

impl DeformingFoil {
    pub fn new(thickness: f64, panels: usize) -> Self {
        Self {
            shape: RigidShape::naca(NacaSection::new(thickness).unwrap(), 1.0, panels, 0.25)
                .unwrap(),
        }
    }

    pub fn geometry(&self, q: &[f64]) -> BodyGeometry {
        let (s, c) = q[2].sin_cos();
        let rot = |v: Vector2<f64>| Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y);
        let pivot = self.shape.pivot();
        let origin = Vector2::new(q[0], q[1]);
        let mut nodes = Vec::new();
        let mut jac = Vec::new();
        for p in self.shape.local_nodes() {
            let local = Vector2::new(p.x, p.y * (1.0 + q[4]) + q[3] * p.x * p.x) - pivot;
            let x = origin + rot(local);
            let r = x - origin;
            jac.push(vec![
                Vector2::x(),
                Vector2::y(),
                Vector2::new(-r.y, r.x),
                rot(Vector2::new(0.0, p.x * p.x)),
                rot(Vector2::new(0.0, p.y)),
            ]);
            nodes.push(x);
        }
        BodyGeometry::from_nodes(nodes, jac, vec![]).unwrap()
    }
}

/// Plunge, pitch and bending of a [`DeformingFoil`] flying at unit speed
/// (the Kelvin and near-body tests' motion): Q, Q̇, Q̈.
#[allow(dead_code)] // not every test binary that includes this module uses it
pub fn plunge_pitch_bend(t: f64) -> ([f64; 5], [f64; 5], [f64; 5]) {
    let w = 2.0;
    let (s, c) = (w * t).sin_cos();
    let (s2, c2) = (2.0 * w * t).sin_cos();
    let (sp, cp) = (w * t + 0.3).sin_cos();
    (
        [-t, 0.1 * s, 0.15 * sp, 0.1 * s2, 0.0],
        [-1.0, 0.1 * w * c, 0.15 * w * cp, 0.2 * w * c2, 0.0],
        [
            0.0,
            -0.1 * w * w * s,
            -0.15 * w * w * sp,
            -0.4 * w * w * s2,
            0.0,
        ],
    )
}
