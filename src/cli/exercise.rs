//! `dynbook exercise`: a randomized exercise sheet with solutions, key and Moodle quiz.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use dynbook::exercise::{self, Kind, render};

use super::Outcome;

/// Generate a randomized, verified exercise sheet for instructors.
///
/// Writes into DIR: sheet.md, sheet.tex (the statements), solutions.md, solutions.tex
/// (statements with worked solutions), key.json (every answer slot with its expected
/// value in plain-text syntax and LaTeX, and its tolerance) and moodle.xml (the numeric
/// answers as Moodle "numerical" questions). The same seed always gives byte-identical
/// files; every key entry is re-verified against the numeric algorithms (or quadrature
/// for rigid bodies) before anything is written, and the files appear all together or
/// not at all.
///
/// Without --kinds the sheet cycles through every kind but parametrization (ask for it by
/// name: --kinds parametrization); --count defaults to the number of kinds chosen.
///
/// Examples:
///   dynbook exercise --list-kinds
///   dynbook exercise --seed 7
///   dynbook exercise --seed 7 --count 4 --kinds inertia-matrix,gravity --out week3
///   pdflatex -output-directory week3 week3/sheet.tex
///
/// Grading the answers: see `dynbook grade --help`.
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Seed of the variants: same seed, same sheet.
    #[arg(long, required_unless_present = "list_kinds")]
    seed: Option<u64>,
    /// Number of exercises (1..=200).
    #[arg(long)]
    count: Option<usize>,
    /// Comma-separated kinds (see --list-kinds), used in turn.
    #[arg(long, value_name = "K1,K2")]
    kinds: Option<String>,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR", default_value = "exercises")]
    out: PathBuf,
    /// List the kinds with one line each.
    #[arg(long, conflicts_with_all = ["seed", "count", "kinds"])]
    list_kinds: bool,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    if args.list_kinds {
        let w = Kind::ALL.iter().map(|k| k.id().len()).max().unwrap_or(0);
        let mut out = String::new();
        for k in Kind::ALL {
            out.push_str(&format!("{:w$}  {}\n", k.id(), k.description()));
        }
        super::print(&out)?;
        return Ok(Outcome::Success);
    }
    let kinds = match &args.kinds {
        Some(list) => exercise::parse_kinds(list).map_err(|e| anyhow::anyhow!(e.flagged()))?,
        None => Vec::new(),
    };
    let count = args.count.unwrap_or(if kinds.is_empty() {
        Kind::DEFAULT.len()
    } else {
        kinds.len()
    });
    let sheet = exercise::generate(args.seed.unwrap_or_default(), count, &kinds)
        .map_err(|e| anyhow::anyhow!(e.flagged()))?;
    let files = [
        ("sheet.md", render::markdown(&sheet, false)?),
        ("sheet.tex", render::latex(&sheet, false)?),
        ("solutions.md", render::markdown(&sheet, true)?),
        ("solutions.tex", render::latex(&sheet, true)?),
        ("key.json", render::key_json(&sheet)?),
        ("moodle.xml", render::moodle_xml(&sheet)?),
    ];
    write_all(&args.out, &files)?;
    eprintln!(
        "wrote {} exercises ({} answer slots) to {}",
        sheet.exercises.len(),
        sheet.key().slots.len(),
        args.out.display()
    );
    Ok(Outcome::Success)
}

/// Builds the folder in a temporary sibling and renames it into place: on an error
/// or a kill no partial folder is left and an existing one stays untouched.
fn write_all(dir: &Path, files: &[(&str, String)]) -> anyhow::Result<()> {
    let files: Vec<(&str, &[u8])> = files.iter().map(|(n, t)| (*n, t.as_bytes())).collect();
    dynbook::fsutil::write_dir_atomic(dir, &files)
        .with_context(|| format!("{}: cannot write the exercise files", dir.display()))
}
