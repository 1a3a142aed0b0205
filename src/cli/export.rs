//! `dynbook export`: the verified model as C, Python, Rust or MATLAB/Octave code.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use dynbook::export::emit::{File, Lang, emit};
use dynbook::export::{Angles, ExportOptions, Quantity, export};
use dynbook::robot::Model;

use super::Outcome;

/// Target languages of `export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LangArg {
    /// C99: NAME.h and NAME.c; `const double *q` in, row-major outputs, no allocation
    /// (gcc -std=c99 -Wall -Wextra -Werror -O2, link with -lm).
    C,
    /// Python 3 + NumPy: NAME.py; every function takes q of shape (N,) or a batch (B, N).
    Python,
    /// Rust: NAME.rs, a module without dependencies (`fn m(q: &[f64; N]) -> [[f64; N]; N]`).
    Rust,
    /// MATLAB/Octave: one function file NAME_M.m, NAME_c.m, ... per quantity.
    Matlab,
}

/// `--angles`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AnglesArg {
    Auto,
    Joint,
    Absolute,
}

impl From<LangArg> for Lang {
    fn from(l: LangArg) -> Lang {
        match l {
            LangArg::C => Lang::C,
            LangArg::Python => Lang::Python,
            LangArg::Rust => Lang::Rust,
            LangArg::Matlab => Lang::Matlab,
        }
    }
}

/// Export the dynamic model of a robot as code you can run: C, Python, Rust or MATLAB.
///
/// The functions (choose with --what; M, c, g, u, fd by default):
///   M(q)             the inertia matrix, N x N (row-major in C)
///   c(q, qd)         the velocity terms (Coriolis and centrifugal), N
///   g(q)             the gravity terms, N
///   cg(q, qd)        c + g in one function (only when asked for), N
///   u(q, qd, qdd)    inverse dynamics u = M(q) qdd + c(q, qd) + g(q), N
///   fd(q, qd, tau)   forward dynamics qdd = M(q)^-1 (tau - c - g), solved by a
///                    Cholesky factorization written out in the code, N
/// and, only when asked for:
///   Ck(q)            the Christoffel matrices C_k (--what C or Ck), c_kij =
///                    (dm_kj/dq_i + dm_ki/dq_j - dm_ij/dq_k) / 2, c_k = qd^T C_k qd;
///                    N x N x N: in C, Python, Rust c_kij at [k][i][j], row-major
///                    (flat index (k N + i) N + j); in MATLAB Ck(i, j, k)
///   S(q, qd)         the factorization matrix, s_kj = sum_i c_kij qd_i (c = S qd,
///                    Mdot - 2 S skew-symmetric), N x N
///   Y(q, qd, qdd)    the regressor of the minimal parametrization u = Y a (as
///                    `dynbook regressor` finds it), N x P, row-major
///   a(p)             its P coefficients (exported with Y; numbers without --params)
/// Function names: NAME_M, NAME_c, ... in C and MATLAB; M, c, ... in Python;
/// m, c, ..., ck, s, y, a in Rust. Matrices are row-major everywhere but MATLAB.
///
/// How the code is made: the exact model (the same one `dynbook derive` prints) is turned
/// into one expression graph. Each polynomial is factored (greedy Horner steps, velocities
/// first, so c comes out as sum_i qd_i sum_j qd_j P_ij(q)); a value needed twice, by one
/// function or by several, is one node; each cosine and sine of a joint angle (or of the
/// absolute angle q_a + ... + q_j of a planar sub-chain) is computed once. The header of
/// every file lists the operations per function after this elimination.
///
/// Every export is verified before it is written: the graph is evaluated at --points
/// random states and compared with dynbook's numeric algorithms (CRBA for M,
/// Newton-Euler for c, g and u, CRBA + Cholesky for fd, the Christoffel symbols of the
/// CRBA partials for C_k and S, RNEA for Y a, the exact coefficients for a; C_k and Y
/// are only computed when asked for) to a relative tolerance of 1e-9
/// of the quantity's scale. A mismatch is an error (exit 2) and no file is written. The
/// header states the robot, the dynbook version and the check that was made.
///
/// Parameters: by default the numbers of the file's [values] table are built into the
/// code. With --params every parameter stays a symbol and becomes the last argument p,
/// in the order listed in the header (the check then uses the file's numbers).
///
/// Output: standard output by default (several files one after the other, each after a
/// `==== file: NAME ====` comment). --out DIR/ (an existing directory or a path ending
/// in /, made if missing) writes the files there under their names; --out FILE writes one file (C: FILE.c
/// and the header FILE.h next to it; MATLAB needs a directory). Files are written
/// atomically, all or none.
///
/// Examples:
///   dynbook export robots/rr_planar.toml --lang python --out rr.py
///   dynbook export robots/puma560.toml --lang c --what M,c,g --out gen/
///     gcc -std=c99 -Wall -Wextra -Werror -O2 -c gen/puma560.c
///   dynbook export robots/panda.toml --lang rust --what fd --out panda.rs
///   dynbook export robots/rrr_planar.toml --lang python --what C,S,Y --out rrr.py
///   dynbook export robots/rr_planar.toml --lang matlab --params --out matlab/
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot file (TOML with a DH table).
    robot: PathBuf,
    /// Target language.
    #[arg(long, value_enum)]
    lang: LangArg,
    /// The functions to export, comma separated: M, c, g, cg, u, fd, C (or Ck), S, Y
    /// (with a) (default M,c,g,u,fd).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    what: Vec<String>,
    /// Keep the parameters symbolic: they become the last argument p.
    #[arg(long)]
    params: bool,
    /// Write to FILE, or into the directory DIR/ (default standard output).
    #[arg(long, value_name = "FILE|DIR")]
    out: Option<PathBuf>,
    /// Identifier prefix of the generated names (default: the file name's stem).
    #[arg(long, value_name = "IDENT")]
    name: Option<String>,
    /// Random states of the check made before writing.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10000))]
    points: u32,
    /// Seed of the random states of the check.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The angles of the cosines and sines: joint (cos q_i only, angle sums of planar
    /// sub-chains by the addition formulas), absolute (cos(q_a + ... + q_j) computed
    /// directly), auto (the one with fewer operations).
    #[arg(long, value_enum, default_value = "auto")]
    angles: AnglesArg,
    /// Refuse robots with more joints than N (the exact derivation grows steeply).
    #[arg(long, value_name = "N", default_value_t = 7)]
    max_joints: usize,
}

/// The comment that separates files on standard output.
fn separator(lang: Lang, name: &str) -> String {
    match lang {
        Lang::C => format!("/* ==== file: {name} ==== */\n"),
        Lang::Python | Lang::Matlab => {
            let lead = if lang == Lang::Python { "#" } else { "%" };
            format!("{lead} ==== file: {name} ====\n")
        }
        Lang::Rust => format!("// ==== file: {name} ====\n"),
    }
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let mut what = Vec::new();
    for w in &args.what {
        let w = w.trim();
        let Some(q) = Quantity::parse(w) else {
            bail!("--what: `{w}` is not one of M, c, g, cg, u, fd, C, S, Y, a");
        };
        if !what.contains(&q) {
            what.push(q);
        }
    }
    if what.is_empty() {
        what = Quantity::DEFAULT.to_vec();
    }
    if let Some(name) = &args.name
        && dynbook::export::identifier(name) != *name
    {
        bail!("--name: `{name}` is not an identifier of lowercase letters, digits and _");
    }
    let model = Model::load(&args.robot)?;
    if model.joints.len() > args.max_joints {
        bail!(
            "{}: {} joints, more than the {} an exact derivation is allowed (raise it with --max-joints)",
            args.robot.display(),
            model.joints.len(),
            args.max_joints
        );
    }
    let lang: Lang = args.lang.into();
    let opts = ExportOptions {
        what,
        params: args.params,
        points: args.points as usize,
        seed: args.seed,
        ident: args.name.clone(),
        angles: match args.angles {
            AnglesArg::Auto => Angles::Auto,
            AnglesArg::Joint => Angles::Joint,
            AnglesArg::Absolute => Angles::Absolute,
        },
    };
    let ex = export(&model, &opts)?;
    let files = emit(&ex, lang);
    match args.out.as_deref() {
        None => print_all(lang, &files),
        Some(p) if super::is_stdout(p) => print_all(lang, &files),
        Some(p) if p.is_dir() || p.as_os_str().to_string_lossy().ends_with('/') => {
            // A folder named with a final `/` that does not exist yet is made, as the
            // help says; nothing is written when that fails.
            if !p.is_dir() {
                std::fs::create_dir_all(p)
                    .with_context(|| format!("--out {}: cannot make the folder", p.display()))?;
            }
            let named: Vec<(PathBuf, &File)> = files.iter().map(|f| (p.join(&f.name), f)).collect();
            write(&named)
        }
        Some(p) => {
            let to_file = match lang {
                Lang::Matlab => bail!(
                    "--out {}: MATLAB/Octave code is one file per function; give a directory (ending in /)",
                    p.display()
                ),
                Lang::C => c_pair(p, &ex.ident, &files)?,
                Lang::Python | Lang::Rust => vec![(p.to_path_buf(), files[0].clone())],
            };
            let named: Vec<(PathBuf, &File)> =
                to_file.iter().map(|(p, f)| (p.clone(), f)).collect();
            write(&named)
        }
    }
}

/// `--out FILE.c` for C: the source at FILE.c, the header at FILE.h, and the source's
/// `#include` naming that header.
fn c_pair(p: &Path, ident: &str, files: &[File]) -> anyhow::Result<Vec<(PathBuf, File)>> {
    if p.extension().is_none_or(|e| e != "c") {
        bail!(
            "--out {}: C code is a header and a source; give FILE.c (FILE.h is written next to it) or a directory",
            p.display()
        );
    }
    let h_path = p.with_extension("h");
    let h_name = h_path
        .file_name()
        .context("--out: no file name")?
        .to_string_lossy()
        .into_owned();
    let (mut h, mut c) = (files[0].clone(), files[1].clone());
    c.text = c.text.replace(
        &format!("#include \"{ident}.h\""),
        &format!("#include \"{h_name}\""),
    );
    h.name = h_name;
    Ok(vec![(h_path, h), (p.to_path_buf(), c)])
}

fn print_all(lang: Lang, files: &[File]) -> anyhow::Result<Outcome> {
    let mut out = String::new();
    let several = files.len() > 1;
    for f in files {
        if several {
            out.push_str(&separator(lang, &f.name));
        }
        out.push_str(&f.text);
    }
    super::emit(None, &out)
}

fn write(files: &[(PathBuf, &File)]) -> anyhow::Result<Outcome> {
    let list: Vec<(&Path, &[u8])> = files
        .iter()
        .map(|(p, f)| (p.as_path(), f.text.as_bytes()))
        .collect();
    let names: Vec<String> = files.iter().map(|(p, _)| p.display().to_string()).collect();
    dynbook::fsutil::write_all_atomic(&list)
        .with_context(|| format!("{}: cannot write", names.join(", ")))?;
    Ok(Outcome::Success)
}
