//! The recursive O(N²) S(q, q̇) and Ṁ(q, q̇) (`recursive_factorization_matrix`,
//! `recursive_inertia_matrix_derivative`) over random robots (N in 1..=7): against the
//! Christoffel route entry by entry, against the per-body definition
//! `S = Σ_k J_kᵀ (B_k J_k + I_k J̇_k)` summed directly (no composites), against central
//! differences of M along q̇, and the notes' identities c = S q̇ and Ṁ − 2S skew-symmetric.
//! Deliberately wrong body factors are caught.

use crate::common::proptest_config;
use crate::common::robot_strategies::robot_and_state;

use std::collections::BTreeMap;

use dynbook::dynamics::properties::{self, TOLERANCE};
use dynbook::dynamics::spatial::{Force, Motion};
use dynbook::dynamics::*;
use dynbook::robot::Model;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// 256 cases on the suites' fixed seed (see `tests/common/proptest_config.rs`).
fn config() -> ProptestConfig {
    proptest_config::config("recursive_coriolis", 256)
}

/// The body factor `B_k(v) x` of a candidate `S = Σ_k J_kᵀ (B_k J_k + I_k J̇_k)`.
#[derive(Clone, Copy, PartialEq, Debug)]
enum BodyFactor {
    /// Echeandia & Wensing: `½ (v ×* I x − I (v × x) + x ×* I v)`, the Christoffel S.
    Christoffel,
    /// `v ×* I x`: also gives c = S q̇ and Ṁ − 2S skew-symmetric, but is not the
    /// Christoffel S (it is not symmetric in q̇ and the vector it multiplies).
    Featherstone,
    /// `½ (v ×* I x − I (v × x))` = `½ İ x`: the term `x ×* I v` forgotten.
    MissingMomentum,
}

/// S summed body by body from its definition (O(N³), no composites, no recursion):
/// `s_ij = Σ_{k ≥ max(i,j)} S_iᵀ (B_k(v_k) S_j + I_k Ṡ_j)` with `Ṡ_j = v_j × S_j`.
fn s_by_bodies(model: &NumericModel, q: &[f64], qd: &[f64], factor: BodyFactor) -> DMatrix<f64> {
    let n = q.len();
    let mut data = Data::new(model);
    crba(model, &mut data, q);
    let (s_axes, bodies) = (data.motion.clone(), data.body.clone());
    let mut v = vec![Motion::ZERO; n];
    let mut acc = Motion::ZERO;
    for k in 0..n {
        acc = acc.add(&s_axes[k].scale(qd[k]));
        v[k] = acc;
    }
    let sdot: Vec<Motion> = (0..n).map(|j| v[j].cross(&s_axes[j])).collect();
    DMatrix::from_fn(n, n, |i, j| {
        (i.max(j)..n)
            .map(|k| {
                let (ik, vk, x) = (&bodies[k], &v[k], &s_axes[j]);
                let vxi = vk.cross_force(&ik.apply(x));
                let b = match factor {
                    BodyFactor::Featherstone => vxi,
                    BodyFactor::MissingMomentum => half(vxi, neg(ik.apply(&vk.cross(x)))),
                    BodyFactor::Christoffel => half(
                        vxi.add(&neg(ik.apply(&vk.cross(x)))),
                        x.cross_force(&ik.apply(vk)),
                    ),
                };
                s_axes[i].dot(&b.add(&ik.apply(&sdot[j])))
            })
            .sum()
    })
}

fn neg(f: Force) -> Force {
    Force { n: -f.n, f: -f.f }
}

fn half(a: Force, b: Force) -> Force {
    let s = a.add(&b);
    Force {
        n: s.n * 0.5,
        f: s.f * 0.5,
    }
}

/// `max |A − B|` relative to the size of the terms both are summed from: `max |B|` and
/// `max |M| ‖q̇‖₁` (every entry of S and Ṁ is a sum of products of an inertia, two motion
/// subspaces and a velocity, each product at most of that size; an entry that is exactly
/// 0 by one route, e.g. S of a single joint, is rounding noise of that size by the other).
fn difference(a: &DMatrix<f64>, b: &DMatrix<f64>, m: &DMatrix<f64>, qd: &[f64]) -> f64 {
    let l1: f64 = qd.iter().map(|x| x.abs()).sum();
    (a - b).amax() / (b.amax().max(m.amax() * l1) + f64::MIN_POSITIVE)
}

/// `Ṁ` by central differences of M along the motion: `(M(q + h q̇) − M(q − h q̇)) / 2h`.
fn mdot_fd(model: &NumericModel, q: &[f64], qd: &[f64], h: f64) -> DMatrix<f64> {
    let mut data = Data::new(model);
    let qp: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + h * b).collect();
    let qm: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a - h * b).collect();
    let mp = crba(model, &mut data, &qp).clone();
    let mm = crba(model, &mut data, &qm).clone();
    (mp - mm) / (2.0 * h)
}

proptest! {
    #![proptest_config(config())]

    /// The recursive S equals the Christoffel S entry by entry, and the per-body sum; it
    /// satisfies c = S q̇ (c by Newton–Euler) and Ṁ − 2S skew-symmetric (Ṁ by the partials).
    #[test]
    fn recursive_s_is_the_christoffel_s((model, q, qd, _qdd) in robot_and_state()) {
        let n = q.len();
        let mut data = Data::new(&model);
        let s = recursive_factorization_matrix(&model, &mut data, &q, &qd).clone();
        let s_ch = factorization_matrix(&model, &mut data, &q, &qd).clone();
        let s_def = s_by_bodies(&model, &q, &qd, BodyFactor::Christoffel);
        let m = crba(&model, &mut data, &q).clone();
        // All three are exact up to rounding in sums of ≤ 7³ products of terms of the
        // scale of `difference`: relative TOLERANCE (1e-9) leaves many orders of margin.
        let e_ch = difference(&s, &s_ch, &m, &qd);
        prop_assert!(e_ch < TOLERANCE, "against Christoffel: {e_ch:e}");
        let e_def = difference(&s, &s_def, &m, &qd);
        prop_assert!(e_def < TOLERANCE, "against the body sum: {e_def:e}");
        let mdot = inertia_matrix_derivative(&model, &mut data, &q, &qd).clone();
        let c = coriolis_vector(&model, &mut data, &q, &qd).clone();
        let qdv = DVector::from_column_slice(&qd);
        // Ṁ − 2S skew-symmetric, on the same scale (`skew_error` divides by |Ṁ| + 2|S|,
        // which is 0 for a single joint).
        let skew = {
            let nm = &mdot - &s * 2.0;
            &nm + nm.transpose()
        };
        let e_skew = difference(&skew, &DMatrix::zeros(n, n), &m, &qd);
        prop_assert!(e_skew < TOLERANCE, "Ṁ − 2S not skew-symmetric: {e_skew:e}");
        prop_assert!(properties::factorization_error(&c, &s, &qdv, &m) < TOLERANCE);
    }

    /// The recursive Ṁ equals Ṁ from the exact partials, S + Sᵀ of the recursive S, and
    /// central differences of M along q̇.
    #[test]
    fn recursive_mdot_matches_partials_and_differences((model, q, qd, _qdd) in robot_and_state()) {
        let mut data = Data::new(&model);
        let mdot = recursive_inertia_matrix_derivative(&model, &mut data, &q, &qd).clone();
        let mdot_p = inertia_matrix_derivative(&model, &mut data, &q, &qd).clone();
        let s = recursive_factorization_matrix(&model, &mut data, &q, &qd).clone();
        let m = crba(&model, &mut data, &q).clone();
        let e_p = difference(&mdot, &mdot_p, &m, &qd);
        prop_assert!(e_p < TOLERANCE, "against the partials: {e_p:e}");
        let e_s = difference(&mdot, &(&s + s.transpose()), &m, &qd);
        prop_assert!(e_s < TOLERANCE, "against S + Sᵀ: {e_s:e}");
        // h = 1e-5 along q̇ (|q̇| ≤ 2): truncation h² |q̇|³ M''' / 6 ~ 1e-10 of the scale of
        // M per unit speed, rounding 1e-16 |M| / h ~ 1e-11 |M|; compare at 1e-7 of
        // max(|Ṁ|, |M| max |q̇|).
        let fd = mdot_fd(&model, &q, &qd, 1e-5);
        let speed = qd.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let scale = mdot.amax().max(m.amax() * speed) + f64::MIN_POSITIVE;
        let err = (&mdot - &fd).amax() / scale;
        prop_assert!(err < 1e-7, "against finite differences: {err:e}");
    }
}

/// The entrywise comparison is needed: the Featherstone body factor `v ×* I` passes both
/// identities of the notes but is not the Christoffel S; forgetting the momentum term
/// breaks c = S q̇; the Christoffel factor passes everything. On the PUMA 560.
#[test]
fn wrong_body_factors_are_caught() {
    let model = Model::load("robots/puma560.toml")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let q = [0.3, -0.7, 1.1, 0.4, -0.9, 0.6];
    let qd = [0.8, -0.5, 1.2, -0.7, 0.4, 1.5];
    let mut data = Data::new(&model);
    let s_rec = recursive_factorization_matrix(&model, &mut data, &q, &qd).clone();
    let s_ch = factorization_matrix(&model, &mut data, &q, &qd).clone();
    let mdot = inertia_matrix_derivative(&model, &mut data, &q, &qd).clone();
    let c = coriolis_vector(&model, &mut data, &q, &qd).clone();
    let m = crba(&model, &mut data, &q).clone();
    let qdv = DVector::from_column_slice(&qd);
    let verdict = |s: &DMatrix<f64>| {
        (
            difference(s, &s_ch, &m, &qd) < TOLERANCE,
            properties::skew_error(&mdot, s) < TOLERANCE,
            properties::factorization_error(&c, s, &qdv, &m) < TOLERANCE,
        )
    };
    assert_eq!(verdict(&s_rec), (true, true, true));
    let right = s_by_bodies(&model, &q, &qd, BodyFactor::Christoffel);
    assert_eq!(verdict(&right), (true, true, true));
    let featherstone = s_by_bodies(&model, &q, &qd, BodyFactor::Featherstone);
    assert_eq!(verdict(&featherstone), (false, true, true));
    let missing = s_by_bodies(&model, &q, &qd, BodyFactor::MissingMomentum);
    let (equal, _, factorizes) = verdict(&missing);
    assert!(!equal && !factorizes);
}
