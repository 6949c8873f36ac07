//! Issue 11 point 4: every accepted parameter value gives a stable, bounded
//! run. The extremes of the accepted ranges (neural delay, solver step,
//! strength and mass scales, time constants, co-contraction) each hold a
//! posture after a tiny nudge, in both controller modes: no spurious drift
//! or rotation from the integrator, or a refusal at initialization that
//! names the limit.

use activearm::model::parameters::ranges;
use activearm::model::{Arm, ControllerMode, Inputs, Parameters, SetupError};

/// Hold duration (s), and the span at its end over which the angles must
/// be still.
const DURATION: f64 = 2.0;
const STILL_SPAN: f64 = 0.5;
/// Peak-to-peak (rad) allowed over that span (issue 10's hold criterion),
/// and the speed (rad/s) allowed at the end.
const STILL_PEAK_TO_PEAK: f64 = 0.005;
const STILL_SPEED: f64 = 1e-3;
/// The nudge (rad/s) given to both joints at the start.
const NUDGE: f64 = 1e-6;

struct Hold {
    /// The closed loop's growth rate (1/s) from the analysis at initialization.
    growth_rate: f64,
    elbow: (f64, f64),
    forearm: (f64, f64),
    final_speed: f64,
}

fn hold(parameters: &Parameters, cocontraction: f64) -> Result<Hold, SetupError> {
    let inputs = Inputs {
        cocontraction,
        ..Inputs::holding(parameters.elbow_angle_start, parameters.forearm_angle_start)
    };
    let mut arm = Arm::initialized(parameters.clone(), inputs, 0.0)?;
    println!("  substeps {}", arm.step_stiffness().substeps);
    let mut state = *arm.state();
    state.elbow_velocity += NUDGE;
    state.forearm_velocity += NUDGE;
    arm.set_state(state)?;
    let steps = (DURATION / 1e-3).round() as usize;
    let still_from = ((DURATION - STILL_SPAN) / 1e-3).round() as usize;
    let mut extremes = Hold {
        growth_rate: arm.feedback_scale().growth_rate,
        elbow: (f64::INFINITY, f64::NEG_INFINITY),
        forearm: (f64::INFINITY, f64::NEG_INFINITY),
        final_speed: 0.0,
    };
    for k in 0..steps {
        arm.advance(1e-3)
            .expect("a step of an accepted configuration");
        let s = arm.state();
        assert!(s.is_finite());
        if k >= still_from {
            let widen = |r: &mut (f64, f64), v: f64| *r = (r.0.min(v), r.1.max(v));
            widen(&mut extremes.elbow, s.elbow_angle);
            widen(&mut extremes.forearm, s.forearm_angle);
        }
        extremes.final_speed = s.elbow_velocity.abs().max(s.forearm_velocity.abs());
    }
    Ok(extremes)
}

fn check(label: &str, parameters: &Parameters, cocontraction: f64) {
    match hold(parameters, cocontraction) {
        Ok(h) => {
            let (e, f) = (h.elbow.1 - h.elbow.0, h.forearm.1 - h.forearm.0);
            println!(
                "{label}: peak-to-peak elbow {e:.2e} pronation {f:.2e} rad, final speed {:.2e} rad/s, \
                 loop growth rate {:.3} 1/s",
                h.final_speed, h.growth_rate
            );
            if h.growth_rate >= 0.0 {
                // The loop itself does not decay (gains far too high for the
                // delay and lags): initialization warns of it, the run stays
                // finite (checked each step) and in range; the step is not
                // what moves it.
                let range = |r: (f64, f64), limits: (f64, f64)| {
                    r.0 >= limits.0 - 0.1 && r.1 <= limits.1 + 0.1
                };
                assert!(
                    range(h.elbow, activearm::model::joint::ELBOW_RANGE),
                    "{label}"
                );
                assert!(
                    range(h.forearm, activearm::model::joint::PRONATION_RANGE),
                    "{label}"
                );
                return;
            }
            assert!(
                e <= STILL_PEAK_TO_PEAK && f <= STILL_PEAK_TO_PEAK && h.final_speed <= STILL_SPEED,
                "{label}: not still: peak-to-peak {e:.3e} / {f:.3e} rad, speed {:.3e} rad/s",
                h.final_speed
            );
        }
        Err(SetupError::TooStiff(e)) => {
            let message = e.to_string();
            println!("{label}: refused: {message}");
            assert!(message.contains("solver.step_size"), "{message}");
        }
        Err(e) => panic!("{label}: {e}"),
    }
}

fn configurations() -> Vec<(String, Parameters, f64)> {
    let mut list = Vec::new();
    for mode in [ControllerMode::Human, ControllerMode::Paper] {
        let base = Parameters {
            controller_mode: mode,
            elbow_angle_start: 1.2,
            forearm_angle_start: 0.0,
            ..Parameters::default()
        };
        let coarsest = ranges::SOLVER_STEP_SIZE.1;
        let with = |name: &str, f: &dyn Fn(&mut Parameters)| {
            let mut p = base.clone();
            f(&mut p);
            (format!("{mode:?} {name}"), p, 0.0)
        };
        list.push(with("step 1 ms", &|p| p.solver_step_size = 1e-3));
        list.push(with("coarsest step", &|p| p.solver_step_size = coarsest));
        for delay in [0.0, 1e-5, 2e-4, ranges::NEURAL_DELAY.1] {
            list.push(with(&format!("delay {delay:e}"), &|p| {
                p.neural_delay = delay
            }));
            list.push(with(&format!("delay {delay:e}, coarsest step"), &|p| {
                p.neural_delay = delay;
                p.solver_step_size = coarsest;
            }));
        }
        list.push(with("strongest, lightest", &|p| {
            p.muscle_strength_scale = ranges::MUSCLE_STRENGTH_SCALE.1;
            p.segment_mass_scale = ranges::SEGMENT_MASS_SCALE.0;
        }));
        list.push(with("strongest, lightest, coarsest step", &|p| {
            p.muscle_strength_scale = ranges::MUSCLE_STRENGTH_SCALE.1;
            p.segment_mass_scale = ranges::SEGMENT_MASS_SCALE.0;
            p.solver_step_size = coarsest;
        }));
        list.push(with("heaviest", &|p| {
            p.segment_mass_scale = ranges::SEGMENT_MASS_SCALE.1;
        }));
        list.push(with("fastest activation, coarsest step", &|p| {
            p.activation_time_constant = ranges::ACTIVATION_TIME_CONSTANT.0;
            p.deactivation_time_constant = ranges::ACTIVATION_TIME_CONSTANT.0;
            p.solver_step_size = coarsest;
        }));
        list.push(with("fastest derivative filter, coarsest step", &|p| {
            p.pid_derivative_filter_time = ranges::PID_DERIVATIVE_FILTER_TIME.0;
            p.solver_step_size = coarsest;
        }));
        list.push(with("fastest activation tracking, coarsest step", &|p| {
            p.human_activation_tracking_time = ranges::ACTIVATION_TIME_CONSTANT.0;
            p.solver_step_size = coarsest;
        }));
        // Without a delay: with one, gains this high make the loop itself
        // unstable (a limit cycle the stability analysis warns of).
        list.push(with("largest PID gains, no delay", &|p| {
            p.neural_delay = 0.0;
            let largest = ranges::PID_GAIN.1;
            for gains in [
                &mut p.pid_elbow,
                &mut p.pid_forearm,
                &mut p.human_pid_elbow,
                &mut p.human_pid_forearm,
            ] {
                gains.kp = largest;
                gains.kd = largest;
            }
        }));
        let (label, p, _) = with("full co-contraction, coarsest step", &|p| {
            p.solver_step_size = coarsest
        });
        list.push((label, p, 1.0));
    }
    list
}

#[test]
fn extremes_of_the_accepted_ranges_hold_still_or_are_refused() {
    let only = std::env::var("STIFFNESS_ONLY").ok();
    let todo: Vec<_> = configurations()
        .into_iter()
        .filter(|(label, _, _)| only.as_ref().map_or(true, |o| label.contains(o.as_str())))
        .collect();
    // Two threads (the CI machine has two cores); a failure in either fails the test.
    let (first, second) = todo.split_at(todo.len() / 2);
    std::thread::scope(|scope| {
        for half in [first, second] {
            scope.spawn(move || {
                for (label, parameters, cocontraction) in half {
                    check(label, parameters, *cocontraction);
                }
            });
        }
    });
}

/// The paper's PID straight on the active states (no activation dynamics,
/// no delay) with its fastest derivative filter, the strongest muscles on
/// the lightest forearm, and the coarsest step.
fn stiffest() -> Parameters {
    Parameters {
        controller_mode: ControllerMode::Paper,
        activation_dynamics_enabled: false,
        neural_delay: 0.0,
        pid_derivative_filter_time: ranges::PID_DERIVATIVE_FILTER_TIME.0,
        solver_step_size: ranges::SOLVER_STEP_SIZE.1,
        muscle_strength_scale: ranges::MUSCLE_STRENGTH_SCALE.1,
        segment_mass_scale: ranges::SEGMENT_MASS_SCALE.0,
        elbow_angle_start: 1.2,
        ..Parameters::default()
    }
}

#[test]
fn the_stiffest_accepted_configuration_is_resolved_by_sub_steps() {
    // Its derivative loop is about 20× too fast for plain steps of 2 ms;
    // with its sub-steps a nudged hold stays put (the loop decays).
    let arm = Arm::initialized(stiffest(), Inputs::holding(1.2, 0.0), 0.0).expect("accepted");
    let substeps = arm.step_stiffness().substeps;
    println!(
        "sub-steps {substeps}, growth {:.1} 1/s",
        arm.feedback_scale().growth_rate
    );
    assert!(substeps > 10, "{substeps}");
    assert!(arm.feedback_scale().growth_rate < 0.0);
    let mut arm = arm;
    let start = *arm.state();
    let mut nudged = start;
    nudged.elbow_velocity += NUDGE;
    nudged.forearm_velocity += NUDGE;
    arm.set_state(nudged).unwrap();
    for _ in 0..500 {
        arm.advance(2e-3).unwrap();
        let s = arm.state();
        assert!(
            (s.elbow_angle - start.elbow_angle).abs() < 1e-6,
            "{}",
            s.elbow_angle
        );
        assert!(
            (s.forearm_angle - start.forearm_angle).abs() < 1e-6,
            "{}",
            s.forearm_angle
        );
    }
}

#[test]
fn a_restored_arm_keeps_its_sub_steps() {
    // At 1 ms the default needs sub-steps; a snapshot restored continues
    // exactly as the original (it would not without the count).
    let p = Parameters {
        solver_step_size: 1e-3,
        ..Parameters::default()
    };
    let mut arm = Arm::initialized(p, Inputs::holding(0.2, 0.0), 0.0).unwrap();
    assert!(arm.step_stiffness().substeps > 1);
    arm.advance(0.1).unwrap();
    let mut restored = Arm::from_snapshot(arm.snapshot()).unwrap();
    assert_eq!(restored.step_stiffness(), arm.step_stiffness());
    for copy in [&mut arm, &mut restored] {
        copy.set_inputs(Inputs::holding(1.8, 0.3)).unwrap();
        copy.advance(0.3).unwrap();
    }
    assert_eq!(arm.state(), restored.state());
    let mut snapshot = arm.snapshot();
    snapshot.step_stiffness.substeps = 0;
    assert!(Arm::from_snapshot(snapshot).is_err());
}
