//! The saved state of a [`Simulation`]: versioned, pointer-free bytes
//! (serde_json with exact float round trip behind a 4-byte little-endian
//! version header) holding everything, the vehicle, the flow and the whole
//! wake included. Buffers and the flow about the current state are not saved:
//! they are rebuilt, deterministically, on restore.

use super::{CouplingError, Simulation};

/// Version of the serialized state layout; bump it whenever `Simulation`'s
/// serialized form changes.
pub const STATE_FORMAT_VERSION: u32 = 5;

/// The whole state of `sim` as versioned bytes.
pub(super) fn save(sim: &Simulation) -> Vec<u8> {
    let body = serde_json::to_vec(sim).expect("a Simulation always serializes");
    let mut bytes = STATE_FORMAT_VERSION.to_le_bytes().to_vec();
    bytes.extend(body);
    bytes
}

/// The simulation in `bytes` written by [`save`], its configuration validated
/// (buffers not yet built).
pub(super) fn load(bytes: &[u8]) -> Result<Simulation, CouplingError> {
    let (version, body) = bytes
        .split_first_chunk::<4>()
        .ok_or_else(|| CouplingError::State("shorter than its 4-byte header".into()))?;
    let version = u32::from_le_bytes(*version);
    if version != STATE_FORMAT_VERSION {
        return Err(CouplingError::State(format!(
            "format version {version}, expected {STATE_FORMAT_VERSION}"
        )));
    }
    let sim: Simulation =
        serde_json::from_slice(body).map_err(|e| CouplingError::State(e.to_string()))?;
    sim.config().validate()?;
    Ok(sim)
}
