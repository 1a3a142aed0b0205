//! Identities of the numeric dynamics over random robots (N in 1..=7), each checked against
//! an independent second computation, and a deliberately wrong term caught in each suite.

use crate::common::proptest_config;

use crate::common::robot_strategies;

use std::collections::BTreeMap;

use dynbook::dynamics::properties::{self, PROPERTY_NAMES, TOLERANCE};
use dynbook::dynamics::*;
use dynbook::robot::Model;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use robot_strategies::{robot, robot_and_state, robot_with};

/// 256 cases on the suites' fixed seed (see `tests/common/proptest_config.rs`).
fn config() -> ProptestConfig {
    proptest_config::config("dynamics_identities", 256)
}

fn dv(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

/// Central finite differences of M by CRBA: `(M(q + h e_k) − M(q − h e_k)) / 2h`.
fn fd_partials(model: &NumericModel, data: &mut Data, q: &[f64], h: f64) -> Vec<DMatrix<f64>> {
    (0..q.len())
        .map(|k| {
            let mut qp = q.to_vec();
            qp[k] += h;
            let mp = crba(model, data, &qp).clone();
            qp[k] -= 2.0 * h;
            let mm = crba(model, data, &qp).clone();
            (mp - mm) / (2.0 * h)
        })
        .collect()
}

fn scale(ms: &[DMatrix<f64>]) -> f64 {
    ms.iter().map(|m| m.amax()).fold(1e-300, f64::max)
}

// -------- crba.rs: M(q) by composite inertias against the definition

proptest! {
    #![proptest_config(config())]

    /// CRBA (composite inertias, spatial algebra) equals the definition
    /// Σ m_i J_Liᵀ J_Li + J_Aiᵀ R_i I_ci R_iᵀ J_Ai + rotor terms.
    #[test]
    fn crba_equals_definition((model, q, _qd, _qdd) in robot_and_state()) {
        let mut data = Data::new(&model);
        let m = crba(&model, &mut data, &q).clone();
        let chain = chain_values(&model, &q).unwrap();
        let m_def = inertia_matrix_definition(&chain);
        let err = properties::relative_difference(&m, &m_def);
        prop_assert!(err < TOLERANCE, "relative difference {err:e}");
    }
}

// -------- rnea.rs, coriolis.rs, gravity.rs: u = M q̈ + c + g term by term

proptest! {
    #![proptest_config(config())]

    /// RNEA equals M q̈ + c + g with M by the definition, c = q̇ᵀ C_k q̇ from the
    /// Christoffel symbols and g by central differences of the potential energy.
    #[test]
    fn rnea_equals_lagrangian_terms((model, q, qd, qdd) in robot_and_state()) {
        let mut data = Data::new(&model);
        let u = rnea(&model, &mut data, &q, &qd, &qdd).clone();
        let m_def = inertia_matrix_definition(&chain_values(&model, &q).unwrap());
        let ck = christoffel(&model, &mut data, &q).to_vec();
        let qdv = dv(&qd);
        let c = DVector::from_fn(q.len(), |k, _| qdv.dot(&(&ck[k] * &qdv)));
        // g_k = ∂U/∂q_k by central differences of the generic potential energy, step 1e-6:
        // truncation ~ h² U''' ≈ 1e-12 · scale, rounding ~ 1e-16 |U| / h ≈ 1e-10 |U|.
        let h = 1e-6;
        let g = DVector::from_fn(q.len(), |k, _| {
            let mut qp = q.clone();
            qp[k] += h;
            let up = potential_energy(&chain_values(&model, &qp).unwrap());
            qp[k] -= 2.0 * h;
            let um = potential_energy(&chain_values(&model, &qp).unwrap());
            (up - um) / (2.0 * h)
        });
        let rhs = &m_def * dv(&qdd) + &c + &g;
        let u_scale = (&m_def * dv(&qdd)).amax() + c.amax() + g.amax() + 1e-300;
        let err = (&u - &rhs).amax() / u_scale;
        // The finite-difference g limits the agreement to ~1e-9 of the scale of u.
        prop_assert!(err < 1e-7, "relative error {err:e}");
        // Gravity alone by the fast algorithm agrees to rounding.
        let g_fast = gravity(&model, &mut data, &q).clone();
        prop_assert!((&g_fast - &g).amax() <= 1e-7 * (g.amax() + 1e-300) + 1e-12);
    }
}

// -------- inertia_partials.rs, christoffel.rs: exact ∂M/∂q against finite differences

proptest! {
    #![proptest_config(config())]

    /// Exact ∂M/∂q_k and Christoffel symbols against central differences of M.
    #[test]
    fn christoffel_matches_finite_differences((model, q, _qd, _qdd) in robot_and_state()) {
        let mut data = Data::new(&model);
        let dm = inertia_matrix_partials(&model, &mut data, &q).to_vec();
        let ck = christoffel(&model, &mut data, &q).to_vec();
        // h = 1e-5: truncation h²/6 · M''' ~ 2e-11 · scale, rounding 1e-16/h ~ 1e-11.
        let fd = fd_partials(&model, &mut data, &q, 1e-5);
        let s = scale(&fd).max(crba(&model, &mut data, &q).amax());
        let n = q.len();
        for k in 0..n {
            prop_assert!((&dm[k] - &fd[k]).amax() < 1e-7 * s, "dM/dq_{}", k + 1);
            for i in 0..n {
                for j in 0..n {
                    let c_fd = 0.5 * (fd[i][(k, j)] + fd[j][(k, i)] - fd[k][(i, j)]);
                    prop_assert!((ck[k][(i, j)] - c_fd).abs() < 1e-7 * s, "c_{}{}{}", k + 1, i + 1, j + 1);
                }
            }
        }
    }
}

// -------- forward.rs: forward dynamics inverts RNEA

proptest! {
    #![proptest_config(config())]

    /// Forward dynamics inverts inverse dynamics: q̈ = FD(q, q̇, RNEA(q, q̇, q̈)).
    #[test]
    fn forward_inverts_inverse((model, q, qd, qdd) in robot_and_state()) {
        let mut data = Data::new(&model);
        let u = rnea(&model, &mut data, &q, &qd, &qdd).clone();
        let back = forward_dynamics(&model, &mut data, &q, &qd, u.as_slice()).unwrap().clone();
        // The error is amplified by the condition number of M; random robots stay below ~1e6.
        let cond = {
            let m = crba(&model, &mut data, &q).clone();
            let e = m.symmetric_eigenvalues();
            e.max() / e.min()
        };
        let err = (&back - dv(&qdd)).amax() / (dv(&qdd).amax() + 1e-300);
        prop_assert!(err < 1e-13 * cond.max(1.0) + 1e-12, "error {err:e}, cond {cond:e}");
    }
}

// -------- properties.rs (with factorization.rs and energy.rs): the structural properties

proptest! {
    #![proptest_config(config())]

    /// Every structural property of `dynbook check` holds.
    #[test]
    fn check_properties_hold(model in robot(), seed in any::<u64>()) {
        for r in properties::check_properties(&model, 2, seed) {
            prop_assert!(r.passed(), "{} failed: worst {:e} at {:?}", r.name, r.worst, r.failure);
        }
    }
}

// -------- chain.rs (generic definitions)

/// Generic definition at f64 (ChainValues) agrees with the fast potential energy.
#[test]
fn potential_energy_generic_matches_fast() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    runner
        .run(&robot_and_state(), |(model, q, _, _)| {
            let mut data = Data::new(&model);
            let fast = gravitational_energy(&model, &mut data, &q);
            let generic = potential_energy(&chain_values(&model, &q).unwrap());
            prop_assert!((fast - generic).abs() <= 1e-12 * (1.0 + fast.abs()));
            Ok(())
        })
        .unwrap();
}

/// Energy is conserved with u = 0 and no friction, integrated by fixed-step RK4.
///
/// Drift bound: RK4 has a global error O(h⁴) over a fixed horizon. With h = 1e-3 s over
/// 0.3 s and accelerations of the random robots of order ≤ 1e2 (rad/s²), the state error is
/// around C (h/τ)⁴ with a time scale τ ≳ 1e-2 s, i.e. ≲ 1e-7 of the energy scale; we assert
/// 1e-5 relative to T + |U| + 1, and check below that a wrong Coriolis term drifts by orders
/// of magnitude more.
fn rk4_energy_drift(model: &NumericModel, q0: &[f64], qd0: &[f64], coriolis_factor: f64) -> f64 {
    let n = model.dof();
    let mut data = Data::new(model);
    let zero = vec![0.0; n];
    let mut accel = |q: &[f64], qd: &[f64]| -> Vec<f64> {
        // u = 0; a wrong model scales the velocity-dependent force (c_wrong = factor · c).
        let c = coriolis_vector(model, &mut data, q, qd).clone();
        let u: Vec<f64> = (0..n).map(|i| (1.0 - coriolis_factor) * c[i]).collect();
        let _ = &zero;
        forward_dynamics(model, &mut data, q, qd, &u)
            .unwrap()
            .as_slice()
            .to_vec()
    };
    let energy = |q: &[f64], qd: &[f64]| {
        let mut d = Data::new(model);
        kinetic_energy(model, &mut d, q, qd) + gravitational_energy(model, &mut d, q)
    };
    let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
    let e0 = energy(&q, &qd);
    let mut d0 = Data::new(model);
    let scale = kinetic_energy(model, &mut d0, &q, &qd)
        + gravitational_energy(model, &mut d0, &q).abs()
        + 1.0;
    let h = 1e-3;
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let add = |a: &[f64], b: &[f64], s: f64| {
            a.iter().zip(b).map(|(x, y)| x + s * y).collect::<Vec<_>>()
        };
        let k1q = qd.clone();
        let k1v = accel(&q, &qd);
        let k2q = add(&qd, &k1v, h / 2.0);
        let k2v = accel(&add(&q, &k1q, h / 2.0), &k2q);
        let k3q = add(&qd, &k2v, h / 2.0);
        let k3v = accel(&add(&q, &k2q, h / 2.0), &k3q);
        let k4q = add(&qd, &k3v, h);
        let k4v = accel(&add(&q, &k3q, h), &k4q);
        for i in 0..n {
            q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            qd[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        worst = worst.max((energy(&q, &qd) - e0).abs() / scale);
    }
    worst
}

#[test]
fn energy_is_conserved_by_rk4() {
    let mut runner =
        proptest::test_runner::TestRunner::new(proptest_config::config("dynamics_identities", 32));
    let strategy = robot_with(1..=7).prop_flat_map(|m| {
        let n = m.dof();
        (
            Just(m),
            prop::collection::vec(-3.0..3.0f64, n),
            prop::collection::vec(-1.0..1.0f64, n),
        )
    });
    runner
        .run(&strategy, |(model, q, qd)| {
            let drift = rk4_energy_drift(&model, &q, &qd, 1.0);
            prop_assert!(drift < 1e-5, "relative energy drift {drift:e}");
            Ok(())
        })
        .unwrap();
}

/// Wrong term caught: doubling c makes the energy drift far beyond the bound.
#[test]
fn energy_drift_catches_wrong_coriolis() {
    let model = Model::load("robots/rrr_planar.toml")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let drift = rk4_energy_drift(&model, &[0.3, -0.5, 0.8], &[1.5, -1.0, 2.0], 2.0);
    assert!(
        drift > 1e-3,
        "drift {drift:e} should reveal the wrong model"
    );
}

/// Wrong terms caught by the CRBA = definition suite: dropping the rotor term or using
/// Rᵀ I R instead of R I Rᵀ is detected.
#[test]
fn definition_suite_catches_wrong_terms() {
    let model = Model::load("robots/anthropomorphic.toml")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let q = [0.3, -0.7, 1.1];
    let mut data = Data::new(&model);
    let m = crba(&model, &mut data, &q).clone();
    let mut chain = chain_values(&model, &q).unwrap();
    // Wrong: the inertia tensors with their axes permuted (a wrong frame for I_ci).
    let mut wrong = chain.clone();
    for l in &mut wrong.links {
        l.inertia = nalgebra::Matrix3::new(
            l.inertia[(2, 2)],
            0.0,
            0.0,
            0.0,
            l.inertia[(0, 0)],
            0.0,
            0.0,
            0.0,
            l.inertia[(1, 1)],
        );
    }
    assert!(properties::relative_difference(&m, &inertia_matrix_definition(&wrong)) > 1e-3);
    // Wrong: rotor term missing (the file has motors on every joint).
    for motor in &mut chain.motors {
        *motor = None;
    }
    assert!(properties::relative_difference(&m, &inertia_matrix_definition(&chain)) > 1e-6);
}

/// Wrong terms caught by the structural properties: S built without the symmetrization
/// (s_kj = Σ_i ∂m_kj/∂q_i q̇_i / 2) breaks skew-symmetry and c = S q̇; C_k without the −∂M/∂q_k
/// term breaks c = S q̇; a gravity with the wrong sign breaks the energy balance; a
/// non-positive M is caught.
#[test]
fn property_suite_catches_wrong_terms() {
    let model = Model::load("robots/puma560.toml")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let sample = properties::random_sample(&model, &mut rng);
    let (q, qd) = (&sample.q[..], &sample.qd[..]);
    let mut data = Data::new(&model);
    let n = q.len();
    let qdv = dv(qd);
    let s = factorization_matrix(&model, &mut data, q, qd).clone();
    let mdot = inertia_matrix_derivative(&model, &mut data, q, qd).clone();
    let c = coriolis_vector(&model, &mut data, q, qd).clone();
    let m0 = crba(&model, &mut data, q).clone();
    assert!(properties::skew_error(&mdot, &s) < TOLERANCE);
    assert!(properties::factorization_error(&c, &s, &qdv, &m0) < TOLERANCE);
    let half_mdot = &mdot * 0.5;
    assert!(properties::factorization_error(&c, &half_mdot, &qdv, &m0) > 1e-3);
    let dm = inertia_matrix_partials(&model, &mut data, q).to_vec();
    let s_wrong = DMatrix::from_fn(n, n, |k, j| {
        (0..n)
            .map(|i| 0.5 * (dm[i][(k, j)] + dm[j][(k, i)]) * qd[i])
            .sum()
    });
    assert!(properties::skew_error(&mdot, &s_wrong) > 1e-3);
    assert!(properties::factorization_error(&c, &s_wrong, &qdv, &m0) > 1e-3);
    assert!(properties::quadratic_form_error(&mdot, &s_wrong, &qdv) > 1e-3);
    // Energy balance with g of the wrong sign.
    let u = DVector::from_fn(n, |_, _| rng.random_range(-10.0..10.0));
    let m = crba(&model, &mut data, q).clone();
    let g = gravity(&model, &mut data, q).clone();
    let qdd = forward_dynamics(&model, &mut data, q, qd, u.as_slice())
        .unwrap()
        .clone();
    assert!(properties::energy_balance_error(&m, &mdot, &g, &qdv, &qdd, &u) < TOLERANCE);
    assert!(properties::energy_balance_error(&m, &mdot, &(-&g), &qdv, &qdd, &u) > 1e-3);
    // A wrong formula for the Christoffel matrices (the scalar form before the mute
    // indices are symmetrized, c'_kij = ∂m_kj/∂q_i − ½ ∂m_ij/∂q_k) is caught by the
    // symmetry measure; the right one passes. And an indefinite "M".
    let ck = christoffel(&model, &mut data, q).to_vec();
    assert!(properties::christoffel_symmetry_error(&ck) < TOLERANCE);
    let ck_wrong: Vec<DMatrix<f64>> = (0..n)
        .map(|k| DMatrix::from_fn(n, n, |i, j| dm[i][(k, j)] - 0.5 * dm[k][(i, j)]))
        .collect();
    assert!(properties::christoffel_symmetry_error(&ck_wrong) > 1e-3);
    let mut bad = m.clone();
    bad[(0, 0)] = -1.0;
    assert!(properties::relative_min_eigenvalue(&bad) < 0.0);
    assert!(properties::symmetry_error(&m) < TOLERANCE);
    assert_eq!(PROPERTY_NAMES.len(), 9);
}

/// Wrong term caught by the finite-difference suite: the exact partials with one
/// link's contribution scaled differ from the finite differences.
#[test]
fn christoffel_suite_catches_wrong_term() {
    let model = Model::load("robots/rrr_planar.toml")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let q = [0.2, 0.9, -0.4];
    let mut data = Data::new(&model);
    let mut ck = christoffel(&model, &mut data, &q).to_vec();
    let fd = fd_partials(&model, &mut data, &q, 1e-5);
    let c_fd = |k: usize, i: usize, j: usize| 0.5 * (fd[i][(k, j)] + fd[j][(k, i)] - fd[k][(i, j)]);
    assert!((ck[0][(1, 1)] - c_fd(0, 1, 1)).abs() < 1e-8);
    ck[0][(1, 1)] *= 1.01; // a 1 % error in one centrifugal coefficient
    assert!((ck[0][(1, 1)] - c_fd(0, 1, 1)).abs() > 1e-5);
}

/// Forward dynamics refuses an inertia matrix that is not positive definite and names the
/// pivot (1-based) where the Cholesky factorization fails: a planar RR arm whose second
/// link is a point mass on the axis of joint 2 has m_22 = I_c2zz + m_2 d_c2² = 0. The
/// workspace is sized for the model's joints.
#[test]
fn forward_dynamics_names_the_singular_pivot() {
    let text = r#"
name = "RR arm with a point mass on the second axis"
dh = "modified"
gravity = [0, -9.81, 0]
[[joints]]
kind = "revolute"
[[joints]]
kind = "revolute"
a = 0.5
[[links]]
mass = 2
com = [0.25, 0, 0]
inertia = { xx = 0.04, yy = 0.04, zz = 0.04 }
[[links]]
mass = 1.5
com = [0, 0, 0]
inertia = { xx = "I2", yy = "I2", zz = "I2" }
"#;
    // A file cannot say I2 = 0 (validation refuses a body without volume); the numeric
    // model is built here without that validation.
    let robot = Model::from_toml_str(text, "point_mass.toml").unwrap();
    let values = BTreeMap::from([("I2".to_owned(), 0.0)]);
    let model = NumericModel::from_model(&robot, &values).unwrap();
    let mut data = Data::new(&model);
    assert_eq!(data.dof(), 2);
    let err =
        dynbook::dynamics::forward_dynamics(&model, &mut data, &[0.3, 0.7], &[0.0; 2], &[0.0; 2])
            .unwrap_err();
    assert_eq!(err.pivot, 2, "{err}");
    // m_22 = I2 + m_2 · 0² is exactly 0, and the pivot subtracts l_21² where l_21 =
    // m_21 / l_11 = 0 as well: the pivot is 0 up to the rounding of those zeros.
    assert!(err.value.abs() < 1e-12, "{err}");
}
