//! `dynbook regressor`: a minimal linear parametrization u = Y(q, q̇, q̈) a, exact and
//! verified.

use std::path::PathBuf;

use anyhow::Context;
use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::page::{Block, Format, Prose, render};
use dynbook::regressor::{self, page};
use dynbook::robot::Model;
use dynbook::symbolic::{Budget, Expr};
use serde_json::{Value, json};

use super::Outcome;

/// Output formats of `regressor`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RegressorFormat {
    /// Markdown with $-math (the workbook's format).
    Md,
    /// A standalone LaTeX document (pdflatex compiles it).
    Tex,
    /// Machine-readable: a and Y as {text, latex}, and the checks.
    Json,
}

/// Give a minimal linear parametrization of a robot's dynamic model, u = Y(q, q̇, q̈) a.
///
/// The model u = M(q) q̈ + c(q, q̇) + g(q) is derived exactly (as by `derive`), every term
/// is split into parameters × a function of q, q̇, q̈, and exact elimination over the
/// rationals groups the parameters into the fewest coefficients a_1..a_p (polynomials in
/// the file's masses, lengths, CoM positions, inertias and g0). The regressor Y (N × p)
/// depends on q, q̇, q̈ only. Before anything is printed, dynbook checks exactly that
/// Y a equals the model and that p is minimal (the columns of Y are independent functions,
/// the coefficients independent polynomials); a failed check is an error, never output.
///
/// The basis is deterministic: a_j is the coefficient, in u_k, of a state monomial (joint
/// k first, then q̈ terms, q̇ terms, gravity terms), divided by the gcd of its coefficients.
/// For the planar 2R this gives the textbook five.
///
/// In JSON, texts use the plain-text syntax of `dynbook expr` (qdd1 for q̈_1), so Y a can
/// be compared with the `derive --format json` output by anyone.
///
/// Examples:
///   dynbook regressor robots/rr_planar.toml
///   dynbook regressor robots/pr.toml --format json
///   dynbook regressor robots/anthropomorphic.toml --numeric --format tex --out a.tex
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot file (TOML with a DH table).
    robot: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "md")]
    format: RegressorFormat,
    /// Write to FILE instead of standard output (atomically).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Also give the value of each coefficient from the file's [values] (exactly, then
    /// rounded); the parametrization itself stays symbolic.
    #[arg(long)]
    numeric: bool,
    /// Refuse robots with more joints than N (the exact derivation grows steeply).
    #[arg(long, value_name = "N", default_value_t = MAX_JOINTS)]
    max_joints: usize,
    /// Refuse a robot whose torques take more than N term products to write in the
    /// joint angles (an upper bound counted before the work starts; it grows about
    /// sixfold per joint of a planar chain: a fully symbolic planar 8R needs 8.0e6, a
    /// 10R 2.3e8). A count, not a time: the same robot gives the same answer anywhere.
    #[arg(long, value_name = "N", default_value_t = regressor::MAX_WORK as u64,
          value_parser = clap::value_parser!(u64).range(1..))]
    max_work: u64,
}

/// Default of `--max-joints` (every robot of the course has at most 7).
const MAX_JOINTS: usize = 7;

fn entry(e: &Expr) -> Value {
    json!({ "text": e.to_text(), "latex": e.to_latex() })
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let model = Model::load(&args.robot)?;
    if model.joints.len() > args.max_joints {
        anyhow::bail!(
            "{}: {} joints, more than the {} an exact derivation is allowed (raise it with --max-joints)",
            args.robot.display(),
            model.joints.len(),
            args.max_joints
        );
    }
    let derived = derive(&model, DeriveOptions::default())?;
    let r = regressor::regressor_within(
        &derived,
        &model.source,
        Budget::current(),
        u128::from(args.max_work),
    )?;
    let par = &r.parametrization;
    let values = if args.numeric {
        Some(regressor::values(&par.a, &model)?)
    } else {
        None
    };
    let text = match args.format {
        RegressorFormat::Json => {
            let mut doc = json!({
                "robot": model.name,
                "dof": par.tau.len(),
                "p": par.a.len(),
                "a": par.a.iter().map(entry).collect::<Vec<_>>(),
                "Y": (0..par.y.nrows())
                    .map(|k| (0..par.y.ncols()).map(|j| entry(&par.y[(k, j)])).collect::<Vec<_>>())
                    .collect::<Vec<_>>(),
                "checks": {
                    "Y a = M qdd + c + g": "exact",
                    "rank of the columns of Y": r.proof.rank_y,
                    "rank of the coefficients": r.proof.rank_a,
                    "minimal": true,
                },
            });
            if let Some(v) = &values {
                doc["values"] = json!(v);
            }
            let mut s = serde_json::to_string_pretty(&doc).context("encoding JSON")?;
            s.push('\n');
            s
        }
        RegressorFormat::Md | RegressorFormat::Tex => {
            let mut p = page::page(&model, &derived, &r);
            if let Some(v) = &values {
                p.section(
                    "Values",
                    Some("The coefficients for the numbers of the file's [values]:"),
                );
                let items = v
                    .iter()
                    .enumerate()
                    .map(|(j, x)| {
                        Prose::trusted(&format!(
                            "$a_{{{}}} = {}$",
                            j + 1,
                            dynbook::page::tex::num(*x)
                        ))
                    })
                    .collect();
                p.push(Block::List { items });
            }
            let format = if args.format == RegressorFormat::Md {
                Format::Md
            } else {
                Format::Tex
            };
            render(&p, format, true)?
        }
    };
    super::emit(args.out.as_deref(), &text)
}
