//! The structural properties of the Lagrangian model (course notes), as pure error measures
//! on computed quantities, and the sampling driver used by `dynbook check`.
//!
//! Every measure is relative to the scale of the quantities involved, so one tolerance
//! ([`TOLERANCE`]) serves robots of any size: the algorithms are exact up to rounding, and
//! rounding in sums of at most 7×7×7 products of well-scaled terms stays many orders of
//! magnitude below 1e-9.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::robot::JointKind;

/// Relative tolerance of the identity checks.
pub const TOLERANCE: f64 = 1e-9;

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

fn tiny(scale: f64) -> f64 {
    scale + f64::MIN_POSITIVE
}

/// `max |M − Mᵀ| / max |M|`.
pub fn symmetry_error(m: &DMatrix<f64>) -> f64 {
    max_abs(&(m - m.transpose())) / tiny(max_abs(m))
}

/// Smallest eigenvalue of the symmetric part of M relative to `max |M|` (must be > 0).
pub fn relative_min_eigenvalue(m: &DMatrix<f64>) -> f64 {
    let sym = (m + m.transpose()) * 0.5;
    let eig = SymmetricEigen::new(sym).eigenvalues;
    eig.min() / tiny(max_abs(m))
}

/// `max |A − B| / max(|A|, |B|)`: two computations of the same matrix.
pub fn relative_difference(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    max_abs(&(a - b)) / tiny(max_abs(a).max(max_abs(b)))
}

/// `max_k |C_k − C_kᵀ| / max_k |C_k|`.
pub fn christoffel_symmetry_error(c: &[DMatrix<f64>]) -> f64 {
    let scale = c.iter().map(max_abs).fold(0.0, f64::max);
    c.iter()
        .map(|ck| max_abs(&(ck - ck.transpose())))
        .fold(0.0, f64::max)
        / tiny(scale)
}

/// `max |N + Nᵀ|` for `N = Ṁ − 2S`, relative to `max |Ṁ| + 2 max |S|`.
pub fn skew_error(mdot: &DMatrix<f64>, s: &DMatrix<f64>) -> f64 {
    let n = mdot - s * 2.0;
    max_abs(&(&n + n.transpose())) / tiny(max_abs(mdot) + 2.0 * max_abs(s))
}

/// `|q̇ᵀ (Ṁ − 2S) q̇|` relative to `(max |Ṁ| + 2 max |S|) ‖q̇‖₁²`.
pub fn quadratic_form_error(mdot: &DMatrix<f64>, s: &DMatrix<f64>, qd: &DVector<f64>) -> f64 {
    let n = mdot - s * 2.0;
    let v = qd.dot(&(n * qd));
    let l1 = qd.iter().map(|x| x.abs()).sum::<f64>();
    v.abs() / tiny((max_abs(mdot) + 2.0 * max_abs(s)) * l1 * l1)
}

/// `max |c − S q̇|` relative to `max |S| ‖q̇‖₁ + max |c| + max |M| ‖q̇‖₁²` (the last term is
/// the size of the inertial forces the Newton–Euler pass sums, so rounding noise in a c
/// that is exactly zero is not mistaken for an error).
pub fn factorization_error(
    c: &DVector<f64>,
    s: &DMatrix<f64>,
    qd: &DVector<f64>,
    m: &DMatrix<f64>,
) -> f64 {
    let r = c - s * qd;
    let l1 = qd.iter().map(|x| x.abs()).sum::<f64>();
    r.amax() / tiny(max_abs(s) * l1 + c.amax() + max_abs(m) * l1 * l1)
}

/// Energy balance `Ė = q̇ᵀ M q̈ + ½ q̇ᵀ Ṁ q̇ + q̇ᵀ g` against the power `q̇ᵀ u` of the
/// non-conservative forces, relative to the sum of the magnitudes of the terms.
pub fn energy_balance_error(
    m: &DMatrix<f64>,
    mdot: &DMatrix<f64>,
    g: &DVector<f64>,
    q_dot: &DVector<f64>,
    q_ddot: &DVector<f64>,
    u: &DVector<f64>,
) -> f64 {
    let t1 = q_dot.dot(&(m * q_ddot));
    let t2 = 0.5 * q_dot.dot(&(mdot * q_dot));
    let t3 = q_dot.dot(g);
    let p = q_dot.dot(u);
    (t1 + t2 + t3 - p).abs() / tiny(t1.abs() + t2.abs() + t3.abs() + p.abs())
}

/// How a property is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// The worst error must be ≤ [`TOLERANCE`].
    ErrorBelowTolerance,
    /// The worst value must be > 0 (e.g. the smallest eigenvalue).
    Positive,
}

/// A configuration of the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
}

/// The outcome of one property over all samples.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyResult {
    pub name: &'static str,
    pub criterion: Criterion,
    /// The worst value over the samples (largest error, or smallest positive value).
    pub worst: f64,
    /// The first configuration where the property failed.
    pub failure: Option<Sample>,
}

impl PropertyResult {
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

/// Names of the properties in the order [`check_properties`] reports them.
pub const PROPERTY_NAMES: [&str; 9] = [
    "M symmetric",
    "M positive definite (min eigenvalue)",
    "dM/dq_1 = 0 (M independent of q_1)",
    "m_NN constant",
    "C_k symmetric",
    "Mdot - 2S skew-symmetric",
    "qd' (Mdot - 2S) qd = 0",
    "c = S qd",
    "dE/dt = qd' u",
];

/// A random configuration: angles in [−π, π], lengths in [−1, 1], velocities in [−2, 2].
pub fn random_sample(model: &NumericModel, rng: &mut impl Rng) -> Sample {
    let q = model
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            JointKind::Prismatic => rng.random_range(-1.0..1.0),
        })
        .collect();
    let qd = (0..model.dof())
        .map(|_| rng.random_range(-2.0..2.0))
        .collect();
    Sample { q, qd }
}

/// Checks every property at `samples` random configurations drawn from `seed`
/// (deterministic). Returns one result per entry of [`PROPERTY_NAMES`].
pub fn check_properties(model: &NumericModel, samples: usize, seed: u64) -> Vec<PropertyResult> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut data = Data::new(model);
    let n = model.dof();
    let mut results: Vec<PropertyResult> = PROPERTY_NAMES
        .iter()
        .enumerate()
        .map(|(k, name)| PropertyResult {
            name,
            criterion: if k == 1 {
                Criterion::Positive
            } else {
                Criterion::ErrorBelowTolerance
            },
            worst: if k == 1 { f64::INFINITY } else { 0.0 },
            failure: None,
        })
        .collect();
    for _ in 0..samples {
        let sample = random_sample(model, &mut rng);
        let other = random_sample(model, &mut rng);
        let (q, qd) = (&sample.q[..], &sample.qd[..]);
        let qd_v = DVector::from_column_slice(qd);
        let u = DVector::from_fn(n, |_, _| rng.random_range(-10.0..10.0));

        let m = crba(model, &mut data, q).clone();
        let mut q_shift = sample.q.clone();
        q_shift[0] = other.q[0];
        let m_shift = crba(model, &mut data, &q_shift).clone();
        let m_other = crba(model, &mut data, &other.q).clone();
        let c_k = christoffel(model, &mut data, q).to_vec();
        let s = factorization_matrix(model, &mut data, q, qd).clone();
        let mdot = inertia_matrix_derivative(model, &mut data, q, qd).clone();
        let c = coriolis_vector(model, &mut data, q, qd).clone();
        let g = gravity(model, &mut data, q).clone();
        let qdd = forward_dynamics(model, &mut data, q, qd, u.as_slice()).cloned();

        let mnn = (m[(n - 1, n - 1)] - m_other[(n - 1, n - 1)]).abs()
            / tiny(m[(n - 1, n - 1)].abs().max(m_other[(n - 1, n - 1)].abs()));
        let values = [
            symmetry_error(&m),
            relative_min_eigenvalue(&m),
            relative_difference(&m, &m_shift),
            mnn,
            christoffel_symmetry_error(&c_k),
            skew_error(&mdot, &s),
            quadratic_form_error(&mdot, &s, &qd_v),
            factorization_error(&c, &s, &qd_v, &m),
            match &qdd {
                Ok(qdd) => energy_balance_error(&m, &mdot, &g, &qd_v, qdd, &u),
                Err(_) => f64::INFINITY,
            },
        ];
        for (r, v) in results.iter_mut().zip(values) {
            let ok = match r.criterion {
                Criterion::ErrorBelowTolerance => {
                    if v > r.worst || v.is_nan() {
                        r.worst = v;
                    }
                    v <= TOLERANCE
                }
                Criterion::Positive => {
                    if v < r.worst || v.is_nan() {
                        r.worst = v;
                    }
                    v > 0.0
                }
            };
            if !ok && r.failure.is_none() {
                r.failure = Some(sample.clone());
            }
        }
    }
    results
}
