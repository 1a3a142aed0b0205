//! proptest strategies for random symbolic expressions and evaluation points.
#![allow(dead_code)]

use dynbook::symbolic::{Expr, Point};
use proptest::prelude::*;

pub const PARAMS: &[&str] = &["m1", "m2", "d_c2", "I_c2zz", "l1", "g0"];
pub const JOINTS: u32 = 3;

/// Leaves: small and large rationals (the latter exercise the big-number path),
/// parameters and joint atoms; `qdd` only when `with_qdd`.
pub fn leaf(with_qdd: bool) -> BoxedStrategy<Expr> {
    let base = prop_oneof![
        (-3i64..=3, 1i64..=3).prop_map(|(p, q)| Expr::ratio(p, q)),
        (0i64..3, 1i64..=2).prop_map(|(k, q)| Expr::ratio(i64::MAX - k, q)),
        prop::sample::select(PARAMS).prop_map(Expr::param),
        (1..=JOINTS).prop_map(Expr::q),
        (1..=JOINTS).prop_map(Expr::cos_q),
        (1..=JOINTS).prop_map(Expr::sin_q),
        (1..=JOINTS).prop_map(Expr::qd),
    ];
    if with_qdd {
        prop_oneof![6 => base, 1 => (1..=JOINTS).prop_map(Expr::qdd)].boxed()
    } else {
        base.boxed()
    }
}

/// Random polynomials built by ring operations (so already in normal form).
pub fn expr_with(with_qdd: bool) -> BoxedStrategy<Expr> {
    leaf(with_qdd)
        .prop_recursive(3, 24, 2, |inner| {
            prop_oneof![
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a + b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a - b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a * b),
                inner.clone().prop_map(|a| -a),
                (inner, 0u32..=2).prop_map(|(a, k)| a.pow(k)),
            ]
        })
        .boxed()
}

pub fn expr() -> BoxedStrategy<Expr> {
    expr_with(true)
}

/// A point with |q| <= 2, |q̇|, |q̈| <= 1 and parameters in [0.5, 2].
pub fn point() -> impl Strategy<Value = Point> {
    let n = JOINTS as usize;
    (
        prop::collection::vec(-2.0f64..2.0, n),
        prop::collection::vec(-1.0f64..1.0, n),
        prop::collection::vec(-1.0f64..1.0, n),
        prop::collection::vec(0.5f64..2.0, PARAMS.len()),
    )
        .prop_map(|(q, qd, qdd, p)| {
            let mut pt = Point::new(&q, &qd, &qdd);
            for (name, v) in PARAMS.iter().zip(p) {
                pt = pt.with_param(name, v);
            }
            pt
        })
}
