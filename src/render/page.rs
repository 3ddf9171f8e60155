//! The results page: one self-contained `index.html` (no server, no network,
//! no external script) with the run's summary, every plot inline, the
//! animation as a base64 GIF and a time slider that draws the body and the
//! wake of any snapshot on a `<canvas>` from the snapshot data embedded in
//! the page (positions to 0.1 mm, circulations to 4 significant digits).
//!
//! The canvas view, for tests that read it back: with the fixed camera, the
//! box of every body node of the embedded frames, widened by half a chord on
//! each side, fitted with equal axes and centred; with the follow camera,
//! four chords across the smaller side, centred on the frame's centre of mass.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::animation::circulation_scale;
use super::RenderError;
use crate::io::plot::colours;
use crate::io::{Frame, Snapshots};

/// The frames as the page's script reads them.
#[derive(Serialize)]
struct PageData<'a> {
    name: &'a str,
    chord: f64,
    core_radius: f64,
    waypoints: &'a [[f64; 2]],
    gamma_scale: f64,
    colours: PageColours,
    frames: Vec<PageFrame>,
}

#[derive(Serialize)]
struct PageColours {
    body: String,
    body_fill: String,
    positive: String,
    negative: String,
    path: String,
    waypoints: String,
}

#[derive(Serialize)]
struct PageFrame {
    t: f64,
    pose: [f64; 3],
    body: Vec<f64>,
    wake: Vec<f64>,
}

fn round(x: f64, step: f64) -> f64 {
    (x / step).round() * step
}

fn significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return 0.0;
    }
    let p = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * p).round() / p
}

fn page_frame(f: &Frame) -> PageFrame {
    let pos = |x: f64| round(x, 1e-4);
    PageFrame {
        t: round(f.t, 1e-6),
        pose: [pos(f.pose[0]), pos(f.pose[1]), round(f.pose[2], 1e-5)],
        body: f.body.iter().map(|&x| pos(x)).collect(),
        wake: f
            .wake
            .chunks_exact(3)
            .flat_map(|v| [pos(v[0]), pos(v[1]), significant(v[2], 4)])
            .collect(),
    }
}

/// What goes on the page besides the data.
pub struct PageParts<'a> {
    /// `summary.json` as read, if the run wrote one.
    pub summary: Option<serde_json::Value>,
    /// (title, SVG text) of every plot.
    pub plots: Vec<(String, String)>,
    /// The animation's bytes, if made.
    pub gif: Option<Vec<u8>>,
    /// The snapshot file's name, for the caption.
    pub source: &'a str,
}

/// Writes the page to `path`.
pub fn write_page(
    path: &Path,
    snapshots: &Snapshots,
    frames: &[&Frame],
    parts: &PageParts,
) -> Result<(), RenderError> {
    let h = &snapshots.header;
    let data = PageData {
        name: &h.name,
        chord: h.chord,
        core_radius: h.core_radius,
        waypoints: &h.waypoints,
        gamma_scale: circulation_scale(frames),
        colours: PageColours {
            body: colours::BODY.hex(),
            body_fill: colours::BODY_FILL.hex(),
            positive: colours::VORTEX_POSITIVE.hex(),
            negative: colours::VORTEX_NEGATIVE.hex(),
            path: colours::PATH.hex(),
            waypoints: colours::WAYPOINTS.hex(),
        },
        frames: frames.iter().map(|f| page_frame(f)).collect(),
    };
    // Inside <script>: no "</" may appear; JSON allows \u003c for '<'.
    let json = serde_json::to_string(&data)
        .map_err(|e| RenderError::File(path.to_path_buf(), e.to_string()))?
        .replace('<', "\\u003c");
    let title = if h.name.is_empty() {
        "biofish run".to_owned()
    } else {
        format!("biofish: {}", h.name)
    };
    let mut html = String::with_capacity(json.len() + 200_000);
    let _ = write!(
        html,
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em auto; max-width: 960px; color: #222; }}
table {{ border-collapse: collapse; }} td, th {{ border: 1px solid #ccc; padding: 2px 8px; text-align: left; }}
.plot svg {{ max-width: 100%; height: auto; }} canvas {{ border: 1px solid #ccc; }}
.key span {{ display: inline-block; width: 0.8em; height: 0.8em; border-radius: 50%; margin: 0 0.3em 0 1em; }}
</style></head><body>
<h1>{}</h1>
<p>Snapshots: <code>{}</code>, {} frames every {} s from t = {:.3} s to {:.3} s; core radius {} m. Made by <code>biofish render</code>.</p>
"#,
        escape(&title),
        escape(parts.source),
        frames.len(),
        h.interval,
        frames.first().map_or(0.0, |f| f.t),
        frames.last().map_or(0.0, |f| f.t),
        h.core_radius
    );
    if let Some(summary) = &parts.summary {
        html.push_str("<h2>Summary</h2>\n<table>\n");
        if let Some(map) = summary.as_object() {
            for (k, v) in map {
                let text = match v {
                    serde_json::Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                let _ = writeln!(
                    html,
                    "<tr><th>{}</th><td>{}</td></tr>",
                    escape(k),
                    escape(&text)
                );
            }
        }
        html.push_str("</table>\n");
    }
    let _ = write!(
        html,
        r#"<h2>Body and wake at any instant</h2>
<p><input id="slider" type="range" min="0" max="{}" value="0" step="1" style="width: 70%">
<span id="time">t = 0 s</span>
<select id="camera"><option value="fixed">fixed camera</option><option value="follow">follow the vehicle</option></select></p>
<canvas id="view" width="900" height="500"></canvas>
<p class="key"><span style="background:{}"></span>body<span style="background:{}"></span>counter-clockwise vortex (Γ &gt; 0)<span style="background:{}"></span>clockwise vortex (Γ &lt; 0)<span style="background:{}"></span>path of the centre of mass<span style="background:{}"></span>waypoints. Dot area grows with |Γ|.</p>
"#,
        frames.len().saturating_sub(1),
        data.colours.body_fill,
        data.colours.positive,
        data.colours.negative,
        data.colours.path,
        data.colours.waypoints
    );
    if let Some(gif) = &parts.gif {
        let _ = write!(
            html,
            "<h2>Animation</h2>\n<p><img alt=\"body and wake animation\" src=\"data:image/gif;base64,{}\"></p>\n",
            base64(gif)
        );
    }
    if !parts.plots.is_empty() {
        html.push_str("<h2>Plots</h2>\n");
        for (name, svg) in &parts.plots {
            let _ = write!(
                html,
                "<div class=\"plot\"><h3>{}</h3>\n{}</div>\n",
                escape(name),
                strip_prolog(svg)
            );
        }
    }
    let _ = write!(
        html,
        "<script id=\"snapshot-data\" type=\"application/json\">{json}</script>\n<script>\n{SCRIPT}</script>\n</body></html>\n"
    );
    std::fs::write(path, html).map_err(|e| RenderError::File(path.to_path_buf(), e.to_string()))
}

/// The slider's drawing, the same picture as the animation's frames.
const SCRIPT: &str = r#"'use strict';
const data = JSON.parse(document.getElementById('snapshot-data').textContent);
const canvas = document.getElementById('view');
const ctx = canvas.getContext('2d');
const slider = document.getElementById('slider');
const camera = document.getElementById('camera');
const stamp = document.getElementById('time');
let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
for (const f of data.frames) {
  for (let i = 0; i + 1 < f.body.length; i += 2) {
    x0 = Math.min(x0, f.body[i]); x1 = Math.max(x1, f.body[i]);
    y0 = Math.min(y0, f.body[i + 1]); y1 = Math.max(y1, f.body[i + 1]);
  }
}
if (!isFinite(x0)) { x0 = -data.chord; x1 = data.chord; y0 = -data.chord; y1 = data.chord; }
const m = 0.5 * data.chord;
x0 -= m; x1 += m; y0 -= m; y1 += m;
function view(f) {
  const w = canvas.width, h = canvas.height;
  if (camera.value === 'follow') {
    return { cx: f.pose[0], cy: f.pose[1], s: Math.min(w, h) / (4 * data.chord) };
  }
  return { cx: 0.5 * (x0 + x1), cy: 0.5 * (y0 + y1),
           s: Math.min(w / Math.max(x1 - x0, 1e-9), h / Math.max(y1 - y0, 1e-9)) };
}
function radius(g) { return Math.min(1 + 3.5 * Math.sqrt(Math.abs(g) / data.gamma_scale), 6); }
function draw(k) {
  const f = data.frames[k];
  if (!f) return;
  const v = view(f), w = canvas.width, h = canvas.height;
  const px = (x) => 0.5 * w + (x - v.cx) * v.s;
  const py = (y) => 0.5 * h - (y - v.cy) * v.s;
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, w, h);
  ctx.strokeStyle = data.colours.path; ctx.lineWidth = 1;
  ctx.beginPath();
  for (let j = 0; j <= k; j++) {
    const p = data.frames[j].pose;
    if (j === 0) ctx.moveTo(px(p[0]), py(p[1])); else ctx.lineTo(px(p[0]), py(p[1]));
  }
  ctx.stroke();
  ctx.fillStyle = data.colours.waypoints;
  for (const p of data.waypoints) { ctx.beginPath(); ctx.arc(px(p[0]), py(p[1]), 4, 0, 2 * Math.PI); ctx.fill(); }
  for (let i = 0; i + 2 < f.wake.length; i += 3) {
    const g = f.wake[i + 2];
    ctx.fillStyle = g >= 0 ? data.colours.positive : data.colours.negative;
    ctx.beginPath(); ctx.arc(px(f.wake[i]), py(f.wake[i + 1]), radius(g), 0, 2 * Math.PI); ctx.fill();
  }
  ctx.beginPath();
  for (let i = 0; i + 1 < f.body.length; i += 2) {
    if (i === 0) ctx.moveTo(px(f.body[i]), py(f.body[i + 1])); else ctx.lineTo(px(f.body[i]), py(f.body[i + 1]));
  }
  ctx.closePath();
  ctx.fillStyle = data.colours.body_fill; ctx.fill();
  ctx.strokeStyle = data.colours.body; ctx.stroke();
  const len = data.chord * v.s;
  ctx.fillStyle = '#000000'; ctx.fillRect(10, h - 13, len, 2);
  ctx.font = '14px sans-serif'; ctx.fillText(data.chord + ' m', 10, h - 20);
  stamp.textContent = 't = ' + f.t.toFixed(2) + ' s';
}
slider.addEventListener('input', () => draw(Number(slider.value)));
camera.addEventListener('change', () => draw(Number(slider.value)));
draw(0);
"#;

/// An SVG file's text without its XML prolog, to inline in HTML.
fn strip_prolog(svg: &str) -> &str {
    match (svg.starts_with("<?xml"), svg.find("?>")) {
        (true, Some(i)) => svg[i + 2..].trim_start(),
        _ => svg,
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Standard base64 (RFC 4648) with padding.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            if i <= c.len() {
                out.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_examples() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
    }

    #[test]
    fn rounding_keeps_four_significant_digits() {
        assert_eq!(significant(0.00123456, 4), 0.001235);
        assert_eq!(significant(-12345.0, 4), -12350.0);
        assert_eq!(significant(0.0, 4), 0.0);
    }
}
