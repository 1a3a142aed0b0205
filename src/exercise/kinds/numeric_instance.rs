//! M, c and g of a random robot with numeric parameters, evaluated at a given (q, q̇).

use crate::page::Outcome;
use std::collections::BTreeMap;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::robot::draw_robot;
use super::{Ctx, Draw, ExerciseKind, Variant, column, entry_label, entry_sub, number_text};
use crate::dynamics::{Data, NumericModel};
use crate::exercise::robot::{decimal_text, describe};
use crate::exercise::verify::{self, Quantity};
use crate::exercise::{Block, ExerciseError, Subject};
use crate::symbolic::Expr;

/// The kind `numeric-instance`.
pub struct NumericInstance;

impl ExerciseKind for NumericInstance {
    fn id(&self) -> &'static str {
        "numeric-instance"
    }

    fn title(&self) -> &'static str {
        "A numeric instance"
    }

    fn description(&self) -> &'static str {
        "evaluate M, c, g at given q, qd with numeric parameters"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let (model, d) = draw_robot(ctx, rng, true)?;
        let (n, id) = (d.n, ctx.id);
        if d.m.iter().all(Expr::is_constant) || d.c.iter().all(Expr::is_zero) {
            return Ok(Draw::Degenerate("M is constant or c is zero".into()));
        }
        let kq: Vec<i64> = (0..n).map(|_| 10 * rng.random_range(-15..=15)).collect();
        let kqd: Vec<i64> = (0..n).map(|_| 10 * rng.random_range(-10..=10)).collect();
        let q: Vec<f64> = kq.iter().map(|k| *k as f64 / 100.0).collect();
        let qd: Vec<f64> = kqd.iter().map(|k| *k as f64 / 100.0).collect();
        let point = crate::symbolic::Point::new(&q, &qd, &vec![0.0; n]);
        let values: BTreeMap<String, f64> = model
            .values
            .iter()
            .filter_map(|(k, v)| v.constant().map(|x| (k.clone(), x)))
            .collect();
        let nm = NumericModel::from_model(&model, &values)
            .map_err(|e| ctx.verification("model", e.to_string()))?;
        let mut data = Data::new(&nm);
        let mut slots = Vec::new();
        let mut solution = state_table(&d, &q, &kq, &kqd);
        let groups = [
            ("m", Quantity::M, d.m.clone(), true),
            ("c", Quantity::Coriolis, column(&d.c), false),
            ("g", Quantity::G, column(&d.g), false),
        ];
        for (name, what, m, sym) in groups {
            let num = verify::numeric(&nm, &mut data, what, &q, &qd);
            let mut worst: f64 = 0.0;
            let mut group_slots = Vec::new();
            for r in 0..m.nrows() {
                for c in 0..m.ncols() {
                    if sym && c < r {
                        continue;
                    }
                    let sub = entry_sub(&m, r, c);
                    let slot_name = format!("{name}{sub}");
                    let slot_id = ctx.slot_id(&slot_name);
                    let v = m[(r, c)]
                        .eval(&point)
                        .map_err(|e| ctx.verification(&slot_id, e.to_string()))?;
                    let scale = 1.0 + m[(r, c)].eval_magnitude(&point).unwrap_or(v.abs());
                    worst = worst.max((v - num[(r, c)]).abs() / scale);
                    group_slots.push(slot_id.clone());
                    if (v - num[(r, c)]).abs() > verify::VERIFY_TOL * scale {
                        return Err(ctx.verification(
                            &slot_id,
                            format!("exact {v} vs numeric {}", num[(r, c)]),
                        ));
                    }
                    solution.push(Block::Math(format!(
                        "{} = {} \\approx {}",
                        entry_label(name, &sub),
                        m[(r, c)].to_latex(),
                        number_text(v)
                    )));
                    slots.push(ctx.number_slot(
                        &slot_name,
                        &format!("{name}_{sub} at the given q, qd"),
                        v,
                        None,
                    ));
                }
            }
            if name == "c" {
                solution.extend(christoffel_route(ctx, &d, &point, &qd)?);
            }
            // One check per quantity, shown once with its last entry.
            if let Some(last) = group_slots.last() {
                ctx.record(
                    last,
                    &format!(
                        "the exact ${name}$ at this state against {}",
                        what.algorithm()
                    ),
                    Outcome::Numeric {
                        points: 1,
                        max_rel_err: worst,
                        tol: verify::VERIFY_TOL,
                    },
                );
            }
        }
        let mut statement = describe(&model, true).map_err(|e| ExerciseError::Derive {
            exercise: ctx.id.to_owned(),
            source: e.into(),
        })?;
        let list = |k: &[i64]| {
            k.iter()
                .map(|x| decimal_text(*x))
                .collect::<Vec<_>>()
                .join(", ")
        };
        statement.push(Block::Text(format!(
            "With $g_0 = 9.81$ m/s², evaluate at $q = ({})$ (rad or m) and $\\dot q = ({})$ the entries $m_{{ij}}$ ($i \\le j$) of $M(q)$, the vector $c(q,\\dot q)$ and $g(q)$ (slots `{id}-m11`, `{id}-m12`, …, `{id}-c1`, …, `{id}-g1`, …; 0.1 % tolerance).",
            list(&kq),
            list(&kqd)
        )));
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots,
            subject: Subject::NumericInstance {
                robot: model,
                q,
                qd,
            },
        })))
    }
}

/// Step 1 of the worked solution: the values the exact model needs at the given state.
fn state_table(
    d: &crate::lagrange::SymbolicData,
    q: &[f64],
    kq: &[i64],
    kqd: &[i64],
) -> Vec<Block> {
    let rows = (0..d.n)
        .map(|i| {
            let revolute = d.kinds[i] == crate::robot::JointKind::Revolute;
            let trig = |x: f64| {
                if revolute {
                    format!("${}$", number_text(x))
                } else {
                    "—".to_owned()
                }
            };
            vec![
                format!("${}$", i + 1),
                format!("${}$", decimal_text(kq[i])),
                trig(q[i].cos()),
                trig(q[i].sin()),
                format!("${}$", decimal_text(kqd[i])),
            ]
        })
        .collect();
    vec![
        Block::Text(
            "First the values the model needs at this state ($c_i = \\cos q_i$, $s_i = \\sin q_i$ of the revolute joints; a prismatic $q_i$ enters as a length):".to_owned(),
        ),
        Block::Table(
            ["$i$", "$q_i$", "$c_i$", "$s_i$", "$\\dot q_i$"]
                .map(str::to_owned)
                .to_vec(),
            rows,
        ),
        Block::Text(
            "Then each entry of the exact model (derived with these parameter values) is evaluated there:".to_owned(),
        ),
    ]
}

/// The route to c through the Christoffel matrices: C_k(q) at the state, then
/// c_k = q̇ᵀ C_k q̇ (course notes).
fn christoffel_route(
    ctx: &Ctx,
    d: &crate::lagrange::SymbolicData,
    point: &crate::symbolic::Point,
    qd: &[f64],
) -> Result<Vec<Block>, ExerciseError> {
    let n = d.n;
    let mut out = vec![Block::Text(
        "The same $c$ through the Christoffel matrices, $c_k = \\dot q^T C_k(q)\\,\\dot q$, with $C_k$ evaluated at this $q$:".to_owned(),
    )];
    for (k, ck) in d.christoffel.iter().enumerate() {
        let mut vals = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                vals[i * n + j] = ck[(i, j)].eval(point).unwrap_or(f64::NAN);
            }
        }
        let quad: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| qd[i] * vals[i * n + j] * qd[j])
            .sum();
        // The quadratic form must give the c_k printed above (the Christoffel symbols are
        // derived from M, c from them: a disagreement is a bug, never a page).
        let direct = d.c[k]
            .eval(point)
            .map_err(|e| ctx.verification("c", e.to_string()))?;
        let scale = 1.0 + d.c[k].eval_magnitude(point).unwrap_or(direct.abs());
        if (quad - direct).abs() > verify::VERIFY_TOL * scale {
            return Err(ctx.verification(
                "c",
                format!("q̇ᵀC_{}q̇ = {quad} but c_{} = {direct}", k + 1, k + 1),
            ));
        }
        let m = crate::page::tex::pmatrix(n, n, |i, j| {
            if ck[(i, j)].is_zero() {
                "0".to_owned()
            } else {
                number_text(vals[i * n + j])
            }
        });
        out.push(Block::Math(format!(
            "C_{{{}}}(q) \\approx {m}, \\qquad c_{{{}}}(q,\\dot q) = \\dot q^T C_{{{}}}\\,\\dot q \\approx {}",
            k + 1,
            k + 1,
            k + 1,
            number_text(quad)
        )));
    }
    Ok(out)
}
