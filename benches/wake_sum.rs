//! The wake's self-induced velocity (all targets) against the wake size N_w:
//! the direct Krasny-blob sum and the treecode (build + evaluation) at the
//! default order, θ and leaf size, on a rolled-up Kármán street; and the doublet
//! chain's potential at 40 body points (build + evaluation).

use biofish::hydro::treecode::samples::karman_street;
use biofish::hydro::treecode::{
    direct_velocities, BlobTreecode, ChainTreecode, DoubletSegment, TreecodeParams,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::Vector2;

const DELTA2: f64 = 0.02 * 0.02;

fn velocities(c: &mut Criterion) {
    let mut group = c.benchmark_group("wake_velocity");
    group.sample_size(10);
    let params = TreecodeParams::default();
    for n in [100, 1_000, 4_000, 8_000, 20_000] {
        let w = karman_street(n);
        let targets = w.points();
        let mut out = vec![Vector2::zeros(); n];
        if n <= 8_000 {
            group.bench_with_input(BenchmarkId::new("direct", n), &n, |b, _| {
                b.iter(|| direct_velocities(&w.x, &w.y, &w.gamma, DELTA2, &targets, &mut out))
            });
        }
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
    let body: Vec<Vector2<f64>> = (0..40)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 40.0;
            Vector2::new(-0.55 + 0.5 * t.cos(), 0.06 * t.sin())
        })
        .collect();
    for n in [1_000, 8_000, 20_000] {
        let w = karman_street(n);
        let segments: Vec<DoubletSegment> = (0..n - 1)
            .map(|j| DoubletSegment {
                a: Vector2::new(w.x[j], w.y[j]),
                b: Vector2::new(w.x[j + 1], w.y[j + 1]),
                mu: w.gamma[..=j].iter().sum(),
            })
            .collect();
        let mut tree = ChainTreecode::new();
        group.bench_with_input(BenchmarkId::new("treecode", n), &n, |b, _| {
            b.iter(|| {
                tree.build(&params, &segments);
                body.iter().map(|p| tree.potential(p)).sum::<f64>()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, velocities, chain);
criterion_main!(benches);
