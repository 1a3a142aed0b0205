//! Every page dynbook writes is clean text: no control character other than a newline,
//! and no residue of a LaTeX command whose backslash became an escape in a string
//! literal (`"\text"` in Rust is a TAB followed by `ext`, `"\frac"` a form feed, `"\b"`
//! a backspace). Covers `derive` of every shipped robot (md, tex), every homework item,
//! an exercise sheet with every kind (all six files), and the built workbook's HTML.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::workbook;

fn dynbook(dir: &Path, args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("dynbook runs");
    assert!(
        o.status.success(),
        "dynbook {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("UTF-8 output")
}

/// The problems of `text`, named by `what`.
fn problems(what: &str, text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if let Some(c) = line.chars().find(|c| c.is_control()) {
            found.push(format!("{what}:{}: control character {:?}", n + 1, c));
        }
        // Each LaTeX command that a non-raw literal would have broken, as the text left
        // behind and the letter that must precede it (`\text`, `\frac`/`\tfrac`,
        // `\begin`); a broken literal leaves a control character there instead.
        for (residue, letter) in [("ext{", 't'), ("rac{", 'f'), ("egin{", 'b')] {
            for (at, _) in line.match_indices(residue) {
                if !line[..at].ends_with(letter) {
                    found.push(format!("{what}:{}: `{residue}` without `{letter}`", n + 1));
                }
            }
        }
    }
    found
}

/// A fixed page with a broken `\text` (as a non-raw literal writes it) is caught.
#[test]
fn the_check_catches_a_tab_residue() {
    let broken = "x = \text{and 3 more}";
    assert!(!problems("sample", broken).is_empty());
    assert!(problems("sample", "x = \\text{and 3 more} + \\frac{1}{2}").is_empty());
}

fn robots() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn robot_pages_are_clean() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut found = Vec::new();
    for r in robots() {
        for format in ["md", "tex"] {
            let path = format!("robots/{r}");
            let text = dynbook(
                root,
                &["derive", &path, "--format", format, "--points", "1"],
            );
            found.extend(problems(&format!("{r}.{format}"), &text));
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn homework_and_exercise_pages_are_clean() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut found = Vec::new();
    for id in [
        "body-inertia",
        "euler-matrix",
        "koenig",
        "steiner",
        "trace-identity",
    ] {
        for format in ["md", "tex"] {
            let text = dynbook(root, &["homework", id, "--format", format]);
            found.extend(problems(&format!("{id}.{format}"), &text));
        }
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sheet");
    let out_s = out.to_string_lossy().into_owned();
    dynbook(
        root,
        &["exercise", "--seed", "3", "--count", "9", "--out", &out_s],
    );
    for f in std::fs::read_dir(&out).unwrap() {
        let p = f.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        found.extend(problems(&p.display().to_string(), &text));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|e| e == "html") {
            out.push(p);
        }
    }
}

#[test]
fn book_pages_are_clean() {
    let tmp = tempfile::tempdir().unwrap();
    let book = workbook::copy_workbook(tmp.path());
    dynbook(tmp.path(), &["book"]);
    let mut html = Vec::new();
    files(&book.join("build"), &mut html);
    assert!(html.len() > 10, "the book has pages");
    let mut found = Vec::new();
    for p in html {
        let text = std::fs::read_to_string(&p).unwrap();
        // HTML may indent with tabs (mdBook's own templates do); any other control
        // character is a defect.
        let text = text.replace('\t', " ");
        found.extend(problems(&p.display().to_string(), &text));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}
