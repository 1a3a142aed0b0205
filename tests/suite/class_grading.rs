//! Grading a whole class (`dynbook grade --answers DIR --out REPORT_DIR`), the feedback
//! hints, the one tolerance rule, and the Moodle XML structure.

use crate::common::proptest_config;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

use dynbook::exercise::grade::{self, Answer, Verdict};
use dynbook::exercise::{Expected, Key, KeySlot, Kind, generate, render};
use dynbook::symbolic::{Expr, parse};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .unwrap()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The key's answers of every slot, as TOML.
fn toml_of(answers: &BTreeMap<String, toml::Value>) -> String {
    let t: toml::Table = answers.clone().into_iter().collect();
    toml::to_string(&t).unwrap()
}

fn key_answer(slot: &KeySlot) -> toml::Value {
    match &slot.expected {
        Expected::Expr { text, .. } => toml::Value::String(text.clone()),
        Expected::Matrix { entries, .. } => toml::Value::Array(
            entries
                .iter()
                .map(|r| {
                    toml::Value::Array(
                        r.iter()
                            .map(|e| toml::Value::String(e.text.clone()))
                            .collect(),
                    )
                })
                .collect(),
        ),
        Expected::Number { value, .. } => toml::Value::Float(*value),
        Expected::Choice { value, .. } => toml::Value::String(value.clone()),
        Expected::Joints { text, .. } => toml::Value::String(text.clone()),
        Expected::Coefficients { entries, .. } => toml::Value::Array(
            entries
                .iter()
                .map(|e| toml::Value::String(e.text.clone()))
                .collect(),
        ),
        Expected::Regressor { entries, .. } => toml::Value::Array(
            entries
                .iter()
                .map(|r| {
                    toml::Value::Array(
                        r.iter()
                            .map(|e| toml::Value::String(e.text.clone()))
                            .collect(),
                    )
                })
                .collect(),
        ),
    }
}

fn write_key(dir: &Path, seed: u64) -> (Key, std::path::PathBuf) {
    let sheet = generate(seed, 9, &[]).unwrap();
    let path = dir.join("key.json");
    std::fs::write(&path, render::key_json(&sheet).unwrap()).unwrap();
    (sheet.key(), path)
}

#[test]
fn a_class_is_graded_into_csv_summary_and_feedback() {
    let tmp = tempfile::tempdir().unwrap();
    let (key, key_path) = write_key(tmp.path(), 7);
    let answers = tmp.path().join("answers");
    std::fs::create_dir(&answers).unwrap();
    let all: BTreeMap<String, toml::Value> = key
        .slots
        .iter()
        .map(|s| (s.id.clone(), key_answer(s)))
        .collect();
    std::fs::write(answers.join("alice.toml"), toml_of(&all)).unwrap();
    // bob: the sign of one M entry flipped, one number off by 1 %, the rest missing.
    let m = key.slots.iter().find(|s| s.id.ends_with("-M")).unwrap();
    let Expected::Matrix { entries, .. } = &m.expected else {
        panic!()
    };
    let mut rows: Vec<Vec<String>> = entries
        .iter()
        .map(|r| r.iter().map(|e| e.text.clone()).collect())
        .collect();
    rows[1][1] = format!("-({})", rows[1][1]);
    let num = key
        .slots
        .iter()
        .find(|s| matches!(s.expected, Expected::Number { value, .. } if value.abs() > 0.1))
        .unwrap();
    let Expected::Number { value, .. } = num.expected else {
        panic!()
    };
    let bob = serde_json::json!({ &m.id: rows, &num.id: value * 1.01 });
    std::fs::write(answers.join("bob.json"), bob.to_string()).unwrap();
    // carol: not TOML; dave: a slot the key does not have; notes.txt is not an answer.
    std::fs::write(answers.join("carol.toml"), "e1-I_c = [[").unwrap();
    std::fs::write(answers.join("dave.toml"), "nope = \"1\"").unwrap();
    std::fs::write(answers.join("notes.txt"), "hello").unwrap();

    let out = tmp.path().join("report");
    let o = dynbook(&[
        "grade",
        "--key",
        key_path.to_str().unwrap(),
        "--answers",
        answers.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "feedback-alice.txt",
            "feedback-bob.txt",
            "feedback-carol.txt",
            "feedback-dave.txt",
            "grades.csv",
            "summary.md"
        ]
    );
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    let lines: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let exercises: Vec<&str> = lines[0][3..lines[0].len() - 2].to_vec();
    assert_eq!(exercises.len(), 9, "{csv}");
    let row = |who: &str| lines.iter().find(|l| l[0] == who).unwrap().clone();
    let n = key.slots.len() as f64;
    // alice has everything right; her total is the number of slots.
    let alice = row("alice");
    assert_eq!(alice[2], "graded");
    assert_eq!(alice[alice.len() - 2].parse::<f64>().unwrap(), n);
    // bob: the M slot gets (entries − 1)/entries, nothing else; the CSV's exercise
    // columns sum to the total, and the total matches the one-file grader.
    let bob = row("bob");
    let cells = (rows.len() * rows[0].len()) as f64;
    let total: f64 = bob[bob.len() - 2].parse().unwrap();
    assert!((total - (cells - 1.0) / cells).abs() < 0.01, "{total}");
    let sum: f64 = bob[3..bob.len() - 2]
        .iter()
        .map(|x| x.parse::<f64>().unwrap())
        .sum();
    assert!((sum - total).abs() < 0.02);
    let single = dynbook(&[
        "grade",
        "--key",
        key_path.to_str().unwrap(),
        "--answers",
        answers.join("bob.json").to_str().unwrap(),
        "--json",
    ]);
    let report: serde_json::Value = serde_json::from_slice(&single.stdout).unwrap();
    assert!((report["score"].as_f64().unwrap() - total).abs() < 0.005);
    for who in ["carol", "dave"] {
        assert_eq!(row(who)[2], "malformed", "{csv}");
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("4 answer files: 2 graded, 2 malformed"),
        "{summary}"
    );
    assert!(summary.contains("`carol.toml`"), "{summary}");
    assert!(summary.contains("`notes.txt`"), "{summary}");
    // The per-slot line of M: 1 of 2 right, bob's wrong entry listed in normal form.
    let wrong = parse(&format!("-({})", entries[1][1].text))
        .unwrap()
        .to_text();
    let m_line = summary
        .lines()
        .find(|l| l.starts_with(&format!("| `{}`", m.id)))
        .unwrap();
    assert!(m_line.contains("| 1 / 2 |"), "{m_line}");
    assert!(
        m_line.contains(&format!("(2,2) `{wrong}` ×1")) || wrong.len() > 40,
        "{m_line}"
    );
    let fb = std::fs::read_to_string(out.join("feedback-bob.txt")).unwrap();
    assert!(fb.contains("check the sign"), "{fb}");
    assert!(fb.contains("expected "), "{fb}");
    let fc = std::fs::read_to_string(out.join("feedback-carol.txt")).unwrap();
    assert!(fc.contains("could not be graded"), "{fc}");
}

#[test]
fn class_runs_are_all_or_nothing_and_bad_usage_is_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, key_path) = write_key(tmp.path(), 7);
    let answers = tmp.path().join("answers");
    std::fs::create_dir(&answers).unwrap();
    std::fs::write(answers.join("a.toml"), "").unwrap();
    let key = key_path.to_str().unwrap();
    let dir = answers.to_str().unwrap();
    // A folder of answers needs --out.
    let o = dynbook(&["grade", "--key", key, "--answers", dir]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(err(&o).lines().count(), 1, "{}", err(&o));
    assert!(err(&o).contains("--out"), "{}", err(&o));
    // A report folder holding a foreign file is left alone.
    let out = tmp.path().join("report");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("mine.txt"), "keep").unwrap();
    let o = dynbook(&[
        "grade",
        "--key",
        key,
        "--answers",
        dir,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert_eq!(err(&o).lines().count(), 1, "{}", err(&o));
    let names: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
    assert_eq!(names.len(), 1);
    // A second run into its own report folder replaces it.
    let fresh = tmp.path().join("fresh");
    for _ in 0..2 {
        let o = dynbook(&[
            "grade",
            "--key",
            key,
            "--answers",
            dir,
            "--out",
            fresh.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", err(&o));
    }
}

#[test]
fn csv_and_markdown_escape_student_names() {
    let sheet = generate(7, 9, &[]).unwrap();
    let key = sheet.key();
    let files = vec![
        ("=cmd,x.toml".to_owned(), Ok(String::new())),
        ("a|b*_`c`.toml".to_owned(), Ok(String::new())),
    ];
    let report = grade::grade_class(&key, &files, vec![]);
    let csv = report.csv();
    assert!(csv.contains("\"'=cmd,x\""), "{csv}");
    let md = report.summary_md();
    assert!(md.contains("a\\|b\\*\\_\\`c\\`"), "{md}");
}

// ---------------------------------------------------------------- hints

fn robot_slots(seed: u64) -> Vec<KeySlot> {
    generate(
        seed,
        3,
        &[Kind::InertiaMatrix, Kind::Gravity, Kind::Christoffel],
    )
    .unwrap()
    .key()
    .slots
}

/// Nonzero symbolic key entries of the slots: (slot, entry text).
fn entries(slots: &[KeySlot]) -> Vec<(KeySlot, String)> {
    let mut out = Vec::new();
    for s in slots {
        if let Expected::Matrix { entries, .. } = &s.expected {
            for e in entries.iter().flatten() {
                if e.text != "0" {
                    out.push((s.clone(), e.text.clone()));
                }
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(proptest_config::config("class_grading", 24))]

    /// For random robots' key entries: −key gets the sign hint, 2·key the factor-2
    /// hint, and key + t (t a short random term) the difference "off by t", whose
    /// text parses back to exactly t: the feedback is a true statement.
    #[test]
    fn hints_name_the_sign_the_factor_and_the_difference(
        seed in 0u64..10_000, pick in 0usize..1000, coef in 1i64..5, which in 0usize..3
    ) {
        let slots = robot_slots(seed);
        let all = entries(&slots);
        prop_assume!(!all.is_empty());
        let (slot, text) = &all[pick % all.len()];
        let key = parse(text).unwrap();
        let neg = grade::compare_expr(slot, text, &format!("-({text})"));
        prop_assert_eq!(&neg.verdict, &Verdict::Wrong);
        prop_assert!(neg.message.contains("sign"), "{}", neg.message);
        let two = grade::compare_expr(slot, text, &format!("2*({text})"));
        prop_assert!(two.message.contains("factor of 2"), "{}", two.message);
        let sym = slot.symbols.get(which % slot.symbols.len().max(1)).cloned()
            .unwrap_or_else(|| "1".into());
        let t = format!("{coef}*{sym}*cos(q1)");
        let off = grade::compare_expr(slot, text, &format!("{text} + {t}"));
        prop_assert_eq!(&off.verdict, &Verdict::Wrong);
        let shown = off.message.strip_prefix("not equal to the key: off by ")
            .unwrap_or_else(|| panic!("{}", off.message));
        let diff = parse(shown).unwrap();
        // Independent: the difference computed from the two parsed expressions.
        let want = &parse(&format!("{text} + {t}")).unwrap() - &key;
        prop_assert_eq!(diff, want);
    }

    /// The one tolerance rule of numbers (and matrices of numbers): accepted exactly
    /// when |answer − key| ≤ 0.1 % of max(|key|, 1e-3); an answer rounded to 4
    /// significant digits always passes.
    #[test]
    fn numbers_are_accepted_within_a_tenth_of_a_percent(
        seed in 0u64..10_000, pick in 0usize..100, rel in -3e-3f64..3e-3
    ) {
        let sheet = generate(seed, 2, &[Kind::NumericInstance, Kind::PrimitiveInertia]).unwrap();
        let key = sheet.key();
        let numbers: Vec<&KeySlot> = key.slots.iter()
            .filter(|s| matches!(s.expected, Expected::Number { .. })).collect();
        let s = numbers[pick % numbers.len()];
        let Expected::Number { value, .. } = s.expected else { unreachable!() };
        let bound = 1e-3 * value.abs().max(1e-3);
        for answer in [value * (1.0 + rel), value + rel * 1e-3, round4(value)] {
            // The answer as the student types it (17 digits) and the rule computed here.
            let text = format!("{answer:.17e}");
            let mut a = BTreeMap::new();
            a.insert(s.id.clone(), Answer::One(text));
            let r = grade::grade(&key, &a, "t").unwrap();
            let got = r.slots.iter().find(|x| x.id == s.id).unwrap();
            let err = (answer - value).abs();
            // Away from the boundary by rounding (1e-12 relative), the verdict is the rule.
            if (err - bound).abs() > 1e-12 * value.abs().max(1.0) {
                prop_assert_eq!(got.verdict == Verdict::Correct, err <= bound,
                    "{} = {} vs {}", s.id, answer, value);
            }
        }
        // A matrix of numbers (the primitive body's I_c) follows the same rule per entry.
        let ic = key.slots.iter().find(|s| s.id.ends_with("-I_c")).unwrap();
        let Expected::Matrix { entries, .. } = &ic.expected else { unreachable!() };
        let rows: Vec<Vec<String>> = entries.iter().map(|r| r.iter().map(|e| {
            let v = parse(&e.text).unwrap().eval(&dynbook::symbolic::Point::new(&[], &[], &[])).unwrap();
            format!("{:.17e}", round4(v))
        }).collect()).collect();
        let mut a = BTreeMap::new();
        a.insert(ic.id.clone(), Answer::Rows(rows));
        let r = grade::grade(&key, &a, "t").unwrap();
        let got = r.slots.iter().find(|x| x.id == ic.id).unwrap();
        prop_assert!(matches!(got.verdict, Verdict::Correct | Verdict::CorrectNumeric), "{:?}", got);
    }
}

/// `x` rounded to 4 significant digits.
fn round4(x: f64) -> f64 {
    format!("{x:.3e}").parse().unwrap()
}

/// An independent check of the numeric comparison: `expected` and `got` at 40 fresh
/// random points (another generator than the grader's), relative 1e-6.
fn oracle_equal(slot: &KeySlot, expected: &Expr, got: &Expr) -> bool {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    (0..40).all(|_| {
        let q: Vec<f64> = (0..slot.dof).map(|_| rng.random_range(-3.0..3.0)).collect();
        let qd: Vec<f64> = (0..slot.dof).map(|_| rng.random_range(-2.0..2.0)).collect();
        let mut p = dynbook::symbolic::Point::new(&q, &qd, &vec![0.0; slot.dof]);
        for s in &slot.symbols {
            p = p.with_param(s, rng.random_range(0.5..1.5));
        }
        let (a, b) = (expected.eval(&p).unwrap(), got.eval(&p).unwrap());
        (a - b).abs() <= 1e-6 * (1.0 + expected.eval_magnitude(&p).unwrap())
    })
}

/// Verdicts of `numeric` on answers near the keys: decimal coefficients (7 digits,
/// equal), one coefficient changed by 1 % (not equal).
fn disagreements(numeric: fn(&KeySlot, &Expr, &Expr) -> bool) -> usize {
    let mut bad = 0;
    for (slot, text) in entries(&robot_slots(3)).into_iter().take(12) {
        let key = parse(&text).unwrap();
        for answer in [format!("1.0000001*({text})"), format!("1.01*({text})")] {
            let got = parse(&answer).unwrap();
            let r = grade::compare_expr_with(&slot, &text, &answer, numeric);
            let accepted = matches!(r.verdict, Verdict::Correct | Verdict::CorrectNumeric);
            if accepted != oracle_equal(&slot, &key, &got) {
                bad += 1;
            }
        }
    }
    bad
}

#[test]
fn the_numeric_comparison_agrees_with_an_independent_one_and_a_broken_one_is_caught() {
    assert_eq!(disagreements(grade::numerically_equal), 0);
    // A comparison that accepts everything, and one with the tolerance 1000× too tight.
    fn always(_: &KeySlot, _: &Expr, _: &Expr) -> bool {
        true
    }
    fn tight(slot: &KeySlot, e: &Expr, g: &Expr) -> bool {
        let mut s = slot.clone();
        s.tolerance *= 1e-3;
        grade::numerically_equal(&s, e, g)
    }
    assert!(disagreements(always) > 0);
    assert!(disagreements(tight) > 0);
}

// ---------------------------------------------------------------- Moodle

/// The structure of the Moodle XML question format (moodle.xml import): a `quiz` of
/// `question`s; a category first; every other question `numerical`, with a name, a
/// question text, a default grade, answers whose fractions reach 100 (the best answer
/// full marks, each in 0..=100) and a finite tolerance ≥ 0 per answer.
fn moodle_structure_errors(xml: &str) -> Vec<String> {
    let mut errors = Vec::new();
    let doc = match roxmltree::Document::parse(xml) {
        Ok(d) => d,
        Err(e) => return vec![format!("not XML: {e}")],
    };
    let quiz = doc.root_element();
    if quiz.tag_name().name() != "quiz" {
        errors.push("root is not <quiz>".into());
    }
    let questions: Vec<_> = quiz.children().filter(|n| n.is_element()).collect();
    for (k, q) in questions.iter().enumerate() {
        if q.tag_name().name() != "question" {
            errors.push(format!("child {k} is <{}>", q.tag_name().name()));
            continue;
        }
        let ty = q.attribute("type").unwrap_or("");
        let child = |name: &str| q.children().find(|c| c.has_tag_name(name));
        let text_of = |name: &str| {
            child(name)
                .and_then(|c| c.children().find(|t| t.has_tag_name("text")))
                .and_then(|t| t.text())
                .map(str::to_owned)
        };
        if k == 0 {
            if ty != "category" || text_of("category").is_none() {
                errors.push("the first question is not a category".into());
            }
            continue;
        }
        if ty != "numerical" {
            errors.push(format!("question {k}: type {ty:?}"));
            continue;
        }
        if text_of("name").is_none_or(|t| t.is_empty()) {
            errors.push(format!("question {k}: no name"));
        }
        if text_of("questiontext").is_none_or(|t| t.is_empty()) {
            errors.push(format!("question {k}: no question text"));
        }
        if child("defaultgrade")
            .and_then(|g| g.text())
            .and_then(|t| t.trim().parse::<f64>().ok())
            .is_none_or(|g| g <= 0.0)
        {
            errors.push(format!("question {k}: no positive defaultgrade"));
        }
        let answers: Vec<_> = q.children().filter(|c| c.has_tag_name("answer")).collect();
        let mut best: f64 = 0.0;
        for a in &answers {
            let f: f64 = a
                .attribute("fraction")
                .and_then(|f| f.parse().ok())
                .unwrap_or(-1.0);
            if !(0.0..=100.0).contains(&f) {
                errors.push(format!("question {k}: fraction {f}"));
            }
            best = best.max(f);
            let value = a
                .children()
                .find(|t| t.has_tag_name("text"))
                .and_then(|t| t.text())
                .and_then(|t| t.trim().parse::<f64>().ok());
            if value.is_none_or(|v| !v.is_finite()) {
                errors.push(format!("question {k}: answer is not a number"));
            }
            let tol = a
                .children()
                .find(|t| t.has_tag_name("tolerance"))
                .and_then(|t| t.text())
                .and_then(|t| t.trim().parse::<f64>().ok());
            if tol.is_none_or(|t| !(t >= 0.0 && t.is_finite())) {
                errors.push(format!("question {k}: tolerance {tol:?}"));
            }
        }
        if answers.is_empty() || best != 100.0 {
            errors.push(format!("question {k}: no answer with fraction 100"));
        }
    }
    errors
}

#[test]
fn moodle_xml_has_one_valid_numerical_question_per_numeric_answer() {
    for seed in [7u64, 11, 2024] {
        let sheet = generate(seed, 9, &[]).unwrap();
        let xml = render::moodle_xml(&sheet).unwrap();
        assert_eq!(
            moodle_structure_errors(&xml),
            Vec::<String>::new(),
            "seed {seed}"
        );
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let numerical: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("question") && n.attribute("type") == Some("numerical"))
            .collect();
        // One question per number slot, and one per entry of a matrix of numbers (the
        // rigid-body kinds), in slot order.
        let mut expected: Vec<(String, f64, f64)> = Vec::new();
        let mut matrices = 0;
        for s in sheet.exercises.iter().flat_map(|e| &e.slots) {
            match &s.expected {
                Expected::Number { value, .. } => {
                    assert!((s.tolerance - 1e-3 * value.abs().max(1e-3)).abs() <= 1e-15);
                    expected.push((s.id.clone(), *value, s.tolerance));
                }
                Expected::Matrix { entries, .. } => {
                    let values: Option<Vec<f64>> = entries
                        .iter()
                        .flatten()
                        .map(|e| {
                            let x = dynbook::symbolic::parse(&e.text).ok()?;
                            x.as_rational().map(|r| {
                                use num_traits::ToPrimitive;
                                r.to_f64().unwrap()
                            })
                        })
                        .collect();
                    if let Some(values) = values {
                        matrices += 1;
                        let cols = entries[0].len();
                        for (k, v) in values.into_iter().enumerate() {
                            // The grader's rule for a constant entry of a matrix slot:
                            // |answer − key| ≤ tol · max(|key|, 10⁻³).
                            expected.push((
                                format!("{}-{}{}", s.id, k / cols + 1, k % cols + 1),
                                v,
                                s.tolerance * v.abs().max(1e-3),
                            ));
                        }
                    }
                }
                _ => {}
            }
        }
        assert_eq!(numerical.len(), expected.len(), "seed {seed}");
        assert!(
            matrices > 0,
            "seed {seed}: the sheet has matrices of numbers"
        );
        // Each question's name, answer and tolerance are the slot's (read back exactly).
        for (q, (id, value, tol)) in numerical.iter().zip(&expected) {
            let name = q
                .children()
                .find(|c| c.has_tag_name("name"))
                .and_then(|n| n.children().find(|t| t.has_tag_name("text")))
                .and_then(|t| t.text())
                .unwrap();
            assert_eq!(name, id);
            let a = q.children().find(|c| c.has_tag_name("answer")).unwrap();
            let num = |tag: &str| -> f64 {
                a.children()
                    .find(|t| t.has_tag_name(tag))
                    .and_then(|t| t.text())
                    .unwrap()
                    .parse()
                    .unwrap()
            };
            assert!(
                (num("text") - value).abs() <= 1e-12 * value.abs().max(1.0),
                "{id}"
            );
            assert!(
                (num("tolerance") - tol).abs() <= 1e-15 * tol.max(1.0),
                "{id}"
            );
        }
    }
}

#[test]
fn the_moodle_check_catches_broken_questions() {
    let sheet = generate(7, 9, &[]).unwrap();
    let xml = render::moodle_xml(&sheet).unwrap();
    for (from, to) in [
        ("fraction=\"100\"", "fraction=\"50\""),
        ("type=\"numerical\"", "type=\"shortanswer\""),
        ("<tolerance>", "<tolerance>-"),
        ("<defaultgrade>1</defaultgrade>", ""),
    ] {
        let broken = xml.replacen(from, to, 1);
        assert_ne!(broken, xml, "{from}");
        assert!(
            !moodle_structure_errors(&broken).is_empty(),
            "{from} → {to}"
        );
    }
}

/// A malformed TOML answer file is named with the line and the column (in characters)
/// of the problem, as JSON ones are: here the second `=` of line 2, found independently.
#[test]
fn toml_answer_errors_give_line_and_column() {
    for line2 in ["e2-g = = 3", "e2 = \"ü\" = 3", "   e3 = [1, ="] {
        let text = format!("e1-M = \"m2\"\n{line2}\n");
        let err = dynbook::exercise::grade::read_answers("alice.toml", &text)
            .unwrap_err()
            .to_string();
        let column = line2
            .char_indices()
            .filter(|(_, c)| *c == '=')
            .nth(1)
            .map(|(i, _)| line2[..i].chars().count() + 1)
            .unwrap();
        assert!(
            err.starts_with("alice.toml: ") && err.contains(&format!("line 2, column {column}:")),
            "{err} (expected column {column})"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}
