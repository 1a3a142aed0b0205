//! Steiner: the inertia matrix of a body about a point shifted from its CoM.

use crate::page::Outcome;
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

use super::body::{draw_body, dyn_m, nice_vector, to_f64, vec_tex};
use super::{Ctx, Draw, ExerciseKind, Variant, pmatrix};
use crate::exercise::{Block, ExerciseError, Subject, verify};
use crate::rigid_body::steiner;

/// The kind `steiner`.
pub struct Steiner;

impl ExerciseKind for Steiner {
    fn id(&self) -> &'static str {
        "steiner"
    }

    fn title(&self) -> &'static str {
        "The Steiner theorem"
    }

    fn description(&self) -> &'static str {
        "Steiner: inertia matrix about a point shifted from the CoM"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let b = draw_body(ctx, rng)?;
        let (k, r) = nice_vector(rng, -10, 10);
        if k.iter().filter(|x| **x != 0).count() < 2 {
            return Ok(Draw::Degenerate(
                "the shift has fewer than two non-zero components".into(),
            ));
        }
        let i_o = steiner(&b.i_c, b.mass.clone(), &r);
        let slot = ctx.matrix_slot(
            "I_O",
            "inertia matrix about the point O (3x3)",
            &dyn_m(&i_o),
            &[],
            0,
        );
        ctx.parsed_entries(&slot, &dyn_m(&i_o))?;
        let shift = Vector3::new(k[0] as f64, k[1] as f64, k[2] as f64) / 100.0;
        let err = verify::check_inertia(&b.body, &shift, &to_f64(&i_o))
            .map_err(|d| ctx.verification(&slot.id, d))?;
        ctx.record(
            &slot.id,
            "the key against exact quadrature of $\\int_B (\\rho^T\\rho E - \\rho\\rho^T)\\,dm$ about $O$",
            Outcome::Numeric {
                points: 1,
                max_rel_err: err,
                tol: verify::VERIFY_TOL,
            },
        );
        Ok(Draw::Variant(Box::new(Variant {
            statement: vec![Block::Text(format!(
                "Consider {}. Its centre of mass lies at $r = {}$ m from a point $O$, in axes parallel to the body axes. Give the inertia matrix $I_O$ about $O$ in these axes (slot `{}`, 3×3, kg m²).",
                b.text,
                vec_tex(&k),
                slot.id
            ))],
            solution: vec![
                Block::Math(format!("I_c = {}", pmatrix(&dyn_m(&b.i_c)))),
                Block::Text(
                    "By Steiner, $I_O = I_c + m\\,(r^T r\\,E - r\\,r^T) = I_c + m\\,S^T(r) S(r)$:"
                        .to_owned(),
                ),
                Block::Math(format!("I_O = {}", pmatrix(&dyn_m(&i_o)))),
            ],
            slots: vec![slot],
            subject: Subject::Body(b.body),
        })))
    }
}
