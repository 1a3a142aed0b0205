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
        // Worked: the CoM positions in the base frame, then U = −Σ m_i gᵀ r_ci.
        let mut solution = vec![Block::Text(
            "The centres of mass in the base frame, from the product of the link transforms applied to $r_{ci}$:".to_owned(),
        )];
        for (k, l) in d.links.iter().enumerate() {
            solution.push(Block::Math(format!(
                "r_{{0,c{}}} = {}",
                k + 1,
                crate::page::tex::pmatrix(3, 1, |r, _| l.r_c[r].to_latex())
            )));
        }
        solution.push(Block::Text(
            "Gravity is the only potential, $U = -\\sum_i m_i\\, g^T r_{0,ci}$:".to_owned(),
        ));
        solution.push(Block::Math(format!("U = {}", d.u.to_latex())));
        solution.extend(entry_lines("g", &g, false));
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots: vec![slot],
            subject: Subject::Robot(r.model),
        })))
    }
}
