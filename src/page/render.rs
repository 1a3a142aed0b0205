//! Lays out a [`Page`] as Markdown (for the workbook and the terminal) or as a
//! standalone LaTeX document, through the tera templates in `templates/`.
//!
//! Each output format picks its own math delimiters and escaping:
//!
//! | format   | inline math | display math               | text escaping |
//! |----------|-------------|----------------------------|---------------|
//! | Markdown | `$...$`     | `$$` on lines of their own | user text: `\ $ & < >` |
//! | LaTeX    | `\(...\)`   | `\[ ... \]`                | `\ & % $ # _ { } ~ ^` |
//!
//! The page is first turned into a view of strings already written for the format
//! (prose escaped, checks resolved to their records, numbers formatted); the templates
//! only arrange those strings.

use std::sync::OnceLock;

use serde::Serialize;
use tera::{Context, Tera};

use super::{Block, Check, CheckId, Display, Outcome, Page, Prose, tex};

/// An output format for pages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Markdown with `$`-delimited math, as read by the workbook.
    Md,
    /// A standalone LaTeX document that compiles with pdflatex.
    Tex,
}

impl Format {
    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Md => "md",
            Format::Tex => "tex",
        }
    }

    fn prose(self, p: &Prose) -> String {
        match self {
            Format::Md => p.to_markdown(),
            Format::Tex => p.to_tex(),
        }
    }

    /// Display math: in Markdown the body between the template's `$$` lines, in LaTeX the
    /// whole display with its delimiters (see [`tex::display_block`]).
    fn display(self, d: &Display) -> String {
        match self {
            Format::Md => tex::display(d),
            Format::Tex => tex::display_block(d),
        }
    }

    /// A table cell: in Markdown a `|` would end the cell, so it is escaped.
    fn cell(self, p: &Prose) -> String {
        match self {
            Format::Md => p.to_markdown().replace('|', "\\|"),
            Format::Tex => p.to_tex(),
        }
    }
}

/// Errors raised while laying out a page.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("template '{template}': {message}")]
    Template { template: String, message: String },
    /// A step names a check the page holds no record of (a defect of the producer).
    #[error("page '{page}': a step shows check {id:?}, which the page does not record")]
    MissingCheck { page: String, id: CheckId },
}

const TEMPLATES: &[(&str, &str)] = &[
    ("page.md", include_str!("../../templates/page.md.tera")),
    ("page.tex", include_str!("../../templates/page.tex.tera")),
    (
        "preamble.tex",
        include_str!("../../templates/preamble.tex.tera"),
    ),
    (
        "moodle.xml",
        include_str!("../../templates/moodle.xml.tera"),
    ),
];

fn tera() -> &'static Tera {
    static TERA: OnceLock<Tera> = OnceLock::new();
    TERA.get_or_init(|| {
        let mut tera = Tera::default();
        tera.autoescape_on(vec![]);
        // The templates are compiled into the binary; a broken one is a build defect
        // caught by the test suite, not a user error.
        tera.add_raw_templates(TEMPLATES.iter().copied())
            .expect("embedded templates parse");
        tera
    })
}

/// Renders one of the embedded templates with `ctx` (also used by other producers'
/// layouts, e.g. the LaTeX preamble of exercise sheets).
pub fn render_template(name: &str, ctx: &Context) -> Result<String, RenderError> {
    tera().render(name, ctx).map_err(|e| RenderError::Template {
        template: name.to_owned(),
        message: error_chain(&e),
    })
}

/// The LaTeX preamble shared by every `.tex` output, up to `\begin{document}`;
/// `title` is already LaTeX.
pub fn tex_preamble(title: &str) -> Result<String, RenderError> {
    let mut ctx = Context::new();
    ctx.insert("title", title);
    render_template("preamble.tex", &ctx)
}

#[derive(Serialize)]
struct CheckView {
    exact: bool,
    what: String,
    rel_error: String,
    tolerance: String,
    /// What was found, for checks that are not a comparison (shown instead of the error).
    found: Option<String>,
}

#[derive(Serialize)]
struct StepView {
    number: usize,
    math: String,
    why: String,
    checks: Vec<CheckView>,
}

#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum BlockView {
    Prose {
        text: String,
    },
    Math {
        math: String,
    },
    Table {
        header: Vec<String>,
        rows: Vec<Vec<String>>,
        columns: usize,
    },
    /// A run of consecutive steps (LaTeX puts them in one `enumerate`).
    Steps {
        steps: Vec<StepView>,
        /// The number of the step before the first one of the run.
        before: usize,
    },
    Answer {
        label: String,
        solution: Option<String>,
    },
    List {
        items: Vec<String>,
    },
    Verified {
        checks: Vec<CheckView>,
    },
}

#[derive(Serialize)]
struct SectionView {
    title: String,
    intro: Option<String>,
    blocks: Vec<BlockView>,
}

#[derive(Serialize)]
struct PageView {
    title: String,
    statement: String,
    sections: Vec<SectionView>,
    note: Option<String>,
    /// A whole page (with its title) rather than a fragment inside a book chapter.
    standalone: bool,
    n_checks: usize,
    max_rel_error: String,
}

fn check_view(format: Format, c: &Check) -> CheckView {
    let what = format.prose(&c.what);
    match c.outcome {
        Outcome::Exact => CheckView {
            exact: true,
            what,
            rel_error: String::new(),
            tolerance: String::new(),
            found: None,
        },
        Outcome::Agree { points } => CheckView {
            exact: false,
            what: format!("{what} at {points} random points"),
            rel_error: String::new(),
            tolerance: String::new(),
            found: Some("the exact and the numeric answers agree".to_owned()),
        },
        Outcome::Positive { points, min } => CheckView {
            exact: false,
            what: format!("{what} at {points} random points"),
            rel_error: String::new(),
            tolerance: String::new(),
            found: Some(format.prose(&Prose::trusted(&format!(
                "smallest value ${}$",
                tex::num(min)
            )))),
        },
        Outcome::Numeric {
            points,
            max_rel_err,
            tol,
        } => CheckView {
            exact: false,
            what: if points > 1 {
                format!("{what} at {points} random points")
            } else {
                what
            },
            rel_error: tex::sci(max_rel_err),
            tolerance: tex::sci(tol),
            found: None,
        },
    }
}

fn view(page: &Page, format: Format, standalone: bool) -> Result<PageView, RenderError> {
    // The records of the checks `ids`, counted as shown; a missing record is an error.
    let resolve = |ids: &[CheckId],
                   shown: &mut usize,
                   max_rel: &mut f64|
     -> Result<Vec<CheckView>, RenderError> {
        ids.iter()
            .map(|id| {
                let c = page.check(*id).ok_or_else(|| RenderError::MissingCheck {
                    page: page.id.clone(),
                    id: *id,
                })?;
                *shown += 1;
                *max_rel = max_rel.max(c.max_rel_err());
                Ok(check_view(format, c))
            })
            .collect()
    };
    let mut sections = Vec::new();
    let mut shown = 0usize;
    let mut max_rel: f64 = 0.0;
    for s in &page.sections {
        let mut number = 0;
        let mut blocks = Vec::new();
        for b in &s.blocks {
            let bv = match b {
                Block::Prose { text } => BlockView::Prose {
                    text: format.prose(text),
                },
                Block::Math { math } => BlockView::Math {
                    math: format.display(math),
                },
                Block::Table { table } => BlockView::Table {
                    header: table.header.iter().map(|p| format.cell(p)).collect(),
                    rows: table
                        .rows
                        .iter()
                        .map(|r| r.iter().map(|p| format.cell(p)).collect())
                        .collect(),
                    columns: table.header.len(),
                },
                Block::Step { step } => {
                    number += 1;
                    let checks = resolve(&step.checks, &mut shown, &mut max_rel)?;
                    let sv = StepView {
                        number,
                        math: format.display(&step.math),
                        why: format.prose(&step.why),
                        checks,
                    };
                    if let Some(BlockView::Steps { steps, .. }) = blocks.last_mut() {
                        steps.push(sv);
                        continue;
                    }
                    BlockView::Steps {
                        steps: vec![sv],
                        before: number - 1,
                    }
                }
                Block::Answer { slot } => BlockView::Answer {
                    label: format.prose(&slot.label),
                    solution: slot.solution.as_ref().map(|d| format.display(d)),
                },
                Block::List { items } => BlockView::List {
                    items: items.iter().map(|p| format.prose(p)).collect(),
                },
                Block::Verified { checks } => BlockView::Verified {
                    checks: resolve(checks, &mut shown, &mut max_rel)?,
                },
            };
            blocks.push(bv);
        }
        sections.push(SectionView {
            title: format.prose(&s.title),
            intro: s.intro.as_ref().map(|p| format.prose(p)),
            blocks,
        });
    }
    Ok(PageView {
        title: format.prose(&page.title),
        statement: format.prose(&page.statement),
        sections,
        note: page.note.as_ref().map(|p| format.prose(p)),
        standalone,
        n_checks: shown,
        max_rel_error: tex::sci(max_rel),
    })
}

/// Lays out `page` in `format`. `standalone` adds the title (Markdown) or makes a
/// complete document (LaTeX; always standalone).
pub fn render(page: &Page, format: Format, standalone: bool) -> Result<String, RenderError> {
    let v = view(page, format, standalone)?;
    let name = match format {
        Format::Md => "page.md",
        Format::Tex => "page.tex",
    };
    let ctx = Context::from_serialize(&v).map_err(|e| RenderError::Template {
        template: name.to_owned(),
        message: e.to_string(),
    })?;
    let text = tidy(&render_template(name, &ctx)?);
    Ok(match format {
        Format::Tex => wrap_long_lines(&text, 200),
        Format::Md => text,
    })
}

/// Breaks lines longer than `width` at spaces. TeX reads a line end as a space, so the
/// document means the same, and pdflatex's input buffer is never exceeded by long
/// formulas.
pub fn wrap_long_lines(text: &str, width: usize) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / width);
    for line in text.lines() {
        let mut len = 0;
        for (k, word) in line.split(' ').enumerate() {
            if k > 0 {
                if len + word.len() >= width && len > 0 {
                    out.push('\n');
                    len = 0;
                } else {
                    out.push(' ');
                    len += 1;
                }
            }
            out.push_str(word);
            len += word.len();
        }
        out.push('\n');
    }
    out
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut msg = e.to_string();
    let mut src = e.source();
    while let Some(s) = src {
        msg.push_str(": ");
        msg.push_str(&s.to_string());
        src = s.source();
    }
    msg
}

/// Collapses runs of blank lines left by template control flow and ends with one newline.
pub fn tidy(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut blank = 0;
    for line in text.lines() {
        let line = line.trim_end();
        if line.is_empty() {
            blank += 1;
            if blank > 1 {
                continue;
            }
        } else {
            blank = 0;
        }
        out.push_str(line);
        out.push('\n');
    }
    let trimmed = out.trim_matches('\n');
    format!("{trimmed}\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::page::{Comparison, Page};

    fn sample() -> Page {
        let mut p = Page::new(
            "t",
            Prose::plain("A <b>title</b> & 50%"),
            Prose::user("Show $x = 1$."),
        );
        p.section("One", Some("Intro with $y$."));
        p.step(Display::tex("a = b"), "Because.");
        p.checked_step(
            Display::tex("1 = 1"),
            "Checked.",
            Comparison::new("one against one", &[1.0], &[1.0], 1.0, 1e-9),
        )
        .unwrap();
        p
    }

    #[test]
    fn markdown_and_latex_layouts() {
        let p = sample();
        let md = render(&p, Format::Md, true).unwrap();
        assert!(
            md.starts_with("# A &lt;b&gt;title&lt;/b&gt; &amp; 50%\n"),
            "{md}"
        );
        assert!(md.contains("**Step 2.** Checked."), "{md}");
        assert!(
            md.contains("> ✔ Checked numerically: one against one"),
            "{md}"
        );
        let tex = render(&p, Format::Tex, true).unwrap();
        assert!(tex.contains("\\title{A <b>title</b> \\& 50\\%}"), "{tex}");
        assert!(tex.contains("\\emph{Checked numerically:}"), "{tex}");
        assert!(tex.trim_end().ends_with("\\end{document}"));
    }

    #[test]
    fn a_step_naming_an_unrecorded_check_is_an_error() {
        let mut p = sample();
        p.step_checked_by(Display::tex("x"), "y", vec![CheckId::Local(7)]);
        assert!(matches!(
            render(&p, Format::Md, true),
            Err(RenderError::MissingCheck { .. })
        ));
    }
}
