//! Direct feedthrough of the outputs: which inputs an output depends on at
//! the same communication point (ModelStructure/Outputs).
//!
//! Angles and velocities are states: no input reaches them without a step.
//! The PID signals read the angle error, so they depend on their DOF's
//! target. Each muscle's excitation is co-contraction plus the
//! role-signed PID signals (paper mode) or the voluntary servo's allocation
//! of both joints' moments (human mode), so it depends on both targets; with
//! the direct setting (no activation dynamics, no neural delay) the active
//! state and the tension follow the excitation at once, so they share its
//! dependencies, and so do the net muscle moments (sums of tension × moment
//! arm). The upper arm's posture (`shoulder.flexion`) reaches the muscles
//! at once through human mode's internal model (gravity's direction) and
//! the biarticular muscles' lengths, its rate through their speed; the hand
//! position and the loads follow the forearm's absolute direction, and the
//! elbow's acceleration the upper arm's rotation. The declaration is
//! structural (the union over the parameter values), hence valid for every
//! one.

use activearm::variables::{Causality, Kind, RealAccess, Variable};

/// The inputs every muscle's tension reads at once (direct setting): both
/// targets and co-contraction (the controller) and the upper arm's posture
/// (human mode's internal model, the biarticular lengths).
const TENSION_INPUTS: [&str; 4] = [
    "elbow.target",
    "forearm.target",
    "cocontraction",
    "shoulder.flexion",
];

/// The muscles crossing the shoulder, whose speed reads its rate.
const BIARTICULAR: [&str; 3] = ["BIClong", "BICshort", "TRIlong"];

/// What the elbow's angular acceleration reads at once (direct setting): the
/// muscles (both targets, co-contraction, the upper arm's posture and rate)
/// and the loads' generalised force about the flexion axis (hand force and
/// shoulder acceleration in the x–z plane, the hand moment about y, the
/// upper arm's rotation).
const ELBOW_ACCELERATION_INPUTS: [&str; 11] = [
    "elbow.target",
    "forearm.target",
    "cocontraction",
    "shoulder.flexion",
    "shoulder.flexion_velocity",
    "shoulder.flexion_acceleration",
    "hand.force.x",
    "hand.force.z",
    "hand.moment.y",
    "shoulder.acceleration.x",
    "shoulder.acceleration.z",
];

/// The direct inputs of a reaction component (see `activearm::model::reaction`):
/// - force x, z: the loads in the sagittal plane and the elbow's
///   acceleration (the centre of mass moves in that plane), which reads the
///   same inputs;
/// - moment y, about the hinge axis: the muscles only (Euler's equation about
///   it is the elbow's equation of motion: the loads cancel);
/// - force y: the lateral hand force and upper-arm acceleration only;
/// - moment x, z: the muscles about the pronation axis (in the x–z plane),
///   and the hinge's constraint moment about n = p × f: the lateral hand
///   force and upper-arm acceleration, the hand moment's x and z, and (the
///   flat hand's product of inertia) the elbow's acceleration: every input.
fn reaction_inputs(name: &str) -> Vec<&'static str> {
    match name {
        "elbow.reaction.force.x" | "elbow.reaction.force.z" => ELBOW_ACCELERATION_INPUTS.to_vec(),
        // About the hinge axis only the muscles (and the passive joint) act:
        // the loads' moments and the inertial ones cancel.
        "elbow.reaction.moment.y" => muscle_moment_inputs(),
        "elbow.reaction.force.y" => vec!["hand.force.y", "shoulder.acceleration.y"],
        _ => {
            let mut all = ELBOW_ACCELERATION_INPUTS.to_vec();
            all.extend([
                "hand.force.y",
                "hand.moment.x",
                "hand.moment.z",
                "shoulder.acceleration.y",
            ]);
            all
        }
    }
}

/// The inputs of a sum of the muscles' tensions times their moment arms:
/// the tensions' (the biarticular ones' speed included).
fn muscle_moment_inputs() -> Vec<&'static str> {
    let mut inputs = TENSION_INPUTS.to_vec();
    inputs.push("shoulder.flexion_velocity");
    inputs
}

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
        "elbow.muscle_moment" | "forearm.muscle_moment" | "shoulder.muscle_moment" => {
            return muscle_moment_inputs()
        }
        // The hand's place relative to the elbow follows the forearm's
        // absolute direction, shoulder flexion + elbow angle, in the x–z
        // plane.
        "hand.position.x" | "hand.position.z" => return vec!["shoulder.flexion"],
        // The reaction balances the hand loads and the upper arm's
        // acceleration at once, and the joints' accelerations (from the
        // muscles and the loads; see `reaction_inputs`).
        name if name.starts_with("elbow.reaction.") => return reaction_inputs(name),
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
    // supination), so every muscle depends on both targets; and its
    // internal model on the upper arm's posture. A biarticular muscle's
    // tension also reads the shoulder's rate (its speed).
    let mut inputs = TENSION_INPUTS.to_vec();
    let name = variable.name.as_str();
    if name.starts_with("force.")
        && BIARTICULAR
            .iter()
            .any(|muscle| name.strip_prefix("force.") == Some(muscle))
    {
        inputs.push("shoulder.flexion_velocity");
    }
    inputs
}
