//! The Christoffel symbols C_k and the velocity terms c_k.

use nalgebra::DMatrix;

use super::Printer;
use super::place::{Checks, Place};
use crate::lagrange::SymbolicData;
use crate::page::{Display, Math, Page, Row, layout, tex};
use crate::symbolic::Expr;

/// Most Christoffel symbols listed for one joint.
const MAX_LISTED: usize = 40;

pub(super) fn christoffel(p: &mut Page, d: &SymbolicData, checks: &Checks, pr: &Printer) {
    let n = d.n;
    p.section(
        "Christoffel symbols and the velocity terms",
        Some("The Euler–Lagrange equations give $c_k(q,\\dot q) = \\dot q^T C_k(q)\\dot q$ with $C_k = \\frac12 \\left( \\frac{\\partial M_k}{\\partial q} + \\left(\\frac{\\partial M_k}{\\partial q}\\right)^T - \\frac{\\partial M}{\\partial q_k} \\right)$, where $M_k$ is the $k$-th column of $M$; entry $(i,j)$ of $C_k$ is the Christoffel symbol $c_{kij} = \\frac12\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)$."),
    );
    for k in 0..n {
        let ck = &d.christoffel[k];
        let k1 = k + 1;
        // The checks cover every C_k: shown once, beside the last one.
        let check = checks.at_last(Place::Christoffel, k1 == n);
        if ck.iter().all(Expr::is_zero) {
            p.step_checked_by(
                Display::tex(format!("C_{k1} = 0")),
                format!("No velocity term acts on joint {k1}."),
                check,
            );
        } else if pr.shorter_than(&[(1, ck)], layout::Budget::Christoffel) {
            // The notes' construction: the Jacobian of the k-th column of M, its
            // transpose and the derivative of M along q_k, when they fit on a line.
            let dmk = DMatrix::from_fn(n, n, |i, j| d.dm[j][(i, k)].clone());
            if n <= 3 && pr.shorter_than(&[(2, &dmk), (1, &d.dm[k])], layout::Budget::Christoffel) {
                let qk = pr.nt.q(k1);
                p.step(
                    Display::line(Row(vec![
                        Math::tex(format!("\\frac{{\\partial M_{k1}}}{{\\partial q}}")),
                        Math::eq(),
                        pr.matrix(&dmk),
                        Math::tex(format!(
                            ", \\qquad \\left(\\frac{{\\partial M_{k1}}}{{\\partial q}}\\right)^T"
                        )),
                        Math::eq(),
                        pr.matrix(&dmk.transpose()),
                        Math::tex(format!(
                            ", \\qquad \\frac{{\\partial M}}{{\\partial {qk}}}"
                        )),
                        Math::eq(),
                        pr.matrix(&d.dm[k]),
                    ])),
                    format!(
                        "Column $j$ of $\\partial M_{k1}/\\partial q$ is the derivative of column {k1} of $M$ with respect to $q_j$; $\\partial M/\\partial {qk}$ differentiates every entry of $M$ with respect to ${qk}$."
                    ),
                );
            }
            p.step_checked_by(
                Display::equation(format!("C_{k1}"), [pr.matrix(ck)]),
                format!("Christoffel matrix of joint {k1}; it is symmetric."),
                check,
            );
        } else {
            let nonzero: Vec<(usize, usize)> = (0..n)
                .flat_map(|i| (i..n).map(move |j| (i, j)))
                .filter(|&(i, j)| !ck[(i, j)].is_zero())
                .collect();
            let mut entries: Vec<Row> = nonzero
                .iter()
                .take(MAX_LISTED)
                .map(|&(i, j)| {
                    Row::equation(
                        format!("c_{{{},{}{}}}", k1, i + 1, j + 1),
                        [pr.value(&ck[(i, j)])],
                    )
                })
                .collect();
            if nonzero.len() > MAX_LISTED {
                entries.push(Row::tex(tex::text(&format!(
                    "and {} more",
                    nonzero.len() - MAX_LISTED
                ))));
            }
            p.step_checked_by(
                Display::aligned(entries),
                format!("The non-zero Christoffel symbols $c_{{{k1},ij}}$, $i \\le j$ (the others follow by symmetry)."),
                check,
            );
        }
    }
    for k in 0..n {
        let k1 = k + 1;
        p.step_checked_by(
            Display::equation(format!("c_{k1}(q,\\dot q)"), [pr.value(&d.c[k])]),
            format!(
                "Centrifugal and Coriolis terms at joint {k1}: $c_{k1}(q,\\dot q) = \\dot q^T C_{k1}(q) \\dot q$."
            ),
            checks.at_last(Place::VelocityTerms, k1 == n),
        );
    }
}
