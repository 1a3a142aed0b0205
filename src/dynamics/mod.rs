//! Numeric dynamics of serial robots: the Lagrangian model `M(q) q̈ + c(q, q̇) + g(q) = u`
//! (course notes) computed by independent algorithms.
//!
//! * [`NumericModel`] is a robot with every parameter resolved to `f64`; [`Data`] is the
//!   preallocated per-configuration workspace (model/data split as in Pinocchio).
//! * Fast `f64` algorithms in base-frame spatial algebra: [`crba`], [`rnea`], [`gravity`],
//!   [`coriolis_vector`], [`inertia_matrix_partials`], [`christoffel`],
//!   [`factorization_matrix`], [`inertia_matrix_derivative`], [`forward_dynamics`].
//! * The definitions, generic over [`Scalar`](crate::scalar::Scalar) so the symbolic type
//!   reuses them: [`forward_kinematics`], [`com_jacobians`], [`inertia_matrix_definition`],
//!   [`potential_energy`], on [`ChainValues`].
//! * [`properties`]: the structural properties checked by `dynbook check`.

// Numeric kernels index several arrays by joint number, and `!(x > 0.0)` is the NaN-safe
// form of a positivity check (NaN must fail it).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

mod algorithms;
mod chain;
mod data;
mod kinematics;
mod model;
pub mod properties;
pub mod spatial;

pub use algorithms::{
    NotPositiveDefinite, christoffel, coriolis_vector, crba, factorization_matrix,
    forward_dynamics, friction_force, gravitational_energy, gravity, inertia_matrix_derivative,
    inertia_matrix_partials, kinetic_energy, rnea, tip_force,
};
pub use chain::{
    ChainValues, ComJacobians, JointValues, Kinematics, LinkValues, chain_values, com_jacobians,
    dh_transform, forward_kinematics, inertia_matrix_definition, potential_energy,
};
pub use data::Data;
pub use kinematics::{joint_transform, kinematics};
pub use model::{JointGeometry, NumericJoint, NumericLink, NumericModel, NumericTip};
