//! The linear parametrization τ = Y a: the planar 2R gives the textbook five
//! coefficients, random robots give parametrizations that are exact and minimal, and the
//! checker catches wrong groupings.

use crate::common::proptest_config;

use crate::common::derive_strategies;

use crate::common::robot_strategies;

use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::regressor::{Fault, check, parametrize, regressor, torque};
use dynbook::robot::Model;
use dynbook::symbolic::{Budget, Expr, Point, Symbol, parse};
use nalgebra::DMatrix;
use num_rational::BigRational;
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

fn opts() -> DeriveOptions {
    DeriveOptions {
        points: 2,
        ..DeriveOptions::default()
    }
}

/// Is `x` a nonzero rational multiple of `y`? (Compared exactly: x·c == y for the
/// ratio c of one pair of coefficients.)
fn proportional(x: &Expr, y: &Expr) -> bool {
    let (xm, ym) = (x.monomials(), y.monomials());
    if xm.is_empty() || xm.len() != ym.len() {
        return false;
    }
    let ratio = &ym[0].1 / &xm[0].1;
    x * Expr::rational(ratio) == *y
}

#[test]
fn planar_2r_gives_the_textbook_five() {
    let model = load("rr_planar.toml");
    let d = derive(&model, opts()).unwrap();
    let r = regressor(&d, &model.source, Budget::default()).unwrap();
    let a = &r.parametrization.a;
    // The textbook coefficients, written here from the formula (Siciliano et al. §7.3.2,
    // the course's 2R example), not by the code under test.
    let textbook = [
        expr("I_c1zz + m1*d_c1^2 + I_c2zz + m2*(l1^2 + d_c2^2)"),
        expr("m2*l1*d_c2"),
        expr("I_c2zz + m2*d_c2^2"),
        expr("g0*(m1*d_c1 + m2*l1)"),
        expr("g0*m2*d_c2"),
    ];
    assert_eq!(a.len(), 5, "p = {}: {a:?}", a.len());
    for t in &textbook {
        assert!(
            a.iter().any(|x| proportional(x, t)),
            "{t} is not among {a:?}"
        );
    }
    assert_eq!(r.proof.rank_y, 5);
    assert_eq!(r.proof.rank_a, 5);
}

/// The derived τ for a robot, and its parametrization, with the exact check.
fn parametrized(model: &Model) -> (Vec<Expr>, Vec<Expr>, DMatrix<Expr>) {
    let d = derive(model, opts()).unwrap();
    let tau = torque(&d.data);
    let p = parametrize(&tau, Budget::default()).unwrap();
    (tau, p.a, p.y)
}

/// Random parameter values in [0.5, 1.5] for every parameter of `exprs`, fixed by `seed`.
fn random_point(exprs: &[Expr], n: usize, seed: u64) -> Point {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut pt = Point::new(
        &(0..n)
            .map(|_| rng.random_range(-3.0..3.0))
            .collect::<Vec<_>>(),
        &(0..n)
            .map(|_| rng.random_range(-2.0..2.0))
            .collect::<Vec<_>>(),
        &(0..n)
            .map(|_| rng.random_range(-2.0..2.0))
            .collect::<Vec<_>>(),
    );
    let mut names: Vec<String> = exprs
        .iter()
        .flat_map(|e| e.symbols())
        .filter_map(|s| match s {
            Symbol::Param(n) => Some(n),
            _ => None,
        })
        .collect();
    names.sort();
    names.dedup();
    for name in names {
        pt = pt.with_param(&name, rng.random_range(0.5..1.5));
    }
    pt
}

proptest! {
    #![proptest_config(proptest_config::config("regressor", 24))]

    /// Y a equals τ exactly and the parametrization is minimal (by the checker); a
    /// second, numeric look: dropping any one column leaves a residual that is not zero
    /// at random values, so every coefficient is needed.
    #[test]
    fn random_robots_are_parametrized_exactly_and_minimally(
        model in derive_strategies::symbolic_robot(1..=4)
    ) {
        let (tau, a, y) = parametrized(&model);
        // Y a == τ exactly (symbolic equality of normal forms), independently of `check`.
        for (k, tk) in tau.iter().enumerate() {
            let ya: Expr = (0..a.len()).map(|j| &y[(k, j)] * &a[j]).sum();
            prop_assert_eq!(&ya, tk);
        }
        let proof = check(&tau, &a, &y, Budget::default());
        prop_assert!(proof.is_ok(), "{:?}", proof);
        let n = tau.len();
        for j in 0..a.len() {
            // τ − Σ_{i≠j} Y_i a_i = Y_j a_j: nonzero somewhere at random values.
            let mut largest: f64 = 0.0;
            for seed in 0..3 {
                let mut all = tau.clone();
                all.extend(a.iter().cloned());
                let pt = random_point(&all, n, seed);
                for k in 0..n {
                    let rest: f64 = (0..a.len()).filter(|&i| i != j)
                        .map(|i| y[(k, i)].eval(&pt).unwrap() * a[i].eval(&pt).unwrap())
                        .sum();
                    let t = tk_eval(&tau[k], &pt);
                    largest = largest.max((t - rest).abs());
                }
            }
            prop_assert!(largest > 1e-9, "column {} is not needed", j + 1);
        }
    }
}

fn tk_eval(e: &Expr, pt: &Point) -> f64 {
    e.eval(pt).unwrap()
}

/// A deliberately non-minimal "implementation": one coefficient per parameter monomial
/// (no grouping), Y's column the function that monomial multiplies. It satisfies
/// τ = Y a, so only the minimality part of the checker can reject it.
fn ungrouped(tau: &[Expr]) -> (Vec<Expr>, DMatrix<Expr>) {
    use std::collections::BTreeMap;
    let mut cols: BTreeMap<dynbook::symbolic::Monomial, Vec<Vec<_>>> = BTreeMap::new();
    for (k, tk) in tau.iter().enumerate() {
        for (m, c) in tk.monomials() {
            let (mu, s) = m.split_params();
            cols.entry(mu)
                .or_insert_with(|| vec![Vec::new(); tau.len()])[k]
                .push((s, c));
        }
    }
    let a: Vec<Expr> = cols.keys().map(|mu| mu.to_expr()).collect();
    let y = DMatrix::from_fn(tau.len(), a.len(), |k, j| {
        let col = cols.values().nth(j).unwrap();
        Expr::from_monomials(col[k].iter().map(|(s, c): &(_, BigRational)| (s, c)))
    });
    (a, y)
}

/// A deliberately wrong grouping: a_1 and a_2 merged into one coefficient a_1 + a_2 that
/// multiplies Y's first column (what a student does who adds two groups that look alike).
fn merged(a: &[Expr], y: &DMatrix<Expr>) -> (Vec<Expr>, DMatrix<Expr>) {
    let mut a2 = a.to_vec();
    let second = a2.remove(1);
    a2[0] = &a2[0] + &second;
    (a2, y.clone().remove_column(1))
}

proptest! {
    #![proptest_config(proptest_config::config("regressor_faults", 16))]

    /// The checker rejects the ungrouped parametrization whenever grouping was needed
    /// (as non-minimal, never as a mismatch), and a merged grouping (as a mismatch).
    #[test]
    fn wrong_groupings_are_caught(model in derive_strategies::symbolic_robot(1..=3)) {
        let (tau, a, y) = parametrized(&model);
        let (ua, uy) = ungrouped(&tau);
        let verdict = check(&tau, &ua, &uy, Budget::default());
        if ua.len() > a.len() {
            prop_assert!(
                matches!(verdict, Err(Fault::DependentColumns { .. })),
                "{:?}", verdict
            );
        } else {
            // Nothing to group: then it is a minimal parametrization as well.
            prop_assert_eq!(ua.len(), a.len());
            prop_assert!(verdict.is_ok(), "{:?}", verdict);
        }
        if a.len() >= 2 {
            let (ma, my) = merged(&a, &y);
            let verdict = check(&tau, &ma, &my, Budget::default());
            prop_assert!(matches!(verdict, Err(Fault::Mismatch { .. })), "{:?}", verdict);
        }
    }
}

/// Each kind of fault on the 2R, built by hand from the correct result.
#[test]
fn every_fault_of_the_2r_is_named() {
    let model = load("rr_planar.toml");
    let (tau, a, y) = parametrized(&model);
    let b = Budget::default();
    // A coefficient with a joint variable in it.
    let mut bad = a.clone();
    bad[0] = &bad[0] * Expr::cos_q(1);
    assert!(matches!(
        check(&tau, &bad, &y, b),
        Err(Fault::CoefficientNotConstant { j: 1, .. })
    ));
    // A regressor entry with a parameter in it.
    let mut bady = y.clone();
    bady[(0, 0)] = &bady[(0, 0)] * expr("m1");
    assert!(matches!(
        check(&tau, &a, &bady, b),
        Err(Fault::RegressorHasParameter { k: 1, j: 1, .. })
    ));
    // a_1 split in two coefficients with the same column: exact, but not minimal.
    let mut split_a = a.clone();
    split_a[0] = expr("I_c1zz + m1*d_c1^2 + I_c2zz");
    split_a.push(expr("m2*(l1^2 + d_c2^2)"));
    let mut split_y = y.clone().insert_column(a.len(), Expr::zero());
    for k in 0..2 {
        split_y[(k, a.len())] = y[(k, 0)].clone();
    }
    assert!(matches!(
        check(&tau, &split_a, &split_y, b),
        Err(Fault::DependentColumns { rank: 5, p: 6 })
    ));
    // A duplicated coefficient with a split column: exact, columns independent, but the
    // coefficients are dependent.
    let mut dup_a = a.clone();
    dup_a.push(a[0].clone());
    let mut dup_y = y.clone().insert_column(a.len(), Expr::zero());
    // Y_1 a_1 = (Y_1 − q̈_2 e_1) a_1 + (q̈_2 e_1) a_1.
    dup_y[(0, 0)] = &y[(0, 0)] - Expr::qdd(2);
    dup_y[(0, a.len())] = Expr::qdd(2);
    assert!(matches!(
        check(&tau, &dup_a, &dup_y, b),
        Err(Fault::DependentCoefficients { rank: 5, p: 6 })
    ));
    // The textbook's m_2 l_1^2 moved from a_1 to a_3: Y a no longer equals u.
    let mut moved = a.clone();
    moved[0] = &moved[0] - expr("m2*l1^2");
    moved[2] = &moved[2] + expr("m2*l1^2");
    assert!(matches!(
        check(&tau, &moved, &y, b),
        Err(Fault::Mismatch { .. })
    ));
    assert!(check(&tau, &a, &y, b).is_ok());
}

fn dynbook(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = dynbook(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn text(v: &serde_json::Value) -> Expr {
    expr(v["text"].as_str().unwrap())
}

/// The JSON texts of `regressor` and `derive` (plain-text syntax, `qdd1` for q̈_1),
/// parsed back: Y a equals M q̈ + c + g as computed from `derive`'s output.
#[test]
fn json_y_times_a_equals_the_derive_json() {
    for robot in [
        "robots/pr.toml",
        "robots/rr_planar.toml",
        "robots/rrr_planar.toml",
    ] {
        let r = json_of(&["regressor", robot, "--format", "json"]);
        let d = json_of(&["derive", robot, "--format", "json", "--points", "1"]);
        let n = d["dof"].as_u64().unwrap() as usize;
        let a: Vec<Expr> = r["a"].as_array().unwrap().iter().map(text).collect();
        assert_eq!(r["p"].as_u64().unwrap() as usize, a.len());
        for k in 0..n {
            let row = r["Y"][k].as_array().unwrap();
            assert_eq!(row.len(), a.len());
            let ya: Expr = row.iter().zip(&a).map(|(y, aj)| text(y) * aj).sum();
            let mut u = text(&d["c"][k]) + text(&d["g"][k]);
            for j in 0..n {
                u += text(&d["M"][k][j]) * Expr::qdd(j as u32 + 1);
            }
            assert_eq!(ya, u, "{robot}: joint {}", k + 1);
        }
    }
}

#[test]
fn pages_render_and_are_deterministic() {
    for format in ["md", "tex"] {
        let one = dynbook(&["regressor", "robots/rr_planar.toml", "--format", format]);
        let two = dynbook(&["regressor", "robots/rr_planar.toml", "--format", format]);
        assert!(one.status.success());
        assert_eq!(one.stdout, two.stdout);
        let s = String::from_utf8(one.stdout).unwrap();
        assert!(s.contains("a_{5}") && !s.contains("a_{6}"), "{s}");
        // Why I_c1xx-type entries never appear: the planar arm's links spin about z only.
        assert!(s.contains("I_{c1,xx}"), "{s}");
    }
    let v = json_of(&[
        "regressor",
        "robots/rr_planar.toml",
        "--format",
        "json",
        "--numeric",
    ]);
    // a_3 = I_c2zz + m2 d_c2^2 with the file's values 0.02 + 1.5 · 0.2^2 (computed here).
    let a3 = 0.02 + 1.5 * 0.2f64.powi(2);
    let values: Vec<f64> = v["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    // Exact rationals rounded once: agreement to a few ulps of the value.
    assert!(
        values
            .iter()
            .any(|x| (x - a3).abs() <= 4.0 * f64::EPSILON * a3),
        "{values:?}"
    );
}

#[test]
fn bad_input_is_one_line_exit_2_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.md");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\n[[joints]]\nkind = \"revolute\"\n").unwrap();
    for args in [
        vec!["regressor", "robots/does-not-exist.toml"],
        vec!["regressor", bad.to_str().unwrap()],
        vec!["regressor", "robots/puma560.toml", "--max-joints", "3"],
        vec!["regressor", "robots/rr_planar.toml", "--max-terms", "3"],
    ] {
        let mut args = args.clone();
        args.extend(["--out", out.to_str().unwrap()]);
        let o = dynbook(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(!out.exists(), "{args:?} wrote a file");
    }
}

mod numeric_base_parameters {
    use super::*;
    use dynbook::dynamics::spatial::Motion;
    use dynbook::dynamics::{Data, rnea};
    use dynbook::regressor::numeric::{
        LinkBlock, LinkRegressor, base_parameters, link_regressor, newton_euler_regressor_with,
        random_state, reference_torques, rnea_column_regressor, standard_parameters,
        standard_regressor,
    };
    use dynbook::rigid_body::skew;
    use dynbook::robot::NumericModel;
    use nalgebra::{Matrix3x6, Vector3};
    use rand::SeedableRng;

    /// |a − b| relative to the scale of the sum that produced them.
    fn rel(a: f64, b: f64, scale: f64) -> f64 {
        (a - b).abs() / (scale + a.abs() + b.abs() + f64::MIN_POSITIVE)
    }

    proptest! {
        #![proptest_config(proptest_config::config("regressor_numeric", 24))]

        /// W π = RNEA's u for the standard parameters (a second computation of u), and the
        /// base parameters reproduce u at fresh states to 1e-12 relative (both sides are
        /// sums of at most 10 N + N rounded products; each column of W is a difference
        /// against the reference torques u(π⁰), so the scale includes |u(π⁰)| Σ|π|).
        #[test]
        fn base_parameters_reproduce_the_torques(model in robot_strategies::robot_with(1..=4)) {
            let n = model.dof();
            let bp = base_parameters(&model, 30, 7).unwrap();
            prop_assert!(bp.base.len() <= bp.standard.len());
            let pi = standard_parameters(&model);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
            let mut data = Data::new(&model);
            for _ in 0..5 {
                let (q, qd, qdd) = random_state(&mut rng, n);
                let u = rnea(&model, &mut data, &q, &qd, &qdd).clone();
                let w = standard_regressor(&model, &q, &qd, &qdd);
                let yb = bp.regressor(&model, &q, &qd, &qdd);
                let u0 = reference_torques(&model, &q, &qd, &qdd);
                let pi_sum: f64 = pi.iter().map(|x| x.abs()).sum();
                let beta_sum: f64 = bp.beta.iter().map(|x| x.abs()).sum();
                for k in 0..n {
                    let wpi: f64 = (0..pi.len()).map(|c| w[(k, c)] * pi[c]).sum();
                    let s1: f64 = (0..pi.len()).map(|c| (w[(k, c)] * pi[c]).abs()).sum::<f64>()
                        + u0[k].abs() * pi_sum;
                    prop_assert!(rel(wpi, u[k], s1) < 1e-12, "W pi {} vs u {}", wpi, u[k]);
                    let yb_beta: f64 = (0..bp.beta.len()).map(|j| yb[(k, j)] * bp.beta[j]).sum();
                    let s2: f64 = (0..bp.beta.len()).map(|j| (yb[(k, j)] * bp.beta[j]).abs()).sum::<f64>()
                        + u0[k].abs() * beta_sum;
                    prop_assert!(rel(yb_beta, u[k], s2) < 1e-12, "W_B beta {} vs u {}", yb_beta, u[k]);
                }
            }
            // The stacked base regressor has full column rank (well conditioned enough to
            // identify): its smallest singular value is not negligible.
            let mut rows = Vec::new();
            for _ in 0..20 {
                let (q, qd, qdd) = random_state(&mut rng, n);
                rows.push(bp.regressor(&model, &q, &qd, &qdd));
            }
            let stacked = DMatrix::from_fn(20 * n, bp.base.len(), |r, c| rows[r / n][(r % n, c)]);
            let sv = stacked.singular_values();
            prop_assert!(sv.min() > 1e-8 * sv.max(), "{:?}", sv);
        }

        /// The wrong grouping "β = π_B" (relations forgotten) no longer reproduces u
        /// whenever some parameter was regrouped with a nonzero value.
        #[test]
        fn forgotten_relations_are_caught(model in robot_strategies::robot_with(2..=4)) {
            let n = model.dof();
            let bp = base_parameters(&model, 30, 7).unwrap();
            let moved: f64 = (0..bp.base.len())
                .map(|j| (bp.beta[j] - bp.standard[bp.base[j]]).abs())
                .fold(0.0, f64::max);
            prop_assume!(moved > 1e-6);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
            let mut data = Data::new(&model);
            let mut worst: f64 = 0.0;
            for _ in 0..5 {
                let (q, qd, qdd) = random_state(&mut rng, n);
                let u = rnea(&model, &mut data, &q, &qd, &qdd).clone();
                let yb = bp.regressor(&model, &q, &qd, &qdd);
                for k in 0..n {
                    let wrong: f64 = (0..bp.base.len()).map(|j| yb[(k, j)] * bp.standard[bp.base[j]]).sum();
                    worst = worst.max(rel(wrong, u[k], 0.0));
                }
            }
            prop_assert!(worst > 1e-6, "forgotten relations not caught: {}", worst);
        }
    }

    /// A wrong link block: the classical acceleration of the frame origin taken as
    /// a_O − ω × v_O (the sign of the cross-product term flipped), otherwise the formula
    /// of `link_regressor` written out again.
    fn flipped_link_regressor(v: &Motion, a: &Motion) -> LinkBlock {
        let (w, wd) = (v.w, a.w);
        let alpha = a.v - w.cross(&v.v);
        let l = |x: &Vector3<f64>| {
            Matrix3x6::new(
                x.x, x.y, x.z, 0.0, 0.0, 0.0, 0.0, x.x, 0.0, x.y, x.z, 0.0, 0.0, 0.0, x.x, 0.0,
                x.y, x.z,
            )
        };
        let sw = skew(&w);
        let mut y = LinkBlock::zeros();
        y.fixed_view_mut::<3, 1>(3, 0).copy_from(&alpha);
        y.fixed_view_mut::<3, 3>(0, 1).copy_from(&(-skew(&alpha)));
        y.fixed_view_mut::<3, 3>(3, 1)
            .copy_from(&(skew(&wd) + sw * sw));
        y.fixed_view_mut::<3, 6>(0, 4)
            .copy_from(&(l(&wd) + sw * l(&w)));
        y
    }

    /// The largest disagreement, at `states` random states, between the direct regressor
    /// with the link block `link` and the RNEA-column construction (an independent second
    /// computation: 10 N + 1 RNEA calls), relative to s = max |u(π⁰)| + max |W|. Both are
    /// sums of O(10 N) rounded products of numbers of size s (the RNEA columns are
    /// differences against u(π⁰), an absolute error of a few ε |u(π⁰)|), so agreement is
    /// a few hundred ε·s at N ≤ 7: 1e-11 leaves a margin of ten.
    fn disagreement(model: &NumericModel, link: LinkRegressor, states: usize) -> f64 {
        let n = model.dof();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let mut data = Data::new(model);
        let mut worst: f64 = 0.0;
        for _ in 0..states {
            let (q, qd, qdd) = random_state(&mut rng, n);
            let direct = newton_euler_regressor_with(model, &mut data, &q, &qd, &qdd, link);
            let columns = rnea_column_regressor(model, &q, &qd, &qdd);
            let u0 = reference_torques(model, &q, &qd, &qdd);
            let s = u0.amax() + columns.amax() + f64::MIN_POSITIVE;
            worst = worst.max((direct - columns).amax() / s);
        }
        worst
    }

    /// The largest |ω × v_p| over the link frame origins p at the first state of
    /// [`disagreement`] (the same seed): the term the flipped block gets wrong.
    fn cross_term(model: &NumericModel) -> f64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let (q, qd, _) = random_state(&mut rng, model.dof());
        let mut data = Data::new(model);
        dynbook::dynamics::kinematics(model, &mut data, &q);
        let mut v = Motion::ZERO;
        let mut worst: f64 = 0.0;
        for (i, qdi) in qd.iter().enumerate() {
            v = v.add(&data.motion[i].scale(*qdi));
            let vp = v.v + v.w.cross(&data.origin[i]);
            worst = worst.max(v.w.cross(&vp).norm());
        }
        worst
    }

    proptest! {
        #![proptest_config(proptest_config::config("regressor_newton_euler", 32))]

        /// The direct Newton–Euler regressor equals the RNEA-column construction.
        #[test]
        fn newton_euler_regressor_equals_the_rnea_columns(model in robot_strategies::robot_with(1..=7)) {
            let d = disagreement(&model, link_regressor, 4);
            prop_assert!(d < 1e-11, "relative disagreement {}", d);
        }

        /// The same check rejects the block with the cross-product sign flipped whenever
        /// the flip changes anything: the term ω × v_O of some link frame origin is not
        /// negligible (it vanishes for a chain of prismatic joints, or of revolute joints
        /// whose frame origins stay on the axes; those robots are skipped).
        #[test]
        fn a_flipped_cross_product_is_caught(model in robot_strategies::robot_with(2..=7)) {
            prop_assume!(cross_term(&model) > 1e-3);
            let d = disagreement(&model, flipped_link_regressor, 4);
            prop_assert!(d > 1e-6, "wrong block not caught: {}", d);
        }
    }

    /// A 7-joint arm with the proportions of a real one (xarm7-like: spatial, offsets
    /// from millimetres to 0.35 m, links of 0.2 to 3 kg with inertias of 1e-4 to 1e-2
    /// kg m², CoMs a few mm to 5 cm off the frame origin).
    fn realistic_arm(seed: u64) -> NumericModel {
        use rand::Rng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let h = std::f64::consts::FRAC_PI_2;
        let joints: Vec<_> = (0..7)
            .map(|i| {
                let alpha = if i % 2 == 0 { -h } else { h };
                let a = if rng.random_bool(0.5) {
                    0.0
                } else {
                    rng.random_range(0.001..0.08)
                };
                let d = if i % 2 == 0 {
                    rng.random_range(0.1..0.35)
                } else {
                    0.0
                };
                let mass = rng.random_range(0.2..3.0);
                let com = [
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.005..0.005),
                ];
                let sides = [
                    rng.random_range(0.03..0.12),
                    rng.random_range(0.03..0.12),
                    rng.random_range(0.03..0.15),
                ];
                let euler = [
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                ];
                (false, [a, alpha, d, 0.0], mass, com, sides, euler, None)
            })
            .collect();
        robot_strategies::build_model(&joints, false, [0.0, 0.0, -9.81])
            .numeric(&Default::default())
            .unwrap()
    }

    /// Real arms pass the check of the base parameters on every seed (xarm7 failed at
    /// 1.03e-12 above a fixed 1e-12): its tolerance follows the elimination and the
    /// condition of W_B, stays far below any wrong grouping, and a β off by 1e-4 of its
    /// scale in one entry is still caught.
    #[test]
    fn realistic_seven_joint_arms_pass_on_every_seed() {
        for arm in 1..=4 {
            let model = realistic_arm(arm);
            for seed in 1..=6 {
                let bp = base_parameters(&model, 60, seed)
                    .unwrap_or_else(|e| panic!("arm {arm}, seed {seed}: {e}"));
                assert!(bp.max_rel_err <= bp.tolerance && bp.tolerance <= 1e-6);
                // A wrong β: one entry off by 1e-4 of the largest, against RNEA.
                let mut bad = bp.clone();
                let scale = bad.beta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let j = bad.beta.len() / 2;
                bad.beta[j] += 1e-4 * scale;
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 100);
                let mut data = Data::new(&model);
                let mut worst: f64 = 0.0;
                for _ in 0..10 {
                    let (q, qd, qdd) = random_state(&mut rng, 7);
                    let w = bad.regressor_with(&model, &mut data, &q, &qd, &qdd);
                    let u = rnea(&model, &mut data, &q, &qd, &qdd).clone();
                    for k in 0..7 {
                        let terms: Vec<f64> = (0..bad.base.len())
                            .map(|c| w[(k, c)] * bad.beta[c])
                            .collect();
                        let scale: f64 = terms.iter().map(|t| t.abs()).sum::<f64>() + u[k].abs();
                        worst = worst.max((terms.iter().sum::<f64>() - u[k]).abs() / scale);
                    }
                }
                assert!(
                    worst > bp.tolerance,
                    "arm {arm}, seed {seed}: a wrong beta passes ({worst:e} <= {:e})",
                    bp.tolerance
                );
            }
        }
    }

    /// The planar 2R in a vertical plane with the full ten parameters per link: the
    /// classical base set (Khalil & Dombre, *Modeling, identification and control of
    /// robots*, the planar 2R example; Gautier 1990) has six members, ZZR1, MXR1, MY1, ZZ2,
    /// MX2, MY2 — counted here from the theory, not from the code.
    #[test]
    fn planar_2r_has_the_classical_six_base_parameters() {
        let model = load("rr_planar.toml");
        let num = model.numeric(&Default::default()).unwrap();
        let bp = base_parameters(&num, 30, 1).unwrap();
        assert_eq!(bp.base.len(), 6, "{}", bp.relations_text().join("; "));
        // m1 and the inertias about x and y never enter a planar motion about z.
        for name in ["m1", "Ixx1", "Iyy1", "Ixy1", "Ixx2", "Iyy2"] {
            let k = bp.names.iter().position(|x| x == name).unwrap();
            assert!(
                bp.absent.contains(&k) || bp.dependent.contains(&k),
                "{name}"
            );
        }
    }
}

/// The standard regressor against Pinocchio's `computeJointTorqueRegressor` on
/// `tests/fixtures/arm_chain.urdf` (rotated joint frames, unaligned axes, a continuous
/// and a prismatic joint, fixed joints merged): the fixture
/// `tests/fixtures/arm_chain_regressor.json` was written by
/// `tests/fixtures/pinocchio_reference.py arm_chain_regressor` (Pinocchio 4.1; not run in
/// CI, Pinocchio is not needed to test).
mod pinocchio_regressor {
    use dynbook::regressor::numeric::{standard_parameters, standard_regressor};
    use dynbook::robot::{LoadOptions, Model};
    use std::collections::BTreeMap;

    /// Pinocchio's column, within a link's ten, of each of ours. Ours is
    /// (m, m r_x, m r_y, m r_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz) (`numeric::STANDARD`);
    /// Pinocchio's `toDynamicParameters` is (m, mc_x, mc_y, mc_z, I_xx, I_xy, I_yy, I_xz,
    /// I_yz, I_zz): the same quantities (first moment and inertia about the joint frame
    /// origin = our link frame, in that frame), with I_yy and I_xz swapped.
    const PINOCCHIO_COLUMN: [usize; 10] = [0, 1, 2, 3, 4, 5, 7, 6, 8, 9];

    /// The largest difference between ours and Pinocchio's regressor and parameters under
    /// the column mapping `map`, relative to the largest entry of each.
    fn difference(map: &[usize; 10]) -> f64 {
        let text = std::fs::read_to_string("tests/fixtures/arm_chain_regressor.json").unwrap();
        let fx: serde_json::Value = serde_json::from_str(&text).unwrap();
        let g: Vec<f64> = serde_json::from_value(fx["gravity"].clone()).unwrap();
        let options = LoadOptions {
            tip: None,
            gravity: Some([g[0], g[1], g[2]]),
        };
        let urdf = format!("tests/fixtures/{}", fx["urdf"].as_str().unwrap());
        let model = Model::load_with(&urdf, &options)
            .unwrap()
            .numeric(&BTreeMap::new())
            .unwrap();
        let n = model.dof();
        let ours = standard_parameters(&model);
        let theirs: Vec<f64> = serde_json::from_value(fx["parameters"].clone()).unwrap();
        assert_eq!(ours.len(), 10 * n, "no rotor columns in a URDF");
        assert_eq!(theirs.len(), 10 * n);
        let col = |c: usize| 10 * (c / 10) + map[c % 10];
        let scale = theirs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut worst = (0..10 * n)
            .map(|c| (ours[c] - theirs[col(c)]).abs() / scale)
            .fold(0.0, f64::max);
        let samples = fx["samples"].as_array().unwrap();
        assert!(!samples.is_empty());
        for s in samples {
            let get = |k: &str| -> Vec<f64> { serde_json::from_value(s[k].clone()).unwrap() };
            let (q, qd, qdd) = (get("q"), get("qd"), get("qdd"));
            let y: Vec<Vec<f64>> = serde_json::from_value(s["Y"].clone()).unwrap();
            let w = standard_regressor(&model, &q, &qd, &qdd);
            assert_eq!((w.nrows(), w.ncols()), (y.len(), y[0].len()));
            let scale = y.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            for (r, row) in y.iter().enumerate() {
                for c in 0..10 * n {
                    worst = worst.max((w[(r, c)] - row[col(c)]).abs() / scale);
                }
            }
        }
        worst
    }

    /// Both regressors are exact up to rounding (sums of a few dozen products of numbers
    /// of the size of the largest entry; the URDF's rpy angles are turned into rotations
    /// by both): 1e-12 of the largest entry, the tolerance of the other Pinocchio
    /// comparisons (tests/suite/robot_model.rs).
    #[test]
    fn standard_regressor_matches_pinocchio() {
        let d = difference(&PINOCCHIO_COLUMN);
        assert!(d < 1e-12, "relative difference {d:e}");
    }

    /// Reading Pinocchio's order as ours (I_yy and I_xz not swapped) is caught.
    #[test]
    fn a_wrong_parameter_order_is_caught() {
        let d = difference(&[0, 1, 2, 3, 4, 5, 6, 7, 8, 9]);
        assert!(d > 1e-6, "identity order not caught: {d:e}");
    }
}

mod identification {
    use super::*;
    use dynbook::dynamics::{Data, rnea};
    use dynbook::regressor::identify::{Samples, identify, read_samples};
    use dynbook::regressor::numeric::{base_parameters, random_state};
    use rand::{Rng, SeedableRng};

    /// `m` samples of the model's own torques at random states, with uniform noise of
    /// amplitude `noise` (N·m) on u.
    fn samples(model: &dynbook::robot::NumericModel, m: usize, noise: f64, seed: u64) -> Samples {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut data = Data::new(model);
        let mut s = Samples::default();
        for _ in 0..m {
            let (q, qd, qdd) = random_state(&mut rng, model.dof());
            let mut u = rnea(model, &mut data, &q, &qd, &qdd).as_slice().to_vec();
            for x in u.iter_mut() {
                *x += noise * rng.random_range(-1.0..1.0);
            }
            s.q.push(q);
            s.qd.push(qd);
            s.qdd.push(qdd);
            s.u.push(u);
        }
        s
    }

    proptest! {
        #![proptest_config(proptest_config::config("regressor_identify", 12))]

        /// Noise-free data recovers β to 1e-9 of its scale (the stacked regressor's
        /// condition number, below 1e5 for random states, times the 1e-15 of the data).
        #[test]
        fn noise_free_data_recovers_the_base_parameters(model in robot_strategies::robot_with(1..=4)) {
            let bp = base_parameters(&model, 30, 3).unwrap();
            let est = identify(&model, &bp, &samples(&model, 40, 0.0, 11), "<test>").unwrap();
            let scale = bp.beta.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
            for (x, y) in est.beta.iter().zip(&bp.beta) {
                prop_assert!((x - y).abs() <= 1e-9 * scale, "{} vs {} (cond {})", x, y, est.condition);
            }
            prop_assert!(est.relative_residual < 1e-10);
        }

        /// With noise of amplitude σ the residual is of the order of σ and the estimate
        /// error at most about cond · σ / (RMS of u): it degrades gracefully.
        #[test]
        fn noisy_data_degrades_gracefully(model in robot_strategies::robot_with(1..=3)) {
            let bp = base_parameters(&model, 30, 3).unwrap();
            let clean = samples(&model, 200, 0.0, 11);
            let rms = (clean.u.iter().flatten().map(|x| x * x).sum::<f64>()
                / (clean.u.len() * model.dof()) as f64).sqrt();
            prop_assume!(rms > 1e-6);
            let sigma = 1e-3 * rms;
            let est = identify(&model, &bp, &samples(&model, 200, sigma, 11), "<test>").unwrap();
            // Uniform noise on [−σ, σ] has RMS σ/√3; the fit removes a little of it.
            prop_assert!(est.residual_rms < sigma && est.residual_rms > 0.3 * sigma / 3f64.sqrt(),
                "residual {} for sigma {}", est.residual_rms, sigma);
            let scale = bp.beta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = est.beta.iter().zip(&bp.beta).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            prop_assert!(err <= 10.0 * est.condition * 1e-3 * scale.max(rms),
                "error {} cond {}", err, est.condition);
        }
    }

    /// The CSV format: columns in any order, `qdd` optional (central differences), a
    /// missing column is a one-line error naming the file and the column.
    #[test]
    fn csv_samples_are_read_and_checked() {
        let text = "t,qd1,q1,u1,E\n0,1,0,0.5,9\n0.5,2,0.1,0.5,9\n1,4,0.2,0.5,9\n";
        let s = read_samples(text, "run.csv", 1).unwrap();
        assert_eq!(s.q.len(), 3);
        // Central difference in the middle, one-sided at the ends (computed by hand).
        assert_eq!(s.qdd[1][0], (4.0 - 1.0) / 1.0);
        assert_eq!(s.qdd[0][0], (2.0 - 1.0) / 0.5);
        let e = read_samples(text, "run.csv", 2).unwrap_err().to_string();
        assert!(
            e.starts_with("run.csv:") && e.contains("q2") && !e.contains('\n'),
            "{e}"
        );
    }
}

#[test]
fn identify_cli_reads_a_csv_and_rejects_bad_data() {
    use dynbook::dynamics::{Data, rnea};
    use rand::SeedableRng;
    let dir = tempfile::tempdir().unwrap();
    let model = load("rr_planar.toml").numeric(&Default::default()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let mut data = Data::new(&model);
    let mut csv = String::from("t,q1,q2,qd1,qd2,qdd1,qdd2,u1,u2\n");
    for i in 0..50 {
        let (q, qd, qdd) = dynbook::regressor::numeric::random_state(&mut rng, 2);
        let u = rnea(&model, &mut data, &q, &qd, &qdd).clone();
        let row: Vec<String> = [q, qd, qdd, u.as_slice().to_vec()]
            .concat()
            .iter()
            .map(|x| format!("{x:e}"))
            .collect();
        csv.push_str(&format!("{i},{}\n", row.join(",")));
    }
    let path = dir.path().join("run.csv");
    std::fs::write(&path, csv).unwrap();
    let v = json_of(&[
        "identify",
        "robots/rr_planar.toml",
        "--data",
        path.to_str().unwrap(),
        "--json",
    ]);
    let base = v["base"].as_array().unwrap();
    assert_eq!(base.len(), 6);
    for b in base {
        let (e, m) = (
            b["estimate"].as_f64().unwrap(),
            b["model"].as_f64().unwrap(),
        );
        assert!((e - m).abs() <= 1e-9 * (1.0 + m.abs()), "{b}");
    }
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "t,q1\n0,1\n").unwrap();
    let o = dynbook(&[
        "identify",
        "robots/rr_planar.toml",
        "--data",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.csv") && err.contains("q2") && err.trim_end().lines().count() == 1,
        "{err}"
    );
}

/// The worked identification experiment of the book (`regressor::example`).
mod worked_example {
    use super::*;
    use dynbook::page::{Format, render};
    use dynbook::regressor::example::experiment;
    use dynbook::regressor::page::identification_page;

    /// Noise-free samples of the excitation recover β to 1e-9 of max |β| (the stacked
    /// regressor's condition number, a few hundred here, times the 1e-16 rounding of
    /// the torques leaves six digits of margin); with Gaussian noise σ the residual RMS
    /// is σ up to the fit's few degrees of freedom and sampling, and the error stays
    /// below the bound cond · σ/RMS(u) · max |β| (times a margin of 10). The same seed
    /// gives the same numbers and the same page, byte for byte.
    #[test]
    fn the_experiment_recovers_the_truth_and_is_deterministic() {
        for robot in ["rr_planar.toml", "panda.toml"] {
            let model = load(robot).numeric(&Default::default()).unwrap();
            let e = experiment(&model, 7, 0.01).unwrap();
            let beta = &e.base.beta;
            let scale = beta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (x, y) in e.clean.estimate.beta.iter().zip(beta) {
                assert!((x - y).abs() <= 1e-9 * scale, "{robot}: {x} vs {y}");
            }
            let sigma = e.noisy.sigma;
            assert!(sigma > 0.0);
            let r = e.noisy.estimate.residual_rms;
            assert!(
                r > 0.8 * sigma && r < 1.2 * sigma,
                "{robot}: residual {r} for sigma {sigma}"
            );
            let err = e
                .noisy
                .estimate
                .beta
                .iter()
                .zip(beta)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            let bound = 10.0 * e.noisy.estimate.condition * 0.01 * scale;
            assert!(
                err > 0.0 && err < bound,
                "{robot}: error {err}, bound {bound}"
            );
            let again = experiment(&model, 7, 0.01).unwrap();
            assert_eq!(again.noisy.estimate.beta, e.noisy.estimate.beta);
            let page = |e| {
                render(
                    &identification_page(&model.name, e, 7, 0.01).unwrap(),
                    Format::Md,
                    false,
                )
                .unwrap()
            };
            let md = page(&e);
            assert_eq!(md, page(&again));
            assert!(
                md.contains("rel. error") && md.contains("condition number"),
                "{md}"
            );
            let other = experiment(&model, 8, 0.01).unwrap();
            assert_ne!(
                other.noisy.estimate.beta, e.noisy.estimate.beta,
                "the seed matters"
            );
        }
    }

    /// A noise level outside [0, 1] is a one-line error naming the robot.
    #[test]
    fn a_bad_noise_level_is_rejected() {
        let model = load("rr_planar.toml").numeric(&Default::default()).unwrap();
        for noise in [-0.1, 2.0, f64::NAN] {
            let e = experiment(&model, 1, noise).unwrap_err().to_string();
            assert!(
                e.contains(&model.name) && e.contains("noise") && !e.contains('\n'),
                "{e}"
            );
        }
    }
}

/// The normalisation of a coefficient (see `regressor::parametrize`): its printed form
/// leads with a plus, and no integer > 1 divides all its coefficients. `None` when it
/// holds, else what is wrong.
fn normalisation_fault(a: &Expr) -> Option<String> {
    use num_integer::Integer;
    let latex = a.to_latex();
    if latex.trim_start().starts_with('-') {
        return Some(format!("leads with a minus: {latex}"));
    }
    let mut g = num_bigint::BigInt::from(0);
    for (_, c) in a.monomials() {
        g = g.gcd(c.numer());
    }
    (g != num_bigint::BigInt::from(1)).then(|| format!("integer content {g}: {latex}"))
}

proptest! {
    #![proptest_config(proptest_config::config("regressor_normalised", 24))]

    /// Every coefficient of a random robot is normalised and Y a still equals τ; a
    /// coefficient flipped, or scaled to integers with a common factor (Y scaled back
    /// would keep the product), is caught by the same test.
    #[test]
    fn coefficients_lead_positive_without_integer_content(
        model in derive_strategies::symbolic_robot(1..=3)
    ) {
        let (tau, a, y) = parametrized(&model);
        for aj in &a {
            prop_assert!(normalisation_fault(aj).is_none(), "{:?}", normalisation_fault(aj));
        }
        prop_assert!(check(&tau, &a, &y, Budget::default()).is_ok());
        let flipped = -&a[0];
        prop_assert!(normalisation_fault(&flipped).is_some());
        // Scaled by twice the lcm of its denominators: integer coefficients, content ≥ 2.
        let lcm = a[0].monomials().iter().fold(num_bigint::BigInt::from(1), |l, (_, c)| {
            num_integer::Integer::lcm(&l, c.denom())
        });
        let scaled = Expr::rational(BigRational::from_integer(lcm * 2)) * &a[0];
        prop_assert!(normalisation_fault(&scaled).is_some());
    }
}

/// The 2R with a rod and a point mass: a_1 is the constant part of m_11 itself
/// (Y_11 = q̈_1), with the rod's 1/12 kept, and positive at the file's values.
#[test]
fn a_rod_keeps_its_twelfth_and_a_positive_sign() {
    let text = "name = \"rods\"\ndh = \"modified\"\ngravity = [0, \"-g0\", 0]\n\
                [values]\nm1 = 1\nm2 = 1\nl1 = 0.6\nl2 = 0.4\ng0 = 9.81\n\
                [[joints]]\nkind = \"revolute\"\n[[joints]]\nkind = \"revolute\"\na = \"l1\"\n\
                [[links]]\nmass = \"m1\"\ncom = [\"l1\", 0, 0]\ninertia = { shape = \"rod\", length = \"l1\" }\n\
                [[links]]\nmass = \"m2\"\ncom = [\"l2\", 0, 0]\ninertia = { shape = \"point\" }\n";
    let model = Model::from_toml_str(text, "rods.toml").unwrap();
    let (tau, a, y) = parametrized(&model);
    assert_eq!(y[(0, 0)], expr("qdd1"));
    // Second computation: m_11 at q2 = π/2 (cos q2 = 0) by hand, rod about its end
    // m1 l1²/12 + m1 l1² plus the point mass m2 (l1² + l2²).
    let by_hand = expr("13/12*m1*l1^2 + m2*l1^2 + m2*l2^2");
    assert_eq!(a[0], by_hand, "{}", a[0].to_latex());
    assert!(normalisation_fault(&a[0]).is_none());
    assert!(check(&tau, &a, &y, Budget::default()).is_ok());
}

mod exact_ratios {
    use super::*;
    use dynbook::regressor::numeric::{MAX_RATIO_DENOMINATOR, base_parameters, exact_ratio};
    use num_integer::Integer;

    proptest! {
        #![proptest_config(proptest_config::config("regressor_ratios", 256))]

        /// p/q is found in lowest terms (for x < 1000, two ratios with denominators
        /// ≤ 10⁴ differ by ≥ 10⁻⁸, more than the 1e-11·x accepted), even off by one ulp
        /// of noise; whatever is returned is within the tolerance.
        #[test]
        fn short_ratios_are_recovered(p in 0u64..1_000_000, q in 1u64..=MAX_RATIO_DENOMINATOR, noise in -4i32..=4) {
            prop_assume!(p < 1000 * q);
            let g = p.gcd(&q).max(1);
            let x = p as f64 / q as f64 * (1.0 + f64::from(noise) * f64::EPSILON);
            prop_assert_eq!(exact_ratio(x), Some((p / g, q / g)));
        }

        #[test]
        fn anything_returned_is_within_the_tolerance(x in 0.0f64..1000.0) {
            if let Some((h, k)) = exact_ratio(x) {
                prop_assert!(k <= MAX_RATIO_DENOMINATOR);
                prop_assert!((x - h as f64 / k as f64).abs() <= 1e-11 * x.max(1.0));
            }
        }
    }

    /// A ratio off by 1e-8 relative is no exact ratio, π and √2 are none either.
    #[test]
    fn near_misses_and_irrationals_are_no_ratios() {
        assert_eq!(exact_ratio(25.0 / 9.0 * (1.0 + 1e-8)), None);
        assert_eq!(exact_ratio(std::f64::consts::PI), None);
        assert_eq!(exact_ratio(std::f64::consts::SQRT_2), None);
        assert_eq!(exact_ratio(-1.0), None);
        assert_eq!(exact_ratio(f64::NAN), None);
    }

    /// The SCARA's second link (a = 0.3 in the file) groups its inertia with the masses
    /// through 1/a² = 100/9: computed here exactly from the file's decimal, and printed
    /// so by the relations, not as 11.1111.
    #[test]
    fn relations_print_the_exact_ratio_of_the_lengths() {
        let model = load("scara.toml").numeric(&Default::default()).unwrap();
        let a2 = BigRational::new(3.into(), 10.into());
        let inv = BigRational::from_integer(1.into()) / (&a2 * &a2);
        let expected = format!("{}/{} Izz2", inv.numer(), inv.denom());
        let relations = base_parameters(&model, 60, 1)
            .unwrap()
            .relations_text()
            .join("\n");
        assert!(
            relations.contains(&expected),
            "{expected} not in {relations}"
        );
        assert!(!relations.contains("11.11"), "{relations}");
    }
}
