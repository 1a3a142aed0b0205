//! Exercise sheets: determinism, distinct variants, every key entry re-verified here
//! against the numeric algorithms and closed forms independently of the generator, and
//! the grader accepting equivalent rewrites and rejecting perturbations.

use crate::common::proptest_config;

use std::collections::BTreeMap;

use dynbook::dynamics::{self, Data, NumericModel};
use dynbook::exercise::grade::{Answer, Verdict, read_answers};
use dynbook::exercise::{
    Expected, Key, KeySlot, Kind, Sheet, Subject, generate, grade, render, verify,
};
use dynbook::symbolic::{Expr, Point, parse};
use nalgebra::DMatrix;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn files(sheet: &Sheet) -> Vec<String> {
    vec![
        render::markdown(sheet, false).unwrap(),
        render::latex(sheet, false).unwrap(),
        render::markdown(sheet, true).unwrap(),
        render::latex(sheet, true).unwrap(),
        render::key_json(sheet).unwrap(),
        render::moodle_xml(sheet).unwrap(),
    ]
}

#[test]
fn same_seed_same_files_and_distinct_seeds_distinct_variants() {
    let a = generate(11, 9, &[]).unwrap();
    let b = generate(11, 9, &[]).unwrap();
    assert_eq!(files(&a), files(&b));
    let c = generate(12, 9, &[]).unwrap();
    assert_ne!(render::key_json(&a).unwrap(), render::key_json(&c).unwrap());
    // Every exercise of a different seed differs from its counterpart.
    let differs = a
        .exercises
        .iter()
        .zip(&c.exercises)
        .filter(|(x, y)| x.statement != y.statement)
        .count();
    assert!(differs >= 8, "only {differs} of 9 exercises differ");
}

#[test]
fn no_duplicate_variants_within_a_sheet() {
    let s = generate(3, 12, &[Kind::PrimitiveInertia, Kind::Gravity]).unwrap();
    for (i, x) in s.exercises.iter().enumerate() {
        for y in &s.exercises[i + 1..] {
            assert_ne!(x.statement, y.statement, "{} duplicates {}", x.id, y.id);
        }
    }
}

fn entries(slot: &KeySlot) -> Vec<Vec<Expr>> {
    match &slot.expected {
        Expected::Matrix { entries, .. } => entries
            .iter()
            .map(|r| r.iter().map(|e| parse(&e.text).unwrap()).collect())
            .collect(),
        other => panic!("{}: not a matrix: {other:?}", slot.id),
    }
}

/// Tolerance: relative to 1 + Σ|terms| of the key at the point; both sides are a few
/// hundred flops (≈1e-14), 1e-9 catches any wrong coefficient.
const TOL: f64 = 1e-9;

fn agree(slot: &str, key: &[Vec<Expr>], num: &DMatrix<f64>, p: &Point) {
    for (r, row) in key.iter().enumerate() {
        for (c, e) in row.iter().enumerate() {
            let v = e.eval(p).unwrap();
            let scale = 1.0 + e.eval_magnitude(p).unwrap();
            assert!(
                (v - num[(r, c)]).abs() <= TOL * scale,
                "{slot} ({r},{c}): key {v} vs numeric {}",
                num[(r, c)]
            );
        }
    }
}

/// Re-verifies every symbolic robot key of `sheet` with the numeric algorithms called
/// here, and every rigid-body key against the closed-form `Body::inertia_matrix`.
fn reverify(sheet: &Sheet) -> usize {
    let mut checked = 0;
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for ex in &sheet.exercises {
        if let Some(body) = ex.subject.body()
            && ex.kind == Kind::PrimitiveInertia
        {
            let key = entries(&ex.slots[0]);
            let i = body.inertia_matrix();
            let p = Point::new(&[], &[], &[]);
            agree(
                &ex.slots[0].id,
                &key,
                &DMatrix::from_fn(3, 3, |r, c| i[(r, c)]),
                &p,
            );
            checked += 1;
        }
        let Some(model) = ex.subject.robot() else {
            continue;
        };
        let n = model.dof();
        for _ in 0..3 {
            let values: BTreeMap<String, f64> = model
                .symbols()
                .into_iter()
                .map(|s| (s, rng.random_range(0.5..1.5)))
                .collect();
            let nm = NumericModel::from_model(model, &values).unwrap();
            let mut data = Data::new(&nm);
            let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
            let mut p = Point::new(&q, &qd, &vec![0.0; n]);
            for (k, v) in &values {
                p = p.with_param(k, *v);
            }
            for slot in &ex.slots {
                let name = slot.id.rsplit('-').next().unwrap();
                let num: DMatrix<f64> = match name {
                    "M" => dynamics::crba(&nm, &mut data, &q).clone(),
                    "g" => DMatrix::from_column_slice(
                        n,
                        1,
                        dynamics::gravity(&nm, &mut data, &q).as_slice(),
                    ),
                    "c" => DMatrix::from_column_slice(
                        n,
                        1,
                        dynamics::coriolis_vector(&nm, &mut data, &q, &qd).as_slice(),
                    ),
                    k if k.starts_with('C') => {
                        let k: usize = k[1..].parse().unwrap();
                        dynamics::christoffel(&nm, &mut data, &q)[k - 1].clone()
                    }
                    _ => continue,
                };
                agree(&slot.id, &entries(slot), &num, &p);
                checked += 1;
            }
        }
    }
    checked
}

#[test]
fn every_key_entry_agrees_with_the_numeric_algorithms() {
    let kinds = [
        Kind::PrimitiveInertia,
        Kind::InertiaMatrix,
        Kind::Christoffel,
        Kind::Gravity,
    ];
    let mut checked = 0;
    for seed in 0..4 {
        checked += reverify(&generate(seed, 8, &kinds).unwrap());
    }
    assert!(checked > 50, "only {checked} checks");
}

/// The numeric model and the state (q, q̇) of a numeric-instance exercise.
fn numeric_instance(ex: &dynbook::exercise::Exercise) -> (NumericModel, Vec<f64>, Vec<f64>) {
    let Subject::NumericInstance {
        robot: model,
        q,
        qd,
    } = &ex.subject
    else {
        panic!("{}: not a numeric instance", ex.id)
    };
    let values: BTreeMap<String, f64> = model
        .values
        .iter()
        .map(|(k, v)| (k.clone(), v.constant().unwrap()))
        .collect();
    let nm = NumericModel::from_model(model, &values).unwrap();
    (nm, q.clone(), qd.clone())
}

#[test]
fn numeric_instance_keys_agree_with_crba_at_the_given_point() {
    let s = generate(5, 3, &[Kind::NumericInstance]).unwrap();
    for ex in &s.exercises {
        let (nm, q, qd) = numeric_instance(ex);
        let (q, qd) = (&q, &qd);
        let mut data = Data::new(&nm);
        let m = dynamics::crba(&nm, &mut data, q).clone();
        let c = dynamics::coriolis_vector(&nm, &mut data, q, qd).clone();
        let g = dynamics::gravity(&nm, &mut data, q).clone();
        for slot in &ex.slots {
            let Expected::Number { value, .. } = slot.expected else {
                panic!()
            };
            let name = slot.id.rsplit('-').next().unwrap();
            let idx: Vec<usize> = name[1..]
                .chars()
                .map(|d| d.to_digit(10).unwrap() as usize - 1)
                .collect();
            let want = match &name[..1] {
                "m" => m[(idx[0], idx[1])],
                "c" => c[idx[0]],
                "g" => g[idx[0]],
                other => panic!("{}: unexpected slot group {other}", slot.id),
            };
            // The key is printed with 6 decimals; the slot tolerance is 0.1 %.
            assert!(
                (value - want).abs() <= slot.tolerance,
                "{}: {value} vs {want}",
                slot.id
            );
        }
    }
}

#[test]
fn a_deliberately_wrong_key_is_caught_by_the_verification() {
    let s = generate(2, 1, &[Kind::InertiaMatrix]).unwrap();
    let ex = &s.exercises[0];
    let model = ex.subject.robot().unwrap();
    let mut key = entries(&ex.slots[0]);
    assert!(verify::check_robot(model, verify::Quantity::M, &key, 1).is_ok());
    key[0][0] = &key[0][0] * Expr::ratio(21, 20);
    assert!(verify::check_robot(model, verify::Quantity::M, &key, 1).is_err());
    // And a swapped gravity key.
    let g: Vec<Vec<Expr>> = (0..model.dof()).map(|_| vec![Expr::zero()]).collect();
    assert!(verify::check_robot(model, verify::Quantity::G, &g, 1).is_err());
}

/// The rigid-body key checks compare against quadrature, so a key worked out by hand
/// passes and a key 0.1 % off fails. Box of mass 2 with sides 1, 2, 3 along x, y, z:
/// I_c = diag(2·13, 2·10, 2·5)/12. With v_c = (1, 0, 0) m/s and ω = (0, 0, 1) rad/s,
/// König gives T = ½·2·1 + ½·I_zz = 1 + 5/12 = 17/12 J.
#[test]
fn rigid_body_keys_are_checked_against_quadrature() {
    use dynbook::rigid_body::{Body, Primitive};
    use nalgebra::{Matrix3, Vector3};
    let body = Body::new(
        2.0,
        Primitive::Parallelepiped {
            a: 1.0,
            b: 2.0,
            c: 3.0,
        },
    )
    .unwrap();
    let i_c = Matrix3::from_diagonal(&Vector3::new(26.0, 20.0, 10.0)) / 12.0;
    assert!(verify::check_inertia(&body, &Vector3::zeros(), &i_c).is_ok());
    assert!(verify::check_inertia(&body, &Vector3::zeros(), &(i_c * 1.001)).is_err());
    let (v_c, omega) = (Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0));
    let t = 17.0 / 12.0;
    let err = verify::check_kinetic(&body, &v_c, &omega, t).unwrap();
    assert!(err <= verify::VERIFY_TOL);
    let wrong = verify::check_kinetic(&body, &v_c, &omega, t * 1.001).unwrap_err();
    assert!(wrong.contains("differs from quadrature"), "{wrong}");
}

/// A key of the wrong shape is refused with a message, whether a row or a column is
/// missing (a key with all its rows but a short one must not be compared partly).
#[test]
fn a_key_of_the_wrong_shape_is_refused() {
    let s = generate(2, 1, &[Kind::InertiaMatrix]).unwrap();
    let ex = &s.exercises[0];
    let model = ex.subject.robot().unwrap();
    let key = entries(&ex.slots[0]);
    let mut short_row = key.clone();
    short_row[1].pop();
    let mut short_column = key.clone();
    short_column.iter_mut().for_each(|r| {
        r.pop();
    });
    let mut missing_row = key.clone();
    missing_row.pop();
    for bad in [short_row, short_column, missing_row] {
        let err = verify::check_robot(model, verify::Quantity::M, &bad, 1).unwrap_err();
        assert!(err.contains("wrong shape"), "{err}");
    }
}

/// The printed form of a key entry must parse back to the value itself: a text of
/// another value, or one that does not parse, is refused.
#[test]
fn a_key_text_that_does_not_parse_back_is_refused() {
    let v = dynbook::symbolic::parse("m2*l1*cos(q2) + 1/2*I_c2zz").unwrap();
    assert!(verify::roundtrip(&v.to_text(), &v).is_ok());
    let err = verify::roundtrip("m2*l1*cos(q2) + 1/3*I_c2zz", &v).unwrap_err();
    assert!(err.contains("does not parse back"), "{err}");
    assert!(verify::roundtrip("m2*(l1", &v).is_err());
}

// ------------------------------------------------------------------ grading

fn key_of(seed: u64, kinds: &[Kind]) -> Key {
    generate(seed, kinds.len(), kinds).unwrap().key()
}

fn answers_from_key(key: &Key) -> BTreeMap<String, Answer> {
    key.slots
        .iter()
        .map(|s| {
            let a = match &s.expected {
                Expected::Expr { text, .. } => Answer::One(text.clone()),
                Expected::Matrix { entries, .. } => Answer::Rows(
                    entries
                        .iter()
                        .map(|r| r.iter().map(|e| e.text.clone()).collect())
                        .collect(),
                ),
                Expected::Number { value, .. } => Answer::One(format!("{value}")),
                Expected::Choice { value, .. } => Answer::One(value.to_uppercase()),
                Expected::Joints { joints, .. } => Answer::One(
                    joints
                        .iter()
                        .rev()
                        .map(|i| format!("q{i}"))
                        .collect::<Vec<_>>()
                        .join(","),
                ),
                Expected::Coefficients { entries, .. } => {
                    Answer::Rows(vec![entries.iter().map(|e| e.text.clone()).collect()])
                }
                Expected::Regressor { entries, .. } => Answer::Rows(
                    entries
                        .iter()
                        .map(|r| r.iter().map(|e| e.text.clone()).collect())
                        .collect(),
                ),
            };
            (s.id.clone(), a)
        })
        .collect()
}

#[test]
fn the_key_itself_scores_full_marks_and_wrong_answers_are_caught() {
    let key = key_of(4, &Kind::ALL);
    let mut answers = answers_from_key(&key);
    let r = grade(&key, &answers, "a.json").unwrap();
    assert_eq!(r.score, r.max_score, "{}", r.table());
    // Flip every choice and scale every number: each such slot becomes wrong.
    let mut flipped = 0;
    for s in &key.slots {
        match &s.expected {
            Expected::Choice { value, .. } => {
                let other = if value == "yes" { "no" } else { "yes" };
                answers.insert(s.id.clone(), Answer::One(other.into()));
                flipped += 1;
            }
            Expected::Number { value, .. } => {
                answers.insert(
                    s.id.clone(),
                    Answer::One(format!("{}", value * 1.01 + 0.01)),
                );
                flipped += 1;
            }
            _ => {}
        }
    }
    let r = grade(&key, &answers, "a.json").unwrap();
    assert!(
        (r.max_score - r.score - flipped as f64).abs() < 1e-12,
        "{}",
        r.table()
    );
}

#[test]
fn parse_errors_missing_and_unknown_slots() {
    let key = key_of(4, &[Kind::Gravity]);
    let id = key.slots[0].id.clone();
    let mut a = BTreeMap::new();
    let mut rows: Vec<Vec<String>> = (0..key.slots[0].dof)
        .map(|_| vec!["0".to_owned()])
        .collect();
    rows[0][0] = "m1*(".into();
    a.insert(id.clone(), Answer::Rows(rows));
    let r = grade(&key, &a, "a.toml").unwrap();
    assert_eq!(r.slots[0].verdict, Verdict::DidNotParse);
    assert!(
        r.slots[0].entries[0].message.contains("column 5"),
        "{:?}",
        r.slots[0]
    );
    let r = grade(&key, &BTreeMap::new(), "a.toml").unwrap();
    assert_eq!(r.slots[0].verdict, Verdict::Missing);
    a.insert("e99-M".into(), Answer::One("0".into()));
    let e = grade(&key, &a, "a.toml").unwrap_err().to_string();
    assert!(e.contains("unknown slot id 'e99-M'"), "{e}");
    assert!(read_answers("a.toml", "x = [").is_err());
    assert!(read_answers("a.json", "[1, 2]").is_err());
}

/// Symbolic slots of a few sheets with robot answers: (slot, entry text).
fn symbolic_entries() -> Vec<(KeySlot, String)> {
    let mut out = Vec::new();
    for seed in 0..3 {
        let key = key_of(
            seed,
            &[Kind::InertiaMatrix, Kind::Gravity, Kind::Christoffel],
        );
        for s in key.slots {
            if let Expected::Matrix { entries, .. } = &s.expected {
                for e in entries.iter().flatten() {
                    if parse(&e.text).unwrap() != Expr::zero() {
                        out.push((s.clone(), e.text.clone()));
                    }
                }
            }
        }
    }
    out
}

fn single(slot: &KeySlot, text: &str, answer: &str) -> Verdict {
    dynbook::exercise::grade::compare_expr(slot, text, answer).verdict
}

proptest! {
    #![proptest_config(proptest_config::config("exercises", 48))]

    #[test]
    fn equivalent_rewrites_are_accepted(pick in any::<prop::sample::Index>(), how in 0..5usize, j in 1..=3u32) {
        let all = symbolic_entries();
        let (slot, text) = &all[pick.index(all.len())];
        let e = parse(text).unwrap();
        let rewritten = match how {
            // Multiply by sin² + cos² of some joint.
            0 => format!("({text})*(sin(q{j})^2 + cos(q{j})^2)"),
            // cos² ↔ 1 − sin² wherever it occurs.
            1 => text.replace(&format!("cos(q{j})^2"), &format!("(1 - sin(q{j})^2)")),
            // The collected display form.
            2 => e.to_display_text(),
            // Expand/collect: (t)(1 + x) − (t)x.
            3 => format!("({text})*(1 + q{j}) - q{j}*({text})"),
            // Terms in reverse order.
            _ => {
                let neg = parse(&format!("-({text})")).unwrap().to_text();
                format!("-({neg})")
            }
        };
        let v = single(slot, text, &rewritten);
        prop_assert!(matches!(v, Verdict::Correct | Verdict::CorrectNumeric), "{rewritten} for {text}: {v:?}");
    }

    #[test]
    fn perturbations_are_rejected(pick in any::<prop::sample::Index>(), how in 0..3usize, j in 1..=3u32) {
        let all = symbolic_entries();
        let (slot, text) = &all[pick.index(all.len())];
        let perturbed = match how {
            0 => format!("101/100*({text})"),
            1 => format!("-({text})"),
            _ => {
                let k = if j == 3 { 1 } else { j + 1 };
                text.replace(&format!("q{j}"), &format!("q{k}"))
            }
        };
        prop_assume!(parse(&perturbed).unwrap() != parse(text).unwrap());
        let v = single(slot, text, &perturbed);
        prop_assert_eq!(v, Verdict::Wrong, "{} accepted for {}", perturbed, text);
    }
}

// ------------------------------------------------------------------ key format

#[test]
fn keys_written_before_the_kinds_were_typed_still_read_and_grade() {
    // The snapshot key was written by the binary before `KeySlot.kind` became an enum.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/snapshots/exercise-seed11-key.json"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let key: Key = serde_json::from_str(&text).unwrap();
    assert_eq!(key.slots.len(), 46);
    // Every kind of the default rotation occurs (the snapshot predates
    // `parametrization`), each slot reads as the kind the generator gives it today.
    for kind in Kind::DEFAULT {
        assert!(key.slots.iter().any(|s| s.kind == kind), "{}", kind.id());
    }
    let fresh = generate(11, 18, &[]).unwrap().key();
    let kinds = |k: &Key| -> Vec<(String, Kind)> {
        k.slots.iter().map(|s| (s.id.clone(), s.kind)).collect()
    };
    assert!(kinds(&key) == kinds(&fresh));
    let report = grade(&key, &answers_from_key(&key), "answers.json").unwrap();
    assert_eq!(report.score, report.max_score);
    // An unknown kind is an error that names it and the known ones.
    let bad = text.replacen("\"kind\": \"steiner\"", "\"kind\": \"stiener\"", 1);
    assert_ne!(bad, text);
    let e = serde_json::from_str::<Key>(&bad).unwrap_err().to_string();
    assert!(e.contains("unknown exercise kind 'stiener'"), "{e}");
    assert!(e.contains("numeric-instance"), "{e}");
}

/// The worked numeric-instance solution: its trigonometric table holds cos and sin of the
/// given q, and its route through the Christoffel matrices gives, for each k,
/// q̇ᵀC_k q̇ equal to c_k from Newton–Euler (the independent algorithm), within the six
/// decimals the solution prints (an absolute 1e-6 of rounding, plus 1e-6 relative).
#[test]
fn numeric_instance_solutions_work_through_the_state_and_the_christoffel_route() {
    use dynbook::exercise::Block;
    let s = generate(5, 3, &[Kind::NumericInstance]).unwrap();
    for ex in &s.exercises {
        let (nm, q, qd) = numeric_instance(ex);
        let (q, qd) = (&q, &qd);
        let mut data = Data::new(&nm);
        let c = dynamics::coriolis_vector(&nm, &mut data, q, qd).clone();
        let table = ex
            .solution
            .iter()
            .find_map(|b| match b {
                Block::Table(head, rows) if head.len() == 5 => Some(rows.clone()),
                _ => None,
            })
            .expect("a table of the state");
        let num = |cell: &str| cell.trim_matches('$').parse::<f64>().ok();
        for (i, row) in table.iter().enumerate() {
            assert!((num(&row[1]).unwrap() - q[i]).abs() < 1e-12);
            if let Some(ci) = num(&row[2]) {
                assert!((ci - q[i].cos()).abs() <= 1e-6, "{}: c_{}", ex.id, i + 1);
                assert!((num(&row[3]).unwrap() - q[i].sin()).abs() <= 1e-6);
            }
            assert!((num(&row[4]).unwrap() - qd[i]).abs() < 1e-12);
        }
        let routes: Vec<f64> = ex
            .solution
            .iter()
            .filter_map(|b| match b {
                Block::Math(m) if m.starts_with("C_{") => m
                    .rsplit("\\approx ")
                    .next()
                    .and_then(|x| x.trim().parse().ok()),
                _ => None,
            })
            .collect();
        assert_eq!(routes.len(), c.len(), "{}: one route per c_k", ex.id);
        for (k, v) in routes.iter().enumerate() {
            assert!(
                (v - c[k]).abs() <= 1e-6 + 1e-6 * c[k].abs(),
                "{}: q̇ᵀC_{}q̇ = {v}, Newton–Euler c = {}",
                ex.id,
                k + 1,
                c[k]
            );
        }
    }
}

/// The worked structure solution names, for Q2, exactly the Coriolis symbols c_kij
/// (i < j) that the numeric Christoffel symbols show non-zero at a random point, and
/// states Q1 per joint variable and Q3 through (M⁻¹)_21.
#[test]
fn structure_solutions_list_the_coriolis_symbols_and_work_q3() {
    use dynbook::exercise::Block;
    let s = generate(4, 6, &[Kind::Structure]).unwrap();
    let mut with_coriolis = 0;
    for ex in &s.exercises {
        let Subject::Robot(model) = &ex.subject else {
            panic!()
        };
        let text: Vec<&str> = ex
            .solution
            .iter()
            .filter_map(|b| match b {
                Block::Text(t) | Block::Math(t) => Some(t.as_str()),
                _ => None,
            })
            .collect();
        assert!(
            text.iter()
                .any(|t| t.starts_with("(Q1) Reading the entries"))
        );
        assert!(text.iter().any(|t| t.starts_with("(Q3) At rest")));
        assert!(text.iter().any(|t| t.starts_with("(M^{-1})_{21} =")));
        let listed: Vec<String> = text
            .iter()
            .filter(|t| t.starts_with("c_{"))
            .map(|t| t[3..6].to_owned())
            .collect();
        // Numeric Christoffel symbols at a generic point with values 0.3..1.3.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut values = BTreeMap::new();
        for name in model.symbols() {
            values.insert(name, rng.random_range(0.3..1.3));
        }
        let nm = NumericModel::from_model(model, &values).unwrap();
        let mut data = Data::new(&nm);
        let n = nm.dof();
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let ck = dynamics::christoffel(&nm, &mut data, &q).to_vec();
        let scale = 1.0 + ck.iter().map(|m| m.abs().max()).fold(0.0, f64::max);
        let mut expected = Vec::new();
        for (k, m) in ck.iter().enumerate() {
            for i in 0..n {
                for j in (i + 1)..n {
                    if m[(i, j)].abs() > 1e-9 * scale {
                        expected.push(format!("{}{}{}", k + 1, i + 1, j + 1));
                    }
                }
            }
        }
        assert_eq!(listed, expected, "{}", ex.id);
        with_coriolis += (!expected.is_empty()) as usize;
    }
    assert!(
        with_coriolis > 0,
        "the seeds should include a robot with Coriolis terms"
    );
}

// ---------------------------------------------------------------- parametrization

/// The key's coefficients a and regressor Y of the parametrization exercise `e1`.
fn param_key(key: &Key) -> (Vec<Expr>, DMatrix<Expr>) {
    let a = match &key.slots[0].expected {
        Expected::Coefficients { entries, .. } => {
            entries.iter().map(|e| parse(&e.text).unwrap()).collect()
        }
        other => panic!("not a coefficients slot: {other:?}"),
    };
    let y = match &key.slots[1].expected {
        Expected::Regressor { entries, .. } => {
            DMatrix::from_fn(entries.len(), entries[0].len(), |r, c| {
                parse(&entries[r][c].text).unwrap()
            })
        }
        other => panic!("not a regressor slot: {other:?}"),
    };
    (a, y)
}

fn param_answers(key: &Key, a: &[Expr], y: &DMatrix<Expr>) -> BTreeMap<String, Answer> {
    let mut m = BTreeMap::new();
    m.insert(
        key.slots[0].id.clone(),
        Answer::Rows(vec![a.iter().map(Expr::to_text).collect()]),
    );
    m.insert(
        key.slots[1].id.clone(),
        Answer::Rows(
            (0..y.nrows())
                .map(|r| (0..y.ncols()).map(|c| y[(r, c)].to_text()).collect())
                .collect(),
        ),
    );
    m
}

/// The feedback lines of the Y slot, and the total score.
fn param_grade(key: &Key, a: &[Expr], y: &DMatrix<Expr>) -> (String, f64) {
    let r = grade(key, &param_answers(key, a, y), "a.json").unwrap();
    (
        r.slots[1]
            .entries
            .iter()
            .map(|e| e.message.clone())
            .collect::<Vec<_>>()
            .join("\n"),
        r.score,
    )
}

fn rat(n: i64, d: i64) -> num_rational::BigRational {
    num_rational::BigRational::new(n.into(), d.into())
}

/// A random invertible rational p×p matrix T and its inverse, as a product of random
/// elementary matrices (row swaps, scalings by a nonzero rational, additions of a
/// multiple of one row to another) and the product of their inverses in reverse order:
/// T⁻¹ is exact by construction, not computed by an inversion that could be wrong.
fn random_t(p: usize, rng: &mut ChaCha8Rng) -> (DMatrix<Expr>, DMatrix<Expr>) {
    let id = || DMatrix::from_fn(p, p, |r, c| Expr::int((r == c) as i64));
    let mul = |x: &DMatrix<Expr>, y: &DMatrix<Expr>| {
        DMatrix::from_fn(x.nrows(), y.ncols(), |r, c| {
            (0..x.ncols())
                .map(|k| x[(r, k)].checked_mul(&y[(k, c)]).unwrap())
                .sum()
        })
    };
    let (mut t, mut ti) = (id(), id());
    for _ in 0..3 * p {
        let (i, j) = (rng.random_range(0..p), rng.random_range(0..p));
        let (mut e, mut ei) = (id(), id());
        match rng.random_range(0..3) {
            0 => {
                e.swap_rows(i, j);
                ei.swap_rows(i, j);
            }
            1 => {
                let (n, d) = (rng.random_range(1..6i64), rng.random_range(1..6i64));
                let s = if rng.random_bool(0.5) { -1 } else { 1 };
                e[(i, i)] = Expr::rational(rat(s * n, d));
                ei[(i, i)] = Expr::rational(rat(s * d, n));
            }
            _ if i != j => {
                let c = rat(rng.random_range(-4..=4i64), rng.random_range(1..4i64));
                e[(i, j)] = Expr::rational(c.clone());
                ei[(i, j)] = Expr::rational(-c);
            }
            _ => {}
        }
        t = mul(&e, &t);
        ti = mul(&ti, &ei);
    }
    assert_eq!(mul(&t, &ti), id(), "T T^-1 = I");
    (t, ti)
}

#[test]
fn parametrization_key_passes_and_each_wrong_property_is_named() {
    for seed in [1u64, 2, 3, 4] {
        let key = key_of(seed, &[Kind::Parametrization]);
        let (a, y) = param_key(&key);
        let p = a.len();
        let (msg, score) = param_grade(&key, &a, &y);
        assert_eq!(score, 2.0, "seed {seed}: the key: {msg}");
        // Non-minimal: a_1 split in two coefficients over a repeated column.
        let half = Expr::rational(rat(1, 2));
        let h = a[0].checked_mul(&half).unwrap();
        let mut a2 = vec![h.clone(), h];
        a2.extend(a[1..].iter().cloned());
        let y2 = y.clone().insert_column(0, Expr::zero());
        let mut y2 = y2;
        for k in 0..y.nrows() {
            y2[(k, 0)] = y[(k, 0)].clone();
        }
        let (msg, score) = param_grade(&key, &a2, &y2);
        assert_eq!(score, 0.0, "{msg}");
        assert!(
            msg.contains(&format!(
                "p = {} coefficients, but the minimal number is {p}",
                p + 1
            )),
            "{msg}"
        );
        assert!(msg.contains("columns of Y are linearly dependent"), "{msg}");
        assert!(
            !msg.contains("not the model"),
            "Y a is still the model: {msg}"
        );
        // Wrong grouping: one coefficient altered by a parameter of the robot.
        let extra = Expr::try_param(&key.slots[0].symbols[0]).unwrap();
        let mut a3 = a.clone();
        a3[0] = &a3[0] + &extra;
        let (msg, score) = param_grade(&key, &a3, &y);
        assert_eq!(score, 0.0, "{msg}");
        assert!(msg.contains("Y a is not the model M qdd + c + g"), "{msg}");
        assert!(!msg.contains("minimal number"), "{msg}");
        // Y depending on a parameter (and a compensating division is impossible, so Y a
        // is then wrong as well).
        let mut y4 = y.clone();
        y4[(0, 0)] = y4[(0, 0)].checked_mul(&extra).unwrap();
        let (msg, _) = param_grade(&key, &a, &y4);
        assert!(
            msg.contains(&format!(
                "Y_1,1 depends on the parameter {}",
                key.slots[0].symbols[0]
            )),
            "{msg}"
        );
        // a depending on a joint variable.
        let mut a5 = a.clone();
        a5[p - 1] = a5[p - 1].checked_mul(&parse("cos(q1)").unwrap()).unwrap();
        let (msg, _) = param_grade(&key, &a5, &y);
        assert!(msg.contains(&format!("a_{p} depends on q1")), "{msg}");
    }
}

#[test]
fn parametrization_bad_shapes_and_texts_are_messages_not_panics() {
    let key = key_of(2, &[Kind::Parametrization]);
    let (a, y) = param_key(&key);
    let n = y.nrows();
    let (aid, yid) = (key.slots[0].id.clone(), key.slots[1].id.clone());
    let good = param_answers(&key, &a, &y);
    let cases: Vec<(Answer, Answer, &str)> = vec![
        // Y with one row too few.
        (
            good[&aid].clone(),
            Answer::Rows(vec![vec!["q1".into()]; n - 1]),
            "rows of p =",
        ),
        // Y rows of unequal length.
        (
            good[&aid].clone(),
            Answer::Rows(
                vec![vec!["1".into()]; n]
                    .into_iter()
                    .enumerate()
                    .map(|(i, mut r)| {
                        if i == 0 {
                            r.push("2".into())
                        }
                        r
                    })
                    .collect(),
            ),
            "rows of p =",
        ),
        // a as a matrix.
        (
            Answer::Rows(vec![vec!["1".into(), "2".into()]; 2]),
            good[&yid].clone(),
            "must be a list",
        ),
        // An entry that does not parse.
        (
            Answer::Rows(vec![vec!["m1 +".into(); a.len()]]),
            good[&yid].clone(),
            "did not parse",
        ),
        // A huge product: over the term budget, a message.
        (
            Answer::Rows(vec![vec![
                "(m1+m2+g0+a1+a2+d_c1+d_c2+I_c1zz)^40".into();
                a.len()
            ]]),
            good[&yid].clone(),
            "",
        ),
    ];
    for (ans_a, ans_y, needle) in cases {
        let mut m = BTreeMap::new();
        m.insert(aid.clone(), ans_a);
        m.insert(yid.clone(), ans_y);
        let r = grade(&key, &m, "a.json").unwrap();
        assert_eq!(r.score, 0.0, "{}", r.table());
        assert!(r.table().contains(needle), "{needle}: {}", r.table());
    }
    // Only one of the two slots answered: no credit, and it says why.
    let mut m = good.clone();
    m.remove(&aid);
    let r = grade(&key, &m, "a.json").unwrap();
    assert_eq!(r.score, 0.0);
    assert!(
        r.table()
            .contains(&format!("graded with {aid}, which has no answer")),
        "{}",
        r.table()
    );
}

proptest! {
    #![proptest_config(proptest_config::config("exercises-parametrization", 6))]

    /// Any other minimal basis a' = T a, Y' = Y T⁻¹ (T random, invertible, rational:
    /// rescaled, permuted and recombined coefficients) is accepted; the same T with one
    /// entry of T⁻¹ changed (a wrong recombination) is not.
    #[test]
    fn parametrization_accepts_any_recombined_basis(seed in 1u64..40, t_seed in any::<u64>()) {
        let key = key_of(seed, &[Kind::Parametrization]);
        let (a, y) = param_key(&key);
        let p = a.len();
        let mut rng = ChaCha8Rng::seed_from_u64(t_seed);
        let (t, ti) = random_t(p, &mut rng);
        let a2: Vec<Expr> = (0..p)
            .map(|i| (0..p).map(|j| t[(i, j)].checked_mul(&a[j]).unwrap()).sum())
            .collect();
        let y2 = DMatrix::from_fn(y.nrows(), p, |k, j| {
            (0..p).map(|i| y[(k, i)].checked_mul(&ti[(i, j)]).unwrap()).sum::<Expr>()
        });
        let (msg, score) = param_grade(&key, &a2, &y2);
        prop_assert_eq!(score, 2.0, "{}", msg);
        // A wrong recombination: Y' with one more multiple of column 1 in the last one.
        let mut y3 = y2.clone();
        for k in 0..y.nrows() {
            y3[(k, p - 1)] = &y3[(k, p - 1)] + &y2[(k, 0)];
        }
        if p > 1 {
            let (msg, score) = param_grade(&key, &a2, &y3);
            prop_assert_eq!(score, 0.0, "{}", msg);
            prop_assert!(msg.contains("Y a is not the model"), "{}", msg);
        }
    }
}
