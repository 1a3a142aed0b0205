//! The structural properties: the answers to the course notes' questions Q1–Q5
//! (Q3 in [`super::q3`], Q5 in [`super::q5`]).

use std::collections::BTreeMap;

use super::Printer;
use super::place::{Checks, Place};
use crate::lagrange::{SymbolicData, facts};
use crate::page::{Display, Math, Page, Row, layout};
use crate::robot::Model;

pub(super) fn structure(
    p: &mut Page,
    model: &Model,
    d: &SymbolicData,
    checks: &Checks,
    pr: &Printer,
) {
    let n = d.n;
    let nt = &pr.nt;
    p.section(
        "Structural properties",
        Some("The answers to the course notes' questions Q1–Q5 for this robot, read off the exact expressions."),
    );
    // Q1
    let deps = facts::inertia_dependencies(d);
    let dep_tex: Vec<String> = deps.iter().map(|&i| nt.q(i as usize)).collect();
    p.step_checked_by(
        Display::tex(if dep_tex.is_empty() {
            "\\frac{\\partial M}{\\partial q} = 0".to_owned()
        } else {
            format!("M = M({})", dep_tex.join(", "))
        }),
        format!(
            "Q1. {} $M$ never depends on ${}$: moving the first joint displaces the whole chain rigidly with respect to the base, so the kinetic energy for given velocities does not change. In general $m_{{ij}}$ can depend only on the joints after the first of $i, j$.",
            if deps.is_empty() {
                "The inertia matrix is constant.".to_owned()
            } else {
                format!("The inertia matrix depends only on {}.", dep_tex.iter().map(|s| format!("${s}$")).collect::<Vec<_>>().join(", "))
            },
            nt.q(1)
        ),
        checks.at(Place::Q1),
    );
    p.step_checked_by(
        Display::equation(format!("m_{{{n}{n}}}"), [pr.value(&d.m[(n - 1, n - 1)])]),
        format!("The last diagonal element is constant: when only joint {n} moves, the last link moves about (or along) a fixed axis of its predecessor, whatever the configuration."),
        checks.at(Place::LastDiagonal),
    );
    // Q2
    let (centrifugal, coriolis) = facts::nonzero_christoffel(d);
    let list = |label: &str, v: &[facts::Symbol3]| -> Row {
        let mut parts = vec![Math::tex(format!("\\text{{{label}: }} "))];
        for (k, s) in v.iter().enumerate() {
            if k > 0 {
                parts.push(Math::tex(", \\quad "));
            }
            parts.push(Math::tex(format!("c_{{{},{}{}}}", s.k, s.i, s.j)));
            parts.push(Math::eq());
            parts.push(pr.value(&s.value));
        }
        Row(parts)
    };
    let q2_eq = match (centrifugal.is_empty(), coriolis.is_empty()) {
        (true, true) => Display::tex("c(q,\\dot q) = 0"),
        _ => {
            let mut parts = Vec::new();
            if !centrifugal.is_empty() {
                parts.push(list("centrifugal", &centrifugal));
            }
            if !coriolis.is_empty() {
                parts.push(list("Coriolis", &coriolis));
            }
            if layout::short(
                layout::Budget::Symbols,
                parts.iter().map(Row::latex_len).sum(),
            ) {
                Display::aligned(parts)
            } else {
                Display::tex(format!(
                    "\\#\\{{c_{{kii}} \\ne 0\\}} = {}, \\qquad \\#\\{{c_{{kij}} \\ne 0,\\ i < j\\}} = {}",
                    centrifugal.len(),
                    coriolis.len()
                ))
            }
        }
    };
    let why = if coriolis.is_empty() && centrifugal.is_empty() {
        "Q2. There are no centrifugal or Coriolis terms: every Christoffel symbol vanishes because $M$ does not vary with the configuration.".to_owned()
    } else if coriolis.is_empty() {
        "Q2. Only centrifugal terms ($i = j$) appear; every Coriolis symbol $c_{kij}$ with $i \\ne j$ vanishes, because the partial derivatives $\\partial m_{kj}/\\partial q_i$, $\\partial m_{ki}/\\partial q_j$ and $\\partial m_{ij}/\\partial q_k$ that would build it are zero or cancel. As always, $c_{iii} = \\frac12 \\partial m_{ii}/\\partial q_i = 0$.".to_owned()
    } else {
        format!(
            "Q2. The non-zero Christoffel symbols with $i \\le j$: {} centrifugal and {} Coriolis ones; all others vanish because the derivatives of $M$ that build them are zero or cancel. As always, $c_{{iii}} = \\frac12 \\partial m_{{ii}}/\\partial q_i = 0$.",
            centrifugal.len(),
            coriolis.len()
        )
    };
    p.step_checked_by(q2_eq, why, checks.at(Place::Q2));
    // Q3
    let values = model.symbol_values(&BTreeMap::new()).unwrap_or_default();
    if n >= 2 {
        super::q3::coupling(p, d, &values, pr);
    }
    // Q4
    p.step(
        Display::tex(if n == 1 {
            "S = s_{11}"
        } else {
            "S \\ne S', \\qquad S\\dot q = S'\\dot q = c"
        }),
        if n == 1 {
            "Q4. With one joint the factorization $c = S\\dot q$ is unique."
        } else {
            "Q4. A factorization $S$ is given by the Christoffel symbols above; it is not unique (the factorization $S'$ above is another one), but it is the one for which $\\dot M - 2S$ is skew-symmetric."
        },
    );
    // Q5
    super::q5::extremes(p, d, &values, !deps.is_empty(), &dep_tex, pr);
}
