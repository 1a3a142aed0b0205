//! The gravity vector g(q) of a random robot, from its potential energy.

use rand_chacha::ChaCha8Rng;

use super::robot::draw_symbolic_robot;
use super::{Ctx, Draw, ExerciseKind, Variant, column, entry_lines};
use crate::exercise::verify::Quantity;
use crate::exercise::{Block, ExerciseError, Subject};
use crate::symbolic::Expr;

/// The kind `gravity`.
pub struct Gravity;

impl ExerciseKind for Gravity {
    fn id(&self) -> &'static str {
        "gravity"
    }

    fn title(&self) -> &'static str {
        "The gravity vector $g(q)$"
    }

    fn description(&self) -> &'static str {
        "gravity vector g(q) for a given gravity direction"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let r = draw_symbolic_robot(ctx, rng)?;
        let (d, n) = (&r.d, r.n);
        if d.g.iter().all(Expr::is_zero) {
            return Ok(Draw::Degenerate("g(q) is zero".into()));
        }
        let g = column(&d.g);
        let slot = ctx.matrix_slot("g", "gravity vector g(q) (n x 1)", &g, &r.symbols, n);
        ctx.check(&r.model, &slot, &g, Quantity::G, r.seed)?;
        let mut statement = r.statement;
        statement.push(Block::Text(format!(
            "Compute the potential energy $U(q)$ and give the gravity vector $g(q) = (\\partial U / \\partial q)^T$ (slot `{}`, {n}×1).",
            slot.id
        )));
        let mut solution = vec![Block::Math(format!("U = {}", d.u.to_latex()))];
        solution.extend(entry_lines("g", &g, false));
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots: vec![slot],
            subject: Subject::Robot(r.model),
        })))
    }
}
