//! Drawing a sheet: each exercise's kind ([`super::kinds`]) draws variants from the
//! sheet's generator until one is non-degenerate and new.

use std::collections::BTreeSet;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::kinds::{Ctx, Draw, Variant};
use super::{Exercise, ExerciseError, Kind, Sheet};

/// Largest number of exercises on one sheet.
pub const MAX_COUNT: usize = 200;

/// Draws per exercise before giving up on finding a non-degenerate, new variant.
const MAX_TRIES: usize = 40;

/// Generates a verified sheet of `count` exercises; kind `i` of the sheet is
/// `kinds[i % kinds.len()]` ([`Kind::DEFAULT`] when `kinds` is empty).
pub fn generate(seed: u64, count: usize, kinds: &[Kind]) -> Result<Sheet, ExerciseError> {
    if count == 0 || count > MAX_COUNT {
        return Err(ExerciseError::Count {
            count,
            max: MAX_COUNT,
        });
    }
    let kinds: Vec<Kind> = if kinds.is_empty() {
        Kind::DEFAULT.to_vec()
    } else {
        kinds.to_vec()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut seen = BTreeSet::new();
    let mut exercises = Vec::new();
    for i in 0..count {
        let kind = kinds[i % kinds.len()];
        let id = format!("e{}", i + 1);
        exercises.push(draw_exercise(kind, &id, &mut rng, &mut seen)?);
    }
    Ok(Sheet { seed, exercises })
}

/// Draws exercise `id` of kind `kind` at most [`MAX_TRIES`] times until a variant is
/// non-degenerate and its statement is not in `seen`.
fn draw_exercise(
    kind: Kind,
    id: &str,
    rng: &mut ChaCha8Rng,
    seen: &mut BTreeSet<String>,
) -> Result<Exercise, ExerciseError> {
    let def = kind.definition();
    let mut last = String::new();
    for _ in 0..MAX_TRIES {
        // A fresh context per try: checks of a discarded variant are not kept.
        let ctx = Ctx::new(id, kind);
        match def.draw(&ctx, rng)? {
            Draw::Variant(variant) => {
                let Variant {
                    statement,
                    solution,
                    slots,
                    subject,
                } = *variant;
                let fingerprint = format!("{kind:?}{statement:?}");
                if seen.insert(fingerprint) {
                    return Ok(Exercise {
                        id: id.to_owned(),
                        kind,
                        title: def.title().to_owned(),
                        statement,
                        solution,
                        slots,
                        subject,
                        checks: ctx.checks.into_inner(),
                    });
                }
                last = "duplicate of an earlier exercise".to_owned();
            }
            Draw::Degenerate(reason) => last = reason,
        }
    }
    Err(ExerciseError::Degenerate {
        exercise: id.to_owned(),
        kind: kind.id(),
        tries: MAX_TRIES,
        reason: last,
    })
}
