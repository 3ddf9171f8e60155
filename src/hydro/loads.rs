//! Integration of surface pressures into per-link and total loads.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::influence::cross;
use super::HydroError;
use crate::check::InvalidParameter;
use crate::geometry::BodyGeometry;

/// Fluid loads per unit span on the body.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Loads {
    /// Force on each link (inertial frame), N/m.
    pub link_forces: Vec<Vector2<f64>>,
    /// Moment on each link about the point the caller gave for it
    /// (counter-clockwise positive), N·m/m.
    pub link_moments: Vec<f64>,
    /// Total force, N/m.
    pub force: Vector2<f64>,
    /// Total moment about `moment_point`, N·m/m.
    pub moment: f64,
    /// Power the body puts into the fluid, ∮ p n·v_s ds, W/m.
    pub power: f64,
}

/// Integrates the control-point pressures `pressure` (constant on each panel)
/// into the force −∮ p n ds and its moment, per link about `link_points[i]` and in
/// total about `moment_point`, and the power ∮ p (n·v_s) ds the body moving with
/// `qdot` puts into the fluid. Panels are assigned to links by
/// `geom.link_of_panel`; a body without that assignment is one link (link 0).
pub fn integrate_loads(
    geom: &BodyGeometry,
    pressure: &[f64],
    qdot: &[f64],
    link_points: &[Vector2<f64>],
    moment_point: Vector2<f64>,
) -> Result<Loads, HydroError> {
    let mut loads = Loads::default();
    integrate_loads_into(geom, pressure, qdot, link_points, moment_point, &mut loads)?;
    Ok(loads)
}

/// [`integrate_loads`] into `loads`, reusing its vectors (a time loop keeps
/// one); the same sums in the same order. On an error `loads` is left
/// partly written.
pub fn integrate_loads_into(
    geom: &BodyGeometry,
    pressure: &[f64],
    qdot: &[f64],
    link_points: &[Vector2<f64>],
    moment_point: Vector2<f64>,
    loads: &mut Loads,
) -> Result<(), HydroError> {
    let n = geom.n_panels();
    if pressure.len() != n {
        return Err(InvalidParameter::new(
            "pressure",
            format!("{} entries", pressure.len()),
            format!("must have one per panel ({n})"),
        )
        .into());
    }
    if qdot.len() != geom.n_coords() {
        return Err(InvalidParameter::new(
            "qdot",
            format!("{} entries", qdot.len()),
            format!(
                "must have one per generalised coordinate ({})",
                geom.n_coords()
            ),
        )
        .into());
    }
    let chained = !geom.link_of_panel.is_empty();
    if chained && geom.link_of_panel.len() != n {
        return Err(InvalidParameter::new(
            "geom.link_of_panel",
            format!("{} entries", geom.link_of_panel.len()),
            format!("must have one per panel ({n}) or none"),
        )
        .into());
    }
    let n_links = link_points.len();
    loads.link_forces.clear();
    loads.link_forces.resize(n_links, Vector2::zeros());
    loads.link_moments.clear();
    loads.link_moments.resize(n_links, 0.0);
    (loads.force, loads.moment, loads.power) = (Vector2::zeros(), 0.0, 0.0);
    for (k, p) in pressure.iter().enumerate() {
        let c = geom.control_points[k];
        let f = -p * geom.lengths[k] * geom.normals[k];
        loads.force += f;
        loads.moment += cross(&(c - moment_point), &f);
        let v = geom.control_point_velocity(k, qdot);
        loads.power -= f.dot(&v);
        let link = if chained { geom.link_of_panel[k] } else { 0 };
        if n_links > 0 {
            if link >= n_links {
                return Err(InvalidParameter::new(
                    "link_points",
                    format!("{n_links} points"),
                    format!("panel {k} belongs to link {link}"),
                )
                .into());
            }
            loads.link_forces[link] += f;
            loads.link_moments[link] += cross(&(c - link_points[link]), &f);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::RigidShape;

    #[test]
    fn link_loads_add_up_to_the_total_and_uniform_pressure_gives_no_force() {
        let g = RigidShape::circle(0.5, 32)
            .unwrap()
            .geometry(&[0.1, 0.2, 0.0])
            .unwrap();
        // Two "links": the lower and the upper half.
        let links: Vec<usize> = (0..32).map(|k| usize::from(k >= 16)).collect();
        let g = BodyGeometry::from_nodes(g.nodes.clone(), g.node_jacobian.clone(), links).unwrap();
        let p: Vec<f64> = g
            .control_points
            .iter()
            .map(|c| 3.0 + c.y - 2.0 * c.x * c.y)
            .collect();
        let points = [Vector2::new(0.0, -0.3), Vector2::new(0.4, 0.5)];
        let o = Vector2::new(-1.0, 2.0);
        let l = integrate_loads(&g, &p, &[1.0, -2.0, 0.5], &points, o).unwrap();
        let f: Vector2<f64> = l.link_forces.iter().sum();
        assert!((f - l.force).norm() < 1e-12);
        let m: f64 = (0..2)
            .map(|i| l.link_moments[i] + cross(&(points[i] - o), &l.link_forces[i]))
            .sum();
        assert!((m - l.moment).abs() < 1e-12);
        // A uniform pressure on a closed body: no force, no moment, and no power
        // for a rigid motion (the enclosed volume does not change).
        let l = integrate_loads(&g, &vec![7.0; 32], &[1.0, -2.0, 0.5], &[], o).unwrap();
        assert!(l.force.norm() < 1e-12 && l.moment.abs() < 1e-12 && l.power.abs() < 1e-12);
    }
}
