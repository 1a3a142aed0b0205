//! The factorization matrix S(q, q̇) with c = S q̇, from the Christoffel symbols.

use nalgebra::DMatrix;

use super::check_len;
use super::christoffel::christoffel;
use super::{Data, NumericModel};

/// Factorization matrix `S(q, q̇)` with `s_kj = Σ_i c_kij q̇_i`, so that `c = S q̇` and
/// `Ṁ − 2S` is skew-symmetric (course notes). `q`, `qd`: N entries. Result in `data.s`
/// (N×N). Reference: Siciliano et al. §7.3.1, eq. (7.47).
pub fn factorization_matrix<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DMatrix<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    christoffel(model, data, q);
    for k in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for i in 0..n {
                s += data.christoffel[k][(i, j)] * qd[i];
            }
            data.s[(k, j)] = s;
        }
    }
    &data.s
}
