//! The Christoffel symbols of the first kind from ∂M/∂q.

use nalgebra::DMatrix;

use super::inertia_partials::inertia_matrix_partials;
use super::{Data, NumericModel};

/// Christoffel symbols of the first kind, `c_kij = ½ (∂m_kj/∂q_i + ∂m_ki/∂q_j − ∂m_ij/∂q_k)`,
/// as the N symmetric matrices `C_k(q) = ½ (∂M_k/∂q + (∂M_k/∂q)ᵀ − ∂M/∂q_k)`, entry (i, j) =
/// `c_kij` (course notes). Exact, from [`inertia_matrix_partials`]. `q`: N entries.
/// Result in `data.christoffel` (N matrices N×N; also fills `data.dm`). Reference:
/// Siciliano et al. §7.1.3, eq. (7.45).
pub fn christoffel<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a [DMatrix<f64>] {
    let n = model.dof();
    inertia_matrix_partials(model, data, q);
    for k in 0..n {
        for i in 0..n {
            for j in i..n {
                let v = 0.5 * (data.dm[i][(k, j)] + data.dm[j][(k, i)] - data.dm[k][(i, j)]);
                data.christoffel[k][(i, j)] = v;
                data.christoffel[k][(j, i)] = v;
            }
        }
    }
    &data.christoffel
}
