//! Direct feedthrough of the outputs: which inputs an output depends on at
//! the same communication point (ModelStructure/Outputs).
//!
//! Angles, velocities and the hand position are states: no input reaches
//! them without a step. The PID signals read the angle error, so they depend
//! on their DOF's target. Each muscle's excitation is co-contraction plus the
//! role-signed PID signals; with the default direct setting (no activation
//! dynamics, no neural delay) the active state and the tension follow the
//! excitation at once, so they share its dependencies. The declaration is
//! structural, hence valid for every parameter value.

use activearm::model::controller::MUSCLE_ROLES;
use activearm::variables::{Causality, Kind, RealAccess, Variable};

/// Names of the inputs the output `variable` depends on directly; empty for
/// state-only outputs and for non-outputs.
pub fn direct_inputs(variable: &Variable) -> Vec<&'static str> {
    if variable.causality != Causality::Output {
        return Vec::new();
    }
    match variable.name.as_str() {
        "controller.elbow.output" => return vec!["elbow.target"],
        "controller.forearm.output" => return vec!["forearm.target"],
        _ => {}
    }
    let Kind::Real {
        access: RealAccess::MuscleOutput(_, muscle),
        ..
    } = variable.kind
    else {
        return Vec::new();
    };
    let role = MUSCLE_ROLES[muscle];
    let mut inputs = Vec::new();
    if role.elbow != 0.0 {
        inputs.push("elbow.target");
    }
    if role.forearm != 0.0 {
        inputs.push("forearm.target");
    }
    inputs.push("cocontraction");
    inputs
}
