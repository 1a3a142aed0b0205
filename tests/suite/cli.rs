//! Command-line behaviour of `dynbook homework`, `dynbook book` and the mdBook
//! preprocessor protocol: outputs, exit codes and error lines.

use std::path::Path;
use std::process::{Command, Output};

const IDS: &[&str] = &[
    "body-inertia",
    "euler-matrix",
    "koenig",
    "steiner",
    "trace-identity",
];

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("dynbook runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn list_shows_every_id_with_its_title() {
    let o = dynbook(&["homework", "--list"]);
    assert!(o.status.success());
    let text = stdout(&o);
    for id in IDS {
        assert!(
            text.lines()
                .any(|l| l.starts_with(id) && l.len() > id.len() + 3),
            "{id} missing in:\n{text}"
        );
    }
    assert!(text.contains("Steiner"));
}

#[test]
fn every_item_renders_in_both_formats() {
    for id in IDS {
        let md = dynbook(&["homework", id]);
        assert!(md.status.success(), "{id}: {}", stderr(&md));
        let text = stdout(&md);
        assert!(text.starts_with("# "), "{id}: no title");
        assert!(text.contains("$$"), "{id}: no display math");
        assert!(text.contains("**Step 1.**"), "{id}: no numbered steps");
        assert!(
            text.contains("Checked numerically"),
            "{id}: no check recorded"
        );
        assert!(
            text.contains("*Verification:*"),
            "{id}: no verification note"
        );

        let tex = dynbook(&["homework", id, "--format", "tex"]);
        assert!(tex.status.success(), "{id}: {}", stderr(&tex));
        let text = stdout(&tex);
        assert!(text.starts_with("\\documentclass"), "{id}");
        assert!(text.trim_end().ends_with("\\end{document}"), "{id}");
        assert!(
            !text.contains("$$"),
            "{id}: Markdown math leaked into LaTeX"
        );
    }
}

#[test]
fn output_is_deterministic() {
    let a = stdout(&dynbook(&["homework", "koenig", "--format", "tex"]));
    let b = stdout(&dynbook(&["homework", "koenig", "--format", "tex"]));
    assert_eq!(a, b);
}

#[test]
fn unknown_id_is_one_line_listing_valid_ids() {
    let o = dynbook(&["homework", "stiener"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("unknown homework id 'stiener'"), "{err}");
    for id in IDS {
        assert!(err.contains(id), "{err}");
    }
    assert!(stdout(&o).is_empty());
}

#[test]
fn missing_id_is_a_usage_error() {
    let o = dynbook(&["homework"]);
    assert_eq!(o.status.code(), Some(2));
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

const GOOD_STEINER: &str = r#"
id = "steiner"
title = "My Steiner"
generator = "steiner"
statement = "Shift it."
[instance]
mass = 1.0
h = 0.4
a = 0.1
b = 0.05
shift = [0.1, 0.0, 0.0]
"#;

#[test]
fn homework_dir_reads_instructors_variants() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "steiner.toml", GOOD_STEINER);
    let o = dynbook(&[
        "homework",
        "--homework-dir",
        dir.path().to_str().unwrap(),
        "steiner",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("# My Steiner"));
    assert!(stdout(&o).contains("m = 1"));
}

/// Each malformed file gives exit 2 and one line naming the file and the rule.
#[test]
fn malformed_homework_files_are_clear_errors() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "steiner",
            "id = \"steiner\"\ntitle = ",
            "not a valid homework file",
        ),
        (
            "steiner",
            &GOOD_STEINER.replace("generator = \"steiner\"", "generator = \"nope\""),
            "unknown generator 'nope'",
        ),
        ("other", GOOD_STEINER, "must equal the file name"),
        (
            "steiner",
            &GOOD_STEINER.replace("mass = 1.0", "mass = -1.0"),
            "[instance]",
        ),
        (
            "steiner",
            &GOOD_STEINER.replace("b = 0.05", "b = 0.2"),
            "[instance]",
        ),
        (
            "steiner",
            &GOOD_STEINER.replace("shift = [0.1, 0.0, 0.0]", "shift = [0.1, 0.0]"),
            "[instance]",
        ),
        (
            "steiner",
            &GOOD_STEINER.replace("mass = 1.0", "mass = 1.0\ncolour = 3"),
            "unknown field",
        ),
        (
            "steiner",
            &GOOD_STEINER.replace("mass = 1.0", "mass = nan"),
            "[instance]",
        ),
    ];
    for (stem, text, rule) in cases {
        let dir = tempfile::tempdir().unwrap();
        let name = format!("{stem}.toml");
        write(dir.path(), &name, text);
        let out = dir.path().join("out.md");
        let o = dynbook(&[
            "homework",
            "--homework-dir",
            dir.path().to_str().unwrap(),
            stem,
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name} ({rule}): {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(&name), "error should name the file: {err}");
        assert!(err.contains(rule), "expected '{rule}' in: {err}");
        assert!(!out.exists(), "no partial output on error");
    }
}

#[test]
fn out_writes_the_file_and_nothing_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("k.tex");
    let o = dynbook(&[
        "homework",
        "koenig",
        "--format",
        "tex",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(stdout(&o).is_empty());
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("\\begin{document}"));
}

#[test]
fn out_into_a_missing_folder_is_an_error() {
    let o = dynbook(&["homework", "koenig", "--out", "/nonexistent-dir/x.md"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent-dir/x.md"));
}

#[test]
fn preprocessor_supports_every_renderer() {
    let o = dynbook(&["mdbook-preprocessor", "supports", "html"]);
    assert!(o.status.success());
}

#[test]
fn preprocessor_rejects_garbage_input() {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .arg("mdbook-preprocessor")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"not json").unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("standard input"));
}

#[test]
fn book_dir_without_book_toml_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = dynbook(&["book", "--book-dir", dir.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no book.toml"));
}
