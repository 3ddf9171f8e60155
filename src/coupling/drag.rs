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
    use crate::geometry::{LinkChain, RigidShape, SkinBuilder, SkinParams};

    const ITTC: DragModel = DragModel::Ittc57 {
        form_factor: 1.25,
        kinematic_viscosity: 1.0e-6,
    };

    /// The vehicle's skin bent into a C, with its surface velocities at rates `qd`.
    fn bent_skin(qd: &[f64]) -> (BodyGeometry, Vec<Vector2<f64>>) {
        let chain = LinkChain::default_vehicle();
        let mut skin = SkinBuilder::new(&chain, &SkinParams::default()).unwrap();
        let geom = skin.build(&bent_q(qd.len())).unwrap();
        let surface = (0..geom.n_panels())
            .map(|k| geom.control_point_velocity(k, qd))
            .collect();
        (geom, surface)
    }

    fn bent_q(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| match i {
                0 => 0.3,
                1 => -0.2,
                2 => std::f64::consts::PI + 0.1,
                _ => 0.05 * (i as f64 - 2.0).sin(),
            })
            .collect()
    }

    #[test]
    fn the_paper_model_has_no_friction() {
        let shape = RigidShape::circle(0.5, 32).unwrap();
        let geom = shape.geometry(&[0.0, 0.0, 0.0]).unwrap();
        let v = vec![Vector2::new(1.0, 0.0); geom.n_panels()];
        let zero = vec![Vector2::zeros(); geom.n_panels()];
        assert!(friction_load(&DragModel::Paper, 1000.0, 1.0, 1.0, &geom, &v, &zero).is_none());
    }

    #[test]
    fn friction_opposes_the_tangential_slip_on_every_panel() {
        // A rigid NACA 0012 surging at 1.2 m/s towards −x through still fluid: the
        // slip of the fluid against the wall is +1.2 m/s along x, so the shear pulls
        // each panel along the slip and the total drag points along +x, against the
        // motion. Magnitude: ½ρ C_f k |u_t| u_t on each panel, summed.
        let shape =
            RigidShape::naca(crate::geometry::NacaSection::naca0012(), 1.0, 80, 0.25).unwrap();
        let geom = shape.geometry(&[0.25, 0.0, 0.0]).unwrap();
        let u = 1.2;
        let surface: Vec<_> = (0..geom.n_panels())
            .map(|k| geom.control_point_velocity(k, &[-u, 0.0, 0.0]))
            .collect();
        let fluid = vec![Vector2::zeros(); geom.n_panels()];
        let (load, total) = friction_load(&ITTC, 1000.0, 1.0, u, &geom, &fluid, &surface).unwrap();
        let cf = ittc57(u * 1.0 / 1.0e-6) * 1.25;
        let mut expected = Vector2::zeros();
        for k in 0..geom.n_panels() {
            let t = geom.tangents[k];
            let slip = (fluid[k] - surface[k]).dot(&t);
            // Each panel's shear does negative work on the relative motion.
            let f = 0.5 * 1000.0 * cf * slip.abs() * slip * geom.lengths[k] * t;
            assert!(f.dot(&(surface[k] - fluid[k])) <= 0.0, "panel {k}");
            expected += f;
        }
        assert!((total - expected).norm() < 1e-12 * expected.norm());
        assert!(total.x > 0.0, "drag against the motion: {total}");
        assert!(
            total.y.abs() < 1e-9 * total.x,
            "symmetric section: no side force {total}"
        );
        // Flat-plate bound: ½ρ C_f k u² × (wetted length ≈ 2.03 c for 12 %). Here
        // the slip is u cos β on a panel at slope β, so its drag is u² cos³β per
        // unit length: the total falls short of the plate by the section's slopes
        // (measured 0.958 of it); bound: twice that shortfall.
        let wetted: f64 = geom.lengths.iter().sum();
        let plate = 0.5 * 1000.0 * cf * u * u * wetted;
        assert!(
            total.x < plate && total.x > 0.916 * plate,
            "{} vs {plate}",
            total.x
        );
        // The generalised surge force is the drag itself, and friction takes power
        // from the body's motion: load · q̇ < 0.
        assert!((load[0] - total.x).abs() < 1e-12 * total.x);
        assert!(load.dot(&nalgebra::DVector::from_row_slice(&[-u, 0.0, 0.0])) < 0.0);
    }

    #[test]
    fn friction_is_odd_and_quadratic_in_the_slip_and_linear_in_density() {
        let qd: Vec<f64> = (0..19).map(|i| 0.1 * (i as f64).cos()).collect();
        let (geom, surface) = bent_skin(&qd);
        let fluid: Vec<_> = surface.iter().map(|v| v + Vector2::new(0.7, 0.2)).collect();
        let reversed: Vec<_> = surface.iter().map(|v| v - Vector2::new(0.7, 0.2)).collect();
        let doubled: Vec<_> = surface.iter().map(|v| v + Vector2::new(1.4, 0.4)).collect();
        let run = |rho: f64, fluid: &[Vector2<f64>]| {
            friction_load(&ITTC, rho, 1.0, 1.0, &geom, fluid, &surface).unwrap()
        };
        let (l1, f1) = run(1000.0, &fluid);
        let (l2, f2) = run(1000.0, &reversed);
        let (l3, f3) = run(1000.0, &doubled);
        let (l4, _) = run(500.0, &fluid);
        assert!((f1 + f2).norm() < 1e-12 * f1.norm() && (&l1 + &l2).norm() < 1e-12 * l1.norm());
        assert!(
            (f3 - 4.0 * f1).norm() < 1e-12 * f3.norm()
                && (&l3 - 4.0 * &l1).norm() < 1e-12 * l3.norm()
        );
        assert!((&l1 - 2.0 * &l4).norm() < 1e-12 * l1.norm());
    }

    #[test]
    fn generalised_friction_forces_are_the_virtual_work_of_the_panel_shear() {
        // Q_j = Σ_k f_k · ∂x_k/∂Q_j (x_k the control point) = (Jᵀ f)_j; checked
        // against the virtual work of the panel forces held fixed over a central
        // finite-difference displacement of each coordinate of the bent skin.
        let n = 19;
        let qd: Vec<f64> = (0..n).map(|i| 0.2 * (0.7 * i as f64).sin()).collect();
        let (geom, surface) = bent_skin(&qd);
        let fluid: Vec<_> = (0..geom.n_panels())
            .map(|k| Vector2::new(-1.0, 0.1 * (k as f64).sin()))
            .collect();
        let (load, _) = friction_load(&ITTC, 1000.0, 1.0, 1.0, &geom, &fluid, &surface).unwrap();
        let forces: Vec<Vector2<f64>> = (0..geom.n_panels())
            .map(|k| {
                let t = geom.tangents[k];
                let slip = (fluid[k] - surface[k]).dot(&t);
                0.5 * 1000.0 * ittc57(1.0e6) * 1.25 * slip.abs() * slip * geom.lengths[k] * t
            })
            .collect();
        let chain = LinkChain::default_vehicle();
        let mut skin = SkinBuilder::new(&chain, &SkinParams::default()).unwrap();
        let q = bent_q(n);
        let eps = 1e-6;
        let mut worst = 0.0f64;
        for j in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[j] += eps;
            qm[j] -= eps;
            let (gp, gm) = (skin.build(&qp).unwrap(), skin.build(&qm).unwrap());
            let work: f64 = (0..geom.n_panels())
                .map(|k| {
                    forces[k].dot(&((gp.control_points[k] - gm.control_points[k]) / (2.0 * eps)))
                })
                .sum();
            worst = worst.max((load[j] - work).abs());
        }
        let scale = load.amax();
        println!("friction load vs virtual work: max |ΔQ_j| = {worst:.2e} of {scale:.3e}");
        // The central difference's round-off, ≈ 1e-16 / ε = 1e-10 relative
        // (measured 1.0e-10), bounds the agreement.
        assert!(scale > 1.0 && worst < 1e-9 * scale, "{worst} of {scale}");
    }

    #[test]
    fn ittc_line_values() {
        // 0.075 / (6 − 2)² at Re = 10⁶.
        assert!((ittc57(1.0e6) - 0.075 / 16.0).abs() < 1e-15);
        assert_eq!(ittc57(10.0), ittc57(1.0e5));
    }
}
