//! The recursive Newton–Euler algorithm: inverse dynamics u = M q̈ + c + g, and the
//! base-frame Newton–Euler pass shared by the bias terms and forward dynamics.

use nalgebra::DVector;

use super::check_len;
use super::kinematics::{body_inertias, kinematics};
use super::spatial::Motion;
use super::{Data, NumericModel};

/// Recursive Newton–Euler pass in base coordinates; leaves in `data.force[i]` the total
/// spatial force transmitted by joint i (links i..N).
/// `v_i = v_{i-1} + S_i q̇_i`, `a_i = a_{i-1} + S_i q̈_i + v_i × S_i q̇_i`, `a_0 = (0, −g)`,
/// `f_i = I_i a_i + v_i ×* I_i v_i`, `F_i = f_i + F_{i+1}`. Featherstone (2008) §5.3.
/// `qd` and `qdd` (when given): N entries; needs [`kinematics`] and [`body_inertias`] first.
#[inline]
pub(super) fn newton_euler(
    model: &NumericModel,
    data: &mut Data,
    qd: &[f64],
    qdd: Option<&[f64]>,
    with_gravity: bool,
) {
    let n = model.dof();
    let mut v = Motion::ZERO;
    let mut a = if with_gravity {
        Motion {
            w: nalgebra::Vector3::zeros(),
            v: -model.gravity,
        }
    } else {
        Motion::ZERO
    };
    for i in 0..n {
        let s = data.motion[i];
        let sqd = s.scale(qd[i]);
        v = v.add(&sqd);
        a = a.add(&v.cross(&sqd));
        if let Some(qdd) = qdd {
            a = a.add(&s.scale(qdd[i]));
        }
        let inertia = &data.body[i];
        let h = inertia.apply(&v);
        data.force[i] = inertia.apply(&a).add(&v.cross_force(&h));
    }
    for i in (0..n.saturating_sub(1)).rev() {
        let next = data.force[i + 1];
        data.force[i] = data.force[i].add(&next);
    }
}

/// Inverse dynamics `u = M(q) q̈ + c(q, q̇) + g(q)` by the recursive Newton–Euler algorithm
/// (`u_i = S_iᵀ F_i + I_m n_r² q̈_i`); Featherstone (2008) §5.3, Siciliano et al. §7.5.
/// `q`, `qd`, `qdd`: N entries. Result in `data.u`.
pub fn rnea<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'a DVector<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    check_len("qdd", qdd, n);
    kinematics(model, data, q);
    body_inertias(model, data);
    newton_euler(model, data, qd, Some(qdd), true);
    for i in 0..n {
        data.u[i] = data.motion[i].dot(&data.force[i]) + model.joints[i].rotor_inertia * qdd[i];
    }
    &data.u
}
