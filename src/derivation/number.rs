//! Deterministic formatting of numbers, vectors and matrices for LaTeX math.

use nalgebra::{Matrix3, Vector3};

/// Formats `x` for a page: integers without a decimal point, other values with at
/// most six significant digits and no trailing zeros; `-0` prints as `0`.
///
/// ```
/// use dynbook::derivation::fmt_num;
/// assert_eq!(fmt_num(2.0), "2");
/// assert_eq!(fmt_num(1.0 / 12.0), "0.0833333");
/// assert_eq!(fmt_num(-0.0), "0");
/// assert_eq!(fmt_num(1234567.0), "1234567");
/// assert_eq!(fmt_num(2.5e-9), "2.5 \\cdot 10^{-9}");
/// ```
pub fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "\\mathrm{NaN}".to_owned()
        } else if x > 0.0 {
            "\\infty".to_owned()
        } else {
            "-\\infty".to_owned()
        };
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

/// A LaTeX `pmatrix` with `nrows × ncols` entries given by `entry(row, col)`.
pub fn tex_pmatrix(nrows: usize, ncols: usize, entry: impl Fn(usize, usize) -> String) -> String {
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

/// A 3×3 matrix as a LaTeX `pmatrix`.
pub fn tex_matrix(m: &Matrix3<f64>) -> String {
    tex_pmatrix(3, 3, |i, j| fmt_num(m[(i, j)]))
}

/// A 3-vector as a LaTeX column `pmatrix`.
pub fn tex_vector(v: &Vector3<f64>) -> String {
    format!(
        "\\begin{{pmatrix}} {} \\\\ {} \\\\ {} \\end{{pmatrix}}",
        fmt_num(v[0]),
        fmt_num(v[1]),
        fmt_num(v[2])
    )
}
