//! Inertia tensors of the body primitives a robot file may name (private copies of the
//! textbook formulas; the course notes list the parallelepiped and the cylinder).

use nalgebra::Matrix3;

use super::{InertiaSpec, Param};
use crate::scalar::Scalar;

/// A body axis in the link frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub(crate) fn parse(s: &str) -> Option<Axis> {
        match s {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }

    fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// The named parameters of an inertia specification (for visiting and validation).
pub(crate) fn params(spec: &InertiaSpec) -> Vec<(&'static str, &Param)> {
    match spec {
        InertiaSpec::Components(c) => ["xx", "yy", "zz", "xy", "xz", "yz"]
            .into_iter()
            .zip(c.iter())
            .collect(),
        InertiaSpec::Point => vec![],
        InertiaSpec::Rod { length, .. } => vec![("length", length)],
        InertiaSpec::Cuboid { x, y, z } => vec![("x", x), ("y", y), ("z", z)],
        InertiaSpec::Cylinder { radius, length, .. } => {
            vec![("radius", radius), ("length", length)]
        }
        InertiaSpec::Sphere { radius } => vec![("radius", radius)],
    }
}

/// The inertia matrix about the CoM in the link frame, for a body of mass `mass`.
///
/// Generic over the scalar (ring operations only): `value` maps each [`Param`] to a scalar,
/// so the same formulas serve `f64` and exact symbolic values.
/// Rod of length l along x: `diag(0, m l²/12, m l²/12)`; box with sides (a, b, c):
/// `diag(m(b²+c²), m(a²+c²), m(a²+b²))/12`; solid cylinder of radius r, height h along z:
/// `diag(m(3r²+h²)/12, m(3r²+h²)/12, m r²/2)`; solid sphere: `2 m r²/5 · E`.
pub fn inertia_tensor<S: Scalar>(
    spec: &InertiaSpec,
    mass: S,
    mut value: impl FnMut(&Param) -> S,
) -> Matrix3<S> {
    let mut out = Matrix3::<S>::zeros();
    match spec {
        InertiaSpec::Components(c) => {
            let v: Vec<S> = c.iter().map(&mut value).collect();
            out[(0, 0)] = v[0].clone();
            out[(1, 1)] = v[1].clone();
            out[(2, 2)] = v[2].clone();
            out[(0, 1)] = v[3].clone();
            out[(1, 0)] = v[3].clone();
            out[(0, 2)] = v[4].clone();
            out[(2, 0)] = v[4].clone();
            out[(1, 2)] = v[5].clone();
            out[(2, 1)] = v[5].clone();
        }
        InertiaSpec::Point => {}
        InertiaSpec::Rod { length, axis } => {
            let l = value(length);
            let i = S::from_ratio(1, 12) * mass * l.clone() * l;
            for k in 0..3 {
                if k != axis.index() {
                    out[(k, k)] = i.clone();
                }
            }
        }
        InertiaSpec::Cuboid { x, y, z } => {
            let s = [value(x), value(y), value(z)];
            let sq: Vec<S> = s.iter().map(|v| v.clone() * v.clone()).collect();
            let k = S::from_ratio(1, 12) * mass;
            out[(0, 0)] = k.clone() * (sq[1].clone() + sq[2].clone());
            out[(1, 1)] = k.clone() * (sq[0].clone() + sq[2].clone());
            out[(2, 2)] = k * (sq[0].clone() + sq[1].clone());
        }
        InertiaSpec::Cylinder {
            radius,
            length,
            axis,
        } => {
            let r = value(radius);
            let h = value(length);
            let r2 = r.clone() * r;
            let across = S::from_ratio(1, 12)
                * mass.clone()
                * (S::from_ratio(3, 1) * r2.clone() + h.clone() * h);
            let along = S::from_ratio(1, 2) * mass * r2;
            for k in 0..3 {
                out[(k, k)] = if k == axis.index() {
                    along.clone()
                } else {
                    across.clone()
                };
            }
        }
        InertiaSpec::Sphere { radius } => {
            let r = value(radius);
            let i = S::from_ratio(2, 5) * mass * r.clone() * r;
            for k in 0..3 {
                out[(k, k)] = i.clone();
            }
        }
    }
    out
}
