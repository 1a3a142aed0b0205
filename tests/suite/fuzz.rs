//! A structured fuzz suite (issue 13): proptest strategies that build inputs from the
//! grammars dynbook reads (expressions, robot TOML, URDF, answer files, the mdBook
//! preprocessor's JSON), mostly malformed, and assert what must hold for *any* input:
//! no panic, exit status 0, 1 or 2 only, errors on one line, and no hang or runaway
//! memory (a watchdog and an address-space limit on each run; not a speed test).
//!
//! Kept small (a few dozen cases per grammar, in-process where possible) so that the
//! whole suite takes seconds; `DYNBOOK_PROPTEST_CASES` raises it for a long session.

use crate::common::proptest_config;

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;

/// Runs dynbook with `args` and `stdin`, under a 2 GiB address-space limit, killing it
/// after `WATCHDOG` (a hang, not slowness: every input here takes milliseconds).
/// Returns (status code, stdout, stderr).
fn run(args: &[String], stdin: &[u8]) -> (Option<i32>, String, String) {
    const WATCHDOG: Duration = Duration::from_secs(60);
    let mut child = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2097152 2>/dev/null; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run dynbook");
    let mut input = child.stdin.take().unwrap();
    let data = stdin.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = input.write_all(&data);
    });
    let started = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if started.elapsed() > WATCHDOG {
            let _ = child.kill();
            panic!("dynbook {args:?} did not finish within {WATCHDOG:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = writer.join();
    let o = child.wait_with_output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// What must hold for any input.
fn well_behaved(args: &[String], code: Option<i32>, stderr: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        matches!(code, Some(0..=2)),
        "{args:?}: exit {code:?}, stderr {stderr}"
    );
    prop_assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    if code == Some(2) {
        prop_assert_eq!(stderr.lines().count(), 1, "{:?}: {}", args, stderr);
    }
    Ok(())
}

// ---------------------------------------------------------------- expressions

fn atom() -> impl Strategy<Value = String> {
    prop_oneof![
        (0u64..100_000).prop_map(|n| n.to_string()),
        "[0-9]{1,3}\\.[0-9]{1,3}(e-?[0-9]{1,4})?",
        (1u32..5).prop_map(|i| format!("q{i}")),
        (1u32..5).prop_map(|i| format!("qd{i}")),
        "[a-z][a-z0-9_]{0,3}",
        Just("pi".to_string()),
        Just("q0".to_string()),
        Just("q99999999999".to_string()),
    ]
}

/// Expressions from the grammar, with exponents and multiples up to and past the
/// limits, towers of powers, and stray tokens.
fn expression() -> impl Strategy<Value = String> {
    atom().prop_recursive(5, 64, 4, |inner| {
        prop_oneof![
            (inner.clone(), "[-+*/]", inner.clone()).prop_map(|(a, op, b)| format!("{a} {op} {b}")),
            (inner.clone(), 0u64..200).prop_map(|(a, k)| format!("({a})^{k}")),
            (inner.clone(), 0u64..70).prop_map(|(a, k)| format!("(({a})^{k})^64")),
            (
                prop_oneof![Just("sin"), Just("cos")],
                -80i64..80,
                1u32..4,
                inner.clone()
            )
                .prop_map(|(f, k, i, a)| format!("{f}({k}*q{i} + {a})")),
            inner.clone().prop_map(|a| format!("-({a})")),
            (inner.clone(), "[()^*+\\n\\t$\\\\]{0,2}").prop_map(|(a, junk)| format!("{a}{junk}")),
        ]
    })
}

proptest! {
    #![proptest_config(proptest_config::config("fuzz", 128))]

    /// In process: the parser never panics, and its errors are one line.
    #[test]
    fn the_parser_never_panics(src in expression()) {
        match std::panic::catch_unwind(|| dynbook::symbolic::parse(&src)) {
            Ok(Ok(e)) => prop_assert_eq!(e.check_normal_form(), Ok(())),
            Ok(Err(e)) => prop_assert_eq!(e.to_string().lines().count(), 1, "{}", e),
            Err(_) => prop_assert!(false, "parse panicked on {:?}", src),
        }
    }
}

proptest! {
    #![proptest_config(proptest_config::config("fuzz", 24))]

    #[test]
    fn expr_and_equal_exit_cleanly(a in expression(), b in expression(), latex in any::<bool>()) {
        let mut args = vec!["expr".to_string(), "--equal".into(), a, b];
        if latex {
            args.push("--latex".into());
        }
        let (code, _, err) = run(&args, b"");
        well_behaved(&args, code, &err)?;
    }
}

// ---------------------------------------------------------------- robot TOML and URDF

/// Replaces one line of `text` (chosen by `at`) with `with`, or deletes it.
fn mutate_lines(text: &str, edits: &[(usize, Option<String>)]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    for (at, with) in edits {
        if lines.is_empty() {
            break;
        }
        let k = at % lines.len();
        match with {
            Some(w) => lines[k] = w.clone(),
            None => {
                lines.remove(k);
            }
        }
    }
    lines.join("\n")
}

fn toml_line() -> impl Strategy<Value = Option<String>> {
    prop_oneof![
        Just(None),
        "[a-z_]{1,8} = (-?[0-9]{1,4}(\\.[0-9]{1,3})?|\"[a-z0-9_^*+ ]{0,8}\"|1e308|nan|inf|\\[\\])"
            .prop_map(Some),
        Just(Some("[[joints]]".to_string())),
        Just(Some("kind = \"prismatic\"".to_string())),
        Just(Some("mass = -1".to_string())),
        Just(Some("gravity = [0, 0, 1e308]".to_string())),
        Just(Some("inertia = { xx = 0, yy = 0, zz = 0 }".to_string())),
        "[\\[\\]{}=\"]{1,4}".prop_map(Some),
    ]
}

fn urdf_line() -> impl Strategy<Value = Option<String>> {
    prop_oneof![
        Just(None),
        Just(Some("<texture/>".to_string())),
        Just(Some("<mass value=\"0\"/>".to_string())),
        Just(Some("<mass value=\"nan\"/>".to_string())),
        Just(Some("<axis xyz=\"0 0 0\"/>".to_string())),
        Just(Some(
            "<joint name=\"x\" type=\"fixed\"><parent link=\"x\"/><child link=\"x\"/></joint>"
                .to_string()
        )),
        Just(Some(
            "<!DOCTYPE robot [<!ENTITY e SYSTEM \"file:///etc/passwd\">]>".to_string()
        )),
        "<[a-z]{1,6}( [a-z]{1,4}=\"[-0-9. ]{0,6}\")?/?>".prop_map(Some),
        "[<>/\"&]{1,3}".prop_map(Some),
    ]
}

fn edits(
    line: impl Strategy<Value = Option<String>>,
) -> impl Strategy<Value = Vec<(usize, Option<String>)>> {
    prop::collection::vec((0usize..1000, line), 1..4)
}

proptest! {
    #![proptest_config(proptest_config::config("fuzz", 24))]

    #[test]
    fn robot_files_exit_cleanly(
        base in prop_oneof![Just("robots/rr_planar.toml"), Just("robots/anthropomorphic.toml"), Just("tests/fixtures/arm_chain.urdf")],
        toml_edits in edits(toml_line()),
        urdf_edits in edits(urdf_line()),
        command in prop_oneof![Just("eval"), Just("check"), Just("derive")],
    ) {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join(base)).unwrap();
        let is_urdf = base.ends_with(".urdf");
        let text = if is_urdf { mutate_lines(&text, &urdf_edits) } else { mutate_lines(&text, &toml_edits) };
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join(if is_urdf { "r.urdf" } else { "r.toml" });
        std::fs::write(&path, &text).unwrap();
        let p = path.to_str().unwrap().to_string();
        let args: Vec<String> = match command {
            "eval" => vec!["eval".into(), p, "--q".into(), "0.1".into(), "--qd".into(), "0".into()],
            "check" => vec!["check".into(), p, "--samples".into(), "2".into()],
            _ => vec!["derive".into(), p, "--points".into(), "1".into()],
        };
        let (code, _, err) = run(&args, b"");
        well_behaved(&args, code, &err)?;
    }
}

// ---------------------------------------------------------------- answers and key files

fn answer_value() -> impl Strategy<Value = String> {
    prop_oneof![
        expression().prop_map(|e| serde_json::Value::String(e).to_string()),
        (-1e3..1e3f64).prop_map(|x| x.to_string()),
        Just("[[\"1\", \"2\"], [\"3\"]]".to_string()),
        Just("[]".to_string()),
        Just("{\"a\": 1}".to_string()),
        Just("true".to_string()),
        Just("null".to_string()),
    ]
}

proptest! {
    #![proptest_config(proptest_config::config("fuzz", 24))]

    #[test]
    fn answer_and_key_files_exit_cleanly(
        values in prop::collection::vec(answer_value(), 0..6),
        json in any::<bool>(),
        key_edit in prop_oneof![Just(None), Just(Some("\"dof\": 18446744073709551615")), Just(Some("\"rows\": 0")), Just(Some("\"tolerance\": -1"))],
    ) {
        let d = tempfile::tempdir().unwrap();
        let ex = d.path().join("ex");
        let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
            .args(["exercise", "--seed", "9", "--kinds", "gravity,structure", "--out", ex.to_str().unwrap()])
            .output()
            .unwrap();
        prop_assert!(o.status.success());
        let key_path = ex.join("key.json");
        let key_text = std::fs::read_to_string(&key_path).unwrap();
        let ids: Vec<String> = serde_json::from_str::<serde_json::Value>(&key_text).unwrap()["slots"]
            .as_array().unwrap().iter().map(|s| s["id"].as_str().unwrap().to_string()).collect();
        if let Some(edit) = key_edit {
            let field = edit.split(':').next().unwrap();
            let mut patched = String::new();
            for line in key_text.lines() {
                if line.trim_start().starts_with(field) {
                    patched.push_str(edit);
                    patched.push_str(if line.trim_end().ends_with(',') { ",\n" } else { "\n" });
                } else {
                    patched.push_str(line);
                    patched.push('\n');
                }
            }
            std::fs::write(&key_path, patched).unwrap();
        }
        let answers = if json {
            let fields: Vec<String> = values.iter().zip(&ids).map(|(v, id)| format!("\"{id}\": {v}")).collect();
            format!("{{{}}}", fields.join(", "))
        } else {
            values.iter().zip(&ids).map(|(v, id)| format!("{id} = {v}\n")).collect()
        };
        let a = d.path().join(if json { "a.json" } else { "a.toml" });
        std::fs::write(&a, answers).unwrap();
        let args = vec!["grade".to_string(), "--key".into(), key_path.to_str().unwrap().into(), "--answers".into(), a.to_str().unwrap().into()];
        let (code, _, err) = run(&args, b"");
        well_behaved(&args, code, &err)?;
    }

    /// The mdBook preprocessor reads JSON on standard input: anything else is exit 2.
    #[test]
    fn preprocessor_input_exits_cleanly(
        text in prop_oneof![
            Just("[{}, {}]".to_string()),
            Just("[{\"root\": \"/\", \"config\": {}, \"renderer\": \"html\", \"mdbook_version\": \"0.5.4\"}, {\"items\": []}]".to_string()),
            "[\\[\\]{}\",:a-z0-9]{0,40}",
            Just(String::new()),
        ],
    ) {
        let args = vec!["mdbook-preprocessor".to_string()];
        let (code, _, err) = run(&args, text.as_bytes());
        well_behaved(&args, code, &err)?;
    }
}
