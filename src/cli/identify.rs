//! `dynbook identify`: least-squares estimate of a robot's base parameters from samples.

use std::path::PathBuf;

use anyhow::Context;
use dynbook::regressor::identify::{identify, read_samples};
use dynbook::regressor::numeric::base_parameters;
use serde_json::json;

use super::Outcome;

/// Estimate the base (identifiable) dynamic parameters of a robot from measured samples.
///
/// The torques u = M q̈ + c + g are linear in the ten standard parameters of every link
/// (m, m r_c, and the inertia about the link frame) and the rotor terms I_m n_r²: u = W π.
/// Only some combinations β of them (the base parameters) are identifiable; they are found
/// from W at random states (Gautier's method: QR of the stacked regressor), with the
/// relations printed. The samples then give β̂ = argmin ‖W_B β − u‖ by least squares, with
/// the condition number of the (column-scaled) stacked regressor and the residual.
///
/// The CSV has a header `t,...` and the columns q1..qN, qd1..qdN, u1..uN and, optionally,
/// qdd1..qddN (without them q̈ is the central difference of q̇); other columns are
/// ignored, so the CSVs of `dynbook inverse` and `dynbook simulate` are accepted as they
/// are. The motion must excite the model: a free motion (`simulate` with zero torque) has
/// u = 0 and identifies nothing; `inverse --trajectory sine` gives an exciting one.
/// Friction and tip forces are not part of the model identified.
///
/// Examples:
///   dynbook inverse robots/rr_planar.toml --trajectory sine --out u.csv
///   dynbook identify robots/rr_planar.toml --data u.csv
///   dynbook identify robots/rr_planar.toml --data u.csv --json
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot file (TOML or URDF).
    robot: PathBuf,
    #[command(flatten)]
    robot_options: super::eval::RobotOptions,
    /// The samples (CSV).
    #[arg(long, value_name = "FILE.csv")]
    data: PathBuf,
    /// Random states used to find the base parameters.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(1..=100000))]
    states: u32,
    /// Seed of those states.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Machine-readable output.
    #[arg(long)]
    json: bool,
    /// Write to FILE instead of standard output (atomically).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let numeric = super::eval::load_robot(&args.robot, &args.robot_options)?;
    let robot_file = args.robot.display().to_string();
    let file = args.data.display().to_string();
    let text =
        dynbook::fsutil::read_text(&args.data).with_context(|| format!("{file}: cannot read"))?;
    let samples = read_samples(&text, &file, numeric.dof())?;
    // Errors name the robot file (a URDF's <robot name> may say nothing about it).
    let bp = base_parameters(&numeric, args.states as usize, args.seed)
        .map_err(|e| e.in_file(&robot_file))?;
    let est = identify(&numeric, &bp, &samples, &file)?;
    let relations = bp.relations_text();
    let out = if args.json {
        let mut s = serde_json::to_string_pretty(&json!({
            "robot": numeric.name,
            "base": relations.iter().enumerate().map(|(j, r)| json!({
                "relation": r,
                "model": bp.beta[j],
                "estimate": est.beta[j],
            })).collect::<Vec<_>>(),
            "condition": est.condition,
            "residual_rms": est.residual_rms,
            "relative_residual": est.relative_residual,
            "samples": est.samples,
        }))
        .context("encoding JSON")?;
        s.push('\n');
        s
    } else {
        let mut s = format!(
            "{}: {} base parameters from {} samples\n",
            numeric.name,
            bp.base.len(),
            est.samples
        );
        s.push_str(&format!(
            "condition number {:.3e}, residual RMS {:.3e}, relative residual {:.3e}\n",
            est.condition, est.residual_rms, est.relative_residual
        ));
        s.push_str("estimate        model           relation\n");
        for (j, r) in relations.iter().enumerate() {
            s.push_str(&format!(
                "{:<15.8e} {:<15.8e} {r}\n",
                est.beta[j], bp.beta[j]
            ));
        }
        s
    };
    super::emit(args.out.as_deref(), &out)
}
