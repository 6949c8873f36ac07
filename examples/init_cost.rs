//! Wall time of `Arm::initialized` for distinct configurations (no memo
//! hits): the start equilibrium, the stability analysis and its gain
//! search, and the step-stiffness survey.
//! `cargo run --release --example init_cost`.

use activearm::model::{Arm, Inputs, Parameters};

fn main() {
    let count = 40;
    let clock = std::time::Instant::now();
    for k in 0..count {
        // A payload differing in each run defeats the memo.
        let p = Parameters {
            elbow_angle_start: 1.2,
            hand_payload_mass: 1e-3 * f64::from(k),
            ..Parameters::default()
        };
        Arm::initialized(p, Inputs::holding(1.2, 0.0), 0.0).unwrap();
    }
    let each = clock.elapsed().as_secs_f64() / f64::from(count);
    println!(
        "Arm::initialized at elbow 1.2 rad: {:.2} ms each",
        each * 1e3
    );
}
