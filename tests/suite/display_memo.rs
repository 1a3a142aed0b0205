//! The memo of the display pass (`DisplayTree::with_memo`, issue 11's speed part): inside
//! a scope every distinct value is displayed and checked once, and a hit must give the
//! form of that very value. The checker below compares every memoized form with the
//! form computed afresh and with the value itself (parse-back); a deliberately wrong
//! memo, keyed by the number of terms instead of the value, is caught by it.

use crate::common::proptest_config;
use crate::common::symbolic_strategies;

use std::collections::HashMap;

use dynbook::symbolic::{DisplayTree, Expr, parse};
use proptest::prelude::*;
use symbolic_strategies::expr;

/// Displays `values` in order (with repetitions) through `display` and checks every
/// form: it parses back to its own value and equals the form computed without a memo.
fn check_forms(
    values: &[Expr],
    mut display: impl FnMut(&Expr) -> Option<DisplayTree>,
) -> Result<(), String> {
    for v in values {
        let got = display(v);
        let fresh = v.display_bounded().map_err(|e| e.to_string())?;
        if got != fresh {
            return Err(format!(
                "{}: memo gave {got:?}, afresh {fresh:?}",
                v.to_text()
            ));
        }
        if let Some(t) = got {
            let back = parse(&t.to_text()).map_err(|e| e.to_string())?;
            if back != *v {
                return Err(format!("{}: printed as {}", v.to_text(), t.to_text()));
            }
        }
    }
    Ok(())
}

/// The real memo: `display_bounded` inside the scope.
fn memoized(v: &Expr) -> Option<DisplayTree> {
    v.display_bounded().unwrap()
}

/// A value and a multiple of it repeated: the same number of terms, different values.
fn values(e: &Expr) -> Vec<Expr> {
    let twice = e * &Expr::int(2);
    let shifted = e + &Expr::param("m2");
    vec![
        e.clone(),
        twice.clone(),
        e.clone(),
        shifted.clone(),
        twice,
        shifted,
    ]
}

proptest! {
    #![proptest_config(proptest_config::config("display-memo", 48))]

    /// Inside a memo scope every value gets its own, checked form.
    #[test]
    fn memo_gives_the_form_of_each_value(e in expr()) {
        let vs = values(&e);
        let r = DisplayTree::with_memo(|| check_forms(&vs, memoized));
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }
}

/// A wrong memo (keyed by the number of terms, so `2e` gets the form of `e`) is caught
/// by the same checker that passes the real one.
#[test]
fn a_memo_keyed_by_size_is_caught() {
    let e = parse("m2*d_c2*cos(q2) + I_c2zz").unwrap();
    let vs = values(&e);
    let mut wrong: HashMap<usize, Option<DisplayTree>> = HashMap::new();
    let r = check_forms(&vs, |v| {
        wrong
            .entry(v.n_terms())
            .or_insert_with(|| v.display_bounded().unwrap())
            .clone()
    });
    assert!(r.is_err(), "a wrong memo passed the check");
    assert!(DisplayTree::with_memo(|| check_forms(&vs, memoized)).is_ok());
}

/// The scope holds each distinct value once, shares an outer scope when nested, keeps
/// no value above the display bound (those print in the plain form) and closes when
/// it returns.
#[test]
fn memo_scope_counts_distinct_values_and_closes() {
    assert_eq!(DisplayTree::memo_len(), None);
    let a = parse("m2*cos(q2)^2 + m2*sin(q2)^2*cos(q3)").unwrap();
    let b = parse("I_c2zz + m2*d_c2^2").unwrap();
    let big: Expr = (1..=70)
        .map(|k| Expr::param("m1") * Expr::q(1).pow(k))
        .sum();
    assert!(big.n_terms() > 64);
    DisplayTree::with_memo(|| {
        assert_eq!(DisplayTree::memo_len(), Some(0));
        for v in [&a, &b, &a, &big, &b] {
            let _ = v.display_bounded().unwrap();
        }
        assert_eq!(DisplayTree::memo_len(), Some(2));
        DisplayTree::with_memo(|| {
            let _ = a.display_bounded().unwrap();
            assert_eq!(
                DisplayTree::memo_len(),
                Some(2),
                "nested scopes share the memo"
            );
        });
        assert_eq!(
            DisplayTree::memo_len(),
            Some(2),
            "the inner scope left it open"
        );
        assert!(big.display_bounded().unwrap().is_none());
    });
    assert_eq!(DisplayTree::memo_len(), None);
    // Closed on unwinding too.
    let _ = std::panic::catch_unwind(|| DisplayTree::with_memo(|| panic!("inside the scope")));
    assert_eq!(DisplayTree::memo_len(), None);
}
