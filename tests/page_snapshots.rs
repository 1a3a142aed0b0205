//! Pages that the page-layer refactor (issue 10) must not change: the PR robot's
//! derivation and every homework item, in every format, byte for byte. The snapshots in
//! `tests/snapshots/` were written by the binary *before* the page code moved into
//! `page`, so they record the old layout, not the code under test's own output.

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

#[test]
fn pr_robot_page_is_unchanged() {
    for format in ["md", "tex", "json"] {
        let got = dynbook(&["derive", "robots/pr.toml", "--format", format]);
        assert_same(&format!("derive-pr.{format}"), &got);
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
