//! Scaling past 6 joints (issue 11): the whole derivation (model, exact and numeric
//! checks, Markdown page) of planar NR arms with symbolic parameters, N = 2..10. The
//! angles of the planar chain are absolute angles (`AngleBasis`), so each joint costs a
//! polynomial factor instead of 5–8×; `joint angles` runs the same derivation over
//! cos q_i, sin q_i for comparison where that stays affordable. `scripts/scaling` prints
//! the table with peak memory.

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::lagrange::DeriveOptions;
use dynbook::page::{Format, render};
use dynbook::robot::Model;
use dynbook::robot_page;

/// A planar NR arm in a vertical plane, as `robots/rrr_planar.toml` (modified DH).
pub fn planar(n: usize) -> Model {
    let mut s =
        format!("name = \"planar {n}R arm\"\ndh = \"modified\"\ngravity = [0, \"-g0\", 0]\n");
    for i in 1..=n {
        s += "[[joints]]\nkind = \"revolute\"\n";
        if i > 1 {
            s += &format!("a = \"l{}\"\n", i - 1);
        }
    }
    for i in 1..=n {
        s += &format!(
            "[[links]]\nmass = \"m{i}\"\ncom = [\"d_c{i}\", 0, 0]\ninertia = {{ xx = \"I_c{i}xx\", yy = \"I_c{i}yy\", zz = \"I_c{i}zz\" }}\n"
        );
    }
    Model::from_toml_str(&s, "planar.toml").unwrap()
}

fn bench_scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for n in [2, 4, 6, 7, 8, 10] {
        let model = planar(n);
        group.bench_function(format!("planar {n}R derive + page"), |b| {
            b.iter(|| {
                let page = robot_page::derive_page(&model, DeriveOptions::default()).unwrap();
                render(&page, Format::Md, true).unwrap()
            })
        });
    }
    for n in [4, 6] {
        let model = planar(n);
        let opts = || DeriveOptions {
            absolute_angles: false,
            ..DeriveOptions::default()
        };
        group.bench_function(format!("planar {n}R derive + page, joint angles"), |b| {
            b.iter(|| {
                let page = robot_page::derive_page(&model, opts()).unwrap();
                render(&page, Format::Md, true).unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_scaling);
criterion_main!(benches);
