//! One step of the panel solver (solve + advance) at N = 40 panels with a wake
//! of 1 000, 4 000 and 8 000 vortices, with the default wake treecode and with
//! the direct O(N_w²) sum (rayon), and the body's share alone: one solve without
//! a wake, with the influence matrices built and factorised each time (a
//! deforming body) or kept (a rigid body); and the assembly's two lane
//! kernels alone over the arguments of the 40-panel foil's 40 rows: 1 600
//! `fast_atan2` of the (cross, dot) pairs and 1 640 `fast_ln` of the squared
//! distances, each in a loop of its own as `FlowSolver::assemble` runs them.

use biofish::hydro::treecode::kernels::{fast_atan2, fast_ln};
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

    // The assembly's kernel arguments: every control point against every
    // node of the deforming foil above.
    let (mut cross, mut dot, mut rs) = (Vec::new(), Vec::new(), Vec::new());
    for cp in &geom.control_points {
        let r: Vec<_> = geom.nodes.iter().map(|p| cp - p).collect();
        rs.extend(r.iter().map(|d| d.norm_squared()));
        for w in r.windows(2) {
            cross.push(w[0].x * w[1].y - w[0].y * w[1].x);
            dot.push(w[0].dot(&w[1]));
        }
    }
    let mut out = vec![0.0; rs.len()];
    let mut group = c.benchmark_group("assembly_kernels_n40");
    group.bench_function("fast_atan2_1600", |b| {
        b.iter(|| {
            for (o, (&y, &x)) in out.iter_mut().zip(cross.iter().zip(&dot)) {
                *o = fast_atan2(y, x);
            }
            std::hint::black_box(&mut out);
        })
    });
    group.bench_function("fast_ln_1640", |b| {
        b.iter(|| {
            for (o, &v) in out.iter_mut().zip(&rs) {
                *o = fast_ln(v.max(f64::MIN_POSITIVE));
            }
            std::hint::black_box(&mut out);
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
