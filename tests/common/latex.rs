//! Compiling generated LaTeX with pdflatex and reading its log: the documents must
//! compile, and no line may stick out of the text block by more than [`OVERFULL_PT`].
#![allow(dead_code)]

use std::path::Path;
use std::process::Command;

/// The largest overfull box tolerated, in points. TeX reports boxes of a fraction of a
/// point that nobody sees; 5 pt (1.8 mm) is where a line visibly enters the margin.
pub const OVERFULL_PT: f64 = 5.0;

/// Whether pdflatex runs here. Without it the test fails, unless DYNBOOK_SKIP_LATEX is
/// set (then `false`: the caller skips the compilation and says so).
pub fn have_pdflatex() -> bool {
    if Command::new("pdflatex").arg("--version").output().is_ok() {
        return true;
    }
    if std::env::var_os("DYNBOOK_SKIP_LATEX").is_some() {
        eprintln!(
            "pdflatex not found: LaTeX compilation skipped because DYNBOOK_SKIP_LATEX is set"
        );
        return false;
    }
    panic!(
        "pdflatex not found: install texlive (scripts/install-test-deps) or set DYNBOOK_SKIP_LATEX=1"
    );
}

/// The overfull boxes of a pdflatex log larger than [`OVERFULL_PT`]: (points, the log's
/// line). An `\hbox` too wide is a line sticking into the margin; a `\vbox` too high is a
/// page whose material runs off its bottom (a display taller than the page that TeX
/// could not break), which is lost on paper just the same.
pub fn overfull(log: &str) -> Vec<(f64, String)> {
    log.lines()
        .filter_map(|l| {
            let pt = if let Some(rest) = l.strip_prefix("Overfull \\hbox (") {
                rest.split("pt too wide").next()?
            } else {
                l.strip_prefix("Overfull \\vbox (")?
                    .split("pt too high")
                    .next()?
            };
            let pt: f64 = pt.parse().ok()?;
            (pt > OVERFULL_PT).then(|| (pt, l.to_owned()))
        })
        .collect()
}

/// Compiles `file` in `dir` once and panics, naming the file, when pdflatex fails or a
/// line is overfull by more than [`OVERFULL_PT`].
pub fn compile_and_check(dir: &Path, file: &str) {
    let o = Command::new("pdflatex")
        .current_dir(dir)
        .args(["-interaction=nonstopmode", "-halt-on-error", file])
        .output()
        .expect("pdflatex runs");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{file}: pdflatex failed:\n{}",
        &out[out.len().saturating_sub(2000)..]
    );
    let stem = file.strip_suffix(".tex").unwrap_or(file);
    let log = std::fs::read_to_string(dir.join(format!("{stem}.log"))).unwrap_or_default();
    let bad = overfull(&log);
    assert!(
        bad.is_empty(),
        "{file}: {} box(es) outside the text block by more than {OVERFULL_PT} pt: {:?}",
        bad.len(),
        bad
    );
}
