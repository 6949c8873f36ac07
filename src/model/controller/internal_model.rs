//! The human-like controller's internal model (Wolpert & Kawato 1998) of
//! the arm's own inertia, gravity, payload, passive tissue and muscle
//! capacity: it turns a desired motion into each muscle's active state that
//! would produce it. Unexpected loads (hand force, vehicle motion) are not in
//! it: feedback deals with those. It knows the upper arm's posture
//! (`shoulder.flexion`: gravity's direction, the biarticular muscles'
//! lengths) but not the inertial loads of its motion, which a host drives
//! from the vehicle or torso as it does the shoulder's acceleration.

use super::muscle_roles::MUSCLE_ROLES;
use super::voluntary::soft_limit;
use crate::model::arm::Physics;
use crate::model::dynamics::external_moments;
use crate::model::muscle::{MuscleId, MUSCLE_COUNT};
use crate::model::musculoskeletal::{JointMotion, MuscleStates};
use crate::model::smooth::smoothstep;
use crate::model::upper_arm::UpperArmMotion;

/// Resting tone (1): the level each antagonist group keeps where the needed
/// moment hands over between them. A model assumption, small beside the
/// volunteers' 0.87 peak; it keeps the command smooth at rest, so a hold's
/// linearisation describes it and no antagonist switches on and off.
pub const RESTING_TONE: f64 = 0.01;

/// A signed moment split into its positive and negative parts' smooth
/// versions, (√(M² + ε²) ± M)/2: their difference is M, both ε/2 at M = 0.
pub fn smooth_split(moment: f64, tone: f64) -> (f64, f64) {
    // (Not `hypot`: its overflow care costs a fifth of a step here.)
    let magnitude = (moment * moment + tone * tone).sqrt();
    (0.5 * (magnitude + moment), 0.5 * (magnitude - moment))
}

/// Refinements of the co-contraction share that keeps every muscle within
/// the reserve (each one allocation).
const CUT_BACK_REFINEMENTS: usize = 3;

/// Sweeps of the elbow-group / pronation-corrector balance (at most).
const BALANCE_SWEEPS: usize = 4;
/// Width (of PT's active state, 0–1) below the reserve over which the
/// pronator relief sets in ([`Allocation::relief_shares`]): PT's hold is
/// bent smoothly toward the reserve (a model choice, as the co-contraction
/// reserve is).
const RELIEF_KNEE: f64 = 0.1;
/// What a relief's muscles (the biceps, then BRD) must be able to take off
/// PT's hold (of its active state) for the full relief; below it the
/// relief fades to none, so that it does not jump where that room vanishes
/// ([`Allocation::relief_shares`]).
const RELIEF_FADE: f64 = 0.02;
/// Margin (of PT's active state) by which the one-sweep estimate of PT's
/// hold must lie below the relief's start to skip it
/// ([`Allocation::relief_shares`]).
const ONE_SWEEP_MARGIN: f64 = 0.05;
/// Relative residual of the correctors' elbow moment at which the balance
/// stops sweeping: rounding, so stopping early changes nothing visible.
const BALANCED_MOMENT: f64 = 1e-13;

/// Angle (rad), velocity (rad/s) and acceleration (rad/s²) of one joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesiredMotion {
    pub angle: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

impl DesiredMotion {
    /// Held still at `angle` (rad): no velocity, no acceleration.
    pub fn holding(angle: f64) -> Self {
        DesiredMotion {
            angle,
            velocity: 0.0,
            acceleration: 0.0,
        }
    }
}

/// What the internal model knows at one pose and motion: each muscle's
/// moments at full activation, the co-contraction baseline, and the moments
/// the desired motion still needs from the muscles. [`Allocation::active`]
/// turns needed moments into active states; the human mode's feedback uses
/// the same allocation for its moment demands, so that a reflex acting on
/// one joint does not disturb the other (the biceps' supination is
/// balanced at once, as in the voluntary command).
#[derive(Debug, Clone, Copy)]
pub struct Allocation {
    active_moments: [(f64, f64); MUSCLE_COUNT],
    baseline: [f64; MUSCLE_COUNT],
    elbow_needed: f64,
    forearm_needed: f64,
    flexor_capacity: f64,
    extensor_capacity: f64,
    pronator_capacity: f64,
    elbow_tone: f64,
    forearm_tone: f64,
    flexor_room: f64,
    extensor_room: f64,
    /// The supinating flexors' shares of the flexor group's level: 1 but
    /// where PT holding the pose would near the reserve (see
    /// [`Allocation::relief_shares`]).
    shares: ReliefShares,
}

/// The shares (0–1) of the flexor group's level that the flexors which
/// supinate a pronated forearm take: the biceps heads, and BRD (its
/// pronation moment arm turns supinating in pronation). 1: the paper's
/// groups, every flexor at the group's level.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ReliefShares {
    biceps: f64,
    brachioradialis: f64,
}

impl ReliefShares {
    /// Every flexor at the group's level.
    const NONE: ReliefShares = ReliefShares {
        biceps: 1.0,
        brachioradialis: 1.0,
    };
}

impl Allocation {
    /// The allocation for the desired motion of both joints, on top of the
    /// co-contraction level (balanced: see `Allocation::balanced`), the
    /// level reduced where it would leave a muscle above `reserve` (its
    /// active state, 0–1) holding the pose: co-contraction takes only the
    /// room the hold leaves (a muscle that holds the posture near its limit
    /// cannot co-contract on top, and a saturated muscle has no feedback
    /// left), so that at such postures the feedback keeps its authority.
    /// The largest level that keeps every muscle's hold within the reserve is
    /// found from the holds without and with the asked co-contraction (each
    /// muscle's active state is nearly linear in the level, refined a few
    /// times), and is never raised above the asked one.
    pub fn new(
        physics: &Physics,
        shoulder_flexion: f64,
        strength_scale: f64,
        cocontraction: f64,
        reserve: f64,
        elbow: &DesiredMotion,
        forearm: &DesiredMotion,
    ) -> Self {
        let motion = JointMotion {
            elbow_angle: elbow.angle,
            elbow_velocity: elbow.velocity,
            forearm_angle: forearm.angle,
            forearm_velocity: forearm.velocity,
        };
        let muscles = MuscleStates::new(
            physics,
            strength_scale,
            &UpperArmMotion::held(shoulder_flexion),
            &motion,
        );
        Allocation::with_muscles(
            physics,
            shoulder_flexion,
            cocontraction,
            reserve,
            elbow,
            forearm,
            &muscles,
        )
    }

    /// [`Allocation::new`] with the muscles at the desired pose and speed
    /// already evaluated (`muscles`, of [`MuscleStates::new`] at the
    /// desired angles and velocities): the same allocation, for a caller
    /// that needs them itself (human mode's internal model).
    pub fn with_muscles(
        physics: &Physics,
        shoulder_flexion: f64,
        cocontraction: f64,
        reserve: f64,
        elbow: &DesiredMotion,
        forearm: &DesiredMotion,
        muscles: &MuscleStates,
    ) -> Self {
        let at = |level: f64| {
            Self::balanced(
                physics,
                shoulder_flexion,
                level,
                reserve,
                elbow,
                forearm,
                muscles,
            )
        };
        if cocontraction <= 0.0 {
            return at(0.0);
        }
        // The room is the one the *hold* of the pose leaves (no desired
        // acceleration, and no joint damping): the share then depends on the
        // pose and on the muscles' speed (their force-velocity capacity, as
        // evaluated in `muscles`), not on what the motion asks, which reaches
        // the muscles on top as it would without a cut-back. Taken from the
        // motion's own allocation, the share would absorb every change of the
        // motion's demand on the most loaded muscle, pin that muscle at the
        // reserve and leave the motion without it (the internal model went
        // unstable at such postures).
        let (elbow_still, forearm_still) = (
            DesiredMotion::holding(elbow.angle),
            DesiredMotion::holding(forearm.angle),
        );
        // A motion that is the hold itself (the start, a settled hold) takes
        // the hold's allocation as it is, not computed a second time.
        let is_hold = (*elbow, *forearm) == (elbow_still, forearm_still);
        let hold = |level: f64| {
            Self::balanced(
                physics,
                shoulder_flexion,
                level,
                reserve,
                &elbow_still,
                &forearm_still,
                muscles,
            )
        };
        let final_at = |level: f64, hold_there: Allocation| {
            if is_hold {
                hold_there
            } else {
                at(level)
            }
        };
        let mut current = hold(cocontraction);
        let with = current.active(0.0, 0.0);
        if with.iter().all(|&a| a <= reserve) {
            return final_at(cocontraction, current);
        }
        let without = hold(0.0).active(0.0, 0.0);
        // The share of the asked level that brings the most loaded muscle to
        // the reserve, from the line through the hold without and with the
        // current share (each muscle's active state is nearly linear in the
        // level), refined a few times. A muscle the task alone takes beyond
        // the reserve leaves no room (share 0); the share is continuous in
        // the pose.
        let (mut share, mut active) = (1.0, with);
        for _ in 0..CUT_BACK_REFINEMENTS {
            let next = (0..MUSCLE_COUNT)
                .filter(|&m| active[m] > reserve)
                .map(|m| {
                    if without[m] >= reserve {
                        0.0
                    } else {
                        share * ((reserve - without[m]) / (active[m] - without[m])).clamp(0.0, 1.0)
                    }
                })
                .fold(share, f64::min);
            if next == share {
                break;
            }
            share = next;
            current = hold(cocontraction * share);
            active = current.active(0.0, 0.0);
        }
        final_at(cocontraction * share, current)
    }

    /// The allocation on top of the given co-contraction level, balanced
    /// about both joints (see below), relieving PT above `pronator_limit`.
    fn balanced(
        physics: &Physics,
        shoulder_flexion: f64,
        cocontraction: f64,
        pronator_limit: f64,
        elbow: &DesiredMotion,
        forearm: &DesiredMotion,
        muscles: &MuscleStates,
    ) -> Self {
        let segments = &physics.segments;
        let (elbow_inertia, elbow_inertia_slope) = segments.elbow_inertia(forearm.angle);
        let (gravity, _) = external_moments(
            segments,
            shoulder_flexion + elbow.angle,
            &[0.0; 3],
            &[0.0; 3],
            &[0.0; 3],
        );
        // The inverse of `dynamics::accelerations` (the upper arm held),
        // with the centrifugal and Coriolis terms of the elbow inertia's
        // change with pronation: the model's motion then is the desired one
        // wherever no muscle is at a limit.
        let mut elbow_needed = elbow_inertia * elbow.acceleration
            + elbow_inertia_slope * elbow.velocity * forearm.velocity
            - gravity
            - physics.elbow_joint.moment(elbow.angle, elbow.velocity);
        let mut forearm_needed = segments.forearm_axial_inertia * forearm.acceleration
            - 0.5 * elbow_inertia_slope * elbow.velocity * elbow.velocity
            - physics
                .forearm_joint
                .moment(forearm.angle, forearm.velocity);
        // What holding the pose still would need (no acceleration, no joint
        // damping or friction): the biceps relief is set on it.
        let mut elbow_hold_needed = -gravity - physics.elbow_joint.moment(elbow.angle, 0.0);
        let mut forearm_hold_needed = -physics.forearm_joint.moment(forearm.angle, 0.0);

        // Moments of each muscle's active force at full activation and of its
        // passive force, at the desired pose and speed.
        let mut active_moments = [(0.0, 0.0); MUSCLE_COUNT];
        let mut passive_moments = [(0.0, 0.0); MUSCLE_COUNT];
        for (m, (path, tension)) in muscles.paths.iter().zip(&muscles.tension).enumerate() {
            let (active, passive) = (tension.active_at_full_activation, tension.passive);
            active_moments[m] = (
                active * path.elbow_moment_arm,
                active * path.forearm_moment_arm,
            );
            passive_moments[m] = (
                passive * path.elbow_moment_arm,
                passive * path.forearm_moment_arm,
            );
        }
        let capacity = |sign: f64| -> f64 {
            (0..MUSCLE_COUNT)
                .filter(|&m| MUSCLE_ROLES[m].elbow * sign > 0.0)
                .map(|m| active_moments[m].0.abs())
                .sum()
        };
        let (flexor_capacity, extensor_capacity) = (capacity(1.0), capacity(-1.0));

        // Balanced co-contraction: the weaker elbow group works at the given
        // level, the stronger at the level whose moment cancels it (equal
        // excitation would flex: the flexors are about twice as strong).
        let weaker = flexor_capacity.min(extensor_capacity);
        let group_share = |c: f64| if c > 0.0 { weaker / c } else { 0.0 };
        let mut baseline: [f64; MUSCLE_COUNT] =
            std::array::from_fn(|m| match MUSCLE_ROLES[m].elbow {
                r if r > 0.0 => cocontraction * group_share(flexor_capacity),
                r if r < 0.0 => cocontraction * group_share(extensor_capacity),
                _ => cocontraction,
            });
        // Balanced about the forearm too: where the others' baseline
        // supinates (the biceps, strongly so in pronation), the biceps heads
        // co-contract less and the pure flexors (BRA, BRD) make up their
        // elbow moment; where it pronates, the supinator co-contracts as far
        // as that leaves room. So PT need not hold the co-contraction's
        // supination alone.
        let sup = MuscleId::SUP.index();
        let others_pronation = |baseline: &[f64; MUSCLE_COUNT]| -> f64 {
            (0..MUSCLE_COUNT)
                .filter(|&m| m != sup)
                .map(|m| baseline[m] * active_moments[m].1)
                .sum()
        };
        let biceps = [MuscleId::BIClong.index(), MuscleId::BICshort.index()];
        let pure_flexors = [MuscleId::BRA.index(), MuscleId::BRD.index()];
        let biceps_supination: f64 = biceps.iter().map(|&m| -active_moments[m].1).sum();
        let supination_excess = -others_pronation(&baseline);
        if supination_excess > 0.0 && biceps_supination > 0.0 {
            let reduction = (supination_excess / biceps_supination).min(baseline[biceps[0]]);
            let lost: f64 = biceps
                .iter()
                .map(|&m| reduction * active_moments[m].0)
                .sum();
            let pure_capacity: f64 = pure_flexors.iter().map(|&m| active_moments[m].0).sum();
            for m in biceps {
                baseline[m] -= reduction;
            }
            if pure_capacity > 0.0 {
                for m in pure_flexors {
                    baseline[m] = (baseline[m] + lost / pure_capacity).min(1.0);
                }
            }
        }
        let supinator_capacity = active_moments[sup].1.abs();
        if supinator_capacity > 0.0 {
            baseline[sup] =
                (others_pronation(&baseline) / supinator_capacity).clamp(0.0, cocontraction);
        }
        for m in 0..MUSCLE_COUNT {
            let elbow_muscle = passive_moments[m].0 + baseline[m] * active_moments[m].0;
            let forearm_muscle = passive_moments[m].1 + baseline[m] * active_moments[m].1;
            elbow_needed -= elbow_muscle;
            forearm_needed -= forearm_muscle;
            elbow_hold_needed -= elbow_muscle;
            forearm_hold_needed -= forearm_muscle;
        }
        let pt = MuscleId::PT.index();
        let pronator_capacity = active_moments[pt].1.abs();
        let room = |m: usize| 1.0 - baseline[m];
        let group_room = |sign: f64| {
            (0..MUSCLE_COUNT)
                .filter(|&m| MUSCLE_ROLES[m].elbow * sign > 0.0)
                .map(room)
                .fold(1.0, f64::min)
        };
        let mut allocation = Allocation {
            active_moments,
            baseline,
            elbow_needed,
            forearm_needed,
            flexor_capacity,
            extensor_capacity,
            pronator_capacity,
            elbow_tone: 2.0 * RESTING_TONE * weaker,
            forearm_tone: 2.0 * RESTING_TONE * pronator_capacity.min(supinator_capacity),
            flexor_room: group_room(1.0),
            extensor_room: group_room(-1.0),
            shares: ReliefShares::NONE,
        };
        allocation.shares =
            allocation.relief_shares(elbow_hold_needed, forearm_hold_needed, pronator_limit);
        allocation
    }

    /// The biceps relief: where PT, the only pronator, holding the pose
    /// would be driven near `pronator_limit` (a pronated forearm at high
    /// flexion, against the biceps' supination), the biceps take a smaller
    /// share of the flexor group's level and the other flexors (BRA, BRD,
    /// PT) make up their elbow moment, as an effort-minimising allocation
    /// would. The share aims PT's hold at the limit's soft version (bent
    /// toward it over [`RELIEF_KNEE`]), on the line through the holds
    /// with full and with no biceps share (PT's total is nearly linear in
    /// it); as far as the biceps can take PT down. The lines are drawn
    /// through PT's demand, not capped at full activation (capped, they are
    /// flat wherever PT would exceed it, and the relief did nothing there).
    /// Where that line leaves PT above the aim (no biceps share at all, or
    /// a biceps relief faded because the biceps can take off little), BRD,
    /// which supinates a pronated forearm too, is relieved the same way,
    /// from that estimate of PT's hold on the line through it and the hold
    /// with no BRD share (the biceps at theirs): only then, since BRD's
    /// elbow moment is large beside its supination and the flexors' higher
    /// level that makes it up raises PT's own flexion share, so relieving
    /// BRD together with the biceps kept PT higher at some poses. Each
    /// relief is scaled by how much its muscles can take off PT, so that it
    /// fades where they cannot help (no jump where that room vanishes), and
    /// BRD's starts from no relief where the biceps' line reaches the aim,
    /// so the shares are continuous in the pose. The shares
    /// are 1, the paper's groups, where PT's hold is below the limit by the
    /// knee. They are set on the hold of the pose (no acceleration, no joint
    /// damping; the muscles' capacity as evaluated for `muscles`, at the
    /// desired speed, as for the co-contraction cut-back), not on the
    /// motion: a share that followed the motion's demand would take the
    /// biceps out of every fast flexion that drives PT high.
    fn relief_shares(
        &self,
        elbow_needed: f64,
        forearm_needed: f64,
        pronator_limit: f64,
    ) -> ReliefShares {
        let pt = MuscleId::PT.index();
        let knee = RELIEF_KNEE;
        let start = pronator_limit - knee;
        // PT's demand, not capped at full activation: capped, PT's hold is
        // flat in the shares wherever it would exceed full activation, and
        // the relief would see nothing to gain there.
        let pt_with = |shares: ReliefShares| {
            self.allocate_in_sweeps(
                elbow_needed,
                forearm_needed,
                shares,
                BALANCE_SWEEPS,
                f64::INFINITY,
            )[pt]
        };
        // Most poses are far from the limit: one sweep tells. It leaves out
        // PT's own flexion, so the flexors' level and with it the biceps'
        // supination come out too high, and PT's total too, wherever the
        // biceps supinate; where they pronate (strong supination at high
        // flexion) PT holds little. The margin covers the difference
        // (`tests::one_sweep_never_hides_a_relief` checks it over the
        // grid).
        if self.allocate_in_sweeps(elbow_needed, forearm_needed, ReliefShares::NONE, 1, 1.0)[pt]
            <= start - ONE_SWEEP_MARGIN
        {
            return ReliefShares::NONE;
        }
        let full = pt_with(ReliefShares::NONE);
        if full <= start {
            return ReliefShares::NONE;
        }
        let aim = soft_limit(full, pronator_limit, knee);
        let no_biceps = pt_with(ReliefShares {
            biceps: 0.0,
            ..ReliefShares::NONE
        });
        let biceps = share_toward(full, no_biceps, aim);
        // PT's hold with the biceps at their share (on the same line).
        let after_biceps = full - (1.0 - biceps) * (full - no_biceps);
        if after_biceps <= aim {
            return ReliefShares {
                biceps,
                ..ReliefShares::NONE
            };
        }
        let no_brachioradialis = pt_with(ReliefShares {
            biceps,
            brachioradialis: 0.0,
        });
        ReliefShares {
            biceps,
            brachioradialis: share_toward(after_biceps, no_brachioradialis, aim),
        }
    }

    /// Moment (N·m) per unit of a feedback signal at each joint: the weaker
    /// group's capacity at the elbow, PT's at the forearm.
    pub fn feedback_moment_scale(&self) -> (f64, f64) {
        (
            self.flexor_capacity.min(self.extensor_capacity),
            self.pronator_capacity,
        )
    }

    /// The active state (0–1) of each muscle that gives the desired motion's
    /// moments plus `extra_elbow` and `extra_forearm` (N·m): each elbow
    /// group at a common level (as in the paper's groups), the needed
    /// moment handed over smoothly between them (both keep a resting tone
    /// where it is zero); then the pronation moment still missing after the
    /// groups' side effect (biceps supinates, PT pronates), handed over
    /// smoothly between PT and SUP. The correctors' own elbow moment (PT
    /// flexes) is fed back to the groups in a few (secant) sweeps, so the
    /// moments balance to rounding.
    ///
    /// The biceps and BRD take their relief shares of the flexor group's
    /// level (see `Allocation::relief_shares`; the full level almost
    /// everywhere).
    pub fn active(&self, extra_elbow: f64, extra_forearm: f64) -> [f64; MUSCLE_COUNT] {
        self.allocate(
            self.elbow_needed + extra_elbow,
            self.forearm_needed + extra_forearm,
            self.shares,
        )
    }

    /// The active states for the muscles' `elbow_needed` and
    /// `forearm_needed` moments (N·m) with the supinating flexors at their
    /// `shares` of the flexor group's level.
    fn allocate(
        &self,
        elbow_needed: f64,
        forearm_needed: f64,
        shares: ReliefShares,
    ) -> [f64; MUSCLE_COUNT] {
        self.allocate_in_sweeps(elbow_needed, forearm_needed, shares, BALANCE_SWEEPS, 1.0)
    }

    /// [`Allocation::allocate`] in at most `sweeps` sweeps (1: the first
    /// sweep's states, the correctors' elbow moment left out), PT's active
    /// state capped at `pronator_cap` (1: full activation; ∞: PT's demand,
    /// for the relief).
    fn allocate_in_sweeps(
        &self,
        elbow_needed: f64,
        forearm_needed: f64,
        shares: ReliefShares,
        sweeps: usize,
        pronator_cap: f64,
    ) -> [f64; MUSCLE_COUNT] {
        let (pt, sup) = (MuscleId::PT.index(), MuscleId::SUP.index());
        let biceps = [MuscleId::BIClong.index(), MuscleId::BICshort.index()];
        let moments = &self.active_moments;
        let baseline = &self.baseline;
        let level = |moment: f64, capacity: f64, room: f64| {
            if capacity > 0.0 {
                (moment / capacity).min(room)
            } else {
                0.0
            }
        };
        let supinator_capacity = moments[sup].1.abs();
        let biceps_capacity: f64 = biceps.iter().map(|&m| moments[m].0.abs()).sum();
        let brd = MuscleId::BRD.index();
        let flexor_capacity = self.flexor_capacity
            - (1.0 - shares.biceps) * biceps_capacity
            - (1.0 - shares.brachioradialis) * moments[brd].0.abs();
        // One sweep: the groups' levels for the elbow moment left after the
        // correctors' `corrector_moment`, then the correctors for the
        // pronation moment left after the groups' side effect; returns the
        // active states and the correctors' own elbow moment.
        // Each muscle's share of the flexor and of the extensor group's
        // level (0 or 1 but for the relieved flexors), so that a sweep adds
        // both levels without a branch per muscle: a share of 1 adds the
        // level itself and one of 0 adds an exact zero (the levels are
        // finite), so the states are those of adding the one level.
        let group_shares: [(f64, f64); MUSCLE_COUNT] =
            std::array::from_fn(|m| match MUSCLE_ROLES[m].elbow {
                _ if biceps.contains(&m) => (shares.biceps, 0.0),
                _ if m == brd => (shares.brachioradialis, 0.0),
                r if r > 0.0 => (1.0, 0.0),
                r if r < 0.0 => (0.0, 1.0),
                _ => (0.0, 0.0),
            });
        let sweep = |corrector_moment: f64| {
            let (flexion, extension) =
                smooth_split(elbow_needed - corrector_moment, self.elbow_tone);
            let (flexor_level, extensor_level) = (
                level(flexion, flexor_capacity, self.flexor_room),
                level(extension, self.extensor_capacity, self.extensor_room),
            );
            let mut active: [f64; MUSCLE_COUNT] = std::array::from_fn(|m| {
                let (flexor_share, extensor_share) = group_shares[m];
                baseline[m] + flexor_share * flexor_level + extensor_share * extensor_level
            });
            let side_effect: f64 = (0..MUSCLE_COUNT)
                .map(|m| (active[m] - baseline[m]) * moments[m].1)
                .sum();
            let (pronation, supination) =
                smooth_split(forearm_needed - side_effect, self.forearm_tone);
            let (pronator_extra, supinator_extra) = (
                level(pronation, self.pronator_capacity, pronator_cap - active[pt]),
                level(supination, supinator_capacity, 1.0 - active[sup]),
            );
            active[pt] += pronator_extra;
            active[sup] += supinator_extra;
            (
                active,
                pronator_extra * moments[pt].0 + supinator_extra * moments[sup].0,
            )
        };
        // The correctors' elbow moment c is the fixed point of the sweep,
        // c = g(c). Plain iteration converges only as fast as the joints'
        // coupling allows (slowly where PT holds a pronated forearm against
        // the supinating flexors at high flexion: four sweeps left the hold
        // off by 0.15 rad/s²); secant steps on g(c) − c find it to rounding
        // in the same four sweeps, since g is nearly linear.
        let (mut active, first) = sweep(0.0);
        // The last sweep's (c, g(c) − c).
        let mut previous = (0.0, first);
        let mut corrector_moment = first;
        for _ in 1..sweeps {
            let result;
            (active, result) = sweep(corrector_moment);
            let residual = result - corrector_moment;
            // Balanced to rounding: the last sweep's states are the answer.
            if residual.abs() <= BALANCED_MOMENT * (1.0 + corrector_moment.abs()) {
                break;
            }
            let (before, before_residual) = previous;
            let step = corrector_moment - before;
            previous = (corrector_moment, residual);
            corrector_moment = if step.abs() > 1e-12 * (1.0 + corrector_moment.abs())
                && residual != before_residual
            {
                corrector_moment - residual * step / (residual - before_residual)
            } else {
                result
            };
        }
        active
    }
}

/// The share (0–1) of a relief that takes PT's hold from `full` toward
/// `aim`, on the line to `relieved` (PT's hold with no share): 1 where PT is
/// at or below the aim or the relief cannot lower it, faded in over
/// [`RELIEF_FADE`] of what it can take off.
fn share_toward(full: f64, relieved: f64, aim: f64) -> f64 {
    let (excess, available) = (full - aim, full - relieved);
    if available <= 0.0 || excess <= 0.0 {
        return 1.0;
    }
    let effect = smoothstep(available / RELIEF_FADE);
    1.0 - (excess / available).min(1.0) * effect
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::musculoskeletal::{response_with, ExternalLoads};
    use crate::model::{Arm, Inputs, Parameters};
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn the_allocation_inverts_the_models_motion_while_it_moves() {
        // Flexing fast while supinating, pronated (the elbow inertia changes
        // with pronation there): the active states the allocation gives make
        // the model's own equations of motion reach the desired
        // accelerations, centrifugal and Coriolis terms included.
        let arm = Arm::initialized(Parameters::default(), Inputs::holding(1.0, 0.8), 0.0).unwrap();
        let physics = arm.physics();
        let (elbow, forearm) = (
            DesiredMotion {
                angle: 1.0,
                velocity: 6.0,
                acceleration: 40.0,
            },
            DesiredMotion {
                angle: 0.8,
                velocity: -4.0,
                acceleration: -20.0,
            },
        );
        let motion = JointMotion {
            elbow_angle: elbow.angle,
            elbow_velocity: elbow.velocity,
            forearm_angle: forearm.angle,
            forearm_velocity: forearm.velocity,
        };
        let posture = UpperArmMotion::held(0.0);
        let muscles = MuscleStates::new(physics, 1.0, &posture, &motion);
        let allocation =
            Allocation::with_muscles(physics, 0.0, 0.0, 1.0, &elbow, &forearm, &muscles);
        let active = allocation.active(0.0, 0.0);
        assert!(
            active.iter().all(|&a| (0.0..0.9).contains(&a)),
            "{active:?}"
        );
        let reached = response_with(
            physics,
            &posture,
            &motion,
            &muscles,
            &active,
            &ExternalLoads::default(),
        );
        // The velocity terms are far above the tolerance here (0.14 and
        // 6.7 rad/s²): leaving them out fails the test.
        let (inertia, slope) = physics.segments.elbow_inertia(forearm.angle);
        let elbow_term = slope * elbow.velocity * forearm.velocity / inertia;
        let forearm_term =
            0.5 * slope * elbow.velocity.powi(2) / physics.segments.forearm_axial_inertia;
        assert!(elbow_term.abs() > 0.1 && forearm_term.abs() > 5.0);
        assert!(
            (reached.elbow_acceleration - elbow.acceleration).abs() < 1e-6,
            "{}",
            reached.elbow_acceleration
        );
        assert!(
            (reached.forearm_acceleration - forearm.acceleration).abs() < 1e-6,
            "{}",
            reached.forearm_acceleration
        );
    }

    /// The hold's allocation at `elbow`, `forearm` (rad), the shoulder
    /// flexed by `shoulder` (rad), with `payload` (kg) in the hand, and the
    /// accelerations its active states give the model there.
    fn hold_allocation(
        elbow: f64,
        forearm: f64,
        shoulder: f64,
        payload: f64,
    ) -> (Allocation, [f64; MUSCLE_COUNT], (f64, f64)) {
        let p = Parameters {
            hand_payload_mass: payload,
            ..Parameters::default()
        };
        let physics = Physics::new(&p);
        let (elbow, forearm) = (
            DesiredMotion::holding(elbow),
            DesiredMotion::holding(forearm),
        );
        let motion = JointMotion::resting(elbow.angle, forearm.angle);
        let posture = UpperArmMotion::held(shoulder);
        let muscles = MuscleStates::new(&physics, 1.0, &posture, &motion);
        let reserve = Arm::new(p.clone(), Inputs::holding(elbow.angle, forearm.angle), 0.0)
            .unwrap()
            .reserve_limit();
        let allocation =
            Allocation::with_muscles(&physics, shoulder, 0.0, reserve, &elbow, &forearm, &muscles);
        let active = allocation.active(0.0, 0.0);
        let reached = response_with(
            &physics,
            &posture,
            &motion,
            &muscles,
            &active,
            &ExternalLoads::default(),
        );
        (
            allocation,
            active,
            (reached.elbow_acceleration, reached.forearm_acceleration),
        )
    }

    #[test]
    fn the_biceps_relieve_a_pronator_near_its_limit() {
        // Pronated 1 rad at elbow 2.2 rad, arm raised, 2 kg: with the
        // biceps at the flexor group's level PT would have to exceed full
        // activation (the biceps supinate); relieved, the other flexors take
        // the biceps' share and PT holds within its range. The hold's
        // moments still balance.
        let pt = MuscleId::PT.index();
        let (allocation, active, reached) = hold_allocation(2.2, 1.0, FRAC_PI_2, 2.0);
        let (elbow_needed, forearm_needed) = (allocation.elbow_needed, allocation.forearm_needed);
        let unrelieved = allocation.allocate(elbow_needed, forearm_needed, ReliefShares::NONE);
        assert!(unrelieved[pt] >= 0.999, "{unrelieved:?}");
        // With no biceps share PT holds at 0.82 here: above the reserve
        // (0.675), which the biceps alone cannot reach; BRD, supinating
        // here, is relieved too, as far as that takes PT to the aim (the
        // reserve's soft version).
        let no_biceps = ReliefShares {
            biceps: 0.0,
            ..ReliefShares::NONE
        };
        let biceps_only = allocation.allocate(elbow_needed, forearm_needed, no_biceps);
        assert!(biceps_only[pt] > 0.8, "{biceps_only:?}");
        assert_eq!(allocation.shares.biceps, 0.0);
        let brd_share = allocation.shares.brachioradialis;
        assert!(brd_share > 0.0 && brd_share < 1.0, "{brd_share}");
        assert!(active[pt] < 0.72, "{active:?}");
        let brachioradialis = MuscleId::BRD.index();
        assert!(
            active[brachioradialis] < biceps_only[brachioradialis],
            "{active:?}"
        );
        let biceps = MuscleId::BIClong.index();
        assert!(active[biceps] < unrelieved[biceps], "{active:?}");
        let brachialis = MuscleId::BRA.index();
        assert!(active[brachialis] > unrelieved[brachialis], "{active:?}");
        assert!(
            reached.0.abs() < 1e-6 && reached.1.abs() < 1e-6,
            "{reached:?}"
        );
    }

    #[test]
    fn the_relief_shares_are_continuous_in_the_pose() {
        // Along the pronation at full flexion (where both reliefs act, the
        // biceps' used up and BRD's setting in), in steps of 1 mrad: no
        // share and no active state jumps (the largest steps are 0.03 of a
        // share and 0.008 of an active state; with BRD's relief aimed from
        // PT's unrelieved hold instead of the biceps line's estimate, BRD's
        // share jumps by 1 and an active state by 0.31 where it sets in).
        for (shoulder, payload) in [(FRAC_PI_2, 0.0), (0.0, 2.0), (FRAC_PI_2, 2.0)] {
            let mut previous: Option<(ReliefShares, [f64; MUSCLE_COUNT])> = None;
            let (mut largest_share_step, mut largest_active_step) = (0.0_f64, 0.0_f64);
            let mut reached_brd = false;
            for k in 0..=600 {
                let forearm = 0.6 + 1e-3 * k as f64;
                let (allocation, active, _) = hold_allocation(2.2, forearm, shoulder, payload);
                let shares = allocation.shares;
                reached_brd |= shares.brachioradialis < 1.0;
                if let Some((before, active_before)) = previous {
                    largest_share_step = largest_share_step
                        .max((shares.biceps - before.biceps).abs())
                        .max((shares.brachioradialis - before.brachioradialis).abs());
                    for m in 0..MUSCLE_COUNT {
                        largest_active_step =
                            largest_active_step.max((active[m] - active_before[m]).abs());
                    }
                }
                previous = Some((shares, active));
            }
            assert!(
                reached_brd,
                "BRD's relief never acts (shoulder {shoulder}, {payload} kg)"
            );
            assert!(
                largest_share_step < 0.1 && largest_active_step < 0.03,
                "largest step per mrad: share {largest_share_step:.4}, active state \
                 {largest_active_step:.4} (shoulder {shoulder}, {payload} kg)"
            );
        }
    }

    #[test]
    fn away_from_the_pronators_limit_the_biceps_keep_the_groups_level() {
        // At 90° and neutral pronation PT holds far below its reserve: the
        // allocation is the paper's groups' (the biceps at the flexors'
        // level), unchanged by the relief, bit for bit.
        let (allocation, active, reached) = hold_allocation(FRAC_PI_2, 0.0, 0.0, 1.0);
        assert_eq!(
            active,
            allocation.allocate(
                allocation.elbow_needed,
                allocation.forearm_needed,
                ReliefShares::NONE
            )
        );
        let (biceps, brachialis) = (MuscleId::BIClong.index(), MuscleId::BRA.index());
        assert!(active[biceps] > 0.05 && active[biceps] == active[brachialis]);
        assert!(
            reached.0.abs() < 1e-6 && reached.1.abs() < 1e-6,
            "{reached:?}"
        );
    }

    #[test]
    fn one_sweep_never_hides_a_relief() {
        // Over the posture grid (elbow, pronation, shoulder, payload, at
        // rest and moving): wherever the one-sweep estimate of PT's hold
        // says "far from the limit", the balanced hold is below the
        // relief's start too, so skipping changes nothing.
        let knee = RELIEF_KNEE;
        let mut checked = 0;
        for payload in [0.0, 1.0, 2.0] {
            let p = Parameters {
                hand_payload_mass: payload,
                ..Parameters::default()
            };
            let physics = Physics::new(&p);
            let reserve = Arm::new(p.clone(), Inputs::holding(1.0, 0.0), 0.0)
                .unwrap()
                .reserve_limit();
            for elbow in [0.2, 0.6, 1.0, 1.4, 1.8, 2.2] {
                for forearm in [-1.2, -0.6, 0.0, 0.6, 1.2] {
                    for shoulder in [0.0, FRAC_PI_2 / 2.0, FRAC_PI_2] {
                        for velocity in [0.0, 3.0] {
                            let (e, f) = (
                                DesiredMotion {
                                    angle: elbow,
                                    velocity,
                                    acceleration: 0.0,
                                },
                                DesiredMotion::holding(forearm),
                            );
                            let motion = JointMotion {
                                elbow_angle: elbow,
                                elbow_velocity: velocity,
                                forearm_angle: forearm,
                                forearm_velocity: 0.0,
                            };
                            let posture = UpperArmMotion::held(shoulder);
                            let muscles = MuscleStates::new(&physics, 1.0, &posture, &motion);
                            let a = Allocation::with_muscles(
                                &physics, shoulder, 0.0, reserve, &e, &f, &muscles,
                            );
                            let pt = MuscleId::PT.index();
                            let (en, fn_) = (a.elbow_needed, a.forearm_needed);
                            let none = ReliefShares::NONE;
                            let estimate = a.allocate_in_sweeps(en, fn_, none, 1, 1.0)[pt];
                            let balanced = a.allocate(en, fn_, none)[pt];
                            if estimate <= reserve - knee - ONE_SWEEP_MARGIN {
                                checked += 1;
                                assert!(
                                    balanced <= reserve - knee,
                                    "elbow {elbow}, pronation {forearm}, shoulder {shoulder}, \
                                     {payload} kg: one sweep {estimate}, balanced {balanced}"
                                );
                            }
                        }
                    }
                }
            }
        }
        assert!(checked > 300, "{checked}");
    }
}
