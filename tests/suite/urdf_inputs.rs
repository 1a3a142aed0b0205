//! URDF as people write it, and as attackers write it (issue 13): empty textures,
//! point masses, massless links with inertia, link names in errors; cycles, deep
//! nesting and entities rejected with one line, quickly.

use std::process::{Command, Output};

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("run dynbook")
}

fn link(name: &str, mass: f64, i: f64, extra: &str) -> String {
    format!(
        r#"<link name="{name}">{extra}<inertial><origin xyz="0 0 0.1"/><mass value="{mass}"/><inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial></link>"#
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><origin xyz="0 0 0.2"/><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn urdf(body: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<robot name=\"t\">{body}</robot>\n")
}

fn write(dir: &std::path::Path, text: &str) -> String {
    let p = dir.join("r.urdf");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_owned()
}

fn eval(path: &str, extra: &[&str]) -> Output {
    let mut args = vec!["eval", path, "--q", "0.3", "--qd", "0"];
    args.extend_from_slice(extra);
    dynbook(&args)
}

fn m11(o: &Output) -> f64 {
    let text = String::from_utf8_lossy(&o.stdout);
    let mut lines = text.lines();
    lines
        .by_ref()
        .find(|l| l.trim_start().starts_with("M(q)"))
        .unwrap_or_else(|| panic!("no M(q) in {text}"));
    let line = lines.next().unwrap();
    line.split(['[', ']'])
        .nth(1)
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

fn one_line_error(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(needle), "expected {needle:?} in {err}");
}

#[test]
fn empty_texture_point_mass_and_massless_inertia_are_accepted() {
    let d = tempfile::tempdir().unwrap();
    let visual = r#"<visual><geometry><box size="0.1 0.1 0.1"/></geometry><material name="m"><texture/></material></visual>"#;
    // One revolute joint about z; the moving link is a point mass on the axis
    // (CoM at z = 0.1), so M = I_zz of the moving body = 0.
    let base = format!(
        "{}{}{}",
        link("base", 1.0, 0.01, visual),
        link("arm", 2.0, 0.0, ""),
        joint("j1", "revolute", "base", "arm")
    );
    let o = eval(&write(d.path(), &urdf(&base)), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        m11(&o),
        0.0,
        "a point mass on the axis has no inertia about it"
    );
    // A fixed massless link with I_zz = 0.01 merged into the moving body adds 0.01.
    let with_tool = format!(
        "{base}{}{}",
        link("tool", 0.0, 0.01, ""),
        joint("tool_fix", "fixed", "arm", "tool")
    );
    let o = eval(&write(d.path(), &urdf(&with_tool)), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!((m11(&o) - 0.01).abs() < 1e-9, "M11 = {}", m11(&o));
}

#[test]
fn link_names_appear_in_errors() {
    let d = tempfile::tempdir().unwrap();
    let text = urdf(&format!(
        "{}{}{}",
        link("base", 1.0, 0.01, ""),
        link("forearm", 2.0, -0.5, ""),
        joint("j1", "revolute", "base", "forearm")
    ));
    one_line_error(&eval(&write(d.path(), &text), &[]), "forearm");
}

#[test]
fn cycles_nesting_and_entities_are_rejected() {
    let d = tempfile::tempdir().unwrap();
    let base = format!(
        "{}{}{}",
        link("base", 1.0, 0.01, ""),
        link("arm", 2.0, 0.01, ""),
        joint("j1", "revolute", "base", "arm")
    );
    let self_loop = urdf(&format!(
        "{base}{}{}",
        link("x", 1.0, 0.01, ""),
        joint("jx", "revolute", "x", "x")
    ));
    one_line_error(
        &eval(&write(d.path(), &self_loop), &["--tip", "x"]),
        "itself",
    );
    let two_cycle = urdf(&format!(
        "{base}{}{}{}{}",
        link("a", 1.0, 0.01, ""),
        link("b", 1.0, 0.01, ""),
        joint("ja", "revolute", "a", "b"),
        joint("jb", "revolute", "b", "a")
    ));
    one_line_error(
        &eval(&write(d.path(), &two_cycle), &["--tip", "a"]),
        "cycle",
    );
    let deep = urdf(&format!(
        "{base}{}{}",
        "<x>".repeat(100_000),
        "</x>".repeat(100_000)
    ));
    one_line_error(&eval(&write(d.path(), &deep), &[]), "nested");
    let mut many = base.clone();
    let mut parent = "arm".to_string();
    for k in 0..12_000 {
        let name = format!("f{k}");
        many.push_str(&link(&name, 0.0, 0.0, ""));
        many.push_str(&joint(&format!("jf{k}"), "fixed", &parent, &name));
        parent = name;
    }
    one_line_error(&eval(&write(d.path(), &urdf(&many)), &[]), "joints");
    let entity = format!(
        "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>\n<robot name=\"&x;\">{base}</robot>\n"
    );
    one_line_error(&eval(&write(d.path(), &entity), &[]), "entity");
}
