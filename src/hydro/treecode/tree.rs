//! A binary space-partitioning tree over points in the plane, built by
//! recursive bisection at the median of the longer side of each box.
//!
//! The build is deterministic: it depends only on the points (ties in the
//! coordinate are broken by the original index), never on the thread count.
//! Nodes are stored in depth-first pre-order; the points of a node occupy the
//! contiguous range `start..end` of [`Tree::order`], so a cluster's sources can
//! be laid out contiguously and summed by a vectorised loop.

use nalgebra::Vector2;

/// One cluster: the range of its points in the tree order, its centre (the
/// centre of its bounding box) and radius (largest distance of a point, or of
/// an extent registered with the point, from the centre).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub start: usize,
    pub end: usize,
    /// Index of the first child (the second follows its subtree), or 0 for a leaf.
    pub first: usize,
    pub second: usize,
    pub centre: Vector2<f64>,
    pub radius: f64,
}

impl Node {
    pub fn is_leaf(&self) -> bool {
        self.first == 0
    }

    pub fn len(&self) -> usize {
        self.end - self.start
    }
}

/// How a traversal uses a cluster.
pub(crate) enum Visit {
    /// Through its expansion (accepted, and larger than the expansion).
    Far,
    /// Source by source (an accepted small cluster, or a leaf).
    Near,
}

/// The tree: nodes (root first) and the permutation of the points.
#[derive(Clone, Debug, Default)]
pub(crate) struct Tree {
    pub nodes: Vec<Node>,
    /// `order[s]` is the original index of the point in tree slot `s`.
    pub order: Vec<usize>,
}

impl Tree {
    /// Rebuilds the tree over `points`, with at most `leaf` points a leaf.
    /// `extent(i, centre)` returns the distance from `centre` of the farthest
    /// part of element `i` (its point for a vortex, its far end for a segment).
    pub fn build(
        &mut self,
        points: &[Vector2<f64>],
        leaf: usize,
        extent: &impl Fn(usize, &Vector2<f64>) -> f64,
    ) {
        self.nodes.clear();
        self.order.clear();
        self.order.extend(0..points.len());
        if !points.is_empty() {
            self.split(points, leaf.max(1), extent, 0, points.len());
        }
    }

    /// Appends the node of `start..end` and, recursively, its subtree; returns its index.
    fn split(
        &mut self,
        points: &[Vector2<f64>],
        leaf: usize,
        extent: &impl Fn(usize, &Vector2<f64>) -> f64,
        start: usize,
        end: usize,
    ) -> usize {
        let slice = &mut self.order[start..end];
        let (mut lo, mut hi) = (points[slice[0]], points[slice[0]]);
        for &i in slice.iter() {
            lo = lo.inf(&points[i]);
            hi = hi.sup(&points[i]);
        }
        let centre = 0.5 * (lo + hi);
        let radius = slice
            .iter()
            .fold(0.0_f64, |r, &i| r.max(extent(i, &centre)));
        let id = self.nodes.len();
        self.nodes.push(Node {
            start,
            end,
            first: 0,
            second: 0,
            centre,
            radius,
        });
        if end - start <= leaf || hi == lo {
            return id;
        }
        let axis = if hi.x - lo.x >= hi.y - lo.y { 0 } else { 1 };
        let mid = (end - start) / 2;
        slice.select_nth_unstable_by(mid, |&a, &b| {
            points[a][axis].total_cmp(&points[b][axis]).then(a.cmp(&b))
        });
        let first = self.split(points, leaf, extent, start, start + mid);
        let second = self.split(points, leaf, extent, start + mid, end);
        self.nodes[id].first = first;
        self.nodes[id].second = second;
        id
    }

    /// Depth-first traversal from the root (first child first): a cluster
    /// `accept`ed with more than `small` points is visited [`Visit::Far`], an
    /// accepted smaller one or a leaf [`Visit::Near`], any other is opened.
    pub fn traverse(
        &self,
        small: usize,
        accept: impl Fn(&Node) -> bool,
        mut visit: impl FnMut(usize, &Node, Visit),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0usize; 128];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let id = stack[top];
            let node = &self.nodes[id];
            let accepted = accept(node);
            if accepted && node.len() > small {
                visit(id, node, Visit::Far);
            } else if accepted || node.is_leaf() {
                visit(id, node, Visit::Near);
            } else {
                stack[top] = node.second;
                stack[top + 1] = node.first;
                top += 2;
            }
        }
    }
}
