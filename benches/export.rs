//! Criterion benchmarks of the exported model (issue 28), on the PUMA 560 and the Panda:
//! the generated C for M(q), c + g (`--what cg`) and forward dynamics, each against
//! dynbook's own recursive algorithms (CRBA, RNEA at q̈ = 0, CRBA + Cholesky), and the
//! throughput of `dynbook eval --states`.
//!
//! The generated C is compiled at bench time with `gcc -std=c99 -O2` together with a
//! small harness that calls one function `iters` times over 64 stored random states and
//! reports the elapsed time of the loop alone (criterion's `iter_custom`), so process
//! start-up is not measured. Run with
//! `cargo bench --bench export -- --warm-up-time 1 --measurement-time 3`.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dynbook::dynamics::*;
use dynbook::export::emit::{Lang, emit};
use dynbook::export::{ExportOptions, Quantity, export};
use dynbook::robot::Model;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const POOL: usize = 64;

/// Random states (q, q̇, u) of `n` joints.
fn states(n: usize, seed: u64) -> Vec<[Vec<f64>; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..POOL)
        .map(|_| {
            let mut r = |k: f64| (0..n).map(|_| rng.random_range(-k..k)).collect::<Vec<_>>();
            [r(3.0), r(2.0), r(10.0)]
        })
        .collect()
}

fn c_rows(rows: &[Vec<f64>]) -> String {
    rows.iter()
        .map(|r| {
            let v: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            format!("{{{}}}", v.join(", "))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Compiles the generated C of `name` with the timing harness; returns the program.
fn harness(dir: &Path, name: &str, n: usize) -> PathBuf {
    let model = Model::load(format!("robots/{name}.toml")).unwrap();
    let ex = export(
        &model,
        &ExportOptions {
            what: vec![Quantity::M, Quantity::Cg, Quantity::Fd],
            ..ExportOptions::default()
        },
    )
    .unwrap();
    for f in &ex.functions {
        eprintln!(
            "{name}: generated {}: {} operations after CSE ({} add, {} mul, {} div/sqrt, {} cos/sin)",
            f.quantity.name(),
            f.ops.total(),
            f.ops.add,
            f.ops.mul,
            f.ops.div_sqrt,
            f.ops.trig
        );
    }
    for f in emit(&ex, Lang::C) {
        std::fs::write(dir.join(&f.name), f.text).unwrap();
    }
    let id = &ex.ident;
    let st = states(n, 5);
    let pick = |k: usize| -> Vec<Vec<f64>> { st.iter().map(|s| s[k].clone()).collect() };
    let main = format!(
        "#define _POSIX_C_SOURCE 199309L\n#include <stdio.h>\n#include <stdlib.h>\n#include <time.h>\n#include \"{id}.h\"\n\
         static const double Q[{POOL}][{n}] = {{{q}}};\nstatic const double QD[{POOL}][{n}] = {{{qd}}};\n\
         static const double TAU[{POOL}][{n}] = {{{tau}}};\n\
         int main(int argc, char **argv) {{\n  if (argc < 3) return 2;\n  long iters = atol(argv[2]);\n  \
         double out[{nn}]; double sink = 0; struct timespec a, b;\n  clock_gettime(CLOCK_MONOTONIC, &a);\n  \
         switch (argv[1][0]) {{\n  \
         case 'M': for (long i = 0; i < iters; i++) {{ {id}_M(Q[i % {POOL}], out); sink += out[1]; }} break;\n  \
         case 'c': for (long i = 0; i < iters; i++) {{ {id}_cg(Q[i % {POOL}], QD[i % {POOL}], out); sink += out[1]; }} break;\n  \
         default: for (long i = 0; i < iters; i++) {{ {id}_fd(Q[i % {POOL}], QD[i % {POOL}], TAU[i % {POOL}], out); sink += out[1]; }} break;\n  }}\n  \
         clock_gettime(CLOCK_MONOTONIC, &b);\n  \
         printf(\"%lld %g\\n\", (long long)(b.tv_sec - a.tv_sec) * 1000000000LL + (b.tv_nsec - a.tv_nsec), sink);\n  return 0;\n}}\n",
        q = c_rows(&pick(0)),
        qd = c_rows(&pick(1)),
        tau = c_rows(&pick(2)),
        nn = n * n
    );
    std::fs::write(dir.join("bench.c"), main).unwrap();
    let exe = dir.join(format!("bench_{name}"));
    let o = Command::new("gcc")
        .args(["-std=c99", "-O2", "-o"])
        .arg(&exe)
        .arg(dir.join("bench.c"))
        .arg(dir.join(format!("{id}.c")))
        .arg("-lm")
        .output()
        .expect("gcc runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    exe
}

/// Runs the harness: the time of `iters` calls.
fn time_c(exe: &Path, what: &str, iters: u64) -> Duration {
    let o = Command::new(exe)
        .args([what, &iters.to_string()])
        .output()
        .unwrap();
    let s = String::from_utf8(o.stdout).unwrap();
    let ns: u64 = s.split_whitespace().next().unwrap().parse().unwrap();
    Duration::from_nanos(ns)
}

fn bench(c: &mut Criterion) {
    let have_gcc = Command::new("gcc").arg("--version").output().is_ok();
    let dir = tempfile::tempdir().unwrap();
    for name in ["puma560", "panda"] {
        let model = Model::load(format!("robots/{name}.toml"))
            .unwrap()
            .numeric(&BTreeMap::new())
            .unwrap();
        let n = model.dof();
        let mut data = Data::new(&model);
        let st = states(n, 5);
        let zero = vec![0.0; n];
        let mut k = 0;
        let mut next = || {
            k = (k + 1) % POOL;
            &st[k]
        };
        c.bench_function(&format!("{name}/dynbook_crba_M"), |b| {
            b.iter(|| crba(&model, &mut data, black_box(&next()[0]))[(0, 1)])
        });
        c.bench_function(&format!("{name}/dynbook_rnea_c_plus_g"), |b| {
            b.iter(|| {
                let s = next();
                rnea(&model, &mut data, black_box(&s[0]), &s[1], &zero)[1]
            })
        });
        c.bench_function(&format!("{name}/dynbook_forward_dynamics"), |b| {
            b.iter(|| {
                let s = next();
                forward_dynamics(&model, &mut data, black_box(&s[0]), &s[1], &s[2]).unwrap()[1]
            })
        });
        if !have_gcc {
            eprintln!("gcc not found: the generated C is not benchmarked");
            continue;
        }
        let exe = harness(dir.path(), name, n);
        for (what, label) in [("M", "M"), ("cg", "c_plus_g"), ("fd", "forward_dynamics")] {
            c.bench_function(&format!("{name}/generated_c_{label}"), |b| {
                b.iter_custom(|iters| time_c(&exe, what, iters))
            });
        }
    }

    // eval --states: one process for ROWS Panda states (M, c, g, u per row, CSV out).
    const ROWS: usize = 20_000;
    let csv = dir.path().join("panda_states.csv");
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut text = String::new();
    for _ in 0..ROWS {
        let v: Vec<String> = (0..21)
            .map(|_| format!("{:?}", rng.random_range(-2.0..2.0)))
            .collect();
        text.push_str(&v.join(","));
        text.push('\n');
    }
    std::fs::File::create(&csv)
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    let mut g = c.benchmark_group("eval_states");
    g.throughput(Throughput::Elements(ROWS as u64));
    g.sample_size(10);
    g.bench_function("panda_20000_states_csv", |b| {
        b.iter(|| {
            let st = Command::new(env!("CARGO_BIN_EXE_dynbook"))
                .args(["eval", "robots/panda.toml", "--states"])
                .arg(&csv)
                .stdout(Stdio::null())
                .status()
                .unwrap();
            assert!(st.success());
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
