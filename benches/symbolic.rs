//! Benchmarks of the symbolic algebra: products, derivatives and evaluation of
//! polynomials with a few hundred terms, and a 6-DoF forward-kinematics chain.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dynbook::symbolic::{Expr, Point};
use nalgebra::{Matrix3, Matrix4, OMatrix, U3, U6, Vector3};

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

/// Symmetric inertia tensor of link `i` with six independent symbolic entries.
fn inertia(i: u32) -> Matrix3<Expr> {
    let p = |s: &str| Expr::param(&format!("I_c{i}{s}"));
    let (xx, yy, zz, xy, xz, yz) = (p("xx"), p("yy"), p("zz"), p("xy"), p("xz"), p("yz"));
    Matrix3::new(xx, xy.clone(), xz.clone(), xy, yy, yz.clone(), xz, yz, zz)
}

fn cross(a: &Vector3<Expr>, b: &Vector3<Expr>) -> Vector3<Expr> {
    Vector3::new(
        &a[1] * &b[2] - &a[2] * &b[1],
        &a[2] * &b[0] - &a[0] * &b[2],
        &a[0] * &b[1] - &a[1] * &b[0],
    )
}

/// A slice of the symbolic derivation of M(q) for the 6-DoF chain: the link-6
/// terms `m6 J_Pᵀ J_P + J_Oᵀ R_06 I_c6 R_06ᵀ J_O`, with symbolic DH lengths, CoM
/// offsets `d_c6` and a full symbolic inertia tensor.
fn link6_inertia_terms() -> (Matrix3<Expr>, OMatrix<Expr, U6, U6>) {
    let mut t = Matrix4::<Expr>::identity();
    let mut z: Vec<Vector3<Expr>> = Vec::new();
    let mut p: Vec<Vector3<Expr>> = Vec::new();
    for i in 1..=6 {
        z.push(t.fixed_view::<3, 1>(0, 2).into_owned());
        p.push(t.fixed_view::<3, 1>(0, 3).into_owned());
        t *= dh(i);
    }
    let r06: Matrix3<Expr> = t.fixed_view::<3, 3>(0, 0).into_owned();
    let d_c = Vector3::new(
        Expr::param("d_c6x"),
        Expr::param("d_c6y"),
        Expr::param("d_c6z"),
    );
    let p_c: Vector3<Expr> = t.fixed_view::<3, 1>(0, 3).into_owned() + &r06 * d_c;
    let rir = &r06 * inertia(6) * r06.transpose();
    let mut jp = OMatrix::<Expr, U3, U6>::zeros();
    let mut jo = OMatrix::<Expr, U3, U6>::zeros();
    for i in 0..6 {
        jp.set_column(i, &cross(&z[i], &(&p_c - &p[i])));
        jo.set_column(i, &z[i]);
    }
    let m = jp.transpose() * &jp * Expr::param("m6") + jo.transpose() * &rir * &jo;
    (rir, m)
}

fn bench(c: &mut Criterion) {
    let (rir, m6) = link6_inertia_terms();
    eprintln!(
        "link 6: R I Rt max {} terms, M_6 max {} terms, total {} terms",
        rir.iter().map(Expr::n_terms).max().unwrap_or(0),
        m6.iter().map(Expr::n_terms).max().unwrap_or(0),
        m6.iter().map(Expr::n_terms).sum::<usize>()
    );
    c.bench_function("6-DoF link-6 R I Rt and Jacobian products", |bch| {
        bch.iter(link6_inertia_terms)
    });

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
