//! LaTeX math to MathML, at build time, with pulldown-latex.

use pulldown_cmark::{Event, Options, Parser};
use pulldown_latex::config::DisplayMode;
use pulldown_latex::{RenderConfig, Storage, push_mathml};

/// A formula that pulldown-latex could not parse.
#[derive(Debug, thiserror::Error)]
#[error("math `{tex}` does not render: {message}")]
pub struct MathError {
    pub tex: String,
    pub message: String,
}

/// Converts one LaTeX formula to a `<math>` element (block display when `display`).
/// Errors in the formula are reported, never rendered in red.
pub fn latex_to_mathml(tex: &str, display: bool) -> Result<String, MathError> {
    let storage = Storage::new();
    let events: Vec<_> = pulldown_latex::Parser::new(tex, &storage).collect();
    if let Some(Err(e)) = events.iter().find(|e| e.is_err()) {
        return Err(MathError {
            tex: tex.trim().to_owned(),
            message: e.to_string().lines().next().unwrap_or("").to_owned(),
        });
    }
    let config = RenderConfig {
        display_mode: if display {
            DisplayMode::Block
        } else {
            DisplayMode::Inline
        },
        ..RenderConfig::default()
    };
    let mut out = String::new();
    push_mathml(&mut out, events.into_iter(), config).map_err(|e| MathError {
        tex: tex.trim().to_owned(),
        message: e.to_string(),
    })?;
    // pulldown-latex 0.8 writes the no-break space of `~` as an escaped entity.
    let out = out.replace("&amp;nbsp;", "\u{a0}");
    // `display="inline"` is MathML's default for <math>: dropping it keeps the meaning
    // and saves 17 bytes per formula (a page of exercises has hundreds).
    let out = match out.strip_prefix("<math display=\"inline\">") {
        Some(rest) => format!("<math>{rest}"),
        None => out,
    };
    Ok(protect_from_markdown(&script_bases(&out)))
}

/// pulldown-latex 0.8 sets an operator name after other math as `<mspace/><mi>cos</mi>`
/// and, given a script (`\cos^2\varphi`), puts both into the `<msup>`: three children,
/// so the browser shows the thin space as the base and "cos" raised with the 2. This
/// moves the space in front of the script element, leaving `<msup><mi>cos</mi>..`.
fn script_bases(mathml: &str) -> String {
    let mut out = String::with_capacity(mathml.len());
    let mut rest = mathml;
    while let Some(k) = rest.find("<ms") {
        out.push_str(&rest[..k]);
        rest = &rest[k..];
        let open = ["<msup>", "<msub>", "<msubsup>"]
            .into_iter()
            .find(|t| rest.starts_with(t));
        let moved = open.and_then(|t| {
            let after = rest[t.len()..].strip_prefix("<mspace")?;
            let end = after.find("/>")? + 2;
            after[end..].starts_with("<mi>").then(|| {
                (
                    t,
                    format!("<mspace{}", &after[..end]),
                    t.len() + "<mspace".len() + end,
                )
            })
        });
        match moved {
            Some((tag, space, used)) => {
                out.push_str(&space);
                out.push_str(tag);
                rest = &rest[used..];
            }
            None => {
                out.push_str("<ms");
                rest = &rest[3..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// Replaces, outside tags, the characters Markdown would act on by character
/// references, and folds newlines, so that the MathML survives the Markdown renderer
/// that mdBook runs after the preprocessors.
fn protect_from_markdown(html: &str) -> String {
    let mut out = String::with_capacity(html.len() + 16);
    let mut in_tag = false;
    for c in html.chars() {
        match c {
            '<' => {
                in_tag = true;
                out.push(c);
            }
            '>' => {
                in_tag = false;
                out.push(c);
            }
            '\n' | '\r' => out.push(' '),
            '*' | '_' | '\\' | '`' | '[' | ']' | '$' | '~' | '|' | '{' | '}' | '#' | '!'
                if !in_tag =>
            {
                out.push_str(&format!("&#{};", c as u32));
            }
            _ => out.push(c),
        }
    }
    out
}

/// Converts every `$...$` and `$$...$$` formula of a Markdown text to MathML, leaving
/// everything else (code blocks and spans included) byte for byte as it was.
pub fn markdown_math_to_mathml(markdown: &str) -> Result<String, MathError> {
    let mut out = String::with_capacity(markdown.len() * 2);
    let mut last = 0;
    let parser = Parser::new_ext(markdown, Options::ENABLE_MATH | Options::ENABLE_TABLES);
    for (event, range) in parser.into_offset_iter() {
        let (tex, display) = match event {
            Event::InlineMath(t) => (t, false),
            Event::DisplayMath(t) => (t, true),
            Event::Text(_) => {
                check_no_stray_dollar(markdown, range.clone())?;
                continue;
            }
            _ => continue,
        };
        if range.start < last {
            continue;
        }
        out.push_str(&markdown[last..range.start]);
        out.push_str(&latex_to_mathml(&tex, display)?);
        last = range.end;
    }
    out.push_str(&markdown[last..]);
    Ok(out)
}

/// A `$` left in running text means a formula whose delimiters did not match (for
/// instance unbalanced braces inside it); a literal dollar is written `\$`.
fn check_no_stray_dollar(markdown: &str, range: std::ops::Range<usize>) -> Result<(), MathError> {
    let bytes = markdown.as_bytes();
    for i in range {
        if bytes[i] == b'$' && (i == 0 || bytes[i - 1] != b'\\') {
            let source = markdown;
            let start = source[..i]
                .char_indices()
                .rev()
                .nth(20)
                .map_or(0, |(k, _)| k);
            return Err(MathError {
                tex: source[start..].chars().take(50).collect::<String>().trim().to_owned(),
                message: "unmatched `$` (check the braces inside the formula; write `\\$` for a literal dollar)".to_owned(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_and_display_become_mathml() {
        let md = "Mass $m_2$ and\n\n$$\nI = I_c + m S^T(r) S(r)\n$$\n\n`$not math$`\n";
        let html = markdown_math_to_mathml(md).unwrap();
        assert!(html.contains("<math"), "{html}");
        assert!(html.contains("display=\"block\""), "{html}");
        assert!(html.contains("`$not math$`"), "{html}");
        assert!(!html.contains("$m_2$"));
    }

    #[test]
    fn tie_becomes_a_no_break_space() {
        let html = latex_to_mathml("1~\\mathrm{J}", false).unwrap();
        assert!(!html.contains("&amp;nbsp;"), "{html}");
        assert!(html.contains('\u{a0}'), "{html}");
    }

    #[test]
    fn an_operator_name_with_a_power_is_the_base_of_its_script() {
        for (tex, name) in [
            ("\\int_0^{2\\pi} \\cos^2\\varphi \\, d\\varphi", "cos"),
            ("a \\sin^2 q_2", "sin"),
            ("m \\cos^2 q_2 + \\sin_{k}^2 x", "cos"),
            ("\\cos^2\\varphi", "cos"),
        ] {
            let html = latex_to_mathml(tex, true).unwrap();
            for tag in ["<msup>", "<msub>", "<msubsup>"] {
                assert!(!html.contains(&format!("{tag}<mspace")), "{tex}: {html}");
            }
            assert!(
                html.contains(&format!("<msup><mi>{name}</mi><mn>2</mn></msup>")),
                "{tex}: {html}"
            );
        }
        // Scripts that never had the space are left as they were.
        let plain = latex_to_mathml("x^2 + {}^0 R_1", false).unwrap();
        assert!(
            plain.contains("<msup><mi>x</mi><mn>2</mn></msup>"),
            "{plain}"
        );
    }

    #[test]
    fn unmatched_dollar_is_an_error() {
        assert!(markdown_math_to_mathml("a $\\frac{1}{$ b").is_err());
        assert!(markdown_math_to_mathml("costs \\$5").is_ok());
    }

    #[test]
    fn broken_latex_is_an_error() {
        assert!(latex_to_mathml("\\frac{1}{", false).is_err());
        assert!(latex_to_mathml("\\notacommand x", false).is_err());
    }
}
