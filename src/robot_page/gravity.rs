//! The potential energy and the gravity terms g(q).

use super::Printer;
use super::place::{Checks, Place};
use crate::lagrange::SymbolicData;
use crate::page::{Display, Page, layout};
use crate::symbolic::Expr;

pub(super) fn gravity(p: &mut Page, d: &SymbolicData, checks: &Checks, pr: &Printer) {
    let n = d.n;
    p.section(
        "Potential energy and gravity terms",
        Some("Gravity is the only potential: $U = \\sum_i U_i$ with $U_i = -m_i\\, g^T r_{0,ci}$, and $g(q) = (\\partial U / \\partial q)^T$."),
    );
    p.step(
        Display::equation("U", [pr.value(&d.u)]),
        "The potential energy (up to a constant).",
    );
    let g: Vec<Expr> = d.g.iter().cloned().collect();
    let len: usize = g.iter().map(|e| pr.len(e)).sum();
    if layout::short(layout::Budget::Column, len) {
        p.step_checked_by(
            Display::equation("g(q)", [pr.column(&g)]),
            "Gradient of $U$.",
            checks.at(Place::Gravity),
        );
    } else {
        // The check covers the whole vector: shown once, under its last entry.
        for k in 0..n {
            p.step_checked_by(
                Display::equation(format!("g_{}", k + 1), [pr.value(&d.g[k])]),
                format!(
                    "$g_{} = \\partial U / \\partial {}$.",
                    k + 1,
                    pr.nt.q(k + 1)
                ),
                checks.at_last(Place::Gravity, k + 1 == n),
            );
        }
    }
}
