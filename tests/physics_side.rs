//! Left and right arm (`arm.side`): the left arm is the right arm's mirror
//! image in the x–z plane. Driven by mirrored loads (forces and
//! accelerations with y negated, moments with x and z negated) the two move
//! identically in their anatomical angles, and their hands are mirror
//! images (the hand moves in the x–z plane, so its y is 0 for both); driven
//! by the same lateral load they do not.

use activearm::model::{Arm, ArmSide, Inputs, Parameters};

fn loads(force: [f64; 3], moment: [f64; 3], acceleration: [f64; 3]) -> Inputs {
    Inputs {
        hand_force: force,
        hand_moment: moment,
        shoulder_acceleration: acceleration,
        ..Inputs::holding(0.8, 0.2)
    }
}

/// Per output step: (elbow angle, elbow velocity, pronation, pronation
/// velocity), hand position, reaction force and reaction moment.
type Sample = ([f64; 4], [f64; 3], [f64; 3], [f64; 3]);

/// The samples over 1 s from a hold at (0.8, 0.2) rad, with `inputs`
/// applied from t = 0.1 s.
fn run(side: ArmSide, inputs: Inputs) -> Vec<Sample> {
    let p = Parameters {
        arm_side: side,
        elbow_angle_start: 0.8,
        forearm_angle_start: 0.2,
        ..Parameters::default()
    };
    let mut arm = Arm::initialized(p, Inputs::holding(0.8, 0.2), 0.0).unwrap();
    let mut trace = Vec::new();
    for k in 0..1000 {
        if k == 100 {
            arm.set_inputs(inputs).unwrap();
        }
        arm.advance(1e-3).unwrap();
        let o = arm.outputs();
        trace.push((
            [
                o.elbow_angle,
                o.elbow_velocity,
                o.forearm_angle,
                o.forearm_velocity,
            ],
            o.hand_position,
            o.elbow_reaction_force,
            o.elbow_reaction_moment,
        ));
    }
    trace
}

#[test]
fn mirrored_loads_give_the_mirror_image() {
    let (force, moment, acceleration) = ([4.0, 6.0, -5.0], [0.3, -0.2, 0.4], [-3.0, 2.0, 1.0]);
    let right = run(ArmSide::Right, loads(force, moment, acceleration));
    let mirror = |v: [f64; 3]| [v[0], -v[1], v[2]];
    let left = run(
        ArmSide::Left,
        loads(
            mirror(force),
            [-moment[0], moment[1], -moment[2]],
            mirror(acceleration),
        ),
    );
    let mirror_moment = |m: [f64; 3]| [-m[0], m[1], -m[2]];
    for (r, l) in right.iter().zip(&left) {
        assert_eq!(r.0, l.0);
        assert_eq!(mirror(r.1), l.1);
        // The loads on the upper arm mirror too: force as a vector, moment
        // as a pseudo-vector.
        assert_eq!(mirror(r.2), l.2);
        assert_eq!(mirror_moment(r.3), l.3);
    }
    // The loads moved the arm (the comparison is not of two holds).
    let moved = (right.last().unwrap().0[2] - right[99].0[2]).abs();
    assert!(moved > 1e-3, "pronation moved {moved} rad");
}

#[test]
fn the_same_lateral_load_turns_the_two_arms_apart() {
    // A lateral hand force with a moment about the forearm's long axis
    // pronates one arm and supinates the other, relative to the hold.
    let inputs = loads([0.0, 10.0, 0.0], [0.0, 0.0, 0.3], [0.0, 0.0, 0.0]);
    let right = run(ArmSide::Right, inputs);
    let left = run(ArmSide::Left, inputs);
    let change = |t: &[Sample]| t[200].0[2] - t[99].0[2];
    let (r, l) = (change(&right), change(&left));
    assert!(r.abs() > 1e-3 && l.abs() > 1e-3, "{r} {l}");
    assert!(r * l < 0.0, "right {r}, left {l}");
}
