//! The inertia matrix: T as a quadratic form in the velocities, its entries m_kj.

use super::Printer;
use super::place::{Checks, Place};
use crate::lagrange::SymbolicData;
use crate::page::{Display, Page, layout};

pub(super) fn inertia(p: &mut Page, d: &SymbolicData, checks: &Checks, pr: &Printer) {
    let n = d.n;
    p.section(
        "The inertia matrix",
        Some("Adding the link energies gives a quadratic form in the velocities, $T = \\frac12 \\dot q^T M(q)\\dot q = \\frac12 \\sum_{i,j} m_{ij}(q)\\dot q_i \\dot q_j$; its coefficients are $m_{kj} = \\partial^2 T / \\partial \\dot q_k \\partial \\dot q_j$."),
    );
    p.step_checked_by(
        Display::equation("T", [pr.value(&d.t)]),
        "The total kinetic energy.",
        checks.at(Place::KineticEnergy),
    );
    let rotors = if d.rotor_kinetic.iter().any(|t| !t.is_zero()) {
        " (plus $I_m n_r^2$ on the diagonal for each rotor)"
    } else {
        ""
    };
    p.step_checked_by(
        Display::tex("T = \\frac12 \\dot q^T \\left(\\sum_{i=1}^N m_i J_{Li}^T(q) J_{Li}(q) + J_{Ai}^T(q)\\,{}^0R_i(q)\\,{}^iI_{ci}\\,{}^0R_i^T(q)\\,J_{Ai}(q)\\right)\\dot q"),
        format!("Substituting the velocities into König's formula for each link: the matrix in parentheses is $M(q)$, built from the Jacobians above{rotors}."),
        checks.at(Place::JacobianForm),
    );
    for k in 0..n {
        for j in k..n {
            p.step(
                Display::equation(format!("m_{{{}{}}}", k + 1, j + 1), [pr.value(&d.m[(k, j)])]),
                if k == j {
                    format!("Inertia seen at joint {} when it accelerates.", k + 1)
                } else {
                    format!("Inertia seen at joint {} when joint {} accelerates (and, by symmetry, the other way round).", k + 1, j + 1)
                },
            );
        }
    }
    if pr.shorter_than(&[(1, &d.m)], layout::Budget::Matrix) {
        p.step_checked_by(
            Display::equation("M(q)", [pr.matrix(&d.m)]),
            "The robot inertia matrix: symmetric for every $q$ (an exact identity) and positive definite, as it must be since $T > 0$ for $\\dot q \\ne 0$ (checked numerically at the verification points).",
            checks.at(Place::InertiaMatrix),
        );
    } else {
        p.step_checked_by(
            Display::tex("M(q) = M^T(q) \\succ 0"),
            "The robot inertia matrix is symmetric for every $q$ (an exact identity) and positive definite, as it must be since $T > 0$ for $\\dot q \\ne 0$ (checked numerically at the verification points).",
            checks.at(Place::InertiaMatrix),
        );
    }
}
