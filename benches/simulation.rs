//! Speed of direct dynamics: one RK4 step of a 7-DoF arm (Franka Panda) and of the
//! closed-form RR arm, and 10 s of simulation at 1 kHz of a 6-DoF arm (PUMA 560), recorded
//! at every step with energies (target: under 50 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::sim::analytic::PlanarRR;
use dynbook::sim::{Integrator, Plant, RobotPlant, SimOptions, Stepper, Torque, simulate};
use std::hint::black_box;

fn robot(name: &str) -> RobotPlant {
    let path = format!("{}/robots/{name}", env!("CARGO_MANIFEST_DIR"));
    let model = dynbook::robot::Model::load(&path)
        .unwrap()
        .numeric(&Default::default())
        .unwrap();
    RobotPlant::new(model)
}

fn rk4_step(c: &mut Criterion) {
    let cases: Vec<(&str, Box<dyn Plant>, Vec<f64>)> = vec![
        (
            "rk4 step, panda.toml (7 DoF)",
            Box::new(robot("panda.toml")),
            vec![0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8],
        ),
        (
            "rk4 step, planar RR (closed form)",
            Box::new(PlanarRR::course_values()),
            vec![0.3, 1.0],
        ),
    ];
    for (name, mut plant, q0) in cases {
        let n = q0.len();
        let mut stepper = Stepper::new(n);
        let (mut q, mut qd) = (q0.clone(), vec![0.0; n]);
        c.bench_function(name, |b| {
            b.iter(|| {
                q.copy_from_slice(&q0);
                qd.fill(0.0);
                stepper
                    .step(
                        plant.as_mut(),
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
}

fn ten_seconds(c: &mut Criterion) {
    let options = SimOptions::new(10.0, 1e-3, Integrator::Rk4);
    let mut plant = robot("puma560.toml");
    let q0 = vec![0.0, 0.5, -0.5, 0.0, 0.3, 0.0];
    let qd0 = vec![0.0; 6];
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    group.bench_function(
        "10 s at 1 kHz, puma560.toml (6 DoF, rk4, every step recorded)",
        |b| {
            b.iter(|| {
                simulate(&mut plant, black_box(&q0), &qd0, &Torque::Zero, &options)
                    .unwrap()
                    .len()
            })
        },
    );
    group.finish();
}

criterion_group!(benches, rk4_step, ten_seconds);
criterion_main!(benches);
