//! The scalar abstraction shared by numeric (`f64`) and exact symbolic algorithms.
//!
//! An algorithm written once against [`Scalar`] runs on floating-point numbers for
//! speed and on the symbolic type for exact derivations; the two answers must agree
//! at random points, which the test suites check.

use std::ops::Neg;

use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign};
use num_traits::{One, Zero};

/// A commutative ring element usable inside nalgebra matrices.
///
/// Only ring operations are required: everything the Lagrangian model needs
/// (kinematics, Jacobians, the inertia matrix, energies) is polynomial once the
/// cosines and sines of the joint angles are given as scalars.
pub trait Scalar:
    nalgebra::Scalar
    + Zero
    + One
    + ClosedAddAssign
    + ClosedSubAssign
    + ClosedMulAssign
    + Neg<Output = Self>
{
    /// The value of the rational number `p / q` (exact where the type allows).
    ///
    /// `q` must be non-zero.
    fn from_ratio(p: i64, q: i64) -> Self;

    /// `self / q` for a non-zero integer `q`: `self · (1/q)` exactly where the type
    /// allows, and a true division for `f64` (one rounding, as `x / 12.0` in a formula).
    fn div_int(self, q: i64) -> Self {
        self * Self::from_ratio(1, q)
    }
}

impl Scalar for f64 {
    fn from_ratio(p: i64, q: i64) -> Self {
        p as f64 / q as f64
    }

    fn div_int(self, q: i64) -> Self {
        self / q as f64
    }
}
