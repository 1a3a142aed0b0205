//! The workbook builds offline: every directive expands, the math is MathML, and the
//! HTML references no remote resource.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::workbook;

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

/// What `tests/common/measure_layout.js` found on the pages of a built book.
#[derive(serde::Deserialize, Debug)]
struct Layout {
    pages: usize,
    formulas: usize,
    max_width: f64,
    column: f64,
    wide: Vec<serde_json::Value>,
    bad_scripts: Vec<serde_json::Value>,
    operator_powers: Vec<OperatorPower>,
    figures: Vec<FigureBox>,
}

/// A robot figure as Chromium lays it out (tests/common/measure_layout.js).
#[derive(serde::Deserialize, Debug)]
struct FigureBox {
    page: String,
    width: f64,
    height: f64,
    left: f64,
    right: f64,
    labels: usize,
    overlaps: Vec<Vec<String>>,
    outside: Vec<String>,
}

#[derive(serde::Deserialize, Debug)]
struct OperatorPower {
    page: String,
    base: String,
    width: f64,
}

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser"].into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// Builds the book in `book` (a copy of the workbook) and returns its build folder.
fn build(book: &Path) -> PathBuf {
    let o = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(["book", "--book-dir", book.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    book.join("build")
}

/// Opens every chapter page of the built book `build` in one headless Chromium (a
/// harness page loads them one after another in an iframe) and measures them; `None`
/// when Chromium is missing and DYNBOOK_SKIP_BROWSER=1.
fn measure(build: &Path) -> Option<Layout> {
    let Some(bin) = chromium() else {
        if std::env::var("DYNBOOK_SKIP_BROWSER").as_deref() == Ok("1") {
            eprintln!("DYNBOOK_SKIP_BROWSER=1: chromium not found, browser layout test skipped");
            return None;
        }
        panic!(
            "chromium not found: run scripts/install-test-deps (apt-get install chromium), \
             or set DYNBOOK_SKIP_BROWSER=1 for a local run without the browser tests"
        );
    };
    let mut files = Vec::new();
    html_files(build, &mut files);
    let mut pages: Vec<String> = files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "html"))
        .map(|f| f.strip_prefix(build).unwrap().display().to_string())
        // print.html repeats every chapter; 404 and toc are not chapters.
        .filter(|p| !matches!(p.as_str(), "print.html" | "404.html" | "toc.html"))
        .collect();
    pages.sort();
    let harness = build.join("dynbook-measure.html");
    std::fs::write(
        &harness,
        format!(
            "<!DOCTYPE html><html><body><script>const PAGES = {};\n{}</script></body></html>",
            serde_json::to_string(&pages).unwrap(),
            include_str!("../common/measure_layout.js")
        ),
    )
    .unwrap();
    let profile = tempfile::tempdir().unwrap();
    let o = Command::new(bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            // The harness reads the pages it loads from file:// URLs.
            "--allow-file-access-from-files",
            "--window-size=1400,1000",
            // Virtual time runs fast while the page is idle: this is a bound on the
            // page's own time, not a wait.
            "--virtual-time-budget=120000",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg("--dump-dom")
        .arg(format!(
            "file://{}",
            harness.canonicalize().unwrap().display()
        ))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&o.stdout);
    let start = dom.rfind("<pre id=\"MEASURE\">").unwrap_or_else(|| {
        panic!(
            "no measurements in the harness page (script not run?): {}",
            String::from_utf8_lossy(&o.stderr)
        )
    });
    let body = &dom[start + "<pre id=\"MEASURE\">".len()..];
    let body = &body[..body.find("</pre>").unwrap()];
    let json = body
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let layout: Layout = serde_json::from_str(&json).unwrap();
    assert_eq!(layout.pages, pages.len());
    Some(layout)
}

/// In a real browser, no display formula of the book is wider than the 750 px column
/// (long sums are broken into aligned rows, wide matrices shown entry by entry:
/// `page::layout`), and MathML scripts have their bases (cos² φ on the body-inertia
/// page is `cos` raised to 2, not a "cos2" on an empty base).
#[test]
fn every_display_formula_fits_its_column_in_chromium() {
    let tmp = tempfile::tempdir().unwrap();
    let book = copy_workbook(tmp.path());
    let build = build(&book);
    let Some(layout) = measure(&build) else {
        return;
    };
    assert!(layout.pages > 20 && layout.formulas > 300, "{layout:?}");
    assert_eq!(
        layout.column, 750.0,
        "the mdBook column at a 1280 px window"
    );
    assert!(
        layout.wide.is_empty(),
        "{} display formula(s) wider than the column (widest {} px): {:#?}",
        layout.wide.len(),
        layout.max_width,
        layout.wide
    );
    assert!(layout.bad_scripts.is_empty(), "{:#?}", layout.bad_scripts);
    let cos = layout
        .operator_powers
        .iter()
        .find(|p| p.page == "rigid-body/body-inertia.html" && p.base == "cos")
        .expect("cos^2 on the body-inertia page");
    // "cos" in a 16 px font is about 20 px wide; an empty base would be 0.
    assert!(cos.width > 10.0, "{cos:?}");
    assert!(layout.operator_powers.iter().all(|p| p.width > 5.0));
    // Every robot chapter shows its figure, inside the column, its labels (in the real
    // font) apart and on the figure.
    for chapter in [
        "pendulum",
        "pr",
        "rr_planar",
        "rrr_planar",
        "rp_planar",
        "anthropomorphic",
        "scara",
        "cylindrical",
    ] {
        let page = format!("models/{chapter}.html");
        assert!(
            layout.figures.iter().any(|f| f.page == page),
            "{page}: no figure"
        );
    }
    for f in &layout.figures {
        assert!(f.width > 100.0 && f.height > 100.0 && f.labels > 3, "{f:?}");
        assert!(
            f.left >= -0.5 && f.right >= -0.5,
            "outside the column: {f:?}"
        );
        assert!(f.overlaps.is_empty(), "labels over each other: {f:?}");
        assert!(f.outside.is_empty(), "labels off the figure: {f:?}");
    }
}

/// The browser check catches a formula wider than the column and a script on an empty
/// base: a chapter written by hand with a 40-term sum on one line (authors' `$$`
/// math is not laid out by dynbook) and the MathML pulldown-latex used to give for
/// `\cos^2\varphi`.
#[test]
fn the_browser_layout_check_can_fail() {
    let tmp = tempfile::tempdir().unwrap();
    let book = copy_workbook(tmp.path());
    let terms: Vec<String> = (1..=40).map(|i| format!("a_{{{i}}} b_{{{i}}}")).collect();
    std::fs::write(
        book.join("src/SUMMARY.md"),
        "# Summary\n\n- [Wide](introduction.md)\n",
    )
    .unwrap();
    std::fs::write(
        book.join("src/introduction.md"),
        format!(
            "# Wide\n\n$$\nx = {}\n$$\n\n<math><msup><mspace width=\"0.1667em\" /><mi>cos</mi><mn>2</mn></msup><mi>φ</mi></math>\n",
            terms.join(" + ")
        ),
    )
    .unwrap();
    let build = build(&book);
    let Some(layout) = measure(&build) else {
        return;
    };
    // The chapter is also the book's index.html.
    assert!(!layout.wide.is_empty(), "{layout:?}");
    assert!(layout.max_width > 750.0, "{layout:?}");
    assert!(!layout.bad_scripts.is_empty(), "{layout:?}");
}
