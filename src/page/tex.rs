//! The only code that writes LaTeX structure: escaped text, numbers, matrices and
//! vectors, aligned blocks that break long sums, multiples of π, parameter names and
//! placeholders for what is too long to print. (Expressions print themselves through
//! [`crate::symbolic::Expr::to_latex`].)

use nalgebra::{Matrix3, Vector3};

use super::Display;
use crate::number::{Style, format};

/// Escapes LaTeX's special characters in running text; control characters become
/// spaces.
pub fn escape(s: &str) -> String {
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
            c if c.is_control() && c != '\n' => out.push(' '),
            _ => out.push(c),
        }
    }
    out
}

/// A number in page math (see [`Style::Latex`]).
pub fn num(x: f64) -> String {
    format(x, Style::Latex)
}

/// An error or tolerance in page math (see [`Style::LatexError`]).
pub fn sci(x: f64) -> String {
    format(x, Style::LatexError)
}

/// A `pmatrix` with `nrows × ncols` entries given by `entry(row, col)`.
pub fn pmatrix(nrows: usize, ncols: usize, entry: impl Fn(usize, usize) -> String) -> String {
    let rows: Vec<String> = (0..nrows)
        .map(|i| {
            (0..ncols)
                .map(|j| entry(i, j))
                .collect::<Vec<_>>()
                .join(" & ")
        })
        .collect();
    format!(
        "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
        rows.join(" \\\\ ")
    )
}

/// A column vector of LaTeX entries.
pub fn column(entries: &[String]) -> String {
    pmatrix(entries.len(), 1, |r, _| entries[r].clone())
}

/// A numeric 3×3 matrix.
pub fn matrix3(m: &Matrix3<f64>) -> String {
    pmatrix(3, 3, |i, j| num(m[(i, j)]))
}

/// A numeric 3-vector as a column.
pub fn vector3(v: &Vector3<f64>) -> String {
    format!(
        "\\begin{{pmatrix}} {} \\\\ {} \\\\ {} \\end{{pmatrix}}",
        num(v[0]),
        num(v[1]),
        num(v[2])
    )
}

/// `num·π/den` in lowest terms as given (`\frac{\pi}{2}`, `-\pi`, `3\pi`).
pub fn pi_multiple(num: i64, den: i64) -> String {
    let top = match num.unsigned_abs() {
        1 => "\\pi".to_owned(),
        k => format!("{k}\\pi"),
    };
    let sign = if num < 0 { "-" } else { "" };
    if den == 1 {
        format!("{sign}{top}")
    } else {
        format!("{sign}\\frac{{{top}}}{{{den}}}")
    }
}

/// An angle in radians, wrapped into (−π, π]: exact (`\frac{\pi}{4}`) when it is a
/// multiple of π/12, else as a number.
pub fn angle(x: f64) -> String {
    use std::f64::consts::PI;
    let mut x = x;
    while x > PI + 1e-12 {
        x -= 2.0 * PI;
    }
    while x <= -PI + 1e-12 {
        x += 2.0 * PI;
    }
    let k = x / (PI / 12.0);
    if (k - k.round()).abs() < 1e-9 {
        let k = k.round() as i64;
        if k == 0 {
            return "0".to_owned();
        }
        let g = num_integer::gcd(k, 12);
        return pi_multiple(k / g, 12 / g);
    }
    num(x)
}

/// Text inside math (`\text{...}`), escaped.
pub fn text(s: &str) -> String {
    format!("\\text{{{}}}", escape(s))
}

/// What is printed instead of an expression of `terms` terms that is too long for a
/// page. The flag is two `\texttt` groups: in one, the typewriter fonts of the PDF
/// would set `--` as an en dash.
pub fn too_long(terms: usize) -> String {
    format!(
        "\\text{{(a polynomial of {terms} terms, too long to print: see }}\\texttt{{-}}\\texttt{{-format json}}\\text{{)}}"
    )
}

/// The LaTeX of display math, laid out to fit the column first
/// ([`super::layout::fit`]): a line as it is, aligned rows as an `aligned` block. This is
/// the body of a display whose delimiters the caller writes (`$$ .. $$` in Markdown).
pub fn display(d: &Display) -> String {
    let d = super::layout::fit(d);
    match d.rows.as_slice() {
        [one] if !d.aligned => one.clone(),
        rows => format!(
            "\\begin{{aligned}} {} \\end{{aligned}}",
            rows.join(" \\\\ ")
        ),
    }
}

/// Display math for a LaTeX document, with its delimiters, laid out like [`display`]: a
/// line as `\[ .. \]`, aligned rows as an `align*` environment. An `aligned` block
/// inside `\[ .. \]` is one box that TeX cannot break, so an entry taller than the
/// page would run off its bottom; `align*` may break between rows (the preamble says
/// `\allowdisplaybreaks`).
pub fn display_block(d: &Display) -> String {
    let d = super::layout::fit(d);
    match d.rows.as_slice() {
        [one] if !d.aligned => format!("\\[\n{one}\n\\]"),
        rows => format!(
            "\\begin{{align*}}\n{}\n\\end{{align*}}",
            rows.join(" \\\\\n")
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_sums_break_into_rows_that_join_back() {
        let rhs: Vec<String> = (0..40).map(|i| format!("a_{{{i}}} b_{{{i}}}")).collect();
        let rhs = rhs.join(" + ");
        let d = super::super::layout::fit(&Display::tex(format!("x = {rhs}")));
        assert!(d.rows.len() > 1);
        assert!(super::super::layout::display_width_em(&d) <= super::super::layout::LINE_EM);
        let joined: String = d
            .rows
            .iter()
            .map(|r| r.replace("x = {} & ", "").replace("& \\quad ", ""))
            .collect::<Vec<_>>()
            .join(" ");
        assert_eq!(joined, rhs);
    }

    #[test]
    fn text_in_math_is_escaped() {
        assert_eq!(text("50% & more"), "\\text{50\\% \\& more}");
        assert!(!too_long(3).contains('\t'));
    }

    #[test]
    fn pi_multiples() {
        assert_eq!(pi_multiple(1, 2), "\\frac{\\pi}{2}");
        assert_eq!(pi_multiple(-1, 1), "-\\pi");
        assert_eq!(pi_multiple(3, 4), "\\frac{3\\pi}{4}");
        assert_eq!(angle(-std::f64::consts::FRAC_PI_2), "-\\frac{\\pi}{2}");
        assert_eq!(angle(3.0 * std::f64::consts::PI), "\\pi");
        assert_eq!(angle(1.0), "1");
    }
}
