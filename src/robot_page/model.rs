//! The dynamic model M(q) q̈ + c + g = u, and the non-conservative forces u.

use super::Printer;
use super::place::{Checks, Place};
use crate::lagrange::SymbolicData;
use crate::page::{Display, Math, Page, Row, layout};
use crate::symbolic::Expr;

pub(super) fn full_model(p: &mut Page, d: &SymbolicData, checks: &Checks, pr: &Printer) {
    let n = d.n;
    let nt = &pr.nt;
    p.section(
        "The dynamic model",
        Some("Collecting inertial, velocity and gravity terms gives $M(q)\\ddot q + c(q,\\dot q) + g(q) = u$, where $u$ gathers the non-conservative generalized forces that perform work on the joint variables."),
    );
    let c: Vec<Expr> = d.c.iter().cloned().collect();
    let g: Vec<Expr> = d.g.iter().cloned().collect();
    let mut nc_steps = Vec::new();
    for k in 0..n {
        let i = k + 1;
        let mut row = Vec::new();
        let mut terms = 1;
        match &d.n_r[k] {
            Some(nr) => {
                row.extend(pr.factor(nr));
                // One motor is the notes' τ_m; several are τ_{m1}, τ_{m2}, ...
                if n == 1 {
                    row.push(Math::tex(" \\tau_m"));
                } else {
                    row.push(Math::tex(format!(" \\tau_{{m{i}}}")));
                }
            }
            None => row.push(Math::tex(format!("\\tau_{i}"))),
        }
        if let Some(b) = &d.damping[k] {
            row.push(Math::tex(" - "));
            row.extend(pr.factor(b));
            row.push(Math::tex(format!(" {}", nt.qd(i))));
            terms += 1;
        }
        if let Some(t) = d.tip_torque.as_ref().filter(|t| !t[k].is_zero()) {
            // A negative value brings its own sign.
            row.push(Math::tex(if pr.tex(&t[k]).starts_with('-') {
                " "
            } else {
                " + "
            }));
            row.push(pr.value(&t[k]));
            terms += 1;
        }
        if terms > 1 || d.n_r[k].is_some() {
            let mut parts = vec![Math::tex(format!("u_{i}")), Math::eq()];
            parts.extend(row);
            nc_steps.push(Row(parts));
        }
    }
    // Without friction, motors or a tip force there is no step for u: its check (the
    // non-conservative terms vanish, numerically too) goes with the model itself.
    let model_checks = if nc_steps.is_empty() {
        checks.at(Place::NonConservative)
    } else {
        Vec::new()
    };
    let g_zero = g.iter().all(Expr::is_zero);
    let qdd = Math::matrix(n, 1, |r, _| Math::tex(nt.qdd(r + 1)));
    let us = Math::matrix(n, 1, |r, _| Math::tex(format!("u_{}", r + 1)));
    let matrix_form = |m: Math, c: Math, g: Math| {
        let mut parts = vec![m, Math::tex(" "), qdd.clone(), Math::tex(" + "), c];
        if !g_zero {
            parts.extend([Math::tex(" + "), g]);
        }
        parts.extend([Math::eq(), us.clone()]);
        Row(parts)
    };
    // The entries themselves when the whole model fits the column; else the matrix
    // form with the entries by name (m_kj, c_k, g_k, derived above); else by the
    // names of the matrices alone.
    let full = matrix_form(pr.matrix(&d.m), pr.column(&c), pr.column(&g));
    let named = matrix_form(
        Math::matrix(n, n, |r, c| Math::tex(format!("m_{{{}{}}}", r + 1, c + 1))),
        Math::matrix(n, 1, |r, _| Math::tex(format!("c_{}", r + 1))),
        Math::matrix(n, 1, |r, _| Math::tex(format!("g_{}", r + 1))),
    );
    if layout::fits_line(&full) {
        p.step_checked_by(
            Display::line(full),
            "The model in matrix form.",
            model_checks.clone(),
        );
    } else if layout::fits_line(&named) {
        p.step_checked_by(
            Display::line(named),
            if g_zero {
                "The model in matrix form, with the elements $m_{kj}$ of $M(q)$ and the velocity terms $c_k$ derived above."
            } else {
                "The model in matrix form, with the elements $m_{kj}$ of $M(q)$, the velocity terms $c_k$ and the gravity terms $g_k$ derived above."
            },
            model_checks.clone(),
        );
    } else {
        p.step_checked_by(
            Display::tex("M(q)\\ddot q + c(q,\\dot q) + g(q) = u"),
            "The model, with the entries derived above.",
            model_checks,
        );
    }
    if !nc_steps.is_empty() {
        p.step_checked_by(
            Display::aligned(nc_steps),
            format!("The non-conservative forces: a motor torque {} reaches the link multiplied by the reduction ratio $n_r$, viscous friction on the link side ($b_l$) and on the motor side ($b_m$, moved to the link side with the factor $n_r^2$) opposes the motion, and a force $F$ at the tip acts through the transpose of the tip Jacobian, $J^T F$.", if n == 1 { "$\\tau_m$" } else { "$\\tau_{mi}$ of motor $i$" }),
            checks.at(Place::NonConservative),
        );
    }
    if n == 1 && d.n_r[0].is_some() {
        super::pendulum::pendulum_forms(p, d, pr);
    }
}
