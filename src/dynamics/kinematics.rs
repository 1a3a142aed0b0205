//! Fast `f64` forward kinematics into [`Data`].

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::spatial::{Motion, SpatialInertia};
use super::{Data, JointGeometry, NumericJoint, NumericModel};
use crate::rigid_body::rotate_inertia;
use crate::robot::{DhConvention, JointKind};

/// The transform `^{i-1}T_i(q_i)` of one joint as (rotation, translation).
///
/// Standard DH: `Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`; modified DH:
/// `Rot_x(α) Trans_x(a) Rot_z(θ) Trans_z(d)` (Siciliano et al. §2.8; Craig §3.4), with
/// θ = θ₀ + q (revolute) or d = d₀ + q (prismatic).
#[inline]
pub fn joint_transform(joint: &NumericJoint, q: f64) -> (Matrix3<f64>, Vector3<f64>) {
    match &joint.geometry {
        JointGeometry::Dh {
            convention,
            a,
            d,
            theta,
            cos_alpha: ca,
            sin_alpha: sa,
            ..
        } => {
            let (theta, d) = match joint.kind {
                JointKind::Revolute => (theta + q, *d),
                JointKind::Prismatic => (*theta, d + q),
            };
            let (st, ct) = if theta == 0.0 {
                (0.0, 1.0)
            } else {
                theta.sin_cos()
            };
            match convention {
                DhConvention::Standard => (
                    Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, *sa, *ca),
                    Vector3::new(a * ct, a * st, d),
                ),
                DhConvention::Modified => (
                    Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, *ca),
                    Vector3::new(*a, -sa * d, ca * d),
                ),
            }
        }
        JointGeometry::Placement {
            rotation,
            translation,
            axis,
        } => match joint.kind {
            JointKind::Revolute => (placement_rotation(rotation, axis, q), *translation),
            JointKind::Prismatic => (*rotation, translation + rotation * axis * q),
        },
    }
}

/// `R · Rot(axis, q)` of a URDF revolute joint. For the axis-aligned axes ±x, ±y, ±z (most
/// URDF joints) the elementary rotation only mixes two columns of R:
/// `R Rot_z(q) = [r_x c + r_y s, −r_x s + r_y c, r_z]` and cyclically, with the sign of the
/// axis folded into sin q; other axes by Rodrigues' formula (`Rotation3::from_axis_angle`).
#[inline]
fn placement_rotation(rotation: &Matrix3<f64>, axis: &Vector3<f64>, q: f64) -> Matrix3<f64> {
    // (the axis index, the two columns it mixes in the order of the rotation, its sign)
    let aligned = match (axis.x, axis.y, axis.z) {
        (x, 0.0, 0.0) if x.abs() == 1.0 => Some((1, 2, x)),
        (0.0, y, 0.0) if y.abs() == 1.0 => Some((2, 0, y)),
        (0.0, 0.0, z) if z.abs() == 1.0 => Some((0, 1, z)),
        _ => None,
    };
    let Some((a, b, sign)) = aligned else {
        let r = Rotation3::from_axis_angle(&Unit::new_unchecked(*axis), q);
        return rotation * r.matrix();
    };
    let (s, c) = q.sin_cos();
    let s = s * sign;
    let (ca, cb) = (
        rotation.column(a).into_owned(),
        rotation.column(b).into_owned(),
    );
    let mut r = *rotation;
    r.set_column(a, &(ca * c + cb * s));
    r.set_column(b, &(cb * c - ca * s));
    r
}

/// Forward kinematics: fills `data.rotation`, `data.origin` (link frames in the base
/// frame), `data.com` (CoM positions) and `data.motion` (joint motion subspaces
/// `S_i` in base coordinates). `q` has N entries.
#[inline]
pub fn kinematics(model: &NumericModel, data: &mut Data, q: &[f64]) {
    let n = model.dof();
    assert_eq!(q.len(), n, "q must have {n} entries");
    let mut r_prev = Matrix3::identity();
    let mut p_prev = Vector3::zeros();
    for i in 0..n {
        let joint = &model.joints[i];
        let (r_loc, p_loc) = joint_transform(joint, q[i]);
        let r = r_prev * r_loc;
        let p = p_prev + r_prev * p_loc;
        let z = r * joint.axis;
        data.motion[i] = match joint.kind {
            JointKind::Revolute => {
                let point = p + r * joint.axis_point;
                Motion {
                    w: z,
                    v: point.cross(&z),
                }
            }
            JointKind::Prismatic => Motion {
                w: Vector3::zeros(),
                v: z,
            },
        };
        data.com[i] = p + r * model.links[i].com;
        data.rotation[i] = r;
        data.origin[i] = p;
        r_prev = r;
        p_prev = p;
    }
}

/// Spatial inertias of the links about the base origin (needs [`kinematics`] first):
/// `I_O,i` from `R_i I_ci R_iᵀ`, `m_i` and the CoM (Steiner).
#[inline]
pub(crate) fn body_inertias(model: &NumericModel, data: &mut Data) {
    for i in 0..model.dof() {
        let l = &model.links[i];
        let r = &data.rotation[i];
        let i_c = rotate_inertia(r, &l.inertia);
        data.body[i] = SpatialInertia::from_body(l.mass, &data.com[i], &i_c);
    }
}

/// Composite inertias `I^c_i = Σ_{k≥i} I_k` (needs [`body_inertias`]).
#[inline]
pub(crate) fn composite_inertias(model: &NumericModel, data: &mut Data) {
    let n = model.dof();
    let mut acc = SpatialInertia::default();
    for i in (0..n).rev() {
        acc.add_assign(&data.body[i]);
        data.composite[i] = acc;
    }
}
