//! `dynbook export`: the generated C, Python, Rust and Octave code of every shipped robot
//! is compiled, run at random states (all states in one run per language and robot) and
//! compared with the library's numeric algorithms; a deliberately wrong term is caught
//! both by the export's own check and by this comparison.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use dynbook::dynamics::{self, Data};
use dynbook::export::emit::{Lang, emit};
use dynbook::export::{Export, ExportError, ExportOptions, Quantity, build, export};
use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::robot::{JointKind, Model};
use dynbook::symbolic::Expr;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::cli_derive::ROBOTS;

/// Random states per robot, all evaluated by one run of the generated program.
const STATES: usize = 6;

/// Relative tolerance of the comparison of the compiled code with the library, on the
/// scale of each quantity at the state (as in `dynbook::export::verify`: the largest
/// |entry| of M; of c, g, u together; of q̈). The generated code and the library compute
/// the same exact value in f64 by different orders of operations; their measured
/// difference is below 1e-13 of the scale for every shipped robot (the export's header
/// reports it), so 1e-12 holds with a decade of margin, and a wrong coefficient or
/// term moves the result by orders of magnitude more.
const TOL: f64 = 1e-12;

fn robot_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("robots")
        .join(format!("{name}.toml"))
}

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The verified export of every shipped robot (all quantities), built once.
fn exports() -> &'static BTreeMap<&'static str, Export> {
    static E: OnceLock<BTreeMap<&'static str, Export>> = OnceLock::new();
    E.get_or_init(|| {
        ROBOTS
            .iter()
            .map(|&r| {
                let model = Model::load(robot_path(r)).unwrap();
                let ex = export(&model, &ExportOptions::default())
                    .unwrap_or_else(|e| panic!("{r}: {e}"));
                (r, ex)
            })
            .collect()
    })
}

/// Whether `tool` runs here; without it the test fails unless DYNBOOK_SKIP_EXPORT_TOOLS
/// is set (then the language is skipped, and said so).
fn have(tool: &str, arg: &str) -> bool {
    if Command::new(tool).arg(arg).output().is_ok() {
        return true;
    }
    if std::env::var_os("DYNBOOK_SKIP_EXPORT_TOOLS").is_some() {
        eprintln!("{tool} not found: skipped because DYNBOOK_SKIP_EXPORT_TOOLS is set");
        return false;
    }
    panic!("{tool} not found: run scripts/install-test-deps or set DYNBOOK_SKIP_EXPORT_TOOLS=1");
}

/// Random states of a robot, and the library's values there.
struct Case {
    n: usize,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
    /// Per state, the expected values in the order the drivers print them:
    /// M (row-major), c, g, u, fd; and the scale of each of the five blocks.
    expected: Vec<Vec<f64>>,
    scales: Vec<[f64; 5]>,
}

fn case(name: &str) -> Case {
    let model = Model::load(robot_path(name)).unwrap();
    let num = model.numeric(&BTreeMap::new()).unwrap();
    let n = num.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(0x28);
    let mut data = Data::new(&num);
    let mut c = Case {
        n,
        q: vec![],
        qd: vec![],
        qdd: vec![],
        tau: vec![],
        expected: vec![],
        scales: vec![],
    };
    for _ in 0..STATES {
        let q: Vec<f64> = num
            .joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Revolute => rng.random_range(-3.0..3.0),
                JointKind::Prismatic => rng.random_range(-0.8..0.8),
            })
            .collect();
        let mut r = |k: f64| -> Vec<f64> { (0..n).map(|_| rng.random_range(-k..k)).collect() };
        let (qd, qdd, tau) = (r(2.0), r(3.0), r(20.0));
        let m = dynamics::crba(&num, &mut data, &q).clone();
        let cv: Vec<f64> = dynamics::coriolis_vector(&num, &mut data, &q, &qd)
            .iter()
            .copied()
            .collect();
        let g: Vec<f64> = dynamics::gravity(&num, &mut data, &q)
            .iter()
            .copied()
            .collect();
        let u: Vec<f64> = dynamics::rnea(&num, &mut data, &q, &qd, &qdd)
            .iter()
            .copied()
            .collect();
        let fd: Vec<f64> = dynamics::forward_dynamics(&num, &mut data, &q, &qd, &tau)
            .unwrap()
            .iter()
            .copied()
            .collect();
        let mrow: Vec<f64> = (0..n * n).map(|k| m[(k / n, k % n)]).collect();
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let force = amax(&cv).max(amax(&g)).max(amax(&u));
        c.scales.push([amax(&mrow), force, force, force, amax(&fd)]);
        let mut e = mrow;
        for v in [&cv, &g, &u, &fd] {
            e.extend_from_slice(v);
        }
        c.expected.push(e);
        c.q.push(q);
        c.qd.push(qd);
        c.qdd.push(qdd);
        c.tau.push(tau);
    }
    c
}

/// Compares the numbers a driver printed (per state: M, c, g, u, fd) with the library:
/// the largest scaled difference, or an error naming the first entry beyond [`TOL`].
fn compare(name: &str, lang: &str, c: &Case, printed: &str) -> Result<f64, String> {
    let got: Vec<f64> = printed
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .unwrap_or_else(|_| panic!("{name} {lang}: `{t}` is not a number"))
        })
        .collect();
    let per = c.n * c.n + 4 * c.n;
    if got.len() != per * STATES {
        return Err(format!(
            "{name} {lang}: {} numbers printed, expected {}",
            got.len(),
            per * STATES
        ));
    }
    let mut worst = 0.0f64;
    for s in 0..STATES {
        for k in 0..per {
            let block = if k < c.n * c.n {
                0
            } else {
                1 + (k - c.n * c.n) / c.n
            };
            let want = c.expected[s][k];
            let rel = (got[s * per + k] - want).abs() / c.scales[s][block];
            if rel.is_nan() || rel > TOL {
                return Err(format!(
                    "{name} {lang}: state {s}, {} entry {k}: {} against {want} (relative {rel:.2e})",
                    ["M", "c", "g", "u", "fd"][block],
                    got[s * per + k]
                ));
            }
            worst = worst.max(rel);
        }
    }
    Ok(worst)
}

fn c_array(name: &str, rows: &[Vec<f64>]) -> String {
    let body: Vec<String> = rows
        .iter()
        .map(|r| {
            let v: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            format!("{{{}}}", v.join(", "))
        })
        .collect();
    format!(
        "static const double {name}[{}][{}] = {{{}}};\n",
        rows.len(),
        rows[0].len(),
        body.join(", ")
    )
}

fn write_files(dir: &Path, ex: &Export, lang: Lang) {
    for f in emit(ex, lang) {
        std::fs::write(dir.join(&f.name), f.text).unwrap();
    }
}

fn run_ok(cmd: &mut Command, what: &str) -> String {
    let o = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(o.status.success(), "{what}: {}", stderr(&o));
    String::from_utf8(o.stdout).unwrap()
}

/// Robots whose generated C is compiled at -O0 instead of -O2 (same warnings, same
/// -Werror): gcc -O2 takes about two minutes on the Panda's 1.2 MB of straight-line code
/// (-O0 seven seconds). The benchmark (benches/export.rs) compiles it at -O2.
const SLOW_C: &[&str] = &["panda"];

/// Writes, compiles and runs the C driver of `ex` in `dir`: its output.
fn run_c(dir: &Path, ex: &Export, c: &Case, source: Option<&str>) -> String {
    write_files(dir, ex, Lang::C);
    if let Some(text) = source {
        std::fs::write(dir.join(format!("{}.c", ex.ident)), text).unwrap();
    }
    let id = &ex.ident;
    let n = c.n;
    let mut m = format!("#include <stdio.h>\n#include \"{id}.h\"\n");
    m += &c_array("Q", &c.q);
    m += &c_array("QD", &c.qd);
    m += &c_array("QDD", &c.qdd);
    m += &c_array("TAU", &c.tau);
    let _ = write!(
        m,
        "static void put(const double *v, int k) {{ for (int i = 0; i < k; i++) printf(\"%.17g\\n\", v[i]); }}\n\
         int main(void) {{\n  double M[{nn}], c[{n}], g[{n}], u[{n}], fd[{n}];\n\
         for (int s = 0; s < {STATES}; s++) {{\n\
         {id}_M(Q[s], M); put(M, {nn});\n\
         {id}_c(Q[s], QD[s], c); put(c, {n});\n\
         {id}_g(Q[s], g); put(g, {n});\n\
         {id}_u(Q[s], QD[s], QDD[s], u); put(u, {n});\n\
         {id}_fd(Q[s], QD[s], TAU[s], fd); put(fd, {n});\n  }}\n  return 0;\n}}\n",
        nn = n * n
    );
    std::fs::write(dir.join("main.c"), m).unwrap();
    let exe = dir.join("main");
    let opt = if SLOW_C.contains(&id.as_str()) {
        "-O0"
    } else {
        "-O2"
    };
    run_ok(
        Command::new("gcc")
            .args(["-std=c99", "-Wall", "-Wextra", "-Werror", opt, "-o"])
            .arg(&exe)
            .arg(dir.join("main.c"))
            .arg(dir.join(format!("{id}.c")))
            .arg("-lm"),
        &format!("{id}: gcc"),
    );
    run_ok(&mut Command::new(&exe), &format!("{id}: run"))
}

#[test]
fn generated_c_compiles_warning_free_and_matches_the_library_for_every_robot() {
    if !have("gcc", "--version") {
        return;
    }
    for name in ROBOTS {
        let ex = &exports()[name];
        let dir = tempfile::tempdir().unwrap();
        let c = case(name);
        let out = run_c(dir.path(), ex, &c, None);
        compare(name, "C", &c, &out).unwrap();
    }
}

fn py_array(rows: &[Vec<f64>]) -> String {
    let body: Vec<String> = rows
        .iter()
        .map(|r| {
            let v: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            format!("[{}]", v.join(", "))
        })
        .collect();
    format!("np.array([{}])", body.join(", "))
}

#[test]
fn generated_python_matches_the_library_for_every_robot_on_a_batch() {
    if !have("python3", "--version") {
        return;
    }
    let numpy = Command::new("python3")
        .args(["-c", "import numpy"])
        .output();
    if !numpy.is_ok_and(|o| o.status.success()) {
        if std::env::var_os("DYNBOOK_SKIP_EXPORT_TOOLS").is_some() {
            eprintln!("numpy not found: skipped because DYNBOOK_SKIP_EXPORT_TOOLS is set");
            return;
        }
        panic!("python3 has no numpy: run scripts/install-test-deps");
    }
    for name in ROBOTS {
        let ex = &exports()[name];
        let dir = tempfile::tempdir().unwrap();
        write_files(dir.path(), ex, Lang::Python);
        let c = case(name);
        // The whole batch in one call per function (arrays of shape (STATES, N)), then
        // one state alone (shape (N,)) to check the unbatched path gives the same.
        let script = format!(
            "import sys\nimport numpy as np\nsys.path.insert(0, {dir:?})\nimport {id} as r\n\
             Q = {q}\nQD = {qd}\nQDD = {qdd}\nTAU = {tau}\n\
             out = [r.M(Q).reshape({STATES}, -1), r.c(Q, QD), r.g(Q), r.u(Q, QD, QDD), r.fd(Q, QD, TAU)]\n\
             assert r.M(Q[0]).shape == ({n}, {n}) and np.array_equal(r.M(Q[0]), r.M(Q)[0])\n\
             for s in range({STATES}):\n    for block in out:\n        for x in block[s]:\n            print(repr(float(x)))\n",
            dir = dir.path().display().to_string(),
            id = ex.ident,
            q = py_array(&c.q),
            qd = py_array(&c.qd),
            qdd = py_array(&c.qdd),
            tau = py_array(&c.tau),
            n = c.n
        );
        let out = run_ok(
            Command::new("python3").args(["-c", &script]),
            &format!("{name}: python"),
        );
        compare(name, "Python", &c, &out).unwrap();
    }
}

fn rust_array(rows: &[Vec<f64>]) -> String {
    let body: Vec<String> = rows
        .iter()
        .map(|r| {
            let v: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            format!("[{}]", v.join(", "))
        })
        .collect();
    format!("[{}]", body.join(", "))
}

/// Robots whose generated Rust is compiled by the test. The Panda's and the PUMA's
/// straight-line functions take rustc tens of seconds at -O on two cores, so they are
/// left to the C, Python and Octave comparisons (the emitters share the DAG printer).
const RUST_ROBOTS: &[&str] = &[
    "pendulum",
    "pr",
    "rr_planar",
    "rrr_planar",
    "rp_planar",
    "anthropomorphic",
    "scara",
    "cylindrical",
];

#[test]
fn generated_rust_compiles_and_matches_the_library() {
    if !have("rustc", "--version") {
        return;
    }
    // All robots in one crate: one rustc run.
    let dir = tempfile::tempdir().unwrap();
    let mut main = String::from("#![deny(warnings)]\n");
    let mut body = String::new();
    let mut cases = Vec::new();
    for name in RUST_ROBOTS {
        let ex = &exports()[name];
        write_files(dir.path(), ex, Lang::Rust);
        let c = case(name);
        let id = &ex.ident;
        let _ = writeln!(main, "mod {id};");
        let _ = writeln!(
            body,
            "  assert_eq!({id}::N, {n});\n  assert!({id}::PARAMS.is_empty());",
            n = c.n
        );
        let _ = write!(
            body,
            "  {{\n    let q: [[f64; {n}]; {STATES}] = {q};\n    let qd: [[f64; {n}]; {STATES}] = {qd};\n    \
             let qdd: [[f64; {n}]; {STATES}] = {qdd};\n    let tau: [[f64; {n}]; {STATES}] = {tau};\n    \
             for s in 0..{STATES} {{\n      for r in {id}::m(&q[s]) {{ for x in r {{ println!(\"{{x:e}}\"); }} }}\n      \
             for x in {id}::c(&q[s], &qd[s]) {{ println!(\"{{x:e}}\"); }}\n      \
             for x in {id}::g(&q[s]) {{ println!(\"{{x:e}}\"); }}\n      \
             for x in {id}::u(&q[s], &qd[s], &qdd[s]) {{ println!(\"{{x:e}}\"); }}\n      \
             for x in {id}::fd(&q[s], &qd[s], &tau[s]) {{ println!(\"{{x:e}}\"); }}\n    }}\n    println!(\"END\");\n  }}\n",
            n = c.n,
            q = rust_array(&c.q),
            qd = rust_array(&c.qd),
            qdd = rust_array(&c.qdd),
            tau = rust_array(&c.tau),
        );
        cases.push((name, c));
    }
    let _ = write!(main, "fn main() {{\n{body}}}\n");
    std::fs::write(dir.path().join("main.rs"), main).unwrap();
    let exe = dir.path().join("main");
    run_ok(
        Command::new("rustc")
            .args(["--edition", "2021", "-C", "opt-level=1", "-o"])
            .arg(&exe)
            .arg(dir.path().join("main.rs")),
        "rustc",
    );
    let out = run_ok(&mut Command::new(&exe), "run");
    let parts: Vec<&str> = out.split("END").collect();
    assert_eq!(parts.len(), cases.len() + 1);
    for ((name, c), part) in cases.iter().zip(parts) {
        compare(name, "Rust", c, part).unwrap();
    }
}

fn m_array(rows: &[Vec<f64>]) -> String {
    let body: Vec<String> = rows
        .iter()
        .map(|r| {
            let v: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            v.join(", ")
        })
        .collect();
    format!("[{}]", body.join("; "))
}

#[test]
fn generated_octave_matches_the_library_for_every_robot() {
    if !have("octave-cli", "--version") {
        return;
    }
    // One Octave process for all robots (its start-up is the slow part).
    let dir = tempfile::tempdir().unwrap();
    let mut script = String::new();
    let mut cases = Vec::new();
    for name in ROBOTS {
        let ex = &exports()[name];
        write_files(dir.path(), ex, Lang::Matlab);
        let c = case(name);
        let id = &ex.ident;
        let _ = write!(
            script,
            "Q = {q}; QD = {qd}; QDD = {qdd}; TAU = {tau};\n\
             for s = 1:{STATES}\n  M = {id}_M(Q(s,:)); Mt = M.'; printf('%.17g\\n', Mt(:));\n  \
             printf('%.17g\\n', {id}_c(Q(s,:), QD(s,:)));\n  printf('%.17g\\n', {id}_g(Q(s,:)));\n  \
             printf('%.17g\\n', {id}_u(Q(s,:), QD(s,:), QDD(s,:)));\n  \
             printf('%.17g\\n', {id}_fd(Q(s,:), QD(s,:), TAU(s,:)));\nend\nprintf('END\\n');\n",
            q = m_array(&c.q),
            qd = m_array(&c.qd),
            qdd = m_array(&c.qdd),
            tau = m_array(&c.tau),
        );
        cases.push((name, c));
    }
    std::fs::write(dir.path().join("driver.m"), script).unwrap();
    let out = run_ok(
        Command::new("octave-cli")
            .args(["--no-gui", "--quiet", "--no-init-file"])
            .arg(dir.path().join("driver.m"))
            .current_dir(dir.path()),
        "octave-cli",
    );
    let parts: Vec<&str> = out.split("END").collect();
    assert_eq!(parts.len(), cases.len() + 1);
    for ((name, c), part) in cases.iter().zip(parts) {
        compare(name, "Octave", c, part).unwrap();
    }
}

/// The model of `name` derived with the [values] substituted, for tampering.
fn derived(name: &str) -> (Model, dynbook::lagrange::Derived) {
    let model = Model::load(robot_path(name)).unwrap();
    let d = derive(
        &model,
        DeriveOptions {
            numeric: true,
            points: 1,
            ..DeriveOptions::default()
        },
    )
    .unwrap();
    (model, d)
}

#[test]
fn the_export_check_catches_one_wrong_term_in_each_quantity() {
    let (model, d) = derived("rr_planar");
    let num = model.numeric(&BTreeMap::new()).unwrap();
    let opts = ExportOptions::default();
    // The untouched model passes.
    let ex = build(&model, &d.data, &opts).unwrap();
    dynbook::export::verify(&ex, &num, 10, 1).unwrap();
    // A term of 1e-6 of the scale (kg m² for M, N m for c and g) is far above the
    // tolerance, far below what a reader would notice in the numbers.
    let small = Expr::ratio(1, 1_000_000);
    type Tamper<'a> = Box<dyn Fn(&mut dynbook::lagrange::SymbolicData) + 'a>;
    let wrong: [(Quantity, Tamper); 3] = [
        (
            Quantity::M,
            Box::new(|s| s.m[(1, 0)] += &small * Expr::cos_q(2)),
        ),
        (
            Quantity::C,
            Box::new(|s| s.c[0] += &small * Expr::qd(1) * Expr::qd(2)),
        ),
        (Quantity::G, Box::new(|s| s.g[1] += &small * Expr::sin_q(1))),
    ];
    for (q, tamper) in wrong {
        let mut data = d.data.clone();
        tamper(&mut data);
        let ex = build(&model, &data, &opts).unwrap();
        match dynbook::export::verify(&ex, &num, 10, 1) {
            Err(ExportError::Mismatch { quantity, .. }) => {
                // M enters u and fd too; the first function checked that fails is M's.
                assert_eq!(quantity, q, "{q}");
            }
            other => panic!("{q}: the wrong term was not caught: {other:?}"),
        }
    }
}

#[test]
fn the_comparison_catches_generated_c_with_one_wrong_term() {
    if !have("gcc", "--version") {
        return;
    }
    let ex = &exports()["rr_planar"];
    let c = case("rr_planar");
    let dir = tempfile::tempdir().unwrap();
    let source = emit(ex, Lang::C)
        .into_iter()
        .find(|f| f.name.ends_with(".c"))
        .unwrap()
        .text;
    // One operation changed: the first product of the code becomes a sum.
    let line = source
        .lines()
        .find(|l| l.starts_with("  const double") && l.contains(" * "))
        .expect("a product");
    let wrong = source.replacen(line, &line.replacen(" * ", " + ", 1), 1);
    assert_ne!(wrong, source);
    let out = run_c(dir.path(), ex, &c, Some(&wrong));
    let err = compare("rr_planar", "C", &c, &out).expect_err("the wrong term is caught");
    assert!(err.contains("relative"), "{err}");
    // And the right source passes in the same harness.
    let out = run_c(dir.path(), ex, &c, Some(&source));
    compare("rr_planar", "C", &c, &out).unwrap();
}

#[test]
fn every_function_computes_each_value_once_and_each_angle_has_one_cosine() {
    for name in ROBOTS {
        let ex = &exports()[name];
        let source = emit(ex, Lang::C)
            .into_iter()
            .find(|f| f.name.ends_with(".c"))
            .unwrap()
            .text;
        for function in source.split("\nvoid ").skip(1) {
            let mut seen = std::collections::BTreeSet::new();
            for line in function.lines() {
                let Some(rhs) = line.trim().strip_prefix("const double ") else {
                    continue;
                };
                let (_, expr) = rhs.split_once(" = ").unwrap();
                assert!(
                    seen.insert(expr.to_owned()),
                    "{name}: `{expr}` computed twice in {}",
                    function.lines().next().unwrap()
                );
            }
        }
        // One cosine and one sine per angle node at most, over all functions.
        let cos = ex
            .dag
            .nodes()
            .iter()
            .filter(|n| matches!(n, dynbook::export::dag::Node::Cos(_)))
            .count();
        assert!(cos <= ex.n, "{name}: {cos} cosines for {} joints", ex.n);
        // Sharing across functions: all of them together need fewer operations than
        // the sum of each alone (u and fd reuse M, c and g).
        let each: usize = ex.functions.iter().map(|f| f.ops.total()).sum();
        assert!(ex.total_ops.total() < each, "{name}");
    }
}

#[test]
fn export_output_is_deterministic_and_names_robot_version_and_check() {
    let path = robot_path("rr_planar").display().to_string();
    let a = dynbook(&["export", &path, "--lang", "python"]);
    let b = dynbook(&["export", &path, "--lang", "python"]);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout);
    let text = String::from_utf8(a.stdout).unwrap();
    assert!(text.contains("planar RR arm (rr_planar.toml)"), "{text}");
    assert!(text.contains(&format!("dynbook {}", env!("CARGO_PKG_VERSION"))));
    assert!(text.contains("random states (seed 1)"), "{text}");
    assert!(text.contains("largest relative difference"));
}

#[test]
fn export_with_params_takes_them_as_an_argument_and_still_matches() {
    if !have("gcc", "--version") {
        return;
    }
    let model = Model::load(robot_path("rr_planar")).unwrap();
    let ex = export(
        &model,
        &ExportOptions {
            params: true,
            ..ExportOptions::default()
        },
    )
    .unwrap();
    assert!(!ex.params.is_empty());
    let files = emit(&ex, Lang::C);
    let header = &files[0].text;
    for (k, p) in ex.params.iter().enumerate() {
        assert!(header.contains(&format!("p[{k}] = {p} (")), "{header}");
    }
    // Compile with the parameters passed at run time: equal to the built-in numbers.
    let dir = tempfile::tempdir().unwrap();
    for f in &files {
        std::fs::write(dir.path().join(&f.name), &f.text).unwrap();
    }
    let c = case("rr_planar");
    let id = &ex.ident;
    let p: Vec<String> = ex.param_values.iter().map(|x| format!("{x:?}")).collect();
    let mut m = format!("#include <stdio.h>\n#include \"{id}.h\"\n");
    m += &c_array("Q", &c.q);
    m += &format!("static const double P[] = {{{}}};\n", p.join(", "));
    let _ = writeln!(
        m,
        "int main(void) {{ double M[4]; for (int s = 0; s < {STATES}; s++) {{ {id}_M(Q[s], P, M); \
         for (int i = 0; i < 4; i++) printf(\"%.17g\\n\", M[i]); }} return 0; }}"
    );
    std::fs::write(dir.path().join("main.c"), m).unwrap();
    let exe = dir.path().join("main");
    run_ok(
        Command::new("gcc")
            .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-o"])
            .arg(&exe)
            .arg(dir.path().join("main.c"))
            .arg(dir.path().join(format!("{id}.c")))
            .arg("-lm"),
        "gcc",
    );
    let out = run_ok(&mut Command::new(&exe), "run");
    let got: Vec<f64> = out.split_whitespace().map(|t| t.parse().unwrap()).collect();
    for s in 0..STATES {
        for k in 0..4 {
            let want = c.expected[s][k];
            assert!(
                (got[4 * s + k] - want).abs() <= TOL * c.scales[s][0],
                "state {s} entry {k}: {} against {want}",
                got[4 * s + k]
            );
        }
    }
}

#[test]
fn export_writes_c_pairs_and_directories_and_rejects_bad_requests_in_one_line() {
    let path = robot_path("rr_planar").display().to_string();
    let dir = tempfile::tempdir().unwrap();
    // --out FILE.c: the source and the header next to it, the include renamed.
    let file = dir.path().join("arm.c");
    let o = dynbook(&[
        "export",
        &path,
        "--lang",
        "c",
        "--what",
        "M,g",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let source = std::fs::read_to_string(&file).unwrap();
    assert!(source.contains("#include \"arm.h\""));
    assert!(source.contains("void rr_planar_M(") && !source.contains("rr_planar_c("));
    assert!(dir.path().join("arm.h").exists());
    // --out DIR/: every MATLAB function file.
    let mdir = dir.path().join("m");
    std::fs::create_dir(&mdir).unwrap();
    let o = dynbook(&[
        "export",
        &path,
        "--lang",
        "matlab",
        "--out",
        mdir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for q in ["M", "c", "g", "u", "fd"] {
        assert!(mdir.join(format!("rr_planar_{q}.m")).exists(), "{q}");
    }
    // Bad requests: one line, exit 2, nothing written.
    let target = dir.path().join("never.m");
    for args in [
        vec!["--lang", "c", "--what", "M,X"],
        vec!["--lang", "matlab", "--out", target.to_str().unwrap()],
        vec!["--lang", "c", "--out", target.to_str().unwrap()],
        vec!["--lang", "cobol"],
        vec!["--lang", "c", "--name", "Bad Name"],
    ] {
        let mut a = vec!["export", path.as_str()];
        a.extend(args.iter().copied());
        let o = dynbook(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
        assert!(e.starts_with("dynbook: error:"), "{e}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    assert!(!target.exists());
    let help = dynbook(&["export", "--help"]);
    let help = String::from_utf8(help.stdout).unwrap();
    for word in [
        "Cholesky",
        "verified before it is written",
        "--params",
        "Horner",
    ] {
        assert!(help.contains(word), "{word}");
    }
}

/// The simulation loop of book/src/running-the-model.md, run on the exported module.
#[test]
fn the_books_python_simulation_loop_runs_and_agrees_with_the_library() {
    if !have("python3", "--version") {
        return;
    }
    let chapter = include_str!("../../book/src/running-the-model.md");
    let listing = chapter
        .split("```python\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap())
        .find(|b| b.contains("import rr_planar as arm"))
        .expect("the chapter has the loop");
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path(), &exports()["rr_planar"], Lang::Python);
    std::fs::write(dir.path().join("sim.py"), listing).unwrap();
    let out = run_ok(
        Command::new("python3")
            .arg("sim.py")
            .current_dir(dir.path()),
        "the chapter's loop",
    );
    let read = |label: &str| -> Vec<f64> {
        let line = out
            .lines()
            .find_map(|l| l.strip_prefix(label))
            .unwrap_or_else(|| panic!("no `{label}` in {out}"));
        line.trim()
            .trim_start_matches('[')
            .trim_end_matches(']')
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect()
    };
    let (q_py, qd_py) = (read("q(2 s) ="), read("qd(2 s) ="));
    // The same RK4 loop on the library's forward dynamics (CRBA + Newton–Euler +
    // Cholesky), an independent evaluation of q̈.
    let model = Model::load(robot_path("rr_planar")).unwrap();
    let num = model.numeric(&BTreeMap::new()).unwrap();
    let mut data = Data::new(&num);
    let mut fd = |q: &[f64], qd: &[f64]| -> Vec<f64> {
        dynamics::forward_dynamics(&num, &mut data, q, qd, &[0.0, 0.0])
            .unwrap()
            .iter()
            .copied()
            .collect()
    };
    let axpy = |x: &[f64], a: f64, y: &[f64]| -> Vec<f64> {
        x.iter().zip(y).map(|(x, y)| x + a * y).collect()
    };
    let (mut q, mut qd) = (vec![0.3, -0.2], vec![0.0, 0.0]);
    let h = 1e-3;
    for _ in 0..2000 {
        let (k1q, k1v) = (qd.clone(), fd(&q, &qd));
        let (k2q, k2v) = (
            axpy(&qd, h / 2.0, &k1v),
            fd(&axpy(&q, h / 2.0, &k1q), &axpy(&qd, h / 2.0, &k1v)),
        );
        let (k3q, k3v) = (
            axpy(&qd, h / 2.0, &k2v),
            fd(&axpy(&q, h / 2.0, &k2q), &axpy(&qd, h / 2.0, &k2v)),
        );
        let (k4q, k4v) = (
            axpy(&qd, h, &k3v),
            fd(&axpy(&q, h, &k3q), &axpy(&qd, h, &k3v)),
        );
        for i in 0..2 {
            q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            qd[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
    }
    // 8000 evaluations of q̈ that differ by rounding (~1e-14 of its scale each), carried
    // through two seconds of a swinging double pendulum, which amplifies differences by
    // at most a few orders of magnitude: 1e-8 of the joint ranges holds with margin.
    for i in 0..2 {
        assert!(
            (q[i] - q_py[i]).abs() <= 1e-8,
            "q{i}: {} against {}",
            q_py[i],
            q[i]
        );
        assert!(
            (qd[i] - qd_py[i]).abs() <= 1e-8 * qd.iter().fold(1.0f64, |a, x| a.max(x.abs())),
            "qd{i}: {} against {}",
            qd_py[i],
            qd[i]
        );
    }
}
