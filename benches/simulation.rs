//! Speed of the model (issue 6, benchmark 1): one derivative evaluation, one
//! internal step, and one simulated second of the fast flexion at the default
//! settings (human mode, activation dynamics, neural delay) and in the
//! paper's configuration (its PID on the muscles directly: what the MuJoCo
//! side-by-side's controller does), with the simulated seconds per wall
//! second printed.
//!
//! Before measuring, this benchmark also writes the MuJoCo model of the same
//! arm (`target/bench/activearm_mjcf.xml`) from the model's own numbers, for
//! the side-by-side in `bench/c/bench.c` (run by `scripts/bench.sh`).

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use activearm::model::muscle::MuscleId;
use activearm::model::segments::*;
use activearm::model::{Arm, ControllerMode, Inputs, Parameters, GRAVITY, MUSCLE_COUNT};
use criterion::Criterion;

/// The fast flexion: target 0.2 rad, 1.8 rad from t = 0.1 s, back to 0.2 rad
/// once the elbow is within 0.05 rad of 1.8 rad; closed loop at 1 ms.
struct FastFlexion {
    returned: bool,
}

impl FastFlexion {
    fn target(&mut self, time: f64, angle: f64) -> f64 {
        if time < 0.1 - 1e-12 || self.returned {
            return 0.2;
        }
        if (angle - 1.8).abs() <= 0.05 {
            self.returned = true;
            return 0.2;
        }
        1.8
    }
}

/// The paper's configuration: no activation dynamics, no neural delay.
fn paper_parameters() -> Parameters {
    Parameters {
        controller_mode: ControllerMode::Paper,
        activation_dynamics_enabled: false,
        neural_delay: 0.0,
        ..Parameters::default()
    }
}

/// The configurations measured: (label, parameters).
fn configurations() -> [(&'static str, Parameters); 2] {
    [
        ("default settings", Parameters::default()),
        ("paper configuration", paper_parameters()),
    ]
}

/// One simulated second of the fast flexion from the start, 1 ms communication steps.
fn fast_flexion_second(parameters: &Parameters) -> Arm {
    let mut arm = Arm::new(parameters.clone(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    let mut scenario = FastFlexion { returned: false };
    for k in 0..1000 {
        let target = scenario.target(k as f64 * 1e-3, arm.state().elbow_angle);
        arm.set_inputs(Inputs::holding(target, 0.0)).unwrap();
        arm.advance(1e-3).unwrap();
    }
    assert!(scenario.returned, "the fast flexion did not reach 1.8 rad");
    arm
}

fn benches(c: &mut Criterion) {
    for (label, parameters) in configurations() {
        // Mid-movement: flexing towards 1.8 rad, muscles active.
        let mut arm = Arm::new(parameters.clone(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
        arm.set_inputs(Inputs::holding(1.8, 0.0)).unwrap();
        arm.advance(0.05).unwrap();
        let state = *arm.state();
        c.bench_function(&format!("derivative evaluation ({label})"), |b| {
            b.iter(|| black_box(arm.rates(black_box(0.05), black_box(&state), None)))
        });
        let step = arm.parameters().solver_step_size;
        c.bench_function(
            &format!("one internal step (advance by solver.step_size, {label})"),
            |b| {
                b.iter_batched_ref(
                    || arm.clone(),
                    |a| a.advance(black_box(step)).unwrap(),
                    criterion::BatchSize::SmallInput,
                )
            },
        );
        c.bench_function(
            &format!("one simulated second (fast flexion, 1 ms communication steps, {label})"),
            |b| b.iter(|| black_box(fast_flexion_second(&parameters))),
        );
    }
}

/// Best of several timed runs of one simulated second (s of wall time).
fn wall_per_simulated_second(parameters: &Parameters) -> f64 {
    (0..20)
        .map(|_| {
            let start = Instant::now();
            black_box(fast_flexion_second(parameters));
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The elbow range of the fast flexion (rad): where the MJCF's constant
/// moment arms are fitted to this model's paths.
const FLEXION_RANGE: (f64, f64) = (0.2, 1.8);

/// An MJCF model of the same arm: the same segments and inertia about the
/// elbow and the long axis, the same passive damping and range, gravity, and
/// nine muscle actuators on fixed tendons whose constant moment arms are
/// fitted to this model's paths over the fast flexion (see below), with the
/// Hill parameters mapped to MuJoCo's muscle model. Four auxiliary
/// integrator actuators (no force) carry the two PID elements' states so
/// that MuJoCo's RK4 integrates the controller as ActiveArm's does (the
/// control callback is in bench.c).
/// Joint friction, a smoothed moment in ActiveArm, is MuJoCo's frictionloss
/// constraint; `joint_friction` false leaves it out (a cheaper MuJoCo model).
fn mjcf(joint_friction: bool) -> String {
    let p = Parameters::default();
    let arm = Arm::new(p.clone(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    let physics = arm.physics();
    let forearm_mass = FOREARM_MASS_FRACTION * BODY_MASS;
    let hand_mass = HAND_MASS_FRACTION * BODY_MASS;
    let forearm_com = FOREARM_COM_FRACTION * FOREARM_LENGTH;
    let hand_com = FOREARM_LENGTH + HAND_COM_FRACTION * HAND_LENGTH;
    let half = RADIUS_SHARE_OF_FOREARM * forearm_mass;
    let transverse = (FOREARM_GYRATION_TRANSVERSE * FOREARM_LENGTH).powi(2);
    let longitudinal = (FOREARM_GYRATION_LONGITUDINAL * FOREARM_LENGTH).powi(2);
    // Hand: x transverse, y (the elbow axis at neutral) sagittal, z axial.
    let hand_inertia = [
        hand_mass * (HAND_GYRATION_TRANSVERSE * HAND_LENGTH).powi(2),
        hand_mass * (HAND_GYRATION_SAGITTAL * HAND_LENGTH).powi(2),
        hand_mass * (HAND_GYRATION_LONGITUDINAL * HAND_LENGTH).powi(2),
    ];
    // The ulna does not pronate: its axial inertia never enters; MuJoCo needs
    // a positive one that satisfies the triangle inequality.
    let ulna_axial = 1e-3 * (1.0 - RADIUS_SHARE_OF_FOREARM) * forearm_mass * transverse;
    let (elbow, forearm) = (physics.elbow_joint, physics.forearm_joint);
    let friction = |moment: f64| if joint_friction { moment } else { 0.0 };
    let mut x = String::new();
    let w = &mut x;
    writeln!(w, "<!-- Generated by benches/simulation.rs from the ActiveArm model; for bench/c/bench.c. -->").unwrap();
    writeln!(w, "<mujoco model=\"activearm\">").unwrap();
    writeln!(
        w,
        "  <compiler angle=\"radian\" autolimits=\"true\" inertiafromgeom=\"false\"/>"
    )
    .unwrap();
    writeln!(
        w,
        "  <option timestep=\"0.001\" integrator=\"RK4\" gravity=\"0 0 {}\"/>",
        -GRAVITY
    )
    .unwrap();
    writeln!(w, "  <worldbody>").unwrap();
    writeln!(w, "    <body name=\"ulna\" pos=\"0 0 0\">").unwrap();
    writeln!(w, "      <joint name=\"elbow\" type=\"hinge\" axis=\"0 -1 0\" range=\"{} {}\" damping=\"{}\" frictionloss=\"{}\"/>",
        elbow.range.0, elbow.range.1, elbow.damping, friction(elbow.friction_moment)).unwrap();
    writeln!(
        w,
        "      <inertial pos=\"0 0 {}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
        -forearm_com,
        forearm_mass - half,
        (forearm_mass - half) * transverse,
        (forearm_mass - half) * transverse,
        ulna_axial
    )
    .unwrap();
    writeln!(w, "      <body name=\"radius\" pos=\"0 0 0\">").unwrap();
    writeln!(w, "        <joint name=\"pronation\" type=\"hinge\" axis=\"0 0 1\" range=\"{} {}\" damping=\"{}\" frictionloss=\"{}\"/>",
        forearm.range.0, forearm.range.1, forearm.damping, friction(forearm.friction_moment)).unwrap();
    writeln!(
        w,
        "        <inertial pos=\"0 0 {}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
        -forearm_com,
        half,
        half * transverse,
        half * transverse,
        half * longitudinal
    )
    .unwrap();
    writeln!(w, "        <body name=\"hand\" pos=\"0 0 {}\">", -hand_com).unwrap();
    writeln!(
        w,
        "          <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
        hand_mass, hand_inertia[0], hand_inertia[1], hand_inertia[2]
    )
    .unwrap();
    writeln!(
        w,
        "        </body>\n      </body>\n    </body>\n  </worldbody>"
    )
    .unwrap();
    writeln!(w, "  <tendon>").unwrap();
    let mut actuators = String::new();
    for (m, muscle) in physics.muscles().iter().enumerate() {
        let name = MuscleId::ALL[m].name();
        // MuJoCo: tendon length = Σ coef·q, moment arm = −∂length/∂q. The
        // elbow coefficient is the secant of this model's path length over
        // the fast flexion (elbow 0.2 to 1.8 rad, pronation 0), so that the
        // lengths, and with them the passive forces, agree at both ends (a
        // tangent at 90° makes the flexors' passive force at 0.2 rad several
        // times this model's); the pronation one is this model's moment arm
        // in the middle of that range.
        let (start, end) = (
            muscle.path().at(FLEXION_RANGE.0, 0.0),
            muscle.path().at(FLEXION_RANGE.1, 0.0),
        );
        let middle = muscle
            .path()
            .at(0.5 * (FLEXION_RANGE.0 + FLEXION_RANGE.1), 0.0);
        let ce = (end.length - start.length) / (FLEXION_RANGE.1 - FLEXION_RANGE.0);
        let cp = -middle.forearm_moment_arm;
        writeln!(w, "    <fixed name=\"{name}\"><joint joint=\"elbow\" coef=\"{ce}\"/><joint joint=\"pronation\" coef=\"{cp}\"/></fixed>").unwrap();
        // Map MuJoCo's normalised length range0 + (L − lr0)/L0 onto this
        // model's normalised fibre length (rigid tendon) at the start of
        // the flexion: L0 = l_opt·cos α. Both are linear in the path length,
        // so they agree at its end too.
        let cos_pennation = muscle.pennation_angle().cos();
        let l0 = muscle.optimal_fiber_length() * cos_pennation;
        let normalized_start = (start.length - muscle.tendon_slack_length())
            / cos_pennation
            / muscle.optimal_fiber_length();
        let tendon_start = ce * FLEXION_RANGE.0;
        let (range0, range1) = (0.5, 1.6);
        let lr0 = tendon_start - (normalized_start - range0) * l0;
        let lr1 = lr0 + (range1 - range0) * l0;
        let force = muscle.max_isometric_force() * p.muscle_strength_scale * cos_pennation;
        let vmax = muscle.max_contraction_velocity() / muscle.optimal_fiber_length();
        // gainprm/biasprm: range0 range1 force scale lmin lmax vmax fpmax fvmax.
        // lmin 0, lmax 2: MuJoCo's piecewise-quadratic force-length curve
        // within 0.05 of this model's Gaussian (γ = 0.5) over 0.6–1.4, and
        // its passive curve (which shares lmax) equal to Thelen's at 1.5.
        let prm = format!("{range0} {range1} {force} 200 0 2 {vmax} 1.0 1.5");
        writeln!(actuators, "    <general name=\"{name}\" tendon=\"{name}\" dyntype=\"none\" gaintype=\"muscle\" biastype=\"muscle\" gainprm=\"{prm}\" biasprm=\"{prm}\" lengthrange=\"{lr0} {lr1}\" ctrlrange=\"0 1\"/>").unwrap();
    }
    writeln!(w, "  </tendon>\n  <actuator>").unwrap();
    w.push_str(&actuators);
    for state in [
        "elbow_integral",
        "elbow_filter",
        "forearm_integral",
        "forearm_filter",
    ] {
        writeln!(w, "    <general name=\"{state}\" joint=\"elbow\" dyntype=\"integrator\" gainprm=\"0\" biasprm=\"0 0 0\" ctrllimited=\"false\"/>").unwrap();
    }
    writeln!(w, "  </actuator>\n</mujoco>").unwrap();
    assert_eq!(physics.muscles().len(), MUSCLE_COUNT);
    x
}

fn main() {
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| PathBuf::from("target"), PathBuf::from);
    let dir = target.join("bench");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, friction) in [
        ("activearm_mjcf.xml", true),
        ("activearm_mjcf_frictionless.xml", false),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, mjcf(friction)).unwrap();
        println!("MuJoCo model of the same arm written to {}", path.display());
    }

    let mut criterion = Criterion::default().configure_from_args();
    benches(&mut criterion);
    criterion.final_summary();

    for (label, parameters) in configurations() {
        let wall = wall_per_simulated_second(&parameters);
        println!(
            "fast flexion, {label} (solver.step_size {} s, 1 ms communication steps): \
             {:.0} simulated seconds per wall second ({:.1} µs per simulated ms)",
            parameters.solver_step_size,
            1.0 / wall,
            wall * 1e3
        );
    }
}
