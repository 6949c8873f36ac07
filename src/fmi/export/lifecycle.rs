//! Version inquiry, logging, creation, initialization, termination, reset.
#![allow(non_snake_case)]

use std::ptr;

use crate::fmi::boundary::{self, ffi_boundary};
use crate::fmi::instance::{Experiment, Instance};
use crate::fmi::logger::Logger;
use crate::fmi::types::*;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const std::ffi::c_char {
    ffi_boundary!("fmi2GetTypesPlatform", |_: &str| {}, ptr::null(), {
        c"default".as_ptr()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const std::ffi::c_char {
    ffi_boundary!("fmi2GetVersion", |_: &str| {}, ptr::null(), {
        c"2.0".as_ptr()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    ffi_boundary!("fmi2SetDebugLogging", c, |i| {
        // SAFETY: an array of nCategories C strings, by the standard.
        let names = unsafe { boundary::slice(categories, nCategories, "categories")? }
            .iter()
            .map(|&name| unsafe { boundary::string(name, "categories[i]") })
            .collect::<Result<Vec<_>, _>>()?;
        i.require(crate::fmi::state_machine::ANY)?;
        i.logger_mut()
            .set_debug_logging(loggingOn != fmi2False, &names)?;
        Ok(fmi2Status::fmi2OK)
    })
}

/// The host's logger from the callbacks; None without callbacks.
///
/// # Safety
/// `functions` and `instance_name` as passed to `fmi2Instantiate`.
unsafe fn host_logger(
    functions: *const fmi2CallbackFunctions,
    instance_name: fmi2String,
    logging_on: bool,
) -> Option<Logger> {
    let functions = boundary::slice(functions, 1, "functions").ok()?.first()?;
    let name = boundary::string(instance_name, "instanceName").unwrap_or("");
    Some(Logger::new(
        functions.logger,
        functions.componentEnvironment,
        name,
        logging_on,
    ))
}

/// Checks the arguments of `fmi2Instantiate`.
///
/// # Safety
/// The strings as passed to `fmi2Instantiate`.
unsafe fn check_instantiation(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
) -> Result<(), String> {
    if boundary::string(instance_name, "instanceName")?.is_empty() {
        return Err("instanceName is empty".to_string());
    }
    if fmu_type != fmi2Type::fmi2CoSimulation {
        return Err(format!(
            "fmuType {} is not supported: this FMU is fmi2CoSimulation only",
            fmu_type.0
        ));
    }
    let guid = boundary::string(guid, "fmuGUID")?;
    if guid != crate::GUID {
        return Err(format!(
            "fmuGUID {guid} does not match this FMU's {}",
            crate::GUID
        ));
    }
    Ok(())
}

/// Creates an instance; NULL (after logging, if possible) on failure.
/// Memory callbacks, `stepFinished` and `fmuResourceLocation` are not used.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    ffi_boundary!(
        "fmi2Instantiate",
        |message: &str| {
            // SAFETY: the arguments of this call.
            if let Some(logger) = unsafe { host_logger(functions, instanceName, false) } {
                logger.log(
                    fmi2Status::fmi2Fatal,
                    crate::fmi::Category::StatusError,
                    message,
                );
            }
        },
        ptr::null_mut(),
        {
            let _ = (fmuResourceLocation, visible);
            // SAFETY: the arguments of this call, valid by the standard.
            let Some(logger) =
                (unsafe { host_logger(functions, instanceName, loggingOn != fmi2False) })
            else {
                return ptr::null_mut();
            };
            // SAFETY: as above.
            match unsafe { check_instantiation(instanceName, fmuType, fmuGUID) } {
                Ok(()) => {
                    let instance = Instance::new(logger);
                    instance
                        .logger()
                        .call(|| "fmi2Instantiate -> fmi2OK".to_string());
                    Box::into_raw(Box::new(instance)).cast()
                }
                Err(message) => {
                    logger.error(&format!("fmi2Instantiate: {message}"));
                    ptr::null_mut()
                }
            }
        }
    )
}

/// Frees an instance; NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    ffi_boundary!("fmi2FreeInstance", |_: &str| {}, (), {
        if let Some(instance) = unsafe { boundary::instance(c) } {
            instance.logger().call(|| "fmi2FreeInstance".to_string());
            // SAFETY: `c` came from `Box::into_raw` in fmi2Instantiate and
            // the host frees it once.
            drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    ffi_boundary!("fmi2SetupExperiment", c, |i| {
        i.setup_experiment(Experiment {
            start_time: startTime,
            stop_time: (stopTimeDefined != fmi2False).then_some(stopTime),
            tolerance: (toleranceDefined != fmi2False).then_some(tolerance),
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    ffi_boundary!("fmi2EnterInitializationMode", c, |i| i
        .enter_initialization_mode())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    ffi_boundary!("fmi2ExitInitializationMode", c, |i| i
        .exit_initialization_mode())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    ffi_boundary!("fmi2Terminate", c, |i| i.terminate())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    ffi_boundary!("fmi2Reset", c, |i| i.reset())
}
