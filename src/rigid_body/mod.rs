//! Rigid bodies: the skew-symmetric matrix S(v), Euler and inertia matrices, the
//! Steiner (parallel axis) theorem, rotation of an inertia matrix, the König
//! kinetic energy, homogeneous body primitives and validation of user-given
//! inertia matrices.
//!
//! Notation follows the course notes (section "Kinetic energy of a rigid body"):
//! a body B of mass m = ∫_B dm, a body frame RF_c at its centre of mass (CoM), so
//! that ∫_B r dm = 0, the Euler matrix J_c = ∫_B r rᵀ dm and the body inertia
//! matrix about the CoM
//!
//! ```text
//! I_c = tr(J_c) E − J_c = ∫_B (rᵀr E − r rᵀ) dm = ∫_B Sᵀ(r) S(r) dm,
//! ```
//!
//! where E is the 3×3 identity. The kinetic energy of a body moving with CoM
//! velocity v_c and angular velocity ω is (König theorem)
//! T = ½ m v_cᵀ v_c + ½ ωᵀ I_c ω, with ½ ωᵀ I_c ω = ½ tr{S(ω) J_c Sᵀ(ω)}.
//!
//! The algebraic maps and the closed-form inertia of the primitives
//! ([`rod_inertia`], [`cuboid_inertia`], [`solid_cylinder_inertia`],
//! [`hollow_cylinder_inertia`], [`sphere_inertia`], each with its symmetry
//! [`Axis`], derived from the Euler matrices [`rod_euler`], ... by
//! I_c = tr(J_c) E − J_c) are generic over [`Scalar`](crate::scalar::Scalar) so the same code
//! gives numbers (`f64`) and exact symbolic derivations; the sampled [`Body`] (which
//! reads the same table) and the validation of user input are numeric (`f64`).
//!
//! This module is the single source of body inertia: robot files, the URDF
//! import, the numeric dynamics and the exercise generator call these functions,
//! and [`validate_inertia`] is the one acceptance test of a user-given matrix.

mod energy;
mod inertia;
mod primitive;
mod shapes;
mod validate;

pub use energy::{koenig_kinetic_energy, rotational_energy_trace};
pub use inertia::{
    euler_from_inertia, inertia_from_euler, rotate_inertia, skew, steiner, steiner_skew,
};
pub use primitive::{Body, Primitive, RigidBodyError};
pub use shapes::{
    Axis, cuboid_euler, cuboid_inertia, hollow_cylinder_euler, hollow_cylinder_inertia, rod_euler,
    rod_inertia, solid_cylinder_euler, solid_cylinder_inertia, sphere_euler, sphere_inertia,
};
pub use validate::{
    InertiaError, PD_REL_TOL, SYMMETRY_REL_TOL, TRIANGLE_REL_TOL, principal_moments,
    validate_inertia,
};
