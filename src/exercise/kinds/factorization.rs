//! Is a proposed S(q, q̇) a factorization c = S q̇, and is Ṁ − 2S skew-symmetric?

use crate::page::Outcome;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::robot::draw_symbolic_robot;
use super::{Ctx, Draw, ExerciseKind, Variant, column, entry_lines};
use crate::dynamics::{Data, NumericModel};
use crate::exercise::verify::{self, Quantity};
use crate::exercise::{Block, ExerciseError, Subject};
use crate::symbolic::{Expr, is_skew_symmetric};

/// The kind `factorization`.
pub struct Factorization;

/// The matrix the student proposes.
#[derive(Debug, Clone, Copy)]
enum Proposal {
    /// S from the Christoffel symbols (valid, Ṁ − 2S skew).
    Christoffel,
    /// Another valid factorization S' (Ṁ − 2S' not skew), when the derivation has one.
    Alternative,
    /// The transpose Sᵀ of the Christoffel factorization.
    Transpose,
}

/// The proposals, in the order of the index drawn.
const PROPOSALS: [Proposal; 3] = [
    Proposal::Christoffel,
    Proposal::Alternative,
    Proposal::Transpose,
];

const CHRISTOFFEL_ORIGIN: &str =
    "the factorization from the Christoffel symbols, $s_{kj} = \\dot q^T c_{kj}$";

impl ExerciseKind for Factorization {
    fn id(&self) -> &'static str {
        "factorization"
    }

    fn title(&self) -> &'static str {
        "Is this a factorization?"
    }

    fn description(&self) -> &'static str {
        "is a given S a factorization? is Mdot - 2S skew?"
    }

    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError> {
        let r = draw_symbolic_robot(ctx, rng)?;
        let (d, n, id, model) = (&r.d, r.n, ctx.id, &r.model);
        if d.c.iter().all(Expr::is_zero) {
            return Ok(Draw::Degenerate("c(q, qd) is zero".into()));
        }
        let qd = DVector::from_fn(n, |i, _| Expr::qd(i as u32 + 1));
        // Drawn as an i32 index, as before the kinds moved into files (same seed, same sheet).
        let proposal = PROPOSALS[rng.random_range(0..3i32) as usize];
        let (s, origin): (DMatrix<Expr>, &str) = match (proposal, &d.s_alt) {
            (Proposal::Alternative, Some(alt)) => (
                alt.clone(),
                "another factorization $S'$ (valid, but $\\dot M - 2S'$ is not skew-symmetric)",
            ),
            (Proposal::Alternative, None) | (Proposal::Christoffel, _) => {
                (d.s.clone(), CHRISTOFFEL_ORIGIN)
            }
            (Proposal::Transpose, _) => {
                if d.s.transpose() == d.s {
                    return Ok(Draw::Degenerate(
                        "S is symmetric: its transpose is no new case".into(),
                    ));
                }
                (
                    d.s.transpose(),
                    "the transpose $S^T$ of the Christoffel factorization",
                )
            }
        };
        let valid = &s * &qd == d.c;
        let skew = is_skew_symmetric(&(&d.mdot - &s * Expr::int(2)));
        // Independent check: S q̇ against the numeric Coriolis vector, Ṁ − 2S against
        // the numeric Ṁ, at random points.
        let mut vrng = ChaCha8Rng::seed_from_u64(r.seed);
        let (mut num_valid, mut num_skew) = (true, true);
        let mut worst: f64 = 0.0;
        for _ in 0..verify::POINTS {
            let (values, q, qdv, point) = verify::random_point(model, &mut vrng, false);
            let nm = NumericModel::from_model(model, &values)
                .map_err(|e| ctx.verification("S", e.to_string()))?;
            let mut data = Data::new(&nm);
            let c = verify::numeric(&nm, &mut data, Quantity::Coriolis, &q, &qdv);
            let mdot = verify::numeric(&nm, &mut data, Quantity::MDot, &q, &qdv);
            // An entry that does not evaluate fails the verification (a NaN would pass
            // every comparison below, and a magnitude of 0 would shrink the tolerance).
            let eval_err = |e: crate::symbolic::SymbolicError| ctx.verification("S", e.to_string());
            let mut sn = DMatrix::zeros(n, n);
            let mut largest: f64 = 0.0;
            for r in 0..n {
                for c in 0..n {
                    sn[(r, c)] = s[(r, c)].eval(&point).map_err(eval_err)?;
                    largest = largest.max(s[(r, c)].eval_magnitude(&point).map_err(eval_err)?);
                }
            }
            if !sn.iter().all(|x: &f64| x.is_finite()) {
                return Err(ctx.verification("S", "an entry of S is not finite".to_owned()));
            }
            let scale = 1.0 + largest * (1.0 + qdv.iter().map(|x| x.abs()).sum::<f64>());
            let sq = &sn * DVector::from_column_slice(&qdv);
            worst = (0..n).fold(worst, |w, i| w.max((sq[i] - c[(i, 0)]).abs() / scale));
            if (0..n).any(|i| (sq[i] - c[(i, 0)]).abs() > verify::VERIFY_TOL * scale) {
                num_valid = false;
            }
            let nmat = &mdot - &sn * 2.0;
            if (&nmat + nmat.transpose()).abs().max() > verify::VERIFY_TOL * scale * 4.0 {
                num_skew = false;
            }
        }
        if valid != num_valid || skew != num_skew {
            return Err(ctx.verification(
                "S",
                format!(
                    "exact (valid {valid}, skew {skew}) and numeric (valid {num_valid}, skew {num_skew}) disagree"
                ),
            ));
        }
        ctx.record(
            ctx.id,
            "whether $S\\dot q = c$ and whether $\\dot M - 2S$ is skew-symmetric, exactly and against the numeric Coriolis vector and $\\dot M$",
            Outcome::Agree {
                points: verify::POINTS,
            },
        );
        if valid {
            ctx.record(
                ctx.id,
                "$S\\dot q$ against the numeric Coriolis vector",
                Outcome::Numeric {
                    points: verify::POINTS,
                    max_rel_err: worst,
                    tol: verify::VERIFY_TOL,
                },
            );
        }
        let mut statement = r.statement;
        statement.push(Block::Text("Its inertia matrix is".to_owned()));
        statement.extend(entry_lines("m", &d.m, true));
        statement.push(Block::Text(
            "and a student proposes the matrix $S(q,\\dot q)$ with entries".to_owned(),
        ));
        statement.extend(entry_lines("s", &s, false));
        statement.push(Block::Text(format!(
            "(a) Is $S$ a valid factorization, i.e. $c(q,\\dot q) = S(q,\\dot q)\\,\\dot q$? (slot `{id}-valid`, yes/no) (b) Is $\\dot M - 2S$ skew-symmetric? (slot `{id}-skew`, yes/no)"
        )));
        let mut solution = vec![Block::Text(format!("The matrix is {origin}."))];
        solution.extend(entry_lines("c", &column(&d.c), false));
        solution.push(Block::Text(
            "For (b), $\\dot M = \\sum_i \\frac{\\partial M}{\\partial q_i}\\dot q_i$ has the entries".to_owned(),
        ));
        solution.extend(entry_lines("\\dot m", &d.mdot, true));
        solution.push(Block::Text(
            "and $N = \\dot M - 2S$ has the entries below; it is skew-symmetric exactly when $n_{kj} = -n_{jk}$ for every $k, j$ (in particular $n_{kk} = 0$).".to_owned(),
        ));
        solution.extend(entry_lines("n", &(&d.mdot - &s * Expr::int(2)), false));
        solution.push(Block::Text(format!(
            "(a) {}: $S\\dot q$ {} $c$. (b) {}.",
            if valid { "yes" } else { "no" },
            if valid { "equals" } else { "differs from" },
            if skew {
                "yes, $\\dot M - 2S$ is skew-symmetric"
            } else {
                "no, $\\dot M - 2S$ is not skew-symmetric"
            }
        )));
        let slots = vec![
            ctx.choice_slot(
                "valid",
                "is S a valid factorization (c = S qd)? yes/no",
                valid,
                n,
            ),
            ctx.choice_slot("skew", "is Mdot - 2S skew-symmetric? yes/no", skew, n),
        ];
        Ok(Draw::Variant(Box::new(Variant {
            statement,
            solution,
            slots,
            subject: Subject::Robot(r.model),
        })))
    }
}
