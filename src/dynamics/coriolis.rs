//! The Coriolis and centrifugal vector c(q, q̇) by a Newton–Euler pass.

use nalgebra::DVector;

use super::check_len;
use super::kinematics::{body_inertias, kinematics};
use super::rnea::newton_euler;
use super::{Data, NumericModel};

/// Coriolis and centrifugal vector `c(q, q̇)` with `c_k = q̇ᵀ C_k(q) q̇` (course notes), computed
/// independently of the Christoffel symbols as the Newton–Euler pass with q̈ = 0 and
/// without gravity. `q`, `qd`: N entries. Result in `data.c`. Reference: Featherstone
/// (2008) §5.3; Siciliano et al. §7.5 (the bias term of the Newton–Euler recursion).
pub fn coriolis_vector<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DVector<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    kinematics(model, data, q);
    body_inertias(model, data);
    newton_euler(model, data, qd, None, false);
    for i in 0..n {
        data.c[i] = data.motion[i].dot(&data.force[i]);
    }
    &data.c
}
