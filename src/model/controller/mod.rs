//! The paper's PID-based controller: one PID element per DOF on (specified −
//! actual angle), output clamped to [−1, 1], combined per muscle by its role.

pub mod muscle_roles;
pub mod pid;

pub use muscle_roles::{excitations, MUSCLE_ROLES};
pub use pid::{pid_output, PidOutput};
