//! FMI 2.0 call-sequence fuzzer: seeded random sequences, legal and illegal, over
//! all 34 Co-Simulation functions with hostile values (NaN, ±inf, huge and
//! negative steps, wrong value references, null pointers, states from another
//! instance, truncated and corrupted serialized states).
//!
//! Each call must return a valid status (no crash, no panic across the boundary,
//! no hang: a watchdog aborts the test when one sequence takes over a minute),
//! and every refusal by a live instance must be logged through the logger
//! callback with the status it returned.
//!
//! `BIOFISH_FUZZ_SEQUENCES=N` (default 300) and `BIOFISH_FUZZ_SEED=S` (default 1)
//! choose the run; docs/reliability.md quotes a 10 000-sequence run:
//! `BIOFISH_FUZZ_SEQUENCES=10000 cargo test --release -p biofish-fmu --test fmi_fuzz -- --nocapture`.
//!
//! This test plays the C importer, so it calls the exported `extern "C"`
//! functions through raw pointers: the only `unsafe` outside `fmu/src/ffi/`, kept
//! to the `c` module below. Pointers it passes are null, or valid for the length
//! it states, as the FMI standard requires of a caller; the hostile part is in
//! the values, the call order, the foreign and corrupted states.

use std::ffi::{c_char, CString};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use biofish_fmu::variables::{by_vr, Type};

#[macro_use]
mod common;
use common::{c, Log};

const OK: i32 = 0;
const ERROR: i32 = 3;
const FATAL: i32 = 4;
/// `dt`'s start value (the seed's step), which an instance has after
/// fmi2Instantiate and fmi2Reset; the legal start sets 0.01 for quick steps.
const START_DT: f64 = 0.0025;

/// Seeded SplitMix64: the same seed gives the same sequences on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
}

/// One live instance with its log.
struct Slot {
    comp: c::Component,
    log: Box<Log>,
    /// The communication point a legal doStep continues from.
    time: f64,
    /// The instance's internal step, as last set (legal steps are multiples of it).
    dt: f64,
    /// The stop time of the last accepted fmi2SetupExperiment.
    stop: Option<f64>,
    fatal: bool,
}

/// A state and the slot that made it (states from another instance are tried).
struct Held {
    state: c::State,
    owner: usize,
}

struct Env {
    guid: CString,
    resources: CString,
    n_vars: u32,
    reals: Vec<u32>,
    integers: Vec<u32>,
    strings: Vec<u32>,
    dt_vr: u32,
    mission_vr: u32,
    calls: u64,
    refusals: u64,
    /// Successes that show the sequences get somewhere: instances, steps
    /// taken, states restored (from serialized bytes among them).
    instances: u64,
    steps: u64,
    restores: u64,
    deserialized: u64,
    /// Instances initialized with a mission script.
    missions: u64,
}

const HOSTILE_REALS: [f64; 12] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN_POSITIVE,
    0.0,
    -0.0,
    -1.0,
    1e-300,
    0.2,
];

fn random_real(rng: &mut Rng) -> f64 {
    if rng.chance(50) {
        rng.pick(&HOSTILE_REALS)
    } else {
        f64::from_bits(rng.next())
    }
}

fn random_int(rng: &mut Rng) -> i32 {
    let any = rng.next() as i32;
    rng.pick(&[i32::MIN, i32::MAX, -1, 0, 1, 2, 3, 5, 6, 1000, any])
}

impl Env {
    fn new() -> Env {
        let mut reals = Vec::new();
        let mut integers = Vec::new();
        let mut strings = Vec::new();
        let mut n = 0u32;
        while let Some(v) = by_vr(n) {
            match v.ty() {
                Type::Real => reals.push(n),
                Type::Integer | Type::Enumeration => integers.push(n),
                Type::String => strings.push(n),
            }
            n += 1;
        }
        let vr = |name| biofish_fmu::variables::vr_of(name).expect("a variable of this FMU");
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let root = root.canonicalize().expect("the repository root");
        Env {
            guid: CString::new(biofish_fmu::model_description::guid()).expect("a GUID without NUL"),
            resources: CString::new(format!("file://{}", root.display()))
                .expect("a path without NUL"),
            n_vars: n,
            reals,
            integers,
            strings,
            dt_vr: vr("dt"),
            mission_vr: vr("mission_script"),
            calls: 0,
            refusals: 0,
            instances: 0,
            steps: 0,
            restores: 0,
            deserialized: 0,
            missions: 0,
        }
    }

    /// A value reference: mostly one of the type's, sometimes another type's or
    /// one past the end.
    fn vr(&self, rng: &mut Rng, own: &[u32]) -> u32 {
        match rng.below(10) {
            0 => self.n_vars + rng.below(3) as u32,
            1 => u32::MAX,
            2 => rng.below(self.n_vars as usize) as u32,
            _ => rng.pick(own),
        }
    }

    fn vrs(&self, rng: &mut Rng, own: &[u32]) -> Vec<u32> {
        let n = rng.pick(&[0usize, 1, 1, 2, 6]);
        (0..n).map(|_| self.vr(rng, own)).collect()
    }

    fn instantiate(&mut self, rng: &mut Rng, name: &str) -> Option<Slot> {
        let log = Box::<Log>::default();
        let callbacks = log.callbacks();
        let name = CString::new(name).expect("a name without NUL");
        let bad_guid = c"{not-this-fmu}";
        let (ty, guid, resources, functions, name_ptr) = match rng.below(12) {
            0 => (
                0,
                self.guid.as_ptr(),
                self.resources.as_ptr(),
                &callbacks as *const _,
                name.as_ptr(),
            ), // ModelExchange
            1 => (
                1,
                bad_guid.as_ptr(),
                self.resources.as_ptr(),
                &callbacks as *const _,
                name.as_ptr(),
            ),
            2 => (
                1,
                std::ptr::null(),
                self.resources.as_ptr(),
                &callbacks as *const _,
                name.as_ptr(),
            ),
            3 => (
                1,
                self.guid.as_ptr(),
                self.resources.as_ptr(),
                std::ptr::null(),
                name.as_ptr(),
            ),
            4 => (
                1,
                self.guid.as_ptr(),
                c"file:///no/such/dir".as_ptr(),
                &callbacks as *const _,
                name.as_ptr(),
            ),
            5 => (
                1,
                self.guid.as_ptr(),
                std::ptr::null(),
                &callbacks as *const _,
                std::ptr::null(),
            ),
            _ => (
                1,
                self.guid.as_ptr(),
                self.resources.as_ptr(),
                &callbacks as *const _,
                name.as_ptr(),
            ),
        };
        let comp = call!(fmi2Instantiate(
            name_ptr,
            ty,
            guid,
            resources,
            functions,
            0,
            rng.below(2) as i32
        ));
        self.calls += 1;
        if comp.is_null() {
            // Refused: logged as an error, unless there is no logger to log to.
            assert!(
                functions.is_null() || log.entries.borrow().iter().any(|(s, _)| *s == ERROR),
                "fmi2Instantiate refused without logging an error"
            );
            self.refusals += 1;
            return None;
        }
        self.instances += 1;
        Some(Slot {
            comp,
            log,
            time: 0.0,
            dt: START_DT,
            stop: None,
            fatal: false,
        })
    }
}

/// Checks one call's status; a refusal by a live instance must have been logged
/// with that status.
fn check(env: &mut Env, slot: Option<&mut Slot>, before: usize, status: i32, what: &str) {
    assert!(
        (OK..=FATAL).contains(&status),
        "{what}: returned {status}, not an fmi2Status"
    );
    if status == OK {
        return;
    }
    env.refusals += 1;
    let Some(slot) = slot else {
        // A null component has no logger to report to; it must be refused.
        assert!(
            status >= ERROR,
            "{what} on a null component returned {status}"
        );
        return;
    };
    let entries = slot.log.entries.borrow();
    assert!(
        entries[before..].iter().any(|(s, _)| *s == status),
        "{what} returned status {status} without logging it; new log entries: {:?}",
        &entries[before..]
    );
    if status == FATAL {
        slot.fatal = true;
    }
}

/// The FMI functions the fuzzer picks from (fmi2Instantiate and
/// fmi2FreeInstance are chosen by the sequence itself).
#[derive(Clone, Copy, Debug)]
enum Op {
    Platform,
    Debug,
    Setup,
    Enter,
    Exit,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetState,
    SetState,
    FreeState,
    Serialize,
    Deserialize,
    Derivatives,
    DoStep,
    Cancel,
    Status,
    Free,
    Instantiate,
    Start,
}

const OPS: [Op; 27] = [
    Op::Platform,
    Op::Debug,
    Op::Setup,
    Op::Enter,
    Op::Exit,
    Op::Terminate,
    Op::Reset,
    Op::GetReal,
    Op::GetInteger,
    Op::GetBoolean,
    Op::GetString,
    Op::SetReal,
    Op::SetInteger,
    Op::SetBoolean,
    Op::SetString,
    Op::GetState,
    Op::SetState,
    Op::FreeState,
    Op::Serialize,
    Op::Deserialize,
    Op::Derivatives,
    Op::DoStep,
    Op::Cancel,
    Op::Status,
    Op::Free,
    Op::Instantiate,
    Op::Start,
];

struct Sequence {
    slots: Vec<Option<Slot>>,
    states: Vec<Held>,
    blobs: Vec<Vec<u8>>,
}

impl Sequence {
    /// A live slot index, or None (then the call goes to a null component).
    fn target(&self, rng: &mut Rng) -> Option<usize> {
        let live: Vec<usize> = (0..self.slots.len())
            .filter(|&i| self.slots[i].is_some())
            .collect();
        if live.is_empty() || rng.chance(4) {
            None
        } else {
            Some(rng.pick(&live))
        }
    }
}

fn run_op(env: &mut Env, seq: &mut Sequence, rng: &mut Rng, op: Op) {
    let target = seq.target(rng);
    let comp = target
        .and_then(|i| seq.slots[i].as_ref())
        .map_or(std::ptr::null_mut(), |s| s.comp);
    // After fmi2Fatal only fmi2FreeInstance may be called.
    if let Some(i) = target {
        if seq.slots[i].as_ref().is_some_and(|s| s.fatal) && !matches!(op, Op::Free) {
            return;
        }
    }
    let before = target
        .and_then(|i| seq.slots[i].as_ref())
        .map_or(0, |s| s.log.entries.borrow().len());
    let null = rng.chance(5);
    let what = format!("{op:?}");
    let status = match op {
        Op::Platform => {
            assert_eq!(
                c::text(call!(fmi2GetTypesPlatform())).as_deref(),
                Some("default")
            );
            assert_eq!(c::text(call!(fmi2GetVersion())).as_deref(), Some("2.0"));
            OK
        }
        Op::Debug => {
            let names = [
                c"logAll".as_ptr(),
                c"no-such-category".as_ptr(),
                std::ptr::null(),
            ];
            let n = rng.below(4);
            call!(fmi2SetDebugLogging(
                comp,
                rng.below(2) as i32,
                n,
                c::ptr(&names, null)
            ))
        }
        Op::Setup => {
            let stop = if rng.chance(50) {
                0.3
            } else {
                random_real(rng)
            };
            let start = if rng.chance(70) {
                0.0
            } else {
                random_real(rng)
            };
            let tol = random_real(rng);
            let stop_defined = rng.below(2) as i32;
            let s = call!(fmi2SetupExperiment(
                comp,
                rng.below(2) as i32,
                tol,
                start,
                stop_defined,
                stop
            ));
            if s == OK {
                if let Some(slot) = target.and_then(|i| seq.slots[i].as_mut()) {
                    slot.time = start;
                    slot.stop = (stop_defined != 0).then_some(stop);
                }
            }
            s
        }
        Op::Enter => call!(fmi2EnterInitializationMode(comp)),
        Op::Exit => call!(fmi2ExitInitializationMode(comp)),
        Op::Terminate => call!(fmi2Terminate(comp)),
        Op::Reset => {
            let s = call!(fmi2Reset(comp));
            if let Some(slot) = target.and_then(|i| seq.slots[i].as_mut()) {
                slot.time = 0.0;
                slot.dt = START_DT;
                slot.stop = None;
            }
            s
        }
        Op::GetReal => {
            let vrs = env.vrs(rng, &env.reals.clone());
            let mut out = vec![0.0; vrs.len()];
            let s = call!(fmi2GetReal(
                comp,
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr_mut(&mut out, null)
            ));
            s
        }
        Op::GetInteger | Op::GetBoolean => {
            let vrs = env.vrs(rng, &env.integers.clone());
            let mut out = vec![0; vrs.len()];
            if matches!(op, Op::GetInteger) {
                call!(fmi2GetInteger(
                    comp,
                    c::ptr(&vrs, null),
                    vrs.len(),
                    c::ptr_mut(&mut out, null)
                ))
            } else {
                call!(fmi2GetBoolean(
                    comp,
                    c::ptr(&vrs, null),
                    vrs.len(),
                    c::ptr_mut(&mut out, null)
                ))
            }
        }
        Op::GetString => {
            let vrs = env.vrs(rng, &env.strings.clone());
            let mut out = vec![std::ptr::null(); vrs.len()];
            let s = call!(fmi2GetString(
                comp,
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr_mut(&mut out, null)
            ));
            if s == OK && !null {
                for p in out {
                    assert!(
                        c::text(p).is_some(),
                        "fmi2GetString returned OK with a null string"
                    );
                }
            }
            s
        }
        Op::SetReal => {
            // Mostly legal steps: dt and joint angles; else hostile values anywhere.
            let (vrs, values) = if rng.chance(30) {
                let dt = rng.pick(&[0.01, 0.02, 0.005]);
                (vec![env.dt_vr], vec![dt])
            } else {
                let vrs = env.vrs(rng, &env.reals.clone());
                let values = vrs.iter().map(|_| random_real(rng)).collect();
                (vrs, values)
            };
            let s = call!(fmi2SetReal(
                comp,
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr(&values, null)
            ));
            if s == OK {
                if let (Some(slot), Some(k)) = (
                    target.and_then(|i| seq.slots[i].as_mut()),
                    vrs.iter().rposition(|&v| v == env.dt_vr),
                ) {
                    slot.dt = values[k];
                }
            }
            s
        }
        Op::SetInteger | Op::SetBoolean => {
            let vrs = env.vrs(rng, &env.integers.clone());
            let values: Vec<i32> = vrs.iter().map(|_| random_int(rng)).collect();
            if matches!(op, Op::SetInteger) {
                call!(fmi2SetInteger(
                    comp,
                    c::ptr(&vrs, null),
                    vrs.len(),
                    c::ptr(&values, null)
                ))
            } else {
                call!(fmi2SetBoolean(
                    comp,
                    c::ptr(&vrs, null),
                    vrs.len(),
                    c::ptr(&values, null)
                ))
            }
        }
        Op::SetString => {
            let vrs = env.vrs(rng, &env.strings.clone());
            let pool = [
                c"lua/missions/square_los.lua".as_ptr(),
                c"lua/missions/square_los.lua".as_ptr(),
                c"".as_ptr(),
                c"no/such/mission.lua".as_ptr(),
                c"../../../etc/passwd".as_ptr(),
                c"paper".as_ptr(),
                std::ptr::null(),
            ];
            let values: Vec<*const c_char> = vrs.iter().map(|_| rng.pick(&pool)).collect();
            let vrs = if rng.chance(50) && !vrs.is_empty() {
                vec![env.mission_vr; vrs.len()]
            } else {
                vrs
            };
            call!(fmi2SetString(
                comp,
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr(&values, null)
            ))
        }
        Op::GetState => {
            // New, or updated in place (possibly another instance's).
            let mut state = if !seq.states.is_empty() && rng.chance(30) {
                seq.states[rng.below(seq.states.len())].state
            } else {
                std::ptr::null_mut()
            };
            let out: *mut c::State = if null {
                std::ptr::null_mut()
            } else {
                &mut state
            };
            let s = call!(fmi2GetFMUstate(comp, out));
            if s == OK && !null && !seq.states.iter().any(|h| h.state == state) {
                assert!(
                    !state.is_null(),
                    "fmi2GetFMUstate returned OK and a null state"
                );
                seq.states.push(Held {
                    state,
                    owner: target.unwrap_or(0),
                });
            }
            s
        }
        Op::SetState => {
            let state = if seq.states.is_empty() || null {
                std::ptr::null_mut()
            } else {
                seq.states[rng.below(seq.states.len())].state
            };
            let s = call!(fmi2SetFMUstate(comp, state));
            env.restores += u64::from(s == OK);
            s
        }
        Op::FreeState => {
            if seq.states.is_empty() || null {
                let mut none: c::State = std::ptr::null_mut();
                let out: *mut c::State = if rng.chance(50) {
                    std::ptr::null_mut()
                } else {
                    &mut none
                };
                call!(fmi2FreeFMUstate(comp, out))
            } else {
                let k = rng.below(seq.states.len());
                let mut state = seq.states[k].state;
                let s = call!(fmi2FreeFMUstate(comp, &mut state));
                if s == OK {
                    assert!(
                        state.is_null(),
                        "fmi2FreeFMUstate returned OK and left the pointer set"
                    );
                    seq.states.swap_remove(k);
                }
                s
            }
        }
        Op::Serialize => {
            let state = if seq.states.is_empty() || null {
                std::ptr::null_mut()
            } else {
                seq.states[rng.below(seq.states.len())].state
            };
            let mut size = 0usize;
            let s = call!(fmi2SerializedFMUstateSize(
                comp,
                state,
                if null {
                    std::ptr::null_mut()
                } else {
                    &mut size
                }
            ));
            let slot = target.and_then(|i| seq.slots[i].as_mut());
            check(env, slot, before, s, "SerializedFMUstateSize");
            if s != OK || size > 1 << 30 {
                return;
            }
            // Sometimes a buffer that is too small.
            let short = rng.chance(15) && size > 0;
            let mut bytes = vec![0u8; if short { size - 1 } else { size }];
            let len = bytes.len();
            let before = target
                .and_then(|i| seq.slots[i].as_ref())
                .map_or(0, |s| s.log.entries.borrow().len());
            let s = call!(fmi2SerializeFMUstate(
                comp,
                state,
                bytes.as_mut_ptr().cast(),
                len
            ));
            if s == OK {
                assert!(
                    !short,
                    "fmi2SerializeFMUstate returned OK into a buffer one byte short"
                );
                seq.blobs.push(bytes);
            }
            let slot = target.and_then(|i| seq.slots[i].as_mut());
            check(env, slot, before, s, "SerializeFMUstate");
            env.calls += 2;
            return;
        }
        Op::Deserialize => {
            let mut bytes = if seq.blobs.is_empty() {
                (0..rng.below(64)).map(|_| rng.next() as u8).collect()
            } else {
                seq.blobs[rng.below(seq.blobs.len())].clone()
            };
            let corrupted = !bytes.is_empty() && rng.chance(40);
            if corrupted {
                match rng.below(3) {
                    0 => bytes.truncate(rng.below(bytes.len())),
                    1 => {
                        let k = rng.below(bytes.len());
                        bytes[k] ^= 1 << rng.below(8);
                    }
                    _ => bytes.extend((0..1 + rng.below(16)).map(|_| rng.next() as u8)),
                }
            }
            let mut state: c::State = std::ptr::null_mut();
            let out: *mut c::State = if null {
                std::ptr::null_mut()
            } else {
                &mut state
            };
            let s = call!(fmi2DeSerializeFMUstate(
                comp,
                c::ptr(&bytes, null && rng.chance(50)).cast(),
                bytes.len(),
                out
            ));
            if s == OK && !null {
                assert!(!corrupted, "a corrupted or truncated state was accepted");
                env.deserialized += 1;
                seq.states.push(Held {
                    state,
                    owner: target.unwrap_or(0),
                });
            }
            s
        }
        Op::Derivatives => {
            let vrs = env.vrs(rng, &env.reals.clone());
            let order = vec![1; vrs.len()];
            let mut values = vec![0.0; vrs.len()];
            let s1 = call!(fmi2GetDirectionalDerivative(
                comp,
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr(&values, null),
                c::ptr_mut(&mut values, null),
            ));
            let s2 = call!(fmi2SetRealInputDerivatives(
                comp,
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr(&order, null),
                c::ptr(&values, null)
            ));
            let s3 = call!(fmi2GetRealOutputDerivatives(
                comp,
                c::ptr(&vrs, null),
                vrs.len(),
                c::ptr(&order, null),
                c::ptr_mut(&mut values, null)
            ));
            // None is provided: each is refused.
            for s in [s1, s2, s3] {
                assert!(s >= ERROR, "an unprovided derivative function returned {s}");
            }
            env.calls += 2;
            s1.max(s2).max(s3)
        }
        Op::DoStep => {
            let slot = target.and_then(|i| seq.slots[i].as_ref());
            let (now, dt) = slot.map_or((0.0, 0.01), |s| (s.time, s.dt));
            let (t, h) = match rng.below(10) {
                0 => (
                    now,
                    rng.pick(&[
                        -0.01,
                        0.0,
                        -0.0,
                        f64::NAN,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        -1e300,
                    ]),
                ),
                1 => (
                    rng.pick(&[f64::NAN, f64::INFINITY, now + 1.0, now - 1.0, -1e300]),
                    0.01,
                ),
                // A huge step with the stop time at 0.3 s: refused (without a stop
                // time it would be a legal request to simulate for ages).
                2 => (now, if rng.chance(50) { 1e300 } else { f64::MAX }),
                _ => (now, dt * rng.pick(&[1.0, 1.0, 2.0, 5.0])),
            };
            // Huge steps only where a stop time refuses them.
            let h = if h > 1.0 && !slot.is_some_and(|s| s.stop.is_some_and(|t| t < 1.0)) {
                dt
            } else {
                h
            };
            let s = call!(fmi2DoStep(comp, t, h, rng.below(2) as i32));
            if s == OK {
                env.steps += 1;
                if let Some(slot) = target.and_then(|i| seq.slots[i].as_mut()) {
                    slot.time = t + h;
                }
            }
            s
        }
        Op::Cancel => call!(fmi2CancelStep(comp)),
        Op::Status => {
            let kind = rng.pick(&[0, 1, 2, 3, -1, 99]);
            let mut i = 0;
            let mut r = 0.0;
            let mut p: *const c_char = std::ptr::null();
            let n = null;
            let s = match rng.below(5) {
                0 => call!(fmi2GetStatus(
                    comp,
                    kind,
                    if n { std::ptr::null_mut() } else { &mut i }
                )),
                1 => call!(fmi2GetRealStatus(
                    comp,
                    kind,
                    if n { std::ptr::null_mut() } else { &mut r }
                )),
                2 => call!(fmi2GetIntegerStatus(
                    comp,
                    kind,
                    if n { std::ptr::null_mut() } else { &mut i }
                )),
                3 => call!(fmi2GetBooleanStatus(
                    comp,
                    kind,
                    if n { std::ptr::null_mut() } else { &mut i }
                )),
                _ => call!(fmi2GetStringStatus(
                    comp,
                    kind,
                    if n { std::ptr::null_mut() } else { &mut p }
                )),
            };
            if s == OK && kind == 2 && !n {
                assert!(r.is_finite(), "fmi2LastSuccessfulTime = {r}");
            }
            s
        }
        Op::Free => {
            if let Some(i) = target {
                free_slot(seq, i);
            } else {
                call!(fmi2FreeInstance(std::ptr::null_mut()));
            }
            env.calls += 1;
            return;
        }
        Op::Instantiate => {
            if seq.slots.iter().filter(|s| s.is_some()).count() < 3 {
                let k = seq.slots.len();
                let slot = env.instantiate(rng, &format!("fuzz{k}"));
                seq.slots.push(slot);
            }
            return;
        }
        Op::Start => {
            // The legal path to a stepping instance, sometimes with a mission.
            if let Some(i) = target {
                let mission = rng.chance(30);
                let slot = seq.slots[i].as_mut().expect("a live slot");
                if call!(fmi2SetupExperiment(slot.comp, 0, 0.0, 0.0, 1, 0.3)) == OK {
                    slot.stop = Some(0.3);
                }
                let dt = [env.dt_vr];
                let _ = call!(fmi2SetReal(slot.comp, dt.as_ptr(), 1, [0.01].as_ptr()));
                if mission {
                    let m = [env.mission_vr];
                    let _ = call!(fmi2SetString(
                        slot.comp,
                        m.as_ptr(),
                        1,
                        [c"lua/missions/square_los.lua".as_ptr()].as_ptr()
                    ));
                }
                let _ = call!(fmi2EnterInitializationMode(slot.comp));
                let exit = call!(fmi2ExitInitializationMode(slot.comp));
                env.missions += u64::from(mission && exit == OK);
                slot.time = 0.0;
                slot.dt = 0.01;
                env.calls += 4 + u64::from(mission);
                // The statuses depend on the history; their logging is checked below.
                let entries = slot.log.entries.borrow();
                for (s, m) in &entries[before..] {
                    assert!((OK..=FATAL).contains(s), "logged status {s}: {m}");
                }
            }
            return;
        }
    };
    env.calls += 1;
    let slot = target.and_then(|i| seq.slots[i].as_mut());
    check(env, slot, before, status, &what);
}

fn free_slot(seq: &mut Sequence, i: usize) {
    if let Some(slot) = seq.slots[i].take() {
        // The instance's own states go with it (FMI: a state belongs to its
        // instance); states it took from others stay.
        let mut k = 0;
        while k < seq.states.len() {
            if seq.states[k].owner == i {
                let mut s = seq.states[k].state;
                let _ = call!(fmi2FreeFMUstate(slot.comp, &mut s));
                seq.states.swap_remove(k);
            } else {
                k += 1;
            }
        }
        call!(fmi2FreeInstance(slot.comp));
        drop(slot.log); // after the instance: the logger may be called until then
    }
}

fn sequence(env: &mut Env, rng: &mut Rng) {
    let mut seq = Sequence {
        slots: Vec::new(),
        states: Vec::new(),
        blobs: Vec::new(),
    };
    for k in 0..1 + rng.below(2) {
        let slot = env.instantiate(rng, &format!("fuzz{k}"));
        seq.slots.push(slot);
    }
    let n = 10 + rng.below(50);
    for _ in 0..n {
        // Legal-looking progress more often than not.
        let op = if rng.chance(35) {
            rng.pick(&[
                Op::Start,
                Op::DoStep,
                Op::DoStep,
                Op::GetState,
                Op::SetState,
                Op::Serialize,
                Op::Deserialize,
                Op::SetReal,
            ])
        } else {
            rng.pick(&OPS)
        };
        run_op(env, &mut seq, rng, op);
    }
    // States not freed by their owner are freed through any live instance.
    let live = seq.slots.iter().position(Option::is_some);
    if let Some(l) = live {
        let comp = seq.slots[l]
            .as_ref()
            .map_or(std::ptr::null_mut(), |s| s.comp);
        for h in seq.states.drain(..) {
            let mut s = h.state;
            let _ = call!(fmi2FreeFMUstate(comp, &mut s));
        }
    }
    for i in 0..seq.slots.len() {
        free_slot(&mut seq, i);
    }
}

#[test]
fn random_fmi_call_sequences_never_crash_hang_or_refuse_silently() {
    let n: u64 = std::env::var("BIOFISH_FUZZ_SEQUENCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let seed: u64 = std::env::var("BIOFISH_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let progress = Arc::new(AtomicU64::new(0));
    let watched = Arc::clone(&progress);
    // No hang: a sequence that takes over a minute aborts the run (a hang detector,
    // not a speed assertion; a sequence takes milliseconds).
    std::thread::spawn(move || {
        let mut last = (u64::MAX, Instant::now());
        loop {
            std::thread::sleep(Duration::from_secs(1));
            let now = watched.load(Ordering::Relaxed);
            if now != last.0 {
                last = (now, Instant::now());
            } else if last.1.elapsed() > Duration::from_secs(60) {
                eprintln!(
                    "fmi_fuzz: sequence {now} (seed {seed}) has not returned in 60 s: a hang"
                );
                std::process::abort();
            }
        }
    });
    let mut env = Env::new();
    let started = Instant::now();
    for k in 0..n {
        let mut rng = Rng(seed.wrapping_mul(0x1000_0000_01b3) ^ k);
        sequence(&mut env, &mut rng);
        progress.store(k + 1, Ordering::Relaxed);
    }
    eprintln!(
        "fmi_fuzz: {n} sequences (seed {seed}), {} calls, {} refusals, each logged with its status, \
         in {:.1} s; {} instances, {} steps taken, {} states restored, {} deserialized, {} missions started",
        env.calls,
        env.refusals,
        started.elapsed().as_secs_f64(),
        env.instances,
        env.steps,
        env.restores,
        env.deserialized,
        env.missions,
    );
    assert!(env.refusals > n, "the fuzzer should provoke refusals");
    assert!(env.calls > 10 * n);
    // Not only refusals: the sequences reach live, stepping, restored instances.
    assert!(
        env.instances > n && env.steps > n / 10,
        "too few legal paths"
    );
    assert!(
        env.restores > 0 && env.deserialized > 0,
        "no state was restored"
    );
}
