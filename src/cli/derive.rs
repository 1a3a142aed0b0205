//! `dynbook derive`: the worked, verified symbolic derivation of a robot's dynamic model.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::Context;
use dynbook::lagrange::json::{Extra, to_json};
use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::page::{Format, render};
use dynbook::robot::Model;
use dynbook::robot_page;

use super::Outcome;

/// Output formats of `derive`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DeriveFormat {
    /// Markdown with $-math (the workbook's format).
    Md,
    /// A standalone LaTeX document (pdflatex compiles it).
    Tex,
    /// Machine-readable: M, c, g, C, S, T as {text, latex, display} and the checks
    /// (with --numeric: M and g, each entry once; see --include).
    Json,
}

/// Quantities a rounded numeric JSON adds to M and g (`--include`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Include {
    /// c(q, q̇).
    #[value(name = "c")]
    VelocityTerms,
    /// The Christoffel matrices C_k.
    #[value(name = "C")]
    Christoffel,
    /// The factorization S.
    #[value(name = "S")]
    S,
    /// The kinetic energy T.
    #[value(name = "T")]
    T,
}

impl From<Include> for Extra {
    fn from(i: Include) -> Extra {
        match i {
            Include::VelocityTerms => Extra::C,
            Include::Christoffel => Extra::Christoffel,
            Include::S => Extra::S,
            Include::T => Extra::T,
        }
    }
}

/// Derive the Lagrangian dynamic model of a robot, step by step and exactly.
///
/// From the robot file (TOML with a DH table) dynbook computes the link positions and
/// velocities, the kinetic energy by König, M(q), U and g(q), the Christoffel matrices
/// C_k, c, two factorizations S and S', and answers the course's questions Q1–Q5.
/// Before anything is printed, exact identities (M symmetric, C_k symmetric, Ṁ − 2S skew,
/// c = S q̇) are checked and every formula is compared with the numeric algorithms at
/// random points; a failed check is an error (exit 2), never a page.
///
/// The work is bounded: every value the derivation builds has at most --max-terms terms
/// (default 20000, enough for every shipped robot, the symbolic Panda included), checked
/// before each heavy product, so a robot too large to derive exactly stops with a
/// one-line error instead of running for minutes. A derivation that runs longer than a
/// second reports its stages on a terminal, as one status line erased when it ends (so a
/// failure leaves only the error line; DYNBOOK_PROGRESS_AFTER=SECONDS changes when).
///
/// The JSON (--format json) holds every entry as {text, latex, display}: the normal form,
/// LaTeX and the display form, both read by `dynbook expr`. With --numeric the
/// coefficients are rounded (--digits) and the document is compact: M(q) and g(q), each
/// entry once in its shortest checked form; c, C_k, S and T on request (--include).
///
/// Examples:
///   dynbook derive robots/pr.toml
///   dynbook derive robots/rr_planar.toml --format tex --out rr.tex
///   dynbook derive robots/puma560.toml --numeric --format json
///   dynbook derive robots/puma560.toml --numeric --format json --include c
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot file (TOML with a DH table).
    robot: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "md")]
    format: DeriveFormat,
    /// Write to FILE instead of standard output (atomically).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Substitute the file's [values] first (exact rationals from the decimals).
    #[arg(long)]
    numeric: bool,
    /// With --numeric and --format json: print every coefficient rounded to N
    /// significant digits (0 keeps the exact values). The default 6 is as many digits as
    /// the inertial data of a real arm carries (identified parameters are given with 4–7
    /// digits and are uncertain in the second or third); the printed entry is then within
    /// 5e-6 of the sum of the absolute values of its terms, and every check is made on
    /// the exact values before rounding. A coefficient with at most N digits (0.96,
    /// 1.7616) is printed exactly.
    #[arg(long, value_name = "N", default_value_t = 6, value_parser = clap::value_parser!(u32).range(0..=40))]
    digits: u32,
    /// With --numeric --format json (rounded): also print these quantities, comma
    /// separated (c, C, S, T). A rounded document holds M(q) and g(q), each entry once
    /// in its shortest checked form ("text", plus "latex" when the entry has a display
    /// form): the rest follows from M (c = Ṁq̇ − ½∂(q̇ᵀMq̇)/∂q, C_k from ∂M/∂q,
    /// T = ½q̇ᵀMq̇) and, expanded, is most of the size: the Panda's M and g print in
    /// about 300 KB, its c alone in 1.7 MB. The exact JSON (no --numeric, or --digits 0)
    /// always holds everything as {text, latex, display}.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "LIST")]
    include: Vec<Include>,
    /// Random points of the numeric verification.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    points: u32,
    /// Seed of the random verification points.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Refuse robots with more joints than N: the exact derivation grows steeply with
    /// the number of joints (a fully symbolic 8-joint arm takes minutes and gigabytes).
    #[arg(long, value_name = "N", default_value_t = MAX_JOINTS)]
    max_joints: usize,
}

/// When the derivation started (for the progress report).
static START: OnceLock<Instant> = OnceLock::new();

/// Progress on stderr once the derivation has run for more than a second (small robots
/// print nothing): `dynbook derive: 2.3 s: Christoffel symbols ...`, as one status line
/// that each stage rewrites in place and that is erased before the command ends
/// ([`clear_progress`]), so a terminal is left with nothing on success and with exactly
/// the one error line on failure. Only when stderr is a terminal: a log file or a
/// script reading stderr gets no progress at all, only the error line if there is one.
fn report_progress(stage: &str) {
    let Some(start) = START.get() else { return };
    let t = start.elapsed().as_secs_f64();
    if t > progress_after() && std::io::stderr().is_terminal() {
        // Progress is advisory: a closed or full stderr must not stop the derivation.
        // `\r` and `ESC [ K` (erase to the end of the line) rewrite the status line.
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r\x1b[Kdynbook derive: {t:.1} s: {stage}");
        let _ = err.flush();
        SHOWN.store(true, Ordering::Relaxed);
    }
}

/// Whether a status line is on the terminal (to be erased by [`clear_progress`]).
static SHOWN: AtomicBool = AtomicBool::new(false);

/// Erases the status line of [`report_progress`], if one is shown.
fn clear_progress() {
    if SHOWN.swap(false, Ordering::Relaxed) {
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r\x1b[K");
        let _ = err.flush();
    }
}

/// Seconds after which progress is reported: 1, or `DYNBOOK_PROGRESS_AFTER` (e.g. 0 to
/// see every stage of a small robot).
/// Set once by [`read_progress_after`] at the start of `run`.
fn progress_after() -> f64 {
    PROGRESS_AFTER.get().copied().unwrap_or(1.0)
}

static PROGRESS_AFTER: OnceLock<f64> = OnceLock::new();

/// Reads `DYNBOOK_PROGRESS_AFTER` (seconds, a finite number ≥ 0): a value that is not
/// one is an error, not silently the default.
fn read_progress_after() -> anyhow::Result<()> {
    let after = match std::env::var("DYNBOOK_PROGRESS_AFTER") {
        Ok(s) => s
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "environment variable DYNBOOK_PROGRESS_AFTER: expected a number of seconds (0 or more), found {s:?}"
                )
            })?,
        Err(std::env::VarError::NotPresent) => 1.0,
        Err(std::env::VarError::NotUnicode(_)) => anyhow::bail!(
            "environment variable DYNBOOK_PROGRESS_AFTER: expected a number of seconds, found text that is not UTF-8"
        ),
    };
    let _ = PROGRESS_AFTER.set(after);
    Ok(())
}

/// Default of `--max-joints` (every robot of the course has at most 7).
const MAX_JOINTS: usize = 7;

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    // The status line goes before anything else is written: the page on success, the
    // error line (written by the caller) on failure.
    let result = derive_command(args);
    clear_progress();
    result
}

fn derive_command(args: Args) -> anyhow::Result<Outcome> {
    read_progress_after()?;
    let model = Model::load(&args.robot)?;
    if model.joints.len() > args.max_joints {
        anyhow::bail!(
            "{}: {} joints, more than the {} an exact derivation is allowed (raise it with --max-joints)",
            args.robot.display(),
            model.joints.len(),
            args.max_joints
        );
    }
    let _ = START.set(Instant::now());
    let opts = DeriveOptions {
        numeric: args.numeric,
        points: args.points as usize,
        seed: args.seed,
        max_terms: dynbook::symbolic::Budget::current().max_terms,
        progress: Some(report_progress),
        ..DeriveOptions::default()
    };
    let text = match args.format {
        DeriveFormat::Json => {
            let derived = derive(&model, opts)?;
            report_progress("page");
            let extra: Vec<Extra> = args.include.iter().map(|&i| i.into()).collect();
            let mut s = serde_json::to_string_pretty(&to_json(
                &model.name,
                &derived,
                (args.numeric && args.digits > 0).then_some(args.digits),
                &extra,
            ))
            .context("encoding JSON")?;
            s.push('\n');
            s
        }
        DeriveFormat::Md | DeriveFormat::Tex => {
            let format = if args.format == DeriveFormat::Md {
                Format::Md
            } else {
                Format::Tex
            };
            // The page is built while the checks run (on a further thread), and
            // returned only with a model that passed them.
            let page = robot_page::derive_page(&model, opts)?;
            report_progress("page");
            let text = render(&page, format, true)?;
            if format == Format::Tex {
                with_figure(&model, text)
            } else {
                text
            }
        }
    };
    clear_progress();
    super::emit(args.out.as_deref(), &text)
}

/// The LaTeX document with the robot's figure ([`dynbook::draw`], the one the book's
/// chapter shows with `{{#dynbook draw PATH}}`) after its title; a robot whose lengths
/// have no numbers gets a sentence saying why it has no figure.
fn with_figure(model: &Model, text: String) -> String {
    let figure = match dynbook::draw::figure(model, &Default::default(), None) {
        Ok(fig) => fig.tex(),
        Err(_) => concat!(
            r"(No figure: the file does not give every parameter a number; ",
            r"\texttt{dynbook draw} needs them.)\par",
            "\n"
        )
        .to_owned(),
    };
    text.replacen("\\maketitle\n", &format!("\\maketitle\n{figure}"), 1)
}
