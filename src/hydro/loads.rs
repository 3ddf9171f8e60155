//! Integration of surface pressures into per-link and total loads.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::influence::cross;
use super::HydroError;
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
    let n = geom.n_panels();
    if pressure.len() != n {
        return Err(HydroError::invalid(
            "pressure",
            format!("{} entries", pressure.len()),
            format!("must have one per panel ({n})"),
        ));
    }
    if qdot.len() != geom.n_coords() {
        return Err(HydroError::invalid(
            "qdot",
            format!("{} entries", qdot.len()),
            format!(
                "must have one per generalised coordinate ({})",
                geom.n_coords()
            ),
        ));
    }
    let chained = !geom.link_of_panel.is_empty();
    if chained && geom.link_of_panel.len() != n {
        return Err(HydroError::invalid(
            "geom.link_of_panel",
            format!("{} entries", geom.link_of_panel.len()),
            format!("must have one per panel ({n}) or none"),
        ));
    }
    let n_links = link_points.len();
    let mut loads = Loads {
        link_forces: vec![Vector2::zeros(); n_links],
        link_moments: vec![0.0; n_links],
        ..Loads::default()
    };
    for k in 0..n {
        let c = geom.control_points[k];
        let f = -pressure[k] * geom.lengths[k] * geom.normals[k];
        loads.force += f;
        loads.moment += cross(&(c - moment_point), &f);
        let v = geom.control_point_velocity(k, qdot);
        loads.power -= f.dot(&v);
        let link = if chained { geom.link_of_panel[k] } else { 0 };
        if n_links > 0 {
            if link >= n_links {
                return Err(HydroError::invalid(
                    "link_points",
                    format!("{n_links} points"),
                    format!("panel {k} belongs to link {link}"),
                ));
            }
            loads.link_forces[link] += f;
            loads.link_moments[link] += cross(&(c - link_points[link]), &f);
        }
    }
    Ok(loads)
}
