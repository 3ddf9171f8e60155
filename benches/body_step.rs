//! The deforming vehicle's body floor, without a wake: one skin build (the
//! shape and its analytic Jacobian) and one flow solve about it (assembly,
//! factorisation, the blocked unit problems, the added mass), 40 panels, the
//! default 16-link chain bent in a travelling wave. A step of the default
//! integrator does three of each (two stages and the accepted state).

use biofish::geometry::{LinkChain, SkinBuilder, SkinParams, N_BASE};
use biofish::hydro::{Flow, FlowParams, FlowSolver};
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let chain = LinkChain::default_vehicle();
    let nc = chain.n_coords();
    let mut q = vec![0.0; nc];
    let mut qd = vec![0.0; nc];
    qd[0] = 0.5;
    for (i, j) in (N_BASE..nc).enumerate() {
        let phase = 0.4 * i as f64;
        q[j] = 0.05 * phase.sin();
        qd[j] = 0.3 * phase.cos();
    }
    let mut skin = SkinBuilder::new(&chain, &SkinParams::default()).unwrap();
    let geom = skin.build(&q).unwrap();
    let flow = Flow::new(FlowParams::default()).unwrap();
    let mut solver = FlowSolver::new();
    let dt = 0.0025;
    let mut group = c.benchmark_group("body_step_n40");
    group.bench_function("skin_build", |b| b.iter(|| skin.build(&q).unwrap()));
    group.bench_function("vehicle_solve", |b| {
        b.iter(|| solver.solve(&flow, &geom, &qd, dt).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
