//! The derived model as JSON: every entry as `{"text": <plain-text syntax>, "latex": ...,
//! "display": ...}`, `display` being the display form (angle sums, common factors,
//! collected masses) in the plain-text syntax, checked to equal `text`.

use serde_json::{Value, json};

use super::Derived;
use crate::symbolic::Expr;

fn entry(e: &Expr) -> Value {
    // One display pass gives both the LaTeX and the display text.
    let (latex, display) = match e.display_bounded() {
        Ok(Some(t)) => (t.to_latex(), t.to_text()),
        _ => (e.to_latex(), e.to_display_text()),
    };
    json!({ "text": e.to_text(), "latex": latex, "display": display })
}

fn matrix(m: &nalgebra::DMatrix<Expr>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| Value::Array((0..m.ncols()).map(|c| entry(&m[(r, c)])).collect()))
            .collect(),
    )
}

/// The JSON document of `dynbook derive --format json`: keys `M`, `c`, `g`, `C` (list of
/// C_k), `S`, `T`, `robot`, `dof`, and `checks` (the verification).
pub fn to_json(name: &str, d: &Derived) -> Value {
    let m = &d.data;
    json!({
        "robot": name,
        "dof": m.n,
        "M": matrix(&m.m),
        "c": m.c.iter().map(entry).collect::<Vec<_>>(),
        "g": m.g.iter().map(entry).collect::<Vec<_>>(),
        "C": m.christoffel.iter().map(matrix).collect::<Vec<_>>(),
        "S": matrix(&m.s),
        "T": entry(&m.t),
        "checks": d.verification,
    })
}
