//! Proptest strategies and numerical-integration helpers for the rigid-body suite.
//!
//! Used by `tests/suite/rigid_body.rs` (`crate::common::rigid_strategies`).

use std::f64::consts::PI;

use dynbook::rigid_body::{Body, Primitive};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use proptest::prelude::*;
use proptest::test_runner::Config;

/// Fixed seed and a small case count: the whole suite runs in seconds on 2 cores.
/// Failures are persisted under `tests/proptest-regressions/` (committed).
pub fn config(cases: u32) -> Config {
    super::proptest_config::config("rigid_body", cases)
}

// ---------------------------------------------------------------- strategies

/// A length in metres, from 0.1 to 2: aspect ratios up to 20.
pub fn length() -> impl Strategy<Value = f64> {
    0.1f64..2.0
}

/// A mass in kg.
pub fn mass() -> impl Strategy<Value = f64> {
    0.1f64..20.0
}

/// Every primitive except the (semi-definite) thin rod.
pub fn solid_primitive() -> impl Strategy<Value = Primitive> {
    prop_oneof![
        (length(), length(), length()).prop_map(|(a, b, c)| Primitive::Parallelepiped { a, b, c }),
        (length(), length(), 0.05f64..0.95).prop_map(|(h, a, t)| Primitive::HollowCylinder {
            h,
            a,
            b: a * t
        }),
        (length(), length()).prop_map(|(h, r)| Primitive::SolidCylinder { h, r }),
        length().prop_map(|r| Primitive::SolidSphere { r }),
    ]
}

/// Every primitive, the thin rod included.
pub fn primitive() -> impl Strategy<Value = Primitive> {
    prop_oneof![
        4 => solid_primitive(),
        1 => length().prop_map(|l| Primitive::ThinRod { l }),
    ]
}

/// A valid body of any primitive shape.
pub fn body() -> impl Strategy<Value = Body> {
    (mass(), primitive()).prop_map(|(m, s)| Body::new(m, s).expect("strategy bodies are valid"))
}

/// A valid body with volume (no thin rod).
pub fn solid_body() -> impl Strategy<Value = Body> {
    (mass(), solid_primitive())
        .prop_map(|(m, s)| Body::new(m, s).expect("strategy bodies are valid"))
}

/// A 3-vector with components in `lo..hi`.
pub fn vector(lo: f64, hi: f64) -> impl Strategy<Value = Vector3<f64>> {
    [lo..hi, lo..hi, lo..hi].prop_map(Vector3::from)
}

/// A 3-vector of norm at least `min_norm`, components in `-hi..hi`.
pub fn nonzero_vector(hi: f64, min_norm: f64) -> impl Strategy<Value = Vector3<f64>> {
    vector(-hi, hi).prop_filter("norm too small", move |v| v.norm() >= min_norm)
}

/// A rotation matrix: random axis, angle in (−π, π).
pub fn rotation() -> impl Strategy<Value = Matrix3<f64>> {
    (nonzero_vector(1.0, 0.1), -PI..PI).prop_map(|(axis, angle)| {
        Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).into_inner()
    })
}

/// A weighted point cloud: (mass or quadrature weight, position).
pub type Cloud = Vec<(f64, Vector3<f64>)>;

/// 4 to 11 point masses at random positions, shifted so their CoM is the origin.
pub fn point_cloud() -> impl Strategy<Value = Cloud> {
    proptest::collection::vec((0.1f64..5.0, vector(-1.0, 1.0)), 4..12).prop_map(|c| centered(&c))
}

/// A random physical inertia matrix R diag(d₂+d₃, d₁+d₃, d₁+d₂) Rᵀ built from a
/// positive Euler diagonal d (so its principal moments satisfy the triangle
/// inequalities strictly), computed without the library.
pub fn physical_inertia() -> impl Strategy<Value = Matrix3<f64>> {
    (vector(0.01, 2.0), rotation()).prop_map(|(d, r)| {
        let moments = Vector3::new(d.y + d.z, d.x + d.z, d.x + d.y);
        r * Matrix3::from_diagonal(&moments) * r.transpose()
    })
}

/// A random Euler matrix R diag(d) Rᵀ with d > 0, and the matching inertia
/// matrix R diag(d₂+d₃, d₁+d₃, d₁+d₂) Rᵀ, both computed without the library.
pub fn euler_and_inertia() -> impl Strategy<Value = (Matrix3<f64>, Matrix3<f64>)> {
    (vector(0.01, 2.0), rotation()).prop_map(|(d, r)| {
        let moments = Vector3::new(d.y + d.z, d.x + d.z, d.x + d.y);
        (
            r * Matrix3::from_diagonal(&d) * r.transpose(),
            r * Matrix3::from_diagonal(&moments) * r.transpose(),
        )
    })
}

// ------------------------------------------------------------- point clouds

/// The cloud shifted so that its CoM is the origin.
pub fn centered(cloud: &Cloud) -> Cloud {
    let m = cloud_mass(cloud);
    let com = cloud.iter().map(|(w, r)| r * *w).sum::<Vector3<f64>>() / m;
    shifted(cloud, &(-com))
}

/// Every point moved by `d`.
pub fn shifted(cloud: &Cloud, d: &Vector3<f64>) -> Cloud {
    cloud.iter().map(|(w, r)| (*w, r + d)).collect()
}

/// Every point rotated by `rot`.
pub fn rotated(cloud: &Cloud, rot: &Matrix3<f64>) -> Cloud {
    cloud.iter().map(|(w, r)| (*w, rot * r)).collect()
}

/// Σ w.
pub fn cloud_mass(cloud: &Cloud) -> f64 {
    cloud.iter().map(|(w, _)| w).sum()
}

/// Euler matrix by its definition, Σ w r rᵀ ≈ ∫ r rᵀ dm.
pub fn cloud_euler(cloud: &Cloud) -> Matrix3<f64> {
    cloud.iter().map(|(w, r)| r * r.transpose() * *w).sum()
}

/// Inertia matrix by its definition, Σ w (rᵀr E − r rᵀ) ≈ ∫ (rᵀr E − r rᵀ) dm
/// (written out, independent of `inertia_from_euler`).
pub fn cloud_inertia(cloud: &Cloud) -> Matrix3<f64> {
    cloud
        .iter()
        .map(|(w, r)| (Matrix3::identity() * r.dot(r) - r * r.transpose()) * *w)
        .sum()
}

/// Kinetic energy by its definition, ½ Σ w vᵀv with v = v_c + ω × r (the cross
/// product from nalgebra, independent of `skew`).
pub fn cloud_kinetic_energy(cloud: &Cloud, v_c: &Vector3<f64>, omega: &Vector3<f64>) -> f64 {
    cloud
        .iter()
        .map(|(w, r)| {
            let v = v_c + omega.cross(r);
            0.5 * w * v.dot(&v)
        })
        .sum()
}

// ------------------------------------------------------- numerical integration

/// Midpoints and width of `n` equal cells of [lo, hi].
fn cells(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = (f64, f64)> + Clone {
    let h = (hi - lo) / n as f64;
    (0..n).map(move |i| (lo + (i as f64 + 0.5) * h, h))
}

/// Composite midpoint rule for ∫_B f dm with density `density`, as a weighted
/// cloud, in coordinates where every integrand we use (x², xy, ρ³cos²φ, ...,
/// and the mass) is a polynomial times a trigonometric polynomial in φ:
/// - parallelepiped: Cartesian x, y, z;
/// - cylinders: x, ρ ∈ [b, a], φ, with dV = ρ dρ dφ dx;
/// - sphere: ρ ∈ [0, r], u = cos θ ∈ [−1, 1], φ, with dV = ρ² dρ du dφ;
/// - thin rod: x with linear density.
///
/// The mass is Σ w = density × (numerical volume), so comparing it with
/// `body.mass` also checks `Body::volume`.
pub fn midpoint_cloud(shape: &Primitive, density: f64, n: usize) -> Cloud {
    let mut cloud = Cloud::new();
    let phis = cells(0.0, 2.0 * PI, n);
    match *shape {
        Primitive::Parallelepiped { a, b, c } => {
            for (x, dx) in cells(-a / 2.0, a / 2.0, n) {
                for (y, dy) in cells(-b / 2.0, b / 2.0, n) {
                    for (z, dz) in cells(-c / 2.0, c / 2.0, n) {
                        cloud.push((density * dx * dy * dz, Vector3::new(x, y, z)));
                    }
                }
            }
        }
        Primitive::HollowCylinder { h, a, b } => cylinder(&mut cloud, density, h, b, a, n),
        Primitive::SolidCylinder { h, r } => cylinder(&mut cloud, density, h, 0.0, r, n),
        Primitive::SolidSphere { r } => {
            for (rho, drho) in cells(0.0, r, n) {
                for (u, du) in cells(-1.0, 1.0, n) {
                    let s = (1.0 - u * u).sqrt();
                    for (phi, dphi) in phis.clone() {
                        let p = Vector3::new(rho * s * phi.cos(), rho * s * phi.sin(), rho * u);
                        cloud.push((density * rho * rho * drho * du * dphi, p));
                    }
                }
            }
        }
        Primitive::ThinRod { l } => {
            for (x, dx) in cells(-l / 2.0, l / 2.0, n) {
                cloud.push((density * dx, Vector3::new(x, 0.0, 0.0)));
            }
        }
    }
    cloud
}

fn cylinder(cloud: &mut Cloud, density: f64, h: f64, inner: f64, outer: f64, n: usize) {
    for (x, dx) in cells(-h / 2.0, h / 2.0, n) {
        for (rho, drho) in cells(inner, outer, n) {
            for (phi, dphi) in cells(0.0, 2.0 * PI, n) {
                let p = Vector3::new(x, rho * phi.cos(), rho * phi.sin());
                cloud.push((density * rho * drho * dphi * dx, p));
            }
        }
    }
}

/// Richardson-extrapolated midpoint rule as one signed-weight cloud:
/// Q = (4 Q_{2n} − Q_n)/3.
///
/// Error budget (justifies [`QUADRATURE_REL_TOL`]): on a polynomial the composite
/// midpoint error is exactly c₂h² + c₄h⁴ + …, and on a trigonometric polynomial
/// of degree < n in φ over a full period it is zero, so for the product
/// integrands of [`midpoint_cloud`] Q_n = I(1 + e/n² + F/n⁴ + O(n⁻⁶)) and the
/// extrapolation leaves I(1 − F/(4n⁴)). F collects the per-coordinate n⁻⁴
/// terms, the largest being the sphere's radial ∫ρ⁴dρ: (7/5760)h⁴[f‴]₀ʳ =
/// 0.029 r⁵/n⁴, i.e. 0.15 relative, plus products of the n⁻² terms of two
/// coordinates (each |e| ≤ 1, so ≤ 3): |F| ≤ 3.2 and the residual is
/// ≤ 0.8/n⁴ ≈ 1.2e-5 of each diagonal entry of J_c at n = 16. (For the box,
/// the cylinders and the rod every integrand has degree ≤ 3 in each
/// coordinate, so F = 0 and the extrapolation is exact up to rounding; only
/// the sphere's ρ⁴ leaves a residual, 3.7e-6 when measured at n = 16.) Because
/// Q is linear in the weights, every quadratic integrand (J_c, I_c, Steiner
/// shifts, kinetic energy) gets the same bound.
pub fn richardson_cloud(body: &Body, n: usize) -> Cloud {
    let density = body.density();
    let fine = midpoint_cloud(&body.shape, density, 2 * n);
    let coarse = midpoint_cloud(&body.shape, density, n);
    fine.into_iter()
        .map(|(w, r)| (w * 4.0 / 3.0, r))
        .chain(coarse.into_iter().map(|(w, r)| (-w / 3.0, r)))
        .collect()
}

/// Cells per coordinate of the coarse grid of [`richardson_cloud`].
pub const QUADRATURE_N: usize = 16;

/// Relative tolerance of the extrapolated quadrature: 8× the ≤1.2e-5 residual
/// bound derived at [`richardson_cloud`].
pub const QUADRATURE_REL_TOL: f64 = 1e-4;

/// Relative rounding tolerance of a sum of ~4·10⁴ f64 terms (≈ n·ε ≈ 1e-11 in the
/// worst case, ~1e-14 typically), used as an absolute floor scaled by the size
/// of the quantity (e.g. tr I, m L²).
pub const ROUNDING_REL_TOL: f64 = 1e-10;

// ------------------------------------------------------------- comparisons

/// Entry-wise |actual − expected| ≤ rel·|expected_ij| + abs, with the first
/// failing entry in the error.
pub fn close(
    actual: &Matrix3<f64>,
    expected: &Matrix3<f64>,
    rel: f64,
    abs: f64,
) -> Result<(), String> {
    for i in 0..3 {
        for j in 0..3 {
            let (a, e) = (actual[(i, j)], expected[(i, j)]);
            let tol = rel * e.abs() + abs;
            // A NaN difference fails too.
            if (a - e).abs() > tol || (a - e).is_nan() {
                return Err(format!(
                    "entry ({i},{j}): got {a}, expected {e}, |diff| = {} > tol {tol}",
                    (a - e).abs()
                ));
            }
        }
    }
    Ok(())
}

/// |actual − expected| ≤ tol.
pub fn close_scalar(actual: f64, expected: f64, tol: f64) -> Result<(), String> {
    if (actual - expected).abs() <= tol {
        Ok(())
    } else {
        Err(format!(
            "got {actual}, expected {expected}, |diff| = {} > tol {tol}",
            (actual - expected).abs()
        ))
    }
}

/// A scale of a matrix for absolute tolerances: the largest |entry|.
pub fn scale(m: &Matrix3<f64>) -> f64 {
    m.amax()
}
