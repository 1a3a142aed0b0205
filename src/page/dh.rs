//! The one Denavit–Hartenberg table of a robot file, as LaTeX cells: the robot page
//! lays it out as an array, the exercise sheets as a table.

use super::tex;
use crate::robot::{JointFrame, JointKind, Model, Param};
use crate::symbolic::{Expr, Notation};

/// The LaTeX of a parameter of a robot file: its number as written, its symbol
/// (`d_{c1}`, `-a_2`) or its multiple of π.
pub fn param(p: &Param) -> String {
    match p {
        Param::Number { text, .. } => text.clone(),
        Param::Pi { num, den } => tex::pi_multiple(*num, *den),
        Param::Symbol { name, negated } => {
            let t = Expr::try_param(name)
                .map(|e| e.to_latex())
                // The loader accepts only valid symbol names; should one get here
                // anyway, it is printed as escaped text, never as raw LaTeX.
                .unwrap_or_else(|_| tex::text(name));
            if *negated { format!("-{t}") } else { t }
        }
    }
}

/// `var + p` (`q_1`, `q_1 + \frac{\pi}{2}`, `q_2 - d_1`): a joint variable added to
/// the constant part `p` of its DH entry.
fn with_var(p: &str, var: &str) -> String {
    if p == "0" {
        var.to_owned()
    } else if p.starts_with('-') {
        format!("{var} {p}")
    } else {
        format!("{var} + {p}")
    }
}

/// One row of the DH table, as LaTeX.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DhCells {
    /// The joint number, 1-based.
    pub i: usize,
    /// `R` or `P`.
    pub kind: &'static str,
    pub a: String,
    pub alpha: String,
    /// `d_i`, with the joint variable for a prismatic joint.
    pub d: String,
    /// `θ_i`, with the joint variable for a revolute joint.
    pub theta: String,
}

/// The DH rows of the joints of `model` given by DH parameters (a joint placed by a URDF
/// origin has none), the joint variables written in `nt`; `value` writes the
/// parameters `a_i`, `d_i` and `θ_i` (e.g. [`param`], or their numbers), while `α_i` is
/// always written by [`param`]. The first error of `value` is the result.
pub fn dh_rows<E>(
    model: &Model,
    nt: &Notation,
    value: impl Fn(&Param) -> Result<String, E>,
) -> Result<Vec<DhCells>, E> {
    let mut rows = Vec::new();
    for (k, j) in model.joints.iter().enumerate() {
        let JointFrame::Dh(r) = &j.frame else {
            continue;
        };
        let i = k + 1;
        let var = nt.q(i);
        let (d, theta) = match j.kind {
            JointKind::Revolute => (value(&r.d)?, with_var(&value(&r.theta)?, &var)),
            JointKind::Prismatic => (with_var(&value(&r.d)?, &var), value(&r.theta)?),
        };
        rows.push(DhCells {
            i,
            kind: match j.kind {
                JointKind::Revolute => "R",
                JointKind::Prismatic => "P",
            },
            a: value(&r.a)?,
            alpha: param(&r.alpha),
            d,
            theta,
        });
    }
    Ok(rows)
}
