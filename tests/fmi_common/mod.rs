//! A Rust host for the exported FMI functions: a recording logger and an
//! instance wrapper that addresses variables by name.
#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use activearm::fmi::*;
use activearm::variables;

/// Default experiment (s).
pub const START: f64 = 0.0;
pub const STOP: f64 = 1.5;
pub const STEP: f64 = 1e-3;

/// One message received by the logger.
#[derive(Debug, Clone)]
pub struct Entry {
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// Messages received, shared with the logger through componentEnvironment.
#[derive(Default)]
pub struct Log(Mutex<Vec<Entry>>);

impl Log {
    pub fn entries(&self) -> Vec<Entry> {
        self.0.lock().unwrap().clone()
    }

    /// Whether some message of `status` contains every one of `parts`.
    pub fn has(&self, status: fmi2Status, parts: &[&str]) -> bool {
        self.entries()
            .iter()
            .any(|e| e.status == status && parts.iter().all(|p| e.message.contains(p)))
    }

    pub fn clear(&self) {
        self.0.lock().unwrap().clear();
    }
}

/// The test logger. Rust cannot define a C-variadic function on stable, so
/// this one names the format and its single "%s" argument as parameters 5
/// and 6; on x86-64 System V (and AArch64 Linux) a caller of a variadic
/// pointer passes the first variadic argument exactly like a sixth normal one.
unsafe extern "C" fn record(
    environment: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    argument: *const c_char,
) {
    let log = &*(environment as *const Log);
    assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
    log.0.lock().unwrap().push(Entry {
        status,
        category: CStr::from_ptr(category).to_string_lossy().into_owned(),
        message: CStr::from_ptr(argument).to_string_lossy().into_owned(),
    });
}

type NonVariadic = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// The callbacks with the recording logger (test-only transmute, see `record`).
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // SAFETY: same ABI for the arguments the FMU passes; see `record`.
    let logger = unsafe { std::mem::transmute::<NonVariadic, fmi2LoggerFunction>(record) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

pub fn guid() -> CString {
    CString::new(activearm::GUID).unwrap()
}

/// fmi2Instantiate with the given GUID and type.
pub fn instantiate_with(log: &Log, guid: &CStr, fmu_type: fmi2Type) -> fmi2Component {
    let functions = callbacks(log);
    unsafe {
        fmi2Instantiate(
            c"arm".as_ptr(),
            fmu_type,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            fmi2False,
            fmi2False,
        )
    }
}

pub fn vr(name: &str) -> fmi2ValueReference {
    variables::by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// An instance with its log, freed on drop.
pub struct Fmu {
    pub log: Box<Log>,
    pub c: fmi2Component,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

impl Fmu {
    /// Instantiated, nothing else.
    pub fn new() -> Fmu {
        let log = Box::<Log>::default();
        let c = instantiate_with(&log, &guid(), fmi2Type::fmi2CoSimulation);
        assert!(!c.is_null(), "instantiation failed: {:?}", log.entries());
        Fmu { log, c }
    }

    /// Set up (start 0, stop 1.5 s) and initialized: in step complete.
    pub fn initialized() -> Fmu {
        let fmu = Fmu::new();
        fmu.initialize();
        fmu
    }

    pub fn initialize(&self) {
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(self.c, fmi2False, 0.0, START, fmi2True, STOP),
                fmi2Status::fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2Status::fmi2OK);
            assert_eq!(
                fmi2ExitInitializationMode(self.c),
                fmi2Status::fmi2OK,
                "{:?}",
                self.log.entries()
            );
        }
    }

    /// Set up (start 0, no stop time) and initialized, for configurations
    /// beyond the tuned ones (extreme parameters): fmi2ExitInitializationMode
    /// may warn that the closed loop at the start posture is unstable,
    /// neutral within the analysis's resolution or decays only slowly (or
    /// would grow under a fore-aft vehicle load, or holding other elbow
    /// angles) or that the hold has no reserve, and must not fail or warn
    /// for anything else.
    /// Returns its status.
    pub fn initialize_allowing_instability(&self) -> fmi2Status {
        let status = unsafe {
            assert_eq!(
                fmi2SetupExperiment(self.c, fmi2False, 0.0, START, fmi2False, 0.0),
                fmi2Status::fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2Status::fmi2OK);
            fmi2ExitInitializationMode(self.c)
        };
        match status {
            fmi2Status::fmi2OK => {}
            fmi2Status::fmi2Warning => assert!(
                self.log.has(
                    fmi2Status::fmi2Warning,
                    &["fmi2ExitInitializationMode", "unstable"]
                ) || self.log.has(
                    fmi2Status::fmi2Warning,
                    &["fmi2ExitInitializationMode", "no reserve"]
                ) || self.log.has(
                    fmi2Status::fmi2Warning,
                    &["fmi2ExitInitializationMode", "decays only"]
                ) || self.log.has(
                    fmi2Status::fmi2Warning,
                    &["fmi2ExitInitializationMode", "fore-aft vehicle load"]
                ) || self.log.has(
                    fmi2Status::fmi2Warning,
                    &[
                        "fmi2ExitInitializationMode",
                        "neutral within the analysis's resolution"
                    ]
                ) || self.log.has(
                    fmi2Status::fmi2Warning,
                    &["fmi2ExitInitializationMode", "will oscillate"]
                ),
                "a warning other than the stability analysis': {:?}",
                self.log.entries()
            ),
            other => panic!(
                "fmi2ExitInitializationMode: {other:?}: {:?}",
                self.log.entries()
            ),
        }
        status
    }

    pub fn set_real(&self, name: &str, value: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr(name), 1, &value) }
    }

    pub fn set_boolean(&self, name: &str, value: bool) -> fmi2Status {
        let value = if value { fmi2True } else { fmi2False };
        unsafe { fmi2SetBoolean(self.c, &vr(name), 1, &value) }
    }

    pub fn set_integer(&self, name: &str, value: i32) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr(name), 1, &value) }
    }

    pub fn get_real(&self, name: &str) -> f64 {
        let mut value = f64::NAN;
        let status = unsafe { fmi2GetReal(self.c, &vr(name), 1, &mut value) };
        assert_eq!(
            status,
            fmi2Status::fmi2OK,
            "get {name}: {:?}",
            self.log.entries()
        );
        value
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    /// `n` steps of STEP from `t0`, returning elbow.angle after each.
    pub fn run(&self, t0: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| {
                let status = self.do_step(t0 + k as f64 * STEP, STEP);
                assert_eq!(status, fmi2Status::fmi2OK, "{:?}", self.log.entries());
                self.get_real("elbow.angle")
            })
            .collect()
    }

    /// Whether an error message names every one of `parts`.
    pub fn error_logged(&self, parts: &[&str]) -> bool {
        self.log.has(fmi2Status::fmi2Error, parts)
    }
}

/// Bit patterns, for exact comparisons.
pub fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// An elbow velocity (rad/s) to put into a restored state so that its next
/// step overflows while its outputs are still finite (its square, in the
/// elbow reaction's centripetal force, stays below the largest double): a
/// state that restores and then fails its step.
pub const EXPLODING_ELBOW_VELOCITY: f64 = 1.2e154;
