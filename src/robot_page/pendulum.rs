//! The one-joint model with a motor, in q = θ (the link angle) and in q = θ_m = n_r θ
//! (the motor angle), as the course notes write the pendulum.

use super::Printer;
use crate::lagrange::SymbolicData;
use crate::page::{Display, Math, Page, Row};
use crate::symbolic::{Expr, ExprMap, Notation, Symbol};

/// A printer of the page's notation with joint 1 named `name`.
fn named(pr: &Printer, name: &str) -> Printer {
    let nt = Notation {
        joints: vec![Some(name.to_owned())],
        ..pr.nt.clone()
    };
    Printer::new(nt, ExprMap::new())
}

/// `(b_0, b_2)` with `b = b_0 + b_2 n^2`, neither depending on the gear ratio `n` (a
/// parameter) and `b_2 ≠ 0`: the friction seen from the motor is then
/// `b / n^2 = b_0 / n^2 + b_2`, as the notes write it. Checked exactly; `None` when `b`
/// has another form.
fn split_by_gear(b: &Expr, n: &Expr) -> Option<(Expr, Expr)> {
    let name = match n.symbols().into_iter().collect::<Vec<_>>().as_slice() {
        [Symbol::Param(s)] if *n == Expr::param(s) => s.clone(),
        _ => return None,
    };
    let lo = b.subs(&name, &Expr::zero());
    let hi = &b.diff_param(&name).diff_param(&name) * &Expr::ratio(1, 2);
    let whole = &(&hi * &n.pow(2)) + &lo;
    (!hi.is_zero()
        && hi.diff_param(&name).is_zero()
        && lo.diff_param(&name).is_zero()
        && whole == *b)
        .then_some((lo, hi))
}

pub(super) fn pendulum_forms(p: &mut Page, d: &SymbolicData, pr: &Printer) {
    // In the link angle θ, and with the angle written θ_m / n_r inside sines and
    // cosines (the values below depend on q through them only).
    let th = named(pr, "\\theta");
    let motor = named(pr, "\\frac{\\theta_m}{n_r}");
    let b_expr = d.damping[0].as_ref().filter(|b| !b.is_zero());
    let b = b_expr.map(|b| th.factor(b));
    let tip = d
        .tip_torque
        .as_ref()
        .map(|t| &t[0])
        .filter(|t| !t.is_zero());
    // The notes' intermediate results, read off the quantities derived above.
    p.step(
        Display::aligned(vec![
            Row(vec![
                Math::tex("T_l"),
                Math::aligned_eq(),
                th.value(&d.links[0].kinetic),
            ]),
            Row(vec![
                Math::tex("T_m"),
                Math::aligned_eq(),
                th.value(&d.rotor_kinetic[0]),
            ]),
            Row(vec![
                Math::tex("T"),
                Math::aligned_eq(),
                Math::tex("T_l + T_m = \\frac12 I\\,\\dot\\theta^2, \\qquad I"),
                Math::eq(),
                th.value(&d.m[(0, 0)]),
            ]),
        ]),
        "In the notes' terms: the link's kinetic energy $T_l$ carries its own inertia about the centre of mass and the Steiner term $m d^2$ of the offset of the centre of mass from the axis; the rotor, spinning at $\\dot\\theta_m = n_r\\dot\\theta$, adds $T_m = \\frac12 I_m \\dot\\theta_m^2$. Together they give the inertia $I$ seen at the joint.",
    );
    if let Some(t) = tip {
        p.step(
            Display::equation("J_x F_x", [th.value(t)]),
            "The tip force does work through the Jacobian of the tip position: with $p_x$ the horizontal coordinate of the tip, $J_x = \\partial p_x/\\partial\\theta$ and the generalized force is $J_x F_x$.",
        );
    }
    p.step(
        Display::tex("u = n_r\\,\\tau_m - b_l\\,\\dot\\theta - n_r\\, b_m\\,\\dot\\theta_m + J_x F_x, \\qquad \\dot\\theta_m = n_r\\dot\\theta"),
        "The non-conservative force on the link: the motor torque amplified by the reduction, friction on the link side, friction on the motor side brought through the gear (a torque $b_m\\dot\\theta_m$ at the motor is $n_r b_m\\dot\\theta_m = n_r^2 b_m\\dot\\theta$ at the link) and the tip force.",
    );
    // `I` is the inertia at the joint defined in the step above.
    let mut row = vec![Math::tex("I \\ddot\\theta + ")];
    row.push(th.value(&d.g[0]));
    row.push(Math::eq());
    row.push(Math::tex("n_r \\tau_m"));
    if let Some(b) = &b {
        row.push(Math::tex(" - "));
        row.extend(b.iter().cloned());
        row.push(Math::tex(" \\dot\\theta"));
    }
    if let Some(t) = tip {
        row.push(Math::tex(" + "));
        row.push(th.value(t));
    }
    p.step(
        Display::line(Row(row)),
        "The model in $q = \\theta$, the link angle.",
    );
    let mut row = vec![Math::tex(
        "\\frac{I}{n_r^2}\\,\\ddot\\theta_m + \\frac{1}{n_r}\\left(",
    )];
    row.push(motor.value(&d.g[0]));
    row.push(Math::tex("\\right)"));
    row.push(Math::eq());
    row.push(Math::tex("\\tau_m"));
    if let Some(b) = b_expr {
        match d.n_r[0].as_ref().and_then(|n| split_by_gear(b, n)) {
            Some((lo, hi)) => {
                row.push(Math::tex(" - \\left(\\frac{"));
                row.push(th.value(&lo));
                row.push(Math::tex("}{n_r^2} + "));
                row.push(th.value(&hi));
                row.push(Math::tex("\\right)\\dot\\theta_m"));
            }
            None => {
                row.push(Math::tex(" - \\frac{"));
                row.push(th.value(b));
                row.push(Math::tex("}{n_r^2}\\,\\dot\\theta_m"));
            }
        }
    }
    if let Some(t) = tip {
        row.push(Math::tex(" + \\frac{1}{n_r}\\left("));
        row.push(motor.value(t));
        row.push(Math::tex("\\right)"));
    }
    p.step(
        Display::line(Row(row)),
        "Dividing by $n_r$ and substituting $\\theta = \\theta_m / n_r$ gives the model in $q = \\theta_m$, the motor angle: the link inertia is seen from the motor divided by $n_r^2$.",
    );
}

#[cfg(test)]
mod tests {
    use super::split_by_gear;
    use crate::symbolic::{Expr, parse};

    /// b_l + b_m n_r² splits into (b_l, b_m); forms that are not b_0 + b_2 n_r² with
    /// b_0, b_2 free of n_r are refused, so a wrong split is never printed.
    #[test]
    fn friction_splits_by_the_gear_ratio_only_when_exact() {
        let n = Expr::param("n_r");
        let b = parse("b_l + b_m*n_r^2").unwrap();
        assert_eq!(
            split_by_gear(&b, &n),
            Some((Expr::param("b_l"), Expr::param("b_m")))
        );
        for other in [
            "b_l + b_m*n_r^3",
            "b_l*n_r + b_m*n_r^2",
            "b_l",
            "b_m*n_r^2*n_r",
        ] {
            let b = parse(other).unwrap();
            assert_eq!(split_by_gear(&b, &n), None, "{other}");
        }
        assert_eq!(split_by_gear(&b, &Expr::int(50)), None);
    }
}
