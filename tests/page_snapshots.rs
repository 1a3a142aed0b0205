//! Pages that the page-layer refactor (issue 10) must not change: the PR robot's
//! derivation and every homework item, in every format. The snapshots in
//! `tests/snapshots/` were written by the binary *before* the page code moved into
//! `page`, so they record the old layout, not the code under test's own output.
//!
//! Homework pages and the JSON of `derive` are byte-identical. The robot page changed
//! on purpose in one way only: a check that covers a whole matrix is now shown beside
//! the matrix instead of on its first entry, and two checks the old page dropped
//! (numeric Ṁ, non-conservative terms) are shown. So its layout lines are compared byte
//! for byte, and its check lines as a set that must contain every old one.

use std::process::Command;

fn dynbook(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("dynbook runs");
    assert!(
        o.status.success(),
        "dynbook {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("output is UTF-8")
}

fn snapshot(name: &str) -> String {
    let path = format!("{}/tests/snapshots/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn assert_same(name: &str, got: &str) {
    let want = snapshot(name);
    if got != want {
        let line = got
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(got.lines().count().min(want.lines().count()));
        panic!(
            "{name} differs from its snapshot at line {}:\n got: {:?}\nwant: {:?}",
            line + 1,
            got.lines().nth(line),
            want.lines().nth(line)
        );
    }
}

/// Splits a page into its layout lines and its check lines (a check and the summary
/// that counts them).
fn split_checks(page: &str) -> (Vec<&str>, Vec<&str>, Vec<&str>) {
    let (mut layout, mut checks, mut summary) = (Vec::new(), Vec::new(), Vec::new());
    for line in page.lines() {
        if line.starts_with("> ✔")
            || line.starts_with("\\emph{Checked numerically:}")
            || line.starts_with("\\emph{Verified exactly:}")
        {
            checks.push(line);
        } else if line.starts_with("*Verification:*") || line.starts_with("\\emph{Verification:}") {
            summary.push(line);
        } else {
            layout.push(line);
        }
    }
    (layout, checks, summary)
}

#[test]
fn pr_robot_page_keeps_its_layout_and_every_check() {
    let got = dynbook(&["derive", "robots/pr.toml", "--format", "json"]);
    assert_same("derive-pr.json", &got);
    for format in ["md", "tex"] {
        let got = dynbook(&["derive", "robots/pr.toml", "--format", format]);
        let want = snapshot(&format!("derive-pr.{format}"));
        let (got_layout, got_checks, got_summary) = split_checks(&got);
        let (want_layout, want_checks, _) = split_checks(&want);
        // Markdown separates a check from the next step by a blank line: moved checks
        // move their blank lines too, so blank lines are not part of the layout compared.
        let strip = |v: Vec<&str>| -> Vec<String> {
            v.into_iter()
                .filter(|l| !l.is_empty())
                .map(str::to_owned)
                .collect()
        };
        assert_eq!(
            strip(got_layout),
            strip(want_layout),
            "{format}: layout changed"
        );
        for c in &want_checks {
            assert!(
                got_checks.contains(c),
                "{format}: check no longer shown: {c}"
            );
        }
        assert_eq!(got_checks.len(), want_checks.len() + 2, "{format}");
        assert!(got_checks.iter().any(
            |c| c.contains("the numeric $\\dot M$") || c.contains("the numeric \\(\\dot M\\)")
        ));
        // The summary counts exactly the checks shown.
        assert_eq!(got_summary.len(), 1);
        assert!(
            got_summary[0].contains(&format!(" {} checks passed", got_checks.len())),
            "{}",
            got_summary[0]
        );
    }
}

#[test]
fn homework_pages_are_unchanged() {
    for id in [
        "body-inertia",
        "euler-matrix",
        "koenig",
        "steiner",
        "trace-identity",
    ] {
        for format in ["md", "tex"] {
            let got = dynbook(&["homework", id, "--format", format]);
            assert_same(&format!("homework-{id}.{format}"), &got);
        }
    }
}

#[test]
fn a_changed_page_is_caught() {
    // The comparison itself must be able to fail: one changed character is reported.
    let mut page = snapshot("homework-koenig.md");
    page.push('x');
    let caught = std::panic::catch_unwind(|| assert_same("homework-koenig.md", &page));
    assert!(caught.is_err());
}
