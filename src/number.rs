//! The one number formatter: every number dynbook prints goes through [`format()`] with a
//! named [`Style`], so the same value prints the same way wherever it appears.

/// How a number is printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// LaTeX math on a page: integers without a decimal point, other values with at most
    /// six significant digits and no trailing zeros, `m \cdot 10^{e}` outside
    /// [1e-4, 1e6).
    Latex,
    /// LaTeX math for an error or tolerance: two significant digits in scientific
    /// notation (`2.2 \cdot 10^{-16}`), `10^{e}` for a mantissa of one.
    LatexError,
    /// Text that reads back to the same `f64` (CSV, Moodle): the shortest round-trip
    /// decimal, plain for 1e-4 ≤ |x| < 1e15 and in exponent notation otherwise.
    RoundTrip,
    /// Text with six decimals (terminal tables, numeric keys).
    Fixed6,
}

/// How the exact coefficients of a formula print (`0.96`, `\frac{1}{3}`): the style of
/// a page, chosen once for the whole page (issue 11). The value is never changed, only
/// its printed form; the rounding itself is decided in one place,
/// [`crate::symbolic::round_significant`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coefficients {
    /// Symbolic pages: integers, the fractions of the formulas (`\frac12`, `\frac13`)
    /// as fractions, and the decimals of a robot file (a reduced denominator `2^a 5^b`
    /// with `b ≥ 1`: `0.96`, `9.81`) as exact decimals.
    #[default]
    Exact,
    /// Numeric pages (every parameter a number): every coefficient that is not an
    /// integer prints as a decimal, exactly when it has at most `digits` significant
    /// digits (`1.5`, `1.7616`), else rounded to `digits` significant digits
    /// (`1081/3750` → `0.288267`). The printer says which values hold a rounded
    /// number ([`crate::symbolic::Printed::rounded`]), so a page writes their relation
    /// as `≈`.
    Decimal { digits: u32 },
}

/// Significant digits of the decimals on a numeric page: as many as the inertial data
/// of a real arm carries (identified parameters come with 4–7 digits), the same as the
/// default `--digits` of the JSON and as [`Style::Latex`] for computed numbers. A
/// rounded coefficient is then within `5·10⁻⁶` of its exact value, relatively.
pub const PAGE_DIGITS: u32 = 6;

/// Formats `x` in `style`. `-0` prints as `0` in every style, and so does any value that
/// rounds to zero in the style.
///
/// ```
/// use dynbook::number::{Style, format};
/// assert_eq!(format(2.0, Style::Latex), "2");
/// assert_eq!(format(1.0 / 12.0, Style::Latex), "0.0833333");
/// assert_eq!(format(-0.0, Style::Latex), "0");
/// assert_eq!(format(1234567.0, Style::Latex), "1234567");
/// assert_eq!(format(2.5e-9, Style::Latex), "2.5 \\cdot 10^{-9}");
/// assert_eq!(format(2.22e-16, Style::LatexError), "2.2 \\cdot 10^{-16}");
/// assert_eq!(format(0.1, Style::RoundTrip), "0.1");
/// assert_eq!(format(-1e-7, Style::Fixed6), "0.000000");
/// ```
pub fn format(x: f64, style: Style) -> String {
    match style {
        Style::Latex => latex(x),
        Style::LatexError => latex_error(x),
        Style::RoundTrip => round_trip(x),
        Style::Fixed6 => {
            let t = format!("{x:.6}");
            if t == "-0.000000" {
                "0.000000".to_owned()
            } else {
                t
            }
        }
    }
}

fn non_finite_latex(x: f64) -> String {
    if x.is_nan() {
        "\\mathrm{NaN}".to_owned()
    } else if x > 0.0 {
        "\\infty".to_owned()
    } else {
        "-\\infty".to_owned()
    }
}

fn latex(x: f64) -> String {
    if !x.is_finite() {
        return non_finite_latex(x);
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    let rounded = format!("{:.6e}", x);
    let value: f64 = rounded.parse().unwrap_or(x);
    if value.fract() == 0.0 && value.abs() < 1e15 {
        return format!("{}", value as i64);
    }
    let exponent = value.abs().log10().floor() as i32;
    if (-4..6).contains(&exponent) {
        let decimals = (5 - exponent).max(0) as usize;
        let s = format!("{:.*}", decimals, value);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_owned()
    } else {
        let mantissa = value / 10f64.powi(exponent);
        let m = format!("{:.5}", mantissa);
        let m = m.trim_end_matches('0').trim_end_matches('.');
        format!("{m} \\cdot 10^{{{exponent}}}")
    }
}

fn latex_error(x: f64) -> String {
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

fn round_trip(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else if (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `n` and a noun in the right number: `count(1, "value")` is `1 value`,
/// `count(3, "value")` is `3 values` (nouns with a plain `s` plural).
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_reads_back() {
        for x in [0.1, 1.0 / 3.0, -2.5e-9, 6.02e23, 123456.789, -0.0] {
            let t = format(x, Style::RoundTrip);
            assert_eq!(t.parse::<f64>().unwrap(), x, "{t}");
        }
    }

    #[test]
    fn latex_is_six_significant_digits() {
        assert_eq!(format(std::f64::consts::PI, Style::Latex), "3.14159");
        assert_eq!(format(-0.000123456789, Style::Latex), "-0.000123457");
        assert_eq!(format(f64::NAN, Style::Latex), "\\mathrm{NaN}");
    }

    #[test]
    fn errors_have_two_digits() {
        assert_eq!(format(1e-12, Style::LatexError), "10^{-12}");
        assert_eq!(format(0.0, Style::LatexError), "0");
        assert_eq!(format(3.0, Style::LatexError), "3");
    }
}
