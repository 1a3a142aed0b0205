//! What the rigid-body kinds share: a random homogeneous primitive with exact
//! dimensions, its inertia about the CoM, and nice vectors.

use nalgebra::{DMatrix, Matrix3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::Ctx;
use crate::exercise::ExerciseError;
use crate::exercise::robot::{decimal_text, hundredths_expr};
use crate::rigid_body::{
    Axis, Body, Primitive, cuboid_inertia, hollow_cylinder_inertia, solid_cylinder_inertia,
    sphere_inertia, validate_inertia,
};
use crate::symbolic::Expr;

/// The primitive shapes, in the order of the index drawn.
#[derive(Debug, Clone, Copy)]
enum Shape {
    Parallelepiped,
    SolidCylinder,
    HollowCylinder,
    SolidSphere,
}

const SHAPES: [Shape; 4] = [
    Shape::Parallelepiped,
    Shape::SolidCylinder,
    Shape::HollowCylinder,
    Shape::SolidSphere,
];

/// A drawn body with what every rigid-body kind needs.
pub struct BodyDraw {
    pub body: Body,
    /// Its diagonal inertia matrix about the CoM, exact.
    pub i_c: Matrix3<Expr>,
    /// Its mass, exact.
    pub mass: Expr,
    /// Its description in prose ("a homogeneous ... and mass $m = 2$ kg").
    pub text: String,
}

/// Draws a body ([`random_body`]) and its exact inertia matrix and mass. The inertia
/// passes the validator of robot files ([`validate_inertia`]: positive definite, the
/// triangle inequality of the principal moments); a body that fails it is a bug of the
/// generator and an error, never a sheet.
pub fn draw_body(ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<BodyDraw, ExerciseError> {
    let (body, diag, text) = random_body(rng);
    let i_c = Matrix3::from_fn(|r, c| {
        if r == c {
            diag[r].clone()
        } else {
            Expr::zero()
        }
    });
    validate_inertia(&to_f64(&i_c)).map_err(|e| ctx.verification("I_c", e.to_string()))?;
    let mass = hundredths_expr((body.mass * 100.0).round() as i64);
    Ok(BodyDraw {
        body,
        i_c,
        mass,
        text,
    })
}

/// A 3×3 matrix as a dynamic one (the slot helpers take `DMatrix`).
pub fn dyn_m(m: &Matrix3<Expr>) -> DMatrix<Expr> {
    DMatrix::from_fn(3, 3, |r, c| m[(r, c)].clone())
}

/// The diagonal of an inertia matrix about principal axes.
fn diagonal(i: Matrix3<Expr>) -> [Expr; 3] {
    [0, 1, 2].map(|k| i[(k, k)].clone())
}

/// A random primitive with dimensions in hundredths (multiples of 0.05 m), its exact
/// diagonal inertia about the CoM, and a description.
pub fn random_body(rng: &mut ChaCha8Rng) -> (Body, [Expr; 3], String) {
    // Drawn as an i32 index, as before the kinds moved into files (same seed, same sheet).
    let shape = SHAPES[rng.random_range(0..4i32) as usize];
    let mass_k = 50 * rng.random_range(1..=10); // 0.5 .. 5 kg
    let mut dim = |lo: i64, hi: i64| 5 * rng.random_range(lo..=hi);
    let m = hundredths_expr(mass_k);
    let e = |k: i64| hundredths_expr(k);
    let (prim, diag, text) = match shape {
        Shape::Parallelepiped => {
            let (a, b, c) = (dim(2, 20), dim(2, 20), dim(2, 20));
            let (ea, eb, ec) = (e(a), e(b), e(c));
            (
                Primitive::Parallelepiped {
                    a: a as f64 / 100.0,
                    b: b as f64 / 100.0,
                    c: c as f64 / 100.0,
                },
                diagonal(cuboid_inertia(m.clone(), [ea, eb, ec])),
                format!(
                    "a homogeneous solid parallelepiped with sides $a = {}$ m along $x$, $b = {}$ m along $y$, $c = {}$ m along $z$",
                    decimal_text(a),
                    decimal_text(b),
                    decimal_text(c)
                ),
            )
        }
        Shape::SolidCylinder => {
            let (h, r) = (dim(2, 20), dim(1, 8));
            let (eh, er) = (e(h), e(r));
            (
                Primitive::SolidCylinder {
                    h: h as f64 / 100.0,
                    r: r as f64 / 100.0,
                },
                diagonal(solid_cylinder_inertia(m.clone(), er, eh, Axis::X)),
                format!(
                    "a homogeneous solid cylinder with its axis along $x$, length $h = {}$ m and radius $r = {}$ m",
                    decimal_text(h),
                    decimal_text(r)
                ),
            )
        }
        Shape::HollowCylinder => {
            let h = dim(2, 20);
            let a = dim(2, 8);
            let b = dim(1, a / 5 - 1);
            let (eh, ea, eb) = (e(h), e(a), e(b));
            (
                Primitive::HollowCylinder {
                    h: h as f64 / 100.0,
                    a: a as f64 / 100.0,
                    b: b as f64 / 100.0,
                },
                diagonal(hollow_cylinder_inertia(m.clone(), ea, eb, eh, Axis::X)),
                format!(
                    "a homogeneous hollow cylinder with its axis along $x$, length $h = {}$ m, outer radius $a = {}$ m and inner radius $b = {}$ m",
                    decimal_text(h),
                    decimal_text(a),
                    decimal_text(b)
                ),
            )
        }
        Shape::SolidSphere => {
            let r = dim(1, 10);
            let i = sphere_inertia(m.clone(), e(r));
            (
                Primitive::SolidSphere {
                    r: r as f64 / 100.0,
                },
                diagonal(i),
                format!(
                    "a homogeneous solid sphere of radius $r = {}$ m",
                    decimal_text(r)
                ),
            )
        }
    };
    let body = Body {
        mass: mass_k as f64 / 100.0,
        shape: prim,
    };
    let text = format!("{text} and mass $m = {}$ kg", decimal_text(mass_k));
    (body, diag, text)
}

/// Three multiples of 0.05 in `[0.05 lo, 0.05 hi]`: their hundredths and exact values.
pub fn nice_vector(rng: &mut ChaCha8Rng, lo: i64, hi: i64) -> ([i64; 3], Vector3<Expr>) {
    let k = [0, 1, 2].map(|_| 5 * rng.random_range(lo..=hi));
    (
        k,
        Vector3::new(
            hundredths_expr(k[0]),
            hundredths_expr(k[1]),
            hundredths_expr(k[2]),
        ),
    )
}

/// `(0.1, -0.25, 0)`: a vector of hundredths as text.
pub fn vec_tex(k: &[i64; 3]) -> String {
    format!(
        "({}, {}, {})",
        decimal_text(k[0]),
        decimal_text(k[1]),
        decimal_text(k[2])
    )
}

/// The numeric value of a constant matrix (NaN where an entry is not constant).
pub fn to_f64(m: &Matrix3<Expr>) -> Matrix3<f64> {
    m.map(|e| {
        e.eval(&crate::symbolic::Point::new(&[], &[], &[]))
            .unwrap_or(f64::NAN)
    })
}
