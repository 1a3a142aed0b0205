//! The linear parametrization τ = Y a: the planar 2R gives the textbook five
//! coefficients, random robots give parametrizations that are exact and minimal, and the
//! checker catches wrong groupings.

#[path = "common/proptest_config.rs"]
mod proptest_config;

#[path = "common/derive_strategies.rs"]
mod derive_strategies;

use dynbook::lagrange::{DeriveOptions, derive};
use dynbook::regressor::{Fault, check, parametrize, regressor, torque};
use dynbook::robot::Model;
use dynbook::symbolic::{Budget, Expr, Point, Symbol, parse};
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
