//! Numeric dynamics of serial robots: the Lagrangian model `M(q) q̈ + c(q, q̇) + g(q) = u`
//! (course notes) computed by independent algorithms.
//!
//! * [`NumericModel`] is a robot with every parameter resolved to `f64`; [`Data`] is the
//!   preallocated per-configuration workspace (model/data split as in Pinocchio).
//! * Fast `f64` algorithms in base-frame spatial algebra: [`crba`], [`rnea`], [`gravity`],
//!   [`coriolis_vector`], [`inertia_matrix_partials`], [`christoffel`],
//!   [`factorization_matrix`], [`inertia_matrix_derivative`], [`forward_dynamics`]; and
//!   S and Ṁ in O(N²) by recursion over spatial quantities,
//!   [`recursive_factorization_matrix`], [`recursive_inertia_matrix_derivative`] (the same
//!   Christoffel S, without the N³ symbols).
//! * The definitions, generic over [`Scalar`](crate::scalar::Scalar) so the symbolic type
//!   reuses them: [`forward_kinematics`], [`com_jacobians`], [`inertia_matrix_definition`],
//!   [`potential_energy`], on [`ChainValues`].
//! * [`properties`]: the structural properties checked by `dynbook check`.

// Numeric kernels index several arrays by joint number, and `!(x > 0.0)` is the NaN-safe
// form of a positivity check (NaN must fail it).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

// One algorithm per file; each doc comment gives the equation, the argument sizes and a
// reference. The fast `f64` kernels work in base-frame spatial coordinates (Featherstone
// 2008, ch. 5–6) with fixed-size 3D storage and write into a preallocated [`Data`]; none
// allocates.
mod chain;
mod christoffel;
mod coriolis;
mod crba;
mod data;
mod energy;
mod factorization;
mod forces;
mod forward;
mod gravity;
mod inertia_partials;
mod kinematics;
pub mod properties;
mod recursive_factorization;
mod recursive_mdot;
mod rnea;
pub mod spatial;

pub use chain::{
    ChainValues, ComJacobians, JointValues, Kinematics, LinkValues, chain_values, com_jacobians,
    dh_transform, forward_kinematics, inertia_matrix_definition, potential_energy,
};
pub use christoffel::christoffel;
pub use coriolis::coriolis_vector;
pub use crba::crba;
pub use data::Data;
pub use energy::{gravitational_energy, kinetic_energy};
pub use factorization::factorization_matrix;
pub use forces::{friction_force, tip_force};
pub use forward::{NotPositiveDefinite, forward_dynamics};
pub use gravity::gravity;
pub use inertia_partials::{inertia_matrix_derivative, inertia_matrix_partials};
pub use kinematics::{joint_transform, kinematics};
pub use recursive_factorization::recursive_factorization_matrix;
pub use recursive_mdot::recursive_inertia_matrix_derivative;
pub use rnea::rnea;
// The numeric model is built (and validated) by `robot`; re-exported here so the
// algorithms and their callers name it next to [`Data`].
pub use crate::robot::{JointGeometry, NumericJoint, NumericLink, NumericModel, NumericTip};

/// Panics unless the slice `v` named `name` has `n` entries (a caller bug, not user input).
#[inline]
pub(super) fn check_len(name: &str, v: &[f64], n: usize) {
    assert_eq!(v.len(), n, "{name} must have {n} entries (got {})", v.len());
}
