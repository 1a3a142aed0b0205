//! The factorizations c = S q̇: the Christoffel one, the vector-format one of the
//! notes' appendix and one that is not skew-symmetric.

use super::Printer;
use super::place::{Checks, Place};
use crate::lagrange::SymbolicData;
use crate::page::{Display, Math, Page, Row, layout};
use crate::symbolic::Expr;

pub(super) fn factorization(p: &mut Page, d: &SymbolicData, checks: &Checks, pr: &Printer) {
    p.section(
        "Factorizations of c",
        Some("The velocity terms can be written $c(q,\\dot q) = S(q,\\dot q)\\dot q$. With the Christoffel symbols, $s_{kj} = \\sum_i c_{kij}\\dot q_i$, and then $\\dot M - 2S$ is skew-symmetric."),
    );
    let budget = layout::Budget::Factorization;
    if pr.shorter_than(&[(1, &d.s), (1, &d.mdot)], budget) {
        p.step_checked_by(
            Display::equation("S(q,\\dot q)", [pr.matrix(&d.s)]),
            "The factorization from the Christoffel symbols.",
            checks.at(Place::Factorization),
        );
        p.step_checked_by(Display::equation("\\dot M(q)", [pr.matrix(&d.mdot)]), "The time derivative of the inertia matrix, $\\dot M = \\sum_i \\frac{\\partial M}{\\partial q_i}\\dot q_i$.", checks.at(Place::MDot));
        p.step_checked_by(
            Display::equation("\\dot M - 2S", [pr.matrix(&(&d.mdot - &d.s * Expr::int(2)))]),
            "Entry by entry, $\\dot m_{kj} - 2 s_{kj} = \\sum_i \\left(\\frac{\\partial m_{ij}}{\\partial q_k} - \\frac{\\partial m_{ki}}{\\partial q_j}\\right)\\dot q_i$, which changes sign when $k$ and $j$ are swapped.",
            checks.at(Place::Skew),
        );
    } else {
        let mut all = checks.at(Place::Factorization);
        all.extend(checks.at(Place::MDot));
        all.extend(checks.at(Place::Skew));
        p.step_checked_by(
            Display::tex("\\dot M - 2S = -(\\dot M - 2S)^T, \\qquad c = S\\dot q"),
            "The factorization from the Christoffel symbols (entries too long to print).",
            all,
        );
    }
    let mut sv = vec![Math::tex(
        "S_v(q,\\dot q) = \\sum_i \\left(\\frac{\\partial M_i}{\\partial q} - \\frac12\\left(\\frac{\\partial M_i}{\\partial q}\\right)^T\\right)\\dot q_i",
    )];
    if pr.shorter_than(&[(1, &d.s_vector)], budget) {
        sv.extend([Math::eq(), pr.matrix(&d.s_vector)]);
    }
    p.step_checked_by(
        Display::line(Row(sv)),
        "The vector-format derivation of the notes' appendix writes $M = \\sum_i M_i e_i^T$ (its columns times the unit vectors), so that $\\frac{d}{dt}(M\\dot q) = M\\ddot q + \\sum_i \\frac{\\partial M_i}{\\partial q}\\dot q\\,\\dot q_i$ and $(\\partial L/\\partial q)^T$ has the velocity part $\\frac12\\sum_i (\\partial M_i/\\partial q)^T\\dot q_i\\,\\dot q$; collecting $\\dot q$ on the right gives this $S_v$, again with $c = S_v\\dot q$. Taking instead each row as $s_k^T = \\dot q^T C_k$ gives the Christoffel $S$ above.",
        checks.at(Place::VectorForm),
    );
    match &d.s_alt {
        Some(s_alt) => {
            let n_alt = &d.mdot - s_alt * Expr::int(2);
            if pr.shorter_than(&[(1, s_alt), (1, &n_alt)], budget) {
                p.step_checked_by(
                    Display::line(Row(vec![
                        Math::tex("S'(q,\\dot q)"),
                        Math::eq(),
                        pr.matrix(s_alt),
                        Math::tex(", \\qquad \\dot M - 2S'"),
                        Math::eq(),
                        pr.matrix(&n_alt),
                    ])),
                    "Another factorization, read off the scalar form $c_k(q,\\dot q) = \\sum_{i,j}\\left(\\frac{\\partial m_{kj}}{\\partial q_i} - \\frac12\\frac{\\partial m_{ij}}{\\partial q_k}\\right)\\dot q_i\\dot q_j$ before the indices are symmetrized: it gives the same $c = S'\\dot q$, but $\\dot M - 2S'$ is not skew-symmetric. The factorization is not unique, and only the Christoffel one has the structural property.",
                    checks.at(Place::AltNotSkew),
                );
            } else {
                p.step_checked_by(
                    Display::tex("c = S'\\dot q, \\qquad \\dot M - 2S' \\ne -(\\dot M - 2S')^T"),
                    "Another factorization, from the scalar form before symmetrizing the indices, also reproduces $c$ but breaks the skew-symmetry (entries too long to print).",
                    checks.at(Place::AltNotSkew),
                );
            }
            p.step_checked_by(
                Display::tex("c(q,\\dot q) = S'(q,\\dot q)\\,\\dot q"),
                "Both factorizations reproduce the same velocity terms.",
                checks.at(Place::AltC),
            );
            p.step_checked_by(
                Display::tex("\\dot q^T\\left(\\dot M - 2S'\\right)\\dot q = 0"),
                "Yet the energy balance below still holds with $S'$: the quadratic form is taken with the same $\\dot q$ that appears inside $\\dot M$ and $S'$, a weaker property than skew-symmetry, which asks $x^T(\\dot M - 2S)x = 0$ for every $x$.",
                checks.at(Place::AltEnergy),
            );
        }
        None => {
            let (q, qd) = (pr.nt.q(1), pr.nt.qd(1));
            let mut row = vec![Math::tex(format!(
                "S = s_{{11}} = c_{{111}}\\,{qd} = \\frac12 \\frac{{\\partial m_{{11}}}}{{\\partial {q}}}\\,{qd}"
            ))];
            row.push(Math::eq());
            row.push(pr.value(&d.s[(0, 0)]));
            p.step(
                Display::line(Row(row)),
                "With a single joint, $c = s\\,\\dot q$ determines $s$: the factorization is unique, and it is the one Christoffel symbol times the velocity.",
            );
        }
    }
}
