//! Kinetic and gravitational potential energy of the robot.

use super::check_len;
use super::crba::crba;
use super::kinematics::kinematics;
use super::{Data, NumericModel};

/// Kinetic energy `T = ½ q̇ᵀ M(q) q̇` (includes the rotors), M by [`crba`]. `q`, `qd`:
/// N entries. Reference: course notes ("Kinetic energy of a robot"); Siciliano et al. §7.1.1.
pub fn kinetic_energy(model: &NumericModel, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    let n = model.dof();
    check_len("qd", qd, n);
    crba(model, data, q);
    let mut t = 0.0;
    for i in 0..n {
        for j in 0..n {
            t += qd[i] * data.m[(i, j)] * qd[j];
        }
    }
    0.5 * t
}

/// Potential energy of gravity `U = −Σ m_i gᵀ r_ci` (reference `U_0 = 0` at the base origin).
/// `q`: N entries. Reference: course notes ("Potential energy"); Siciliano et al. §7.1.2.
pub fn gravitational_energy(model: &NumericModel, data: &mut Data, q: &[f64]) -> f64 {
    kinematics(model, data, q);
    let mut u = 0.0;
    for i in 0..model.dof() {
        u -= model.links[i].mass * model.gravity.dot(&data.com[i]);
    }
    u
}
