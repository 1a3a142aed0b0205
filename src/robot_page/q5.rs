//! Q5: where the inertia seen at a joint is largest and smallest, in closed form when
//! an entry runs through a single harmonic of one angle, else by a grid search.

use std::collections::BTreeMap;

use super::{Printer, joint_deps_empty};
use crate::lagrange::{SymbolicData, facts};
use crate::page::{Display, Math, Page, Row, tex};
use crate::symbolic::{Expr, Notation, Point};

/// The rows and remarks of Q5, and the entries shown in closed form.
struct Answers<'a> {
    pr: &'a Printer,
    d: &'a SymbolicData,
    base: Point,
    rows: Vec<Row>,
    notes: Vec<String>,
    exact: Vec<String>,
}

/// `q_1 = \frac{\pi}{2},\ q_2 = 0`.
fn config(nt: &Notation, joints: &[usize], angles: &[f64]) -> String {
    joints
        .iter()
        .zip(angles)
        .map(|(j, a)| format!("{} = {}", nt.q(j + 1), tex::angle(*a)))
        .collect::<Vec<_>>()
        .join(",\\ ")
}

/// At most four configurations are named; a flat extremum (a curve of maximisers) is
/// summarised by how many grid points tie.
fn configs(nt: &Notation, joints: &[usize], list: &[Vec<f64>]) -> String {
    let mut named: Vec<String> = list.iter().take(4).map(|a| config(nt, joints, a)).collect();
    if list.len() > 4 {
        named.push(format!("{} \\text{{ more}}", list.len() - 4));
    }
    named.join(" \\text{ and } ")
}

impl Answers<'_> {
    fn row(&mut self, label: String, e: &Expr, abs: bool) {
        let (d, nt) = (self.d, &self.pr.nt);
        let deps: Vec<usize> = crate::lagrange::verify::joint_dependencies(e)
            .into_iter()
            .map(|j| j as usize - 1)
            .collect();
        let revolute = deps.iter().all(|&j| facts::is_revolute(d, j));
        let grid = facts::entry_extremes(e, &self.base, &deps, abs);
        // One angle through one harmonic: the exact form, its extremes in closed form,
        // confirmed by the grid search (the independent computation).
        if let (true, [j], Some(x)) = (revolute, deps.as_slice(), &grid)
            && let Some(hm) = facts::single_harmonic(e, *j)
            && let Some((max, argmax, min, argmin)) = facts::harmonic_extremes(&hm, &self.base, abs)
            && harmonic_agrees(x, max, &argmax, min, &argmin)
        {
            self.rows.push(harmonic_row(self.pr, &label, &hm, abs));
            let one = |a: &[f64]| a.iter().map(|a| vec![*a]).collect::<Vec<_>>();
            self.rows.push(Row::tex(format!(
                "\\quad \\max {label} = {} \\text{{ at }} {}, \\quad \\min {label} = {} \\text{{ at }} {}",
                tex::num(max),
                configs(nt, &x.joints, &one(&argmax)),
                tex::num(min),
                configs(nt, &x.joints, &one(&argmin))
            )));
            self.exact.push(label);
            return;
        }
        match (revolute, grid) {
            (true, Some(x)) => self.rows.push(Row::tex(format!(
                "{label}: \\ \\max = {} \\text{{ at }} {}, \\quad \\min = {} \\text{{ at }} {}",
                tex::num(x.max),
                configs(nt, &x.joints, &x.argmax),
                tex::num(x.min),
                configs(nt, &x.joints, &x.argmin)
            ))),
            (false, _) => self.notes.push(format!(
                "${label}$ depends on the extension of a prismatic joint ({}), a length without bound, so it has no largest value",
                deps.iter()
                    .filter(|&&j| !facts::is_revolute(d, j))
                    .map(|j| format!("${}$", nt.q(j + 1)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            (true, None) => self.notes.push(format!(
                "${label}$ depends on {}: a search over {} angles, not reported here",
                deps.iter().map(|j| format!("${}$", nt.q(j + 1))).collect::<Vec<_>>().join(", "),
                deps.len()
            )),
        }
    }
}

pub(super) fn extremes(
    p: &mut Page,
    d: &SymbolicData,
    values: &BTreeMap<String, f64>,
    varies: bool,
    dep_tex: &[String],
    pr: &Printer,
) {
    let n = d.n;
    let all: Vec<&Expr> = d.m.iter().collect();
    let mut a = Answers {
        pr,
        d,
        base: facts::point_for(values, &all, n),
        rows: Vec::new(),
        notes: Vec::new(),
        exact: Vec::new(),
    };
    let mixed = d.kinds.iter().any(|k| *k != d.kinds[0]);
    let varying: Vec<usize> = (0..n)
        .filter(|&k| !joint_deps_empty(&d.m[(k, k)]))
        .collect();
    for &k in &varying {
        a.row(format!("m_{{{}{}}}", k + 1, k + 1), &d.m[(k, k)], false);
    }
    if varying.is_empty() && varies {
        // Only the couplings vary: where are they strongest?
        for k in 0..n {
            for j in (k + 1)..n {
                if !joint_deps_empty(&d.m[(k, j)]) {
                    a.row(format!("|m_{{{}{}}}|", k + 1, j + 1), &d.m[(k, j)], true);
                }
            }
        }
    }
    let units = if mixed {
        " $M$ mixes units (entries of a prismatic joint are masses, of a revolute joint moments of inertia, and the couplings neither), so its eigenvalues or norm would compare unlike quantities: the question is asked of each entry, each of one unit."
    } else {
        " Each entry is the inertia seen at one joint, so it answers the question for that joint."
    };
    let exact_note = match a.exact.as_slice() {
        [] => String::new(),
        labels => format!(
            " {} on a single angle through a single harmonic, $a + b\\cos hq_j + c\\sin hq_j$ with $a$, $b$, $c$ free of $q_j$ (found exactly, $a = e + e''/h^2$ for the entry $e$), so the extremes are $a \\pm \\sqrt{{b^2 + c^2}}$ in closed form, where $(\\cos hq_j, \\sin hq_j)$ points along $\\pm(b, c)$: only the signs of $b$ and $c$ come from the file's values, and the grid search agrees.",
            match labels {
                [one] => format!("${one}$ depends"),
                many => format!(
                    "{} each depend",
                    many.iter()
                        .map(|l| format!("${l}$"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            }
        ),
    };
    let units = format!("{units}{exact_note}");
    let notes = if a.notes.is_empty() {
        String::new()
    } else {
        format!(" {}.", a.notes.join("; "))
    };
    let why = if !varies {
        "Q5. $M$ is constant: every configuration has the same inertia.".to_owned()
    } else if varying.is_empty() {
        format!(
            "Q5. Every diagonal entry of $M$ is constant: the inertia seen at each joint does not depend on the configuration, only the couplings do, and they are strongest where their magnitude is largest (with the file's values).{units}{notes}"
        )
    } else {
        format!(
            "Q5. The inertia seen at a joint, $m_{{kk}}(q)$, varies with the configuration; with the file's values it is largest and smallest where shown (every maximiser and minimiser, found on a grid of step $\\pi/720$ for one joint and $\\pi/24$ for two, refined twelve times finer).{units}{notes}"
        )
    };
    let math = if !a.rows.is_empty() {
        Display::aligned(a.rows)
    } else if !varies {
        Display::tex("\\frac{\\partial M}{\\partial q} = 0")
    } else {
        Display::tex(format!("M = M({})", dep_tex.join(", ")))
    };
    p.step(math, why);
}

/// The grid search and the closed form agree: the same extreme values (to 1e-9 of the
/// entry's scale, the rounding of evaluating it) and the same number of maximisers and
/// minimisers, each within a grid step.
fn harmonic_agrees(
    x: &facts::Extremes,
    max: f64,
    argmax: &[f64],
    min: f64,
    argmin: &[f64],
) -> bool {
    let scale = 1.0 + max.abs().max(min.abs());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * scale;
    let same_points = |grid: &[Vec<f64>], exact: &[f64]| {
        grid.len() == exact.len()
            && exact.iter().all(|e| {
                grid.iter().any(|g| {
                    let d = (g[0] - e).rem_euclid(2.0 * std::f64::consts::PI);
                    d.min(2.0 * std::f64::consts::PI - d) < 1e-2
                })
            })
    };
    close(x.max, max)
        && close(x.min, min)
        && same_points(&x.argmax, argmax)
        && same_points(&x.argmin, argmin)
}

/// `e = a + b cos(h q_j) + c sin(h q_j)` written as a textbook would: with c_j, s_j for
/// h = 1, with c_j² (or s_j c_j) when only one term of the second harmonic is present.
fn harmonic_row(pr: &Printer, label: &str, hm: &facts::Harmonic, abs: bool) -> Row {
    let i = hm.joint as u32 + 1;
    let (cos, sin) = (pr.tex(&Expr::cos_q(i)), pr.tex(&Expr::sin_q(i)));
    let mut terms: Vec<(Expr, String)> = Vec::new();
    match hm.order {
        1 => {
            terms.push((hm.a.clone(), String::new()));
            terms.push((hm.b.clone(), cos));
            terms.push((hm.c.clone(), sin));
        }
        _ if hm.c.is_zero() => {
            // b cos 2q = 2b c² − b
            terms.push((&hm.a - &hm.b, String::new()));
            terms.push((Expr::int(2) * &hm.b, pr.tex(&Expr::cos_q(i).pow(2))));
        }
        _ if hm.b.is_zero() => {
            terms.push((hm.a.clone(), String::new()));
            terms.push((
                Expr::int(2) * &hm.c,
                pr.tex(&(Expr::sin_q(i) * Expr::cos_q(i))),
            ));
        }
        _ => {
            terms.push((hm.a.clone(), String::new()));
            terms.push((hm.b.clone(), pr.nt.harmonic("cos", 2, i as usize)));
            terms.push((hm.c.clone(), pr.nt.harmonic("sin", 2, i as usize)));
        }
    }
    let lhs = if abs {
        label.trim_matches('|').to_owned()
    } else {
        label.to_owned()
    };
    let mut parts = vec![Math::tex(lhs), Math::eq()];
    let mut first = true;
    for (coef, factor) in terms.iter().filter(|(c, _)| !c.is_zero()) {
        let single = coef.n_terms() == 1;
        // A placeholder (a coefficient too long to print) stands as its text.
        let (t, rounded) = match pr.value(coef) {
            Math::Value { tex, rounded } => (tex, rounded),
            other => (other.latex(), false),
        };
        let (neg, body) = match t.strip_prefix('-') {
            Some(rest) if single => (true, rest.to_owned()),
            _ => (false, t),
        };
        let body = if factor.is_empty() {
            body
        } else if single || !top_level_sum(&body) {
            if body == "1" {
                factor.clone()
            } else {
                format!("{body}\\,{factor}")
            }
        } else {
            format!("\\left({body}\\right){factor}")
        };
        if first {
            if neg {
                parts.push(Math::tex("-"));
            }
        } else {
            parts.push(Math::tex(if neg { " - " } else { " + " }));
        }
        parts.push(Math::Value { tex: body, rounded });
        first = false;
    }
    Row(parts)
}

/// True when the LaTeX `t` is a sum at its top level (a `+` or a binary `−` outside every
/// group), so that a factor after it needs parentheses.
fn top_level_sum(t: &str) -> bool {
    let mut depth = 0i32;
    let mut prev = ' ';
    for (k, ch) in t.char_indices() {
        match ch {
            '{' | '(' => depth += 1,
            '}' | ')' => depth -= 1,
            '+' if depth == 0 => return true,
            '-' if depth == 0 && k > 0 && prev != '{' => return true,
            _ => {}
        }
        if !ch.is_whitespace() {
            prev = ch;
        }
    }
    false
}
