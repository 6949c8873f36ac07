//! Muscle geometry and strength: moment arms by virtual work, MoBL data,
//! isometric moments against the literature.

use std::f64::consts::FRAC_PI_2;

mod common;

use common::DataTable;

use activearm::model::body::BodyScale;
use activearm::model::controller::MUSCLE_ROLES;
use activearm::model::joint::{ELBOW_RANGE, PRONATION_RANGE};
use activearm::model::muscle::{
    muscle_force, muscles, muscles_at_shoulder_flexion, MuscleId, MusclePath, MuscleProperties,
    PathGeometry, PathPoint, Pose,
};
use activearm::model::upper_arm::UpperArmMotion;

/// A deterministic spread of poses over the full range of motion.
fn sampled_poses(count: usize) -> Vec<(f64, f64)> {
    // Low-discrepancy (golden-ratio) sequence: covers the square evenly.
    let (a, b) = (0.618_033_988_749_895, 0.754_877_666_246_693);
    (1..=count)
        .map(|k| {
            let u = (k as f64 * a).fract();
            let v = (k as f64 * b).fract();
            (
                ELBOW_RANGE.0 + u * (ELBOW_RANGE.1 - ELBOW_RANGE.0),
                PRONATION_RANGE.0 + v * (PRONATION_RANGE.1 - PRONATION_RANGE.0),
            )
        })
        .collect()
}

#[test]
fn moment_arms_are_minus_the_length_gradient() {
    let h = 1e-6;
    for muscle in muscles() {
        for (elbow, forearm) in sampled_poses(100) {
            let at = muscle.path().at(elbow, forearm);
            let d_elbow = (muscle.path().at(elbow + h, forearm).length
                - muscle.path().at(elbow - h, forearm).length)
                / (2.0 * h);
            let d_forearm = (muscle.path().at(elbow, forearm + h).length
                - muscle.path().at(elbow, forearm - h).length)
                / (2.0 * h);
            assert!(
                (at.elbow_moment_arm + d_elbow).abs() < 1e-6,
                "{:?} elbow at ({elbow}, {forearm}): r {} vs -dl {}",
                muscle.id(),
                at.elbow_moment_arm,
                -d_elbow
            );
            assert!(
                (at.forearm_moment_arm + d_forearm).abs() < 1e-6,
                "{:?} pronation at ({elbow}, {forearm}): r {} vs -dl {}",
                muscle.id(),
                at.forearm_moment_arm,
                -d_forearm
            );
        }
    }
}

/// The nine paths evaluated together equal each muscle's own path, bit for
/// bit, at the shoulder posture the paths were taken at.
fn assert_geometry_matches(set: &[MuscleProperties; 9]) {
    let geometry = PathGeometry::new(set);
    for (elbow, forearm) in sampled_poses(200) {
        for muscle in set {
            let shoulder = muscle.path_shoulder_flexion();
            let together =
                geometry.at_pose(&Pose::new(elbow, forearm), shoulder)[muscle.id().index()];
            let own = PathPoint {
                shoulder_moment_arm: muscle.shoulder_moment_arm(),
                ..muscle.path().at(elbow, forearm)
            };
            assert_eq!(together, own, "{:?}", muscle.id());
        }
    }
}

#[test]
fn the_paths_follow_a_moving_shoulder_as_the_muscles_taken_there() {
    // The arm's paths are taken with the upper arm hanging; at another
    // shoulder flexion they equal the muscle set taken at it (the
    // biarticular muscles' length change and shoulder moment arm), for a
    // scaled body too.
    let body = BodyScale::of(1.6, 60.0);
    let hanging = muscles().map(|m| m.scaled(&body));
    let geometry = PathGeometry::new(&hanging);
    for shoulder in [-1.0, 0.0, 0.4, 1.2, FRAC_PI_2, 2.5] {
        let taken = muscles_at_shoulder_flexion(shoulder).map(|m| m.scaled(&body));
        for (elbow, forearm) in sampled_poses(20) {
            let moving = geometry.at_pose(&Pose::new(elbow, forearm), shoulder);
            for (muscle, at) in taken.iter().zip(moving) {
                let expected = muscle.path().at(elbow, forearm);
                assert!(
                    (at.length - expected.length).abs() < 1e-15,
                    "{:?} at shoulder {shoulder}",
                    muscle.id()
                );
                assert_eq!(at.elbow_moment_arm, expected.elbow_moment_arm);
                assert_eq!(at.forearm_moment_arm, expected.forearm_moment_arm);
                assert_eq!(at.shoulder_moment_arm, muscle.shoulder_moment_arm());
            }
        }
    }
}

#[test]
fn all_paths_at_once_equal_each_muscles_own_path() {
    // The hot path evaluates the nine paths together, each shared polynomial
    // once: the biceps heads share one fit, the three triceps heads another
    // (MoBL gives each pair the same moment arms).
    let set = muscles();
    assert_eq!(PathGeometry::new(&set).polynomial_count(), 6);
    assert_geometry_matches(&set);
    // Nine distinct polynomials (the wide evaluation) match too.
    let mut distinct = set;
    for (k, muscle) in distinct.iter_mut().enumerate() {
        let reference = muscle.path().at(FRAC_PI_2, 0.0).length;
        let scale = 1.0 + 0.01 * k as f64;
        let path = MusclePath::new(
            reference,
            &[
                (1, 0, -0.02 * scale),
                (0, 1, 0.01 * scale),
                (1, 1, 0.003 * scale),
                (4, 0, 1e-4),
            ],
        );
        *muscle = MuscleProperties::new(
            muscle.id(),
            muscle.max_isometric_force(),
            muscle.optimal_fiber_length(),
            muscle.tendon_slack_length(),
            muscle.pennation_angle(),
            path,
        );
    }
    assert_eq!(PathGeometry::new(&distinct).polynomial_count(), 9);
    assert_geometry_matches(&distinct);
}

#[test]
fn path_lengths_match_mobl_at_the_reference_pose() {
    // MoBL-ARMS 4.1 lengths at elbow 90°, pronation 0 (data/anatomy.md), in mm.
    let mobl = [387.2, 306.1, 312.2, 201.2, 188.8, 122.4, 262.2, 140.8, 64.1];
    for (muscle, length_mm) in muscles().iter().zip(mobl) {
        let length = muscle.path().at(FRAC_PI_2, 0.0).length;
        assert!(
            (length * 1000.0 - length_mm).abs() < 1e-9,
            "{:?}: {length}",
            muscle.id()
        );
    }
}

/// A pose (elbow, pronation) and each muscle's (elbow, pronation) arm there.
type GridPose = ((f64, f64), Vec<(f64, f64)>);

/// MoBL's moment arms at one grid pose: (elbow, pronation) in rad, each
/// muscle's (elbow, pronation) arm in m. The pronation arm is −dl/dθ where
/// MoBL's computeMomentArm disagrees with its own lengths (BIC, PT:
/// data/README.md).
fn mobl_grid() -> Vec<GridPose> {
    let table = DataTable::read("mobl_grid_elbow_prosup.csv");
    let (elbow, pronation) = (table.column("elbow_deg"), table.column("pro_sup_deg"));
    let columns: Vec<(usize, usize)> = MuscleId::ALL
        .iter()
        .map(|m| {
            let name = m.name();
            let pronation_column = match m {
                MuscleId::BIClong | MuscleId::BICshort | MuscleId::PT => {
                    format!("{name}_ma_prosup_negdLdq_m")
                }
                _ => format!("{name}_ma_prosup_m"),
            };
            (
                table.column(&format!("{name}_ma_elbow_m")),
                table.column(&pronation_column),
            )
        })
        .collect();
    table
        .rows
        .iter()
        .map(|cells| {
            (
                (cells[elbow].to_radians(), cells[pronation].to_radians()),
                columns.iter().map(|&(e, p)| (cells[e], cells[p])).collect(),
            )
        })
        .filter(|((_, forearm), _)| forearm.abs() <= PRONATION_RANGE.1 + 1e-9)
        .collect()
}

/// Each muscle's limits on the fit's moment-arm error over the grid (mm):
/// (elbow RMS, elbow worst, pronation RMS, pronation worst), the fit's own
/// figures (path_coefficients.rs) rounded up by at most 0.1 mm, so a worse
/// fit fails; all within issue 11's 1 mm RMS and 3 mm worst.
const MOMENT_ARM_LIMITS_MM: [(MuscleId, [f64; 4]); 9] = [
    (MuscleId::BIClong, [0.6, 2.3, 0.4, 1.0]),
    (MuscleId::BICshort, [0.6, 2.3, 0.4, 1.0]),
    (MuscleId::TRIlong, [0.2, 0.6, 0.0, 0.0]),
    (MuscleId::TRIlat, [0.2, 0.6, 0.0, 0.0]),
    (MuscleId::TRImed, [0.2, 0.6, 0.0, 0.0]),
    (MuscleId::BRA, [0.5, 1.0, 0.0, 0.0]),
    (MuscleId::BRD, [0.9, 2.9, 0.4, 0.9]),
    (MuscleId::PT, [0.2, 0.4, 0.2, 0.6]),
    (MuscleId::SUP, [0.0, 0.0, 0.3, 0.5]),
];

#[test]
fn moment_arms_follow_mobl_on_the_whole_grid() {
    let set = muscles();
    let grid = mobl_grid();
    assert_eq!(
        grid.len(),
        27 * 33,
        "elbow 0–130° × pronation ±80° in 5° steps"
    );
    for (id, limits) in MOMENT_ARM_LIMITS_MM {
        assert!(limits[0] <= 1.0 && limits[2] <= 1.0 && limits[1] <= 3.0 && limits[3] <= 3.0);
        let muscle = &set[id.index()];
        let errors: Vec<(f64, f64)> = grid
            .iter()
            .map(|&((elbow, forearm), ref mobl)| {
                let at = muscle.path().at(elbow, forearm);
                let (r_elbow, r_pronation) = mobl[id.index()];
                (
                    1000.0 * (at.elbow_moment_arm - r_elbow),
                    1000.0 * (at.forearm_moment_arm - r_pronation),
                )
            })
            .collect();
        let rms = |f: fn(&(f64, f64)) -> f64| {
            (errors.iter().map(|e| f(e).powi(2)).sum::<f64>() / errors.len() as f64).sqrt()
        };
        let worst =
            |f: fn(&(f64, f64)) -> f64| errors.iter().map(|e| f(e).abs()).fold(0.0, f64::max);
        let figures = [rms(|e| e.0), worst(|e| e.0), rms(|e| e.1), worst(|e| e.1)];
        for (figure, limit) in figures.iter().zip(limits) {
            // A DOF the muscle does not cross has an exact zero (limit 0).
            assert!(
                *figure <= limit + 1e-12,
                "{id:?}: (elbow RMS, worst, pronation RMS, worst) {figures:.3?} mm, limits {limits:?}"
            );
        }
    }
}

#[test]
fn no_moment_arm_has_a_sign_mobl_does_not_have() {
    // Opposite signs count where either arm exceeds 0.5 mm: smaller ones are
    // MoBL's own zero crossings (the biceps' pronation arm near full
    // supination at high flexion), within the fit's error.
    let set = muscles();
    for ((elbow, forearm), mobl) in mobl_grid() {
        for (muscle, (r_elbow, r_pronation)) in set.iter().zip(mobl) {
            let at = muscle.path().at(elbow, forearm);
            for (model, data) in [
                (at.elbow_moment_arm, r_elbow),
                (at.forearm_moment_arm, r_pronation),
            ] {
                assert!(
                    model * data >= 0.0 || model.abs().max(data.abs()) <= 5e-4,
                    "{:?} at ({elbow:.3}, {forearm:.3}): model {model} vs MoBL {data}",
                    muscle.id()
                );
            }
        }
    }
}

#[test]
fn muscle_roles_match_the_anatomy() {
    let set = muscles();
    let arms = |id: MuscleId, elbow: f64, forearm: f64| {
        let at = set[id.index()].path().at(elbow, forearm);
        (at.elbow_moment_arm, at.forearm_moment_arm)
    };
    for (elbow, forearm) in [(0.5, 0.0), (FRAC_PI_2, -0.8), (2.0, 0.8)] {
        let bic = arms(MuscleId::BIClong, elbow, forearm);
        assert!(
            bic.0 > 0.0 && bic.1 < 0.0,
            "BIC flexes and supinates: {bic:?}"
        );
        let pt = arms(MuscleId::PT, elbow, forearm);
        assert!(
            pt.0 > 0.0 && pt.0 < bic.0 && pt.1 > 0.0,
            "PT flexes weakly and pronates: {pt:?}"
        );
        let sup = arms(MuscleId::SUP, elbow, forearm);
        assert!(sup.0 == 0.0 && sup.1 < 0.0, "SUP only supinates: {sup:?}");
        let tri = arms(MuscleId::TRIlat, elbow, forearm);
        assert!(tri.0 < 0.0 && tri.1 == 0.0, "TRI only extends: {tri:?}");
    }
    // BRD pronates a supinated forearm and supinates a pronated one (data/anatomy.md).
    assert!(arms(MuscleId::BRD, FRAC_PI_2, -1.0).1 > 0.0);
    assert!(arms(MuscleId::BRD, FRAC_PI_2, 1.0).1 < 0.0);
    // The controller's role table agrees with the moment arms' signs at 90°/0.
    for muscle in MuscleId::ALL {
        let (r_elbow, r_forearm) = arms(muscle, FRAC_PI_2, 0.0);
        let role = MUSCLE_ROLES[muscle.index()];
        assert!(
            role.elbow == 0.0 || role.elbow * r_elbow > 0.0,
            "{muscle:?} elbow role"
        );
        assert!(
            role.forearm == 0.0 || role.forearm * r_forearm > 0.0,
            "{muscle:?} pronation role"
        );
    }
}

#[test]
fn force_velocity_and_length_behave() {
    let m = &muscles()[MuscleId::BRA.index()];
    let length = m.path().at(FRAC_PI_2, 0.0).length;
    let isometric = muscle_force(m, 1.0, length, 0.0, 1.0).tension;
    let shortening = muscle_force(m, 1.0, length, -0.5 * m.max_contraction_velocity(), 1.0).tension;
    let lengthening = muscle_force(m, 1.0, length, 0.5 * m.max_contraction_velocity(), 1.0).tension;
    let too_fast = muscle_force(m, 1.0, length, -2.0 * m.max_contraction_velocity(), 1.0).tension;
    assert!(
        shortening < 0.25 * isometric && lengthening > isometric && lengthening < 1.5 * isometric
    );
    assert_eq!(too_fast, 0.0);
    assert_eq!(
        muscle_force(m, 0.0, length, 0.0, 1.0).tension,
        0.0,
        "no passive force when short"
    );
    assert!(
        muscle_force(m, 0.0, length + 0.05, 0.0, 1.0).tension > 0.0,
        "passive force when stretched"
    );
}

#[test]
fn the_response_with_shared_muscle_states_is_the_response() {
    use activearm::model::musculoskeletal::{
        response, response_with, ExternalLoads, JointMotion, MuscleStates,
    };
    use activearm::model::{Arm, Inputs, Parameters};
    let arm = Arm::initialized(Parameters::default(), Inputs::holding(1.0, 0.0), 0.0).unwrap();
    let physics = arm.physics();
    let loads = ExternalLoads {
        shoulder_acceleration: [1.0, 0.0, -2.0],
        hand_force: [0.0, 0.0, -5.0],
        hand_moment: [0.0, -0.3, 0.1],
    };
    for (elbow_angle, forearm_angle, elbow_velocity, forearm_velocity, level) in [
        (0.2, -1.0, 3.0, -1.0, 0.0),
        (1.2, 0.0, -6.0, 2.0, 0.4),
        (2.2, 1.0, 0.5, 0.0, 1.0),
    ] {
        let motion = JointMotion {
            elbow_angle,
            elbow_velocity,
            forearm_angle,
            forearm_velocity,
        };
        let active: [f64; activearm::model::MUSCLE_COUNT] =
            std::array::from_fn(|m| level * (m as f64 + 1.0) / 9.0);
        let upper_arm = UpperArmMotion {
            flexion: 0.4,
            flexion_velocity: 0.7,
            flexion_acceleration: -3.0,
        };
        let muscles = MuscleStates::new(physics, 1.3, &upper_arm, &motion);
        assert_eq!(
            response_with(physics, &upper_arm, &motion, &muscles, &active, &loads),
            response(physics, 1.3, &upper_arm, &motion, &active, &loads)
        );
    }
}
