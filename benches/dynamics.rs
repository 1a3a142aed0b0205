//! Criterion benchmarks of the numeric dynamics on the 7-DoF Panda (`robots/panda.toml`).
//! Targets (issue 4): M by CRBA ≤ 0.6 µs, g ≤ 0.8 µs, RNEA ≤ 1.0 µs, (M, C_k, c, g) ≤ 5 µs.

use std::collections::BTreeMap;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::dynamics::*;
use dynbook::robot::Model;

fn bench(c: &mut Criterion) {
    let model = Model::load("robots/panda.toml")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, -0.4, 0.3, -1.9, 0.2, 1.6, 0.7];
    let qd = [0.5, -0.3, 0.2, 0.4, -0.6, 0.1, 0.9];
    let qdd = [1.0, -0.5, 0.3, 0.2, -0.1, 0.4, 0.6];
    let u = [1.0, 2.0, -1.0, 0.5, 0.2, -0.3, 0.1];
    c.bench_function("panda/crba", |b| {
        b.iter(|| crba(&model, &mut data, black_box(&q))[(0, 0)])
    });
    c.bench_function("panda/gravity", |b| {
        b.iter(|| gravity(&model, &mut data, black_box(&q))[0])
    });
    c.bench_function("panda/rnea", |b| {
        b.iter(|| rnea(&model, &mut data, black_box(&q), &qd, &qdd)[0])
    });
    c.bench_function("panda/coriolis_vector", |b| {
        b.iter(|| coriolis_vector(&model, &mut data, black_box(&q), &qd)[0])
    });
    c.bench_function("panda/christoffel", |b| {
        b.iter(|| christoffel(&model, &mut data, black_box(&q))[0][(0, 0)])
    });
    c.bench_function("panda/factorization_matrix", |b| {
        b.iter(|| factorization_matrix(&model, &mut data, black_box(&q), &qd)[(0, 0)])
    });
    c.bench_function("panda/recursive_factorization_matrix", |b| {
        b.iter(|| recursive_factorization_matrix(&model, &mut data, black_box(&q), &qd)[(0, 0)])
    });
    c.bench_function("panda/inertia_matrix_derivative", |b| {
        b.iter(|| inertia_matrix_derivative(&model, &mut data, black_box(&q), &qd)[(0, 0)])
    });
    c.bench_function("panda/recursive_inertia_matrix_derivative", |b| {
        b.iter(|| {
            recursive_inertia_matrix_derivative(&model, &mut data, black_box(&q), &qd)[(0, 0)]
        })
    });
    c.bench_function("panda/forward_dynamics", |b| {
        b.iter(|| forward_dynamics(&model, &mut data, black_box(&q), &qd, &u).unwrap()[0])
    });
    c.bench_function("panda/set_M_Ck_c_g", |b| {
        b.iter(|| {
            let m = crba(&model, &mut data, black_box(&q))[(0, 0)];
            let ck = christoffel(&model, &mut data, &q)[1][(0, 0)];
            let cv = coriolis_vector(&model, &mut data, &q, &qd)[0];
            let g = gravity(&model, &mut data, &q)[0];
            m + ck + cv + g
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
