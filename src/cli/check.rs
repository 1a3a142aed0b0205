//! `dynbook check`: structural properties of the dynamic model at random configurations.

use dynbook::number::{Style, format};
use std::path::PathBuf;

use dynbook::dynamics::properties::{self, Criterion, TOLERANCE};

use super::Outcome;
use super::eval::{RobotOptions, load_robot};

/// Verify the structural properties of the dynamic model at random configurations.
///
/// Properties (course notes): M symmetric, M positive definite, M independent of q_1,
/// m_NN constant, C_k symmetric, Mdot - 2S skew-symmetric, qd'(Mdot - 2S)qd = 0,
/// c = S qd, and the energy balance dE/dt = qd' u. Errors are relative to the size of
/// the quantities; a property fails above 1e-9 (M > 0: when the smallest eigenvalue is not
/// positive). Exit code 1 when a property fails, naming the configuration.
///
/// Examples:
///   dynbook check robots/panda.toml
///   dynbook check robots/pr.toml --samples 1000 --seed 42 --set m2=3
///   dynbook check tests/fixtures/arm_chain.urdf --tip tool_tip
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Robot file: a .toml DH description or a .urdf.
    pub robot: PathBuf,
    /// Number of random configurations (1 to 100000).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub samples: u32,
    /// Seed of the random configurations (same seed, same output).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub robot_options: RobotOptions,
    /// Refuse robots with more joints than N (the checks build N×N matrices per
    /// joint at every sample: memory grows as N³).
    #[arg(long, value_name = "N", default_value_t = 64)]
    pub max_joints: usize,
}

fn fmt_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format(*x, Style::Fixed6)).collect();
    format!("[{}]", items.join(", "))
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let model = load_robot(&args.robot, &args.robot_options)?;
    if model.dof() > args.max_joints {
        anyhow::bail!(
            "{}: {} joints, more than the {} checked by default (raise it with --max-joints)",
            args.robot.display(),
            model.dof(),
            args.max_joints
        );
    }
    let results = properties::check_properties(&model, args.samples as usize, args.seed);
    let mut out = String::new();
    out.push_str(&format!(
        "robot: {} ({} joints), {} samples, seed {}\n",
        model.name,
        model.dof(),
        args.samples,
        args.seed
    ));
    out.push_str(&format!(
        "{:<40} {:>12} {:>12}  {}\n",
        "property", "worst", "bound", "result"
    ));
    let mut failures = Vec::new();
    for r in &results {
        let (worst, bound) = match r.criterion {
            Criterion::ErrorBelowTolerance => {
                (format!("{:.3e}", r.worst), format!("<= {TOLERANCE:.0e}"))
            }
            Criterion::Positive => (format!("{:.3e}", r.worst), "> 0".to_string()),
        };
        let result = if r.passed() { "pass" } else { "FAIL" };
        out.push_str(&format!(
            "{:<40} {:>12} {:>12}  {}\n",
            r.name, worst, bound, result
        ));
        if let Some(s) = &r.failure {
            failures.push(format!(
                "{} fails at q = {}, qd = {}",
                r.name,
                fmt_list(&s.q),
                fmt_list(&s.qd)
            ));
        }
    }
    if failures.is_empty() {
        out.push_str(&format!("all {} properties hold\n", results.len()));
        super::print(&out)?;
        Ok(Outcome::Success)
    } else {
        for f in &failures {
            out.push_str(&format!("FAILED: {f}\n"));
        }
        super::print(&out)?;
        Ok(Outcome::Failure)
    }
}
