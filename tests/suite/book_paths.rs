//! Book directives read files only inside the book folder and its parent project,
//! and a directive path never reaches a figure caption as markup (issue 13).

use std::process::{Command, Output};

use crate::common::workbook;

fn build(book: &std::path::Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(["book", "--book-dir", book.to_str().unwrap()])
        .output()
        .unwrap()
}

#[test]
fn directive_paths_outside_the_project_are_errors_naming_the_chapter() {
    let tmp = tempfile::tempdir().unwrap();
    let book = workbook::copy_workbook(tmp.path());
    let outside = tempfile::tempdir().unwrap();
    let secret = outside.path().join("secret.toml");
    std::fs::copy(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/pendulum.toml"),
        &secret,
    )
    .unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&secret, book.join("link.toml")).unwrap();
    let mut cases = vec![
        format!("{{{{#dynbook derive {}}}}}", secret.display()),
        "{{#dynbook derive ../../etc/passwd}}".to_string(),
        "{{#dynbook simulate ../../x/robot.toml t=1}}".to_string(),
    ];
    if cfg!(unix) {
        cases.push("{{#dynbook derive link.toml}}".to_string());
    }
    for directive in cases {
        std::fs::write(
            book.join("src/introduction.md"),
            format!("# X\n\n{directive}\n"),
        )
        .unwrap();
        let o = build(&book);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{directive}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("introduction.md"), "{err}");
        assert!(err.contains("leaves the book folder"), "{err}");
    }
}

#[test]
fn a_directive_path_is_not_markup_in_a_caption() {
    let tmp = tempfile::tempdir().unwrap();
    let book = workbook::copy_workbook(tmp.path());
    let evil = "robots/<i>x.toml";
    std::fs::copy(
        tmp.path().join("robots/pendulum.toml"),
        tmp.path().join(evil),
    )
    .unwrap();
    std::fs::write(
        book.join("src/introduction.md"),
        format!("# X\n\n{{{{#dynbook simulate {evil} t=0.1}}}}\n"),
    )
    .unwrap();
    let o = build(&book);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(book.join("build/introduction.html")).unwrap();
    assert!(html.contains("<figcaption>"), "the figure is there");
    assert!(!html.contains("<i>x"), "markup from the path leaked");
}
