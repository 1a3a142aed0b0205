//! Speed of direct dynamics: one RK4 step, and 10 s of simulation at 1 kHz.
//!
//! Until the robot-model loader lands, the plants are the closed-form models of
//! `dynbook::sim::analytic`; the 7-DoF (panda.toml) and 6-DoF (puma560.toml) cases are
//! added with the adapter to `dynbook::dynamics`.

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::sim::analytic::{Pendulum, PlanarRR};
use dynbook::sim::{Integrator, Plant, SimOptions, Stepper, Torque, simulate};
use std::hint::black_box;

fn rk4_step(c: &mut Criterion) {
    let mut rr = PlanarRR::course_values();
    let mut stepper = Stepper::new(2);
    let (mut q, mut qd) = (vec![0.3, 1.0], vec![0.0, 0.0]);
    c.bench_function("rk4 step, planar RR (closed form)", |b| {
        b.iter(|| {
            stepper
                .step(
                    &mut rr,
                    &Torque::Zero,
                    Integrator::Rk4,
                    0.0,
                    black_box(1e-3),
                    &mut q,
                    &mut qd,
                )
                .unwrap();
        })
    });
}

fn ten_seconds(c: &mut Criterion) {
    let options = SimOptions::new(10.0, 1e-3, Integrator::Rk4);
    let cases: Vec<(&str, Box<dyn Plant>, Vec<f64>)> = vec![
        (
            "10 s at 1 kHz (rk4, recorded), pendulum",
            Box::new(Pendulum::course_values()),
            vec![1.0],
        ),
        (
            "10 s at 1 kHz (rk4, recorded), planar RR",
            Box::new(PlanarRR::course_values()),
            vec![0.3, 1.0],
        ),
    ];
    let mut group = c.benchmark_group("simulate");
    group.sample_size(20);
    for (name, mut plant, q0) in cases {
        let qd0 = vec![0.0; q0.len()];
        group.bench_function(name, |b| {
            b.iter(|| {
                simulate(
                    plant.as_mut(),
                    black_box(&q0),
                    &qd0,
                    &Torque::Zero,
                    &options,
                )
                .unwrap()
                .len()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, rk4_step, ten_seconds);
criterion_main!(benches);
