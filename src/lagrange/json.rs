//! The derived model as JSON.
//!
//! *Exact* documents (`derive --format json`): every entry as `{"text": <plain-text
//! syntax>, "latex": ..., "display": ...}`, `display` being the display form (angle sums,
//! common factors, collected masses) in the plain-text syntax, checked to equal `text`;
//! keys `M`, `c`, `g`, `C`, `S`, `T`.
//!
//! *Rounded* documents (`derive --numeric --format json` with `--digits k > 0`): a
//! numeric model of a 7-joint arm has over 100 000 terms once expanded, most of them in
//! c, the C_k, S and T, which follow from M by differentiation (c = Ṁq̇ − ½∂(q̇ᵀMq̇)/∂q,
//! C_k from ∂M/∂q, T = ½q̇ᵀMq̇). Printing each of them three times made the Panda's JSON
//! 20 MB. A rounded document therefore holds `M` and `g` (the model), and the other
//! quantities only when asked for ([`Extra`], `--include c,C,S,T`); every entry is
//! printed once, as `{"text": ...}` in its shortest checked form — the display form when
//! the display pass gives one (values of at most 64 terms,
//! checked by parse-back) and it is shorter, the normal form otherwise — with
//! `latex` added for the entries that have a display form (long sums have no readable
//! LaTeX anyway). `text` parses with `dynbook expr` and equals the rounded value.

use serde_json::{Value, json};

use super::Derived;
use crate::symbolic::{DisplayTree, Expr};

/// Quantities a rounded document holds besides `M` and `g`, on request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Extra {
    /// `c(q, q̇)`.
    C,
    /// The Christoffel matrices `C_k` (key `C`).
    Christoffel,
    /// The factorization `S` of the Christoffel symbols.
    S,
    /// The kinetic energy `T`.
    T,
}

/// The coefficients of `e` rounded to `digits` significant digits when given.
fn rounded(e: &Expr, digits: Option<u32>) -> std::borrow::Cow<'_, Expr> {
    match digits {
        Some(k) => std::borrow::Cow::Owned(e.round_coefficients(k)),
        None => std::borrow::Cow::Borrowed(e),
    }
}

/// One entry of an exact document: `{text, latex, display}`.
fn entry(e: &Expr) -> Value {
    // One display pass gives both the LaTeX and the display text.
    let (latex, display) = match e.display_bounded() {
        Ok(Some(t)) => (t.to_latex(), t.to_text()),
        _ => (e.to_latex(), e.to_display_text()),
    };
    json!({ "text": e.to_text(), "latex": latex, "display": display })
}

/// One entry of a rounded document: the shortest checked form, printed once.
fn compact_entry(e: &Expr) -> Value {
    let text = e.to_text();
    match e.display_bounded() {
        Ok(Some(t)) => {
            let display = t.to_text();
            let text = if display.len() < text.len() {
                display
            } else {
                text
            };
            json!({ "text": text, "latex": t.to_latex() })
        }
        _ => json!({ "text": text }),
    }
}

fn matrix(m: &nalgebra::DMatrix<Expr>, f: &impl Fn(&Expr) -> Value) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| Value::Array((0..m.ncols()).map(|c| f(&m[(r, c)])).collect()))
            .collect(),
    )
}

/// The JSON document of `dynbook derive --format json`: keys `M`, `c`, `g`, `C` (list of
/// C_k), `S`, `T`, `robot`, `dof`, and `checks` (the verification).
///
/// With `digits = Some(k)` (numeric models), every coefficient is printed rounded to
/// `k` significant digits and the document says so in `rounded`: at any state the
/// printed entry then differs from the exact one by at most `½·10^(1−k)` times the sum
/// of the absolute values of its terms. The checks were made on the exact values. Such
/// a document is compact (module doc): `M`, `g` and the quantities of `extra`, each
/// entry once. Display forms are computed once per distinct value
/// ([`DisplayTree::with_memo`]).
pub fn to_json(name: &str, d: &Derived, digits: Option<u32>, extra: &[Extra]) -> Value {
    DisplayTree::with_memo(|| document(name, d, digits, extra))
}

fn document(name: &str, d: &Derived, digits: Option<u32>, extra: &[Extra]) -> Value {
    let m = &d.data;
    let Some(k) = digits else {
        return json!({
            "robot": name,
            "dof": m.n,
            "M": matrix(&m.m, &entry),
            "c": m.c.iter().map(entry).collect::<Vec<_>>(),
            "g": m.g.iter().map(entry).collect::<Vec<_>>(),
            "C": m.christoffel.iter().map(|c| matrix(c, &entry)).collect::<Vec<_>>(),
            "S": matrix(&m.s, &entry),
            "T": entry(&m.t),
            "checks": d.verification,
        });
    };
    let f = |e: &Expr| compact_entry(&rounded(e, Some(k)));
    let mut doc = json!({
        "robot": name,
        "dof": m.n,
        "M": matrix(&m.m, &f),
        "g": m.g.iter().map(f).collect::<Vec<_>>(),
    });
    let mut extra = extra.to_vec();
    extra.sort();
    extra.dedup();
    for x in extra {
        let (key, v) = match x {
            Extra::C => ("c", Value::Array(m.c.iter().map(f).collect())),
            Extra::Christoffel => (
                "C",
                Value::Array(m.christoffel.iter().map(|c| matrix(c, &f)).collect()),
            ),
            Extra::S => ("S", matrix(&m.s, &f)),
            Extra::T => ("T", f(&m.t)),
        };
        doc[key] = v;
    }
    doc["checks"] = json!(d.verification);
    doc["rounded"] = json!({
        "digits": k,
        "bound": format!("|printed - exact| <= 0.5e{} * sum of |terms|", 1 - k as i64),
    });
    doc
}
