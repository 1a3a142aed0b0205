//! The derived model as JSON: every entry as `{"text": <plain-text syntax>, "latex": ...}`.

use serde_json::{Value, json};

use super::Derived;
use crate::symbolic::Expr;

fn entry(e: &Expr) -> Value {
    json!({ "text": e.to_text(), "latex": e.to_latex() })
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
