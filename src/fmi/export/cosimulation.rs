//! Stepping, status inquiry, and the functions this FMU does not provide.
#![allow(non_snake_case)]

use crate::fmi::boundary::{ffi_boundary, out};
use crate::fmi::types::*;

/// Advances from `currentCommunicationPoint` (the FMU's time) by
/// `communicationStepSize`; fmi2Discard if the model fails (state kept).
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    ffi_boundary!("fmi2DoStep", c, |i| {
        let _ = noSetFMUStatePriorToCurrentPoint;
        i.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// Not provided: fmi2DoStep is synchronous (canRunAsynchronuously=false).
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    ffi_boundary!("fmi2CancelStep", c, |_| Err(
        "not provided: fmi2DoStep is synchronous".to_string()
    ))
}

/// Not provided (canInterpolateInputs=false).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    ffi_boundary!("fmi2SetRealInputDerivatives", c, |_| {
        let _ = (vr, nvr, order, value);
        Err("not provided: the FMU cannot interpolate inputs".to_string())
    })
}

/// Not provided (maxOutputDerivativeOrder=0).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    ffi_boundary!("fmi2GetRealOutputDerivatives", c, |_| {
        let _ = (vr, nvr, order, value);
        Err("not provided: maxOutputDerivativeOrder is 0".to_string())
    })
}

/// Not provided (providesDirectionalDerivative=false).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    ffi_boundary!("fmi2GetDirectionalDerivative", c, |_| {
        let _ = (
            vUnknown_ref,
            nUnknown,
            vKnown_ref,
            nKnown,
            dvKnown,
            dvUnknown,
        );
        Err("not provided: providesDirectionalDerivative is false".to_string())
    })
}

/// Only fmi2DoStepStatus: fmi2OK, or fmi2Discard after a failed step.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    ffi_boundary!("fmi2GetStatus", c, |i| {
        // SAFETY: an out-parameter, by the standard.
        let value = unsafe { out(value, "value")? };
        *value = i.status(s)?;
        Ok(fmi2Status::fmi2OK)
    })
}

/// Only fmi2LastSuccessfulTime (s).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    ffi_boundary!("fmi2GetRealStatus", c, |i| {
        // SAFETY: an out-parameter, by the standard.
        let value = unsafe { out(value, "value")? };
        *value = i.real_status(s)?;
        Ok(fmi2Status::fmi2OK)
    })
}

/// No Integer status is provided: always fmi2Error.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    ffi_boundary!("fmi2GetIntegerStatus", c, |i| {
        let _ = value;
        i.no_status(s)
    })
}

/// Only fmi2Terminated: true after a step failed and the model terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    ffi_boundary!("fmi2GetBooleanStatus", c, |i| {
        // SAFETY: an out-parameter, by the standard.
        let value = unsafe { out(value, "value")? };
        *value = if i.boolean_status(s)? {
            fmi2True
        } else {
            fmi2False
        };
        Ok(fmi2Status::fmi2OK)
    })
}

/// No String status is provided (nothing is ever pending): always fmi2Error.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    ffi_boundary!("fmi2GetStringStatus", c, |i| {
        let _ = value;
        i.no_status(s)
    })
}
