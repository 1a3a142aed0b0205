//! The exact symbolic derivation: it agrees with independent numeric computations at
//! random points for random robots, reproduces the course notes' closed forms, and a
//! corrupted formula is caught by its checks.

use crate::common::proptest_config;

use crate::common::derive_strategies;

use std::collections::BTreeMap;

use dynbook::dynamics::{self, Data, NumericModel};
use dynbook::lagrange::{DeriveOptions, derive, facts, verify};
use dynbook::page::{CheckId, Outcome};
use dynbook::robot::Model;
use dynbook::robot_page;
use dynbook::symbolic::{Expr, Notation, Point, Syntax, is_skew_symmetric, is_symmetric, parse};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load(name: &str) -> Model {
    Model::load(root().join("robots").join(name)).unwrap()
}

fn expr(s: &str) -> Expr {
    parse(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

/// Relative error with the scale `1 + |a| + |b|`: both sides are sums of a few hundred
/// rounded products at most, so 1e-9 is loose for agreement and tight for any error.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs() + b.abs())
}

proptest! {
    #![proptest_config(proptest_config::config("lagrange", 24))]

    /// Symbolic M, g, c, C_k evaluated at random points with random parameter values equal
    /// independent numeric computations: M by CRBA and by the f64 definition, g by central
    /// differences of the potential energy, c by Newton–Euler (RNEA with q̈ = 0 minus g),
    /// C_k by central differences of the numeric M.
    #[test]
    fn symbolic_model_equals_numeric_at_random_points(
        model in derive_strategies::symbolic_robot(1..=4),
        seed in any::<u64>(),
    ) {
        let derived = derive(&model, DeriveOptions { points: 2, seed, ..Default::default() });
        prop_assert!(derived.is_ok(), "{:?}", derived.err());
        let d = derived.unwrap().data;
        let n = d.n;
        prop_assert!(is_symmetric(&d.m));
        prop_assert!(d.christoffel.iter().all(is_symmetric));
        prop_assert!(is_skew_symmetric(&(&d.mdot - &d.s * Expr::int(2))));

        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
        let mut values = BTreeMap::new();
        for s in model.symbols() {
            values.insert(s, rng.random_range(0.2..1.5));
        }
        let nm = NumericModel::from_model(&model, &values).unwrap();
        let mut data = Data::new(&nm);
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let mut point = Point::new(&q, &qd, &vec![0.0; n]);
        for (k, v) in &values {
            point = point.with_param(k, *v);
        }
        let ev = |e: &Expr| e.eval(&point).unwrap();

        let m_crba = dynamics::crba(&nm, &mut data, &q).clone();
        let chain = dynamics::chain_values(&nm, &q).unwrap();
        let m_def = dynamics::inertia_matrix_definition(&chain);
        for i in 0..n {
            for j in 0..n {
                let s = ev(&d.m[(i, j)]);
                prop_assert!(close(s, m_crba[(i, j)], 1e-9), "m{}{}: {s} vs CRBA {}", i + 1, j + 1, m_crba[(i, j)]);
                prop_assert!(close(s, m_def[(i, j)], 1e-9), "m{}{}: {s} vs definition {}", i + 1, j + 1, m_def[(i, j)]);
            }
        }
        // Central differences: error O(h²)·|f'''| ≈ 1e-10 with h = 1e-5, plus round-off
        // ε·|f|/h ≈ 1e-11; the tolerance 1e-6 (relative) leaves margin on both.
        let h = 1e-5;
        for k in 0..n {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += h;
            qm[k] -= h;
            let up = dynamics::gravitational_energy(&nm, &mut data, &qp);
            let um = dynamics::gravitational_energy(&nm, &mut data, &qm);
            let fd = (up - um) / (2.0 * h);
            prop_assert!(close(ev(&d.g[k]), fd, 1e-6), "g{}: {} vs FD {fd}", k + 1, ev(&d.g[k]));
        }
        let g_num = dynamics::gravity(&nm, &mut data, &q).clone();
        let rnea = dynamics::rnea(&nm, &mut data, &q, &qd, &vec![0.0; n]).clone();
        for k in 0..n {
            let c_ne = rnea[k] - g_num[k];
            prop_assert!(close(ev(&d.c[k]), c_ne, 1e-9), "c{}: {} vs Newton–Euler {c_ne}", k + 1, ev(&d.c[k]));
        }
        let dm: Vec<DMatrix<f64>> = (0..n).map(|k| {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += h;
            qm[k] -= h;
            let mp = dynamics::crba(&nm, &mut data, &qp).clone();
            let mm = dynamics::crba(&nm, &mut data, &qm).clone();
            (mp - mm) / (2.0 * h)
        }).collect();
        for k in 0..n {
            for i in 0..n {
                for j in 0..n {
                    let fd = 0.5 * (dm[j][(k, i)] + dm[i][(k, j)] - dm[k][(i, j)]);
                    let s = ev(&d.christoffel[k][(i, j)]);
                    prop_assert!(close(s, fd, 1e-6), "c_{}{}{}: {s} vs FD {fd}", k + 1, i + 1, j + 1);
                }
            }
        }
    }
}

/// The PR robot comes out exactly as in the course notes.
#[test]
fn pr_robot_matches_the_course_notes() {
    let d = derive(&load("pr.toml"), DeriveOptions::default())
        .unwrap()
        .data;
    assert_eq!(d.m[(0, 0)], expr("m1 + m2"));
    assert_eq!(d.m[(0, 1)], expr("-m2*d_c2*sin(q2)"));
    assert_eq!(d.m[(1, 0)], expr("-m2*d_c2*sin(q2)"));
    assert_eq!(d.m[(1, 1)], expr("I_c2zz + m2*d_c2^2"));
    assert_eq!(d.c[0], expr("-m2*d_c2*cos(q2)*qd2^2"));
    assert!(d.c[1].is_zero());
    assert!(d.g.iter().all(Expr::is_zero));
    // C_1 = [[0, 0], [0, −m2 d_c2 cos q2]], C_2 = 0 (the notes' computation).
    assert_eq!(d.christoffel[0][(1, 1)], expr("-m2*d_c2*cos(q2)"));
    assert!(d.christoffel[1].iter().all(Expr::is_zero));
    // Snapshot of the LaTeX, written from the notes: M and c.
    assert_eq!(d.m[(0, 0)].to_latex(), "m_1 + m_2");
    assert_eq!(d.m[(0, 1)].to_latex(), "-m_2 d_{c2} s_2");
    assert_eq!(d.m[(1, 1)].to_latex(), "I_{c2,zz} + m_2 d_{c2}^2");
    assert_eq!(d.c[0].to_latex(), "-m_2 d_{c2} c_2 \\dot q_2^2");
}

/// The planar 2R arm: the textbook form, and LaTeX no longer than it.
#[test]
fn planar_2r_matches_the_textbook() {
    let d = derive(&load("rr_planar.toml"), DeriveOptions::default())
        .unwrap()
        .data;
    let m11 = "I_c1zz + m1*d_c1^2 + I_c2zz + m2*(l1^2 + d_c2^2 + 2*l1*d_c2*cos(q2))";
    let m12 = "I_c2zz + m2*(d_c2^2 + l1*d_c2*cos(q2))";
    let m22 = "I_c2zz + m2*d_c2^2";
    assert_eq!(d.m[(0, 0)], expr(m11));
    assert_eq!(d.m[(0, 1)], expr(m12));
    assert_eq!(d.m[(1, 1)], expr(m22));
    assert_eq!(d.c[0], expr("-m2*l1*d_c2*sin(q2)*(2*qd1*qd2 + qd2^2)"));
    assert_eq!(d.c[1], expr("m2*l1*d_c2*sin(q2)*qd1^2"));
    assert_eq!(
        d.g[0],
        expr("g0*(m1*d_c1 + m2*l1)*cos(q1) + m2*g0*d_c2*cos(q1+q2)")
    );
    assert_eq!(d.g[1], expr("m2*g0*d_c2*cos(q1+q2)"));
    // The textbook LaTeX of m_11, written by hand.
    let textbook = "I_{c1,zz} + m_1 d_{c1}^2 + I_{c2,zz} + m_2 \\left(l_1^2 + d_{c2}^2 + 2 l_1 d_{c2} c_2\\right)";
    assert!(
        d.m[(0, 0)].to_latex().len() <= textbook.len(),
        "{}",
        d.m[(0, 0)].to_latex()
    );
    assert_eq!(d.m[(1, 1)].to_latex(), "I_{c2,zz} + m_2 d_{c2}^2");
    assert_eq!(d.g[1].to_latex(), "m_2 g_0 d_{c2} c_{12}");
}

/// The planar 3R arm: the textbook m_11 and no longer LaTeX than it.
#[test]
fn planar_3r_is_as_short_as_the_textbook() {
    let d = derive(&load("rrr_planar.toml"), DeriveOptions::default())
        .unwrap()
        .data;
    let m11 = "I_c1zz + I_c2zz + I_c3zz + m1*d_c1^2 + m2*(l1^2 + d_c2^2 + 2*l1*d_c2*cos(q2)) \
               + m3*(l1^2 + l2^2 + d_c3^2 + 2*l1*l2*cos(q2) + 2*l1*d_c3*cos(q2+q3) + 2*l2*d_c3*cos(q3))";
    assert_eq!(d.m[(0, 0)], expr(m11));
    let textbook = "I_{c1,zz} + I_{c2,zz} + I_{c3,zz} + m_1 d_{c1}^2 + m_2 \\left(l_1^2 + d_{c2}^2 + 2 l_1 d_{c2} c_2\\right) + m_3 \\left(l_1^2 + l_2^2 + d_{c3}^2 + 2 l_1 l_2 c_2 + 2 l_1 d_{c3} c_{23} + 2 l_2 d_{c3} c_3\\right)";
    assert!(
        d.m[(0, 0)].to_latex().len() <= textbook.len(),
        "{}",
        d.m[(0, 0)].to_latex()
    );
    assert_eq!(d.m[(2, 2)], expr("I_c3zz + m3*d_c3^2"));
}

/// The actuated pendulum of the course notes: I = I_l + m d² + I_m n_r², gravity
/// m g0 d sin θ, friction b_l + b_m n_r², and the tip force l cos θ F_x.
#[test]
fn pendulum_matches_the_course_notes() {
    let d = derive(&load("pendulum.toml"), DeriveOptions::default())
        .unwrap()
        .data;
    assert_eq!(d.m[(0, 0)], expr("I_l + m*d^2 + I_m*n_r^2"));
    assert_eq!(d.g[0], expr("m*g0*d*sin(q1)"));
    assert!(d.c[0].is_zero());
    assert_eq!(d.damping[0].clone().unwrap(), expr("b_l + b_m*n_r^2"));
    let tip = d.tip_torque.clone().unwrap();
    assert_eq!(tip[0], expr("l*cos(q1)*F_x"));
}

/// Every exact check must be able to fail: a wrong sign in one Christoffel symbol breaks
/// c = S q̇ or the numeric agreement; a wrong S breaks the skew-symmetry.
#[test]
fn a_corrupted_step_is_caught() {
    let model = load("rr_planar.toml");
    let good = derive(&model, DeriveOptions::default()).unwrap().data;
    assert!(verify::exact_checks(&good, "rr", &[]).is_ok());
    assert!(verify::numeric_checks(&model, &good, false, 3, 7).is_ok());

    let mut bad = good.clone();
    let v = bad.christoffel[0][(1, 1)].clone();
    bad.christoffel[0][(1, 1)] = -v;
    let err = verify::numeric_checks(&model, &bad, false, 3, 7).unwrap_err();
    assert!(err.to_string().contains("C_k"), "{err}");

    let mut bad = good.clone();
    bad.s[(0, 1)] = &bad.s[(0, 1)] * Expr::int(2);
    let err = verify::exact_checks(&bad, "rr", &[]).unwrap_err();
    assert!(err.to_string().contains("check failed"), "{err}");

    let mut bad = good.clone();
    bad.m[(0, 0)] = &bad.m[(0, 0)] + Expr::param("m2");
    assert!(verify::numeric_checks(&model, &bad, false, 3, 7).is_err());
    assert!(
        verify::exact_checks(&bad, "rr", &[]).is_err(),
        "T no longer equals ½ q̇ᵀMq̇"
    );

    let mut bad = good;
    bad.g[1] = -bad.g[1].clone();
    assert!(verify::numeric_checks(&model, &bad, false, 3, 7).is_err());
}

/// A time derivative that does not exist fails its check instead of reading as 0: the
/// pendulum's M is constant (Ṁ = 0), so an m_11 carrying an acceleration q̈_1 (with T
/// changed to match, so the earlier checks still hold) passed the Ṁ check when the failed
/// derivative was taken as 0.
#[test]
fn a_failed_time_derivative_fails_the_check() {
    let model = load("pendulum.toml");
    let good = derive(&model, DeriveOptions::default()).unwrap().data;
    assert!(good.mdot[(0, 0)].is_zero());
    let mut bad = good.clone();
    let extra = Expr::qdd(1) * Expr::param("m");
    bad.m[(0, 0)] = &bad.m[(0, 0)] + &extra;
    let dt = Expr::ratio(1, 2) * Expr::qd(1).pow(2) * extra;
    bad.links[0].kinetic = &bad.links[0].kinetic + &dt;
    bad.t = &bad.t + &dt;
    let err = verify::exact_checks(&bad, "pendulum.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("pendulum.toml: check failed: the time derivative of m_11"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}

/// The Euler–Lagrange, vector-format, energy and S' energy steps are each caught by their
/// own check when their formula is wrong.
#[test]
fn each_new_step_is_caught() {
    let model = load("rr_planar.toml");
    let good = derive(&model, DeriveOptions::default()).unwrap().data;
    let fails_with = |bad: &dynbook::lagrange::SymbolicData, what: &str| {
        let err = verify::exact_checks(bad, "rr", &[])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(what),
            "expected a failure of {what}, got {err}"
        );
    };
    let qd = |i| Expr::qd(i);

    // ∂L/∂q_2 with a wrong velocity term.
    let mut bad = good.clone();
    bad.euler_lagrange[1].dl_dq = &bad.euler_lagrange[1].dl_dq + qd(1) * qd(2);
    fails_with(&bad, "\\partial L");

    // d/dt(∂L/∂q̇_1) with the q̈ term of the other joint dropped.
    let mut bad = good.clone();
    let el = &bad.euler_lagrange[0];
    bad.euler_lagrange[0].ddt_dl_dqd = &el.ddt_dl_dqd - &good.m[(0, 1)] * Expr::qdd(2);
    fails_with(&bad, "\\partial L");

    // The appendix's S_v with one entry doubled.
    let mut bad = good.clone();
    bad.s_vector[(0, 1)] = &bad.s_vector[(0, 1)] * Expr::int(2);
    fails_with(&bad, "S_v");

    // A potential energy whose gradient is not g: the energy balance fails.
    let mut bad = good.clone();
    bad.u = &bad.u + Expr::param("m2") * Expr::param("l1") * expr("cos(q1)");
    fails_with(&bad, "\\dot E");

    // S' plus a matrix with a non-zero quadratic form breaks q̇ᵀ(Ṁ − 2S')q̇ = 0.
    let mut bad = good.clone();
    let mut s_alt = bad.s_alt.clone().unwrap();
    s_alt[(0, 0)] = &s_alt[(0, 0)] + qd(1);
    bad.s_alt = Some(s_alt);
    fails_with(&bad, "2S')\\dot q = 0");
}

/// `--numeric` substitutes the file's values exactly: the result has no parameters left
/// and equals the symbolic result with the values substituted.
#[test]
fn numeric_mode_substitutes_exact_values() {
    let model = load("rr_planar.toml");
    let sym = derive(&model, DeriveOptions::default()).unwrap().data;
    let num = derive(
        &model,
        DeriveOptions {
            numeric: true,
            ..Default::default()
        },
    )
    .unwrap()
    .data;
    let mut e = sym.m[(0, 0)].clone();
    for (name, p) in &model.values {
        let v = Expr::from_decimal_str(&p.to_string()).unwrap();
        e = e.subs(name, &v);
    }
    assert_eq!(e, num.m[(0, 0)]);
    assert!(num.m.iter().all(|e| {
        e.symbols()
            .iter()
            .all(|s| !matches!(s, dynbook::symbolic::Symbol::Param(_)))
    }));
}

/// Every shipped DH robot derives, and its verification ran both kinds of checks.
#[test]
fn every_shipped_robot_derives() {
    for f in [
        "pendulum.toml",
        "pr.toml",
        "rr_planar.toml",
        "rrr_planar.toml",
        "rp_planar.toml",
        "anthropomorphic.toml",
        "scara.toml",
        "cylindrical.toml",
        "puma560.toml",
        "panda.toml",
    ] {
        let d = derive(
            &load(f),
            DeriveOptions {
                points: 2,
                ..Default::default()
            },
        )
        .unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(
            d.verification
                .checks
                .iter()
                .any(|c| c.outcome == Outcome::Exact),
            "{f}"
        );
        assert!(
            d.verification
                .checks
                .iter()
                .any(|c| matches!(c.outcome, Outcome::Numeric { points: 2, .. })),
            "{f}"
        );
        // Every check of the derivation is shown on the robot page, none twice.
        let page = robot_page::page(&load(f), &d);
        let mut shown: Vec<CheckId> = page.shown_checks().collect();
        shown.sort();
        let mut made: Vec<CheckId> = d.verification.checks.iter().map(|c| c.id).collect();
        made.sort();
        assert_eq!(shown, made, "{f}");
        assert!(
            page.sections
                .iter()
                .all(|s| s.title.source() != "Further checks"),
            "{f}: a check fell back to the catch-all step"
        );
    }
}

proptest! {
    #![proptest_config(proptest_config::config("lagrange", 16))]

    /// Q3 is decided by M⁻¹: on random robots with N ≤ 4 (file values as in the page),
    /// "never" means the numeric (M⁻¹)_ji vanishes at random configurations, "always"
    /// and "varies" that it does not vanish there, and every reported zero angle makes
    /// the numeric entry vanish.
    #[test]
    fn q3_agrees_with_the_numeric_inverse(model in derive_strategies::symbolic_robot(2..=4)) {
        let d = derive(&model, DeriveOptions { points: 1, ..Default::default() }).unwrap().data;
        let values = model.symbol_values(&BTreeMap::new()).unwrap_or_default();
        let all: Vec<&Expr> = d.m.iter().collect();
        let base = facts::point_for(&values, &all, d.n);
        let inverse_at = |q: &[f64]| -> DMatrix<f64> {
            let mut p = base.clone();
            p.q = q.to_vec();
            let m = DMatrix::from_fn(d.n, d.n, |r, c| d.m[(r, c)].eval(&p).unwrap());
            m.try_inverse().expect("M is invertible")
        };
        let configs: Vec<Vec<f64>> = (0..6)
            .map(|s| (0..d.n).map(|k| -2.9 + 1.1 * s as f64 + 0.37 * k as f64).collect())
            .collect();
        for cp in facts::couplings(&d, &values) {
            let (i, j) = (cp.from, cp.to);
            for q in &configs {
                let inv = inverse_at(q);
                let scale = inv.iter().fold(0.0f64, |s, v| s.max(v.abs()));
                // Rounding of a 4×4 inverse of O(1) entries: far below 1e-9 of its size.
                let zero = inv[(j, i)].abs() <= 1e-9 * scale;
                match &cp.kind {
                    facts::CouplingKind::Never => prop_assert!(zero, "({j},{i}) = {}", inv[(j, i)]),
                    facts::CouplingKind::Always => prop_assert!(!zero),
                    _ => {}
                }
            }
            if let facts::CouplingKind::VanishesAt { joint, angles } = &cp.kind {
                for a in angles {
                    let mut q = configs[1].clone();
                    q[*joint] = *a;
                    let inv = inverse_at(&q);
                    let scale = inv.iter().fold(0.0f64, |s, v| s.max(v.abs()));
                    prop_assert!(inv[(j, i)].abs() <= 1e-8 * scale);
                }
            }
        }
    }
}

/// For N ≥ 3 a zero m_ij does not decouple joints: on the planar RRR the old answer
/// (m_23 = 0 at some q_3 removes the coupling) is false, since (M⁻¹)_32 is not zero there.
#[test]
fn q3_does_not_read_the_coupling_off_m() {
    let model = load("rrr_planar.toml");
    let d = derive(&model, DeriveOptions::default()).unwrap().data;
    let values = model.symbol_values(&BTreeMap::new()).unwrap_or_default();
    let cp = facts::couplings(&d, &values);
    let c32 = cp.iter().find(|c| (c.from, c.to) == (1, 2)).unwrap();
    assert!(
        !matches!(c32.kind, facts::CouplingKind::Never),
        "{:?}",
        c32.kind
    );
    // And the page no longer claims that a zero of m_23 removes the coupling.
    let page = dynbook::page::render(
        &robot_page::page(&model, &derive(&model, DeriveOptions::default()).unwrap()),
        dynbook::page::Format::Md,
        true,
    )
    .unwrap();
    assert!(!page.contains("$m_{23}$ vanishes only at"), "old Q3 answer");
    assert!(page.contains("(M^{-1})_{32}"));
}

/// A point mass on the axis of a revolute joint (no inertia about it) makes M singular:
/// an error naming the configuration, not a page claiming M ≻ 0.
#[test]
fn a_singular_inertia_matrix_is_an_error() {
    let text = r#"name = "mass on the axis"
gravity = [0, 0, 0]

[[joints]]
name = "q1"
kind = "revolute"

[[links]]
name = "bead"
mass = 1
com = [0, 0, 0]
inertia = { shape = "point" }
"#;
    let model = Model::from_toml_str(text, "bead.toml").unwrap();
    let err = derive(&model, DeriveOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("singular"), "{err}");
    assert!(err.contains("q = "), "{err}");
    // The page is built beside the checks, from data that has not passed them yet: on
    // the singular model that build must not fail first, and the error is the same.
    let beside = robot_page::derive_page(&model, DeriveOptions::default())
        .unwrap_err()
        .to_string();
    assert_eq!(beside, err);
}

/// A robot file may name its joint variables: `pendulum.toml` calls its joint `theta`,
/// so the page writes θ, θ̇, θ̈, cos θ and sin θ throughout and never q_1.
#[test]
fn the_pendulum_page_is_written_in_theta() {
    let model = load("pendulum.toml");
    assert_eq!(model.joint_variables(), vec![Some("\\theta".to_owned())]);
    let d = derive(&model, DeriveOptions::default()).unwrap();
    let md = dynbook::page::render(
        &robot_page::page(&model, &d),
        dynbook::page::Format::Md,
        true,
    )
    .unwrap();
    for absent in ["q_1", "q_{1}", "s_1", "c_1^"] {
        assert!(!md.contains(absent), "{absent} on the pendulum page");
    }
    for present in [
        "\\ddot{\\theta}",
        "\\dot{\\theta}",
        "\\sin \\theta",
        "\\cos \\theta",
    ] {
        assert!(md.contains(present), "{present} missing");
    }
    // Named printing is a display pass: powers of a named cosine read cos² θ, and a
    // sine or cosine goes last (`\cos \theta \dot{\theta}` would read as cos(θθ̇)).
    let e = expr("cos(q1)^2*qd1");
    assert_eq!(
        e.printed(
            Syntax::Latex,
            &Notation::exact().with_joints(vec![Some("\\theta".to_owned())])
        )
        .text,
        "\\dot{\\theta} \\cos^{2} \\theta"
    );
    for bad in ["\\theta \\dot", "\\theta \\ddot"] {
        assert!(
            !md.contains(bad),
            "{bad}: an angle read into the next factor"
        );
    }
    // The notes' forms: one motor torque τ_m, the motor-side friction b_l/n_r² + b_m,
    // the inertia I; the single factorization is c_111 θ̇, never c_1 divided by θ̇.
    assert!(!md.contains("\\tau_{m1}"), "one motor is τ_m");
    assert!(md.contains("\\left(\\frac{b_l}{n_r^2} + b_m\\right)\\dot\\theta_m"));
    assert!(md.contains("\\frac{I}{n_r^2}\\,\\ddot\\theta_m"));
    assert!(md.contains("S = s_{11} = c_{111}") && !md.contains("c_1 /"));
    // A numeric page without a tip force shows no zero term.
    let numeric = dynbook::page::render(
        &robot_page::page(
            &model,
            &derive(
                &model,
                DeriveOptions {
                    numeric: true,
                    ..Default::default()
                },
            )
            .unwrap(),
        ),
        dynbook::page::Format::Md,
        true,
    )
    .unwrap();
    assert!(!numeric.contains("\\left(0\\right)") && !numeric.contains("+ 0\n"));
    // A file whose joints are labels (q1, q2) keeps q_i.
    assert_eq!(load("pr.toml").joint_variables(), vec![None, None]);
}

proptest! {
    #![proptest_config(proptest_config::config("lagrange", 12))]

    /// Q5's extremes against an independent dense search: for every diagonal entry of M
    /// that depends on one or two revolute joints, the reported maximum and minimum are
    /// attained at the reported configurations and no point of a denser, shifted grid
    /// does better (beyond rounding and the grid's resolution).
    #[test]
    fn q5_extremes_agree_with_a_dense_grid(model in derive_strategies::symbolic_robot(2..=4)) {
        let d = derive(&model, DeriveOptions { points: 1, ..Default::default() }).unwrap().data;
        let values = model.symbol_values(&BTreeMap::new()).unwrap_or_default();
        let all: Vec<&Expr> = d.m.iter().collect();
        let base = facts::point_for(&values, &all, d.n);
        for k in 0..d.n {
            let e = &d.m[(k, k)];
            let deps: Vec<usize> = verify::joint_dependencies(e).into_iter().map(|j| j as usize - 1).collect();
            if deps.is_empty() || deps.len() > 2 || !deps.iter().all(|&j| facts::is_revolute(&d, j)) {
                continue;
            }
            let x = facts::entry_extremes(e, &base, &deps, false).unwrap();
            let at = |angles: &[f64]| {
                let mut p = base.clone();
                for (&j, &a) in deps.iter().zip(angles) {
                    p.q[j] = a;
                }
                e.eval(&p).unwrap()
            };
            let scale = 1.0 + x.max.abs().max(x.min.abs());
            for a in &x.argmax {
                prop_assert!((at(a) - x.max).abs() <= 1e-9 * scale);
            }
            for a in &x.argmin {
                prop_assert!((at(a) - x.min).abs() <= 1e-9 * scale);
            }
            prop_assert!(!x.argmax.is_empty() && !x.argmin.is_empty());
            // A dense grid offset from the search's own: an entry of M is a trigonometric
            // polynomial of degree ≤ 2 in each angle, so between grid points it can
            // exceed its sampled maximum by at most ~ (second derivative) · h²; with
            // h = 2π/997 that is below 1e-4 of its size.
            let steps = if deps.len() == 1 { 997 } else { 151 };
            let h = 2.0 * std::f64::consts::PI / steps as f64;
            let mut dense_max = f64::NEG_INFINITY;
            let mut dense_min = f64::INFINITY;
            let total = if deps.len() == 1 { steps } else { steps * steps };
            for idx in 0..total {
                let a: Vec<f64> = if deps.len() == 1 {
                    vec![0.123 + h * idx as f64]
                } else {
                    vec![0.123 + h * (idx % steps) as f64, 0.321 + h * (idx / steps) as f64]
                };
                let v = at(&a);
                dense_max = dense_max.max(v);
                dense_min = dense_min.min(v);
            }
            let slack = if deps.len() == 1 { 1e-6 } else { 1e-4 };
            prop_assert!(dense_max <= x.max + slack * scale, "max {} < dense {}", x.max, dense_max);
            prop_assert!(dense_min >= x.min - slack * scale, "min {} > dense {}", x.min, dense_min);
        }
    }
}

/// The PR robot's intermediate vectors are the notes' own, term by term: with the file's
/// `base_rotation` the rail is x_0 and the plane of motion is (x_0, y_0), so
/// p_c1 = (q_1 − d_c1, 0, 0), p_c2 = (q_1 + d_c2 c_2, d_c2 s_2, 0), v_c2 and ω_2 = (0, 0, q̇_2),
/// T_1 = ½ m_1 q̇_1², T_2 = ½ m_2 (q̇_1² + d_c2² q̇_2² − 2 d_c2 s_2 q̇_1 q̇_2) + ½ I_c2,zz q̇_2².
/// Every expected value below is typed from the notes, not produced by the code.
#[test]
fn pr_robot_vectors_are_the_notes_vectors() {
    let d = derive(&load("pr.toml"), DeriveOptions::default())
        .unwrap()
        .data;
    let v = |e: &[&str; 3]| e.map(expr);
    let got = |x: &nalgebra::Vector3<Expr>| [x[0].clone(), x[1].clone(), x[2].clone()];
    assert_eq!(got(&d.links[0].r_c), v(&["q1 - d_c1", "0", "0"]));
    assert_eq!(got(&d.links[0].v_c), v(&["qd1", "0", "0"]));
    assert_eq!(got(&d.links[0].omega), v(&["0", "0", "0"]));
    assert_eq!(
        got(&d.links[1].r_c),
        v(&["q1 + d_c2*cos(q2)", "d_c2*sin(q2)", "0"])
    );
    assert_eq!(
        got(&d.links[1].v_c),
        v(&["qd1 - d_c2*sin(q2)*qd2", "d_c2*cos(q2)*qd2", "0"])
    );
    assert_eq!(got(&d.links[1].omega), v(&["0", "0", "qd2"]));
    assert_eq!(d.links[0].kinetic, expr("m1*qd1^2/2"));
    assert_eq!(
        d.links[1].kinetic,
        expr("m2*(qd1^2 + d_c2^2*qd2^2 - 2*d_c2*sin(q2)*qd1*qd2)/2 + I_c2zz*qd2^2/2")
    );
    // ∂M_1/∂q and ∂M_2/∂q of the notes' C_k construction (M_k is the k-th column).
    assert_eq!(d.dm[1][(0, 1)], expr("-m2*d_c2*cos(q2)"));
    assert!(d.dm[0].iter().all(Expr::is_zero));
}

fn pr_with_base(rows: &str) -> Result<Model, String> {
    let text = std::fs::read_to_string(root().join("robots/pr.toml")).unwrap();
    let text = text.replace(
        "base_rotation = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]",
        &format!("base_rotation = {rows}"),
    );
    Model::from_toml_str(&text, "pr.toml").map_err(|e| e.to_string())
}

/// A base rotation that is not a signed permutation with determinant +1 is refused with a
/// one-line error naming the file, the item and the rule.
#[test]
fn a_bad_base_rotation_is_refused() {
    for (rows, rule) in [
        ("[[1, 0], [0, 1]]", "three rows of three integers"),
        (
            "[[2, 0, 0], [0, 1, 0], [0, 0, 1]]",
            "three rows of three integers",
        ),
        (
            "[[0.5, 0, 0], [0, 1, 0], [0, 0, 1]]",
            "three rows of three integers",
        ),
        (
            "[[1, 1, 0], [0, 1, 0], [0, 0, 1]]",
            "exactly one non-zero entry",
        ),
        (
            "[[1, 0, 0], [1, 0, 0], [0, 0, 1]]",
            "exactly one non-zero entry",
        ),
        ("[[-1, 0, 0], [0, 1, 0], [0, 0, 1]]", "determinant -1"),
    ] {
        let err = pr_with_base(rows).expect_err(rows);
        assert!(err.contains("pr.toml"), "{err}");
        assert!(err.contains("base_rotation"), "{err}");
        assert!(err.contains(rule), "{rows}: {err}");
        assert!(!err.contains('\n'), "{err}");
    }
    assert!(pr_with_base("[[0, 1, 0], [0, 0, 1], [1, 0, 0]]").is_ok());
}

fn negated(p: &dynbook::robot::Param) -> dynbook::robot::Param {
    use dynbook::robot::Param;
    match p {
        Param::Symbol { name, negated } => Param::Symbol {
            name: name.clone(),
            negated: !negated,
        },
        Param::Number { value, .. } => Param::number(-value),
        Param::Pi { num, den } => Param::Pi {
            num: -num,
            den: *den,
        },
    }
}

/// The 24 proper signed permutation matrices (the rotations a `base_rotation` may give).
fn base_rotations() -> Vec<[[i8; 3]; 3]> {
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut out = Vec::new();
    for p in perms {
        for signs in 0..8u8 {
            let mut r = [[0i8; 3]; 3];
            for i in 0..3 {
                r[i][p[i]] = if signs >> i & 1 == 1 { -1 } else { 1 };
            }
            let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j] as f64);
            if m.determinant() > 0.0 {
                out.push(r);
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(proptest_config::config("lagrange_base", 16))]

    /// Turning the base frame by any of the 24 base rotations, with gravity turned with it
    /// (g_W = R g_0), changes no entry of M, c or g: exact equality, and every vector of the
    /// kinematics is the rotated one (r_W = R r_0, ω_W = R ω_0). An independent check of the
    /// numeric side is derive's own verification, which compares the rotated symbolic model
    /// with the frame-0 numeric algorithms at random points.
    #[test]
    fn a_base_rotation_changes_vectors_not_the_model(
        model in derive_strategies::symbolic_robot(1..=3),
        which in 0usize..24,
    ) {
        let r = base_rotations()[which];
        let plain = derive(&model, DeriveOptions::default()).unwrap().data;
        let mut turned = model.clone();
        turned.base_rotation = Some(r);
        // Gravity in the strategies is numeric or a symbol times a sign: g_W = R g_0 by
        // picking and negating entries (R is a signed permutation).
        let g0 = &model.gravity;
        turned.gravity = std::array::from_fn(|i| {
            let j = (0..3).find(|&j| r[i][j] != 0).unwrap();
            if r[i][j] > 0 { g0[j].clone() } else { negated(&g0[j]) }
        });
        let t = derive(&turned, DeriveOptions::default()).unwrap().data;
        prop_assert_eq!(&t.m, &plain.m);
        prop_assert_eq!(&t.c, &plain.c);
        prop_assert_eq!(&t.g, &plain.g);
        let rm = nalgebra::Matrix3::from_fn(|i, j| Expr::int(r[i][j] as i64));
        for (a, b) in t.links.iter().zip(&plain.links) {
            prop_assert_eq!(&a.r_c, &(&rm * &b.r_c));
            prop_assert_eq!(&a.omega, &(&rm * &b.omega));
        }
    }
}

/// The property above can fail: a base rotation applied to the vectors but not to gravity
/// changes g(q) for a robot that gravity acts on (the 2R arm in a vertical plane).
#[test]
fn a_base_rotation_without_turned_gravity_changes_g() {
    let model = load("rr_planar.toml");
    let plain = derive(&model, DeriveOptions::default()).unwrap().data;
    let mut turned = model.clone();
    turned.base_rotation = Some([[0, 0, 1], [1, 0, 0], [0, 1, 0]]);
    let t = derive(&turned, DeriveOptions::default()).unwrap().data;
    assert_eq!(t.m, plain.m);
    assert_ne!(t.g, plain.g);
}

/// The exact single-harmonic decomposition behind the symbolic Q5, on forms typed by hand:
/// the first harmonic, the second written with c², and a mix that has no such form.
#[test]
fn single_harmonic_decomposes_typed_forms() {
    let hm = facts::single_harmonic(&expr("a1 + 2*m2*l1*d_c2*cos(q2) - b1*sin(q2)"), 1).unwrap();
    assert_eq!((hm.joint, hm.order), (1, 1));
    assert_eq!(hm.a, expr("a1"));
    assert_eq!(hm.b, expr("2*m2*l1*d_c2"));
    assert_eq!(hm.c, expr("-b1"));
    // A + B c² = (A + B/2) + (B/2) cos 2q.
    let hm = facts::single_harmonic(&expr("A1 + B1*cos(q3)^2"), 2).unwrap();
    assert_eq!(hm.order, 2);
    assert_eq!(hm.a, expr("A1 + B1/2"));
    assert_eq!(hm.b, expr("B1/2"));
    assert!(hm.c.is_zero());
    // s c = ½ sin 2q.
    let hm = facts::single_harmonic(&expr("sin(q1)*cos(q1)"), 0).unwrap();
    assert_eq!((hm.order, hm.b.is_zero()), (2, true));
    assert_eq!(hm.c, expr("1/2"));
    // Two harmonics at once, or none at all.
    assert!(facts::single_harmonic(&expr("cos(q1) + cos(q1)^2"), 0).is_none());
    assert!(facts::single_harmonic(&expr("m1"), 0).is_none());
}

proptest! {
    #![proptest_config(proptest_config::config("lagrange_q5_exact", 24))]

    /// The closed-form extremes of every single-harmonic diagonal entry (or coupling) of M
    /// on random robots: the reported values are attained at every reported configuration
    /// and a dense shifted grid (997 points) never does better, beyond the grid's
    /// resolution (an entry of degree ≤ 2 in the angle exceeds its samples by at most
    /// ~ e''·h²/8 < 1e-5 of its scale for h = 2π/997).
    #[test]
    fn q5_closed_form_extremes_agree_with_a_dense_grid(
        model in derive_strategies::symbolic_robot(2..=4),
    ) {
        let d = derive(&model, DeriveOptions { points: 1, ..Default::default() }).unwrap().data;
        let values = model.symbol_values(&BTreeMap::new()).unwrap_or_default();
        let all: Vec<&Expr> = d.m.iter().collect();
        let base = facts::point_for(&values, &all, d.n);
        for e in d.m.iter() {
            let deps: Vec<usize> = verify::joint_dependencies(e).into_iter().map(|j| j as usize - 1).collect();
            let [j] = deps.as_slice() else { continue };
            if !facts::is_revolute(&d, *j) {
                continue;
            }
            let Some(hm) = facts::single_harmonic(e, *j) else { continue };
            for abs in [false, true] {
                let Some(x) = facts::harmonic_extremes(&hm, &base, abs) else { continue };
                prop_assert!(dense_grid_confirms(e, &base, *j, abs, &x));
            }
        }
    }
}

/// True when the extremes `x` = (max, argmax, min, argmin) of `e` (or |e|) over joint `j`
/// are attained where stated and not beaten on a dense grid.
fn dense_grid_confirms(
    e: &Expr,
    base: &Point,
    j: usize,
    abs: bool,
    x: &(f64, Vec<f64>, f64, Vec<f64>),
) -> bool {
    let at = |a: f64| {
        let mut p = base.clone();
        p.q[j] = a;
        let v = e.eval(&p).unwrap();
        if abs { v.abs() } else { v }
    };
    let (max, argmax, min, argmin) = x;
    let scale = 1.0 + max.abs().max(min.abs());
    let attained = argmax.iter().all(|&a| (at(a) - max).abs() <= 1e-9 * scale)
        && argmin.iter().all(|&a| (at(a) - min).abs() <= 1e-9 * scale)
        && !argmax.is_empty()
        && !argmin.is_empty();
    let h = 2.0 * std::f64::consts::PI / 997.0;
    let samples: Vec<f64> = (0..997).map(|k| at(0.123 + h * k as f64)).collect();
    let dense_max = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let dense_min = samples.iter().copied().fold(f64::INFINITY, f64::min);
    attained && dense_max <= max + 1e-5 * scale && dense_min >= min - 1e-5 * scale
}

/// The dense-grid comparison can fail: a decomposition with the sign of b flipped (a wrong
/// closed form for m_11 of the 2R arm) puts the maximum at q_2 = π, which the grid rejects.
#[test]
fn a_wrong_closed_form_is_caught_by_the_grid() {
    let d = derive(&load("rr_planar.toml"), DeriveOptions::default())
        .unwrap()
        .data;
    let model = load("rr_planar.toml");
    let values = model.symbol_values(&BTreeMap::new()).unwrap();
    let all: Vec<&Expr> = d.m.iter().collect();
    let base = facts::point_for(&values, &all, d.n);
    let e = &d.m[(0, 0)];
    let hm = facts::single_harmonic(e, 1).unwrap();
    let right = facts::harmonic_extremes(&hm, &base, false).unwrap();
    assert!(dense_grid_confirms(e, &base, 1, false, &right));
    // m_11 is largest at c_2 = 1, as in the notes.
    assert_eq!(right.1, vec![0.0]);
    let mut wrong = hm.clone();
    wrong.b = -wrong.b;
    let bad = facts::harmonic_extremes(&wrong, &base, false).unwrap();
    assert!(!dense_grid_confirms(e, &base, 1, false, &bad));
}

proptest! {
    #![proptest_config(proptest_config::config("lagrange_basis", 12))]

    /// The derivation with absolute angles for the planar sub-chains (the default) and
    /// the derivation over cos q_i, sin q_i give exactly the same M, g, C_k, c and S
    /// (an independent second computation of every entry: the two share only the
    /// algorithm, not the representation of the angles).
    #[test]
    fn absolute_angles_agree_with_joint_angles(model in derive_strategies::symbolic_robot_with_blocks(2..=5)) {
        let blocks = derive(&model, DeriveOptions { points: 1, ..Default::default() }).unwrap().data;
        let joints = derive(
            &model,
            DeriveOptions { points: 1, absolute_angles: false, ..Default::default() },
        )
        .unwrap()
        .data;
        prop_assert_eq!(&blocks.m, &joints.m);
        prop_assert_eq!(&blocks.g, &joints.g);
        prop_assert_eq!(&blocks.c, &joints.c);
        prop_assert_eq!(&blocks.s, &joints.s);
        for (a, b) in blocks.christoffel.iter().zip(&joints.christoffel) {
            prop_assert_eq!(a, b);
        }
    }
}

/// The checks a page is laid out for before the verification has run are the checks the
/// verification reports, for every shipped robot (with and without the alternative
/// factorization S'); and a page built ahead of its checks, for the right plan or for a
/// wrong one (then it is built again), is the page built after them.
#[test]
fn pages_built_alongside_the_checks_are_the_pages() {
    use dynbook::page::{Format, render};
    let mut with_alt = 0;
    let mut prepared_pages = Vec::new();
    for name in [
        "pendulum.toml",
        "rr_planar.toml",
        "rp_planar.toml",
        "pr.toml",
        "rrr_planar.toml",
        "anthropomorphic.toml",
        "cylindrical.toml",
        "elbow3r.toml",
        "scara.toml",
        "puma560.toml",
    ] {
        let model = load(name);
        let opts = DeriveOptions::default();
        let (derived, prepared) = dynbook::lagrange::derive_alongside(&model, opts, |d| {
            robot_page::prepare(&model, d, opts.points, opts.seed)
        })
        .unwrap();
        let ids: Vec<CheckId> = derived.verification.checks.iter().map(|c| c.id).collect();
        assert_eq!(
            dynbook::lagrange::planned_checks(&derived.data),
            ids,
            "{name}"
        );
        with_alt += usize::from(derived.data.s_alt.is_some());
        let md = |p: &dynbook::page::Page| render(p, Format::Md, true).unwrap();
        let after = md(&robot_page::page(&model, &derived));
        assert!(
            prepared.printed_values() > 0,
            "{name}: the LaTeX is kept for a rebuild"
        );
        let (page, reused) = robot_page::page_prepared_reused(&model, &derived, prepared);
        assert_eq!((md(&page), reused), (after.clone(), true), "{name}");
        // Prepared for another number of points: it does not match, so the page is
        // built again (reusing the prepared LaTeX), and still the same.
        let wrong = robot_page::prepare(&model, &derived.data, opts.points + 1, opts.seed);
        let (page, reused) = robot_page::page_prepared_reused(&model, &derived, wrong);
        assert_eq!((md(&page), reused), (after.clone(), false), "{name}");
        prepared_pages.push((model, derived));
    }
    assert!(with_alt > 0, "some robot has S'");
    // Prepared for another robot's data, with and without S': the plans differ, so the
    // page is built again, from the right data.
    let alt = prepared_pages
        .iter()
        .position(|(_, d)| d.data.s_alt.is_some())
        .unwrap();
    let plain = prepared_pages
        .iter()
        .position(|(_, d)| d.data.s_alt.is_none())
        .unwrap();
    for (a, b) in [(alt, plain), (plain, alt)] {
        let (model, derived) = &prepared_pages[a];
        let other = robot_page::prepare(model, &prepared_pages[b].1.data, 5, 1);
        let (page, reused) = robot_page::page_prepared_reused(model, derived, other);
        assert!(!reused);
        let md = |p: &dynbook::page::Page| render(p, Format::Md, true).unwrap();
        assert_eq!(md(&page), md(&robot_page::page(model, derived)));
    }
}

/// `Verification::get` finds the record of every Lagrange check that was made, by its id.
#[test]
fn verification_records_are_found_by_id() {
    let model = load("rr_planar.toml");
    let v = derive(&model, DeriveOptions::default())
        .unwrap()
        .verification;
    let mut found = 0;
    for c in &v.checks {
        if let CheckId::Lagrange(id) = c.id {
            let got = v.get(id).expect("a made check is found");
            assert_eq!(got.id, c.id);
            found += 1;
        }
    }
    assert!(found >= 5, "{found} Lagrange checks");
}
