//! Matrix identities of rigid-body inertia, generic over the scalar type.

use nalgebra::{Matrix3, Vector3};

use crate::scalar::Scalar;

/// The skew-symmetric matrix S(v) of the cross product: S(v) w = v × w.
///
/// ```text
///        ⎛  0   −v_z   v_y ⎞
/// S(v) = ⎜ v_z    0   −v_x ⎟ ,   Sᵀ(v) = −S(v).
///        ⎝ −v_y  v_x    0  ⎠
/// ```
///
/// `v` is a 3-vector; the result is 3×3. Reference: course notes, "Kinetic
/// energy of a rigid body" (v = v_c + S(ω) r); Siciliano et al., §3.1.1.
pub fn skew<S: Scalar>(v: &Vector3<S>) -> Matrix3<S> {
    let (x, y, z) = (v.x.clone(), v.y.clone(), v.z.clone());
    #[rustfmt::skip]
    let s = Matrix3::new(
        S::zero(),  -z.clone(), y.clone(),
        z,          S::zero(),  -x.clone(),
        -y,         x,          S::zero(),
    );
    s
}

/// The body inertia matrix from the Euler matrix: I_c = tr(J_c) E − J_c.
///
/// `j` is the 3×3 Euler matrix J_c = ∫_B r rᵀ dm; the result is the 3×3 inertia
/// matrix in the same frame. Element-wise, I_xx = ∫(y² + z²) dm and
/// I_xy = −∫xy dm. Reference: course notes, "Kinetic energy of a rigid body"
/// (homework #1 and #2).
pub fn inertia_from_euler<S: Scalar>(j: &Matrix3<S>) -> Matrix3<S> {
    Matrix3::identity() * j.trace() - j
}

/// The Euler matrix from the body inertia matrix: J_c = ½ tr(I_c) E − I_c.
///
/// Inverse of [`inertia_from_euler`]: taking the trace of I_c = tr(J_c) E − J_c
/// gives tr(I_c) = 2 tr(J_c), hence J_c = ½ tr(I_c) E − I_c. `i` and the result
/// are 3×3. Reference: course notes, "Kinetic energy of a rigid body".
pub fn euler_from_inertia<S: Scalar>(i: &Matrix3<S>) -> Matrix3<S> {
    Matrix3::identity() * (S::from_ratio(1, 2) * i.trace()) - i
}

/// Steiner (parallel axis) theorem, first form: I = I_c + m(rᵀr E − r rᵀ).
///
/// `i_c` is the 3×3 inertia matrix about the CoM, `m` the mass and `r` the
/// 3-vector from the new reference point to the CoM (a pure translation of the
/// frame; the sign of `r` does not matter). Returns the 3×3 inertia matrix about
/// the new point, in the same orientation. Reference: course notes, "Steiner
/// theorem"; Siciliano et al., eq. (7.20).
pub fn steiner<S: Scalar>(i_c: &Matrix3<S>, m: S, r: &Vector3<S>) -> Matrix3<S> {
    // I_c − (m r) rᵀ, then m rᵀr on the diagonal: the same value with 15 products
    // instead of the 27 of `(rᵀr E − r rᵀ) m` (the numeric kernels call this per link).
    let mr = r * m;
    let mut i = i_c - &mr * r.transpose();
    let d = mr.dot(r);
    for k in 0..3 {
        i[(k, k)] += d.clone();
    }
    i
}

/// Steiner (parallel axis) theorem, second form: I = I_c + m Sᵀ(r) S(r).
///
/// Same arguments and result as [`steiner`], computed independently through
/// [`skew`]; the two agree because Sᵀ(r) S(r) = rᵀr E − r rᵀ (homework #3).
/// Reference: course notes, "Steiner theorem".
pub fn steiner_skew<S: Scalar>(i_c: &Matrix3<S>, m: S, r: &Vector3<S>) -> Matrix3<S> {
    let s = skew(r);
    i_c + s.transpose() * s * m
}

/// Rotation of an inertia matrix to another frame: I' = R I Rᵀ.
///
/// `r` is the 3×3 rotation matrix whose columns are the axes of the frame of `i`
/// expressed in the new frame (so a vector transforms as ω' = R ω), `i` the 3×3
/// inertia matrix; the result is 3×3. The energy ωᵀ I ω = ω'ᵀ I' ω' is frame
/// invariant. Reference: course notes, "Kinetic energy of a robot link";
/// Siciliano et al., eq. (7.19).
pub fn rotate_inertia<S: Scalar>(r: &Matrix3<S>, i: &Matrix3<S>) -> Matrix3<S> {
    r * i * r.transpose()
}
