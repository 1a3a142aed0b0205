//! The full symbolic derivation (M, C_k, c, S, g, with its verification) and the page,
//! as `dynbook derive` runs it: 2R, 3R anthropomorphic and 6-DoF PUMA 560, all with
//! symbolic inertial parameters.

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::lagrange::{DeriveOptions, derive, json::to_json};
use dynbook::page::{Format, render};
use dynbook::robot::Model;
use dynbook::robot_page;

fn bench_derive(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut group = c.benchmark_group("derive");
    group.sample_size(10);
    for name in ["rr_planar", "rrr_planar", "anthropomorphic", "puma560"] {
        let model = Model::load(dir.join(format!("{name}.toml"))).unwrap();
        let d = derive(&model, DeriveOptions::default()).unwrap();
        let terms: usize = d.data.m.iter().map(|e| e.n_terms()).sum();
        eprintln!("{name}: M has {terms} terms");
        group.bench_function(format!("{name} model + checks + page"), |b| {
            b.iter(|| {
                let d = derive(&model, DeriveOptions::default()).unwrap();
                render(&robot_page::page(&model, &d), Format::Md, true).unwrap()
            })
        });
    }
    group.finish();
}

/// `dynbook derive robots/panda.toml --numeric --format json` (target under 2 s, issue
/// 11): the exact model with the file's values, its checks, and the JSON with the
/// coefficients rounded to the default 6 digits.
fn bench_numeric_json(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let model = Model::load(dir.join("panda.toml")).unwrap();
    let opts = || DeriveOptions {
        numeric: true,
        ..DeriveOptions::default()
    };
    let d = derive(&model, opts()).unwrap();
    let size = serde_json::to_string_pretty(&to_json(&model.name, &d, Some(6)))
        .unwrap()
        .len();
    eprintln!("panda --numeric: JSON of {size} bytes");
    let mut group = c.benchmark_group("derive_numeric");
    group.sample_size(10);
    group.bench_function("panda model + checks", |b| {
        b.iter(|| derive(&model, opts()).unwrap())
    });
    group.bench_function("panda model + checks + JSON", |b| {
        b.iter(|| {
            let d = derive(&model, opts()).unwrap();
            serde_json::to_string_pretty(&to_json(&model.name, &d, Some(6))).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_derive, bench_numeric_json);
criterion_main!(benches);
