//! Body size (`body.preset`, `body.stature`, `body.mass`; issue 12, in
//! part): the arm scales by geometric similarity from the reference
//! subject (lengths with stature, masses and muscle forces with body mass),
//! the presets carry their cited sizes, and every preset holds and moves.

use activearm::model::arm::Physics;
use activearm::model::body::{BodyScale, REFERENCE_BODY_MASS, REFERENCE_STATURE};
use activearm::model::muscle::muscle_force;
use activearm::model::{Arm, BodyPreset, Inputs, Parameters};

fn with_body(preset: BodyPreset) -> Parameters {
    Parameters {
        body_preset: preset,
        ..Parameters::default()
    }
}

const PRESETS: [BodyPreset; 3] = [
    BodyPreset::Female5th,
    BodyPreset::Male50th,
    BodyPreset::Male95th,
];

#[test]
fn the_default_is_the_reference_subject_and_presets_override_the_size() {
    let p = Parameters::default();
    assert_eq!(p.body_size(), (REFERENCE_STATURE, REFERENCE_BODY_MASS));
    assert_eq!(p.body_scale(), BodyScale::REFERENCE);
    let custom = Parameters {
        body_stature: 1.6,
        body_mass: 60.0,
        ..Parameters::default()
    };
    assert_eq!(custom.body_size(), (1.6, 60.0));
    let preset = Parameters {
        body_preset: BodyPreset::Male95th,
        ..custom
    };
    assert_eq!(preset.body_size(), (1.88, 101.2));
    // Ordered by size.
    let sizes: Vec<(f64, f64)> = PRESETS.iter().map(|&b| with_body(b).body_size()).collect();
    assert!(sizes.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 < w[1].1));
}

#[test]
fn segments_scale_as_mass_times_length_squared() {
    let reference = Physics::new(&Parameters::default()).segments;
    for preset in PRESETS {
        let p = with_body(preset);
        let s = p.body_scale();
        let segments = Physics::new(&p).segments;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(segments.mass, reference.mass * s.mass), "{preset:?}");
        assert!(close(
            segments.mass_moment,
            reference.mass_moment * s.mass * s.length
        ));
        assert!(close(
            segments.hand_distance,
            reference.hand_distance * s.length
        ));
        let inertia = s.mass * s.length * s.length;
        assert!(close(
            segments.elbow_inertia_axisymmetric,
            reference.elbow_inertia_axisymmetric * inertia
        ));
        assert!(close(
            segments.forearm_axial_inertia,
            reference.forearm_axial_inertia * inertia
        ));
    }
}

#[test]
fn muscles_scale_lengths_with_stature_and_force_with_mass() {
    let reference = Physics::new(&Parameters::default());
    let (elbow, forearm) = (1.3, -0.4);
    for preset in PRESETS {
        let p = with_body(preset);
        let s = p.body_scale();
        let physics = Physics::new(&p);
        for (m, r) in physics.muscles().iter().zip(reference.muscles()) {
            let (a, b) = (m.path().at(elbow, forearm), r.path().at(elbow, forearm));
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1e-3);
            assert!(close(a.length, b.length * s.length), "{:?}", m.id());
            assert!(close(a.elbow_moment_arm, b.elbow_moment_arm * s.length));
            assert!(close(a.forearm_moment_arm, b.forearm_moment_arm * s.length));
            assert!(close(
                m.optimal_fiber_length(),
                r.optimal_fiber_length() * s.length
            ));
            assert!(close(
                m.max_isometric_force(),
                r.max_isometric_force() * s.mass
            ));
            // Still r = −∂l/∂θ on the scaled path.
            let h = 1e-6;
            let slope = (m.path().at(elbow + h, forearm).length
                - m.path().at(elbow - h, forearm).length)
                / (2.0 * h);
            assert!((a.elbow_moment_arm + slope).abs() < 1e-8, "{:?}", m.id());
            // The same normalised fibre state, so force ∝ F_max: moment ∝ m·L.
            let (fa, fb) = (
                muscle_force(m, 0.7, a.length, 0.0, 1.0).tension,
                muscle_force(r, 0.7, b.length, 0.0, 1.0).tension,
            );
            assert!(close(fa, fb * s.mass), "{:?}: {fa} vs {fb}", m.id());
        }
    }
}

#[test]
fn every_preset_holds_still_and_flexes() {
    for preset in PRESETS {
        let p = Parameters {
            elbow_angle_start: 0.2,
            ..with_body(preset)
        };
        let mut arm = Arm::initialized(p, Inputs::holding(0.2, 0.0), 0.0).unwrap();
        for _ in 0..300 {
            arm.advance(1e-3).unwrap();
        }
        let held = arm.outputs().elbow_angle;
        assert!((held - 0.2).abs() < 1e-4, "{preset:?} drifted to {held}");
        arm.set_inputs(Inputs::holding(1.5, 0.0)).unwrap();
        let mut peak: f64 = 0.0;
        for _ in 0..1500 {
            arm.advance(1e-3).unwrap();
            peak = peak.max(arm.outputs().elbow_angle);
        }
        let end = arm.outputs().elbow_angle;
        assert!(
            peak > 1.4 && (end - 1.5).abs() < 0.02,
            "{preset:?}: peak {peak}, end {end}"
        );
    }
}
