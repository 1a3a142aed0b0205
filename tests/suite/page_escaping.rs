//! Text from user files cannot inject into a page: a robot's name and a homework
//! item's title and statement are escaped per format, and their math is kept only when
//! every command is on the whitelist. (The LaTeX is compiled where pdflatex exists by
//! the other suites; here the text itself is inspected.)

use std::process::Command;

fn run(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("dynbook runs")
}

fn ok(o: std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

const PR: &str = include_str!("../../robots/pr.toml");

/// LaTeX commands that read or write files, run programs or define macros.
const DANGEROUS: &[&str] = &[
    "\\input",
    "\\include",
    "\\openout",
    "\\write",
    "\\immediate",
    "\\def",
    "\\catcode",
    "\\csname",
];

#[test]
fn a_robot_name_cannot_inject_latex_or_html() {
    let tmp = tempfile::tempdir().unwrap();
    let evil = PR.replace(
        "name = \"PR robot (horizontal plane)\"",
        "name = \"x $\\\\input{/etc/passwd}$ \\\\immediate\\\\write18{ls} <script>alert(1)</script> 100% {\"",
    );
    assert_ne!(evil, PR);
    std::fs::write(tmp.path().join("evil.toml"), evil).unwrap();
    let tex = ok(run(tmp.path(), &["derive", "evil.toml", "--format", "tex"]));
    let title = tex.lines().find(|l| l.starts_with("\\title{")).unwrap();
    for bad in DANGEROUS {
        assert!(!title.contains(bad), "{bad} in {title}");
    }
    assert!(title.contains("100\\%"), "{title}");
    assert!(
        title.contains("\\{"),
        "an unbalanced brace is escaped: {title}"
    );
    let md = ok(run(tmp.path(), &["derive", "evil.toml"]));
    let heading = md.lines().next().unwrap();
    assert!(!heading.contains("<script"), "{heading}");
    assert!(heading.contains("&lt;script&gt;"), "{heading}");
    // The name's `$...$` is not math in the workbook either.
    assert!(heading.contains("\\$"), "{heading}");
}

fn homework(statement: &str) -> String {
    format!(
        "id = \"evil\"\ntitle = \"Evil <b>title</b> $\\\\input{{x}}$\"\ngenerator = \"koenig\"\nstatement = '''\n{statement}\n'''\n\n[instance]\nmass = 2.0\na = 0.3\nb = 0.2\nc = 0.1\nv_c = [1.0, 0.0, 0.0]\nomega = [0.0, 0.0, 1.0]\n"
    )
}

#[test]
fn a_homework_statement_cannot_inject_latex_or_html() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("evil.toml"),
        homework(
            "Show <img src=x onerror=alert(1)> that $T = \\frac12 m v_c^Tv_c$ and $\\input{/etc/passwd}$ and $\\openout1=pwn$.",
        ),
    )
    .unwrap();
    let dir = tmp.path().to_string_lossy().into_owned();
    let tex = ok(run(
        tmp.path(),
        &[
            "homework",
            "evil",
            "--format",
            "tex",
            "--homework-dir",
            &dir,
        ],
    ));
    for bad in DANGEROUS {
        assert!(!tex.contains(bad), "{bad} reached the LaTeX");
    }
    // Safe math is kept as math.
    assert!(tex.contains("\\(T = \\frac12 m v_c^Tv_c\\)"), "{tex}");
    let md = ok(run(
        tmp.path(),
        &["homework", "evil", "--homework-dir", &dir],
    ));
    assert!(!md.contains("<img"), "raw HTML reached the Markdown");
    assert!(
        !md.contains("<b>"),
        "raw HTML in the title reached the Markdown"
    );
    assert!(md.contains("$T = \\frac12 m v_c^Tv_c$"));
    assert!(!md.contains("$\\input"), "unsafe math stays text");
}

/// The whitelist check itself must be able to fail: a page built from trusted prose
/// (dynbook's own) keeps `\input` — only user text is filtered.
#[test]
fn only_user_text_is_filtered() {
    use dynbook::page::Prose;
    assert!(Prose::trusted("$\\input{a}$").to_tex().contains("\\input"));
    assert!(!Prose::user("$\\input{a}$").to_tex().contains("\\input{"));
}
