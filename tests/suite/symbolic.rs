//! Tests of the exact symbolic algebra (`dynbook::symbolic`).

use crate::common::proptest_config;
use crate::common::symbolic_strategies;

use dynbook::number::Coefficients;
use dynbook::symbolic::{
    Expr, ExprMatrix, Notation, PiMultiple, Point, Symbol, Syntax, eval_matrix, is_skew_symmetric,
    is_symmetric, parse,
};
use nalgebra::Matrix3;
use num_bigint::BigInt;
use num_rational::BigRational;
use proptest::prelude::*;
use symbolic_strategies::{JOINTS, expr, expr_with, point};

fn nf(e: &Expr) {
    if let Err(msg) = e.check_normal_form() {
        panic!("not in normal form ({msg}): {e:?}");
    }
}

/// `|a − b| <= rel · scale`, where `scale` bounds the magnitude of the computation.
fn close(a: f64, b: f64, rel: f64, scale: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + scale)
}

fn config() -> ProptestConfig {
    proptest_config::config("symbolic", 256)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn ring_laws(a in expr(), b in expr(), c in expr()) {
        for e in [&a, &b, &c] { nf(e); }
        prop_assert_eq!(&a + &b, &b + &a);
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!((&a + &b) + &c, &a + (&b + &c));
        prop_assert_eq!((&a * &b) * &c, &a * (&b * &c));
        let dist = &a * (&b + &c);
        nf(&dist);
        prop_assert_eq!(&dist, &(&a * &b + &a * &c));
        prop_assert!((&a - &a).is_zero());
        prop_assert_eq!(&a + Expr::zero(), a.clone());
        prop_assert_eq!(&a * Expr::one(), a.clone());
        prop_assert!((&a * Expr::zero()).is_zero());
        prop_assert_eq!(-(-a.clone()), a.clone());
        prop_assert_eq!(a.pow(3), &a * &a * &a);
        let mut m = a.clone();
        m *= &b;
        m += &c;
        m -= &a;
        prop_assert_eq!(m, &a * &b + &c - &a);
    }

    /// Exact arithmetic agrees with floating point at random points (a second computation).
    #[test]
    fn products_agree_with_f64(a in expr(), b in expr(), p in point()) {
        let (x, y) = (a.eval(&p).unwrap(), b.eval(&p).unwrap());
        let prod = &a * &b;
        // Each side is a sum of rounded terms: error ~ 1e-15 × the magnitudes; 1e-9 is generous.
        let scale = a.eval_magnitude(&p).unwrap() * b.eval_magnitude(&p).unwrap();
        prop_assert!(close(prod.eval(&p).unwrap(), x * y, 1e-9, scale));
        let sum = &a + &b;
        let scale = a.eval_magnitude(&p).unwrap() + b.eval_magnitude(&p).unwrap();
        prop_assert!(close(sum.eval(&p).unwrap(), x + y, 1e-9, scale));
    }

    #[test]
    fn product_rule(a in expr(), b in expr(), i in 1..=JOINTS) {
        let ab = &a * &b;
        let d = ab.diff_q(i);
        nf(&d);
        prop_assert_eq!(d, a.diff_q(i) * &b + &a * b.diff_q(i));
        prop_assert_eq!(ab.diff_qd(i), a.diff_qd(i) * &b + &a * b.diff_qd(i));
        prop_assert_eq!(ab.diff_param("m2"), a.diff_param("m2") * &b + &a * b.diff_param("m2"));
    }

    /// Chain rule: ∂_q (f ∘ (p ↦ g)) = (∂_q f)∘g + (∂_p f)∘g · ∂_q g.
    #[test]
    fn chain_rule_substitution(f in expr(), g in expr(), i in 1..=JOINTS) {
        let lhs = f.subs("m1", &g).diff_q(i);
        let rhs = f.diff_q(i).subs("m1", &g) + f.diff_param("m1").subs("m1", &g) * g.diff_q(i);
        prop_assert_eq!(lhs, rhs);
    }

    /// d/dt = Σ ∂/∂q_i q̇_i + ∂/∂q̇_i q̈_i, checked exactly and against a central
    /// difference along the motion q(t) = q + q̇ t + q̈ t²/2, q̇(t) = q̇ + q̈ t.
    #[test]
    fn time_derivative_chain_rule(f in expr_with(false), g in expr_with(false), p in point()) {
        let df = f.time_derivative().unwrap();
        let sum: Expr = (1..=JOINTS)
            .map(|i| f.diff_q(i) * Expr::qd(i) + f.diff_qd(i) * Expr::qdd(i))
            .sum();
        prop_assert_eq!(&df, &sum);
        let fg = &f * &g;
        prop_assert_eq!(fg.time_derivative().unwrap(), &df * &g + &f * g.time_derivative().unwrap());
        let at = |t: f64| {
            let mut x = p.clone();
            for k in 0..JOINTS as usize {
                x.q[k] = p.q[k] + p.qd[k] * t + 0.5 * p.qdd[k] * t * t;
                x.qd[k] = p.qd[k] + p.qdd[k] * t;
            }
            f.eval(&x).unwrap()
        };
        let h = 1e-5;
        let fd = (at(h) - at(-h)) / (2.0 * h);
        // Truncation h²/6·|f'''| and rounding ε·M/h (M = magnitude): both below 1e-6·M for
        // the degrees these strategies produce (see `derivative_matches_finite_difference`).
        let scale = f.eval_magnitude(&p).unwrap() + df.eval_magnitude(&p).unwrap();
        prop_assert!(close(df.eval(&p).unwrap(), fd, 1e-6, scale), "{} vs {}", df.eval(&p).unwrap(), fd);
    }

    /// ∂/∂q_i and ∂/∂q̇_i agree with central differences (h = 1e-5).
    #[test]
    fn derivative_matches_finite_difference(f in expr(), p in point(), i in 1..=JOINTS) {
        let h = 1e-5;
        let k = i as usize - 1;
        let shifted = |dq: f64, dqd: f64| {
            let mut x = p.clone();
            x.q[k] += dq;
            x.qd[k] += dqd;
            f.eval(&x).unwrap()
        };
        // Error of the central difference: h²/6·|f'''| (truncation) + ε·M/h (rounding), where
        // M = Σ|terms| at the point. The strategies give degree ≤ 16 in each variable with
        // |q| ≤ 2, so |f'''| ≲ 16³·M and truncation ≲ 7e-8·M; rounding ≈ 2e-11·M.
        // A wrong derivative is off by O(M), far above the 1e-6·(1 + M) tolerance.
        let m = f.eval_magnitude(&p).unwrap();
        for (d, fd) in [
            (f.diff_q(i), (shifted(h, 0.0) - shifted(-h, 0.0)) / (2.0 * h)),
            (f.diff_qd(i), (shifted(0.0, h) - shifted(0.0, -h)) / (2.0 * h)),
        ] {
            let scale = m + d.eval_magnitude(&p).unwrap();
            prop_assert!(close(d.eval(&p).unwrap(), fd, 1e-6, scale), "{} vs {}", d.eval(&p).unwrap(), fd);
        }
    }

    /// sin²+cos² = 1 and angle sums: exact identities, and numeric agreement with f64 cos/sin.
    #[test]
    fn trigonometric_identities(ks in prop::collection::vec(-3i64..=3, JOINTS as usize), off in -4i64..=4, p in point()) {
        let angles: Vec<(u32, i64)> = ks.iter().enumerate().map(|(j, &k)| (j as u32 + 1, k)).collect();
        let offset = PiMultiple::new(off, 2);
        let (c, s) = Expr::trig_sum(&angles, &offset).unwrap();
        nf(&c);
        nf(&s);
        prop_assert_eq!(&c * &c + &s * &s, Expr::one());
        let theta: f64 = angles.iter().map(|&(j, k)| k as f64 * p.q[j as usize - 1]).sum::<f64>()
            + off as f64 * std::f64::consts::FRAC_PI_2;
        // Terms are products of ≤ 9 sines/cosines: magnitude ≤ number of terms.
        prop_assert!(close(c.eval(&p).unwrap(), theta.cos(), 1e-12, c.eval_magnitude(&p).unwrap()));
        prop_assert!(close(s.eval(&p).unwrap(), theta.sin(), 1e-12, s.eval_magnitude(&p).unwrap()));
        // Addition theorem on the symbolic angle vs on the parsed text.
        let text: Vec<String> = angles.iter().map(|&(j, k)| format!("{k}*q{j}")).collect();
        let src = format!("cos({} + {}*pi/2)", text.join(" + "), off);
        prop_assert_eq!(parse(&src).unwrap(), c);
    }

    #[test]
    fn print_parse_round_trip(e in expr()) {
        prop_assert_eq!(parse(&e.to_text()).unwrap(), e.clone());
        // The display pass (recombined angle sums, collected masses) never changes the value.
        prop_assert_eq!(parse(&e.to_display_text()).unwrap(), e.clone());
        prop_assert_eq!(e.to_latex(), e.clone().to_latex());
    }

    /// An independent f64 evaluator of the printed text agrees with `eval`.
    #[test]
    fn printed_text_evaluates_like_the_value(e in expr(), p in point()) {
        let direct = e.eval(&p).unwrap();
        // Both evaluate the same terms in floating point; the rounding differs by ~ε·M.
        let scale = e.eval_magnitude(&p).unwrap();
        for text in [e.to_text(), e.to_display_text()] {
            let v = f64_eval::eval(&text, &p);
            prop_assert!(close(v, direct, 1e-9, scale), "{text}: {v} vs {direct}");
        }
    }

    #[test]
    fn random_strings_never_panic(s in ".{0,40}") {
        if let Ok(e) = parse(&s) {
            prop_assert_eq!(parse(&e.to_text()).unwrap(), e);
        }
    }

    #[test]
    fn near_miss_strings_never_panic(s in "[-+*/^() .0-9qdsincopm_a-z]{0,30}") {
        match parse(&s) {
            Ok(e) => prop_assert_eq!(parse(&e.to_text()).unwrap(), e),
            Err(err) => prop_assert!(err.column >= 1 && err.column <= s.chars().count() + 1),
        }
    }
}

/// A deliberately wrong normal form (products without the sin² rule) is caught:
/// by the invariant check and by the sin² + cos² = 1 identity test, although it
/// evaluates correctly.
#[test]
fn wrong_normal_form_is_caught() {
    let (s, c) = (Expr::sin_q(2), Expr::cos_q(2));
    let bad = s.mul_without_sine_reduction(&s) + &c * &c;
    assert!(bad.check_normal_form().is_err());
    assert_ne!(bad, Expr::one());
    let p = Point::new(&[0.3, 1.1], &[], &[]);
    assert!((bad.eval(&p).unwrap() - 1.0).abs() < 1e-15);
    // The correct product passes both.
    let good = &s * &s + &c * &c;
    assert!(good.check_normal_form().is_ok());
    assert_eq!(good, Expr::one());
}

fn pr_robot() -> (ExprMatrix, Expr) {
    // Kinetic energy of the PR robot, written from the course notes:
    // T = ½ m1 q̇1² + ½ m2 (q̇1² + d_c2² q̇2² − 2 d_c2 s2 q̇1 q̇2) + ½ I_c2zz q̇2².
    let t = parse(
        "1/2*m1*qd1^2 + 1/2*m2*(qd1^2 + d_c2^2*qd2^2 - 2*d_c2*sin(q2)*qd1*qd2) + 1/2*I_c2zz*qd2^2",
    )
    .unwrap();
    // M_ij = ∂²T/∂q̇_i∂q̇_j.
    let m = ExprMatrix::from_fn(2, 2, |i, j| t.diff_qd(i as u32 + 1).diff_qd(j as u32 + 1));
    (m, t)
}

/// LaTeX of the PR robot's inertia matrix, strings written by hand from the notes.
#[test]
fn latex_snapshot_pr_robot() {
    let (m, t) = pr_robot();
    assert_eq!(m[(0, 0)].to_latex(), "m_1 + m_2");
    assert_eq!(m[(0, 1)].to_latex(), "-m_2 d_{c2} s_2");
    assert_eq!(m[(1, 0)].to_latex(), "-m_2 d_{c2} s_2");
    assert_eq!(m[(1, 1)].to_latex(), "I_{c2,zz} + m_2 d_{c2}^2");
    assert_eq!(m[(0, 1)].to_text(), "-m2*d_c2*sin(q2)");
    // T = ½ q̇ᵀ M q̇.
    let qd = ExprMatrix::from_fn(2, 1, |i, _| Expr::qd(i as u32 + 1));
    let quad = (qd.transpose() * &m * &qd)[(0, 0)].clone();
    assert_eq!(quad * Expr::ratio(1, 2), t);
    // c_k = q̇ᵀ C_k q̇, C_k = ½(∂M_k/∂q + (∂M_k/∂q)ᵀ − ∂M/∂q_k), M_k the k-th column.
    let ck = |k: usize| {
        let dmk = ExprMatrix::from_fn(2, 2, |i, j| m[(i, k)].diff_q(j as u32 + 1));
        let dm = m.map(|e| e.diff_q(k as u32 + 1));
        (&dmk + dmk.transpose() - dm).map(|e| e * Expr::ratio(1, 2))
    };
    let c1 = (qd.transpose() * ck(0) * &qd)[(0, 0)].clone();
    assert_eq!(c1.to_latex(), "-m_2 d_{c2} c_2 \\dot q_2^2");
    assert!((qd.transpose() * ck(1) * &qd)[(0, 0)].is_zero());
}

/// Structural properties of the PR robot: M symmetric, m_22 constant, no q1, Ṁ − 2S skew.
#[test]
fn pr_robot_structure() {
    let (m, _) = pr_robot();
    assert!(is_symmetric(&m));
    assert!(!m[(1, 1)].depends_on_q(2) && !m[(1, 1)].depends_on_q(1));
    assert!(m.iter().all(|e| !e.depends_on_q(1)));
    // S with S_kj = Σ_i c_kij q̇_i (Christoffel symbols).
    let n = 2;
    let chr = |k: usize, j: usize, i: usize| {
        let d = |a: usize, b: usize, v: usize| m[(a, b)].diff_q(v as u32 + 1);
        (d(k, j, i) + d(k, i, j) - d(i, j, k)) * Expr::ratio(1, 2)
    };
    let s = ExprMatrix::from_fn(n, n, |k, j| {
        (0..n).map(|i| chr(k, j, i) * Expr::qd(i as u32 + 1)).sum()
    });
    let mdot = m.map(|e| e.time_derivative().unwrap());
    let w = &mdot - s.map(|e| e * Expr::int(2));
    assert!(is_skew_symmetric(&w));
    assert!(!is_skew_symmetric(&mdot));
    assert!(!is_symmetric(&w) || w.iter().all(Expr::is_zero));
    let p = Point::new(&[0.1, 0.7], &[0.3, -0.4], &[0.0, 0.0])
        .with_param("m1", 2.0)
        .with_param("m2", 1.5)
        .with_param("d_c2", 0.4)
        .with_param("I_c2zz", 0.2);
    let mv = eval_matrix(&m, &p).unwrap();
    // m_12 = −m2 d_c2 sin q2, computed directly.
    assert!((mv[(0, 1)] - (-1.5 * 0.4 * 0.7f64.sin())).abs() < 1e-12);
    assert!((mv[(0, 0)] - 3.5).abs() < 1e-12);
}

#[test]
fn angle_sums_are_recombined_in_latex() {
    let e = parse("l1*cos(q1) + l2*cos(q1+q2)").unwrap();
    assert_eq!(e.to_latex(), "l_1 c_1 + l_2 c_{12}");
    assert_eq!(e.to_display_text(), "l1*cos(q1) + l2*cos(q1+q2)");
    assert_eq!(parse("sin(q1+q2+q3)").unwrap().to_latex(), "s_{123}");
    assert_eq!(parse("cos(q1)*cos(q2)").unwrap().to_latex(), "c_1 c_2");
    // Display order: parameters, q, cos/sin, velocities, then accelerations.
    assert_eq!(
        parse("qd2^2 + 2*qdd1").unwrap().to_latex(),
        "\\dot q_2^2 + 2 \\ddot q_1"
    );
    assert_eq!(
        parse("1/2*m2*qd1^2").unwrap().to_latex(),
        "\\frac{1}{2} m_2 \\dot q_1^2"
    );
    assert_eq!(
        parse("theta*n_r^2*g0").unwrap().to_latex(),
        "g_0 n_r^2 \\theta"
    );
}

#[test]
fn constant_angles_reduce_exactly() {
    let half = PiMultiple::new(1, 2);
    assert_eq!(Expr::cos_angle(1, &half).unwrap(), -Expr::sin_q(1));
    assert_eq!(Expr::sin_angle(1, &half).unwrap(), Expr::cos_q(1));
    assert_eq!(
        Expr::cos_angle(3, &PiMultiple::new(1, 1)).unwrap(),
        -Expr::cos_q(3)
    );
    assert_eq!(
        Expr::sin_angle(2, &PiMultiple::new(-1, 2)).unwrap(),
        -Expr::cos_q(2)
    );
    assert_eq!(Expr::cos_const(&half).unwrap(), Expr::zero());
    assert_eq!(Expr::sin_const(&half).unwrap(), Expr::one());
    assert!(Expr::cos_const(&PiMultiple::new(1, 4)).is_err());
    assert!(Expr::sin_const(&PiMultiple::new(1, 3)).is_err());
    assert!(Expr::cos_angle(1, &PiMultiple::new(1, 3)).is_err());
    assert_eq!(parse("sin(q2 + pi/2) - cos(q2)").unwrap(), Expr::zero());
    assert_eq!(parse("cos(pi/3)").unwrap(), Expr::ratio(1, 2));
}

#[test]
fn constructors_and_queries() {
    assert_eq!(Expr::from_decimal_str("0.375").unwrap(), Expr::ratio(3, 8));
    assert_eq!(
        Expr::from_decimal_str("-1.5e-3").unwrap(),
        Expr::ratio(-3, 2000)
    );
    assert!(Expr::from_decimal_str("1.2.3").is_err());
    let big = Expr::int(i64::MAX) * Expr::int(i64::MAX);
    let want = BigInt::from(i64::MAX) * BigInt::from(i64::MAX);
    assert_eq!(big.as_rational(), Some(BigRational::from_integer(want)));
    assert_eq!((&big - &big), Expr::zero());
    let e = parse("m2*d_c2*sin(q2)*qd1 + q3 + 2").unwrap();
    assert_eq!(e.n_terms(), 3);
    assert!(!e.is_constant() && Expr::ratio(1, 3).is_constant());
    let syms: Vec<String> = e.symbols().iter().map(|s| s.to_string()).collect();
    assert_eq!(syms, ["d_c2", "m2", "q2", "q3", "qd1"]);
    assert!(e.depends_on_q(2) && e.depends_on_q(3) && !e.depends_on_q(1));
    assert!(e.depends_on(&Symbol::Qd(1)));
    assert_eq!(e.subs("m2", &Expr::int(0)), parse("q3 + 2").unwrap());
    assert!(parse("qdd1").unwrap().time_derivative().is_err());
    assert!(
        Expr::try_param("q1").is_err()
            && Expr::try_param("2x").is_err()
            && Expr::try_param("sin").is_err()
    );
    assert_eq!("qd2".parse::<Symbol>().unwrap(), Symbol::Qd(2));
    // Missing values are errors, not panics.
    let p = Point::new(&[0.1], &[], &[]);
    assert!(e.eval(&p).is_err());
    let nan = Point::new(&[f64::NAN], &[], &[]);
    assert!(Expr::cos_q(1).eval(&nan).is_err());
}

/// A constant angle r·π is kept with 0 ≤ r < 2 (by hand: 7π/2 = 3π/2 + 2π, −π/2 = 3π/2 − 2π).
#[test]
fn pi_multiples_are_reduced_to_one_turn() {
    use dynbook::symbolic::PiMultiple;
    let r = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    for (num, den, want) in [
        (3, 2, r(3, 2)),
        (7, 2, r(3, 2)),
        (-1, 2, r(3, 2)),
        (4, 1, r(0, 1)),
        (1, 3, r(1, 3)),
    ] {
        assert_eq!(PiMultiple::new(num, den).ratio(), &want, "{num}/{den}");
    }
}

#[test]
fn parse_errors_name_the_column() {
    let cases = [
        ("m2*", 4, "a number, symbol or '('"),
        ("1/q1", 3, "a nonzero constant divisor"),
        ("1/(2-2)", 3, "a nonzero constant divisor"),
        ("(m1 + m2", 9, "')'"),
        ("m1 m2", 4, "an operator or the end of the expression"),
        ("qd1^-1", 5, "an integer exponent from 0 to 64"),
        (
            "cos(q1 + 1)",
            5,
            "an angle: integer multiples of joint angles q_i (at most 64) plus a rational multiple of pi",
        ),
        // An angle is linear in the joint angles: no power of q_i, no parameter, no
        // velocity.
        (
            "cos(q1^2)",
            5,
            "an angle: integer multiples of joint angles q_i (at most 64) plus a rational multiple of pi",
        ),
        (
            "sin(2*q1 + m1)",
            5,
            "an angle: integer multiples of joint angles q_i (at most 64) plus a rational multiple of pi",
        ),
        (
            "cos(qd1)",
            5,
            "an angle: integer multiples of joint angles q_i (at most 64) plus a rational multiple of pi",
        ),
        (
            "sin(q1 + pi/3)",
            5,
            "an angle whose constant part has a rational sine and cosine (a multiple of pi/2)",
        ),
        (
            "2*pi",
            3,
            "a number, symbol or '(' (pi is allowed only inside sin and cos)",
        ),
        ("q0", 1, "a joint index from 1 to 1048576"),
        ("m1 # 2", 4, "a number, symbol, operator or parenthesis"),
    ];
    for (src, col, expected) in cases {
        let err = parse(src).unwrap_err();
        assert_eq!(
            (err.column, err.expected.as_str()),
            (col, expected),
            "{src}"
        );
    }
    assert_eq!(
        parse("m2*").unwrap_err().to_string(),
        "expression \"m2*\" at column 4: expected a number, symbol or '('"
    );
    let deep = "(".repeat(10_000);
    assert!(parse(&deep).is_err());
}

/// nalgebra products of rotation matrices: R_z(q1) R_z(q2) = R_z(q1 + q2) exactly.
#[test]
fn nalgebra_products() {
    let rz = |c: Expr, s: Expr| {
        Matrix3::new(
            c.clone(),
            -s.clone(),
            Expr::zero(),
            s,
            c,
            Expr::zero(),
            Expr::zero(),
            Expr::zero(),
            Expr::one(),
        )
    };
    let r = rz(Expr::cos_q(1), Expr::sin_q(1)) * rz(Expr::cos_q(2), Expr::sin_q(2));
    let (c12, s12) = Expr::trig_sum(&[(1, 1), (2, 1)], &PiMultiple::zero()).unwrap();
    assert_eq!(&r, &rz(c12, s12));
    let rrt = &r * r.transpose();
    assert_eq!(rrt, Matrix3::identity());
}

#[test]
fn command_line() {
    use std::process::Command;
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_dynbook"))
            .arg("expr")
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, out, _) = run(&["--equal", "sin(q1+q2)", "sin(q1)*cos(q2) + cos(q1)*sin(q2)"]);
    assert_eq!((code, out.as_str()), (Some(0), "equal\n"));
    let (code, out, _) = run(&["--equal", "sin(q1)^2", "1"]);
    assert_eq!(
        (code, out.as_str()),
        (Some(1), "not equal: A - B = -cos(q1)^2\n")
    );
    let (code, _, err) = run(&["m2*"]);
    assert_eq!(code, Some(2));
    assert_eq!(
        err,
        "dynbook: error: expression \"m2*\" at column 4: expected a number, symbol or '('\n"
    );
    let (code, out, _) = run(&["--diff", "q2", "--latex", "--", "-m2*d_c2*sin(q2)"]);
    assert_eq!((code, out.as_str()), (Some(0), "-m_2 d_{c2} c_2\n"));
    let (code, _, _) = run(&["--diff", "q0", "q1"]);
    assert_eq!(code, Some(2));
}

/// An independent floating-point evaluator of the plain-text syntax (no exactness,
/// real sin/cos of the printed angle), used to check printing.
mod f64_eval {
    use dynbook::symbolic::Point;

    pub fn eval(src: &str, p: &Point) -> f64 {
        let toks: Vec<char> = src.chars().filter(|c| !c.is_whitespace()).collect();
        let mut e = E { t: toks, i: 0, p };
        let v = e.sum();
        assert_eq!(e.i, e.t.len(), "trailing input in {src}");
        v
    }

    struct E<'a> {
        t: Vec<char>,
        i: usize,
        p: &'a Point,
    }

    impl E<'_> {
        fn peek(&self) -> Option<char> {
            self.t.get(self.i).copied()
        }
        fn sum(&mut self) -> f64 {
            let mut v = self.prod();
            while let Some(c @ ('+' | '-')) = self.peek() {
                self.i += 1;
                let r = self.prod();
                v = if c == '+' { v + r } else { v - r };
            }
            v
        }
        fn prod(&mut self) -> f64 {
            let mut v = self.unary();
            while let Some(c @ ('*' | '/')) = self.peek() {
                self.i += 1;
                let r = self.unary();
                v = if c == '*' { v * r } else { v / r };
            }
            v
        }
        fn unary(&mut self) -> f64 {
            if self.peek() == Some('-') {
                self.i += 1;
                return -self.unary();
            }
            let b = self.atom();
            if self.peek() == Some('^') {
                self.i += 1;
                let n = self.number();
                return b.powf(n);
            }
            b
        }
        fn number(&mut self) -> f64 {
            let s = self.i;
            while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.') {
                self.i += 1;
            }
            self.t[s..self.i]
                .iter()
                .collect::<String>()
                .parse()
                .unwrap()
        }
        fn atom(&mut self) -> f64 {
            match self.peek() {
                Some('(') => {
                    self.i += 1;
                    let v = self.sum();
                    assert_eq!(self.peek(), Some(')'));
                    self.i += 1;
                    v
                }
                Some(c) if c.is_ascii_digit() => self.number(),
                _ => {
                    let s = self.i;
                    while self
                        .peek()
                        .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
                    {
                        self.i += 1;
                    }
                    let name: String = self.t[s..self.i].iter().collect();
                    let idx =
                        |pre: &str| name.strip_prefix(pre).and_then(|d| d.parse::<usize>().ok());
                    match name.as_str() {
                        "sin" | "cos" => {
                            let a = self.atom();
                            if name == "sin" { a.sin() } else { a.cos() }
                        }
                        "pi" => std::f64::consts::PI,
                        _ => {
                            if let Some(k) = idx("qdd") {
                                self.p.qdd[k - 1]
                            } else if let Some(k) = idx("qd") {
                                self.p.qd[k - 1]
                            } else if let Some(k) = idx("q") {
                                self.p.q[k - 1]
                            } else {
                                self.p.params[&name]
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Monomials of the reference implementation: atom name → exponent.
type RefMono = std::collections::BTreeMap<String, u32>;
type RefPoly = std::collections::BTreeMap<RefMono, BigRational>;

fn to_ref(e: &Expr) -> RefPoly {
    let mut out = RefPoly::new();
    for (f, c) in e.terms_for_test() {
        let m: RefMono = f.into_iter().collect();
        assert!(out.insert(m, c).is_none(), "monomial stored twice in {e:?}");
    }
    out
}

fn ref_add(p: &mut RefPoly, m: RefMono, c: BigRational) {
    let e = p
        .entry(m)
        .or_insert_with(|| BigRational::from_integer(0.into()));
    *e += c;
}

/// Naive product (every pair of terms, exponents in maps), then a separate
/// pass rewriting `sin^e` (e ≥ 2) one `sin² = 1 − cos²` at a time until none
/// is left: an independent second computation of the normal form.
fn ref_mul(a: &RefPoly, b: &RefPoly) -> RefPoly {
    let mut work: Vec<(RefMono, BigRational)> = Vec::new();
    for (ma, ca) in a {
        for (mb, cb) in b {
            let mut m = ma.clone();
            for (k, e) in mb {
                *m.entry(k.clone()).or_insert(0) += e;
            }
            work.push((m, ca * cb));
        }
    }
    let mut out = RefPoly::new();
    while let Some((mut m, c)) = work.pop() {
        let Some(s) = m
            .iter()
            .find(|(k, e)| k.starts_with("s:") && **e >= 2)
            .map(|(k, _)| k.clone())
        else {
            ref_add(&mut out, m, c);
            continue;
        };
        let e = m[&s] - 2;
        if e == 0 {
            m.remove(&s);
        } else {
            m.insert(s.clone(), e);
        }
        let mut mc = m.clone();
        *mc.entry(format!("c:{}", &s[2..])).or_insert(0) += 2;
        work.push((m, c.clone()));
        work.push((mc, -c));
    }
    out.retain(|_, c| *c != BigRational::from_integer(0.into()));
    out
}

proptest! {
    #![proptest_config(config())]

    /// The hash-accumulated product equals the naive reference product term by term.
    #[test]
    fn product_matches_naive_reference(a in expr(), b in expr()) {
        let ab = &a * &b;
        nf(&ab);
        prop_assert_eq!(to_ref(&ab), ref_mul(&to_ref(&a), &to_ref(&b)));
    }

    /// Sums and derivatives of large operands agree with the reference too.
    #[test]
    fn sums_of_products_match_reference(a in expr(), b in expr(), c in expr()) {
        let (ra, rb, rc) = (to_ref(&a), to_ref(&b), to_ref(&c));
        let lhs = &a * &b - &a * &c;
        nf(&lhs);
        let mut want = ref_mul(&ra, &rb);
        for (m, k) in ref_mul(&ra, &rc) {
            ref_add(&mut want, m, -k);
        }
        want.retain(|_, c| *c != BigRational::from_integer(0.into()));
        prop_assert_eq!(to_ref(&lhs), want);
    }

    /// Coefficients near the i64 limits: the small-rational fast paths fall back
    /// to big rationals on overflow and return to the small form when they fit.
    #[test]
    fn coefficient_overflow_falls_back_exactly(
        p1 in prop_oneof![any::<i64>(), (i64::MAX - 3)..=i64::MAX, i64::MIN..=(i64::MIN + 3), -5i64..=5],
        q1 in prop_oneof![1i64..=i64::MAX, (i64::MAX - 3)..=i64::MAX, 1i64..=6],
        p2 in prop_oneof![any::<i64>(), (i64::MAX - 3)..=i64::MAX, i64::MIN..=(i64::MIN + 3), -5i64..=5],
        q2 in prop_oneof![1i64..=i64::MAX, (i64::MAX - 3)..=i64::MAX, 1i64..=6],
    ) {
        let r = |p: i64, q: i64| BigRational::new(BigInt::from(p), BigInt::from(q));
        let (x, y) = (Expr::ratio(p1, q1), Expr::ratio(p2, q2));
        let (rx, ry) = (r(p1, q1), r(p2, q2));
        let m = Expr::param("m1");
        for (got, want) in [
            (&x * &y, &rx * &ry),
            (&x + &y, &rx + &ry),
            (&x - &y, &rx - &ry),
            (&x * &x * &y, &rx * &rx * &ry),
        ] {
            nf(&got);
            prop_assert_eq!(got.as_rational(), Some(want.clone()));
            // The same arithmetic on coefficients of a monomial.
            let gm = (&x * &m) * (&y * &m) ;
            nf(&gm);
            prop_assert_eq!(gm.diff_param("m1").diff_param("m1"), Expr::rational(&rx * &ry * BigRational::from_integer(2.into())));
        }
        // Big intermediate results that reduce back to small ones.
        let back = (&x * &y) * (Expr::rational(ry.recip_or_zero()));
        nf(&back);
        prop_assert_eq!(back, if p2 == 0 { Expr::zero() } else { x.clone() });
    }
}

trait RecipOrZero {
    fn recip_or_zero(&self) -> BigRational;
}

impl RecipOrZero for BigRational {
    fn recip_or_zero(&self) -> BigRational {
        if *self == BigRational::from_integer(0.into()) {
            self.clone()
        } else {
            self.recip()
        }
    }
}

/// The reference comparison catches a product that skips the sine rule.
#[test]
fn naive_reference_catches_missing_sine_rule() {
    let a = Expr::sin_q(1) * Expr::param("m1") + Expr::cos_q(2);
    let b = Expr::sin_q(1) - Expr::qd(2);
    let want = ref_mul(&to_ref(&a), &to_ref(&b));
    assert_eq!(to_ref(&(&a * &b)), want);
    assert_ne!(to_ref(&a.mul_without_sine_reduction(&b)), want);
}

// ------------------------------------------------- decimals and rounded coefficients

/// The coefficient `n / (2^a 5^b)` times `m1`.
fn decimal_term(n: i64, a: u32, b: u32) -> Expr {
    Expr::ratio(n, 2i64.pow(a) * 5i64.pow(b)) * Expr::param("m1")
}

/// The check of a rounded expression: at the point, the printed (rounded) value is
/// within `½·10^(1−digits)` of the sum of the absolute values of the exact terms. The
/// slack `1e-12 · scale` covers the f64 evaluation of both sides (a few ulps per term).
fn within_rounding_bound(exact: &Expr, printed: &Expr, digits: u32, p: &Point) -> bool {
    let (x, y) = (exact.eval(p).unwrap(), printed.eval(p).unwrap());
    let scale = exact.eval_magnitude(p).unwrap();
    (x - y).abs() <= 0.5 * 10f64.powi(1 - digits as i32) * scale + 1e-12 * (1.0 + scale)
}

proptest! {
    #![proptest_config(config())]

    /// A coefficient that came from decimals (denominator 2^a 5^b with b ≥ 1) prints as
    /// an exact decimal in text and LaTeX, and reads back as the same value; Rust's own
    /// f64 parser, an independent route, reads the same number.
    #[test]
    fn decimals_print_as_decimals(n in -100000i64..100000, a in 0u32..6, b in 1u32..6) {
        prop_assume!(n % 5 != 0);
        let e = decimal_term(n, a, b);
        let text = e.to_text();
        let coeff = text.strip_suffix("*m1").unwrap_or(&text);
        let exact = n as f64 / (2f64.powi(a as i32) * 5f64.powi(b as i32));
        prop_assert!(coeff.contains('.') || exact.fract() == 0.0, "{text}");
        prop_assert!(!coeff.contains('/'), "{text}");
        let read: f64 = coeff.parse().unwrap();
        prop_assert!((read - exact).abs() <= 1e-15 * exact.abs(), "{coeff} vs {exact}");
        prop_assert_eq!(parse(&text).unwrap(), e.clone());
        prop_assert_eq!(parse(&e.to_display_text()).unwrap(), e.clone());
        prop_assert!(!e.to_latex().contains("\\frac"), "{}", e.to_latex());
    }

    /// Fractions of the formulas keep their form: halves, quarters, thirds, twelfths.
    #[test]
    fn other_fractions_stay_fractions(n in 1i64..1000, d in prop::sample::select(vec![2i64, 4, 8, 3, 12, 6, 7])) {
        prop_assume!(n % d != 0);
        let e = Expr::ratio(n, d) * Expr::param("m1");
        prop_assert!(e.to_text().contains('/'), "{}", e.to_text());
        prop_assert!(e.to_latex().contains("\\frac"), "{}", e.to_latex());
    }

    /// Rounded coefficients stay within the stated bound at random points, for random
    /// expressions with random rational coefficients.
    #[test]
    fn rounded_coefficients_stay_within_the_bound(e in expr(), k in 1i64..1000, p in point(), digits in 1u32..9) {
        let e = &e * &Expr::ratio(k, 7);
        let r = e.round_coefficients(digits);
        nf(&r);
        prop_assert!(within_rounding_bound(&e, &r, digits, &p));
        prop_assert!(r.n_terms() <= e.n_terms());
    }
}

// ------------------------------------------- the decimal number style of numeric pages

/// The numeric pages' style with `digits` significant digits.
fn decimal_style(digits: u32) -> Coefficients {
    Coefficients::Decimal { digits }
}

/// The check of one printed decimal: within `½·10^(1−digits)` of the exact value,
/// relatively (the error of rounding to `digits` significant digits); the slack of
/// 4 ulps covers the two f64 conversions.
fn decimal_within_tolerance(printed: &str, exact: f64, digits: u32) -> bool {
    let Ok(read) = printed.parse::<f64>() else {
        return false;
    };
    (read - exact).abs() <= (0.5 * 10f64.powi(1 - digits as i32) + 4.0 * f64::EPSILON) * exact.abs()
}

/// A sum of `coeff · monomial` over parameters and velocities (no trigonometric
/// factors): its display form only factors, so every printed leaf coefficient is a
/// product of at most [`FACTOR_DEPTH`] rounded numbers.
fn polynomial() -> impl Strategy<Value = Expr> {
    let atom = prop::sample::select(vec!["m1", "m2", "l1", "d_c2", "qd1", "qd2"]);
    prop::collection::vec(
        (
            -2000i64..2000,
            1i64..400,
            prop::collection::vec((atom, 1u32..3), 0..3),
        ),
        1..6,
    )
    .prop_map(|terms| {
        let mut e = Expr::zero();
        for (n, d, fs) in terms {
            let mut t = Expr::ratio(n, d);
            for (a, k) in fs {
                t = &t
                    * &(match a.strip_prefix("qd") {
                        Some(i) => Expr::qd(i.parse().unwrap()),
                        None => Expr::param(a),
                    })
                    .pow(k);
            }
            e = &e + &t;
        }
        e
    })
}

/// Nested factors of the display pass (content, collection), with room to spare.
const FACTOR_DEPTH: i32 = 12;

proptest! {
    #![proptest_config(config())]

    /// One coefficient in the decimal style: no fraction, and the printed decimal is
    /// within the stated relative tolerance of the exact rational, computed in f64
    /// (an independent route); a terminating decimal of at most `digits` digits is
    /// printed exactly. In the exact style the same value keeps its fraction.
    #[test]
    fn decimal_style_is_within_the_stated_tolerance(n in -10i64.pow(9)..10i64.pow(9), d in 1i64..100000, digits in 1u32..9) {
        prop_assume!(n != 0);
        let e = Expr::ratio(n, d) * Expr::param("m1");
        let text = e.printed(Syntax::Text, &Notation::exact().with_coefficients(decimal_style(digits))).text;
        prop_assert!(!text.contains('/'), "{text}");
        let coeff = text.strip_suffix("*m1").unwrap_or(&text);
        let coeff = if coeff == "m1" { "1" } else if coeff == "-m1" { "-1" } else { coeff };
        let exact = n as f64 / d as f64;
        prop_assert!(decimal_within_tolerance(coeff, exact, digits), "{coeff} vs {n}/{d}");
        // Exactly when it is exactly representable in `digits` digits.
        let back = parse(&text).unwrap();
        let nt = Notation::exact().with_coefficients(decimal_style(digits));
        let rounded = e.printed(Syntax::Latex, &nt).rounded;
        prop_assert_eq!(rounded, back != e, "{}", text);
        prop_assert_eq!(e.printed(Syntax::Text, &nt).rounded, rounded);
        if e.to_latex().contains("\\frac") {
            // Not a decimal of the robot file: the exact style keeps the fraction.
            prop_assert!(e.printed(Syntax::Text, &Notation::exact().with_coefficients(Coefficients::Exact)).text.contains('/'));
        }
    }

    /// A whole sum in the decimal style parses back to within the bound of the rounding
    /// at random points: each term's printed coefficient is a product of at most
    /// FACTOR_DEPTH numbers, each within ε = ½·10^(1−digits) relatively, so the error is
    /// at most ((1 + ε)^FACTOR_DEPTH − 1) times the sum of the absolute values of the terms.
    #[test]
    fn decimal_style_sums_stay_within_the_bound(e in polynomial(), p in point(), digits in 3u32..9) {
        let text = e.printed(Syntax::Text, &Notation::exact().with_coefficients(decimal_style(digits))).text;
        prop_assert!(!text.contains('/'), "{text}");
        let back = parse(&text).unwrap();
        let eps = 0.5 * 10f64.powi(1 - digits as i32);
        let (x, y) = (e.eval(&p).unwrap(), back.eval(&p).unwrap());
        let scale = e.eval_magnitude(&p).unwrap();
        let bound = ((1.0 + eps).powi(FACTOR_DEPTH) - 1.0) * scale + 1e-12 * (1.0 + scale);
        prop_assert!((x - y).abs() <= bound, "{text}: {x} vs {y}");
    }
}

/// The tolerance check catches a wrong rounding: one digit fewer than claimed, or a
/// truncation instead of rounding to nearest.
#[test]
fn decimal_tolerance_check_catches_a_wrong_rounding() {
    let printed = |e: &Expr, digits| {
        let t = e
            .printed(
                Syntax::Text,
                &Notation::exact().with_coefficients(decimal_style(digits)),
            )
            .text;
        t.strip_suffix("*m1").unwrap().to_owned()
    };
    let seventh = Expr::ratio(1, 7) * Expr::param("m1");
    assert!(decimal_within_tolerance(
        &printed(&seventh, 6),
        1.0 / 7.0,
        6
    ));
    assert!(!decimal_within_tolerance(
        &printed(&seventh, 5),
        1.0 / 7.0,
        6
    ));
    // 1.0999995 rounds to 1.1; truncated it would be 1.09999.
    let x = Expr::ratio(10999995, 10_000_000) * Expr::param("m1");
    assert_eq!(printed(&x, 6), "1.1");
    assert!(decimal_within_tolerance(&printed(&x, 6), 1.0999995, 6));
    assert!(!decimal_within_tolerance("1.09999", 1.0999995, 6));
}

/// Symbolic pages keep the fractions of the formulas and the file's decimals; numeric
/// pages print every coefficient as a decimal, marking the rounded ones.
#[test]
fn number_styles_of_symbolic_and_numeric_pages() {
    let e = parse("1/2*m1*qd1^2 + 1081/3750*qd1*qd2 + 3/2*qd3^2 + 0.96*cos(q2)").unwrap();
    let exact = e
        .printed(
            Syntax::Latex,
            &Notation::exact().with_coefficients(Coefficients::Exact),
        )
        .text;
    assert_eq!(exact, e.to_latex());
    assert!(exact.contains("\\frac{1}{2}") && exact.contains("\\frac{1081}{3750}"));
    let nt = Notation::exact().with_coefficients(decimal_style(6));
    let printed = e.printed(Syntax::Latex, &nt);
    let numeric = printed.text;
    assert!(!numeric.contains("\\frac"), "{numeric}");
    // Only the non-terminating 1081/3750 is rounded: without it nothing is.
    assert!(printed.rounded, "{numeric}");
    let rest = parse("1/2*m1*qd1^2 + 3/2*qd3^2 + 0.96*cos(q2)").unwrap();
    assert!(!rest.printed(Syntax::Latex, &nt).rounded);
    assert!(Expr::ratio(1081, 3750).printed(Syntax::Latex, &nt).rounded);
    assert!(numeric.contains("0.96") && numeric.contains("1.5") && numeric.contains("0.5"));
}

#[test]
fn decimal_examples_of_the_issue() {
    // SCARA: m_11 = 0.96 c_2 + 1.7616, g_0 = 9.81 (issue 11).
    let e = parse("24/25*cos(q2) + 1101/625").unwrap();
    assert_eq!(e.to_latex(), "0.96 c_2 + 1.7616");
    assert_eq!(parse("-981/100").unwrap().to_text(), "-9.81");
    assert_eq!(parse("1/2*m1").unwrap().to_text(), "1/2*m1");
}

/// The bound check can fail: coefficients rounded to fewer digits than claimed, or
/// truncated one digit short, are caught at some point.
#[test]
fn rounding_check_catches_a_wrong_rounding() {
    let e = parse("2/3*m1*cos(q1) + 5/7*qd1^2").unwrap();
    let p = Point::new(&[0.3], &[0.7], &[0.0]).with_param("m1", 1.3);
    assert!(within_rounding_bound(&e, &e.round_coefficients(6), 6, &p));
    assert!(!within_rounding_bound(&e, &e.round_coefficients(4), 6, &p));
    let truncated = parse("0.66666*m1*cos(q1) + 0.71428*qd1^2").unwrap();
    assert!(!within_rounding_bound(&e, &truncated, 6, &p));
}

// ---------------------------------------------------------------------------
// Display simplification (issue 11): a short form, checked to equal the value.

use crate::common::derive_strategies;

/// `cos`, `sin` of the sum of the joints in `set` times a random rational, summed:
/// values whose short form uses angle sums of any joint set and their products.
fn angle_sum_expr() -> impl Strategy<Value = Expr> {
    let atom = (
        prop::collection::btree_set(1..=JOINTS, 1..=3),
        any::<bool>(),
        -3i64..=3,
    )
        .prop_map(|(set, sin, k)| {
            let angle: Vec<String> = set.iter().map(|j| format!("q{j}")).collect();
            let f = if sin { "sin" } else { "cos" };
            parse(&format!("{k}*{f}({})", angle.join("+"))).unwrap()
        });
    (
        prop::collection::vec((atom.clone(), atom), 1..=3),
        prop::sample::select(&["m2", "I_c2zz", "l1*d_c2", "qd1*qd2"][..]),
    )
        .prop_map(|(pairs, p)| {
            let p = parse(p).unwrap();
            pairs.into_iter().map(|(a, b)| &p * &a * &b).sum::<Expr>()
        })
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-display", 64))]

    /// The display form of random values and random angle-sum products normalises back
    /// to the value (the check inside `display` passes), in both printed syntaxes.
    #[test]
    fn display_form_parses_back_equal(e in expr(), f in angle_sum_expr()) {
        for v in [&e, &f] {
            let t = v.display().unwrap();
            prop_assert_eq!(&parse(&t.to_text()).unwrap(), v);
            prop_assert_eq!(t.to_latex(), v.to_latex());
            prop_assert_eq!(t.to_text(), v.to_display_text());
        }
    }

    /// A second computation: the display text evaluates like the value in floating point.
    #[test]
    fn display_form_evaluates_like_the_value(f in angle_sum_expr(), p in point()) {
        let direct = f.eval(&p).unwrap();
        let text = f.to_display_text();
        let v = f64_eval::eval(&text, &p);
        // Both sum O(terms) products of factors of magnitude <= 2: rounding ~ ε·scale.
        prop_assert!(close(v, direct, 1e-9, f.eval_magnitude(&p).unwrap()), "{text}: {v} vs {direct}");
    }
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-display-robots", 12))]

    /// Every entry of M, c and g of random robots (N <= 4) has a display form that
    /// normalises back to it.
    #[test]
    fn robot_entries_display_equal(model in derive_strategies::symbolic_robot(1..=4)) {
        let d = dynbook::lagrange::derive(&model, dynbook::lagrange::DeriveOptions::default()).unwrap();
        let m = &d.data;
        for e in m.m.iter().chain(m.c.iter()).chain(m.g.iter()) {
            let t = e.display().unwrap();
            prop_assert_eq!(&parse(&t.to_text()).unwrap(), e);
        }
    }
}

/// The reproducers of issue 11 print in the short, textbook form (strings written by
/// hand from the course notes' notation).
#[test]
fn display_reproducers_print_short() {
    let latex = |s: &str| parse(s).unwrap().to_latex();
    assert_eq!(latex("I_c3xx*sin(q2+q3)^2"), "I_{c3,xx} s_{23}^2");
    assert_eq!(latex("I_c2xx*sin(q2)^2"), "I_{c2,xx} s_2^2");
    assert_eq!(
        latex("-m2*l1*d_c2*sin(q2)*(qd1 + qd2)"),
        "-m_2 l_1 d_{c2} s_2 \\left(\\dot q_1 + \\dot q_2\\right)"
    );
    assert_eq!(
        latex("m1*(a1 - d_c1)^2"),
        "m_1 \\left(a_1 - d_{c1}\\right)^2"
    );
    // Angle sums of any joint set, their squares and products.
    assert_eq!(latex("l1*cos(q1+q3)"), "l_1 c_{13}");
    assert_eq!(latex("sin(q1+q2+q3)*qd1"), "s_{123} \\dot q_1");
    assert_eq!(latex("d_c3*cos(q2)*cos(q2+q3)"), "d_{c3} c_2 c_{23}");
    assert_eq!(
        latex("m3*(l1 + d_c2*cos(q2))^2"),
        "m_3 \\left(l_1 + d_{c2} c_2\\right)^2"
    );
    // g0 factored, terms collected by the masses.
    assert_eq!(
        latex("g0*(m1*d_c1*cos(q1) + m2*(l1*cos(q1) + d_c2*cos(q1+q2)))"),
        "g_0 \\left(m_1 d_{c1} c_1 + m_2 \\left(l_1 c_1 + d_{c2} c_{12}\\right)\\right)"
    );
    // Pythagoras both ways: 1 − c² is s², 1 − s² is c².
    assert_eq!(latex("1 - cos(q2)^2"), "s_2^2");
    assert_eq!(latex("m2*(1 - sin(q2+q3)^2)"), "m_2 c_{23}^2");
}

/// Operation counts in SymPy's `count_ops` convention, counted by hand:
/// m1*(a1 - d_c1)^2 is ×, power, −; −m2*x/2 is −(unary), /, ×; cos(q2+q3) is cos, +.
#[test]
fn display_op_counts_follow_sympy() {
    let ops = |s: &str| parse(s).unwrap().display().unwrap().count_ops();
    assert_eq!(ops("m1*(a1 - d_c1)^2"), 3);
    assert_eq!(ops("-m2*l1/2"), 3);
    assert_eq!(ops("cos(q2+q3)"), 2);
    assert_eq!(ops("sin(q2)"), 1);
    assert_eq!(ops("-l1 - l2"), 2);
    assert_eq!(ops("3/2*l1*l2"), 3);
    assert_eq!(ops("m2"), 0);
}

/// A candidate is fitted only where the value has its terms with the candidate's
/// coefficients. cos(q1 − q2) = c1 c2 + s1 s2 has both monomials of c_12 = c1 c2 − s1 s2,
/// but s1 s2 with the other sign: writing c_12 + 2 s1 s2 would be longer than the value
/// itself, so it stays c1 c2 + s1 s2 (by hand: no sum of joint angles has these signs).
#[test]
fn a_candidate_needs_its_coefficients_not_only_its_monomials() {
    for text in [
        "cos(q1)*cos(q2) + sin(q1)*sin(q2)",
        "m1*(cos(q1)*cos(q2) + sin(q1)*sin(q2)) + l1*cos(q1+q2)",
    ] {
        let e = parse(text).unwrap();
        assert_eq!(e.display().unwrap().to_text(), text);
    }
}

/// A value that holds only part of a squared angle sum is not written with that square.
/// With q2 taken out, cos(q1+q2+q3) = c_13 c_2 − s_13 s_2, so the terms of c_123² without
/// s_2 are c_13² c_2² + s_13² s_2², with s_2² = 1 − c_2², which is
/// c_2²(2 c_13² − 1) + s_13² (by hand). Times s_2, the fit sees c_123²'s anchor and nine of
/// its thirteen terms; the other four times s_2 have s_2², which is not in a normal form.
/// Skipping such a candidate keeps the form short: counting those four as merely absent
/// would write c_123² s_2 minus a correction. (This kills the `||` → `&&` mutant of the
/// sin² test in `fit`.)
#[test]
fn part_of_a_squared_sum_is_not_written_with_the_square() {
    let e = parse("sin(q2)*(cos(q1+q3)^2*cos(q2)^2 + sin(q1+q3)^2*(1 - cos(q2)^2))").unwrap();
    let text = e.display().unwrap().to_text();
    assert_eq!(
        text,
        "sin(q2)*(cos(q2)^2*(2*cos(q1+q3)^2 - 1) + sin(q1+q3)^2)"
    );
    assert_eq!(parse(&text).unwrap(), e);
    // The same for s_123² = (s_13 c_2 + c_13 s_2)²: its terms without s_2 are
    // s_13² c_2² + c_13² (1 − c_2²).
    let e = parse("sin(q2)*(sin(q1+q3)^2*cos(q2)^2 + cos(q1+q3)^2*(1 - cos(q2)^2))").unwrap();
    let text = e.display().unwrap().to_text();
    assert!(!text.contains("q1+q2+q3"), "{text}");
    assert_eq!(parse(&text).unwrap(), e);
}

/// A deliberately wrong rewrite rule (cos(a + b) expanded with + sin a sin b), injected
/// into the pass, is caught by the check: cos(q1 − q2) = c1 c2 + s1 s2 would be printed
/// as c_{12}. With the true rule the same value displays fine.
/// The `−(a − d)` form and numbers pulled out only when they are a coefficient
/// (strings written by hand, as a textbook prints them).
#[test]
fn display_prefers_the_minus_a_minus_d_form() {
    let latex = |s: &str| parse(s).unwrap().to_latex();
    assert_eq!(
        latex("cos(q2)*sin(q1)*(d_c2 - a2)"),
        "-c_2 s_1 \\left(a_2 - d_{c2}\\right)"
    );
    // Not `0.1 s_1(−10q_3 + 3)`.
    assert_eq!(latex("sin(q1)*(0.3 - q3)"), "-s_1 \\left(q_3 - 0.3\\right)");
    // A sum that starts positive keeps its sign, and so does one mostly positive.
    assert_eq!(
        latex("m3*(-a2 + d_c2 + l1)"),
        "m_3 \\left(l_1 - a_2 + d_{c2}\\right)"
    );
    assert_eq!(
        latex("m3*(-a2 + d_c2 + l2)"),
        "m_3 \\left(-a_2 + d_{c2} + l_2\\right)"
    );
    // A number that is one of the coefficients is still pulled out.
    assert_eq!(
        latex("1/2*m2*l1*d_c2*sin(q2)*(2*qd1 + qd2)"),
        "\\frac{1}{2} m_2 l_1 d_{c2} s_2 \\left(2 \\dot q_1 + \\dot q_2\\right)"
    );
}

proptest! {
    #![proptest_config(config())]

    /// `α k (d_ci − a_i)` for random monomials `k` and rationals `α`: the display form
    /// is `−α k (a_i − d_ci)`, equal to the value (it parses back), and a wrong
    /// negation in the rule is caught by the check.
    #[test]
    fn minus_a_minus_d_form_is_checked(
        n in 1i64..500, d in 1i64..60, i in 1u32..4,
        k in prop::collection::vec(prop::sample::select(vec!["m1", "l1", "g0", "qd1", "cos(q1)", "sin(q2)"]), 1..4),
    ) {
        // A factor of a product (a bare sum keeps its terms as they are).
        let k = k.join("*");
        let e = parse(&format!("{n}/{d}*{k}*(d_c{i} - a{i})")).unwrap();
        let tree = e.display().unwrap();
        prop_assert_eq!(parse(&tree.to_text()).unwrap(), e.clone());
        prop_assert!(tree.to_text().starts_with('-'), "{}", tree.to_text());
        let wrong = format!("{:?}", e.display_with_wrong_negation());
        prop_assert!(e.display_with_wrong_negation().is_err(), "{}", wrong);
        prop_assert_eq!(parse(&e.to_display_text()).unwrap(), e);
    }
}

#[test]
fn wrong_display_rule_is_caught() {
    let e = parse("m2*cos(q1 - q2)").unwrap();
    let err = e.display_with_wrong_rule().unwrap_err();
    assert!(err.display.contains("cos(q1+q2)"), "{}", err.display);
    assert_eq!(parse(&e.display().unwrap().to_text()).unwrap(), e);
    // The printers fall back to a correct form, never the wrong one.
    assert_eq!(parse(&e.to_display_text()).unwrap(), e);
    // The wrong rule is not caught when it is not used: a value without angle sums.
    let plain = parse("m2*cos(q1)").unwrap();
    assert!(plain.display_with_wrong_rule().is_ok());
}

// ---------------------------------------------------------------------------
// Angle bases: absolute angles of blocks of joints (`AngleBasis`).

use dynbook::symbolic::AngleBasis;

/// The block bases over the strategy's joints: {1,2}, {2,3}, {1,2,3}.
fn block_basis() -> impl Strategy<Value = AngleBasis> {
    prop::sample::select(vec![(1u32, 2u32), (2, 3), (1, 3)])
        .prop_map(|b| AngleBasis::with_blocks(&[b]).unwrap())
}

/// The joint derivative computed in a basis, taken back to the default basis.
fn diff_in(e: &Expr, b: &AngleBasis, i: u32, chain_rule: bool) -> Expr {
    let x = e.to_basis(b);
    nf(&x);
    let d = if chain_rule {
        x.diff_q(i)
    } else {
        x.diff_q_without_chain_rule(i)
    };
    d.to_basis(&AngleBasis::joint_angles())
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-basis", 128))]

    /// Converting into a block basis and back is exact, keeps the normal form, and the
    /// value in the block basis evaluates to the same number (the absolute angles
    /// evaluated independently, as sums of the joint values).
    #[test]
    fn basis_round_trip_and_evaluation(a in expr(), b in block_basis(), p in point()) {
        let x = a.to_basis(&b);
        nf(&x);
        let back = x.to_basis(&AngleBasis::joint_angles());
        nf(&back);
        prop_assert_eq!(&back, &a);
        prop_assert_eq!(&x, &a, "equality across bases");
        let (va, vx) = (a.eval(&p).unwrap(), x.eval(&p).unwrap());
        // Both are sums of at most a few hundred rounded products of magnitude
        // `eval_magnitude`: 1e-12 of that scale is loose for rounding, tight for a
        // wrong angle.
        prop_assert!(close(va, vx, 1e-12, a.eval_magnitude(&p).unwrap()), "{va} vs {vx}");
    }

    /// Ring operations commute with the change of basis, also between operands in
    /// different bases (one converted on the fly).
    #[test]
    fn basis_ring_operations(a in expr(), c in expr(), b in block_basis()) {
        let (xa, xc) = (a.to_basis(&b), c.to_basis(&b));
        let joint = AngleBasis::joint_angles();
        prop_assert_eq!((&xa * &xc).to_basis(&joint), &a * &c);
        prop_assert_eq!((&xa + &xc).to_basis(&joint), &a + &c);
        prop_assert_eq!((&xa - &c).to_basis(&joint), &a - &c);
        prop_assert_eq!(&xa * &c, &a * &c);
        nf(&(&xa * &c));
    }

    /// The chain rule through the absolute angles: ∂/∂q_i in the block basis equals the
    /// derivative in the default basis; dependency queries and the time derivative agree.
    #[test]
    fn basis_derivatives(a in expr_with(false), b in block_basis()) {
        let x = a.to_basis(&b);
        for i in 1..=JOINTS {
            prop_assert_eq!(diff_in(&a, &b, i, true), a.diff_q(i), "d/dq{}", i);
            prop_assert_eq!(x.depends_on_q(i), a.depends_on_q(i), "depends on q{}", i);
        }
        prop_assert_eq!(x.symbols(), a.symbols());
        prop_assert_eq!(
            x.time_derivative().unwrap().to_basis(&AngleBasis::joint_angles()),
            a.time_derivative().unwrap()
        );
    }

    /// The printed forms of a value in a block basis parse back (in the default basis)
    /// to the same value, flat and displayed.
    #[test]
    fn basis_printing_parses_back(a in expr(), b in block_basis()) {
        let x = a.to_basis(&b);
        prop_assert_eq!(&parse(&x.to_text()).unwrap(), &a);
        prop_assert_eq!(&parse(&x.to_display_text()).unwrap(), &a);
        // A small value prints exactly as in the default basis (so the pages of small
        // robots do not depend on the basis their derivation used).
        prop_assert_eq!(x.to_text(), a.to_text());
        prop_assert_eq!(x.to_latex(), a.to_latex());
        // So do the styled printers, which take the display pass of the value as it is.
        let exact = Coefficients::Exact;
        prop_assert_eq!(x.printed(Syntax::Text, &Notation::exact().with_coefficients(exact)).text, a.printed(Syntax::Text, &Notation::exact().with_coefficients(exact)).text);
        prop_assert_eq!(x.printed(Syntax::Latex, &Notation::exact().with_coefficients(exact)).text, a.printed(Syntax::Latex, &Notation::exact().with_coefficients(exact)).text);
    }
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-basis-work", 96))]

    /// The work bound of rewriting a value in the joint angles (the regressor's budget,
    /// `Expr::joint_basis_work`) is at least the number of terms the rewrite gives,
    /// counted independently; in the joint angles themselves it is the term count.
    #[test]
    fn basis_work_bounds_the_rewrite(a in expr(), b in block_basis()) {
        let x = a.to_basis(&b);
        let back = x.to_basis(&AngleBasis::joint_angles());
        prop_assert!(x.joint_basis_work() >= back.n_terms() as u128);
        prop_assert!(x.joint_basis_work() >= x.monomials().len() as u128);
        prop_assert_eq!(a.joint_basis_work(), a.n_terms() as u128);
    }
}

/// A derivative without the chain rule through the absolute angles is caught by the
/// comparison with the default basis (the test must be able to fail).
#[test]
fn basis_wrong_chain_rule_is_caught() {
    let b = AngleBasis::with_blocks(&[(1, 3)]).unwrap();
    // m1 cos(q2 + q3): in the block basis cos(φ3 − φ1), which depends on q2 through φ3.
    let a = expr_of("m1*cos(q2+q3) + l1*sin(q1)*cos(q3)");
    assert_eq!(diff_in(&a, &b, 2, true), a.diff_q(2));
    assert_ne!(diff_in(&a, &b, 2, false), a.diff_q(2));
}

fn expr_of(s: &str) -> Expr {
    parse(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

/// An angle sum of consecutive joints of a block is two terms in the block basis
/// (2^(k−1) in the default one), prints as the textbook's c_{234}, and a value that
/// only looks like it depends on q_1 does not.
#[test]
fn basis_keeps_angle_sums_short() {
    let b = AngleBasis::with_blocks(&[(1, 6)]).unwrap();
    let e = expr_of("cos(q2+q3+q4+q5+q6)");
    assert_eq!(e.n_terms(), 16);
    let x = e.to_basis(&b);
    assert_eq!(x.n_terms(), 2);
    assert!(!x.depends_on_q(1));
    assert!(x.depends_on_q(4));
    let y = &x * &expr_of("m2*l1");
    assert_eq!(y.to_latex(), "m_2 l_1 c_{23456}");
    assert_eq!(parse(&y.to_text()).unwrap(), y);
    assert_eq!(b.blocks(), vec![(1, 6)]);
    assert_eq!(
        AngleBasis::with_blocks(&[(2, 2), (1, 1)]).unwrap(),
        AngleBasis::joint_angles(),
        "blocks of one joint change nothing"
    );
    let overlap = AngleBasis::with_blocks(&[(1, 3), (3, 4)]).unwrap_err();
    assert!(overlap.to_string().contains("share a joint"), "{overlap}");
}

/// Joints are numbered 1 to 2^20 = 1 048 576 (the parser's documented range): a block
/// may end at the last joint, not one past it, and index 0 is refused.
#[test]
fn blocks_accept_exactly_the_joint_range() {
    let last = 1u32 << 20;
    assert!(parse(&format!("q{last}")).is_ok());
    assert!(parse(&format!("q{}", last + 1)).is_err());
    let b = AngleBasis::with_blocks(&[(last - 1, last)]).unwrap();
    assert_eq!(b.blocks(), vec![(last - 1, last)]);
    for bad in [(last, last + 1), (0, 2)] {
        let err = AngleBasis::with_blocks(&[bad]).unwrap_err();
        assert!(err.to_string().contains("joint"), "{bad:?}: {err}");
    }
}

/// Every printer that stops at a length (`Expr::print` with a budget, named and styled
/// forms, used by pages that show a placeholder past a length) gives exactly the full
/// print when it fits and `None` when it does not, at the boundary and around it.
fn assert_bounded_prints_agree(x: &Expr) {
    let names = [Some("\\theta".to_owned()), None, Some("\\psi".to_owned())];
    let style = Coefficients::Decimal { digits: 4 };
    let full = [
        x.to_latex(),
        x.printed(
            Syntax::Latex,
            &Notation::exact().with_joints(names.to_vec()),
        )
        .text,
        x.printed(
            Syntax::Latex,
            &Notation::exact()
                .with_joints(names.to_vec())
                .with_coefficients(style),
        )
        .text,
    ];
    for (k, f) in full.iter().enumerate() {
        let n = f.len();
        for max in [0, n / 2, n.saturating_sub(1), n, n + 1, usize::MAX] {
            let got = match k {
                0 => x
                    .print(Syntax::Latex, &Notation::exact().within(max))
                    .map(|p| p.text),
                1 => x
                    .print(
                        Syntax::Latex,
                        &Notation::exact().with_joints(names.to_vec()).within(max),
                    )
                    .map(|p| p.text),
                _ => x
                    .print(
                        Syntax::Latex,
                        &Notation::exact()
                            .with_joints(names.to_vec())
                            .with_coefficients(style)
                            .within(max),
                    )
                    .map(|p| p.text),
            };
            let want = (n <= max).then(|| f.clone());
            assert_eq!(got, want, "printer {k}, max {max}, value {}", x.to_text());
        }
    }
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-bounded-printing", 128))]

    /// Bounded printing agrees with full printing on random values in random bases.
    #[test]
    fn bounded_printing_agrees_with_full_printing(a in expr(), b in block_basis()) {
        assert_bounded_prints_agree(&a);
        assert_bounded_prints_agree(&a.to_basis(&b));
    }
}

/// The same on values too large to print through the joint angles, which take the
/// checked display in absolute angles, and on one past its term limit (plain form).
#[test]
fn bounded_printing_agrees_on_large_block_values() {
    let b = AngleBasis::with_blocks(&[(1, 10)]).unwrap();
    let sum = |k: u32| {
        (1..=k)
            .map(|j| format!("q{j}"))
            .collect::<Vec<_>>()
            .join("+")
    };
    let mid = expr_of(&format!(
        "m1*cos({}) + l2*sin({}) + m3*l1*cos({})*sin(q2)",
        sum(10),
        sum(9),
        sum(8)
    ))
    .to_basis(&b);
    // Printed through the absolute angles (the joint-angle expansion is too large).
    assert!(
        mid.to_latex().contains("c_{1,2,3,4,5,6,7,8,9,10}"),
        "{}",
        mid.to_latex()
    );
    assert_bounded_prints_agree(&mid);
    let big = (&mid + &Expr::one()) * (&mid + &expr_of("d_c1")) * (&mid + &expr_of("I_c1zz"));
    assert_bounded_prints_agree(&big);
    // Past the display pass's term limit, in the default basis: the plain form, whose
    // length the printer bounds from below by its term count before collecting it.
    let plain = expr_of("(m1 + m2 + l1 + l2 + cos(q1) + sin(q2) + d_c1 + I_c1zz)^3");
    assert!(plain.n_terms() > 64);
    assert_bounded_prints_agree(&plain);
    // Angle sums of up to seven joints in the plain form: 98 terms that recombine into
    // three (the printer's lower bound on the recombined length must not cut them).
    let sums =
        expr_of("m1*cos(q1+q2+q3+q4+q5+q6+q7) + l1*sin(q1+q2+q3+q4+q5+q6) + d_c1*cos(q2+q3)*qd1");
    assert_eq!(sums.n_terms(), 98);
    assert!(
        sums.to_latex().contains("c_{1234567}"),
        "{}",
        sums.to_latex()
    );
    assert_bounded_prints_agree(&sums);
}

/// A bounded printer that ignored its bound would be caught by the comparison above.
#[test]
fn a_bounded_printer_that_ignores_its_bound_is_caught() {
    let x = expr_of("m1*cos(q1) + l2*sin(q2)");
    let ignoring = |max: usize| {
        let _ = max;
        Some(x.to_latex())
    };
    let n = x.to_latex().len();
    assert_ne!(
        ignoring(n - 1),
        x.print(Syntax::Latex, &Notation::exact().within(n - 1))
            .map(|p| p.text)
    );
    assert_eq!(
        x.print(Syntax::Latex, &Notation::exact().within(n))
            .map(|p| p.text),
        Some(x.to_latex())
    );
}

/// Powers of sines written in an expression reduce by sin² = 1 − cos² to one normal form
/// whichever way they are built: as powers and products of sines (each product of two
/// normal forms meets at most sin², reduced as it appears; up to nine sines in one
/// monomial, exponents past 64 reached by products) against products of polynomials in
/// the cosines, which never meet a sine. Each value is also compared with the power of
/// the sines computed in floating point. (Single monomials with high sine powers reach
/// the accumulator's binomial reduction: see the test after this one.)
#[test]
fn sine_powers_reduce_alike_by_every_path() {
    let q = [0.3, -1.1, 0.7, 2.0, -0.4, 1.3, 0.9, -2.2, 0.5];
    let (m1, l1) = (1.7, 0.6);
    let s = |j: usize| f64::sin(q[j - 1]);
    let nine_sines: Vec<String> = (1..=9).map(|j| format!("sin(q{j})^2")).collect();
    let nine_cosines: Vec<String> = (1..=9).map(|j| format!("(1 - cos(q{j})^2)")).collect();
    let pairs: Vec<(String, String, f64)> = vec![
        (
            "sin(q1)^3".into(),
            "sin(q1) - sin(q1)*cos(q1)^2".into(),
            s(1).powi(3),
        ),
        (
            "sin(q1)^4".into(),
            "1 - 2*cos(q1)^2 + cos(q1)^4".into(),
            s(1).powi(4),
        ),
        (
            "m1*sin(q1)^5".into(),
            "m1*sin(q1)*(1 - cos(q1)^2)^2".into(),
            m1 * s(1).powi(5),
        ),
        (
            "sin(q1)^4*sin(q2)^6*l1".into(),
            "l1*(1 - cos(q1)^2)^2*(1 - cos(q2)^2)^3".into(),
            l1 * s(1).powi(4) * s(2).powi(6),
        ),
        (
            "sin(q1)^3*sin(q1)^3".into(),
            "(1 - cos(q1)^2)^3".into(),
            s(1).powi(6),
        ),
        (
            nine_sines.join("*"),
            nine_cosines.join("*"),
            (1..=9).map(|j| s(j).powi(2)).product(),
        ),
        // Exponents above 64 cannot be written: products of powers reach them.
        (
            "sin(q2)^61*sin(q2)^61".into(),
            "(1 - cos(q2)^2)^61".into(),
            s(2).powi(122),
        ),
        (
            "sin(q2)^61*sin(q2)^62".into(),
            "sin(q2)*(1 - cos(q2)^2)^61".into(),
            s(2).powi(123),
        ),
    ];
    let p = Point::new(&q, &[0.0; 9], &[0.0; 9])
        .with_param("m1", m1)
        .with_param("l1", l1);
    for (a, b, direct) in &pairs {
        let (x, y) = (expr_of(a), expr_of(b));
        assert_eq!(x, y, "{a} against {b}");
        // The normal form of sin^122 has 62 terms with binomial coefficients up to
        // C(61, 30) ≈ 2.3e17 of alternating sign: its evaluation cancels, so it is
        // compared relative to Σ|terms| (eval_magnitude), with 1e-12 of margin over
        // the ≈1e-16 rounding per operation.
        let v = x.eval(&p).unwrap();
        let scale = x.eval_magnitude(&p).unwrap().max(1.0);
        assert!((v - direct).abs() <= 1e-12 * scale, "{a}: {v} vs {direct}");
    }
    // A wrong reduction is caught: sin⁴ is not 1 − cos⁴.
    assert_ne!(expr_of("sin(q1)^4"), expr_of("1 - cos(q1)^4"));
}

/// Monomials built from named atoms (`Expr::from_monomials`, the regressor's way in)
/// may carry any sine power, unlike products of normal forms (whose sines have exponent
/// at most 1, so that a product meets at most sin²): odd and high powers, beyond the
/// machine-integer binomials, reduce to the same value as the product of cosine
/// polynomials, and evaluate to the power of the sine.
#[test]
fn monomials_with_high_sine_powers_reduce_exactly() {
    use dynbook::symbolic::{AtomName, Monomial};
    use num_rational::BigRational;
    let q: [f64; 2] = [0.4, -1.2];
    /// The monomial's atoms, its value as a product of cosine polynomials, and the
    /// monomial computed in floating point.
    type Case = (Vec<(AtomName, u32)>, String, f64);
    let cases: Vec<Case> = vec![
        (
            vec![(AtomName::Sin(1), 3)],
            "sin(q1)*(1 - cos(q1)^2)".into(),
            q[0].sin().powi(3),
        ),
        (
            vec![
                (AtomName::Cos(1), 1),
                (AtomName::Sin(1), 5),
                (AtomName::Sin(2), 1),
            ],
            "cos(q1)*sin(q1)*(1 - cos(q1)^2)^2*sin(q2)".into(),
            q[0].cos() * q[0].sin().powi(5) * q[1].sin(),
        ),
        (
            vec![
                (AtomName::Sin(1), 4),
                (AtomName::Cos(2), 3),
                (AtomName::Sin(2), 2),
            ],
            "(1 - cos(q1)^2)^2*cos(q2)^3*(1 - cos(q2)^2)".into(),
            q[0].sin().powi(4) * q[1].cos().powi(3) * q[1].sin().powi(2),
        ),
        (
            vec![(AtomName::Sin(1), 7), (AtomName::Sin(2), 6)],
            "sin(q1)*(1 - cos(q1)^2)^3*(1 - cos(q2)^2)^3".into(),
            q[0].sin().powi(7) * q[1].sin().powi(6),
        ),
        // C(65, k) exceeds what the u128 fast path is used for (h ≤ 60).
        (
            vec![(AtomName::Sin(2), 130)],
            "(1 - cos(q2)^2)^13*(1 - cos(q2)^2)^52".into(),
            q[1].sin().powi(130),
        ),
    ];
    let p = Point::new(&q, &[0.0; 2], &[0.0; 2]);
    for (atoms, want, direct) in cases {
        let m = Monomial(atoms);
        let c = BigRational::from_integer((-3).into());
        let got = Expr::from_monomials([(&m, &c)]);
        let want = expr_of(&want) * Expr::int(-3);
        assert_eq!(got, want, "{m:?}");
        // Relative to Σ|terms|: the binomial coefficients of (1 − c²)^65 cancel.
        let scale = got.eval_magnitude(&p).unwrap().max(1.0);
        assert!(
            (got.eval(&p).unwrap() + 3.0 * direct).abs() <= 1e-12 * scale,
            "{m:?}"
        );
    }
}

/// Operation counts in SymPy's sense, worked out by hand: one per `+`/`−` between
/// terms, `×` between factors, power, function and leading unary minus.
#[test]
fn display_operation_counts_by_hand() {
    for (text, ops) in [
        ("a + b*c", 2),                  // +, ×
        ("a*b*c", 2),                    // ×, ×
        ("cos(q1+q2)", 2),               // cos, +
        ("m1*(a1 - d_c1)^2", 3),         // ×, power, −
        ("x*(-a - b + c)", 4),           // unary −, ×, +, −: written −x(a + b − c)
        ("m1*l1^2 + m2*(l1 + l2)^2", 6), // +, ×, power, ×, power, +
        ("x - 1/3", 2),                  // −, /
        ("-1/3", 2),                     // unary −, /
        ("-3/4*a", 3),                   // unary −, /, ×
    ] {
        let d = expr_of(text).display().unwrap();
        assert_eq!(d.count_ops(), ops, "{text}: {}", d.to_text());
    }
}

/// The −(a + b − c) form: a sum whose first term is negative and at least half of
/// whose terms are negative is written with the minus sign outside.
#[test]
fn mostly_negative_sums_put_the_minus_outside() {
    assert_eq!(
        expr_of("x*(-a - b + c)").display().unwrap().to_text(),
        "-x*(a + b - c)"
    );
    // Half negative, first negative: outside too.
    assert_eq!(
        expr_of("x*(-a + b)").display().unwrap().to_text(),
        "-x*(a - b)"
    );
    // First positive: left as it is.
    assert_eq!(
        expr_of("x*(a - b - c)").display().unwrap().to_text(),
        "x*(a - b - c)"
    );
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-hash-pow", 64))]

    /// Equal values hash alike in every basis (the display and LaTeX memos look values
    /// up by hash), and powers by squaring agree with repeated products.
    #[test]
    fn hashes_ignore_the_basis_and_powers_are_products(a in expr(), b in block_basis(), n in 0u32..6) {
        use std::hash::{Hash, Hasher};
        let hash = |e: &Expr| {
            let mut h = std::collections::hash_map::DefaultHasher::new();
            e.hash(&mut h);
            h.finish()
        };
        let x = a.to_basis(&b);
        prop_assert_eq!(&x, &a);
        prop_assert_eq!(hash(&x), hash(&a));
        let product = (0..n).fold(Expr::one(), |p, _| &p * &a);
        prop_assert_eq!(&a.checked_pow(n).unwrap(), &product);
        prop_assert_eq!(&a.pow(n), &product);
    }
}

/// Parameter names in the course notes' LaTeX notation.
#[test]
fn parameter_names_in_latex() {
    for (name, latex) in [
        ("I_c2zz", "I_{c2,zz}"),
        ("d_c2", "d_{c2}"),
        ("m2", "m_2"),
        ("theta", "\\theta"),
    ] {
        assert_eq!(dynbook::symbolic::param_latex(name), latex);
    }
}

/// A monomial splits into its parameter factors and its joint-variable factors.
#[test]
fn monomials_split_into_parameters_and_joint_variables() {
    use dynbook::symbolic::{AtomName, Monomial};
    let m = Monomial(vec![
        (AtomName::Param("m1".into()), 1),
        (AtomName::Cos(1), 1),
        (AtomName::Qd(2), 2),
    ]);
    let (params, joints) = m.split_params();
    assert_eq!(params, Monomial(vec![(AtomName::Param("m1".into()), 1)]));
    assert_eq!(
        joints,
        Monomial(vec![(AtomName::Cos(1), 1), (AtomName::Qd(2), 2)])
    );
    assert_eq!(m.degree(), 4);
}

/// Multiples of π as numbers, reduced to [0, 2π) as the angle is stored.
#[test]
fn pi_multiples_as_numbers() {
    use dynbook::symbolic::PiMultiple;
    use std::f64::consts::PI;
    assert_eq!(PiMultiple::new(1, 2).to_f64(), PI / 2.0);
    assert_eq!(PiMultiple::new(-3, 4).to_f64(), 5.0 * PI / 4.0);
    assert_eq!(PiMultiple::zero().to_f64(), 0.0);
}

/// The styled display text is the display form (the textbook's factored square), with
/// the coefficients in the style: exact, or as decimals.
#[test]
fn styled_display_text_is_the_display_form() {
    let e = expr_of("m1*(a1 - d_c1)^2");
    assert_eq!(
        e.printed(
            Syntax::Text,
            &Notation::exact().with_coefficients(Coefficients::Exact)
        )
        .text,
        "m1*(a1 - d_c1)^2"
    );
    let half = expr_of("1/2*m1*(a1 - d_c1)^2");
    let decimal = Coefficients::Decimal { digits: 6 };
    assert_eq!(
        half.printed(Syntax::Text, &Notation::exact().with_coefficients(decimal))
            .text,
        "0.5*m1*(a1 - d_c1)^2"
    );
}

/// Parse errors say what was found where something else was expected, so a student
/// sees which character of the answer is wrong.
#[test]
fn parse_errors_say_what_was_found() {
    let err = parse("a +* b").unwrap_err().to_string();
    assert!(err.contains("at column 4"), "{err}");
    assert!(err.contains("found '*'"), "{err}");
    let err = parse("sin(q2)^122").unwrap_err().to_string();
    assert!(err.contains("found a number"), "{err}");
}

/// Decimal exponents are accepted up to 1000 and refused past it (a bound on the
/// size of the exact coefficient a literal can ask for).
#[test]
fn decimal_exponents_are_bounded() {
    assert_eq!(parse("1e3").unwrap(), Expr::int(1000));
    assert!(parse("1e1000").is_ok());
    assert!(parse("1e1001").is_err());
    assert!(parse("1e-1001").is_err());
    // A signed exponent: 1e-3 is 1/1000 and 2.5E+2 is 250.
    assert_eq!(parse("1e-3").unwrap(), Expr::ratio(1, 1000));
    assert_eq!(parse("2.5E+2*m1").unwrap(), parse("250*m1").unwrap());
    // The exponent has at most six digits (leading zeros count): 000010 is 10.
    assert_eq!(parse("1e000010").unwrap(), Expr::int(10_000_000_000));
    assert!(parse("1e0000001").is_err());
}

/// A value too large for the joint angles displays through the harmonics of its
/// blocks as the textbook's angle sums: each cos(φ_j − φ_i) as c_{i+1..j}, a sine of a
/// difference with its sign, products across two blocks; a harmonic that is not a sum
/// of distinct joint angles (cos 2φ from a square) leaves the value in the plain form.
/// The expected operation counts are worked out by hand in SymPy's convention.
#[test]
fn block_values_display_as_textbook_angle_sums() {
    let sum = |a: u32, b: u32| {
        (a..=b)
            .map(|j| format!("q{j}"))
            .collect::<Vec<_>>()
            .join("+")
    };
    let one = AngleBasis::with_blocks(&[(1, 10)]).unwrap();
    let text = format!(
        "m1*l1*cos({}) + 2*l2*sin({}) - I_c1zz*sin({})/4 + d_c1*cos({})",
        sum(2, 9),
        sum(3, 10),
        sum(5, 10),
        sum(1, 10)
    );
    let v = expr_of(&text).to_basis(&one);
    let t = v.display_bounded().unwrap().expect("displayed in blocks");
    // m1 l1 c_{2..9}: 2 products + 8 (cosine and 7 plus signs); 2 l2 s_{3..10}: 2 + 8;
    // I_c1zz s_{5..10}/4: 1 product + 1 division + 6; d_c1 c_{1..10}: 1 + 10; and the
    // three signs between the four terms.
    assert_eq!(t.count_ops(), 10 + 10 + 8 + 11 + 3, "{}", t.to_text());
    let latex = t.to_latex();
    for part in [
        "m_1 l_1 c_{23456789}",
        "2 l_2 s_{3,4,5,6,7,8,9,10}",
        "-\\frac{1}{4} I_{c1,zz} s_{5,6,7,8,9,10}",
        "d_{c1} c_{1,2,3,4,5,6,7,8,9,10}",
    ] {
        assert!(latex.contains(part), "{part} in {latex}");
    }
    assert_eq!(parse(&t.to_text()).unwrap().to_basis(&one), v);

    // Two blocks: the harmonics of each multiply.
    let two = AngleBasis::with_blocks(&[(1, 5), (6, 10)]).unwrap();
    let w = expr_of(&format!(
        "m2*cos({})*sin({}) - l1*cos({})*cos({})",
        sum(2, 5),
        sum(7, 10),
        sum(1, 5),
        sum(6, 10)
    ))
    .to_basis(&two);
    let t = w.display_bounded().unwrap().expect("displayed in blocks");
    // m2 c_{2345} s_{7..10}: 2 products + 4 + 4; l1 c_{12345} c_{6..10}: 2 + 5 + 5; one minus.
    assert_eq!(t.count_ops(), 10 + 12 + 1, "{}", t.to_text());
    let latex = t.to_latex();
    assert!(latex.contains("m_2 c_{2345} s_{7,8,9,10}"), "{latex}");
    assert!(latex.contains("- l_1 c_{12345} c_{6,7,8,9,10}"), "{latex}");

    // cos²(φ_10) has the harmonic 2φ_10: no textbook angle sum, so the plain form.
    let c = expr_of(&format!("cos({})", sum(1, 10))).to_basis(&one);
    let square = &(&c * &c) * &expr_of("m1");
    assert!(square.display_bounded().unwrap().is_none());
    assert_eq!(square.to_text(), format!("m1*cos({})^2", sum(1, 10)));
}

/// Nine planar blocks of two joints: cos q_2b = cos(φ_2b − φ_2b−1) is two terms in its
/// block, so the product over the nine blocks has 2^9 = 512 terms, and each of them
/// expands into 512 products of block harmonics that all add up to one. The display in
/// blocks gives back the nine cosines (its cap on those products is 4 × 400 = 1 600).
#[test]
fn block_products_display_as_cosines_within_the_cap() {
    // Π cos q_2b over `n` blocks (2b − 1, 2b), as text and in the basis of the blocks.
    let product_over = |n: u32| {
        let pairs: Vec<(u32, u32)> = (1..=n).map(|b| (2 * b - 1, 2 * b)).collect();
        let basis = AngleBasis::with_blocks(&pairs).unwrap();
        let text = (1..=n)
            .map(|b| format!("cos(q{})", 2 * b))
            .collect::<Vec<_>>()
            .join("*");
        let v = expr_of(&text).to_basis(&basis);
        (text, v)
    };
    let (text, v) = product_over(9);
    assert_eq!(v.n_terms(), 512);
    let shown = v.display_bounded().unwrap().expect("displayed in blocks");
    assert_eq!(shown.to_text(), text);
    // Eleven blocks: 2^11 = 2 048 products per term, past the cap, so the pass stops at
    // the first term instead of expanding 2 048 × 2 048 products, and the value keeps
    // its plain form (the work bound, not a wrong result).
    let (_, v) = product_over(11);
    assert_eq!(v.n_terms(), 2048);
    assert!(v.display_bounded().unwrap().is_none());
}

/// `ExprMap` finds a value by exact equality, in any angle basis, and tells apart
/// values that are not equal even when they are given the same hash.
#[test]
fn expr_map_is_keyed_by_exact_value() {
    use dynbook::symbolic::ExprMap;
    let a = expr_of("m1*cos(q2+q3) + l1*sin(q2)");
    let b = AngleBasis::with_blocks(&[(1, 3)]).unwrap();
    let a_blocks = a.to_basis(&b);
    let mut map = ExprMap::new();
    assert!(map.is_empty());
    let h = ExprMap::<i32>::hash_of(&a);
    assert_eq!(
        ExprMap::<i32>::hash_of(&a_blocks),
        h,
        "equal values hash alike"
    );
    assert_ne!(
        ExprMap::<i32>::hash_of(&expr_of("m1")),
        ExprMap::<i32>::hash_of(&expr_of("m2")),
        "different values are spread over buckets"
    );
    map.insert(h, a.clone(), 1);
    assert!(!map.is_empty());
    assert_eq!(map.get(h, &a_blocks), Some(&1));
    // A different value filed under the same hash (as a collision would) is another key.
    let c = expr_of("m1*cos(q2+q3)");
    assert_eq!(map.get(h, &c), None);
    map.insert(h, c.clone(), 2);
    map.insert(h, a_blocks.clone(), 3);
    assert_eq!(
        (map.get(h, &a), map.get(h, &c), map.len()),
        (Some(&3), Some(&2), 2)
    );
    assert_eq!(map.get(h.wrapping_add(1), &a), None);
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-sums", 64))]

    /// A sum of many values (added pairwise) equals the left fold of `+`.
    #[test]
    fn sums_equal_the_left_fold(v in proptest::collection::vec(expr(), 0..12)) {
        let folded = v.iter().fold(Expr::zero(), |a, b| &a + b);
        let summed: Expr = v.into_iter().sum();
        nf(&summed);
        prop_assert_eq!(summed, folded);
    }
}

/// Display forms whose shape is worked out by hand (operation counts in SymPy's
/// convention): a perfect square with coefficients other than 1, a parameter collected
/// out of the terms that have it, and the plain text in the documented order of atoms
/// (masses and inertias, other parameters, q, cos/sin, q̇).
#[test]
fn display_shapes_worked_out_by_hand() {
    // (2 l1 − 3 l2)²: the power, the minus, two products.
    let square = expr_of("4*l1^2 - 12*l1*l2 + 9*l2^2").display().unwrap();
    assert_eq!(square.count_ops(), 4, "{}", square.to_text());
    assert!(square.to_text().ends_with(")^2"), "{}", square.to_text());
    // Its terms in the order of their symbols, l1 before l2, the sign on the second.
    assert_eq!(square.to_text(), "(2*l1 - 3*l2)^2");
    // l1 (a2 + d2) + d3: one product and two plus signs.
    let collected = expr_of("l1*a2 + l1*d2 + d3").display().unwrap();
    assert_eq!(collected.count_ops(), 3, "{}", collected.to_text());
    // The normal form's text lists the terms in display order, whatever the internal
    // order of the monomials.
    assert_eq!(
        expr_of("qd1 + cos(q1) + l1 + m1 + q2").to_text(),
        "m1 + l1 + q2 + cos(q1) + qd1"
    );
    // A parameter's base is everything before its first underscore.
    assert_eq!(expr_of("k1_x").to_latex(), "\\mathrm{k1}_x");
    assert_eq!(expr_of("d_c2").to_latex(), "d_{c2}");
    // Named joints: q_1 is θ, q_2 keeps its name.
    let names = [Some("\\theta".to_owned()), None];
    assert_eq!(
        expr_of("m1*cos(q1)*qd2")
            .printed(
                Syntax::Latex,
                &Notation::exact().with_joints(names.to_vec())
            )
            .text,
        // A named angle's cosine goes last: `\\cos \\theta \\dot q_2` reads as cos(θ q̇_2).
        "m_1 \\dot q_2 \\cos \\theta"
    );
    assert_eq!(
        expr_of("m1*sin(q2)*qd1")
            .printed(
                Syntax::Latex,
                &Notation::exact().with_joints(names.to_vec())
            )
            .text,
        "m_1 s_2 \\dot{\\theta}"
    );
}

/// Signs and sine squares in display forms, with operation counts worked out by hand: a
/// minus goes in front of a product rather than at the head of a sum in parentheses
/// (`−m1 (l1 − l2)`, not `m1 (−l1 + l2)`), and sin² of a joint or of an angle sum is
/// written as such.
#[test]
fn display_signs_and_sine_squares_worked_out_by_hand() {
    for (text, ops) in [
        // −m1 (l1 − l2): the leading minus, one product, one minus.
        ("m1*l2 - m1*l1", 3),
        // −m1 c1 (l1 − l2) − m2: leading minus, two products, the cosine, two minus signs.
        ("(l2 - l1)*m1*cos(q1) - m2", 6),
        ("-m1*l1*(l2 - l3) - m2", 5),
        // −d_c2 (m1 (3 c1 + 3 s2) − 2 m2 l3 c1): the leading minus, a product for d_c2,
        // one for m1, 3 c1 and 3 s2 (a product and a function each), the plus, the
        // minus, and 2 m2 l3 c1 (three products and the cosine).
        (
            "-3*m1*d_c2*cos(q1) + 2*m2*l3*d_c2*cos(q1) - 3*m1*d_c2*sin(q2)",
            1 + 1 + 1 + 2 + 2 + 1 + 1 + 4,
        ),
        // I s2²: product, power, sine; I s23²: and the plus inside the sine.
        ("I_c2xx*sin(q2)^2", 3),
        ("I_c3xx*sin(q2+q3)^2", 4),
        ("m1*sin(q2)^2*cos(q3) + m2*cos(q2)^2", 5 + 3 + 1),
        (
            "I_c2xx*sin(q2)^2 + I_c3xx*sin(q2+q3)^2 + m3*l2*sin(q2)*sin(q2+q3)",
            3 + 4 + 6 + 2,
        ),
    ] {
        let d = expr_of(text).display().unwrap();
        let shown = d.to_text();
        assert_eq!(d.count_ops(), ops, "{text} displayed as {shown}");
        assert!(!shown.contains("(-"), "{text} displayed as {shown}");
    }
}

/// A plain form of one group (every term has the same mass) printed against a limit of
/// exactly its length fits, and one byte less does not: the printer's running count of
/// the pieces must not stop it at the boundary.
#[test]
fn bounded_printing_of_one_group_at_its_length() {
    let x = expr_of("m1*(l1 + l2 + l3 + l4 + l5 + l6 + l7)^3");
    assert_eq!(x.n_terms(), 84);
    let full = x.to_latex();
    assert!(full.starts_with("m_1 \\left("), "{full}");
    assert_eq!(
        x.print(Syntax::Latex, &Notation::exact().within(full.len()))
            .map(|p| p.text),
        Some(full.clone())
    );
    assert_eq!(
        x.print(Syntax::Latex, &Notation::exact().within(full.len() - 1))
            .map(|p| p.text),
        None
    );
    assert_bounded_prints_agree(&x);
}

proptest! {
    #![proptest_config(proptest_config::config("symbolic-eval-magnitude", 128))]

    /// The value and the magnitude from one pass are `eval` and `eval_magnitude`.
    #[test]
    fn one_pass_gives_value_and_magnitude(a in expr(), p in point()) {
        let (v, m) = a.eval_with_magnitude(&p).unwrap();
        prop_assert_eq!(v, a.eval(&p).unwrap());
        prop_assert_eq!(m, a.eval_magnitude(&p).unwrap());
    }
}
