//! Robot files: the course notes' closed forms (pendulum, PR robot), every shipped robot,
//! validation errors, and URDF import against Pinocchio reference values.

use crate::common::proptest_config;

use std::collections::BTreeMap;

use dynbook::dynamics::properties::{self, TOLERANCE};
use dynbook::dynamics::*;
use dynbook::robot::{LoadOptions, Model, ModelError, Param};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

fn load(path: &str, set: &[(&str, f64)]) -> NumericModel {
    let overrides: BTreeMap<String, f64> = set.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    Model::load(path).unwrap().numeric(&overrides).unwrap()
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    // Closed forms and algorithms agree to rounding: 1e-12 of the scale of the quantity.
    (a - b).abs() <= 1e-12 * scale.max(1e-300)
}

proptest! {
    #![proptest_config(proptest_config::config("robot_model", 256))]

    /// Pendulum (course notes): I = I_l + m d² + I_m n_r², g = m g0 d sin θ, c = 0,
    /// friction −(b_l + b_m n_r²) θ̇, tip force l cos θ F_x.
    #[test]
    fn pendulum_matches_course_notes(
        i_l in 0.01..1.0f64, m in 0.1..10.0f64, d in 0.05..1.0f64, l in 0.1..2.0f64,
        i_m in 1e-5..1e-3f64, n_r in 1.0..100.0f64, b_l in 0.0..1.0f64, b_m in 0.0..0.01f64,
        g0 in 1.0..20.0f64, f_x in -10.0..10.0f64, q in -3.2..3.2f64, qd in -3.0..3.0f64,
    ) {
        let model = load("robots/pendulum.toml", &[
            ("I_l", i_l), ("m", m), ("d", d), ("l", l), ("I_m", i_m), ("n_r", n_r),
            ("b_l", b_l), ("b_m", b_m), ("g0", g0), ("F_x", f_x),
        ]);
        let mut data = Data::new(&model);
        let inertia = i_l + m * d * d + i_m * n_r * n_r;
        prop_assert!(close(crba(&model, &mut data, &[q])[(0, 0)], inertia, inertia));
        let g = m * g0 * d * q.sin();
        prop_assert!(close(gravity(&model, &mut data, &[q])[0], g, m * g0 * d));
        prop_assert!(coriolis_vector(&model, &mut data, &[q], &[qd])[0].abs() <= 1e-12 * inertia * qd * qd);
        let tip = tip_force(&model, &mut data, &[q])[0];
        prop_assert!(close(tip, l * q.cos() * f_x, l * f_x.abs()));
        let mut fr = DVector::zeros(1);
        friction_force(&model, &[qd], &mut fr);
        prop_assert!(close(fr[0], -(b_l + b_m * n_r * n_r) * qd, (b_l + b_m * n_r * n_r) * qd.abs()));
        let u = gravitational_energy(&model, &mut data, &[q]);
        prop_assert!(close(u, -m * g0 * d * q.cos(), m * g0 * d));
    }

    /// PR robot (course notes): M = [[m1+m2, −m2 d_c2 s2], [−m2 d_c2 s2, I_c2zz + m2 d_c2²]],
    /// c = (−m2 d_c2 c2 q̇2², 0), g = 0, C_1 = [[0, 0], [0, −m2 d_c2 c2]], C_2 = 0.
    #[test]
    fn pr_robot_matches_course_notes(
        m1 in 0.1..20.0f64, m2 in 0.1..20.0f64, d_c1 in 0.0..1.0f64, d_c2 in 0.01..1.0f64,
        i_c2 in 0.001..1.0f64, q1 in -2.0..2.0f64, q2 in -3.2..3.2f64,
        qd1 in -2.0..2.0f64, qd2 in -2.0..2.0f64,
    ) {
        let model = load("robots/pr.toml", &[("m1", m1), ("m2", m2), ("d_c1", d_c1), ("d_c2", d_c2), ("I_c2zz", i_c2)]);
        let mut data = Data::new(&model);
        let (q, qd) = ([q1, q2], [qd1, qd2]);
        let m = crba(&model, &mut data, &q).clone();
        let expected = DMatrix::from_row_slice(2, 2, &[
            m1 + m2, -m2 * d_c2 * q2.sin(),
            -m2 * d_c2 * q2.sin(), i_c2 + m2 * d_c2 * d_c2,
        ]);
        prop_assert!(properties::relative_difference(&m, &expected) < 1e-12);
        let c = coriolis_vector(&model, &mut data, &q, &qd).clone();
        let scale = m.amax() * (qd1.abs() + qd2.abs()).powi(2);
        prop_assert!(close(c[0], -m2 * d_c2 * q2.cos() * qd2 * qd2, scale));
        prop_assert!(close(c[1], 0.0, scale));
        prop_assert!(gravity(&model, &mut data, &q).amax() == 0.0);
        let ck = christoffel(&model, &mut data, &q).to_vec();
        prop_assert!(close(ck[0][(1, 1)], -m2 * d_c2 * q2.cos(), m.amax()));
        for (i, j) in [(0, 0), (0, 1), (1, 0)] {
            prop_assert!(close(ck[0][(i, j)], 0.0, m.amax()));
        }
        prop_assert!(ck[1].amax() <= 1e-12 * m.amax());
    }
}

/// Wrong term caught by the closed-form suites: a pendulum without the rotor term and a PR
/// robot with d_c2 replaced by d_c1 in the CoM do not match.
#[test]
fn closed_form_suite_catches_wrong_terms() {
    let model = load("robots/pendulum.toml", &[]);
    let mut data = Data::new(&model);
    let v = &model.values;
    let without_rotor = v["I_l"] + v["m"] * v["d"] * v["d"];
    assert!(!close(
        crba(&model, &mut data, &[0.3])[(0, 0)],
        without_rotor,
        without_rotor
    ));
    let pr = load("robots/pr.toml", &[("d_c1", 0.1), ("d_c2", 0.4)]);
    let mut data = Data::new(&pr);
    let m12 = crba(&pr, &mut data, &[0.0, 0.7])[(0, 1)];
    assert!(!close(m12, -pr.values["m2"] * 0.1 * 0.7f64.sin(), 1.0));
}

/// Every shipped robot loads, resolves and passes `check`.
#[test]
fn shipped_robots_pass_check() {
    let names = [
        "pendulum",
        "pr",
        "rr_planar",
        "rrr_planar",
        "rp_planar",
        "anthropomorphic",
        "scara",
        "cylindrical",
        "puma560",
        "panda",
    ];
    for name in names {
        let model = load(&format!("robots/{name}.toml"), &[]);
        for r in properties::check_properties(&model, 20, 3) {
            assert!(r.passed(), "{name}: {} failed ({:e})", r.name, r.worst);
        }
        // The generic definition agrees with CRBA on every shipped (DH) robot.
        let q: Vec<f64> = (0..model.dof()).map(|i| 0.3 + 0.2 * i as f64).collect();
        let mut data = Data::new(&model);
        let m = crba(&model, &mut data, &q).clone();
        let m_def = inertia_matrix_definition(&chain_values(&model, &q).unwrap());
        assert!(
            properties::relative_difference(&m, &m_def) < TOLERANCE,
            "{name}"
        );
    }
    assert_eq!(load("robots/panda.toml", &[]).dof(), 7);
    assert_eq!(load("robots/puma560.toml", &[]).dof(), 6);
}

/// Symbols: the PR robot keeps its parameters symbolic, with exact constants.
#[test]
fn parameters_keep_their_form() {
    let model = Model::load("robots/pr.toml").unwrap();
    let symbols: Vec<String> = model.symbols().into_iter().collect();
    assert_eq!(symbols, ["I_c2zz", "d_c1", "d_c2", "m1", "m2"]);
    let dynbook::robot::JointFrame::Dh(row) = &model.joints[0].frame else {
        panic!("DH")
    };
    assert_eq!(row.alpha, Param::Pi { num: 1, den: 2 });
    assert_eq!(
        model.links[0].com[1],
        Param::Symbol {
            name: "d_c1".into(),
            negated: true
        }
    );
    assert_eq!(
        model.values["d_c2"],
        Param::Number {
            value: 0.4,
            text: "0.4".into()
        }
    );
}

fn err_of(text: &str) -> String {
    Model::from_toml_str(text, "robots/x.toml")
        .unwrap_err()
        .to_string()
}

const ONE_LINK: &str = r#"
name = "one"
[[joints]]
kind = "revolute"
[[links]]
mass = MASS
com = [0.1, 0, 0]
inertia = INERTIA
"#;

fn one_link(mass: &str, inertia: &str) -> String {
    ONE_LINK.replace("MASS", mass).replace("INERTIA", inertia)
}

#[test]
fn validation_errors_name_file_item_and_rule() {
    let ok = "{ xx = 1, yy = 1, zz = 1 }";
    assert!(Model::from_toml_str(&one_link("1", ok), "robots/x.toml").is_ok());
    assert_eq!(
        err_of(&one_link("-1", ok)),
        "robots/x.toml: link 1: mass must be > 0 (got -1)"
    );
    assert!(err_of(&one_link("0", ok)).contains("link 1: mass must be > 0"));
    assert!(err_of(&one_link("\"nan\"", ok)).contains("link 1: mass"));
    assert!(err_of(&one_link("1", "{ xx = 1, yy = 1, zz = 3 }")).contains("triangle inequality"));
    assert!(err_of(&one_link("1", "{ xx = 1, yy = -1, zz = 1 }")).contains("positive definite"));
    assert!(
        err_of(&one_link("1", "{ xx = 1, yy = 1, zz = 1, xy = 2 }")).contains("positive definite")
    );
    assert!(
        err_of(&one_link("1", "{ shape = \"rod\", length = -1 }"))
            .contains("link 1: inertia length: must be > 0")
    );
    assert!(err_of(&one_link("1", "{ shape = \"blob\" }")).contains("unknown shape"));
    assert!(err_of(&one_link("1", "{ xx = 1, yy = 1 }")).contains("missing `zz`"));
    assert!(
        err_of(&one_link("1", "{ xx = 1, yy = 1, zz = 1, q = 1 }")).contains("unknown key `q`")
    );
    assert!(err_of(&one_link("\"2x\"", ok)).contains("link 1: mass: `2x` is not a number"));
    // Structure.
    let e = err_of(
        "name = \"x\"\n[[joints]]\nkind = \"spherical\"\n[[links]]\nmass = 1\ninertia = { shape = \"point\" }\n",
    );
    assert!(
        e.contains("joint 1: kind: must be \"revolute\" or \"prismatic\""),
        "{e}"
    );
    let e = err_of("name = \"x\"\n[[joints]]\nkind = \"revolute\"\n");
    assert!(e.contains("need one link per joint"), "{e}");
    let e = err_of("name = \"x\"\nmas = 3\n");
    assert!(
        e.starts_with("robots/x.toml: line 2, column 1: unknown field `mas`"),
        "{e}"
    );
    // Symbols without values are fine for symbolic use, an error for numeric use.
    let model = Model::from_toml_str(&one_link("\"m\"", ok), "robots/x.toml").unwrap();
    let e = model.numeric(&BTreeMap::new()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "robots/x.toml: link 1: mass: symbol `m` has no value (add it to [values] or pass --set m=VALUE)"
    );
    let set: BTreeMap<String, f64> = [("m".to_string(), -2.0)].into();
    assert!(
        model
            .numeric(&set)
            .unwrap_err()
            .to_string()
            .contains("mass must be > 0 (got -2)")
    );
    let set: BTreeMap<String, f64> = [("mm".to_string(), 2.0)].into();
    assert!(matches!(
        model.numeric(&set),
        Err(ModelError::UnknownSymbol { .. })
    ));
}

/// Two links whose mass and CoM distance are the given symbol names.
fn two_names(mass: &str, com: &str) -> String {
    format!(
        "name = \"x\"\n[[joints]]\nkind = \"revolute\"\n[[links]]\nmass = \"{mass}\"\ncom = [\"{com}\", 0, 0]\ninertia = {{ shape = \"point\" }}\n"
    )
}

#[test]
fn parameter_names_that_print_alike_are_refused() {
    // Names that print like the pages' shorthand c_i = cos q_i, s_ij = sin(q_i + q_j), or
    // a joint variable.
    for (name, meaning) in [
        ("c2", "prints as c_2, the pages' shorthand for cos(q_2)"),
        (
            "s_12",
            "prints as s_12, the pages' shorthand for sin(q_1 + q_2)",
        ),
        ("c123", "for cos(q_1 + q_2 + q_3)"),
        ("q1", "the joint variable q_1"),
    ] {
        let e = err_of(&two_names("m1", name));
        assert!(
            e.starts_with(&format!("robots/x.toml: parameter `{name}`: ")) && e.contains(meaning),
            "{name}: {e}"
        );
        assert!(!e.contains('\n'));
    }
    // Two names that print alike: both are named.
    for (a, b, shown) in [
        ("m1", "m_1", "m_1"),
        ("I_c2_zz", "I_c2zz", "I_c2,zz"),
        ("alpha_1", "alpha1", "\\alpha_1"),
    ] {
        let e = err_of(&two_names(a, b));
        let (x, y) = if a < b { (a, b) } else { (b, a) };
        assert_eq!(
            e,
            format!(
                "robots/x.toml: parameters `{x}` and `{y}`: both print as {shown}; rename one of them"
            )
        );
    }
    // Names that only look similar in plain text are fine: c_x, cs2, s, sc1, m12 with m1.
    for (a, b) in [("c_x", "d_c1"), ("cs2", "s"), ("m12", "m1"), ("sc1", "l1")] {
        assert!(
            Model::from_toml_str(&two_names(a, b), "robots/x.toml").is_ok(),
            "{a}, {b}"
        );
    }
}

// ---------------------------------------------------------------- URDF vs Pinocchio

fn json_matrix(v: &serde_json::Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn json_vector(v: &serde_json::Value) -> DVector<f64> {
    let x: Vec<f64> = serde_json::from_value(v.clone()).unwrap();
    DVector::from_vec(x)
}

/// Compares against `tests/fixtures/<case>.json`, produced by Pinocchio 4.1 with
/// `tests/fixtures/pinocchio_reference.py` (not run in CI; the values are committed).
fn compare_with_pinocchio(case: &str) {
    let text = std::fs::read_to_string(format!("tests/fixtures/{case}.json")).unwrap();
    let fx: serde_json::Value = serde_json::from_str(&text).unwrap();
    let grav: Vec<f64> = serde_json::from_value(fx["gravity"].clone()).unwrap();
    let options = LoadOptions {
        tip: fx["tip"].as_str().map(str::to_string),
        gravity: Some([grav[0], grav[1], grav[2]]),
    };
    let urdf = format!("tests/fixtures/{}", fx["urdf"].as_str().unwrap());
    let model = Model::load_with(&urdf, &options)
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let mut data = Data::new(&model);
    for s in fx["samples"].as_array().unwrap() {
        let q: Vec<f64> = serde_json::from_value(s["q"].clone()).unwrap();
        let qd: Vec<f64> = serde_json::from_value(s["qd"].clone()).unwrap();
        let qdd: Vec<f64> = serde_json::from_value(s["qdd"].clone()).unwrap();
        assert_eq!(q.len(), model.dof(), "{case}");
        // ~1e-12 relative to the scale of each quantity: both sides are exact up to rounding.
        let m = crba(&model, &mut data, &q).clone();
        let err = properties::relative_difference(&m, &json_matrix(&s["M"]));
        assert!(err < 1e-12, "{case}: M differs by {err:e}");
        let g = gravity(&model, &mut data, &q).clone();
        let g_ref = json_vector(&s["g"]);
        assert!(
            (&g - &g_ref).amax() < 1e-12 * g_ref.amax().max(1.0),
            "{case}: g"
        );
        let c = coriolis_vector(&model, &mut data, &q, &qd).clone();
        let c_ref = json_vector(&s["c"]);
        assert!(
            (&c - &c_ref).amax() < 1e-12 * (m.amax() * 4.0 * qd.len() as f64),
            "{case}: c"
        );
        let u = rnea(&model, &mut data, &q, &qd, &qdd).clone();
        let u_ref = json_vector(&s["u"]);
        assert!(
            (&u - &u_ref).amax() < 1e-12 * u_ref.amax().max(1.0),
            "{case}: u {u} vs {u_ref}"
        );
        // Pinocchio's Coriolis matrix satisfies c = C q̇ and Ṁ = C + Cᵀ, as our S does.
        let s_ours = factorization_matrix(&model, &mut data, &q, &qd).clone();
        let c_mat = json_matrix(&s["C"]);
        let qdv = DVector::from_vec(qd.clone());
        assert!(
            (&s_ours * &qdv - &c_mat * &qdv).amax() < 1e-11 * m.amax().max(1.0),
            "{case}: C qd"
        );
    }
}

#[test]
fn urdf_chain_matches_pinocchio() {
    compare_with_pinocchio("arm_chain");
    compare_with_pinocchio("arm_chain_gravity");
}

#[test]
fn urdf_tree_with_tip_matches_pinocchio() {
    compare_with_pinocchio("gripper_tree_hand");
    compare_with_pinocchio("gripper_tree_finger");
}

/// Wrong term caught by the Pinocchio suite: ignoring the merged tool mass changes M.
#[test]
fn pinocchio_suite_catches_wrong_model() {
    let text = std::fs::read_to_string("tests/fixtures/arm_chain.urdf").unwrap();
    let wrong = text.replace("<mass value=\"0.4\"/>", "<mass value=\"0.0\"/>");
    let model = Model::from_urdf_str(&wrong, "arm_chain.urdf", &LoadOptions::default())
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    let fx: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("tests/fixtures/arm_chain.json").unwrap())
            .unwrap();
    let s = &fx["samples"][0];
    let q: Vec<f64> = serde_json::from_value(s["q"].clone()).unwrap();
    let mut data = Data::new(&model);
    let m = crba(&model, &mut data, &q).clone();
    assert!(properties::relative_difference(&m, &json_matrix(&s["M"])) > 1e-6);
}

#[test]
fn urdf_tree_needs_tip_and_inertia() {
    let e = Model::load("tests/fixtures/gripper_tree.urdf")
        .unwrap_err()
        .to_string();
    assert!(e.contains("link hand") && e.contains("--tip"), "{e}");
    let e = Model::load_with(
        "tests/fixtures/gripper_tree.urdf",
        &LoadOptions {
            tip: Some("nope".into()),
            gravity: None,
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("unknown link `nope`"), "{e}");
    let text = std::fs::read_to_string("tests/fixtures/gripper_tree.urdf").unwrap();
    let no_inertia = text.replace("<mass value=\"1.5\"/>", "<mass value=\"0\"/>");
    let e = Model::from_urdf_str(
        &no_inertia,
        "g.urdf",
        &LoadOptions {
            tip: Some("hand".into()),
            gravity: None,
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("link l2") && e.contains("without inertial data"),
        "{e}"
    );
    let e = Model::from_urdf_str(
        "<robot name='x'><link name='a'/>",
        "bad.urdf",
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("bad.urdf: malformed URDF"), "{e}");
    // The default gravity is 9.81 along -z.
    let m = Model::load("tests/fixtures/arm_chain.urdf")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    assert_eq!(m.gravity, nalgebra::Vector3::new(0.0, 0.0, -9.81));
    assert_eq!(m.dof(), 4);
}

/// URDF models pass the structural checks too.
#[test]
fn urdf_models_pass_check() {
    let m = Model::load("tests/fixtures/arm_chain.urdf")
        .unwrap()
        .numeric(&BTreeMap::new())
        .unwrap();
    for r in properties::check_properties(&m, 20, 5) {
        assert!(r.passed(), "{}: {:e}", r.name, r.worst);
    }
}

// ---------------------------------------------------------------- one inertia validator

/// A one-link URDF whose moving link has mass 1 and the inertia entries of `i` at its
/// CoM (no offset or rotation, so the import keeps the entries bit for bit).
fn one_link_urdf(i: &nalgebra::Matrix3<f64>) -> String {
    format!(
        r#"<robot name="one">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="{:?}" ixy="{:?}" ixz="{:?}" iyy="{:?}" iyz="{:?}" izz="{:?}"/>
    </inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>"#,
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)]
    )
}

/// The same matrix as the six components of a TOML robot file.
fn one_link_toml(i: &nalgebra::Matrix3<f64>) -> String {
    one_link(
        "1",
        &format!(
            "{{ xx = {:?}, yy = {:?}, zz = {:?}, xy = {:?}, xz = {:?}, yz = {:?} }}",
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 2)]
        ),
    )
}

/// The verdict of each entry point on `i`: `Ok(())` or the error message.
fn verdicts(i: &nalgebra::Matrix3<f64>) -> [Result<(), String>; 3] {
    let library = dynbook::rigid_body::validate_inertia(i).map_err(|e| e.to_string());
    let toml = Model::from_toml_str(&one_link_toml(i), "x.toml")
        .map(|_| ())
        .map_err(|e| e.to_string());
    let urdf = Model::from_urdf_str(&one_link_urdf(i), "x.urdf", &LoadOptions::default())
        .map(|_| ())
        .map_err(|e| e.to_string());
    [library, toml, urdf]
}

/// Asserts that the TOML and URDF loaders accept `i` exactly when
/// `rigid_body::validate_inertia` does, and reject it with the library's rule.
fn same_verdict(i: &nalgebra::Matrix3<f64>) -> Result<(), TestCaseError> {
    let [library, toml, urdf] = verdicts(i);
    match &library {
        Ok(()) => {
            prop_assert!(toml.is_ok(), "{i}: library accepts, TOML says {toml:?}");
            prop_assert!(urdf.is_ok(), "{i}: library accepts, URDF says {urdf:?}");
        }
        Err(rule) => {
            let toml = toml.clone().unwrap_err();
            let urdf = urdf.clone().unwrap_err();
            prop_assert_eq!(&toml, &format!("x.toml: link 1: {rule}"));
            // URDF errors name the link by its name in the file (`arm`).
            prop_assert_eq!(&urdf, &format!("x.urdf: link arm: {rule}"));
        }
    }
    Ok(())
}

/// A symmetric matrix `R diag(a, b, c) Rᵀ` whose principal moments sit on either side
/// of each boundary of the physical set: one moment negative, zero or tiny (positive
/// definiteness), and the largest moment above, at or below `a + b` by relative
/// amounts from 1e-2 down to 1e-14 (the triangle inequality), including the band
/// 1e-12..1e-6 where the two validators of earlier versions disagreed.
fn boundary_inertia() -> impl Strategy<Value = nalgebra::Matrix3<f64>> {
    let offset = prop_oneof![
        Just(0.0),
        (-14i32..-1).prop_map(|k| 10f64.powi(k)),
        (-14i32..-1).prop_map(|k| -(10f64.powi(k))),
    ];
    let small = prop_oneof![Just(None), (-16i32..0).prop_map(Some), Just(Some(99))];
    (
        0.1..1.0f64,
        0.1..1.0f64,
        offset,
        small,
        proptest::array::uniform3(-1.0..1.0f64),
        -3.1..3.1f64,
    )
        .prop_filter_map(
            "rotation axis too short",
            |(a, b, offset, small, axis, angle)| {
                let axis = nalgebra::Vector3::from(axis);
                if axis.norm() < 0.1 {
                    return None;
                }
                let (first, second, third) = match small {
                    // A tiny, zero (k = 99 → 0) or negative moment 10^k relative.
                    Some(99) => (0.0, a, a),
                    Some(k) if k % 2 == 0 => (-(10f64.powi(k)) * a, a, b.max(a)),
                    Some(k) => (10f64.powi(k) * a, a, a),
                    None => (a, b, (a + b) * (1.0 + offset)),
                };
                let r = nalgebra::Rotation3::from_axis_angle(
                    &nalgebra::Unit::new_normalize(axis),
                    angle,
                );
                let d =
                    nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(first, second, third));
                let m = r.matrix() * d * r.matrix().transpose();
                // The files hold one value per product, so the matrix is symmetric.
                Some((m + m.transpose()) * 0.5)
            },
        )
}

proptest! {
    #![proptest_config(proptest_config::config("robot_model", 256))]

    /// One validator: the library, a TOML robot and a URDF robot accept or reject the
    /// same matrix, with the same rule.
    #[test]
    fn inertia_verdict_is_the_same_everywhere(i in boundary_inertia()) {
        same_verdict(&i)?;
    }
}

/// Matrices in the band where the old robot validator (tolerance 1e-12 of the largest
/// moment on the triangle inequality) and the rigid-body one (1e-6 of the trace)
/// disagreed, plus one clearly on each side; and the check above catches a loader
/// that applies its own rule.
#[test]
fn inertia_boundary_cases_agree() {
    let diag =
        |a: f64, b: f64, c: f64| nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(a, b, c));
    // 1e-8 of the trace above the triangle boundary: accepted everywhere now.
    let rounded = diag(1.0, 1.0, 2.0 * (1.0 + 1e-8));
    assert!(dynbook::rigid_body::validate_inertia(&rounded).is_ok());
    same_verdict(&rounded).unwrap();
    // Clearly broken: rejected everywhere with the triangle rule.
    let broken = diag(1.0, 1.0, 3.0);
    same_verdict(&broken).unwrap();
    assert!(
        verdicts(&broken)[1]
            .as_ref()
            .unwrap_err()
            .contains("triangle inequality")
    );
    // A loader with its own stricter rule (the old 1e-12 triangle check) is caught.
    let old_rule = |i: &nalgebra::Matrix3<f64>| {
        let e = i.symmetric_eigenvalues();
        let tol = 1e-12 * e.amax();
        (0..3).all(|k| e[k] + e[(k + 1) % 3] >= e[(k + 2) % 3] - tol)
    };
    let library = dynbook::rigid_body::validate_inertia(&rounded).is_ok();
    assert_ne!(old_rule(&rounded), library);
}
