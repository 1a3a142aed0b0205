//! The inertia matrix M(q) of a random robot, from the kinetic energy by König.

use rand_chacha::ChaCha8Rng;

use super::robot::draw_symbolic_robot;
use super::{Ctx, Draw, ExerciseKind, Variant, entry_lines};
use crate::exercise::verify::Quantity;
use crate::exercise::{Block, ExerciseError, Subject};
use crate::symbolic::Expr;

/// The kind `inertia-matrix`.
pub struct InertiaMatrix;

impl ExerciseKind for InertiaMatrix {
    fn id(&self) -> &'static str {
        "inertia-matrix"
    }

    fn title(&self) -> &'static str {
        "The inertia matrix $M(q)$"
    }

    fn description(&self) -> &'static str {
        "M(q) of a random 2-3 DoF robot (planar or spatial)"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let r = draw_symbolic_robot(ctx, rng)?;
        let (d, n) = (&r.d, r.n);
        if d.m.iter().all(Expr::is_constant) || d.m[(0, 1)].is_zero() {
            return Ok(Draw::Degenerate(
                "M is constant or has no coupling m_12".into(),
            ));
        }
        let slot = ctx.matrix_slot("M", "inertia matrix M(q), full n x n", &d.m, &r.symbols, n);
        ctx.check(&r.model, &slot, &d.m, Quantity::M, r.seed)?;
        let mut statement = r.statement;
        statement.push(Block::Text(format!(
            "Compute the kinetic energy $T$ by König and give the inertia matrix $M(q)$ ({n}×{n}, slot `{}`).",
            slot.id
        )));
        // Worked: per link the CoM position, its velocity, the angular velocity in the
        // link frame and T_i by König, then T and its coefficients.
        let mut solution = vec![Block::Text(
            "Link by link: the position of the centre of mass in the base frame, its velocity $v_{ci} = J_{Li}\\dot q$, the angular velocity expressed in the link frame ${}^i\\omega_i = {}^0R_i^T\\omega_i$, and the kinetic energy by König, $T_i = \\frac12 m_i v_{ci}^Tv_{ci} + \\frac12\\,{}^i\\omega_i^T\\,I_{ci}\\,{}^i\\omega_i$:".to_owned(),
        )];
        let col =
            |v: &nalgebra::Vector3<Expr>| crate::page::tex::pmatrix(3, 1, |r, _| v[r].to_latex());
        for (k, l) in d.links.iter().enumerate() {
            let i = k + 1;
            solution.push(Block::Math(format!(
                "r_{{c{i}}} = {}, \\qquad v_{{c{i}}} = {}, \\qquad {{}}^{i}\\omega_{i} = {}",
                col(&l.r_c),
                col(&l.v_c),
                col(&l.omega_local)
            )));
            solution.push(Block::Math(format!("T_{i} = {}", l.kinetic.to_latex())));
        }
        solution.push(Block::Math(format!("T = {}", d.t.to_latex())));
        solution.push(Block::Text(
            "From $T = \\frac12 \\dot q^T M(q) \\dot q$:".to_owned(),
        ));
        solution.extend(entry_lines("m", &d.m, true));
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots: vec![slot],
            subject: Subject::Robot(r.model),
        })))
    }
}
