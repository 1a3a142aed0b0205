//! `dynbook exercise` and `dynbook grade` from the command line: the six files,
//! byte-identical per seed, LaTeX that compiles, a Moodle quiz (parsed as XML) with one
//! question per numeric slot whose text is HTML without Markdown, grading and its
//! errors (exit 2, one line).

use crate::common::decimalize;
use decimalize::{decimalize, new_velocity_labels};
use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

use crate::common::latex;
use crate::common::relayout;

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("run dynbook")
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const FILES: [&str; 6] = [
    "sheet.md",
    "sheet.tex",
    "solutions.md",
    "solutions.tex",
    "key.json",
    "moodle.xml",
];

fn exercise(dir: &Path, seed: &str, extra: &[&str]) -> Output {
    let mut args = vec!["exercise", "--seed", seed, "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    dynbook(&args)
}

/// The HTML elements a Moodle question text may use.
const HTML_ELEMENTS: [&str; 11] = [
    "div", "p", "b", "code", "table", "thead", "tbody", "tr", "th", "td", "br",
];

/// Checks one Moodle question text (the HTML, already unescaped from the XML): it is
/// well-formed XHTML (parsed by a real XML parser inside a `<div>`), uses only
/// [`HTML_ELEMENTS`], carries no Markdown syntax (backticks, `**`, pipe-table rows or
/// rules) and no `$` math, and writes math as `\(..\)`. Returns the number of tables.
fn check_question_html(html: &str) -> Result<usize, String> {
    let wrapped = format!("<div>{html}</div>");
    let doc = roxmltree::Document::parse(&wrapped).map_err(|e| format!("not XHTML: {e}"))?;
    let mut tables = 0;
    for node in doc.descendants().filter(|n| n.is_element()) {
        let name = node.tag_name().name();
        if !HTML_ELEMENTS.contains(&name) {
            return Err(format!("unexpected element <{name}>"));
        }
        tables += usize::from(name == "table");
    }
    let text: String = doc
        .descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .collect();
    for (needle, what) in [
        ("`", "a backtick"),
        ("**", "Markdown bold"),
        ("$", "$-math"),
        ("|---", "a pipe-table rule"),
    ] {
        if text.contains(needle) {
            return Err(format!("{what} survives: {text:?}"));
        }
    }
    if text.lines().any(|l| l.trim_start().starts_with('|')) {
        return Err(format!("a pipe-table row survives: {text:?}"));
    }
    if !text.contains("\\(") {
        return Err(format!("no \\(..\\) math: {text:?}"));
    }
    Ok(tables)
}

/// Every numerical question of a Moodle quiz (parsed by a real XML parser): its name,
/// question text (HTML) and answer.
fn moodle_questions(xml: &str) -> Vec<(String, String, f64)> {
    let doc = roxmltree::Document::parse(xml).unwrap_or_else(|e| panic!("moodle.xml: {e}"));
    let quiz = doc.root_element();
    assert_eq!(quiz.tag_name().name(), "quiz");
    let text_of = |n: roxmltree::Node, tag: &str| -> String {
        let child = n
            .children()
            .find(|c| c.has_tag_name(tag))
            .unwrap_or_else(|| panic!("no <{tag}>"));
        let t = child
            .children()
            .find(|c| c.has_tag_name("text"))
            .unwrap_or(child);
        t.text().unwrap_or("").to_owned()
    };
    quiz.children()
        .filter(|q| q.has_tag_name("question") && q.attribute("type") == Some("numerical"))
        .map(|q| {
            assert_eq!(
                q.children()
                    .find(|c| c.has_tag_name("questiontext"))
                    .and_then(|c| c.attribute("format")),
                Some("html")
            );
            let answer = text_of(q, "answer").parse().expect("numeric answer");
            (text_of(q, "name"), text_of(q, "questiontext"), answer)
        })
        .collect()
}

#[test]
fn question_html_checker_catches_markdown_and_broken_html() {
    let good =
        "<p>Give \\(T\\) (slot <code>e1-T</code>).</p><table><tr><td>\\(1\\)</td></tr></table>";
    assert_eq!(check_question_html(good), Ok(1));
    for bad in [
        "<p>Give \\(T\\) (slot `e1-T`).</p>",
        "<p>\\(i\\)</p><p>| $i$ | joint |\n|---|---|</p>",
        "<p>\\(T\\)<br/>\n| 1 | R |</p>",
        "<p>**Key.** \\(T\\)</p>",
        "<p>Give $T$.</p>",
        "<p>Give \\(T\\)<p></p>",
        "<p>Give \\(T\\)</p><script>x</script>",
    ] {
        assert!(check_question_html(bad).is_err(), "{bad}");
    }
}

#[test]
fn moodle_questions_are_html_without_markdown() {
    // Koenig and numeric instances are the kinds with numeric slots; several seeds.
    let mut tables = 0;
    for seed in ["3", "7", "8"] {
        let d = tempfile::tempdir().unwrap();
        let o = exercise(
            d.path(),
            seed,
            &["--kinds", "koenig,numeric-instance", "--count", "4"],
        );
        assert!(o.status.success(), "{}", err(&o));
        let xml = std::fs::read_to_string(d.path().join("moodle.xml")).unwrap();
        let key: Value =
            serde_json::from_str(&std::fs::read_to_string(d.path().join("key.json")).unwrap())
                .unwrap();
        let numeric: Vec<&Value> = key["slots"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["type"] == "number")
            .collect();
        let questions = moodle_questions(&xml);
        assert_eq!(questions.len(), numeric.len());
        for ((name, html, answer), slot) in questions.iter().zip(&numeric) {
            assert_eq!(name, slot["id"].as_str().unwrap());
            // serde_json's default float parsing may be off by one ulp from Rust's
            // shortest round-trip text; 1e-12 relative is far below the 0.1 % tolerance.
            let want = slot["value"].as_f64().unwrap();
            assert!(
                (answer - want).abs() <= 1e-12 * want.abs(),
                "{name}: {answer} vs {want}"
            );
            let t = check_question_html(html).unwrap_or_else(|e| panic!("{name}: {e}"));
            // A numeric instance states its robot in a DH table.
            if slot["kind"] == "numeric-instance" {
                assert_eq!(t, 1, "{name}: {html}");
            }
            tables += t;
        }
    }
    assert!(tables > 0);
}

#[test]
fn exercise_writes_six_identical_files_per_seed_and_they_are_valid() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let o = exercise(a.path(), "21", &[]);
    assert!(o.status.success(), "{}", err(&o));
    assert!(exercise(b.path(), "21", &[]).status.success());
    for f in FILES {
        let x = std::fs::read(a.path().join(f)).unwrap();
        assert_eq!(x, std::fs::read(b.path().join(f)).unwrap(), "{f} differs");
        assert!(!x.is_empty());
    }
    let c = tempfile::tempdir().unwrap();
    assert!(exercise(c.path(), "22", &[]).status.success());
    assert_ne!(
        std::fs::read(a.path().join("key.json")).unwrap(),
        std::fs::read(c.path().join("key.json")).unwrap()
    );
    // Moodle: well-formed, one numerical question per numeric answer.
    let key: Value =
        serde_json::from_str(&std::fs::read_to_string(a.path().join("key.json")).unwrap()).unwrap();
    let slots = key["slots"].as_array().unwrap();
    // A number slot is one question; a matrix of numbers (the rigid-body kinds: every
    // entry a decimal) one question per entry.
    let is_number = |t: &str| {
        t.trim_start_matches('-').parse::<f64>().is_ok()
            || t.contains('/')
                && t.split('/')
                    .all(|x| x.trim_start_matches('-').parse::<f64>().is_ok())
    };
    let numeric: usize = slots
        .iter()
        .map(|s| match s["type"].as_str() {
            Some("number") => 1,
            Some("matrix") => {
                let entries: Vec<&str> = s["entries"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .flat_map(|r| r.as_array().unwrap())
                    .map(|e| e["text"].as_str().unwrap())
                    .collect();
                if entries.iter().all(|t| is_number(t)) {
                    entries.len()
                } else {
                    0
                }
            }
            _ => 0,
        })
        .sum();
    assert!(numeric > 3);
    for s in slots {
        assert!(s["id"].is_string() && s["kind"].is_string() && s["tolerance"].is_number());
        if s["type"] == "matrix" {
            assert!(
                s["entries"][0][0]["text"].is_string() && s["entries"][0][0]["latex"].is_string()
            );
        }
    }
    let xml = std::fs::read_to_string(a.path().join("moodle.xml")).unwrap();
    assert_eq!(moodle_questions(&xml).len(), numeric);
    assert_eq!(xml.matches("<tolerance>").count(), numeric);
    if latex::have_pdflatex() {
        for f in ["sheet.tex", "solutions.tex"] {
            // Compiles with no line overfull by more than 5 pt.
            latex::compile_and_check(a.path(), f);
        }
    }
}

#[test]
fn list_kinds_and_bad_usage() {
    let o = dynbook(&["exercise", "--list-kinds"]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    assert_eq!(out.lines().count(), 10);
    assert!(out.contains("numeric-instance"));
    assert!(out.contains("parametrization"));
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("x");
    let o = exercise(&out, "1", &["--kinds", "steiner,nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(err(&o).lines().count(), 1, "{}", err(&o));
    assert!(err(&o).contains("unknown kind 'nope'"), "{}", err(&o));
    assert!(!out.exists(), "no partial output");
    let o = exercise(&out, "1", &["--count", "0"]);
    assert_eq!(o.status.code(), Some(2));
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_owned()
}

#[test]
fn grade_scores_answers_and_reports_bad_files() {
    let d = tempfile::tempdir().unwrap();
    assert!(
        exercise(d.path(), "5", &["--kinds", "gravity,koenig,structure"])
            .status
            .success()
    );
    let key_path = d.path().join("key.json");
    let key: Value = serde_json::from_str(&std::fs::read_to_string(&key_path).unwrap()).unwrap();
    let keyp = key_path.to_str().unwrap();
    // Answers from the key: the gravity vector as a flat array, the rest as text.
    let mut answers = serde_json::Map::new();
    let mut toml = String::new();
    for s in key["slots"].as_array().unwrap() {
        let id = s["id"].as_str().unwrap().to_owned();
        let v = match s["type"].as_str().unwrap() {
            "matrix" => Value::Array(
                s["entries"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|r| r[0]["text"].clone())
                    .collect(),
            ),
            "number" => s["value"].clone(),
            "choice" => s["value"].clone(),
            _ => s["text"].clone(),
        };
        toml.push_str(&format!("{id} = {v}\n"));
        answers.insert(id, v);
    }
    let good = write(
        d.path(),
        "good.json",
        &Value::Object(answers.clone()).to_string(),
    );
    let o = dynbook(&["grade", "--key", keyp, "--answers", &good, "--json"]);
    assert!(o.status.success(), "{}", err(&o));
    let r: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["score"], r["max_score"], "{r}");
    let good_toml = write(d.path(), "good.toml", &toml);
    let o = dynbook(&["grade", "--key", keyp, "--answers", &good_toml]);
    assert!(o.status.success(), "{}", err(&o));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("total: 5.00 / 5"), "{table}");
    // A deliberately wrong answer: the gravity entry with a flipped sign.
    let gid = "e1-g";
    let g0 = answers[gid][0].as_str().unwrap().to_owned();
    answers[gid][0] = Value::String(format!("-({g0})"));
    let bad = write(
        d.path(),
        "bad.json",
        &Value::Object(answers.clone()).to_string(),
    );
    let o = dynbook(&["grade", "--key", keyp, "--answers", &bad]);
    assert!(o.status.success(), "grading is not a failure");
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("e1-g") && table.contains("wrong"), "{table}");
    assert!(!table.contains("total: 5.00"), "{table}");
    // Unknown slot, malformed files: exit 2, one line naming the file.
    answers.insert("e9-x".into(), Value::String("0".into()));
    let unknown = write(
        d.path(),
        "unknown.json",
        &Value::Object(answers).to_string(),
    );
    for (file, needle) in [
        (unknown, "unknown slot id 'e9-x'"),
        (write(d.path(), "broken.toml", "e1-g = [\n"), "broken.toml"),
        (write(d.path(), "broken.json", "{\"e1-g\": "), "broken.json"),
        (write(d.path(), "list.json", "[1]"), "expected a map"),
    ] {
        let o = dynbook(&["grade", "--key", keyp, "--answers", &file]);
        assert_eq!(o.status.code(), Some(2), "{file}");
        assert_eq!(err(&o).lines().count(), 1, "{}", err(&o));
        assert!(err(&o).contains(needle), "{}", err(&o));
    }
}

#[test]
fn grade_a_parametrization_answer_file() {
    let d = tempfile::tempdir().unwrap();
    assert!(
        exercise(d.path(), "4", &["--kinds", "parametrization"])
            .status
            .success()
    );
    let key_path = d.path().join("key.json");
    let keyp = key_path.to_str().unwrap();
    let key: Value = serde_json::from_str(&std::fs::read_to_string(&key_path).unwrap()).unwrap();
    let slots = key["slots"].as_array().unwrap();
    assert_eq!(slots[0]["type"], "coefficients");
    assert_eq!(slots[1]["type"], "regressor");
    let text = |v: &Value| v["text"].as_str().unwrap().to_owned();
    let a: Vec<String> = slots[0]["entries"]
        .as_array()
        .unwrap()
        .iter()
        .map(text)
        .collect();
    let y: Vec<Vec<String>> = slots[1]["entries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(text).collect())
        .collect();
    // The key with its first coefficient doubled and the first column of Y halved: a
    // different, equally valid parametrization, written as TOML.
    let mut a2 = a.clone();
    a2[0] = format!("2*({})", a[0]);
    let mut y2 = y.clone();
    for row in &mut y2 {
        row[0] = format!("1/2*({})", row[0]);
    }
    let toml_list = |v: &[String]| {
        format!(
            "[{}]",
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let rows = |m: &[Vec<String>]| {
        format!(
            "[{}]",
            m.iter()
                .map(|r| toml_list(r))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let good = write(
        d.path(),
        "good.toml",
        &format!("e1-a = {}\ne1-Y = {}\n", toml_list(&a2), rows(&y2)),
    );
    let o = dynbook(&["grade", "--key", keyp, "--answers", &good]);
    assert!(o.status.success(), "{}", err(&o));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("total: 2.00 / 2"), "{table}");
    // Only a doubled: Y a is no longer the model, said on the Y slot.
    let bad = write(
        d.path(),
        "bad.toml",
        &format!("e1-a = {}\ne1-Y = {}\n", toml_list(&a2), rows(&y)),
    );
    let o = dynbook(&["grade", "--key", keyp, "--answers", &bad]);
    assert!(o.status.success(), "grading is not a failure");
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("total: 0.00 / 2"), "{table}");
    assert!(table.contains("Y a is not the model"), "{table}");
    // A key whose regressor slot names a missing partner: exit 2, one line.
    let broken = std::fs::read_to_string(&key_path)
        .unwrap()
        .replace("\"coefficients\": \"e1-a\"", "\"coefficients\": \"e9-a\"");
    let bk = write(d.path(), "broken-key.json", &broken);
    let o = dynbook(&["grade", "--key", &bk, "--answers", &good]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert_eq!(err(&o).lines().count(), 1, "{}", err(&o));
    assert!(
        err(&o).contains("broken-key.json") && err(&o).contains("does not name it back"),
        "{}",
        err(&o)
    );
}

/// The files of a sheet that must not change when the exercise code is restructured
/// (issue 10). The snapshots in `tests/snapshots/exercise-seed<N>-*` were written by the
/// binary *before* the exercise kinds moved behind a trait, so they record the old
/// output, not the code under test's own. Since then the sheets are laid out by the page
/// layer: `key.json` is byte-identical; `sheet.md` has the same lines (blank lines are
/// laid out by the page template); `solutions.md` keeps every old line in order and adds
/// the check lines of each key and worked steps (issue 12). The `.tex` files changed layout on purpose (code
/// spans in `\texttt`, the key as a list) and are compiled by pdflatex elsewhere;
/// `moodle.xml` changed on purpose (Markdown through pulldown-cmark).
const SNAPSHOT_FILES: [&str; 1] = ["key.json"];

/// The sentence issue 15 added to the sheets' opening line.
const ISSUE15_TOLERANCE_NOTE: &str = " Numbers, and matrices of numbers, are accepted within 0.1 % of the key: give 4 significant digits. Formulas are compared exactly (fractions such as 1/3 are exact; a decimal coefficient needs 7 significant digits).";

/// The key with the issue-15 tolerance of the matrices of numbers (`primitive-inertia`,
/// `steiner`) written back as the snapshot's `1e-6`, after checking it is 0.1 %.
fn relabel_number_matrix_tolerance(key: &str) -> String {
    let mut out = String::new();
    let mut numeric_matrix = false;
    for line in key.split_inclusive('\n') {
        if line.contains("\"kind\":") {
            numeric_matrix = line.contains("\"primitive-inertia\"") || line.contains("\"steiner\"");
        }
        if numeric_matrix && line.trim_start().starts_with("\"tolerance\":") {
            assert_eq!(line.trim(), "\"tolerance\": 0.001,", "{line}");
            out.push_str(&line.replace("0.001", "1e-6"));
        } else {
            out.push_str(line);
        }
    }
    out
}

/// The snapshot as the page layer lays it out since issue 11: each display formula
/// through `page::layout` (broken into aligned rows when too wide), and a key matrix
/// too wide for its list item given entry by entry (the old line is dropped when the
/// new page has the slot's entry-by-entry line).
fn relayout(old: &str, new: &str) -> String {
    let mut out = Vec::new();
    for line in relayout::relayout(old).lines() {
        if let Some(rest) = line.strip_prefix("- `")
            && let Some((slot, _)) = rest.split_once("`: $\\begin{pmatrix}")
            && new.contains(&format!("- `{slot}`: entry $(1,1)$"))
        {
            continue;
        }
        out.push(line.to_owned());
    }
    out.join("\n")
}

fn non_blank(s: &str) -> Vec<&str> {
    s.lines().filter(|l| !l.trim().is_empty()).collect()
}

/// Issue 11: every formula is printed in its display form (m_1(a_1 − d_c1)^2 for the
/// expanded square) and laid out to fit; the display forms are checked against the exact
/// values in tests/suite/symbolic.rs and tests/suite/exercises.rs. Here each display block and each
/// inline formula becomes a placeholder, so the text around them is still compared.
fn without_math(s: &str) -> String {
    let mut out = String::new();
    let mut in_block = false;
    for line in s.lines() {
        if line.trim() == "$$" {
            if !in_block {
                out.push_str("$$(formula)$$\n");
            }
            in_block = !in_block;
            continue;
        }
        if in_block {
            continue;
        }
        for (k, piece) in line.split('$').enumerate() {
            if k > 0 {
                out.push('$');
            }
            out.push_str(if k % 2 == 1 { "(formula)" } else { piece });
        }
        out.push('\n');
    }
    out
}

#[test]
fn old_snapshots_are_decimalized_by_the_rule_only() {
    assert_eq!(decimalize("-\\frac{981}{100} c_2"), "-9.81 c_2");
    assert_eq!(decimalize("\"\\\\frac{24}{25}\""), "\"0.96\"");
    assert_eq!(
        decimalize("\\frac{1}{2} m + \\frac{1}{75}"),
        "\\frac{1}{2} m + \\frac{1}{75}"
    );
    assert_eq!(
        decimalize("69/200*m1 + 1/2*m2 + pi/2 + q_1/5"),
        "0.345*m1 + 1/2*m2 + pi/2 + q_1/5"
    );
}

/// A key answer is listed as `$latex$ (`text`)`, or as `$text$` alone when the two are
/// the same, which decimals made common (issue 11): old lines mapped to that form.
fn same_key_once(s: &str) -> String {
    s.lines()
        .map(|l| {
            if let Some((head, tail)) = l.split_once(": $")
                && let Some((math, text)) = tail.split_once("$ (`")
                && text.strip_suffix("`)") == Some(math)
            {
                return format!("{head}: ${math}$\n");
            }
            format!("{l}\n")
        })
        .collect()
}

fn snapshot_differs(name: &str, got: &str) -> Option<String> {
    let path = format!("{}/tests/snapshots/{name}", env!("CARGO_MANIFEST_DIR"));
    let want = new_velocity_labels(&decimalize(
        &std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}")),
    ));
    if got == want {
        return None;
    }
    let line = got
        .lines()
        .zip(want.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(got.lines().count().min(want.lines().count()));
    Some(format!(
        "{name} differs from its snapshot at line {}:\n got: {:?}\nwant: {:?}",
        line + 1,
        got.lines().nth(line),
        want.lines().nth(line)
    ))
}

#[test]
fn sheets_and_keys_keep_their_snapshot_content() {
    // Seed 7 with 9 exercises has every kind once; seed 11 with 18 has every kind twice.
    for (seed, count) in [("7", "9"), ("11", "18")] {
        let d = tempfile::tempdir().unwrap();
        let o = exercise(d.path(), seed, &["--count", count]);
        assert!(o.status.success(), "{}", err(&o));
        for f in SNAPSHOT_FILES {
            let got = std::fs::read_to_string(d.path().join(f)).unwrap();
            // Issue 12: the Q3 slot's prompt names (M⁻¹)_21, not m_12; mapped back so that
            // every other byte is still compared.
            let got = got.replace(
                "does u_1 alone accelerate joint 2 ((M^-1)_21 != 0)?",
                "does u_1 alone accelerate joint 2 (m_12 != 0)?",
            );
            // Issue 15: matrices of numbers (the rigid-body kinds) carry the 0.1 % of
            // numbers instead of 1e-6; every other byte is unchanged.
            let got = relabel_number_matrix_tolerance(&got);
            // Issue 11: the LaTeX of an answer is the display form now (m_1(a_1 − d_c1)^2
            // instead of the expanded square), on purpose; the `text` lines, which the
            // grader reads, and every other byte are still compared.
            let name = format!("exercise-seed{seed}-{f}");
            let path = format!("{}/tests/snapshots/{name}", env!("CARGO_MANIFEST_DIR"));
            let want = new_velocity_labels(&decimalize(&std::fs::read_to_string(&path).unwrap()));
            let no_latex = |s: &str| -> Vec<String> {
                s.lines()
                    .filter(|l| !l.trim_start().starts_with("\"latex\":"))
                    .map(String::from)
                    .collect()
            };
            assert_eq!(
                no_latex(&got),
                no_latex(&want),
                "{name} differs from its snapshot"
            );
            assert_eq!(got.lines().count(), want.lines().count(), "{name}");
            if f != "key.json"
                && let Some(diff) = snapshot_differs(&name, &got)
            {
                panic!("{diff}");
            }
        }
        let snap = |f: &str| {
            new_velocity_labels(&decimalize(
                &std::fs::read_to_string(format!(
                    "{}/tests/snapshots/exercise-seed{seed}-{f}",
                    env!("CARGO_MANIFEST_DIR")
                ))
                .unwrap(),
            ))
        };
        let got_sheet = std::fs::read_to_string(d.path().join("sheet.md")).unwrap();
        // Issue 15: the sheet says how many significant digits are needed.
        let got_sheet = got_sheet.replace(ISSUE15_TOLERANCE_NOTE, "");
        // Issue 12: Q3 of the structure exercise is asked through M⁻¹, not m_12.
        let want_sheet = relayout(&snap("sheet.md"), &got_sheet).replace(
            "i.e. is $m_{12} \\neq 0$?",
            "i.e. is $(M^{-1})_{21} \\neq 0$?",
        );
        assert_eq!(
            non_blank(&without_math(&got_sheet)),
            non_blank(&without_math(&want_sheet)),
            "seed {seed}"
        );
        let got = std::fs::read_to_string(d.path().join("solutions.md"))
            .unwrap()
            .replace(ISSUE15_TOLERANCE_NOTE, "");
        // Issue 12: Q3 through M⁻¹ (statement and answer reworded).
        let want = relayout(&same_key_once(&snap("solutions.md")), &got)
            .replace(
                "i.e. is $m_{12} \\neq 0$?",
                "i.e. is $(M^{-1})_{21} \\neq 0$?",
            )
            .replace(
                "yes, $m_{12} \\neq 0$ couples the joints",
                "yes: $(M^{-1})_{21} = \\operatorname{adj}(M)_{21}/\\det M \\neq 0$, so $\\ddot q_2 = (M^{-1})_{21}u_1$ at rest",
            )
            .replace("no, $m_{12} = 0$", "no: $(M^{-1})_{21} = 0$ identically");
        let (got, want) = (without_math(&got), without_math(&want));
        let (got, mut want) = (non_blank(&got), non_blank(&want));
        // Issue 12: the structure answers' one-paragraph summary "(Q1) … (Q2) … (Q3) …" is
        // now worked in steps (tested in tests/suite/exercises.rs); the entries of M stay.
        want.retain(|l| !l.starts_with("(Q1) "));
        // Every old line is still there, in order; what is new is the checks of each key,
        // the page's verification summary and worked steps added to the solutions.
        let mut it = want.iter().peekable();
        for line in &got {
            if it.peek() == Some(&line) {
                it.next();
            }
        }
        assert!(
            it.peek().is_none(),
            "seed {seed}: old line missing: {:?}",
            it.peek()
        );
        assert!(
            got.iter().any(|l| l.starts_with("> ✔")),
            "the keys show their checks"
        );
    }
}

#[test]
fn a_changed_sheet_is_caught_by_the_snapshot_comparison() {
    // The comparison itself must be able to fail: one changed character is reported.
    let name = "exercise-seed7-key.json";
    let path = format!("{}/tests/snapshots/{name}", env!("CARGO_MANIFEST_DIR"));
    let mut text = new_velocity_labels(&decimalize(&std::fs::read_to_string(path).unwrap()));
    assert!(snapshot_differs(name, &text).is_none());
    text = text.replacen("\"e1-", "\"e2-", 1);
    assert!(snapshot_differs(name, &text).unwrap().contains("line"));
}
