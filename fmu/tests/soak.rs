//! Soak benchmark of the FMU through its C ABI: instantiate → run → free cycles,
//! then many instances alive at once stepping in turn; resident memory (VmRSS,
//! VmHWM from /proc/self/status) is printed at the start, every 100 cycles and at
//! the end, and must stay flat.
//!
//! A benchmark, so ignored by `cargo test`; run it with
//! `RAYON_NUM_THREADS=1 cargo test --release -p biofish-fmu --test soak -- --ignored --nocapture`.
//! `BIOFISH_SOAK_CYCLES` (1000), `BIOFISH_SOAK_SECONDS` (simulated per cycle, 20),
//! `BIOFISH_SOAK_INSTANCES` (100) and `BIOFISH_SOAK_ROUNDS` (steps of each live
//! instance, 200) scale it; docs/reliability.md quotes a run.

use std::ffi::CString;
use std::time::Instant;

use biofish_fmu::variables::vr_of;

#[macro_use]
mod common;
use common::{c, Log};

const OK: i32 = 0;
const H: f64 = 0.05;

fn env_or(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// (VmRSS, VmHWM) in kB.
fn memory() -> (u64, u64) {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find(|l| l.starts_with(name))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse().ok())
            .unwrap_or(0)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

struct Fmu {
    comp: c::Component,
    _log: Box<Log>,
    t: f64,
}

fn instantiate(guid: &CString, name: &str) -> Fmu {
    let log = Box::<Log>::default();
    let callbacks = log.callbacks();
    let name = CString::new(name).expect("a name without NUL");
    let comp = call!(fmi2Instantiate(
        name.as_ptr(),
        1,
        guid.as_ptr(),
        std::ptr::null(),
        &callbacks,
        0,
        0
    ));
    assert!(
        !comp.is_null(),
        "fmi2Instantiate failed: {:?}",
        log.entries.borrow()
    );
    assert_eq!(call!(fmi2SetupExperiment(comp, 0, 0.0, 0.0, 0, 0.0)), OK);
    assert_eq!(call!(fmi2EnterInitializationMode(comp)), OK);
    assert_eq!(call!(fmi2ExitInitializationMode(comp)), OK);
    Fmu {
        comp,
        _log: log,
        t: 0.0,
    }
}

fn step(f: &mut Fmu, joints: &[u32]) {
    let q: Vec<f64> = (0..6)
        .map(|i| 0.2 * (2.0 * std::f64::consts::PI * f.t - 0.6 * (i as f64 + 1.0)).sin())
        .collect();
    assert_eq!(
        call!(fmi2SetReal(f.comp, joints.as_ptr(), 6, q.as_ptr())),
        OK
    );
    let s = call!(fmi2DoStep(f.comp, f.t, H, 1));
    assert_eq!(
        s,
        OK,
        "fmi2DoStep at t = {}: {:?}",
        f.t,
        f._log.entries.borrow()
    );
    f.t += H;
}

fn free(f: Fmu) {
    assert_eq!(call!(fmi2Terminate(f.comp)), OK);
    call!(fmi2FreeInstance(f.comp));
}

#[test]
#[ignore = "a benchmark: run with --ignored --nocapture (see the module documentation)"]
fn soak_cycles_and_many_live_instances_keep_memory_flat() {
    let cycles = env_or("BIOFISH_SOAK_CYCLES", 1000.0) as usize;
    let seconds = env_or("BIOFISH_SOAK_SECONDS", 20.0);
    let instances = env_or("BIOFISH_SOAK_INSTANCES", 100.0) as usize;
    let rounds = env_or("BIOFISH_SOAK_ROUNDS", 200.0) as usize;
    let guid = CString::new(biofish_fmu::model_description::guid()).expect("a GUID without NUL");
    let joints: Vec<u32> = (1..=6)
        .map(|i| vr_of(&format!("joint_angle[{i}]")).expect("a joint input"))
        .collect();
    let steps = (seconds / H).round() as usize;
    let started = Instant::now();
    let (rss0, _) = memory();
    println!("soak: start VmRSS {rss0} kB; {cycles} cycles of {seconds} s ({steps} steps of {H} s at the default dt)");
    let mut after_first = 0;
    for k in 1..=cycles {
        let mut f = instantiate(&guid, "soak");
        for _ in 0..steps {
            step(&mut f, &joints);
        }
        free(f);
        if k == 1 {
            after_first = memory().0;
        }
        if k % 100 == 0 || k == cycles {
            let (rss, hwm) = memory();
            println!(
                "soak: cycle {k}: VmRSS {rss} kB, VmHWM {hwm} kB ({:.0} s)",
                started.elapsed().as_secs_f64()
            );
        }
    }
    let (rss_cycles, _) = memory();
    let mut live: Vec<Fmu> = (0..instances)
        .map(|i| instantiate(&guid, &format!("live{i}")))
        .collect();
    for r in 1..=rounds {
        for f in &mut live {
            step(f, &joints);
        }
        if r % 50 == 0 || r == rounds {
            let (rss, hwm) = memory();
            println!("soak: {instances} live, round {r}: VmRSS {rss} kB, VmHWM {hwm} kB");
        }
    }
    for f in live {
        free(f);
    }
    let (rss_end, hwm_end) = memory();
    println!(
        "soak: end VmRSS {rss_end} kB, VmHWM {hwm_end} kB ({:.0} s)",
        started.elapsed().as_secs_f64()
    );
    // Flat: the cycles after the first leave resident memory within 8 MiB of it
    // (allocator arenas and the thread pool settle in the first cycles).
    assert!(
        rss_cycles <= after_first + 8192,
        "VmRSS grew over the cycles: {after_first} kB after the first, {rss_cycles} kB after {cycles}"
    );
}
