//! Generated exercises are physical and not degenerate (issue 29): every body and every
//! link inertia of a generated sheet passes the validator of robot files and the
//! triangle inequality of its principal moments (checked here independently), and no
//! generated robot has two consecutive coaxial revolute joints or two parallel
//! consecutive prismatic joints (found here from the DH table by a forward kinematics of
//! the test's own).

use std::collections::BTreeMap;

use crate::common::proptest_config;
use dynbook::exercise::{Kind, Subject, generate};
use dynbook::rigid_body::validate_inertia;
use dynbook::robot::{DhConvention, JointFrame, JointKind, Model};
use nalgebra::{Matrix3, Matrix4, Vector3};
use proptest::prelude::*;

/// The principal moments (sorted) satisfy I_3 ≤ I_1 + I_2, within 1e-12 of the trace
/// (the moments are sums of a few products of hundredths: rounding is ~1e-16 of them).
fn triangle_holds(i: &Matrix3<f64>) -> bool {
    let mut ev: Vec<f64> = i.symmetric_eigenvalues().iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    let trace = ev.iter().sum::<f64>();
    ev[0] > 0.0 && ev[2] <= ev[0] + ev[1] + 1e-12 * trace
}

/// The diagonal link inertias of a robot from its `[values]`.
fn link_inertias(model: &Model) -> Vec<Matrix3<f64>> {
    let values = model.symbol_values(&BTreeMap::new()).unwrap();
    model
        .links
        .iter()
        .map(|l| match &l.inertia {
            dynbook::robot::InertiaSpec::Components(c) => {
                let v: Vec<f64> = c.iter().map(|p| p.resolve(&values).unwrap()).collect();
                Matrix3::new(v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2])
            }
            other => panic!("an exercise robot gives components, not {other:?}"),
        })
        .collect()
}

/// Standard DH: `Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`, written out.
fn dh(a: f64, alpha: f64, d: f64, theta: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// The first pair of consecutive joints (1-based) on one line (two revolute joints about
/// the same axis) or translating along parallel directions (two prismatic joints), at the
/// configuration `q`. Joint i moves about or along z_(i−1) of frame i − 1.
fn coaxial_pair(model: &Model, q: &[f64]) -> Option<(usize, usize)> {
    assert_eq!(model.convention, DhConvention::Standard);
    let values = model.symbol_values(&BTreeMap::new()).unwrap();
    let mut t: Matrix4<f64> = Matrix4::identity();
    let mut axes = vec![(Vector3::zeros(), Vector3::z())];
    for (j, qj) in model.joints.iter().zip(q) {
        let JointFrame::Dh(row) = &j.frame else {
            panic!("exercise robots are DH tables")
        };
        let r = |p: &dynbook::robot::Param| p.resolve(&values).unwrap();
        let (mut d, mut theta) = (r(&row.d), r(&row.theta));
        match j.kind {
            JointKind::Revolute => theta += qj,
            JointKind::Prismatic => d += qj,
        }
        t *= dh(r(&row.a), r(&row.alpha), d, theta);
        axes.push((
            Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]),
            Vector3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]),
        ));
    }
    let n = model.joints.len();
    (0..n - 1).find_map(|i| {
        let ((o1, z1), (o2, z2)) = (axes[i], axes[i + 1]);
        // Lengths are multiples of 0.05 m and angles multiples of π/2: distinct axes are
        // 0.05 apart or more, coinciding ones agree to rounding (1e-15).
        let parallel = z1.cross(&z2).norm() < 1e-9;
        let on_line = (o2 - o1).cross(&z1).norm() < 1e-9;
        let (k1, k2) = (model.joints[i].kind, model.joints[i + 1].kind);
        let same = match (k1, k2) {
            (JointKind::Revolute, JointKind::Revolute) => parallel && on_line,
            (JointKind::Prismatic, JointKind::Prismatic) => parallel,
            _ => false,
        };
        same.then_some((i + 1, i + 2))
    })
}

/// What the test checks of one sheet.
fn check_sheet(seed: u64, count: usize, kinds: &[Kind]) -> Result<usize, TestCaseError> {
    let sheet = generate(seed, count, kinds).unwrap();
    let mut robots = 0;
    for e in &sheet.exercises {
        match &e.subject {
            Subject::Body(b) => {
                let i = b.inertia_matrix();
                prop_assert!(validate_inertia(&i).is_ok(), "seed {seed} {}: {i}", e.id);
                prop_assert!(triangle_holds(&i), "seed {seed} {}: {i}", e.id);
            }
            subject => {
                let model = subject.robot().unwrap();
                robots += 1;
                prop_assert!(
                    model.numeric(&BTreeMap::new()).is_ok(),
                    "seed {seed} {}: the robot-file validator refuses the robot",
                    e.id
                );
                for (k, i) in link_inertias(model).iter().enumerate() {
                    prop_assert!(
                        triangle_holds(i),
                        "seed {seed} {} link {}: {i}",
                        e.id,
                        k + 1
                    );
                }
                let n = model.joints.len();
                let q: Vec<f64> = (0..n).map(|k| 0.3 + 0.9 * k as f64).collect();
                prop_assert_eq!(coaxial_pair(model, &q), None, "seed {} {}", seed, &e.id);
            }
        }
    }
    Ok(robots)
}

proptest! {
    #![proptest_config(proptest_config::config("exercise-physics", 24))]

    /// Over many seeds, every generated body and link is physical and no robot has
    /// coaxial consecutive joints (4 robots and 2 bodies per sheet).
    #[test]
    fn generated_bodies_are_physical_and_robots_not_degenerate(seed in any::<u64>()) {
        let kinds = [Kind::InertiaMatrix, Kind::PrimitiveInertia, Kind::Gravity, Kind::Steiner];
        let robots = check_sheet(seed, 6, &kinds)?;
        prop_assert!(robots >= 3);
    }
}

/// The sheet of the issue (`exercise --seed 2024`, every default kind), and the checks of
/// this file catch what it used to have: diag(0.2, 0.5, 0.25) breaks the triangle
/// inequality, and a robot whose first joint has a = 0, α = 0 before a second revolute
/// joint is coaxial (also for the generator's own test, `dependent_joint`).
#[test]
fn the_default_sheet_is_physical_and_the_checks_can_fail() {
    check_sheet(2024, 9, &[]).unwrap();
    let bad = Matrix3::from_diagonal(&Vector3::new(0.2, 0.5, 0.25));
    assert!(!triangle_holds(&bad));
    assert!(validate_inertia(&bad).is_err());
    let sheet = generate(2024, 9, &[]).unwrap();
    let mut model = sheet.exercises[3].subject.robot().unwrap().clone();
    let JointFrame::Dh(row) = &mut model.joints[0].frame else {
        panic!()
    };
    row.a = dynbook::robot::Param::zero();
    row.alpha = dynbook::robot::Param::zero();
    model.joints[1].kind = JointKind::Revolute;
    assert_eq!(coaxial_pair(&model, &[0.3, 1.2, 2.1]), Some((1, 2)));
    let numeric = model.numeric(&BTreeMap::new()).unwrap();
    assert!(dynbook::exercise::kinds::robot::dependent_joint(&numeric).is_some());
}
