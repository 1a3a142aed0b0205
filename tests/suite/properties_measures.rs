//! Each error measure behind `dynbook check` (`dynamics::properties`) fed a known-bad
//! matrix: the value is computed by hand, so a measure that stops measuring (returns
//! 0, swaps × for ÷, drops a term of its scale) fails here, and the matching good
//! input gives 0 (issue 13: these mutants survived before).
//!
//! All inputs are small integers, so every expected value below is exact in binary
//! floating point except where an eigen-solver is involved (then 1e-12 relative).

use dynbook::dynamics::properties::{
    TOLERANCE, christoffel_symmetry_error, energy_balance_error, factorization_error,
    quadratic_form_error, relative_difference, relative_min_eigenvalue, skew_error, symmetry_error,
};
use nalgebra::{DMatrix, DVector};

fn m2(a: f64, b: f64, c: f64, d: f64) -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[a, b, c, d])
}

fn v2(a: f64, b: f64) -> DVector<f64> {
    DVector::from_row_slice(&[a, b])
}

#[test]
fn symmetry_error_measures_the_asymmetry() {
    // M − Mᵀ = [[0, −2], [2, 0]]: 2 / max |M| = 2 / 4.
    assert_eq!(symmetry_error(&m2(4.0, 1.0, 3.0, 2.0)), 0.5);
    assert_eq!(symmetry_error(&m2(4.0, 3.0, 3.0, 2.0)), 0.0);
    assert!(symmetry_error(&m2(4.0, 1.0, 3.0, 2.0)) > TOLERANCE);
}

#[test]
fn relative_min_eigenvalue_sees_indefinite_and_nonsymmetric_matrices() {
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    // diag(2, −1): −1 / 2.
    assert!(close(
        relative_min_eigenvalue(&m2(2.0, 0.0, 0.0, -1.0)),
        -0.5
    ));
    // Symmetric part of [[2, 2], [0, 2]] is [[2, 1], [1, 2]], eigenvalues 1 and 3: 1 / 2.
    assert!(close(relative_min_eigenvalue(&m2(2.0, 2.0, 0.0, 2.0)), 0.5));
    // Eigenvalues 1 and 3 of [[2, 1], [1, 2]] scaled by max |M| = 4 after doubling.
    assert!(close(relative_min_eigenvalue(&m2(4.0, 2.0, 2.0, 4.0)), 0.5));
}

#[test]
fn relative_difference_measures_the_largest_entry_difference() {
    // One entry differs by 1, the largest entry is 5.
    assert_eq!(
        relative_difference(&m2(1.0, 2.0, 3.0, 4.0), &m2(1.0, 2.0, 3.0, 5.0)),
        0.2
    );
    assert_eq!(
        relative_difference(&m2(1.0, 2.0, 3.0, 5.0), &m2(1.0, 2.0, 3.0, 4.0)),
        0.2
    );
    assert_eq!(
        relative_difference(&m2(1.0, 2.0, 3.0, 4.0), &m2(1.0, 2.0, 3.0, 4.0)),
        0.0
    );
}

#[test]
fn christoffel_symmetry_error_looks_at_every_matrix() {
    let c1 = m2(0.0, 1.0, 1.0, 0.0);
    let c2 = m2(0.0, 3.0, 1.0, 0.0);
    // Only C_2 is asymmetric: |3 − 1| / max_k max |C_k| = 2 / 3.
    assert_eq!(
        christoffel_symmetry_error(&[c1.clone(), c2.clone()]),
        2.0 / 3.0
    );
    assert_eq!(christoffel_symmetry_error(&[c2, c1.clone()]), 2.0 / 3.0);
    assert_eq!(christoffel_symmetry_error(&[c1.clone(), c1]), 0.0);
}

#[test]
fn skew_error_measures_the_symmetric_part_of_mdot_minus_2s() {
    // max |Ṁ| = 2 and max |S| = 3 differ, so every term of the scale counts.
    let mdot = m2(2.0, 0.0, 0.0, 2.0);
    // N = Ṁ − 2S = [[0, −6], [−4, 0]], N + Nᵀ has max 10; scale 2 + 2 · 3 = 8.
    assert_eq!(skew_error(&mdot, &m2(1.0, 3.0, 2.0, 1.0)), 1.25);
    // N = [[0, −6], [6, 0]] is skew.
    assert_eq!(skew_error(&mdot, &m2(1.0, 3.0, -3.0, 1.0)), 0.0);
}

#[test]
fn quadratic_form_error_measures_qdt_n_qd() {
    let (mdot, s) = (m2(2.0, 0.0, 0.0, 2.0), m2(1.0, 3.0, 2.0, 1.0));
    // N = [[0, −6], [−4, 0]], N q̇ = [−12, −4] for q̇ = [1, 2]: |q̇ᵀ N q̇| = 20,
    // scale (2 + 2 · 3) · 3² = 72.
    assert_eq!(quadratic_form_error(&mdot, &s, &v2(1.0, 2.0)), 20.0 / 72.0);
    // q̇ = [1, 1]: |−10| / (8 · 4).
    assert_eq!(quadratic_form_error(&mdot, &s, &v2(1.0, 1.0)), 10.0 / 32.0);
    assert_eq!(
        quadratic_form_error(&mdot, &m2(1.0, 3.0, -3.0, 1.0), &v2(1.0, 2.0)),
        0.0
    );
}

#[test]
fn factorization_error_measures_c_minus_s_qd() {
    let (s, qd, m) = (m2(1.0, 0.0, 0.0, 1.0), v2(1.0, 2.0), m2(1.0, 0.0, 0.0, 1.0));
    // c − S q̇ = [1, 0]; scale max|S| ‖q̇‖₁ + max|c| + max|M| ‖q̇‖₁² = 3 + 2 + 9.
    assert_eq!(factorization_error(&v2(2.0, 2.0), &s, &qd, &m), 1.0 / 14.0);
    assert_eq!(factorization_error(&v2(1.0, 2.0), &s, &qd, &m), 0.0);
}

#[test]
fn energy_balance_error_sums_every_term() {
    let (m, mdot, g) = (m2(2.0, 0.0, 0.0, 1.0), m2(2.0, 0.0, 0.0, 0.0), v2(1.0, 0.0));
    let (qd, qdd) = (v2(1.0, 0.0), v2(1.0, 0.0));
    // q̇ᵀMq̈ = 2, ½ q̇ᵀṀq̇ = 1, q̇ᵀg = 1; power q̇ᵀu = 1: |2 + 1 + 1 − 1| / (2 + 1 + 1 + 1).
    assert_eq!(
        energy_balance_error(&m, &mdot, &g, &qd, &qdd, &v2(1.0, 0.0)),
        0.6
    );
    // Balanced: u = [4, 0].
    assert_eq!(
        energy_balance_error(&m, &mdot, &g, &qd, &qdd, &v2(4.0, 0.0)),
        0.0
    );
}
