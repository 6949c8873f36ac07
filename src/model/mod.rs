//! The forearm model: segments, joints, muscles, controller, integrator.
//!
//! Frames and signs (kept by the FMU interface):
//! - World frame fixed to the upper arm's shoulder/torso: x forward, y left,
//!   z up; gravity −9.81 m/s² along z. The model is a right arm; a left
//!   arm (`arm.side`) is its mirror image in the x–z plane ([`side`]).
//! - `shoulder.flexion` rotates the upper arm about −y (0: hanging vertically),
//!   about the shoulder joint centre; it is an input that may move
//!   ([`upper_arm`]).
//! - Elbow flexion angle: 0 = full extension (forearm pointing down at the
//!   default posture), positive = flexion (hand forward and up).
//! - Pronation angle about the forearm long axis: 0 = neutral (thumb up at
//!   elbow 90°), positive = pronation, negative = supination.

pub mod activation;
pub mod arm;
pub mod body;
pub mod controller;
pub mod delay_line;
pub mod dynamics;
pub mod error;
pub mod gain_memo;
pub mod inputs;
pub mod integrator;
pub mod joint;
pub(crate) mod matrix_exponential;
pub mod muscle;
pub mod musculoskeletal;
pub mod outputs;
pub mod parameters;
pub mod reaction;
pub mod segments;
pub mod side;
pub(crate) mod smooth;
pub mod stability;
pub mod state;
pub mod step_stiffness;
pub mod upper_arm;

pub use arm::Arm;
pub use body::BodyPreset;
pub use error::{InputError, ParameterError, SetupError, StepError};
pub use inputs::Inputs;
pub use muscle::{MuscleId, MUSCLE_COUNT};
pub use outputs::Outputs;
pub use parameters::{ControllerMode, Parameters, PidGains};
pub use side::ArmSide;
pub use state::State;

/// Standard gravity (m/s²), ISO 80000-3.
pub const GRAVITY: f64 = 9.806_65;
