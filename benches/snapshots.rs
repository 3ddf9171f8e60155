//! The cost of a snapshot against the step it follows: one frame of the
//! default vehicle swimming with about 300 wake vortices (the amalgamated
//! wake of a long run) written and flushed, and one coupled step of the same
//! simulation at Δt = 0.01 s. A run without snapshots holds no recorder and
//! pays neither.

use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use biofish::mission::SnapshotRecorder;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let mut sim = Simulation::new(SimConfig {
        dt: 0.01,
        ..SimConfig::default()
    })
    .unwrap();
    sim.command(SpineCommand::Undulate {
        amplitude: 0.5,
        frequency: 1.0,
    })
    .unwrap();
    while sim.flow().unwrap().n_wake() < 300 {
        sim.step().unwrap();
    }
    println!(
        "t = {:.2} s, {} wake vortices",
        sim.time(),
        sim.flow().unwrap().n_wake()
    );
    let path = std::env::temp_dir().join(format!("biofish-bench-{}.jsonl", std::process::id()));
    let mut rec = SnapshotRecorder::create(&path, 0.1, &sim, "bench", "swim", &[]).unwrap();
    let mut group = c.benchmark_group("snapshots");
    group.bench_function("frame_300_vortices", |b| {
        b.iter(|| rec.record(&sim, None).unwrap())
    });
    let start = sim.save_state();
    group.sample_size(20);
    group.bench_function("step_300_vortices", |b| {
        b.iter_batched(
            || Simulation::load_state(&start).unwrap(),
            |mut s| s.step().unwrap(),
            criterion::BatchSize::LargeInput,
        )
    });
    group.finish();
    let _ = std::fs::remove_file(path);
}

criterion_group!(benches, bench);
criterion_main!(benches);
