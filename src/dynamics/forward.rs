//! Forward dynamics q̈ = M⁻¹ (u − c − g) by CRBA, one Newton–Euler pass and Cholesky.

use nalgebra::DVector;

use super::check_len;
use super::crba::crba;
use super::rnea::newton_euler;
use super::{Data, NumericModel};

/// Error of [`forward_dynamics`]: M(q) is not numerically positive definite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the inertia matrix is not positive definite (pivot {pivot} of the Cholesky factorization is {value:e})"
)]
pub struct NotPositiveDefinite {
    pub pivot: usize,
    pub value: f64,
}

/// Forward dynamics `q̈ = M(q)⁻¹ (u − c(q, q̇) − g(q))`: M by [`crba`], `c + g` by one
/// Newton–Euler pass with q̈ = 0, then an in-place Cholesky solve `M = L Lᵀ`
/// (Featherstone 2008 §6.1). `q`, `qd`, `u`: N entries. Result in `data.qdd`.
pub fn forward_dynamics<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
) -> Result<&'a DVector<f64>, NotPositiveDefinite> {
    let n = model.dof();
    check_len("u", u, n);
    crba(model, data, q);
    newton_euler(model, data, qd, None, true);
    for i in 0..n {
        data.rhs[i] = u[i] - data.motion[i].dot(&data.force[i]);
    }
    // Cholesky M = L Lᵀ, L stored in the lower triangle of data.chol.
    let (l, m) = (&mut data.chol, &data.m);
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > 0.0) {
            return Err(NotPositiveDefinite {
                pivot: j + 1,
                value: d,
            });
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    // Solve L y = rhs, then Lᵀ x = y.
    let x = &mut data.qdd;
    for i in 0..n {
        let mut s = data.rhs[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    Ok(&data.qdd)
}
