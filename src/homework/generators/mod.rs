//! The generators behind the homework items: each turns an [`Item`] (statement and
//! numeric instance) into a verified [`Page`].

mod body_inertia;
mod euler_matrix;
mod koenig;
mod steiner;
mod trace_identity;

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use super::{HomeworkError, Item, quadrature};
use crate::page::{Comparison, Page};
use crate::rigid_body::{Body, Primitive};

/// A generator: from a homework item to its verified derivation.
pub type Generator = fn(&Item) -> Result<Page, HomeworkError>;

/// Every generator, by name.
pub const ALL: &[(&str, Generator)] = &[
    ("body-inertia", body_inertia::generate),
    ("euler-matrix", euler_matrix::generate),
    ("koenig", koenig::generate),
    ("steiner", steiner::generate),
    ("trace-identity", trace_identity::generate),
];

/// The generator called `name`.
pub fn find(name: &str) -> Option<Generator> {
    ALL.iter().find(|(n, _)| *n == name).map(|(_, g)| *g)
}

/// Relative tolerance of checks against the exact quadrature: the rule is exact for
/// every integrand used, so only round-off (≈ 1e-15 relative) remains; 1e-12 leaves
/// three orders of margin and still catches any wrong factor.
const QUAD_TOL: f64 = 1e-12;

/// Relative tolerance of checks between two closed forms computed in different ways
/// (e.g. both forms of Steiner): a few floating-point operations each.
const ALGEBRA_TOL: f64 = 1e-13;

/// A verified step: the equation, why it holds, and the two computations compared.
struct Checked<'a> {
    equation: String,
    why: &'a str,
    what: &'a str,
    left: &'a [f64],
    right: &'a [f64],
    scale: f64,
    tolerance: f64,
}

fn checked(item: &Item, d: &mut Page, c: Checked<'_>) -> Result<(), HomeworkError> {
    d.checked_step(
        crate::page::Display::tex(c.equation),
        c.why,
        Comparison::new(c.what, c.left, c.right, c.scale, c.tolerance),
    )
    .map_err(|source| HomeworkError::Page {
        path: item.path.clone(),
        source,
    })
}

/// A parallelepiped instance, as written in `[instance]` tables.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxInstance {
    mass: f64,
    a: f64,
    b: f64,
    c: f64,
}

/// A hollow-cylinder instance, as written in `[instance]` tables.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct TubeInstance {
    mass: f64,
    h: f64,
    a: f64,
    b: f64,
}

fn make_body(item: &Item, mass: f64, shape: Primitive) -> Result<Body, HomeworkError> {
    Body::new(mass, shape).map_err(|e| item.instance_error(e.to_string()))
}

fn box_body(item: &Item, p: BoxInstance) -> Result<Body, HomeworkError> {
    make_body(
        item,
        p.mass,
        Primitive::Parallelepiped {
            a: p.a,
            b: p.b,
            c: p.c,
        },
    )
}

fn tube_body(item: &Item, p: TubeInstance) -> Result<Body, HomeworkError> {
    make_body(
        item,
        p.mass,
        Primitive::HollowCylinder {
            h: p.h,
            a: p.a,
            b: p.b,
        },
    )
}

/// A finite 3-vector from an instance field.
fn vector(item: &Item, name: &str, v: [f64; 3]) -> Result<Vector3<f64>, HomeworkError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::from(v))
    } else {
        Err(item.instance_error(format!("{name}: every component must be a finite number")))
    }
}

/// ∫ r rᵀ dm by quadrature.
fn euler_by_quadrature(body: &Body) -> Matrix3<f64> {
    quadrature::integrate(body, |r| r * r.transpose())
}

/// ∫ (rᵀr E − r rᵀ) dm about the point at `-shift` from the CoM, by quadrature.
fn inertia_by_quadrature(body: &Body, shift: &Vector3<f64>) -> Matrix3<f64> {
    quadrature::integrate(body, |p| {
        let r = p + shift;
        Matrix3::identity() * r.dot(&r) - r * r.transpose()
    })
}

/// The characteristic size m·L² of a body's inertia, for relative errors.
fn inertia_scale(body: &Body) -> f64 {
    let j = body.euler_matrix();
    (j.trace()).abs().max(f64::MIN_POSITIVE)
}
