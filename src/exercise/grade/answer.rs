//! Grading one answer slot: expressions, matrices, numbers, choices and joint sets.

use std::collections::BTreeSet;

use super::parametrization::symbol_text;
use super::{Answer, EntryResult, SlotResult, Verdict, entry, sample_points};
use crate::exercise::{Entry, KeySlot};
use crate::symbolic::{Expr, Point, Symbol, parse};

/// Compares one symbolic answer with the key text.
pub fn compare_expr(slot: &KeySlot, key_text: &str, answer: &str) -> EntryResult {
    compare_expr_with(slot, key_text, answer, numerically_equal)
}

/// The feedback on an answer that does not parse: where and what was expected, or,
/// for an answer above the size budget, that it is too large (not a syntax error).
pub(super) fn parse_feedback(e: &crate::symbolic::ParseError) -> String {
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

pub(crate) fn grade_slot(slot: &KeySlot, answer: Option<&Answer>) -> SlotResult {
    let Some(answer) = answer else {
        return SlotResult {
            id: slot.id.clone(),
            score: 0.0,
            verdict: Verdict::Missing,
            entries: vec![entry(Verdict::Missing, "no answer")],
        };
    };
    let entries = slot.expected.grade_entries(slot, answer);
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

/// The one expression of an answer (a 1×1 array counts as one).
fn one(a: &Answer) -> Option<String> {
    match a {
        Answer::One(s) => Some(s.clone()),
        Answer::Rows(r) if r.len() == 1 && r[0].len() == 1 => Some(r[0][0].clone()),
        Answer::Rows(_) => None,
    }
}

/// An expression slot: one expression, compared with the key `text`.
pub(crate) fn expr_entries(slot: &KeySlot, text: &str, answer: &Answer) -> Vec<EntryResult> {
    match one(answer) {
        Some(a) => vec![compare_expr(slot, text, &a)],
        None => vec![entry(
            Verdict::Wrong,
            "expected one expression, got an array",
        )],
    }
}

/// A matrix slot: `rows × cols` expressions (a vector may be written as one row),
/// each compared with its key entry.
pub(crate) fn matrix_entries(
    slot: &KeySlot,
    rows: usize,
    cols: usize,
    entries: &[Vec<Entry>],
    answer: &Answer,
) -> Vec<EntryResult> {
    let got: Option<Vec<Vec<String>>> = match answer {
        Answer::Rows(r) if r.len() == rows && r.iter().all(|x| x.len() == cols) => Some(r.clone()),
        // A vector written as one row.
        Answer::Rows(r) if cols == 1 && r.len() == 1 && r[0].len() == rows => {
            Some(r[0].iter().map(|x| vec![x.clone()]).collect())
        }
        Answer::One(s) if rows == 1 && cols == 1 => Some(vec![vec![s.clone()]]),
        Answer::Rows(_) | Answer::One(_) => None,
    };
    match got {
        None => vec![entry(
            Verdict::Wrong,
            format!("expected a {rows}x{cols} array (rows of entries)"),
        )],
        Some(got) => {
            let mut out = Vec::new();
            for r in 0..rows {
                for c in 0..cols {
                    let mut e = compare_expr(slot, &entries[r][c].text, &got[r][c]);
                    e.entry = Some((r + 1, c + 1));
                    out.push(e);
                }
            }
            out
        }
    }
}

/// A number slot: one constant within the slot's absolute tolerance of `value`.
pub(crate) fn number_entries(slot: &KeySlot, value: f64, answer: &Answer) -> Vec<EntryResult> {
    match one(answer) {
        None => vec![entry(Verdict::Wrong, "expected one number")],
        Some(a) => match parse(&a) {
            Err(e) => vec![entry(Verdict::DidNotParse, parse_feedback(&e))],
            Ok(e) => {
                let mut r = number_entry(slot, value, &e);
                r.given = Some(e.to_text());
                vec![r]
            }
        },
    }
}

/// A choice slot: one of `options`, case-insensitive.
pub(crate) fn choice_entries(value: &str, options: &[String], answer: &Answer) -> Vec<EntryResult> {
    match one(answer) {
        None => vec![entry(Verdict::Wrong, "expected one word")],
        Some(a) => {
            let a = a.trim().to_lowercase();
            if a == value {
                vec![entry(Verdict::Correct, "")]
            } else if options.contains(&a) {
                // Feedback and a `given` for the class statistics, like any wrong
                // answer.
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
    }
}

/// A joint-set slot: `q2, q3` in any order, or `none`.
pub(crate) fn joints_entries(joints: &[u32], answer: &Answer) -> Vec<EntryResult> {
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
