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
/// Symbolic answers are correct when their exact normal form equals the key, so every
/// equivalent form counts: cos(q2)^2 and 1 - sin(q2)^2, expanded or collected. Write
/// sines and cosines out (cos(q2), sin(q1+q2)): the short names of the printed pages
/// (c2, s12) are not functions there, they would be unknown parameters. An answer with
/// only known symbols that is not exactly equal is also compared at random points with
/// the slot's tolerance (decimals rounded to 7 digits pass). Matrices get credit per
/// entry. Numbers are compared with the slot's tolerance (0.1 % of the key: give 4
/// significant digits). A wrong entry gets a hint: the sign, a factor of 2, the
/// difference from the key when it is short, the expected value of a number.
///
/// A whole class: --answers DIR --out REPORT_DIR grades every .toml/.json file of DIR
/// and writes REPORT_DIR/grades.csv (student, score per exercise, total),
/// REPORT_DIR/summary.md (scores, per-slot statistics with the most common wrong
/// answers in normal form, malformed files) and feedback-<student>.txt per student,
/// all together or nothing. A malformed file is reported in the summary, not fatal.
///
/// Exit code 0 whatever the score; 2 for a malformed file or an unknown slot id (one
/// file), or a bad key or folder.
///
/// Examples:
///   dynbook exercise --seed 7 --count 2 --kinds inertia-matrix,gravity --out week3
///   dynbook grade --key week3/key.json --answers alice.toml
///   dynbook grade --key week3/key.json --answers alice.toml --json
///   dynbook grade --key week3/key.json --answers class/ --out week3-report
///
/// alice.toml:
///   e1-M = [["I_c1yy + m1*(a1 - d_c1)^2 + I_c2zz + m2*((a1 - d_c2)^2 + q2^2)", "m2*(d_c2 - a1)"],
///           ["m2*(d_c2 - a1)", "m2"]]
///   e2-g = ["-g0*(m1*(a1 - d_c1)*sin(q1) + m2*(a1*sin(q1) + (a2 - d_c2)*sin(q1+q2)))",
///           "m2*g0*(a2 - d_c2)*sin(q1+q2)"]
///
/// class/bob.json:
///   {"e1-M": [["m1*a1^2", "0"], ["0", "m2"]], "e2-g": ["0", "0"]}
///
/// Other slot kinds: a number (e9-m11 = 1.234), "yes"/"no" (e7-valid = "yes"), a set of
/// joints (e8-Q1 = "q2, q3").
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The key.json written by `dynbook exercise`.
    #[arg(long, value_name = "FILE")]
    key: PathBuf,
    /// The answers (TOML or JSON), or a folder of answer files (one per student).
    #[arg(long, value_name = "FILE|DIR")]
    answers: PathBuf,
    /// Machine-readable JSON report instead of the table (one answer file).
    #[arg(long)]
    json: bool,
    /// The report folder of a class run (with --answers DIR).
    #[arg(long, value_name = "REPORT_DIR")]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let key_text = dynbook::fsutil::read_text(&args.key)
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
    if args.answers.is_dir() {
        return class(&key, &args);
    }
    if let Some(out) = &args.out {
        anyhow::bail!(
            "--out {}: a report folder is written for a folder of answers (--answers DIR)",
            out.display()
        );
    }
    let file = args.answers.display().to_string();
    let text = dynbook::fsutil::read_text(&args.answers)
        .with_context(|| format!("{file}: cannot read"))?;
    let answers = grade::read_answers(&file, &text)?;
    let report = grade(&key, &answers, &file)?;
    if args.json {
        super::println(&serde_json::to_string_pretty(&report)?)?;
    } else {
        super::print(&report.table())?;
    }
    Ok(Outcome::Success)
}

/// Grades every answer file of the folder `args.answers` into the report folder.
fn class(key: &Key, args: &Args) -> anyhow::Result<Outcome> {
    let dir = &args.answers;
    let Some(out) = &args.out else {
        anyhow::bail!(
            "--answers {}: a folder of answers needs --out REPORT_DIR for the class report",
            dir.display()
        );
    };
    if args.json {
        anyhow::bail!("--json: only for one answer file (a class run writes REPORT_DIR)");
    }
    // Every entry is accounted for: answer files (.toml/.json) are graded, a name of
    // that kind that is not a regular file (a folder, a FIFO, a dangling link) is
    // reported as malformed, anything else is listed as skipped in the summary.
    let mut names = Vec::new();
    let mut skipped = Vec::new();
    for entry in
        std::fs::read_dir(dir).with_context(|| format!("{}: cannot read", dir.display()))?
    {
        let entry = entry.with_context(|| format!("{}: cannot read", dir.display()))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        if name.ends_with(".toml") || name.ends_with(".json") {
            names.push(name);
        } else {
            skipped.push(name);
        }
        if names.len() + skipped.len() > grade::MAX_CLASS_FILES {
            anyhow::bail!(
                "--answers {}: more than {} files",
                dir.display(),
                grade::MAX_CLASS_FILES
            );
        }
    }
    names.sort();
    skipped.sort();
    let read = |name: &str| -> Result<String, String> {
        let path = dir.join(name);
        match std::fs::metadata(&path) {
            Err(e) => Err(format!("{name}: cannot read: {e}")),
            Ok(m) if !m.is_file() => Err(format!(
                "{name}: is not a regular file (a folder, FIFO, device or link to one)"
            )),
            Ok(m) if m.len() > grade::MAX_ANSWER_BYTES => Err(format!(
                "{name}: {} bytes, above the limit of {} for an answer file",
                m.len(),
                grade::MAX_ANSWER_BYTES
            )),
            Ok(_) => dynbook::fsutil::read_text_limited(&path, grade::MAX_ANSWER_BYTES)
                .map_err(|e| format!("{name}: cannot read: {e}")),
        }
    };
    let report = grade::grade_class_with(key, &names, read, skipped);
    let outputs = report.files();
    let refs: Vec<(&str, &[u8])> = outputs
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_bytes()))
        .collect();
    // A rerun replaces the whole report folder (no stale feedback of a student who is
    // no longer in the class), in one rename.
    let ours = |name: &str| {
        name == "grades.csv"
            || name == "summary.md"
            || (name.starts_with("feedback-") && name.ends_with(".txt"))
    };
    dynbook::fsutil::write_dir_atomic_owning(out, &refs, ours)
        .with_context(|| format!("--out {}", out.display()))?;
    let bad = report
        .submissions
        .iter()
        .filter(|s| s.outcome.is_err())
        .count();
    super::println(&format!(
        "graded {} answer files ({bad} malformed) into {}",
        report.submissions.len(),
        out.display()
    ))?;
    Ok(Outcome::Success)
}
