//! Getting, setting and serializing FMU states. An `fmi2FMUstate` is a
//! `Box<FmuState>` owned by the host until fmi2FreeFMUstate.
#![allow(non_snake_case)]

use crate::fmi::boundary::{ffi_boundary, out, slice, slice_mut};
use crate::fmi::fmu_state::{self, FmuState};
use crate::fmi::state_machine as sm;
use crate::fmi::types::*;

/// The state behind an `fmi2FMUstate`.
///
/// # Safety
/// `state` must be NULL or from fmi2GetFMUstate/fmi2DeSerializeFMUstate and
/// not freed.
unsafe fn fmu_state<'a>(state: fmi2FMUstate) -> Result<&'a mut FmuState, String> {
    out(state.cast::<FmuState>(), "FMUstate")
}

/// Stores `new` in `*slot`: into the state already there, or a new box.
///
/// # Safety
/// `*slot` as for [`fmu_state`].
unsafe fn store(slot: &mut fmi2FMUstate, new: FmuState) -> Result<(), String> {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(new)).cast();
    } else {
        *fmu_state(*slot)? = new;
    }
    Ok(())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    ffi_boundary!("fmi2GetFMUstate", c, |i| {
        // SAFETY: the host's slot for the state, by the standard.
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        let state = i.fmu_state()?;
        unsafe { store(slot, state)? };
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    ffi_boundary!("fmi2SetFMUstate", c, |i| {
        // SAFETY: a state of this FMU, by the standard.
        let state = unsafe { fmu_state(FMUstate)? };
        i.restore(state)?;
        Ok(fmi2Status::fmi2OK)
    })
}

/// Frees `*FMUstate` and sets it to NULL; a NULL `*FMUstate` is ignored.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    ffi_boundary!("fmi2FreeFMUstate", c, |i| {
        i.require(sm::ANY)?;
        // SAFETY: the host's slot holding a state of this FMU or NULL.
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        if !slot.is_null() {
            // SAFETY: from Box::into_raw in `store`, freed once.
            drop(unsafe { Box::from_raw(slot.cast::<FmuState>()) });
            *slot = std::ptr::null_mut();
        }
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    ffi_boundary!("fmi2SerializedFMUstateSize", c, |i| {
        i.require(sm::ANY)?;
        // SAFETY: a state of this FMU and an out-parameter, by the standard.
        let (state, size) = unsafe { (fmu_state(FMUstate)?, out(size, "size")?) };
        *size = fmu_state::serialize(state)?.len();
        Ok(fmi2Status::fmi2OK)
    })
}

/// Writes the serialized state; `size` must be fmi2SerializedFMUstateSize's.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    ffi_boundary!("fmi2SerializeFMUstate", c, |i| {
        i.require(sm::ANY)?;
        // SAFETY: a state of this FMU and a buffer of `size` bytes.
        let (state, buffer) = unsafe {
            (
                fmu_state(FMUstate)?,
                slice_mut(serializedState.cast::<u8>(), size, "serializedState")?,
            )
        };
        let bytes = fmu_state::serialize(state)?;
        if bytes.len() != size {
            return Err(format!(
                "size is {size} bytes; the serialized state has {} bytes (see fmi2SerializedFMUstateSize)",
                bytes.len()
            ));
        }
        buffer.copy_from_slice(&bytes);
        Ok(fmi2Status::fmi2OK)
    })
}

/// Reads a serialized state into `*FMUstate` (a new one if NULL).
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    ffi_boundary!("fmi2DeSerializeFMUstate", c, |i| {
        i.require(sm::ANY)?;
        // SAFETY: `size` bytes and the host's slot, by the standard.
        let (bytes, slot) = unsafe {
            (
                slice(serializedState.cast::<u8>(), size, "serializedState")?,
                out(FMUstate, "FMUstate")?,
            )
        };
        let state = fmu_state::deserialize(bytes)?;
        unsafe { store(slot, state)? };
        Ok(fmi2Status::fmi2OK)
    })
}
