//! The wake's sums against the wake size N_w, on a rolled-up Kármán street:
//! the direct Krasny-blob sum (one-sided lane kernel, `direct`; the vortices
//! on each other pair by pair, `pairs`, the default's below `direct_below`)
//! and the treecode (build + evaluation) at the default order, θ and leaf
//! size, for all targets; the
//! doublet chain's potential at 40 body points (direct lane kernel, and the
//! treecode's build + evaluation, and the local expansion about the body with
//! its near panels direct, build + evaluation, and with its near panels in
//! blocks, `local_blocks`); and the 40 body source panels' velocity at every
//! vortex (direct lane kernel, and in groups with their multipoles,
//! `groups`); and the whole of the body's part at the vortices as a step
//! sums it (`body_at_wake`: the 41 node vortices, the source panels by the
//! body's multipole far from it and by the groups nearer, both multipoles'
//! builds included), on a street leaving the body's trailing edge. Divide a
//! direct time by the number of pairs for the cost of one kernel evaluation.

use biofish::hydro::treecode::kernels::{chain_sum4, for_lanes, BlobPairs, SourcePanels, LANES};
use biofish::hydro::treecode::samples::karman_street;
use biofish::hydro::treecode::{
    direct_velocities, BlobTreecode, BodyAtWake, ChainLocal, ChainTreecode, DoubletSegment,
    SourceGroups, TreecodeParams,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nalgebra::Vector2;

const DELTA2: f64 = 0.02 * 0.02;

/// 40 points on an ellipse ahead of the street: the body.
fn body() -> Vec<Vector2<f64>> {
    (0..=40)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 40.0;
            Vector2::new(-0.55 + 0.5 * t.cos(), 0.06 * t.sin())
        })
        .collect()
}

fn velocities(c: &mut Criterion) {
    let mut group = c.benchmark_group("wake_velocity");
    group.sample_size(10);
    let params = TreecodeParams::default();
    let mut pairs = BlobPairs::default();
    for n in [100, 300, 1_000, 2_000, 4_000, 8_000, 20_000] {
        let w = karman_street(n);
        let targets = w.points();
        let mut out = vec![Vector2::zeros(); n];
        if n <= 8_000 {
            group.throughput(Throughput::Elements((n * n) as u64));
            group.bench_with_input(BenchmarkId::new("direct", n), &n, |b, _| {
                b.iter(|| direct_velocities(&w.x, &w.y, &w.gamma, DELTA2, &targets, &mut out))
            });
            group.bench_with_input(BenchmarkId::new("pairs", n), &n, |b, _| {
                b.iter(|| {
                    pairs.sum(&w.x, &w.y, &w.gamma, DELTA2);
                    pairs.u()[0]
                })
            });
        }
        group.throughput(Throughput::Elements(n as u64));
        let mut tree = BlobTreecode::new();
        group.bench_with_input(BenchmarkId::new("treecode", n), &n, |b, _| {
            b.iter(|| {
                tree.build(&params, &w.x, &w.y, &w.gamma, DELTA2);
                tree.velocities(&targets, &mut out);
            })
        });
    }
    group.finish();
}

fn chain(c: &mut Criterion) {
    let mut group = c.benchmark_group("wake_potential_40_points");
    group.sample_size(20);
    let params = TreecodeParams::default();
    let points = &body()[..40];
    for n in [100, 300, 1_000, 8_000, 20_000] {
        let w = karman_street(n);
        let mu: Vec<f64> = (0..n).map(|j| w.gamma[..=j].iter().sum()).collect();
        let segments: Vec<DoubletSegment> = (0..n - 1)
            .map(|j| DoubletSegment {
                a: Vector2::new(w.x[j], w.y[j]),
                b: Vector2::new(w.x[j + 1], w.y[j + 1]),
                mu: mu[j],
            })
            .collect();
        group.throughput(Throughput::Elements((40 * n) as u64));
        group.bench_with_input(BenchmarkId::new("direct", n), &n, |b, _| {
            let (px, py): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p.x, p.y)).unzip();
            b.iter(|| {
                let mut total = 0.0;
                for_lanes(&px, &py, |_, bx, by| {
                    total += chain_sum4(bx, by, (0.0, 0.0), &w.x, &w.y, &mu)
                        .iter()
                        .sum::<f64>()
                });
                total
            })
        });
        // The same chain for the local expansion: from the origin (the shed
        // point of `chain_sum4` above) along the wake, in chain order.
        let (cx, cy): (Vec<f64>, Vec<f64>) = std::iter::once((0.0, 0.0))
            .chain(w.x.iter().zip(&w.y).rev().map(|(x, y)| (*x, *y)))
            .unzip();
        let cmu: Vec<f64> = mu.iter().rev().copied().collect();
        let mut local = ChainLocal::new();
        let (px, py): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p.x, p.y)).unzip();
        for (name, blocks) in [("local", false), ("local_blocks", true)] {
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    local.build(points, &cx, &cy, &cmu);
                    let mut total = 0.0;
                    for_lanes(&px, &py, |_, bx, by| {
                        let mut w4 = [0.0; LANES];
                        if blocks {
                            local.add4_blocks(bx, by, &cx, &cy, &cmu, &mut w4);
                        } else {
                            local.add4(bx, by, &cx, &cy, &cmu, &mut w4);
                        }
                        total += w4.iter().sum::<f64>()
                    });
                    total
                })
            });
        }
        let mut tree = ChainTreecode::new();
        group.bench_with_input(BenchmarkId::new("treecode", n), &n, |b, _| {
            b.iter(|| {
                tree.build(&params, &segments);
                points.iter().map(|p| tree.potential(p)).sum::<f64>()
            })
        });
    }
    group.finish();
}

fn body_sources(c: &mut Criterion) {
    let mut group = c.benchmark_group("body_sources_at_wake");
    group.sample_size(20);
    let nodes = body();
    let sigma: Vec<f64> = (0..40).map(|k| (0.3 * k as f64).sin()).collect();
    let mut panels = SourcePanels::default();
    panels.load(&nodes, &sigma);
    let mut groups = SourceGroups::default();
    for n in [300, 1_000, 8_000] {
        let w = karman_street(n);
        group.throughput(Throughput::Elements((40 * n) as u64));
        group.bench_with_input(BenchmarkId::new("direct", n), &n, |b, _| {
            b.iter(|| {
                let mut total = [0.0; LANES];
                for_lanes(&w.x, &w.y, |_, bx, by| {
                    let (u, _) = panels.velocity4(bx, by);
                    for l in 0..LANES {
                        total[l] += u[l];
                    }
                });
                total
            })
        });
        // The groups' multipoles where far from a group (build included).
        group.bench_with_input(BenchmarkId::new("groups", n), &n, |b, _| {
            b.iter(|| {
                groups.build(&nodes, &sigma);
                let mut total = [0.0; LANES];
                for_lanes(&w.x, &w.y, |_, bx, by| {
                    let (u, _) = groups.velocity4(bx, by, &panels);
                    for l in 0..LANES {
                        total[l] += u[l];
                    }
                });
                total
            })
        });
    }
    group.finish();
}

/// The body's part of a step's velocity at the wake (`WakeBuffers::velocities`
/// without the wake on itself): the street from the ellipse's trailing edge
/// (x = −0.05), so that at 300 vortices ~230 lie within the body's reach
/// (radius/θ) and the rest beyond, as on the default mission; node
/// vortices of a smooth circulation.
fn body_at_wake(c: &mut Criterion) {
    let mut group = c.benchmark_group("body_at_wake");
    group.sample_size(30);
    let theta = TreecodeParams::default().theta;
    let nodes = body();
    let sigma: Vec<f64> = (0..40).map(|k| (0.3 * k as f64).sin()).collect();
    let (vx, vy): (Vec<f64>, Vec<f64>) = nodes.iter().map(|p| (p.x, p.y)).unzip();
    let vg: Vec<f64> = (0..=40).map(|k| 0.01 * (0.2 * k as f64).cos()).collect();
    let mut body = BodyAtWake::default();
    for n in [100, 300, 1_000] {
        let mut w = karman_street(n);
        for x in &mut w.x {
            *x -= 0.05;
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("fast", n), &n, |b, _| {
            b.iter(|| {
                body.build(
                    &nodes,
                    &sigma,
                    &vx,
                    &vy,
                    &vg,
                    DELTA2,
                    Some(theta),
                    (&w.x, &w.y),
                );
                let mut total = [0.0; LANES];
                for_lanes(&w.x, &w.y, |_, bx, by| {
                    let (mut u, mut v) = ([0.0; LANES], [0.0; LANES]);
                    let far = body.add4(bx, by, true, &mut u, &mut v);
                    let fu = far.map_or([0.0; LANES], |f| f.0);
                    for l in 0..LANES {
                        total[l] += u[l] + v[l] + fu[l];
                    }
                });
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, velocities, chain, body_sources, body_at_wake);
criterion_main!(benches);
