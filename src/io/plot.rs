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

/// Draws `series` as lines into an SVG file at `path`. Non-finite points are skipped.
pub fn line_chart(path: &Path, chart: &Chart, series: &[Series]) -> Result<(), IoError> {
    draw(path, chart, series).map_err(|e| IoError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

fn draw(path: &Path, chart: &Chart, series: &[Series]) -> Result<(), Box<dyn std::error::Error>> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let all = || series.iter().flat_map(|s| s.points.iter().filter(finite));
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
    let (width, height) = (900u32, 600u32);
    if chart.equal_axes {
        // Widen the narrower range so one metre spans the same pixels on both axes.
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let scale = ((x1 - x0) / width as f64).max((y1 - y0) / height as f64);
        let (hx, hy) = (0.5 * scale * width as f64, 0.5 * scale * height as f64);
        (x0, x1, y0, y1) = (cx - hx, cx + hx, cy - hy, cy + hy);
    }
    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut ctx = ChartBuilder::on(&root)
        .caption(chart.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ctx.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .draw()?;
    for (i, s) in series.iter().enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        ctx.draw_series(LineSeries::new(
            s.points.iter().copied().filter(|p| finite(&p)),
            colour.stroke_width(2),
        ))?
        .label(s.name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    if series.len() > 1 {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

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
}
