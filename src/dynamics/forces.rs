//! Generalized non-conservative forces: viscous friction and the tip force.

use nalgebra::DVector;

use super::kinematics::kinematics;
use super::{Data, NumericModel};

/// Viscous friction force `−(b_l + b_m n_r²) q̇_i` per joint (course notes, pendulum), written
/// into `out` (N entries); `qd`: N entries. Reference: Siciliano et al. §7.1.3 (viscous
/// friction torques).
pub fn friction_force(model: &NumericModel, qd: &[f64], out: &mut DVector<f64>) {
    for (i, j) in model.joints.iter().enumerate() {
        out[i] = -j.damping * qd[i];
    }
}

/// Generalized force of the tip force, `J_tip(q)ᵀ F` (zero without a tip force), where
/// `J_tip` is the linear Jacobian of the tip point (course notes: `l cos θ F_x` for the
/// pendulum). `q`: N entries. Result in `data.tip` (N entries). Reference: Siciliano et
/// al. §3.1 (geometric Jacobian) and §7.1.3 (`Jᵀ F` of an end-effector force).
pub fn tip_force<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a DVector<f64> {
    let n = model.dof();
    data.tip.fill(0.0);
    let Some(tip) = &model.tip else {
        return &data.tip;
    };
    kinematics(model, data, q);
    let p = data.origin[n - 1] + data.rotation[n - 1] * tip.point;
    for i in 0..n {
        let s = &data.motion[i];
        let column = s.v + s.w.cross(&p);
        data.tip[i] = column.dot(&tip.force);
    }
    &data.tip
}
