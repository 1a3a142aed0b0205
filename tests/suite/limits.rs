//! Bounded work and one-line errors (issue 13): each bad input below gives exit 2,
//! exactly one line on standard error and no standard output, quickly.

use std::process::{Command, Output};

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run dynbook")
}

fn assert_one_line_error(args: &[&str], needle: &str) {
    let o = dynbook(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected {needle:?} in {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn usage_errors_are_one_line() {
    assert_one_line_error(&["expr", "--bogus"], "unexpected argument '--bogus'");
    assert_one_line_error(&["frobnicate"], "unrecognized subcommand");
    assert_one_line_error(&["expr"], "required arguments were not provided");
    assert_one_line_error(&["learn", "builtin:pendulum"], "--trajectory");
    // Help and version still print normally.
    assert!(dynbook(&["--version"]).status.success());
    assert!(dynbook(&["expr", "--help"]).status.success());
}

#[test]
fn user_text_with_newlines_stays_on_one_line() {
    assert_one_line_error(&["expr", "a\nb"], "a\\nb");
    assert_one_line_error(&["homework", "no\nsuch\u{1b}[31m"], "no\\nsuch");
    assert_one_line_error(&["expr", "--diff", "x\ny", "q1"], "x\\ny");
}

#[test]
fn learn_trials_and_gravity_are_bounded() {
    assert_one_line_error(
        &[
            "learn",
            "builtin:pendulum",
            "--trajectory",
            "quintic",
            "--trials",
            "18446744073709551615",
        ],
        "--trials: expected a whole number of trials in 1..=1000",
    );
    assert_one_line_error(
        &[
            "eval",
            "robots/pendulum.toml",
            "--gravity",
            "0,0,1e308",
            "--q",
            "0",
            "--qd",
            "0",
        ],
        "physical bound",
    );
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/pendulum.toml"),
    )
    .unwrap();
    let p = d.path().join("heavy.toml");
    let heavy = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("gravity") {
                "gravity = [0.0, 0.0, -1e308]".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(heavy.contains("1e308"), "the pendulum file sets gravity");
    std::fs::write(&p, heavy).unwrap();
    assert_one_line_error(
        &["eval", p.to_str().unwrap(), "--q", "0", "--qd", "0"],
        "gravity",
    );
}

/// A malformed key.json (shapes that disagree, a huge dof) is an error, not a panic.
#[test]
fn malformed_keys_are_errors() {
    let d = tempfile::tempdir().unwrap();
    let ex = d.path().join("ex");
    let o = dynbook(&[
        "exercise",
        "--seed",
        "4",
        "--kinds",
        "gravity",
        "--out",
        ex.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let key: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(ex.join("key.json")).unwrap()).unwrap();
    let answers = d.path().join("a.toml");
    std::fs::write(&answers, "").unwrap();
    let idx = key["slots"]
        .as_array()
        .unwrap()
        .iter()
        .position(|s| s["type"] == "matrix")
        .expect("a matrix slot");
    type Mutation = Box<dyn Fn(&mut serde_json::Value)>;
    let variants: Vec<(&str, Mutation)> = vec![
        (
            "do not form",
            Box::new(move |k| k["slots"][idx]["rows"] = 5.into()),
        ),
        (
            "do not form",
            Box::new(move |k| {
                k["slots"][idx]["entries"][0]
                    .as_array_mut()
                    .unwrap()
                    .clear()
            }),
        ),
        (
            "dof",
            Box::new(move |k| k["slots"][idx]["dof"] = u64::MAX.into()),
        ),
        (
            "matrix",
            Box::new(move |k| k["slots"][idx]["cols"] = 100000.into()),
        ),
    ];
    for (needle, mutate) in variants {
        let mut bad = key.clone();
        mutate(&mut bad);
        let p = d.path().join("key.json");
        std::fs::write(&p, bad.to_string()).unwrap();
        assert_one_line_error(
            &[
                "grade",
                "--key",
                p.to_str().unwrap(),
                "--answers",
                answers.to_str().unwrap(),
            ],
            needle,
        );
    }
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

#[test]
fn joint_counts_and_trajectories_are_bounded() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("long.toml");
    // Above the robot files' bound (issue 29): refused when the file is read.
    std::fs::write(&p, long_chain(1000)).unwrap();
    let path = p.to_str().unwrap();
    assert_one_line_error(&["check", path], "more than the 64 a robot may have");
    assert_one_line_error(&["derive", path], "more than the 64 a robot may have");
    // Within it, each command's own joint limit.
    std::fs::write(&p, long_chain(20)).unwrap();
    assert_one_line_error(&["check", path, "--max-joints", "10"], "--max-joints");
    assert_one_line_error(&["derive", path], "--max-joints");
    assert_one_line_error(
        &["derive", "robots/pendulum.toml", "--max-joints", "0"],
        "--max-joints",
    );
    assert_one_line_error(
        &[
            "simulate",
            "robots/pendulum.toml",
            "--t",
            "90000",
            "--dt",
            "1e-3",
        ],
        "--t: the trajectory would hold",
    );
}

/// A general spatial chain of `n` revolute joints with every inertial parameter symbolic
/// (CoM and full inertia tensor per link), the kind of file whose exact derivation grows
/// steeply with n.
fn symbolic_chain(n: usize) -> String {
    let mut s = format!("name = \"general {n}\"\n");
    for i in 1..=n {
        let alpha = ["0", "pi/2", "-pi/2"][i % 3];
        s.push_str(&format!(
            "\n[[joints]]\nkind = \"revolute\"\na = \"a{i}\"\nd = \"d{i}\"\nalpha = \"{alpha}\"\n"
        ));
    }
    for i in 1..=n {
        s.push_str(&format!(
            "\n[[links]]\nmass = \"m{i}\"\ncom = [\"r{i}x\", \"r{i}y\", \"r{i}z\"]\ninertia = {{ xx = \"I_c{i}xx\", yy = \"I_c{i}yy\", zz = \"I_c{i}zz\", xy = \"I_c{i}xy\", xz = \"I_c{i}xz\", yz = \"I_c{i}yz\" }}\n"
        ));
    }
    s
}

/// `derive` honours the term budget: past `--max-terms` it stops with one line naming the
/// stage that was too large and how to raise the limit, and writes no output file. The
/// same robot derives within the default budget.
#[test]
fn derive_stops_at_its_term_budget() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("general3.toml");
    std::fs::write(&p, symbolic_chain(3)).unwrap();
    let path = p.to_str().unwrap();
    let out = d.path().join("page.md");
    let out = out.to_str().unwrap();
    for (budget, stage) in [
        ("20", "the kinetic energy of link"),
        ("150", "is too large"),
    ] {
        assert_one_line_error(
            &["derive", path, "--max-terms", budget, "--out", out],
            stage,
        );
        assert_one_line_error(&["derive", path, "--max-terms", budget], "--max-terms");
        assert!(!std::path::Path::new(out).exists());
    }
    let o = dynbook(&["derive", path, "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Progress on a terminal: with the threshold at 0 s every stage is reported, in order,
/// on one status line that is erased at the end (the terminal is left empty); on a pipe
/// nothing is reported, and standard output is the same page either way.
#[test]
fn derive_reports_its_stages_on_a_terminal() {
    use crate::common::terminal::{run_on_terminal, screen};
    let quiet = dynbook(&["derive", "robots/rr_planar.toml"]);
    assert!(quiet.status.success());
    assert!(
        quiet.stderr.is_empty(),
        "a small robot reports nothing by default"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("DYNBOOK_PROGRESS_AFTER", "0")
        .args(["derive", "robots/rr_planar.toml"])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_eq!(o.stdout, quiet.stdout);
    assert!(
        o.stderr.is_empty(),
        "no progress when stderr is not a terminal"
    );
    let (code, raw) = run_on_terminal(
        &["derive", "robots/rr_planar.toml"],
        &[("DYNBOOK_PROGRESS_AFTER", "0")],
    );
    assert_eq!(code, Some(0), "{raw}");
    let stages: Vec<&str> = raw
        .split("\r\u{1b}[K")
        .filter(|l| !l.is_empty())
        .map(|l| {
            assert!(l.starts_with("dynbook derive: "), "{l:?}");
            l.split_once(" s: ").map_or("", |x| x.1)
        })
        .collect();
    assert_eq!(
        stages,
        [
            "kinetic energy of link 1 of 2",
            "kinetic energy of link 2 of 2",
            "inertia matrix M(q) and gravity g(q)",
            "Christoffel symbols and c(q, q̇)",
            "factorizations S, S' and Ṁ",
            "Euler–Lagrange equations",
            "exact checks, and numeric checks at 5 points",
            "page",
        ]
    );
    assert!(
        screen(&raw).is_empty(),
        "the status line is erased: {raw:?}"
    );
}
