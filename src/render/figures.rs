//! The still pictures of a run, in SVG with equal axes: the body profile at
//! chosen times over the path (the seed's Fig. 17a) and the trajectory with the
//! vehicle outline drawn every few seconds and the waypoints.

use std::path::Path;

use super::RenderError;
use crate::io::plot::{colours, figure, Chart, Outlines, Series};
use crate::io::{Frame, Snapshots};

/// The frame nearest in time to each of `times` (each at most once, in time order).
pub fn frames_at<'a>(frames: &[&'a Frame], times: &[f64]) -> Vec<&'a Frame> {
    let mut picked: Vec<&Frame> = Vec::new();
    for &t in times {
        let nearest = frames
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()));
        if let Some(f) = nearest {
            if !picked.iter().any(|p| std::ptr::eq(*p, *f)) {
                picked.push(f);
            }
        }
    }
    picked.sort_by(|a, b| a.t.total_cmp(&b.t));
    picked
}

/// Eight times spread evenly over the frames' span, first and last included.
pub fn spread_times(frames: &[&Frame], count: usize) -> Vec<f64> {
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else {
        return Vec::new();
    };
    let n = count.max(2);
    (0..n)
        .map(|i| first.t + (last.t - first.t) * i as f64 / (n - 1) as f64)
        .collect()
}

/// A step of 1, 2 or 5 × 10^k seconds giving about `count` outlines over `span`.
pub fn nice_step(span: f64, count: f64) -> f64 {
    let raw = (span / count).max(1e-6);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

fn outline(f: &Frame) -> Vec<(f64, f64)> {
    f.body_nodes().collect()
}

fn label(f: &Frame) -> String {
    format!("{:.2} s", f.t)
}

/// The profile plot: the outlines at `times` over the centre-of-mass `track`.
pub fn profile(
    path: &Path,
    snapshots: &Snapshots,
    frames: &[&Frame],
    times: &[f64],
    track: &[(f64, f64)],
) -> Result<usize, RenderError> {
    let picked = frames_at(frames, times);
    let shapes: Vec<Vec<(f64, f64)>> = picked.iter().map(|f| outline(f)).collect();
    let labels: Vec<String> = picked.iter().map(|f| label(f)).collect();
    let title = titled(&snapshots.header.name, "body profile at the times marked");
    figure(
        path,
        &Chart {
            title: &title,
            x_label: "x (m)",
            y_label: "y (m)",
            equal_axes: true,
        },
        &[Series {
            name: "centre of mass",
            points: track,
        }],
        &[Outlines {
            name: "body",
            shapes: &shapes,
            colour: colours::BODY,
            labels: &labels,
        }],
    )?;
    Ok(picked.len())
}

/// The trajectory plot: the centre-of-mass `track`, the waypoints and the
/// outline every `step` seconds (a round step giving about ten outlines).
pub fn trajectory(
    path: &Path,
    snapshots: &Snapshots,
    frames: &[&Frame],
    track: &[(f64, f64)],
) -> Result<usize, RenderError> {
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else {
        return Err(RenderError::Empty);
    };
    let step = nice_step(last.t - first.t, 10.0);
    let k0 = (first.t / step).ceil() as i64;
    let k1 = (last.t / step + 1e-9).floor() as i64;
    let times: Vec<f64> = (k0..=k1).map(|k| k as f64 * step).collect();
    let picked = frames_at(frames, &times);
    let shapes: Vec<Vec<(f64, f64)>> = picked.iter().map(|f| outline(f)).collect();
    let labels: Vec<String> = picked.iter().map(|f| label(f)).collect();
    let waypoints: Vec<(f64, f64)> = snapshots
        .header
        .waypoints
        .iter()
        .map(|w| (w[0], w[1]))
        .collect();
    let mut series = Vec::new();
    if !waypoints.is_empty() {
        series.push(Series {
            name: "waypoints",
            points: &waypoints,
        });
    }
    series.push(Series {
        name: "centre of mass",
        points: track,
    });
    let what = format!("trajectory, the body every {} s", trim(step));
    let title = titled(&snapshots.header.name, &what);
    let name = "body";
    figure(
        path,
        &Chart {
            title: &title,
            x_label: "x (m)",
            y_label: "y (m)",
            equal_axes: true,
        },
        &series,
        &[Outlines {
            name,
            shapes: &shapes,
            colour: colours::BODY,
            labels: &labels,
        }],
    )?;
    Ok(picked.len())
}

fn trim(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

fn titled(name: &str, what: &str) -> String {
    if name.is_empty() {
        what.to_owned()
    } else {
        format!("{name}: {what}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_one_two_five() {
        assert_eq!(nice_step(20.0, 10.0), 2.0);
        assert_eq!(nice_step(4.0, 10.0), 0.5);
        assert_eq!(nice_step(100.0, 10.0), 10.0);
        assert_eq!(nice_step(30.0, 10.0), 5.0);
    }
}
