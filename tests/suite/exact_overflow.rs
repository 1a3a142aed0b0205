//! The exact algebra is never wrong on huge exponents and coefficients: an overflow
//! is an error, never a wrap (issue 13), and the parser's size budget stops hostile
//! inputs before they cost time or memory.

use std::process::{Command, Output};

use dynbook::symbolic::{Budget, Expr, Point, SymbolicError, parse, parse_within};
use proptest::prelude::*;

use crate::common::proptest_config;

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("run dynbook")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A budget far beyond anything the representation can hold, so that only the
/// overflow check itself stands between a tower and a wrong value.
fn unlimited() -> Budget {
    Budget {
        max_terms: 1 << 40,
        max_exponent: 1 << 60,
        max_coeff_bits: 1 << 60,
    }
}

const TOWER_Q1: &str = "(((((q1^64)^64)^64)^64)^64)^4";
const TOWER_Q2: &str = "(((((q2^64)^64)^64)^64)^64)^4";

/// `q1^(2^32)` used to wrap into the atom bits and print `Q2^0`.
#[test]
fn exponent_tower_is_an_error_not_a_wrap() {
    let e = parse(TOWER_Q1).unwrap_err();
    assert!(e.to_string().contains("above the limit of 1000"), "{e}");
    assert!(e.to_string().contains("--max-exponent"), "{e}");
    // With the budget out of the way the representation's own limit answers.
    let e = parse_within(TOWER_Q1, unlimited()).unwrap_err();
    assert!(e.to_string().contains("exponent overflow"), "{e}");
    // Just below the representation limit the value is exact.
    let ok = parse_within("(q1^64)^64", unlimited()).unwrap();
    assert_eq!(ok.to_text(), "q1^4096");
}

#[test]
fn checked_operations_report_overflow() {
    let big = Expr::q(1).checked_pow(1 << 30).unwrap();
    assert_eq!(big.n_terms(), 1);
    let twice = big.checked_mul(&big).unwrap_err();
    assert!(
        matches!(twice, SymbolicError::ExponentOverflow { .. }),
        "{twice}"
    );
    assert!(Expr::q(1).checked_pow(u32::MAX).is_err());
    // The operator never wraps: it panics with the same message.
    let r = std::panic::catch_unwind(|| &big * &big);
    assert!(r.is_err());
}

/// The command-line reproducers: one-line error, exit 2, fast.
#[test]
fn expr_reproducers_fail_cleanly() {
    for args in [
        vec!["expr", TOWER_Q1],
        vec!["expr", "--equal", TOWER_Q2, "1"],
        vec![
            "expr",
            "--equal",
            &format!("0 - {TOWER_Q2} + {TOWER_Q2}"),
            "0",
        ],
        vec!["expr", "(((((2^64)^64)^64)^64)^64)^64"],
        vec!["expr", "sin(64*q1+64*q2+64*q3)"],
        vec!["expr", "(a+b+c+d)^64"],
        vec!["--max-exponent", "100000000000", "expr", TOWER_Q1],
    ] {
        let o = dynbook(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}");
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
        assert!(!stderr(&o).contains("^0"), "{}", stderr(&o));
    }
}

/// The budget is raised by flag or environment variable, and a bad value is an error.
#[test]
fn budget_can_be_raised() {
    let o = dynbook(&["expr", "q1^64^1"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "a power of a power needs parentheses"
    );
    let tower = "((q1^64)^64)";
    assert_eq!(dynbook(&["expr", tower]).status.code(), Some(2));
    let o = dynbook(&["--max-exponent", "5000", "expr", tower]);
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "q1^4096");
    let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(["expr", tower])
        .env("DYNBOOK_MAX_EXPONENT", "4096")
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "q1^4096");
    let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(["expr", "1"])
        .env("DYNBOOK_MAX_TERMS", "lots")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("DYNBOOK_MAX_TERMS"), "{}", stderr(&o));
}

/// `grade` gave full credit to the key plus a wrapped tower minus 1.
#[test]
fn grade_gives_no_credit_for_an_overflowing_answer() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path().to_str().unwrap();
    let o = dynbook(&[
        "exercise", "--seed", "5", "--kinds", "gravity", "--out", dir,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let key_path = d.path().join("key.json");
    let key: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&key_path).unwrap()).unwrap();
    let mut answers = serde_json::Map::new();
    let mut poisoned = None;
    for s in key["slots"].as_array().unwrap() {
        let id = s["id"].as_str().unwrap().to_owned();
        if s["type"] == "matrix" {
            let mut col: Vec<serde_json::Value> = s["entries"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| r[0]["text"].clone())
                .collect();
            let first = col[0].as_str().unwrap().to_owned();
            col[0] = format!("{first} + {TOWER_Q2} - 1").into();
            poisoned = Some(id.clone());
            answers.insert(id, serde_json::Value::Array(col));
        }
    }
    let id = poisoned.expect("a matrix slot");
    let answers_path = d.path().join("answers.json");
    std::fs::write(
        &answers_path,
        serde_json::Value::Object(answers).to_string(),
    )
    .unwrap();
    let o = dynbook(&[
        "grade",
        "--key",
        key_path.to_str().unwrap(),
        "--answers",
        answers_path.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_ne!(r["score"], r["max_score"], "{r}");
    let text = r.to_string();
    assert!(text.contains(&id), "{text}");
    assert!(!text.contains("numeric"), "no numeric credit: {text}");
}

/// `x^e` at `x = 1 + 2^-40`, computed independently as `exp(e · ln(1 + 2^-40))`.
fn independent_power(e: u64) -> f64 {
    (e as f64 * (2f64.powi(-40)).ln_1p()).exp()
}

proptest! {
    #![proptest_config(proptest_config::config("exact_overflow", 256))]

    /// Products of monomials with exponents up to 2^31: the exponents stored agree
    /// with an independent evaluation (u64 sums, and the value at a point near 1),
    /// and a sum past the representable range is an error, never a wrapped value.
    #[test]
    fn big_exponents_add_exactly_or_fail(
        e1 in 0u64..(1 << 31), e2 in 0u64..(1 << 31), f1 in 0u64..(1 << 31), f2 in 0u64..(1 << 31),
    ) {
        let m = |a: u64, b: u64| -> Expr {
            &Expr::q(1).checked_pow(a as u32).unwrap() * &Expr::qd(2).checked_pow(b as u32).unwrap()
        };
        let limit = i32::MAX as u64;
        let (x, y) = (m(e1.min(limit), f1.min(limit)), m(e2.min(limit), f2.min(limit)));
        let (se, sf) = (e1.min(limit) + e2.min(limit), f1.min(limit) + f2.min(limit));
        match x.checked_mul(&y) {
            Ok(p) => {
                prop_assert!(se <= limit && sf <= limit, "{se} {sf} should overflow");
                p.check_normal_form().unwrap();
                let v = 1.0 + 2f64.powi(-40);
                let got = p.eval(&Point::new(&[v], &[0.0, v], &[])).unwrap();
                let want = independent_power(se) * independent_power(sf);
                // powi squares ~31 times and each squaring doubles the relative error
                // so far, so its error is about e ulps; exp/ln_1p add a few ulps.
                let tol = (se + sf + 64) as f64 * 4.0 * f64::EPSILON;
                prop_assert!((got - want).abs() <= tol * want, "{got} vs {want}");
                // The parity of each exponent, exactly: (−1)^e.
                let sign = |e: u64| if e.is_multiple_of(2) { 1.0 } else { -1.0 };
                prop_assert_eq!(p.eval(&Point::new(&[-1.0], &[0.0, 1.0], &[])).unwrap(), sign(se));
                prop_assert_eq!(p.eval(&Point::new(&[1.0], &[0.0, -1.0], &[])).unwrap(), sign(sf));
                let terms = p.terms_for_test();
                let exps: Vec<u64> = terms[0].0.iter().map(|(_, e)| *e as u64).collect();
                let mut want_exps: Vec<u64> = [se, sf].into_iter().filter(|&e| e > 0).collect();
                want_exps.sort_unstable();
                let mut exps = exps;
                exps.sort_unstable();
                prop_assert_eq!(exps, want_exps);
            }
            Err(e) => {
                prop_assert!(se > limit || sf > limit, "spurious overflow: {e}");
                let overflow = matches!(e, SymbolicError::ExponentOverflow { .. });
                prop_assert!(overflow, "{}", e);
            }
        }
    }

    /// The budget refuses a power before computing it exactly when the exponent
    /// it would produce is above the limit.
    #[test]
    fn budget_bounds_powers(base in 1u64..200, k in 0u64..64, limit in 1u64..5000) {
        let b = Budget { max_exponent: limit, ..Budget::default() };
        let src = format!("(q1^{})^{k}", base.min(64));
        let e = base.min(64) * k;
        match parse_within(&src, b) {
            Ok(v) => {
                prop_assert!(e <= limit);
                let want = if e == 0 { "1".to_string() } else if e == 1 { "q1".into() } else { format!("q1^{e}") };
                prop_assert_eq!(v.to_text(), want);
            }
            Err(err) => {
                prop_assert!(e > limit || base.min(64) > limit, "{err}");
            }
        }
    }
}

/// Every value the parser builds is checked against the term budget after each
/// operation, sums included (which have no check before them): four terms in a budget
/// of three fail, naming the limit; in a budget of four they pass.
#[test]
fn sums_are_checked_against_the_term_budget() {
    let tight = |max_terms| Budget {
        max_terms,
        ..Budget::default()
    };
    let err = parse_within("a + b + c + d", tight(3))
        .unwrap_err()
        .to_string();
    // The message says how to raise the limit, by flag and by environment variable.
    assert!(
        err.contains("raise it with --max-terms or DYNBOOK_MAX_TERMS"),
        "{err}"
    );
    assert_eq!(
        parse_within("a + b + c + d", tight(4)).unwrap().n_terms(),
        4
    );
    // A product whose operands pass the check made before it: its result (4 terms) is
    // only caught by the check after it.
    let err = parse_within("(a + b)*(c + d)", tight(3))
        .unwrap_err()
        .to_string();
    assert!(err.contains("max-terms"), "{err}");
}

/// The library's own expansions are not bounded by the parser's budget: the cosine of
/// a sum of 16 angles has 2^15 = 32 768 terms, more than the default 20 000, and is
/// still expanded exactly (checked by evaluation against cos of the sum).
#[test]
fn internal_expansions_are_not_limited_by_the_parser_budget() {
    let angles: Vec<(u32, i64)> = (1..=16).map(|j| (j, 1)).collect();
    let (c, s) = Expr::trig_sum(&angles, &dynbook::symbolic::PiMultiple::zero()).unwrap();
    assert_eq!(c.n_terms(), 1 << 15);
    assert!(c.n_terms() as u64 > Budget::default().max_terms);
    let q: Vec<f64> = (1..=16).map(|j| 0.1 * j as f64 - 0.7).collect();
    let p = Point::new(&q, &[0.0; 16], &[0.0; 16]);
    let sum: f64 = q.iter().sum();
    // 32 768 products of 16 factors ≤ 1 each: rounding stays below 1e-10 of Σ|terms|.
    let tol = 1e-10 * c.eval_magnitude(&p).unwrap();
    assert!((c.eval(&p).unwrap() - sum.cos()).abs() <= tol);
    assert!((s.eval(&p).unwrap() - sum.sin()).abs() <= tol);
}

/// The checks made before a product allow exactly their limit: coefficient sizes and
/// exponents that add up to the limit pass, one more fails.
#[test]
fn product_checks_allow_exactly_their_limit() {
    // 255 has 8 bits (+1 for the denominator 1): the operands add up to 18 bits, the
    // product 65 025 has 16 + 1.
    let bits = |max_coeff_bits| Budget {
        max_coeff_bits,
        ..Budget::default()
    };
    let p = parse_within("(255*a)*(255*b)", bits(18)).unwrap();
    assert_eq!(p, parse("65025*a*b").unwrap());
    let err = parse_within("(255*a)*(255*b)", bits(17))
        .unwrap_err()
        .to_string();
    assert!(err.contains("max-coeff-bits"), "{err}");
    let exponent = |max_exponent| Budget {
        max_exponent,
        ..Budget::default()
    };
    assert_eq!(
        parse_within("(a^3*b)*(a^4*c)", exponent(7)).unwrap(),
        parse("a^7*b*c").unwrap()
    );
    let err = parse_within("(a^3*b)*(a^4*c)", exponent(6))
        .unwrap_err()
        .to_string();
    assert!(err.contains("max-exponent"), "{err}");
}

/// The total work of a parse weighs each term product by the 64-bit words of its two
/// coefficients, 1 + (bits_a + bits_b) / 64 (the cost of a schoolbook multiplication
/// grows with the words of both; their sum is the linear estimate). In a budget of one
/// term (25 weighted products in all), three products of 50-digit numbers (167 bits
/// each, about 3 + 3 + 6 words) fit; with 300-digit numbers (997 bits) the two factors
/// alone weigh 16 each, and the parse stops naming the total work.
#[test]
fn total_work_weighs_products_by_coefficient_words() {
    let one_term = Budget {
        max_terms: 1,
        ..Budget::default()
    };
    let product = |digits: usize| {
        let n = "9".repeat(digits);
        format!("({n}*a)*({n}*b)")
    };
    let small = parse_within(&product(50), one_term).unwrap();
    assert_eq!(small.n_terms(), 1);
    let err = parse_within(&product(300), one_term)
        .unwrap_err()
        .to_string();
    assert!(err.contains("total work"), "{err}");
    // The coefficient of the 300-digit product (about 1 994 bits) is within its own
    // limit: only the work stops it.
    assert!(parse(&product(300)).is_ok());

    // Small coefficients still weigh one word: (a + b)(a − b) is 4 term products, and
    // its value a² − b² fits a budget of two terms (50 weighted products in all), so 12
    // of them add up to 48 and pass, 13 to 52 and fail.
    let two_terms = Budget {
        max_terms: 2,
        ..Budget::default()
    };
    let sum = |n: usize| vec!["(a+b)*(a-b)"; n].join(" + ");
    assert_eq!(
        parse_within(&sum(12), two_terms).unwrap(),
        parse("12*a^2 - 12*b^2").unwrap()
    );
    let err = parse_within(&sum(13), two_terms).unwrap_err().to_string();
    assert!(err.contains("total work (term products) of 52"), "{err}");
}
