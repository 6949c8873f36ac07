//! The FMI 2.0 Co-Simulation C API. Every `extern "C"` function, raw pointer
//! and `unsafe` block of the crate is in this module; the exported functions
//! are in [`export`], each wrapped by one panic boundary.

pub mod boundary;
pub mod export;
pub mod fmu_state;
pub mod instance;
pub mod log_categories;
pub mod logger;
pub mod state_machine;
pub mod types;
pub mod variables_access;

pub use export::*;
pub use instance::Instance;
pub use log_categories::{Category, LOG_CATEGORIES};
pub use types::*;
