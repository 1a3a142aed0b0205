//! `dynbook expr`: normal form, LaTeX, partial derivatives and equality of expressions.

use anyhow::Context;

use dynbook::symbolic::{Expr, Symbol, parse};

use super::Outcome;

const SYNTAX: &str = "\
Syntax:
  numbers      2, 0.375, 1/2, 1.5e-3 (exact rationals)
  joints       q2 (coordinate), qd2 (velocity), qdd2 (acceleration); joints start at 1
  parameters   any other name: m2, l1, d_c2, I_c2zz, g0, n_r, theta
  operators    + - * ^ (integer exponent 0..64), / (only by a nonzero constant), ( )
  trigonometry sin(...) and cos(...) of integer multiples of joint angles plus a
               multiple of pi/2: cos(q1+q2), sin(2*q1 - q3), cos(q2 + pi/2), sin(pi/6)

The normal form expands angle sums and rewrites sin(q)^2 as 1 - cos(q)^2, so two
expressions are equal exactly when their normal forms are.

Examples:
  dynbook expr 'm2*(qd1 - d_c2*sin(q2)*qd2)^2'
  dynbook expr --latex 'I_c2zz + m2*d_c2^2 + l1*cos(q1) + l2*cos(q1+q2)'
  dynbook expr --diff q2 -- '-m2*d_c2*sin(q2)'
  dynbook expr --equal 'sin(q1+q2)' 'sin(q1)*cos(q2) + cos(q1)*sin(q2)'

Exit status: 0 success (or equal), 1 not equal, 2 bad input (with the column).";

/// Print the normal form of an expression, its LaTeX or a partial derivative, or
/// check that two expressions are equal.
#[derive(Debug, clap::Args)]
#[command(after_long_help = SYNTAX, after_help = "See --help for the syntax and examples.")]
pub struct Args {
    /// The expression (omit with --equal).
    #[arg(required_unless_present = "equal", conflicts_with = "equal")]
    expr: Option<String>,
    /// Print LaTeX in the course notes' notation instead of plain text.
    #[arg(long)]
    latex: bool,
    /// Print the partial derivative with respect to VAR (q2, qd2, qdd2 or a parameter).
    #[arg(long, value_name = "VAR")]
    diff: Option<String>,
    /// Print the display form (angle sums, common factors, collected masses) in the
    /// plain-text syntax instead of the normal form.
    #[arg(long, conflicts_with = "latex")]
    display: bool,
    /// Print the number of operations of the display form, counted as SymPy's
    /// count_ops does (one per +, -, *, /, power and sin/cos).
    #[arg(long, conflicts_with_all = ["latex", "display"])]
    count_ops: bool,
    /// Exit 0 when A and B are equal, 1 (printing A - B) when they are not.
    #[arg(long, num_args = 2, value_names = ["A", "B"], conflicts_with = "diff", allow_hyphen_values = true)]
    equal: Option<Vec<String>>,
}

fn show(e: &Expr, latex: bool) -> String {
    if latex { e.to_latex() } else { e.to_text() }
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    if let Some(pair) = &args.equal {
        let a = parse(&pair[0])?;
        let b = parse(&pair[1])?;
        let d = &a - &b;
        if d.is_zero() {
            super::println("equal")?;
            return Ok(Outcome::Success);
        }
        super::println(&format!("not equal: A - B = {}", show(&d, args.latex)))?;
        return Ok(Outcome::Failure);
    }
    let src = args.expr.as_deref().unwrap_or_default();
    let mut e = parse(src)?;
    if let Some(var) = &args.diff {
        let s: Symbol = var.parse().with_context(|| format!("--diff {var:?}"))?;
        e = e.diff(&s);
    }
    if args.display || args.count_ops {
        let t = e.display()?;
        let out = if args.count_ops {
            t.count_ops().to_string()
        } else {
            t.to_text()
        };
        super::println(&out)?;
        return Ok(Outcome::Success);
    }
    super::println(&show(&e, args.latex))?;
    Ok(Outcome::Success)
}
