//! fmi2Get/Set of variable values.
#![allow(non_snake_case)]

use crate::fmi::boundary::{ffi_boundary, slice, slice_mut};
use crate::fmi::state_machine as sm;
use crate::fmi::types::*;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    ffi_boundary!("fmi2GetReal", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        i.get_real(vr, value)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    ffi_boundary!("fmi2GetInteger", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        i.get_integer(vr, value)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    ffi_boundary!("fmi2GetBoolean", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        i.get_boolean(vr, value)?;
        Ok(fmi2Status::fmi2OK)
    })
}

/// There are no String variables: succeeds only for nvr = 0.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    ffi_boundary!("fmi2GetString", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let vr = unsafe { slice(vr, nvr, "vr")? };
        unsafe { slice_mut(value, nvr, "value")? };
        i.check_strings(sm::GET_VALUES, vr)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    ffi_boundary!("fmi2SetReal", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        i.set_real(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    ffi_boundary!("fmi2SetInteger", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        i.set_integer(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    ffi_boundary!("fmi2SetBoolean", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        i.set_boolean(vr, value)
    })
}

/// There are no String variables: succeeds only for nvr = 0.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    ffi_boundary!("fmi2SetString", c, |i| {
        // SAFETY: arrays of nvr elements, by the standard.
        let vr = unsafe { slice(vr, nvr, "vr")? };
        unsafe { slice(value, nvr, "value")? };
        i.check_strings(sm::SET_VALUES, vr)
    })
}
