//! Least-squares circle through a path (Kåsa's algebraic fit), for turning radii.

use nalgebra::{Matrix3, Vector3};

/// Fits x² + y² + D x + E y + F = 0 to `points` by least squares.
/// Returns the centre and radius, or `None` for fewer than three points or a
/// (numerically) straight path.
pub fn fit_circle(points: &[(f64, f64)]) -> Option<((f64, f64), f64)> {
    if points.len() < 3 {
        return None;
    }
    // Centre the data first for conditioning.
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for &(x, y) in points {
        let (x, y) = (x - mx, y - my);
        let row = Vector3::new(x, y, 1.0);
        ata += row * row.transpose();
        atb += row * -(x * x + y * y);
    }
    let sol = ata.lu().solve(&atb)?;
    let (cx, cy) = (-0.5 * sol[0], -0.5 * sol[1]);
    let r2 = cx * cx + cy * cy - sol[2];
    let scale = points
        .iter()
        .map(|p| (p.0 - mx).hypot(p.1 - my))
        .fold(0.0, f64::max);
    if !(r2 > 0.0) || r2.sqrt() > 1e6 * scale.max(f64::MIN_POSITIVE) {
        return None;
    }
    Some(((cx + mx, cy + my), r2.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_arc_exactly() {
        let pts: Vec<_> = (0..20)
            .map(|i| {
                let a = 0.1 * i as f64;
                (3.0 + 2.5 * a.cos(), -1.0 + 2.5 * a.sin())
            })
            .collect();
        let ((cx, cy), r) = fit_circle(&pts).unwrap();
        assert!((cx - 3.0).abs() < 1e-9 && (cy + 1.0).abs() < 1e-9 && (r - 2.5).abs() < 1e-9);
    }

    #[test]
    fn a_straight_line_has_no_circle() {
        let pts: Vec<_> = (0..10).map(|i| (i as f64, 2.0 * i as f64)).collect();
        assert!(fit_circle(&pts).is_none());
    }
}
