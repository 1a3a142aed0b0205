//! Labels of a figure: one LaTeX source (the page's notation, `q_{1}`, `\theta`,
//! `d_{c2}`) and the runs of plain and subscript text an SVG writes from it.

use crate::robot::Param;
use crate::symbolic::GREEK;

/// A label: its LaTeX (for the PDF) and its text runs (for the SVG).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Label {
    pub latex: String,
    /// `(text, is_subscript)` in reading order.
    pub runs: Vec<(String, bool)>,
}

/// The Unicode letter of a LaTeX Greek name (`theta` → θ).
fn greek(name: &str) -> Option<char> {
    const LOWER: &str = "αβγδεεζηθϑικλμνξπϖρϱσςτυφφχψω";
    const UPPER: &str = "ΓΔΘΛΞΠΣΥΦΨΩ";
    let k = GREEK.iter().position(|g| *g == name)?;
    let lower: Vec<char> = LOWER.chars().collect();
    let upper: Vec<char> = UPPER.chars().collect();
    match k.checked_sub(lower.len()) {
        None => lower.get(k).copied(),
        Some(u) => upper.get(u).copied(),
    }
}

impl Label {
    /// A label from the small LaTeX subset labels use: letters, digits, `\greek`,
    /// `_x` and `_{...}` (one level), `=`, `.`, `-` and spaces. Anything else is kept
    /// as its characters (an SVG writer escapes them).
    pub fn from_latex(latex: &str) -> Label {
        let mut runs: Vec<(String, bool)> = Vec::new();
        let push = |runs: &mut Vec<(String, bool)>, s: &str, sub: bool| match runs.last_mut() {
            Some((t, b)) if *b == sub => t.push_str(s),
            _ => runs.push((s.to_owned(), sub)),
        };
        let chars: Vec<char> = latex.chars().collect();
        let mut i = 0;
        let mut sub_depth: Option<usize> = None; // brace depth of an open `_{`
        let mut sub_one = false; // `_x`: the next token only
        let mut depth = 0usize;
        while i < chars.len() {
            let c = chars[i];
            let sub = sub_depth.is_some() || sub_one;
            match c {
                '\\' => {
                    let start = i + 1;
                    let mut j = start;
                    while j < chars.len() && chars[j].is_ascii_alphabetic() {
                        j += 1;
                    }
                    let name: String = chars[start..j].iter().collect();
                    match greek(&name) {
                        Some(g) => push(&mut runs, &g.to_string(), sub),
                        None if name.is_empty() => {
                            if let Some(c) = chars.get(j) {
                                push(&mut runs, &c.to_string(), sub);
                                j += 1;
                            }
                        }
                        None => push(&mut runs, &name, sub),
                    }
                    i = j;
                    sub_one = false;
                    continue;
                }
                '_' => {
                    if chars.get(i + 1) == Some(&'{') {
                        depth += 1;
                        sub_depth = Some(depth);
                        i += 2;
                    } else {
                        sub_one = true;
                        i += 1;
                    }
                    continue;
                }
                '{' => depth += 1,
                '}' => {
                    if sub_depth == Some(depth) {
                        sub_depth = None;
                    }
                    depth = depth.saturating_sub(1);
                }
                c => {
                    push(&mut runs, &c.to_string(), sub);
                    sub_one = false;
                }
            }
            i += 1;
        }
        Label {
            latex: latex.to_owned(),
            runs,
        }
    }

    /// The label's plain text (subscripts inline), for titles and tests.
    pub fn text(&self) -> String {
        self.runs.iter().map(|(t, _)| t.as_str()).collect()
    }

    /// Width and height in em of the label's box, from the metrics of DejaVu Sans (the
    /// SVG's first font): 0.64 em per character (the advance of d, q, 0–9), 0.46 em in
    /// subscripts (set at 10/14 of the size); the glyph box is 0.93 em above the
    /// baseline and 0.24 em below it, a subscript (4 px lower) reaches 0.46 em below.
    pub fn size_em(&self) -> (f64, f64) {
        let mut w = 0.0;
        let mut sub = false;
        for (t, s) in &self.runs {
            let k = t.chars().count() as f64;
            w += if *s { 0.46 * k } else { 0.64 * k };
            sub |= *s;
        }
        (w.max(0.64), if sub { 1.4 } else { 1.17 })
    }
}

/// The label of a symbol name as the formulas write it: `l1` → `l_{1}`, `d_c1` →
/// `d_{c1}`, `theta2` → `\theta_{2}`, `d` → `d`.
pub fn symbol_label(name: &str) -> Label {
    let (base, sub) = match name.split_once('_') {
        Some((b, s)) => (b.to_owned(), s.replace('_', "")),
        None => {
            let letters: String = name
                .chars()
                .take_while(|c| c.is_ascii_alphabetic())
                .collect();
            let rest = name[letters.len()..].to_owned();
            (letters, rest)
        }
    };
    let base = if GREEK.contains(&base.as_str()) {
        format!("\\{base}")
    } else {
        base
    };
    let latex = if sub.is_empty() {
        base
    } else {
        format!("{base}_{{{sub}}}")
    };
    Label::from_latex(&latex)
}

/// The label of a DH length: its symbol (`a2`, `l1`), or `a_{i} = 0.4` for a number.
pub fn param_label(p: &Param, letter: &str, index: usize) -> Label {
    match p {
        Param::Symbol { name, .. } => symbol_label(name),
        other => {
            // As written (0.4, pi/2), or to 3 significant digits when long.
            let text = other.to_string();
            let text = text.trim_start_matches('-');
            let shown = match other.constant() {
                Some(v) if text.len() > 6 => significant3(v.abs()),
                _ => text.to_owned(),
            };
            Label::from_latex(&format!("{letter}_{{{index}}} = {shown}"))
        }
    }
}

/// `v ≥ 0` to three significant digits, without trailing zeros.
fn significant3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.log10().floor() as i64).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}
