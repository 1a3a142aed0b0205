//! Kinetic energy of a rigid body.

use nalgebra::{Matrix3, Vector3};

use super::inertia::skew;
use crate::scalar::Scalar;

/// Kinetic energy of a rigid body by the König theorem:
/// T = ½ m v_cᵀ v_c + ½ ωᵀ I_c ω.
///
/// `m` is the mass, `v_c` the 3-vector velocity of the CoM, `omega` the
/// 3-vector angular velocity and `i_c` the 3×3 inertia matrix about the CoM;
/// `omega` and `i_c` must be expressed in the same frame (the product is frame
/// invariant). Reference: course notes, "Kinetic energy of a rigid body" and
/// "König theorem".
pub fn koenig_kinetic_energy<S: Scalar>(
    m: S,
    v_c: &Vector3<S>,
    omega: &Vector3<S>,
    i_c: &Matrix3<S>,
) -> S {
    let translational = m * v_c.dot(v_c);
    let rotational = omega.dot(&(i_c * omega));
    S::from_ratio(1, 2) * (translational + rotational)
}

/// Rotational kinetic energy in trace form: ½ tr{S(ω) J_c Sᵀ(ω)}.
///
/// `omega` is the 3-vector angular velocity and `j_c` the 3×3 Euler matrix
/// J_c = ∫_B r rᵀ dm in the same frame. Equals ½ ωᵀ I_c ω with
/// I_c = tr(J_c) E − J_c (homework #2). Reference: course notes, "Kinetic
/// energy of a rigid body (cont)".
pub fn rotational_energy_trace<S: Scalar>(omega: &Vector3<S>, j_c: &Matrix3<S>) -> S {
    let s = skew(omega);
    S::from_ratio(1, 2) * (&s * j_c * s.transpose()).trace()
}
