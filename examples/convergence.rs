//! Convergence study of the internal step: the largest error of each angle
//! (elbow, pronation) of
//! the fast flexion (target 0.2 → 1.8 rad at 0.1 s, back at 0.35 s; 1 ms
//! communication steps) against a run with a much finer step, for a series
//! of steps, and the observed order between successive ones.
//! `cargo run --release --example convergence [-- VARIANT]`.

use activearm::model::{Arm, ControllerMode, Inputs, Parameters};

fn trajectory(parameters: &Parameters, duration: f64, target: f64) -> Vec<(f64, f64)> {
    let mut arm = Arm::initialized(parameters.clone(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    let steps = (duration / 1e-3).round() as usize;
    let mut angles = Vec::with_capacity(steps);
    for k in 0..steps {
        if k == 100 {
            arm.set_inputs(Inputs::holding(target, 0.0)).unwrap();
        }
        if k == 350 {
            arm.set_inputs(Inputs::holding(0.2, 0.0)).unwrap();
        }
        arm.advance(1e-3).unwrap();
        let outputs = arm.outputs();
        angles.push((outputs.elbow_angle, outputs.forearm_angle));
    }
    angles
}

fn main() {
    let variant = std::env::args().nth(1).unwrap_or_default();
    let mut p = Parameters::default();
    match variant.as_str() {
        "nodelay" => p.neural_delay = 0.0,
        "noact" => p.activation_dynamics_enabled = false,
        "paper" => {
            p.controller_mode = ControllerMode::Paper;
            p.activation_dynamics_enabled = false;
            p.neural_delay = 0.0;
        }
        "paperdelay" => {
            p.controller_mode = ControllerMode::Paper;
        }
        _ => {}
    }
    let duration: f64 = std::env::args().nth(2).map_or(0.6, |s| s.parse().unwrap());
    let target: f64 = std::env::args().nth(3).map_or(1.8, |s| s.parse().unwrap());
    let mut reference_parameters = p.clone();
    reference_parameters.solver_step_size = 1e-3 / 512.0;
    let reference = trajectory(&reference_parameters, duration, target);
    let mut previous: Option<f64> = None;
    for k in 0..6 {
        let h = 1e-3 / f64::from(1 << k);
        let mut q = p.clone();
        q.solver_step_size = h;
        let run = trajectory(&q, duration, target);
        let worst = |angle: fn(&(f64, f64)) -> f64| {
            run.iter()
                .zip(&reference)
                .map(|(a, b)| (angle(a) - angle(b)).abs())
                .enumerate()
                .fold((0, 0.0), |m, (k, e)| if e > m.1 { (k, e) } else { m })
        };
        let (at, elbow_error) = worst(|a| a.0);
        let (_, forearm_error) = worst(|a| a.1);
        let error = elbow_error.max(forearm_error);
        let order = previous.map_or(f64::NAN, |e| (e / error).log2());
        println!(
            "h = {:8.3e} s  elbow {:9.3e} rad (t = {:.3} s)  pronation {:9.3e} rad  order (larger) = {:5.2}",
            h,
            elbow_error,
            (at + 1) as f64 * 1e-3,
            forearm_error,
            order
        );
        previous = Some(error);
    }
}
