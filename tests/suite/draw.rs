//! `dynbook draw` and the figures of `dynbook::draw`: every drawn point (joint centres,
//! frame origins, CoM dots) read back from the SVG is the forward kinematics at the drawn
//! configuration, computed here by the fast `dynamics::kinematics` (the figure uses the
//! derivation's `forward_kinematics`); labels never overlap and stay on the page; bad
//! input is a one-line error with exit code 2 and no output file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use dynbook::draw;
use dynbook::dynamics::{self, Data, JointGeometry, NumericModel};
use dynbook::robot::{DhConvention, JointKind, Model};
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::common::proptest_config::config;
use crate::common::robot_strategies::model_and_configuration;

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("dynbook runs")
}

/// Every robot file shipped under robots/, sorted.
fn shipped() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("robots/ exists")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// The points a figure must draw, from the fast kinematics: `joint-i` (the axis point
/// of the frame whose z is the axis, or the slider block), `frame-k`, `com-i`, in W.
fn expected_points(
    model: &Model,
    numeric: &NumericModel,
    q: &[f64],
) -> BTreeMap<String, Vector3<f64>> {
    let mut data = Data::new(numeric);
    dynamics::kinematics(numeric, &mut data, q);
    let base = model.base_rotation_matrix();
    let n = numeric.dof();
    let origin = |k: usize| {
        if k == 0 {
            Vector3::zeros()
        } else {
            base * data.origin[k - 1]
        }
    };
    let mut out = BTreeMap::new();
    for k in 0..=n {
        out.insert(format!("frame-{k}"), origin(k));
    }
    for i in 1..=n {
        out.insert(format!("com-{i}"), base * data.com[i - 1]);
        let j = &numeric.joints[i - 1];
        let centre = match (&j.geometry, j.kind) {
            (
                JointGeometry::Dh {
                    convention: DhConvention::Standard,
                    ..
                },
                JointKind::Revolute,
            ) => origin(i - 1),
            (
                JointGeometry::Dh {
                    convention: DhConvention::Standard,
                    a,
                    ..
                },
                JointKind::Prismatic,
            ) => {
                // The block slides along z_{i-1}: O_i − a_i x_i.
                origin(i) - base * data.rotation[i - 1].column(0) * *a
            }
            _ => origin(i),
        };
        out.insert(format!("joint-{i}"), centre);
    }
    out
}

/// A label's box (x, y, w, h), px.
type Box4 = (f64, f64, f64, f64);

/// What the geometry check reads from an SVG.
struct Read {
    width: f64,
    height: f64,
    /// id → (model point, drawn point).
    points: BTreeMap<String, (Vector3<f64>, (f64, f64))>,
    /// id → label box (x, y, w, h).
    labels: BTreeMap<String, (f64, f64, f64, f64)>,
}

fn nums(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|t| t.parse().expect("a number"))
        .collect()
}

fn read(svg: &str) -> Result<Read, String> {
    let doc = roxmltree::Document::parse(svg).map_err(|e| format!("not XML: {e}"))?;
    let root = doc.root_element();
    let p = nums(
        root.attribute("data-projection")
            .ok_or("no data-projection")?,
    );
    let (e1, e2) = (
        Vector3::new(p[0], p[1], p[2]),
        Vector3::new(p[3], p[4], p[5]),
    );
    let (s, ox, oy) = (p[6], p[7], p[8]);
    let mut points = BTreeMap::new();
    let mut labels = BTreeMap::new();
    for node in root.descendants().filter(|n| n.is_element()) {
        let id = node.attribute("id").unwrap_or("").to_owned();
        if let Some(m) = node.attribute("data-model") {
            let m = nums(m);
            let model = Vector3::new(m[0], m[1], m[2]);
            let at = |a: &str| -> Result<f64, String> {
                node.attribute(a)
                    .ok_or(format!("{id}: no {a}"))?
                    .parse::<f64>()
                    .map_err(|e| e.to_string())
            };
            let drawn = match node.tag_name().name() {
                "circle" => (at("cx")?, at("cy")?),
                "line" => (at("x1")?, at("y1")?),
                other => return Err(format!("{id}: unexpected <{other}>")),
            };
            // The drawn point is the projection of the model point (coordinates are
            // written to 0.01 px: a tolerance of 0.02 px).
            let want = (ox + s * model.dot(&e1), oy - s * model.dot(&e2));
            if (want.0 - drawn.0).abs() > 0.02 || (want.1 - drawn.1).abs() > 0.02 {
                return Err(format!(
                    "{id}: drawn at {drawn:?}, its model point projects to {want:?}"
                ));
            }
            points.insert(id.clone(), (model, drawn));
        }
        if let Some(b) = node.attribute("data-bbox") {
            let b = nums(b);
            labels.insert(id, (b[0], b[1], b[2], b[3]));
        }
    }
    let vb = nums(root.attribute("viewBox").ok_or("no viewBox")?);
    Ok(Read {
        width: vb[2],
        height: vb[3],
        points,
        labels,
    })
}

/// The whole check of one figure: every expected point drawn where the kinematics put
/// it, no label over another, everything on the page.
fn check(svg: &str, expected: &BTreeMap<String, Vector3<f64>>, scale: f64) -> Result<(), String> {
    let r = read(svg)?;
    for (id, want) in expected {
        let (got, _) = r.points.get(id).ok_or(format!("{id} is not drawn"))?;
        // The two kinematics differ by rounding: 1e-9 of the arm's size.
        if (got - want).norm() > 1e-9 * scale {
            return Err(format!(
                "{id}: drawn at {got:?}, the kinematics give {want:?}"
            ));
        }
    }
    let boxes: Vec<(&String, &Box4)> = r.labels.iter().collect();
    for (i, (a, x)) in boxes.iter().enumerate() {
        if x.0 < -0.01 || x.1 < -0.01 || x.0 + x.2 > r.width + 0.01 || x.1 + x.3 > r.height + 0.01 {
            return Err(format!(
                "label {a} {x:?} leaves the page {}x{}",
                r.width, r.height
            ));
        }
        for (b, y) in &boxes[i + 1..] {
            if x.0 < y.0 + y.2 && y.0 < x.0 + x.2 && x.1 < y.1 + y.3 && y.1 < x.1 + x.3 {
                return Err(format!("labels {a} {x:?} and {b} {y:?} overlap"));
            }
        }
    }
    Ok(())
}

fn size(points: &BTreeMap<String, Vector3<f64>>) -> f64 {
    points.values().map(|p| p.norm()).fold(1.0, f64::max)
}

#[test]
fn every_shipped_robot_is_drawn_where_its_kinematics_put_it() {
    let robots = shipped();
    assert!(robots.len() >= 10, "{robots:?}");
    for path in robots {
        let model = Model::load(&path).expect("a shipped robot loads");
        let numeric = model.numeric(&BTreeMap::new()).expect("numeric values");
        let fig = draw::figure(&model, &BTreeMap::new(), None).expect("draws");
        let q = fig.geometry.q.clone();
        assert_eq!(q, draw::default_configuration(&model, &numeric));
        let want = expected_points(&model, &numeric, &q);
        let svg = fig.svg("");
        check(&svg, &want, size(&want)).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        // Every joint variable, frame axis and CoM distance is labelled.
        let r = read(&svg).unwrap();
        for i in 1..=numeric.dof() {
            for id in [format!("label-q{i}"), format!("label-dc{i}")] {
                assert!(r.labels.contains_key(&id), "{}: no {id}", path.display());
            }
        }
        for k in 0..=numeric.dof() {
            for id in [format!("label-x{k}"), format!("label-z{k}")] {
                assert!(r.labels.contains_key(&id), "{}: no {id}", path.display());
            }
        }
        // Deterministic.
        assert_eq!(
            svg,
            draw::figure(&model, &BTreeMap::new(), None)
                .unwrap()
                .svg("")
        );
    }
}

proptest! {
    #![proptest_config(config("draw", 24))]

    #[test]
    fn random_robots_are_drawn_where_their_kinematics_put_them(
        (model, q) in model_and_configuration(1..=7)
    ) {
        let numeric = model.numeric(&BTreeMap::new()).expect("random robots are valid");
        let fig = draw::figure(&model, &BTreeMap::new(), Some(&q)).expect("draws");
        let want = expected_points(&model, &numeric, &q);
        prop_assert_eq!(want.len(), 3 * numeric.dof() + 1);
        if let Err(e) = check(&fig.svg("p-"), &want.iter().map(|(k, v)| (format!("p-{k}"), *v)).collect(), size(&want)) {
            prop_assert!(false, "{}", e);
        }
    }
}

#[test]
fn a_shifted_figure_is_caught() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/rr_planar.toml");
    let model = Model::load(&path).unwrap();
    let numeric = model.numeric(&BTreeMap::new()).unwrap();
    let fig = draw::figure(&model, &BTreeMap::new(), None).unwrap();
    let want = expected_points(&model, &numeric, &fig.geometry.q);
    let svg = fig.svg("");
    check(&svg, &want, size(&want)).unwrap();
    // A CoM dot drawn 3 px to the right of its model point.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let com = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("com-2"))
        .unwrap();
    let cx = com.attribute("cx").unwrap();
    let moved: f64 = cx.parse::<f64>().unwrap() + 3.0;
    let shifted = svg.replacen(
        &format!(
            "id=\"com-2\" data-model=\"{}\" cx=\"{cx}\"",
            com.attribute("data-model").unwrap()
        ),
        &format!(
            "id=\"com-2\" data-model=\"{}\" cx=\"{moved}\"",
            com.attribute("data-model").unwrap()
        ),
        1,
    );
    assert_ne!(shifted, svg);
    assert!(
        check(&shifted, &want, size(&want))
            .unwrap_err()
            .contains("com-2")
    );
    // A whole figure drawn from a wrong geometry (joint 2 one centimetre off): every
    // point is where its own data says, but not where the kinematics are.
    let mut wrong = fig.geometry.clone();
    wrong.joints[1].centre += Vector3::new(0.01, 0.0, 0.0);
    let svg = draw::svg::svg(&draw::scene::scene(&wrong), "");
    assert!(
        check(&svg, &want, size(&want))
            .unwrap_err()
            .contains("joint-2")
    );
    // Two labels put on one place.
    let mut scene = fig.scene.clone();
    let boxes: Vec<usize> = scene
        .items
        .iter()
        .enumerate()
        .filter(|(_, it)| matches!(it.shape, draw::scene::Shape::Text { .. }))
        .map(|(i, _)| i)
        .collect();
    let first = match &scene.items[boxes[0]].shape {
        draw::scene::Shape::Text { bbox, .. } => *bbox,
        _ => unreachable!(),
    };
    if let draw::scene::Shape::Text { bbox, .. } = &mut scene.items[boxes[1]].shape {
        *bbox = first;
    }
    assert!(
        check(&draw::svg::svg(&scene, ""), &want, size(&want))
            .unwrap_err()
            .contains("overlap")
    );
}

#[test]
fn the_rr_arm_is_drawn_in_its_plane_with_the_notes_labels() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/rr_planar.toml");
    let o = dynbook(&["draw", path.to_str().unwrap(), "--q", "0.5,-1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = String::from_utf8(o.stdout).unwrap();
    assert!(svg.contains("data-view=\"plane\""));
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let latex: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.attribute("data-latex"))
        .collect();
    for l in ["q_1", "q_2", "l_{1}", "d_{c1}", "d_{c2}", "x_{0}", "z_{2}"] {
        assert!(latex.contains(&l), "{l} not in {latex:?}");
    }
    // The pendulum names its joint theta: the label is θ, as on its page.
    let pend = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/pendulum.toml");
    let o = dynbook(&["draw", pend.to_str().unwrap()]);
    let svg = String::from_utf8(o.stdout).unwrap();
    assert!(svg.contains("data-latex=\"\\theta\""), "{svg}");
    assert!(svg.contains(">θ</tspan>"));
    // A spatial arm is axonometric.
    let puma = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/puma560.toml");
    let o = dynbook(&["draw", puma.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("data-view=\"axonometric\""));
}

#[test]
fn bad_input_is_one_line_with_exit_code_2_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let rr = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/rr_planar.toml");
    let out = dir.path().join("f.svg");
    for (q, needle) in [
        ("1,2,3", "2 joints, got 3"),
        ("1,nan", "nan"),
        ("1,x", "x"),
        ("", "no values"),
    ] {
        let o = dynbook(&[
            "draw",
            rr.to_str().unwrap(),
            "--q",
            q,
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{q}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle) && err.contains("--q"), "{q}: {err}");
        assert!(!out.exists(), "{q}: a file was written");
    }
    // An existing file is left as it was.
    std::fs::write(&out, "before").unwrap();
    let o = dynbook(&[
        "draw",
        rr.to_str().unwrap(),
        "--q",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "before");
    let o = dynbook(&["draw", rr.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success());
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("<svg"));
}

#[test]
fn user_strings_are_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("evil.toml");
    std::fs::write(
        &path,
        "name = \"<script>alert('x')</script> & \\\"arm\\\"\"\ngravity = [0, -9.81, 0]\n\
         [[joints]]\nname = \"</text><x>\"\nkind = \"revolute\"\n\
         [[links]]\nmass = 1\ncom = [0.3, 0, 0]\ninertia = { shape = \"point\" }\n",
    )
    .unwrap();
    let o = dynbook(&["draw", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = String::from_utf8(o.stdout).unwrap();
    assert!(!svg.contains("<script>") && !svg.contains("<x>"));
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
    assert!(
        title
            .text()
            .unwrap()
            .starts_with("<script>alert('x')</script> & \"arm\"")
    );
    let o = dynbook(&["draw", path.to_str().unwrap(), "--format", "tex"]);
    let tex = String::from_utf8(o.stdout).unwrap();
    assert!(!tex.contains("script") && tex.contains("\\begin{picture}"));
}

#[test]
fn a_simulation_is_animated_from_the_kinematics_of_its_first_state() {
    let dir = tempfile::tempdir().unwrap();
    let rr = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/rr_planar.toml");
    let out = dir.path().join("motion.svg");
    let o = dynbook(&[
        "simulate",
        rr.to_str().unwrap(),
        "--q0",
        "0.4,1.1",
        "--t",
        "1",
        "--animate",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed");
    let root = doc.root_element();
    let frames: usize = root.attribute("data-frames").unwrap().parse().unwrap();
    // 1 s at 1 ms: 1001 states, sampled down to the budget.
    assert_eq!(frames, draw::animate::MAX_FRAMES);
    let p = nums(root.attribute("data-projection").unwrap());
    let (e1, e2) = (
        Vector3::new(p[0], p[1], p[2]),
        Vector3::new(p[3], p[4], p[5]),
    );
    let model = Model::load(&rr).unwrap();
    let numeric = model.numeric(&BTreeMap::new()).unwrap();
    let want = expected_points(&model, &numeric, &[0.4, 1.1]);
    let mut seen = 0;
    for node in root.descendants().filter(|n| n.has_tag_name("circle")) {
        let Some(id) = node.attribute("id").and_then(|i| i.strip_prefix("motion-")) else {
            continue;
        };
        let anims: Vec<_> = node
            .children()
            .filter(|c| c.has_tag_name("animate"))
            .collect();
        assert_eq!(anims.len(), 2, "{id}");
        for a in &anims {
            let values = a.attribute("values").unwrap().split(';').count();
            let keys = a.attribute("keyTimes").unwrap().split(';').count();
            assert_eq!((values, keys), (frames, frames), "{id}");
        }
        // The first frame is the initial state, where the kinematics put it.
        let w = want[id];
        let at = (p[7] + p[6] * w.dot(&e1), p[8] - p[6] * w.dot(&e2));
        let cx: f64 = node.attribute("cx").unwrap().parse().unwrap();
        let cy: f64 = node.attribute("cy").unwrap().parse().unwrap();
        assert!((cx - at.0).abs() < 0.02 && (cy - at.1).abs() < 0.02, "{id}");
        seen += 1;
    }
    assert_eq!(seen, 4, "two joints and two CoMs");
    assert!(svg.contains("pauseAnimations") && svg.contains("setCurrentTime"));
    // Offline: the only URL is the SVG namespace.
    assert!(
        !svg.replace("http://www.w3.org/2000/svg", "")
            .contains("http")
    );
    // A closed-form model has no file to draw: one line, exit 2, no file.
    let out2 = dir.path().join("none.svg");
    let o = dynbook(&[
        "simulate",
        "builtin:pendulum",
        "--animate",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&o.stderr).lines().count(), 1);
    assert!(!out2.exists());
}
