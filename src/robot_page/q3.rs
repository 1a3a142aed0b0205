//! Q3: which joints a force at one joint accelerates, read off M⁻¹ = adj M / det M.

use std::collections::BTreeMap;

use super::Printer;
use crate::lagrange::{SymbolicData, facts};
use crate::page::{Display, Math, Page, Row, layout, tex};

pub(super) fn coupling(
    p: &mut Page,
    d: &SymbolicData,
    values: &BTreeMap<String, f64>,
    pr: &Printer,
) {
    let n = d.n;
    let nt = &pr.nt;
    let couplings = facts::couplings(d, values);
    let mut lines = Vec::new();
    let mut words = Vec::new();
    for cp in &couplings {
        let (i, j) = (cp.from + 1, cp.to + 1);
        let entry = format!("(M^{{-1}})_{{{j}{i}}}");
        if let Some(c) = &cp.cofactor
            && n >= 3
            && !matches!(cp.kind, facts::CouplingKind::Never)
        {
            lines.push(Row::equation(
                format!("\\operatorname{{adj}}(M)_{{{j}{i}}}"),
                [pr.value(c)],
            ));
        }
        words.push(match &cp.kind {
            facts::CouplingKind::Never => format!("${entry} = 0$ identically: a force at joint {i} alone never accelerates joint {j} (nor the other way round)"),
            facts::CouplingKind::Always => format!("${entry} \\ne 0$ for every configuration (with the file's values): joints {i} and {j} always accelerate each other"),
            facts::CouplingKind::VanishesAt { joint, angles } => {
                let z: Vec<String> = angles
                    .iter()
                    .map(|z| format!("${} = {}$", nt.q(joint + 1), tex::angle(*z)))
                    .collect();
                format!("${entry}$ vanishes only at {} (with the file's values, confirmed on the numeric $M^{{-1}}$): only there does a force at joint {i} leave joint {j} at rest", z.join(" and "))
            }
            facts::CouplingKind::Varies { joints } => {
                let js: Vec<String> = joints.iter().map(|&k| format!("${}$", nt.q(k as usize))).collect();
                format!("${entry}$ depends on {}: the joints are coupled except on the configurations where it vanishes", js.join(", "))
            }
            facts::CouplingKind::Numeric { points, min_rel } => format!(
                "${entry}$ is non-zero at all {points} configurations tested with the file's values (smallest $|{entry}|$ relative to the largest entry of $M^{{-1}}$: ${}$)",
                tex::num(*min_rel)
            ),
        });
    }
    let why = if n == 2 {
        format!(
            "Q3. At rest and without gravity, $u = M(q)\\ddot q$, so $\\ddot q = M^{{-1}}u$: a force $u_1$ alone accelerates joint 2 by ${} = (M^{{-1}})_{{21}}u_1 = -m_{{21}}u_1/\\det M$. {}.",
            nt.qdd(2),
            words.join("; ")
        )
    } else {
        format!(
            "Q3. At rest and without gravity, $\\ddot q = M^{{-1}}(q)\\,u$: a force at joint $i$ alone accelerates joint $j$ by $(M^{{-1}})_{{ji}}u_i$, with $(M^{{-1}})_{{ji}} = \\operatorname{{adj}}(M)_{{ji}}/\\det M$. With three or more joints this entry, not $m_{{ji}}$, decides the coupling: $m_{{ji}} = 0$ does not stop joint $j$, which is still pushed through the other joints. {}.",
            words.join("; ")
        )
    };
    let math = if n == 2 {
        Display::line(Row(vec![
            Math::tex("\\ddot q = M^{-1}u, \\qquad (M^{-1})_{21} = -\\frac{m_{21}}{\\det M}"),
            Math::eq(),
            Math::tex("\\frac{"),
            pr.value(&-d.m[(1, 0)].clone()),
            Math::tex("}{\\det M}"),
        ]))
    } else if couplings
        .iter()
        .all(|c| c.kind == facts::CouplingKind::Never)
    {
        Display::tex(
            "M^{-1}(q) = \\mathrm{diag}\\left(\\frac{1}{m_{11}}, \\dots, \\frac{1}{m_{NN}}\\right)",
        )
    } else if lines.is_empty()
        || !layout::short(
            layout::Budget::Cofactors,
            lines.iter().map(Row::latex_len).sum(),
        )
    {
        Display::tex(
            "\\ddot q = M^{-1}(q)\\,u = \\frac{\\operatorname{adj} M(q)}{\\det M(q)}\\,u \\quad (\\dot q = 0,\\ g = 0)",
        )
    } else {
        Display::aligned(lines)
    };
    p.step(math, why);
}
