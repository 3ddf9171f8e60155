//! One step of the panel solver (solve + advance) at N = 40 panels with a wake
//! of 1 000, 4 000 and 8 000 vortices, with the default wake treecode and with
//! the direct O(N_w²) sum (rayon).

use biofish::geometry::{NacaSection, RigidShape};
use biofish::hydro::{Flow, FlowParams, FlowSolver, PointVortex, WakeSummation};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::Vector2;

/// A reverse Kármán street of `n_wake` vortices trailing a foil whose TE is at
/// x = 1: spacing U·Δt, alternating rows ±0.05 c every 200 vortices, as a plunging
/// foil leaves behind; total circulation zero.
fn flow_with_wake(n_wake: usize, dt: f64, wake: WakeSummation) -> Flow {
    let vortices = (0..n_wake)
        .map(|i| {
            let row = if (i / 200) % 2 == 0 { 1.0 } else { -1.0 };
            PointVortex {
                position: Vector2::new(1.0 + (n_wake - i) as f64 * dt, 0.05 * row),
                gamma: 0.002 * row,
            }
        })
        .collect();
    let params = FlowParams {
        wake_summation: wake,
        ..FlowParams::default()
    };
    Flow::with_wake(params, vortices).unwrap()
}

fn motion(t: f64) -> ([f64; 3], [f64; 3]) {
    let w = 2.0;
    (
        [-t, 0.1 * (w * t).sin(), 0.0],
        [-1.0, 0.1 * w * (w * t).cos(), 0.0],
    )
}

fn bench(c: &mut Criterion) {
    let shape = RigidShape::naca(NacaSection::naca0012(), 1.0, 40, 0.25).unwrap();
    let dt = 0.0025;
    let mut group = c.benchmark_group("hydro_step_n40");
    group.sample_size(10);
    for (name, wake) in [
        ("treecode", WakeSummation::default()),
        ("direct", WakeSummation::Direct),
    ] {
        for n_wake in [1000, 4000, 8000] {
            let flow = flow_with_wake(n_wake, dt, wake);
            let mut solver = FlowSolver::new();
            let (q, qd) = motion(0.0);
            let geom = shape.geometry(&q).unwrap();
            group.bench_with_input(BenchmarkId::new(name, n_wake), &n_wake, |b, _| {
                b.iter_batched(
                    || flow.clone(),
                    |mut f| {
                        let sol = solver.solve(&f, &geom, &qd, dt).unwrap();
                        solver.advance(&mut f, &geom, &sol, dt).unwrap();
                        f
                    },
                    criterion::BatchSize::LargeInput,
                )
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
