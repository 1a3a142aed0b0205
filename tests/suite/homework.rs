//! The homework generators: every item derives for random physically valid instances,
//! its checks are able to fail, and its LaTeX compiles.

use crate::common::latex;
use crate::common::proptest_config;

use std::path::Path;

use dynbook::homework::{Catalog, Item, quadrature};
use dynbook::page::{CheckId, Comparison, Outcome};
use dynbook::page::{Format, render};
use dynbook::rigid_body::{Body, Primitive};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn item(id: &str, instance: &str) -> Item {
    let text = format!(
        "id = \"{id}\"\ntitle = \"t\"\ngenerator = \"{id}\"\nstatement = \"s\"\n{instance}"
    );
    Item::parse(Path::new(&format!("{id}.toml")), &text).expect("valid item")
}

fn dims() -> impl Strategy<Value = (f64, f64, f64, f64)> {
    (0.1f64..20.0, 0.01f64..3.0, 0.01f64..3.0, 0.01f64..3.0)
}

fn vec3() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-5.0f64..5.0)
}

proptest! {
    #![proptest_config(proptest_config::config("homework", 48))]

    /// The checks of every generator hold on random bodies, not only on the shipped numbers.
    #[test]
    fn every_generator_passes_its_checks_on_random_instances(
        (m, a, b, c) in dims(),
        inner in 0.05f64..0.95,
        turn in -180.0f64..180.0,
        w in vec3(),
        v in vec3(),
        r in vec3(),
    ) {
        let bi = inner * b;
        let items = [
            item("euler-matrix", &format!("[instance]\nmass = {m}\na = {a}\nb = {b}\nc = {c}\nturn_deg = {turn}\n")),
            item("trace-identity", &format!("[instance]\nmass = {m}\nh = {a}\na = {b}\nb = {bi}\nomega = {w:?}\npoint = {r:?}\n")),
            item("steiner", &format!("[instance]\nmass = {m}\nh = {a}\na = {b}\nb = {bi}\nshift = {r:?}\n")),
            item("koenig", &format!("[instance]\nmass = {m}\na = {a}\nb = {b}\nc = {c}\nv_c = {v:?}\nomega = {w:?}\n")),
            item("body-inertia", &format!("[instance.parallelepiped]\nmass = {m}\na = {a}\nb = {b}\nc = {c}\n[instance.cylinder]\nmass = {m}\nh = {c}\na = {b}\nb = {bi}\n")),
        ];
        for it in &items {
            let d = it.page();
            prop_assert!(d.is_ok(), "{}: {:?}", it.id, d.err());
            let d = d.unwrap();
            prop_assert!(d.checks.len() >= 2, "{}", it.id);
            let within = d.checks.iter().all(|c| match c.outcome {
                Outcome::Numeric { max_rel_err, tol, .. } => max_rel_err <= tol,
                Outcome::Exact => true,
                Outcome::Positive { min, .. } => min > 0.0,
                Outcome::Agree { .. } => true,
            });
            prop_assert!(within);
            // Every check made is shown on a step.
            prop_assert_eq!(d.shown_checks().count(), d.checks.len());
        }
    }
}

/// The comparison used by the generators rejects a wrong factor: the parallelepiped's
/// I_xx written with 1/6 instead of 1/12 fails against the exact quadrature.
#[test]
fn a_wrong_inertia_factor_is_caught() {
    let (m, a, b, c) = (3.0, 0.6, 0.2, 0.1);
    let body = Body::new(m, Primitive::Parallelepiped { a, b, c }).unwrap();
    let quad: Matrix3<f64> = quadrature::integrate(&body, |r| {
        Matrix3::identity() * r.dot(r) - r * r.transpose()
    });
    let scale = body.euler_matrix().trace();
    let right = Matrix3::from_diagonal(&Vector3::new(
        m * (b * b + c * c) / 12.0,
        m * (a * a + c * c) / 12.0,
        m * (a * a + b * b) / 12.0,
    ));
    let mut wrong = right;
    wrong[(0, 0)] = m * (b * b + c * c) / 6.0;
    let ok = Comparison::new("I_c", right.as_slice(), quad.as_slice(), scale, 1e-12);
    let bad = Comparison::new("I_c", wrong.as_slice(), quad.as_slice(), scale, 1e-12);
    assert!(ok.run("t", CheckId::Local(0)).is_ok());
    assert!(bad.run("t", CheckId::Local(0)).is_err());
}

/// König with the rotational term halved is caught by the quadrature of ½∫vᵀv dm.
#[test]
fn a_wrong_koenig_term_is_caught() {
    let body = Body::new(
        1.5,
        Primitive::HollowCylinder {
            h: 0.5,
            a: 0.1,
            b: 0.05,
        },
    )
    .unwrap();
    let (v, w) = (Vector3::new(0.5, -0.2, 0.1), Vector3::new(1.0, 2.0, -0.5));
    let i_c = body.inertia_matrix();
    let t_quad: f64 = quadrature::integrate(&body, |r| 0.5 * (v + w.cross(r)).norm_squared());
    let scale = t_quad;
    let right = 0.5 * 1.5 * v.norm_squared() + 0.5 * w.dot(&(i_c * w));
    let wrong = 0.5 * 1.5 * v.norm_squared() + 0.25 * w.dot(&(i_c * w));
    assert!(
        Comparison::new("T", &[right], &[t_quad], scale, 1e-12)
            .run("t", CheckId::Local(0))
            .is_ok()
    );
    assert!(
        Comparison::new("T", &[wrong], &[t_quad], scale, 1e-12)
            .run("t", CheckId::Local(0))
            .is_err()
    );
}

/// The quadrature reproduces the closed-form volume moments of every primitive, so it
/// is a fair independent computation (the sphere and the rod included).
#[test]
fn quadrature_matches_closed_forms_of_all_primitives() {
    let shapes = [
        Primitive::Parallelepiped {
            a: 0.3,
            b: 0.2,
            c: 0.7,
        },
        Primitive::HollowCylinder {
            h: 0.9,
            a: 0.2,
            b: 0.1,
        },
        Primitive::SolidCylinder { h: 0.4, r: 0.3 },
        Primitive::SolidSphere { r: 0.25 },
        Primitive::ThinRod { l: 1.2 },
    ];
    for shape in shapes {
        let body = Body::new(2.0, shape).unwrap();
        let quad: Matrix3<f64> = quadrature::integrate(&body, |r| r * r.transpose());
        let err = (quad - body.euler_matrix()).abs().max() / body.euler_matrix().trace();
        // Exact rule: only round-off remains.
        assert!(err < 1e-13, "{shape:?}: {err}");
    }
}

/// Every item's LaTeX is a standalone document that pdflatex compiles without errors
/// and without lines sticking out into the margin.
/// pdflatex is installed by `.ci/run`; on a machine without it, set
/// DYNBOOK_SKIP_LATEX=1 to skip this test explicitly.
#[test]
fn every_item_compiles_with_pdflatex() {
    if !latex::have_pdflatex() {
        return;
    }
    let catalog = Catalog::embedded().unwrap();
    let dir = tempfile::tempdir().unwrap();
    for it in catalog.items() {
        let tex = render(&it.page().unwrap(), Format::Tex, true).unwrap();
        let file = dir.path().join(format!("{}.tex", it.id));
        std::fs::write(&file, tex).unwrap();
        // Compiles with no line overfull by more than 5 pt.
        latex::compile_and_check(dir.path(), &format!("{}.tex", it.id));
        assert!(dir.path().join(format!("{}.pdf", it.id)).is_file());
    }
}
