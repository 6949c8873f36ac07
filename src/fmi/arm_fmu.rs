//! ActiveArm behind the FMI 2.0 layer: its parameters and inputs as set,
//! the model, and what initialization reports. Safe Rust: the shared layer
//! (`fmi2`) does the C API, the state machine and the checks around it.

use fmi2::{Experiment, Logger};

use crate::model::arm::{required_decay_rate, FeedbackScale};
use crate::model::{Arm, Inputs, Parameters, StepError};
use fmi2::types::fmi2Status;

/// The largest |time| (s) at which the model's fixed time grid of `step`
/// is resolved in double precision: the grid arithmetic of
/// `model::integrator::next_step_end` has a tolerance of 1e-6 `step`, which
/// must stay well above the rounding error of the time (a few ulp). Beyond
/// it fmi2DoStep would never finish (found by fuzzing: startTime 1e7 s).
pub fn max_time(step: f64) -> f64 {
    1.0e-6 * step / (8.0 * f64::EPSILON)
}

/// Rejects `time` (named `what`) beyond [`max_time`] for `step`.
pub fn check_time_range(what: &str, time: f64, step: f64) -> Result<(), String> {
    let limit = max_time(step);
    if time.abs() <= limit {
        Ok(())
    } else {
        Err(format!(
            "{what} {time} s is beyond {limit:.6e} s, the largest time at which the time grid of \
             solver.step_size {step} s is resolved in double precision"
        ))
    }
}

/// ActiveArm's side of an FMU instance.
#[derive(Debug, Default)]
pub struct ArmFmu {
    /// Parameters and inputs as set, with the model's start values.
    pub(super) parameters: Parameters,
    pub(super) inputs: Inputs,
    /// The model: provisional in initialization mode, absent when instantiated.
    pub(super) arm: Option<Arm>,
    /// Model Exchange: the time of the last event (s). Rates at a later time
    /// see a command jump arriving exactly then from the left (the stretch
    /// before the next time event is integrated); at the event time itself,
    /// from the right (the new stretch starts).
    pub(super) event_time: Option<f64>,
}

impl ArmFmu {
    /// The model for the current parameters and inputs: settled at the
    /// start posture, and with `analysed` also checked for stability (and
    /// its feedback gains adapted) as at the end of initialization.
    fn build_arm(&self, experiment: &Experiment, analysed: bool) -> Result<Arm, String> {
        let (parameters, inputs, start) =
            (self.parameters.clone(), self.inputs, experiment.start_time);
        if analysed {
            Arm::initialized(parameters, inputs, start)
        } else {
            Arm::new(parameters, inputs, start)
        }
        .map_err(|e| e.to_string())
    }

    /// A warning when a muscle needs nearly all its activation just to hold
    /// the start posture: the hold then has no reserve, and a perturbation
    /// may not be recovered (the linear analysis cannot see a saturation).
    fn saturation_message(arm: &Arm) -> Option<String> {
        let (saturated, limit) = Self::saturated_muscles(arm);
        if saturated.is_empty() {
            return None;
        }
        let p = arm.parameters();
        let inputs = arm.inputs();
        Some(format!(
            "fmi2ExitInitializationMode: holding the start posture takes activation >= {:.3} of {} \
             (elbow.angle_start = {}, forearm.angle_start = {}, shoulder.flexion = {}, \
             hand.payload_mass = {} kg, cocontraction = {}): the hold has no reserve and may \
             not recover from a perturbation",
            limit,
            saturated.join(", "),
            p.elbow_angle_start,
            p.forearm_angle_start,
            inputs.shoulder_flexion,
            p.hand_payload_mass,
            inputs.cocontraction
        ))
    }

    /// The muscles whose activation at the start is at or above the
    /// reserve limit (no reserve left), and that limit.
    fn saturated_muscles(arm: &Arm) -> (Vec<&'static str>, f64) {
        let activation = arm.outputs().activation;
        let limit = arm.reserve_limit();
        let saturated = crate::model::MuscleId::ALL
            .iter()
            .filter(|m| activation[m.index()] >= limit)
            .map(|m| m.name())
            .collect();
        (saturated, limit)
    }

    /// A warning when the muscles cannot hold the start posture: the arm
    /// then does not start at rest; in paper mode its gains were analysed
    /// at the nearest held posture the way it moves ([`Arm::rest_posture`]).
    fn unheld_start_message(arm: &Arm) -> Option<String> {
        if arm.holds_start().ok()? {
            return None;
        }
        let destination = match arm.rest_posture().ok().flatten() {
            Some(rest) => format!(
                "moves toward about elbow {:.4} rad, pronation {:.4} rad, the nearest posture {} \
                 (the feedback gains are analysed there)",
                rest.elbow_angle,
                rest.forearm_angle,
                if rest.at_range_end {
                    "against the end of a joint's range"
                } else {
                    "where it is held"
                }
            ),
            None => "moves away from it".to_string(),
        };
        let p = arm.parameters();
        let inputs = arm.inputs();
        let (saturated, limit) = Self::saturated_muscles(arm);
        let limited = if saturated.is_empty() {
            String::new()
        } else {
            format!(" ({} at activation >= {limit:.3})", saturated.join(", "))
        };
        Some(format!(
            "fmi2ExitInitializationMode: the muscles cannot hold the start posture \
             (elbow.angle_start = {}, forearm.angle_start = {}, shoulder.flexion = {}, \
             hand.payload_mass = {} kg, cocontraction = {}){limited}: the arm does not start \
             at rest but {destination}. Specify another posture, a lower cocontraction or a \
             smaller load.",
            p.elbow_angle_start,
            p.forearm_angle_start,
            inputs.shoulder_flexion,
            p.hand_payload_mass,
            inputs.cocontraction,
        ))
    }

    /// What the stability analysis at initialization found, for the log: a
    /// warning (unstable, neutral or slowly decaying with the gains in force,
    /// or no reserve) or a note (gains adapted).
    fn stability_message(arm: &Arm) -> Option<(fmi2Status, String)> {
        let p = arm.parameters();
        let scale = arm.feedback_scale();
        let names = match p.controller_mode {
            crate::model::ControllerMode::Paper => "pid.elbow.kp/ki/kd and pid.forearm.kp/ki/kd",
            crate::model::ControllerMode::Human => {
                "human.pid.elbow.kp/ki/kd and human.pid.forearm.kp/ki/kd"
            }
        };
        let configuration = format!(
            "neural_delay = {} s, activation_dynamics.enabled = {}, controller.mode = {:?}",
            p.neural_delay, p.activation_dynamics_enabled, p.controller_mode
        );
        let resolution = crate::model::stability::GROWTH_RESOLUTION;
        if (0.0..resolution).contains(&scale.growth_rate) {
            Some((
                fmi2Status::fmi2Warning,
                format!(
                    "fmi2ExitInitializationMode: with the feedback gains {names}{} the \
                     linearised closed loop at the start posture is neutral within the \
                     analysis's resolution ({configuration}): its slowest mode grows at {} \
                     1/s, which the analysis does not tell from 0 (it resolves {resolution:.3} \
                     1/s), so a perturbation may not die out. Lower the neural delay or change \
                     the gains{}.",
                    adapted_factors(scale),
                    rate_text(scale.growth_rate),
                    if p.controller_adapt_gains {
                        ""
                    } else {
                        ", or set controller.adapt_gains = true"
                    }
                ),
            ))
        } else if scale.growth_rate >= resolution || scale.growth_rate.is_nan() {
            Some((
                fmi2Status::fmi2Warning,
                format!(
                    "fmi2ExitInitializationMode: the feedback gains {names} make the \
                     linearised closed loop at the start posture unstable ({configuration}): \
                     perturbations grow at {} 1/s{}; expect an oscillation. Lower the gains \
                     or the neural delay{}.",
                    rate_text(scale.growth_rate),
                    if !scale.is_given() {
                        format!(" even with {} (controller.adapt_gains)", scale.describe())
                    } else {
                        String::new()
                    },
                    if p.controller_adapt_gains {
                        ""
                    } else {
                        ", or set controller.adapt_gains = true"
                    }
                ),
            ))
        } else if let Some(message) = Self::saturation_message(arm) {
            Some((fmi2Status::fmi2Warning, message))
        } else if scale.growth_rate > -required_decay_rate(p) {
            Some((
                fmi2Status::fmi2Warning,
                format!(
                    "fmi2ExitInitializationMode: with the feedback gains {names}{} the \
                     linearised closed loop at the start posture decays only at {} 1/s \
                     ({configuration}; wanted: {} 1/s): a perturbation \
                     takes about {:.1} s to fall to 1/20, so the hold may look like a slow \
                     oscillation. Lower the neural delay or change the gains{}.",
                    adapted_factors(scale),
                    rate_text(-scale.growth_rate),
                    required_decay_rate(p),
                    3.0 / -scale.growth_rate,
                    if p.controller_adapt_gains {
                        ""
                    } else {
                        ", or set controller.adapt_gains = true"
                    }
                ),
            ))
        } else if !scale.is_given() {
            Some((
                fmi2Status::fmi2OK,
                format!(
                    "fmi2ExitInitializationMode: controller.adapt_gains scaled {names} \
                     ({}) for this configuration ({configuration}): the loop \
                     at the start posture now decays at {} 1/s (with the gains as given: \
                     {} 1/s)",
                    scale.describe(),
                    rate_text(-scale.growth_rate),
                    rate_text(-scale.given_growth_rate)
                ),
            ))
        } else {
            None
        }
    }

    /// A warning when the hold at the start posture, with the gains in
    /// force, would grow under a sustained 1 g fore-aft vehicle load.
    fn fore_aft_message(arm: &Arm) -> Option<String> {
        let p = arm.parameters();
        let rates = arm.feedback_scale().fore_aft_growth_rates;
        let growing: Vec<String> = [("braking", "-"), ("push", "+")]
            .iter()
            .zip(rates)
            .filter(|(_, rate)| *rate > 0.0)
            .map(|((name, sign), rate)| {
                format!(
                    "{} 1/s under a {name} (shoulder.acceleration.x {sign}9.81 m/s2)",
                    rate_text(rate)
                )
            })
            .collect();
        if growing.is_empty() {
            return None;
        }
        Some(format!(
            "fmi2ExitInitializationMode: holding the start posture (elbow.angle_start = {}, \
             forearm.angle_start = {}) under a sustained 1 g fore-aft vehicle load, the \
             linearised closed loop with the feedback gains in force grows at {} \
             (neural_delay = {} s, controller.mode = {:?}, cocontraction = {}): under such a \
             pulse expect an elbow oscillation that grows instead of recovering. A shorter \
             neural_delay or bracing (cocontraction) usually avoids it.",
            p.elbow_angle_start,
            p.forearm_angle_start,
            growing.join(" and "),
            p.neural_delay,
            p.controller_mode,
            arm.inputs().cocontraction
        ))
    }

    /// In paper mode, a warning when holding another elbow angle of the
    /// range with the gains in force (chosen for the start posture) would be
    /// unstable: a specified angle there oscillates, which the start's
    /// analysis cannot tell. Human mode's feedback acts on the internal
    /// model's error and holds the whole range with one set of gains (the
    /// stability grid), so it is not analysed again there.
    fn elbow_range_message(arm: &Arm) -> Option<String> {
        /// Growth rates (1/s) up to this are a neutral mode, as in the
        /// stability grid's analysis (`examples/stability_grid.rs`): a
        /// saturated muscle's integral that no longer acts, no oscillation.
        const NEUTRAL_GROWTH: f64 = 1e-3;
        let p = arm.parameters();
        if p.controller_mode != crate::model::ControllerMode::Paper {
            return None;
        }
        // Angles other than the start's, whose analysis is reported on its
        // own.
        let others: Vec<(f64, f64)> = arm
            .growth_over_elbow_range()
            .into_iter()
            .filter(|(elbow, _)| (elbow - p.elbow_angle_start).abs() > 1e-9)
            .collect();
        let list = |angles: &[(f64, f64)]| -> String {
            angles
                .iter()
                .map(|(elbow, _)| format!("{elbow}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let growing: Vec<(f64, f64)> = others
            .iter()
            .copied()
            .filter(|(_, growth)| *growth > NEUTRAL_GROWTH)
            .collect();
        let failed: Vec<(f64, f64)> = others
            .iter()
            .copied()
            .filter(|(_, growth)| growth.is_nan())
            .collect();
        let not_analysed = if failed.is_empty() {
            String::new()
        } else {
            format!(
                "; the holds at {} rad could not be analysed (they do not settle)",
                list(&failed)
            )
        };
        if growing.is_empty() {
            return (!failed.is_empty()).then(|| {
                format!(
                    "fmi2ExitInitializationMode: paper mode's check of the elbow range with \
                     the gains in force is incomplete{not_analysed}"
                )
            });
        }
        let worst = growing
            .iter()
            .map(|(_, g)| *g)
            .fold(f64::NEG_INFINITY, f64::max);
        let scale = arm.feedback_scale();
        Some(format!(
            "fmi2ExitInitializationMode: with the feedback gains pid.elbow.kp/ki/kd and \
             pid.forearm.kp/ki/kd in force{}, which are analysed at the start posture \
             (elbow.angle_start = {}), the linearised closed loop holding elbow angles of \
             {} rad (forearm.angle_start = {}, the start inputs) grows, at up to {} 1/s \
             (neural_delay = {} s, activation_dynamics.enabled = {}): a specified elbow angle \
             there will oscillate{not_analysed}. Lower the gains or the neural delay, or use \
             controller.mode = human, whose feedback holds the whole range.",
            adapted_factors(scale),
            p.elbow_angle_start,
            list(&growing),
            p.forearm_angle_start,
            rate_text(worst),
            p.neural_delay,
            p.activation_dynamics_enabled
        ))
    }

    /// The model in the states that have one.
    pub(super) fn arm(&self) -> Result<&Arm, String> {
        self.arm
            .as_ref()
            .ok_or_else(|| "the model is not initialized yet".to_string())
    }

    /// The model, mutable, in the states that have one.
    pub(super) fn arm_mut(&mut self) -> Result<&mut Arm, String> {
        self.arm
            .as_mut()
            .ok_or_else(|| "the model is not initialized yet".to_string())
    }

    /// [`fmi2::Model::check_experiment`]: the start and stop times within
    /// the range the solver's time grid resolves.
    pub(super) fn check_times(&self, experiment: &Experiment) -> Result<(), String> {
        let step = self.parameters.solver_step_size;
        check_time_range("startTime", experiment.start_time, step)?;
        if let Some(stop) = experiment.stop_time {
            check_time_range("stopTime", stop, step)?;
        }
        Ok(())
    }

    /// [`fmi2::Model::enter_initialization`].
    pub(super) fn enter_initialization(&mut self, experiment: &Experiment) -> Result<(), String> {
        self.arm = Some(self.build_arm(experiment, false)?);
        Ok(())
    }

    /// [`fmi2::Model::exit_initialization`]: the analysed model, and what
    /// the analysis found, logged.
    pub(super) fn exit_initialization(
        &mut self,
        experiment: &Experiment,
        logger: &Logger,
    ) -> Result<fmi2Status, String> {
        let arm = self.build_arm(experiment, true)?;
        let status = match Self::stability_message(&arm) {
            Some((status, message)) => {
                if status == fmi2Status::fmi2Warning {
                    logger.warning(status, &message);
                } else {
                    logger.log(status, fmi2::Category::StatusWarning, &message);
                }
                status
            }
            None => fmi2Status::fmi2OK,
        };
        let status = match Self::unheld_start_message(&arm) {
            Some(message) => {
                logger.warning(fmi2Status::fmi2Warning, &message);
                fmi2Status::fmi2Warning
            }
            None => status,
        };
        let status = match Self::fore_aft_message(&arm) {
            Some(message) => {
                logger.warning(fmi2Status::fmi2Warning, &message);
                fmi2Status::fmi2Warning
            }
            None => status,
        };
        let status = match Self::elbow_range_message(&arm) {
            Some(message) => {
                logger.warning(fmi2Status::fmi2Warning, &message);
                fmi2Status::fmi2Warning
            }
            None => status,
        };
        self.arm = Some(arm);
        Ok(status)
    }

    /// [`fmi2::Model::do_step`].
    pub(super) fn do_step(&mut self, h: f64, logger: &Logger) -> Result<fmi2Status, String> {
        let step = self.parameters.solver_step_size;
        let arm = self.arm.as_mut().ok_or("the model is not initialized")?;
        check_time_range("the step's end time", arm.time() + h, step)?;
        match arm.advance(h) {
            Ok(()) => Ok(fmi2Status::fmi2OK),
            Err(e @ StepError::NonFiniteState { .. }) => {
                logger.warning(
                    fmi2Status::fmi2Discard,
                    &format!("fmi2DoStep: {e}; the simulation cannot continue"),
                );
                Ok(fmi2Status::fmi2Discard)
            }
            Err(e) => Err(e.to_string()),
        }
    }
}

/// A growth or decay rate (1/s) for a message: three decimals, or three
/// significant digits where that would print a rate near zero as 0.000.
fn rate_text(rate: f64) -> String {
    if rate != 0.0 && rate.abs() < 0.1 {
        format!("{rate:.2e}")
    } else {
        format!("{rate:.3}")
    }
}

/// " (the factors, controller.adapt_gains)" where the adaptation changed the
/// gains, for the messages that name the gains in force; empty otherwise.
fn adapted_factors(scale: &FeedbackScale) -> String {
    if scale.is_given() {
        String::new()
    } else {
        format!(" ({}, controller.adapt_gains)", scale.describe())
    }
}

#[cfg(test)]
mod tests {
    use super::rate_text;

    #[test]
    fn a_rate_near_zero_keeps_its_digits_in_a_message() {
        assert_eq!(rate_text(3.2e-4), "3.20e-4");
        assert_eq!(rate_text(-0.014), "-1.40e-2");
        assert_eq!(rate_text(0.143), "0.143");
        assert_eq!(rate_text(9.954), "9.954");
        assert_eq!(rate_text(0.0), "0.000");
    }
}
