//! The controllers: the paper's PID element per DOF on (specified − actual
//! angle), output clamped to [−1, 1], combined per muscle by its role; and a
//! human-like mode that tracks a minimum-jerk plan with feedforward from an
//! internal model plus the same PID feedback.

pub mod internal_model;
pub mod movement_plan;
pub mod muscle_roles;
pub mod pid;

pub use internal_model::feedforward;
pub use movement_plan::{MovementPlan, PlanSegment, PlannedMotion};
pub use muscle_roles::{excitations, MUSCLE_ROLES};
pub use pid::{pid_output, PidOutput};
