//! Helpers shared by the physics tests.
#![allow(dead_code)]
// Tests change one or two fields of the default set: clearer as assignments.
#![allow(clippy::field_reassign_with_default)]

use activearm::model::{Arm, Inputs, Parameters};

/// An arm with the given parameters, holding its start posture.
pub fn arm(parameters: Parameters) -> Arm {
    let inputs = Inputs::holding(parameters.elbow_angle_start, parameters.forearm_angle_start);
    // As the FMU initializes: settled, feedback gains adapted.
    Arm::initialized(parameters, inputs, 0.0).expect("valid set-up")
}

/// Parameters with every muscle switched off (no active or passive force)
/// and the controller silent.
pub fn passive_parameters() -> Parameters {
    let mut p = Parameters::default();
    p.muscle_strength_scale = 0.0;
    p
}

/// Advances in steps of `step` for `duration`, calling `observe` after each.
pub fn run(arm: &mut Arm, duration: f64, step: f64, mut observe: impl FnMut(&Arm)) {
    let steps = (duration / step).round() as usize;
    for _ in 0..steps {
        arm.advance(step).expect("finite step");
        observe(arm);
    }
}
