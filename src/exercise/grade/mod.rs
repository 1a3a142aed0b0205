//! Checking students' answers against a key.
//!
//! Rules, per slot kind:
//! * symbolic (expressions and matrix entries): the answer is parsed with
//!   [`crate::symbolic::parse`]; equal normal forms are correct ("exact"). An answer that
//!   parses, uses only the slot's parameters and q_i, q̇_i (i ≤ n), but is not exactly
//!   equal is compared numerically at [`GRADE_POINTS`] random points ([`sample_points`])
//!   with the slot's relative tolerance ("numeric"): |answer − key| ≤ tol · Σ|terms of the
//!   key| at every point. This accepts coefficients written as decimals rounded to 7
//!   significant digits (e.g. 0.3333333 for 1/3). Matrices get credit per entry.
//! * numbers: the answer must parse to a constant within the slot's tolerance, which
//!   [`crate::exercise::NUMBER_REL_TOL`] (0.1 %) of the key's magnitude: 4 significant
//!   digits are enough.
//! * yes/no choices: case-insensitive; joint sets: `q2, q3` in any order, or `none`.

use std::collections::{BTreeMap, BTreeSet};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::{Key, KeySlot};
use crate::symbolic::Point;

pub(crate) mod answer;
mod class;
mod parametrization;

pub use answer::{MAX_HINT_CHARS, compare_expr, compare_expr_with, numerically_equal};
pub use class::{
    ClassReport, MAX_ANSWER_BYTES, MAX_CLASS_FILES, Submission, csv_field, exercise_of,
    feedback_file, grade_class, grade_class_with,
};
pub use parametrization::{grade_parametrization, parametrization_faults};

/// Random points of the numeric comparison of a symbolic answer (also embedded in the
/// practice pages of the book, see [`crate::exercise::practice`]).
///
/// Why 6: a wrong answer differs from the key by a nonzero trigonometric polynomial d
/// in bounded random variables. It is accepted only if |d| ≤ 1e-6 · scale at every
/// point; for a generic d that is a band of relative width ~1e-6 around its zero set,
/// hit with probability of order 1e-6 per independent point, so ~1e-36 for all 6. The
/// points are independent in every variable the answer may use, so no wrong answer
/// (other than a deliberate change of a coefficient below the tolerance) vanishes at
/// all of them except on a set of measure zero.
pub const GRADE_POINTS: usize = 6;

/// `x` rounded to 10 significant digits: the points (and the practice pages' values)
/// print short and read back exactly, and 1e-10 is far below every tolerance.
pub fn round_sig(x: f64) -> f64 {
    format!("{x:.9e}").parse().unwrap_or(x)
}

/// One random evaluation point of a slot: configuration, velocity and parameter values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SamplePoint {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// Parameter values, in the order of the slot's `symbols`.
    pub params: Vec<(String, f64)>,
}

impl SamplePoint {
    /// The evaluation point (no accelerations).
    pub fn point(&self) -> Point {
        let mut p = Point::new(&self.q, &self.qd, &vec![0.0; self.q.len()]);
        for (name, v) in &self.params {
            p = p.with_param(name, *v);
        }
        p
    }
}

/// The [`GRADE_POINTS`] random points at which answers to `slot` are compared with its
/// key, drawn with [`crate::lagrange::sample`]'s ranges from a seed derived from the slot
/// id: the same points for `dynbook grade` and for the book's practice pages.
pub fn sample_points(slot: &KeySlot) -> Vec<SamplePoint> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed_of(&slot.id));
    (0..GRADE_POINTS)
        .map(|_| {
            let (q, qd) = crate::lagrange::sample::random_state(slot.dof, &mut rng);
            let params = slot
                .symbols
                .iter()
                .map(|s| {
                    let v = rng.random_range(crate::lagrange::sample::PARAM_RANGE);
                    (s.clone(), round_sig(v))
                })
                .collect();
            let (q, qd) = (
                q.into_iter().map(round_sig).collect(),
                qd.into_iter().map(round_sig).collect(),
            );
            SamplePoint { q, qd, params }
        })
        .collect()
}

/// An answer as read from the answer file: one expression, or rows of expressions.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    One(String),
    Rows(Vec<Vec<String>>),
}

/// Errors of the grader: bad answer files (exit code 2 in the CLI).
#[derive(Debug, thiserror::Error)]
pub enum GradeError {
    #[error("{file}: unknown slot id '{id}' (the key has {known})")]
    UnknownSlot {
        file: String,
        id: String,
        known: String,
    },
    #[error("{file}: {item}: {rule}")]
    Malformed {
        file: String,
        item: String,
        rule: String,
    },
}

/// The verdict of one entry.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Equal normal forms (or an equal choice / number within tolerance).
    Correct,
    /// Not exactly equal but equal at every random point within the tolerance.
    CorrectNumeric,
    Wrong,
    /// The answer did not parse; `column` is 1-based.
    DidNotParse,
    Missing,
}

/// Feedback on one entry of a slot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EntryResult {
    /// `(row, column)`, 1-based, for matrix entries.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub entry: Option<(usize, usize)>,
    pub verdict: Verdict,
    pub message: String,
    /// The answer as given, in normal form when it parsed (for class statistics).
    #[serde(skip)]
    pub given: Option<String>,
}

/// Feedback on one slot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlotResult {
    pub id: String,
    /// Credit in [0, 1] (fraction of correct entries for matrices).
    pub score: f64,
    pub verdict: Verdict,
    pub entries: Vec<EntryResult>,
}

/// The graded answers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub slots: Vec<SlotResult>,
    pub score: f64,
    pub max_score: f64,
}

impl Report {
    /// A plain-text table: slot, verdict, score, message; then the total.
    pub fn table(&self) -> String {
        let w = self
            .slots
            .iter()
            .map(|s| s.id.len())
            .max()
            .unwrap_or(4)
            .max(4);
        let mut out = format!("{:w$}  {:16}  {:>5}  feedback\n", "slot", "result", "score");
        for s in &self.slots {
            let msg: Vec<String> = s
                .entries
                .iter()
                .filter(|e| !e.message.is_empty())
                .map(|e| match e.entry {
                    Some((r, c)) => format!("({r},{c}) {}", e.message),
                    None => e.message.clone(),
                })
                .collect();
            out.push_str(&format!(
                "{:w$}  {:16}  {:>5.2}  {}\n",
                s.id,
                verdict_text(&s.verdict),
                s.score,
                msg.join("; ")
            ));
        }
        out.push_str(&format!(
            "total: {:.2} / {} ({:.1} %)\n",
            self.score,
            self.max_score,
            if self.max_score > 0.0 {
                100.0 * self.score / self.max_score
            } else {
                0.0
            }
        ));
        out
    }
}

fn verdict_text(v: &Verdict) -> &'static str {
    match v {
        Verdict::Correct => "correct",
        Verdict::CorrectNumeric => "correct (numeric)",
        Verdict::Wrong => "wrong",
        Verdict::DidNotParse => "did not parse",
        Verdict::Missing => "missing",
    }
}

/// Reads an answer file: TOML (`.toml`) or JSON (any other extension), a map from slot id
/// to a string, a number, or an array (of rows, or of entries for a vector).
pub fn read_answers(file: &str, text: &str) -> Result<BTreeMap<String, Answer>, GradeError> {
    let malformed = |item: &str, rule: String| GradeError::Malformed {
        file: file.to_owned(),
        item: item.to_owned(),
        rule,
    };
    let value: serde_json::Value = if file.ends_with(".toml") {
        let t: toml::Table = toml::from_str(text)
            .map_err(|e| malformed("TOML", crate::robot::toml_error(text, &e)))?;
        serde_json::to_value(t).map_err(|e| malformed("TOML", e.to_string()))?
    } else {
        serde_json::from_str(text).map_err(|e| malformed("JSON", e.to_string()))?
    };
    let serde_json::Value::Object(map) = value else {
        return Err(malformed(
            "file",
            "expected a map from slot id to answer".into(),
        ));
    };
    let scalar = |id: &str, v: &serde_json::Value| -> Result<String, GradeError> {
        match v {
            serde_json::Value::String(s) => Ok(s.clone()),
            serde_json::Value::Number(n) => Ok(n.to_string()),
            serde_json::Value::Bool(b) => Ok(if *b { "yes" } else { "no" }.to_owned()),
            serde_json::Value::Null
            | serde_json::Value::Array(_)
            | serde_json::Value::Object(_) => Err(malformed(
                id,
                "expected an expression string, a number or an array of them".into(),
            )),
        }
    };
    let mut out = BTreeMap::new();
    for (id, v) in &map {
        let answer = match v {
            serde_json::Value::Array(items) => {
                let mut rows = Vec::new();
                for item in items {
                    match item {
                        serde_json::Value::Array(row) => rows.push(
                            row.iter()
                                .map(|x| scalar(id, x))
                                .collect::<Result<Vec<_>, _>>()?,
                        ),
                        x => rows.push(vec![scalar(id, x)?]),
                    }
                }
                Answer::Rows(rows)
            }
            v => Answer::One(scalar(id, v)?),
        };
        out.insert(id.clone(), answer);
    }
    Ok(out)
}

/// Largest `dof` of a key slot (the exercises use robots of a few joints; a huge
/// value would allocate huge evaluation points).
pub const MAX_KEY_DOF: usize = 64;
/// Largest number of rows or columns of a matrix slot.
pub const MAX_KEY_DIM: usize = 64;

/// Checks that a key read from a file is consistent before grading with it: matrix
/// shapes agree with their entries, `dof` and dimensions are bounded, tolerances and
/// numbers are finite. `file` names the key in errors.
pub fn validate_key(key: &Key, file: &str) -> Result<(), GradeError> {
    let bad = |id: &str, rule: String| GradeError::Malformed {
        file: file.to_owned(),
        item: format!("slot '{id}'"),
        rule,
    };
    let mut seen = BTreeSet::new();
    for slot in &key.slots {
        let id = slot.id.as_str();
        if !seen.insert(id) {
            return Err(bad(id, "appears twice".into()));
        }
        if slot.dof > MAX_KEY_DOF {
            return Err(bad(
                id,
                format!("dof {} is above the limit of {MAX_KEY_DOF}", slot.dof),
            ));
        }
        if !(slot.tolerance >= 0.0 && slot.tolerance.is_finite()) {
            return Err(bad(id, "tolerance must be a finite number >= 0".into()));
        }
        slot.expected
            .check(slot, key)
            .map_err(|rule| bad(id, rule))?;
    }
    Ok(())
}

/// Grades `answers` against `key`. Unknown slot ids are an error; missing ones get no
/// credit.
pub fn grade(
    key: &Key,
    answers: &BTreeMap<String, Answer>,
    file: &str,
) -> Result<Report, GradeError> {
    let ids: BTreeSet<&str> = key.slots.iter().map(|s| s.id.as_str()).collect();
    if let Some(id) = answers.keys().find(|id| !ids.contains(id.as_str())) {
        return Err(GradeError::UnknownSlot {
            file: file.to_owned(),
            id: id.clone(),
            known: format!(
                "{} slots, e.g. {}",
                ids.len(),
                ids.iter().take(3).cloned().collect::<Vec<_>>().join(", ")
            ),
        });
    }
    let mut slots = Vec::new();
    for slot in &key.slots {
        slots.push(slot.expected.grade_slot(slot, key, answers));
    }
    let score = slots.iter().map(|s| s.score).sum();
    Ok(Report {
        max_score: slots.len() as f64,
        slots,
        score,
    })
}

pub(crate) fn entry(verdict: Verdict, message: impl Into<String>) -> EntryResult {
    EntryResult {
        entry: None,
        verdict,
        message: message.into(),
        given: None,
    }
}

fn seed_of(id: &str) -> u64 {
    // FNV-1a: a deterministic seed per slot, so grading is reproducible.
    id.bytes().fold(0xcbf29ce484222325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    })
}
