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

use super::{Expected, Key, KeySlot};
use crate::symbolic::{Expr, Point, Symbol, parse};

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
            Expected::Coefficients { regressor, entries } => {
                let partner = key.slots.iter().find(|s| &s.id == regressor);
                match partner.map(|s| &s.expected) {
                    Some(Expected::Regressor {
                        coefficients, p, ..
                    }) if coefficients == id && *p == entries.len() => {}
                    _ => {
                        return Err(bad(
                            id,
                            format!(
                                "its regressor slot '{regressor}' is missing or does not name it back with {} coefficients",
                                entries.len()
                            ),
                        ));
                    }
                }
            }
            Expected::Regressor {
                coefficients,
                tau,
                p,
                entries,
            } => {
                if *p == 0 || *p > MAX_KEY_DIM || slot.dof == 0 {
                    return Err(bad(
                        id,
                        format!("p = {p} and dof = {} (1 to {MAX_KEY_DIM})", slot.dof),
                    ));
                }
                if tau.len() != slot.dof
                    || entries.len() != slot.dof
                    || entries.iter().any(|r| r.len() != *p)
                {
                    return Err(bad(
                        id,
                        format!(
                            "tau and the entries must have dof = {} rows of p = {p} entries",
                            slot.dof
                        ),
                    ));
                }
                if !key.slots.iter().any(|s| &s.id == coefficients) {
                    return Err(bad(
                        id,
                        format!("its coefficients slot '{coefficients}' is missing"),
                    ));
                }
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
        slots.push(match &slot.expected {
            // Graded with its regressor slot (found by validate_key; a key that was
            // not validated and lacks it gives no credit).
            Expected::Coefficients { regressor, .. } => {
                match key.slots.iter().find(|s| &s.id == regressor) {
                    Some(y) => grade_parametrization(y, slot, answers).0,
                    None => SlotResult {
                        id: slot.id.clone(),
                        score: 0.0,
                        verdict: Verdict::Wrong,
                        entries: vec![entry(Verdict::Wrong, "the key has no regressor slot")],
                    },
                }
            }
            Expected::Regressor { coefficients, .. } => {
                match key.slots.iter().find(|s| &s.id == coefficients) {
                    Some(a) => grade_parametrization(slot, a, answers).1,
                    None => SlotResult {
                        id: slot.id.clone(),
                        score: 0.0,
                        verdict: Verdict::Wrong,
                        entries: vec![entry(Verdict::Wrong, "the key has no coefficients slot")],
                    },
                }
            }
            _ => grade_slot(slot, answers.get(&slot.id)),
        });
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
        given: None,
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
    compare_expr_with(slot, key_text, answer, numerically_equal)
}

/// The feedback on an answer that does not parse: where and what was expected, or,
/// for an answer above the size budget, that it is too large (not a syntax error).
fn parse_feedback(e: &crate::symbolic::ParseError) -> String {
    if e.is_too_large() {
        format!(
            "is too large to check: {}",
            e.found.as_deref().unwrap_or("above the size budget")
        )
    } else {
        format!(
            "did not parse at column {}: expected {}",
            e.column, e.expected
        )
    }
}

/// [`compare_expr`] with the numeric comparison passed in (tests pass a broken one to
/// show that the class statistics and the practice pages depend on it).
pub fn compare_expr_with(
    slot: &KeySlot,
    key_text: &str,
    answer: &str,
    numeric: fn(&KeySlot, &Expr, &Expr) -> bool,
) -> EntryResult {
    let Ok(expected) = parse(key_text) else {
        return entry(Verdict::Wrong, "the key entry does not parse");
    };
    let got = match parse(answer) {
        Ok(e) => e,
        Err(e) => {
            let mut r = entry(Verdict::DidNotParse, parse_feedback(&e));
            r.given = Some(answer.trim().to_owned());
            return r;
        }
    };
    let mut r = compare_parsed(slot, &expected, &got, numeric);
    r.given = Some(got.to_text());
    r
}

fn compare_parsed(
    slot: &KeySlot,
    expected: &Expr,
    got: &Expr,
    numeric: fn(&KeySlot, &Expr, &Expr) -> bool,
) -> EntryResult {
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
    if numeric(slot, expected, got) {
        entry(
            Verdict::CorrectNumeric,
            "equal within the tolerance at random points",
        )
    } else {
        entry(Verdict::Wrong, hint(expected, got))
    }
}

/// Longest difference from the key shown in the feedback (characters of plain text).
pub const MAX_HINT_CHARS: usize = 60;

/// Feedback on a wrong symbolic answer: a sign or factor-of-two hint when the answer is
/// −1×, 2× or ½× the key, else the difference answer − key when it is short.
fn hint(expected: &Expr, got: &Expr) -> String {
    if got == &-expected {
        return "not equal to the key: check the sign (your answer is -1 times the key)".into();
    }
    let two = Expr::int(2);
    if expected.checked_mul(&two).is_ok_and(|e2| &e2 == got) {
        return "not equal to the key: a factor of 2 (your answer is twice the key)".into();
    }
    if got.checked_mul(&two).is_ok_and(|g2| &g2 == expected) {
        return "not equal to the key: a factor of 2 (your answer is half the key)".into();
    }
    let diff = got - expected;
    let text = diff.to_text();
    if diff.n_terms() <= 4 && text.chars().count() <= MAX_HINT_CHARS {
        format!("not equal to the key: off by {text}")
    } else {
        "not equal to the key".into()
    }
}

/// Whether `got` equals `expected` within the slot's relative tolerance at every point
/// of [`sample_points`]: |got − expected| ≤ tol · Σ|terms of expected| (the key's scale
/// at that point; its terms' magnitudes, so cancellation does not shrink it).
pub fn numerically_equal(slot: &KeySlot, expected: &Expr, got: &Expr) -> bool {
    for sp in sample_points(slot) {
        let p = sp.point();
        let (Ok(a), Ok(b)) = (expected.eval(&p), got.eval(&p)) else {
            return false;
        };
        let mut scale = expected.eval_magnitude(&p).unwrap_or(a.abs());
        if expected.is_constant() {
            // A number, like a number slot: relative, with a floor so a zero key
            // accepts a rounded zero.
            scale = scale.max(1e-3);
        }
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
                Err(e) => vec![entry(Verdict::DidNotParse, parse_feedback(&e))],
                Ok(e) => {
                    let mut r = number_entry(slot, *value, &e);
                    r.given = Some(e.to_text());
                    vec![r]
                }
            },
        },
        Expected::Choice { value, options } => match one(answer) {
            None => vec![entry(Verdict::Wrong, "expected one word")],
            Some(a) => {
                let a = a.trim().to_lowercase();
                if &a == value {
                    vec![entry(Verdict::Correct, "")]
                } else if options.contains(&a) {
                    // Feedback and a `given` for the class statistics, like any wrong
                    // answer (it was an empty message and never counted).
                    let mut r = entry(
                        Verdict::Wrong,
                        format!("'{a}' is not the answer: look at the argument again"),
                    );
                    r.given = Some(a.clone());
                    vec![r]
                } else {
                    vec![entry(
                        Verdict::DidNotParse,
                        format!("expected one of {}", options.join(", ")),
                    )]
                }
            }
        },
        Expected::Coefficients { .. } | Expected::Regressor { .. } => {
            vec![entry(Verdict::Wrong, "graded with its partner slot")]
        }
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
                None => {
                    let missing = want.difference(&set).count();
                    let extra = set.difference(&want).count();
                    let mut r = entry(
                        Verdict::Wrong,
                        format!(
                            "{missing} joint variable(s) of the set missing, {extra} given that do not belong"
                        ),
                    );
                    r.given = Some(if set.is_empty() {
                        "none".to_owned()
                    } else {
                        set.iter()
                            .map(|i| format!("q{i}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    });
                    vec![r]
                }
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

/// A numeric answer against the key `value`: correct within the slot's tolerance; else
/// the expected value, with a sign or factor-of-two hint.
fn number_entry(slot: &KeySlot, value: f64, e: &Expr) -> EntryResult {
    let num = |x: f64| crate::number::format(x, crate::number::Style::Fixed6);
    match e.eval(&Point::new(&[], &[], &[])) {
        Ok(v) if (v - value).abs() <= slot.tolerance => entry(Verdict::Correct, ""),
        Ok(v) => {
            let close = |x: f64| (x - value).abs() <= slot.tolerance;
            let why = if value != 0.0 && close(-v) {
                ": check the sign"
            } else if value != 0.0 && close(v / 2.0) {
                ": a factor of 2 (your answer is twice the key)"
            } else if value != 0.0 && close(2.0 * v) {
                ": a factor of 2 (your answer is half the key)"
            } else {
                ""
            };
            entry(
                Verdict::Wrong,
                format!(
                    "expected {} within {}, got {}{why}",
                    num(value),
                    num(slot.tolerance),
                    num(v)
                ),
            )
        }
        Err(_) => entry(Verdict::Wrong, "expected a number"),
    }
}

/// Grades a linear parametrization u = Y a: the answers to the coefficients slot
/// `a_slot` ([`Expected::Coefficients`], a list of p expressions) and the regressor slot
/// `y_slot` ([`Expected::Regressor`], N rows of p expressions), together. p is the
/// student's choice. Correct when, exactly ([`crate::regressor::check`]'s rules):
/// (i) Y a equals u = M q̈ + c + g of the key, (ii) a depends on parameters only and Y on
/// q, q̇, q̈ only, (iii) p is the minimal number of the key, (iv) the columns of Y are
/// linearly independent functions and the coefficients independent polynomials. Every
/// failing property gives one line of feedback on the Y slot. Both slots get the same
/// verdict; returns (a result, Y result). Sizes and products are bounded by
/// [`crate::symbolic::Budget::current`].
pub fn grade_parametrization(
    y_slot: &KeySlot,
    a_slot: &KeySlot,
    answers: &BTreeMap<String, Answer>,
) -> (SlotResult, SlotResult) {
    let (y_id, a_id) = (y_slot.id.clone(), a_slot.id.clone());
    let both = |verdict: Verdict, a_msg: String, y_entries: Vec<EntryResult>| {
        let score = if matches!(verdict, Verdict::Correct) {
            1.0
        } else {
            0.0
        };
        (
            SlotResult {
                id: a_id.clone(),
                score,
                verdict: verdict.clone(),
                entries: vec![entry(verdict.clone(), a_msg)],
            },
            SlotResult {
                id: y_id.clone(),
                score,
                verdict,
                entries: y_entries,
            },
        )
    };
    let Expected::Regressor { tau, p: p_min, .. } = &y_slot.expected else {
        return both(
            Verdict::Wrong,
            String::new(),
            vec![entry(Verdict::Wrong, "not a regressor slot")],
        );
    };
    let n = tau.len();
    let (Some(a_ans), Some(y_ans)) = (answers.get(&a_id), answers.get(&y_id)) else {
        let (a_missing, y_missing) = (!answers.contains_key(&a_id), !answers.contains_key(&y_id));
        let mut r = both(
            Verdict::Missing,
            "no answer".into(),
            vec![entry(Verdict::Missing, "no answer")],
        );
        if !a_missing {
            r.0.verdict = Verdict::Wrong;
            r.0.entries = vec![entry(
                Verdict::Wrong,
                format!("graded with {y_id}, which has no answer"),
            )];
        }
        if !y_missing {
            r.1.verdict = Verdict::Wrong;
            r.1.entries = vec![entry(
                Verdict::Wrong,
                format!("graded with {a_id}, which has no answer"),
            )];
        }
        return r;
    };
    let see = format!("graded with {y_id} (see there)");
    let wrong = |msg: String| {
        both(
            Verdict::Wrong,
            see.clone(),
            vec![entry(Verdict::Wrong, msg)],
        )
    };
    // Shapes: a is a list of p entries (one row, or p rows of one); Y has N rows of the
    // same length p (one row when N = 1).
    let a_texts: Vec<String> = match a_ans {
        Answer::One(s) => vec![s.clone()],
        Answer::Rows(r) if r.len() == 1 => r[0].clone(),
        Answer::Rows(r) if r.iter().all(|x| x.len() == 1) => {
            r.iter().map(|x| x[0].clone()).collect()
        }
        Answer::Rows(_) => {
            return wrong(format!(
                "{a_id} must be a list of p expressions (one row, or p rows of one entry)"
            ));
        }
    };
    let p = a_texts.len();
    if p == 0 || p > MAX_KEY_DIM {
        return wrong(format!(
            "{a_id} has {p} coefficients (1 to {} allowed)",
            MAX_KEY_DIM
        ));
    }
    let y_rows: Vec<Vec<String>> = match y_ans {
        Answer::One(s) => vec![vec![s.clone()]],
        Answer::Rows(r) => r.clone(),
    };
    if y_rows.len() != n || y_rows.iter().any(|r| r.len() != p) {
        return wrong(format!(
            "{y_id} must have {n} rows of p = {p} entries (as many as {a_id} has coefficients), got {} rows of {}",
            y_rows.len(),
            y_rows
                .iter()
                .map(|r| r.len().to_string())
                .collect::<Vec<_>>()
                .join("/")
        ));
    }
    // Parse everything (the parser applies the budget).
    let mut bad = Vec::new();
    let mut parse_at = |what: String, t: &str| match parse(t) {
        Ok(e) => e,
        Err(e) => {
            bad.push(format!("{what} {}", parse_feedback(&e)));
            Expr::zero()
        }
    };
    let a: Vec<Expr> = a_texts
        .iter()
        .enumerate()
        .map(|(j, t)| parse_at(format!("a_{}", j + 1), t))
        .collect();
    let mut y = nalgebra::DMatrix::from_element(n, p, Expr::zero());
    for (k, row) in y_rows.iter().enumerate() {
        for (j, t) in row.iter().enumerate() {
            y[(k, j)] = parse_at(format!("Y_{},{}", k + 1, j + 1), t);
        }
    }
    if !bad.is_empty() {
        bad.truncate(3);
        return both(
            Verdict::DidNotParse,
            see,
            vec![entry(Verdict::DidNotParse, bad.join("; "))],
        );
    }
    // The key's u (validated with the key, so it parses; a key entry that does not is
    // never graded against 0).
    let Ok(tau) = tau
        .iter()
        .map(|e| parse(&e.text))
        .collect::<Result<Vec<Expr>, _>>()
    else {
        return wrong("the key entry u does not parse".to_owned());
    };
    let lines = parametrization_faults(&tau, *p_min, &a, &y);
    if lines.is_empty() {
        return both(
            Verdict::Correct,
            String::new(),
            vec![entry(Verdict::Correct, "")],
        );
    }
    both(
        Verdict::Wrong,
        see,
        lines
            .into_iter()
            .map(|l| entry(Verdict::Wrong, l))
            .collect(),
    )
}

/// The properties (i)–(iv) of [`grade_parametrization`] that `a` (p) and `y` (N × p,
/// N = `tau.len()`) fail, one line each (empty: a valid minimal parametrization of `tau`
/// with `p_min` coefficients).
pub fn parametrization_faults(
    tau: &[Expr],
    p_min: usize,
    a: &[Expr],
    y: &nalgebra::DMatrix<Expr>,
) -> Vec<String> {
    use crate::regressor::check::{column_rows, rank};
    use crate::symbolic::Monomial;
    use num_rational::BigRational;
    let budget = crate::symbolic::Budget::current();
    // Every product is bounded before it runs (terms × terms at most 100 × the term
    // budget, the per-product work limit of the parser) and its result checked after.
    let mul = |x: &Expr, y: &Expr| -> Result<Expr, crate::symbolic::SymbolicError> {
        let work = x.n_terms() as u128 * y.n_terms() as u128;
        if work > 100 * budget.max_terms as u128 {
            return Err(crate::symbolic::SymbolicError::Budget {
                what: "the work of a product",
                size: work.to_string(),
                limit: 100 * budget.max_terms,
                flag: "max-terms",
            });
        }
        let r = x.checked_mul(y)?;
        budget.check(&r)?;
        Ok(r)
    };
    let (n, p) = (tau.len(), a.len());
    let mut lines = Vec::new();
    // (ii) the variables each side may use.
    let a_ok = match a.iter().enumerate().find_map(|(j, aj)| {
        aj.symbols()
            .into_iter()
            .find(|s| !matches!(s, Symbol::Param(_)))
            .map(|s| (j, s))
    }) {
        Some((j, s)) => {
            lines.push(format!(
                "a_{} depends on {}: the coefficients must depend on the robot's parameters only",
                j + 1,
                symbol_text(&s)
            ));
            false
        }
        None => true,
    };
    let mut y_ok = true;
    'find: for k in 0..n {
        for j in 0..p {
            if let Some(s) = y[(k, j)]
                .symbols()
                .into_iter()
                .find(|s| matches!(s, Symbol::Param(_)))
            {
                lines.push(format!(
                    "Y_{},{} depends on the parameter {}: Y must depend on q, qd, qdd only",
                    k + 1,
                    j + 1,
                    symbol_text(&s)
                ));
                y_ok = false;
                break 'find;
            }
        }
    }
    // (i) Y a = u exactly.
    let mut differ = Vec::new();
    for (k, tk) in tau.iter().enumerate() {
        let mut sum = Expr::zero();
        for (j, aj) in a.iter().enumerate() {
            match mul(&y[(k, j)], aj) {
                Ok(t) => sum += t,
                Err(e) => {
                    lines.push(format!("Y a: {e}"));
                    return lines;
                }
            }
            if let Err(e) = budget.check(&sum) {
                lines.push(format!("Y a: {e}"));
                return lines;
            }
        }
        if &sum != tk {
            differ.push(format!("u_{}", k + 1));
        }
    }
    if !differ.is_empty() {
        lines.push(format!(
            "Y a is not the model M qdd + c + g: it differs in {}",
            differ.join(", ")
        ));
    }
    // (iii) the number of coefficients.
    if p != p_min {
        lines.push(format!(
            "p = {p} coefficients, but the minimal number is {p_min}"
        ));
    }
    // (iv) independence, exactly (ranks of the coefficient vectors, as in
    // crate::regressor::check).
    if y_ok {
        let r = rank(&column_rows(y));
        if r < p {
            lines.push(format!(
                "the {p} columns of Y are linearly dependent (rank {r}): fewer coefficients suffice"
            ));
        }
    }
    if a_ok {
        let rows_a: Vec<BTreeMap<Monomial, BigRational>> = a
            .iter()
            .map(|aj| aj.monomials().into_iter().collect())
            .collect();
        let r = rank(&rows_a);
        if r < p {
            lines.push(format!(
                "the {p} coefficients are linearly dependent polynomials (rank {r}): fewer coefficients suffice"
            ));
        }
    }
    lines
}

fn symbol_text(s: &Symbol) -> String {
    match s {
        Symbol::Param(n) => n.clone(),
        Symbol::Q(i) => format!("q{i}"),
        Symbol::Qd(i) => format!("qd{i}"),
        Symbol::Qdd(i) => format!("qdd{i}"),
    }
}

/// Largest number of answer files graded in one class run.
pub const MAX_CLASS_FILES: usize = 10_000;
/// Largest answer file of a class run (bytes); a bigger one is reported as malformed.
pub const MAX_ANSWER_BYTES: u64 = 1 << 20;

/// One student's answer file in a class run.
#[derive(Debug, Clone, PartialEq)]
pub struct Submission {
    /// The student: the file name without its extension (the whole file name when two
    /// files share a stem).
    pub student: String,
    /// The file name.
    pub file: String,
    /// The report, or the one-line reason the file could not be graded.
    pub outcome: Result<Report, String>,
}

/// The result of grading a whole class against one key ([`grade_class`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ClassReport {
    pub seed: u64,
    /// Slot ids with the exercise each belongs to (`e3` for `e3-M`), in key order.
    pub slots: Vec<(String, String)>,
    pub submissions: Vec<Submission>,
    /// Files of the folder that are not answer files (neither `.toml` nor `.json`).
    pub skipped: Vec<String>,
}

/// The exercise of a slot id: the part before the first `-` (`e3-M` → `e3`).
pub fn exercise_of(slot_id: &str) -> &str {
    slot_id.split('-').next().unwrap_or(slot_id)
}

/// Grades every answer file of a class: `files` are `(file name, contents)` (contents
/// `Err` when the file could not be read), graded in the order given. A malformed file
/// is recorded with its reason, never fatal.
pub fn grade_class(
    key: &Key,
    files: &[(String, Result<String, String>)],
    skipped: Vec<String>,
) -> ClassReport {
    let stem = |f: &str| -> String {
        match f.rsplit_once('.') {
            Some((s, _)) if !s.is_empty() => s.to_owned(),
            _ => f.to_owned(),
        }
    };
    let names: Vec<String> = files.iter().map(|(f, _)| f.clone()).collect();
    let students = student_names(&names, stem);
    let submissions = files
        .iter()
        .zip(students)
        .map(|((file, text), student)| Submission {
            student,
            file: file.clone(),
            outcome: grade_text(key, file, text.clone()),
        })
        .collect();
    class_report(key, submissions, skipped)
}

/// [`grade_class`] reading each file only when it is graded (`read` gives its contents
/// or the one-line reason it could not be read): one answer file is in memory at a
/// time, so a class of 3 000 files of 1 MB needs a few MB, not 3 GB.
pub fn grade_class_with(
    key: &Key,
    names: &[String],
    mut read: impl FnMut(&str) -> Result<String, String>,
    skipped: Vec<String>,
) -> ClassReport {
    let stem = |f: &str| -> String {
        match f.rsplit_once('.') {
            Some((s, _)) if !s.is_empty() => s.to_owned(),
            _ => f.to_owned(),
        }
    };
    let students = student_names(names, stem);
    let submissions = names
        .iter()
        .zip(students)
        .map(|(file, student)| {
            let outcome = grade_text(key, file, read(file));
            Submission {
                student,
                file: file.clone(),
                outcome,
            }
        })
        .collect();
    class_report(key, submissions, skipped)
}

/// Longest answer kept, in characters, for the class statistics (the most common wrong
/// answers): a longer one is cut (with `…`), so a class of huge answers stays small.
const MAX_KEPT_ANSWER: usize = 200;

fn grade_text(key: &Key, file: &str, text: Result<String, String>) -> Result<Report, String> {
    let mut report = text.and_then(|text| {
        read_answers(file, &text)
            .and_then(|a| grade(key, &a, file))
            .map_err(|e| e.to_string())
    })?;
    for slot in &mut report.slots {
        for e in &mut slot.entries {
            if let Some(g) = &mut e.given
                && g.chars().count() > MAX_KEPT_ANSWER
            {
                *g = g.chars().take(MAX_KEPT_ANSWER).collect::<String>() + "…";
            }
        }
    }
    Ok(report)
}

/// The student of each file: its stem (`alice` for `alice.toml`), or its whole name
/// when another file has the same stem, or when that name is some other file's student
/// (`a.json` next to `a.toml` and `a.json.toml`): names are unique, so no feedback
/// file is written twice.
fn student_names(files: &[String], stem: impl Fn(&str) -> String) -> Vec<String> {
    let mut names: Vec<String> = files.iter().map(|f| stem(f)).collect();
    loop {
        let mut count: BTreeMap<String, usize> = BTreeMap::new();
        for n in &names {
            *count.entry(feedback_file(n)).or_default() += 1;
        }
        let mut changed = false;
        for (n, f) in names.iter_mut().zip(files) {
            if count[&feedback_file(n)] > 1 && n != f {
                *n = f.clone();
                changed = true;
            }
        }
        if !changed {
            return names;
        }
    }
}

/// The feedback file of a student, `feedback-<student>.txt`, with the name cut to 120
/// bytes and a hash of the whole name appended when longer (a file name has at most
/// 255 bytes; a 250-character answer file must not fail the whole class).
pub fn feedback_file(student: &str) -> String {
    const KEEP: usize = 120;
    if student.len() <= KEEP {
        return format!("feedback-{student}.txt");
    }
    let mut cut = KEEP;
    while !student.is_char_boundary(cut) {
        cut -= 1;
    }
    // FNV-1a, 64 bits: deterministic across runs and platforms.
    let hash = student.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    format!("feedback-{}-{hash:016x}.txt", &student[..cut])
}

fn class_report(key: &Key, submissions: Vec<Submission>, skipped: Vec<String>) -> ClassReport {
    ClassReport {
        seed: key.seed,
        slots: key
            .slots
            .iter()
            .map(|s| (s.id.clone(), exercise_of(&s.id).to_owned()))
            .collect(),
        submissions,
        skipped,
    }
}

/// A CSV field: quoted when it holds a comma, a semicolon or a tab (the separators of
/// other spreadsheet locales: `x;=1+1;` read with `;` would start a formula), a quote
/// or a line break; a leading `=`, `+`, `-`, `@` (a spreadsheet formula) is prefixed
/// with `'`.
pub fn csv_field(s: &str) -> String {
    let s = if s.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{s}")
    } else {
        s.to_owned()
    };
    if s.contains([',', ';', '\t', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

/// Text for a Markdown table cell: Markdown-escaped, `|`, `*`, `_`, `[`, `]`, `` ` ``
/// and `#` backslash-escaped, line breaks as spaces.
fn md_cell(s: &str) -> String {
    let mut out = String::new();
    for c in crate::page::prose::escape_markdown(s).chars() {
        match c {
            '|' | '*' | '_' | '[' | ']' | '`' | '#' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// An answer as a Markdown code span inside a table cell (at most 40 characters).
fn md_code(s: &str) -> String {
    let mut t: String = s
        .chars()
        .map(|c| match c {
            '`' => '\'',
            c if c.is_control() => ' ',
            c => c,
        })
        .take(40)
        .collect();
    if s.chars().count() > 40 {
        t.push('…');
    }
    format!("`{}`", t.replace('|', "\\|"))
}

fn score_text(x: f64) -> String {
    format!("{x:.2}")
}

impl ClassReport {
    /// The exercises, in key order, each once.
    pub fn exercises(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for (_, e) in &self.slots {
            if !out.contains(&e.as_str()) {
                out.push(e);
            }
        }
        out
    }

    /// Score of one exercise in a report (sum of its slots' credit).
    fn exercise_score(&self, report: &Report, exercise: &str) -> f64 {
        report
            .slots
            .iter()
            .filter(|s| exercise_of(&s.id) == exercise)
            .map(|s| s.score)
            .sum()
    }

    /// `grades.csv`: `student,file,status,<exercise>...,total,max`, one row per file;
    /// a malformed file has status `malformed` and empty scores.
    pub fn csv(&self) -> String {
        let ex = self.exercises();
        let mut out = String::from("student,file,status");
        for e in &ex {
            out.push(',');
            out.push_str(&csv_field(e));
        }
        out.push_str(",total,max\n");
        for s in &self.submissions {
            out.push_str(&csv_field(&s.student));
            out.push(',');
            out.push_str(&csv_field(&s.file));
            match &s.outcome {
                Ok(r) => {
                    out.push_str(",graded");
                    for e in &ex {
                        out.push(',');
                        out.push_str(&score_text(self.exercise_score(r, e)));
                    }
                    out.push_str(&format!(
                        ",{},{}\n",
                        score_text(r.score),
                        score_text(r.max_score)
                    ));
                }
                Err(_) => {
                    out.push_str(",malformed");
                    out.push_str(&",".repeat(ex.len() + 2));
                    out.push('\n');
                }
            }
        }
        out
    }

    /// `summary.md`: the scores table, per-slot statistics (right / wrong / did not
    /// parse / missing, the three most common wrong answers in normal form), the
    /// malformed and the skipped files.
    pub fn summary_md(&self) -> String {
        let ex = self.exercises();
        let graded: Vec<(&Submission, &Report)> = self
            .submissions
            .iter()
            .filter_map(|s| s.outcome.as_ref().ok().map(|r| (s, r)))
            .collect();
        let malformed: Vec<(&Submission, &String)> = self
            .submissions
            .iter()
            .filter_map(|s| s.outcome.as_ref().err().map(|e| (s, e)))
            .collect();
        let max = self.slots.len() as f64;
        let mut out = format!("# Class results (key seed {})\n\n", self.seed);
        out.push_str(&format!(
            "{} answer files: {} graded, {} malformed.",
            self.submissions.len(),
            graded.len(),
            malformed.len()
        ));
        if !graded.is_empty() {
            let mean = graded.iter().map(|(_, r)| r.score).sum::<f64>() / graded.len() as f64;
            out.push_str(&format!(
                " Mean total {} / {}.",
                score_text(mean),
                score_text(max)
            ));
        }
        out.push_str("\n\n## Scores\n\n| student |");
        for e in &ex {
            out.push_str(&format!(" {} |", md_cell(e)));
        }
        out.push_str(" total |\n|---|");
        out.push_str(&"---:|".repeat(ex.len() + 1));
        out.push('\n');
        for (s, r) in &graded {
            out.push_str(&format!("| {} |", md_cell(&s.student)));
            for e in &ex {
                out.push_str(&format!(" {} |", score_text(self.exercise_score(r, e))));
            }
            out.push_str(&format!(" {} |\n", score_text(r.score)));
        }
        out.push_str("\n## Per slot\n\n");
        out.push_str("| slot | correct | wrong | did not parse | missing | most common wrong answers |\n|---|---:|---:|---:|---:|---|\n");
        for (k, (id, _)) in self.slots.iter().enumerate() {
            let mut counts = [0usize; 4];
            let mut wrong: BTreeMap<(String, String), usize> = BTreeMap::new();
            for (_, r) in &graded {
                let Some(slot) = r.slots.get(k) else { continue };
                let i = match slot.verdict {
                    Verdict::Correct | Verdict::CorrectNumeric => 0,
                    Verdict::Wrong => 1,
                    Verdict::DidNotParse => 2,
                    Verdict::Missing => 3,
                };
                counts[i] += 1;
                for e in &slot.entries {
                    if let (Verdict::Wrong | Verdict::DidNotParse, Some(g)) = (&e.verdict, &e.given)
                    {
                        let at = e
                            .entry
                            .map(|(r, c)| format!("({r},{c}) "))
                            .unwrap_or_default();
                        *wrong.entry((at, g.clone())).or_default() += 1;
                    }
                }
            }
            let mut common: Vec<((String, String), usize)> = wrong.into_iter().collect();
            common.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
            let common: Vec<String> = common
                .iter()
                .take(3)
                .map(|((at, g), n)| format!("{at}{} ×{n}", md_code(g)))
                .collect();
            out.push_str(&format!(
                "| {} | {} / {} | {} | {} | {} | {} |\n",
                md_code(id),
                counts[0],
                graded.len(),
                counts[1],
                counts[2],
                counts[3],
                common.join("; ")
            ));
        }
        if !malformed.is_empty() {
            out.push_str("\n## Malformed files (not graded)\n\n");
            for (s, e) in &malformed {
                out.push_str(&format!("- {}: {}\n", md_code(&s.file), md_cell(e)));
            }
        }
        if !self.skipped.is_empty() {
            out.push_str("\n## Skipped files (neither .toml nor .json)\n\n");
            for f in &self.skipped {
                out.push_str(&format!("- {}\n", md_code(f)));
            }
        }
        out
    }

    /// The feedback of one student, plain text: the graded table, or why the file could
    /// not be graded.
    pub fn feedback(&self, s: &Submission) -> String {
        let head = format!(
            "Feedback for {} ({}), exercise sheet {}\n\n",
            s.student, s.file, self.seed
        );
        match &s.outcome {
            Ok(r) => head + &r.table(),
            Err(e) => format!(
                "{head}Your answer file could not be graded: {e}\nFix it and hand it in again.\n"
            ),
        }
    }

    /// The files of the report folder: `grades.csv`, `summary.md` and
    /// `feedback-<student>.txt` per student.
    pub fn files(&self) -> Vec<(String, String)> {
        let mut out = vec![
            ("grades.csv".to_owned(), self.csv()),
            ("summary.md".to_owned(), self.summary_md()),
        ];
        for s in &self.submissions {
            out.push((feedback_file(&s.student), self.feedback(s)));
        }
        out
    }
}
