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

/// Recipe "add a quantity to the robot page", followed with public parts: the value
/// (here the generalized momentum p = M(q) q̇ of the planar 2R, from the derived
/// `SymbolicData`), its check (exactly against a second derivation, ∂T/∂q̇ of the
/// Euler–Lagrange steps, and numerically against CRBA at random states), and its
/// section (typed rows printed in the page's notation, a layout budget asked before
/// printing, rendered to Markdown and LaTeX). A wrong formula (½ M q̇) fails the check.
#[test]
fn recipe_add_a_quantity_to_the_robot_page() {
    use dynbook::dynamics::{self, Data, NumericModel};
    use dynbook::lagrange::{DeriveOptions, derive};
    use dynbook::page::{Display, Format, Page, Prose, layout, render};
    use dynbook::robot::Model;
    use dynbook::symbolic::{Expr, Point, Syntax};
    use rand::{Rng, SeedableRng};

    let model = Model::load("robots/rr_planar.toml").unwrap();
    let d = derive(&model, DeriveOptions::default()).unwrap().data;
    let n = d.n;
    // 1. The value.
    let momentum = |m_scale: &Expr| -> Vec<Expr> {
        (0..n)
            .map(|k| {
                let mut p = Expr::zero();
                for j in 0..n {
                    p += &(&(m_scale * &d.m[(k, j)]) * &Expr::qd(j as u32 + 1));
                }
                p
            })
            .collect()
    };
    // 2. Its check: exact against ∂L/∂q̇_k, numeric against CRBA.
    let check = |p: &[Expr]| -> Result<(), String> {
        for (k, el) in d.euler_lagrange.iter().enumerate() {
            if p[k] != el.dl_dqd {
                return Err(format!("p_{} differs from dL/dqd_{}", k + 1, k + 1));
            }
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(24);
        let values: std::collections::BTreeMap<String, f64> = model
            .symbols()
            .into_iter()
            .map(|s| (s, rng.random_range(0.2..1.5)))
            .collect();
        let nm = NumericModel::from_model(&model, &values).unwrap();
        let mut data = Data::new(&nm);
        for _ in 0..5 {
            let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
            let mut point = Point::new(&q, &qd, &vec![0.0; n]);
            for (k, v) in &values {
                point = point.with_param(k, *v);
            }
            let m = dynamics::crba(&nm, &mut data, &q).clone();
            for k in 0..n {
                let want: f64 = (0..n).map(|j| m[(k, j)] * qd[j]).sum();
                let got = p[k].eval(&point).unwrap();
                // Sums of a few products of O(1) numbers: 1e-12 of the scale.
                if (got - want).abs() > 1e-12 * (1.0 + want.abs()) {
                    return Err(format!(
                        "p_{} = {got} at a state where M q̇ gives {want}",
                        k + 1
                    ));
                }
            }
        }
        Ok(())
    };
    let p = momentum(&Expr::int(1));
    check(&p).unwrap();
    let half = Expr::ratio(1, 2);
    assert!(
        check(&momentum(&half)).is_err(),
        "a wrong formula is caught"
    );
    // 3. Its section: typed rows in the page's notation, within a budget.
    let nt = dynbook::robot_page::notation(&model, &d);
    let printed: Vec<_> = p.iter().map(|e| e.printed(Syntax::Latex, &nt)).collect();
    let bytes: usize = printed.iter().map(|x| x.text.len()).sum();
    // The momentum is the first Euler–Lagrange expansion, ∂L/∂q̇: its budget.
    assert!(
        layout::short(layout::Budget::EulerLagrange, bytes),
        "{bytes} bytes"
    );
    let mut page = Page::new("momentum", Prose::trusted("Momentum"), Prose::default());
    page.section("The generalized momentum", None);
    for (k, x) in printed.into_iter().enumerate() {
        page.step(
            Display::equation(format!("p_{}", k + 1), [x.into()]),
            format!(
                "The momentum of joint {}, $\\partial T / \\partial {}$.",
                k + 1,
                nt.qd(k + 1)
            ),
        );
    }
    for format in [Format::Md, Format::Tex] {
        let text = render(&page, format, false).unwrap();
        assert!(text.contains("p_1") && text.contains("p_2"), "{text}");
        assert!(text.contains("\\dot q_2"), "{text}");
    }
}
