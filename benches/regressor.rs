//! The exact minimal parametrization u = Y a: from the derived model (elimination over ℚ
//! plus the independent exact check), and from the robot file (derivation included).

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::regressor::regressor;
use dynbook::robot::Model;
use dynbook::symbolic::Budget;

fn load(name: &str) -> Model {
    Model::load(format!("{}/robots/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn bench_regressor(c: &mut Criterion) {
    let mut group = c.benchmark_group("regressor");
    group.sample_size(10);
    for robot in ["rr_planar.toml", "anthropomorphic.toml", "puma560.toml"] {
        let model = load(robot);
        let derived = derive(&model, DeriveOptions::default()).unwrap();
        group.bench_function(format!("{robot} from the derived model"), |b| {
            b.iter(|| regressor(&derived, &model.source, Budget::default()).unwrap())
        });
        group.bench_function(format!("{robot} from the file"), |b| {
            b.iter(|| {
                let d = derive(&model, DeriveOptions::default()).unwrap();
                regressor(&d, &model.source, Budget::default()).unwrap()
            })
        });
    }
    group.finish();
}

/// Identification of the 7-DoF Panda (numeric) from 10,000 samples of its own torques,
/// the base parameters found once beforehand (also measured); and one standard regressor
/// by the direct Newton–Euler construction and by 10 N + 1 RNEA calls.
fn bench_identify(c: &mut Criterion) {
    use dynbook::dynamics::{Data, rnea};
    use dynbook::regressor::identify::{Samples, identify};
    use dynbook::regressor::numeric::{
        base_parameters, newton_euler_regressor, random_state, rnea_column_regressor,
    };
    use rand::SeedableRng;
    let model = load("panda.toml").numeric(&Default::default()).unwrap();
    let bp = base_parameters(&model, 60, 1).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut data = Data::new(&model);
    let mut s = Samples::default();
    for _ in 0..10_000 {
        let (q, qd, qdd) = random_state(&mut rng, model.dof());
        s.u.push(rnea(&model, &mut data, &q, &qd, &qdd).as_slice().to_vec());
        s.q.push(q);
        s.qd.push(qd);
        s.qdd.push(qdd);
    }
    let mut group = c.benchmark_group("identify");
    group.sample_size(10);
    group.bench_function("panda base parameters (60 states)", |b| {
        b.iter(|| base_parameters(&model, 60, 1).unwrap())
    });
    group.bench_function("panda from 10000 samples", |b| {
        b.iter(|| identify(&model, &bp, &s, "bench").unwrap())
    });
    let (q, qd, qdd) = (&s.q[0], &s.qd[0], &s.qdd[0]);
    group.bench_function("panda standard regressor, one state (Newton-Euler)", |b| {
        b.iter(|| newton_euler_regressor(&model, &mut data, q, qd, qdd))
    });
    group.bench_function("panda standard regressor, one state (RNEA columns)", |b| {
        b.iter(|| rnea_column_regressor(&model, q, qd, qdd))
    });
    group.finish();
}

criterion_group!(benches, bench_regressor, bench_identify);
criterion_main!(benches);
