//! The random points every verifier uses: parameter values, a configuration and a
//! velocity, and the one relative-error measure of an exact expression against a number.
//! The derivation's checks, the exercise keys and the grader all draw their points here,
//! so "checked at random points" means the same thing everywhere.

use std::collections::BTreeMap;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::robot::{Model, Param};
use crate::symbolic::{Expr, Point, SymbolicError};

/// Range of the random joint positions (rad or m): a few turns of every revolute joint's
/// sine and cosine, away from any special angle.
pub const Q_RANGE: std::ops::Range<f64> = -3.0..3.0;
/// Range of the random joint velocities.
pub const QD_RANGE: std::ops::Range<f64> = -2.0..2.0;
/// Range of a random parameter value, or of the factor applied to its `[values]` entry.
pub const PARAM_RANGE: std::ops::Range<f64> = 0.5..1.5;

/// Random values of the symbols of `model`: each symbol's `[values]` entry scaled by a
/// factor in [`PARAM_RANGE`] when `perturb` (kept as it is otherwise), a value in
/// [`PARAM_RANGE`] when it has none; constants given as multiples of π are kept. The
/// identities checked hold for every value, so the values need not be physical.
pub fn random_values(model: &Model, rng: &mut ChaCha8Rng, perturb: bool) -> BTreeMap<String, f64> {
    let mut values = BTreeMap::new();
    for name in model.symbols() {
        let base = model.values.get(&name);
        let v = match base {
            Some(Param::Pi { .. }) => base.and_then(Param::constant).unwrap_or(0.0),
            Some(p) => {
                let v = p.constant().unwrap_or(1.0);
                if perturb {
                    v * rng.random_range(PARAM_RANGE)
                } else {
                    v
                }
            }
            None => rng.random_range(PARAM_RANGE),
        };
        values.insert(name, v);
    }
    values
}

/// A random configuration and velocity of `n` joints.
pub fn random_state(n: usize, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let q: Vec<f64> = (0..n).map(|_| rng.random_range(Q_RANGE)).collect();
    let qd: Vec<f64> = (0..n).map(|_| rng.random_range(QD_RANGE)).collect();
    (q, qd)
}

/// The evaluation point of `q`, `qd` (no accelerations) and parameter values.
pub fn point<'a>(
    q: &[f64],
    qd: &[f64],
    values: impl IntoIterator<Item = (&'a String, &'a f64)>,
) -> Point {
    let mut p = Point::new(q, qd, &vec![0.0; q.len()]);
    for (k, v) in values {
        p = p.with_param(k, *v);
    }
    p
}

/// Random parameter values, then a random state, of `model`, and their point.
pub fn random_point(
    model: &Model,
    rng: &mut ChaCha8Rng,
    perturb: bool,
) -> (BTreeMap<String, f64>, Vec<f64>, Vec<f64>, Point) {
    let values = random_values(model, rng, perturb);
    let (q, qd) = random_state(model.dof(), rng);
    let p = point(&q, &qd, &values);
    (values, q, qd, p)
}

/// The value of `e` at `point` and its error against `x`, relative to `1 + Σ|terms|` of
/// `e` at the point (its magnitude), so that cancellation inside a large expression is
/// not mistaken for a disagreement. A NaN error is reported as infinite.
pub fn compare_at(e: &Expr, x: f64, point: &Point) -> Result<(f64, f64), SymbolicError> {
    let (v, magnitude) = e.eval_with_magnitude(point)?;
    let scale = 1.0 + magnitude;
    let err = (v - x).abs() / scale;
    Ok((v, if err.is_nan() { f64::INFINITY } else { err }))
}
