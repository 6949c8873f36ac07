use activearm::model::{Arm, ControllerMode, Inputs, Parameters};
fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let p = match mode.as_str() {
        "paper" => Parameters {
            controller_mode: ControllerMode::Paper,
            activation_dynamics_enabled: false,
            neural_delay: 0.0,
            ..Parameters::default()
        },
        "paper_off" => Parameters {
            controller_mode: ControllerMode::Paper,
            activation_dynamics_enabled: false,
            neural_delay: 0.0,
            solver_error_control: false,
            ..Parameters::default()
        },
        "paper_phys" => Parameters {
            controller_mode: ControllerMode::Paper,
            ..Parameters::default()
        },
        "paper_phys_off" => Parameters {
            controller_mode: ControllerMode::Paper,
            solver_error_control: false,
            ..Parameters::default()
        },
        _ => Parameters::default(),
    };
    let reps: usize = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1);
    for _ in 0..reps {
        let mut arm = Arm::new(p.clone(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
        let mut returned = false;
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let a = arm.state().elbow_angle;
            let target = if t < 0.1 - 1e-12 || returned {
                0.2
            } else if (a - 1.8).abs() <= 0.05 {
                returned = true;
                0.2
            } else {
                1.8
            };
            arm.set_inputs(Inputs::holding(target, 0.0)).unwrap();
            arm.advance(1e-3).unwrap();
        }

        std::hint::black_box(&arm);
    }
}
