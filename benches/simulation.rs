//! Speed of the model: one derivative evaluation, one internal step, and one
//! simulated second of the fast flexion at the default settings, printed as
//! simulated seconds per wall second.

use std::hint::black_box;
use std::time::Instant;

use activearm::model::{Arm, Inputs, Parameters};
use criterion::{criterion_group, criterion_main, Criterion};

fn fast_flexion_second() -> Arm {
    let mut arm = Arm::new(Parameters::default(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    arm.set_inputs(Inputs::holding(1.8, 0.0)).unwrap();
    for _ in 0..1000 {
        arm.advance(1e-3).unwrap();
    }
    arm
}

fn benches(c: &mut Criterion) {
    let arm = Arm::new(Parameters::default(), Inputs::holding(1.8, 0.0), 0.0).unwrap();
    let state = *arm.state();
    c.bench_function("derivative evaluation", |b| {
        b.iter(|| black_box(arm.rates(black_box(&state), None)))
    });
    let step = arm.parameters().solver_step_size;
    c.bench_function("one internal step", |b| {
        b.iter_batched(
            || arm.clone(),
            |mut a| a.advance(black_box(step)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    c.bench_function(
        "one simulated second (fast flexion, 1 ms communication steps)",
        |b| b.iter(|| black_box(fast_flexion_second())),
    );
    let runs = 20;
    let start = Instant::now();
    for _ in 0..runs {
        black_box(fast_flexion_second());
    }
    let wall = start.elapsed().as_secs_f64() / runs as f64;
    println!(
        "fast flexion: {:.0} simulated seconds per wall second",
        1.0 / wall
    );
}

criterion_group!(simulation, benches);
criterion_main!(simulation);
