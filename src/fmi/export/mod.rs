//! The 34 exported functions of FMI 2.0 Co-Simulation, by group.
//!
//! # Safety
//! Every function is `unsafe`: its pointer arguments must be as the FMI 2.0
//! standard requires (a component from fmi2Instantiate not yet freed, arrays
//! of the given lengths, NUL-terminated strings). NULL pointers, bad values
//! and calls in the wrong state are checked and rejected with fmi2Error.
#![allow(clippy::missing_safety_doc)]

mod cosimulation;
mod fmu_state;
mod lifecycle;
mod values;

pub use cosimulation::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use values::*;
