//! Grading a linear parametrization u = Y a, the coefficients and the regressor together.

use std::collections::BTreeMap;

use super::answer::parse_feedback;
use super::{Answer, EntryResult, MAX_KEY_DIM, SlotResult, Verdict, entry};
use crate::exercise::{Expected, KeySlot};
use crate::symbolic::{Expr, Symbol, parse};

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

pub(super) fn symbol_text(s: &Symbol) -> String {
    match s {
        Symbol::Param(n) => n.clone(),
        Symbol::Q(i) => format!("q{i}"),
        Symbol::Qd(i) => format!("qd{i}"),
        Symbol::Qdd(i) => format!("qdd{i}"),
    }
}
