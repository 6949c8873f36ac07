//! The stability analysis of the linearised closed loop (delay chain
//! included, `activearm::model::stability`) over the posture grid of issue
//! 10, for each controller mode with physiological settings: prints a
//! Markdown summary and, with `--csv PATH`, every cell.
//!
//!     cargo run --release --example stability_grid [-- --csv results/report/stability_linear.csv]
//!
//! Each cell is set up as the FMU's initialization does (`Arm::initialized`:
//! settled at the posture, feedback gains adapted when `controller.adapt_gains`
//! finds the given ones too weakly damped); the growth rate is that of the
//! least stable mode (1/s, negative = every perturbation decays).

use std::fmt::Write as _;

use activearm::model::{Arm, ControllerMode, Inputs, Parameters};

const DELAYS: [f64; 3] = [0.015, 0.025, 0.05];
const ELBOW: [f64; 5] = [0.2, 0.7, 1.2, 1.7, 2.2];
const PRONATION: [f64; 3] = [-1.0, 0.0, 1.0];
const SHOULDER: [f64; 3] = [
    0.0,
    std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_2,
];
const PAYLOAD: [f64; 3] = [0.0, 1.0, 2.0];
const COCONTRACTION: [f64; 3] = [0.0, 0.25, 0.5];
/// A growth rate this close to 0 is a neutral mode: a saturated muscle's
/// feedback integral that no longer acts (no motion grows).
const NEUTRAL: f64 = 1.0e-3;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let csv_path = args
        .iter()
        .position(|a| a == "--csv")
        .and_then(|i| args.get(i + 1));
    let mut csv = String::from(
        "mode,neural_delay,elbow,pronation,shoulder_flexion,payload,cocontraction,growth_rate,elbow_kp_ki_factor,elbow_kd_factor,forearm_kp_ki_factor,forearm_kd_factor\n",
    );
    let mut summary = String::from(
        "| mode | neural_delay (s) | cells | decaying (< 0) | neutral (|λ| < 1e-3) | growing | worst growth (1/s) | gains adapted |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (mode, name) in [
        (ControllerMode::Human, "human"),
        (ControllerMode::Paper, "paper"),
    ] {
        for delay in DELAYS {
            let (mut cells, mut decaying, mut neutral, mut growing, mut adapted) = (0, 0, 0, 0, 0);
            let mut worst = (f64::NEG_INFINITY, String::new());
            for elbow in ELBOW {
                for pronation in PRONATION {
                    for shoulder in SHOULDER {
                        for payload in PAYLOAD {
                            for cocontraction in COCONTRACTION {
                                let parameters = Parameters {
                                    controller_mode: mode,
                                    neural_delay: delay,
                                    activation_dynamics_enabled: true,
                                    elbow_angle_start: elbow,
                                    forearm_angle_start: pronation,
                                    hand_payload_mass: payload,
                                    ..Parameters::default()
                                };
                                let inputs = Inputs {
                                    cocontraction,
                                    shoulder_flexion: shoulder,
                                    ..Inputs::holding(elbow, pronation)
                                };
                                let arm = Arm::initialized(parameters, inputs, 0.0)
                                    .expect("grid cells are valid set-ups");
                                let scale = arm.feedback_scale();
                                let growth = scale.growth_rate;
                                cells += 1;
                                if growth < -NEUTRAL {
                                    decaying += 1;
                                } else if growth <= NEUTRAL {
                                    neutral += 1;
                                } else {
                                    growing += 1;
                                }
                                if !scale.is_given() {
                                    adapted += 1;
                                }
                                let cell = format!(
                                    "elbow {elbow}, pronation {pronation}, shoulder {shoulder:.3}, payload {payload}, cocontraction {cocontraction}"
                                );
                                if growth > worst.0 {
                                    worst = (growth, cell);
                                }
                                let _ = writeln!(
                                    csv,
                                    "{name},{delay},{elbow},{pronation},{shoulder},{payload},{cocontraction},{growth},{},{},{},{}",
                                    scale.elbow.proportional, scale.elbow.derivative,
                                    scale.forearm.proportional, scale.forearm.derivative
                                );
                            }
                        }
                    }
                }
            }
            let _ = writeln!(
                summary,
                "| {name} | {delay} | {cells} | {decaying} | {neutral} | {growing} | {:.3} ({}) | {adapted} |",
                worst.0, worst.1
            );
        }
    }
    println!("{summary}");
    if let Some(path) = csv_path {
        std::fs::write(path, csv).expect("CSV path writable");
    }
}
