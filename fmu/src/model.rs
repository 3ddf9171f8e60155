//! The part of an instance that an FMU state captures: the call-sequence state,
//! parameters, inputs, times and the whole [`Simulation`] (the wake included).
//!
//! ## Reference
//! FMI 2.0 standard, section 2.1.8 (`fmi2GetFMUstate`, `fmi2SerializeFMUstate`:
//! a state restores the instance completely, and its serialization is a byte
//! vector that a fresh instance of the same FMU can read).

use biofish::coupling::Simulation;
use biofish::scripting::PilotState;
use serde::{Deserialize, Serialize};

use crate::error::FmuError;
use crate::parameters::Parameters;
use crate::state::State;

/// Everything that determines how an instance continues.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Model {
    pub state: State,
    pub params: Parameters,
    /// Joint-angle inputs as last accepted, rad.
    pub inputs: [f64; 6],
    /// The inputs changed since they were last handed to the simulation.
    pub command_pending: bool,
    /// Ambient-current inputs (inertial x, y) as last accepted, m/s.
    #[serde(default)]
    pub current: [f64; 2],
    /// FMU time of simulation time 0, s (`fmi2SetupExperiment`'s startTime).
    pub start_time: f64,
    /// `fmi2SetupExperiment`'s stopTime, when defined: no step goes beyond it.
    pub stop_time: Option<f64>,
    /// Current communication point, s.
    pub time: f64,
    /// The time reached by the last successful internal step, s.
    pub last_successful_time: f64,
    /// Set when a step diverged: the slave asks the master to stop.
    pub terminate_requested: bool,
    /// BioFishPilot.fmu's inputs, setpoints and spine commands (`None` in BioFish.fmu).
    #[serde(default)]
    pub guide: Option<crate::pilot::Guide>,
    /// The simulation (`None` until it is first needed, and after a reset).
    #[serde(skip)]
    pub sim: Option<Simulation>,
}

impl Default for Model {
    fn default() -> Self {
        Self {
            state: State::Instantiated,
            params: Parameters::default(),
            inputs: [0.0; 6],
            command_pending: true,
            current: [0.0; 2],
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            terminate_requested: false,
            guide: None,
            sim: None,
        }
    }
}

/// Leading bytes of a serialized FMU state.
pub const MAGIC: &[u8; 4] = b"BFMU";
/// Version of the serialized FMU-state layout; bump it when [`Model`] changes.
pub const FMU_STATE_VERSION: u32 = 3;

/// FNV-1a, 64 bits: the checksum that ends a serialized state, so that a
/// corrupted byte anywhere is refused rather than read as another value.
fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Reads a `u64` length and that many bytes.
fn block<'a>(rest: &'a [u8], what: &str) -> Result<(&'a [u8], &'a [u8]), FmuError> {
    let (len, rest) = rest
        .split_first_chunk::<8>()
        .ok_or_else(|| FmuError::FmuState(format!("truncated {what}")))?;
    let len = usize::try_from(u64::from_le_bytes(*len))
        .ok()
        .filter(|&n| n <= rest.len())
        .ok_or_else(|| FmuError::FmuState(format!("truncated {what}")))?;
    Ok(rest.split_at(len))
}

impl Model {
    /// Versioned, pointer-free bytes: `MAGIC | version u32 | fields length u64 |
    /// fields (JSON) | mission length u64 | mission (JSON of the pilot's
    /// state, empty without a mission) | 0 or 1 | Simulation::save_state |
    /// FNV-1a-64 checksum of everything before it`.
    pub fn serialize(&self, pilot: Option<&PilotState>) -> Result<Vec<u8>, FmuError> {
        let fields = serde_json::to_vec(self).map_err(|e| FmuError::FmuState(e.to_string()))?;
        let mission = match pilot {
            Some(p) => serde_json::to_vec(p).map_err(|e| FmuError::FmuState(e.to_string()))?,
            None => Vec::new(),
        };
        let mut bytes = Vec::with_capacity(fields.len() + mission.len() + 64);
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&FMU_STATE_VERSION.to_le_bytes());
        for part in [&fields, &mission] {
            bytes.extend_from_slice(&(part.len() as u64).to_le_bytes());
            bytes.extend_from_slice(part);
        }
        match &self.sim {
            Some(sim) => {
                bytes.push(1);
                bytes.extend_from_slice(&sim.save_state());
            }
            None => bytes.push(0),
        }
        let sum = checksum(&bytes);
        bytes.extend_from_slice(&sum.to_le_bytes());
        Ok(bytes)
    }

    /// Reads bytes written by [`serialize`](Self::serialize).
    pub fn deserialize(bytes: &[u8]) -> Result<(Model, Option<PilotState>), FmuError> {
        let rest = bytes.strip_prefix(MAGIC).ok_or_else(|| {
            FmuError::FmuState("not a BioFish FMU state (bad magic bytes)".into())
        })?;
        let (version, rest) = rest
            .split_first_chunk::<4>()
            .ok_or_else(|| FmuError::FmuState("truncated header".into()))?;
        let version = u32::from_le_bytes(*version);
        if version != FMU_STATE_VERSION {
            return Err(FmuError::FmuState(format!(
                "format version {version}, this FMU reads {FMU_STATE_VERSION}"
            )));
        }
        let (rest, sum) = rest
            .split_last_chunk::<8>()
            .ok_or_else(|| FmuError::FmuState("truncated state".into()))?;
        if checksum(&bytes[..bytes.len() - 8]) != u64::from_le_bytes(*sum) {
            return Err(FmuError::FmuState(
                "checksum mismatch: the state is truncated or corrupted".into(),
            ));
        }
        let (fields, rest) = block(rest, "fields")?;
        let (mission, rest) = block(rest, "mission state")?;
        let mut model: Model =
            serde_json::from_slice(fields).map_err(|e| FmuError::FmuState(e.to_string()))?;
        let pilot = if mission.is_empty() {
            None
        } else {
            Some(
                serde_json::from_slice(mission)
                    .map_err(|e| FmuError::FmuState(format!("mission state: {e}")))?,
            )
        };
        model.sim = match rest.split_first() {
            Some((0, [])) => None,
            Some((1, sim)) => {
                Some(Simulation::load_state(sim).map_err(|e| FmuError::FmuState(e.to_string()))?)
            }
            _ => return Err(FmuError::FmuState("bad simulation marker".into())),
        };
        Ok((model, pilot))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use biofish::coupling::{SimConfig, SpineCommand};

    fn stepped() -> Model {
        let mut sim = Simulation::new(SimConfig::default()).unwrap();
        sim.command(SpineCommand::JointAngles { angles: [0.2; 6] })
            .unwrap();
        for _ in 0..7 {
            sim.step().unwrap();
        }
        Model {
            state: State::StepComplete,
            inputs: [0.2; 6],
            command_pending: false,
            time: 0.0175,
            last_successful_time: 0.0175,
            sim: Some(sim),
            ..Model::default()
        }
    }

    #[test]
    fn serialized_state_round_trips_and_continues_identically() {
        let mut a = stepped();
        let (mut b, pilot) = Model::deserialize(&a.serialize(None).unwrap()).unwrap();
        assert!(pilot.is_none());
        assert_eq!(b.state, State::StepComplete);
        assert_eq!(b.inputs, a.inputs);
        let (sa, sb) = (a.sim.as_mut().unwrap(), b.sim.as_mut().unwrap());
        sa.step().unwrap();
        sb.step().unwrap();
        assert_eq!(sa.outputs(), sb.outputs());
    }

    #[test]
    fn corrupt_states_are_errors() {
        let bytes = stepped().serialize(None).unwrap();
        assert!(Model::deserialize(&bytes[..3])
            .unwrap_err()
            .to_string()
            .contains("magic"));
        assert!(Model::deserialize(&bytes[..10]).is_err());
        assert!(Model::deserialize(&bytes[..bytes.len() - 5]).is_err());
        let mut wrong = bytes.clone();
        wrong[4] = 99;
        assert!(Model::deserialize(&wrong)
            .unwrap_err()
            .to_string()
            .contains("version 99"));
        assert!(Model::deserialize(&[]).is_err());
    }

    /// Deterministic xorshift for the seeded fuzzer.
    fn next(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    #[test]
    fn every_truncated_or_corrupted_state_is_refused() {
        let (_, mut pilot) = biofish::scripting::Pilot::load_default().unwrap();
        let mut model = stepped();
        pilot.update(model.sim.as_ref().unwrap().outputs());
        let bytes = model.serialize(Some(&pilot.save())).unwrap();
        let (back, saved) = Model::deserialize(&bytes).unwrap();
        assert_eq!(saved.unwrap().calls(), 1);
        assert_eq!(back.inputs, model.inputs);
        model.sim = None;
        let short = model.serialize(None).unwrap();
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut refused = 0;
        for case in 0..3000 {
            let source = if case % 2 == 0 { &bytes } else { &short };
            let mut b = source.clone();
            match next(&mut seed) % 4 {
                // Truncated anywhere.
                0 => b.truncate((next(&mut seed) % b.len() as u64) as usize),
                // One byte changed.
                1 => {
                    let i = (next(&mut seed) % b.len() as u64) as usize;
                    b[i] ^= 1 + (next(&mut seed) % 255) as u8;
                }
                // A burst of random bytes.
                2 => {
                    let i = (next(&mut seed) % b.len() as u64) as usize;
                    for k in i..(i + 16).min(b.len()) {
                        b[k] = next(&mut seed) as u8;
                    }
                }
                // Bytes appended.
                _ => b.extend((0..1 + next(&mut seed) % 32).map(|_| next(&mut seed) as u8)),
            }
            if b != *source {
                assert!(Model::deserialize(&b).is_err(), "case {case} accepted");
                refused += 1;
            }
        }
        assert!(refused > 2900, "{refused}");
    }
}
