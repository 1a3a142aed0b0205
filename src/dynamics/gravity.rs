//! The gravity vector g(q) from the composite masses and first moments.

use nalgebra::DVector;

use super::kinematics::kinematics;
use super::spatial::Force;
use super::{Data, NumericModel};

/// Gravity vector `g(q) = (∂U/∂q)ᵀ` with `U = −Σ m_i gᵀ r_ci`: `g_i = S_iᵀ F_i` where
/// `F_i = (−H_i × g, −M_i g)`, `M_i = Σ_{k≥i} m_k`, `H_i = Σ_{k≥i} m_k r_ck` (the Newton–Euler
/// pass at rest). `q`: N entries. Result in `data.g`. Reference: course notes
/// ("Potential energy"); Siciliano et al. §7.1.3.
pub fn gravity<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a DVector<f64> {
    let n = model.dof();
    kinematics(model, data, q);
    let g = model.gravity;
    let mut mass = 0.0;
    let mut h = nalgebra::Vector3::zeros();
    for i in (0..n).rev() {
        let m = model.links[i].mass;
        mass += m;
        h += data.com[i] * m;
        let f = Force {
            n: -h.cross(&g),
            f: -g * mass,
        };
        data.g[i] = data.motion[i].dot(&f);
    }
    &data.g
}
