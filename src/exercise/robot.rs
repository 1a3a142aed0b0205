//! Random 2–3 DoF robots for the exercises, and their description on the sheet.

use std::collections::BTreeMap;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::Block;
use crate::robot::{
    DhConvention, DhRow, InertiaSpec, Joint, JointFrame, JointKind, Link, Model, Param,
};
use crate::symbolic::Expr;

/// `k/100` as a decimal parameter with exact text (e.g. `0.35`).
pub fn hundredths(k: i64) -> Param {
    Param::Number {
        value: k as f64 / 100.0,
        text: decimal_text(k),
    }
}

/// The decimal text of `k/100`, shortest form (`35` → `0.35`, `150` → `1.5`, `-5` → `-0.05`).
pub fn decimal_text(k: i64) -> String {
    let sign = if k < 0 { "-" } else { "" };
    let a = k.unsigned_abs();
    let (int, frac) = (a / 100, a % 100);
    match frac {
        0 => format!("{sign}{int}"),
        f if f % 10 == 0 => format!("{sign}{int}.{}", f / 10),
        f => format!("{sign}{int}.{f:02}"),
    }
}

/// The exact value of `k/100`.
pub fn hundredths_expr(k: i64) -> Expr {
    Expr::ratio(k, 100)
}

/// A random serial robot with `n` joints: random revolute/prismatic sequence (the first
/// joint revolute), planar (all twists 0) or spatial (some twists ±π/2), symbolic link
/// lengths, masses, CoM distances and inertias (with nice values in `[values]`), and
/// gravity `-g0` along a random base axis.
pub fn random_robot(rng: &mut ChaCha8Rng, n: usize, spatial: bool, name: &str) -> Model {
    let mut values = BTreeMap::new();
    let mut joints = Vec::new();
    let mut links = Vec::new();
    let nice = |rng: &mut ChaCha8Rng, lo: i64, hi: i64| hundredths(5 * rng.random_range(lo..=hi));
    for i in 1..=n {
        let prismatic = i > 1 && rng.random_range(0..3) == 0;
        let kind = if prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        let alpha = if spatial && rng.random_bool(0.6) {
            Param::Pi {
                num: if rng.random_bool(0.5) { 1 } else { -1 },
                den: 2,
            }
        } else {
            Param::zero()
        };
        let a = if !prismatic && rng.random_bool(0.75) {
            let name = format!("a{i}");
            values.insert(name.clone(), nice(rng, 4, 20));
            Param::symbol(&name)
        } else {
            Param::zero()
        };
        joints.push(Joint {
            name: format!("q{i}"),
            kind,
            frame: JointFrame::Dh(DhRow {
                a,
                alpha,
                d: Param::zero(),
                theta: Param::zero(),
            }),
            motor: None,
            friction: None,
        });
        let m = format!("m{i}");
        values.insert(m.clone(), nice(rng, 2, 40));
        let dc = format!("d_c{i}");
        values.insert(dc.clone(), nice(rng, 2, 10));
        let com = [
            Param::Symbol {
                name: dc,
                negated: true,
            },
            Param::zero(),
            Param::zero(),
        ];
        let mut inertia = [
            Param::zero(),
            Param::zero(),
            Param::zero(),
            Param::zero(),
            Param::zero(),
            Param::zero(),
        ];
        for (k, ax) in ["xx", "yy", "zz"].iter().enumerate() {
            let name = format!("I_c{i}{ax}");
            values.insert(name.clone(), nice(rng, 1, 10));
            inertia[k] = Param::symbol(&name);
        }
        links.push(Link {
            name: format!("link{i}"),
            mass: Param::symbol(&m),
            com,
            inertia: InertiaSpec::Components(inertia),
        });
    }
    values.insert("g0".to_owned(), Param::number(9.81));
    let axis = if spatial {
        rng.random_range(0..3)
    } else {
        rng.random_range(0..2)
    };
    let mut gravity = [Param::zero(), Param::zero(), Param::zero()];
    gravity[axis] = Param::Symbol {
        name: "g0".to_owned(),
        negated: true,
    };
    Model {
        name: name.to_owned(),
        source: format!("<exercise {name}>"),
        convention: DhConvention::Standard,
        gravity,
        joints,
        links,
        tip: None,
        base_rotation: None,
        values,
    }
}

/// LaTeX of a parameter.
pub fn param_tex(p: &Param) -> String {
    match p {
        Param::Number { text, .. } => text.clone(),
        Param::Symbol { name, negated } => {
            format!(
                "{}{}",
                if *negated { "-" } else { "" },
                Expr::param(name).to_latex()
            )
        }
        Param::Pi { num, den } => {
            let sign = if *num < 0 { "-" } else { "" };
            let k = num.unsigned_abs();
            let k = if k == 1 { String::new() } else { k.to_string() };
            if *den == 1 {
                format!("{sign}{k}\\pi")
            } else {
                format!("{sign}\\frac{{{k}\\pi}}{{{den}}}")
            }
        }
    }
}

/// The description of a robot: DH table (standard convention), links, gravity.
pub fn describe(model: &Model, numeric: bool) -> Vec<Block> {
    let mut rows = Vec::new();
    for (k, j) in model.joints.iter().enumerate() {
        let i = k + 1;
        let JointFrame::Dh(dh) = &j.frame else {
            continue;
        };
        let (d, theta) = match j.kind {
            JointKind::Revolute => (param_tex(&dh.d), format!("q_{i}")),
            JointKind::Prismatic => (format!("q_{i}"), param_tex(&dh.theta)),
        };
        let value = |p: &Param| {
            if numeric && let Some(name) = p.symbol_name() {
                let v = model.values.get(name).map(|v| v.to_string());
                let sign = if matches!(p, Param::Symbol { negated: true, .. }) {
                    "-"
                } else {
                    ""
                };
                return format!("{sign}{}", v.unwrap_or_default());
            }
            param_tex(p)
        };
        let link = &model.links[k];
        let InertiaSpec::Components(ic) = &link.inertia else {
            continue;
        };
        rows.push(vec![
            format!("${i}$"),
            match j.kind {
                JointKind::Revolute => "R".to_owned(),
                JointKind::Prismatic => "P".to_owned(),
            },
            format!("${}$", value(&dh.a)),
            format!("${}$", param_tex(&dh.alpha)),
            format!("${d}$"),
            format!("${theta}$"),
            format!("${}$", value(&link.mass)),
            format!("$({}, 0, 0)$", value(&link.com[0])),
            format!(
                "$\\mathrm{{diag}}({}, {}, {})$",
                value(&ic[0]),
                value(&ic[1]),
                value(&ic[2])
            ),
        ]);
    }
    let axes = ["x", "y", "z"];
    let g: Vec<String> = model
        .gravity
        .iter()
        .map(|p| {
            if numeric && p.symbol_name().is_some() {
                "-9.81".to_owned()
            } else {
                param_tex(p)
            }
        })
        .collect();
    let axis = model
        .gravity
        .iter()
        .position(|p| p.symbol_name().is_some())
        .unwrap_or(2);
    vec![
        Block::Text(format!(
            "A {}-joint serial robot, standard Denavit–Hartenberg convention (joint $i$ moves about or along $z_{{i-1}}$). The CoM $r_{{ci}}$ and the inertia $I_{{ci}}$ about the CoM are given in frame $i$.",
            model.joints.len()
        )),
        Block::Table(
            [
                "$i$",
                "joint",
                "$a_i$",
                "$\\alpha_i$",
                "$d_i$",
                "$\\theta_i$",
                "$m_i$",
                "$r_{ci}$",
                "$I_{ci}$",
            ]
            .map(str::to_owned)
            .to_vec(),
            rows,
        ),
        Block::Text(format!(
            "Gravity acceleration in the base frame: $({}, {}, {})$ (along $-{}_0$){}.",
            g[0],
            g[1],
            g[2],
            axes[axis],
            if numeric { "" } else { ", $g_0 > 0$" }
        )),
    ]
}
