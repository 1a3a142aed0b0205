//! The time derivative Ṁ(q, q̇) of the inertia matrix by a recursive O(N²) algorithm.

use nalgebra::DMatrix;

use super::check_len;
use super::recursive_factorization::coriolis_quantities;
use super::{Data, NumericModel};

/// Time derivative of the inertia matrix `Ṁ(q, q̇)` (N×N) in O(N²), without the N
/// matrices `∂M/∂q_k` of [`inertia_matrix_derivative`](super::inertia_matrix_derivative).
/// Differentiating the CRBA entry `m_ij = S_iᵀ I^c_j S_j` (i ≤ j) along the motion, with
/// `Ṡ_i = v_i × S_i` and `İ^c_j = Σ_{k≥j} (v_k ×* I_k − I_k v_k×)`:
///
/// `ṁ_ij = Ṡ_iᵀ F_j + S_iᵀ (D_j + E_j)`, with `F_j = I^c_j S_j`, `D_j = İ^c_j S_j`,
/// `E_j = I^c_j Ṡ_j`
///
/// (the rotor terms `I_m n_r²` are constant). Equivalently `Ṁ = S + Sᵀ` with S of
/// [`recursive_factorization_matrix`](super::recursive_factorization_matrix), since Ṁ is
/// symmetric and `Ṁ − 2S` skew-symmetric. `q`, `qd`: N entries. Result in `data.mdot`.
/// References: Featherstone (2008) §2.14 (İ), §6.2 (CRBA); Echeandia & Wensing (2021).
pub fn recursive_inertia_matrix_derivative<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DMatrix<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    coriolis_quantities(model, data, q, qd);
    for j in 0..n {
        let sj = &data.motion[j];
        let d = data.composite_rate[j].apply(sj);
        let e = data.composite[j].apply(&data.motion_rate[j]);
        let f = data.composite[j].apply(sj);
        let de = d.add(&e);
        for i in 0..j {
            let v = data.motion_rate[i].dot(&f) + data.motion[i].dot(&de);
            data.mdot[(i, j)] = v;
            data.mdot[(j, i)] = v;
        }
        data.mdot[(j, j)] = data.motion_rate[j].dot(&f) + sj.dot(&de);
    }
    &data.mdot
}
