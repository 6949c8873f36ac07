//! Which arm the model is: the right arm, or its mirror image in the
//! sagittal (x–z) plane, the left arm.
//!
//! The model itself is a right arm. A left arm is the same anatomy mirrored,
//! so its joint angles keep their anatomical meaning (flexion +, pronation +)
//! and its world-frame quantities are the right arm's with y mirrored:
//! vectors (forces, accelerations, positions) (x, y, z) → (x, −y, z),
//! moments (pseudo-vectors) (x, y, z) → (−x, y, −z). The mirror is its own
//! inverse, so the same map takes the host's vectors in and the model's out.

use serde::{Deserialize, Serialize};

/// `arm.side`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ArmSide {
    Right,
    Left,
}

impl ArmSide {
    /// A vector (force, acceleration, position) between the host's frame and
    /// the model's right-arm frame.
    pub fn vector(self, v: [f64; 3]) -> [f64; 3] {
        match self {
            ArmSide::Right => v,
            ArmSide::Left => [v[0], -v[1], v[2]],
        }
    }

    /// A moment (a pseudo-vector: it mirrors with the opposite sign) between
    /// the host's frame and the model's.
    pub fn moment(self, m: [f64; 3]) -> [f64; 3] {
        match self {
            ArmSide::Right => m,
            ArmSide::Left => [-m[0], m[1], -m[2]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// r × F mirrors as a moment when r and F mirror as vectors.
    #[test]
    fn the_moment_of_mirrored_vectors_is_the_mirrored_moment() {
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let (r, f) = ([0.3, -0.2, 0.5], [1.0, 2.0, -4.0]);
        for side in [ArmSide::Right, ArmSide::Left] {
            let mirrored = cross(side.vector(r), side.vector(f));
            assert_eq!(mirrored, side.moment(cross(r, f)));
            assert_eq!(side.vector(side.vector(r)), r);
            assert_eq!(side.moment(side.moment(f)), f);
        }
        assert_ne!(ArmSide::Left.vector(r), r);
    }
}
