//! Closed-form Euler and inertia matrices of the homogeneous primitives, generic
//! over the scalar and with the symmetry axis as a parameter: the one place the
//! table of body inertia is written down. Each shape has its Euler matrix
//! J_c = ∫ r rᵀ dm in closed form and its inertia I_c = tr(J_c) E − J_c derived by
//! [`inertia_from_euler`] (the course notes' route), so the two cannot disagree.
//! [`Body`](super::Body) (numbers, axis x), robot files (`f64` and exact symbols,
//! any axis) and the exercise generator (exact rationals) all call these functions.

use nalgebra::Matrix3;

use super::inertia::inertia_from_euler;
use crate::scalar::Scalar;

/// A body axis: the axis of a rod or cylinder in the body (or link) frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
}

impl Axis {
    /// The axis named `"x"`, `"y"` or `"z"`.
    pub fn parse(s: &str) -> Option<Axis> {
        match s {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }

    /// Row/column index of the axis in a 3×3 matrix (x = 0).
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// The diagonal matrix with `along` on the entry of `axis` and `across` on the
/// other two (a body of revolution about its axis).
fn axial<S: Scalar>(along: S, across: S, axis: Axis) -> Matrix3<S> {
    let mut out = Matrix3::<S>::zeros();
    for k in 0..3 {
        out[(k, k)] = if k == axis.index() {
            along.clone()
        } else {
            across.clone()
        };
    }
    out
}

// ------------------------------------------------------------- Euler matrices

/// Euler matrix J_c = ∫ r rᵀ dm of a thin rod of mass `m` and length `l` along
/// `axis`: `m l²/12` on the axis, 0 across (3×3, diagonal). Reference: course
/// notes, "Kinetic energy of a rigid body" (homework #1).
pub fn rod_euler<S: Scalar>(m: S, l: S, axis: Axis) -> Matrix3<S> {
    axial((m * l.clone() * l).div_int(12), S::zero(), axis)
}

/// Euler matrix of a homogeneous box of mass `m` with sides `sides = [a, b, c]`
/// along x, y, z: `diag(m a², m b², m c²)/12` (3×3). Reference: course notes,
/// "Kinetic energy of a rigid body" (homework #1).
pub fn cuboid_euler<S: Scalar>(m: S, sides: [S; 3]) -> Matrix3<S> {
    let mut out = Matrix3::<S>::zeros();
    for (k, side) in sides.into_iter().enumerate() {
        out[(k, k)] = (m.clone() * side.clone() * side).div_int(12);
    }
    out
}

/// Euler matrix of a homogeneous solid cylinder of mass `m`, radius `r` and length
/// `h` along `axis`: `m h²/12` on the axis, `m r²/4` across (3×3). Reference:
/// course notes, "Kinetic energy of a rigid body" (homework #1, inner radius 0).
pub fn solid_cylinder_euler<S: Scalar>(m: S, r: S, h: S, axis: Axis) -> Matrix3<S> {
    let along = (m.clone() * h.clone() * h).div_int(12);
    axial(along, (m * r.clone() * r).div_int(4), axis)
}

/// Euler matrix of a homogeneous hollow cylinder of mass `m`, outer radius `a`,
/// inner radius `b` and length `h` along `axis`: `m h²/12` on the axis,
/// `m (a² + b²)/4` across (3×3). Reference: course notes, "Kinetic energy of a
/// rigid body" (homework #1).
pub fn hollow_cylinder_euler<S: Scalar>(m: S, a: S, b: S, h: S, axis: Axis) -> Matrix3<S> {
    let along = (m.clone() * h.clone() * h).div_int(12);
    axial(
        along,
        (m * (a.clone() * a + b.clone() * b)).div_int(4),
        axis,
    )
}

/// Euler matrix of a homogeneous solid sphere of mass `m` and radius `r`:
/// `(m r²/5) E` (3×3). Reference: course notes, "Kinetic energy of a rigid body".
pub fn sphere_euler<S: Scalar>(m: S, r: S) -> Matrix3<S> {
    Matrix3::from_diagonal_element((m * r.clone() * r).div_int(5))
}

// ------------------------------------------------------------ inertia matrices

/// Inertia about the CoM of a thin rod (mass `m`, length `l` along `axis`):
/// I_c = tr(J_c) E − J_c of [`rod_euler`] = 0 on the axis and `m l²/12` across
/// (3×3, only positive *semi*-definite). Reference: course notes, "Examples of
/// body inertia matrices".
pub fn rod_inertia<S: Scalar>(m: S, l: S, axis: Axis) -> Matrix3<S> {
    inertia_from_euler(&rod_euler(m, l, axis))
}

/// Inertia about the CoM of a box (mass `m`, sides `[a, b, c]` along x, y, z):
/// I_c = tr(J_c) E − J_c of [`cuboid_euler`] = `diag(m(b²+c²), m(a²+c²), m(a²+b²))/12`
/// (3×3). Reference: course notes, "Examples of body inertia matrices".
pub fn cuboid_inertia<S: Scalar>(m: S, sides: [S; 3]) -> Matrix3<S> {
    inertia_from_euler(&cuboid_euler(m, sides))
}

/// Inertia about the CoM of a solid cylinder (mass `m`, radius `r`, length `h`
/// along `axis`): `m r²/2` on the axis and `m (3 r² + h²)/12` across (3×3), from
/// [`solid_cylinder_euler`]. Reference: course notes, "Examples of body inertia
/// matrices".
pub fn solid_cylinder_inertia<S: Scalar>(m: S, r: S, h: S, axis: Axis) -> Matrix3<S> {
    inertia_from_euler(&solid_cylinder_euler(m, r, h, axis))
}

/// Inertia about the CoM of a hollow cylinder (mass `m`, radii `a > b`, length `h`
/// along `axis`): `m (a² + b²)/2` on the axis and `m (3(a² + b²) + h²)/12` across
/// (3×3), from [`hollow_cylinder_euler`]. Reference: course notes, "Examples of
/// body inertia matrices" (homework #1).
pub fn hollow_cylinder_inertia<S: Scalar>(m: S, a: S, b: S, h: S, axis: Axis) -> Matrix3<S> {
    inertia_from_euler(&hollow_cylinder_euler(m, a, b, h, axis))
}

/// Inertia about the centre of a solid sphere (mass `m`, radius `r`):
/// `(2/5) m r² E` (3×3), from [`sphere_euler`]. Reference: course notes,
/// "Examples of body inertia matrices".
pub fn sphere_inertia<S: Scalar>(m: S, r: S) -> Matrix3<S> {
    inertia_from_euler(&sphere_euler(m, r))
}
