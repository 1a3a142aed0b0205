//! König: the kinetic energy of a body from the velocity of its CoM and its angular
//! velocity.

use crate::page::Outcome;
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

use super::body::{draw_body, dyn_m, nice_vector, vec_tex};
use super::{Ctx, Draw, ExerciseKind, Variant, number_text, pmatrix};
use crate::exercise::{Block, ExerciseError, Subject, verify};
use crate::rigid_body::koenig_kinetic_energy;

/// The kind `koenig`.
pub struct Koenig;

impl ExerciseKind for Koenig {
    fn id(&self) -> &'static str {
        "koenig"
    }

    fn title(&self) -> &'static str {
        "Kinetic energy by König"
    }

    fn description(&self) -> &'static str {
        "König: kinetic energy of a body given v_c and omega"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let b = draw_body(ctx, rng)?;
        let (kv, v_c) = nice_vector(rng, -20, 20);
        let (kw, omega) = nice_vector(rng, -40, 40);
        if kw.iter().all(|x| *x == 0) || kv.iter().all(|x| *x == 0) {
            return Ok(Draw::Degenerate("zero velocity".into()));
        }
        let t = koenig_kinetic_energy(b.mass.clone(), &v_c, &omega, &b.i_c);
        let tv = t
            .eval(&crate::symbolic::Point::new(&[], &[], &[]))
            .unwrap_or(f64::NAN);
        let slot = ctx.number_slot("T", "kinetic energy T in J", tv, Some(&t));
        verify::roundtrip(&t.to_text(), &t).map_err(|d| ctx.verification(&slot.id, d))?;
        let f = |k: &[i64; 3]| Vector3::new(k[0] as f64, k[1] as f64, k[2] as f64) / 100.0;
        let err = verify::check_kinetic(&b.body, &f(&kv), &f(&kw), tv)
            .map_err(|d| ctx.verification(&slot.id, d))?;
        ctx.record(
            &slot.id,
            "the key against exact quadrature of $\\frac12\\int_B |v_c + \\omega \\times r|^2 dm$",
            Outcome::Numeric {
                points: 1,
                max_rel_err: err,
                tol: verify::VERIFY_TOL,
            },
        );
        Ok(Draw::Variant(Box::new(Variant {
            statement: vec![Block::Text(format!(
                "Consider {}. Its centre of mass moves with $v_c = {}$ m/s and it rotates with $\\omega = {}$ rad/s, both in the body frame. Give its kinetic energy $T$ (slot `{}`, in J, 0.1 % tolerance).",
                b.text,
                vec_tex(&kv),
                vec_tex(&kw),
                slot.id
            ))],
            solution: vec![
                Block::Math(format!("I_c = {}", pmatrix(&dyn_m(&b.i_c)))),
                Block::Text(
                    "By König, $T = \\frac12 m\\,v_c^T v_c + \\frac12 \\omega^T I_c\\,\\omega$:"
                        .to_owned(),
                ),
                Block::Math(format!(
                    "T = {} \\approx {}\\ \\mathrm{{J}}",
                    t.to_latex(),
                    number_text(tv)
                )),
            ],
            slots: vec![slot],
            subject: Subject::Body(b.body),
        })))
    }
}
