//! The Lagrangian model by its definition, generic over the scalar: forward kinematics,
//! CoM Jacobians, the inertia matrix and the potential energy, written with ring
//! operations only (+, −, ×) so the exact symbolic type can reuse them.

use nalgebra::{DMatrix, Matrix3, Matrix3xX, Vector3};

use super::{JointGeometry, NumericModel};
use crate::rigid_body::rotate_inertia;
use crate::robot::{DhConvention, JointKind};
use crate::scalar::Scalar;

/// The DH row of one joint at a configuration: `cos θ_i`, `sin θ_i`, `d_i`, `a_i`,
/// `cos α_i`, `sin α_i`, where θ_i (revolute) or d_i (prismatic) already contains q_i.
#[derive(Debug, Clone, PartialEq)]
pub struct JointValues<S> {
    pub kind: JointKind,
    pub cos_theta: S,
    pub sin_theta: S,
    pub d: S,
    pub a: S,
    pub cos_alpha: S,
    pub sin_alpha: S,
}

/// Mass, CoM (link frame) and inertia about the CoM (link frame) of one link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkValues<S> {
    pub mass: S,
    pub com: Vector3<S>,
    pub inertia: Matrix3<S>,
}

/// Everything the definition-based formulas need at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainValues<S> {
    pub convention: DhConvention,
    pub joints: Vec<JointValues<S>>,
    pub links: Vec<LinkValues<S>>,
    /// Gravity acceleration in the world frame W.
    pub gravity: Vector3<S>,
    /// `(I_m, n_r)` per joint with a motor.
    pub motors: Vec<Option<(S, S)>>,
    /// `^W R_0`: the DH base frame 0 in the world frame W in which every vector of the
    /// kinematics is expressed (the identity unless the robot file sets `base_rotation`).
    pub base: Matrix3<S>,
}

/// `ChainValues<f64>` of a DH model at `q` (N entries); `None` for a model with URDF
/// placements.
pub fn chain_values(model: &NumericModel, q: &[f64]) -> Option<ChainValues<f64>> {
    assert_eq!(q.len(), model.dof(), "q must have {} entries", model.dof());
    let mut convention = DhConvention::Standard;
    let mut joints = Vec::with_capacity(q.len());
    for (j, &qi) in model.joints.iter().zip(q) {
        let JointGeometry::Dh {
            convention: c,
            a,
            d,
            theta,
            cos_alpha,
            sin_alpha,
            ..
        } = &j.geometry
        else {
            return None;
        };
        convention = *c;
        let (theta, d) = match j.kind {
            JointKind::Revolute => (theta + qi, *d),
            JointKind::Prismatic => (*theta, d + qi),
        };
        let (sin_theta, cos_theta) = theta.sin_cos();
        joints.push(JointValues {
            kind: j.kind,
            cos_theta,
            sin_theta,
            d,
            a: *a,
            cos_alpha: *cos_alpha,
            sin_alpha: *sin_alpha,
        });
    }
    Some(ChainValues {
        convention,
        joints,
        links: model
            .links
            .iter()
            .map(|l| LinkValues {
                mass: l.mass,
                com: l.com,
                inertia: l.inertia,
            })
            .collect(),
        gravity: model.gravity,
        motors: model.joints.iter().map(|j| j.motor).collect(),
        // The numeric model has gravity and the tip force in frame 0 already.
        base: Matrix3::identity(),
    })
}

/// Link frames and CoM positions in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics<S> {
    /// `R_{0,i}` for i = 0..N (index 0 is the base).
    pub rotations: Vec<Matrix3<S>>,
    /// Origin of frame i in the base frame, i = 0..N.
    pub origins: Vec<Vector3<S>>,
    /// CoM of link i in the base frame (index i−1).
    pub coms: Vec<Vector3<S>>,
}

/// `^{i-1}A_i` as (rotation, translation): standard DH `Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`,
/// modified DH `Rot_x(α) Trans_x(a) Rot_z(θ) Trans_z(d)`.
pub fn dh_transform<S: Scalar>(
    convention: DhConvention,
    j: &JointValues<S>,
) -> (Matrix3<S>, Vector3<S>) {
    let (ct, st, ca, sa) = (
        j.cos_theta.clone(),
        j.sin_theta.clone(),
        j.cos_alpha.clone(),
        j.sin_alpha.clone(),
    );
    let z = S::zero();
    match convention {
        DhConvention::Standard => (
            Matrix3::new(
                ct.clone(),
                -(st.clone() * ca.clone()),
                st.clone() * sa.clone(),
                st.clone(),
                ct.clone() * ca.clone(),
                -(ct.clone() * sa.clone()),
                z,
                sa,
                ca,
            ),
            Vector3::new(j.a.clone() * ct, j.a.clone() * st, j.d.clone()),
        ),
        DhConvention::Modified => (
            Matrix3::new(
                ct.clone(),
                -st.clone(),
                z,
                st.clone() * ca.clone(),
                ct.clone() * ca.clone(),
                -sa.clone(),
                st * sa.clone(),
                ct * sa.clone(),
                ca.clone(),
            ),
            Vector3::new(j.a.clone(), -(sa * j.d.clone()), ca * j.d.clone()),
        ),
    }
}

/// Forward kinematics `(r_{0,ci}; 1) = ^0A_1 ^1A_2 ⋯ ^{i-1}A_i (r_{i,ci}; 1)` (course notes,
/// potential energy), for the N joints of `chain`, expressed in the world frame
/// (`^W R_0 r_{0,ci}`, with `chain.base = ^W R_0`).
pub fn forward_kinematics<S: Scalar>(chain: &ChainValues<S>) -> Kinematics<S> {
    let mut rotations = vec![chain.base.clone()];
    let mut origins = vec![Vector3::zeros()];
    let mut coms = Vec::with_capacity(chain.joints.len());
    for (j, link) in chain.joints.iter().zip(&chain.links) {
        let (r_loc, p_loc) = dh_transform(chain.convention, j);
        let r_prev = rotations.last().expect("base frame").clone();
        let p_prev = origins.last().expect("base frame").clone();
        let r = r_prev.clone() * r_loc;
        let p = p_prev + r_prev * p_loc;
        coms.push(p.clone() + r.clone() * link.com.clone());
        rotations.push(r);
        origins.push(p);
    }
    Kinematics {
        rotations,
        origins,
        coms,
    }
}

/// The partial Jacobians of the links (course notes): `v_ci = J_Li q̇`, `ω_i = J_Ai q̇`, each
/// 3×N in the base frame, with zero columns for joints after i.
#[derive(Debug, Clone, PartialEq)]
pub struct ComJacobians<S> {
    pub kinematics: Kinematics<S>,
    pub linear: Vec<Matrix3xX<S>>,
    pub angular: Vec<Matrix3xX<S>>,
}

/// CoM Jacobians: column j ≤ i of `J_Li` is `z_j × (r_ci − p_j)` (revolute) or `z_j`
/// (prismatic); of `J_Ai` it is `z_j` (revolute) or 0 (prismatic). With standard DH the axis
/// of joint j is `z_{j-1}` through `p_{j-1}`; with modified DH it is `z_j` through `p_j`
/// (Siciliano et al. §3.1.3).
pub fn com_jacobians<S: Scalar>(chain: &ChainValues<S>) -> ComJacobians<S> {
    let kin = forward_kinematics(chain);
    let n = chain.joints.len();
    let mut linear = Vec::with_capacity(n);
    let mut angular = Vec::with_capacity(n);
    for i in 0..n {
        let mut jl = Matrix3xX::<S>::zeros(n);
        let mut ja = Matrix3xX::<S>::zeros(n);
        for j in 0..=i {
            let frame = match chain.convention {
                DhConvention::Standard => j,
                DhConvention::Modified => j + 1,
            };
            let z: Vector3<S> = kin.rotations[frame].column(2).into_owned();
            match chain.joints[j].kind {
                JointKind::Revolute => {
                    let arm = kin.coms[i].clone() - kin.origins[frame].clone();
                    jl.set_column(j, &z.cross(&arm));
                    ja.set_column(j, &z);
                }
                JointKind::Prismatic => jl.set_column(j, &z),
            }
        }
        linear.push(jl);
        angular.push(ja);
    }
    ComJacobians {
        kinematics: kin,
        linear,
        angular,
    }
}

/// The inertia matrix by its definition (course notes):
/// `M(q) = Σ_i m_i J_Liᵀ J_Li + J_Aiᵀ R_i I_ci R_iᵀ J_Ai`, plus `I_m n_r²` on the diagonal
/// of each joint with a motor. N×N.
pub fn inertia_matrix_definition<S: Scalar>(chain: &ChainValues<S>) -> DMatrix<S> {
    let jac = com_jacobians(chain);
    let n = chain.joints.len();
    let mut m = DMatrix::<S>::zeros(n, n);
    for i in 0..n {
        let link = &chain.links[i];
        let r = &jac.kinematics.rotations[i + 1];
        let i0 = rotate_inertia(r, &link.inertia);
        let jl = &jac.linear[i];
        let ja = &jac.angular[i];
        let lin = jl.transpose() * jl;
        let rot = ja.transpose() * (i0 * ja);
        m += lin * link.mass.clone() + rot;
    }
    for (k, motor) in chain.motors.iter().enumerate() {
        if let Some((i_m, n_r)) = motor {
            m[(k, k)] += i_m.clone() * n_r.clone() * n_r.clone();
        }
    }
    m
}

/// Potential energy of gravity `U = −Σ_i m_i gᵀ r_{0,ci}` (course notes; `U_0 = 0`).
pub fn potential_energy<S: Scalar>(chain: &ChainValues<S>) -> S {
    let kin = forward_kinematics(chain);
    let mut u = S::zero();
    for (link, c) in chain.links.iter().zip(&kin.coms) {
        u -= link.mass.clone() * chain.gravity.dot(c);
    }
    u
}
