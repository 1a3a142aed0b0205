//! `dynbook eval` and `dynbook check`, including every bad-input case.

use std::process::{Command, Output};

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Bad input: exit code 2, one line on stderr, nothing on stdout.
fn assert_usage_error(args: &[&str], needle: &str) {
    let o = dynbook(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(o.stdout.is_empty(), "{args:?} wrote output");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
}

#[test]
fn eval_json_matches_pr_closed_form() {
    let o = dynbook(&[
        "eval",
        "robots/pr.toml",
        "--q",
        "0.1,0.5",
        "--qd",
        "0.3,-0.1",
        "--qdd",
        "1,2",
        "--set",
        "m2=2.5,d_c2=0.4",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (m1, m2, d, i2, q2, qd2) = (10.0, 2.5, 0.4, 0.2, 0.5f64, -0.1);
    let m: Vec<Vec<f64>> = serde_json::from_value(v["M"].clone()).unwrap();
    assert!((m[0][0] - (m1 + m2)).abs() < 1e-12);
    assert!((m[0][1] + m2 * d * q2.sin()).abs() < 1e-12);
    assert!((m[1][1] - (i2 + m2 * d * d)).abs() < 1e-12);
    let c: Vec<f64> = serde_json::from_value(v["c"].clone()).unwrap();
    assert!((c[0] + m2 * d * q2.cos() * qd2 * qd2).abs() < 1e-12);
    let u: Vec<f64> = serde_json::from_value(v["u"].clone()).unwrap();
    assert!((u[0] - (m[0][0] * 1.0 + m[0][1] * 2.0 + c[0])).abs() < 1e-12);
    for key in ["M", "c", "g", "S", "C", "Mdot", "u"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["C"].as_array().unwrap().len(), 2);
    // Deterministic: same input, same bytes.
    let again = dynbook(&[
        "eval",
        "robots/pr.toml",
        "--q",
        "0.1,0.5",
        "--qd",
        "0.3,-0.1",
        "--qdd",
        "1,2",
        "--set",
        "m2=2.5,d_c2=0.4",
        "--json",
    ]);
    assert_eq!(o.stdout, again.stdout);
}

#[test]
fn eval_text_and_negative_values() {
    let o = dynbook(&["eval", "robots/pendulum.toml", "--q", "-0.5", "--qd", "-1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("M(q) =") && text.contains("C_1(q) =") && text.contains("u = M qdd + c + g")
    );
}

#[test]
fn eval_urdf_with_tip_and_gravity() {
    let o = dynbook(&[
        "eval",
        "tests/fixtures/gripper_tree.urdf",
        "--tip",
        "hand",
        "--gravity",
        "0,0,-9.81",
        "--q",
        "0,0.3,0",
        "--qd",
        "0,0,0",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_usage_error(
        &[
            "eval",
            "tests/fixtures/gripper_tree.urdf",
            "--q",
            "0,0,0",
            "--qd",
            "0,0,0",
        ],
        "--tip",
    );
    assert_usage_error(
        &[
            "eval",
            "tests/fixtures/gripper_tree.urdf",
            "--tip",
            "hand",
            "--gravity",
            "0,0",
            "--q",
            "0,0,0",
            "--qd",
            "0,0,0",
        ],
        "--gravity",
    );
}

#[test]
fn eval_bad_inputs() {
    let base = ["eval", "robots/pr.toml"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().copied().chain(extra.iter().copied()).collect()
    };
    assert_usage_error(
        &with(&["--q", "0.1", "--qd", "0,0"]),
        "--q: the robot has 2 joints, got 1 value",
    );
    assert_usage_error(
        &with(&["--q", "0.1,0.2", "--qd", "0,0,0"]),
        "--qd: the robot has 2 joints",
    );
    assert_usage_error(
        &with(&["--q", "0.1,0.2", "--qd", "0,0", "--qdd", "1"]),
        "--qdd",
    );
    assert_usage_error(
        &with(&["--q", "0.1,NaN", "--qd", "0,0"]),
        "--q: `NaN` is not a finite number",
    );
    assert_usage_error(
        &with(&["--q", "0.1,inf", "--qd", "0,0"]),
        "not a finite number",
    );
    assert_usage_error(
        &with(&["--q", "0.1,abc", "--qd", "0,0"]),
        "--q: `abc` is not a number",
    );
    assert_usage_error(&with(&["--q", "", "--qd", "0,0"]), "--q: no values given");
    assert_usage_error(
        &with(&["--q", "0,0", "--qd", "0,0", "--set", "m9=2"]),
        "unknown symbol `m9`",
    );
    assert_usage_error(
        &with(&["--q", "0,0", "--qd", "0,0", "--set", "m2"]),
        "SYMBOL=VALUE",
    );
    assert_usage_error(
        &with(&["--q", "0,0", "--qd", "0,0", "--set", "m2=x"]),
        "value of m2: `x` is not a number",
    );
    assert_usage_error(
        &with(&["--q", "0,0", "--qd", "0,0", "--set", "m2=-1"]),
        "link 2: mass must be > 0 (got -1)",
    );
    assert_usage_error(
        &["eval", "robots/missing.toml", "--q", "0", "--qd", "0"],
        "robots/missing.toml: cannot read",
    );
    assert_usage_error(
        &["eval", "Cargo.lock", "--q", "0", "--qd", "0"],
        "unknown robot format",
    );
}

#[test]
fn eval_symbol_without_value() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sym.toml");
    std::fs::write(&path, "name = \"s\"\n[[joints]]\nkind = \"revolute\"\na = \"l\"\n[[links]]\nmass = 1\ninertia = { shape = \"sphere\", radius = 0.1 }\n").unwrap();
    let p = path.to_str().unwrap();
    assert_usage_error(
        &["eval", p, "--q", "0", "--qd", "0"],
        "joint 1: a: symbol `l` has no value",
    );
    let o = dynbook(&["eval", p, "--q", "0", "--qd", "0", "--set", "l=0.5"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(&path, "name = \"s\"\n[[joints]]\nkind = \"revolute\"\n[[links]]\nmass = -1\ninertia = { shape = \"point\" }\n").unwrap();
    assert_usage_error(&["check", p], "link 1: mass must be > 0 (got -1)");
    std::fs::write(&path, "name = \"s\"\n[[joints]\n").unwrap();
    assert_usage_error(&["check", p], "malformed TOML");
}

#[test]
fn check_passes_with_table() {
    let o = dynbook(&[
        "check",
        "robots/panda.toml",
        "--samples",
        "20",
        "--seed",
        "4",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout.clone()).unwrap();
    for name in dynbook::dynamics::properties::PROPERTY_NAMES {
        assert!(text.contains(name), "missing {name}");
    }
    assert!(text.contains("all 9 properties hold"));
    let again = dynbook(&[
        "check",
        "robots/panda.toml",
        "--samples",
        "20",
        "--seed",
        "4",
    ]);
    assert_eq!(o.stdout, again.stdout);
    assert_usage_error(&["check", "robots/pr.toml", "--samples", "0"], "--samples");
}

/// A robot whose M is singular fails `check` with exit 1 and names the configuration:
/// a point mass on the axis of a single revolute joint has m_11 = 0.
#[test]
fn check_fails_on_degenerate_robot() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("degenerate.toml");
    std::fs::write(&path, "name = \"d\"\n[[joints]]\nkind = \"revolute\"\n[[links]]\nmass = 1\ninertia = { shape = \"point\" }\n").unwrap();
    let o = dynbook(&["check", path.to_str().unwrap(), "--samples", "3"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("FAIL")
            && text.contains("FAILED: M positive definite")
            && text.contains("at q = ["),
        "{text}"
    );
}

#[test]
fn help_teaches_with_examples() {
    for cmd in ["eval", "check"] {
        let o = dynbook(&[cmd, "--help"]);
        assert_eq!(o.status.code(), Some(0));
        let text = String::from_utf8(o.stdout).unwrap();
        assert!(
            text.contains("Examples:") && text.contains("robots/"),
            "{cmd}: {text}"
        );
    }
}
