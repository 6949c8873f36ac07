//! Physical extremes through the C API (issue 5): every muscle fully
//! activated at once, the joints driven hard into their end stops, a 20 kg
//! hand load, and the largest loads the inputs accept. The state must stay
//! finite, every step must succeed, and every output must stay within its
//! declared bounds and the angles near the range of motion.

mod fmi_common;

use activearm::fmi::*;
use activearm::model::joint::{ELBOW_RANGE, PRONATION_RANGE};
use activearm::variables::{self, Causality, Kind};
use fmi_common::*;

use fmi2Status::{fmi2OK, fmi2Warning};

/// How far (rad) the soft end stops may be pushed in by the largest loads.
const END_STOP_PENETRATION: f64 = 0.35;

struct Extremes {
    min_elbow: f64,
    max_elbow: f64,
    min_forearm: f64,
    max_forearm: f64,
}

/// Sets `parameters`, initializes, sets `inputs` and steps `duration`,
/// checking every output after every step.
fn run(parameters: &[(&str, f64)], inputs: &[(&str, f64)], duration: f64) -> (Fmu, Extremes) {
    let fmu = Fmu::new();
    for &(name, value) in parameters {
        let status = fmu.set_real(name, value);
        assert!(
            matches!(status, fmi2OK | fmi2Warning),
            "{name} = {value}: {:?}",
            fmu.log.entries()
        );
    }
    // Extreme set-ups may be unstable at the start posture: a warning then.
    fmu.initialize_allowing_instability();
    for &(name, value) in inputs {
        let status = fmu.set_real(name, value);
        assert!(
            matches!(status, fmi2OK | fmi2Warning),
            "{name} = {value}: {:?}",
            fmu.log.entries()
        );
    }
    let outputs: Vec<_> = variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let vrs: Vec<_> = outputs.iter().map(|v| v.value_reference).collect();
    let mut values = vec![0.0; vrs.len()];
    let mut extremes = Extremes {
        min_elbow: f64::INFINITY,
        max_elbow: f64::NEG_INFINITY,
        min_forearm: f64::INFINITY,
        max_forearm: f64::NEG_INFINITY,
    };
    let h = 2e-3;
    let n = (duration / h).round() as usize;
    for k in 0..n {
        let status = fmu.do_step(k as f64 * h, h);
        assert_eq!(status, fmi2OK, "step {k}: {:?}", fmu.log.entries());
        let status = unsafe { fmi2GetReal(fmu.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        assert_eq!(status, fmi2OK);
        for (v, &x) in outputs.iter().zip(&values) {
            assert!(x.is_finite(), "{} = {x} at step {k}", v.name);
            if let Kind::Real { min, max, .. } = v.kind {
                let (low, high) = (min.unwrap_or(f64::MIN), max.unwrap_or(f64::MAX));
                assert!(
                    (low..=high).contains(&x),
                    "{} = {x} outside [{low}, {high}] at step {k}",
                    v.name
                );
            }
            if v.name.starts_with("activation.") || v.name.starts_with("excitation.") {
                assert!((0.0..=1.0).contains(&x), "{} = {x}", v.name);
            }
            if v.name.starts_with("force.") {
                assert!(x >= 0.0, "{} = {x}: muscles only pull", v.name);
            }
        }
        let elbow = fmu.get_real("elbow.angle");
        let forearm = fmu.get_real("forearm.angle");
        extremes.min_elbow = extremes.min_elbow.min(elbow);
        extremes.max_elbow = extremes.max_elbow.max(elbow);
        extremes.min_forearm = extremes.min_forearm.min(forearm);
        extremes.max_forearm = extremes.max_forearm.max(forearm);
    }
    let p = END_STOP_PENETRATION;
    assert!(
        extremes.min_elbow >= ELBOW_RANGE.0 - p && extremes.max_elbow <= ELBOW_RANGE.1 + p,
        "elbow in [{}, {}]",
        extremes.min_elbow,
        extremes.max_elbow
    );
    assert!(
        extremes.min_forearm >= PRONATION_RANGE.0 - p
            && extremes.max_forearm <= PRONATION_RANGE.1 + p,
        "forearm in [{}, {}]",
        extremes.min_forearm,
        extremes.max_forearm
    );
    (fmu, extremes)
}

fn muscles() -> Vec<String> {
    variables::variables()
        .iter()
        .filter_map(|v| v.name.strip_prefix("excitation.").map(str::to_string))
        .collect()
}

/// Full co-contraction (the largest common excitation the inputs can ask
/// for), with and without activation dynamics and the longest neural delay.
#[test]
fn every_muscle_fully_activated_at_once() {
    for dynamics in [false, true] {
        let fmu = Fmu::new();
        let enabled = vr("activation_dynamics.enabled");
        let flag = if dynamics { fmi2True } else { fmi2False };
        assert_eq!(unsafe { fmi2SetBoolean(fmu.c, &enabled, 1, &flag) }, fmi2OK);
        if dynamics {
            for (name, value) in [
                ("neural_delay", 0.2),
                ("activation_dynamics.activation_time_constant", 1e-3),
                ("activation_dynamics.deactivation_time_constant", 1e-3),
            ] {
                assert_eq!(fmu.set_real(name, value), fmi2OK, "{name}");
            }
        }
        fmu.initialize_allowing_instability();
        assert_eq!(fmu.set_real("cocontraction", 1.0), fmi2OK);
        let h = 2e-3;
        for k in 0..750 {
            assert_eq!(
                fmu.do_step(k as f64 * h, h),
                fmi2OK,
                "{:?}",
                fmu.log.entries()
            );
        }
        for m in muscles() {
            let e = fmu.get_real(&format!("excitation.{m}"));
            let a = fmu.get_real(&format!("activation.{m}"));
            let f = fmu.get_real(&format!("force.{m}"));
            // The model decides how co-contraction maps to excitations
            // (README: added to every muscle's); only ranges are asserted.
            eprintln!("dynamics {dynamics}: {m}: excitation {e:.3}, activation {a:.3}");
            assert!((0.0..=1.0).contains(&e), "excitation.{m} = {e}");
            assert!((0.0..=1.0).contains(&a), "activation.{m} = {a}");
            assert!(f.is_finite() && f >= 0.0, "force.{m} = {f}");
        }
        let angle = fmu.get_real("elbow.angle");
        let p = END_STOP_PENETRATION;
        assert!(
            (ELBOW_RANGE.0 - p..=ELBOW_RANGE.1 + p).contains(&angle),
            "{angle}"
        );
    }
    // And through `run`, which checks every output after every step.
    run(&[], &[("cocontraction", 1.0)], 1.5);
}

#[test]
fn joints_driven_into_their_end_stops() {
    let strong = [("muscle.strength_scale", 10.0)];
    // The targets beyond both ends of the range (clamped with a warning),
    // with strong muscles, and loads pushing the same way.
    let (_, up) = run(
        &strong,
        &[
            ("elbow.target", 10.0),
            ("forearm.target", 10.0),
            ("hand.moment.y", -100.0),
        ],
        1.5,
    );
    assert!(up.max_elbow > ELBOW_RANGE.1 - 0.1, "{}", up.max_elbow);
    let (_, down) = run(
        &strong,
        &[
            ("elbow.target", -10.0),
            ("forearm.target", -10.0),
            ("hand.moment.y", 100.0),
        ],
        1.5,
    );
    assert!(down.min_elbow < ELBOW_RANGE.0 + 0.1, "{}", down.min_elbow);
}

#[test]
fn twenty_kilogram_hand_load() {
    for (start, target) in [(0.2, 1.5), (1.5, 1.5), (2.2, 0.0)] {
        run(
            &[("hand.payload_mass", 20.0), ("elbow.angle_start", start)],
            &[("elbow.target", target)],
            2.0,
        );
    }
    // The heaviest accepted load, all mass scaled up, a 100 g braking pulse.
    run(
        &[("hand.payload_mass", 50.0), ("segment.mass_scale", 10.0)],
        &[("shoulder.acceleration.x", -1e3), ("hand.force.z", -1e4)],
        1.0,
    );
}

/// The largest accepted loads: each either runs (finite, in range) or the
/// model gives up with a clean fmi2Discard: the last finite state is kept,
/// the status functions report it, and fmi2Reset recovers the instance.
#[test]
fn largest_loads_run_or_fail_cleanly() {
    let loads: &[&[(&str, f64)]] = &[
        &[("hand.moment.y", -1e3)],
        &[("hand.moment.x", 1e3)],
        &[("hand.force.z", 1e4)],
        &[("hand.force.x", 1e4)],
        &[("hand.force.z", 1e3)],
        &[("shoulder.acceleration.y", 1e3), ("cocontraction", 1.0)],
        &[("hand.moment.y", 1e3), ("hand.force.z", -1e4)],
        &[
            ("hand.force.y", -1e4),
            ("hand.force.z", -1e4),
            ("hand.moment.z", -1e3),
            ("shoulder.acceleration.y", 1e3),
            ("shoulder.acceleration.z", -1e3),
            ("cocontraction", 1.0),
        ],
    ];
    for load in loads {
        let fmu = Fmu::initialized();
        for &(name, value) in *load {
            assert_eq!(fmu.set_real(name, value), fmi2OK);
        }
        let h = 2e-3;
        let mut discarded = false;
        for k in 0..500 {
            match fmu.do_step(k as f64 * h, h) {
                fmi2OK => {}
                fmi2Status::fmi2Discard => {
                    discarded = true;
                    assert!(fmu
                        .log
                        .has(fmi2Status::fmi2Discard, &["fmi2DoStep", "non-finite"]));
                    let mut t = f64::NAN;
                    let mut status = fmi2OK;
                    unsafe {
                        fmi2GetRealStatus(fmu.c, fmi2StatusKind::fmi2LastSuccessfulTime, &mut t);
                        fmi2GetStatus(fmu.c, fmi2StatusKind::fmi2DoStepStatus, &mut status);
                    }
                    assert!(t >= k as f64 * h && t < (k + 1) as f64 * h, "{t}");
                    assert_eq!(status, fmi2Status::fmi2Discard);
                    assert!(fmu.get_real("elbow.angle").is_finite());
                    break;
                }
                other => panic!("{load:?}: step {k} gave {other:?}"),
            }
        }
        eprintln!(
            "{load:?}: {}",
            if discarded { "fmi2Discard" } else { "ran" }
        );
        unsafe { assert_eq!(fmi2Reset(fmu.c), fmi2OK) };
        fmu.initialize();
        fmu.run(START, 10);
    }
}

/// The largest accepted loads drive the joints deep into their end stops;
/// the integrator sub-steps there, so the state stays finite.
#[test]
fn largest_loads_stay_finite() {
    for load in [
        [("hand.moment.y", -1e3)],
        [("hand.moment.x", 1e3)],
        [("hand.force.z", 1e3)],
        [("hand.force.x", 1e4)],
        [("hand.force.y", -1e4)],
    ] {
        run(&[], &load, 1.0);
    }
}

#[test]
fn large_inputs_with_the_coarsest_solver_step() {
    run(
        &[("solver.step_size", 2e-3)],
        &[
            ("hand.force.z", -300.0),
            ("shoulder.acceleration.x", -300.0),
            ("shoulder.acceleration.z", -300.0),
            ("cocontraction", 1.0),
        ],
        1.0,
    );
}
