//! The kinetic energy of each link: position and velocity of its centre of mass, its
//! partial Jacobians and König's theorem.

use super::Printer;
use crate::lagrange::SymbolicData;
use crate::page::{Display, Math, Page, Row, layout, tex};

pub(super) fn links(p: &mut Page, d: &SymbolicData, base: Option<&[[i8; 3]; 3]>, pr: &Printer) {
    let intro = "For each link, the position of its centre of mass follows from the product of the homogeneous transforms $^0A_1 \\cdots {}^{i-1}A_i$ applied to its constant position in $RF_i$; its velocity is $v_{ci} = J_{Li}(q)\\dot q$ and its angular velocity $\\omega_i = J_{Ai}(q)\\dot q$. The König theorem then gives $T_i = \\frac12 m_i v_{ci}^T v_{ci} + \\frac12 \\omega_i^T I_{ci}\\,\\omega_i$, with $\\omega_i$ and $I_{ci}$ in the same frame (the link frame, where $I_{ci}$ is constant).";
    let intro = match base {
        Some(r) => format!(
            "{intro} The robot file places the DH base frame with a constant rotation, $R_{{\\mathrm{{base}}}} = {}$: every vector below, and gravity, is expressed in the frame the figure draws (called frame 0 on this page), so ${{}}^0R_i = R_{{\\mathrm{{base}}}}\\,{{}}^{{0}}R_i^{{\\mathrm{{DH}}}}$. The dynamic model does not change: $M$, $c$ and $g$ are the same in any fixed frame.",
            tex::pmatrix(3, 3, |i, j| r[i][j].to_string())
        ),
        None => intro.to_owned(),
    };
    p.section("Kinetic energy of each link", Some(intro.as_str()));
    for (k, l) in d.links.iter().enumerate() {
        let i = k + 1;
        p.step(
            Display::equation(format!("r_{{0,c{i}}}"), [pr.vec3(&l.r_c)]),
            format!("Position of the centre of mass of link {i}."),
        );
        let jl = Math::matrix(3, d.n, |r, c| pr.value(&l.j_l[(r, c)]));
        let ja = Math::matrix(3, d.n, |r, c| pr.value(&l.j_a[(r, c)]));
        if d.n <= 3 && layout::short(layout::Budget::Jacobians, jl.latex_len() + ja.latex_len()) {
            p.step(
                Display::line(Row(vec![
                    Math::tex(format!("J_{{L{i}}}(q)")),
                    Math::eq(),
                    jl,
                    Math::tex(format!(", \\qquad J_{{A{i}}}(q)")),
                    Math::eq(),
                    ja,
                ])),
                format!(
                    "The partial Jacobians of link {i}: column $j$ is the velocity of the centre of mass (and the angular velocity) when only joint $j$ moves at unit speed{}.",
                    if i < d.n {
                        format!(", so the columns of the joints after {i} are zero")
                    } else {
                        String::new()
                    }
                ),
            );
        }
        p.step(
            Display::line(Row(vec![
                Math::tex(format!("v_{{c{i}}} = J_{{L{i}}}\\dot q")),
                Math::eq(),
                pr.vec3(&l.v_c),
                Math::tex(format!(", \\qquad \\omega_{i} = J_{{A{i}}}\\dot q")),
                Math::eq(),
                pr.vec3(&l.omega),
            ])),
            format!(
                "Linear and angular velocity of link {i}: only the joints up to {i} contribute."
            ),
        );
        let local = pr.vec3(&l.omega_local);
        let inertia = Math::matrix(3, 3, |r, c| pr.value(&l.inertia[(r, c)]));
        if layout::short(
            layout::Budget::LinkFrame,
            local.latex_len() + inertia.latex_len(),
        ) {
            p.step(
                Display::line(Row(vec![
                    Math::tex(format!("{{}}^{i}\\omega_{i} = {{}}^0R_{i}^T\\,\\omega_{i}")),
                    Math::eq(),
                    local,
                    Math::tex(format!(", \\qquad {{}}^{i}I_{{c{i}}}")),
                    Math::eq(),
                    inertia,
                ])),
                format!("The angular velocity expressed in the frame of link {i}, where its inertia matrix about the centre of mass is constant."),
            );
        }
        p.step(
            Display::equation(format!("T_{i}"), [pr.value(&l.kinetic)]),
            format!(
                "Kinetic energy of link {i} by König (angular velocity taken in the link frame)."
            ),
        );
    }
    for (k, r) in d.rotor_kinetic.iter().enumerate() {
        if !r.is_zero() {
            let qd = pr.nt.qd(k + 1);
            p.step(
                Display::equation(format!("T_{{m{}}}", k + 1), [pr.value(r)]),
                format!("The rotor of motor {} spins at $n_r {qd}$ and adds $\\frac12 I_m n_r^2 {qd}^2$ (its gyroscopic coupling is neglected).", k + 1),
            );
        }
    }
}
