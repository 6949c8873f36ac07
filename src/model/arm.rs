//! The simulated arm: parameters, inputs and state, and how they advance.

use std::cell::OnceCell;

use serde::{Deserialize, Serialize};

use super::activation::{activation_rate, excitation_for};
use super::controller::voluntary::TARGET_FILTER_TIME;
use super::controller::{
    describing_excitations, desired_acceleration, excitations, pid_output, planned_acceleration,
    soft_limit, target_velocity, Allocation, DesiredMotion, PidOutput, ServoInput,
};
use super::delay_line::{Command, DelayLine, StageKey};
use super::dynamics::{forearm_axis, gravity_energy, kinetic_energy};
use super::error::{SetupError, StepError};
use super::gain_memo;
use super::inputs::Inputs;
use super::integrator::{local_error_estimate, nan_max, next_step_end, rk4_step_from};
use super::joint::PassiveJoint;
use super::muscle::{muscles, MuscleProperties, PathGeometry, MUSCLE_COUNT};
use super::musculoskeletal::{response, response_with, ExternalLoads, JointMotion, MuscleStates};
use super::outputs::Outputs;
use super::parameters::{ranges, ControllerMode, Parameters};
use super::reaction::{elbow_reaction, ForearmMotion};
use super::segments::SegmentInertia;
use super::stability::{analyse, analyse_below_with_oscillations, GROWTH_RESOLUTION};
use super::state::State;
use super::step_stiffness::{self, StepStiffness};
use super::upper_arm::UpperArmMotion;

/// The slowest decay (1/s) of the linearised closed loop at the start
/// posture for which the given feedback gains are kept: 1 1/s, so that a
/// perturbed hold has settled to the stability grid's 0.005 rad within its
/// 1.5 s; except in paper mode without physiology (no neural delay, no
/// activation dynamics: the paper's own configuration), whose gains were
/// tuned on the paper's experiments and are kept down to 0.3 1/s, as a
/// higher demand would change them where the paper's figures were met.
pub fn required_decay_rate(parameters: &Parameters) -> f64 {
    if is_paper_as_tuned(parameters) {
        0.3
    } else {
        1.0
    }
}

/// History (s) kept beyond one neural delay for a host that integrates the
/// state itself (Model Exchange): its steps are not the solver grid, and the
/// interpolation reaches two records back, so the margin is far above a
/// step a solver takes while the command changes.
const CONTINUOUS_HISTORY_MARGIN: f64 = 0.1;

/// Paper mode without physiology (no neural delay, no activation
/// dynamics): the paper's own configuration, whose gains were tuned on its
/// experiments.
fn is_paper_as_tuned(parameters: &Parameters) -> bool {
    parameters.controller_mode == ControllerMode::Paper
        && parameters.neural_delay == 0.0
        && !parameters.activation_dynamics_enabled
}

/// Candidate factors (proportional and integral, derivative) on the
/// feedback gains that `controller.adapt_gains` tries, per mode: human
/// mode's gains are near right and are tuned either way; the paper's gains
/// were set for instantaneous muscles and only come down.
/// Tried in this order (the ones the posture grid needs most often first);
/// the first that decays at [`required_decay_rate`] is taken, else the best.
const HUMAN_FACTORS: [(f64, f64); 16] = [
    (2.0, 1.0),
    (0.5, 0.5),
    (1.0, 0.5),
    (0.5, 1.0),
    (2.0, 0.5),
    (1.0, 2.0),
    (2.0, 2.0),
    (0.25, 0.5),
    (0.25, 1.0),
    (0.5, 2.0),
    (0.25, 2.0),
    (1.0, 4.0),
    (2.0, 4.0),
    (0.5, 4.0),
    (0.25, 4.0),
    (4.0, 1.0),
];
/// The paper's last four are for the postures where its stiff pronation
/// loop (kp 40) meets a 50 ms delay (pronation −1 rad, elbow 0.2 or 2.2
/// rad, no payload or co-contraction): scaling both DOFs' gains by 1/32
/// still grows at 4.5–5 1/s there, 1/64 on kp/ki with 1/32 on kd decays
/// at 0.22 1/s (elbow 0.2 rad), 1/128 at 0.17–0.20 1/s.
const PAPER_FACTORS: [(f64, f64); 16] = [
    (0.5, 0.5),
    (0.25, 0.25),
    (0.125, 0.25),
    (0.125, 0.125),
    (0.0625, 0.125),
    (0.0625, 0.0625),
    (0.03125, 0.125),
    (0.03125, 0.0625),
    (0.015625, 0.0625),
    (0.015625, 0.125),
    (0.25, 0.5),
    (0.5, 1.0),
    (0.015625, 0.03125),
    (0.015625, 0.015625),
    (0.0078125, 0.03125),
    (0.0078125, 0.015625),
];

/// Share of the voluntary command's limit over which it bends (soft limit).
pub const MAX_EXCITATION_KNEE: f64 = 0.25;
/// Width of the bracket (of the PID output range −1…1) at which the start
/// equilibrium's 1-D searches stop: 2⁻⁴⁰ of the range, as the bisection
/// they replace reached.
const EQUILIBRIUM_RESOLUTION: f64 = 2.0 / 1_099_511_627_776.0;
/// Most steps of one such search (each halves the bracket at least every
/// third step, so 3 × 40 always suffice).
const EQUILIBRIUM_SEARCH_STEPS: usize = 120;
/// Most Gauss–Seidel sweeps over the two DOFs of that search; it stops
/// when a sweep moves neither output by more than [`EQUILIBRIUM_TOLERANCE`]
/// (the coupling between the joints' outputs sets the rate: 6 sweeps left
/// a start acceleration of 0.03 rad/s² at some postures).
const EQUILIBRIUM_SWEEPS: usize = 40;
/// Change of a PID output (of the range −1…1) below which a sweep has
/// converged: near the bisection's resolution.
const EQUILIBRIUM_TOLERANCE: f64 = 1e-11;

/// Largest phase ω·h of the end stops' oscillation in one RK4 step (rad):
/// well inside RK4's stability limit (2.8) and accurate enough in an impact.
const MAX_STIFF_PHASE_PER_STEP: f64 = 0.5;
/// Joint acceleration (rad/s²) of a settled start beyond which the muscles
/// do not hold it (a settled hold is at rest within rounding, far below;
/// 1e-3 rad/s² moves a joint 1.25e-4 rad in 0.5 s, about what point 3 of
/// issue 10 allows).
const UNHELD_ACCELERATION: f64 = 1e-3;
/// Step (rad) of [`Arm::rest_posture`]'s scan for a held angle, its
/// bisections after it (0.01 rad / 2^20 ≈ 1e-8 rad), and its sweeps over
/// the joints at most.
const REST_POSTURE_SCAN: f64 = 0.01;
const REST_POSTURE_BISECTIONS: usize = 20;
const REST_POSTURE_SWEEPS: usize = 3;
/// Most sub-steps one internal step is split into.
const MAX_SUBSTEPS: usize = step_stiffness::MAX_SUBSTEPS as usize;
/// Largest local error (rad, [`local_error_estimate`]) an internal step of
/// a configuration without neural delay accepts before it is redone with
/// the sub-steps the estimate asks for. Chosen on the solver-accuracy runs
/// (`validation.convergence`: both angles within 1e-5 rad of a 100× finer
/// step): 1e-7 meets it in both paper modes without delay, where the
/// paper's bang-bang control stops a 28 rad/s pronation within 5 ms.
const MAX_LOCAL_ERROR: f64 = 1.0e-7;
/// Widest RK4 sub-step (s) of paper mode behind a neural delay, with
/// `solver.error_control`. The paper's PID puts corners in the command
/// (its output clamp, the excitation clamps), where RK4 loses its order,
/// and behind a delay the sub-steps cannot follow a local error estimate
/// (each stage receives what the same stage of the step one delay earlier
/// sent, so every step needs the same sub-steps): the sub-step is fixed
/// instead. Chosen on the solver-accuracy runs (`validation.convergence`:
/// at 0.5 ms paper + physiology missed 1e-5 rad in three of them, by up to
/// 2.8e-5; at 0.25 ms its worst is 6.3e-6). Human mode meets 1e-5 rad at
/// the default 0.5 ms step and is not split.
const PAPER_DELAYED_MAX_SUBSTEP: f64 = 0.25e-3;
/// Most sub-steps the local error control asks for (beyond those the
/// stiffness needs).
const MAX_ACCURACY_SUBSTEPS: usize = 16;
/// Margin on the sub-step factor a rejected step's error estimate asks for.
const GROWTH_MARGIN: f64 = 1.2;
/// Difference (1) between an active state the voluntary command reaches in
/// the tracking time and the one asked, beyond which the command is at a
/// limit and the servo plans again (rounding lies far below it).
const PLAN_SHORTFALL: f64 = 1e-12;
/// Plans of the voluntary command per evaluation at most: the first, and
/// one with the shortfall of muscles at a limit (a third changed the fast
/// flexion's pronation by 1e-4 rad).
const PLAN_PASSES: usize = 2;
/// Postures (elbow, pronation; rad) besides the start posture at which the
/// step stiffness is probed: mid-range, and flexed in supination, where
/// neither pronation muscle group saturates.
const STIFFNESS_PROBES: [(f64, f64); 2] = [(1.2, 0.0), (0.4, -1.0)];
/// Elbow angles (rad) at which [`Arm::growth_over_elbow_range`] analyses
/// holds with the gains in force: the stability grid's range of elbow
/// postures (0.2–2.2 rad), in 0.5 rad steps.
pub const RANGE_ELBOW_ANGLES: [f64; 5] = [0.2, 0.7, 1.2, 1.7, 2.2];

/// The physical constants of one arm, derived from its parameters (the
/// muscles' paths taken with the upper arm hanging; the biarticular ones
/// follow `shoulder.flexion` as it moves, in [`PathGeometry`]).
#[derive(Debug, Clone)]
pub struct Physics {
    /// The muscles, and their paths evaluated together (built from them):
    /// private, so that the two cannot disagree.
    muscles: [MuscleProperties; MUSCLE_COUNT],
    paths: PathGeometry,
    pub segments: SegmentInertia,
    pub elbow_joint: PassiveJoint,
    pub forearm_joint: PassiveJoint,
}

impl Physics {
    /// The cited anatomy, scaled and loaded as the parameters say.
    pub fn new(parameters: &Parameters) -> Self {
        let body = parameters.body_scale();
        let muscles = muscles().map(|m| m.scaled(&body));
        Physics {
            muscles,
            paths: PathGeometry::new(&muscles),
            segments: SegmentInertia::of_body(
                &body,
                parameters.segment_mass_scale,
                parameters.hand_payload_mass,
            ),
            elbow_joint: PassiveJoint::elbow(),
            forearm_joint: PassiveJoint::forearm(),
        }
    }

    /// The nine muscles, in [`crate::model::MuscleId::ALL`] order.
    pub fn muscles(&self) -> &[MuscleProperties; MUSCLE_COUNT] {
        &self.muscles
    }

    /// The muscles' paths, evaluated together.
    pub fn paths(&self) -> &PathGeometry {
        &self.paths
    }
}

/// Everything needed to continue a simulation exactly (of an arm whose
/// joints were not replaced with [`Arm::set_joints`]): what an FMU state holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmSnapshot {
    pub parameters: Parameters,
    pub inputs: Inputs,
    pub state: State,
    pub start_time: f64,
    pub time: f64,
    pub anchor_state: State,
    pub anchor_time: f64,
    pub inputs_time: f64,
    pub delay_line: DelayLine,
    pub feedback_scale: FeedbackScale,
    pub step_stiffness: StepStiffness,
    pub anchor_substeps: u32,
}

/// Factors on one joint's feedback gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GainFactors {
    /// Factor on kp and ki.
    pub proportional: f64,
    /// Factor on kd.
    pub derivative: f64,
}

impl GainFactors {
    /// The gains as given.
    pub const ONE: GainFactors = GainFactors {
        proportional: 1.0,
        derivative: 1.0,
    };

    fn is_valid(&self) -> bool {
        self.proportional.is_finite()
            && self.proportional > 0.0
            && self.derivative.is_finite()
            && self.derivative > 0.0
    }

    /// These factors on a joint's gains.
    fn apply(&self, gains: crate::model::PidGains) -> crate::model::PidGains {
        crate::model::PidGains {
            kp: gains.kp * self.proportional,
            ki: gains.ki * self.proportional,
            kd: gains.kd * self.derivative,
        }
    }
}

/// Factors on each joint's feedback gains chosen at initialization (1 unless
/// `controller.adapt_gains` changed them), and the growth rate of the
/// linearised closed loop at the start posture with them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeedbackScale {
    /// Factors on the elbow's gains.
    pub elbow: GainFactors,
    /// Factors on the forearm's (pronation/supination) gains.
    pub forearm: GainFactors,
    /// Largest real part of the closed loop's eigenvalues (1/s).
    pub growth_rate: f64,
    /// The growth rate with the gains as given.
    pub given_growth_rate: f64,
    /// The growth rates (1/s) with the chosen gains holding the start
    /// posture under a sustained 1 g fore-aft vehicle load added to the
    /// start inputs: braking (`shoulder.acceleration.x` −g) and a push (+g)
    /// ([`FORE_AFT_LOADS`]). `controller.adapt_gains` asks the braking one
    /// to decay too (outside the paper's own configuration); both are
    /// warned about when they grow.
    pub fore_aft_growth_rates: [f64; 2],
}

/// Where the arm comes to rest when the muscles cannot hold its start
/// posture ([`Arm::rest_posture`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestPosture {
    /// Elbow flexion (rad).
    pub elbow_angle: f64,
    /// Pronation (rad).
    pub forearm_angle: f64,
    /// A joint found no held angle and rests against the end of its range.
    pub at_range_end: bool,
}

/// The sustained fore-aft vehicle loads (m/s², added to
/// `shoulder.acceleration.x`) under which initialization also analyses the
/// hold: a 1 g braking and a 1 g push. The start analysis does not see the
/// loaded hold, whose equilibrium and muscle states differ: with a 35 ms
/// delay a relaxed occupant holding the elbow at 60° decays at 1.3 1/s
/// unloaded but grows at 0.18 1/s under the braking.
pub const FORE_AFT_LOADS: [f64; 2] = [-super::GRAVITY, super::GRAVITY];

impl FeedbackScale {
    /// The gains as given, not analysed.
    pub const GIVEN: FeedbackScale = FeedbackScale {
        elbow: GainFactors::ONE,
        forearm: GainFactors::ONE,
        growth_rate: f64::NAN,
        given_growth_rate: f64::NAN,
        fore_aft_growth_rates: [f64::NAN; 2],
    };

    fn is_valid(&self) -> bool {
        self.elbow.is_valid() && self.forearm.is_valid()
    }

    /// Whether the gains are used as given.
    pub fn is_given(&self) -> bool {
        self.elbow == GainFactors::ONE && self.forearm == GainFactors::ONE
    }

    /// The factors in words, for messages.
    pub fn describe(&self) -> String {
        let one = |f: &GainFactors| format!("kp, ki x {}, kd x {}", f.proportional, f.derivative);
        if self.elbow == self.forearm {
            one(&self.elbow)
        } else {
            format!("elbow {}; forearm {}", one(&self.elbow), one(&self.forearm))
        }
    }
}

/// The forearm with its muscles and controller.
#[derive(Debug, Clone)]
pub struct Arm {
    parameters: Parameters,
    physics: Physics,
    inputs: Inputs,
    state: State,
    start_time: f64,
    time: f64,
    /// The state at `anchor_time`, the last grid point (or input change, or
    /// such a change's arrival one delay later) at or before `time`;
    /// `state` is one RK4 step from it. Steps always start from the anchor,
    /// so a host's communication points between grid points do not change
    /// the trajectory.
    anchor_state: State,
    anchor_time: f64,
    /// Sub-steps the local error control expects the next step from the
    /// anchor to need (1 with a neural delay or without the control): what
    /// the last grid step's error estimate asked for, but at least half the
    /// count expected of that step. A run of steps that need
    /// sub-steps (a fast stretch of the paper's bang-bang control) pays
    /// for a rejected try once, not at every step. It moves only with the
    /// anchor, so a host's communication points do not change it.
    anchor_substeps: u32,
    /// When the upper arm's motion (its three inputs) was last set: it
    /// continues from there ([`UpperArmMotion::after`]).
    inputs_time: f64,
    /// The controller's commands of the last neural delay, recorded at the
    /// start of every internal step.
    delay_line: DelayLine,
    /// Factors on the feedback gains (see [`FeedbackScale`]).
    feedback_scale: FeedbackScale,
    /// Sub-steps every internal step is split into for the configuration's
    /// fastest modes ([`crate::model::step_stiffness`]).
    step_stiffness: StepStiffness,
    /// The outputs at (`time`, `state`), computed on first request after a
    /// change (a host that reads only the angles never pays for them).
    outputs: OnceCell<Outputs>,
    /// The rates at the end of the last internal step, evaluated for its
    /// error estimate; the next step starts there and reuses them.
    end_evaluation: Option<EndEvaluation>,
    /// Amplitude (of an oscillation of a muscle's command, 0–1) at which
    /// the stability analysis sees the excitation clamps (0: the exact
    /// clamps; see
    /// [`crate::model::controller::muscle_roles::describing_excitations`]).
    describing_amplitude: f64,
}

/// What [`Arm::substeps_from`] gives: the state at the end, the last
/// sub-step's fourth stage rate, and the largest local error estimate of
/// the sub-steps before it (rad).
struct SubstepRun {
    end: State,
    last_stage: State,
    interior_error: f64,
}

/// The rate function's value at the end of an internal step, and what it
/// was evaluated with beyond the parameters and the joints (any change of
/// those discards it).
#[derive(Debug, Clone)]
struct EndEvaluation {
    time: f64,
    state: State,
    inputs: Inputs,
    inputs_time: f64,
    rate: State,
    command: Command,
}

impl Arm {
    /// An arm at its start posture at `start_time`, at rest: the controller's
    /// states (integrators, filters, activations, internal model, delay line)
    /// are those of the static equilibrium of that posture under the start
    /// inputs (see `Arm::settle`).
    pub fn new(parameters: Parameters, inputs: Inputs, start_time: f64) -> Result<Arm, SetupError> {
        parameters.validate()?;
        inputs.validate()?;
        let mut physics = Physics::new(&parameters);
        physics.paths.hold_shoulder_at(inputs.shoulder_flexion);
        let capacity = delay_line_capacity(&parameters);
        let mut arm = Arm {
            parameters,
            physics,
            inputs,
            state: State::zero(),
            start_time,
            time: start_time,
            anchor_state: State::zero(),
            anchor_time: start_time,
            anchor_substeps: 1,
            inputs_time: start_time,
            delay_line: DelayLine::settled(start_time, Command::default(), capacity),
            feedback_scale: FeedbackScale::GIVEN,
            step_stiffness: StepStiffness::NONE,
            outputs: OnceCell::new(),
            end_evaluation: None,
            describing_amplitude: 0.0,
        };
        arm.settle();
        arm.check_finite()?;
        Ok(arm)
    }

    /// [`Arm::new`], then the stability analysis of the closed loop holding
    /// the start posture ([`crate::model::stability`]; where the muscles
    /// cannot hold it, the posture the arm comes to rest at,
    /// [`Arm::rest_posture`]): with
    /// `controller.adapt_gains`, when the loop with the given feedback gains
    /// decays slower than [`required_decay_rate`] (or grows), the mode's
    /// candidate factors on kp/ki and on kd are tried in turn, first on both
    /// joints alike, then on the elbow's and then on the forearm's gains
    /// alone; the first that decays fast enough (else the best: where a
    /// pass's best decays too slowly, or grows slower than
    /// [`GROWTH_RESOLUTION`], among those within
    /// [`GROWTH_RESOLUTION`] of the least growth, the one whose oscillations
    /// die out fastest, [`oscillation_growth`](crate::model::stability::oscillation_growth)) is applied, and the arm is
    /// settled again with them. Each candidate costs one
    /// settling and one analysis (a few ms); a configuration initialized
    /// before in the process reuses its choice ([`gain_memo`]).
    pub fn initialized(
        parameters: Parameters,
        inputs: Inputs,
        start_time: f64,
    ) -> Result<Arm, SetupError> {
        // The analysis is of holding the start posture (its equilibrium):
        // with a specified angle elsewhere the arm is not at rest to
        // linearise about, and the hold is what the gains must manage.
        let holding_inputs = Inputs {
            elbow_target: parameters.elbow_angle_start,
            forearm_target: parameters.forearm_angle_start,
            ..inputs
        };
        let memo_key = gain_memo::key(&parameters, &holding_inputs, start_time);
        if let Some((best, stiffness)) = gain_memo::recall(&memo_key) {
            let mut arm = Arm::with_feedback_scale(parameters, inputs, start_time, best)?;
            arm.step_stiffness = stiffness;
            arm.reserve_delay_line();
            return Ok(arm);
        }
        let mut arm = Arm::new(parameters.clone(), holding_inputs, start_time)?;
        // Where the muscles cannot hold the start posture, the arm comes to
        // rest elsewhere (a joint sags until a PID output at its limit, or
        // a saturated muscle, holds it): the gains must manage that hold.
        // Linearised at the start, which is no equilibrium, the analysis
        // saw a wound-up integral's neutral mode and chose gains that left
        // the rest posture in a limit cycle.
        // (Where that search or hold fails, the start is analysed, as
        // before it.)
        // (`arm` holds the start already: its accelerations are the ones
        // `rest_posture` would settle another arm for.)
        if let Ok(Some(rest)) = arm.rest_posture_from(arm.accelerations()) {
            if let Ok(resting) = arm.holding(rest.elbow_angle, rest.forearm_angle) {
                arm = resting;
            }
        }
        let (analysed_parameters, holding_inputs) = (arm.parameters.clone(), arm.inputs);
        let required = required_decay_rate(&parameters);
        // A loop that grows already is ranked by its exact growth, a lower
        // bound of the full analysis's (in the same tier as those that
        // decay too slowly by the full analysis): the describing functions
        // (paper mode) are left out there, as they could only find it
        // growing faster. (Not below the required decay: among loops that
        // decay too slowly, the describing functions pick the one that
        // holds; ranked by their exact decay, the grid lost the postures
        // they had won.) What is reported is the full analysis (below).
        // Where the start decays, but too slowly: the growth of its
        // oscillations ([`oscillation_growth`]) breaks ties (only the
        // search reads it).
        // (Growing slower than the analysis resolves counts as too slow:
        // the describing functions can couple a wound-up integral weakly,
        // and ranked by a growth of 1e-5 1/s the search chose by noise.)
        let too_slow = |growth: f64| growth < GROWTH_RESOLUTION && growth + required >= 0.0;
        let search_wants_oscillations =
            |growth: f64| parameters.controller_adapt_gains && too_slow(growth);
        let (given, given_oscillation) =
            analyse_below_with_oscillations(&arm, GROWTH_RESOLUTION, search_wants_oscillations);
        let given = given.growth_rate;
        // Outside the paper's own configuration the hold must also decay
        // under a sustained 1 g braking ([`FORE_AFT_LOADS`]): the loaded
        // hold's loop can grow where the start's decays.
        let check_braking =
            parameters.controller_check_vehicle_loads && !is_paper_as_tuned(&parameters);
        let braking_growth = |scale: FeedbackScale| -> f64 {
            if !check_braking {
                return f64::NAN;
            }
            Arm::growth_under_load(
                &analysed_parameters,
                holding_inputs,
                FORE_AFT_LOADS[0],
                start_time,
                scale,
            )
        };
        // The rank of a choice from its start growth and its braking hold's
        // growth (1/s): negative = acceptable (the start decays at the
        // required rate and, where checked, the braking hold decays). Not
        // acceptable: first those whose start is, by their braking growth;
        // then the others by their start growth alone (as without the
        // braking check); a failed analysis last.
        let rank = |growth: f64, braking: f64| -> f64 {
            let start = growth + required;
            if !growth.is_finite() {
                f64::INFINITY
            } else if start >= 0.0 {
                start + 1e3
            } else if !check_braking {
                start
            } else if braking.is_finite() {
                braking.min(999.0)
            } else {
                999.0
            }
        };
        let mut best = FeedbackScale {
            growth_rate: given,
            given_growth_rate: given,
            ..FeedbackScale::GIVEN
        };
        best.fore_aft_growth_rates[0] = braking_growth(best);
        let mut best_oscillation = given_oscillation;
        let decays_enough = rank(given, best.fore_aft_growth_rates[0]) < 0.0;
        if arm.parameters.controller_adapt_gains && !decays_enough {
            let factors: &[(f64, f64)] = match arm.parameters.controller_mode {
                ControllerMode::Human => &HUMAN_FACTORS,
                ControllerMode::Paper => &PAPER_FACTORS,
            };
            let factor = |&(proportional, derivative): &(f64, f64)| GainFactors {
                proportional,
                derivative,
            };
            // Tries the factors in turn; keeps the best by rank, stops at
            // the first that is acceptable. Where the best of a pass decays
            // too slowly (none decays fast enough), those whose decay the analysis
            // does not tell apart from the best's ([`GROWTH_RESOLUTION`])
            // are told apart by how fast their oscillations die out
            // ([`oscillation_growth`]): the slowest mode is often a real
            // one that a perturbation barely excites.
            let mut search = |candidates: &mut dyn Iterator<Item = (GainFactors, GainFactors)>,
                              best: &mut FeedbackScale,
                              best_oscillation: &mut f64,
                              least_too_slow: &mut f64| {
                let mut too_slow_ones = vec![(*best, *best_oscillation)];
                if too_slow(best.growth_rate) {
                    *least_too_slow = least_too_slow.min(best.growth_rate);
                }
                for (elbow, forearm) in candidates {
                    if rank(best.growth_rate, best.fore_aft_growth_rates[0]) < 0.0 {
                        return;
                    }
                    // The best so far is analysed already (the given gains
                    // at first, a pass's result in the later passes).
                    if (elbow, forearm) == (best.elbow, best.forearm) {
                        continue;
                    }
                    let candidate = FeedbackScale {
                        elbow,
                        forearm,
                        ..*best
                    };
                    arm.feedback_scale = candidate;
                    arm.settle();
                    let (growth, oscillation) =
                        analyse_below_with_oscillations(&arm, GROWTH_RESOLUTION, too_slow);
                    let growth = growth.growth_rate;
                    // The braking hold matters only where the start decays
                    // fast enough.
                    let braking = if growth < -required {
                        braking_growth(candidate)
                    } else {
                        f64::NAN
                    };
                    let analysed = FeedbackScale {
                        elbow,
                        forearm,
                        growth_rate: growth,
                        fore_aft_growth_rates: [braking, f64::NAN],
                        ..*best
                    };
                    if too_slow(growth) {
                        too_slow_ones.push((analysed, oscillation));
                        *least_too_slow = least_too_slow.min(growth);
                    }
                    if rank(growth, braking) < rank(best.growth_rate, best.fore_aft_growth_rates[0])
                    {
                        *best = analysed;
                        *best_oscillation = oscillation;
                    }
                }
                if too_slow(best.growth_rate) {
                    // From the least growth of every pass (a chain of ties
                    // must not drift away from it).
                    let reach = *least_too_slow + GROWTH_RESOLUTION;
                    if let Some((chosen, oscillation)) = too_slow_ones
                        .into_iter()
                        .filter(|(scale, oscillation)| {
                            scale.growth_rate <= reach && oscillation.is_finite()
                        })
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                    {
                        *best = chosen;
                        *best_oscillation = oscillation;
                    }
                }
            };
            // The same factors on both joints first; then, from the best of
            // those, each joint's alone (a loop may be limited by one joint:
            // the elbow under a load far from hanging, the pronation behind
            // a long delay).
            let mut least_too_slow = f64::INFINITY;
            search(
                &mut factors.iter().map(|f| (factor(f), factor(f))),
                &mut best,
                &mut best_oscillation,
                &mut least_too_slow,
            );
            let forearm = best.forearm;
            search(
                &mut factors.iter().map(|f| (factor(f), forearm)),
                &mut best,
                &mut best_oscillation,
                &mut least_too_slow,
            );
            let elbow = best.elbow;
            search(
                &mut factors.iter().map(|f| (elbow, factor(f))),
                &mut best,
                &mut best_oscillation,
                &mut least_too_slow,
            );
        }
        // Growth rates ranked by the exact analysis alone (they grow) are
        // reported by the full one.
        let mut full_growth = |scale: FeedbackScale| {
            arm.feedback_scale = scale;
            arm.settle();
            analyse(&arm).growth_rate
        };
        // (Below GROWTH_RESOLUTION the growth rates are the full analysis's:
        // that is the cutoff the search used.)
        if best.given_growth_rate >= GROWTH_RESOLUTION {
            best.given_growth_rate = full_growth(FeedbackScale::GIVEN);
        }
        if best.growth_rate >= GROWTH_RESOLUTION {
            // The given gains kept: their full analysis is the one above.
            best.growth_rate = if best.is_given() {
                best.given_growth_rate
            } else {
                full_growth(best)
            };
        }
        let mut arm = Arm::with_feedback_scale(parameters, inputs, start_time, best)?;
        // Both loads with the chosen gains (the braking one is known
        // already where the search analysed it), holding the posture the
        // search analysed.
        let chosen = best;
        for (rate, load) in best.fore_aft_growth_rates.iter_mut().zip(FORE_AFT_LOADS) {
            if rate.is_nan() && arm.parameters.controller_check_vehicle_loads {
                *rate = Arm::growth_under_load(
                    &analysed_parameters,
                    holding_inputs,
                    load,
                    start_time,
                    chosen,
                );
            }
        }
        arm.feedback_scale = best;
        arm.step_stiffness = arm.survey_step_stiffness()?;
        arm.reserve_delay_line();
        gain_memo::remember(memo_key, (best, arm.step_stiffness));
        Ok(arm)
    }

    /// Room in the delay line for the records of the chosen sub-steps (each
    /// records its start and its stages), so that stepping does not
    /// allocate (without delay nothing is recorded: see
    /// [`Arm::substeps_from`]); also after a restored snapshot.
    fn reserve_delay_line(&mut self) {
        let substeps = self.fixed_substeps();
        self.delay_line
            .reserve(delay_line_capacity(&self.parameters) * substeps);
    }

    /// The growth rate (1/s) of the linearised loop holding each of
    /// [`RANGE_ELBOW_ANGLES`] (at the start's pronation, under the start
    /// inputs) with this arm's feedback gains, factors included: the gains
    /// are chosen for the start posture, and where a host then specifies
    /// another elbow angle the hold there is another loop (the muscles'
    /// moment arms and capacity, gravity's slope). NaN where a hold fails
    /// to settle. Paper mode behind a 25 ms delay, adapted at 0.3 rad, grows
    /// at about 14 1/s holding 1.2 rad.
    pub fn growth_over_elbow_range(&self) -> [(f64, f64); RANGE_ELBOW_ANGLES.len()] {
        RANGE_ELBOW_ANGLES.map(|elbow| {
            let growth = match self.holding(elbow, self.parameters.forearm_angle_start) {
                Ok(held) => analyse(&held).growth_rate,
                Err(_) => f64::NAN,
            };
            (elbow, growth)
        })
    }

    /// This arm's configuration and feedback gains (factors included),
    /// started and settled holding (`elbow`, `forearm`) (rad) under the
    /// start inputs, with the specified angles there.
    fn holding(&self, elbow: f64, forearm: f64) -> Result<Arm, SetupError> {
        let parameters = Parameters {
            elbow_angle_start: elbow,
            forearm_angle_start: forearm,
            ..self.parameters.clone()
        };
        let inputs = Inputs {
            elbow_target: elbow,
            forearm_target: forearm,
            ..self.inputs
        };
        Arm::with_feedback_scale(parameters, inputs, self.start_time, self.feedback_scale)
    }

    /// True when the muscles hold the start posture under the start
    /// inputs, the specified angles there: settled, neither joint
    /// accelerates by more than 1e-3 rad/s².
    pub fn holds_start(&self) -> Result<bool, SetupError> {
        let (elbow, forearm) = self.start_accelerations()?;
        Ok(is_held(elbow) && is_held(forearm))
    }

    /// The joint accelerations (rad/s²) of an arm settled holding the start
    /// posture under the start inputs.
    fn start_accelerations(&self) -> Result<(f64, f64), SetupError> {
        let p = &self.parameters;
        Ok(self
            .holding(p.elbow_angle_start, p.forearm_angle_start)?
            .accelerations())
    }

    /// The joint accelerations (rad/s²) at this arm's state: zero within
    /// rounding where it is settled in a posture the muscles hold.
    fn accelerations(&self) -> (f64, f64) {
        let rate = self.rates(self.time, &self.state, None);
        (rate.elbow_velocity, rate.forearm_velocity)
    }

    /// Where the arm comes to rest when the muscles cannot hold the start
    /// posture under the start inputs, the specified angles there (a PID
    /// output or an excitation at its limit, a joint still accelerating at
    /// more than 1e-3 rad/s² after settling): each joint that accelerates
    /// is moved the way it accelerates to the first angle where it is held
    /// or its acceleration changes sign (a scan in steps of 0.01 rad, then
    /// bisection), or to the end of its range; the joints are swept again
    /// while one moved (a moved forearm changes the elbow's load). None
    /// where the start posture is held, where the joints that accelerate
    /// are PIDs without integral action (ki = 0: their rest is an offset
    /// this search does not model), and in human mode: its settling is no
    /// fixed point where the voluntary command bends at its soft limit, so
    /// a posture that settles held need not be where the arm rests (with
    /// 20 kg at 90° the search found 0.46 rad, and the arm went to full
    /// extension). Paper mode only, so.
    pub fn rest_posture(&self) -> Result<Option<RestPosture>, SetupError> {
        if self.parameters.controller_mode == ControllerMode::Human {
            return Ok(None);
        }
        self.rest_posture_from(self.start_accelerations()?)
    }

    /// [`Arm::rest_posture`], given the accelerations (elbow, pronation;
    /// rad/s²) of the arm settled holding the start posture.
    fn rest_posture_from(
        &self,
        start_accelerations: (f64, f64),
    ) -> Result<Option<RestPosture>, SetupError> {
        let p = &self.parameters;
        let (elbow, forearm) = start_accelerations;
        if p.controller_mode == ControllerMode::Human || (is_held(elbow) && is_held(forearm)) {
            return Ok(None);
        }
        let start = (p.elbow_angle_start, p.forearm_angle_start);
        let searched = |joint: usize| {
            let gains = if joint == 0 {
                &p.pid_elbow
            } else {
                &p.pid_forearm
            };
            gains.ki > 0.0
        };
        let ranges = [
            self.physics.elbow_joint.range,
            self.physics.forearm_joint.range,
        ];
        let mut rest = RestPosture {
            elbow_angle: start.0,
            forearm_angle: start.1,
            at_range_end: false,
        };
        let mut moved_any = false;
        for _ in 0..REST_POSTURE_SWEEPS {
            let mut moved = false;
            for (joint, range) in ranges.into_iter().enumerate() {
                if !searched(joint) {
                    continue;
                }
                let at = |rest: &RestPosture, angle: f64| {
                    if joint == 0 {
                        (angle, rest.forearm_angle)
                    } else {
                        (rest.elbow_angle, angle)
                    }
                };
                let acceleration = |posture: (f64, f64)| -> Result<f64, SetupError> {
                    let (elbow, forearm) = self.holding(posture.0, posture.1)?.accelerations();
                    Ok(if joint == 0 { elbow } else { forearm })
                };
                let pull = acceleration((rest.elbow_angle, rest.forearm_angle))?;
                if is_held(pull) {
                    continue;
                }
                moved = true;
                // Held, or past the angle where the joint would be.
                let arrived = |a: f64| is_held(a) || a.signum() != pull.signum();
                let end = if pull > 0.0 { range.1 } else { range.0 };
                let mut unheld = [rest.elbow_angle, rest.forearm_angle][joint];
                let mut arrival = None;
                while arrival.is_none() && unheld != end {
                    let next = if pull > 0.0 {
                        (unheld + REST_POSTURE_SCAN).min(end)
                    } else {
                        (unheld - REST_POSTURE_SCAN).max(end)
                    };
                    if arrived(acceleration(at(&rest, next))?) {
                        arrival = Some(next);
                    } else {
                        unheld = next;
                    }
                }
                let angle = match arrival {
                    Some(mut arrival) => {
                        for _ in 0..REST_POSTURE_BISECTIONS {
                            let middle = 0.5 * (unheld + arrival);
                            if arrived(acceleration(at(&rest, middle))?) {
                                arrival = middle;
                            } else {
                                unheld = middle;
                            }
                        }
                        arrival
                    }
                    None => {
                        rest.at_range_end = true;
                        end
                    }
                };
                (rest.elbow_angle, rest.forearm_angle) = at(&rest, angle);
            }
            moved_any |= moved;
            if !moved {
                break;
            }
        }
        Ok(moved_any.then_some(rest))
    }

    /// The growth rate (1/s) holding `holding_inputs` with
    /// `shoulder_acceleration_x` added, with the feedback `scale`; NaN where
    /// that loaded set-up is invalid (the load beyond the accepted
    /// acceleration) or fails to settle: an analysis that failed.
    fn growth_under_load(
        parameters: &Parameters,
        holding_inputs: Inputs,
        shoulder_acceleration_x: f64,
        start_time: f64,
        scale: FeedbackScale,
    ) -> f64 {
        let mut inputs = holding_inputs;
        inputs.shoulder_acceleration[0] += shoulder_acceleration_x;
        match Arm::with_feedback_scale(parameters.clone(), inputs, start_time, scale) {
            Ok(loaded) => analyse(&loaded).growth_rate,
            Err(_) => f64::NAN,
        }
    }

    /// The sub-steps this configuration needs ([`step_stiffness::survey`]),
    /// probed holding the start posture and [`STIFFNESS_PROBES`] (the
    /// controller's loops saturate near the end of the range, which hides
    /// their stiffness there) under the start inputs, each as settled and
    /// with every active state at 1 (the muscles' largest force–velocity
    /// damping). Holding, whatever the start inputs specify: a PID
    /// saturated by a distant target would hide its stiffness (and the
    /// count is remembered with the holding inputs' key).
    fn survey_step_stiffness(&self) -> Result<StepStiffness, SetupError> {
        let start = (
            self.parameters.elbow_angle_start,
            self.parameters.forearm_angle_start,
        );
        let mut arms = Vec::with_capacity(1 + STIFFNESS_PROBES.len());
        for &(elbow, forearm) in std::iter::once(&start).chain(&STIFFNESS_PROBES) {
            arms.push(self.holding(elbow, forearm)?);
        }
        let mut probes = Vec::with_capacity(2 * arms.len());
        for arm in &arms {
            let settled = arm.state;
            let mut activated = settled;
            activated.active_state = [1.0; MUSCLE_COUNT];
            activated.model.active_state = [1.0; MUSCLE_COUNT];
            probes.push((arm, settled));
            probes.push((arm, activated));
        }
        step_stiffness::survey(self.parameters.solver_step_size, &probes)
            .map_err(SetupError::TooStiff)
    }

    /// [`Arm::new`] with the given feedback scale, settled with it.
    fn with_feedback_scale(
        parameters: Parameters,
        inputs: Inputs,
        start_time: f64,
        scale: FeedbackScale,
    ) -> Result<Arm, SetupError> {
        let mut arm = Arm::new(parameters, inputs, start_time)?;
        arm.feedback_scale = scale;
        arm.settle();
        arm.check_finite()?;
        Ok(arm)
    }

    /// The activation above which holding has no reserve: where human
    /// mode's voluntary command starts to bend toward its soft limit, or
    /// 0.95 in paper mode.
    pub fn reserve_limit(&self) -> f64 {
        match self.parameters.controller_mode {
            ControllerMode::Human => self.parameters.human_max_excitation - self.knee(),
            ControllerMode::Paper => 0.95,
        }
    }

    /// The sub-steps this configuration needs for its stiffness (at least;
    /// the end stops may ask for more).
    pub fn step_stiffness(&self) -> &StepStiffness {
        &self.step_stiffness
    }

    /// The sub-steps every internal step of `solver.step_size` is split
    /// into at least: the stiffness count, and in paper mode behind a
    /// neural delay with `solver.error_control` as many as keep each
    /// sub-step within 0.25 ms (`PAPER_DELAYED_MAX_SUBSTEP`).
    pub fn fixed_substeps(&self) -> usize {
        let stiffness = self.step_stiffness.substeps as usize;
        let p = &self.parameters;
        if p.controller_mode == ControllerMode::Paper
            && p.neural_delay > 0.0
            && p.solver_error_control
        {
            let accuracy =
                ceil_beyond_rounding(p.solver_step_size / PAPER_DELAYED_MAX_SUBSTEP) as usize;
            stiffness.max(accuracy.min(MAX_SUBSTEPS))
        } else {
            stiffness
        }
    }

    /// The factors on the feedback gains and the closed loop's growth rate.
    pub fn feedback_scale(&self) -> &FeedbackScale {
        &self.feedback_scale
    }

    /// Puts the arm at rest in its start posture and every controller state
    /// in the static equilibrium there under the current inputs: the
    /// internal model rests at the posture with the active states that hold
    /// it against what it knows (gravity, payload, passive tissue,
    /// co-contraction); the feedback's integrals supply what it does not
    /// (hand loads, the upper arm's acceleration), found by bisection on the
    /// PID outputs; the active states and the delay line carry the resulting
    /// command as if it had been sent forever. A specified angle away from
    /// the start posture then moves the arm from rest.
    fn settle(&mut self) {
        let p = &self.parameters;
        let human = p.controller_mode == ControllerMode::Human;
        let rest = JointMotion::resting(p.elbow_angle_start, p.forearm_angle_start);
        let mut state = State::zero();
        state.elbow_angle = rest.elbow_angle;
        state.forearm_angle = rest.forearm_angle;
        state.model.elbow_angle = rest.elbow_angle;
        state.model.forearm_angle = rest.forearm_angle;
        let (elbow_target, forearm_target) = self.clamped_targets();
        state.model.elbow_target_estimate = elbow_target;
        state.model.forearm_target_estimate = forearm_target;
        let allocation = self.holding_allocation(&rest);
        let held = allocation.active(0.0, 0.0);
        let voluntary = if human {
            state.model.active_state = held;
            held.map(|a| soft_limit(a, p.human_max_excitation, self.knee()))
        } else {
            [0.0; MUSCLE_COUNT]
        };
        let cocontraction = self.inputs.cocontraction;
        let command = |outputs: (f64, f64)| -> [f64; MUSCLE_COUNT] {
            let feedback = if human {
                feedback_excitations(&allocation, &held, outputs.0, outputs.1)
            } else {
                excitations(outputs.0, outputs.1, cocontraction)
            };
            std::array::from_fn(|m| (voluntary[m] + feedback[m]).clamp(0.0, 1.0))
        };
        let outputs = self.holding_outputs(&rest, &command);
        let excitation = command(outputs);

        // PID states that give these outputs with the errors at the start.
        let (elbow_error, forearm_error) = match p.controller_mode {
            ControllerMode::Paper => {
                let (elbow_target, forearm_target) = self.clamped_targets();
                (
                    elbow_target - rest.elbow_angle,
                    forearm_target - rest.forearm_angle,
                )
            }
            ControllerMode::Human => (0.0, 0.0),
        };
        let (elbow_gains, forearm_gains) = self.feedback_gains();
        // In paper mode also where the hold takes an output to its bound
        // (±1): the integral then keeps the output there, as a PID that had
        // held the load would, rather than restarting it from 0 (which let
        // a hold at the bound collapse once the delay had passed). Human
        // mode keeps the restart from 0, a choice made on the stability
        // grid (then 486/486/483 postures held, against 485/485/484 with the
        // bound kept): its feedback acts on the internal model's angle,
        // which does not hold the start posture where the voluntary command
        // bends at its soft limit (there `settle` is not a fixed point), and
        // an integral wound up to the bound dragged the arm after the model
        // for seconds. Elsewhere a human-mode hold at the bound still
        // restarts from 0. The analysis at initialization then linearises
        // a paper-mode output exactly at its clamp, where the central
        // differences see half its gain.
        let bound_held = !human;
        let integral = |output: f64, kp: f64, ki: f64, error: f64| {
            if ki > 0.0 && (bound_held || output.abs() < 1.0) {
                (output - kp * error) / ki
            } else {
                0.0
            }
        };
        state.elbow_error_integral =
            integral(outputs.0, elbow_gains.kp, elbow_gains.ki, elbow_error);
        state.forearm_error_integral =
            integral(outputs.1, forearm_gains.kp, forearm_gains.ki, forearm_error);
        state.elbow_filtered_error = elbow_error;
        state.forearm_filtered_error = forearm_error;
        state.active_state = excitation;
        self.delay_line = DelayLine::settled_until(
            self.time,
            Command {
                excitation,
                model_angles: [rest.elbow_angle, rest.forearm_angle],
                model_velocities: [0.0; 2],
            },
            delay_line_capacity(p),
        );
        self.state = state;
        self.anchor_state = state;
        self.anchor_time = self.time;
        self.anchor_substeps = 1;
        self.end_evaluation = None;
        self.invalidate_outputs();
    }

    /// The PID outputs (elbow, forearm) in [−1, 1] for which the muscles,
    /// at the active states `command(outputs)`, hold the arm at rest in
    /// `rest` under the inputs: each DOF's acceleration rises with its own
    /// output, so Gauss–Seidel sweeps of bisections find it (or the bound
    /// when the muscles cannot hold the load).
    fn holding_outputs(
        &self,
        rest: &JointMotion,
        command: &impl Fn((f64, f64)) -> [f64; MUSCLE_COUNT],
    ) -> (f64, f64) {
        let p = &self.parameters;
        let loads = self.loads();
        let upper_arm = self.upper_arm_at(self.time);
        let accelerations = |outputs: (f64, f64)| {
            let r = response(
                &self.physics,
                p.muscle_strength_scale,
                &upper_arm,
                rest,
                &command(outputs),
                &loads,
            );
            (r.elbow_acceleration, r.forearm_acceleration)
        };
        let bisect = |f: &dyn Fn(f64) -> f64| {
            let (low, high) = (-1.0_f64, 1.0_f64);
            let (f_low, f_high) = (f(low), f(high));
            if f_low >= 0.0 {
                return low;
            }
            if f_high <= 0.0 {
                return high;
            }
            root_in_bracket(f, (low, f_low), (high, f_high))
        };
        let mut outputs = (0.0, 0.0);
        for _ in 0..EQUILIBRIUM_SWEEPS {
            let before = outputs;
            outputs.0 = bisect(&|o| accelerations((o, outputs.1)).0);
            outputs.1 = bisect(&|o| accelerations((outputs.0, o)).1);
            if (outputs.0 - before.0).abs() <= EQUILIBRIUM_TOLERANCE
                && (outputs.1 - before.1).abs() <= EQUILIBRIUM_TOLERANCE
            {
                break;
            }
        }
        outputs
    }

    /// The internal model's allocation for holding `rest`.
    fn holding_allocation(&self, rest: &JointMotion) -> Allocation {
        let p = &self.parameters;
        Allocation::new(
            &self.physics,
            self.upper_arm_at(self.time).flexion,
            p.muscle_strength_scale,
            self.inputs.cocontraction,
            self.reserve_limit(),
            &DesiredMotion::holding(rest.elbow_angle),
            &DesiredMotion::holding(rest.forearm_angle),
        )
    }

    /// Width of the voluntary command's soft limit.
    fn knee(&self) -> f64 {
        MAX_EXCITATION_KNEE * self.parameters.human_max_excitation
    }

    /// The upper arm's motion at `time`: as set, continued from when it was.
    pub fn upper_arm_at(&self, time: f64) -> UpperArmMotion {
        self.inputs
            .upper_arm()
            .after(time - self.inputs_time, ranges::SHOULDER_FLEXION)
    }

    /// The external loads of the inputs, in the model's (right-arm) frame.
    fn loads(&self) -> ExternalLoads {
        let side = self.parameters.arm_side;
        ExternalLoads {
            shoulder_acceleration: side.vector(self.inputs.shoulder_acceleration),
            hand_force: side.vector(self.inputs.hand_force),
            hand_moment: side.moment(self.inputs.hand_moment),
        }
    }

    /// The feedback gains in force: the mode's, and in human mode raised
    /// with co-contraction by `human.reflex_cocontraction_gain`.
    fn feedback_gains(&self) -> (crate::model::PidGains, crate::model::PidGains) {
        let scale = &self.feedback_scale;
        let (elbow, forearm) = self.given_feedback_gains();
        (scale.elbow.apply(elbow), scale.forearm.apply(forearm))
    }

    /// The feedback gains before [`FeedbackScale`]: the mode's
    /// ([`Parameters::feedback_gains`]), in human mode raised with
    /// co-contraction. They are not scaled with the arm's inertia (payload,
    /// segment masses): the linearised loop at the impedance posture decays
    /// faster with the same gains under a payload (slowest decay 2.7, 4.3,
    /// 3.2 1/s for 0, 1, 2 kg at 25 ms, relaxed) than with gains raised by
    /// the inertia ratio (2.7, 1.0, 0.8 1/s), the muscles' own stiffness and
    /// damping not growing with the payload; nor with the delay (the posture grid's
    /// analysis finds the same gains best for 15–50 ms). Where they do not
    /// suit a configuration, `controller.adapt_gains` scales them.
    fn given_feedback_gains(&self) -> (crate::model::PidGains, crate::model::PidGains) {
        let p = &self.parameters;
        let (elbow, forearm) = p.feedback_gains();
        if p.controller_mode == ControllerMode::Paper {
            return (elbow, forearm);
        }
        // The reflex gain follows the co-contraction asked (the descending
        // command), also where the reserve leaves less of it to the muscles.
        let factor = 1.0 + p.human_reflex_cocontraction_gain * self.inputs.cocontraction;
        let scaled = |g: crate::model::PidGains| crate::model::PidGains {
            kp: g.kp * factor,
            ki: g.ki * factor,
            kd: g.kd * factor,
        };
        (scaled(elbow), scaled(forearm))
    }

    /// Rejects a set-up whose state or outputs are not finite.
    fn check_finite(&self) -> Result<(), SetupError> {
        if self.state.is_finite() && self.anchor_state.is_finite() && self.outputs().is_finite() {
            Ok(())
        } else {
            Err(SetupError::NonFiniteState)
        }
    }

    /// Restores an arm from a snapshot, checking it as a fresh set-up.
    pub fn from_snapshot(snapshot: ArmSnapshot) -> Result<Arm, SetupError> {
        if !(snapshot.state.is_finite()
            && snapshot.time.is_finite()
            && snapshot.start_time.is_finite()
            && snapshot.anchor_state.is_finite()
            && snapshot.anchor_time.is_finite()
            && snapshot.inputs_time.is_finite()
            && snapshot.inputs_time <= snapshot.time)
        {
            return Err(SetupError::NonFiniteState);
        }
        if !(snapshot.delay_line.is_valid()
            && snapshot.delay_line.recorded_until() <= snapshot.time)
        {
            return Err(SetupError::InvalidDelayLine);
        }
        if !snapshot.feedback_scale.is_valid() {
            return Err(SetupError::InvalidSnapshotRecord(
                "feedback gain factors (controller.adapt_gains)",
            ));
        }
        if !snapshot.step_stiffness.is_valid() {
            return Err(SetupError::InvalidSnapshotRecord(
                "sub-step count of the step stiffness",
            ));
        }
        if !(1..=MAX_SUBSTEPS as u32).contains(&snapshot.anchor_substeps) {
            return Err(SetupError::InvalidSnapshotRecord(
                "sub-step count expected by the local error control",
            ));
        }
        let mut arm = Arm::new(snapshot.parameters, snapshot.inputs, snapshot.start_time)?;
        arm.feedback_scale = snapshot.feedback_scale;
        arm.step_stiffness = snapshot.step_stiffness;
        arm.state = snapshot.state;
        arm.time = snapshot.time;
        arm.anchor_state = snapshot.anchor_state;
        arm.anchor_time = snapshot.anchor_time;
        arm.anchor_substeps = snapshot.anchor_substeps;
        arm.inputs_time = snapshot.inputs_time;
        arm.delay_line = snapshot.delay_line;
        arm.reserve_delay_line();
        arm.invalidate_outputs();
        arm.check_finite()?;
        Ok(arm)
    }

    /// What [`Arm::from_snapshot`] needs to continue exactly from here.
    pub fn snapshot(&self) -> ArmSnapshot {
        ArmSnapshot {
            parameters: self.parameters.clone(),
            inputs: self.inputs,
            state: self.state,
            start_time: self.start_time,
            time: self.time,
            anchor_state: self.anchor_state,
            anchor_time: self.anchor_time,
            inputs_time: self.inputs_time,
            delay_line: self.delay_line.clone(),
            feedback_scale: self.feedback_scale,
            step_stiffness: self.step_stiffness,
            anchor_substeps: self.anchor_substeps,
        }
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    pub fn physics(&self) -> &Physics {
        &self.physics
    }

    /// Replaces the passive joints (elbow, forearm), for studies that change
    /// their properties (e.g. a frictionless joint in a test). They act from
    /// now on, like new inputs: the trajectory restarts here and the outputs
    /// are recomputed. The muscles' properties are fixed: their paths and
    /// factors are derived once. Snapshots do not carry replaced joints (the
    /// parameters define the joints of a restored arm).
    pub fn set_joints(&mut self, elbow_joint: PassiveJoint, forearm_joint: PassiveJoint) {
        self.mark_restart();
        self.physics.elbow_joint = elbow_joint;
        self.physics.forearm_joint = forearm_joint;
        self.invalidate_outputs();
    }

    /// The trajectory restarts at the current time (before a change of the
    /// inputs, state or joints): the anchor moves here, and the command
    /// sent until now is recorded as the left side of the jump the change
    /// may cause, so that the delay line keeps the jump a jump (its
    /// interpolation never mixes the two sides).
    fn mark_restart(&mut self) {
        self.end_evaluation = None;
        if self.parameters.neural_delay > 0.0 {
            let (_, before) = self.evaluate(self.time, &self.state, &self.delay_line, None);
            self.delay_line.record_before_change(self.time, before);
        }
        self.anchor_state = self.state;
        self.anchor_time = self.time;
    }

    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Sets the inputs held over the next steps, rejecting invalid ones
    /// (the previous inputs stay in force then).
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), SetupError> {
        inputs.validate()?;
        if inputs != self.inputs {
            // New inputs act from now on: the trajectory restarts here.
            self.mark_restart();
            // The upper arm's motion continues from when it was last set:
            // other inputs changing leave it going (the host's copy of its
            // three values stays the one it set).
            if inputs.upper_arm() != self.inputs.upper_arm() {
                self.inputs_time = self.time;
                self.physics.paths.hold_shoulder_at(inputs.shoulder_flexion);
            }
            self.inputs = inputs;
            self.invalidate_outputs();
        }
        Ok(())
    }

    /// Sets the inputs for a host that integrates the state itself and
    /// varies them continuously between events (Model Exchange in
    /// continuous-time mode): no restart of the trajectory and no jump in
    /// the delay line (the command is recorded at the next completed
    /// integrator step); invalid inputs are rejected.
    pub fn set_inputs_continuous(&mut self, inputs: Inputs) -> Result<(), SetupError> {
        inputs.validate()?;
        if inputs != self.inputs {
            if inputs.upper_arm() != self.inputs.upper_arm() {
                self.inputs_time = self.time;
                self.physics.paths.hold_shoulder_at(inputs.shoulder_flexion);
            }
            self.inputs = inputs;
            self.invalidate_outputs();
        }
        Ok(())
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    /// Replaces the state (for tests and studies that start from a given
    /// motion); non-finite states are rejected. The delay line keeps the
    /// commands sent so far.
    pub fn set_state(&mut self, state: State) -> Result<(), SetupError> {
        if !state.is_finite() {
            return Err(SetupError::NonFiniteState);
        }
        self.mark_restart();
        self.state = state;
        self.anchor_state = state;
        self.invalidate_outputs();
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The arm as the stability analysis linearises it: the excitation
    /// clamps seen at the command amplitude `amplitude` (0: exact).
    pub(crate) fn with_describing_amplitude(mut self, amplitude: f64) -> Arm {
        self.describing_amplitude = amplitude;
        self.end_evaluation = None;
        self.invalidate_outputs();
        self
    }

    /// The delay line (the commands of the last neural delay).
    pub fn delay_line(&self) -> &DelayLine {
        &self.delay_line
    }

    /// The outputs at the current time and state.
    pub fn outputs(&self) -> &Outputs {
        self.outputs.get_or_init(|| {
            let mut report = Outputs::default();
            self.evaluate(self.time, &self.state, &self.delay_line, Some(&mut report));
            report
        })
    }

    /// Advances by `h` seconds with the inputs held constant, in internal RK4
    /// steps on the global grid start + k·`solver.step_size`, from the last
    /// grid point (the anchor) and with a partial step to end exactly at
    /// t + h. A host that splits time differently gets the same trajectory,
    /// bit for bit while the inputs change only at grid points. On error the
    /// arm is left as it was.
    pub fn advance(&mut self, h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize(h));
        }
        let end = self.time + h;
        let step = self.parameters.solver_step_size;
        let delay = self.parameters.neural_delay;
        let (mut anchor_time, mut anchor_state) = (self.anchor_time, self.anchor_state);
        let mut anchor_substeps = self.anchor_substeps as usize;
        let first_anchor = anchor_time;
        // Records no step from the anchor on can ask for are dropped (the
        // interpolation reaches up to two records back).
        self.delay_line
            .forget_before(anchor_time, delay + 3.0 * step);
        // Steps from the anchor to the end: those of h, plus the anchor's lag
        // and the partial ones at both ends.
        let step_budget = ((end - anchor_time) / step).ceil() + 3.0;
        let mut steps_taken = 0.0;
        let state = loop {
            let (mut next, mut on_grid) = next_step_end(self.start_time, step, anchor_time, end);
            // A jump of the command (a change of the inputs) arrives one
            // delay after it was sent: a step ends there (an anchor), so that
            // no step straddles it (an O(h) error: first order). Hosts that
            // change the inputs on the grid never need this.
            let jump = (delay > 0.0)
                .then(|| {
                    self.delay_line
                        .jump_between(anchor_time - delay, next - delay)
                })
                .flatten();
            if let Some(sent) = jump {
                (next, on_grid) = (sent + delay, true);
            } else {
                steps_taken += 1.0;
            }
            if next <= anchor_time || steps_taken > step_budget {
                // Times so large that the grid is below double precision.
                self.delay_line.truncate_after(first_anchor);
                return Err(StepError::TimeResolution { time: anchor_time });
            }
            let (state, substeps_next) = self.integrate(
                anchor_time,
                &anchor_state,
                next - anchor_time,
                anchor_substeps,
            );
            if !state.is_finite() {
                self.delay_line.truncate_after(first_anchor);
                return Err(StepError::NonFiniteState { time: anchor_time });
            }
            if on_grid {
                (anchor_time, anchor_state) = (next, state);
                anchor_substeps = substeps_next;
            }
            if next == end {
                break state;
            }
        };
        self.state = state;
        self.time = end;
        self.anchor_time = anchor_time;
        self.anchor_state = anchor_state;
        // At most MAX_SUBSTEPS (see `integrate`).
        self.anchor_substeps = anchor_substeps as u32;
        self.invalidate_outputs();
        Ok(())
    }

    // ---- Model Exchange: the host's solver owns the time and the state ----

    /// Sets the time (s) for a host that integrates the state itself. The
    /// anchor follows, so a snapshot stays consistent; a host that steps
    /// back before commands it had completed drops them (its solver
    /// rejected that stretch).
    pub fn set_continuous_time(&mut self, time: f64) {
        // (Within rounding of a record's time is at it: the same instant
        // summed another way.)
        self.delay_line
            .truncate_after(time + super::delay_line::TIME_ROUNDING);
        self.time = time;
        self.anchor_time = time;
        self.anchor_state = self.state;
        self.invalidate_outputs();
    }

    /// Sets the whole state for a host that integrates it itself (no
    /// restart of the delay line: the trajectory goes on).
    pub fn set_continuous_state(&mut self, state: State) -> Result<(), SetupError> {
        if !state.is_finite() {
            return Err(SetupError::NonFiniteState);
        }
        self.state = state;
        self.anchor_state = state;
        self.invalidate_outputs();
        Ok(())
    }

    /// [`Arm::continuous_rates`] where a host that integrates the state
    /// itself evaluates them, recording the command sent at the current time
    /// and state, from the same evaluation (replacing any recorded later: a
    /// solver that steps back abandoned them). So the line holds a command
    /// wherever the host's solver evaluated, as densely as it resolves the
    /// voluntary command's fast changes, not only at its completed steps (a
    /// host may complete a step per output interval only, as fmpy's CVODE
    /// does). The record does not change the rates at this point: they read
    /// the line one delay back.
    pub fn continuous_rates_recorded(&mut self, from_left: bool) -> State {
        let side = if from_left { Seen::Left } else { Seen::Right };
        let (rates, command) =
            self.evaluate_seen_from(self.time, &self.state, &self.delay_line, side, None);
        let delay = self.parameters.neural_delay;
        // Only where the line already holds two commands of the last delay:
        // then the new one is neither end nor neighbour of the interval a
        // rate at this time reads, so the rates stay a function of (t, x)
        // (a host stepping by half the delay or more gets its completed
        // steps' records only). A non-finite command (a state outside the
        // model's domain, which the host is told of) is not recorded.
        if delay > 0.0 && self.delay_line.holds_two_after(self.time - delay) {
            if command.is_finite() {
                self.delay_line.record(self.time, command);
            }
            self.delay_line
                .forget_before(self.time, delay + CONTINUOUS_HISTORY_MARGIN);
        }
        rates
    }

    /// The state's rates at the current time, state and inputs: the same
    /// function the RK4 integrator steps. `from_left`: a jump of the delayed
    /// command arriving now is not felt yet (the stretch before it is being
    /// integrated); otherwise it is (a stretch starts here).
    pub fn continuous_rates(&self, from_left: bool) -> State {
        let side = if from_left { Seen::Left } else { Seen::Right };
        self.evaluate_seen_from(self.time, &self.state, &self.delay_line, side, None)
            .0
    }

    /// When the next jump of the delayed command (a change of the inputs,
    /// sent within the last delay) arrives at the muscles (s), if one is on
    /// its way: a discontinuity of the rates a host's solver should stop at.
    pub fn next_command_arrival(&self) -> Option<f64> {
        let delay = self.parameters.neural_delay;
        (delay > 0.0)
            .then(|| {
                self.delay_line
                    .jump_between(self.time - delay, f64::INFINITY)
            })
            .flatten()
            .map(|sent| sent + delay)
    }

    /// The host accepted the current time and state: the command sent now
    /// is recorded in the delay line (what arrives one delay later), and
    /// records no later query needs are dropped.
    pub fn complete_integrator_step(&mut self) {
        let delay = self.parameters.neural_delay;
        if delay > 0.0 {
            let (_, command) = self.evaluate(self.time, &self.state, &self.delay_line, None);
            self.delay_line.record(self.time, command);
            self.delay_line
                .forget_before(self.time, delay + CONTINUOUS_HISTORY_MARGIN);
        }
    }

    /// One internal step of `dt` from (`time`, `state`), which is an anchor:
    /// the command there is recorded in the delay line, then one RK4 step, or
    /// as many equal RK4 sub-steps as the end stops' stiffness needs when a
    /// joint is driven hard into one (large external loads), so the step
    /// stays stable, and never fewer than [`Arm::fixed_substeps`] (the
    /// configuration's stiffness; paper mode behind a delay, for
    /// accuracy). Without neural delay the local error control also
    /// sets the sub-steps: the step is split into the `expected` count (the
    /// anchor's, what the last grid step asked for; a partial step its
    /// share; never below the stiffness count), and redone with
    /// [`GROWTH_MARGIN`] times the count its local error estimate asks for
    /// while that exceeds [`MAX_LOCAL_ERROR`] (up to
    /// [`MAX_ACCURACY_SUBSTEPS`] times the stiffness count); nothing is recorded in the delay line then, as
    /// nothing reads it. With a delay it is not: each RK4 stage receives
    /// what the same stage of the step one delay earlier sent, which needs
    /// the same sub-steps there (with the control, an unmatched stage's
    /// interpolated command cost human mode 1.6e-4 rad in the two-positions
    /// run, against 8.8e-6 without). Returns the state at the step's end and
    /// the count the next step is expected to need (1 without the control).
    /// The count depends only on the anchor (its time, state and expected
    /// count), the inputs and `dt`, so the result does not depend on how a
    /// host splits time.
    fn integrate(&mut self, time: f64, state: &State, dt: f64, expected: usize) -> (State, usize) {
        let (first_rate, command) = match self.end_evaluation.take() {
            Some(end)
                if end.time == time
                    && end.state == *state
                    && end.inputs == self.inputs
                    && end.inputs_time == self.inputs_time =>
            {
                (end.rate, end.command)
            }
            _ => self.evaluate(time, state, &self.delay_line, None),
        };
        let controlled =
            self.parameters.neural_delay == 0.0 && self.parameters.solver_error_control;
        if self.parameters.neural_delay > 0.0 {
            self.delay_line.record(time, command);
        }
        // Both counts are at most MAX_SUBSTEPS.
        let stiff = self.stiff_substeps(state, dt).max(self.fixed_substeps());
        if !controlled {
            let run = self.substeps_from(time, state, dt, stiff, &first_rate);
            return (run.end, 1);
        }
        let most = (stiff * MAX_ACCURACY_SUBSTEPS).min(MAX_SUBSTEPS);
        // A partial step (a host's communication point between grid
        // points) takes its share of the expected sub-steps.
        // (A full step's share is 1 within rounding.)
        let share = (dt / self.parameters.solver_step_size).min(1.0);
        let mut substeps =
            (ceil_beyond_rounding(expected as f64 * share) as usize).clamp(stiff, most);
        loop {
            let run = self.substeps_from(time, state, dt, substeps, &first_rate);
            let end_time = time + dt;
            let (end_rate, end_command) = self.evaluate(end_time, &run.end, &self.delay_line, None);
            let h = dt / substeps as f64;
            let error = nan_max(
                run.interior_error,
                local_error_estimate(&run.last_stage, &end_rate, h),
            );
            // The estimate falls as h⁴: the count that would just meet the
            // tolerance.
            // (Two square roots: a tenth of the cost of `powf(0.25)`.)
            let asked = substeps as f64 * (error / MAX_LOCAL_ERROR).sqrt().sqrt();
            // A non-finite estimate (a non-finite rate) is accepted: the
            // caller reports the non-finite state.
            if !error.is_finite() || error <= MAX_LOCAL_ERROR || substeps >= most {
                self.end_evaluation = Some(EndEvaluation {
                    time: end_time,
                    state: run.end,
                    inputs: self.inputs,
                    inputs_time: self.inputs_time,
                    rate: end_rate,
                    command: end_command,
                });
                // The next step expects what this one asks for (per full
                // step), but not fewer than half the count expected here:
                // one that falls faster would be rejected more often in a
                // fast stretch.
                let next = if error.is_finite() {
                    (asked / share).max(0.5 * expected as f64)
                } else {
                    1.0
                };
                return (
                    run.end,
                    (ceil_beyond_rounding(next) as usize).clamp(1, MAX_SUBSTEPS),
                );
            }
            substeps = ((GROWTH_MARGIN * asked).ceil() as usize).clamp(substeps + 1, most);
        }
    }

    /// `substeps` equal RK4 sub-steps over `dt` from the anchor (`time`,
    /// `state`) whose rate is `first_rate`, each recording its commands in
    /// the delay line where there is a delay.
    fn substeps_from(
        &mut self,
        time: f64,
        state: &State,
        dt: f64,
        substeps: usize,
        first_rate: &State,
    ) -> SubstepRun {
        let h = dt / substeps as f64;
        let live = self.parameters.live_parts();
        let mut state = *state;
        let mut rate = *first_rate;
        let mut interior_error = 0.0_f64;
        let mut last_stage = State::zero();
        // Without delay nothing reads the line (and the local error control
        // may take up to MAX_ACCURACY_SUBSTEPS times the sub-steps its room
        // is reserved for): nothing is recorded.
        let recording = self.parameters.neural_delay > 0.0;
        for k in 0..substeps {
            let t = time + k as f64 * h;
            if k > 0 {
                let command;
                (rate, command) = self.evaluate(t, &state, &self.delay_line, None);
                if recording {
                    self.delay_line.record(t, command);
                }
                interior_error =
                    nan_max(interior_error, local_error_estimate(&last_stage, &rate, h));
            }
            // The stages after a (sub-)step's start see a jump of the
            // delayed command that arrives at the step's end from its left:
            // the step integrates the smooth stretch before it, the next one
            // the stretch after (the jumps arrive at step boundaries: see
            // `advance`). Each receives what the same stage one delay earlier
            // sent where that step is recorded, and records what it sends.
            let mut sent = [Command::default(); 3];
            let line = &self.delay_line;
            let mut stage_rates = |stage: usize, ts: f64, s: &State| {
                let key = StageKey {
                    step_start: t,
                    width: h,
                    stage,
                };
                let (r, c) = self.evaluate_seen_from(ts, s, line, Seen::Stage(key), None);
                sent[stage] = c;
                r
            };
            (state, last_stage) = rk4_step_from(&mut stage_rates, t, &state, &rate, h, live);
            if recording {
                self.delay_line.record_stages(t, h, sent);
            }
        }
        SubstepRun {
            end: state,
            last_stage,
            interior_error,
        }
    }

    /// Sub-steps for which ω·h ≤ [`MAX_STIFF_PHASE_PER_STEP`], ω the end stops'
    /// natural frequency at the deepest angle the step could reach (of the
    /// arm and of the internal model).
    fn stiff_substeps(&self, state: &State, dt: f64) -> usize {
        let segments = &self.physics.segments;
        let frequency = |joint: &PassiveJoint, angle: f64, velocity: f64, inertia: f64| {
            let stiffness = joint
                .end_stop_stiffness(angle)
                .max(joint.end_stop_stiffness(angle + velocity * dt));
            (stiffness / inertia).sqrt()
        };
        let elbow_inertia = segments.elbow_inertia_axisymmetric;
        let axial_inertia = segments.forearm_axial_inertia;
        let mut omega = 0.0_f64;
        let motions = [state.joint_motion(), state.model.joint_motion()];
        // Without the internal model (paper mode) its motion is not the
        // arm's to bound.
        let modelled = if self.parameters.live_parts().internal_model {
            2
        } else {
            1
        };
        for motion in &motions[..modelled] {
            omega = omega
                .max(frequency(
                    &self.physics.elbow_joint,
                    motion.elbow_angle,
                    motion.elbow_velocity,
                    elbow_inertia,
                ))
                .max(frequency(
                    &self.physics.forearm_joint,
                    motion.forearm_angle,
                    motion.forearm_velocity,
                    axial_inertia,
                ));
        }
        let needed = (omega * dt / MAX_STIFF_PHASE_PER_STEP).ceil();
        if needed.is_finite() {
            (needed as usize).clamp(1, MAX_SUBSTEPS)
        } else {
            MAX_SUBSTEPS
        }
    }

    /// Mechanical energy (J): kinetic + gravitational (zero with the forearm
    /// horizontal) + end-stop potential. Conserved without muscles, damping,
    /// friction and external loads.
    pub fn mechanical_energy(&self) -> f64 {
        let s = &self.state;
        let segments = &self.physics.segments;
        kinetic_energy(
            segments,
            s.forearm_angle,
            s.elbow_velocity,
            s.forearm_velocity,
        ) + gravity_energy(
            segments,
            self.upper_arm_at(self.time).flexion + s.elbow_angle,
        ) + self.physics.elbow_joint.end_stop_energy(s.elbow_angle)
            + self.physics.forearm_joint.end_stop_energy(s.forearm_angle)
    }

    /// The specified angles clamped to the range of motion (rad).
    fn clamped_targets(&self) -> (f64, f64) {
        let elbow_range = self.physics.elbow_joint.range;
        let forearm_range = self.physics.forearm_joint.range;
        (
            self.inputs.elbow_target.clamp(elbow_range.0, elbow_range.1),
            self.inputs
                .forearm_target
                .clamp(forearm_range.0, forearm_range.1),
        )
    }

    /// Marks the outputs for recomputation after a change of time, state or inputs.
    fn invalidate_outputs(&mut self) {
        self.outputs = OnceCell::new();
    }

    /// Human mode's voluntary command (0–1 per muscle) at the internal
    /// model's state, and the model's rates: the servo's desired
    /// accelerations, turned by the internal model into active states, and
    /// into the excitations that bring the model's active states there
    /// (inverted activation dynamics), softly limited.
    /// The internal model knows the upper arm's posture, `shoulder_flexion`
    /// (rad), not the inertial loads of its motion.
    fn voluntary_command(
        &self,
        state: &State,
        shoulder_flexion: f64,
        rate: &mut State,
    ) -> ([f64; MUSCLE_COUNT], [f64; MUSCLE_COUNT], Allocation) {
        let p = &self.parameters;
        let model = &state.model;
        let motion = model.joint_motion();
        let (elbow_target, forearm_target) = self.clamped_targets();
        let knee = self.knee();
        let reserve = self.reserve_limit();
        // The model's muscles at its pose and speed, for both its response
        // and its allocation.
        let posture = UpperArmMotion::held(shoulder_flexion);
        let muscles = MuscleStates::new(&self.physics, p.muscle_strength_scale, &posture, &motion);
        let servo_input = |target, estimate, angle, velocity, acceleration| ServoInput {
            target,
            target_velocity: target_velocity(target, estimate),
            angle,
            velocity,
            acceleration,
        };
        let elbow_input = |acceleration| {
            servo_input(
                elbow_target,
                model.elbow_target_estimate,
                motion.elbow_angle,
                motion.elbow_velocity,
                acceleration,
            )
        };
        let forearm_input = |acceleration| {
            servo_input(
                forearm_target,
                model.forearm_target_estimate,
                motion.forearm_angle,
                motion.forearm_velocity,
                acceleration,
            )
        };
        let t = p.human_prediction_time;
        let (elbow_gains, forearm_gains) = (&p.human_servo_elbow, &p.human_servo_forearm);
        // The servo's desired accelerations predicting with the given ones.
        let desired = |predicted: (f64, f64)| {
            (
                desired_acceleration(elbow_gains, &elbow_input(predicted.0), t),
                desired_acceleration(forearm_gains, &forearm_input(predicted.1), t),
            )
        };
        // The allocation of desired accelerations (rad/s²) of both joints.
        let allocate = |accelerations: (f64, f64)| {
            Allocation::with_muscles(
                &self.physics,
                shoulder_flexion,
                self.inputs.cocontraction,
                reserve,
                &DesiredMotion {
                    angle: motion.elbow_angle,
                    velocity: motion.elbow_velocity,
                    acceleration: accelerations.0,
                },
                &DesiredMotion {
                    angle: motion.forearm_angle,
                    velocity: motion.forearm_velocity,
                    acceleration: accelerations.1,
                },
                &muscles,
            )
        };
        let known_loads = ExternalLoads::default();
        let model_response = |active: &[f64; MUSCLE_COUNT]| {
            response_with(
                &self.physics,
                &posture,
                &motion,
                &muscles,
                active,
                &known_loads,
            )
        };
        let mut command;
        let mut allocation;
        let mut wanted;
        let model_motion = if p.activation_dynamics_enabled {
            let active = model.active_state.map(|a| a.clamp(0.0, 1.0));
            let (tau_act, tau_deact) = (p.activation_time_constant, p.deactivation_time_constant);
            let tracking = p.human_activation_tracking_time;
            // The excitations that bring the model's active states to
            // `wanted` in the tracking time (inverted activation dynamics),
            // softly limited.
            let commands_for = |wanted: &[f64; MUSCLE_COUNT]| -> [f64; MUSCLE_COUNT] {
                std::array::from_fn(|m| {
                    let rate_wanted = (wanted[m] - active[m]) / tracking;
                    let u = excitation_for(active[m], rate_wanted, tau_act, tau_deact);
                    soft_limit(u, p.human_max_excitation, knee)
                })
            };
            // The servo plans with the acceleration it asks for
            // ([`planned_acceleration`]: the activation still to come).
            // Where a command is at a limit (no excitation left to lower an
            // active state faster than deactivation allows, or the upper
            // limit), the model's active states fall short of the plan in
            // the tracking time. The servo then predicts with the motion
            // they do reach (the plan's plus the shortfall, found as its own
            // fixed point) and asks once more: so a muscle that
            // cannot follow is made up for by the others, as the prediction
            // with the model's current acceleration did, without that
            // loop's gain.
            let mut shortfall = (0.0, 0.0);
            let mut pass = 0;
            loop {
                let predicted = (
                    planned_acceleration(elbow_gains, &elbow_input(0.0), t, shortfall.0),
                    planned_acceleration(forearm_gains, &forearm_input(0.0), t, shortfall.1),
                );
                let asked = (predicted.0 - shortfall.0, predicted.1 - shortfall.1);
                allocation = allocate(asked);
                wanted = allocation.active(0.0, 0.0);
                command = commands_for(&wanted);
                pass += 1;
                if pass >= PLAN_PASSES {
                    break;
                }
                let reached: [f64; MUSCLE_COUNT] = std::array::from_fn(|m| {
                    active[m]
                        + tracking * activation_rate(command[m], active[m], tau_act, tau_deact)
                });
                let short = reached
                    .iter()
                    .zip(&wanted)
                    .any(|(r, w)| (r - w).abs() > PLAN_SHORTFALL);
                if !short {
                    break;
                }
                let (planned_motion, reached_motion) =
                    (model_response(&wanted), model_response(&reached));
                shortfall = (
                    reached_motion.elbow_acceleration - planned_motion.elbow_acceleration,
                    reached_motion.forearm_acceleration - planned_motion.forearm_acceleration,
                );
            }
            let command: &[f64; MUSCLE_COUNT] = &command;
            for ((rate, &u), &a) in rate
                .model
                .active_state
                .iter_mut()
                .zip(command)
                .zip(&model.active_state)
            {
                *rate = activation_rate(u, a, tau_act, tau_deact);
            }
            model_response(&active)
        } else {
            // Predicted at constant velocity: the active states follow the
            // command at once.
            allocation = allocate(desired((0.0, 0.0)));
            wanted = allocation.active(0.0, 0.0);
            command = wanted.map(|a| soft_limit(a, p.human_max_excitation, knee));
            model_response(&command)
        };
        rate.model.elbow_target_estimate =
            (elbow_target - model.elbow_target_estimate) / TARGET_FILTER_TIME;
        rate.model.forearm_target_estimate =
            (forearm_target - model.forearm_target_estimate) / TARGET_FILTER_TIME;
        rate.model.elbow_angle = model.elbow_velocity;
        rate.model.forearm_angle = model.forearm_velocity;
        rate.model.elbow_velocity = model_motion.elbow_acceleration;
        rate.model.forearm_velocity = model_motion.forearm_acceleration;
        (command, wanted, allocation)
    }

    /// Rates of change of the whole state at `time`, with the commands of
    /// the past in `line`, and the command sent at `time`; with `report`,
    /// also fills the outputs.
    pub fn evaluate(
        &self,
        time: f64,
        state: &State,
        line: &DelayLine,
        report: Option<&mut Outputs>,
    ) -> (State, Command) {
        self.evaluate_seen_from(time, state, line, Seen::Right, report)
    }

    /// [`Arm::evaluate`], with the delayed command at a jump taken from
    /// `side`: the right for a step's start, the left for its later stages.
    fn evaluate_seen_from(
        &self,
        time: f64,
        state: &State,
        line: &DelayLine,
        side: Seen,
        report: Option<&mut Outputs>,
    ) -> (State, Command) {
        let p = &self.parameters;
        let mut rate = State::zero();
        let upper_arm = self.upper_arm_at(time);
        let delay = p.neural_delay;
        let delayed = (delay > 0.0).then(|| match side {
            Seen::Right => line.at(time, delay),
            Seen::Left => line.at_from_left(time, delay),
            Seen::Stage(key) => line
                .stage_command(&key, delay)
                .unwrap_or_else(|| line.at_from_left(time, delay)),
        });

        // Controller: the paper's PID on (target − angle), or human mode's
        // voluntary command plus PID feedback on (model angle one delay
        // ago − angle).
        let (elbow_gains, forearm_gains) = self.feedback_gains();
        let options = p.pid_options();
        // (Assigned in place rather than returned from the match as one
        // tuple, which paper mode paid for with a copy of the allocation it
        // does not have: a fiftieth of its rate evaluation.)
        let mut voluntary = [0.0; MUSCLE_COUNT];
        let mut allocation = None;
        let references = match p.controller_mode {
            ControllerMode::Paper => {
                let (elbow_target, forearm_target) = self.clamped_targets();
                [(elbow_target, 0.0), (forearm_target, 0.0)]
            }
            ControllerMode::Human => {
                let wanted;
                let human_allocation;
                (voluntary, wanted, human_allocation) =
                    self.voluntary_command(state, upper_arm.flexion, &mut rate);
                allocation = Some((wanted, human_allocation));
                let m = &state.model;
                let (angles, velocities) = match &delayed {
                    Some(c) => (c.model_angles, c.model_velocities),
                    None => (
                        [m.elbow_angle, m.forearm_angle],
                        [m.elbow_velocity, m.forearm_velocity],
                    ),
                };
                [(angles[0], velocities[0]), (angles[1], velocities[1])]
            }
        };
        let pid = |gains, reference: (f64, f64), angle: f64, velocity: f64, integral, filtered| {
            pid_output(
                gains,
                &options,
                reference.0 - angle,
                reference.1 - velocity,
                integral,
                filtered,
            )
        };
        let elbow_pid: PidOutput = pid(
            &elbow_gains,
            references[0],
            state.elbow_angle,
            state.elbow_velocity,
            state.elbow_error_integral,
            state.elbow_filtered_error,
        );
        let forearm_pid: PidOutput = pid(
            &forearm_gains,
            references[1],
            state.forearm_angle,
            state.forearm_velocity,
            state.forearm_error_integral,
            state.forearm_filtered_error,
        );
        rate.elbow_error_integral = elbow_pid.integral_rate;
        rate.forearm_error_integral = forearm_pid.integral_rate;
        rate.elbow_filtered_error = elbow_pid.filtered_error_rate;
        rate.forearm_filtered_error = forearm_pid.filtered_error_rate;
        // The excitations: the voluntary command plus the feedback,
        // clamped; the paper's role-signed sums are clamped already (and it
        // has no voluntary command to add).
        let with_voluntary = |feedback: [f64; MUSCLE_COUNT]| -> [f64; MUSCLE_COUNT] {
            std::array::from_fn(|m| (voluntary[m] + feedback[m]).clamp(0.0, 1.0))
        };
        let excitation = match p.controller_mode {
            ControllerMode::Paper if self.describing_amplitude > 0.0 => {
                with_voluntary(describing_excitations(
                    elbow_pid.output,
                    forearm_pid.output,
                    self.inputs.cocontraction,
                    self.describing_amplitude,
                ))
            }
            ControllerMode::Paper => excitations(
                elbow_pid.output,
                forearm_pid.output,
                self.inputs.cocontraction,
            ),
            // Human mode: the feedback's moment demands, allocated as the
            // internal model allocates the voluntary ones (co-contraction
            // is in the voluntary command).
            ControllerMode::Human => with_voluntary(match &allocation {
                Some((wanted, allocation)) => {
                    feedback_excitations(allocation, wanted, elbow_pid.output, forearm_pid.output)
                }
                None => [0.0; MUSCLE_COUNT],
            }),
        };
        let m = &state.model;
        let command = Command {
            excitation,
            model_angles: [m.elbow_angle, m.forearm_angle],
            model_velocities: [m.elbow_velocity, m.forearm_velocity],
        };

        // What reaches the muscles: the command one neural delay ago, then
        // activation dynamics.
        let arriving = delayed.map_or(excitation, |c| c.excitation);
        let active = if p.activation_dynamics_enabled {
            for ((rate, &excitation), &active_state) in rate
                .active_state
                .iter_mut()
                .zip(&arriving)
                .zip(&state.active_state)
            {
                *rate = activation_rate(
                    excitation,
                    active_state,
                    p.activation_time_constant,
                    p.deactivation_time_constant,
                );
            }
            state.active_state.map(|a| a.clamp(0.0, 1.0))
        } else {
            arriving
        };

        // The arm's motion under its muscles and the loads.
        let motion = state.joint_motion();
        let loads = self.loads();
        let arm = response(
            &self.physics,
            p.muscle_strength_scale,
            &upper_arm,
            &motion,
            &active,
            &loads,
        );
        rate.elbow_angle = state.elbow_velocity;
        rate.forearm_angle = state.forearm_velocity;
        rate.elbow_velocity = arm.elbow_acceleration;
        rate.forearm_velocity = arm.forearm_acceleration;

        if let Some(out) = report {
            let segments = &self.physics.segments;
            let total_flexion = upper_arm.flexion + state.elbow_angle;
            let hand = forearm_axis(total_flexion) * segments.hand_distance;
            let elbow_centre_acceleration = upper_arm
                .elbow_centre_acceleration(&loads.shoulder_acceleration, segments.upper_arm_length);
            let reaction = elbow_reaction(
                segments,
                &ForearmMotion {
                    total_flexion,
                    forearm_angle: state.forearm_angle,
                    flexion_velocity: upper_arm.flexion_velocity + state.elbow_velocity,
                    forearm_velocity: state.forearm_velocity,
                    flexion_acceleration: upper_arm.flexion_acceleration + arm.elbow_acceleration,
                    forearm_acceleration: arm.forearm_acceleration,
                },
                (
                    arm.elbow_muscle_moment
                        + self
                            .physics
                            .elbow_joint
                            .moment(state.elbow_angle, state.elbow_velocity),
                    arm.forearm_muscle_moment
                        + self
                            .physics
                            .forearm_joint
                            .moment(state.forearm_angle, state.forearm_velocity),
                ),
                &elbow_centre_acceleration,
                &loads.hand_force,
                &loads.hand_moment,
            );
            *out = Outputs {
                elbow_angle: state.elbow_angle,
                elbow_velocity: state.elbow_velocity,
                forearm_angle: state.forearm_angle,
                forearm_velocity: state.forearm_velocity,
                activation: active,
                excitation,
                force: arm.force,
                hand_position: p.arm_side.vector([hand.x, hand.y, hand.z]),
                controller_elbow_output: elbow_pid.output,
                controller_forearm_output: forearm_pid.output,
                elbow_muscle_moment: arm.elbow_muscle_moment,
                forearm_muscle_moment: arm.forearm_muscle_moment,
                shoulder_muscle_moment: self
                    .physics
                    .muscles()
                    .iter()
                    .zip(&arm.force)
                    .map(|(muscle, tension)| {
                        tension * muscle.shoulder_moment_arm_at(upper_arm.flexion)
                    })
                    .sum(),
                elbow_reaction_force: p.arm_side.vector(reaction.force),
                elbow_reaction_moment: p.arm_side.moment(reaction.moment),
            };
        }
        (rate, command)
    }

    /// Rates of change of the whole state at `time` (the delay line as it
    /// stands); with `report`, also fills the outputs.
    pub fn rates(&self, time: f64, state: &State, report: Option<&mut Outputs>) -> State {
        self.evaluate(time, state, &self.delay_line, report).0
    }
}

/// Which delayed command a rate evaluation sees: at a jump, the value
/// after it (a step's start) or before it (its later stages); inside an RK4
/// step, the command the same stage one delay earlier sent, if recorded
/// (else as from the left).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Seen {
    Left,
    Right,
    Stage(StageKey),
}

/// Room for the records of one delay and of the steps of a 50 ms
/// communication step (and input changes) at one sub-step per step: no
/// allocation while stepping ([`Arm::reserve_delay_line`] adds the room
/// the chosen sub-steps need).
fn delay_line_capacity(parameters: &Parameters) -> usize {
    ((parameters.neural_delay + 0.05) / parameters.solver_step_size).ceil() as usize + 16
}

/// Human mode's feedback excitations: the PID outputs as moment demands
/// (times [`Allocation::feedback_moment_scale`]) allocated with the
/// voluntary ones, minus the voluntary allocation `wanted` (so a demand
/// raises the agonists and lowers the antagonists, as the paper's signed sum
/// does).
fn feedback_excitations(
    allocation: &Allocation,
    wanted: &[f64; MUSCLE_COUNT],
    elbow_output: f64,
    forearm_output: f64,
) -> [f64; MUSCLE_COUNT] {
    let (elbow_scale, forearm_scale) = allocation.feedback_moment_scale();
    let with = allocation.active(elbow_output * elbow_scale, forearm_output * forearm_scale);
    std::array::from_fn(|m| with[m] - wanted[m])
}

/// The root of an increasing `f` in the bracket (low, f(low) < 0) …
/// (high, f(high) > 0), to [`EQUILIBRIUM_RESOLUTION`]: regula falsi with the
/// Illinois modification (superlinear where `f` is smooth), every third step
/// a bisection, so that the bracket halves at least that often even where
/// `f` is flat (saturated muscles) or kinked (clamped activations).
fn root_in_bracket(
    f: &dyn Fn(f64) -> f64,
    (mut low, mut f_low): (f64, f64),
    (mut high, mut f_high): (f64, f64),
) -> f64 {
    // Which end was kept last time (−1 low, +1 high): the Illinois rule
    // halves the kept end's value when it is kept twice.
    let mut kept = 0;
    for step in 0..EQUILIBRIUM_SEARCH_STEPS {
        if high - low <= EQUILIBRIUM_RESOLUTION {
            break;
        }
        let secant = (low * f_high - high * f_low) / (f_high - f_low);
        let x = if step % 3 == 2 || !(secant > low && secant < high) {
            0.5 * (low + high)
        } else {
            secant
        };
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if fx < 0.0 {
            low = x;
            f_low = fx;
            if kept == 1 {
                f_high *= 0.5;
            }
            kept = 1;
        } else {
            high = x;
            f_high = fx;
            if kept == -1 {
                f_low *= 0.5;
            }
            kept = -1;
        }
    }
    0.5 * (low + high)
}

/// True when a joint acceleration (rad/s²) of a settled posture is small
/// enough for the muscles to hold it ([`UNHELD_ACCELERATION`]).
fn is_held(acceleration: f64) -> bool {
    acceleration.abs() <= UNHELD_ACCELERATION
}

/// The least integer not below `x` by more than rounding (a relative 1e-9):
/// a count of sub-steps from a product that should be whole.
fn ceil_beyond_rounding(x: f64) -> f64 {
    (x * (1.0 - 1e-9)).ceil()
}
