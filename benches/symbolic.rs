//! Benchmarks of the symbolic algebra: products, derivatives and evaluation of
//! polynomials with a few hundred terms, and a 6-DoF forward-kinematics chain.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::symbolic::{Expr, Point};
use nalgebra::Matrix4;

/// A dense trigonometric polynomial: Π_{i=1..k} (a_i cos q_i + b_i sin q_i + l_i q̇_i).
fn poly(k: u32, tag: &str) -> Expr {
    (1..=k)
        .map(|i| {
            Expr::param(&format!("a{tag}{i}")) * Expr::cos_q(i)
                + Expr::param(&format!("b{tag}{i}")) * Expr::sin_q(i)
                + Expr::param(&format!("l{tag}{i}")) * Expr::qd(i)
        })
        .product()
}

/// Denavit–Hartenberg transform with symbolic a_i, d_i and α_i = ±π/2 alternating.
fn dh(i: u32) -> Matrix4<Expr> {
    let (c, s) = (Expr::cos_q(i), Expr::sin_q(i));
    let (ca, sa) = (
        Expr::zero(),
        Expr::int(if i.is_multiple_of(2) { 1 } else { -1 }),
    );
    let a = Expr::param(&format!("a{i}"));
    let d = Expr::param(&format!("d{i}"));
    let z = Expr::zero();
    Matrix4::new(
        c.clone(),
        -&s * &ca,
        &s * &sa,
        &a * &c,
        s.clone(),
        &c * &ca,
        -&c * &sa,
        &a * &s,
        z.clone(),
        sa.clone(),
        ca.clone(),
        d,
        z.clone(),
        z.clone(),
        z,
        Expr::one(),
    )
}

fn bench(c: &mut Criterion) {
    let a = poly(5, "x"); // 3^5 = 243 terms
    let b = poly(5, "y");
    eprintln!(
        "operands: {} and {} terms, product: {} terms",
        a.n_terms(),
        b.n_terms(),
        (&a * &b).n_terms()
    );
    c.bench_function("product 243 x 243 terms", |bch| {
        bch.iter(|| black_box(&a) * black_box(&b))
    });
    let ab = &a * &b;
    c.bench_function("diff_q of product (59049 terms)", |bch| {
        bch.iter(|| black_box(&ab).diff_q(3))
    });
    c.bench_function("diff_q 243 terms", |bch| {
        bch.iter(|| black_box(&a).diff_q(3))
    });
    c.bench_function("time_derivative 243 terms", |bch| {
        bch.iter(|| black_box(&a).time_derivative().unwrap())
    });
    c.bench_function("sum 243 + 243 terms", |bch| {
        bch.iter(|| black_box(&a) + black_box(&b))
    });
    let mut p = Point::new(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], &[0.5; 6], &[0.0; 6]);
    for i in 1..=6 {
        for t in ["ax", "bx", "lx"] {
            p = p.with_param(&format!("{t}{i}"), 0.1 * i as f64);
        }
    }
    c.bench_function("eval 243 terms", |bch| {
        bch.iter(|| black_box(&a).eval(&p).unwrap())
    });
    c.bench_function("6-DoF DH chain T_0^6", |bch| {
        bch.iter(|| {
            (1..=6)
                .map(dh)
                .fold(Matrix4::<Expr>::identity(), |acc, t| acc * t)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
