//! The worked example of CONTRIBUTING.md's recipe "Add an exercise kind" (unit tests
//! only): the kinetic energy ½ m v² of a point mass. Everything the kind needs is this
//! file, the `Kind::Demo` variant and its arm in `Kind::definition`.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{Ctx, Draw, ExerciseKind, Variant};
use crate::exercise::robot::{decimal_text, hundredths_expr};
use crate::exercise::{Block, ExerciseError, Subject, verify};
use crate::rigid_body::{Body, Primitive};
use crate::symbolic::{Expr, Point};

/// The kind `demo`.
pub struct Demo;

impl ExerciseKind for Demo {
    fn id(&self) -> &'static str {
        "demo"
    }

    fn title(&self) -> &'static str {
        "Kinetic energy of a point mass"
    }

    fn description(&self) -> &'static str {
        "T = m v^2 / 2 of a point mass (recipe example)"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let km: i64 = 50 * rng.random_range(1..=10);
        let kv: i64 = 10 * rng.random_range(-20..=20);
        if kv == 0 {
            return Ok(Draw::Degenerate("zero velocity".into()));
        }
        let t = Expr::ratio(1, 2) * hundredths_expr(km) * hundredths_expr(kv).pow(2);
        let tv = t.eval(&Point::new(&[], &[], &[])).unwrap_or(f64::NAN);
        let slot = ctx.number_slot("T", "kinetic energy T in J", tv, Some(&t));
        // Verification: the printed key parses back, and an independent floating-point
        // evaluation of m v² / 2 agrees (both round once or twice: 1e-12 relative).
        verify::roundtrip(&t.to_text(), &t).map_err(|d| ctx.verification(&slot.id, d))?;
        let (m, v) = (km as f64 / 100.0, kv as f64 / 100.0);
        if (0.5 * m * v * v - tv).abs() > 1e-12 * tv.abs() {
            return Err(ctx.verification(&slot.id, format!("{tv} is not m v^2 / 2")));
        }
        Ok(Draw::Variant(Box::new(Variant {
            statement: vec![Block::Text(format!(
                "A point mass $m = {}$ kg moves with speed $v = {}$ m/s. Give its kinetic energy $T$ (slot `{}`, in J).",
                decimal_text(km),
                decimal_text(kv),
                slot.id
            ))],
            solution: vec![Block::Math(format!(
                "T = \\frac12 m v^2 = {}",
                t.to_latex()
            ))],
            slots: vec![slot],
            // A point mass: a sphere of radius 0.
            subject: Subject::Body(Body {
                mass: m,
                shape: Primitive::SolidSphere { r: 0.0 },
            }),
        })))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use crate::exercise::grade::Answer;
    use crate::exercise::{Expected, Kind, generate, grade, render};

    #[test]
    fn the_recipe_kind_gives_a_verified_gradable_sheet() {
        let sheet = generate(3, 4, &[Kind::Demo]).unwrap();
        assert_eq!(sheet.exercises.len(), 4);
        let md = render::markdown(&sheet, true).unwrap();
        assert!(md.contains("Kinetic energy of a point mass [demo]"), "{md}");
        let key = sheet.key();
        let json = render::key_json(&sheet).unwrap();
        assert!(json.contains("\"kind\": \"demo\""), "{json}");
        // The key itself scores full marks; a wrong number does not.
        let mut answers = BTreeMap::new();
        for s in &key.slots {
            let Expected::Number { value, .. } = &s.expected else {
                panic!("{}: not a number slot", s.id);
            };
            answers.insert(s.id.clone(), Answer::One(format!("{value}")));
        }
        let report = grade(&key, &answers, "answers.json").unwrap();
        assert_eq!(report.score, report.max_score);
        answers.insert(key.slots[0].id.clone(), Answer::One("1234.5".into()));
        let report = grade(&key, &answers, "answers.json").unwrap();
        assert!(report.score < report.max_score);
    }
}
