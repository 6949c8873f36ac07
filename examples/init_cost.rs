//! Wall time of `Arm::initialized` for distinct configurations (no memo
//! hits): the start equilibrium, the stability analysis and its gain
//! search, and the step-stiffness survey; for the default configuration
//! and for paper mode (whose analysis also linearises the excitation
//! clamps at two describing amplitudes), with and without physiology.
//! `cargo run --release --example init_cost`.

use activearm::model::{Arm, ControllerMode, Inputs, Parameters};

/// Mean wall time (s) of `count` initializations at elbow 1.2 rad of
/// `base`, each with another payload (which defeats the memo).
fn mean_initialization_time(base: &Parameters, count: u32) -> f64 {
    let clock = std::time::Instant::now();
    for k in 0..count {
        let p = Parameters {
            elbow_angle_start: 1.2,
            hand_payload_mass: 1e-3 * f64::from(k),
            ..base.clone()
        };
        Arm::initialized(p, Inputs::holding(1.2, 0.0), 0.0).unwrap();
    }
    clock.elapsed().as_secs_f64() / f64::from(count)
}

fn main() {
    let paper = Parameters {
        controller_mode: ControllerMode::Paper,
        activation_dynamics_enabled: false,
        neural_delay: 0.0,
        ..Parameters::default()
    };
    let paper_physiological = Parameters {
        controller_mode: ControllerMode::Paper,
        ..Parameters::default()
    };
    for (name, base) in [
        ("default configuration", Parameters::default()),
        ("paper mode, no delay or activation dynamics", paper),
        ("paper mode behind physiology", paper_physiological),
    ] {
        let each = mean_initialization_time(&base, 40);
        println!(
            "Arm::initialized at elbow 1.2 rad, {name}: {:.2} ms each",
            each * 1e3
        );
        if base.controller_mode == ControllerMode::Paper {
            // The FMU's initialization adds paper mode's check of the
            // elbow range with the chosen gains.
            let arm = Arm::initialized(
                Parameters {
                    elbow_angle_start: 1.2,
                    ..base.clone()
                },
                Inputs::holding(1.2, 0.0),
                0.0,
            )
            .unwrap();
            let clock = std::time::Instant::now();
            let count = 10;
            for _ in 0..count {
                std::hint::black_box(arm.growth_over_elbow_range());
            }
            println!(
                "  and its elbow-range check (fmi2ExitInitializationMode): {:.2} ms",
                clock.elapsed().as_secs_f64() * 1e3 / f64::from(count)
            );
        }
    }
}
