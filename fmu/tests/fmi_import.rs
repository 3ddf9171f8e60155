//! The packaged BioFish.fmu runs in an independent Rust importer (the `fmi` crate): a
//! spine wave moves the vehicle at its initial speed order, and a serialized state
//! continues bit-identically in a second instance.

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};

/// The packaged FMU (`$BIOFISH_FMU`, else `target/fmu/BioFish.fmu`). A missing
/// FMU fails the test rather than skipping it: `cargo xtask test` packages it
/// first, and a bare `cargo test` needs `cargo xtask fmu` before it.
fn packaged_fmu() -> PathBuf {
    let path = std::env::var_os("BIOFISH_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/BioFish.fmu")
        });
    assert!(
        path.is_file(),
        "{} is missing: run `cargo xtask fmu` (or `cargo xtask test`, which packages it)",
        path.display()
    );
    path
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap()
        .value_reference
}

fn wave(t: f64) -> [f64; 6] {
    std::array::from_fn(|i| 0.2 * (2.0 * std::f64::consts::PI * t - 0.6 * (i as f64 + 1.0)).sin())
}

struct Refs {
    joints: Vec<u32>,
    outputs: Vec<u32>,
}

fn refs(import: &Fmi2Import) -> Refs {
    let outputs = [
        "x",
        "y",
        "theta",
        "u",
        "v",
        "omega",
        "speed",
        "power",
        "tail_root_angle",
    ]
    .iter()
    .map(|n| vr(import, n))
    .collect();
    Refs {
        joints: (1..=6)
            .map(|i| vr(import, &format!("joint_angle[{i}]")))
            .collect(),
        outputs,
    }
}

/// The internal step of the tests that check the API rather than the physics:
/// a quarter of the steps of the default (the seed's 2.5 ms).
const QUICK_DT: f64 = 0.01;

/// An initialized instance at internal step `dt` (`None`: the FMU's default).
fn start(import: &Fmi2Import, name: &str, dt: Option<f64>) -> InstanceCS {
    let mut inst = import.instantiate_cs(name, false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    if let Some(dt) = dt {
        inst.set_real(&[vr(import, "dt")], &[dt]).unwrap();
    }
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

fn step(inst: &mut InstanceCS, r: &Refs, t: f64, h: f64) -> Vec<f64> {
    inst.set_real(&r.joints, &wave(t)).unwrap();
    inst.do_step(t, h, true).unwrap();
    let mut out = vec![0.0; r.outputs.len()];
    inst.get_real(&r.outputs, &mut out).unwrap();
    out
}

#[test]
fn packaged_fmu_matches_this_source_and_swims_under_the_fmi_crate() {
    let path = packaged_fmu();
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    assert_eq!(
        import.model_description().guid,
        biofish_fmu::model_description::guid(),
        "{} was built from another variable table: rebuild it with `cargo xtask fmu`",
        path.display()
    );
    let r = refs(&import);
    // At the FMU's default internal step: this importer's run at the seed's step.
    let mut inst = start(&import, "fmi-crate", None);
    let (h, n) = (0.05, 40);
    let mut first = Vec::new();
    let mut last = Vec::new();
    for k in 0..n {
        last = step(&mut inst, &r, k as f64 * h, h);
        if k == 0 {
            first = last.clone();
        }
        assert!(last.iter().all(|x| x.is_finite()), "step {k}: {last:?}");
    }
    // From t = 0.05 to 2 s after a start at 1.14 m/s: inviscid (no drag model),
    // the spine wave can only speed the vehicle up, so it covers at least 90 % of
    // 1.14 m/s × 1.95 s = 2.0 m. Measured 2.78 m at the FMU's default dt = 2.5 ms
    // (a regression value from this code, docs/references.md); the upper bound is
    // twice that.
    let travelled = (last[0] - first[0]).hypot(last[1] - first[1]);
    println!("travelled {travelled:.4} m");
    assert!((2.0..5.6).contains(&travelled), "travelled {travelled} m");
    assert_eq!(inst.last_successful_time().unwrap(), n as f64 * h);
    inst.terminate().unwrap();
}

#[test]
fn serialized_state_continues_identically_in_a_second_instance() {
    let path = packaged_fmu();
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let r = refs(&import);
    let mut a = start(&import, "a", Some(QUICK_DT));
    let h = 0.05;
    for k in 0..10 {
        step(&mut a, &r, k as f64 * h, h);
    }
    let state = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&state).unwrap();
    let mut b = import.instantiate_cs("b", false, false).unwrap();
    let copy = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&copy).ok().unwrap();
    for k in 10..20 {
        let t = k as f64 * h;
        let (xa, xb) = (step(&mut a, &r, t, h), step(&mut b, &r, t, h));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&xa), bits(&xb), "step {k}");
    }
}

/// An instance flying the shipped square mission (`mission_script`).
fn start_mission(import: &Fmi2Import, name: &str) -> InstanceCS {
    let mut inst = import.instantiate_cs(name, false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.set_real(&[vr(import, "dt")], &[QUICK_DT]).unwrap();
    let script = std::ffi::CString::new("lua/missions/square_los.lua").unwrap();
    inst.set_string(&[vr(import, "mission_script")], &[script])
        .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// Steps a mission instance (its joint inputs are ignored) and returns the
/// outputs' bit patterns and the waypoint index.
fn mission_step(inst: &mut InstanceCS, import: &Fmi2Import, r: &Refs, t: f64, h: f64) -> Vec<u64> {
    inst.do_step(t, h, true).unwrap();
    let mut out = vec![0.0; r.outputs.len() + 1];
    let mut refs = r.outputs.clone();
    refs.push(vr(import, "cross_track_error"));
    inst.get_real(&refs, &mut out).unwrap();
    let mut wp = [0];
    inst.get_integer(&[vr(import, "waypoint_index")], &mut wp)
        .unwrap();
    let mut bits: Vec<u64> = out.iter().map(|x| x.to_bits()).collect();
    bits.push(wp[0] as u64);
    bits
}

#[test]
fn a_mission_rolls_back_and_continues_in_a_second_instance_bit_identically() {
    let path = packaged_fmu();
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let r = refs(&import);
    let mut a = start_mission(&import, "mission-a");
    let h = 0.1;
    for k in 0..12 {
        mission_step(&mut a, &import, &r, k as f64 * h, h);
    }
    // Get and roll back in place: guidance calls between get and set are undone.
    let state = a.get_fmu_state().unwrap();
    let first: Vec<Vec<u64>> = (12..24)
        .map(|k| mission_step(&mut a, &import, &r, k as f64 * h, h))
        .collect();
    a.set_fmu_state(&state).ok().unwrap();
    let again: Vec<Vec<u64>> = (12..24)
        .map(|k| mission_step(&mut a, &import, &r, k as f64 * h, h))
        .collect();
    assert_eq!(first, again);
    // The guidance steered: the tail root moved over the rolled-back stretch.
    let root = r.outputs.len() - 1;
    assert!(first.iter().any(|o| o[root] != first[0][root]));
    // Serialized into an instance that has no mission parameter of its own.
    let bytes = a.serialize_fmu_state(&state).unwrap();
    let mut b = import.instantiate_cs("mission-b", false, false).unwrap();
    let copy = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&copy).ok().unwrap();
    let from_b: Vec<Vec<u64>> = (12..24)
        .map(|k| mission_step(&mut b, &import, &r, k as f64 * h, h))
        .collect();
    assert_eq!(first, from_b);
}

#[test]
fn current_inputs_move_the_vehicle_as_the_library_run_in_the_same_current() {
    // The inputs current_u, current_v changed at every communication point
    // (h = 5 internal steps) against a library Simulation given the same
    // current by `set_current` at the same instants and stepped by the FMU's
    // sub-steps: the same arithmetic, so the same bits.
    use biofish::coupling::{SimConfig, Simulation, SpineCommand};
    let import: Fmi2Import = fmi::import::from_path(packaged_fmu()).unwrap();
    let r = refs(&import);
    let current = [vr(&import, "current_u"), vr(&import, "current_v")];
    let mut inst = import.instantiate_cs("current", false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.set_real(&[vr(&import, "dt")], &[QUICK_DT]).unwrap();
    inst.enter_initialization_mode().unwrap();
    // The current at the start: the vehicle starts at its speed through the water.
    inst.set_real(&current, &[0.2, -0.1]).unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut sim = Simulation::new(SimConfig {
        dt: QUICK_DT,
        current_u: 0.2,
        current_v: -0.1,
        ..SimConfig::default()
    })
    .unwrap();
    let flow = |t: f64| [0.2 + 0.3 * (1.5 * t).sin(), -0.1 + 0.2 * t];
    let (h, n) = (0.05, 30);
    let mut still = start(&import, "still", Some(QUICK_DT));
    let mut apart: f64 = 0.0;
    for k in 0..n {
        let t = k as f64 * h;
        let u = flow(t);
        inst.set_real(&current, &u).unwrap();
        let fmu = step(&mut inst, &r, t, h);
        let reference = step(&mut still, &r, t, h);
        sim.command(SpineCommand::JointAngles { angles: wave(t) })
            .unwrap();
        sim.set_current(u[0], u[1]).unwrap();
        // The FMU's sub-steps: whole dt, the last one landing on t + h.
        let target = t + h;
        while let Some(dt) = biofish_fmu::stepping::next_substep(target - sim.time(), QUICK_DT) {
            sim.step_by(dt).unwrap();
        }
        let o = sim.outputs();
        let lib = [
            o.x,
            o.y,
            o.theta,
            o.u,
            o.v,
            o.omega,
            o.speed,
            o.power,
            o.tail_root,
        ];
        assert_eq!(fmu, lib, "t = {}", t + h);
        apart = apart.max((fmu[0] - reference[0]).hypot(fmu[1] - reference[1]));
    }
    // And the current moved it: by ∫U dt ≈ 0.3 m sideways over 1.5 s.
    println!("the current displaced the vehicle by up to {apart:.3} m");
    assert!(apart > 0.2, "{apart}");
}
