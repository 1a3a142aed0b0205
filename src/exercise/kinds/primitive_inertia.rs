//! The inertia matrix I_c of a homogeneous primitive body about its CoM.

use crate::page::Outcome;
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

use super::body::{draw_body, dyn_m, to_f64};
use super::{Ctx, Draw, ExerciseKind, Variant, pmatrix};
use crate::exercise::{Block, ExerciseError, Subject, verify};

/// The kind `primitive-inertia`.
pub struct PrimitiveInertia;

impl ExerciseKind for PrimitiveInertia {
    fn id(&self) -> &'static str {
        "primitive-inertia"
    }

    fn title(&self) -> &'static str {
        "Inertia matrix of a primitive body"
    }

    fn description(&self) -> &'static str {
        "inertia matrix I_c of a homogeneous primitive body"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let b = draw_body(ctx, rng)?;
        let i_c = dyn_m(&b.i_c);
        let slot = ctx.matrix_slot(
            "I_c",
            "inertia matrix I_c about the CoM in the body frame (3x3)",
            &i_c,
            &[],
            0,
        );
        ctx.parsed_entries(&slot, &i_c)?;
        let err = verify::check_inertia(&b.body, &Vector3::zeros(), &to_f64(&b.i_c))
            .map_err(|d| ctx.verification(&slot.id, d))?;
        ctx.record(
            &slot.id,
            "the key against exact quadrature of $\\int_B (r^Tr E - r r^T)\\,dm$",
            Outcome::Numeric {
                points: 1,
                max_rel_err: err,
                tol: verify::VERIFY_TOL,
            },
        );
        Ok(Draw::Variant(Box::new(Variant {
            statement: vec![Block::Text(format!(
                "Consider {}. Give its inertia matrix $I_c$ about the centre of mass, in the body frame whose axes are the axes of symmetry (answer slot `{}`, a 3×3 matrix in kg m²).",
                b.text, slot.id
            ))],
            solution: vec![
                Block::Text("The inertia matrix about the centre of mass is the integral over the body of the mass elements' contributions, with $r = (x, y, z)$ the position of $dm$ from the centre of mass:".to_owned()),
                Block::Math("I_c = \\int_B \\left(r^T r\\,E - r\\,r^T\\right) dm, \\qquad I_{xx} = \\int_B (y^2 + z^2)\\,dm, \\quad I_{xy} = -\\int_B x\\,y\\,dm, \\ \\dots".to_owned()),
                Block::Text("By symmetry the products of inertia vanish; the moments follow from the table of body inertia matrices in the course notes:".to_owned()),
                Block::Math(format!("I_c = {}", pmatrix(&i_c))),
            ],
            slots: vec![slot],
            subject: Subject::Body(b.body),
        })))
    }
}
