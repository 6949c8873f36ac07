//! Helpers shared by the physics tests.
#![allow(dead_code)]
// Tests change one or two fields of the default set: clearer as assignments.
#![allow(clippy::field_reassign_with_default)]

use activearm::model::{Arm, Inputs, Parameters};

/// An arm with the given parameters, holding its start posture.
pub fn arm(parameters: Parameters) -> Arm {
    arm_with_shoulder(parameters, 0.0)
}

/// [`arm`] with the upper arm held at `shoulder_flexion` (rad).
pub fn arm_with_shoulder(parameters: Parameters, shoulder_flexion: f64) -> Arm {
    let inputs = Inputs {
        shoulder_flexion,
        ..Inputs::holding(parameters.elbow_angle_start, parameters.forearm_angle_start)
    };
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

/// A numeric CSV table of `data/` (MoBL's tables): its column names and rows.
pub struct DataTable {
    header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl DataTable {
    /// The table `data/<file>`; panics on a missing file or a cell that is
    /// not a number.
    pub fn read(file: &str) -> Self {
        let path = format!("{}/data/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        DataTable { header, rows }
    }

    /// The index of the named column; panics if there is none.
    pub fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }
}
