//! The composite-rigid-body algorithm for the inertia matrix M(q).

use nalgebra::DMatrix;

use super::kinematics::{body_inertias, composite_inertias, kinematics};
use super::{Data, NumericModel};

/// Inertia matrix M(q) (N×N) by the composite-rigid-body algorithm:
/// `m_ij = S_iᵀ I^c_j S_j` for i ≤ j, with `I^c_j = Σ_{k≥j} I_k` the composite inertia of
/// links j..N and `S_i` the joint motion subspace, plus the rotor term `I_m n_r²` on the
/// diagonal (course notes, pendulum). Reference: Featherstone (2008) §6.2.
/// `q`: N entries. Result in `data.m`.
pub fn crba<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    let n = model.dof();
    kinematics(model, data, q);
    body_inertias(model, data);
    composite_inertias(model, data);
    for j in 0..n {
        let f = data.composite[j].apply(&data.motion[j]);
        data.composite_axis[j] = f;
        for i in 0..j {
            let v = data.motion[i].dot(&f);
            data.m[(i, j)] = v;
            data.m[(j, i)] = v;
        }
        data.m[(j, j)] = data.motion[j].dot(&f) + model.joints[j].rotor_inertia;
    }
    &data.m
}
