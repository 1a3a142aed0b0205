//! Lagrange's equations applied term by term, in the course notes' scalar form.

use super::Printer;
use super::place::{Checks, Place};
use crate::lagrange::SymbolicData;
use crate::page::{Display, Math, Page, Row, layout};

pub(super) fn euler_lagrange(p: &mut Page, d: &SymbolicData, checks: &Checks, pr: &Printer) {
    let n = d.n;
    let nt = &pr.nt;
    p.section(
        "The Euler–Lagrange equations",
        Some("With the Lagrangian $L = T - U$, the motion of each joint obeys $\\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} - \\frac{\\partial L}{\\partial q_k} = u_k$, $k = 1, \\dots, N$, where $u_k$ is the non-conservative generalized force (active or dissipative) that does work on the coordinate $q_k$."),
    );
    p.step(
        Display::tex("L(q,\\dot q) = T(q,\\dot q) - U(q) = \\frac12 \\sum_{i,j} m_{ij}(q)\\,\\dot q_i \\dot q_j - U(q)"),
        "The Lagrangian, with the kinetic energy written through the elements of $M$.",
    );
    p.step(
        Display::tex_rows(vec![
            "\\frac{\\partial L}{\\partial \\dot q_k} &= \\sum_j m_{kj}\\dot q_j \\quad\\Rightarrow\\quad \\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} = \\sum_j m_{kj}\\ddot q_j + \\sum_{i,j} \\frac{\\partial m_{kj}}{\\partial q_i}\\dot q_i \\dot q_j".to_owned(),
            "\\frac{\\partial L}{\\partial q_k} &= \\frac12 \\sum_{i,j}\\frac{\\partial m_{ij}}{\\partial q_k}\\dot q_i\\dot q_j - \\frac{\\partial U}{\\partial q_k}".to_owned(),
        ]),
        "$U$ does not depend on the velocities, and $M$ is symmetric; the time derivative acts on $m_{kj}(q(t))$ through the chain rule. The result is linear in the accelerations, quadratic in the velocities and nonlinear in the configuration.",
    );
    let short = n <= 3
        && d.euler_lagrange.iter().all(|el| {
            layout::short(
                layout::Budget::EulerLagrange,
                pr.len(&el.dl_dqd) + pr.len(&el.ddt_dl_dqd) + pr.len(&el.dl_dq),
            )
        });
    if short {
        for (k, el) in d.euler_lagrange.iter().enumerate() {
            let k1 = k + 1;
            let (q, qd) = (nt.q(k1), nt.qd(k1));
            p.step(
                Display::equation(
                    format!("\\frac{{\\partial L}}{{\\partial {qd}}}"),
                    [pr.value(&el.dl_dqd)],
                ),
                format!("Joint {k1}: the generalized momentum, the derivative of $T$ with respect to ${qd}$."),
            );
            p.step(
                Display::equation(
                    format!("\\frac{{d}}{{dt}}\\frac{{\\partial L}}{{\\partial {qd}}}"),
                    [pr.value(&el.ddt_dl_dqd)],
                ),
                "Its time derivative along the motion: every $q_i$ inside it varies with $\\dot q_i$, every $\\dot q_i$ with $\\ddot q_i$.",
            );
            p.step(
                Display::equation(
                    format!("\\frac{{\\partial L}}{{\\partial {q}}}"),
                    [pr.value(&el.dl_dq)],
                ),
                format!(
                    "The derivative of $L = T - U$ with respect to ${q}$ at constant velocities."
                ),
            );
        }
    }
    p.step(
        Display::tex("\\sum_j m_{kj}\\ddot q_j + \\sum_{i,j}\\left(\\frac{\\partial m_{kj}}{\\partial q_i} - \\frac12\\frac{\\partial m_{ij}}{\\partial q_k}\\right)\\dot q_i\\dot q_j + \\frac{\\partial U}{\\partial q_k} = u_k"),
        "Subtracting the two gives the $k$-th dynamic equation.",
    );
    p.step(
        Display::tex_rows(vec![
            "\\sum_{i,j}\\frac{\\partial m_{kj}}{\\partial q_i}\\dot q_i\\dot q_j &= \\frac12\\sum_{i,j}\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j}\\right)\\dot q_i\\dot q_j".to_owned(),
            "\\Rightarrow\\quad c_k(q,\\dot q) &= \\sum_{i,j} c_{kij}\\,\\dot q_i\\dot q_j, \\quad c_{kij} = \\frac12\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)".to_owned(),
        ]),
        "The indices $i$ and $j$ of the double sum are mute: renaming one as the other does not change the sum, so it equals the average of the two orderings. With the $-\\frac12\\partial m_{ij}/\\partial q_k$ term this gives the Christoffel symbols of the first kind, symmetric in $i$ and $j$.",
    );
    let mut rows = Vec::new();
    if short {
        for (k, el) in d.euler_lagrange.iter().enumerate() {
            let lhs = &el.ddt_dl_dqd - &el.dl_dq;
            rows.push(Row(vec![
                pr.value(&lhs),
                Math::aligned_eq(),
                Math::tex(format!("u_{}", k + 1)),
            ]));
        }
    }
    let len: usize = rows.iter().map(Row::latex_len).sum();
    if rows.is_empty() || !layout::short(layout::Budget::Equations, len) {
        p.step_checked_by(
            Display::tex("\\underbrace{\\sum_j m_{kj}(q)\\ddot q_j}_{\\text{inertial}} + \\underbrace{\\sum_{i,j} c_{kij}(q)\\dot q_i\\dot q_j}_{\\text{centrifugal and Coriolis}} + \\underbrace{\\frac{\\partial U}{\\partial q_k}}_{g_k(q)} = u_k, \\qquad k = 1, \\dots, N"),
            "The $k$-th equation in the notes' interpretation. For this robot the expansions of each term are long; the exact check below confirms that the equations computed directly from $T$ and $U$ equal the model assembled from $M$, the Christoffel symbols and $g$ in the next sections.",
            checks.at(Place::EulerLagrange),
        );
    } else {
        p.step_checked_by(
            Display::aligned(rows),
            "The equations of this robot, $\\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} - \\frac{\\partial L}{\\partial q_k} = u_k$; grouped as inertial, centrifugal and Coriolis, and gravity terms they are $\\sum_j m_{kj}\\ddot q_j + c_k(q,\\dot q) + g_k(q) = u_k$, with the entries of the next sections.",
            checks.at(Place::EulerLagrange),
        );
    }
}
