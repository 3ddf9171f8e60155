//! The animated GIF of the body and its wake: one GIF frame per snapshot,
//! vortices coloured by the sign of Γ and sized by √|Γ|, the camera following
//! the vehicle or fixed on the whole run, the time stamp and a one-chord scale
//! bar in the corner. Drawn on [`Raster`] with one global palette.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use super::raster::Raster;
use super::{Camera, RenderError};
use crate::io::plot::colours::{self, Rgb};
use crate::io::{Frame, Snapshots};

/// Palette indices.
const BACKGROUND: u8 = 0;
const BODY_FILL: u8 = 1;
const BODY: u8 = 2;
const POSITIVE: u8 = 3;
const NEGATIVE: u8 = 4;
const TEXT: u8 = 5;
const PATH: u8 = 6;
const WAYPOINTS: u8 = 7;

fn palette() -> Vec<u8> {
    let c: [Rgb; 8] = [
        Rgb(0xff, 0xff, 0xff),
        colours::BODY_FILL,
        colours::BODY,
        colours::VORTEX_POSITIVE,
        colours::VORTEX_NEGATIVE,
        Rgb(0, 0, 0),
        colours::PATH,
        colours::WAYPOINTS,
    ];
    c.iter().flat_map(|c| [c.0, c.1, c.2]).collect()
}

/// How world coordinates map to pixels: `scale` pixels per metre about a centre.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub cx: f64,
    pub cy: f64,
    pub scale: f64,
    pub width: usize,
    pub height: usize,
}

impl View {
    pub fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        (
            0.5 * self.width as f64 + (x - self.cx) * self.scale,
            0.5 * self.height as f64 - (y - self.cy) * self.scale,
        )
    }

    /// A view of the box [x0, x1] × [y0, y1] with equal axes.
    fn fitting(x0: f64, x1: f64, y0: f64, y1: f64, width: usize, height: usize) -> Self {
        let scale = (width as f64 / (x1 - x0).max(1e-9)).min(height as f64 / (y1 - y0).max(1e-9));
        View {
            cx: 0.5 * (x0 + x1),
            cy: 0.5 * (y0 + y1),
            scale,
            width,
            height,
        }
    }
}

/// The view of `frame`: following its vehicle (four chords across the
/// smaller side), or the fixed view of every body position in `frames`.
pub fn view_of(
    camera: Camera,
    frame: &Frame,
    frames: &[&Frame],
    chord: f64,
    (width, height): (usize, usize),
) -> View {
    match camera {
        Camera::Follow => View {
            cx: frame.pose[0],
            cy: frame.pose[1],
            scale: width.min(height) as f64 / (4.0 * chord),
            width,
            height,
        },
        Camera::Fixed => {
            let (mut x0, mut x1, mut y0, mut y1) = (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            );
            for (x, y) in frames.iter().flat_map(|f| f.body_nodes()) {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
            if !x0.is_finite() {
                (x0, x1, y0, y1) = (-chord, chord, -chord, chord);
            }
            let m = 0.5 * chord;
            View::fitting(x0 - m, x1 + m, y0 - m, y1 + m, width, height)
        }
    }
}

/// The circulation that gets the largest dot: the 98th percentile of |Γ|
/// over `frames` (amalgamated far-wake vortices would otherwise dwarf the rest).
pub fn circulation_scale(frames: &[&Frame]) -> f64 {
    let mut g: Vec<f64> = frames
        .iter()
        .flat_map(|f| f.vortices().map(|v| v.2.abs()))
        .filter(|g| g.is_finite() && *g > 0.0)
        .collect();
    if g.is_empty() {
        return 1.0;
    }
    let k = ((g.len() - 1) as f64 * 0.98) as usize;
    let (_, v, _) = g.select_nth_unstable_by(k, f64::total_cmp);
    *v
}

/// Dot radius in pixels of a vortex of circulation `gamma`.
pub fn dot_radius(gamma: f64, scale: f64) -> f64 {
    (1.0 + 3.5 * (gamma.abs() / scale).sqrt()).min(6.0)
}

/// Draws `frame` into `r`: the path so far (`track`), the waypoints, the
/// wake, the body, the time stamp and the scale bar.
pub fn draw_frame(
    r: &mut Raster,
    view: &View,
    frame: &Frame,
    track: &[(f64, f64)],
    waypoints: &[[f64; 2]],
    gamma_scale: f64,
    chord: f64,
) {
    r.clear(BACKGROUND);
    for w in track.windows(2) {
        let (a, b) = (view.to_pixel(w[0].0, w[0].1), view.to_pixel(w[1].0, w[1].1));
        r.line(a.0, a.1, b.0, b.1, 1.0, PATH);
    }
    for w in waypoints {
        let (x, y) = view.to_pixel(w[0], w[1]);
        r.disc(x, y, 4.0, WAYPOINTS);
    }
    for (x, y, g) in frame.vortices() {
        let (px, py) = view.to_pixel(x, y);
        let colour = if g >= 0.0 { POSITIVE } else { NEGATIVE };
        r.disc(px, py, dot_radius(g, gamma_scale), colour);
    }
    let outline: Vec<(f64, f64)> = frame
        .body_nodes()
        .map(|(x, y)| view.to_pixel(x, y))
        .collect();
    r.polygon(&outline, BODY_FILL);
    for w in outline.windows(2) {
        r.line(w[0].0, w[0].1, w[1].0, w[1].1, 1.0, BODY);
    }
    r.text(8, 8, &format!("t = {:.2} s", frame.t), 2, TEXT);
    // A scale bar of one chord, bottom left.
    let len = chord * view.scale;
    let (x0, y0) = (10.0, r.height as f64 - 12.0);
    r.line(x0, y0, x0 + len, y0, 2.0, TEXT);
    let label = format!("{} m", trim(chord));
    r.text(x0 as i64, y0 as i64 - 20, &label, 2, TEXT);
}

fn trim(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Writes the animation of `frames` (times in order) of `snapshots` to `path`
/// at `fps` frames per second. Returns the number of frames.
pub fn write_gif(
    path: &Path,
    snapshots: &Snapshots,
    frames: &[&Frame],
    camera: Camera,
    size: (usize, usize),
    fps: f64,
) -> Result<usize, RenderError> {
    let file_error = |e: std::io::Error| RenderError::File(path.to_path_buf(), e.to_string());
    let gif_error = |e: gif::EncodingError| RenderError::File(path.to_path_buf(), e.to_string());
    let (w, h) = size;
    let (w16, h16) = (
        u16::try_from(w).map_err(|_| RenderError::Option("--size", "at most 65535".into()))?,
        u16::try_from(h).map_err(|_| RenderError::Option("--size", "at most 65535".into()))?,
    );
    let file = BufWriter::new(File::create(path).map_err(file_error)?);
    let mut encoder = gif::Encoder::new(file, w16, h16, &palette()).map_err(gif_error)?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(gif_error)?;
    let delay = (100.0 / fps).round().clamp(2.0, 65535.0) as u16;
    let chord = snapshots.header.chord;
    let gamma_scale = circulation_scale(frames);
    let mut raster = Raster::new(w, h);
    let mut track = Vec::new();
    for frame in frames {
        track.push((frame.pose[0], frame.pose[1]));
        let view = view_of(camera, frame, frames, chord, size);
        draw_frame(
            &mut raster,
            &view,
            frame,
            &track,
            &snapshots.header.waypoints,
            gamma_scale,
            chord,
        );
        let mut f = gif::Frame::from_indexed_pixels(w16, h16, raster.pixels.clone(), None);
        f.delay = delay;
        encoder.write_frame(&f).map_err(gif_error)?;
    }
    Ok(frames.len())
}
