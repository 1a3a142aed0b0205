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
use dynbook::export::{
    Arg, Export, ExportError, ExportOptions, Quantity, build, build_with, export,
};
use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::regressor::regressor;
use dynbook::robot::{JointKind, Model};
use dynbook::symbolic::Budget;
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
                let opts = ExportOptions {
                    what: Quantity::ALL.to_vec(),
                    ..ExportOptions::default()
                };
                let ex = export(&model, &opts).unwrap_or_else(|e| panic!("{r}: {e}"));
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
    /// Per state, the library's values of every quantity (row-major; C_k as
    /// [k][i][j]; for Y the torques u that Y a must give; for a its exact values).
    expected: Vec<BTreeMap<Quantity, Vec<f64>>>,
}

fn case(name: &str) -> Case {
    let model = Model::load(robot_path(name)).unwrap();
    let num = model.numeric(&BTreeMap::new()).unwrap();
    let n = num.dof();
    let ex = &exports()[name];
    let mut rng = ChaCha8Rng::seed_from_u64(0x28);
    let mut data = Data::new(&num);
    let mut c = Case {
        n,
        q: vec![],
        qd: vec![],
        qdd: vec![],
        tau: vec![],
        expected: vec![],
    };
    let flat = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> {
        (0..m.nrows() * m.ncols())
            .map(|k| m[(k / m.ncols(), k % m.ncols())])
            .collect()
    };
    let vec = |v: &nalgebra::DVector<f64>| -> Vec<f64> { v.iter().copied().collect() };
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
        let mut e = BTreeMap::new();
        e.insert(Quantity::M, flat(dynamics::crba(&num, &mut data, &q)));
        let cv = vec(dynamics::coriolis_vector(&num, &mut data, &q, &qd));
        let g = vec(dynamics::gravity(&num, &mut data, &q));
        e.insert(
            Quantity::Cg,
            cv.iter().zip(&g).map(|(a, b)| a + b).collect(),
        );
        e.insert(Quantity::C, cv);
        e.insert(Quantity::G, g);
        let u = vec(dynamics::rnea(&num, &mut data, &q, &qd, &qdd));
        e.insert(Quantity::U, u.clone());
        e.insert(Quantity::Y, u);
        e.insert(
            Quantity::Fd,
            vec(&dynamics::forward_dynamics(&num, &mut data, &q, &qd, &tau)
                .unwrap()
                .clone()),
        );
        let ck: Vec<f64> = dynamics::christoffel(&num, &mut data, &q)
            .iter()
            .flat_map(flat)
            .collect();
        e.insert(Quantity::Christoffel, ck);
        e.insert(
            Quantity::S,
            flat(dynamics::factorization_matrix(&num, &mut data, &q, &qd)),
        );
        e.insert(Quantity::A, ex.coefficient_values.clone());
        c.expected.push(e);
        c.q.push(q);
        c.qd.push(qd);
        c.qdd.push(qdd);
        c.tau.push(tau);
    }
    c
}

/// The printed length of each function of `ex`.
fn out_len(ex: &Export, q: Quantity) -> usize {
    dynbook::export::dims(ex, q).iter().product()
}

/// Compares the numbers a driver printed (per state, every function of `ex` in order)
/// with the library, each quantity on its scale at the state (see [`TOL`]): M, c, g,
/// cg, u, fd, C_k and S entry by entry; Y through Y a = u with the printed a; a
/// against the exact coefficients. Also, from the printed values alone, the identities
/// c_k = q̇ᵀ C_k q̇ and c = S q̇ (a second computation of c from the generated code).
/// Returns the largest scaled difference, or an error naming the first entry beyond.
fn compare(name: &str, lang: &str, ex: &Export, c: &Case, printed: &str) -> Result<f64, String> {
    let got: Vec<f64> = printed
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .unwrap_or_else(|_| panic!("{name} {lang}: `{t}` is not a number"))
        })
        .collect();
    let per: usize = ex.functions.iter().map(|f| out_len(ex, f.quantity)).sum();
    if got.len() != per * STATES {
        return Err(format!(
            "{name} {lang}: {} numbers printed, expected {}",
            got.len(),
            per * STATES
        ));
    }
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut worst = 0.0f64;
    let n = c.n;
    for s in 0..STATES {
        let mut blocks: BTreeMap<Quantity, &[f64]> = BTreeMap::new();
        let mut at = s * per;
        for f in &ex.functions {
            let len = out_len(ex, f.quantity);
            blocks.insert(f.quantity, &got[at..at + len]);
            at += len;
        }
        let e = &c.expected[s];
        let force = amax(&e[&Quantity::C])
            .max(amax(&e[&Quantity::G]))
            .max(amax(&e[&Quantity::U]));
        let mut check = |what: &str, got: &[f64], want: &[f64], scale: f64| -> Result<(), String> {
            for (k, (g, w)) in got.iter().zip(want).enumerate() {
                // A quantity that is zero at every entry (C_k of one joint) is exact.
                let rel = if scale == 0.0 {
                    if g == w { 0.0 } else { f64::INFINITY }
                } else {
                    (g - w).abs() / scale
                };
                if rel.is_nan() || rel > TOL {
                    return Err(format!(
                        "{name} {lang}: state {s}, {what} entry {k}: {g} against {w} (relative {rel:.2e})"
                    ));
                }
                worst = worst.max(rel);
            }
            Ok(())
        };
        for f in &ex.functions {
            let q = f.quantity;
            let mine = blocks[&q];
            let want = &e[&q];
            match q {
                Quantity::Y => {
                    let a = blocks[&Quantity::A];
                    let p = a.len();
                    let ya: Vec<f64> = (0..n)
                        .map(|k| (0..p).map(|j| mine[k * p + j] * a[j]).sum())
                        .collect();
                    check("Y a", &ya, want, force)?;
                }
                Quantity::A => {
                    for (k, (g, w)) in mine.iter().zip(want).enumerate() {
                        check(&format!("a{}", k + 1), &[*g], &[*w], w.abs().max(1e-300))?;
                    }
                }
                Quantity::M | Quantity::Fd | Quantity::Christoffel | Quantity::S => {
                    check(q.name(), mine, want, amax(want))?
                }
                Quantity::C | Quantity::G | Quantity::Cg | Quantity::U => {
                    check(q.name(), mine, want, force)?
                }
            }
        }
        // The identities among the printed values: c = S q̇ and c_k = q̇ᵀ C_k q̇.
        let qd = &c.qd[s];
        if let Some(sm) = blocks.get(&Quantity::S) {
            let sq: Vec<f64> = (0..n)
                .map(|k| (0..n).map(|j| sm[k * n + j] * qd[j]).sum())
                .collect();
            check("S qd", &sq, &e[&Quantity::C], force)?;
        }
        if let Some(ck) = blocks.get(&Quantity::Christoffel) {
            let quad: Vec<f64> = (0..n)
                .map(|k| {
                    (0..n * n)
                        .map(|ij| ck[k * n * n + ij] * qd[ij / n] * qd[ij % n])
                        .sum()
                })
                .collect();
            check("qd^T C_k qd", &quad, &e[&Quantity::C], force)?;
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

/// The argument list of a call of `f` at state `s` in a driver: `q`, `qd`, ... become
/// `pick(name)` (`Q[s]`, `&q[s]`, `Q(s,:)`).
fn call_args(f: &dynbook::export::Function, pick: impl Fn(&str) -> String) -> String {
    let names: Vec<String> = f
        .quantity
        .args()
        .iter()
        .map(|a| {
            pick(match a {
                Arg::Q => "q",
                Arg::Qd => "qd",
                Arg::Qdd => "qdd",
                Arg::Tau => "tau",
                Arg::P => "p",
            })
        })
        .collect();
    names.join(", ")
}

/// Robots whose generated C is compiled at -O0 instead of -O2 (same warnings, same
/// -Werror): see `c_opt_level`.
const SLOW_C: &[&str] = &["panda"];

/// Writes, compiles and runs the C driver of `ex` in `dir`: its output.
fn run_c(dir: &Path, ex: &Export, c: &Case, source: Option<&str>) -> String {
    write_files(dir, ex, Lang::C);
    if let Some(text) = source {
        std::fs::write(dir.join(format!("{}.c", ex.ident)), text).unwrap();
    }
    let id = &ex.ident;
    let mut m = format!("#include <stdio.h>\n#include \"{id}.h\"\n");
    m += &c_array("Q", &c.q);
    m += &c_array("QD", &c.qd);
    m += &c_array("QDD", &c.qdd);
    m += &c_array("TAU", &c.tau);
    let biggest = ex
        .functions
        .iter()
        .map(|f| out_len(ex, f.quantity))
        .max()
        .unwrap();
    let mut calls = String::new();
    for f in &ex.functions {
        let mut a = call_args(f, |x| format!("{}[s]", x.to_uppercase()));
        if !a.is_empty() {
            a.push_str(", ");
        }
        let _ = writeln!(
            calls,
            "    {id}_{}({a}out); put(out, {});",
            f.quantity.name(),
            out_len(ex, f.quantity)
        );
    }
    let _ = write!(
        m,
        "static void put(const double *v, int k) {{ for (int i = 0; i < k; i++) printf(\"%.17g\\n\", v[i]); }}\n\
         int main(void) {{\n  static double out[{biggest}];\n  for (int s = 0; s < {STATES}; s++) {{\n{calls}  }}\n  return 0;\n}}\n",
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
        compare(name, "C", ex, &c, &out).unwrap();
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
        // The whole batch in one call per function (arrays of shape (STATES, N); a()
        // has no argument and is broadcast), then one state alone (shape (N,)) to check
        // the unbatched path gives the same.
        let calls: Vec<String> = ex
            .functions
            .iter()
            .map(|f| {
                let shape: Vec<String> = dynbook::export::dims(ex, f.quantity)
                    .iter()
                    .map(|d| format!("{d}, "))
                    .collect();
                format!(
                    "np.broadcast_to(r.{}({}), ({STATES}, {})).reshape({STATES}, -1)",
                    f.quantity.name(),
                    call_args(f, |x| x.to_uppercase()),
                    shape.concat()
                )
            })
            .collect();
        let script = format!(
            "import sys\nimport numpy as np\nsys.path.insert(0, {dir:?})\nimport {id} as r\n\
             Q = {q}\nQD = {qd}\nQDD = {qdd}\nTAU = {tau}\n\
             out = [{calls}]\n\
             assert r.M(Q[0]).shape == ({n}, {n}) and np.array_equal(r.M(Q[0]), r.M(Q)[0])\n\
             for s in range({STATES}):\n    for block in out:\n        for x in block[s]:\n            print(repr(float(x)))\n",
            dir = dir.path().display().to_string(),
            id = ex.ident,
            q = py_array(&c.q),
            qd = py_array(&c.qd),
            qdd = py_array(&c.qdd),
            tau = py_array(&c.tau),
            n = c.n,
            calls = calls.join(", ")
        );
        let out = run_ok(
            Command::new("python3").args(["-c", &script]),
            &format!("{name}: python"),
        );
        compare(name, "Python", ex, &c, &out).unwrap();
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

/// Robots whose generated Rust is compiled by the test (see `RUST_OPT`).
const RUST_ROBOTS: &[&str] = ROBOTS;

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
            "  assert_eq!({id}::N, {n});\n  assert!({id}::PARAMS.is_empty());\n  assert_eq!({id}::P, {p});",
            n = c.n,
            p = ex.coefficients
        );
        let mut calls = String::new();
        for f in &ex.functions {
            let depth = dynbook::export::dims(ex, f.quantity).len();
            let _ = writeln!(
                calls,
                "      for x in {id}::{}({}){} {{ println!(\"{{x:e}}\"); }}",
                f.quantity.rust_name(),
                call_args(f, |x| format!("&{x}[s]")),
                match depth {
                    1 => "",
                    2 => ".iter().flatten()",
                    _ => ".iter().flatten().flatten()",
                }
            );
        }
        let _ = write!(
            body,
            "  {{\n    let q: [[f64; {n}]; {STATES}] = {q};\n    let qd: [[f64; {n}]; {STATES}] = {qd};\n    \
             let qdd: [[f64; {n}]; {STATES}] = {qdd};\n    let tau: [[f64; {n}]; {STATES}] = {tau};\n    \
             let _ = (&qd, &qdd, &tau);\n    \
             for s in 0..{STATES} {{\n{calls}    }}\n    println!(\"END\");\n  }}\n",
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
            .args(["--edition", "2021", "-C", RUST_OPT, "-o"])
            .arg(&exe)
            .arg(dir.path().join("main.rs")),
        "rustc",
    );
    let out = run_ok(&mut Command::new(&exe), "run");
    let parts: Vec<&str> = out.split("END").collect();
    assert_eq!(parts.len(), cases.len() + 1);
    for ((name, c), part) in cases.iter().zip(parts) {
        compare(name, "Rust", &exports()[*name], c, part).unwrap();
    }
}

/// The optimization of the Rust test: rustc on the Panda's and the PUMA's straight-line
/// functions takes long at -O on two cores; opt-level 0 checks the same arithmetic.
const RUST_OPT: &str = "opt-level=0";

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
        // permute(X, [2 1 3]) lists a matrix row by row and Ck(i, j, k) as [k][i][j].
        let mut calls = String::new();
        for f in &ex.functions {
            let _ = writeln!(
                calls,
                "  X = permute({id}_{}({}), [2 1 3]); printf('%.17g\\n', X(:));",
                f.quantity.name(),
                call_args(f, |x| format!("{}(s,:)", x.to_uppercase()))
            );
        }
        let _ = write!(
            script,
            "Q = {q}; QD = {qd}; QDD = {qdd}; TAU = {tau};\n\
             for s = 1:{STATES}\n{calls}end\nprintf('END\\n');\n",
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
        compare(name, "Octave", &exports()[*name], c, part).unwrap();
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
    let wrong: [(Quantity, Tamper); 5] = [
        (
            Quantity::M,
            Box::new(|s| s.m[(1, 0)] += &small * Expr::cos_q(2)),
        ),
        (
            Quantity::C,
            Box::new(|s| s.c[0] += &small * Expr::qd(1) * Expr::qd(2)),
        ),
        (Quantity::G, Box::new(|s| s.g[1] += &small * Expr::sin_q(1))),
        (
            Quantity::Christoffel,
            Box::new(|s| s.christoffel[1][(0, 1)] += &small * Expr::sin_q(2)),
        ),
        (
            Quantity::S,
            Box::new(|s| s.s[(0, 1)] += &small * Expr::qd(1) * Expr::cos_q(2)),
        ),
    ];
    let opts = ExportOptions {
        what: Quantity::ALL.to_vec(),
        ..opts
    };
    let par = regressor(
        &derive(&model, DeriveOptions::default()).unwrap(),
        &model.source,
        Budget::current(),
    )
    .unwrap()
    .parametrization;
    let ex = build_with(&model, &d.data, Some(&par), &opts).unwrap();
    dynbook::export::verify(&ex, &num, 10, 1).unwrap();
    for (q, tamper) in wrong {
        let mut data = d.data.clone();
        tamper(&mut data);
        let ex = build_with(&model, &data, Some(&par), &opts).unwrap();
        match dynbook::export::verify(&ex, &num, 10, 1) {
            Err(ExportError::Mismatch { quantity, .. }) => {
                // M enters u and fd too; the first function checked that fails is M's.
                assert_eq!(quantity, q, "{q}");
            }
            other => panic!("{q}: the wrong term was not caught: {other:?}"),
        }
    }
    // One wrong term in one entry of the regressor Y: Y a no longer gives u.
    let mut bad = par.clone();
    bad.y[(1, 0)] += &small * Expr::sin_q(2) * Expr::qd(1);
    let ex = build_with(&model, &d.data, Some(&bad), &opts).unwrap();
    match dynbook::export::verify(&ex, &num, 10, 1) {
        Err(ExportError::Mismatch { quantity, .. }) => assert_eq!(quantity, Quantity::Y),
        other => panic!("Y: the wrong term was not caught: {other:?}"),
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
    // One operation changed: the first product of a function becomes a sum; in M
    // (the first function), C_k, S and Y, each caught and named.
    for (q, label) in [
        (Quantity::M, "M entry"),
        (Quantity::Christoffel, "Ck entry"),
        (Quantity::S, "S entry"),
        (Quantity::Y, "Y a entry"),
    ] {
        let start = source
            .find(&format!("void {}_{}(", ex.ident, q.name()))
            .unwrap_or_else(|| panic!("{q}: no function"));
        let at = start
            + source[start..]
                .find(" * ")
                .unwrap_or_else(|| panic!("{q}: no product"));
        let wrong = format!("{} + {}", &source[..at], &source[at + 3..]);
        let out = run_c(dir.path(), ex, &c, Some(&wrong));
        let err = compare("rr_planar", "C", ex, &c, &out).expect_err("the wrong term is caught");
        assert!(err.contains(label), "{q}: {err}");
    }
    // And the right source passes in the same harness.
    let out = run_c(dir.path(), ex, &c, Some(&source));
    compare("rr_planar", "C", ex, &c, &out).unwrap();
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
            what: vec![Quantity::M, Quantity::Y],
            ..ExportOptions::default()
        },
    )
    .unwrap();
    assert!(!ex.params.is_empty());
    let pcount = ex.coefficients;
    assert!(pcount > 1, "the RR arm has several coefficients");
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
        "int main(void) {{ double M[4], a[{pcount}]; for (int s = 0; s < {STATES}; s++) {{ {id}_M(Q[s], P, M); \
         for (int i = 0; i < 4; i++) printf(\"%.17g\\n\", M[i]); }} {id}_a(P, a); \
         for (int i = 0; i < {pcount}; i++) printf(\"%.17g\\n\", a[i]); return 0; }}"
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
    assert_eq!(got.len(), 4 * STATES + pcount);
    for s in 0..STATES {
        let m = &c.expected[s][&Quantity::M];
        let scale = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for k in 0..4 {
            let want = m[k];
            assert!(
                (got[4 * s + k] - want).abs() <= TOL * scale,
                "state {s} entry {k}: {} against {want}",
                got[4 * s + k]
            );
        }
    }
    // a(p) at the file's numbers: the exact coefficients (each on its own scale).
    for (k, want) in ex.coefficient_values.iter().enumerate() {
        let g = got[4 * STATES + k];
        assert!(
            (g - want).abs() <= TOL * want.abs(),
            "a{}: {g} against {want}",
            k + 1
        );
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

/// `--angles`: both bases are verified before they are written, the joint angles take
/// cosines of joint variables only, the absolute ones of angle sums, and `auto` keeps
/// the one with fewer operations.
#[test]
fn both_angle_bases_are_verified_and_auto_keeps_the_cheaper() {
    use dynbook::export::Angles;
    use dynbook::export::dag::{Input, Node};
    let model = Model::load(robot_path("rrr_planar")).unwrap();
    let make = |angles| {
        export(
            &model,
            &ExportOptions {
                what: vec![Quantity::M, Quantity::Cg],
                angles,
                ..ExportOptions::default()
            },
        )
        .unwrap()
    };
    let (joint, absolute, auto) = (
        make(Angles::Joint),
        make(Angles::Absolute),
        make(Angles::Auto),
    );
    // Whether some cosine or sine is of a sum of joint variables.
    let of_sums = |ex: &Export| {
        ex.dag.nodes().iter().any(|n| match n {
            Node::Cos(a) | Node::Sin(a) => !matches!(ex.dag.node(*a), Node::Input(Input::Q(_))),
            _ => false,
        })
    };
    assert!(!of_sums(&joint));
    assert!(of_sums(&absolute));
    for ex in [&joint, &absolute] {
        assert!(ex.check.points > 0 && ex.check.max_rel.values().all(|r| *r <= 1e-9));
    }
    assert_eq!(
        auto.total_ops.total(),
        joint.total_ops.total().min(absolute.total_ops.total())
    );
    assert_ne!(joint.total_ops.total(), absolute.total_ops.total());
}
