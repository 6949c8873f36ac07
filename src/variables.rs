//! The one declaration of the FMU's variables. Value references, names,
//! units, causality, variability, bounds and descriptions are written here
//! once; start values are read from the model's own defaults
//! ([`Parameters::default`], [`Inputs::default`]). The FMI layer's get/set
//! and the generated `modelDescription.xml` both come from this table.

use std::sync::OnceLock;

use crate::model::parameters::ranges;
use crate::model::{
    inputs, upper_arm, ArmSide, BodyPreset, ControllerMode, Inputs, MuscleId, Outputs, Parameters,
    State, MUSCLE_COUNT,
};

pub use fmi2::description::{format_real, Causality, Variability};

/// How a Real variable is read and written.
#[derive(Clone, Copy)]
pub enum RealAccess {
    Parameter(fn(&Parameters) -> f64, fn(&mut Parameters, f64)),
    Input(fn(&Inputs) -> f64, fn(&mut Inputs, f64)),
    Output(fn(&Outputs) -> f64),
    /// An output that is a component of the state (an angle or velocity):
    /// read without evaluating the model's rates.
    StateOutput(fn(&State) -> f64),
    /// One muscle's entry of a per-muscle output array.
    MuscleOutput(fn(&Outputs) -> &[f64; MUSCLE_COUNT], usize),
    /// Component `k` of the continuous state (Model Exchange's order).
    StateComponent(usize),
    /// The rate of change of state component `k`.
    Derivative(usize),
}

/// Reads one output.
type OutputGetter = fn(&Outputs) -> f64;

/// How a Boolean variable is read and written (parameters only).
#[derive(Clone, Copy)]
pub struct BooleanAccess {
    pub get: fn(&Parameters) -> bool,
    pub set: fn(&mut Parameters, bool),
}

/// How an Enumeration (Integer-valued) variable is read and written.
#[derive(Clone, Copy)]
pub struct EnumerationAccess {
    /// The FMI type name declared in TypeDefinitions.
    pub type_name: &'static str,
    /// Its items: (value, name, description).
    pub items: &'static [(i32, &'static str, &'static str)],
    pub get: fn(&Parameters) -> i32,
    /// Sets the value; false when it is not one of the items.
    pub set: fn(&mut Parameters, i32) -> bool,
}

/// The type-specific part of a variable.
#[derive(Clone, Copy)]
pub enum Kind {
    Real {
        /// Unit declared in UnitDefinitions ("rad", "N", "1", ...).
        unit: &'static str,
        /// Optional display unit ("deg" for angles).
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        access: RealAccess,
    },
    Boolean(BooleanAccess),
    Enumeration(EnumerationAccess),
}

/// One model variable.
#[derive(Clone)]
pub struct Variable {
    /// Value reference, unique within the variable's base type.
    pub value_reference: u32,
    pub name: String,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub kind: Kind,
}

/// Items of the `controller.mode` enumeration: (value, name, description).
pub const CONTROLLER_MODE_ITEMS: &[(i32, &str, &str)] = &[
    (
        1,
        "paper",
        "the paper's PID controller on the specified angles",
    ),
    (
        2,
        "human",
        "voluntary servo on an internal model of the arm, its command delayed to the muscles, and reflex-like PID feedback (human.*)",
    ),
];

/// Items of the `arm.side` enumeration: (value, name, description).
pub const ARM_SIDE_ITEMS: &[(i32, &str, &str)] = &[
    (1, "right", "the right arm"),
    (
        2,
        "left",
        "the left arm: the right arm's mirror image in the x-z plane (vectors' y and moments' x, z change sign; angles keep their anatomical meaning)",
    ),
];

/// Items of the `body.preset` enumeration: (value, name, description).
pub const BODY_PRESET_ITEMS: &[(i32, &str, &str)] = &[
    (1, "custom", "body.stature and body.mass as given (default: de Leva's 1996 male, 1.741 m, 73 kg, whose anatomy the model is)"),
    (2, "female_5th", "5th-percentile female, 1.501 m, 49.0 kg (Hybrid III small female)"),
    (3, "male_50th", "50th-percentile male, 1.753 m, 78.2 kg (Hybrid III mid-size male)"),
    (4, "male_95th", "95th-percentile male, 1.88 m, 101.2 kg (Hybrid III large male)"),
];

const BODY_PRESETS: [BodyPreset; 4] = [
    BodyPreset::Custom,
    BodyPreset::Female5th,
    BodyPreset::Male50th,
    BodyPreset::Male95th,
];

fn body_preset_value(preset: BodyPreset) -> i32 {
    let index = BODY_PRESETS.iter().position(|p| *p == preset).unwrap_or(0);
    BODY_PRESET_ITEMS[index].0
}

fn body_preset_from(value: i32) -> Option<BodyPreset> {
    let index = BODY_PRESET_ITEMS.iter().position(|item| item.0 == value)?;
    Some(BODY_PRESETS[index])
}

fn arm_side_value(side: ArmSide) -> i32 {
    match side {
        ArmSide::Right => 1,
        ArmSide::Left => 2,
    }
}

fn arm_side_from(value: i32) -> Option<ArmSide> {
    match value {
        1 => Some(ArmSide::Right),
        2 => Some(ArmSide::Left),
        _ => None,
    }
}

fn controller_mode_value(mode: ControllerMode) -> i32 {
    match mode {
        ControllerMode::Paper => 1,
        ControllerMode::Human => 2,
    }
}

fn controller_mode_from(value: i32) -> Option<ControllerMode> {
    match value {
        1 => Some(ControllerMode::Paper),
        2 => Some(ControllerMode::Human),
        _ => None,
    }
}

struct Table {
    variables: Vec<Variable>,
    next_real: u32,
    next_boolean: u32,
    next_integer: u32,
}

impl Table {
    fn push(
        &mut self,
        name: &str,
        description: &str,
        causality: Causality,
        variability: Variability,
        kind: Kind,
    ) {
        let counter = match kind {
            Kind::Real { .. } => &mut self.next_real,
            Kind::Boolean(_) => &mut self.next_boolean,
            Kind::Enumeration(_) => &mut self.next_integer,
        };
        let value_reference = *counter;
        *counter += 1;
        self.variables.push(Variable {
            value_reference,
            name: name.to_string(),
            description: description.to_string(),
            causality,
            variability,
            kind,
        });
    }

    #[allow(clippy::too_many_arguments)]
    fn parameter(
        &mut self,
        name: &str,
        unit: &'static str,
        range: (f64, f64),
        description: &str,
        get: fn(&Parameters) -> f64,
        set: fn(&mut Parameters, f64),
    ) {
        let display_unit = (unit == "rad").then_some("deg");
        let kind = Kind::Real {
            unit,
            display_unit,
            min: Some(range.0),
            max: Some(range.1),
            access: RealAccess::Parameter(get, set),
        };
        self.push(
            name,
            description,
            Causality::Parameter,
            Variability::Fixed,
            kind,
        );
    }

    /// A Boolean parameter (fixed).
    fn boolean(
        &mut self,
        name: &str,
        description: &str,
        get: fn(&Parameters) -> bool,
        set: fn(&mut Parameters, bool),
    ) {
        let kind = Kind::Boolean(BooleanAccess { get, set });
        self.push(
            name,
            description,
            Causality::Parameter,
            Variability::Fixed,
            kind,
        );
    }

    #[allow(clippy::too_many_arguments)]
    fn input(
        &mut self,
        name: &str,
        unit: &'static str,
        min: f64,
        max: f64,
        description: &str,
        get: fn(&Inputs) -> f64,
        set: fn(&mut Inputs, f64),
    ) {
        let display_unit = (unit == "rad").then_some("deg");
        let kind = Kind::Real {
            unit,
            display_unit,
            min: Some(min),
            max: Some(max),
            access: RealAccess::Input(get, set),
        };
        self.push(
            name,
            description,
            Causality::Input,
            Variability::Continuous,
            kind,
        );
    }

    /// A continuous-time local (a state or a derivative, for Model Exchange).
    fn local(&mut self, name: &str, unit: &'static str, description: &str, access: RealAccess) {
        let kind = Kind::Real {
            unit,
            display_unit: None,
            min: None,
            max: None,
            access,
        };
        self.push(
            name,
            description,
            Causality::Local,
            Variability::Continuous,
            kind,
        );
    }

    fn output(&mut self, name: &str, unit: &'static str, description: &str, access: RealAccess) {
        let display_unit = (unit == "rad" || unit == "rad/s").then_some(if unit == "rad" {
            "deg"
        } else {
            "deg/s"
        });
        let kind = Kind::Real {
            unit,
            display_unit,
            min: None,
            max: None,
            access,
        };
        self.push(
            name,
            description,
            Causality::Output,
            Variability::Continuous,
            kind,
        );
    }
}

fn build() -> Vec<Variable> {
    let mut t = Table {
        variables: Vec::new(),
        next_real: 1,
        next_boolean: 1,
        next_integer: 1,
    };
    use Causality::Parameter;
    use Variability::Fixed;

    // ---- Inputs ----
    t.input("elbow.target", "rad", -inputs::MAX_TARGET, inputs::MAX_TARGET,
        "Specified elbow flexion angle (0 = full extension, + flexion); clamped to the range of motion",
        |i| i.elbow_target, |i, v| i.elbow_target = v);
    t.input("forearm.target", "rad", -inputs::MAX_TARGET, inputs::MAX_TARGET,
        "Specified pronation angle (0 = neutral, + pronation, - supination); clamped to the range of motion",
        |i| i.forearm_target, |i, v| i.forearm_target = v);
    let f = inputs::MAX_HAND_FORCE;
    t.input(
        "hand.force.x",
        "N",
        -f,
        f,
        "External force on the hand centre, world x (forward)",
        |i| i.hand_force[0],
        |i, v| i.hand_force[0] = v,
    );
    t.input(
        "hand.force.y",
        "N",
        -f,
        f,
        "External force on the hand centre, world y (left)",
        |i| i.hand_force[1],
        |i, v| i.hand_force[1] = v,
    );
    t.input(
        "hand.force.z",
        "N",
        -f,
        f,
        "External force on the hand centre, world z (up)",
        |i| i.hand_force[2],
        |i, v| i.hand_force[2] = v,
    );
    let m = inputs::MAX_HAND_MOMENT;
    t.input(
        "hand.moment.x",
        "N.m",
        -m,
        m,
        "External moment on the hand, world x",
        |i| i.hand_moment[0],
        |i, v| i.hand_moment[0] = v,
    );
    t.input(
        "hand.moment.y",
        "N.m",
        -m,
        m,
        "External moment on the hand, world y",
        |i| i.hand_moment[1],
        |i, v| i.hand_moment[1] = v,
    );
    t.input(
        "hand.moment.z",
        "N.m",
        -m,
        m,
        "External moment on the hand, world z",
        |i| i.hand_moment[2],
        |i, v| i.hand_moment[2] = v,
    );
    let a = inputs::MAX_SHOULDER_ACCELERATION;
    t.input(
        "shoulder.acceleration.x",
        "m/s2",
        -a,
        a,
        "Acceleration of the shoulder joint centre (the upper arm's origin) from vehicle motion, world x (braking: negative)",
        |i| i.shoulder_acceleration[0],
        |i, v| i.shoulder_acceleration[0] = v,
    );
    t.input(
        "shoulder.acceleration.y",
        "m/s2",
        -a,
        a,
        "Acceleration of the shoulder joint centre from vehicle motion, world y",
        |i| i.shoulder_acceleration[1],
        |i, v| i.shoulder_acceleration[1] = v,
    );
    t.input(
        "shoulder.acceleration.z",
        "m/s2",
        -a,
        a,
        "Acceleration of the shoulder joint centre from vehicle motion, world z",
        |i| i.shoulder_acceleration[2],
        |i, v| i.shoulder_acceleration[2] = v,
    );
    t.input(
        "shoulder.flexion",
        "rad",
        ranges::SHOULDER_FLEXION.0,
        ranges::SHOULDER_FLEXION.1,
        "Upper-arm flexion about -y at the shoulder joint centre (0 = hanging vertically); continued between communication points with shoulder.flexion_velocity and shoulder.flexion_acceleration",
        |i| i.shoulder_flexion,
        |i, v| i.shoulder_flexion = v,
    );
    let (w, dw) = (
        upper_arm::MAX_SHOULDER_FLEXION_VELOCITY,
        upper_arm::MAX_SHOULDER_FLEXION_ACCELERATION,
    );
    t.input(
        "shoulder.flexion_velocity",
        "rad/s",
        -w,
        w,
        "Rate of shoulder.flexion (its inertial effects and the biarticular muscles' speed)",
        |i| i.shoulder_flexion_velocity,
        |i, v| i.shoulder_flexion_velocity = v,
    );
    t.input(
        "shoulder.flexion_acceleration",
        "rad/s2",
        -dw,
        dw,
        "Acceleration of shoulder.flexion (its inertial effects)",
        |i| i.shoulder_flexion_acceleration,
        |i, v| i.shoulder_flexion_acceleration = v,
    );
    t.input(
        "cocontraction",
        "1",
        0.0,
        1.0,
        "Co-contraction (bracing) level added to every muscle's excitation",
        |i| i.cocontraction,
        |i, v| i.cocontraction = v,
    );

    // ---- Outputs ----
    use RealAccess::{MuscleOutput, Output, StateOutput};
    t.output(
        "elbow.angle",
        "rad",
        "Elbow flexion angle (0 = full extension)",
        StateOutput(|s| s.elbow_angle),
    );
    t.output(
        "elbow.velocity",
        "rad/s",
        "Elbow flexion velocity",
        StateOutput(|s| s.elbow_velocity),
    );
    t.output(
        "forearm.angle",
        "rad",
        "Pronation angle (+ pronation, - supination)",
        StateOutput(|s| s.forearm_angle),
    );
    t.output(
        "forearm.velocity",
        "rad/s",
        "Pronation velocity",
        StateOutput(|s| s.forearm_velocity),
    );
    for muscle in MuscleId::ALL {
        let k = muscle.index();
        t.output(
            &format!("activation.{}", muscle.name()),
            "1",
            &format!("Active state of {} (0-1)", muscle.name()),
            MuscleOutput(|o| &o.activation, k),
        );
    }
    for muscle in MuscleId::ALL {
        let k = muscle.index();
        t.output(&format!("excitation.{}", muscle.name()), "1",
            &format!("Controller command (excitation) of {} before neural delay and activation dynamics (0-1)", muscle.name()),
            MuscleOutput(|o| &o.excitation, k));
    }
    for muscle in MuscleId::ALL {
        let k = muscle.index();
        t.output(
            &format!("force.{}", muscle.name()),
            "N",
            &format!("Tension of {} along its path", muscle.name()),
            MuscleOutput(|o| &o.force, k),
        );
    }
    t.output(
        "hand.position.x",
        "m",
        "Hand centre relative to the elbow, world x",
        Output(|o| o.hand_position[0]),
    );
    t.output(
        "hand.position.y",
        "m",
        "Hand centre relative to the elbow, world y",
        Output(|o| o.hand_position[1]),
    );
    t.output(
        "hand.position.z",
        "m",
        "Hand centre relative to the elbow, world z",
        Output(|o| o.hand_position[2]),
    );
    t.output(
        "controller.elbow.output",
        "1",
        "Elbow PID signal, clamped to [-1, 1]",
        Output(|o| o.controller_elbow_output),
    );
    t.output(
        "controller.forearm.output",
        "1",
        "Pronation PID signal, clamped to [-1, 1]",
        Output(|o| o.controller_forearm_output),
    );
    let reaction_force: [(&str, OutputGetter); 3] = [
        ("x", |o| o.elbow_reaction_force[0]),
        ("y", |o| o.elbow_reaction_force[1]),
        ("z", |o| o.elbow_reaction_force[2]),
    ];
    for (axis, get) in reaction_force {
        t.output(
            &format!("elbow.reaction.force.{axis}"),
            "N",
            &format!("Force of the forearm, hand and muscles on the upper arm at the elbow centre, world frame, {axis}"),
            Output(get),
        );
    }
    let reaction_moment: [(&str, OutputGetter); 3] = [
        ("x", |o| o.elbow_reaction_moment[0]),
        ("y", |o| o.elbow_reaction_moment[1]),
        ("z", |o| o.elbow_reaction_moment[2]),
    ];
    for (axis, get) in reaction_moment {
        t.output(
            &format!("elbow.reaction.moment.{axis}"),
            "N.m",
            &format!("Moment of the forearm, hand and muscles on the upper arm about the elbow centre, world frame, {axis}"),
            Output(get),
        );
    }
    t.output(
        "elbow.muscle_moment",
        "N.m",
        "Net moment of the muscles about the elbow flexion axis (+ = flexing), active and passive",
        Output(|o| o.elbow_muscle_moment),
    );
    t.output(
        "shoulder.muscle_moment",
        "N.m",
        "Moment of the biarticular muscles (BIClong, BICshort, TRIlong) about the shoulder flexion axis (+ = flexing), on the upper arm relative to the torso; not in elbow.reaction.*",
        Output(|o| o.shoulder_muscle_moment),
    );
    t.output(
        "forearm.muscle_moment",
        "N.m",
        "Net moment of the muscles about the forearm long axis (+ = pronating), active and passive",
        Output(|o| o.forearm_muscle_moment),
    );

    // ---- Parameters ----
    t.parameter(
        "elbow.angle_start",
        "rad",
        ranges::ELBOW_ANGLE_START,
        "Elbow flexion angle at the start time",
        |p| p.elbow_angle_start,
        |p, v| p.elbow_angle_start = v,
    );
    t.parameter(
        "forearm.angle_start",
        "rad",
        ranges::FOREARM_ANGLE_START,
        "Pronation angle at the start time",
        |p| p.forearm_angle_start,
        |p, v| p.forearm_angle_start = v,
    );
    t.parameter(
        "pid.elbow.kp",
        "1/rad",
        ranges::PID_GAIN,
        "Elbow PID proportional gain",
        |p| p.pid_elbow.kp,
        |p, v| p.pid_elbow.kp = v,
    );
    t.parameter(
        "pid.elbow.ki",
        "1/(rad.s)",
        ranges::PID_GAIN,
        "Elbow PID integral gain",
        |p| p.pid_elbow.ki,
        |p, v| p.pid_elbow.ki = v,
    );
    t.parameter(
        "pid.elbow.kd",
        "s/rad",
        ranges::PID_GAIN,
        "Elbow PID derivative gain",
        |p| p.pid_elbow.kd,
        |p, v| p.pid_elbow.kd = v,
    );
    t.parameter(
        "pid.forearm.kp",
        "1/rad",
        ranges::PID_GAIN,
        "Pronation PID proportional gain",
        |p| p.pid_forearm.kp,
        |p, v| p.pid_forearm.kp = v,
    );
    t.parameter(
        "pid.forearm.ki",
        "1/(rad.s)",
        ranges::PID_GAIN,
        "Pronation PID integral gain",
        |p| p.pid_forearm.ki,
        |p, v| p.pid_forearm.ki = v,
    );
    t.parameter(
        "pid.forearm.kd",
        "s/rad",
        ranges::PID_GAIN,
        "Pronation PID derivative gain",
        |p| p.pid_forearm.kd,
        |p, v| p.pid_forearm.kd = v,
    );
    t.parameter(
        "pid.derivative_filter_time",
        "s",
        ranges::PID_DERIVATIVE_FILTER_TIME,
        "Time constant of the PID derivative filter",
        |p| p.pid_derivative_filter_time,
        |p, v| p.pid_derivative_filter_time = v,
    );
    t.parameter(
        "hand.payload_mass",
        "kg",
        ranges::HAND_PAYLOAD_MASS,
        "Point mass held at the hand centre",
        |p| p.hand_payload_mass,
        |p, v| p.hand_payload_mass = v,
    );
    t.boolean(
        "activation_dynamics.enabled",
        "First-order activation dynamics from excitation to active state (false: the paper's direct setting)",
        |p| p.activation_dynamics_enabled,
        |p, v| p.activation_dynamics_enabled = v,
    );
    t.boolean(
        "controller.adapt_gains",
        "At initialization, scale the feedback gains (kp and ki together, kd apart; both joints alike, then each joint alone) when the linearised closed loop at the start posture would decay slower than 1 1/s (0.3 1/s in the paper's own configuration: paper mode, no delay, no activation dynamics); false: use them as given (a warning says when the loop is unstable or decays slowly)",
        |p| p.controller_adapt_gains,
        |p, v| p.controller_adapt_gains = v,
    );
    t.boolean(
        "controller.check_vehicle_loads",
        "At initialization, also analyse the hold of the start posture under a sustained 1 g braking and a 1 g push (shoulder.acceleration.x -/+9.81 m/s2 added to the start inputs): warn where it grows and, with controller.adapt_gains, require the braking hold to decay too; false: the start posture only (two analyses fewer)",
        |p| p.controller_check_vehicle_loads,
        |p, v| p.controller_check_vehicle_loads = v,
    );
    t.boolean(
        "pid.derivative_filter",
        "Filter the PID derivative term with pid.derivative_filter_time (false: the paper's plain derivative)",
        |p| p.pid_derivative_filter,
        |p, v| p.pid_derivative_filter = v,
    );
    t.boolean(
        "pid.anti_windup",
        "Conditional-integration anti-windup of the PID integral (false: the paper's plain integral)",
        |p| p.pid_anti_windup,
        |p, v| p.pid_anti_windup = v,
    );
    t.parameter(
        "activation_dynamics.activation_time_constant",
        "s",
        ranges::ACTIVATION_TIME_CONSTANT,
        "Activation time constant",
        |p| p.activation_time_constant,
        |p, v| p.activation_time_constant = v,
    );
    t.parameter(
        "activation_dynamics.deactivation_time_constant",
        "s",
        ranges::ACTIVATION_TIME_CONSTANT,
        "Deactivation time constant",
        |p| p.deactivation_time_constant,
        |p, v| p.deactivation_time_constant = v,
    );
    t.parameter(
        "neural_delay",
        "s",
        ranges::NEURAL_DELAY,
        "Neural delay: the muscles receive the controller's command this long after it is sent (a pure time delay; 0 = none)",
        |p| p.neural_delay,
        |p, v| p.neural_delay = v,
    );
    t.parameter(
        "muscle.strength_scale",
        "1",
        ranges::MUSCLE_STRENGTH_SCALE,
        "Factor on every muscle's maximum isometric force",
        |p| p.muscle_strength_scale,
        |p, v| p.muscle_strength_scale = v,
    );
    t.parameter(
        "segment.mass_scale",
        "1",
        ranges::SEGMENT_MASS_SCALE,
        "Factor on forearm and hand mass and inertia",
        |p| p.segment_mass_scale,
        |p, v| p.segment_mass_scale = v,
    );
    t.parameter(
        "solver.step_size",
        "s",
        ranges::SOLVER_STEP_SIZE,
        "Internal step of the RK4 integrator: split into sub-steps where the configuration's stiffness needs them, without neural delay also where a step's local error estimate exceeds 1e-7 rad, and in paper mode behind a delay (with solver.error_control) into sub-steps of at most 0.25 ms",
        |p| p.solver_step_size,
        |p, v| p.solver_step_size = v,
    );
    t.boolean(
        "solver.error_control",
        "Without neural delay, split an internal step into the sub-steps its local error estimate asks for: a step starts with the count the previous one asked for and is redone with more where its estimate exceeds 1e-7 rad; behind a delay, in paper mode, split every step into sub-steps of at most 0.25 ms instead (false: a fixed cost per step, as for a real-time host)",
        |p| p.solver_error_control,
        |p, v| p.solver_error_control = v,
    );
    t.push(
        "controller.mode",
        "How the controller commands the muscles",
        Parameter,
        Fixed,
        Kind::Enumeration(EnumerationAccess {
            type_name: "ControllerMode",
            items: CONTROLLER_MODE_ITEMS,
            get: |p| controller_mode_value(p.controller_mode),
            set: |p, v| match controller_mode_from(v) {
                Some(mode) => {
                    p.controller_mode = mode;
                    true
                }
                None => false,
            },
        }),
    );
    t.push(
        "body.preset",
        "Body size: custom (body.stature, body.mass) or a preset; segments and muscle paths scale with stature, masses and muscle forces with body mass",
        Parameter,
        Fixed,
        Kind::Enumeration(EnumerationAccess {
            type_name: "BodyPreset",
            items: BODY_PRESET_ITEMS,
            get: |p| body_preset_value(p.body_preset),
            set: |p, v| match body_preset_from(v) {
                Some(preset) => {
                    p.body_preset = preset;
                    true
                }
                None => false,
            },
        }),
    );
    t.parameter(
        "body.stature",
        "m",
        ranges::BODY_STATURE,
        "Stature with body.preset = custom: lengths (segments, muscle paths and moment arms, fibre lengths) scale with it",
        |p| p.body_stature,
        |p, v| p.body_stature = v,
    );
    t.parameter(
        "body.mass",
        "kg",
        ranges::BODY_MASS,
        "Body mass with body.preset = custom: segment masses and maximum isometric forces scale with it",
        |p| p.body_mass,
        |p, v| p.body_mass = v,
    );
    t.push(
        "arm.side",
        "Which arm: right, or left (the right arm's mirror image in the x-z plane)",
        Parameter,
        Fixed,
        Kind::Enumeration(EnumerationAccess {
            type_name: "ArmSide",
            items: ARM_SIDE_ITEMS,
            get: |p| arm_side_value(p.arm_side),
            set: |p, v| match arm_side_from(v) {
                Some(side) => {
                    p.arm_side = side;
                    true
                }
                None => false,
            },
        }),
    );
    t.parameter(
        "human.max_excitation",
        "1",
        ranges::HUMAN_MAX_EXCITATION,
        "Human mode: soft upper limit of the voluntary command (the volunteers' EMG peaked at 0.87 of maximum)",
        |p| p.human_max_excitation,
        |p, v| p.human_max_excitation = v,
    );
    t.parameter(
        "human.activation_tracking_time",
        "s",
        ranges::ACTIVATION_TRACKING_TIME,
        "Human mode: time in which the voluntary command brings the internal model's active states to those its servo asks for",
        |p| p.human_activation_tracking_time,
        |p, v| p.human_activation_tracking_time = v,
    );
    t.parameter(
        "human.prediction_time",
        "s",
        ranges::HUMAN_TIME,
        "Human mode: how far ahead the voluntary servo predicts the internal model's motion (activation still to come)",
        |p| p.human_prediction_time,
        |p, v| p.human_prediction_time = v,
    );
    t.parameter(
        "human.servo.elbow.position_gain",
        "1/s",
        ranges::HUMAN_SERVO_GAIN,
        "Human mode, elbow servo: velocity reference per rad of remaining distance near the target",
        |p| p.human_servo_elbow.position_gain,
        |p, v| p.human_servo_elbow.position_gain = v,
    );
    t.parameter(
        "human.servo.elbow.velocity_gain",
        "1/s",
        ranges::HUMAN_SERVO_GAIN,
        "Human mode, elbow servo: acceleration asked per rad/s of velocity error",
        |p| p.human_servo_elbow.velocity_gain,
        |p, v| p.human_servo_elbow.velocity_gain = v,
    );
    t.parameter(
        "human.servo.elbow.flexion_acceleration",
        "rad/s2",
        ranges::HUMAN_ACCELERATION,
        "Human mode, elbow servo: largest acceleration asked in the flexion direction (to start a flexion or stop an extension)",
        |p| p.human_servo_elbow.positive_acceleration,
        |p, v| p.human_servo_elbow.positive_acceleration = v,
    );
    t.parameter(
        "human.servo.elbow.extension_acceleration",
        "rad/s2",
        ranges::HUMAN_ACCELERATION,
        "Human mode, elbow servo: largest acceleration asked in the extension direction",
        |p| p.human_servo_elbow.negative_acceleration,
        |p, v| p.human_servo_elbow.negative_acceleration = v,
    );
    t.parameter(
        "human.servo.elbow.flexion_speed",
        "rad/s",
        ranges::HUMAN_SPEED,
        "Human mode, elbow servo: largest speed asked in the flexion direction",
        |p| p.human_servo_elbow.positive_speed,
        |p, v| p.human_servo_elbow.positive_speed = v,
    );
    t.parameter(
        "human.servo.elbow.extension_speed",
        "rad/s",
        ranges::HUMAN_SPEED,
        "Human mode, elbow servo: largest speed asked in the extension direction (a return is planned to a moderate speed)",
        |p| p.human_servo_elbow.negative_speed,
        |p, v| p.human_servo_elbow.negative_speed = v,
    );
    t.parameter(
        "human.servo.forearm.position_gain",
        "1/s",
        ranges::HUMAN_SERVO_GAIN,
        "Human mode, forearm servo: velocity reference per rad of remaining distance near the target",
        |p| p.human_servo_forearm.position_gain,
        |p, v| p.human_servo_forearm.position_gain = v,
    );
    t.parameter(
        "human.servo.forearm.velocity_gain",
        "1/s",
        ranges::HUMAN_SERVO_GAIN,
        "Human mode, forearm servo: acceleration asked per rad/s of velocity error",
        |p| p.human_servo_forearm.velocity_gain,
        |p, v| p.human_servo_forearm.velocity_gain = v,
    );
    t.parameter(
        "human.servo.forearm.pronation_acceleration",
        "rad/s2",
        ranges::HUMAN_ACCELERATION,
        "Human mode, forearm servo: largest acceleration asked in the pronation direction",
        |p| p.human_servo_forearm.positive_acceleration,
        |p, v| p.human_servo_forearm.positive_acceleration = v,
    );
    t.parameter(
        "human.servo.forearm.supination_acceleration",
        "rad/s2",
        ranges::HUMAN_ACCELERATION,
        "Human mode, forearm servo: largest acceleration asked in the supination direction",
        |p| p.human_servo_forearm.negative_acceleration,
        |p, v| p.human_servo_forearm.negative_acceleration = v,
    );
    t.parameter(
        "human.servo.forearm.pronation_speed",
        "rad/s",
        ranges::HUMAN_SPEED,
        "Human mode, forearm servo: largest speed asked in the pronation direction",
        |p| p.human_servo_forearm.positive_speed,
        |p, v| p.human_servo_forearm.positive_speed = v,
    );
    t.parameter(
        "human.servo.forearm.supination_speed",
        "rad/s",
        ranges::HUMAN_SPEED,
        "Human mode, forearm servo: largest speed asked in the supination direction",
        |p| p.human_servo_forearm.negative_speed,
        |p, v| p.human_servo_forearm.negative_speed = v,
    );
    t.parameter(
        "human.reflex_cocontraction_gain",
        "1",
        ranges::HUMAN_REFLEX_COCONTRACTION_GAIN,
        "Human mode: relative increase of the feedback gains per unit co-contraction",
        |p| p.human_reflex_cocontraction_gain,
        |p, v| p.human_reflex_cocontraction_gain = v,
    );
    t.parameter(
        "human.pid.elbow.kp",
        "1/rad",
        ranges::PID_GAIN,
        "Human mode: elbow feedback proportional gain",
        |p| p.human_pid_elbow.kp,
        |p, v| p.human_pid_elbow.kp = v,
    );
    t.parameter(
        "human.pid.elbow.ki",
        "1/(rad.s)",
        ranges::PID_GAIN,
        "Human mode: elbow feedback integral gain",
        |p| p.human_pid_elbow.ki,
        |p, v| p.human_pid_elbow.ki = v,
    );
    t.parameter(
        "human.pid.elbow.kd",
        "s/rad",
        ranges::PID_GAIN,
        "Human mode: elbow feedback derivative gain",
        |p| p.human_pid_elbow.kd,
        |p, v| p.human_pid_elbow.kd = v,
    );
    t.parameter(
        "human.pid.forearm.kp",
        "1/rad",
        ranges::PID_GAIN,
        "Human mode: pronation feedback proportional gain",
        |p| p.human_pid_forearm.kp,
        |p, v| p.human_pid_forearm.kp = v,
    );
    t.parameter(
        "human.pid.forearm.ki",
        "1/(rad.s)",
        ranges::PID_GAIN,
        "Human mode: pronation feedback integral gain",
        |p| p.human_pid_forearm.ki,
        |p, v| p.human_pid_forearm.ki = v,
    );
    t.parameter(
        "human.pid.forearm.kd",
        "s/rad",
        ranges::PID_GAIN,
        "Human mode: pronation feedback derivative gain",
        |p| p.human_pid_forearm.kd,
        |p, v| p.human_pid_forearm.kd = v,
    );

    // ---- The continuous states and their derivatives (Model Exchange) ----
    for (k, (name, unit, description)) in continuous_states().iter().enumerate() {
        if k >= OUTPUT_STATES {
            t.local(name, unit, description, RealAccess::StateComponent(k));
        }
    }
    for (k, (name, unit, _)) in continuous_states().iter().enumerate() {
        t.local(
            &derivative_name(name),
            derivative_unit(unit),
            &format!("Rate of change of {name}"),
            RealAccess::Derivative(k),
        );
    }
    t.variables
}

/// The first four continuous states are the outputs elbow.angle,
/// elbow.velocity, forearm.angle and forearm.velocity.
pub const OUTPUT_STATES: usize = 4;

/// The continuous states (name, unit, description), in the order of the
/// model's `State::live_components` (every component; see
/// `fmi::CONTINUOUS_STATE_COUNT`).
pub fn continuous_states() -> &'static [(String, &'static str, String)] {
    static STATES: OnceLock<Vec<(String, &'static str, String)>> = OnceLock::new();
    STATES.get_or_init(|| {
        let mut states: Vec<(String, &'static str, String)> = Vec::new();
        let mut add = |name: String, unit: &'static str, description: &str| {
            states.push((name, unit, description.to_string()));
        };
        add("elbow.angle".into(), "rad", "");
        add("elbow.velocity".into(), "rad/s", "");
        add("forearm.angle".into(), "rad", "");
        add("forearm.velocity".into(), "rad/s", "");
        for dof in ["elbow", "forearm"] {
            add(format!("pid.{dof}.error_integral"), "rad.s",
                "Integral of the PID's angle error (state of its I term)");
        }
        for dof in ["elbow", "forearm"] {
            add(format!("pid.{dof}.filtered_error"), "rad",
                "The PID's low-pass filtered angle error (state of its derivative filter)");
        }
        for muscle in MuscleId::ALL {
            add(format!("active_state.{}", muscle.name()), "1",
                "Active state of the muscle, the state of activation dynamics (evolves with activation_dynamics.enabled)");
        }
        for (dof, quantity, unit) in [("elbow", "angle", "rad"), ("elbow", "velocity", "rad/s"),
                                      ("forearm", "angle", "rad"), ("forearm", "velocity", "rad/s")] {
            add(format!("human.model.{dof}.{quantity}"), unit,
                "Human mode: the internal model's predicted motion");
        }
        for dof in ["elbow", "forearm"] {
            add(format!("human.model.{dof}.target_estimate"), "rad",
                "Human mode: the specified angle low-pass filtered (the servo's estimate of its velocity)");
        }
        for muscle in MuscleId::ALL {
            add(format!("human.model.active_state.{}", muscle.name()), "1",
                "Human mode: the internal model's active state of the muscle");
        }
        states
    })
}

/// The name of the derivative variable of state `name`.
pub fn derivative_name(name: &str) -> String {
    format!("der({name})")
}

/// The unit of a state's rate of change.
fn derivative_unit(unit: &str) -> &'static str {
    match unit {
        "rad" => "rad/s",
        "rad/s" => "rad/s2",
        "rad.s" => "rad",
        "1" => "1/s",
        other => panic!("no rate unit for {other}"),
    }
}

/// All variables, in model-description order.
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// Value-reference lookup tables per base type, built once.
struct Index {
    real: Vec<Option<usize>>,
    boolean: Vec<Option<usize>>,
    integer: Vec<Option<usize>>,
}

fn index() -> &'static Index {
    static INDEX: OnceLock<Index> = OnceLock::new();
    INDEX.get_or_init(|| {
        let mut idx = Index {
            real: Vec::new(),
            boolean: Vec::new(),
            integer: Vec::new(),
        };
        for (position, v) in variables().iter().enumerate() {
            let table = match v.kind {
                Kind::Real { .. } => &mut idx.real,
                Kind::Boolean(_) => &mut idx.boolean,
                Kind::Enumeration(_) => &mut idx.integer,
            };
            let vr = v.value_reference as usize;
            if table.len() <= vr {
                table.resize(vr + 1, None);
            }
            table[vr] = Some(position);
        }
        idx
    })
}

fn lookup(table: &[Option<usize>], vr: u32) -> Option<&'static Variable> {
    table
        .get(vr as usize)
        .copied()
        .flatten()
        .map(|i| &variables()[i])
}

/// The Real variable with this value reference.
pub fn real(vr: u32) -> Option<&'static Variable> {
    lookup(&index().real, vr)
}

/// The Boolean variable with this value reference.
pub fn boolean(vr: u32) -> Option<&'static Variable> {
    lookup(&index().boolean, vr)
}

/// The Integer (Enumeration) variable with this value reference.
pub fn integer(vr: u32) -> Option<&'static Variable> {
    lookup(&index().integer, vr)
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

impl Variable {
    /// The start value as written in the model description, from the model's
    /// defaults; None for outputs (calculated).
    pub fn start_value(&self) -> Option<String> {
        let parameters = Parameters::default();
        let inputs = Inputs::default();
        match self.kind {
            Kind::Real { access, .. } => match access {
                RealAccess::Parameter(get, _) => Some(format_real(get(&parameters))),
                RealAccess::Input(get, _) => Some(format_real(get(&inputs))),
                _ => None,
            },
            Kind::Boolean(b) => Some((b.get)(&parameters).to_string()),
            Kind::Enumeration(e) => Some((e.get)(&parameters).to_string()),
        }
    }
}
