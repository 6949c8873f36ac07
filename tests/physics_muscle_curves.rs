//! The muscles' strength and passive curves and the shoulder's share of the
//! biarticular paths against MoBL-ARMS 4.1 (issue 11, point 2 and 3): the
//! data of `data/` (copied from the project's reference set, sources in
//! data/anatomy.md), each within its stated tolerance.

use std::f64::consts::FRAC_PI_2;

mod common;

use common::DataTable;

use activearm::model::muscle::{
    muscle_force, muscles, muscles_at_shoulder_flexion, MuscleId, MuscleProperties,
};

/// Isometric moment (N·m) about the elbow (or forearm) axis of the muscles
/// whose moment arm has the given sign, at full activation, passive included.
fn isometric(set: &[MuscleProperties; 9], elbow: f64, about_elbow: bool, sign: f64) -> f64 {
    set.iter()
        .map(|m| {
            let at = m.path().at(elbow, 0.0);
            let arm = if about_elbow {
                at.elbow_moment_arm
            } else {
                at.forearm_moment_arm
            };
            if arm * sign > 0.0 {
                muscle_force(m, 1.0, at.length, 0.0, 1.0).tension * arm
            } else {
                0.0
            }
        })
        .sum()
}

#[test]
fn flexion_strength_peaks_near_90_degrees_within_the_literature_range() {
    let set = muscles();
    let angles: Vec<f64> = (0..=140).map(|d| (d as f64).to_radians()).collect();
    let moments: Vec<f64> = angles
        .iter()
        .map(|&a| isometric(&set, a, true, 1.0))
        .collect();
    let (peak_index, peak) =
        moments.iter().enumerate().fold(
            (0, 0.0),
            |best, (i, &m)| if m > best.1 { (i, m) } else { best },
        );
    let peak_angle = angles[peak_index].to_degrees();
    // Adult men: 60–90 N·m (data/anatomy.md [lit]); MoBL: 89 N·m at 90°.
    assert!(
        (60.0..=90.0).contains(&peak),
        "peak flexion moment {peak} N·m"
    );
    assert!(
        (75.0..=105.0).contains(&peak_angle),
        "peak at {peak_angle}°"
    );
    assert!(
        moments[0] < 0.5 * peak,
        "weaker when extended: {}",
        moments[0]
    );
}

#[test]
fn strength_follows_mobl() {
    let set = muscles();
    // MoBL's flexor moment at elbow 0/30/60/90/120/130° (data/anatomy.md): the
    // issue asks 15 %; the fit gives ≤ 8 %, held here to 10 %.
    for (degrees, mobl) in [
        (0.0, 24.0),
        (30.0, 44.0),
        (60.0, 72.0),
        (90.0, 89.0),
        (120.0, 57.0),
        (130.0, 40.0),
    ] {
        let flexion = isometric(&set, f64::to_radians(degrees), true, 1.0);
        assert!(
            (flexion / mobl - 1.0).abs() <= 0.10,
            "flexion at {degrees}°: {flexion:.1} N·m against MoBL's {mobl}"
        );
    }
    // Extension ≈ 40, pronation ≈ 7, supination ≈ 15 N·m at 90°: 20 %.
    let extension = -isometric(&set, FRAC_PI_2, true, -1.0);
    let pronation = isometric(&set, FRAC_PI_2, false, 1.0);
    let supination = -isometric(&set, FRAC_PI_2, false, -1.0);
    for (name, value, mobl) in [
        ("extension", extension, 40.0),
        ("pronation", pronation, 7.0),
        ("supination", supination, 15.0),
    ] {
        assert!(
            (value / mobl - 1.0).abs() <= 0.2,
            "{name}: {value:.1} N·m against MoBL's {mobl}"
        );
    }
}

#[test]
fn passive_elbow_moment_follows_mobl_at_both_shoulder_postures() {
    let table = DataTable::read("mobl_passive_elbow.csv");
    let rows = &table.rows;
    let (elbow, shoulder, moment) = (
        table.column("elbow_deg"),
        table.column("shoulder_elv_deg"),
        table.column("passive_moment_Nm"),
    );
    let mut postures = std::collections::BTreeSet::new();
    for row in rows {
        let set = muscles_at_shoulder_flexion(row[shoulder].to_radians());
        let model: f64 = set
            .iter()
            .map(|m| {
                let at = m.path().at(row[elbow].to_radians(), 0.0);
                muscle_force(m, 0.0, at.length, 0.0, 1.0).tension * at.elbow_moment_arm
            })
            .sum();
        let tolerance = (0.25 * row[moment].abs()).max(0.3);
        assert!(
            (model - row[moment]).abs() <= tolerance,
            "elbow {}°, shoulder {}°: {model:.3} N·m against MoBL's {:.3}",
            row[elbow],
            row[shoulder],
            row[moment]
        );
        postures.insert(row[shoulder] as i64);
    }
    assert_eq!(postures.into_iter().collect::<Vec<_>>(), [0, 90]);
}

#[test]
fn the_shoulder_lengthens_the_biarticular_muscles_as_in_mobl() {
    let table = DataTable::read("mobl_shoulder_biarticular.csv");
    let rows = &table.rows;
    let (shoulder, plane, elbow) = (
        table.column("shoulder_elv_deg"),
        table.column("elv_angle_deg"),
        table.column("elbow_deg"),
    );
    let hanging = muscles();
    // Length change within 0.1 mm for the biceps heads, 1.2 mm for TRIlong
    // (its wrap jumps are smoothed); the others do not cross the shoulder.
    let cases = [
        (MuscleId::BIClong, 1e-4),
        (MuscleId::BICshort, 1e-4),
        (MuscleId::TRIlong, 1.2e-3),
    ];
    let mut checked = 0;
    for row in rows
        .iter()
        .filter(|r| r[plane] == 90.0 && r[shoulder] <= 90.0)
    {
        let (q, e) = (row[shoulder].to_radians(), row[elbow].to_radians());
        let raised = muscles_at_shoulder_flexion(q);
        let base = rows
            .iter()
            .find(|r| r[plane] == 90.0 && r[shoulder] == 0.0 && r[elbow] == row[elbow])
            .unwrap();
        for (id, tolerance) in cases {
            let name = format!("{}_length_m", id.name());
            let mobl = row[table.column(&name)] - base[table.column(&name)];
            let model = raised[id.index()].path().at(e, 0.0).length
                - hanging[id.index()].path().at(e, 0.0).length;
            assert!(
                (model - mobl).abs() <= tolerance,
                "{id:?} at shoulder {}°, elbow {}°: {model:.5} m against {mobl:.5}",
                row[shoulder],
                row[elbow]
            );
            checked += 1;
        }
        // The other muscles' paths do not change.
        for m in MuscleId::ALL
            .iter()
            .filter(|m| !cases.iter().any(|(id, _)| id == *m))
        {
            assert_eq!(
                raised[m.index()].path().at(e, 0.0),
                hanging[m.index()].path().at(e, 0.0)
            );
            assert_eq!(raised[m.index()].shoulder_moment_arm(), 0.0);
        }
    }
    assert_eq!(checked, 3 * 10 * 14);
}

#[test]
fn the_shoulder_moment_arm_is_minus_the_length_gradient() {
    let h = 1e-6;
    // Inside the fitted 0–π/2 and on the straight continuation outside it
    // (across both of its ends too, where the path is C¹: the central
    // difference is then off by O(h)).
    for q in [-2.0, -h, 0.0, 0.3, 0.8, 1.2, FRAC_PI_2, FRAC_PI_2 + h, 2.5] {
        let (below, at, above) = (
            muscles_at_shoulder_flexion(q - h),
            muscles_at_shoulder_flexion(q),
            muscles_at_shoulder_flexion(q + h),
        );
        for m in MuscleId::ALL {
            let length = |set: &[MuscleProperties; 9]| set[m.index()].path().at(1.0, 0.3).length;
            let gradient = (length(&above) - length(&below)) / (2.0 * h);
            let arm = at[m.index()].shoulder_moment_arm();
            assert!(
                (arm + gradient).abs() < 1e-7,
                "{m:?} at {q}: arm {arm} against −dl/dq {}",
                -gradient
            );
        }
    }
    // The biceps heads flex the shoulder when it hangs (MoBL: +7.7 and
    // +13.9 mm), TRIlong extends it (−15.9 mm): signs, and size within 2 mm
    // (TRIlong's fit follows its lengths, whose wrap jumps its moment-arm
    // column does not show: −17.7 mm).
    let hanging = muscles_at_shoulder_flexion(0.0);
    for (id, mobl) in [
        (MuscleId::BIClong, 7.7e-3),
        (MuscleId::BICshort, 13.9e-3),
        (MuscleId::TRIlong, -15.9e-3),
    ] {
        let arm = hanging[id.index()].shoulder_moment_arm();
        assert!((arm - mobl).abs() < 2e-3, "{id:?}: {arm}");
    }
}

#[test]
fn outside_the_fitted_range_the_shoulder_paths_stay_physical() {
    // shoulder.flexion accepts −π…π; MoBL's fit covers 0–π/2. Beyond, each
    // length changes at the end's moment arm: no quartic run-away, every
    // fibre still beyond its tendon slack, so the muscles keep their force.
    let hanging = muscles();
    for q in [
        -std::f64::consts::PI,
        -FRAC_PI_2,
        3.0 * FRAC_PI_2 / 2.0,
        std::f64::consts::PI,
    ] {
        let set = muscles_at_shoulder_flexion(q);
        for m in MuscleId::ALL {
            let length = set[m.index()].path().at(1.0, 0.0).length;
            let change = length - hanging[m.index()].path().at(1.0, 0.0).length;
            assert!(change.abs() < 0.1, "{m:?} at {q}: {change} m");
            assert!(
                length
                    > set[m.index()].tendon_slack_length()
                        + 0.3 * set[m.index()].optimal_fiber_length(),
                "{m:?} at {q}: slack"
            );
        }
    }
}

/// The relaxed forearm (every gain 0, no activation, upper arm hanging)
/// released at rest from 1.2 rad comes to rest where MoBL's passive moment
/// (shoulder 0) carries this model's forearm and hand weight, within
/// 0.06 rad (it rested at 0.585 rad, 0.16 rad too flexed, before the
/// muscles got MoBL's passive curves), and gets there as a lightly damped
/// pendulum: at least three swings through the rest angle, each smaller.
#[test]
fn the_relaxed_forearm_rests_at_mobls_passive_equilibrium() {
    use activearm::model::{Inputs, Parameters, GRAVITY};
    let p = Parameters::relaxed(1.2);
    let mut arm = activearm::model::Arm::initialized(p, Inputs::holding(1.2, 0.0), 0.0).unwrap();
    let weight_moment = arm.physics().segments.mass_moment * GRAVITY;
    let mut angles = Vec::new();
    common::run(&mut arm, 10.0, 1e-3, |a| {
        angles.push(a.outputs().elbow_angle)
    });
    let rest = *angles.last().unwrap();
    let table = DataTable::read("mobl_passive_elbow.csv");
    let (elbow, shoulder, moment) = (
        table.column("elbow_deg"),
        table.column("shoulder_elv_deg"),
        table.column("passive_moment_Nm"),
    );
    let curve: Vec<(f64, f64)> = table
        .rows
        .iter()
        .filter(|r| r[shoulder] == 0.0)
        .map(|r| {
            let theta = r[elbow].to_radians();
            (theta, r[moment] - weight_moment * theta.sin())
        })
        .collect();
    let equilibrium = curve
        .windows(2)
        .find_map(|w| {
            let ((t0, r0), (t1, r1)) = (w[0], w[1]);
            (r0 >= 0.0 && r1 < 0.0).then(|| t0 + (t1 - t0) * r0 / (r0 - r1))
        })
        .expect("MoBL's passive moment balances the weight in range");
    assert!(
        (rest - equilibrium).abs() <= 0.06,
        "rests at {rest:.3} rad, MoBL's passive equilibrium {equilibrium:.3} rad"
    );
    // Swings: the peaks' distances from rest between crossings of it.
    let mut peaks = Vec::new();
    let mut peak: f64 = 0.0;
    for pair in angles.windows(2) {
        let (a, b) = (pair[0] - rest, pair[1] - rest);
        peak = peak.max(b.abs());
        if a * b < 0.0 {
            peaks.push(peak);
            peak = 0.0;
        }
    }
    let visible: Vec<f64> = peaks.into_iter().filter(|p| *p > 0.01).collect();
    assert!(visible.len() >= 3, "swings {visible:?}");
    // Each full swing (two half-swings on) smaller: the swing decays.
    assert!(
        visible.windows(3).all(|w| w[2] < w[0]),
        "swings {visible:?}"
    );
    assert!(
        *visible.last().unwrap() < 0.5 * visible[0],
        "swings {visible:?}"
    );
}

/// The elbow pendulum test (Son et al. 1993, data/anatomy.md: 40 healthy
/// subjects, prone): the first two peak angular velocities, 6.19 ± 1.34 and
/// 5.17 ± 1.03 rad/s. Here the upper arm hangs and an upper-arm
/// acceleration turns the effective gravity across it, forward; the relaxed
/// forearm is released at 0.05 rad, near full extension (assumed: the usual
/// prone set-up drops it from horizontal, the abstract gives no angle). The
/// first swing flexes; both peaks within 2 SD of the subjects' means, the
/// second smaller. The same arm without its joints' damping and friction
/// swings on undiminished and fails the same criterion: the test tells a
/// damped swing from an undamped one.
#[test]
fn the_relaxed_forearm_swings_as_in_the_elbow_pendulum_test() {
    use activearm::model::joint::PassiveJoint;
    use activearm::model::{Arm, Inputs, Parameters, GRAVITY};
    const MEASURED: [(f64, f64); 2] = [(6.19, 1.34), (5.17, 1.03)];
    let release = 0.05;
    let swing = |joints: Option<(PassiveJoint, PassiveJoint)>| -> Vec<f64> {
        let inputs = Inputs {
            shoulder_acceleration: [-GRAVITY, 0.0, -GRAVITY],
            ..Inputs::holding(release, 0.0)
        };
        let mut arm = Arm::initialized(Parameters::relaxed(release), inputs, 0.0).unwrap();
        if let Some((elbow, forearm)) = joints {
            arm.set_joints(elbow, forearm);
        }
        let mut velocities = Vec::new();
        common::run(&mut arm, 1.5, 1e-3, |a| {
            velocities.push(a.outputs().elbow_velocity)
        });
        // Signed velocity extrema, one per half-swing.
        velocities
            .windows(3)
            .filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0 && w[1].abs() > 0.05)
            .map(|w| w[1])
            .collect()
    };
    let like_the_subjects = |peaks: &[f64]| {
        peaks.len() >= 2
            && peaks
                .iter()
                .zip(MEASURED)
                .all(|(peak, (mean, sd))| (peak.abs() - mean).abs() <= 2.0 * sd)
            && peaks[1].abs() < peaks[0].abs()
    };
    let peaks = swing(None);
    assert!(peaks[0] > 0.0, "the first swing flexes: {peaks:?}");
    assert!(
        like_the_subjects(&peaks),
        "peaks {peaks:?}, subjects {MEASURED:?}"
    );
    let undamped = |joint: PassiveJoint| PassiveJoint {
        damping: 0.0,
        friction_moment: 0.0,
        ..joint
    };
    let free = swing(Some((
        undamped(PassiveJoint::elbow()),
        undamped(PassiveJoint::forearm()),
    )));
    assert!(!like_the_subjects(&free), "undamped peaks {free:?}");
}

/// `shoulder.muscle_moment` is the biarticular muscles' tension times their
/// shoulder moment arm (as MoBL gives it at the shoulder posture), and the
/// one-joint muscles add nothing to it.
#[test]
fn the_shoulder_muscle_moment_is_the_biarticular_tensions_times_their_arms() {
    use activearm::model::{Arm, Inputs, Parameters};
    for shoulder in [0.0, 0.6, FRAC_PI_2] {
        let p = Parameters {
            elbow_angle_start: 1.0,
            ..Parameters::default()
        };
        let inputs = Inputs {
            cocontraction: 0.2,
            shoulder_flexion: shoulder,
            ..Inputs::holding(1.0, 0.0)
        };
        let mut arm = Arm::initialized(p, inputs, 0.0).unwrap();
        arm.set_inputs(Inputs {
            shoulder_flexion: shoulder,
            ..Inputs::holding(1.6, 0.3)
        })
        .unwrap();
        arm.advance(0.2).unwrap();
        let o = arm.outputs();
        let set = muscles_at_shoulder_flexion(shoulder);
        let mut expected = 0.0;
        for (m, tension) in set.iter().zip(o.force) {
            let biarticular = matches!(
                m.id(),
                MuscleId::BIClong | MuscleId::BICshort | MuscleId::TRIlong
            );
            assert_eq!(m.shoulder_moment_arm() != 0.0, biarticular, "{:?}", m.id());
            expected += tension * m.shoulder_moment_arm();
        }
        assert!(expected.abs() > 0.1, "shoulder {shoulder}: {expected}");
        assert!((o.shoulder_muscle_moment - expected).abs() <= 1e-12 * expected.abs());
    }
}
