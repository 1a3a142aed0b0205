//! A linear parametrization u = Y(q, q̇, q̈) a with a minimal number of coefficients of a
//! random robot (the exam question "give a linear parametrization with a minimal number
//! of dynamic coefficients").
//!
//! The student chooses p, so the two slots have free shapes: `eN-a` (a column of any
//! length, the coefficients) and `eN-Y` (N rows, any number of columns), graded together
//! by [`crate::exercise::grade`] with the exact checker [`crate::regressor::check()`]: any
//! valid minimal parametrization is correct, not only the key's.

use nalgebra::DMatrix;
use rand_chacha::ChaCha8Rng;

use super::robot::draw_symbolic_robot;
use super::{Ctx, Draw, ExerciseKind, Variant, column, entry_lines, pmatrix};
use crate::exercise::{Block, Entry, ExerciseError, Expected, KeySlot, SYMBOLIC_TOL, Subject};
use crate::page::Outcome;
use crate::regressor::{self, Pivot};
use crate::symbolic::{Budget, Expr};

/// The kind `parametrization`.
pub struct Parametrization;

/// Largest number of coefficients of a drawn variant: a longer answer is not an exam
/// question (a spatial RRR can need more than a dozen); such draws are redrawn.
const MAX_P: usize = 12;

fn entry(e: &Expr) -> Entry {
    Entry {
        text: e.to_text(),
        latex: e.to_latex(),
    }
}

impl ExerciseKind for Parametrization {
    fn id(&self) -> &'static str {
        "parametrization"
    }

    fn title(&self) -> &'static str {
        "Linear parametrization $u = Y(q,\\dot q,\\ddot q)\\,a$ with a minimal number of coefficients"
    }

    fn description(&self) -> &'static str {
        "a minimal linear parametrization u = Y(q, qd, qdd) a of a random robot (any valid one is accepted)"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let r = draw_symbolic_robot(ctx, rng)?;
        let (d, n, id) = (&r.d, r.n, ctx.id);
        let budget = Budget::current();
        let tau = regressor::torque(d);
        let par = regressor::parametrize(&tau, budget)
            .map_err(|e| ctx.verification(&ctx.slot_id("Y"), e.to_string()))?;
        let p = par.a.len();
        if p > MAX_P {
            return Ok(Draw::Degenerate(format!(
                "{p} coefficients (more than {MAX_P})"
            )));
        }
        // The key must pass the checker the students' answers go through.
        let proof = regressor::check(&par.tau, &par.a, &par.y, budget)
            .map_err(|f| ctx.verification(&ctx.slot_id("Y"), f.to_string()))?;
        let (a_id, y_id) = (ctx.slot_id("a"), ctx.slot_id("Y"));
        ctx.record(
            &y_id,
            &format!(
                "the key of `{a_id}`, `{y_id}`: $Y a = M\\ddot q + c + g$ exactly, columns of $Y$ and coefficients independent (exact ranks {} and {})",
                proof.rank_y, proof.rank_a
            ),
            Outcome::Exact,
        );
        let mut statement = r.statement;
        statement.push(Block::Text(format!(
            "The dynamic model $u = M(q)\\ddot q + c(q,\\dot q) + g(q)$ of this robot is linear in a set of dynamic coefficients. Give a linear parametrization $u = Y(q,\\dot q,\\ddot q)\\,a$ with a minimal number $p$ of coefficients: the coefficients $a = (a_1, \\dots, a_p)^T$, expressions in the robot's parameters only (slot `{id}-a`, a list of $p$ entries), and the regressor $Y$, a ${n} \\times p$ matrix in $q_i$, $\\dot q_i$, $\\ddot q_i$ only (slot `{id}-Y`, {n} rows of $p$ entries; write `qdd1` for $\\ddot q_1$). Any minimal parametrization is accepted; $p$ is for you to find."
        )));
        let solution = worked_solution(&par, &proof);
        let symbols = r.symbols.clone();
        let a_slot = KeySlot {
            id: a_id.clone(),
            kind: ctx.kind,
            prompt: "coefficients a (a list of p expressions in the parameters)".to_owned(),
            expected: Expected::Coefficients {
                regressor: y_id.clone(),
                entries: par.a.iter().map(entry).collect(),
            },
            tolerance: SYMBOLIC_TOL,
            symbols: symbols.clone(),
            dof: n,
        };
        let y_slot = KeySlot {
            id: y_id,
            kind: ctx.kind,
            prompt: format!("regressor Y ({n} rows of p entries in q, qd, qdd)"),
            expected: Expected::Regressor {
                coefficients: a_id,
                tau: tau.iter().map(entry).collect(),
                p,
                entries: (0..n)
                    .map(|k| (0..p).map(|j| entry(&par.y[(k, j)])).collect())
                    .collect(),
            },
            tolerance: SYMBOLIC_TOL,
            symbols,
            dof: n,
        };
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots: vec![a_slot, y_slot],
            subject: Subject::Robot(r.model),
        })))
    }
}

/// The worked solution: τ entry by entry, how the coefficients are found (each one the
/// coefficient of a state monomial in some τ_k, every other such coefficient a rational
/// combination of them), the key's a and Y, and why p is minimal.
fn worked_solution(par: &regressor::Parametrization, proof: &regressor::Proof) -> Vec<Block> {
    let p = par.a.len();
    let mut out = vec![Block::Text(
        "Write the model $u = M(q)\\ddot q + c(q,\\dot q) + g(q)$ entry by entry, expanded: every term is a number times a product of parameters times a product of functions of the state ($\\ddot q_j$, $\\dot q_i \\dot q_j$, $\\cos$, $\\sin$ of the joint angles, prismatic $q_i$).".to_owned(),
    )];
    let tau = column(&nalgebra::DVector::from_vec(par.tau.clone()));
    out.extend(entry_lines("u", &tau, false));
    out.push(Block::Text(
        "Collect in each $u_k$ the factor of every state function: a polynomial in the parameters. Take these polynomials in turn (joint 1 first; inertial terms, then velocity terms, then gravity terms): each one that is not a rational combination of those already chosen becomes a new coefficient (scaled to integer coefficients), every other one is written as such a combination, and its state function goes into the columns of $Y$ of the coefficients it combines. So the coefficients group the link parameters exactly as they always appear together in the model:".to_owned(),
    ));
    for (j, (aj, pv)) in par.a.iter().zip(&par.pivots).enumerate() {
        out.push(Block::Math(format!("a_{{{}}} = {}", j + 1, aj.to_latex())));
        out.push(Block::Text(format!(
            "$a_{{{}}}$ is {}.",
            j + 1,
            pivot_text(pv)
        )));
    }
    out.push(Block::Math(format!(
        "Y(q,\\dot q,\\ddot q) = {}",
        pmatrix(&par.y)
    )));
    out.push(Block::Text(format!(
        "Check: $Y a$ expands to $M\\ddot q + c + g$ exactly. The {p} columns of $Y$ are linearly independent functions (rank {}) and the {p} coefficients are linearly independent polynomials (rank {}), so the model's coefficient matrix has rank {p}: no parametrization has fewer than {p} coefficients. Any other minimal one is $a' = T a$, $Y' = Y T^{{-1}}$ for an invertible {p}×{p} matrix $T$ of numbers (a rescaled, reordered or recombined set of coefficients), and is equally correct.",
        proof.rank_y, proof.rank_a
    )));
    out
}

/// Where a coefficient came from, in prose with inline math.
fn pivot_text(pv: &Pivot) -> String {
    let state = if pv.state.0.is_empty() {
        "1".to_owned()
    } else {
        pv.state.to_expr().to_latex()
    };
    let mut s = format!("the factor of ${state}$ in $u_{{{}}}$", pv.joint);
    if pv.scale != num_rational::BigRational::from_integer(1.into()) {
        s.push_str(&format!(
            ", divided by ${}$",
            Expr::rational(pv.scale.clone()).to_latex()
        ));
    }
    s
}

/// The key's Y as a matrix of expressions (tests and the grader's messages).
pub fn key_matrix(entries: &[Vec<Entry>]) -> DMatrix<Expr> {
    let rows = entries.len();
    let cols = entries.first().map_or(0, Vec::len);
    DMatrix::from_fn(rows, cols, |r, c| {
        crate::symbolic::parse(&entries[r][c].text).unwrap_or_else(|_| Expr::zero())
    })
}
