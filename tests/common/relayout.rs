//! Old snapshots laid out the way the page layer lays display math out since issue 11
//! (`page::layout`): each display formula of the snapshot, with the old 130-character
//! breaking of `tex::equation` undone, goes through `page::tex::display`. Every other
//! byte of the snapshot is compared as it was.
#![allow(dead_code)]

use dynbook::page::{Display, tex};

/// One old display formula, joined back if the old `equation` had broken it.
fn relayout_formula(line: &str, tex_document: bool) -> String {
    let joined = match line
        .strip_prefix("\\begin{aligned} ")
        .and_then(|l| l.strip_suffix(" \\end{aligned}"))
    {
        Some(body) if body.contains(" = {} & ") && !body.contains("&=") => body
            .replacen(" = {} & ", " = ", 1)
            .replace(" \\\\ & \\quad ", " "),
        _ => line.to_owned(),
    };
    // Rows the old page had already aligned: in a LaTeX document the same rows as an
    // `align*` display (even a single row).
    let old_rows = joined
        .strip_prefix("\\begin{aligned} ")
        .and_then(|l| l.strip_suffix(" \\end{aligned}"));
    if let (true, Some(body)) = (tex_document, old_rows) {
        let rows = body.split(" \\\\ ").map(str::to_owned).collect();
        return tex::display_block(&Display::tex_rows(rows));
    }
    if joined.contains("\\\\") && joined.starts_with("\\begin{aligned}") {
        return line.to_owned();
    }
    if tex_document {
        tex::display_block(&Display::tex(joined))
    } else {
        tex::display(&Display::tex(joined))
    }
}

/// The two lines that let tall aligned displays break across pages, added to the
/// LaTeX preamble after `amsmath`.
const PREAMBLE_BREAKS: &str = "% Tall aligned displays (long M(q) entries) may break across pages between their rows.\n\\allowdisplaybreaks\n";

/// The two lines issue 11 added to the LaTeX preamble, after `\\date{}`.
const PREAMBLE_ADDED: &str = "% Long inline formulas in prose: let TeX stretch a line rather than push it into the margin.\n\\setlength{\\emergencystretch}{3em}\n";

/// The snapshot `old` with its display formulas (between `$$` lines in Markdown, `\[`
/// and `\]` in LaTeX, where a long formula spans several wrapped lines) laid out anew.
pub fn relayout(old: &str) -> String {
    let mut out = String::new();
    let mut math: Option<Vec<&str>> = None;
    for line in old.split_inclusive('\n') {
        let text = line.strip_suffix('\n').unwrap_or(line);
        match (text.trim(), math.as_mut()) {
            ("$$" | "\\[", None) => {
                math = Some(Vec::new());
                // In LaTeX, `tex::display` writes the delimiters itself (`\[ .. \]` or
                // `align*`), so the old `\[` line is replaced with the formula.
                if text.trim() == "$$" {
                    out.push_str(line);
                }
            }
            (close @ ("$$" | "\\]"), Some(lines)) => {
                if !lines.is_empty() {
                    let f = relayout_formula(&lines.join(" "), close == "\\]");
                    let f = if close == "\\]" {
                        dynbook::page::render::wrap_long_lines(&f, 200)
                    } else {
                        f
                    };
                    out.push_str(f.trim_end_matches('\n'));
                    out.push('\n');
                }
                math = None;
                if close == "$$" {
                    out.push_str(line);
                }
            }
            (_, Some(lines)) => lines.push(text),
            ("\\usepackage{amsmath,amssymb}", None) => {
                out.push_str(line);
                out.push_str(PREAMBLE_BREAKS);
            }
            ("\\date{}", None) => {
                out.push_str(line);
                out.push_str(PREAMBLE_ADDED);
            }
            (_, None) => out.push_str(line),
        }
    }
    out
}
