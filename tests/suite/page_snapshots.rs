//! Pages that the page-layer refactor (issue 10) must not change: the PR robot's
//! derivation and every homework item, in every format. The snapshots in
//! `tests/snapshots/` were written by the binary *before* the page code moved into
//! `page`, so they record the old layout, not the code under test's own output.
//!
//! Homework pages are byte-identical. The robot page has since changed on purpose: a
//! check that covers a whole matrix is shown beside the matrix instead of on its first
//! entry, two checks the old page dropped are shown, and the Euler–Lagrange, C_k
//! construction, vector-format and energy steps were added (issue 12). So the old robot
//! page must survive inside the new one: every layout line of the snapshot appears in
//! the new page in the same order (step numbers aside), every old check is still shown,
//! and the JSON keeps every old value and check.

use crate::common::decimalize;
use decimalize::{decimalize, new_velocity_labels};
use std::process::Command;

use crate::common::relayout;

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
    decimalize(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}")))
}

fn assert_same(name: &str, got: &str) {
    // Issue 11: display formulas are laid out to fit the column.
    let want = relayout::relayout(&snapshot(name));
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

/// `**Step 12.**` and `\item` carry a position that moves when steps are added.
fn without_step_number(line: &str) -> String {
    match line.strip_prefix("**Step ") {
        Some(rest) => match rest.split_once(".**") {
            Some((_, tail)) => format!("**Step.**{tail}"),
            None => line.to_owned(),
        },
        None => line.to_owned(),
    }
}

/// Old lines reworded on purpose, each with the reason.
const REWORDED: &[&str] = &[
    // Issue 11: c_k(q, q̇) in the scalar form of S' makes the TeX paragraph wrap elsewhere.
    "Another factorization, read off the scalar form \\(c_k",
    "indices are symmetrized: it gives the same",
    // Issue 12: "positive definite for every q" is now worded as what was verified.
    "The robot inertia matrix: symmetric and positive definite for every $q$.",
    "The robot inertia matrix: symmetric and positive definite for every \\(q\\).",
    // Issue 12: Q3 is decided from M⁻¹, not from m_12.
    "Q3. At rest",
    "\\ddot q_2 = -m_{21}u_1",
    "m_{12} = -m_2 d_{c2} s_2",
    "where the coupling disappears",
    // Issue 12: Q5 asks about entries of like units, not λ_max of a mixed-unit M.
    "Q5.",
    "\\lambda_{\\max}(M)",
    "maximal and minimal at the configurations shown",
];

/// Whether `old` appears in `new` in order, other lines allowed in between.
fn is_subsequence(old: &[String], new: &[String]) -> Result<(), String> {
    let mut it = new.iter();
    for line in old {
        if !it.any(|l| l == line) {
            return Err(line.clone());
        }
    }
    Ok(())
}

/// The PR robot file as it was when the snapshots were taken: without the later
/// `base_rotation` (which only turns the printed vectors into the notes' frame and is
/// tested term by term in tests/suite/lagrange.rs).
fn pr_as_snapshotted() -> (tempfile::TempDir, String) {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/pr.toml"),
    )
    .unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("base_rotation"))
        .map(|l| format!("{l}\n"))
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pr.toml");
    std::fs::write(&path, text).unwrap();
    let path = path.display().to_string();
    (dir, path)
}

/// Removes the `display` field of every entry after checking it equals `text`.
fn strip_display(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            if let (Some(d), Some(t)) = (m.get("display"), m.get("text")) {
                let (d, t) = (d.as_str().unwrap(), t.as_str().unwrap());
                let parse = |s: &str| dynbook::symbolic::parse(s).unwrap();
                assert_eq!(parse(d), parse(t), "display {d} is not text {t}");
                m.remove("display");
            }
            m.values_mut().for_each(strip_display);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_display),
        _ => {}
    }
}

#[test]
fn pr_robot_page_keeps_its_layout_and_every_check() {
    let (_dir, pr) = pr_as_snapshotted();
    let pr = pr.as_str();
    let got: serde_json::Value =
        serde_json::from_str(&dynbook(&["derive", pr, "--format", "json"])).unwrap();
    let want: serde_json::Value = serde_json::from_str(&snapshot("derive-pr.json")).unwrap();
    // Issue 11 added a third field per entry, `display` (the display form in the plain
    // syntax); the snapshot predates it. It must equal `text`; the rest is compared as is.
    let mut got = got;
    strip_display(&mut got);
    for key in ["robot", "dof", "M", "c", "g", "C", "S", "T"] {
        assert_eq!(got[key], want[key], "JSON {key} changed");
    }
    let got_checks = got["checks"]["checks"].as_array().unwrap();
    for c in want["checks"]["checks"].as_array().unwrap() {
        assert!(got_checks.contains(c), "JSON check dropped: {c}");
    }
    for format in ["md", "tex"] {
        let got = dynbook(&["derive", pr, "--format", format]);
        // Issue 11: display formulas are laid out to fit the column.
        let want = relayout::relayout(&new_velocity_labels(&snapshot(&format!(
            "derive-pr.{format}"
        ))));
        let (got_layout, got_checks, got_summary) = split_checks(&got);
        let (want_layout, want_checks, _) = split_checks(&want);
        let norm = |v: Vec<&str>| -> Vec<String> {
            v.into_iter()
                // Display delimiter lines carry no content of their own (a reworded
                // display would let its delimiters match the next display's).
                .filter(|l| !l.is_empty() && !REWORDED.iter().any(|r| l.contains(r)))
                .filter(|l| !matches!(*l, "\\begin{align*}" | "\\end{align*}" | "\\[" | "\\]"))
                .map(without_step_number)
                .collect()
        };
        if let Err(line) = is_subsequence(&norm(want_layout), &norm(got_layout)) {
            panic!("{format}: a line of the old page is missing or out of order: {line}");
        }
        for c in &want_checks {
            assert!(
                got_checks.contains(c),
                "{format}: check no longer shown: {c}"
            );
        }
        assert!(got_checks.len() > want_checks.len(), "{format}");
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
    // A line of the old page that moved before an earlier one is caught too.
    let old: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
    let swapped: Vec<String> = ["a", "c", "x", "b"].map(String::from).to_vec();
    assert!(is_subsequence(&old, &swapped).is_err());
    let added: Vec<String> = ["a", "x", "b", "y", "c"].map(String::from).to_vec();
    assert!(is_subsequence(&old, &added).is_ok());
}
