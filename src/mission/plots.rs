//! The four standard plots of a run: the centre-of-mass track (with the
//! waypoint path of a mission), the tail-root deflection, the joint-6 torque
//! and the speed against time. The axis labels carry the schema's names.

use std::path::{Path, PathBuf};

use crate::coupling::Outputs;
use crate::io::plot::{line_chart, Chart, Series};
use crate::io::IoError;

/// The files [`standard_plots`] writes, in order.
pub const PLOT_FILES: [&str; 4] = [
    "trajectory.svg",
    "tail_root.svg",
    "torque6.svg",
    "speed.svg",
];

/// Draws the four plots of `history` into `dir` (created if needed); `title`
/// prefixes each chart's title, `waypoints` is a mission's path. Returns the
/// files written.
pub fn standard_plots(
    dir: &Path,
    title: &str,
    history: &[Outputs],
    waypoints: Option<&[[f64; 2]]>,
) -> Result<Vec<PathBuf>, IoError> {
    std::fs::create_dir_all(dir).map_err(|source| IoError::File {
        path: dir.to_path_buf(),
        source,
    })?;
    let series = |f: fn(&Outputs) -> (f64, f64)| history.iter().map(f).collect::<Vec<_>>();
    let track = series(|o| (o.x, o.y));
    let tail = series(|o| (o.t, o.tail_root.to_degrees()));
    let torque = series(|o| (o.t, o.joint_torques[5]));
    let speed = series(|o| (o.t, o.speed));
    let path: Vec<(f64, f64)> = waypoints
        .unwrap_or_default()
        .iter()
        .map(|w| (w[0], w[1]))
        .collect();
    let titled = |what: &str| {
        if title.is_empty() {
            what.to_owned()
        } else {
            format!("{title}: {what}")
        }
    };
    let mut trajectory = Vec::new();
    if !path.is_empty() {
        trajectory.push(Series {
            name: "waypoints",
            points: &path,
        });
    }
    trajectory.push(Series {
        name: "centre of mass",
        points: &track,
    });
    let plots = [
        (
            titled("centre-of-mass trajectory"),
            "x (m)",
            "y (m)",
            true,
            trajectory,
        ),
        (
            titled("tail-root deflection"),
            "t (s)",
            "tail_root_angle (deg)",
            false,
            vec![Series {
                name: "tail_root_angle",
                points: &tail,
            }],
        ),
        (
            titled("joint-6 torque"),
            "t (s)",
            "joint_torque[6] (N m)",
            false,
            vec![Series {
                name: "joint_torque[6]",
                points: &torque,
            }],
        ),
        (
            titled("speed"),
            "t (s)",
            "speed (m/s)",
            false,
            vec![Series {
                name: "speed",
                points: &speed,
            }],
        ),
    ];
    let mut written = Vec::new();
    for (file, (title, x_label, y_label, equal_axes, series)) in PLOT_FILES.iter().zip(&plots) {
        let chart = Chart {
            title,
            x_label,
            y_label,
            equal_axes: *equal_axes,
        };
        let out = dir.join(file);
        line_chart(&out, &chart, series)?;
        written.push(out);
    }
    Ok(written)
}
