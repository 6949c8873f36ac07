//! Stress: 64 instances on 8 threads, each stepping 10 s of simulated time,
//! give bit-for-bit the results of the same runs one after another on one
//! thread. Instances share nothing, so any difference would be shared
//! mutable state (or a data race) inside the FMU.
//!
//! 10 s of 64 instances takes about a minute (the dev profile is optimized,
//! opt-level 2), so the full run is `#[ignore]`d in `cargo test` and run by
//! scripts/test.sh on its own (`cargo test --test robustness_stress --
//! --include-ignored`, with debug assertions and overflow checks on); the
//! plain `cargo test` runs the same check on 16 instances for 0.25 s.

mod fmi_common;

use std::sync::Arc;
use std::thread;
use std::time::Instant;

use activearm::fmi::*;
use fmi_common::*;

const INSTANCES: usize = 64;
const THREADS: usize = 8;
/// Communication step (s): a non-round value, so every step splits the grid.
const H: f64 = 2.5e-3;

/// The trace of one run: every output after every step, as bits, hashed
/// (FNV-1a) so that 64 runs do not hold 10 s of full traces; the final
/// outputs are kept in full for a readable failure message.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Trace {
    hash: u64,
    last: Vec<u64>,
    steps: usize,
}

fn outputs() -> Vec<fmi2ValueReference> {
    activearm::variables::variables()
        .iter()
        .filter(|v| v.causality == activearm::variables::Causality::Output)
        .map(|v| v.value_reference)
        .collect()
}

/// Instance `k`'s run: its own payload, targets and a braking pulse, so
/// that the 64 runs differ from one another.
fn run(k: usize, duration: f64) -> Trace {
    let fmu = Fmu::new();
    let kf = k as f64;
    assert_eq!(
        fmu.set_real("hand.payload_mass", (k % 5) as f64),
        fmi2Status::fmi2OK
    );
    assert_eq!(
        fmu.set_real("elbow.angle_start", 0.1 + 0.02 * kf),
        fmi2Status::fmi2OK
    );
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 1, duration),
            fmi2Status::fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(fmu.c), fmi2Status::fmi2OK);
        // A payload may leave the start's hold unstable or slowly decaying
        // (or the hold under a vehicle load growing): the stability analysis
        // warns then, and the run must still be deterministic.
        let status = fmi2ExitInitializationMode(fmu.c);
        assert!(
            status == fmi2Status::fmi2OK
                || (status == fmi2Status::fmi2Warning
                    && [
                        "unstable",
                        "neutral within",
                        "decays only",
                        "no reserve",
                        "fore-aft vehicle load",
                        "cannot hold the start posture"
                    ]
                    .iter()
                    .any(|kind| {
                        fmu.log.has(
                            fmi2Status::fmi2Warning,
                            &["fmi2ExitInitializationMode", kind],
                        )
                    })),
            "{status:?}: {:?}",
            fmu.log.entries()
        );
    }
    let vrs = outputs();
    let mut values = vec![0.0; vrs.len()];
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    let n = (duration / H).round() as usize;
    for step in 0..n {
        let t = step as f64 * H;
        if step % 200 == 0 {
            let target = 0.3 + ((k * 7 + step / 200) % 10) as f64 * 0.2;
            assert_eq!(fmu.set_real("elbow.target", target), fmi2Status::fmi2OK);
            let braking = if (step / 200) % 3 == 1 { -8.0 } else { 0.0 };
            fmu.set_real("shoulder.acceleration.x", braking);
        }
        assert_eq!(
            fmu.do_step(t, H),
            fmi2Status::fmi2OK,
            "{:?}",
            fmu.log.entries()
        );
        let status = unsafe { fmi2GetReal(fmu.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        assert_eq!(status, fmi2Status::fmi2OK);
        for v in &values {
            assert!(v.is_finite());
            for byte in v.to_bits().to_le_bytes() {
                hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    Trace {
        hash,
        last: bits(&values),
        steps: n,
    }
}

fn stress(instances: usize, duration: f64) {
    let started = Instant::now();
    let single: Vec<Trace> = (0..instances).map(|k| run(k, duration)).collect();
    let single_time = started.elapsed();

    let started = Instant::now();
    let next = Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let handles: Vec<_> = (0..THREADS)
        .map(|_| {
            let next = Arc::clone(&next);
            thread::spawn(move || {
                let mut done = Vec::new();
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    if k >= instances {
                        break done;
                    }
                    done.push((k, run(k, duration)));
                }
            })
        })
        .collect();
    let mut parallel: Vec<Option<Trace>> = vec![None; instances];
    for handle in handles {
        for (k, trace) in handle.join().expect("a worker thread panicked") {
            parallel[k] = Some(trace);
        }
    }
    let parallel_time = started.elapsed();
    eprintln!(
        "stress: {instances} instances x {duration} s: single thread {:.2} s, {THREADS} threads {:.2} s",
        single_time.as_secs_f64(),
        parallel_time.as_secs_f64()
    );
    for (k, (a, b)) in single.iter().zip(&parallel).enumerate() {
        assert_eq!(Some(a), b.as_ref(), "instance {k} differs between the runs");
    }
    // The runs really differ from one another.
    let distinct: std::collections::HashSet<u64> = single.iter().map(|t| t.hash).collect();
    assert!(
        distinct.len() > instances / 2,
        "only {} distinct runs",
        distinct.len()
    );
}

#[test]
fn parallel_instances_equal_serial_ones_short() {
    stress(16, 0.25);
}

#[test]
#[ignore = "10 s x 64 instances: run on its own by scripts/test.sh"]
fn parallel_instances_equal_serial_ones_10_s() {
    stress(INSTANCES, 10.0);
}
