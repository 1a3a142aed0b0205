//! The setup: joint variables, the DH table and gravity.

use super::Printer;
use crate::lagrange::SymbolicData;
use crate::page::{Display, Page, dh};
use crate::robot::{DhConvention, Model};

pub(super) fn setup(p: &mut Page, model: &Model, d: &SymbolicData, pr: &Printer) {
    let n = d.n;
    let nt = &pr.nt;
    let conv = match model.convention {
        DhConvention::Standard => "standard",
        DhConvention::Modified => "modified",
    };
    p.section(
        "Setup",
        Some(&format!(
            "The joint variables are $q = ({})^T$; the frames follow the {conv} Denavit–Hartenberg convention, and every vector below is expressed in the base frame $RF_0$ unless said otherwise.",
            if n <= 3 {
                (1..=n).map(|i| nt.q(i)).collect::<Vec<_>>().join(", ")
            } else {
                format!("{}, \\dots, {}", nt.q(1), nt.q(n))
            }
        )),
    );
    let cells = dh::dh_rows(model, nt, |p| {
        Ok::<_, std::convert::Infallible>(dh::param(p))
    });
    let rows: Vec<String> = cells
        .iter()
        .flatten()
        .map(|r| {
            format!(
                "{} & \\mathrm{{{}}} & {} & {} & {} & {} \\\\",
                r.i, r.kind, r.a, r.alpha, r.d, r.theta
            )
        })
        .collect();
    p.step(
        Display::tex(format!(
            "\\begin{{array}}{{cc|cccc}} i & \\text{{joint}} & {} & d_i & \\theta_i \\\\ \\hline {} \\end{{array}}",
            match model.convention {
                // Modified DH: a and α of row i belong to the axis of joint i − 1.
                DhConvention::Modified => "a_{i-1} & \\alpha_{i-1}",
                DhConvention::Standard => "a_i & \\alpha_i",
            },
            rows.join(" ")
        )),
        "The DH table: each revolute joint adds its variable to $\\theta_i$, each prismatic joint to $d_i$.",
    );
    p.step(
        Display::equation("g", [pr.vec3(&d.gravity_written)]),
        if d.gravity_written.iter().all(|g| g.is_zero()) {
            "The robot moves in a horizontal plane (or gravity is ignored): the potential energy is constant."
        } else {
            "The gravity acceleration vector in the base frame."
        },
    );
}
