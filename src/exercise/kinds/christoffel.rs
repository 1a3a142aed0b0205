//! The Christoffel matrices C_k(q) and the vector c(q, q̇) of a random robot, given M(q).

use rand_chacha::ChaCha8Rng;

use super::robot::draw_symbolic_robot;
use super::{Ctx, Draw, ExerciseKind, Variant, column, entry_lines, pmatrix};
use crate::exercise::verify::Quantity;
use crate::exercise::{Block, ExerciseError, Subject};
use crate::symbolic::Expr;

/// The kind `christoffel`.
pub struct Christoffel;

impl ExerciseKind for Christoffel {
    fn id(&self) -> &'static str {
        "christoffel"
    }

    fn title(&self) -> &'static str {
        "Christoffel matrices $C_k$ and $c(q,\\dot q)$"
    }

    fn description(&self) -> &'static str {
        "Christoffel matrices C_k and c(q, qd) of a random robot"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let r = draw_symbolic_robot(ctx, rng)?;
        let (d, n, id) = (&r.d, r.n, ctx.id);
        if d.c.iter().all(Expr::is_zero) {
            return Ok(Draw::Degenerate("c(q, qd) is zero".into()));
        }
        let mut statement = r.statement;
        statement.push(Block::Text(format!(
            "Its inertia matrix is given below. Give the Christoffel matrices $C_k(q)$, $k = 1, \\dots, {n}$ (slots `{id}-C1` … `{id}-C{n}`, with entries $c_{{kij}}$) and the vector $c(q,\\dot q)$ (slot `{id}-c`)."
        )));
        statement.extend(entry_lines("m", &d.m, true));
        let mut solution = vec![Block::Text("$c_{kij} = \\frac12 \\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)$, $c_k = \\dot q^T C_k(q) \\dot q$.".to_owned())];
        let mut slots = Vec::new();
        for (k, ck) in d.christoffel.iter().enumerate().take(n) {
            let slot = ctx.matrix_slot(
                &format!("C{}", k + 1),
                &format!("Christoffel matrix C_{} (n x n)", k + 1),
                ck,
                &r.symbols,
                n,
            );
            ctx.check(&r.model, &slot, ck, Quantity::C(k), r.seed)?;
            // Worked as in the notes: ∂M_k/∂q, its transpose and ∂M/∂q_k, then the
            // half sum.
            let dmk = nalgebra::DMatrix::from_fn(n, n, |i, j| d.dm[j][(i, k)].clone());
            solution.push(Block::Math(format!(
                "\\frac{{\\partial M_{k1}}}{{\\partial q}} = {}, \\qquad \\frac{{\\partial M}}{{\\partial q_{k1}}} = {}",
                pmatrix(&dmk),
                pmatrix(&d.dm[k]),
                k1 = k + 1
            )));
            solution.push(Block::Math(format!(
                "C_{k1} = \\frac12\\left(\\frac{{\\partial M_{k1}}}{{\\partial q}} + \\left(\\frac{{\\partial M_{k1}}}{{\\partial q}}\\right)^T - \\frac{{\\partial M}}{{\\partial q_{k1}}}\\right)",
                k1 = k + 1
            )));
            solution.push(Block::Math(format!("C_{} = {}", k + 1, pmatrix(ck))));
            slots.push(slot);
        }
        let c = column(&d.c);
        let slot = ctx.matrix_slot("c", "vector c(q, qd) (n x 1)", &c, &r.symbols, n);
        ctx.check(&r.model, &slot, &c, Quantity::Coriolis, r.seed)?;
        solution.extend(entry_lines("c", &c, false));
        slots.push(slot);
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots,
            subject: Subject::Robot(r.model),
        })))
    }
}
