//! `dynbook init`: an instructor's own course folder, from `init` to a page answered in
//! the browser, and the warning of `dynbook book` when a book folder lacks an asset.

use std::path::Path;
use std::process::{Command, Output};

use dynbook::exercise::{Kind, generate};

use crate::practice::{Case, key_rows, run_in_browser};

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A usage error: exit 2 and one line on standard error containing `part`.
fn assert_refused(o: &Output, part: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(e.contains(part), "{e}");
}

/// Every file of a folder, relative, sorted.
fn tree(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

fn build(course: &Path) -> Output {
    let dir = course.to_str().unwrap();
    let hw = course.join("homework");
    dynbook(&[
        "book",
        "--book-dir",
        dir,
        "--homework-dir",
        hw.to_str().unwrap(),
    ])
}

#[test]
fn init_add_a_robot_build_and_answer_a_practice_box() {
    let tmp = tempfile::tempdir().unwrap();
    let course = tmp.path().join("course");
    let o = dynbook(&["init", course.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let files = tree(&course);
    let expected: Vec<String> = {
        let mut v: Vec<String> = dynbook::book::init::files()
            .map(|(p, _)| p.to_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(files, expected);
    for needed in [
        "book.toml",
        "src/SUMMARY.md",
        "theme/head.hbs",
        "src/mathml/styles.css",
        "src/practice/practice.js",
        "homework/steiner.toml",
    ] {
        assert!(
            files.iter().any(|f| f == needed),
            "{needed} missing: {files:?}"
        );
    }
    assert_eq!(
        files.iter().filter(|f| f.starts_with("robots/")).count(),
        1,
        "{files:?}"
    );
    // The assets are the workbook's own, byte for byte.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("book");
    for rel in [
        "src/practice/practice.js",
        "src/mathml/styles.css",
        "theme/head.hbs",
    ] {
        assert_eq!(
            std::fs::read(course.join(rel)).unwrap(),
            std::fs::read(root.join(rel)).unwrap(),
            "{rel}"
        );
    }
    // Every kind of directive has a chapter.
    let chapters: String = files
        .iter()
        .filter(|f| f.ends_with(".md") && f.starts_with("src/"))
        .map(|f| std::fs::read_to_string(course.join(f)).unwrap())
        .collect();
    for kind in [
        "homework",
        "derive",
        "regressor",
        "identify",
        "simulate",
        "inverse",
        "learn",
        "exercise",
        "practice",
    ] {
        assert!(
            chapters.contains(&format!("{{{{#dynbook {kind} ")),
            "no chapter uses `{kind}`"
        );
    }

    // Add a robot: its file, a chapter, a line in SUMMARY.md.
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/pr.toml"),
        course.join("robots/pr.toml"),
    )
    .unwrap();
    std::fs::write(
        course.join("src/pr.md"),
        "# The PR robot\n\n{{#dynbook derive robots/pr.toml}}\n",
    )
    .unwrap();
    let summary = std::fs::read_to_string(course.join("src/SUMMARY.md")).unwrap();
    std::fs::write(
        course.join("src/SUMMARY.md"),
        format!("{summary}\n# My robots\n\n- [The PR robot](pr.md)\n"),
    )
    .unwrap();

    let o = build(&course);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "no warning expected: {}", stderr(&o));
    let out = course.join("build");
    let pr = std::fs::read_to_string(out.join("pr.html")).unwrap();
    assert!(pr.contains("<math"), "the robot's page has MathML");
    assert!(
        pr.contains("mathml/styles.css"),
        "the page links the math styles"
    );
    for asset in [
        "mathml/styles.css",
        "mathml/font/latinmodern-math.woff2",
        "practice/practice.js",
    ] {
        assert!(out.join(asset).is_file(), "{asset} not in the build");
    }
    let practice = std::fs::read_to_string(out.join("exercises/practice.html")).unwrap();
    assert!(practice.contains("practice/practice.js"));

    // In the browser: the key's own entry is right, twice it is wrong.
    let sheet = generate(1, 2, &[Kind::InertiaMatrix, Kind::Gravity]).unwrap();
    let key = sheet.key();
    let slot = &key.slots[0];
    let rows = key_rows(&slot.expected);
    let mut doubled = rows.clone();
    let entry = doubled[0][0].clone();
    doubled[0][0] = format!("2*({entry})");
    let cases = vec![
        Case {
            slot: slot.id.clone(),
            values: rows,
        },
        Case {
            slot: slot.id.clone(),
            values: doubled,
        },
    ];
    if let Some(verdicts) = run_in_browser(&course, &cases) {
        let v: Vec<&str> = verdicts.iter().map(|o| o.verdict.as_str()).collect();
        assert_eq!(v, ["correct", "wrong"], "{verdicts:?}");
    }
}

#[test]
fn a_book_folder_without_its_assets_builds_with_a_one_line_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let course = tmp.path().join("course");
    std::fs::create_dir_all(course.join("src")).unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("templates/course/book.toml"),
        course.join("book.toml"),
    )
    .unwrap();
    std::fs::write(
        course.join("src/SUMMARY.md"),
        "# Summary\n\n- [Practice](practice.md)\n- [Math](math.md)\n",
    )
    .unwrap();
    std::fs::write(
        course.join("src/practice.md"),
        "# Practice\n\n{{#dynbook practice 1 gravity}}\n",
    )
    .unwrap();
    std::fs::write(course.join("src/math.md"), "# Math\n\n$M(q)$\n").unwrap();
    let o = dynbook(&["book", "--book-dir", course.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    for missing in [
        "theme/head.hbs",
        "src/mathml/styles.css",
        "src/practice/practice.js",
    ] {
        assert!(e.contains(missing), "{missing} not named: {e}");
    }
    assert!(e.starts_with("dynbook: warning: "), "{e}");

    // With the math assets but no practice page, only what is missing is named.
    std::fs::write(
        course.join("src/SUMMARY.md"),
        "# Summary\n\n- [Math](math.md)\n",
    )
    .unwrap();
    let init = tmp.path().join("fresh");
    assert!(dynbook(&["init", init.to_str().unwrap()]).status.success());
    copy_dir(&init.join("theme"), &course.join("theme"));
    copy_dir(&init.join("src/mathml"), &course.join("src/mathml"));
    let o = dynbook(&["book", "--book-dir", course.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    // A page without math needs nothing.
    std::fs::remove_dir_all(course.join("src/mathml")).unwrap();
    std::fs::write(course.join("src/math.md"), "# Plain\n\nNo formulas.\n").unwrap();
    let o = dynbook(&["book", "--book-dir", course.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let target = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &target);
        } else {
            std::fs::copy(&p, &target).unwrap();
        }
    }
}

#[test]
fn init_refuses_a_non_empty_folder_a_link_and_a_file_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    // A non-empty folder: refused, its file untouched, nothing added.
    let full = tmp.path().join("full");
    std::fs::create_dir(&full).unwrap();
    std::fs::write(full.join("notes.txt"), "mine").unwrap();
    assert_refused(&dynbook(&["init", full.to_str().unwrap()]), "not empty");
    assert_eq!(tree(&full), ["notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(full.join("notes.txt")).unwrap(),
        "mine"
    );
    // A symbolic link, even to an empty folder: refused, nothing written through it.
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let link = tmp.path().join("link");
    std::os::unix::fs::symlink(&empty, &link).unwrap();
    assert_refused(&dynbook(&["init", link.to_str().unwrap()]), "symbolic link");
    assert!(tree(&empty).is_empty());
    // A dangling link: refused, its target not created.
    let dangling = tmp.path().join("dangling");
    std::os::unix::fs::symlink(tmp.path().join("nowhere"), &dangling).unwrap();
    assert_refused(
        &dynbook(&["init", dangling.to_str().unwrap()]),
        "symbolic link",
    );
    assert!(!tmp.path().join("nowhere").exists());
    // A file.
    let file = tmp.path().join("file");
    std::fs::write(&file, "x").unwrap();
    assert_refused(&dynbook(&["init", file.to_str().unwrap()]), "not a folder");
    // An empty folder is accepted, and no temporary sibling is left behind.
    let o = dynbook(&["init", empty.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(empty.join("book.toml").is_file());
    let mut names: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["dangling", "empty", "file", "full", "link"]);
    // A second init into the now full folder is refused.
    assert_refused(&dynbook(&["init", empty.to_str().unwrap()]), "not empty");
}
