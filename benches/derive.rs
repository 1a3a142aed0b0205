//! The full symbolic derivation (M, C_k, c, S, g, with its verification) and its output,
//! as `dynbook derive` runs it (the page built while the checks run; issue 11's targets: PUMA 560 page under 1 s, the Panda's
//! exact JSON and a general 7-joint chain under 2 s, the Panda's rounded numeric JSON
//! under 2 s and 500 KB).

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::lagrange::{DeriveOptions, Derived, derive, json::to_json};
use dynbook::page::{Format, render};
use dynbook::robot::Model;
use dynbook::robot_page;

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn bench_derive(c: &mut Criterion) {
    let dir = root().join("robots");
    let mut group = c.benchmark_group("derive");
    group.sample_size(10);
    for name in ["rr_planar", "rrr_planar", "anthropomorphic", "puma560"] {
        let model = Model::load(dir.join(format!("{name}.toml"))).unwrap();
        let d = derive(&model, DeriveOptions::default()).unwrap();
        let terms: usize = d.data.m.iter().map(|e| e.n_terms()).sum();
        eprintln!("{name}: M has {terms} terms");
        group.bench_function(format!("{name} model + checks + page"), |b| {
            b.iter(|| {
                let page = robot_page::derive_page(&model, DeriveOptions::default()).unwrap();
                render(&page, Format::Md, true).unwrap()
            })
        });
        if name == "puma560" {
            group.bench_function("puma560 page only", |b| {
                b.iter(|| render(&robot_page::page(&model, &d), Format::Md, true).unwrap())
            });
        }
    }
    // `dynbook derive robots/panda.toml --format json`: exact rationals, every entry as
    // {text, latex, display}.
    let panda = Model::load(dir.join("panda.toml")).unwrap();
    let d = derive(&panda, DeriveOptions::default()).unwrap();
    let json =
        |d: &Derived| serde_json::to_string_pretty(&to_json(&panda.name, d, None, &[])).unwrap();
    eprintln!("panda exact: JSON of {} bytes", json(&d).len());
    group.bench_function("panda JSON only", |b| b.iter(|| json(&d)));
    group.bench_function("panda model + checks + JSON", |b| {
        b.iter(|| json(&derive(&panda, DeriveOptions::default()).unwrap()))
    });
    // The general 7-joint chain with full symbolic inertias: its c has about 42 000
    // terms, past the default budget, so the derivation runs with a larger one.
    let g7 = Model::load(root().join("benches/fixtures/general7.toml")).unwrap();
    let opts = || DeriveOptions {
        max_terms: 200_000,
        ..DeriveOptions::default()
    };
    let d = derive(&g7, opts()).unwrap();
    group.bench_function("general7 page only", |b| {
        b.iter(|| render(&robot_page::page(&g7, &d), Format::Md, true).unwrap())
    });
    group.bench_function("general7 model + checks + page", |b| {
        b.iter(|| {
            let page = robot_page::derive_page(&g7, opts()).unwrap();
            render(&page, Format::Md, true).unwrap()
        })
    });
    group.finish();
}

/// `dynbook derive robots/panda.toml --numeric --format json` (target under 2 s and
/// 500 KB, issue 11): the exact model with the file's values, its checks, and the
/// compact JSON with the coefficients rounded to the default 6 digits.
fn bench_numeric_json(c: &mut Criterion) {
    let model = Model::load(root().join("robots/panda.toml")).unwrap();
    let opts = || DeriveOptions {
        numeric: true,
        ..DeriveOptions::default()
    };
    let d = derive(&model, opts()).unwrap();
    let json =
        |d: &Derived| serde_json::to_string_pretty(&to_json(&model.name, d, Some(6), &[])).unwrap();
    eprintln!("panda --numeric: JSON of {} bytes", json(&d).len());
    let mut group = c.benchmark_group("derive_numeric");
    group.sample_size(10);
    group.bench_function("panda model + checks", |b| {
        b.iter(|| derive(&model, opts()).unwrap())
    });
    group.bench_function("panda JSON only", |b| b.iter(|| json(&d)));
    group.bench_function("panda model + checks + JSON", |b| {
        b.iter(|| json(&derive(&model, opts()).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench_derive, bench_numeric_json);
criterion_main!(benches);
