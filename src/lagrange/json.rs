//! The derived model as JSON: every entry as `{"text": <plain-text syntax>, "latex": ...,
//! "display": ...}`, `display` being the display form (angle sums, common factors,
//! collected masses) in the plain-text syntax, checked to equal `text`.

use serde_json::{Value, json};

use super::Derived;
use crate::symbolic::Expr;

/// One entry, its coefficients rounded to `digits` significant digits when given.
fn entry(e: &Expr, digits: Option<u32>) -> Value {
    let rounded;
    let e = match digits {
        Some(k) => {
            rounded = e.round_coefficients(k);
            &rounded
        }
        None => e,
    };
    // One display pass gives both the LaTeX and the display text.
    let (latex, display) = match e.display_bounded() {
        Ok(Some(t)) => (t.to_latex(), t.to_text()),
        _ => (e.to_latex(), e.to_display_text()),
    };
    json!({ "text": e.to_text(), "latex": latex, "display": display })
}

fn matrix(m: &nalgebra::DMatrix<Expr>, digits: Option<u32>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| Value::Array((0..m.ncols()).map(|c| entry(&m[(r, c)], digits)).collect()))
            .collect(),
    )
}

/// The JSON document of `dynbook derive --format json`: keys `M`, `c`, `g`, `C` (list of
/// C_k), `S`, `T`, `robot`, `dof`, and `checks` (the verification).
///
/// With `digits = Some(k)` (numeric models), every coefficient is printed rounded to
/// `k` significant digits and the document says so in `rounded`: at any state the
/// printed entry then differs from the exact one by at most `½·10^(1−k)` times the sum
/// of the absolute values of its terms. The checks were made on the exact values.
pub fn to_json(name: &str, d: &Derived, digits: Option<u32>) -> Value {
    let m = &d.data;
    let mut doc = json!({
        "robot": name,
        "dof": m.n,
        "M": matrix(&m.m, digits),
        "c": m.c.iter().map(|e| entry(e, digits)).collect::<Vec<_>>(),
        "g": m.g.iter().map(|e| entry(e, digits)).collect::<Vec<_>>(),
        "C": m.christoffel.iter().map(|c| matrix(c, digits)).collect::<Vec<_>>(),
        "S": matrix(&m.s, digits),
        "T": entry(&m.t, digits),
        "checks": d.verification,
    });
    if let Some(k) = digits {
        doc["rounded"] = json!({
            "digits": k,
            "bound": format!("|printed - exact| <= 0.5e{} * sum of |terms|", 1 - k as i64),
        });
    }
    doc
}
