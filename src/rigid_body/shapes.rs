//! Closed-form inertia matrices of the homogeneous primitives, generic over the
//! scalar and with the symmetry axis as a parameter: the one place the table of
//! body inertia matrices is written down. [`Body`](super::Body) (numbers, axis x),
//! robot files (`f64` and exact symbols, any axis) and the exercise generator (exact
//! rationals) all call these functions.

use nalgebra::Matrix3;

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
/// other two (the inertia of a body of revolution about its axis).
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

/// Thin homogeneous rod of mass `m` and length `l` along `axis`, about its CoM:
/// 0 about the axis and `m l²/12` about the other two (3×3, positive
/// *semi*-definite). Reference: course notes, "Examples of body inertia matrices";
/// Siciliano et al., Table 7.1 (limit of the cylinder as the radius → 0).
pub fn rod_inertia<S: Scalar>(m: S, l: S, axis: Axis) -> Matrix3<S> {
    let i = S::from_ratio(1, 12) * m * l.clone() * l;
    axial(S::zero(), i, axis)
}

/// Homogeneous box (parallelepiped) of mass `m` with sides `sides = [a, b, c]`
/// along x, y, z, about its CoM:
/// `diag(m(b²+c²), m(a²+c²), m(a²+b²))/12` (3×3). Reference: course notes,
/// "Examples of body inertia matrices"; Siciliano et al., Table 7.1.
pub fn cuboid_inertia<S: Scalar>(m: S, sides: [S; 3]) -> Matrix3<S> {
    let sq = sides.map(|v| v.clone() * v);
    let k = S::from_ratio(1, 12) * m;
    let mut out = Matrix3::<S>::zeros();
    out[(0, 0)] = k.clone() * (sq[1].clone() + sq[2].clone());
    out[(1, 1)] = k.clone() * (sq[0].clone() + sq[2].clone());
    out[(2, 2)] = k * (sq[0].clone() + sq[1].clone());
    out
}

/// A cylinder given the sum `r2` of its squared radii (a² + b² hollow, r² solid):
/// `m r2 / 2` along the axis, `m (3 r2 + h²)/12` across.
fn cylinder_from_r2<S: Scalar>(m: S, r2: S, h: S, axis: Axis) -> Matrix3<S> {
    let across =
        S::from_ratio(1, 12) * m.clone() * (S::from_ratio(3, 1) * r2.clone() + h.clone() * h);
    let along = S::from_ratio(1, 2) * m * r2;
    axial(along, across, axis)
}

/// Homogeneous solid cylinder of mass `m`, radius `r` and length `h` along `axis`,
/// about its CoM: `m r²/2` about the axis and `m (3 r² + h²)/12` about the other two
/// (3×3). Reference: course notes, "Examples of body inertia matrices" (the hollow
/// cylinder with inner radius 0); Siciliano et al., Table 7.1.
pub fn solid_cylinder_inertia<S: Scalar>(m: S, r: S, h: S, axis: Axis) -> Matrix3<S> {
    cylinder_from_r2(m, r.clone() * r, h, axis)
}

/// Homogeneous hollow cylinder of mass `m`, outer radius `a`, inner radius `b` and
/// length `h` along `axis`, about its CoM: `m (a² + b²)/2` about the axis and
/// `m (3(a² + b²) + h²)/12` about the other two (3×3). Reference: course notes,
/// "Examples of body inertia matrices" (homework #1).
pub fn hollow_cylinder_inertia<S: Scalar>(m: S, a: S, b: S, h: S, axis: Axis) -> Matrix3<S> {
    cylinder_from_r2(m, a.clone() * a + b.clone() * b, h, axis)
}

/// Homogeneous solid sphere of mass `m` and radius `r`, about its centre:
/// `(2/5) m r² E` (3×3). Reference: Siciliano et al., Table 7.1.
pub fn sphere_inertia<S: Scalar>(m: S, r: S) -> Matrix3<S> {
    let i = S::from_ratio(2, 5) * m * r.clone() * r;
    Matrix3::from_diagonal_element(i)
}
