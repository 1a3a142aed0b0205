//! The energy balance: Ė = q̇ᵀ u, derived from the model.

use super::place::{Checks, Place};
use crate::page::{Display, Page};

pub(super) fn energy(p: &mut Page, checks: &Checks) {
    p.section(
        "Energy",
        Some("The total energy $E = T + U = \\frac12 \\dot q^T M(q)\\dot q + U(q)$ changes only through the work of the non-conservative forces."),
    );
    p.step_checked_by(
        Display::tex("\\dot E = \\dot q^T M(q)\\ddot q + \\frac12 \\dot q^T \\dot M(q)\\dot q + \\frac{\\partial U}{\\partial q}\\dot q"),
        "Differentiating $E$ along the motion, using the symmetry of $M$.",
        checks.at(Place::Energy),
    );
    p.step(
        Display::tex_rows(vec![
            "\\dot E &= \\dot q^T\\left(u - S(q,\\dot q)\\dot q - g(q)\\right) + \\frac12 \\dot q^T \\dot M \\dot q + \\dot q^T g(q)".to_owned(),
            "&= \\dot q^T u + \\frac12 \\dot q^T\\left(\\dot M - 2S\\right)\\dot q = \\dot q^T u".to_owned(),
        ]),
        "Substituting $M\\ddot q = u - S\\dot q - g$ from the model. Any factorization $c = S\\dot q$ can be used here, because the quadratic form $\\dot q^T(\\dot M - 2S)\\dot q$ vanishes for all of them. With $u = 0$ the energy is constant; in general its rate equals the power of the non-conservative forces.",
    );
}
