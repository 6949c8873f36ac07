//! The neural delay: a pure transport delay of the controller's signals.
//!
//! A muscle answers its command, and the reflex loop the sensed angle, only
//! one conduction time later (short-latency stretch reflex 20–30 ms,
//! data/anatomy.md; "neural delay as a time offset followed by activation
//! dynamics", as in the active human body models listed there). So the
//! delay is a time shift, not a filter: before `delay` seconds have passed,
//! nothing of a new command reaches the muscle.
//!
//! The line keeps the controller's record ([`Command`]) at the integrator's
//! (sub-)step starts, and the commands each step's later RK4 stages sent.
//! Where the delay is a whole number of steps (the default: 25 ms, 0.5 ms
//! steps), each stage receives the command the same stage sent one delay
//! earlier ([`DelayLine::stage_command`]): the delayed system is then
//! integrated exactly as an ordinary one (the method of steps), with RK4's
//! accuracy however abruptly the command changes within a step. Elsewhere
//! (another grid, a host's own solver in Model Exchange) it interpolates
//! between the records with a monotone cubic (third order, exact on flat
//! stretches: see [`DelayLine::at`]). Where the
//! trajectory restarts (the inputs change), the line holds both sides of the
//! jump; an RK4 step's later stages see a jump arriving at its end from the
//! left ([`DelayLine::at_from_left`]), and the arm ends a step where one
//! arrives, so no step integrates across a jump. The record of a step is
//! taken at its start, so a delay shorter than the step holds the last
//! record (it acts as one step).

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::muscle::MUSCLE_COUNT;
use super::smooth::smoothstep;

/// What the controller sends at one instant and the delay line carries: the
/// muscles' excitations, and (human mode) the internal model's angles, which
/// the feedback compares with the sensed angles one delay later.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Command {
    /// Excitation of each muscle (1).
    pub excitation: [f64; MUSCLE_COUNT],
    /// The internal model's elbow and pronation angles (rad).
    pub model_angles: [f64; 2],
    /// The internal model's elbow and pronation velocities (rad/s).
    pub model_velocities: [f64; 2],
}

/// Times closer than this (s) are the same instant for the line's queries:
/// far above the rounding of sums of steps (≈1e-16 s near 1 s), far below
/// the smallest internal step (1e-6 s).
pub const TIME_ROUNDING: f64 = 1.0e-10;

/// Number of values in a [`Command`].
pub const COMMAND_SIZE: usize = MUSCLE_COUNT + 4;

impl Command {
    /// The values in a fixed order: excitations, model angles, model velocities.
    pub fn to_array(&self) -> [f64; COMMAND_SIZE] {
        let mut values = [0.0; COMMAND_SIZE];
        values[..MUSCLE_COUNT].copy_from_slice(&self.excitation);
        values[MUSCLE_COUNT..MUSCLE_COUNT + 2].copy_from_slice(&self.model_angles);
        values[MUSCLE_COUNT + 2..].copy_from_slice(&self.model_velocities);
        values
    }

    /// The command of [`Command::to_array`]'s values.
    pub fn from_array(values: &[f64; COMMAND_SIZE]) -> Command {
        Command {
            excitation: std::array::from_fn(|m| values[m]),
            model_angles: [values[MUSCLE_COUNT], values[MUSCLE_COUNT + 1]],
            model_velocities: [values[MUSCLE_COUNT + 2], values[MUSCLE_COUNT + 3]],
        }
    }

    /// True when every value is finite.
    pub fn is_finite(&self) -> bool {
        self.excitation
            .iter()
            .chain(&self.model_angles)
            .chain(&self.model_velocities)
            .all(|v| v.is_finite())
    }
}

/// The slope at a record between intervals of widths `left_width` and
/// `right_width` with secants `left` and `right`: their weighted harmonic
/// mean (Fritsch & Butland 1984), zero at an extremum or a flat side, so
/// the interpolation stays monotone.
fn harmonic_slope(left_width: f64, left: f64, right_width: f64, right: f64) -> f64 {
    if left * right <= 0.0 {
        return 0.0;
    }
    let (w1, w2) = (
        2.0 * right_width + left_width,
        right_width + 2.0 * left_width,
    );
    (w1 + w2) / (w1 / left + w2 / right)
}

/// Where a rate evaluation sits inside an RK4 (sub-)step: the step's start
/// and width (s) and the stage (0, 1, 2 for RK4's second, third and fourth).
/// With it the line hands back the command the same stage of the step one
/// delay earlier sent ([`DelayLine::stage_command`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageKey {
    pub step_start: f64,
    pub width: f64,
    pub stage: usize,
}

/// The commands the later stages of one RK4 (sub-)step sent (their start's
/// is a [`Record`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct StageRecord {
    start: f64,
    width: f64,
    commands: [Command; 3],
}

/// One recorded command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Record {
    time: f64,
    command: Command,
    /// The command just before a change of the inputs at this time: the
    /// left end of a jump (the next record has the same time).
    before_change: bool,
}

/// The commands of the last `delay` seconds (and a little more), by time.
/// Between records the command is interpolated (monotone cubic); where the inputs
/// change, the line holds both sides of the jump at the same time, so a
/// step of the specified angle arrives as a step, not a ramp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DelayLine {
    /// Times non-decreasing (equal only for a jump's two sides); never empty.
    records: VecDeque<Record>,
    /// The later stages' commands of the steps recorded, by start time
    /// (increasing).
    stages: VecDeque<StageRecord>,
}

impl DelayLine {
    /// A line that has carried `command` forever (a settled start), with room
    /// for `capacity` records so that stepping does not allocate.
    pub fn settled(time: f64, command: Command, capacity: usize) -> DelayLine {
        let mut records = VecDeque::with_capacity(capacity.max(2));
        records.push_back(Record {
            time,
            command,
            before_change: false,
        });
        DelayLine {
            records,
            stages: VecDeque::with_capacity(capacity.max(2)),
        }
    }

    /// Records `command` at `time`, after the last record (an earlier time,
    /// or the same time recorded again, replaces the records from there: a
    /// restarted trajectory; the left side of a jump at `time` is kept).
    pub fn record(&mut self, time: f64, command: Command) {
        self.drop_stages_from(time);
        self.push(time, command, |r| {
            r.time > time || (r.time == time && !r.before_change)
        });
    }

    /// Records the commands the second, third and fourth stage of the RK4
    /// (sub-)step of `width` from `start` sent (its start's is recorded with
    /// [`DelayLine::record`] first).
    pub fn record_stages(&mut self, start: f64, width: f64, commands: [Command; 3]) {
        self.drop_stages_from(start);
        self.stages.push_back(StageRecord {
            start,
            width,
            commands,
        });
    }

    /// Room for at least `capacity` records and as many steps' stages.
    pub fn reserve(&mut self, capacity: usize) {
        self.records
            .reserve(capacity.saturating_sub(self.records.len()));
        self.stages
            .reserve(capacity.saturating_sub(self.stages.len()));
    }

    /// True when at least two records lie after `time`.
    pub fn holds_two_after(&self, time: f64) -> bool {
        let n = self.records.len();
        n >= 2 && self.records[n - 2].time > time
    }

    /// Drops the stage records of steps from `time` on (a restarted
    /// trajectory).
    fn drop_stages_from(&mut self, time: f64) {
        while self
            .stages
            .back()
            .is_some_and(|s| s.start >= time - TIME_ROUNDING)
        {
            self.stages.pop_back();
        }
    }

    /// The command the stage `key.stage` of the step of the same width that
    /// started one `delay` before `key.step_start` sent, if that step is
    /// recorded: what the same stage of this step receives. On a grid whose
    /// delay is a whole number of steps every stage so receives exactly the
    /// command RK4 evaluated one delay earlier, so the delayed system is
    /// integrated as one ordinary system of ODEs (the method of steps), with
    /// RK4's order and without interpolation error, however abruptly the
    /// command changes within a step.
    pub fn stage_command(&self, key: &StageKey, delay: f64) -> Option<Command> {
        let start = key.step_start - delay;
        let at = self
            .stages
            .partition_point(|s| s.start < start - TIME_ROUNDING);
        self.stages
            .get(at)
            .filter(|s| {
                s.start <= start + TIME_ROUNDING && (s.width - key.width).abs() <= TIME_ROUNDING
            })
            .and_then(|s| s.commands.get(key.stage).copied())
    }

    /// A line that has carried `command` until `time`, where a new command
    /// may take over (the start: what is sent from then on arrives one
    /// delay later, not at once).
    pub fn settled_until(time: f64, command: Command, capacity: usize) -> DelayLine {
        let mut line = DelayLine::settled(time, command, capacity);
        line.records[0].before_change = true;
        line
    }

    /// Records the command in force just before the inputs change at `time`
    /// (once: further changes at the same time keep the first left side).
    pub fn record_before_change(&mut self, time: f64, command: Command) {
        self.drop_stages_from(time);
        // A left side at `time` is kept, and what was recorded after it at
        // that time (a host's evaluation between two changes) dropped.
        // (Only the trailing records at or after `time` can be it: the
        // times do not decrease.)
        let from_back = self
            .records
            .iter()
            .rev()
            .take_while(|r| r.time >= time)
            .position(|r| r.time == time && r.before_change);
        if let Some(from_back) = from_back {
            self.records.truncate(self.records.len() - from_back);
            return;
        }
        self.push(time, command, |r| r.time >= time);
        if let Some(last) = self.records.back_mut() {
            last.before_change = true;
        }
    }

    /// Drops the trailing records `superseded` says the new one replaces,
    /// then appends it.
    fn push(&mut self, time: f64, command: Command, superseded: impl Fn(&Record) -> bool) {
        while self.records.back().is_some_and(&superseded) {
            self.records.pop_back();
        }
        self.records.push_back(Record {
            time,
            command,
            before_change: false,
        });
    }

    /// Forgets records no query at or after `time` needs: those before the
    /// last record at or before `time − delay`.
    pub fn forget_before(&mut self, time: f64, delay: f64) {
        let oldest_needed = time - delay;
        while self.records.len() > 1 && self.records[1].time <= oldest_needed {
            self.records.pop_front();
        }
        while self
            .stages
            .front()
            .is_some_and(|s| s.start + s.width < oldest_needed - TIME_ROUNDING)
        {
            self.stages.pop_front();
        }
    }

    /// Drops the records after `time` (undoing a failed step's records).
    pub fn truncate_after(&mut self, time: f64) {
        while self.records.len() > 1 && self.records.back().is_some_and(|r| r.time > time) {
            self.records.pop_back();
        }
        while self
            .stages
            .back()
            .is_some_and(|s| s.start + s.width > time + TIME_ROUNDING)
        {
            self.stages.pop_back();
        }
    }

    /// The command sent `delay` seconds before `time`, seen from the right
    /// (at a jump: the value after it): what a step starting at `time`
    /// uses. Between records the smooth interpolation of
    /// `DelayLine::interpolate`; before the first record the first, after
    /// the last the last.
    pub fn at(&self, time: f64, delay: f64) -> Command {
        let query = time - delay;
        // A query within rounding of a record's time is at it: so which side
        // of a jump a step sees does not depend on how its start time was
        // summed (hosts that split time differently get the same result).
        let after = self
            .records
            .partition_point(|r| r.time <= query + TIME_ROUNDING);
        self.interpolate(after, query)
    }

    /// The command sent `delay` seconds before `time`, seen from the left
    /// (at a jump: the value before it): what the later stages of a step
    /// ending at `time` use, so that a jump arriving at a step's end is not
    /// felt inside the step (that would be an O(h) error per jump: first
    /// order).
    pub fn at_from_left(&self, time: f64, delay: f64) -> Command {
        let query = time - delay;
        let after = self
            .records
            .partition_point(|r| r.time < query - TIME_ROUNDING);
        self.interpolate(after, query)
    }

    /// The command at `query` in the interval ending at record `after` (the
    /// first record at or past it): the monotone piecewise-cubic Hermite
    /// interpolation of Fritsch & Carlson (SIAM J. Numer. Anal. 17, 1980;
    /// the slopes as the weighted harmonic mean of the neighbouring secants,
    /// Fritsch & Butland, SIAM J. Sci. Stat. Comput. 5, 1984), each value on
    /// its own, from one side of a jump only. Its error is O(h³) where the
    /// command is smooth (linear interpolation's O(h²) at the RK4 stages'
    /// midpoints would cost the integration its order); it never leaves the
    /// range of the two records (excitations stay in [0, 1]) and is flat
    /// between records of equal value, so a recorded step arrives exactly
    /// one delay later, with nothing of it before.
    fn interpolate(&self, after: usize, query: f64) -> Command {
        let records = &self.records;
        if after == 0 {
            return records[0].command;
        }
        if after == records.len() {
            return records[after - 1].command;
        }
        let (r0, r1) = (&records[after - 1], &records[after]);
        // Neighbours of the same smooth stretch (no jump in between).
        let before = (after >= 2 && records[after - 2].time < r0.time).then(|| &records[after - 2]);
        let beyond = records.get(after + 1).filter(|r| r.time > r1.time);
        let width = r1.time - r0.time;
        let x = ((query - r0.time) / width).clamp(0.0, 1.0);
        // Hermite basis: the share of the rise, and the slopes' terms.
        let rise = smoothstep(x);
        let start_slope_term = width * x * (1.0 - x) * (1.0 - x);
        let end_slope_term = width * x * x * (x - 1.0);
        let (v0, v1) = (r0.command.to_array(), r1.command.to_array());
        let vb = before.map(|r| (r0.time - r.time, r.command.to_array()));
        let va = beyond.map(|r| (r.time - r1.time, r.command.to_array()));
        let mut values = [0.0; COMMAND_SIZE];
        for k in 0..COMMAND_SIZE {
            let secant = (v1[k] - v0[k]) / width;
            let start_slope = vb.as_ref().map_or(secant, |(w, vb)| {
                harmonic_slope(*w, (v0[k] - vb[k]) / w, width, secant)
            });
            let end_slope = va.as_ref().map_or(secant, |(w, va)| {
                harmonic_slope(width, secant, *w, (va[k] - v1[k]) / w)
            });
            values[k] = v0[k]
                + (v1[k] - v0[k]) * rise
                + start_slope * start_slope_term
                + end_slope * end_slope_term;
        }
        Command::from_array(&values)
    }

    /// The first jump (a change of the inputs) recorded strictly between
    /// `from` and `to`: its time, if any.
    pub fn jump_between(&self, from: f64, to: f64) -> Option<f64> {
        let start = self
            .records
            .partition_point(|r| r.time <= from + TIME_ROUNDING);
        self.records
            .range(start..)
            .take_while(|r| r.time < to - TIME_ROUNDING)
            .find(|r| r.before_change)
            .map(|r| r.time)
    }

    /// The most recent record: (time, command).
    pub fn latest(&self) -> (f64, Command) {
        let last = self.records.back().expect("a delay line is never empty");
        (last.time, last.command)
    }

    /// The latest time the line holds a command of (s): its last record, or
    /// the end of its last recorded step.
    pub fn recorded_until(&self) -> f64 {
        let last_stage_end = self
            .stages
            .back()
            .map_or(f64::NEG_INFINITY, |s| s.start + s.width - TIME_ROUNDING);
        self.latest().0.max(last_stage_end)
    }

    /// True when the line is non-empty, finite and its times increase.
    pub fn is_valid(&self) -> bool {
        !self.records.is_empty()
            && self
                .records
                .iter()
                .all(|r| r.time.is_finite() && r.command.is_finite())
            && self
                .records
                .iter()
                .zip(self.records.iter().skip(1))
                .all(|(a, b)| a.time < b.time || (a.time == b.time && a.before_change))
            && self.stages.iter().all(|s| {
                s.start.is_finite()
                    && s.width.is_finite()
                    && s.width > 0.0
                    && s.commands.iter().all(Command::is_finite)
            })
            && self
                .stages
                .iter()
                .zip(self.stages.iter().skip(1))
                .all(|(a, b)| a.start < b.start)
    }

    /// Number of records held.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Never true (a line always holds its settled record).
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn command(value: f64) -> Command {
        Command {
            excitation: [value; MUSCLE_COUNT],
            model_angles: [value, -value],
            model_velocities: [0.0; 2],
        }
    }

    #[test]
    fn nothing_arrives_before_the_delay_and_all_after() {
        // A step sent between 10 and 11 ms arrives between 35 and 36 ms.
        let mut line = DelayLine::settled(0.0, command(0.0), 8);
        line.record(0.01, command(0.0));
        line.record(0.011, command(1.0));
        line.record(0.02, command(1.0));
        assert_eq!(line.at(0.0349, 0.025).excitation[0], 0.0);
        assert_eq!(line.at(0.0362, 0.025).excitation[0], 1.0);
        assert!((line.at(0.0355, 0.025).excitation[0] - 0.5).abs() < 1e-9);
        // Before the first record: the settled command; after the last: the last.
        assert_eq!(line.at(0.01, 0.025).excitation[0], 0.0);
        assert_eq!(line.at(1.0, 0.025).excitation[0], 1.0);
    }

    #[test]
    fn forgetting_keeps_what_later_queries_need() {
        let mut line = DelayLine::settled(0.0, command(0.0), 8);
        for k in 1..=10 {
            line.record(k as f64 * 0.01, command(k as f64));
        }
        let before = line.at(0.085, 0.03);
        line.forget_before(0.08, 0.03);
        assert_eq!(line.at(0.085, 0.03), before);
        assert!(line.len() < 11);
        line.truncate_after(0.07);
        assert_eq!(line.latest().0, 0.07);
        assert!(line.is_valid());
    }

    #[test]
    fn a_stage_receives_what_the_same_stage_sent_one_delay_earlier() {
        let mut line = DelayLine::settled(0.0, command(0.0), 8);
        let h = 0.005;
        for k in 0..4 {
            let start = k as f64 * h;
            line.record(start, command(start));
            let stages = [1.0, 2.0, 3.0].map(|j| command(start + j));
            line.record_stages(start, h, stages);
        }
        let key = |step_start: f64, width: f64, stage: usize| StageKey {
            step_start,
            width,
            stage,
        };
        // The step one delay (2 steps) before 0.02 started at 0.01.
        let delay = 2.0 * h;
        for stage in 0..3 {
            let sent = line.stage_command(&key(2.0 * h + delay, h, stage), delay);
            assert_eq!(sent, Some(command(2.0 * h + 1.0 + stage as f64)));
        }
        // Summed another way (within rounding) it is the same step.
        assert!(line
            .stage_command(&key(0.03 + 1e-14, h, 0), 0.015 + 1e-14)
            .is_some());
        // Another width, or a start between the recorded ones: none.
        assert_eq!(line.stage_command(&key(0.02, h / 2.0, 0), delay), None);
        assert_eq!(line.stage_command(&key(0.0125, h, 0), delay), None);
        // A step started again from 0.01 drops the stages from there on.
        line.record(0.01, command(9.0));
        assert_eq!(line.stage_command(&key(0.02, h, 1), delay), None);
        assert!(line.stage_command(&key(0.015, h, 1), delay).is_some());
        // So does undoing the steps after 0.005 (a failed step).
        line.truncate_after(0.005);
        assert!(line.stage_command(&key(0.01, h, 1), 0.01).is_some());
        assert_eq!(line.stage_command(&key(0.015, h, 1), 0.01), None);
        assert!(line.is_valid());
    }

    #[test]
    fn a_second_change_at_the_same_time_keeps_the_first_left_side() {
        let mut line = DelayLine::settled(0.0, command(0.0), 8);
        line.record(0.01, command(0.0));
        line.record_before_change(0.01, command(0.0));
        // A host's evaluation between two changes, then the second change.
        line.record(0.01, command(0.5));
        line.record_before_change(0.01, command(0.5));
        line.record(0.01, command(1.0));
        assert!(line.is_valid());
        assert_eq!(line.at(0.035 - 1e-9, 0.025).excitation[0], 0.0);
        assert_eq!(line.at(0.035, 0.025).excitation[0], 1.0);
    }

    #[test]
    fn a_jump_arrives_as_a_step() {
        let mut line = DelayLine::settled(0.0, command(0.0), 8);
        line.record(0.01, command(0.0));
        line.record_before_change(0.01, command(0.0));
        line.record(0.01, command(1.0));
        // Recorded again at the same time (a repeated step start): replaced.
        line.record(0.01, command(1.0));
        line.record(0.02, command(1.0));
        assert!(line.is_valid());
        assert_eq!(line.at(0.035 - 1e-9, 0.025).excitation[0], 0.0);
        assert_eq!(line.at(0.035, 0.025).excitation[0], 1.0);
        assert_eq!(line.len(), 4);
    }
}
