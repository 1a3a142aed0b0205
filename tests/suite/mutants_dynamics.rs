//! Focused tests written to kill the survivors of mutation testing (`scripts/mutants`) in
//! `src/dynamics/` that the identity suite (`tests/suite/dynamics_identities.rs`) does not reach:
//! the non-conservative forces, checked against independent computations.

use crate::common::proptest_config;
use crate::common::robot_strategies;

use dynbook::dynamics::{
    Data, NumericModel, NumericTip, chain_values, forward_kinematics, friction_force, tip_force,
};
use nalgebra::{DVector, Vector3};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use robot_strategies::robot_and_state;

fn config() -> ProptestConfig {
    proptest_config::config("mutants_dynamics", 64)
}

/// The tip point in the base frame by the generic (definition) forward kinematics, an
/// implementation independent of the spatial-algebra kernel behind `tip_force`.
fn tip_position(model: &NumericModel, q: &[f64]) -> Vector3<f64> {
    let tip = model.tip.as_ref().expect("a tip");
    let chain = chain_values(model, q).expect("random robots are DH");
    let kin = forward_kinematics(&chain);
    let n = model.dof();
    kin.origins[n] + kin.rotations[n] * tip.point
}

/// `J_tip(q)ᵀ F` by central differences of the tip position: column i of `J_tip` is
/// `∂p_tip/∂q_i` (Siciliano et al. §3.1), so entry i is `F · ∂p_tip/∂q_i`.
fn tip_force_by_differences(model: &NumericModel, q: &[f64], h: f64) -> Vec<f64> {
    let force = model.tip.as_ref().expect("a tip").force;
    (0..model.dof())
        .map(|i| {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[i] += h;
            qm[i] -= h;
            let dp = (tip_position(model, &qp) - tip_position(model, &qm)) / (2.0 * h);
            force.dot(&dp)
        })
        .collect()
}

/// The sampled robots give every joint `b_l = 0.1` and, with a motor, `b_m = 0.001`
/// (see `robot_strategies::build_model`), so the viscous coefficient of joint i is
/// `b_l + b_m n_r²` read back from the strategy's own constants, not from the code under test.
fn damping_from_the_strategy(model: &NumericModel, i: usize) -> f64 {
    match model.joints[i].motor {
        Some((_, n_r)) => 0.1 + 0.001 * n_r * n_r,
        None => 0.1,
    }
}

proptest! {
    #![proptest_config(config())]

    /// Viscous friction `−(b_l + b_m n_r²) q̇_i` per joint.
    #[test]
    fn friction_is_minus_damping_times_velocity((model, _q, qd, _qdd) in robot_and_state()) {
        let n = model.dof();
        let mut out = DVector::from_element(n, f64::NAN);
        friction_force(&model, &qd, &mut out);
        for i in 0..n {
            let expected = -damping_from_the_strategy(&model, i) * qd[i];
            // One product and one sum of O(1) numbers: a few ulps of the magnitude.
            prop_assert!((out[i] - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
                "joint {}: {} vs {}", i + 1, out[i], expected);
        }
    }

    /// `J_tipᵀ F` agrees with central differences of the tip position.
    #[test]
    fn tip_force_is_jacobian_transpose_times_force(
        (mut model, q, _qd, _qdd) in robot_and_state(),
        point in [-0.5..0.5f64, -0.5..0.5f64, -0.5..0.5f64],
        force in [-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64],
    ) {
        model.tip = Some(NumericTip { point: Vector3::from(point), force: Vector3::from(force) });
        let r = check_tip_force(&model, &q, |m, q| {
            tip_force(m, &mut Data::new(m), q).iter().copied().collect()
        });
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }
}

/// Compares an implementation of the tip's generalized force with central differences.
fn check_tip_force(
    model: &NumericModel,
    q: &[f64],
    implementation: impl Fn(&NumericModel, &[f64]) -> Vec<f64>,
) -> Result<(), String> {
    let fast = implementation(model, q);
    let slow = tip_force_by_differences(model, q, 1e-5);
    // The central difference errs by O(h² |p'''|) ≈ 1e-10 · reach³ plus rounding
    // O(ε |p| / h) ≈ 1e-11 · reach, reach ≤ 1 + 7 · 2.5 m; scaled by |F| ≤ 17.4 N. A
    // relative 1e-5 of |F|·reach is far above both and far below any wrong term.
    let reach = 1.0 + model.dof() as f64 * 2.5;
    let scale = model.tip.as_ref().map_or(0.0, |t| t.force.norm()) * reach;
    for i in 0..model.dof() {
        if (fast[i] - slow[i]).abs() > 1e-5 * (1.0 + scale) {
            return Err(format!("joint {}: {} vs {}", i + 1, fast[i], slow[i]));
        }
    }
    Ok(())
}

/// Without a tip force the generalized force is zero, even in a workspace that held one.
#[test]
fn no_tip_force_is_zero_even_after_a_tip() {
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let (mut model, q, _, _) = robot_and_state()
        .new_tree(&mut runner)
        .expect("a sample")
        .current();
    model.tip = Some(NumericTip {
        point: Vector3::new(0.1, 0.2, 0.3),
        force: Vector3::new(1.0, -2.0, 3.0),
    });
    let mut data = Data::new(&model);
    let with_tip = tip_force(&model, &mut data, &q).clone();
    assert!(
        with_tip.iter().any(|v| *v != 0.0),
        "a tip force acts on some joint"
    );
    model.tip = None;
    let without = tip_force(&model, &mut data, &q);
    assert!(without.iter().all(|v| *v == 0.0), "{without:?}");
}

/// The check above catches a wrong Jacobian: the tip force applied at the origin of the
/// last frame instead of the tip point (the lever arm `p` of `s.v + s.w × p` forgotten).
#[test]
fn a_wrong_tip_jacobian_is_caught() {
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let mut caught = 0;
    for _ in 0..8 {
        let (mut model, q, _, _) = robot_and_state()
            .new_tree(&mut runner)
            .expect("a sample")
            .current();
        model.tip = Some(NumericTip {
            point: Vector3::new(0.3, -0.2, 0.1),
            force: Vector3::new(2.0, 1.0, -3.0),
        });
        let wrong = |m: &NumericModel, q: &[f64]| -> Vec<f64> {
            let mut at_origin = m.clone();
            if let Some(t) = at_origin.tip.as_mut() {
                t.point = Vector3::zeros();
            }
            let mut data = Data::new(&at_origin);
            tip_force(&at_origin, &mut data, q)
                .iter()
                .copied()
                .collect()
        };
        if check_tip_force(&model, &q, wrong).is_err() {
            caught += 1;
        }
    }
    // Only a robot whose joints are all prismatic (no rotation, so no lever arm) escapes;
    // that is about one sample in seven.
    assert!(
        caught >= 4,
        "the wrong tip Jacobian was caught only {caught} times of 8"
    );
}

/// A slice of the wrong length is a caller bug that the kernels refuse loudly (the length
/// check of `dynamics::check_len`), rather than reading only a prefix of it.
#[test]
#[should_panic(expected = "qdd must have 2 entries (got 3)")]
fn a_too_long_acceleration_is_refused() {
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let model = robot_strategies::robot_with(2..=2)
        .new_tree(&mut runner)
        .expect("a sample")
        .current();
    let mut data = Data::new(&model);
    dynbook::dynamics::rnea(
        &model,
        &mut data,
        &[0.1, 0.2],
        &[0.0, 0.0],
        &[1.0, 2.0, 3.0],
    );
}
