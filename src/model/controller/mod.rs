//! The controllers: the paper's PID element per DOF on (specified − actual
//! angle), output clamped to [−1, 1], combined per muscle by its role; and a
//! human-like mode in which a voluntary servo drives an internal model of the
//! arm, whose command reaches the muscles one neural delay later, while
//! reflex-like PID feedback corrects the arm's deviation from the model.

pub mod internal_model;
pub mod muscle_roles;
pub mod pid;
pub mod voluntary;

pub use internal_model::{Allocation, DesiredMotion};
pub use muscle_roles::{describing_excitations, excitations, MUSCLE_ROLES};
pub use pid::{pid_output, PidOptions, PidOutput};
pub use voluntary::{
    desired_acceleration, planned_acceleration, soft_limit, target_velocity, ServoGains, ServoInput,
};
