//! A process-wide memo of the feedback scales (and the step stiffness that
//! goes with them) that initialization chose:
//! the gain search is a pure function of the parameters, the holding inputs
//! and the start time, and studies (and test suites) initialize the same
//! configuration many times, so the second time costs a lookup instead of
//! up to 49 settlings and analyses.

use std::sync::Mutex;

use super::arm::FeedbackScale;
use super::step_stiffness::StepStiffness;
use super::{Inputs, Parameters};

/// Configurations remembered (first in, first out): enough for a study's
/// distinct configurations per worker, small to search.
const CAPACITY: usize = 64;

/// (configuration key, scale) pairs, oldest first.
static MEMO: Mutex<Vec<(String, Remembered)>> = Mutex::new(Vec::new());

/// What initialization chose for one configuration.
pub type Remembered = (FeedbackScale, StepStiffness);

/// The exact key of a configuration: `Debug` prints every f64 so that it
/// reads back to the same bits, so two keys are equal only for equal values.
pub fn key(parameters: &Parameters, inputs: &Inputs, start_time: f64) -> String {
    format!("{parameters:?}|{inputs:?}|{:016x}", start_time.to_bits())
}

/// The scale chosen earlier for this configuration, if remembered. A poisoned
/// lock (a panic elsewhere while it was held) only costs the memo.
pub fn recall(key: &str) -> Option<Remembered> {
    let memo = MEMO.lock().ok()?;
    memo.iter().find(|(k, _)| k == key).map(|(_, scale)| *scale)
}

/// Remembers the scale chosen for a configuration.
pub fn remember(key: String, scale: Remembered) {
    if let Ok(mut memo) = MEMO.lock() {
        if memo.iter().any(|(k, _)| *k == key) {
            return;
        }
        if memo.len() >= CAPACITY {
            memo.remove(0);
        }
        memo.push((key, scale));
    }
}
