//! FMU states: deep copies of an instance, and their serialized form.
//!
//! Format (little-endian): magic `b"ACTVARM\0"`, u32 format version, u32
//! GUID length and the GUID bytes, u64 payload length, the payload (bincode
//! 1.3, fixint) of [`FmuState`], and a CRC-32 of everything before it.

use bincode::Options;
use serde::{Deserialize, Serialize};

use super::instance::{Experiment, Instance};
use super::state_machine::{self as sm, MachineState};
use crate::model::arm::ArmSnapshot;
use crate::model::{Arm, Inputs, Parameters};

const MAGIC: &[u8; 8] = b"ACTVARM\0";
/// Version of the serialized format; raise it when [`FmuState`] changes.
pub const FORMAT_VERSION: u32 = 6;
const CRC_LEN: usize = 4;

/// Everything an instance needs to continue exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FmuState {
    pub machine: MachineState,
    pub experiment: Experiment,
    pub parameters: Parameters,
    pub inputs: Inputs,
    pub arm: Option<ArmSnapshot>,
}

impl Instance {
    /// `fmi2GetFMUstate`.
    pub fn fmu_state(&self) -> Result<FmuState, String> {
        self.require(sm::GET_FMU_STATE)?;
        Ok(FmuState {
            machine: self.machine,
            experiment: self.experiment,
            parameters: self.parameters.clone(),
            inputs: self.inputs,
            arm: self.arm.as_ref().map(Arm::snapshot),
        })
    }

    /// `fmi2SetFMUstate`.
    pub fn restore(&mut self, state: &FmuState) -> Result<(), String> {
        self.require(sm::ANY)?;
        let arm = state.model()?;
        self.machine = state.machine;
        self.experiment = state.experiment;
        self.parameters = state.parameters.clone();
        self.inputs = state.inputs;
        self.arm = arm;
        Ok(())
    }
}

impl FmuState {
    /// Checks the state as a fresh set-up would; the model it holds.
    pub fn model(&self) -> Result<Option<Arm>, String> {
        if !sm::RESTORABLE.contains(&self.machine) {
            return Err(format!(
                "an FMU state in state {} cannot be restored",
                self.machine.name()
            ));
        }
        self.experiment.validate()?;
        self.parameters.validate().map_err(|e| e.to_string())?;
        self.inputs.validate().map_err(|e| e.to_string())?;
        match (&self.arm, self.machine) {
            (None, MachineState::Instantiated) => Ok(None),
            (Some(snapshot), machine)
                if machine != MachineState::Instantiated
                    && snapshot.parameters == self.parameters
                    && snapshot.inputs == self.inputs
                    && snapshot.start_time == self.experiment.start_time =>
            {
                check_times(snapshot, self.experiment.stop_time)?;
                let arm = Arm::from_snapshot(snapshot.clone()).map_err(|e| e.to_string())?;
                Ok(Some(arm))
            }
            _ => Err("the FMU state is inconsistent".to_string()),
        }
    }
}

/// The snapshot's times are those of a run: start <= anchor <= time, the
/// anchor (the last grid point) less than one solver step behind, within
/// the stop time and the range the time grid resolves. A blob with time
/// 1e132 s and the anchor at 0.005 s made fmi2DoStep loop for ever (found by
/// fuzzing).
fn check_times(snapshot: &ArmSnapshot, stop_time: Option<f64>) -> Result<(), String> {
    let step = snapshot.parameters.solver_step_size;
    let (start, anchor, time) = (snapshot.start_time, snapshot.anchor_time, snapshot.time);
    let tolerance = 1.0e-6 * step;
    if !(start <= anchor + tolerance && anchor <= time && time - anchor <= step + tolerance) {
        return Err(format!(
            "the FMU state's times are inconsistent (start {start} s, grid anchor {anchor} s, \
             time {time} s, solver step {step} s)"
        ));
    }
    if let Some(stop) = stop_time {
        if time > stop + 1.0e-9 * stop.abs().max(1.0) {
            return Err(format!(
                "the FMU state's time {time} s is past stopTime {stop} s"
            ));
        }
    }
    super::instance::check_time_range("the FMU state's time", time, step)
}

fn payload_options() -> impl Options {
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .with_little_endian()
}

/// The serialized form of `state`.
pub fn serialize(state: &FmuState) -> Result<Vec<u8>, String> {
    let payload = payload_options()
        .serialize(state)
        .map_err(|e| format!("the FMU state cannot be serialized: {e}"))?;
    let guid = crate::GUID.as_bytes();
    let mut bytes = Vec::with_capacity(MAGIC.len() + 16 + guid.len() + payload.len() + CRC_LEN);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    bytes.extend_from_slice(guid);
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&payload);
    let crc = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&crc.to_le_bytes());
    Ok(bytes)
}

/// Splits `n` bytes off the front of `bytes`.
fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!(
            "the serialized FMU state is truncated in the {what}"
        ));
    }
    let (head, tail) = bytes.split_at(n);
    *bytes = tail;
    Ok(head)
}

fn take_array<const N: usize>(bytes: &mut &[u8], what: &str) -> Result<[u8; N], String> {
    let mut array = [0; N];
    array.copy_from_slice(take(bytes, N, what)?);
    Ok(array)
}

/// Reads a serialized FMU state, rejecting anything not written by
/// [`serialize`] of this model and format version.
pub fn deserialize(bytes: &[u8]) -> Result<FmuState, String> {
    if bytes.is_empty() {
        return Err("the serialized FMU state is empty".to_string());
    }
    let mut rest = bytes;
    if take(&mut rest, MAGIC.len(), "magic bytes")? != MAGIC {
        return Err("the data is not a serialized ActiveArm FMU state (wrong magic bytes)".into());
    }
    let version = u32::from_le_bytes(take_array(&mut rest, "format version")?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "the serialized FMU state has format version {version}; this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = u32::from_le_bytes(take_array(&mut rest, "GUID length")?) as usize;
    let guid = take(&mut rest, guid_len, "GUID")?;
    if guid != crate::GUID.as_bytes() {
        return Err(format!(
            "the serialized FMU state belongs to another model (GUID {}; this FMU is {})",
            String::from_utf8_lossy(guid),
            crate::GUID
        ));
    }
    let payload_len = u64::from_le_bytes(take_array(&mut rest, "payload length")?);
    let expected = rest.len().checked_sub(CRC_LEN);
    if expected.map(|n| n as u64) != Some(payload_len) {
        return Err(format!(
            "the serialized FMU state has the wrong length: payload {payload_len} bytes, {} bytes given in all",
            bytes.len()
        ));
    }
    let (payload, crc) = rest.split_at(rest.len() - CRC_LEN);
    let covered = &bytes[..bytes.len() - CRC_LEN];
    let crc = u32::from_le_bytes(crc.try_into().map_err(|_| "CRC missing")?);
    if crc32fast::hash(covered) != crc {
        return Err("the serialized FMU state is corrupt (CRC mismatch)".to_string());
    }
    let state: FmuState = payload_options()
        .with_limit(payload.len() as u64)
        .deserialize(payload)
        .map_err(|e| format!("the serialized FMU state cannot be decoded: {e}"))?;
    state
        .model()
        .map_err(|e| format!("the serialized FMU state is invalid: {e}"))?;
    Ok(state)
}
