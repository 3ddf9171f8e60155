//! One step of the panel solver (solve + advance) at N = 40 panels with a wake
//! of 1 000, 4 000 and 8 000 vortices, with the default wake treecode and with
//! the direct O(N_w²) sum (rayon), and the body's share alone: one solve without
//! a wake, with the influence matrices built and factorised each time (a
//! deforming body) or kept (a rigid body).

use biofish::hydro::{Flow, FlowParams, FlowSolver, WakeSummation};
use biofish::validation::cost::{bench_foil, bench_motion, street_wake};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

fn bench(c: &mut Criterion) {
    let shape = bench_foil(40);
    let dt = 0.0025;
    let mut group = c.benchmark_group("hydro_step_n40");
    group.sample_size(10);
    for (name, wake) in [
        ("treecode", WakeSummation::default()),
        ("direct", WakeSummation::Direct),
    ] {
        for n_wake in [1000, 4000, 8000] {
            let flow = street_wake(n_wake, dt, wake);
            let mut solver = FlowSolver::new();
            let (q, qd) = bench_motion(0.0);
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

    let mut group = c.benchmark_group("body_solve_n40");
    let flow = Flow::new(FlowParams::default()).unwrap();
    let (q, qd) = bench_motion(0.3);
    let geom = shape.geometry(&q).unwrap();
    let mut assembled = FlowSolver::new();
    group.bench_function("assembled", |b| {
        b.iter(|| assembled.solve(&flow, &geom, &qd, dt).unwrap())
    });
    let mut kept = FlowSolver::for_rigid_body(&shape.geometry(&[0.0; 3]).unwrap()).unwrap();
    group.bench_function("kept", |b| {
        b.iter(|| kept.solve(&flow, &geom, &qd, dt).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
