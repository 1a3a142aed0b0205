//! The exercise kinds, one file each, behind [`ExerciseKind`].
//!
//! A kind draws one variant from the sheet's generator, verifies every key entry it
//! produces ([`super::verify`]) and returns the statement, worked solution, answer slots
//! and subject ([`Variant`]); or reports a degenerate draw, which the caller redraws.
//! The helpers here build answer slots and verification errors for the exercise at hand
//! ([`Ctx`]) and lay out matrices; [`body`] holds what the rigid-body kinds share.

pub mod body;
pub mod christoffel;
#[cfg(test)]
pub mod demo;
pub mod factorization;
pub mod gravity;
pub mod inertia_matrix;
pub mod koenig;
pub mod numeric_instance;
pub mod parametrization;
pub mod primitive_inertia;
pub mod robot;
pub mod steiner;
pub mod structure;

use std::collections::BTreeSet;

use nalgebra::{DMatrix, DVector};
use rand_chacha::ChaCha8Rng;

use super::verify::{self, Quantity};
use super::{
    Block, Entry, ExerciseError, Expected, KeySlot, Kind, NUMBER_REL_TOL, SYMBOLIC_TOL, Subject,
};
use crate::page::{Check, CheckId, Outcome, Prose};
use crate::robot::Model;
use crate::symbolic::{Expr, Symbol};

/// One kind of exercise: everything a new kind needs (see CONTRIBUTING.md, "Add an
/// exercise kind").
pub trait ExerciseKind: Sync {
    /// The id used on the command line and in `key.json` (kebab-case, stable).
    fn id(&self) -> &'static str;
    /// The title of its exercises (Markdown with `$`-math).
    fn title(&self) -> &'static str;
    /// One line describing the kind (`--list-kinds`).
    fn description(&self) -> &'static str;
    /// Draws one variant from `rng` and verifies every key entry. The draws from `rng`
    /// must depend only on `rng` (a seed gives the same sheet).
    fn draw(&self, ctx: &Ctx, rng: &mut ChaCha8Rng) -> Result<Draw, ExerciseError>;
}

/// The outcome of one draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Draw {
    /// A verified variant (boxed: it holds a whole robot model).
    Variant(Box<Variant>),
    /// A degenerate variant (the reason); the caller draws again.
    Degenerate(String),
}

/// A verified variant: what [`super::Exercise`] adds to the id, kind and title.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub statement: Vec<Block>,
    pub solution: Vec<Block>,
    pub slots: Vec<KeySlot>,
    pub subject: Subject,
}

/// The exercise being drawn: its id (`e3`) and kind, for slot ids and errors.
#[derive(Debug, Clone)]
pub struct Ctx<'a> {
    pub id: &'a str,
    pub kind: Kind,
    /// The checks the key passed while this variant was drawn, with the slot each covers.
    pub checks: std::cell::RefCell<Vec<(String, Check)>>,
}

impl<'a> Ctx<'a> {
    /// A fresh context for drawing exercise `id` of kind `kind`.
    pub fn new(id: &'a str, kind: Kind) -> Self {
        Ctx {
            id,
            kind,
            checks: Default::default(),
        }
    }

    /// Records a check that slot `slot` passed.
    pub fn record(&self, slot: &str, what: &str, outcome: Outcome) {
        let mut checks = self.checks.borrow_mut();
        let id = CheckId::Local(checks.len() as u32);
        checks.push((
            slot.to_owned(),
            Check {
                id,
                what: Prose::trusted(what),
                outcome,
            },
        ));
    }

    /// The slot id `<exercise>-<name>`, e.g. `e3-M`.
    pub fn slot_id(&self, name: &str) -> String {
        format!("{}-{name}", self.id)
    }

    /// A verification failure of slot `slot`.
    pub fn verification(&self, slot: &str, detail: String) -> ExerciseError {
        ExerciseError::Verification {
            exercise: self.id.to_owned(),
            kind: self.kind.id(),
            slot: slot.to_owned(),
            detail,
        }
    }

    /// A symbolic matrix slot (a vector is a one-column matrix) with [`SYMBOLIC_TOL`].
    pub fn matrix_slot(
        &self,
        name: &str,
        prompt: &str,
        m: &DMatrix<Expr>,
        symbols: &[String],
        dof: usize,
    ) -> KeySlot {
        let entries = (0..m.nrows())
            .map(|r| {
                (0..m.ncols())
                    .map(|c| Entry {
                        text: m[(r, c)].to_text(),
                        latex: m[(r, c)].to_latex(),
                    })
                    .collect()
            })
            .collect();
        KeySlot {
            id: self.slot_id(name),
            kind: self.kind,
            prompt: prompt.to_owned(),
            expected: Expected::Matrix {
                rows: m.nrows(),
                cols: m.ncols(),
                entries,
            },
            // A matrix of numbers (a body's inertia) is graded like a number slot:
            // 0.1 % of each entry (4 significant digits); a formula to SYMBOLIC_TOL.
            tolerance: if dof == 0 && m.iter().all(Expr::is_constant) {
                super::NUMBER_REL_TOL
            } else {
                SYMBOLIC_TOL
            },
            symbols: symbols.to_vec(),
            dof,
        }
    }

    /// A numeric slot with the absolute tolerance [`NUMBER_REL_TOL`]`·max(|value|, 1e-3)`;
    /// its key text is `exact` when given, else [`number_text`].
    pub fn number_slot(
        &self,
        name: &str,
        prompt: &str,
        value: f64,
        exact: Option<&Expr>,
    ) -> KeySlot {
        let (text, latex) = match exact {
            Some(e) => (e.to_text(), e.to_latex()),
            None => (number_text(value), number_text(value)),
        };
        KeySlot {
            id: self.slot_id(name),
            kind: self.kind,
            prompt: prompt.to_owned(),
            expected: Expected::Number { value, text, latex },
            // Absolute tolerance from the relative one; the floor keeps zero answers gradable.
            tolerance: NUMBER_REL_TOL * value.abs().max(1e-3),
            symbols: Vec::new(),
            dof: 0,
        }
    }

    /// A yes/no slot.
    pub fn choice_slot(&self, name: &str, prompt: &str, yes: bool, dof: usize) -> KeySlot {
        KeySlot {
            id: self.slot_id(name),
            kind: self.kind,
            prompt: prompt.to_owned(),
            expected: Expected::Choice {
                value: if yes { "yes" } else { "no" }.to_owned(),
                options: vec!["yes".to_owned(), "no".to_owned()],
            },
            tolerance: 0.0,
            symbols: Vec::new(),
            dof,
        }
    }

    /// A joint-set slot (`q2, q3` or `none`).
    pub fn joints_slot(&self, name: &str, prompt: &str, joints: Vec<u32>, dof: usize) -> KeySlot {
        KeySlot {
            id: self.slot_id(name),
            kind: self.kind,
            prompt: prompt.to_owned(),
            expected: Expected::Joints {
                text: joints_text(&joints),
                joints,
            },
            tolerance: 0.0,
            symbols: Vec::new(),
            dof,
        }
    }

    /// The entries of a matrix slot parsed back from their text (row-major), after
    /// checking they equal `m` exactly.
    pub fn parsed_entries(
        &self,
        slot: &KeySlot,
        m: &DMatrix<Expr>,
    ) -> Result<Vec<Vec<Expr>>, ExerciseError> {
        let Expected::Matrix { entries, .. } = &slot.expected else {
            return Err(self.verification(&slot.id, "not a matrix slot".into()));
        };
        let mut out = Vec::new();
        for (r, row) in entries.iter().enumerate() {
            let mut v = Vec::new();
            for (c, e) in row.iter().enumerate() {
                verify::roundtrip(&e.text, &m[(r, c)])
                    .map_err(|d| self.verification(&slot.id, d))?;
                v.push(
                    crate::symbolic::parse(&e.text)
                        .map_err(|err| self.verification(&slot.id, err.to_string()))?,
                );
            }
            out.push(v);
        }
        Ok(out)
    }

    /// Verifies a robot matrix slot: its text parses back to `m`, and the parsed entries
    /// agree with the numeric algorithm of `what` at random points drawn from `seed`.
    pub fn check(
        &self,
        model: &Model,
        slot: &KeySlot,
        m: &DMatrix<Expr>,
        what: Quantity,
        seed: u64,
    ) -> Result<(), ExerciseError> {
        let entries = self.parsed_entries(slot, m)?;
        let err = verify::check_robot(model, what, &entries, seed)
            .map_err(|d| self.verification(&slot.id, d))?;
        self.record(
            &slot.id,
            &format!("the key of `{}` against {}", slot.id, what.algorithm()),
            Outcome::Numeric {
                points: verify::POINTS,
                max_rel_err: err,
                tol: verify::VERIFY_TOL,
            },
        );
        Ok(())
    }
}

/// The parameters (symbols other than q, q̇) of `exprs`, sorted.
pub fn params_of<'a>(exprs: impl IntoIterator<Item = &'a Expr>) -> Vec<String> {
    let mut names = BTreeSet::new();
    for e in exprs {
        for s in e.symbols() {
            if let Symbol::Param(name) = s {
                names.insert(name);
            }
        }
    }
    names.into_iter().collect()
}

/// Fixed-point text of a numeric key (6 decimals: well below the 0.1 % tolerance).
pub fn number_text(v: f64) -> String {
    crate::number::format(v, crate::number::Style::Fixed6)
}

/// `q2, q3`, or `none` for no joint.
pub fn joints_text(joints: &[u32]) -> String {
    if joints.is_empty() {
        "none".to_owned()
    } else {
        joints
            .iter()
            .map(|i| format!("q{i}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A vector as a one-column matrix.
pub fn column(v: &DVector<Expr>) -> DMatrix<Expr> {
    DMatrix::from_fn(v.len(), 1, |r, _| v[r].clone())
}

/// LaTeX `pmatrix` of `m` (written by [`crate::page::tex::pmatrix`]).
pub fn pmatrix(m: &DMatrix<Expr>) -> String {
    crate::page::tex::pmatrix(m.nrows(), m.ncols(), |r, c| m[(r, c)].to_latex())
}

/// The entries of a symmetric matrix (upper triangle) or of a vector, one per equation.
pub fn entry_lines(name: &str, m: &DMatrix<Expr>, symmetric: bool) -> Vec<Block> {
    let mut out = Vec::new();
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            if symmetric && c < r {
                continue;
            }
            out.push(Block::Math(format!(
                "{} = {}",
                entry_label(name, &entry_sub(m, r, c)),
                m[(r, c)].to_latex()
            )));
        }
    }
    out
}

/// The LaTeX name of an entry: `m_{12}`, `g_{2}`, and `c_{2}(q,\dot q)` for the velocity
/// terms, so that they never read like the shorthand `c_2 = \cos q_2` of the same formula.
pub fn entry_label(name: &str, sub: &str) -> String {
    if name == "c" {
        format!("c_{{{sub}}}(q,\\dot q)")
    } else {
        format!("{name}_{{{sub}}}")
    }
}

/// The subscript of entry `(r, c)` (0-based): `2` in a vector, `12` in a matrix.
pub fn entry_sub(m: &DMatrix<Expr>, r: usize, c: usize) -> String {
    if m.ncols() == 1 {
        format!("{}", r + 1)
    } else {
        format!("{}{}", r + 1, c + 1)
    }
}
