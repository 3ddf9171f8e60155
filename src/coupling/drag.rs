//! Optional skin-friction drag on the inviscid loads.
//!
//! Inviscid 2-D flow has no drag, so an undulating swimmer speeds up until its
//! body wave outruns nothing, and a coasting one never slows. With
//! [`DragModel::Ittc57`] each panel feels a wall shear
//! τ = ½ρ C_f k |u_t| u_t along its tangent, u_t the tangential slip of the
//! potential flow relative to the moving surface, C_f the ITTC-57 friction line
//! 0.075/(log10 Re − 2)² at the body Reynolds number Re = U c/ν, k the form
//! factor (≈ 1 + 2t/c + 60(t/c)⁴ = 1.25 for a 12 % section). Below Re = 10⁵ the
//! line is evaluated at 10⁵ (it is singular at Re = 100 and meaningless for a
//! laminar body there), so the drag of a vehicle nearly at rest stays bounded.
//!
//! ## Reference
//! ITTC (1957) model–ship correlation line; Hoerner, *Fluid-Dynamic Drag* (1965),
//! ch. 6 (form factors). The values the tests use: `docs/references.md`,
//! "Skin friction".

use nalgebra::{DVector, Vector2};

use super::DragModel;
use crate::geometry::BodyGeometry;

/// ITTC-57 friction coefficient at Reynolds number `re` (floored at 10⁵).
pub fn ittc57(re: f64) -> f64 {
    let re = re.max(1.0e5);
    0.075 / (re.log10() - 2.0).powi(2)
}

/// Generalised friction load per unit span, and the total friction force.
pub(crate) fn friction_load(
    model: &DragModel,
    density: f64,
    chord: f64,
    speed: f64,
    geom: &BodyGeometry,
    fluid_velocity: &[Vector2<f64>],
    surface_velocity: &[Vector2<f64>],
) -> Option<(DVector<f64>, Vector2<f64>)> {
    let DragModel::Ittc57 {
        form_factor,
        kinematic_viscosity,
    } = *model
    else {
        return None;
    };
    let cf = ittc57(speed * chord / kinematic_viscosity);
    let mut load = DVector::zeros(geom.n_coords());
    let mut total = Vector2::zeros();
    for k in 0..geom.n_panels() {
        let t = geom.tangents[k];
        let slip = (fluid_velocity[k] - surface_velocity[k]).dot(&t);
        let f = 0.5 * density * cf * form_factor * slip.abs() * slip * geom.lengths[k] * t;
        total += f;
        for (j, jac) in geom.jacobian[k].iter().enumerate() {
            load[j] += f.dot(jac);
        }
    }
    Some((load, total))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ittc_line_values() {
        // 0.075 / (6 − 2)² at Re = 10⁶.
        assert!((ittc57(1.0e6) - 0.075 / 16.0).abs() < 1e-15);
        assert_eq!(ittc57(10.0), ittc57(1.0e5));
    }
}
