//! Reliability, round 3 (issue 29): the commands added since round 2 under bad input,
//! faults and load. Each bad input gives exit 2, one line on standard error naming the
//! file and the rule, and no output; each bounded computation stops at its documented
//! limit.

use std::path::Path;
use std::process::{Command, Output, Stdio};

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run dynbook")
}

fn dynbook_env(args: &[&str], var: &str, value: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env(var, value)
        .args(args)
        .output()
        .expect("run dynbook")
}

/// Exit 2, exactly one line on stderr containing `needle`, no panic, nothing on stdout.
fn assert_one_line_error(o: &Output, what: &str, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{what}: {err}");
    assert_eq!(err.lines().count(), 1, "{what}: {err}");
    assert!(err.contains(needle), "{what}: expected {needle:?} in {err}");
    assert!(!err.contains("panicked"), "{what}: {err}");
    assert!(o.stdout.is_empty(), "{what}: output on stdout");
    // One line of reasonable length: long inputs are quoted shortened.
    assert!(
        err.len() < 2000,
        "{what}: an error line of {} bytes",
        err.len()
    );
}

/// A one-link arm in TOML with the given gravity and an extra `[values]` line.
fn one_link(gravity: &str, values: &str) -> String {
    format!(
        "name = \"one\"\ngravity = {gravity}\n[values]\n{values}\n[[joints]]\nkind = \"revolute\"\na = 1\n[[links]]\nmass = 1\ncom = [0.5, 0, 0]\ninertia = {{ xx = 0.01, yy = 0.01, zz = 0.01 }}\n"
    )
}

/// A chain of `n` revolute joints with unit links (TOML).
fn long_chain(n: usize) -> String {
    let mut s = String::from("name = \"long\"\ngravity = [0, 0, -9.81]\n");
    for _ in 0..n {
        s.push_str("\n[[joints]]\nkind = \"revolute\"\na = 0.1\n");
    }
    for _ in 0..n {
        s.push_str(
            "\n[[links]]\nmass = 1\ncom = [0.05, 0, 0]\ninertia = { xx = 0.01, yy = 0.01, zz = 0.01 }\n",
        );
    }
    s
}

/// The gravity vector shown on a numeric page is resolved with the derivation: a symbol
/// that cannot be one (`cos`) is an error of `derive`, not a 0 on the page.
#[test]
fn gravity_that_does_not_resolve_is_an_error_not_zero() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("g.toml");
    std::fs::write(&p, one_link("[0, 0, \"-cos\"]", "cos = 9.81")).unwrap();
    let o = dynbook(&["derive", p.to_str().unwrap(), "--numeric"]);
    assert_one_line_error(
        &o,
        "derive --numeric",
        "g.toml: gravity: 'cos' cannot be a symbol",
    );
    // The same file with a proper name shows its gravity symbol on the numeric page.
    std::fs::write(&p, one_link("[0, 0, \"-g0\"]", "g0 = 9.81")).unwrap();
    let o = dynbook(&["derive", p.to_str().unwrap(), "--numeric"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = String::from_utf8_lossy(&o.stdout);
    assert!(
        page.contains("g_0"),
        "the page shows the file's gravity symbol"
    );
}

/// Long decimals: refused with a short error (expr, answers, robot files), and an exact
/// power with a huge coefficient budget prints instead of panicking.
#[test]
fn long_decimals_and_coefficient_towers_do_not_panic() {
    let long = format!("0.{}", "1".repeat(65_536));
    let o = dynbook(&["expr", &long]);
    assert_one_line_error(&o, "expr 65536 digits", "at most 1000 digits");

    let o = dynbook(&["expr", "--max-coeff-bits", "1000000", "(((0.1)^64)^64)^16"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(2),
        "{err}"
    );
    if o.status.success() {
        // 0.1^65536 = 10^-65536: the printed decimal has 65536 digits after the point.
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            out.contains(&format!("0.{}1", "0".repeat(65_535))),
            "not the exact value"
        );
    } else {
        assert_eq!(err.lines().count(), 1, "{err}");
    }

    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("long.toml");
    std::fs::write(
        &p,
        one_link("[0, 0, -9.81]", "").replace("a = 1", &format!("a = \"{}\"", "1".repeat(5000))),
    )
    .unwrap();
    let o = dynbook(&["derive", p.to_str().unwrap(), "--numeric"]);
    assert_one_line_error(&o, "derive 5000-digit parameter", "long.toml: joint 1");
    assert!(String::from_utf8_lossy(&o.stderr).contains("more than the 64"));
}

/// Every input file is read with a bound: a device that never ends is refused after
/// 64 MiB (checked here on /dev/zero, which is fast) and a folder is an error.
#[test]
fn input_files_are_read_with_a_bound() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let text = dynbook::fsutil::read_text_limited(Path::new("/dev/zero"), 1000).unwrap_err();
    assert!(
        text.to_string()
            .contains("larger than the input limit of 1000 bytes"),
        "{text}"
    );
    let o = dynbook(&["check", "/dev/zero"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let d = tempfile::tempdir().unwrap();
    let e = dynbook::fsutil::read_text(d.path()).unwrap_err();
    assert!(e.to_string().contains("directory"), "{e}");
    let e = dynbook::fsutil::read_regular_text(Path::new("/dev/zero")).unwrap_err();
    assert!(e.to_string().contains("not a regular file"), "{e}");
}

/// Robot files have a documented joint bound; `check --samples` a bounded range;
/// `--max-terms 0` is refused like `DYNBOOK_MAX_TERMS=0`; `DYNBOOK_PROGRESS_AFTER`
/// that is not a number is an error.
#[test]
fn sizes_and_numeric_options_are_bounded() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("long.toml");
    std::fs::write(&p, long_chain(1000)).unwrap();
    let path = p.to_str().unwrap();
    for args in [
        vec!["check", path],
        vec!["eval", path, "--q", "0", "--qd", "0"],
        vec!["derive", path],
        vec!["simulate", path],
    ] {
        let o = dynbook(&args);
        assert_one_line_error(
            &o,
            args[0],
            "1000 joints, more than the 64 a robot may have",
        );
    }
    let o = dynbook(&["identify", path, "--data", "nothing.csv"]);
    assert_one_line_error(&o, "identify", "more than the 64 a robot may have");

    let o = dynbook(&[
        "check",
        "robots/pendulum.toml",
        "--samples",
        "18446744073709551615",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--samples"));

    let flag = dynbook(&["expr", "--max-terms", "0", "q1"]);
    assert_one_line_error(
        &flag,
        "--max-terms 0",
        "--max-terms 0: expected a positive integer",
    );
    let env = dynbook_env(&["expr", "q1"], "DYNBOOK_MAX_TERMS", "0");
    assert_one_line_error(&env, "DYNBOOK_MAX_TERMS=0", "expected a positive integer");

    let o = dynbook_env(
        &["derive", "robots/pendulum.toml"],
        "DYNBOOK_PROGRESS_AFTER",
        "banana",
    );
    assert_one_line_error(
        &o,
        "DYNBOOK_PROGRESS_AFTER=banana",
        "DYNBOOK_PROGRESS_AFTER",
    );
}

/// A CSV header of 100 000 columns is refused at once (it was quadratic), and values
/// that overflow the dynamics, or a subnormal time step, are errors naming the sample,
/// never a hang, a panic or `null` estimates.
#[test]
fn identify_refuses_overflowing_data() {
    let d = tempfile::tempdir().unwrap();
    let csv = d.path().join("wide.csv");
    let mut header = String::from("t");
    for j in 0..100_000 {
        header.push_str(&format!(",c{j}"));
    }
    std::fs::write(&csv, format!("{header}\n")).unwrap();
    let o = dynbook(&[
        "identify",
        "robots/rr_planar.toml",
        "--data",
        csv.to_str().unwrap(),
    ]);
    assert_one_line_error(&o, "wide header", "more than the 1000 accepted");

    let rows = |f: &dyn Fn(usize) -> String| {
        let mut s = String::from("t,q1,q2,qd1,qd2,u1,u2\n");
        for i in 0..50 {
            s.push_str(&f(i));
            s.push('\n');
        }
        s
    };
    let cases: [(&str, String, &str); 3] = [
        (
            "huge",
            rows(&|i| {
                format!(
                    "{},{},0.5,1e308,2,3,{}",
                    i as f64 * 0.01,
                    (i as f64).sin(),
                    i
                )
            }),
            "not finite",
        ),
        (
            "subnormal",
            rows(&|i| format!("{:e},0.1,0.2,{},2,3,4", i as f64 * 5e-324, i)),
            "central difference of qd1 is not finite",
        ),
        (
            "overflowing-u",
            rows(&|i| {
                format!(
                    "{},{},0.5,1,2,1e300,{}",
                    i as f64 * 0.01,
                    (i as f64 * 0.3).sin(),
                    1e300 * (i as f64 + 1.0)
                )
            }),
            "too large",
        ),
    ];
    for (name, text, needle) in cases {
        let csv = d.path().join(format!("{name}.csv"));
        std::fs::write(&csv, text).unwrap();
        for json in [false, true] {
            let mut args = vec![
                "identify",
                "robots/rr_planar.toml",
                "--data",
                csv.to_str().unwrap(),
            ];
            if json {
                args.push("--json");
            }
            let o = dynbook(&args);
            assert_one_line_error(&o, name, needle);
            assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("{name}.csv")));
        }
    }

    // A stacked regressor of more entries than the documented bound.
    let p = d.path().join("long.toml");
    std::fs::write(&p, long_chain(20)).unwrap();
    let csv = d.path().join("huge.csv");
    let o = dynbook(&[
        "identify",
        p.to_str().unwrap(),
        "--data",
        csv.to_str().unwrap(),
        "--states",
        "100000",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

/// Book directives: a FIFO is refused before it is opened (the build would block), a
/// 10 MB directive gives a short error line, and a simulate directive refuses unknown
/// and repeated keys.
#[test]
fn book_directives_refuse_fifos_giant_text_and_unknown_keys() {
    use dynbook::book::DynbookPreprocessor;
    use dynbook::homework::Catalog;
    let d = tempfile::tempdir().unwrap();
    let book = d.path().join("book");
    std::fs::create_dir_all(book.join("src")).unwrap();
    let pre = DynbookPreprocessor::new(Catalog::embedded().unwrap());
    #[cfg(unix)]
    {
        let fifo = d.path().join("pipe.toml");
        let made = Command::new("mkfifo")
            .arg(&fifo)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if made {
            for kind in ["derive", "regressor", "simulate"] {
                let text = format!("{{{{#dynbook {kind} pipe.toml}}}}");
                let e = pre.expand("ch.md", &text, &book).unwrap_err().to_string();
                assert!(e.contains("is not a regular file"), "{kind}: {e}");
            }
        }
    }
    let giant = format!("{{{{#dynbook derive {}}}}}", "x".repeat(10_000_000));
    let e = pre.expand("ch.md", &giant, &book).unwrap_err().to_string();
    assert!(e.len() < 2000, "an error of {} bytes", e.len());
    assert_eq!(e.lines().count(), 1);
    assert!(e.contains("more characters"), "{e}");

    for (args, needle) in [
        ("q0=1 q0=2", "q0=: given more than once"),
        ("speed=3", "speed=: unknown key for simulate"),
        ("trials=3", "trials=: unknown key for simulate"),
    ] {
        let text = format!("{{{{#dynbook simulate builtin:pendulum {args}}}}}");
        let e = pre.expand("ch.md", &text, &book).unwrap_err().to_string();
        assert!(e.contains(needle), "{args}: {e}");
    }
    // The keys the shipped chapters use are all accepted.
    let ok = "{{#dynbook simulate builtin:pendulum q0=1.5 t=0.5}}";
    assert!(pre.expand("ch.md", ok, &book).is_ok());
}

/// Markdown links from user text (a homework statement, a robot name) stay text: no
/// `javascript:` link reaches the built HTML.
#[test]
fn user_text_cannot_make_links() {
    use dynbook::page::Prose;
    let evil = "see [here](javascript:alert(1)) and ![x](javascript:alert(2))";
    let md = Prose::plain(evil).to_markdown();
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, pulldown_cmark::Parser::new(&md));
    assert!(!html.contains("href=\"javascript:"), "{html}");
    assert!(!html.contains("src=\"javascript:"), "{html}");
    assert!(html.contains("[here]"), "the text itself is kept: {html}");
    let user = Prose::user(evil).to_markdown();
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, pulldown_cmark::Parser::new(&user));
    assert!(!html.contains("javascript:alert(1)\""), "{html}");

    // Through the command: a robot named like a link.
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("r.toml");
    std::fs::write(
        &p,
        one_link("[0, 0, -9.81]", "")
            .replace("name = \"one\"", "name = \"[x](javascript:alert(1))\""),
    )
    .unwrap();
    let o = dynbook(&["derive", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = String::from_utf8_lossy(&o.stdout);
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, pulldown_cmark::Parser::new(&page));
    assert!(!html.contains("href=\"javascript:"), "{html}");
}

/// A budget error in `grade` says the answer is too large, not that it did not parse.
#[test]
fn grade_reports_a_budget_error_as_too_large() {
    let sheet =
        dynbook::exercise::generate(3, 1, &[dynbook::exercise::Kind::InertiaMatrix]).unwrap();
    let key = sheet.key();
    let slot = &key.slots[0];
    let dynbook::exercise::Expected::Matrix { entries, .. } = &slot.expected else {
        panic!("not a matrix slot")
    };
    let huge = "(q1+q2+q3+m1+m2+m3+a1+a2)^40";
    let r = dynbook::exercise::grade::compare_expr(slot, &entries[0][0].text, huge);
    assert!(r.message.contains("too large"), "{}", r.message);
    assert!(!r.message.contains("did not parse"), "{}", r.message);
}

/// Runs `grade` on a class folder; returns the output and the report folder's names.
fn grade_class(key: &Path, answers: &Path, out: &Path) -> (Output, Vec<String>) {
    let o = dynbook(&[
        "grade",
        "--key",
        key.to_str().unwrap(),
        "--answers",
        answers.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let mut names: Vec<String> = std::fs::read_dir(out)
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    (o, names)
}

/// Class grading: every student gets their own feedback file (`a.json`, `a.toml` and
/// `a.json.toml` collided), a 250-character file name and a 65 535-digit answer fail
/// only their own file, a folder, a FIFO and a dangling link are reported, a rerun with
/// fewer students removes the stale feedback, and a student name cannot inject a
/// formula into a semicolon-separated spreadsheet.
#[test]
fn class_grading_accounts_for_every_file() {
    let tmp = tempfile::tempdir().unwrap();
    let sheet = dynbook::exercise::generate(7, 3, &[]).unwrap();
    let key = tmp.path().join("key.json");
    std::fs::write(&key, dynbook::exercise::render::key_json(&sheet).unwrap()).unwrap();
    let slot = &sheet.key().slots[0].id;
    let answers = tmp.path().join("answers");
    std::fs::create_dir(&answers).unwrap();
    let long = format!("{}.toml", "s".repeat(245));
    for name in [
        "a.json",
        "a.toml",
        "a.json.toml",
        "x;=1+1;.toml",
        long.as_str(),
    ] {
        let text = if name.ends_with(".json") {
            format!("{{\"{slot}\": \"1\"}}")
        } else {
            format!("{slot} = \"1\"\n")
        };
        std::fs::write(answers.join(name), text).unwrap();
    }
    std::fs::write(
        answers.join("digits.toml"),
        format!("{slot} = \"0.{}\"\n", "3".repeat(65_535)),
    )
    .unwrap();
    std::fs::create_dir(answers.join("folder.toml")).unwrap();
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(answers.join("gone.toml"), answers.join("dangling.toml"))
            .unwrap();
        let _ = Command::new("mkfifo")
            .arg(answers.join("pipe.json"))
            .status();
    }
    let out = tmp.path().join("report");
    let (o, names) = grade_class(&key, &answers, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let feedback: Vec<&String> = names
        .iter()
        .filter(|n| n.starts_with("feedback-"))
        .collect();
    let mut students = 6; // a.json, a.toml, a.json.toml, x;=1+1;, the long one, digits
    if cfg!(unix) {
        students += 2; // dangling.toml, pipe.json (if mkfifo ran)
    }
    let has_pipe = answers.join("pipe.json").exists();
    if cfg!(unix) && !has_pipe {
        students -= 1;
    }
    students += 1; // folder.toml
    assert_eq!(feedback.len(), students, "{names:?}");
    for n in &names {
        assert!(n.len() <= 255, "{n}");
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("folder.toml"),
        "folder.toml not in the summary"
    );
    if cfg!(unix) {
        assert!(summary.contains("dangling.toml"));
    }
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    // The 65 535-digit answer fails its own slot only: the file is graded.
    assert!(csv.contains("digits,digits.toml,graded"), "{csv}");
    // The name with semicolons is one quoted field in either separator.
    assert!(csv.contains("\"x;=1+1;\""), "{csv}");
    // Read as a spreadsheet with `;` as separator (quotes respected): no cell is a formula.
    for line in csv.lines() {
        let (mut fields, mut cur, mut quoted) = (Vec::new(), String::new(), false);
        for c in line.chars() {
            match c {
                '"' => quoted = !quoted,
                ';' if !quoted => fields.push(std::mem::take(&mut cur)),
                c => cur.push(c),
            }
        }
        fields.push(cur);
        for field in fields {
            assert!(!field.starts_with('='), "a formula cell: {line}");
        }
    }

    // A rerun with fewer students replaces the whole report.
    std::fs::remove_file(answers.join("a.toml")).unwrap();
    let (o, again) = grade_class(&key, &answers, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(again.len(), names.len() - 1, "{again:?}");

    // One file with the huge decimal, graded alone, is a one-line result (no panic).
    let o = dynbook(&[
        "grade",
        "--key",
        key.to_str().unwrap(),
        "--answers",
        answers.join("digits.toml").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.status.success(), "{err}");
}

/// `exercise --out DIR` keeps the mode of an existing folder (a private folder of keys
/// stays private).
#[cfg(unix)]
#[test]
fn exercise_out_keeps_the_folder_mode() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("keys");
    let run = || {
        dynbook(&[
            "exercise",
            "--seed",
            "3",
            "--count",
            "2",
            "--out",
            dir.to_str().unwrap(),
        ])
    };
    assert!(run().status.success());
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).unwrap();
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mode = std::fs::metadata(&dir).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o700);
}

/// Two practice directives in one chapter: no element id twice, and each block's boxes
/// name their own data.
#[test]
fn two_practice_directives_do_not_share_ids() {
    use dynbook::book::DynbookPreprocessor;
    use dynbook::homework::Catalog;
    let tmp = tempfile::tempdir().unwrap();
    let pre = DynbookPreprocessor::new(Catalog::embedded().unwrap());
    let text = "{{#dynbook practice 1 steiner}}\n\n{{#dynbook practice 2 steiner}}\n";
    let md = pre.expand("practice/two.md", text, tmp.path()).unwrap();
    let mut ids: Vec<&str> = md
        .match_indices(" id=\"")
        .map(|(i, _)| {
            let rest = &md[i + 5..];
            &rest[..rest.find('"').unwrap()]
        })
        .collect();
    let all = ids.len();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), all, "repeated ids: {ids:?}");
    assert!(md.contains("data-practice=\"0\"") && md.contains("data-practice=\"1\""));
    assert!(md.contains("id=\"dynbook-practice-data-1\""));
}

/// Wrong yes/no and joint-set answers get feedback and count among the wrong answers;
/// a number box states its tolerance rounded, relative to the key, not the key itself.
#[test]
fn choice_answers_get_feedback_and_tolerances_do_not_leak_the_key() {
    use dynbook::exercise::grade::{Answer, Verdict, grade};
    use dynbook::exercise::{Expected, Kind};
    let sheet = dynbook::exercise::generate(5, 2, &[Kind::Structure, Kind::Structure]).unwrap();
    let key = sheet.key();
    let mut answers = std::collections::BTreeMap::new();
    let mut asked = 0;
    for s in &key.slots {
        match &s.expected {
            Expected::Choice { value, options } => {
                let wrong = options.iter().find(|o| *o != value).unwrap().clone();
                answers.insert(s.id.clone(), Answer::One(wrong));
                asked += 1;
            }
            Expected::Joints { joints, .. } => {
                let wrong = if joints.contains(&1) { "none" } else { "q1" };
                answers.insert(s.id.clone(), Answer::One(wrong.to_owned()));
                asked += 1;
            }
            _ => {}
        }
    }
    assert!(asked > 0, "the structure kind asks yes/no or joint sets");
    let report = grade(&key, &answers, "s.toml").unwrap();
    for slot in report.slots.iter().filter(|s| answers.contains_key(&s.id)) {
        for e in &slot.entries {
            assert_eq!(e.verdict, Verdict::Wrong, "{}", slot.id);
            assert!(!e.message.is_empty(), "{}: empty feedback", slot.id);
            assert!(e.given.is_some(), "{}: not counted", slot.id);
        }
    }
    assert_eq!(
        dynbook::exercise::practice::tolerance_label(0.001433928125, 1.433928125),
        "0.1 %"
    );
    let sheet = dynbook::exercise::generate(2024, 1, &[Kind::NumericInstance]).unwrap();
    let md = dynbook::exercise::practice::markdown(&sheet, "../").unwrap();
    for s in &sheet.key().slots {
        if let Expected::Number { value, .. } = s.expected {
            let full = dynbook::number::format(s.tolerance, dynbook::number::Style::RoundTrip);
            assert!(
                !md.contains(&format!("within {full} of the key")) || value == 0.0,
                "{}: the label gives the tolerance in full",
                s.id
            );
        }
    }
}

/// `regressor` has a work budget counted before the work starts (`--max-work`, the term
/// products of writing the torques in the joint angles): past it one line naming the file
/// and the flag, exit 2, no output file; the same robot fits the default.
#[test]
fn regressor_work_is_bounded() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("y.md");
    let out_s = out.to_str().unwrap();
    let o = dynbook(&[
        "regressor",
        "robots/rrr_planar.toml",
        "--max-work",
        "100",
        "--out",
        out_s,
    ]);
    assert_one_line_error(
        &o,
        "regressor --max-work 100",
        "robots/rrr_planar.toml: regressor:",
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("budget of 100") && err.contains("--max-work"),
        "{err}"
    );
    assert!(!out.exists(), "no partial output");
    let o = dynbook(&["regressor", "robots/rrr_planar.toml", "--max-work", "0"]);
    assert_one_line_error(&o, "regressor --max-work 0", "--max-work");
    let o = dynbook(&["regressor", "robots/rrr_planar.toml", "--out", out_s]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.exists());
}

/// The bound of the budget: writing a planar chain's torques in the joint angles takes
/// at most `joint_basis_work` term products, so at least as many as the terms it gives
/// (counted independently, from the rewritten value); and the bound grows at least
/// fourfold per joint of a symbolic planar chain, which puts a planar 10R (whose
/// derivation alone takes seconds) far past the default budget without running it.
#[test]
fn regressor_work_bound_holds_and_grows_with_planar_chains() {
    use dynbook::lagrange::{DeriveOptions, derive};
    use dynbook::regressor::{MAX_WORK, torque};
    let chain = |n: usize| {
        let mut s =
            String::from("name = \"planar\"\ndh = \"modified\"\ngravity = [0, \"-g0\", 0]\n");
        for i in 1..=n {
            s.push_str("\n[[joints]]\nkind = \"revolute\"\n");
            if i > 1 {
                s.push_str(&format!("a = \"l{}\"\n", i - 1));
            }
        }
        for i in 1..=n {
            s.push_str(&format!(
                "\n[[links]]\nmass = \"m{i}\"\ncom = [\"d_c{i}\", 0, 0]\ninertia = {{ xx = \"I_c{i}xx\", yy = \"I_c{i}yy\", zz = \"I_c{i}zz\" }}\n"
            ));
        }
        s
    };
    let d = tempfile::tempdir().unwrap();
    let mut works = Vec::new();
    for n in 2..=5 {
        let path = d.path().join(format!("r{n}.toml"));
        std::fs::write(&path, chain(n)).unwrap();
        let model = dynbook::robot::Model::load(&path).unwrap();
        let derived = derive(&model, DeriveOptions::default()).unwrap();
        let mut work = 0u128;
        for t in torque(&derived.data) {
            let w = t.joint_basis_work();
            assert!(
                w >= t.monomials().len() as u128,
                "n = {n}: bound below the terms"
            );
            work += w;
        }
        works.push(work);
    }
    for w in works.windows(2) {
        assert!(
            w[1] >= 4 * w[0],
            "the work grows at least fourfold per joint: {works:?}"
        );
    }
    // Five more joints multiply the 5R's work by at least 4^5.
    assert!(works[3] * 4u128.pow(5) > MAX_WORK, "{works:?}");
}

/// Progress and an error: on a terminal the status line of `derive` is erased before the
/// error, so exactly the one error line is left; on a pipe (a log, a script) there is
/// no progress, so stderr is exactly the error line.
#[test]
fn progress_and_an_error_leave_one_line() {
    use crate::common::terminal::{run_on_terminal, screen};
    let args = ["derive", "robots/rrr_planar.toml", "--max-terms", "40"];
    let o = dynbook_env(&args, "DYNBOOK_PROGRESS_AFTER", "0");
    assert_one_line_error(&o, "derive on a pipe", "too large");
    let (code, raw) = run_on_terminal(&args, &[("DYNBOOK_PROGRESS_AFTER", "0")]);
    assert_eq!(code, Some(2), "{raw}");
    assert!(
        raw.contains("dynbook derive: "),
        "progress was shown: {raw:?}"
    );
    let shown = screen(&raw);
    assert_eq!(shown.len(), 1, "{shown:?}");
    assert!(
        shown[0].starts_with("dynbook: error: ") && shown[0].contains("too large"),
        "{shown:?}"
    );
}
