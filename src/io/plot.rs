//! SVG line charts (plotters, no system fonts needed).

use std::path::Path;

use plotters::prelude::*;

use super::IoError;

/// One named curve of (x, y) points.
pub struct Series<'a> {
    /// Legend entry.
    pub name: &'a str,
    /// The points, in drawing order.
    pub points: &'a [(f64, f64)],
}

/// What a chart shows.
pub struct Chart<'a> {
    /// Chart title.
    pub title: &'a str,
    /// Label of the x axis.
    pub x_label: &'a str,
    /// Label of the y axis.
    pub y_label: &'a str,
    /// Equal scales on both axes (for trajectories).
    pub equal_axes: bool,
}

/// The project's colours, shared by every plot, the animation and the
/// results page: one colour per kind of thing, whatever the picture.
pub mod colours {
    /// An sRGB colour.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub struct Rgb(pub u8, pub u8, pub u8);

    impl Rgb {
        /// `#rrggbb`.
        pub fn hex(self) -> String {
            format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
        }
    }

    /// The vehicle's path (centre of mass) and the first curve of a time plot.
    pub const PATH: Rgb = Rgb(0x1f, 0x77, 0xb4);
    /// Waypoints and the planned path.
    pub const WAYPOINTS: Rgb = Rgb(0xff, 0x7f, 0x0e);
    /// The body's outline.
    pub const BODY: Rgb = Rgb(0x22, 0x22, 0x22);
    /// The body's fill in the animation and on the page.
    pub const BODY_FILL: Rgb = Rgb(0x8c, 0x8c, 0x8c);
    /// Counter-clockwise (Γ > 0) wake vortices.
    pub const VORTEX_POSITIVE: Rgb = Rgb(0xd6, 0x27, 0x28);
    /// Clockwise (Γ < 0) wake vortices.
    pub const VORTEX_NEGATIVE: Rgb = Rgb(0x21, 0x66, 0xac);
    /// Further curves of a plot, after [`PATH`].
    pub const CYCLE: [Rgb; 6] = [
        PATH,
        Rgb(0x2c, 0xa0, 0x2c),
        Rgb(0x94, 0x67, 0xbd),
        Rgb(0x8c, 0x56, 0x4b),
        Rgb(0xe3, 0x77, 0xc2),
        Rgb(0x17, 0xbe, 0xcf),
    ];
}

use colours::Rgb;

/// The colour of curve `i` named `name`: the project's colour for the things
/// it names (waypoints, the centre of mass), else the cycle.
pub fn series_colour(name: &str, i: usize) -> Rgb {
    match name {
        "waypoints" => colours::WAYPOINTS,
        "centre of mass" => colours::PATH,
        _ => colours::CYCLE[i % colours::CYCLE.len()],
    }
}

/// Closed outlines drawn in one colour (the body at chosen times).
pub struct Outlines<'a> {
    /// Legend entry.
    pub name: &'a str,
    /// Each outline's points (closed: the last joined to the first).
    pub shapes: &'a [Vec<(f64, f64)>],
    /// Their colour.
    pub colour: Rgb,
    /// Labels drawn beside each outline's first point (e.g. its time); empty for none.
    pub labels: &'a [String],
}

/// Draws `series` as lines into an SVG file at `path`. Non-finite points are skipped.
pub fn line_chart(path: &Path, chart: &Chart, series: &[Series]) -> Result<(), IoError> {
    figure(path, chart, series, &[])
}

/// Draws `series` as unjoined markers (a colour and a shape per series: circle,
/// triangle, cross in turn) into an SVG file at `path`, for samples on a grid
/// (the seed's Fig. 13). Non-finite points are skipped.
pub fn scatter_chart(path: &Path, chart: &Chart, series: &[Series]) -> Result<(), IoError> {
    samples_and_lines(path, chart, series, &[])
}

/// Draws `samples` as unjoined markers (as [`scatter_chart`]) and `lines` as
/// lines into an SVG file at `path`; sample set i and line i share a colour
/// (samples with their fit, the seed's Fig. 11). Non-finite points are skipped.
pub fn samples_and_lines(
    path: &Path,
    chart: &Chart,
    samples: &[Series],
    lines: &[Series],
) -> Result<(), IoError> {
    draw(path, chart, lines, samples, &[]).map_err(|e| IoError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Draws `series` as lines and `outlines` as closed shapes into an SVG file
/// at `path`, with the legend to the right of the plot (never over the data).
pub fn figure(
    path: &Path,
    chart: &Chart,
    series: &[Series],
    outlines: &[Outlines],
) -> Result<(), IoError> {
    draw(path, chart, series, &[], outlines).map_err(|e| IoError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Size of the SVG figures, pixels.
const SIZE: (u32, u32) = (900, 600);
/// Margin, x-label and y-label areas and the caption, pixels.
const MARGIN: u32 = 15;
const X_LABEL_AREA: u32 = 45;
const Y_LABEL_AREA: u32 = 70;
const CAPTION: u32 = 40;
/// Width of the legend strip right of the plot, pixels.
const LEGEND: u32 = 190;

/// Pixel size of the plotting area of a figure with (or without) a legend.
fn plotting_area(legend: bool) -> (f64, f64) {
    let w = SIZE.0 - 2 * MARGIN - Y_LABEL_AREA - if legend { LEGEND } else { 0 };
    let h = SIZE.1 - CAPTION - 2 * MARGIN - X_LABEL_AREA;
    (w as f64, h as f64)
}

/// Widens the narrower of the ranges so that one unit spans the same number
/// of pixels on both axes of a `width` × `height` plotting area.
pub fn equal_axes(
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (width, height): (f64, f64),
) -> ((f64, f64), (f64, f64)) {
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let scale = ((x1 - x0) / width).max((y1 - y0) / height);
    let (hx, hy) = (0.5 * scale * width, 0.5 * scale * height);
    ((cx - hx, cx + hx), (cy - hy, cy + hy))
}

fn plot_colour(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Draws `lines` as lines, `samples` as markers and `outlines` as closed shapes.
fn draw(
    path: &Path,
    chart: &Chart,
    lines: &[Series],
    samples: &[Series],
    outlines: &[Outlines],
) -> Result<(), Box<dyn std::error::Error>> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let all = || {
        lines
            .iter()
            .chain(samples)
            .flat_map(|s| s.points.iter())
            .chain(outlines.iter().flat_map(|o| o.shapes.iter().flatten()))
            .filter(finite)
    };
    let (mut x0, mut x1, mut y0, mut y1) = all().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), p| (a.min(p.0), b.max(p.0), c.min(p.1), d.max(p.1)),
    );
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    let pad = |lo: f64, hi: f64| {
        let m = ((hi - lo) * 0.05).max(1e-9 * (1.0 + lo.abs().max(hi.abs())));
        (lo - m, hi + m)
    };
    (x0, x1) = pad(x0, x1);
    (y0, y1) = pad(y0, y1);
    let legend = lines.len() + samples.len() + outlines.len() > 1;
    if chart.equal_axes {
        ((x0, x1), (y0, y1)) = equal_axes((x0, x1), (y0, y1), plotting_area(legend));
    }
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(CAPTION);
    top.titled(chart.title, ("sans-serif", 22))?;
    let (plot, strip) = if legend {
        body.split_horizontally(SIZE.0 - LEGEND)
    } else {
        let w = SIZE.0;
        body.split_horizontally(w)
    };
    let mut ctx = ChartBuilder::on(&plot)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ctx.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .draw()?;
    // (name, colour, outline, marker shape or none for a line)
    let mut entries: Vec<(String, RGBColor, bool, Option<usize>)> = Vec::new();
    for o in outlines {
        let colour = plot_colour(o.colour);
        for (k, shape) in o.shapes.iter().enumerate() {
            let mut closed: Vec<(f64, f64)> =
                shape.iter().copied().filter(|p| finite(&p)).collect();
            if let Some(&first) = closed.first() {
                closed.push(first);
            }
            ctx.draw_series(std::iter::once(PathElement::new(
                closed.clone(),
                colour.stroke_width(1),
            )))?;
            if let (Some(label), Some(&p)) = (o.labels.get(k), closed.first()) {
                ctx.draw_series(std::iter::once(Text::new(
                    label.clone(),
                    p,
                    ("sans-serif", 13).into_font().color(&colour),
                )))?;
            }
        }
        entries.push((o.name.to_owned(), colour, true, None));
    }
    for (i, s) in samples.iter().enumerate() {
        let colour = plot_colour(series_colour(s.name, i));
        let points = s.points.iter().copied().filter(|p| finite(&p));
        // Circle, triangle, cross in turn.
        match i % 3 {
            0 => ctx.draw_series(points.map(|p| Circle::new(p, MARKER, colour.filled())))?,
            1 => ctx
                .draw_series(points.map(|p| TriangleMarker::new(p, MARKER + 1, colour.filled())))?,
            _ => ctx.draw_series(points.map(|p| Cross::new(p, MARKER, colour.stroke_width(2))))?,
        };
        entries.push((s.name.to_owned(), colour, false, Some(i)));
    }
    for (i, s) in lines.iter().enumerate() {
        let colour = plot_colour(series_colour(s.name, i));
        let points = s.points.iter().copied().filter(|p| finite(&p));
        ctx.draw_series(LineSeries::new(points, colour.stroke_width(2)))?;
        entries.push((s.name.to_owned(), colour, false, None));
    }
    if legend {
        // The legend in its own strip right of the plot: it covers no data.
        for (k, (name, colour, outline, shape)) in entries.iter().enumerate() {
            let y = MARGIN as i32 + 10 + 24 * k as i32;
            let style = colour.stroke_width(if *outline { 1 } else { 2 });
            match shape {
                Some(i) => match i % 3 {
                    0 => strip.draw(&Circle::new((17, y), MARKER, colour.filled()))?,
                    1 => strip.draw(&TriangleMarker::new((17, y), MARKER + 1, colour.filled()))?,
                    _ => strip.draw(&Cross::new((17, y), MARKER, colour.stroke_width(2)))?,
                },
                None => strip.draw(&PathElement::new(vec![(5, y), (30, y)], style))?,
            }
            strip.draw(&Text::new(
                name.clone(),
                (36, y - 7),
                ("sans-serif", 15).into_font(),
            ))?;
        }
    }
    root.present()?;
    Ok(())
}

/// Size of the markers of [`scatter_chart`], pixels.
const MARKER: i32 = 5;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_an_svg_with_the_labels() {
        let path = std::env::temp_dir().join(format!("biofish-plot-{}.svg", std::process::id()));
        let pts: Vec<_> = (0..50)
            .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
            .collect();
        let chart = Chart {
            title: "sine",
            x_label: "t (s)",
            y_label: "y (m)",
            equal_axes: false,
        };
        line_chart(
            &path,
            &chart,
            &[
                Series {
                    name: "sin",
                    points: &pts,
                },
                Series {
                    name: "nan",
                    points: &[(f64::NAN, 1.0)],
                },
            ],
        )
        .unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("<svg") && svg.contains("t (s)") && svg.contains("sine"));
        std::fs::remove_file(path).unwrap();
    }

    #[test]
    fn a_scatter_chart_draws_a_marker_per_point_and_no_lines() {
        let path = std::env::temp_dir().join(format!("biofish-scatter-{}.svg", std::process::id()));
        let a = [(0.0, 1.0), (1.0, 2.0), (2.0, 1.5)];
        let b = [(0.0, 0.5), (1.0, 0.7)];
        let chart = Chart {
            title: "grid",
            x_label: "V",
            y_label: "dV",
            equal_axes: false,
        };
        let series = [
            Series {
                name: "a",
                points: &a,
            },
            Series {
                name: "b",
                points: &b,
            },
        ];
        scatter_chart(&path, &chart, &series).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        // Three circles of `a` and its legend marker; two triangles of `b` and its legend marker.
        assert_eq!(svg.matches("<circle").count(), 4, "{svg}");
        assert_eq!(svg.matches("<polygon").count(), 3, "{svg}");
        line_chart(&path, &chart, &series).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert_eq!(svg.matches("<circle").count(), 0);
        std::fs::remove_file(path).unwrap();
    }
}
