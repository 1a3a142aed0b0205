//! Checking students' answers against a key.
//!
//! Rules, per slot kind:
//! * symbolic (expressions and matrix entries): the answer is parsed with
//!   [`crate::symbolic::parse`]; equal normal forms are correct ("exact"). An answer that
//!   parses, uses only the slot's parameters and q_i, q̇_i (i ≤ n), but is not exactly
//!   equal is compared numerically at [`GRADE_POINTS`] random points with the slot's
//!   relative tolerance ("numeric"): this accepts coefficients written as decimals
//!   rounded to 7 significant digits (e.g. 0.3333333 for 1/3). Matrices get credit per
//!   entry.
//! * numbers: the answer must parse to a constant within the slot's absolute tolerance.
//! * yes/no choices: case-insensitive; joint sets: `q2, q3` in any order, or `none`.

use std::collections::{BTreeMap, BTreeSet};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::{Expected, Key, KeySlot};
use crate::symbolic::{Expr, Point, Symbol, parse};

/// Random points of the numeric comparison of a symbolic answer.
pub const GRADE_POINTS: usize = 6;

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
        let t: toml::Table =
            toml::from_str(text).map_err(|e| malformed("TOML", e.message().to_owned()))?;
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
        match &slot.expected {
            Expected::Matrix {
                rows,
                cols,
                entries,
            } => {
                if *rows == 0 || *cols == 0 || *rows > MAX_KEY_DIM || *cols > MAX_KEY_DIM {
                    return Err(bad(
                        id,
                        format!("a {rows}x{cols} matrix (1 to {MAX_KEY_DIM} rows and columns)"),
                    ));
                }
                if entries.len() != *rows || entries.iter().any(|r| r.len() != *cols) {
                    return Err(bad(
                        id,
                        format!("entries do not form the declared {rows}x{cols} matrix"),
                    ));
                }
            }
            Expected::Number { value, .. } if !value.is_finite() => {
                return Err(bad(id, "value must be a finite number".into()));
            }
            _ => {}
        }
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
        slots.push(grade_slot(slot, answers.get(&slot.id)));
    }
    let score = slots.iter().map(|s| s.score).sum();
    Ok(Report {
        max_score: slots.len() as f64,
        slots,
        score,
    })
}

fn entry(verdict: Verdict, message: impl Into<String>) -> EntryResult {
    EntryResult {
        entry: None,
        verdict,
        message: message.into(),
    }
}

fn seed_of(id: &str) -> u64 {
    // FNV-1a: a deterministic seed per slot, so grading is reproducible.
    id.bytes().fold(0xcbf29ce484222325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    })
}

/// Compares one symbolic answer with the key text.
pub fn compare_expr(slot: &KeySlot, key_text: &str, answer: &str) -> EntryResult {
    let Ok(expected) = parse(key_text) else {
        return entry(Verdict::Wrong, "the key entry does not parse");
    };
    let got = match parse(answer) {
        Ok(e) => e,
        Err(e) => {
            return entry(
                Verdict::DidNotParse,
                format!(
                    "did not parse at column {}: expected {}",
                    e.column, e.expected
                ),
            );
        }
    };
    if got == expected {
        return entry(Verdict::Correct, "");
    }
    let allowed: BTreeSet<&str> = slot.symbols.iter().map(String::as_str).collect();
    for s in got.symbols() {
        let ok = match &s {
            Symbol::Param(name) => allowed.contains(name.as_str()),
            Symbol::Q(i) | Symbol::Qd(i) => (*i as usize) <= slot.dof.max(1) && slot.dof > 0,
            Symbol::Qdd(_) => false,
        };
        if !ok {
            return entry(
                Verdict::Wrong,
                format!("unexpected symbol {}", symbol_text(&s)),
            );
        }
    }
    if numerically_equal(slot, &expected, &got) {
        entry(
            Verdict::CorrectNumeric,
            "equal within the tolerance at random points",
        )
    } else {
        entry(Verdict::Wrong, "not equal to the key")
    }
}

fn numerically_equal(slot: &KeySlot, expected: &Expr, got: &Expr) -> bool {
    let mut rng = ChaCha8Rng::seed_from_u64(seed_of(&slot.id));
    let n = slot.dof;
    for _ in 0..GRADE_POINTS {
        let (q, qd) = crate::lagrange::sample::random_state(n, &mut rng);
        let mut p = Point::new(&q, &qd, &vec![0.0; n]);
        for s in &slot.symbols {
            p = p.with_param(s, rng.random_range(crate::lagrange::sample::PARAM_RANGE));
        }
        let (Ok(a), Ok(b)) = (expected.eval(&p), got.eval(&p)) else {
            return false;
        };
        let scale = 1.0 + expected.eval_magnitude(&p).unwrap_or(a.abs());
        let err = (a - b).abs();
        if err.is_nan() || err > slot.tolerance * scale {
            return false;
        }
    }
    true
}

fn grade_slot(slot: &KeySlot, answer: Option<&Answer>) -> SlotResult {
    let Some(answer) = answer else {
        return SlotResult {
            id: slot.id.clone(),
            score: 0.0,
            verdict: Verdict::Missing,
            entries: vec![entry(Verdict::Missing, "no answer")],
        };
    };
    let one = |a: &Answer| match a {
        Answer::One(s) => Some(s.clone()),
        Answer::Rows(r) if r.len() == 1 && r[0].len() == 1 => Some(r[0][0].clone()),
        Answer::Rows(_) => None,
    };
    let entries = match &slot.expected {
        Expected::Expr { text, .. } => match one(answer) {
            Some(a) => vec![compare_expr(slot, text, &a)],
            None => vec![entry(
                Verdict::Wrong,
                "expected one expression, got an array",
            )],
        },
        Expected::Matrix {
            rows,
            cols,
            entries,
        } => {
            let got: Option<Vec<Vec<String>>> = match answer {
                Answer::Rows(r) if r.len() == *rows && r.iter().all(|x| x.len() == *cols) => {
                    Some(r.clone())
                }
                // A vector written as one row.
                Answer::Rows(r) if *cols == 1 && r.len() == 1 && r[0].len() == *rows => {
                    Some(r[0].iter().map(|x| vec![x.clone()]).collect())
                }
                Answer::One(s) if *rows == 1 && *cols == 1 => Some(vec![vec![s.clone()]]),
                Answer::Rows(_) | Answer::One(_) => None,
            };
            match got {
                None => vec![entry(
                    Verdict::Wrong,
                    format!("expected a {rows}x{cols} array (rows of entries)"),
                )],
                Some(got) => {
                    let mut out = Vec::new();
                    for r in 0..*rows {
                        for c in 0..*cols {
                            let mut e = compare_expr(slot, &entries[r][c].text, &got[r][c]);
                            e.entry = Some((r + 1, c + 1));
                            out.push(e);
                        }
                    }
                    out
                }
            }
        }
        Expected::Number { value, .. } => match one(answer) {
            None => vec![entry(Verdict::Wrong, "expected one number")],
            Some(a) => match parse(&a) {
                Err(e) => vec![entry(
                    Verdict::DidNotParse,
                    format!(
                        "did not parse at column {}: expected {}",
                        e.column, e.expected
                    ),
                )],
                Ok(e) => match e.eval(&Point::new(&[], &[], &[])) {
                    Ok(v) if (v - value).abs() <= slot.tolerance => {
                        vec![entry(Verdict::Correct, "")]
                    }
                    Ok(v) => vec![entry(
                        Verdict::Wrong,
                        format!(
                            "off by {} (tolerance {})",
                            crate::page::tex::num(v - value),
                            crate::page::tex::num(slot.tolerance)
                        ),
                    )],
                    Err(_) => vec![entry(Verdict::Wrong, "expected a number")],
                },
            },
        },
        Expected::Choice { value, options } => match one(answer) {
            None => vec![entry(Verdict::Wrong, "expected one word")],
            Some(a) => {
                let a = a.trim().to_lowercase();
                if &a == value {
                    vec![entry(Verdict::Correct, "")]
                } else if options.contains(&a) {
                    vec![entry(Verdict::Wrong, "")]
                } else {
                    vec![entry(
                        Verdict::DidNotParse,
                        format!("expected one of {}", options.join(", ")),
                    )]
                }
            }
        },
        Expected::Joints { joints, .. } => {
            let items: Vec<String> = match answer {
                Answer::One(s) => s
                    .split(',')
                    .map(|x| x.trim().to_owned())
                    .filter(|x| !x.is_empty())
                    .collect(),
                Answer::Rows(r) => r.iter().flatten().map(|x| x.trim().to_owned()).collect(),
            };
            let mut set = BTreeSet::new();
            let mut bad = None;
            for it in &items {
                if it.eq_ignore_ascii_case("none") {
                    continue;
                }
                match it.strip_prefix('q').and_then(|d| d.parse::<u32>().ok()) {
                    Some(i) => {
                        set.insert(i);
                    }
                    None => bad = Some(it.clone()),
                }
            }
            let want: BTreeSet<u32> = joints.iter().copied().collect();
            match bad {
                Some(b) => vec![entry(
                    Verdict::DidNotParse,
                    format!("'{b}' is not a joint variable q<i>"),
                )],
                None if set == want => vec![entry(Verdict::Correct, "")],
                None => vec![entry(Verdict::Wrong, "")],
            }
        }
    };
    let good = entries
        .iter()
        .filter(|e| matches!(e.verdict, Verdict::Correct | Verdict::CorrectNumeric))
        .count();
    let score = good as f64 / entries.len().max(1) as f64;
    let verdict = if good == entries.len() {
        if entries.iter().any(|e| e.verdict == Verdict::CorrectNumeric) {
            Verdict::CorrectNumeric
        } else {
            Verdict::Correct
        }
    } else if entries.iter().any(|e| e.verdict == Verdict::DidNotParse) {
        Verdict::DidNotParse
    } else {
        Verdict::Wrong
    };
    SlotResult {
        id: slot.id.clone(),
        score,
        verdict,
        entries,
    }
}

fn symbol_text(s: &Symbol) -> String {
    match s {
        Symbol::Param(n) => n.clone(),
        Symbol::Q(i) => format!("q{i}"),
        Symbol::Qd(i) => format!("qd{i}"),
        Symbol::Qdd(i) => format!("qdd{i}"),
    }
}
