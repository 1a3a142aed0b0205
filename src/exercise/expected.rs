//! The answer types of exercise slots, in one place: what a key expects
//! ([`Expected`]), and for each type how it is validated, graded, written in the
//! solutions, embedded in a practice page and exported to Moodle. Every function here
//! matches the types exhaustively, so a new type does not compile until each of these
//! jobs says what it does with it.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::grade::{self, Answer, EntryResult};
use super::practice::PracticeSlot;
use super::{ExerciseError, Key, KeySlot};
use crate::symbolic::Point;

/// The expected value of an answer slot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Expected {
    /// A symbolic expression (plain-text syntax of [`crate::symbolic::parse`]).
    Expr { text: String, latex: String },
    /// A matrix (a vector is a one-column matrix) of symbolic entries, row by row.
    Matrix {
        rows: usize,
        cols: usize,
        entries: Vec<Vec<Entry>>,
    },
    /// A number; `tolerance` of the slot is absolute.
    Number {
        value: f64,
        text: String,
        latex: String,
    },
    /// One of a few short answers (e.g. `yes` / `no`).
    Choice { value: String, options: Vec<String> },
    /// A set of joint variables, e.g. `q2, q3` (`none` for the empty set).
    Joints { joints: Vec<u32>, text: String },
    /// The coefficients `a` of a linear parametrization u = Y a (a column of any
    /// length: the student chooses p). Graded together with the slot `regressor`
    /// ([`Expected::Regressor`]); `entries` is the key's `a`.
    Coefficients {
        regressor: String,
        entries: Vec<Entry>,
    },
    /// The regressor Y (N rows, any number of columns) of a linear parametrization
    /// u = Y a, graded together with the slot `coefficients` ([`Expected::Coefficients`]):
    /// any (Y, a) with Y a = `tau` exactly, Y in q, q̇, q̈ only, a in the parameters only,
    /// `p` coefficients (the minimal number) and independent columns is correct
    /// ([`crate::exercise::grade::grade`]). `entries` is the key's Y.
    Regressor {
        coefficients: String,
        tau: Vec<Entry>,
        p: usize,
        entries: Vec<Vec<Entry>>,
    },
}

/// One entry of a matrix answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    pub text: String,
    pub latex: String,
}

/// The type of an answer box, as the practice page's script reads it (`type` in the
/// page data; `book/src/practice/practice.js` checks each one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AnswerKind {
    /// A symbolic expression.
    Expr,
    /// A matrix of symbolic entries.
    Matrix,
    /// A number.
    Number,
    /// One of a few words.
    Choice,
    /// A set of joint variables.
    Joints,
    /// A parametrization: its shape is the student's choice, so the page shows no
    /// boxes and `dynbook grade` checks it.
    Free,
}

impl AnswerKind {
    /// Every kind, in the order of the enum.
    pub const ALL: [AnswerKind; 6] = [
        AnswerKind::Expr,
        AnswerKind::Matrix,
        AnswerKind::Number,
        AnswerKind::Choice,
        AnswerKind::Joints,
        AnswerKind::Free,
    ];

    /// The name in the page data and the script.
    pub fn name(self) -> &'static str {
        match self {
            AnswerKind::Expr => "expr",
            AnswerKind::Matrix => "matrix",
            AnswerKind::Number => "number",
            AnswerKind::Choice => "choice",
            AnswerKind::Joints => "joints",
            AnswerKind::Free => "free",
        }
    }

    /// Whether the practice page checks it in the browser.
    pub fn has_boxes(self) -> bool {
        !matches!(self, AnswerKind::Free)
    }
}

/// One Moodle "numerical" question of a slot ([`Expected::numeric_answers`]).
#[derive(Debug, Clone, PartialEq)]
pub struct NumericAnswer {
    /// `ID`, or `ID-rc` for an entry of a matrix.
    pub id: String,
    pub prompt: String,
    pub value: f64,
    /// The key as printed.
    pub text: String,
    /// Absolute tolerance.
    pub tolerance: f64,
}

impl Expected {
    /// The type of its answer boxes.
    pub fn kind(&self) -> AnswerKind {
        match self {
            Expected::Expr { .. } => AnswerKind::Expr,
            Expected::Matrix { .. } => AnswerKind::Matrix,
            Expected::Number { .. } => AnswerKind::Number,
            Expected::Choice { .. } => AnswerKind::Choice,
            Expected::Joints { .. } => AnswerKind::Joints,
            Expected::Coefficients { .. } | Expected::Regressor { .. } => AnswerKind::Free,
        }
    }

    /// The rules a key read from a file must keep for this type (shapes, bounds,
    /// finite numbers, partner slots); the broken rule, in words.
    pub(crate) fn check(&self, slot: &KeySlot, key: &Key) -> Result<(), String> {
        let id = slot.id.as_str();
        let dim = grade::MAX_KEY_DIM;
        match self {
            Expected::Matrix {
                rows,
                cols,
                entries,
            } => {
                if *rows == 0 || *cols == 0 || *rows > dim || *cols > dim {
                    return Err(format!(
                        "a {rows}x{cols} matrix (1 to {dim} rows and columns)"
                    ));
                }
                if entries.len() != *rows || entries.iter().any(|r| r.len() != *cols) {
                    return Err(format!(
                        "entries do not form the declared {rows}x{cols} matrix"
                    ));
                }
                Ok(())
            }
            Expected::Number { value, .. } if !value.is_finite() => {
                Err("value must be a finite number".into())
            }
            Expected::Coefficients { regressor, entries } => {
                let partner = key.slots.iter().find(|s| &s.id == regressor);
                match partner.map(|s| &s.expected) {
                    Some(Expected::Regressor {
                        coefficients, p, ..
                    }) if coefficients == id && *p == entries.len() => Ok(()),
                    _ => Err(format!(
                        "its regressor slot '{regressor}' is missing or does not name it back with {} coefficients",
                        entries.len()
                    )),
                }
            }
            Expected::Regressor {
                coefficients,
                tau,
                p,
                entries,
            } => {
                if *p == 0 || *p > dim || slot.dof == 0 {
                    return Err(format!("p = {p} and dof = {} (1 to {dim})", slot.dof));
                }
                if tau.len() != slot.dof
                    || entries.len() != slot.dof
                    || entries.iter().any(|r| r.len() != *p)
                {
                    return Err(format!(
                        "tau and the entries must have dof = {} rows of p = {p} entries",
                        slot.dof
                    ));
                }
                if !key.slots.iter().any(|s| &s.id == coefficients) {
                    return Err(format!("its coefficients slot '{coefficients}' is missing"));
                }
                Ok(())
            }
            Expected::Expr { .. }
            | Expected::Number { .. }
            | Expected::Choice { .. }
            | Expected::Joints { .. } => Ok(()),
        }
    }

    /// The graded entries of a slot of this type, given an answer.
    pub(crate) fn grade_entries(&self, slot: &KeySlot, answer: &Answer) -> Vec<EntryResult> {
        match self {
            Expected::Expr { text, .. } => grade::answer::expr_entries(slot, text, answer),
            Expected::Matrix {
                rows,
                cols,
                entries,
            } => grade::answer::matrix_entries(slot, *rows, *cols, entries, answer),
            Expected::Number { value, .. } => grade::answer::number_entries(slot, *value, answer),
            Expected::Choice { value, options } => {
                grade::answer::choice_entries(value, options, answer)
            }
            Expected::Joints { joints, .. } => grade::answer::joints_entries(joints, answer),
            // Graded with the partner slot, see [`Expected::grade_slot`].
            Expected::Coefficients { .. } | Expected::Regressor { .. } => {
                vec![grade::entry(
                    grade::Verdict::Wrong,
                    "graded with its partner slot",
                )]
            }
        }
    }

    /// Grades `slot` of `key` (this is its `expected`) against `answers`: a
    /// parametrization together with its partner slot, any other type on its own.
    pub(crate) fn grade_slot(
        &self,
        slot: &KeySlot,
        key: &Key,
        answers: &BTreeMap<String, Answer>,
    ) -> grade::SlotResult {
        let partner = |id: &str| key.slots.iter().find(|s| s.id == id);
        let no_partner = |what: &str| grade::SlotResult {
            id: slot.id.clone(),
            score: 0.0,
            verdict: grade::Verdict::Wrong,
            entries: vec![grade::entry(
                grade::Verdict::Wrong,
                format!("the key has no {what} slot"),
            )],
        };
        match self {
            // The partner is found by validate_key; a key that was not validated and
            // lacks it gives no credit.
            Expected::Coefficients { regressor, .. } => match partner(regressor) {
                Some(y) => grade::grade_parametrization(y, slot, answers).0,
                None => no_partner("regressor"),
            },
            Expected::Regressor { coefficients, .. } => match partner(coefficients) {
                Some(a) => grade::grade_parametrization(slot, a, answers).1,
                None => no_partner("coefficients"),
            },
            Expected::Expr { .. }
            | Expected::Matrix { .. }
            | Expected::Number { .. }
            | Expected::Choice { .. }
            | Expected::Joints { .. } => grade::answer::grade_slot(slot, answers.get(&slot.id)),
        }
    }

    /// The number a key must hold finite (it is written to `key.json`), if the type
    /// has one.
    pub fn number(&self) -> Option<f64> {
        match self {
            Expected::Number { value, .. } => Some(*value),
            Expected::Expr { .. }
            | Expected::Matrix { .. }
            | Expected::Choice { .. }
            | Expected::Joints { .. }
            | Expected::Coefficients { .. }
            | Expected::Regressor { .. } => None,
        }
    }

    /// The key as written in the solutions (Markdown with `$..$` math).
    pub fn key_markdown(&self) -> String {
        match self {
            Expected::Expr { latex, .. } => format!("${latex}$"),
            Expected::Matrix {
                rows,
                cols,
                entries,
            } => {
                let matrix =
                    crate::page::tex::pmatrix(*rows, *cols, |r, c| entries[r][c].latex.clone());
                // A matrix too wide for a list item (the item's indent and label take
                // about 4 em) is given entry by entry, so the line can break between them.
                if crate::page::layout::width_em(&matrix) <= crate::page::layout::LINE_EM - 4.0 {
                    format!("${matrix}$")
                } else {
                    let mut parts = Vec::new();
                    for (r, row) in entries.iter().enumerate() {
                        for (c, e) in row.iter().enumerate() {
                            // Plain parentheses: TeX breaks an inline formula only at
                            // its top level, and `\left( .. \right)` is one unbreakable box.
                            let latex = e.latex.replace("\\left(", "(").replace("\\right)", ")");
                            parts.push(format!("entry $({},{})$: ${latex}$", r + 1, c + 1));
                        }
                    }
                    parts.join("; ")
                }
            }
            Expected::Number { latex, text, .. } => {
                if latex == text {
                    format!("${latex}$")
                } else {
                    format!("${latex}$ (`{text}`)")
                }
            }
            Expected::Choice { value, .. } => format!("**{value}**"),
            Expected::Joints { text, .. } => format!("**{text}**"),
            Expected::Coefficients { entries, .. } => format!(
                "$a = {}$ (or any other valid minimal parametrization)",
                crate::page::tex::pmatrix(entries.len(), 1, |r, _| entries[r].latex.clone())
            ),
            Expected::Regressor { entries, p, .. } => format!(
                "$Y = {}$ (or any other valid minimal parametrization)",
                crate::page::tex::pmatrix(entries.len(), *p, |r, c| entries[r][c].latex.clone())
            ),
        }
    }

    /// The numeric answers of `slot` (this is its `expected`) as Moodle "numerical"
    /// questions. A number gives one; a matrix of numbers (the rigid-body kinds) one
    /// per entry, `ID-rc`, with the absolute tolerance the grader applies to that entry,
    /// `tol · max(|value|, 10⁻³)`; a matrix with a symbolic entry, and every symbolic
    /// type, give none (so the kind `parametrization`, whose answer is symbolic and of
    /// free shape, is not exported). A key entry that does not parse, or a constant one
    /// that does not evaluate to a finite number, is an error.
    pub fn numeric_answers(&self, slot: &KeySlot) -> Result<Vec<NumericAnswer>, ExerciseError> {
        let key_error = |detail: String| ExerciseError::Key {
            slot: slot.id.clone(),
            detail,
        };
        match self {
            Expected::Number { value, text, .. } => Ok(vec![NumericAnswer {
                id: slot.id.clone(),
                prompt: slot.prompt.clone(),
                value: *value,
                text: text.clone(),
                tolerance: slot.tolerance,
            }]),
            Expected::Matrix { entries, .. } => {
                let mut parsed = Vec::new();
                for row in entries {
                    for e in row {
                        let x = crate::symbolic::parse(&e.text).map_err(|err| {
                            key_error(format!("the key entry {:?} does not parse: {err}", e.text))
                        })?;
                        if !x.is_constant() {
                            return Ok(Vec::new());
                        }
                        parsed.push(x);
                    }
                }
                let cols = entries.first().map_or(1, Vec::len).max(1);
                let mut out = Vec::new();
                for (k, x) in parsed.iter().enumerate() {
                    let (r, c) = (k / cols, k % cols);
                    let v = x
                        .eval(&Point::new(&[], &[], &[]))
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            key_error(format!(
                                "the key entry ({}, {}) is not a finite number",
                                r + 1,
                                c + 1
                            ))
                        })?;
                    out.push(NumericAnswer {
                        id: format!("{}-{}{}", slot.id, r + 1, c + 1),
                        prompt: format!("{}: entry ({}, {})", slot.prompt, r + 1, c + 1),
                        value: v,
                        text: entries[r][c].text.clone(),
                        tolerance: slot.tolerance * v.abs().max(1e-3),
                    });
                }
                Ok(out)
            }
            Expected::Expr { .. }
            | Expected::Choice { .. }
            | Expected::Joints { .. }
            | Expected::Coefficients { .. }
            | Expected::Regressor { .. } => Ok(Vec::new()),
        }
    }

    /// Fills the practice-page data `d` of `slot` (this is its `expected`) for this
    /// type: the shape, the number, the options. Gives the key formulas the page must
    /// evaluate at the grading points, or `None` when it needs none.
    pub(crate) fn practice_fill<'a>(
        &'a self,
        slot: &KeySlot,
        d: &mut PracticeSlot,
    ) -> Result<Option<Vec<&'a str>>, ExerciseError> {
        let key_error = |detail: String| ExerciseError::Key {
            slot: slot.id.clone(),
            detail,
        };
        match self {
            Expected::Expr { text, .. } => Ok(Some(vec![text.as_str()])),
            Expected::Matrix {
                rows,
                cols,
                entries,
            } => {
                d.rows = *rows;
                d.cols = *cols;
                Ok(Some(
                    entries.iter().flatten().map(|e| e.text.as_str()).collect(),
                ))
            }
            Expected::Number { value, .. } => {
                if !value.is_finite() || !slot.tolerance.is_finite() {
                    return Err(key_error(format!(
                        "the value {value} and tolerance {} must be finite",
                        slot.tolerance
                    )));
                }
                d.value = Some(*value);
                Ok(None)
            }
            Expected::Choice { value, options } => {
                d.options = options.clone();
                d.answer = Some(value.clone());
                Ok(None)
            }
            Expected::Joints { text, .. } => {
                d.answer = Some(text.clone());
                Ok(None)
            }
            // A parametrization (shape chosen by the student, any valid one correct) needs
            // the exact checker: no boxes, `dynbook grade` checks it.
            Expected::Coefficients { .. } | Expected::Regressor { .. } => {
                d.rows = 0;
                d.cols = 0;
                Ok(None)
            }
        }
    }
}

/// The answer kinds with boxes that a practice script does not check by name
/// (`slot.type === "<name>"`).
pub fn unchecked_by_script(script: &str) -> Vec<AnswerKind> {
    AnswerKind::ALL
        .into_iter()
        .filter(|k| k.has_boxes())
        .filter(|k| !script.contains(&format!("slot.type === \"{}\"", k.name())))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCRIPT: &str = include_str!("../../book/src/practice/practice.js");

    /// The page's script checks every kind of box by name, and throws on a type it
    /// does not know instead of treating it as another one.
    #[test]
    fn the_practice_script_checks_every_kind_with_boxes() {
        assert_eq!(unchecked_by_script(SCRIPT), Vec::<AnswerKind>::new());
        assert!(SCRIPT.contains("unknown answer type"));
        // A script that lost one case is caught.
        let without = SCRIPT.replace("slot.type === \"joints\"", "slot.type === \"joint\"");
        assert_eq!(unchecked_by_script(&without), vec![AnswerKind::Joints]);
    }

    /// The names are the page data's `type` values.
    #[test]
    fn kinds_serialize_as_their_names() {
        for k in AnswerKind::ALL {
            assert_eq!(
                serde_json::to_string(&k).unwrap(),
                format!("\"{}\"", k.name())
            );
        }
    }
}
