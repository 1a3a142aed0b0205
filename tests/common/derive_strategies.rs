//! Proptest strategies for random robot files that the exact derivation accepts:
//! N in 1..=4, random joint kinds, twists and angle offsets that are multiples of π/2,
//! and every other parameter randomly a number, zero or a symbol (with a value in
//! `[values]`).
#![allow(dead_code)]

use std::collections::BTreeMap;

use dynbook::robot::{
    DhConvention, DhRow, Friction, InertiaSpec, Joint, JointFrame, JointKind, Link, Model, Motor,
    Param,
};
use proptest::prelude::*;

/// A parameter: 0, a two-decimal number in [-0.9, 0.9], or the symbol `name` whose value
/// (recorded in `values`) is such a number.
#[derive(Debug, Clone)]
pub enum Choice {
    Zero,
    Number(i32),
    Symbol(i32),
}

fn choice() -> impl Strategy<Value = Choice> {
    prop_oneof![
        Just(Choice::Zero),
        (-90..=90i32).prop_map(Choice::Number),
        (-90..=90i32).prop_map(Choice::Symbol),
    ]
}

fn positive() -> impl Strategy<Value = (bool, i32)> {
    (any::<bool>(), 10..=300i32)
}

fn param(c: &Choice, name: &str, values: &mut BTreeMap<String, Param>) -> Param {
    let num = |k: i32| Param::Number {
        value: k as f64 / 100.0,
        text: format!("{}", k as f64 / 100.0),
    };
    match c {
        Choice::Zero => Param::zero(),
        Choice::Number(k) => num(*k),
        Choice::Symbol(k) => {
            values.insert(name.to_owned(), num(*k));
            Param::symbol(name)
        }
    }
}

fn pos_param(p: (bool, i32), name: &str, values: &mut BTreeMap<String, Param>) -> Param {
    let v = Param::Number {
        value: p.1 as f64 / 100.0,
        text: format!("{}", p.1 as f64 / 100.0),
    };
    if p.0 {
        values.insert(name.to_owned(), v);
        Param::symbol(name)
    } else {
        v
    }
}

/// One joint and its link, as sampled.
#[derive(Debug, Clone)]
pub struct JointSample {
    prismatic: bool,
    alpha_quarter: i64,
    theta_quarter: i64,
    a: Choice,
    d: Choice,
    mass: (bool, i32),
    com: [Choice; 3],
    inertia: [(bool, i32); 3],
    motor: Option<((bool, i32), (bool, i32))>,
}

fn joint() -> impl Strategy<Value = JointSample> {
    (
        any::<bool>(),
        0..4i64,
        0..4i64,
        choice(),
        choice(),
        positive(),
        [choice(), choice(), choice()],
        [positive(), positive(), positive()],
        proptest::option::of((positive(), positive())),
    )
        .prop_map(
            |(prismatic, alpha_quarter, theta_quarter, a, d, mass, com, inertia, motor)| {
                JointSample {
                    prismatic,
                    alpha_quarter,
                    theta_quarter,
                    a,
                    d,
                    mass,
                    com,
                    inertia,
                    motor,
                }
            },
        )
}

fn quarter(k: i64) -> Param {
    if k == 0 {
        Param::zero()
    } else {
        Param::Pi { num: k, den: 2 }
    }
}

/// Builds the model of the samples.
pub fn build(samples: &[JointSample], modified: bool, gravity_axis: usize) -> Model {
    let mut values = BTreeMap::new();
    let mut joints = Vec::new();
    let mut links = Vec::new();
    for (k, s) in samples.iter().enumerate() {
        let i = k + 1;
        let kind = if s.prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        joints.push(Joint {
            name: format!("q{i}"),
            kind,
            frame: JointFrame::Dh(DhRow {
                a: param(&s.a, &format!("a{i}"), &mut values),
                alpha: quarter(s.alpha_quarter),
                d: param(&s.d, &format!("d{i}"), &mut values),
                theta: quarter(s.theta_quarter),
            }),
            motor: s.motor.map(|(im, nr)| Motor {
                i_m: pos_param(im, &format!("I_m{i}"), &mut values),
                n_r: pos_param(nr, &format!("n_r{i}"), &mut values),
            }),
            friction: Some(Friction {
                b_l: pos_param((true, 10), &format!("b_l{i}"), &mut values),
                b_m: Param::zero(),
            }),
        });
        let axes = ["x", "y", "z"];
        let com: Vec<Param> = s
            .com
            .iter()
            .zip(axes)
            .map(|(c, ax)| param(c, &format!("r_c{i}{ax}"), &mut values))
            .collect();
        let inertia: Vec<Param> = s
            .inertia
            .iter()
            .zip(["xx", "yy", "zz"])
            .map(|(p, ax)| pos_param(*p, &format!("I_c{i}{ax}"), &mut values))
            .collect();
        links.push(Link {
            name: format!("link{i}"),
            mass: pos_param(s.mass, &format!("m{i}"), &mut values),
            com: [com[0].clone(), com[1].clone(), com[2].clone()],
            inertia: InertiaSpec::Components([
                inertia[0].clone(),
                inertia[1].clone(),
                inertia[2].clone(),
                Param::zero(),
                Param::zero(),
                Param::zero(),
            ]),
        });
    }
    let mut gravity = [Param::zero(), Param::zero(), Param::zero()];
    values.insert("g0".to_owned(), Param::number(9.81));
    gravity[gravity_axis] = Param::Symbol {
        name: "g0".to_owned(),
        negated: true,
    };
    Model {
        name: "random".into(),
        source: "<random>".into(),
        convention: if modified {
            DhConvention::Modified
        } else {
            DhConvention::Standard
        },
        gravity,
        joints,
        links,
        tip: None,
        base_rotation: None,
        values,
    }
}

/// A random robot file for the exact derivation, N in `dofs`.
pub fn symbolic_robot(dofs: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Model> {
    (
        prop::collection::vec(joint(), dofs),
        any::<bool>(),
        0..3usize,
    )
        .prop_map(|(j, modified, g)| build(&j, modified, g))
}

/// A random robot file whose joints are mostly revolute with zero twist, so that it
/// has planar sub-chains (blocks of parallel axes), N in `dofs`.
pub fn symbolic_robot_with_blocks(
    dofs: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = Model> {
    (
        prop::collection::vec((joint(), prop::bool::weighted(0.75)), dofs),
        any::<bool>(),
        0..3usize,
    )
        .prop_map(|(j, modified, g)| {
            let samples: Vec<JointSample> = j
                .into_iter()
                .map(|(mut s, planar)| {
                    if planar {
                        s.prismatic = false;
                        s.alpha_quarter = 0;
                    }
                    s
                })
                .collect();
            build(&samples, modified, g)
        })
}
