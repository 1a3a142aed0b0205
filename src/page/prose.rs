//! Running text with inline math, typed by where it comes from.
//!
//! | part | comes from | Markdown | LaTeX | HTML |
//! |---|---|---|---|---|
//! | [`Inline::Text`] | dynbook's own code | as is (may use Markdown) | escaped | escaped |
//! | [`Inline::User`] | a user file | `\ $ & < >` escaped | escaped | escaped |
//! | [`Inline::Math`] | code, or user math that passed [`is_safe_math`] | `$…$` | `\(…\)` | `\(…\)` escaped |
//!
//! User math (between `$` signs in a homework statement, say) is kept as math only when
//! its braces balance and every command is on the whitelist [`SAFE_COMMANDS`] (and every
//! environment on [`SAFE_ENVIRONMENTS`]); anything else — `\input`, `\write18`,
//! `\openout`, `^^` character codes, `%` comments — is printed literally as text,
//! escaped, so a student's file can neither read nor write files through a page.

use serde::Serialize;

/// A piece of running text.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", content = "text", rename_all = "snake_case")]
pub enum Inline {
    /// Text written by dynbook's own code.
    Text(String),
    /// Text from a user file: escaped for every format.
    User(String),
    /// Inline math (LaTeX, without delimiters).
    Math(String),
    /// A code span of dynbook's own text (an answer-slot name, a command).
    Code(String),
    /// Strong emphasis of dynbook's own text (`**Key.**`).
    Strong(String),
}

/// Running text: a sequence of text and inline-math parts.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct Prose(pub Vec<Inline>);

impl Prose {
    /// dynbook's own prose: inline math between `$` signs, code spans between
    /// backticks and strong emphasis between `**` (an unmatched delimiter stays text).
    pub fn trusted(s: &str) -> Prose {
        let mut out = Vec::new();
        for (math, part) in split_math(s) {
            if math {
                out.push(Inline::Math(part.to_owned()));
            } else {
                split_spans(part, &mut out);
            }
        }
        Prose(out)
    }

    /// Text from a user file, with no math at all.
    pub fn plain(s: &str) -> Prose {
        if s.is_empty() {
            Prose::default()
        } else {
            Prose(vec![Inline::User(s.to_owned())])
        }
    }

    /// Text from a user file with inline math between `$` signs: math that passes
    /// [`is_safe_math`] is kept, anything else (with its dollars) becomes text.
    pub fn user(s: &str) -> Prose {
        Prose(
            split_math(s)
                .into_iter()
                .map(|(math, part)| {
                    if math && is_safe_math(part) {
                        Inline::Math(part.to_owned())
                    } else if math {
                        Inline::User(format!("${part}$"))
                    } else {
                        Inline::User(part.to_owned())
                    }
                })
                .collect(),
        )
    }

    /// Appends `other`.
    pub fn then(mut self, other: Prose) -> Prose {
        self.0.extend(other.0);
        self
    }

    /// No text at all.
    pub fn is_empty(&self) -> bool {
        self.0.iter().all(|p| match p {
            Inline::Text(s)
            | Inline::User(s)
            | Inline::Math(s)
            | Inline::Code(s)
            | Inline::Strong(s) => s.is_empty(),
        })
    }

    /// The text with `$` around math, as dynbook's prose is written (for JSON and
    /// plain-text outputs; user text is given as it was read).
    pub fn source(&self) -> String {
        self.0
            .iter()
            .map(|p| match p {
                Inline::Text(s) | Inline::User(s) => s.clone(),
                Inline::Math(m) => format!("${m}$"),
                Inline::Code(c) => format!("`{c}`"),
                Inline::Strong(t) => format!("**{t}**"),
            })
            .collect()
    }

    /// Markdown for the workbook: math between `$` for the book's preprocessor.
    pub fn to_markdown(&self) -> String {
        let s: String = self
            .0
            .iter()
            .map(|p| match p {
                Inline::Text(s) => s.clone(),
                Inline::User(s) => escape_markdown(s),
                Inline::Math(m) => format!("${m}$"),
                Inline::Code(c) => format!("`{c}`"),
                Inline::Strong(t) => format!("**{t}**"),
            })
            .collect();
        s.trim().to_owned()
    }

    /// LaTeX: text escaped, math between `\(` and `\)`.
    pub fn to_tex(&self) -> String {
        let s: String = self
            .0
            .iter()
            .map(|p| match p {
                Inline::Text(s) | Inline::User(s) => super::tex::escape(s),
                Inline::Math(m) => format!("\\({m}\\)"),
                Inline::Code(c) => format!("\\texttt{{{}}}", super::tex::escape(c)),
                Inline::Strong(t) => format!("\\textbf{{{}}}", super::tex::escape(t)),
            })
            .collect();
        s.trim().to_owned()
    }

    /// HTML: text escaped, math between `\(` and `\)` (as Moodle's MathJax filter reads it).
    pub fn to_html(&self) -> String {
        let s: String = self
            .0
            .iter()
            .map(|p| match p {
                Inline::Text(s) | Inline::User(s) => escape_html(s),
                Inline::Math(m) => format!("\\({}\\)", escape_html(m)),
                Inline::Code(c) => format!("<code>{}</code>", escape_html(c)),
                Inline::Strong(t) => format!("<strong>{}</strong>", escape_html(t)),
            })
            .collect();
        s.trim().to_owned()
    }
}

/// Splits text into text and inline-math segments: `(is_math, text)`. An unmatched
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

/// Splits dynbook's own text into plain text, `code` spans and `**strong**` spans.
fn split_spans(s: &str, out: &mut Vec<Inline>) {
    let mut rest = s;
    let mut text = String::new();
    while !rest.is_empty() {
        if let Some(body) = rest.strip_prefix("**")
            && let Some(end) = body.find("**")
        {
            flush(&mut text, out);
            out.push(Inline::Strong(body[..end].to_owned()));
            rest = &body[end + 2..];
            continue;
        }
        if let Some(body) = rest.strip_prefix('`')
            && let Some(end) = body.find('`')
        {
            flush(&mut text, out);
            out.push(Inline::Code(body[..end].to_owned()));
            rest = &body[end + 1..];
            continue;
        }
        let c = rest.chars().next().unwrap_or(' ');
        text.push(c);
        rest = &rest[c.len_utf8()..];
    }
    flush(&mut text, out);
}

fn flush(text: &mut String, out: &mut Vec<Inline>) {
    if !text.is_empty() {
        out.push(Inline::Text(std::mem::take(text)));
    }
}

/// Escapes user text for Markdown read by the workbook: a backslash and a dollar (which
/// would start a formula) are backslash-escaped; `&`, `<` and `>` become entities, so no
/// raw HTML reaches the page.
pub fn escape_markdown(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '$' => out.push_str("\\$"),
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            // No link or image syntax from user text: `[x](javascript:...)` stays text.
            '[' => out.push_str("\\["),
            ']' => out.push_str("\\]"),
            c if c.is_control() && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Escapes text for HTML element content and attribute values.
pub fn escape_html(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// The LaTeX commands allowed in math from user files besides the Greek letters
/// ([`crate::symbolic::GREEK`]): symbols, fonts, accents,
/// fractions, roots, operators, spacing and delimiters. None of them reads or writes a
/// file, defines a macro or changes category codes.
pub const SAFE_COMMANDS: &[&str] = &[
    // Fractions, roots, accents, fonts.
    "frac",
    "tfrac",
    "dfrac",
    "sqrt",
    "dot",
    "ddot",
    "hat",
    "bar",
    "tilde",
    "vec",
    "overline",
    "underline",
    "mathrm",
    "mathbf",
    "mathit",
    "mathcal",
    "boldsymbol",
    "text",
    "operatorname",
    // Operators and functions.
    "sin",
    "cos",
    "tan",
    "cot",
    "arcsin",
    "arccos",
    "arctan",
    "atan",
    "sinh",
    "cosh",
    "tanh",
    "exp",
    "log",
    "ln",
    "det",
    "tr",
    "min",
    "max",
    "sup",
    "inf",
    "lim",
    "sum",
    "prod",
    "int",
    "iint",
    "oint",
    "partial",
    "nabla",
    "cdot",
    "cdots",
    "ldots",
    "dots",
    "vdots",
    "ddots",
    "times",
    "div",
    "pm",
    "mp",
    "circ",
    "ast",
    "star",
    "otimes",
    "oplus",
    "wedge",
    // Relations and arrows.
    "le",
    "leq",
    "ge",
    "geq",
    "ne",
    "neq",
    "approx",
    "equiv",
    "sim",
    "simeq",
    "propto",
    "in",
    "notin",
    "subset",
    "subseteq",
    "succ",
    "prec",
    "succeq",
    "preceq",
    "to",
    "rightarrow",
    "leftarrow",
    "Rightarrow",
    "Leftarrow",
    "iff",
    "mapsto",
    "perp",
    "parallel",
    "infty",
    "forall",
    "exists",
    "mid",
    // Delimiters and spacing.
    "left",
    "right",
    "big",
    "Big",
    "bigg",
    "Bigg",
    "langle",
    "rangle",
    "lVert",
    "rVert",
    "lvert",
    "rvert",
    "lbrace",
    "rbrace",
    "vert",
    "Vert",
    "quad",
    "qquad",
    "begin",
    "end",
    "hline",
    "prime",
];

/// The environments allowed in math from user files.
pub const SAFE_ENVIRONMENTS: &[&str] = &[
    "pmatrix", "bmatrix", "vmatrix", "matrix", "aligned", "cases", "array",
];

/// Whether `math` (LaTeX, without delimiters) may be printed as math: balanced braces,
/// every command on [`SAFE_COMMANDS`], every environment on [`SAFE_ENVIRONMENTS`], no
/// `%` comment, no `^^` character code, no `#` parameter and no control character.
pub fn is_safe_math(math: &str) -> bool {
    let b = math.as_bytes();
    let mut depth = 0i64;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                if depth < 0 {
                    return false;
                }
            }
            b'%' | b'#' => return false,
            b'^' if b.get(i + 1) == Some(&b'^') => return false,
            c if c.is_ascii_control() => return false,
            b'\\' => {
                let start = i + 1;
                let mut end = start;
                while end < b.len() && b[end].is_ascii_alphabetic() {
                    end += 1;
                }
                if end == start {
                    // A control symbol: `\\`, `\,`, `\{`, ... (one character).
                    match b.get(start) {
                        Some(c) if b"\\,;:! {}|&_".contains(c) => {
                            i = start + 1;
                            continue;
                        }
                        _ => return false,
                    }
                }
                let name = &math[start..end];
                if !SAFE_COMMANDS.contains(&name) && !crate::symbolic::GREEK.contains(&name) {
                    return false;
                }
                if name == "begin" || name == "end" {
                    let Some(rest) = math[end..].strip_prefix('{') else {
                        return false;
                    };
                    let Some(close) = rest.find('}') else {
                        return false;
                    };
                    if !SAFE_ENVIRONMENTS.contains(&&rest[..close]) {
                        return false;
                    }
                    i = end + 1 + close + 1;
                    continue;
                }
                i = end;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    depth == 0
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
        assert_eq!(
            Prose::trusted("50% of $m_2$").to_tex(),
            "50\\% of \\(m_2\\)"
        );
    }

    #[test]
    fn course_math_is_safe() {
        for m in [
            "J_c = \\int_B r\\,r^T dm",
            "\\frac12\\,\\mathrm{tr}\\{S(\\omega)\\,J_c\\,S^T(\\omega)\\}",
            "I'_{zz} = I_{zz} + m(h/2)^2",
            "\\begin{pmatrix} a & b \\\\ c & d \\end{pmatrix}",
        ] {
            assert!(is_safe_math(m), "{m}");
        }
    }

    #[test]
    fn dangerous_math_is_not() {
        for m in [
            "\\input{/etc/passwd}",
            "\\openout1=x",
            "\\write18{ls}",
            "x^^5cinput",
            "a % comment",
            "\\def\\x{1}",
            "\\begin{filecontents}",
            "{",
            "}{",
            "\\csname input\\endcsname",
            "\\catcode`\\@=11",
        ] {
            assert!(!is_safe_math(m), "{m}");
        }
    }

    #[test]
    fn user_math_that_is_not_safe_becomes_escaped_text() {
        let p = Prose::user("x $\\input{/etc/passwd}$ and $m_1$");
        let tex = p.to_tex();
        assert!(!tex.contains("\\input"), "{tex}");
        assert!(tex.contains("\\(m_1\\)"), "{tex}");
        let md = p.to_markdown();
        assert!(md.contains("\\$\\\\input"), "{md}");
        assert!(md.ends_with("$m_1$"), "{md}");
    }

    #[test]
    fn user_html_is_escaped_in_markdown_and_html() {
        let p = Prose::plain("<script>alert(1)</script> & co");
        assert_eq!(
            p.to_markdown(),
            "&lt;script&gt;alert(1)&lt;/script&gt; &amp; co"
        );
        assert!(!p.to_html().contains('<'));
    }
}
