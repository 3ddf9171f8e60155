//! Aerofoil sections from coordinate files, re-panelled by an arc-length spline.
//!
//! # Formats
//!
//! Whitespace- (or comma-) separated `x y` pairs, one point a line; blank lines
//! and lines starting with `#` are skipped.
//!
//! - **Selig** (the UIUC database): a name line, then the points from the
//!   trailing edge over the upper surface to the leading edge and back under
//!   the lower surface to the trailing edge. The reverse order (TE → lower → LE
//!   → upper → TE) is accepted too; the name line may be left out.
//! - **Count header** (U2DIIF, ubem2d): a first line of two integers `n le`,
//!   the number of points and the index of the leading edge, then the points
//!   TE → LE → TE. The leading edge is found geometrically (below); `le` is not
//!   used.
//! - **Lednicer**: a name line, a line `n_upper n_lower`, then the upper surface
//!   LE → TE and the lower surface LE → TE.
//!
//! A line of two integers (each ≥ 2) right after the name or at the top is read
//! as a count header when the numbers match the points that follow (`n` points,
//! or `n_upper + n_lower` for Lednicer); otherwise the file is rejected.
//! Anything else (a line that is not two numbers, a non-finite number) is an
//! error naming the file and the line.
//!
//! # Normalisation
//!
//! 1. Exactly repeated consecutive points are dropped (a doubled leading edge is
//!    common); the loop needs at least [`MIN_SECTION_POINTS`] distinct points.
//! 2. The trailing edge is the midpoint of the first and last point and must be
//!    the rightmost point of the file (largest x, within 1 % of the chord): a
//!    file that starts at the leading edge is rejected rather than flown
//!    backwards. The gap between the two ends may be at most
//!    [`MAX_TE_GAP`] of the chord; it is closed by shifting each surface by its
//!    end's offset times the chord fraction x/c (zero at the leading edge),
//!    because the panel method's Kutta condition assumes a closed, sharp
//!    trailing edge.
//! 3. The points are fitted by one natural cubic spline of x(s), y(s) against
//!    the cumulative chord length s of the loop. The leading edge is the point
//!    of the spline farthest from the trailing edge (golden-section search
//!    about the farthest input point). The section is then moved, rotated and
//!    scaled so that the leading edge is at (0, 0) and the trailing edge at
//!    (1, 0): the chord line is the x axis and incidence is measured from it.
//!    A spline commutes with this similarity transform, so the stored points
//!    describe the same curve.
//! 4. The loop must not cross itself (checked on the input polygon, and again
//!    on every re-panelled loop).
//!
//! # Panelling
//!
//! [`CoordinateSection::nodes`] puts `n/2` panels on each side, with nodes at
//! cosine-spaced fractions of that side's spline length (clustered at the
//! leading and trailing edges; both are nodes), as the deforming skin does
//! (`skin.rs`, step 4).
//!
//! ## Reference
//! Selig, M. S., UIUC Airfoil Coordinates Database (file format notes);
//! Drela, M., XFOIL 6.9 documentation (`xfoil_doc.txt`: plain and labelled
//! coordinate files, the leading edge as the point farthest from the trailing
//! edge).

use std::fmt;
use std::path::Path;

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::intersect::first_crossing;
use super::spline::{End, Spline};
use super::GeometryError;

/// Fewest distinct points a section file must give.
pub const MIN_SECTION_POINTS: usize = 8;
/// Largest trailing-edge gap closed, as a fraction of chord (0.5 %). Common
/// files have gaps of 0 to 0.3 %; a blunter trailing edge needs a base panel
/// the Kutta condition here does not model.
pub const MAX_TE_GAP: f64 = 0.005;
/// The trailing edge must be within this fraction of the chord of the largest x.
const TE_RIGHTMOST_TOL: f64 = 0.01;

/// A section given by coordinates, normalised to unit chord: leading edge at
/// the origin, trailing edge at (1, 0), closed trailing edge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoordinateSection {
    /// The name line of the file (empty when it had none).
    pub name: String,
    /// Where the points came from (the file), for messages.
    pub source: String,
    /// Selig order TE → upper → LE → lower → TE; the first and last point are
    /// both (1, 0).
    points: Vec<Vector2<f64>>,
}

/// Where a point came from, for error messages.
#[derive(Clone, Copy, Debug)]
struct Origin {
    line: usize,
}

/// A file error at a place.
fn err(source: &str, line: Option<usize>, detail: impl fmt::Display) -> GeometryError {
    GeometryError::SectionFile {
        location: match line {
            Some(l) => format!("{source}:{l}"),
            None => source.to_string(),
        },
        detail: detail.to_string(),
    }
}

/// The tokens of one line as numbers, if it is exactly two finite numbers.
fn pair(tokens: &[&str]) -> Option<(f64, f64)> {
    if tokens.len() != 2 {
        return None;
    }
    let x: f64 = tokens[0].parse().ok()?;
    let y: f64 = tokens[1].parse().ok()?;
    Some((x, y))
}

/// `v` as a count (an integer ≥ 2), if it is one.
fn count(v: f64) -> Option<usize> {
    (v.fract() == 0.0 && (2.0..1e7).contains(&v)).then_some(v as usize)
}

impl CoordinateSection {
    /// Reads a coordinate file (see the module documentation for the formats).
    pub fn from_file(path: &Path) -> Result<Self, GeometryError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| err(&source, None, format!("cannot read the section file: {e}")))?;
        Self::parse(&text, &source)
    }

    /// Parses the text of a coordinate file; `source` names it in errors.
    pub fn parse(text: &str, source: &str) -> Result<Self, GeometryError> {
        let mut rows: Vec<(usize, Vec<&str>)> = text
            .lines()
            .enumerate()
            .map(|(i, l)| {
                let tokens = l
                    .split(|c: char| c.is_whitespace() || c == ',')
                    .filter(|t| !t.is_empty())
                    .collect::<Vec<_>>();
                (i + 1, tokens)
            })
            .filter(|(_, t)| !t.is_empty() && !t[0].starts_with('#'))
            .collect();
        if rows.is_empty() {
            return Err(err(source, None, "the file holds no points"));
        }
        let mut name = String::new();
        if pair(&rows[0].1).is_none() {
            name = rows[0].1.join(" ");
            rows.remove(0);
        }
        let mut points = Vec::with_capacity(rows.len());
        for (line, tokens) in &rows {
            let (x, y) = pair(tokens).ok_or_else(|| {
                err(
                    source,
                    Some(*line),
                    format!("expected two numbers `x y`, found `{}`", tokens.join(" ")),
                )
            })?;
            if !(x.is_finite() && y.is_finite()) {
                return Err(err(source, Some(*line), "non-finite coordinate"));
            }
            points.push((Vector2::new(x, y), Origin { line: *line }));
        }
        // A count header: the first row, two integers matching what follows.
        if let Some(&(p, o)) = points.first() {
            if let (Some(a), Some(b)) = (count(p.x), count(p.y)) {
                let rest = points.len() - 1;
                if a == rest && b < a {
                    points.remove(0);
                } else if a + b == rest {
                    points.remove(0);
                    points = lednicer_loop(&points, a);
                } else {
                    return Err(err(
                        source,
                        Some(o.line),
                        format!(
                            "a count header `{a} {b}` but {rest} points follow: neither \
                             `n le` with n = {rest} nor Lednicer `n_upper n_lower` with \
                             n_upper + n_lower = {rest}"
                        ),
                    ));
                }
            }
        }
        Self::build(name, source, points)
    }

    /// A section from points in Selig (or reverse) order, in any units; see
    /// the module documentation for the checks.
    pub fn from_points(name: &str, points: &[Vector2<f64>]) -> Result<Self, GeometryError> {
        let points = points
            .iter()
            .enumerate()
            .map(|(i, p)| (*p, Origin { line: i + 1 }))
            .collect();
        Self::build(name.to_string(), "<points>", points)
    }

    fn build(
        name: String,
        source: &str,
        mut pts: Vec<(Vector2<f64>, Origin)>,
    ) -> Result<Self, GeometryError> {
        pts.dedup_by(|b, a| a.0 == b.0);
        if pts.len() < MIN_SECTION_POINTS {
            return Err(err(
                source,
                None,
                format!(
                    "{} distinct points; a section needs at least {MIN_SECTION_POINTS}",
                    pts.len()
                ),
            ));
        }
        let n = pts.len() - 1;
        let (first, last) = (pts[0], pts[n]);
        let te = 0.5 * (first.0 + last.0);
        let (i_le, le) = pts
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p.0))
            .max_by(|a, b| (a.1 - te).norm().total_cmp(&(b.1 - te).norm()))
            .expect("at least MIN_SECTION_POINTS points");
        let chord = (le - te).norm();
        if !(chord > 0.0) || i_le < 2 || n - i_le < 2 {
            return Err(err(
                source,
                Some(pts[i_le].1.line),
                "the leading edge (the point farthest from the trailing edge) must have \
                 at least two points on each side",
            ));
        }
        let (i_right, right) = pts
            .iter()
            .enumerate()
            .max_by(|a, b| a.1 .0.x.total_cmp(&b.1 .0.x))
            .map(|(i, p)| (i, p.0))
            .expect("at least MIN_SECTION_POINTS points");
        if right.x - te.x > TE_RIGHTMOST_TOL * chord {
            return Err(err(
                source,
                Some(first.1.line),
                format!(
                    "the first and last points must be the trailing edge, the rightmost \
                     point (largest x), but line {} has x = {} > {}: a file must run \
                     TE → LE → TE",
                    pts[i_right].1.line, right.x, te.x
                ),
            ));
        }
        let gap = (first.0 - last.0).norm() / chord;
        if gap > MAX_TE_GAP {
            return Err(err(
                source,
                Some(last.1.line),
                format!(
                    "open trailing edge: the gap between lines {} and {} is {:.3} % of the \
                     chord, more than the {} % this solver closes",
                    first.1.line,
                    last.1.line,
                    100.0 * gap,
                    100.0 * MAX_TE_GAP
                ),
            ));
        }
        // Provisional chord frame: LE → (0, 0), TE → (1, 0).
        let frame = Similarity::mapping(le, te);
        let mut local: Vec<Vector2<f64>> = pts.iter().map(|p| frame.apply(p.0)).collect();
        // Close the gap: each side shifted by its end's offset times x/c.
        let (d_first, d_last) = (local[0] - Vector2::x(), local[n] - Vector2::x());
        for (i, p) in local.iter_mut().enumerate() {
            let d = if i <= i_le { d_first } else { d_last };
            *p -= d * p.x.clamp(0.0, 1.0);
        }
        local[0] = Vector2::x();
        local[n] = Vector2::x();
        // Counter-clockwise is Selig's order (TE → upper → LE → lower → TE).
        let mut le_index = i_le;
        if signed_area(&local) < 0.0 {
            local.reverse();
            pts.reverse();
            le_index = n - i_le;
        }
        if let Some((i, j)) = first_crossing(&local) {
            return Err(err(
                source,
                Some(pts[j].1.line),
                format!(
                    "the section crosses itself: the segment from line {} to line {} meets \
                     the one from line {} to line {}",
                    pts[i].1.line,
                    pts[i + 1].1.line,
                    pts[j].1.line,
                    pts[j + 1].1.line
                ),
            ));
        }
        // The leading edge on the spline, and the final chord frame.
        let (spline, s_le) = fit(&local, le_index);
        let frame = Similarity::mapping(spline.eval(s_le).0, Vector2::x());
        let mut points: Vec<_> = local.iter().map(|p| frame.apply(*p)).collect();
        points[0] = Vector2::x();
        points[n] = Vector2::x();
        Ok(Self {
            name,
            source: source.to_string(),
            points,
        })
    }

    /// The normalised points, Selig order (TE → upper → LE → lower → TE).
    pub fn points(&self) -> &[Vector2<f64>] {
        &self.points
    }

    /// A closed clockwise node loop (TE → lower → LE → upper → TE, as
    /// [`super::BodyGeometry`] requires) of `n_panels` panels (even) for chord
    /// `chord`, leading edge at the origin, chord along +x.
    pub fn nodes(&self, chord: f64, n_panels: usize) -> Result<Vec<Vector2<f64>>, GeometryError> {
        let n = self.points.len() - 1;
        let le_index = (0..=n)
            .max_by(|&a, &b| {
                (self.points[a] - Vector2::x())
                    .norm()
                    .total_cmp(&(self.points[b] - Vector2::x()).norm())
            })
            .unwrap_or(n / 2);
        let (spline, s_le) = fit(&self.points, le_index);
        let s_end = spline.t_end();
        let m = n_panels / 2;
        let f = |j: usize| 0.5 * (1.0 - (std::f64::consts::PI * j as f64 / m as f64).cos());
        let mut nodes = Vec::with_capacity(n_panels + 1);
        // Lower surface, TE → LE (s from s_end down to s_le).
        for j in 0..m {
            nodes.push(spline.eval(s_end - f(j) * (s_end - s_le)).0);
        }
        nodes.push(Vector2::zeros());
        // Upper surface, LE → TE (s from s_le down to 0).
        for j in 1..m {
            nodes.push(spline.eval(s_le - f(j) * s_le).0);
        }
        nodes.push(Vector2::x());
        nodes[0] = Vector2::x();
        for p in &mut nodes {
            *p *= chord;
        }
        if let Some((i, j)) = first_crossing(&nodes) {
            return Err(err(
                &self.source,
                None,
                format!(
                    "re-panelled with {n_panels} panels the section crosses itself \
                     (panels {i} and {j}); the points are too sparse for the spline"
                ),
            ));
        }
        Ok(nodes)
    }
}

/// Twice the signed area of a closed loop (> 0 counter-clockwise).
fn signed_area(loop_: &[Vector2<f64>]) -> f64 {
    loop_.windows(2).map(|w| w[0].perp(&w[1])).sum()
}

/// The natural arc-length spline of a loop and the parameter of its leading
/// edge (the point farthest from the trailing edge (1, 0), searched about
/// point `le_index`).
fn fit(points: &[Vector2<f64>], le_index: usize) -> (Spline, f64) {
    let mut t = Vec::with_capacity(points.len());
    let mut s = 0.0;
    t.push(0.0);
    for w in points.windows(2) {
        s += (w[1] - w[0]).norm();
        t.push(s);
    }
    let mut spline = Spline::new(t, points.to_vec());
    spline.fit(End::Natural, End::Natural);
    let (mut a, mut b) = (spline.t[le_index - 1], spline.t[le_index + 1]);
    let dist = |s: f64| (spline.eval(s).0 - Vector2::x()).norm_squared();
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (dist(c), dist(d));
    for _ in 0..80 {
        if fc > fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - r * (b - a);
            fc = dist(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + r * (b - a);
            fd = dist(d);
        }
    }
    (spline, 0.5 * (a + b))
}

/// x ↦ R (x − a) / |b − a| with R the rotation taking b − a onto +x: maps `a`
/// to the origin and `b` to (1, 0).
struct Similarity {
    origin: Vector2<f64>,
    /// (cos β, sin β) / |b − a|, β the angle of b − a.
    axis: Vector2<f64>,
}

impl Similarity {
    fn mapping(a: Vector2<f64>, b: Vector2<f64>) -> Self {
        let d = b - a;
        Self {
            origin: a,
            axis: d / d.norm_squared(),
        }
    }

    fn apply(&self, p: Vector2<f64>) -> Vector2<f64> {
        let r = p - self.origin;
        Vector2::new(
            self.axis.x * r.x + self.axis.y * r.y,
            self.axis.x * r.y - self.axis.y * r.x,
        )
    }
}

/// Lednicer's two surfaces, each LE → TE (`n_upper` points first), joined
/// into one loop TE → upper → LE → lower → TE.
fn lednicer_loop(points: &[(Vector2<f64>, Origin)], n_upper: usize) -> Vec<(Vector2<f64>, Origin)> {
    let (upper, lower) = points.split_at(n_upper);
    let mut out: Vec<_> = upper.iter().rev().copied().collect();
    out.extend(lower.iter().copied());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::NacaSection;

    /// NACA 00TT stations, cosine-spaced in x, TE → upper → LE → lower → TE.
    fn naca_points(thickness: f64, per_side: usize) -> Vec<Vector2<f64>> {
        let s = NacaSection::new(thickness).unwrap();
        let x = |i: usize| 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / per_side as f64).cos());
        let mut p: Vec<_> = (0..=per_side)
            .rev()
            .map(|i| Vector2::new(x(i), s.half_thickness(x(i))))
            .collect();
        p.extend((1..=per_side).map(|i| Vector2::new(x(i), -s.half_thickness(x(i)))));
        p
    }

    fn text(name: &str, points: &[Vector2<f64>]) -> String {
        let mut t = format!("{name}\n");
        for p in points {
            t += &format!("  {:.9}  {:.9}\n", p.x, p.y);
        }
        t
    }

    fn max_distance(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> f64 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn naca_file_reproduces_the_thickness_formula() {
        let section = NacaSection::naca0012();
        let s =
            CoordinateSection::parse(&text("NACA 0012", &naca_points(0.12, 60)), "n.dat").unwrap();
        assert_eq!(s.name, "NACA 0012");
        let nodes = s.nodes(2.0, 160).unwrap();
        assert_eq!(nodes.len(), 161);
        assert_eq!(nodes[0], Vector2::new(2.0, 0.0));
        assert_eq!(nodes[80], Vector2::zeros());
        assert_eq!(nodes[160], nodes[0]);
        // Every node lies on the NACA surface: |y| = c y_t(x/c). The spline
        // through 121 points misses it by its interpolation error, largest at
        // the nose where y_t ~ √x (measured 1.2e-5 c); 1e-4 c allows for it.
        let mut worst: f64 = 0.0;
        for (k, p) in nodes.iter().enumerate() {
            let y = 2.0 * section.half_thickness(p.x / 2.0);
            worst = worst.max((p.y.abs() - y).abs() / 2.0);
            // Lower surface first (clockwise loop).
            assert!(
                k == 0 || k == 80 || k == 160 || (p.y < 0.0) == (k < 80),
                "{k}: {p}"
            );
        }
        assert!(worst < 1e-4, "{worst}");
    }

    #[test]
    fn every_format_and_orientation_gives_the_same_section() {
        let pts = naca_points(0.15, 40);
        let reference = CoordinateSection::parse(&text("selig", &pts), "a")
            .unwrap()
            .nodes(1.0, 80)
            .unwrap();
        let mut reversed = pts.clone();
        reversed.reverse();
        let m = pts.len() / 2;
        let upper: Vec<_> = pts[..=m].iter().rev().copied().collect();
        let lower: Vec<_> = pts[m..].to_vec();
        let lednicer = format!(
            "lednicer\n{}. {}.\n\n{}\n{}",
            upper.len(),
            lower.len(),
            text("", &upper).trim_start(),
            text("", &lower).trim_start()
        );
        let header = format!("{} {}\n{}", pts.len(), m, text("", &pts).trim_start());
        // No name line, commas, comments and blank lines.
        let plain = pts
            .iter()
            .map(|p| format!("{:.9}, {:.9}\n# a comment\n\n", p.x, p.y))
            .collect::<String>();
        // Moved, rotated by 0.3 rad (the TE is still the rightmost point) and
        // scaled to a 0.25 m chord, with a doubled leading edge.
        let (s, c) = 0.3f64.sin_cos();
        let mut moved: Vec<_> = pts
            .iter()
            .map(|p| {
                Vector2::new(
                    3.0 + 0.25 * (c * p.x - s * p.y),
                    -1.0 + 0.25 * (s * p.x + c * p.y),
                )
            })
            .collect();
        moved.insert(m, moved[m]);
        for (what, t, tol) in [
            ("reversed", text("r", &reversed), 1e-12),
            ("lednicer", lednicer, 1e-12),
            ("count header", header, 1e-12),
            ("plain", plain, 1e-12),
            // Written to 9 decimals on a 0.25 m chord: round-off 2e-9 c (measured 9e-9).
            ("moved", text("m", &moved), 5e-8),
        ] {
            let nodes = CoordinateSection::parse(&t, what)
                .unwrap()
                .nodes(1.0, 80)
                .unwrap();
            let d = max_distance(&nodes, &reference);
            assert!(d < tol, "{what}: {d}");
        }
    }

    #[test]
    fn small_trailing_edge_gap_is_closed() {
        // The original NACA 0012 (last coefficient −0.1015) ends with a gap of
        // 2 × 0.00126 c, as in the published coordinates.
        let yt = |x: f64| {
            0.6 * (0.2969 * x.sqrt() - 0.126 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
                - 0.1015 * x.powi(4))
        };
        let closed_pts = naca_points(0.12, 50);
        let n = closed_pts.len() - 1;
        let pts: Vec<_> = closed_pts
            .iter()
            .enumerate()
            .map(|(i, p)| Vector2::new(p.x, if 2 * i <= n { yt(p.x) } else { -yt(p.x) }))
            .collect();
        assert!((pts[0].y - pts[n].y - 0.00252).abs() < 1e-5);
        let closed = CoordinateSection::parse(&text("gap", &pts), "g").unwrap();
        let p = closed.points();
        assert_eq!(p[0], Vector2::x());
        assert_eq!(p[n], Vector2::x());
        let reference = CoordinateSection::parse(&text("closed", &closed_pts), "c")
            .unwrap()
            .nodes(1.0, 100)
            .unwrap();
        // The two formulas differ by 0.00126 x⁴ c, the closure shifts by
        // 0.00126 x c: the sections differ by at most their difference at the TE
        // (measured 5.9e-4 c).
        let d = max_distance(&closed.nodes(1.0, 100).unwrap(), &reference);
        assert!(d < 0.00126, "{d}");
    }

    fn error(text: &str) -> String {
        CoordinateSection::parse(text, "bad.dat")
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn bad_files_name_the_file_and_line() {
        let pts = naca_points(0.12, 10);
        let good = text("NACA", &pts);
        // Not a number on line 4.
        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        lines[3] = "0.9 abc".into();
        let e = error(&lines.join("\n"));
        assert!(e.contains("bad.dat:4:") && e.contains("`0.9 abc`"), "{e}");
        lines[3] = "0.9 0.01 0.3".into();
        assert!(error(&lines.join("\n")).contains("bad.dat:4:"));
        lines[3] = "0.9 NaN".into();
        assert!(error(&lines.join("\n")).contains("non-finite"));
        // Too few points, and an empty file.
        let e = error(&text("few", &pts[..6]));
        assert!(e.contains("bad.dat:") && e.contains("at least 8"), "{e}");
        assert!(error("\n\n").contains("no points"));
        // An open trailing edge (2 % of chord) names the last line.
        let mut open = pts.clone();
        let n = open.len() - 1;
        open[0].y += 0.01;
        open[n].y -= 0.01;
        let e = error(&text("open", &open));
        assert!(
            e.contains(&format!("bad.dat:{}:", n + 2)) && e.contains("open trailing edge"),
            "{e}"
        );
        // Two upper-surface points swapped: the loop crosses itself.
        let mut crossed = pts.clone();
        crossed.swap(3, 4);
        let e = error(&text("crossed", &crossed));
        assert!(e.contains("crosses itself") && e.contains("line 5"), "{e}");
        // Starting at the leading edge (LE → upper → TE → lower → LE).
        let m = pts.len() / 2;
        let mut from_le: Vec<_> = pts[..=m].iter().rev().copied().collect();
        from_le.extend(pts[1..m].iter().copied());
        from_le.push(pts[m]);
        let e = error(&text("from LE", &from_le));
        assert!(e.contains("bad.dat:2:") && e.contains("rightmost"), "{e}");
        // A count header that does not match the points.
        let e = error(&format!("40 20\n{}", text("", &pts).trim_start()));
        assert!(
            e.contains("bad.dat:1:") && e.contains("count header"),
            "{e}"
        );
    }

    #[test]
    fn missing_file_is_named() {
        let e = CoordinateSection::from_file(Path::new("/no/such/section.dat"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/no/such/section.dat") && e.contains("cannot read"),
            "{e}"
        );
    }
}
