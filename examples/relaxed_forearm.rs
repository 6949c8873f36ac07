//! Issue 11 point 3: the relaxed forearm (every gain 0, no activation) with
//! the upper arm hanging, released at rest from 1.2 rad: where it comes to
//! rest and how its swing decays, beside MoBL-ARMS 4.1's passive
//! equilibrium (data/mobl_passive_elbow.csv, shoulder 0, with this model's
//! own forearm + hand gravity moment) and MoBL's passive BIClong force.
//! Then the elbow pendulum test of Son et al. (1993): the relaxed forearm
//! released near full extension with gravity across the upper arm, its
//! first two peak angular velocities beside the 40 healthy subjects'
//! (data/anatomy.md), at two release angles (the source gives none) and
//! without the joints' damping and friction.
//! `cargo run --release --example relaxed_forearm`.

use activearm::model::joint::{PassiveJoint, ELBOW_RANGE};
use activearm::model::{Arm, Inputs, MuscleId, Parameters, GRAVITY};

const RELEASE: f64 = 1.2;
const DURATION: f64 = 10.0;
const STEP: f64 = 1e-3;

fn relaxed(elbow_angle_start: f64) -> Arm {
    let p = Parameters::relaxed(elbow_angle_start);
    Arm::initialized(p, Inputs::holding(elbow_angle_start, 0.0), 0.0).unwrap()
}

/// MoBL's passive moment (N·m, + = flexion) at the shoulder-0 rows, linear
/// between its 5° samples.
fn mobl_passive() -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string("data/mobl_passive_elbow.csv").expect("data/");
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            (v[1] == 0.0).then(|| (v[0].to_radians(), v[2], v[3]))
        })
        .collect()
}

fn main() {
    let mut arm = relaxed(RELEASE);
    let weight_moment = arm.physics().segments.mass_moment * GRAVITY;
    let mut angles = Vec::new();
    for _ in 0..(DURATION / STEP) as usize {
        arm.advance(STEP).unwrap();
        angles.push(arm.outputs().elbow_angle);
    }
    let rest = *angles.last().unwrap();
    // Swing extrema (turning points) and their distance from rest.
    let mut extrema = Vec::new();
    for k in 1..angles.len() - 1 {
        let (a, b, c) = (angles[k - 1], angles[k], angles[k + 1]);
        if (b - a) * (c - b) < 0.0 && (b - rest).abs() > 1e-4 {
            extrema.push(((k + 1) as f64 * STEP, b));
        }
    }
    println!("relaxed forearm released at {RELEASE} rad (upper arm hanging, every gain 0):");
    println!(
        "  comes to rest at {rest:.3} rad ({:.1} deg)",
        rest.to_degrees()
    );
    for (t, a) in extrema.iter().take(8) {
        println!(
            "  turning point t = {t:.3} s: {a:.4} rad ({:+.4} from rest)",
            a - rest
        );
    }
    let ratios: Vec<f64> = extrema
        .windows(2)
        .map(|w| ((w[1].1 - rest) / (w[0].1 - rest)).abs())
        .collect();
    let shown: Vec<String> = ratios.iter().take(6).map(|r| format!("{r:.2}")).collect();
    println!(
        "  successive half-swing amplitude ratios: {}",
        shown.join(", ")
    );
    let settle = angles
        .iter()
        .rposition(|a| (a - rest).abs() > 0.01)
        .map_or(0.0, |k| (k + 1) as f64 * STEP);
    println!("  within 0.01 rad of rest from t = {settle:.2} s");
    // MoBL's passive equilibrium with this model's gravity moment W·sin θ.
    let mobl = mobl_passive();
    let residual = |(theta, passive, _): &(f64, f64, f64)| passive - weight_moment * theta.sin();
    let equilibrium = mobl.windows(2).find_map(|w| {
        let (r0, r1) = (residual(&w[0]), residual(&w[1]));
        (r0 >= 0.0 && r1 < 0.0).then(|| w[0].0 + (w[1].0 - w[0].0) * r0 / (r0 - r1))
    });
    println!("  forearm + hand gravity moment W = {weight_moment:.3} N·m (× sin θ)");
    match equilibrium {
        Some(theta) => println!(
            "  MoBL's passive moment balances it at {theta:.3} rad ({:.1} deg): the model rests \
             {:+.3} rad from there",
            theta.to_degrees(),
            rest - theta
        ),
        None => println!("  MoBL's passive moment does not balance it in 0–130°"),
    }
    // Passive moment and BIClong passive force here and in MoBL.
    for degrees in [0.0_f64, 5.0, 25.0, 35.0] {
        let arm = relaxed(degrees.to_radians().max(1e-3));
        let out = arm.outputs();
        let row = mobl
            .iter()
            .find(|r| (r.0.to_degrees() - degrees).abs() < 1e-6);
        let (mobl_moment, mobl_biclong) = row.map_or((f64::NAN, f64::NAN), |r| (r.1, r.2));
        println!(
            "  at {degrees:4.1} deg: passive muscle moment {:.3} N·m (MoBL {mobl_moment:.3}), \
             BIClong passive force {:.1} N (MoBL {mobl_biclong:.1})",
            out.elbow_muscle_moment,
            out.force[MuscleId::BIClong as usize]
        );
    }
    pendulum_test();
}

/// Son et al. 1993 (data/anatomy.md), 40 healthy subjects: mean and SD of
/// the first and second peak angular velocities (rad/s).
const MEASURED_PEAKS: [(f64, f64); 2] = [(6.19, 1.34), (5.17, 1.03)];

/// Release angles (rad) of the pendulum test: near full extension, clear
/// of the extension stop (the usual prone set-up drops the forearm from
/// horizontal; the abstract gives no angle), and a lower release, to show
/// how much the assumption matters.
const RELEASES: [f64; 2] = [0.05, 0.2];

/// The elbow pendulum test as usually set up: the subject prone, the upper
/// arm on the table, the relaxed forearm released near horizontal to swing
/// down under gravity (assumed: the abstract says only "prone"). Here the
/// upper arm hangs and an upper-arm acceleration turns the effective
/// gravity forward, across the upper arm in the elbow's plane (the
/// biarticular muscles see a hanging shoulder, not the test's). The peak
/// angular velocities of the first swings and the largest angle reached;
/// `joints` replaces the passive joints (the undamped control).
fn pendulum(release: f64, joints: Option<(PassiveJoint, PassiveJoint)>) -> (Vec<f64>, f64) {
    let p = Parameters::relaxed(release);
    let inputs = Inputs {
        // Effective gravity g·x̂: g·(−ẑ) minus this acceleration.
        shoulder_acceleration: [-GRAVITY, 0.0, -GRAVITY],
        ..Inputs::holding(release, 0.0)
    };
    let mut arm = Arm::initialized(p, inputs, 0.0).unwrap();
    if let Some((elbow, forearm)) = joints {
        arm.set_joints(elbow, forearm);
    }
    let mut velocities = Vec::new();
    let mut largest_angle: f64 = 0.0;
    for _ in 0..(4.0 / STEP) as usize {
        arm.advance(STEP).unwrap();
        velocities.push(arm.outputs().elbow_velocity);
        largest_angle = largest_angle.max(arm.outputs().elbow_angle);
    }
    (velocity_peaks(&velocities), largest_angle)
}

fn pendulum_test() {
    println!("elbow pendulum test (Son et al. 1993, 40 healthy subjects, prone; release assumed):");
    let measured: Vec<String> = MEASURED_PEAKS
        .iter()
        .map(|(mean, sd)| format!("{mean:.2} ± {sd:.2}"))
        .collect();
    println!(
        "  subjects' peak angular velocities: {} rad/s (ratio of the means {:.2})",
        measured.join(", "),
        MEASURED_PEAKS[1].0 / MEASURED_PEAKS[0].0
    );
    for release in RELEASES {
        let (peaks, largest_angle) = pendulum(release, None);
        let peak = |k: usize| peaks.get(k).copied().unwrap_or(f64::NAN);
        let sds: Vec<String> = MEASURED_PEAKS
            .iter()
            .enumerate()
            .map(|(k, (mean, sd))| format!("{:.2} ({:+.1} SD)", peak(k), (peak(k) - mean) / sd))
            .collect();
        println!(
            "  released at {release:.2} rad: {} rad/s, ratio {:.2}; the first swing reaches \
             {largest_angle:.3} rad (flexion range end {:.3})",
            sds.join(", "),
            peak(1) / peak(0),
            ELBOW_RANGE.1
        );
    }
    let undamped = |joint: PassiveJoint| PassiveJoint {
        damping: 0.0,
        friction_moment: 0.0,
        ..joint
    };
    let joints = (
        undamped(PassiveJoint::elbow()),
        undamped(PassiveJoint::forearm()),
    );
    let (peaks, _) = pendulum(RELEASES[0], Some(joints));
    let shown: Vec<String> = peaks.iter().take(3).map(|p| format!("{p:.2}")).collect();
    println!(
        "  without the joints' damping and friction (released at {:.2} rad): {} rad/s",
        RELEASES[0],
        shown.join(", ")
    );
}

/// The magnitudes of the successive extrema of the angular velocity (one
/// per half-swing), from the first.
fn velocity_peaks(velocities: &[f64]) -> Vec<f64> {
    velocities
        .windows(3)
        .filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0 && w[1].abs() > 0.05)
        .map(|w| w[1].abs())
        .collect()
}
