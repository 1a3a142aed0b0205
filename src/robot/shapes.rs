//! The inertia specification of a link mapped onto the closed-form primitives of
//! [`rigid_body`](crate::rigid_body) (the one table of body inertia matrices).

use nalgebra::Matrix3;

use super::{InertiaSpec, Param};
use crate::rigid_body::{cuboid_inertia, rod_inertia, solid_cylinder_inertia, sphere_inertia};
use crate::scalar::Scalar;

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

/// The inertia matrix about the CoM in the link frame, for a body of mass `mass` (3×3).
///
/// Generic over the scalar (ring operations only): `value` maps each [`Param`] to a scalar,
/// so the same formulas serve `f64` and exact symbolic values. Six components give the
/// symmetric matrix they name, a point mass the zero matrix, and a primitive the
/// closed form of [`rigid_body`](crate::rigid_body) ([`rod_inertia`], [`cuboid_inertia`],
/// [`solid_cylinder_inertia`], [`sphere_inertia`]) about the given axis.
pub fn inertia_tensor<S: Scalar>(
    spec: &InertiaSpec,
    mass: S,
    mut value: impl FnMut(&Param) -> S,
) -> Matrix3<S> {
    match spec {
        InertiaSpec::Components(c) => {
            let [xx, yy, zz, xy, xz, yz] = [0, 1, 2, 3, 4, 5].map(|k| value(&c[k]));
            Matrix3::new(xx, xy.clone(), xz.clone(), xy, yy, yz.clone(), xz, yz, zz)
        }
        InertiaSpec::Point => Matrix3::zeros(),
        InertiaSpec::Rod { length, axis } => rod_inertia(mass, value(length), *axis),
        InertiaSpec::Cuboid { x, y, z } => cuboid_inertia(mass, [value(x), value(y), value(z)]),
        InertiaSpec::Cylinder {
            radius,
            length,
            axis,
        } => {
            let r = value(radius);
            solid_cylinder_inertia(mass, r, value(length), *axis)
        }
        InertiaSpec::Sphere { radius } => sphere_inertia(mass, value(radius)),
    }
}
