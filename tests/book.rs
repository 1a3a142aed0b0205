//! The workbook builds offline: every directive expands, the math is MathML, and the
//! HTML references no remote resource.

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "common/workbook.rs"]
mod workbook;

use workbook::copy_workbook;

fn html_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            html_files(&p, out);
        } else if p
            .extension()
            .is_some_and(|e| e == "html" || e == "css" || e == "js")
        {
            out.push(p);
        }
    }
}

/// A reference to a remote resource: an attribute or CSS `url()` with a scheme.
/// (XML namespace names such as `@namespace m url('http://www.w3.org/...')` are
/// identifiers, never fetched, and are not counted.)
fn remote_references(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("@namespace") {
            continue;
        }
        for pat in [
            "src=\"http",
            "src='http",
            "href=\"http",
            "href='http",
            "url(http",
            "url('http",
            "url(\"http",
            "@import \"http",
            "//cdn",
        ] {
            if line.contains(pat) {
                found.push(line.trim().chars().take(120).collect());
            }
        }
    }
    found
}

#[test]
fn book_builds_with_mathml_and_no_remote_urls() {
    let tmp = tempfile::tempdir().unwrap();
    let book = copy_workbook(tmp.path());
    let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(tmp.path())
        .args(["book"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("index.html"), "{said}");

    let build = book.join("build");
    let steiner = std::fs::read_to_string(build.join("rigid-body/steiner.html")).unwrap();
    assert!(steiner.contains("<math"), "no MathML");
    assert!(steiner.contains("display=\"block\""), "no display math");
    assert!(!steiner.contains("{{#dynbook"), "directive left unexpanded");
    assert!(!steiner.contains("$$"), "raw math left");
    assert!(steiner.contains("Checked numerically"));
    assert!(build.join("mathml/styles.css").is_file());
    assert!(build.join("mathml/font/latinmodern-math.woff2").is_file());

    let mut files = Vec::new();
    html_files(&build, &mut files);
    assert!(files.len() > 5);
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        let remote = remote_references(&text);
        assert!(
            remote.is_empty(),
            "{}: remote references {remote:?}",
            f.display()
        );
    }
}

#[test]
fn the_remote_reference_check_can_fail() {
    assert!(!remote_references("<script src=\"https://cdn.example/x.js\">").is_empty());
    assert!(!remote_references("a { src: url('https://fonts.example/f.woff2') }").is_empty());
    assert!(
        remote_references("@namespace m url('http://www.w3.org/1998/Math/MathML');").is_empty()
    );
    assert!(remote_references("<a href=\"#x\">").is_empty());
}

#[test]
fn a_broken_formula_or_directive_stops_the_build() {
    for (text, expect) in [
        ("# Bad\n\n$\\frac{1}{$\n", "unmatched `$`"),
        ("# Bad\n\nSee $\\notacommand x$.\n", "does not render"),
        (
            "# Bad\n\n{{#dynbook homework nope}}\n",
            "unknown homework id 'nope'",
        ),
        (
            "# Bad\n\n{{#dynbook frobnicate x}}\n",
            "unknown directive kind 'frobnicate'",
        ),
        (
            "# Bad\n\n{{#dynbook homework steiner\n",
            "unterminated directive",
        ),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let book = copy_workbook(tmp.path());
        std::fs::write(book.join("src/introduction.md"), text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
            .args(["book", "--book-dir", book.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("introduction.md"), "{err}");
        assert!(err.contains(expect), "expected '{expect}' in {err}");
    }
}
