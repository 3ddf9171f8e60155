//! Self-intersection test of a closed polygon.
//!
//! Every pair of non-adjacent edges is tested with the orientation predicate
//! (two segments cross when each one's end points lie on opposite sides of, or
//! on, the other's line); O(N²) pairs, cheap at panel counts of tens to hundreds,
//! and most of them rejected by their bounding boxes first.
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
    first_crossing_in(nodes, &mut Vec::new())
}

/// [`first_crossing`] with the edges' boxes in `boxes` (resized), so that a
/// caller testing body after body keeps one buffer.
pub(crate) fn first_crossing_in(
    nodes: &[Vector2<f64>],
    boxes: &mut Vec<f64>,
) -> Option<(usize, usize)> {
    let n = nodes.len().saturating_sub(1);
    // Each edge's bounding box, x_min, x_max, y_min, y_max as four arrays:
    // closed segments that share a point have overlapping closed boxes, so a
    // pair whose boxes are apart is skipped without the four orientation
    // tests (most pairs of a smooth outline). The four comparisons are
    // combined without short-circuiting, so the scan over `j` is a few
    // instructions a pair with one branch.
    boxes.clear();
    boxes.resize(4 * n, 0.0);
    let (x0, rest) = boxes.split_at_mut(n);
    let (x1, rest) = rest.split_at_mut(n);
    let (y0, y1) = rest.split_at_mut(n);
    for (k, w) in nodes.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        (x0[k], x1[k], y0[k], y1[k]) = (a.x.min(b.x), a.x.max(b.x), a.y.min(b.y), a.y.max(b.y));
    }
    for i in 0..n {
        // The last edge is adjacent to the first.
        let end = if i == 0 { n.saturating_sub(1) } else { n };
        if i + 2 >= end {
            continue;
        }
        let (ax0, ax1, ay0, ay1) = (x0[i], x1[i], y0[i], y1[i]);
        let others = x0[i + 2..end]
            .iter()
            .zip(&x1[i + 2..end])
            .zip(y0[i + 2..end].iter().zip(&y1[i + 2..end]));
        for (o, ((&bx0, &bx1), (&by0, &by1))) in others.enumerate() {
            let apart = (ax1 < bx0) | (bx1 < ax0) | (ay1 < by0) | (by1 < ay0);
            let j = i + 2 + o;
            if !apart && segments_meet(nodes[i], nodes[i + 1], nodes[j], nodes[j + 1]) {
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

    /// The bounding-box rejection changes no answer: against every pair
    /// tested, on random loops (most of them crossing somewhere) and on
    /// touching, collinear and axis-parallel edges.
    #[test]
    fn box_rejection_finds_the_same_first_crossing_as_every_pair() {
        let every_pair = |nodes: &[Vector2<f64>]| {
            let n = nodes.len() - 1;
            (0..n)
                .flat_map(|i| (i + 2..n).map(move |j| (i, j)))
                .filter(|&(i, j)| !(i == 0 && j == n - 1))
                .find(|&(i, j)| segments_meet(nodes[i], nodes[i + 1], nodes[j], nodes[j + 1]))
        };
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut crossing, mut simple) = (0, 0);
        for case in 0..400 {
            let n = 5 + case % 30;
            // A star-shaped loop, its radii and angles perturbed by `jitter`
            // (simple for small jitter, crossing for large; 209 and 188 of
            // the cases), on a coarse grid every
            // fourth case so that edges touch, overlap and run parallel to
            // the axes.
            let jitter = 0.05 + 2.0 * uniform();
            let mut nodes: Vec<Vector2<f64>> = (0..n)
                .map(|k| {
                    let a =
                        -std::f64::consts::TAU * (k as f64 + 2.5 * jitter * uniform()) / n as f64;
                    let r = 1.0 + jitter * (uniform() - 0.5);
                    let p = v(r * a.cos(), r * a.sin());
                    if case % 4 == 0 {
                        v((4.0 * p.x).round(), (4.0 * p.y).round())
                    } else {
                        p
                    }
                })
                .collect();
            // No zero-length edge: `segments_meet` takes a point for a
            // segment collinear with every line (the boxes then reject the
            // far ones, rightly), and no caller's outline has one.
            nodes.dedup();
            if nodes.len() < 4 || nodes[0] == nodes[nodes.len() - 1] {
                continue;
            }
            nodes.push(nodes[0]);
            let found = first_crossing(&nodes);
            assert_eq!(found, every_pair(&nodes), "case {case}: {nodes:?}");
            if found.is_some() {
                crossing += 1;
            } else {
                simple += 1;
            }
        }
        assert!(
            crossing > 50 && simple > 50,
            "{crossing} crossing, {simple} simple"
        );
    }

    #[test]
    fn collinear_segments_meet_only_when_they_overlap() {
        assert!(segments_meet(v(0., 0.), v(1., 0.), v(0.5, 0.), v(2., 0.)));
        assert!(!segments_meet(v(0., 0.), v(1., 0.), v(1.5, 0.), v(2., 0.)));
    }
}
