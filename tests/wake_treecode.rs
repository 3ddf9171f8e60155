//! The wake treecode reproduces the direct Krasny-blob sum to 1e-6 relative RMS,
//! its error falls with the order as θ^(p+1), and its result does not depend on
//! the thread count.

use biofish::hydro::treecode::kernels::{chain_sum4, LANES};
use biofish::hydro::treecode::samples::{karman_street, random_cloud, relative_rms, VortexSet};
use biofish::hydro::treecode::{
    direct_velocities, BlobTreecode, ChainLocal, ChainTreecode, DoubletSegment, TreecodeParams,
};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// Default core radius of the simulations (2 % of a 1 m chord).
const DELTA: f64 = 0.02;

/// Treecode and direct velocities at the sources themselves.
fn compare(params: &TreecodeParams, wake: &VortexSet) -> f64 {
    let (x, y, g) = (&wake.x, &wake.y, &wake.gamma);
    let targets = wake.points();
    let mut direct = vec![Vector2::zeros(); targets.len()];
    direct_velocities(x, y, g, DELTA * DELTA, &targets, &mut direct);
    let mut tree = BlobTreecode::new();
    tree.build(params, x, y, g, DELTA * DELTA);
    let mut fast = vec![Vector2::zeros(); targets.len()];
    tree.velocities(&targets, &mut fast);
    relative_rms(&fast, &direct)
}

#[test]
fn treecode_matches_the_direct_sum_on_rolled_up_wakes() {
    let params = TreecodeParams::default();
    for n in [1_000, 5_000, 20_000] {
        let e = compare(&params, &karman_street(n));
        println!("Kármán wake, {n} vortices: relative RMS error {e:.2e}");
        assert!(e < 1e-6, "{n} vortices: {e}");
    }
}

#[test]
fn treecode_matches_the_direct_sum_on_random_clouds() {
    let params = TreecodeParams::default();
    for (n, seed) in [(1_000, 1), (10_000, 2)] {
        let e = compare(&params, &random_cloud(n, seed));
        println!("random cloud, {n} vortices: relative RMS error {e:.2e}");
        assert!(e < 1e-6, "{n} vortices: {e}");
    }
}

/// A cluster's truncation error is bounded by θ^(p+1) times its direct sum
/// (up to a constant), so two orders more must gain at least θ² = 1/4 on the
/// bound; the measured error follows it within a factor of a few.
#[test]
fn treecode_error_falls_with_the_order_as_theta_to_the_p_plus_one() {
    let wake = karman_street(4_000);
    let theta = 0.5;
    let mut errors = Vec::new();
    for order in [2, 4, 6, 8, 10, 12] {
        let params = TreecodeParams {
            order,
            theta,
            ..TreecodeParams::default()
        };
        let e = compare(&params, &wake);
        println!(
            "p = {order}: {e:.2e} (θ^(p+1) = {:.2e})",
            theta.powi(order as i32 + 1)
        );
        errors.push((order, e));
    }
    for w in errors.windows(2) {
        let ((p0, e0), (p1, e1)) = (w[0], w[1]);
        assert!(e1 < 0.5 * e0, "p {p0} → {p1}: {e0} → {e1}");
    }
    for (p, e) in &errors {
        assert!(*e < theta.powi(*p as i32 + 1), "p = {p}: {e}");
    }
}

#[test]
fn treecode_velocities_are_bit_identical_for_one_and_two_threads() {
    let w = karman_street(6_000);
    let (x, y, g) = (&w.x, &w.y, &w.gamma);
    let targets = w.points();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut tree = BlobTreecode::new();
            tree.build(&TreecodeParams::default(), x, y, g, DELTA * DELTA);
            let mut u = vec![Vector2::zeros(); targets.len()];
            tree.velocities(&targets, &mut u);
            u
        })
    };
    let (one, two) = (run(1), run(2));
    assert!(one
        .iter()
        .zip(&two)
        .all(|(a, b)| a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits()));
}

/// Degenerate inputs: no sources, and many vortices at one point (the tree
/// stops splitting; the blob kernel is finite there).
#[test]
fn treecode_handles_empty_and_coincident_sources() {
    let mut tree = BlobTreecode::new();
    tree.build(&TreecodeParams::default(), &[], &[], &[], DELTA * DELTA);
    assert_eq!(tree.velocity(&Vector2::new(1.0, 2.0)), Vector2::zeros());
    let n = 500;
    let (x, y, g) = (vec![0.3; n], vec![-0.2; n], vec![0.001; n]);
    tree.build(&TreecodeParams::default(), &x, &y, &g, DELTA * DELTA);
    let t = Vector2::new(0.31, -0.2);
    let u = tree.velocity(&t);
    // n coincident blobs: Γ_total r / (2π(r² + δ²)) in y at r = 0.01.
    let expect = 0.5 * 0.01 / (2.0 * PI * (1e-4 + DELTA * DELTA));
    assert!(
        (u.y - expect).abs() < 1e-12 * expect && u.x.abs() < 1e-14,
        "{u}"
    );
}

/// The wake's doublet chain: the treecode potential against the direct sum of
/// the panels' subtended angles, at targets on a body ahead of the wake and
/// among the vortices.
#[test]
fn chain_potential_matches_the_direct_sum() {
    let w = karman_street(8_000);
    let (x, y, g) = (&w.x, &w.y, &w.gamma);
    // Chain from the newest (x = 0) to the oldest, each panel carrying the
    // cumulative circulation beyond it.
    let n = x.len();
    let mut segments = Vec::new();
    let mut mu = g.iter().sum::<f64>();
    for j in 0..n - 1 {
        mu -= g[j];
        segments.push(DoubletSegment {
            a: Vector2::new(x[j], y[j]),
            b: Vector2::new(x[j + 1], y[j + 1]),
            mu: mu + g[j],
        });
    }
    let body: Vec<Vector2<f64>> = (0..40)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 40.0;
            Vector2::new(-0.55 + 0.5 * t.cos(), 0.06 * t.sin())
        })
        .chain((0..200).map(|k| Vector2::new(x[k * 37], y[k * 37] + 0.005)))
        .collect();
    let direct: Vec<f64> = body
        .iter()
        .map(|p| {
            segments
                .iter()
                .map(|s| {
                    let (ra, rb) = (p - s.a, p - s.b);
                    let angle = (ra.x * rb.y - ra.y * rb.x).atan2(ra.dot(&rb));
                    s.mu * angle / (2.0 * PI)
                })
                .sum()
        })
        .collect();
    let mut tree = ChainTreecode::new();
    tree.build(&TreecodeParams::default(), &segments);
    let e: f64 = body
        .iter()
        .zip(&direct)
        .map(|(p, d)| (tree.potential(p) - d).powi(2))
        .sum();
    let r: f64 = direct.iter().map(|d| d * d).sum();
    let e = (e / r).sqrt();
    println!("chain potential: relative RMS error {e:.2e}");
    assert!(e < 1e-8, "{e}");
}

/// A 40-point body (a thin ellipse, chord 1, centred at the origin) as lanes.
fn body_lanes() -> Vec<([f64; LANES], [f64; LANES])> {
    let p: Vec<(f64, f64)> = (0..40)
        .map(|k| {
            let t = 2.0 * PI * (k as f64 + 0.5) / 40.0;
            (0.5 * t.cos(), 0.06 * t.sin())
        })
        .collect();
    p.chunks(LANES)
        .map(|c| {
            (
                std::array::from_fn(|l| c[l].0),
                std::array::from_fn(|l| c[l].1),
            )
        })
        .collect()
}

/// The chain's potential (Σ μ β, without the 1/2π) at the body by the local
/// expansion against the direct sum: the worst difference over Σ|μ|, the
/// number of panels summed directly and the expansion's order.
fn local_against_direct(nx: &[f64], ny: &[f64], mu: &[f64]) -> (f64, usize, usize) {
    let (worst, _, local) = chain_errors(nx, ny, mu);
    (worst, local.near_panels(), local.order())
}

/// The blocked near field ([`ChainLocal::add4_blocks`]) against the direct
/// sum: the error of Σ μ β relative to Σ|μ|, and the number of near blocks
/// and of those with a multipole.
fn blocks_against_direct(nx: &[f64], ny: &[f64], mu: &[f64]) -> (f64, (usize, usize)) {
    let (_, worst, local) = chain_errors(nx, ny, mu);
    (worst, local.near_blocks())
}

/// The largest errors of [`ChainLocal::add4`] and of
/// [`ChainLocal::add4_blocks`] against the direct sum at the body's points,
/// relative to Σ|μ|, and the expansion. With no block expanded the two give
/// the same bits.
fn chain_errors(nx: &[f64], ny: &[f64], mu: &[f64]) -> (f64, f64, ChainLocal) {
    let body = body_lanes();
    let targets: Vec<Vector2<f64>> = body
        .iter()
        .flat_map(|(x, y)| (0..LANES).map(|l| Vector2::new(x[l], y[l])))
        .collect();
    let mut local = ChainLocal::new();
    local.build(&targets, nx, ny, mu);
    // chain_sum4 takes the chain from the shed point newest-first backwards:
    // its arrays are the chain's nodes 1.. reversed.
    let m = mu.len();
    let px: Vec<f64> = nx[1..].iter().rev().copied().collect();
    let py: Vec<f64> = ny[1..].iter().rev().copied().collect();
    let pm: Vec<f64> = mu.iter().rev().copied().collect();
    let scale: f64 = mu.iter().map(|v| v.abs()).sum();
    let (mut worst, mut worst_blocks): (f64, f64) = (0.0, 0.0);
    for (bx, by) in &body {
        let direct = chain_sum4(bx, by, (nx[0], ny[0]), &px, &py, &pm);
        let (mut fast, mut blocks) = ([0.0; LANES], [0.0; LANES]);
        local.add4(bx, by, nx, ny, mu, &mut fast);
        local.add4_blocks(bx, by, nx, ny, mu, &mut blocks);
        for l in 0..LANES {
            worst = worst.max((fast[l] - direct[l]).abs() / scale);
            worst_blocks = worst_blocks.max((blocks[l] - direct[l]).abs() / scale);
        }
        if local.near_blocks().1 == 0 {
            assert_eq!(fast.map(f64::to_bits), blocks.map(f64::to_bits));
        }
    }
    assert_eq!(px.len(), m);
    (worst, worst_blocks, local)
}

/// The near wake in blocks with their multipoles: a rolled-up street from
/// the trailing edge (3 mm spacing, the near wake of a swimming run), the
/// amalgamated street to 100 chords and the curled wake of the test below,
/// all to round-off of the direct sum (each expanded block's bound is
/// 1e-16 of its Σ|W|; the direct arctangents carry 2e-15 each); and blocks
/// that no target is far from, summed directly to the bits of
/// [`ChainLocal::add4`].
#[test]
fn near_blocks_match_the_direct_sum() {
    let m = 300;
    let street = karman_street(m + 1);
    let (nx, ny): (Vec<f64>, Vec<f64>) = street
        .x
        .iter()
        .zip(&street.y)
        .map(|(x, y)| (0.505 + x, *y))
        .unzip();
    let mut acc = 0.0;
    let mu: Vec<f64> = street.gamma[..m]
        .iter()
        .map(|g| {
            acc += g;
            acc
        })
        .collect();
    let (e, (blocks, expanded)) = blocks_against_direct(&nx, &ny, &mu);
    println!("near street: error {e:.1e} of Σ|μ|, {expanded} of {blocks} blocks expanded");
    assert!(e < 1e-14, "{e:e}");
    assert!(expanded > blocks / 2, "{expanded} of {blocks}");

    let (nx, ny): (Vec<f64>, Vec<f64>) = (0..=m)
        .map(|j| (0.52 + 0.002 * j as f64, 0.01 * (j as f64).sin()))
        .unzip();
    let (e, (blocks, expanded)) = blocks_against_direct(&nx, &ny, &mu);
    println!("chain within reach: error {e:.1e} of Σ|μ|, {expanded} of {blocks} blocks expanded");
    assert!(e < 1e-14, "{e:e}");
    assert!(expanded > 0);

    // Nodes alternating across the body: every block spans it, none expanded.
    let (nx, ny): (Vec<f64>, Vec<f64>) = (0..=m)
        .map(|j| (if j % 2 == 0 { 0.6 } else { -0.6 }, 0.001 * j as f64))
        .unzip();
    let (e, (blocks, expanded)) = blocks_against_direct(&nx, &ny, &mu);
    assert_eq!(expanded, 0);
    assert!(blocks > 0);
    assert!(e < 1e-14, "{e:e}");
}

/// The far wake's local expansion about the body: a street trailing the body
/// out to 100 chords (all but the near wake expanded), one that curls back
/// past the body and crosses its disc, and one too near to expand, against the
/// direct sum of the panels, to round-off (the expansion's own bound is
/// 1e-16 Σ|W| / 2π; the direct arctangents carry 2e-15 each).
#[test]
fn chain_local_expansion_matches_the_direct_sum() {
    // A reverse Kármán street from the trailing edge (x = 0.5) to x = 100,
    // spaced geometrically as an amalgamated wake, with its cumulative strengths.
    let m = 200;
    let (mut nx, mut ny) = (vec![0.52], vec![0.0]);
    for j in 0..m {
        let x = 0.5 + 0.06 * (1.0 + 0.03f64).powi(j as i32) * (j + 1) as f64;
        nx.push(x.min(100.0) + 1e-3 * j as f64);
        ny.push(0.05 * if j % 2 == 0 { 1.0 } else { -1.0 });
    }
    let gamma: Vec<f64> = (0..m).map(|j| 0.01 * (0.3 * j as f64).sin()).collect();
    let mut mu = Vec::new();
    let mut acc: f64 = gamma.iter().sum();
    for g in &gamma {
        mu.push(acc);
        acc -= g;
    }
    let (e, near, order) = local_against_direct(&nx, &ny, &mu);
    println!("street: error {e:.1e} of Σ|μ|, {near} of {m} panels direct, order {order}");
    assert!(e < 1e-14, "{e:e}");
    assert!(near < m / 10, "{near} panels summed directly");

    // A wake that turns back and passes the body on both sides, with long
    // panels between far nodes that cross the body's disc.
    let (mut nx, mut ny) = (vec![0.52], vec![0.0]);
    for j in 0..m {
        let t = 0.05 * j as f64;
        nx.push(0.5 + 3.0 * t.sin());
        ny.push(if j % 7 == 3 {
            -4.0
        } else {
            1.5 * t.cos() + 0.1 * j as f64 / m as f64
        });
    }
    let (e, near, _) = local_against_direct(&nx, &ny, &mu);
    println!("curled wake: error {e:.1e} of Σ|μ|, {near} of {m} panels direct");
    assert!(e < 1e-14, "{e:e}");
    assert!(near > 0 && near < m);

    // Everything within the body's reach: all direct, the direct sum's bits.
    let (nx, ny): (Vec<f64>, Vec<f64>) = (0..=m)
        .map(|j| (0.52 + 0.002 * j as f64, 0.01 * (j as f64).sin()))
        .unzip();
    let (e, near, order) = local_against_direct(&nx, &ny, &mu);
    assert_eq!((e, near, order), (0.0, m, 0));
}
