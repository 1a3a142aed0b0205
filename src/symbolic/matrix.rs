//! Matrices and vectors of symbolic values.
//!
//! Products and transposes come from nalgebra (`Expr` implements
//! [`crate::scalar::Scalar`]); this module adds exact structural tests and
//! evaluation to floating point.

use nalgebra::{DMatrix, Dim, Matrix, RawStorage};

use super::{Expr, Point, SymbolicError};

/// A dynamically sized matrix of exact values (vectors are `n × 1`).
pub type ExprMatrix = DMatrix<Expr>;

/// True when `m` is square and `m = mᵀ` exactly.
pub fn is_symmetric<R: Dim, C: Dim, S: RawStorage<Expr, R, C>>(m: &Matrix<Expr, R, C, S>) -> bool {
    let (r, c) = m.shape();
    r == c && (0..r).all(|i| (i + 1..r).all(|j| m[(i, j)] == m[(j, i)]))
}

/// True when `m` is square and `m = −mᵀ` exactly (so its diagonal is zero).
pub fn is_skew_symmetric<R: Dim, C: Dim, S: RawStorage<Expr, R, C>>(
    m: &Matrix<Expr, R, C, S>,
) -> bool {
    let (r, c) = m.shape();
    r == c && (0..r).all(|i| m[(i, i)].is_zero() && (i + 1..r).all(|j| m[(i, j)] == -&m[(j, i)]))
}

/// Evaluates every entry of `m` at `point`.
pub fn eval_matrix<R: Dim, C: Dim, S: RawStorage<Expr, R, C>>(
    m: &Matrix<Expr, R, C, S>,
    point: &Point,
) -> Result<DMatrix<f64>, SymbolicError> {
    let (r, c) = m.shape();
    let mut out = DMatrix::zeros(r, c);
    for i in 0..r {
        for j in 0..c {
            out[(i, j)] = m[(i, j)].eval(point)?;
        }
    }
    Ok(out)
}
