//! Direct feedthrough of the outputs: which inputs an output depends on at
//! the same communication point (ModelStructure/Outputs).
//!
//! Angles, velocities and the hand position are states: no input reaches
//! them without a step. The PID signals read the angle error, so they depend
//! on their DOF's target. Each muscle's excitation is co-contraction plus the
//! role-signed PID signals (paper mode) or the voluntary servo's allocation
//! of both joints' moments (human mode), so it depends on both targets; with
//! the direct setting (no activation dynamics, no neural delay) the active
//! state and the tension follow the excitation at once, so they share its
//! dependencies, and so do the net muscle moments (sums of tension × moment
//! arm). The declaration is structural (the union over the
//! parameter values), hence valid for every one.

use activearm::variables::{Causality, Kind, RealAccess, Variable};

/// Names of the inputs the output `variable` depends on directly; empty for
/// state-only outputs and for non-outputs.
pub fn direct_inputs(variable: &Variable) -> Vec<&'static str> {
    if variable.causality != Causality::Output {
        return Vec::new();
    }
    match variable.name.as_str() {
        // The target (paper mode) and the co-contraction, which scales human
        // mode's feedback gains.
        "controller.elbow.output" => return vec!["elbow.target", "cocontraction"],
        "controller.forearm.output" => return vec!["forearm.target", "cocontraction"],
        // The sums of the muscles' tensions times their moment arms: the
        // dependencies of the tensions.
        "elbow.muscle_moment" | "forearm.muscle_moment" => {
            return vec!["elbow.target", "forearm.target", "cocontraction"]
        }
        _ => {}
    }
    let Kind::Real {
        access: RealAccess::MuscleOutput(..),
        ..
    } = variable.kind
    else {
        return Vec::new();
    };
    // In human mode the voluntary servo reads both targets and allocates
    // each joint's moment over all muscles (PT balances the biceps'
    // supination), so every muscle depends on both targets.
    vec!["elbow.target", "forearm.target", "cocontraction"]
}
