//! Random 2–3 DoF robots for the exercises, and their description on the sheet.

use std::collections::BTreeMap;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::Block;
use crate::page::dh;
use crate::robot::ModelError;
use crate::robot::{
    DhConvention, DhRow, InertiaSpec, Joint, JointFrame, JointKind, Link, Model, Param,
};
use crate::symbolic::{Expr, Notation};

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
        for (k, (ax, moment)) in ["xx", "yy", "zz"]
            .iter()
            .zip(principal_moments(rng))
            .enumerate()
        {
            let name = format!("I_c{i}{ax}");
            values.insert(name.clone(), hundredths(moment));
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

/// Three principal moments of inertia (hundredths of kg·m², multiples of 0.05 from 0.05
/// to 0.5) that a body can have: the triangle inequality I_3 ≤ I_1 + I_2 holds for every
/// ordering (see [`crate::rigid_body::validate_inertia`]; equality is a flat body). Two
/// moments are drawn freely, the third between their difference and their sum, and a
/// random rotation decides which axis gets the third.
pub fn principal_moments(rng: &mut ChaCha8Rng) -> [i64; 3] {
    let x = rng.random_range(1..=10i64);
    let y = rng.random_range(1..=10i64);
    let z = rng.random_range((x - y).abs().max(1)..=(x + y).min(10));
    let mut m = [5 * x, 5 * y, 5 * z];
    m.rotate_left(rng.random_range(0..3usize));
    m
}

/// The description of a robot: DH table (standard convention), links, gravity; with
/// `numeric`, each symbol written as its value from the file (a symbol without one is
/// an error, never an empty cell).
pub fn describe(model: &Model, numeric: bool) -> Result<Vec<Block>, ModelError> {
    let value = |p: &Param| -> Result<String, ModelError> {
        match p.symbol_name() {
            Some(name) if numeric => {
                let v = model
                    .values
                    .get(name)
                    .ok_or_else(|| ModelError::UnboundSymbol {
                        file: model.source.clone(),
                        item: "exercise description".to_owned(),
                        symbol: name.to_owned(),
                    })?;
                let sign = if matches!(p, Param::Symbol { negated: true, .. }) {
                    "-"
                } else {
                    ""
                };
                Ok(format!("{sign}{v}"))
            }
            _ => Ok(dh::param(p)),
        }
    };
    let cells = dh::dh_rows(model, &Notation::exact(), value)?;
    let mut rows = Vec::new();
    for c in &cells {
        let link = &model.links[c.i - 1];
        let InertiaSpec::Components(ic) = &link.inertia else {
            return Err(ModelError::Invalid {
                file: model.source.clone(),
                item: format!("link {}", c.i),
                rule: "an exercise robot gives its inertia by components".to_owned(),
            });
        };
        rows.push(vec![
            format!("${}$", c.i),
            c.kind.to_owned(),
            format!("${}$", c.a),
            format!("${}$", c.alpha),
            format!("${}$", c.d),
            format!("${}$", c.theta),
            format!("${}$", value(&link.mass)?),
            format!("$({}, 0, 0)$", value(&link.com[0])?),
            format!(
                "$\\mathrm{{diag}}({}, {}, {})$",
                value(&ic[0])?,
                value(&ic[1])?,
                value(&ic[2])?
            ),
        ]);
    }
    if rows.len() != model.joints.len() {
        return Err(ModelError::Invalid {
            file: model.source.clone(),
            item: "joints".to_owned(),
            rule: "an exercise robot gives every joint by its DH parameters".to_owned(),
        });
    }
    let axes = ["x", "y", "z"];
    let g: Vec<String> = model
        .gravity
        .iter()
        .map(|p| {
            if numeric && p.symbol_name().is_some() {
                "-9.81".to_owned()
            } else {
                dh::param(p)
            }
        })
        .collect();
    let axis = model
        .gravity
        .iter()
        .position(|p| p.symbol_name().is_some())
        .unwrap_or(2);
    Ok(vec![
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
    ])
}
