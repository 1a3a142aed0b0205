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

criterion_group!(benches, bench_regressor);
criterion_main!(benches);
