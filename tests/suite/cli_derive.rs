//! `dynbook derive`: every shipped robot in every format, LaTeX that compiles, JSON with
//! the documented keys, determinism and clear errors.

use std::path::PathBuf;
use std::process::{Command, Output};

use crate::common::latex;

/// The shipped robots that every format is rendered for (shared by the export suite).
pub(crate) const ROBOTS: &[&str] = &[
    "pendulum",
    "pr",
    "rr_planar",
    "rrr_planar",
    "rp_planar",
    "anthropomorphic",
    "scara",
    "cylindrical",
    "puma560",
    "panda",
];

pub(crate) fn robot(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("robots")
        .join(format!("{name}.toml"))
        .display()
        .to_string()
}

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("runs")
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn every_robot_renders_in_every_format_and_the_latex_compiles() {
    let pdflatex = latex::have_pdflatex();
    let dir = tempfile::tempdir().unwrap();
    for name in ROBOTS {
        let path = robot(name);
        // The numeric verification at the default 5 random points runs once per robot (the
        // JSON call below); the Markdown and LaTeX calls render the same derivation and check
        // at one point, which is enough to render the check table.
        let md = dynbook(&["derive", &path, "--points", "1"]);
        assert!(md.status.success(), "{name}: {}", err(&md));
        let text = String::from_utf8(md.stdout).unwrap();
        assert!(text.starts_with("# Dynamic model"), "{name}");
        for section in [
            "## Setup",
            "## The inertia matrix",
            "## Christoffel symbols",
            "## Structural properties",
        ] {
            assert!(text.contains(section), "{name}: no {section}");
        }
        assert!(text.contains("Verified exactly"), "{name}");
        assert!(text.contains("Checked numerically"), "{name}");

        let json = dynbook(&["derive", &path, "--format", "json"]);
        assert!(json.status.success(), "{name}: {}", err(&json));
        let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
        for key in ["M", "c", "g", "C", "S", "T", "checks"] {
            assert!(v.get(key).is_some(), "{name}: no key {key}");
        }
        let m00 = &v["M"][0][0];
        assert!(
            m00["text"].is_string() && m00["latex"].is_string(),
            "{name}"
        );
        // The plain text reads back to the same value.
        let text00 = m00["text"].as_str().unwrap();
        assert!(dynbook::symbolic::parse(text00).is_ok(), "{name}: {text00}");

        let tex = dir.path().join(format!("{name}.tex"));
        let o = dynbook(&[
            "derive",
            &path,
            "--format",
            "tex",
            "--points",
            "1",
            "--out",
            tex.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{name}: {}", err(&o));
        if pdflatex {
            // Compiles, and nothing sticks out into the margin (long sums are broken,
            // wide matrices shown entry by entry: `page::layout`).
            latex::compile_and_check(dir.path(), &format!("{name}.tex"));
        }
    }
}

/// The overfull check of the test above catches a line that sticks out: the same
/// preamble with one formula no layout pass has broken.
#[test]
fn an_overfull_formula_is_caught() {
    if !latex::have_pdflatex() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // The message of the check on a document of the pages' preamble with `body`.
    let rejected = |name: &str, body: String, why: &str| -> String {
        let doc = format!(
            "\\documentclass[11pt,a4paper]{{article}}\n\\usepackage{{amsmath}}\n\\usepackage[margin=2.5cm]{{geometry}}\n\\begin{{document}}\n{body}\n\\end{{document}}\n"
        );
        std::fs::write(dir.path().join(name), doc).unwrap();
        std::panic::catch_unwind(|| latex::compile_and_check(dir.path(), name))
            .expect_err(why)
            .downcast::<String>()
            .map(|s| *s)
            .unwrap_or_default()
    };
    let terms: Vec<String> = (1..=40).map(|i| format!("a_{{{i}}} b_{{{i}}}")).collect();
    let message = rejected(
        "wide.tex",
        format!("\\[ x = {} \\]", terms.join(" + ")),
        "an unbroken 40-term sum must be reported",
    );
    assert!(message.contains("outside the text block"), "{message}");
    // A display taller than the page, set as one unbreakable `aligned` box (as pages were
    // before they used `align*`), runs off the page bottom: an overfull \vbox.
    let rows: Vec<String> = (1..=80)
        .map(|i| format!("x_{{{i}}} &= a_{{{i}}}"))
        .collect();
    let message = rejected(
        "tall.tex",
        format!(
            "\\[ \\begin{{aligned}} {} \\end{{aligned}} \\]",
            rows.join(" \\\\ ")
        ),
        "an unbreakable 80-row display must be reported",
    );
    assert!(message.contains("vbox"), "{message}");
    assert!(latex::overfull("Overfull \\hbox (4.9pt too wide) in paragraph").is_empty());
    assert_eq!(
        latex::overfull("Overfull \\vbox (30.5pt too high) has occurred while \\output is active")
            [0]
        .0,
        30.5
    );
    assert_eq!(
        latex::overfull("Overfull \\hbox (12.5pt too wide) detected at line 3")[0].0,
        12.5
    );
}

#[test]
fn derive_is_deterministic() {
    let a = dynbook(&["derive", &robot("anthropomorphic"), "--format", "tex"]);
    let b = dynbook(&["derive", &robot("anthropomorphic"), "--format", "tex"]);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn pr_json_has_the_course_notes_model() {
    let o = dynbook(&["derive", &robot("pr"), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let eq = |text: &str, want: &str| {
        dynbook::symbolic::parse(text).unwrap() == dynbook::symbolic::parse(want).unwrap()
    };
    assert!(eq(
        v["M"][0][1]["text"].as_str().unwrap(),
        "-m2*d_c2*sin(q2)"
    ));
    assert!(eq(
        v["c"][0]["text"].as_str().unwrap(),
        "-m2*d_c2*cos(q2)*qd2^2"
    ));
    assert!(v["checks"]["checks"].as_array().unwrap().len() >= 10);
}

#[test]
fn numeric_flag_substitutes_values() {
    let o = dynbook(&[
        "derive",
        &robot("rr_planar"),
        "--numeric",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let m22 = v["M"][1][1]["text"].as_str().unwrap();
    // I_c2zz + m2 d_c2² = 0.02 + 1.5 · 0.2² = 0.08 exactly.
    assert!(
        dynbook::symbolic::parse(m22).unwrap() == dynbook::symbolic::parse("2/25").unwrap(),
        "{m22}"
    );
}

/// The SCARA of the issue prints decimals as decimals (m_11 = 0.96 c_2 + 1.7616, the
/// issue's numbers; by hand the c_2 coefficient is 2 a_1 (m_2 d_c2 + (m_3 + m_4) a_2) =
/// 2 · 0.4 · (5 · 0.15 + 1.5 · 0.3) = 0.96, and g_0 = 9.81), and the rounded
/// JSON of a robot with long coefficients stays within its stated bound of the exact one.
#[test]
fn numeric_json_prints_decimals_and_rounds_within_its_bound() {
    use dynbook::symbolic::{Point, parse};
    let json = |args: &[&str]| -> serde_json::Value {
        let o = dynbook(args);
        assert!(o.status.success(), "{}", err(&o));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let scara = robot("scara");
    let v = json(&["derive", &scara, "--numeric", "--format", "json"]);
    assert_eq!(v["M"][0][0]["latex"], "0.96 c_2 + 1.7616");
    assert_eq!(v["rounded"]["digits"], 6);
    let page = dynbook(&["derive", &scara]);
    assert!(String::from_utf8_lossy(&page.stdout).contains("-9.81"));
    // Without --numeric nothing is rounded.
    let v = json(&["derive", &scara, "--format", "json"]);
    assert!(v.get("rounded").is_none());

    // The anthropomorphic arm with its values: coefficients are products of several
    // decimals, longer than 3 digits, so --digits 3 really rounds.
    let arm = robot("anthropomorphic");
    let exact = json(&[
        "derive",
        &arm,
        "--numeric",
        "--format",
        "json",
        "--digits",
        "0",
    ]);
    let rounded = json(&[
        "derive",
        &arm,
        "--numeric",
        "--format",
        "json",
        "--digits",
        "3",
        "--include",
        "c",
    ]);
    assert!(exact.get("rounded").is_none());
    let mut changed = 0;
    let p = Point::new(&[0.3, -1.1, 2.0], &[0.7, -0.4, 1.3], &[0.0; 3]);
    for (a, b) in [("M", 3), ("c", 1), ("g", 1)]
        .iter()
        .flat_map(|&(k, cols)| (0..3).flat_map(move |r| (0..cols).map(move |c| (k, r, c))))
        .map(|(k, r, c)| {
            let at = |v: &serde_json::Value| {
                let e = if k == "M" { &v[k][r][c] } else { &v[k][r] };
                parse(e["text"].as_str().unwrap()).unwrap()
            };
            (at(&exact), at(&rounded))
        })
    {
        let (x, y) = (a.eval(&p).unwrap(), b.eval(&p).unwrap());
        let scale = a.eval_magnitude(&p).unwrap();
        // The stated bound ½·10^(1−3) of the sum of |terms|; 1e-12 covers f64 evaluation.
        assert!(
            (x - y).abs() <= 0.5e-2 * scale + 1e-12 * (1.0 + scale),
            "{x} vs {y}"
        );
        changed += usize::from(a != b);
    }
    assert!(changed > 0, "--digits 3 rounded nothing");
    let o = dynbook(&["derive", &arm, "--numeric", "--digits", "41"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Whether a formula has a fraction of two numbers (`\frac{1081}{3750}`), which a
/// numeric page never prints (`\frac12`, `\frac{d}{dt}` of the prose are not numbers).
fn has_numeric_fraction(page: &str) -> bool {
    page.match_indices("\\frac{").any(|(at, _)| {
        let rest = &page[at + 6..];
        let num: String = rest.chars().take_while(char::is_ascii_digit).collect();
        !num.is_empty()
            && rest[num.len()..].starts_with("}{")
            && rest[num.len() + 2..].starts_with(|c: char| c.is_ascii_digit())
    })
}

/// The SCARA's page is numeric (issue 11): every coefficient is a decimal, each
/// constant m_kj is within the stated 5·10⁻⁶ (relative) of the exact value of the
/// exact JSON (`--digits 0`, compared in f64: an independent route), and its relation
/// is `\approx` exactly when the printed decimal is not the exact rational. The
/// symbolic RR page keeps the fractions of the formulas and has no `\approx`.
#[test]
fn numeric_pages_print_decimals_and_mark_the_rounded_ones() {
    use dynbook::symbolic::parse;
    let scara = robot("scara");
    let o = dynbook(&["derive", &scara]);
    assert!(o.status.success(), "{}", err(&o));
    let page = String::from_utf8(o.stdout).unwrap();
    assert!(!has_numeric_fraction(&page));
    assert!(page.contains("rounded to 6"), "the page says how once");
    let o = dynbook(&[
        "derive",
        &scara,
        "--numeric",
        "--format",
        "json",
        "--digits",
        "0",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (mut rounded, mut exact_shown) = (0, 0);
    for k in 0..4 {
        for j in k..4 {
            let e = parse(v["M"][k][j]["text"].as_str().unwrap()).unwrap();
            let Some(exact) = e.as_rational().filter(|_| !e.is_zero()) else {
                continue;
            };
            let lhs = format!("m_{{{}{}}} ", k + 1, j + 1);
            let line = page
                .lines()
                .find(|l| l.starts_with(&lhs))
                .unwrap_or_else(|| panic!("{lhs}not on the page"));
            let (rel, num) = line[lhs.len()..].split_once(' ').unwrap();
            let printed = parse(num).unwrap().as_rational().unwrap();
            let x: f64 = num.parse().unwrap();
            let want = num_traits::ToPrimitive::to_f64(&exact).unwrap();
            // Rounding to 6 significant digits: at most ½·10⁻⁵ relatively; 4 ulps for
            // the two conversions to f64.
            assert!(
                (x - want).abs() <= (5e-6 + 4.0 * f64::EPSILON) * want.abs(),
                "{line}: exact {want}"
            );
            if printed == exact {
                assert_eq!(rel, "=", "{line}");
                exact_shown += 1;
            } else {
                assert_eq!(rel, "\\approx", "{line}");
                rounded += 1;
            }
        }
    }
    assert!(
        rounded > 0 && exact_shown > 0,
        "{rounded} rounded, {exact_shown} exact"
    );

    let o = dynbook(&["derive", &robot("rr_planar")]);
    let rr = String::from_utf8(o.stdout).unwrap();
    assert!(has_numeric_fraction(&rr) && rr.contains("\\frac{1}{2}"));
    assert!(!rr.contains("\\approx") && !rr.contains('\u{E000}'));
    assert!(!page.contains('\u{E000}'));
}

/// A rounded numeric JSON is compact: M and g by default, c, C, S, T on request
/// (`--include`), every entry once as `text` (plus `latex` when it has a display form).
/// Every printed entry parses and equals the exact entry of the exact JSON rounded to
/// the same digits (a second path: the exact document, parsed and rounded here).
#[test]
fn rounded_numeric_json_is_compact_and_equals_the_rounded_exact_entries() {
    use dynbook::symbolic::parse;
    let arm = robot("anthropomorphic");
    let json = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["derive", &arm, "--numeric", "--format", "json"];
        args.extend(extra);
        let o = dynbook(&args);
        assert!(o.status.success(), "{}", err(&o));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let exact = json(&["--digits", "0"]);
    let compact = json(&[]);
    for key in ["M", "g", "checks", "rounded"] {
        assert!(compact.get(key).is_some(), "no {key}");
    }
    for key in ["c", "C", "S", "T"] {
        assert!(compact.get(key).is_none(), "{key} without --include");
        assert!(exact.get(key).is_some(), "the exact JSON lost {key}");
    }
    let full = json(&["--include", "c,C,S,T"]);
    fn leaves<'a>(v: &'a serde_json::Value, out: &mut Vec<&'a serde_json::Value>) {
        match v {
            serde_json::Value::Array(a) => a.iter().for_each(|x| leaves(x, out)),
            x => out.push(x),
        }
    }
    let mut n = 0;
    for key in ["M", "g", "c", "C", "S", "T"] {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        leaves(&exact[key], &mut a);
        leaves(&full[key], &mut b);
        assert_eq!(a.len(), b.len(), "{key}");
        for (x, y) in a.iter().zip(&b) {
            let obj = y.as_object().unwrap();
            assert!(
                obj.keys().all(|k| k == "text" || k == "latex"),
                "{key}: {y}"
            );
            let want = parse(x["text"].as_str().unwrap())
                .unwrap()
                .round_coefficients(6);
            assert_eq!(parse(y["text"].as_str().unwrap()).unwrap(), want, "{key}");
            n += 1;
        }
    }
    assert!(n > 30, "{n} entries");
    assert_eq!(compact["M"], full["M"]);
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn bad_inputs_are_one_line_errors_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let non_pi = write(
        dir.path(),
        "twist.toml",
        "name = \"x\"\n[[joints]]\nkind = \"revolute\"\nalpha = 0.3\n[[links]]\nmass = 1\ncom = [0, 0, 0]\ninertia = { xx = 1, yy = 1, zz = 1 }\n",
    );
    let missing = write(
        dir.path(),
        "free.toml",
        "name = \"x\"\n[[joints]]\nkind = \"revolute\"\na = \"l1\"\n[[links]]\nmass = 1\ncom = [0, 0, 0]\ninertia = { xx = 1, yy = 1, zz = 1 }\n",
    );
    let urdf = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/arm_chain.urdf")
        .display()
        .to_string();
    let out = dir.path().join("out.md");
    let pr = robot("pr");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["derive", &non_pi], "multiples of pi"),
        (
            vec!["derive", &missing, "--numeric"],
            "needs a value for symbol 'l1'",
        ),
        (vec!["derive", &urdf], "needs a DH table"),
        (
            vec!["derive", "/nonexistent/robot.toml"],
            "/nonexistent/robot.toml",
        ),
    ];
    for (args, expect) in cases {
        let mut args = args.clone();
        let out_s = out.to_str().unwrap();
        args.extend(["--out", out_s]);
        let o = dynbook(&args);
        let e = err(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(expect), "{args:?}: expected '{expect}' in {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(!out.exists(), "no partial output");
    }
    // A usage error (clap's message, with its usage hint) is exit 2 as well.
    let o = dynbook(&["derive", &pr, "--points", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("--points"));
    // Symbols without values are fine for the exact derivation itself.
    let o = dynbook(&["derive", &missing]);
    assert!(o.status.success(), "{}", err(&o));
}

/// The JSON's third field per entry, `display`, is the display form in the plain-text
/// syntax: `dynbook expr` parses it, `dynbook expr --equal` confirms it equals `text`.
#[test]
fn json_display_field_equals_text() {
    let o = dynbook(&["derive", &robot("rr_planar"), "--format", "json"]);
    assert!(o.status.success(), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut entries: Vec<&serde_json::Value> = Vec::new();
    for key in ["M", "S"] {
        for row in v[key].as_array().unwrap() {
            entries.extend(row.as_array().unwrap());
        }
    }
    entries.extend(v["c"].as_array().unwrap());
    entries.extend(v["g"].as_array().unwrap());
    assert!(entries.len() >= 12);
    for e in entries {
        let (text, display) = (e["text"].as_str().unwrap(), e["display"].as_str().unwrap());
        let eq = dynbook(&["expr", "--equal", display, text]);
        assert!(eq.status.success(), "{display} vs {text}: {}", err(&eq));
        assert!(dynbook(&["expr", "--", display]).status.success());
    }
    // The short form of the course notes: m12 = I_c2zz + m2 d_c2 (l1 c2 + d_c2).
    assert_eq!(
        v["M"][0][1]["display"].as_str().unwrap(),
        "I_c2zz + m2*d_c2*(l1*cos(q2) + d_c2)"
    );
}

/// The op counts of the displayed M and c (SymPy's count_ops convention, summed over
/// all entries) are no larger than SymPy's trigsimp reaches (numbers from issue 11).
#[test]
fn display_op_counts_within_the_sympy_targets() {
    for (name, m_target, c_target) in [
        ("rr_planar", 29, 15),
        ("rrr_planar", 139, 136),
        ("elbow3r", 62, 192),
    ] {
        let o = dynbook(&["derive", &robot(name), "--format", "json"]);
        assert!(o.status.success(), "{}", err(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let ops = |e: &serde_json::Value| {
            let x = dynbook::symbolic::parse(e["text"].as_str().unwrap()).unwrap();
            x.display().unwrap().count_ops()
        };
        let m: usize = v["M"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap())
            .map(ops)
            .sum();
        let c: usize = v["c"].as_array().unwrap().iter().map(ops).sum();
        assert!(m <= m_target, "{name}: M has {m} ops, SymPy {m_target}");
        assert!(c <= c_target, "{name}: c has {c} ops, SymPy {c_target}");
    }
}
