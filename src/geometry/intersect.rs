//! Self-intersection test of a closed polygon.
//!
//! Every pair of non-adjacent edges is tested with the orientation predicate
//! (two segments cross when each one's end points lie on opposite sides of, or
//! on, the other's line); O(N²) pairs, cheap at panel counts of tens to hundreds.
//!
//! ## Reference
//! de Berg et al., *Computational Geometry*, 3rd ed., §2.1.

use nalgebra::Vector2;

/// Twice the signed area of the triangle (a, b, c): > 0 when c is left of a→b.
fn orient(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> f64 {
    (b - a).perp(&(c - a))
}

/// Whether the closed segments [a, b] and [c, d] share a point.
pub(crate) fn segments_meet(
    a: Vector2<f64>,
    b: Vector2<f64>,
    c: Vector2<f64>,
    d: Vector2<f64>,
) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if d1 == 0.0 && d2 == 0.0 {
        // Collinear: they meet when their extents overlap on the common line.
        let u = b - a;
        let (s0, s1) = (0.0, u.dot(&u));
        let (r0, r1) = (u.dot(&(c - a)), u.dot(&(d - a)));
        return r0.max(r1) >= s0 && r0.min(r1) <= s1;
    }
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

/// The first pair of non-adjacent edges `(i, j)`, `i < j`, of the closed loop
/// `nodes` (last node == first) that meet, if any.
pub(crate) fn first_crossing(nodes: &[Vector2<f64>]) -> Option<(usize, usize)> {
    let n = nodes.len().saturating_sub(1);
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // the last edge is adjacent to the first
            }
            if segments_meet(nodes[i], nodes[i + 1], nodes[j], nodes[j + 1]) {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn square_is_simple_and_bow_tie_crosses() {
        let square = [v(0., 0.), v(0., 1.), v(1., 1.), v(1., 0.), v(0., 0.)];
        assert_eq!(first_crossing(&square), None);
        let bow_tie = [v(0., 0.), v(1., 1.), v(1., 0.), v(0., 1.), v(0., 0.)];
        assert_eq!(first_crossing(&bow_tie), Some((0, 2)));
    }

    #[test]
    fn collinear_segments_meet_only_when_they_overlap() {
        assert!(segments_meet(v(0., 0.), v(1., 0.), v(0.5, 0.), v(2., 0.)));
        assert!(!segments_meet(v(0., 0.), v(1., 0.), v(1.5, 0.), v(2., 0.)));
    }
}
