//! `dynbook derive`: the worked, verified symbolic derivation of a robot's dynamic model.

use std::path::PathBuf;

use anyhow::Context;
use dynbook::lagrange::{DeriveOptions, derive, json::to_json};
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
    /// Machine-readable: M, c, g, C, S, T as {text, latex} and the checks.
    Json,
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
/// Examples:
///   dynbook derive robots/pr.toml
///   dynbook derive robots/rr_planar.toml --format tex --out rr.tex
///   dynbook derive robots/puma560.toml --numeric --format json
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

/// Default of `--max-joints` (every robot of the course has at most 7).
const MAX_JOINTS: usize = 7;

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
    let opts = DeriveOptions {
        numeric: args.numeric,
        points: args.points as usize,
        seed: args.seed,
    };
    let derived = derive(&model, opts)?;
    let text = match args.format {
        DeriveFormat::Json => {
            let mut s = serde_json::to_string_pretty(&to_json(&model.name, &derived))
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
            render(&robot_page::page(&model, &derived), format, true)?
        }
    };
    super::emit(args.out.as_deref(), &text)
}
