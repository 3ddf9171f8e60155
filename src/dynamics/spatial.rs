//! Planar spatial (Plücker) vectors in world coordinates.
//!
//! A motion vector is `[ω, vx, vy]`: the angular velocity and the velocity of
//! the body-fixed point that momentarily sits at the world origin. A force
//! vector is `[n, fx, fy]`: the moment about the world origin and the force.
//! Expressing every quantity at the world origin, in world axes, makes the
//! serial-chain recursions free of coordinate transforms; only the joint axes
//! and the body inertias depend on the configuration.
//!
//! ## Reference
//! R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, §2.16
//! (planar vectors).

use nalgebra::{Matrix3, Vector2, Vector3};

/// Planar motion vector `[ω, vx, vy]`.
pub type Motion = Vector3<f64>;
/// Planar force vector `[n, fx, fy]`.
pub type Force = Vector3<f64>;

/// `v ×ₘ m`, the derivative of a motion vector carried by a body moving with `v`.
pub fn cross_motion(v: &Motion, m: &Motion) -> Motion {
    Motion::new(0.0, v.z * m.x - v.x * m.z, v.x * m.y - v.y * m.x)
}

/// `v ×f f = −(v ×ₘ)ᵀ f`, the derivative of a force vector carried by a body moving with `v`.
pub fn cross_force(v: &Motion, f: &Force) -> Force {
    Force::new(v.y * f.z - v.z * f.y, -v.x * f.z, v.x * f.y)
}

/// Spatial inertia at the world origin of a body of `mass`, centre of mass at
/// `com` (world) and rotational inertia `inertia` about its centre of mass.
pub fn inertia_at_origin(mass: f64, com: &Vector2<f64>, inertia: f64) -> Matrix3<f64> {
    let (cx, cy) = (com.x, com.y);
    Matrix3::new(
        inertia + mass * (cx * cx + cy * cy),
        -mass * cy,
        mass * cx,
        -mass * cy,
        mass,
        0.0,
        mass * cx,
        0.0,
        mass,
    )
}

/// Axis of a revolute joint at world point `p`.
pub fn revolute_axis(p: &Vector2<f64>) -> Motion {
    Motion::new(1.0, p.y, -p.x)
}

/// Axis of a prismatic joint along the world unit vector `e`.
pub fn prismatic_axis(e: &Vector2<f64>) -> Motion {
    Motion::new(0.0, e.x, e.y)
}

/// Spatial force at the world origin of a point force `force` applied at `point`
/// plus a free moment `moment`.
pub fn point_force(point: &Vector2<f64>, force: &Vector2<f64>, moment: f64) -> Force {
    Force::new(
        moment + point.x * force.y - point.y * force.x,
        force.x,
        force.y,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn momentum_of_a_translating_and_spinning_body() {
        // A body of mass 2, I_c = 0.3 at (1, 2) spinning at ω = 0.5 with its
        // centre of mass moving at (0.1, −0.4).
        let c = Vector2::new(1.0, 2.0);
        let (m, ic, w) = (2.0, 0.3, 0.5);
        let vc = Vector2::new(0.1, -0.4);
        // Velocity of the body point at the origin: v_o = v_c − ω ẑ × c.
        let vo = vc - w * Vector2::new(-c.y, c.x);
        let h = inertia_at_origin(m, &c, ic) * Motion::new(w, vo.x, vo.y);
        let l_o = ic * w + m * (c.x * vc.y - c.y * vc.x);
        assert!((h - Vector3::new(l_o, m * vc.x, m * vc.y)).norm() < 1e-14);
    }

    #[test]
    fn force_cross_is_minus_the_transpose_of_motion_cross() {
        let v = Motion::new(0.3, -1.2, 0.7);
        let m = Motion::new(-0.4, 0.9, 2.1);
        let f = Force::new(1.1, -0.2, 0.5);
        // ⟨m, v ×f f⟩ = −⟨v ×ₘ m, f⟩.
        let lhs = m.dot(&cross_force(&v, &f));
        let rhs = -cross_motion(&v, &m).dot(&f);
        assert!((lhs - rhs).abs() < 1e-14);
    }
}
