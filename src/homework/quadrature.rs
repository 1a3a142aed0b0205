//! Exact numerical integration over the primitive bodies.
//!
//! The homework generators check each closed-form result against the integral that
//! defines it (∫ r rᵀ dm, ½∫ vᵀv dm, ...), evaluated by a product Gauss rule: 4-point
//! Gauss–Legendre along lengths and radii (exact for polynomials of degree ≤ 7) and an
//! 8-point uniform rule in the angle around an axis (exact for trigonometric
//! polynomials of degree ≤ 7). Every integrand used here is a polynomial of degree ≤ 4
//! in the body coordinates, so the rule is exact and the only error is floating-point
//! round-off: relative errors around 1e-15 are expected, and checks use 1e-12.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::rigid_body::{Body, Primitive};

/// 4-point Gauss–Legendre nodes and weights on [-1, 1].
const GL_NODES: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GL_WEIGHTS: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];
const N_ANGLE: usize = 8;

/// Gauss–Legendre nodes and weights mapped to `[lo, hi]`.
fn gauss(lo: f64, hi: f64) -> impl Iterator<Item = (f64, f64)> {
    let half = 0.5 * (hi - lo);
    let mid = 0.5 * (hi + lo);
    GL_NODES
        .iter()
        .zip(GL_WEIGHTS)
        .map(move |(x, w)| (mid + half * x, half * w))
}

/// Uniform nodes and weights on `[0, 2π)`.
fn angles() -> impl Iterator<Item = (f64, f64)> {
    (0..N_ANGLE).map(|k| {
        (
            2.0 * PI * k as f64 / N_ANGLE as f64,
            2.0 * PI / N_ANGLE as f64,
        )
    })
}

/// The body as a finite set of point masses `(position in the CoM frame, mass)`
/// whose moments up to degree 7 equal those of the homogeneous solid.
pub fn mass_points(body: &Body) -> Vec<(Vector3<f64>, f64)> {
    let mut pts: Vec<(Vector3<f64>, f64)> = Vec::new();
    match body.shape {
        Primitive::Parallelepiped { a, b, c } => {
            for (x, wx) in gauss(-a / 2.0, a / 2.0) {
                for (y, wy) in gauss(-b / 2.0, b / 2.0) {
                    for (z, wz) in gauss(-c / 2.0, c / 2.0) {
                        pts.push((Vector3::new(x, y, z), wx * wy * wz));
                    }
                }
            }
        }
        Primitive::HollowCylinder { h, a, b } => cylinder(&mut pts, h, a, b),
        Primitive::SolidCylinder { h, r } => cylinder(&mut pts, h, r, 0.0),
        Primitive::SolidSphere { r } => {
            // dV = ρ² dρ du dφ with u = cos(polar angle).
            for (rho, wr) in gauss(0.0, r) {
                for (u, wu) in gauss(-1.0, 1.0) {
                    let s = (1.0 - u * u).sqrt();
                    for (phi, wp) in angles() {
                        let p = Vector3::new(rho * s * phi.cos(), rho * s * phi.sin(), rho * u);
                        pts.push((p, rho * rho * wr * wu * wp));
                    }
                }
            }
        }
        Primitive::ThinRod { l } => {
            for (x, w) in gauss(-l / 2.0, l / 2.0) {
                pts.push((Vector3::new(x, 0.0, 0.0), w));
            }
        }
    }
    let total: f64 = pts.iter().map(|(_, w)| w).sum();
    for (_, w) in &mut pts {
        *w *= body.mass / total;
    }
    pts
}

/// Cylinder (or tube) with its axis along x: dV = ρ dρ dφ dx.
fn cylinder(pts: &mut Vec<(Vector3<f64>, f64)>, h: f64, a: f64, b: f64) {
    for (x, wx) in gauss(-h / 2.0, h / 2.0) {
        for (rho, wr) in gauss(b, a) {
            for (phi, wp) in angles() {
                let p = Vector3::new(x, rho * phi.cos(), rho * phi.sin());
                pts.push((p, rho * wx * wr * wp));
            }
        }
    }
}

/// ∫ f(r) dm over the body, by the exact rule of [`mass_points`].
pub fn integrate<T, F>(body: &Body, f: F) -> T
where
    T: std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T> + num_traits::Zero,
    F: Fn(&Vector3<f64>) -> T,
{
    mass_points(body)
        .iter()
        .fold(T::zero(), |acc, (p, w)| acc + f(p) * *w)
}
