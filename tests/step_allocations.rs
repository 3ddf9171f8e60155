//! Heap traffic of the coupled step in the steady state (docs/performance.md,
//! "A step without heap traffic"): once the buffers are sized, a step of the
//! swimming vehicle with the default and the predicted-midpoint integrator
//! allocates nothing, except when the wake, with the step's new vortex, grows
//! past every size it had before (its vectors then double their capacity).
//!
//! The count comes from a counting global allocator, which only this test
//! binary installs (the library holds no global state); every allocation
//! and reallocation of the process is counted, so the one test here runs on
//! a one-thread pool of its own and nothing else runs beside it.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use biofish::dynamics::Integrator;

/// The system allocator, counting the calls that take memory.
struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// Steps a swimming vehicle `warm_up` steps, then `steps` more, and returns
/// the allocations of each of the later steps with whether the wake, with the
/// step's new vortex, reached a size it never had before.
fn count_steps(integrator: Integrator, warm_up: usize, steps: usize) -> Vec<(u64, bool)> {
    let mut sim = Simulation::new(SimConfig {
        dt: 0.0025,
        integrator,
        ..SimConfig::default()
    })
    .unwrap();
    // Undulation moves every joint, so every column of the skin's Jacobian
    // and the whole flow solve are exercised.
    sim.command(SpineCommand::Undulate {
        amplitude: 0.3,
        frequency: 2.0,
    })
    .unwrap();
    // A step sheds one vortex before the far wake merges, so its buffers
    // hold the committed wake plus one: that is the size that must be new
    // for the step to allocate.
    let mut largest = 0;
    for _ in 0..warm_up {
        largest = largest.max(sim.outputs().n_wake + 1);
        sim.step().unwrap();
    }
    let mut counts = Vec::with_capacity(steps);
    for _ in 0..steps {
        let reach = sim.outputs().n_wake + 1;
        let before = allocations();
        sim.step().unwrap();
        let n = allocations() - before;
        counts.push((n, reach > largest));
        largest = largest.max(reach);
    }
    counts
}

/// Most reallocations a step that grows the wake may make.
const GROWTH_LIMIT: u64 = 16;

#[test]
fn a_steady_step_allocates_nothing() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for integrator in [
        Integrator::LinearlyImplicitMidpoint,
        Integrator::PredictedMidpoint,
        Integrator::ExtrapolatedMidpoint,
    ] {
        // 1 s of warm-up: the wake's size settles once the far wake merges as
        // fast as the body sheds (0.8 s here), and with it the sizes every
        // solver's buffers meet.
        let counts = pool.install(|| count_steps(integrator, 400, 340));
        let total: u64 = counts.iter().map(|c| c.0).sum();
        let quiet = counts.iter().filter(|c| !c.1).count();
        let growing = counts.iter().filter(|c| c.1).map(|c| c.0).max();
        eprintln!(
            "{}: {total} allocations in {} steps; {quiet} steps without a new wake size; \
             at most {growing:?} in a step that grew it",
            integrator.name(),
            counts.len()
        );
        for (k, &(n, grew)) in counts.iter().enumerate() {
            assert!(
                n == 0 || grew,
                "{}: step {k} after the warm-up allocated {n} times without growing the wake",
                integrator.name()
            );
            // A new wake size reallocates at most the wake's own vectors
            // (the vortices, their predicted and corrected positions, the
            // sums' targets, sources and velocities, the tree's arrays).
            assert!(
                n <= GROWTH_LIMIT,
                "{}: step {k} allocated {n} times growing the wake",
                integrator.name()
            );
        }
        // The test means something only if most steps keep the wake's size.
        assert!(quiet > counts.len() / 2, "{quiet} quiet steps");
    }
}
