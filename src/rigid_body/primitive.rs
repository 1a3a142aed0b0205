//! Homogeneous body primitives with closed-form Euler and inertia matrices.

use std::f64::consts::PI;
use std::fmt;

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use super::inertia::inertia_from_euler;
use super::shapes::{
    Axis, cuboid_euler, hollow_cylinder_euler, rod_euler, solid_cylinder_euler, sphere_euler,
};

/// A homogeneous solid shape, in the body frame of the course notes' table
/// ("Examples of body inertia matrices"): origin at the CoM, axes along the
/// axes of symmetry. Lengths are in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// Solid parallelepiped (box) with side `a` ("length/height") along x and
    /// base sides `b` along y and `c` along z.
    Parallelepiped {
        /// Side along x.
        a: f64,
        /// Side along y.
        b: f64,
        /// Side along z.
        c: f64,
    },
    /// Hollow ("empty") cylinder with its axis along x: length `h` along x,
    /// outer radius `a` and inner radius `b`, 0 < b < a. For b = 0 use
    /// [`Primitive::SolidCylinder`].
    HollowCylinder {
        /// Length along the axis (x).
        h: f64,
        /// Outer radius.
        a: f64,
        /// Inner radius.
        b: f64,
    },
    /// Solid cylinder with its axis along x: length `h`, radius `r` (the hollow
    /// cylinder with inner radius 0).
    SolidCylinder {
        /// Length along the axis (x).
        h: f64,
        /// Radius.
        r: f64,
    },
    /// Solid sphere of radius `r`.
    SolidSphere {
        /// Radius.
        r: f64,
    },
    /// Thin rod of length `l` along x, with no thickness.
    ///
    /// It is the limit of a solid cylinder whose radius goes to zero, so its
    /// inertia matrix diag(0, m l²/12, m l²/12) is only positive
    /// *semi*-definite: it describes the rod but is rejected by
    /// [`validate_inertia`](super::validate_inertia), which asks for a
    /// physical body with volume.
    ThinRod {
        /// Length along x.
        l: f64,
    },
}

impl Primitive {
    /// Human-readable name of the shape, e.g. `"hollow cylinder"`.
    pub fn name(&self) -> &'static str {
        match self {
            Primitive::Parallelepiped { .. } => "solid parallelepiped",
            Primitive::HollowCylinder { .. } => "hollow cylinder",
            Primitive::SolidCylinder { .. } => "solid cylinder",
            Primitive::SolidSphere { .. } => "solid sphere",
            Primitive::ThinRod { .. } => "thin rod",
        }
    }

    /// The dimensions as (symbol, value) pairs, in declaration order.
    pub fn dimensions(&self) -> Vec<(&'static str, f64)> {
        match *self {
            Primitive::Parallelepiped { a, b, c } => vec![("a", a), ("b", b), ("c", c)],
            Primitive::HollowCylinder { h, a, b } => vec![("h", h), ("a", a), ("b", b)],
            Primitive::SolidCylinder { h, r } => vec![("h", h), ("r", r)],
            Primitive::SolidSphere { r } => vec![("r", r)],
            Primitive::ThinRod { l } => vec![("l", l)],
        }
    }

    /// The largest dimension (side, length or diameter), a length scale L for
    /// the inertia (∝ m L²).
    pub fn characteristic_length(&self) -> f64 {
        match *self {
            Primitive::Parallelepiped { a, b, c } => a.max(b).max(c),
            Primitive::HollowCylinder { h, a, .. } => h.max(2.0 * a),
            Primitive::SolidCylinder { h, r } => h.max(2.0 * r),
            Primitive::SolidSphere { r } => 2.0 * r,
            Primitive::ThinRod { l } => l,
        }
    }

    /// Volume of the shape (0 for the thin rod, a 1-D idealisation).
    pub fn volume(&self) -> f64 {
        match *self {
            Primitive::Parallelepiped { a, b, c } => a * b * c,
            Primitive::HollowCylinder { h, a, b } => PI * (a * a - b * b) * h,
            Primitive::SolidCylinder { h, r } => PI * r * r * h,
            Primitive::SolidSphere { r } => 4.0 / 3.0 * PI * r * r * r,
            Primitive::ThinRod { .. } => 0.0,
        }
    }

    /// Checks the rules of the shape: every dimension positive and finite, and
    /// the inner radius of a hollow cylinder smaller than the outer one.
    fn check(&self) -> Result<(), RigidBodyError> {
        for (symbol, value) in self.dimensions() {
            if !(value.is_finite() && value > 0.0) {
                return Err(RigidBodyError::InvalidDimension {
                    shape: self.name(),
                    dimension: symbol,
                    value,
                });
            }
        }
        if let Primitive::HollowCylinder { a, b, .. } = *self
            && b >= a
        {
            return Err(RigidBodyError::InnerRadiusNotSmaller { outer: a, inner: b });
        }
        Ok(())
    }
}

impl fmt::Display for Primitive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name())?;
        for (i, (symbol, value)) in self.dimensions().into_iter().enumerate() {
            let sep = if i == 0 { " with " } else { ", " };
            write!(f, "{sep}{symbol} = {value} m")?;
        }
        Ok(())
    }
}

/// Why a [`Body`] could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RigidBodyError {
    /// The mass is zero, negative, infinite or NaN.
    #[error("body mass must be a positive finite number, got m = {mass}")]
    InvalidMass {
        /// The rejected mass.
        mass: f64,
    },
    /// A dimension is zero, negative, infinite or NaN.
    #[error("{shape}: dimension {dimension} must be a positive finite length, got {value}")]
    InvalidDimension {
        /// Name of the shape, see [`Primitive::name`].
        shape: &'static str,
        /// Symbol of the dimension (`a`, `b`, `h`, ...).
        dimension: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The inner radius of a hollow cylinder is not smaller than the outer one.
    #[error(
        "hollow cylinder: inner radius b = {inner} must be smaller than outer radius a = {outer}"
    )]
    InnerRadiusNotSmaller {
        /// Outer radius a.
        outer: f64,
        /// Inner radius b.
        inner: f64,
    },
}

/// A homogeneous rigid body: a mass (kg) and a shape in its CoM body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Mass m in kg.
    pub mass: f64,
    /// Shape and dimensions.
    pub shape: Primitive,
}

impl Body {
    /// A body of mass `mass` and shape `shape`, after checking that the mass
    /// and every dimension are positive and finite and, for a hollow cylinder,
    /// that the inner radius is smaller than the outer one.
    pub fn new(mass: f64, shape: Primitive) -> Result<Body, RigidBodyError> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(RigidBodyError::InvalidMass { mass });
        }
        shape.check()?;
        Ok(Body { mass, shape })
    }

    /// The Euler matrix J_c = ∫_B r rᵀ dm in closed form (3×3, diagonal in the
    /// body frame; the off-diagonal products ∫xy dm etc. vanish by symmetry).
    ///
    /// With dm = (m/V) dV:
    /// - parallelepiped: ∫x² dm = m a²/12, ∫y² dm = m b²/12, ∫z² dm = m c²/12;
    /// - hollow cylinder (axis x): ∫x² dm = m h²/12,
    ///   ∫y² dm = ∫z² dm = m (a² + b²)/4; solid cylinder: b = 0;
    /// - sphere: ∫x² dm = ∫y² dm = ∫z² dm = m r²/5;
    /// - thin rod (along x): ∫x² dm = m l²/12, the rest 0.
    ///
    /// The entries come from the generic table ([`cuboid_euler`](super::cuboid_euler),
    /// [`hollow_cylinder_euler`](super::hollow_cylinder_euler), ... with the axis x),
    /// the one robots and exercises use.
    ///
    /// Reference: course notes, "Kinetic energy of a rigid body" (homework #1).
    pub fn euler_matrix(&self) -> Matrix3<f64> {
        let m = self.mass;
        match self.shape {
            Primitive::Parallelepiped { a, b, c } => cuboid_euler(m, [a, b, c]),
            Primitive::HollowCylinder { h, a, b } => hollow_cylinder_euler(m, a, b, h, Axis::X),
            Primitive::SolidCylinder { h, r } => solid_cylinder_euler(m, r, h, Axis::X),
            Primitive::SolidSphere { r } => sphere_euler(m, r),
            Primitive::ThinRod { l } => rod_euler(m, l, Axis::X),
        }
    }

    /// The body inertia matrix about the CoM, I_c = tr(J_c) E − J_c, in the body
    /// frame (3×3). It matches the course notes' table, e.g. the parallelepiped
    /// gives diag(m(b²+c²), m(a²+c²), m(a²+b²))/12 and the hollow cylinder
    /// diag(m(a²+b²)/2, m(3(a²+b²)+h²)/12, m(3(a²+b²)+h²)/12); the sphere
    /// gives (2/5) m r² E. For the thin rod it is diag(0, m l²/12, m l²/12),
    /// only positive semi-definite (see [`Primitive::ThinRod`]).
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        inertia_from_euler(&self.euler_matrix())
    }

    /// Volume of the body (0 for the thin rod).
    pub fn volume(&self) -> f64 {
        self.shape.volume()
    }

    /// Mass density m / V (kg/m³), or the linear density m / l (kg/m) for the
    /// thin rod.
    pub fn density(&self) -> f64 {
        match self.shape {
            Primitive::ThinRod { l } => self.mass / l,
            shape => self.mass / shape.volume(),
        }
    }

    /// Maps a point `u` of the unit cube [0, 1]³ to a point of the body, so that
    /// a uniform `u` gives a point uniform in mass (inverse-CDF map in Cartesian,
    /// cylindrical or spherical coordinates). Equal-mass point clouds for
    /// numerical integration and pictures come from a grid or random `u`.
    pub fn sample_point(&self, u: [f64; 3]) -> Vector3<f64> {
        let [u0, u1, u2] = u;
        match self.shape {
            Primitive::Parallelepiped { a, b, c } => {
                Vector3::new(a * (u0 - 0.5), b * (u1 - 0.5), c * (u2 - 0.5))
            }
            Primitive::HollowCylinder { h, a, b } => {
                // The area inside radius ρ grows as ρ² − b².
                let rho = (b * b + u1 * (a * a - b * b)).sqrt();
                cylinder_point(h, rho, 2.0 * PI * u2, u0)
            }
            Primitive::SolidCylinder { h, r } => {
                cylinder_point(h, r * u1.sqrt(), 2.0 * PI * u2, u0)
            }
            Primitive::SolidSphere { r } => {
                // The volume inside radius ρ grows as ρ³; cos θ is uniform on [−1, 1].
                let rho = r * u0.cbrt();
                let cos_t = 1.0 - 2.0 * u1;
                let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
                let phi = 2.0 * PI * u2;
                Vector3::new(
                    rho * sin_t * phi.cos(),
                    rho * sin_t * phi.sin(),
                    rho * cos_t,
                )
            }
            Primitive::ThinRod { l } => Vector3::new(l * (u0 - 0.5), 0.0, 0.0),
        }
    }

    /// One-line description, e.g.
    /// `"solid sphere with r = 0.5 m, m = 2 kg"`.
    pub fn describe(&self) -> String {
        format!("{}, m = {} kg", self.shape, self.mass)
    }
}

/// A point of a cylinder with axis x: axial position from `u0`, radius `rho`
/// and azimuth `phi`.
fn cylinder_point(h: f64, rho: f64, phi: f64, u0: f64) -> Vector3<f64> {
    Vector3::new(h * (u0 - 0.5), rho * phi.cos(), rho * phi.sin())
}
