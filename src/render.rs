//! Page layout: turns plain-data derivations into Markdown (for the mdBook and the
//! terminal) or a standalone LaTeX document, through the tera templates in
//! `templates/`.
//!
//! Each output format picks its own math delimiters and escaping:
//!
//! | format   | inline math | display math                          | text escaping |
//! |----------|-------------|---------------------------------------|---------------|
//! | Markdown | `$...$`     | `$$` on lines of their own            | none          |
//! | LaTeX    | `\(...\)`   | `\[ ... \]`                           | `\ & % $ # _ { } ~ ^` |
//!
//! Prose in derivations marks inline math with `$...$`; the filters `prose_md` and
//! `prose_tex` translate it. Templates never compute anything.

use std::collections::HashMap;
use std::sync::OnceLock;

use serde::Serialize;
use tera::{Context, Tera, Value};

use crate::derivation::Derivation;

/// An output format for pages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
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
}

/// Errors raised while laying out a page.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("template '{template}': {message}")]
    Template { template: String, message: String },
}

const TEMPLATES: &[(&str, &str)] = &[
    (
        "derivation.md",
        include_str!("../templates/derivation.md.tera"),
    ),
    (
        "derivation.tex",
        include_str!("../templates/derivation.tex.tera"),
    ),
    ("macros.tex", include_str!("../templates/macros.tex.tera")),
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
        tera.register_filter("prose_md", filter(prose_md));
        tera.register_filter("prose_tex", filter(prose_tex));
        tera.register_filter("sci", sci_filter);
        tera
    })
}

fn filter(f: fn(&str) -> String) -> impl tera::Filter {
    move |value: &Value, _: &HashMap<String, Value>| -> tera::Result<Value> {
        let s = value
            .as_str()
            .ok_or_else(|| tera::Error::msg("prose filter expects a string"))?;
        Ok(Value::String(f(s)))
    }
}

fn sci_filter(value: &Value, _: &HashMap<String, Value>) -> tera::Result<Value> {
    let x = value
        .as_f64()
        .ok_or_else(|| tera::Error::msg("sci filter expects a number"))?;
    Ok(Value::String(sci(x)))
}

/// A small number in LaTeX scientific notation with two significant digits, e.g.
/// `2.2 \cdot 10^{-16}`; zero prints as `0`.
pub fn sci(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        return "\\infty".to_owned();
    }
    let s = format!("{:.1e}", x);
    match s.split_once('e') {
        Some((m, e)) => {
            let m = m.trim_end_matches(".0");
            if e == "0" {
                m.to_owned()
            } else if m == "1" {
                format!("10^{{{e}}}")
            } else {
                format!("{m} \\cdot 10^{{{e}}}")
            }
        }
        None => s,
    }
}

/// Splits prose into text and inline-math segments: `(is_math, text)`. An unmatched
/// `$` is treated as text.
pub fn split_math(s: &str) -> Vec<(bool, &str)> {
    let mut out = Vec::new();
    let mut rest = s;
    while let Some(start) = rest.find('$') {
        match rest[start + 1..].find('$') {
            Some(len) => {
                if start > 0 {
                    out.push((false, &rest[..start]));
                }
                out.push((true, &rest[start + 1..start + 1 + len]));
                rest = &rest[start + 2 + len..];
            }
            None => break,
        }
    }
    if !rest.is_empty() {
        out.push((false, rest));
    }
    out
}

/// Prose for Markdown: math stays between `$` signs for the book's preprocessor.
pub fn prose_md(s: &str) -> String {
    s.trim().to_owned()
}

/// Prose for LaTeX: text is escaped, math goes between `\(` and `\)`.
pub fn prose_tex(s: &str) -> String {
    split_math(s.trim())
        .into_iter()
        .map(|(math, part)| {
            if math {
                format!("\\({part}\\)")
            } else {
                escape_tex(part)
            }
        })
        .collect()
}

/// Escapes LaTeX's special characters in running text.
pub fn escape_tex(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            _ => out.push(c),
        }
    }
    out
}

#[derive(Serialize)]
struct Page<'a> {
    d: &'a Derivation,
    /// A whole page (with its title) rather than a fragment inside a book chapter.
    standalone: bool,
    n_checks: usize,
    max_rel_error: f64,
}

/// Lays out a derivation in `format`. `standalone` adds the title (Markdown) or makes
/// a complete document (LaTeX; always standalone).
pub fn render(d: &Derivation, format: Format, standalone: bool) -> Result<String, RenderError> {
    let page = Page {
        d,
        standalone,
        n_checks: d.checks().count(),
        max_rel_error: d.checks().map(|c| c.rel_error).fold(0.0, f64::max),
    };
    let name = match format {
        Format::Md => "derivation.md",
        Format::Tex => "derivation.tex",
    };
    let ctx = Context::from_serialize(&page).map_err(|e| RenderError::Template {
        template: name.to_owned(),
        message: e.to_string(),
    })?;
    let text = tera()
        .render(name, &ctx)
        .map_err(|e| RenderError::Template {
            template: name.to_owned(),
            message: error_chain(&e),
        })?;
    let text = tidy(&text);
    Ok(match format {
        Format::Tex => wrap_long_lines(&text, 200),
        Format::Md => text,
    })
}

/// Breaks lines longer than `width` at spaces. TeX reads a line end as a space, so the
/// document means the same, and pdflatex's input buffer (200 000 characters a line)
/// is never exceeded by long formulas.
fn wrap_long_lines(text: &str, width: usize) -> String {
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
fn tidy(text: &str) -> String {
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

    #[test]
    fn math_segments() {
        assert_eq!(
            split_math("a $x$ b $y"),
            vec![(false, "a "), (true, "x"), (false, " b $y")]
        );
    }

    #[test]
    fn tex_prose_escapes_text_not_math() {
        assert_eq!(prose_tex("50% of $m_2$"), "50\\% of \\(m_2\\)");
    }

    #[test]
    fn sci_format() {
        assert_eq!(sci(2.22e-16), "2.2 \\cdot 10^{-16}");
        assert_eq!(sci(0.0), "0");
    }
}
