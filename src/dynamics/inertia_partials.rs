//! The partial derivatives ∂M/∂q_k of the inertia matrix in closed form, and Ṁ from them.

use nalgebra::DMatrix;

use super::check_len;
use super::kinematics::{body_inertias, composite_inertias, kinematics};
use super::{Data, NumericModel};

/// The partial derivatives `∂M/∂q_k` (N matrices N×N), exact, in closed form from the
/// composite inertias. With `S_i` the joint motion subspaces, `F_j = I^c_j S_j` and
/// `∂S_i/∂q_k = S_k × S_i` (k < i), for i ≤ j:
///
/// * k ≤ i: `∂m_ij/∂q_k = 0` (so M never depends on q_1);
/// * i < k ≤ j: `∂m_ij/∂q_k = −(S_k × S_i)ᵀ F_j`;
/// * j < k: `∂m_ij/∂q_k = −(S_k × S_i)ᵀ I^c_k S_j − (S_k × S_j)ᵀ I^c_k S_i`.
///
/// Derived by differentiating `m_ij = S_iᵀ I^c_j S_j` with `∂I/∂q_k = S_k×* I − I S_k×`
/// (cf. Featherstone 2008 §6.2 and Carpentier & Mansard 2018). `q`: N entries.
/// Result in `data.dm`.
pub fn inertia_matrix_partials<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
) -> &'a [DMatrix<f64>] {
    let n = model.dof();
    kinematics(model, data, q);
    body_inertias(model, data);
    composite_inertias(model, data);
    for j in 0..n {
        data.composite_axis[j] = data.composite[j].apply(&data.motion[j]);
    }
    for k in 0..n {
        let sk = data.motion[k];
        for i in 0..k {
            // I^c_k S_i and S_k × S_i for the links before k.
            data.scratch_force[i] = data.composite[k].apply(&data.motion[i]);
            data.acc[i] = sk.cross(&data.motion[i]);
        }
        let dm = &mut data.dm[k];
        dm.fill(0.0);
        for i in 0..k {
            let xi = data.acc[i];
            for j in i..n {
                let v = if k <= j {
                    -xi.dot(&data.composite_axis[j])
                } else {
                    -xi.dot(&data.scratch_force[j]) - data.acc[j].dot(&data.scratch_force[i])
                };
                dm[(i, j)] = v;
                dm[(j, i)] = v;
            }
        }
    }
    &data.dm
}

/// Time derivative of the inertia matrix, `Ṁ(q, q̇) = Σ_k (∂M/∂q_k) q̇_k`.
/// `q`, `qd`: N entries. Result in `data.mdot` (N×N). Reference: course notes (the
/// property `Ṁ − 2S` skew-symmetric); the partials come from [`inertia_matrix_partials`].
pub fn inertia_matrix_derivative<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DMatrix<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    inertia_matrix_partials(model, data, q);
    data.mdot.fill(0.0);
    for k in 0..n {
        let (dm, mdot) = (&data.dm[k], &mut data.mdot);
        for (o, d) in mdot.iter_mut().zip(dm.iter()) {
            *o += qd[k] * d;
        }
    }
    &data.mdot
}
