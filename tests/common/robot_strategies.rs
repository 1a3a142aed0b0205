//! Proptest strategies for random, physically valid serial robots.
//!
//! N in 1..=7, random joint kinds, standard or modified DH with random geometry, masses in
//! [0.1, 10], CoMs within 0.5 of the frame origin, and inertias `R D Rᵀ` where D holds the
//! principal moments of a random homogeneous box (so they are positive and satisfy the
//! triangle inequalities strictly) and R is a random rotation. Motors are optional.
#![allow(dead_code)]

use std::collections::BTreeMap;

use dynbook::dynamics::NumericModel;
use dynbook::robot::{
    DhConvention, DhRow, Friction, InertiaSpec, Joint, JointFrame, JointKind, Link, Model, Motor,
    Param,
};
use nalgebra::{Matrix3, Rotation3};
use proptest::prelude::*;

type JointTuple = (
    bool,
    [f64; 4],
    f64,
    [f64; 3],
    [f64; 3],
    [f64; 3],
    Option<(f64, f64)>,
);

fn joint_strategy() -> impl Strategy<Value = JointTuple> {
    (
        any::<bool>(),
        [-0.8..0.8f64, -3.2..3.2f64, -0.8..0.8f64, -3.2..3.2f64],
        0.1..10.0f64,
        [-0.5..0.5f64, -0.5..0.5f64, -0.5..0.5f64],
        [0.05..1.0f64, 0.05..1.0f64, 0.05..1.0f64],
        [-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64],
        proptest::option::of((0.0001..0.01f64, 1.0..100.0f64)),
    )
}

/// The principal inertia of a box with sides `s`, rotated by the Euler angles `e`.
pub fn random_inertia(mass: f64, s: [f64; 3], e: [f64; 3]) -> Matrix3<f64> {
    let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(
        mass * (s[1] * s[1] + s[2] * s[2]) / 12.0,
        mass * (s[0] * s[0] + s[2] * s[2]) / 12.0,
        mass * (s[0] * s[0] + s[1] * s[1]) / 12.0,
    ));
    let r = Rotation3::from_euler_angles(e[0], e[1], e[2]).into_inner();
    r * d * r.transpose()
}

/// Builds a `Model` (all parameters numbers) from sampled values.
pub fn build_model(joints: &[JointTuple], modified: bool, gravity: [f64; 3]) -> Model {
    let num = Param::number;
    let mut js = Vec::new();
    let mut ls = Vec::new();
    for (i, (prismatic, dh, mass, com, sides, euler, motor)) in joints.iter().enumerate() {
        let kind = if *prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        js.push(Joint {
            name: format!("q{}", i + 1),
            kind,
            frame: JointFrame::Dh(DhRow {
                a: num(dh[0]),
                alpha: num(dh[1]),
                d: num(dh[2]),
                theta: num(dh[3]),
            }),
            motor: motor.map(|(i_m, n_r)| Motor {
                i_m: num(i_m),
                n_r: num(n_r),
            }),
            friction: Some(Friction {
                b_l: num(0.1),
                b_m: num(if motor.is_some() { 0.001 } else { 0.0 }),
            }),
        });
        let inertia = random_inertia(*mass, *sides, *euler);
        ls.push(Link {
            name: format!("link{}", i + 1),
            mass: num(*mass),
            com: com.map(num),
            inertia: InertiaSpec::Components([
                num(inertia[(0, 0)]),
                num(inertia[(1, 1)]),
                num(inertia[(2, 2)]),
                num(inertia[(0, 1)]),
                num(inertia[(0, 2)]),
                num(inertia[(1, 2)]),
            ]),
        });
    }
    Model {
        name: "random".into(),
        source: "<random>".into(),
        convention: if modified {
            DhConvention::Modified
        } else {
            DhConvention::Standard
        },
        gravity: gravity.map(num),
        joints: js,
        links: ls,
        tip: None,
        base_rotation: None,
        values: BTreeMap::new(),
    }
}

/// A random valid robot with N in `dofs`.
pub fn robot_with(dofs: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = NumericModel> {
    (
        prop::collection::vec(joint_strategy(), dofs),
        any::<bool>(),
        [-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64],
    )
        .prop_map(|(joints, modified, g)| {
            build_model(&joints, modified, g)
                .numeric(&BTreeMap::new())
                .expect("random robots are valid")
        })
}

/// A random valid robot with N in 1..=7.
pub fn robot() -> impl Strategy<Value = NumericModel> {
    robot_with(1..=7)
}

/// A robot together with a configuration (q, q̇, q̈) of matching length.
pub fn robot_and_state() -> impl Strategy<Value = (NumericModel, Vec<f64>, Vec<f64>, Vec<f64>)> {
    robot().prop_flat_map(|m| {
        let n = m.dof();
        (
            Just(m),
            prop::collection::vec(-3.2..3.2f64, n),
            prop::collection::vec(-2.0..2.0f64, n),
            prop::collection::vec(-5.0..5.0f64, n),
        )
    })
}

/// A random valid robot file model (every parameter a number) with N in `dofs`, with a
/// configuration q of matching length (angles in ±π, slider lengths in ±0.8).
pub fn model_and_configuration(
    dofs: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = (Model, Vec<f64>)> {
    (
        prop::collection::vec(joint_strategy(), dofs),
        any::<bool>(),
        [-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64],
    )
        .prop_flat_map(|(joints, modified, g)| {
            let n = joints.len();
            (
                Just(build_model(&joints, modified, g)),
                prop::collection::vec(-0.8..0.8f64, n),
            )
        })
}
