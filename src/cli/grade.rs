//! `dynbook grade`: check answers against an exercise key.

use std::path::PathBuf;

use anyhow::Context as _;
use dynbook::exercise::{Key, grade};

use super::Outcome;

/// Grade a student's answers against the key.json of `dynbook exercise`.
///
/// The answer file is TOML (`.toml`) or JSON (other extensions): a map from slot id to
/// an expression string in dynbook's plain-text syntax (`m2*a1*d_c2*cos(q2)`,
/// `1/2*qd1^2`, `sin(q1+q2)`), a number, or for matrices an array of rows (a vector may be
/// a flat array). yes/no slots take "yes" or "no"; joint-set slots "q2, q3" or "none".
///
/// Symbolic answers are correct when their exact normal form equals the key (so
/// c2^2 and 1 - s2^2, expanded or collected forms all count); an answer with only known
/// symbols that is not exactly equal is also compared at random points with the slot's
/// tolerance (decimals rounded to 7 digits pass). Matrices get credit per entry. Numbers
/// are compared with the slot's tolerance (0.1 %).
///
/// Exit code 0 whatever the score; 2 for a malformed file or an unknown slot id.
///
/// Examples:
///   dynbook grade --key exercises/key.json --answers alice.toml
///   dynbook grade --key exercises/key.json --answers alice.json --json
///
/// alice.toml:
///   e4-M = [["I_c1zz + m1*d_c1^2", "0"], ["0", "m2"]]
///   e6-g = ["m1*g0*d_c1*cos(q1)", "0"]
///   e7-valid = "yes"
///   e9-m11 = 1.234
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The key.json written by `dynbook exercise`.
    #[arg(long, value_name = "FILE")]
    key: PathBuf,
    /// The answers (TOML or JSON).
    #[arg(long, value_name = "FILE")]
    answers: PathBuf,
    /// Machine-readable JSON report instead of the table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let key_text = std::fs::read_to_string(&args.key)
        .with_context(|| format!("{}: cannot read", args.key.display()))?;
    let key: Key = serde_json::from_str(&key_text)
        .with_context(|| format!("{}: not a dynbook exercise key", args.key.display()))?;
    if key.format != dynbook::exercise::KEY_FORMAT {
        anyhow::bail!(
            "{}: format '{}': expected {}",
            args.key.display(),
            key.format,
            dynbook::exercise::KEY_FORMAT
        );
    }
    grade::validate_key(&key, &args.key.display().to_string())?;
    let file = args.answers.display().to_string();
    let text =
        std::fs::read_to_string(&args.answers).with_context(|| format!("{file}: cannot read"))?;
    let answers = grade::read_answers(&file, &text)?;
    let report = grade(&key, &answers, &file)?;
    if args.json {
        super::println(&serde_json::to_string_pretty(&report)?)?;
    } else {
        super::print(&report.table())?;
    }
    Ok(Outcome::Success)
}
