//! Independent re-verification of key entries before a sheet is written.
//!
//! * Every symbolic key entry is first parsed back from its plain-text form (the form a
//!   grader compares against) and must equal the derived value exactly.
//! * Robot answers are then compared with the numeric algorithms (CRBA for M, the
//!   Newton–Euler gravity pass for g, Christoffel symbols of the closed-form ∂M/∂q for
//!   C_k, the Coriolis vector for c, the numeric Ṁ for factorization questions) at random
//!   configurations and random parameter values.
//! * Rigid-body answers are compared with exact Gauss quadrature of the defining
//!   integrals over the body ([`crate::homework::quadrature`]).

use std::collections::BTreeMap;

use nalgebra::{DMatrix, Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::dynamics::{self, Data, NumericModel};
use crate::homework::quadrature;
use crate::rigid_body::Body;
use crate::robot::Model;
use crate::symbolic::{Expr, Point, parse};

/// Relative tolerance of the numeric re-verification: both sides take a few hundred
/// floating-point operations (≈1e-14 relative to the magnitude `1 + Σ|terms|`); 1e-9
/// leaves a wide margin and catches any wrong coefficient, sign or index.
pub const VERIFY_TOL: f64 = 1e-9;

/// Random points of the numeric re-verification per key entry.
pub const POINTS: usize = 4;

/// `text` parses back to exactly `expected`.
pub fn roundtrip(text: &str, expected: &Expr) -> Result<(), String> {
    let parsed = parse(text).map_err(|e| e.to_string())?;
    if &parsed == expected {
        Ok(())
    } else {
        Err(format!(
            "the printed key {text:?} does not parse back to the value"
        ))
    }
}

/// A random configuration, velocity and parameter values of `model`: each symbol's
/// `[values]` entry scaled by a factor in [0.5, 1.5] unless `exact_values` (the values
/// the sheet gives). The identities checked hold for every value.
pub fn random_point(
    model: &Model,
    rng: &mut ChaCha8Rng,
    exact_values: bool,
) -> (BTreeMap<String, f64>, Vec<f64>, Vec<f64>, Point) {
    crate::lagrange::sample::random_point(model, rng, !exact_values)
}

/// Which numeric algorithm a robot answer is compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// M(q), n×n, by the composite-rigid-body algorithm.
    M,
    /// g(q), n×1, by the Newton–Euler gravity pass.
    G,
    /// C_k(q), n×n, k 0-based, by Christoffel symbols of the closed-form ∂M/∂q.
    C(usize),
    /// c(q, q̇), n×1, by the numeric Coriolis vector.
    Coriolis,
    /// Ṁ(q, q̇), n×n.
    MDot,
}

/// The numeric value of `what` (column-major).
pub fn numeric(
    nm: &NumericModel,
    data: &mut Data,
    what: Quantity,
    q: &[f64],
    qd: &[f64],
) -> DMatrix<f64> {
    let n = nm.dof();
    match what {
        Quantity::M => dynamics::crba(nm, data, q).clone(),
        Quantity::G => {
            let g = dynamics::gravity(nm, data, q).clone();
            DMatrix::from_column_slice(n, 1, g.as_slice())
        }
        Quantity::C(k) => dynamics::christoffel(nm, data, q)[k].clone(),
        Quantity::Coriolis => {
            let c = dynamics::coriolis_vector(nm, data, q, qd).clone();
            DMatrix::from_column_slice(n, 1, c.as_slice())
        }
        Quantity::MDot => dynamics::inertia_matrix_derivative(nm, data, q, qd).clone(),
    }
}

impl Quantity {
    /// The numeric algorithm the key of this quantity is compared with, in words.
    pub fn algorithm(self) -> String {
        match self {
            Quantity::M => "the composite-rigid-body algorithm".to_owned(),
            Quantity::G => "the Newton–Euler gravity pass".to_owned(),
            Quantity::C(k) => format!(
                "the numeric Christoffel symbols $C_{}$ of the closed-form $\\partial M/\\partial q$",
                k + 1
            ),
            Quantity::Coriolis => "the numeric Coriolis vector".to_owned(),
            Quantity::MDot => "the numeric $\\dot M$".to_owned(),
        }
    }
}

/// Compares the key `entries` (row-major, parsed from their text) of `what` with the
/// numeric algorithm at [`POINTS`] random points; the largest relative error.
pub fn check_robot(
    model: &Model,
    what: Quantity,
    entries: &[Vec<Expr>],
    seed: u64,
) -> Result<f64, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst: f64 = 0.0;
    for _ in 0..POINTS {
        let (values, q, qd, point) = random_point(model, &mut rng, false);
        let nm = NumericModel::from_model(model, &values).map_err(|e| e.to_string())?;
        let mut data = Data::new(&nm);
        let num = numeric(&nm, &mut data, what, &q, &qd);
        if num.nrows() != entries.len() || entries.iter().any(|r| r.len() != num.ncols()) {
            return Err(format!("{what:?}: the key has the wrong shape"));
        }
        for (r, row) in entries.iter().enumerate() {
            for (c, e) in row.iter().enumerate() {
                let v = e.eval(&point).map_err(|err| err.to_string())?;
                let scale = 1.0 + e.eval_magnitude(&point).unwrap_or(v.abs());
                let err = (v - num[(r, c)]).abs() / scale;
                if err.is_nan() || err > VERIFY_TOL {
                    return Err(format!(
                        "{what:?} entry ({}, {}): key {v:.12e} vs numeric {:.12e} at q = {q:?}",
                        r + 1,
                        c + 1,
                        num[(r, c)]
                    ));
                }
                worst = worst.max(err);
            }
        }
    }
    Ok(worst)
}

/// Compares a rigid-body inertia matrix about the point at `-shift` from the CoM (i.e.
/// the CoM is at `shift` from the point) with quadrature of ∫ (ρᵀρ E − ρ ρᵀ) dm,
/// ρ = shift + r.
pub fn check_inertia(body: &Body, shift: &Vector3<f64>, key: &Matrix3<f64>) -> Result<f64, String> {
    let num: Matrix3<f64> = quadrature::integrate(body, |r| {
        let p = shift + r;
        Matrix3::identity() * p.dot(&p) - p * p.transpose()
    });
    let scale = num.abs().max().max(1e-12);
    let err = (num - key).abs().max() / scale;
    if err > VERIFY_TOL {
        return Err(format!(
            "inertia key differs from quadrature (relative error {err:.2e})"
        ));
    }
    Ok(err)
}

/// Compares a kinetic energy with quadrature of ∫ ½ |v_c + ω × r|² dm.
pub fn check_kinetic(
    body: &Body,
    v_c: &Vector3<f64>,
    omega: &Vector3<f64>,
    key: f64,
) -> Result<f64, String> {
    let num: f64 = quadrature::integrate(body, |r| {
        let v = v_c + omega.cross(r);
        0.5 * v.dot(&v)
    });
    let err = (num - key).abs() / num.abs().max(1e-12);
    if err > VERIFY_TOL {
        return Err(format!(
            "kinetic energy key {key} differs from quadrature {num} (relative error {err:.2e})"
        ));
    }
    Ok(err)
}
