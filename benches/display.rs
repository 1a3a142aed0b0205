//! The display simplification pass (issue 11): trigonometric fitting, factoring and
//! the parse-back check, on the entries of M and c of the op-count comparison models
//! and of the fully symbolic PUMA 560 (whose whole `derive` is in benches/derive.rs).

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::robot::Model;
use dynbook::symbolic::Expr;

fn bench_display(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut group = c.benchmark_group("display");
    group.sample_size(10);
    for name in [
        "rr_planar",
        "rrr_planar",
        "elbow3r",
        "anthropomorphic",
        "puma560",
    ] {
        let model = Model::load(dir.join(format!("{name}.toml"))).unwrap();
        let d = derive(&model, DeriveOptions::default()).unwrap();
        let entries: Vec<Expr> = d.data.m.iter().chain(d.data.c.iter()).cloned().collect();
        let ops: usize = entries
            .iter()
            .map(|e| e.display().unwrap().count_ops())
            .sum();
        eprintln!("{name}: M and c display with {ops} ops");
        group.bench_function(format!("{name} M and c"), |b| {
            b.iter(|| {
                entries
                    .iter()
                    .map(|e| e.display().unwrap().count_ops())
                    .sum::<usize>()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_display);
criterion_main!(benches);
