//! The CONTRIBUTING.md recipes, followed once each: a new homework item from a TOML file
//! alone (an existing generator with other numbers), and a new robot from a robot file
//! and a book chapter. (The recipe for an exercise kind is followed in
//! `tests/suite/exercises.rs`.)

use std::process::Command;

use crate::common::workbook;

fn run(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("dynbook runs")
}

/// Recipe "add a homework item" (a variant of an existing generator): one file
/// `homework/<id>.toml`. Here a thinner, heavier cylinder for the Steiner item.
#[test]
fn recipe_add_a_homework_item() {
    let tmp = tempfile::tempdir().unwrap();
    let steiner = include_str!("../../homework/steiner.toml");
    let variant = steiner
        .replace("id = \"steiner\"", "id = \"steiner-heavy\"")
        .replace("Homework 3:", "Homework 3 (variant):");
    assert_ne!(variant, steiner, "the recipe changes the id and the title");
    std::fs::write(tmp.path().join("steiner-heavy.toml"), variant).unwrap();
    let dir = tmp.path().to_string_lossy().into_owned();
    let list = run(tmp.path(), &["homework", "--list", "--homework-dir", &dir]);
    assert!(list.status.success());
    assert!(String::from_utf8_lossy(&list.stdout).contains("steiner-heavy"));
    let page = run(
        tmp.path(),
        &["homework", "steiner-heavy", "--homework-dir", &dir],
    );
    assert!(
        page.status.success(),
        "{}",
        String::from_utf8_lossy(&page.stderr)
    );
    let text = String::from_utf8(page.stdout).unwrap();
    assert!(text.starts_with("# Homework 3 (variant):"), "{text}");
    assert!(text.contains("Checked numerically"));
}

/// Recipe "add a robot": a robot file under `robots/`, a chapter under
/// `book/src/models/` with the `derive` directive, a line in `SUMMARY.md`.
#[test]
fn recipe_add_a_robot() {
    let tmp = tempfile::tempdir().unwrap();
    let book = workbook::copy_workbook(tmp.path());
    // A one-link arm in a vertical plane with a point mass at its tip.
    std::fs::write(
        tmp.path().join("robots/tip_mass.toml"),
        r#"name = "One link with a tip mass"
gravity = [0, "-g0", 0]

[values]
m = 2
l = 0.5
g0 = 9.81

[[joints]]
name = "q1"
kind = "revolute"
a = "l"

[[links]]
name = "rod"
mass = "m"
com = [0, 0, 0]
inertia = { shape = "point" }
"#,
    )
    .unwrap();
    std::fs::write(
        book.join("src/models/tip_mass.md"),
        "# A link with a tip mass\n\n{{#dynbook derive robots/tip_mass.toml}}\n",
    )
    .unwrap();
    let summary = std::fs::read_to_string(book.join("src/SUMMARY.md")).unwrap();
    std::fs::write(
        book.join("src/SUMMARY.md"),
        format!("{summary}- [A link with a tip mass](models/tip_mass.md)\n"),
    )
    .unwrap();
    let o = run(tmp.path(), &["derive", "robots/tip_mass.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = String::from_utf8(o.stdout).unwrap();
    // The pendulum's textbook model: m_11 = m l² for a point mass at distance l from
    // the axis, and g_1 = m g_0 l cos q_1 with gravity along −y_0.
    assert!(md.contains("m_{11} = m l^2"), "{md}");
    assert!(
        md.contains("g(q) = \\begin{pmatrix} m g_0 l c_1 \\end{pmatrix}"),
        "{md}"
    );
    let o = run(tmp.path(), &["book"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(book.join("build/models/tip_mass.html")).unwrap();
    assert!(html.contains("A link with a tip mass"));
    assert!(html.contains("The inertia matrix"));
    assert!(html.contains("<math"));
}
