//! Structural facts of a derived model, answering the course notes' questions Q1–Q5:
//! which joint variables M depends on, that m_NN is constant, which centrifugal and
//! Coriolis terms vanish, whether a force at one joint accelerates another, whether the
//! factorization S is unique, and where the inertia is largest when M depends on a
//! single angle.

use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::PI;

use nalgebra::DMatrix;

use super::model::SymbolicData;
use super::verify::joint_dependencies;
use crate::robot::JointKind;
use crate::symbolic::{Expr, Point};

/// Joint variables (1-based) that M depends on.
pub fn inertia_dependencies(d: &SymbolicData) -> BTreeSet<u32> {
    d.m.iter().flat_map(joint_dependencies).collect()
}

/// A Christoffel symbol c_kij (1-based), i ≤ j, with its value.
#[derive(Debug, Clone)]
pub struct Symbol3 {
    pub k: usize,
    pub i: usize,
    pub j: usize,
    pub value: Expr,
}

/// The non-zero Christoffel symbols c_kij with i ≤ j, split into centrifugal (i = j)
/// and Coriolis (i ≠ j) ones.
pub fn nonzero_christoffel(d: &SymbolicData) -> (Vec<Symbol3>, Vec<Symbol3>) {
    let mut centrifugal = Vec::new();
    let mut coriolis = Vec::new();
    for k in 0..d.n {
        for i in 0..d.n {
            for j in i..d.n {
                let v = &d.christoffel[k][(i, j)];
                if v.is_zero() {
                    continue;
                }
                let s = Symbol3 {
                    k: k + 1,
                    i: i + 1,
                    j: j + 1,
                    value: v.clone(),
                };
                if i == j {
                    centrifugal.push(s);
                } else {
                    coriolis.push(s);
                }
            }
        }
    }
    (centrifugal, coriolis)
}

/// Parameter values used to make statements about configurations: the robot file's
/// `[values]`, or 1 for a symbol without a value.
pub fn point_for(values: &BTreeMap<String, f64>, e: &[&Expr], n: usize) -> Point {
    let mut p = Point::new(&vec![0.0; n], &vec![0.0; n], &vec![0.0; n]);
    let mut names = BTreeSet::new();
    for x in e {
        for s in x.symbols() {
            if let crate::symbolic::Symbol::Param(name) = s {
                names.insert(name);
            }
        }
    }
    for name in names {
        let v = values.get(&name).copied().unwrap_or(1.0);
        p = p.with_param(&name, v);
    }
    p
}

/// Evaluates `e` with only joint `i` (0-based) set to `x`.
fn eval_at(e: &Expr, base: &Point, i: usize, x: f64) -> f64 {
    let mut p = base.clone();
    p.q[i] = x;
    e.eval(&p).unwrap_or(f64::NAN)
}

/// `A + B cos q_i + C sin q_i` when `e` depends on the single revolute joint `i` in that
/// affine way (checked at extra points), with the given parameter values.
pub fn affine_trig(e: &Expr, base: &Point, i: usize) -> Option<(f64, f64, f64)> {
    let e0 = eval_at(e, base, i, 0.0);
    let e1 = eval_at(e, base, i, PI / 2.0);
    let e2 = eval_at(e, base, i, PI);
    let a = 0.5 * (e0 + e2);
    let b = 0.5 * (e0 - e2);
    let c = e1 - a;
    let scale = 1.0 + a.abs() + b.abs() + c.abs();
    for x in [0.3, 1.1, -2.0, 2.9] {
        let f = a + b * f64::cos(x) + c * f64::sin(x);
        if (f - eval_at(e, base, i, x)).abs() > 1e-9 * scale {
            return None;
        }
    }
    Some((a, b, c))
}

/// The zeros in (−π, π] of `A + B cos q + C sin q`.
pub fn trig_zeros(a: f64, b: f64, c: f64) -> Vec<f64> {
    let r = b.hypot(c);
    let scale = 1.0 + a.abs() + r;
    if r <= 1e-12 * scale {
        return Vec::new();
    }
    let ratio = -a / r;
    if ratio.abs() > 1.0 + 1e-12 {
        return Vec::new();
    }
    let phi = c.atan2(b);
    let delta = ratio.clamp(-1.0, 1.0).acos();
    let mut zs = vec![phi + delta, phi - delta];
    for z in &mut zs {
        while *z > PI + 1e-12 {
            *z -= 2.0 * PI;
        }
        while *z <= -PI + 1e-12 {
            *z += 2.0 * PI;
        }
    }
    zs.sort_by(|x, y| x.total_cmp(y));
    zs.dedup_by(|x, y| (*x - *y).abs() < 1e-9);
    zs
}

/// The largest eigenvalue of M as a function of the single joint variable `i`, sampled
/// on a fine grid: (argmax, max, argmin, min).
pub fn inertia_extremes(m: &DMatrix<Expr>, base: &Point, i: usize) -> Option<(f64, f64, f64, f64)> {
    let n = m.nrows();
    let steps = 1440;
    let mut best = (0.0, f64::NEG_INFINITY, 0.0, f64::INFINITY);
    for s in 0..steps {
        let x = -PI + 2.0 * PI * (s as f64 + 1.0) / steps as f64;
        let mut p = base.clone();
        p.q[i] = x;
        let mut num = DMatrix::zeros(n, n);
        for r in 0..n {
            for c in 0..n {
                num[(r, c)] = m[(r, c)].eval(&p).ok()?;
            }
        }
        let lmax = num.symmetric_eigenvalues().max();
        if lmax > best.1 + 1e-12 {
            best.0 = x;
            best.1 = lmax;
        }
        if lmax < best.3 - 1e-12 {
            best.2 = x;
            best.3 = lmax;
        }
    }
    Some(best)
}

/// Whether joint `i` (0-based) is revolute.
pub fn is_revolute(d: &SymbolicData, i: usize) -> bool {
    d.kinds[i] == JointKind::Revolute
}

/// The determinant of a small square matrix of expressions, by Laplace expansion along
/// the first row (N ≤ 4; `None` beyond, where it is too costly to be worth printing).
pub fn determinant(m: &DMatrix<Expr>) -> Option<Expr> {
    let n = m.nrows();
    if n > 4 || n != m.ncols() {
        return None;
    }
    Some(det(m))
}

fn det(m: &DMatrix<Expr>) -> Expr {
    let n = m.nrows();
    match n {
        0 => Expr::one(),
        1 => m[(0, 0)].clone(),
        _ => {
            let mut sum = Expr::zero();
            for j in 0..n {
                if m[(0, j)].is_zero() {
                    continue;
                }
                let minor = minor(m, 0, j);
                let term = &m[(0, j)] * det(&minor);
                if j % 2 == 0 {
                    sum += term;
                } else {
                    sum -= term;
                }
            }
            sum
        }
    }
}

/// `m` without row `r` and column `c`. (Built entry by entry: nalgebra's in-place
/// `remove_row` is meant for `Copy` scalars, not for heap-owning expressions.)
fn minor(m: &DMatrix<Expr>, r: usize, c: usize) -> DMatrix<Expr> {
    let n = m.nrows();
    DMatrix::from_fn(n - 1, n - 1, |i, j| {
        let i = if i < r { i } else { i + 1 };
        let j = if j < c { j } else { j + 1 };
        m[(i, j)].clone()
    })
}

/// The adjugate adj(M), with M⁻¹ = adj(M) / det M (N ≤ 4, else `None`).
pub fn adjugate(m: &DMatrix<Expr>) -> Option<DMatrix<Expr>> {
    let n = m.nrows();
    if n > 4 || n != m.ncols() {
        return None;
    }
    if n == 1 {
        return Some(DMatrix::from_element(1, 1, Expr::one()));
    }
    Some(DMatrix::from_fn(n, n, |r, c| {
        // adj(M)_{rc} = (−1)^{r+c} · minor of M without row c and column r.
        let d = det(&minor(m, c, r));
        if (r + c) % 2 == 0 { d } else { -d }
    }))
}

/// Largest total number of terms of M for which Q3 uses the exact adjugate.
pub const MAX_ADJUGATE_TERMS: usize = 300;

/// How a force at one joint reaches another through the inertia (course notes' Q3).
#[derive(Debug, Clone, PartialEq)]
pub enum CouplingKind {
    /// (M⁻¹)_{ji} is identically zero.
    Never,
    /// (M⁻¹)_{ji} never vanishes: a constant, or a function of one angle without zeros
    /// (with the file's values).
    Always,
    /// (M⁻¹)_{ji} depends on the single revolute joint `joint` (0-based) and vanishes
    /// exactly at `angles` (with the file's values), each confirmed on the numeric M⁻¹.
    VanishesAt { joint: usize, angles: Vec<f64> },
    /// (M⁻¹)_{ji} depends on the joints listed (1-based): generically non-zero.
    Varies { joints: Vec<u32> },
    /// Too large for the exact adjugate: at `points` random configurations with the
    /// file's values, the smallest |(M⁻¹)_{ji}| relative to the largest entry of M⁻¹.
    Numeric { points: usize, min_rel: f64 },
}

/// One pair of joints for Q3: does a force at joint `from` accelerate joint `to`
/// (0-based) at rest and without gravity, where q̈ = M⁻¹ u?
#[derive(Debug, Clone)]
pub struct Coupling {
    pub from: usize,
    pub to: usize,
    /// adj(M)_{to,from}: (M⁻¹)_{to,from} = this / det M; `None` past N = 4.
    pub cofactor: Option<Expr>,
    pub kind: CouplingKind,
}

/// The numeric M⁻¹ of `m` at `p`.
fn numeric_inverse(m: &DMatrix<Expr>, p: &Point) -> Option<DMatrix<f64>> {
    let n = m.nrows();
    let mut num = DMatrix::zeros(n, n);
    for r in 0..n {
        for c in 0..n {
            num[(r, c)] = m[(r, c)].eval(p).ok()?;
        }
    }
    num.try_inverse()
}

/// Q3 for every pair i < j (M is symmetric, so the answer is the same both ways): the
/// coupling decided by the entries of M⁻¹ — not by m_ij, which for N ≥ 3 can vanish
/// while the joints still accelerate each other through the others.
pub fn couplings(d: &SymbolicData, values: &BTreeMap<String, f64>) -> Vec<Coupling> {
    let n = d.n;
    let all: Vec<&Expr> = d.m.iter().collect();
    let base = point_for(values, &all, n);
    // The exact adjugate multiplies N − 1 entries per term: past a few hundred terms
    // in M (a general symbolic 4-joint chain) it would be too costly, and the numeric
    // answer is given instead.
    let small = d.m.iter().map(Expr::n_terms).sum::<usize>() <= MAX_ADJUGATE_TERMS;
    let adj = if small { adjugate(&d.m) } else { None };
    // Without the adjugate every pair is judged on the same numeric inverses: computed
    // once, not once per pair.
    let inverses = if adj.is_none() {
        numeric_inverses(&d.m, &base)
    } else {
        Vec::new()
    };
    let mut out = Vec::new();
    for i in 0..n {
        for j in (i + 1)..n {
            let (cofactor, kind) = match &adj {
                Some(adj) => {
                    let e = adj[(j, i)].clone();
                    let kind = exact_coupling(d, &e, &base, i, j);
                    (Some(e), kind)
                }
                None => (None, numeric_coupling(&inverses, i, j)),
            };
            out.push(Coupling {
                from: i,
                to: j,
                cofactor,
                kind,
            });
        }
    }
    out
}

fn exact_coupling(d: &SymbolicData, e: &Expr, base: &Point, i: usize, j: usize) -> CouplingKind {
    if e.is_zero() {
        return CouplingKind::Never;
    }
    let dep = joint_dependencies(e);
    if dep.is_empty() {
        return CouplingKind::Always;
    }
    if dep.len() == 1 && is_revolute(d, dep[0] as usize - 1) {
        let k = dep[0] as usize - 1;
        if let Some((a, b, c)) = affine_trig(e, base, k) {
            let angles: Vec<f64> = trig_zeros(a, b, c)
                .into_iter()
                .filter(|&x| {
                    // Confirm on the numeric inverse: the entry must vanish relative to
                    // the size of M⁻¹ there.
                    let mut p = base.clone();
                    p.q[k] = x;
                    // Both sides are a few dozen floating-point operations: 1e-9 of
                    // the largest entry separates a true zero from rounding.
                    numeric_inverse(&d.m, &p).is_some_and(|inv| {
                        let scale = inv.iter().fold(0.0f64, |s, v| s.max(v.abs()));
                        scale > 0.0 && inv[(j, i)].abs() <= 1e-9 * scale
                    })
                })
                .collect();
            return if angles.is_empty() {
                CouplingKind::Always
            } else {
                CouplingKind::VanishesAt { joint: k, angles }
            };
        }
    }
    CouplingKind::Varies { joints: dep }
}

/// Configurations at which Q3 is judged numerically when the exact adjugate is too
/// costly.
const COUPLING_POINTS: usize = 20;

/// M⁻¹ at [`COUPLING_POINTS`] deterministic configurations spread over (−π, π] (the
/// other variables at `base`); `None` where M is singular or cannot be evaluated.
fn numeric_inverses(m: &DMatrix<Expr>, base: &Point) -> Vec<Option<DMatrix<f64>>> {
    let points = COUPLING_POINTS;
    (0..points)
        .map(|s| {
            let mut p = base.clone();
            for (k, q) in p.q.iter_mut().enumerate() {
                *q = -PI + 2.0 * PI * (((s * 7 + k * 3) % points) as f64 + 0.5) / points as f64;
            }
            numeric_inverse(m, &p)
        })
        .collect()
}

/// The smallest |(M⁻¹)_{ji}| relative to the largest entry of M⁻¹ over `inverses`.
fn numeric_coupling(inverses: &[Option<DMatrix<f64>>], i: usize, j: usize) -> CouplingKind {
    let mut min_rel = f64::INFINITY;
    for inv in inverses.iter().flatten() {
        let scale = inv.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if scale > 0.0 {
            min_rel = min_rel.min(inv[(j, i)].abs() / scale);
        }
    }
    CouplingKind::Numeric {
        points: inverses.len(),
        min_rel,
    }
}

/// Where an entry of M (or its magnitude) is largest and smallest over the joints it
/// depends on (course notes' Q5), with the file's values.
#[derive(Debug, Clone, PartialEq)]
pub struct Extremes {
    /// The joints (0-based) the entry depends on: one or two revolute joints.
    pub joints: Vec<usize>,
    pub max: f64,
    /// Every maximiser found, one configuration of `joints` per cluster of the grid.
    pub argmax: Vec<Vec<f64>>,
    pub min: f64,
    pub argmin: Vec<Vec<f64>>,
}

/// Grid steps per joint: π/720 for one joint, π/120 for two (both hit every multiple of
/// π/12 exactly, so textbook maximisers such as q_2 = π/2 are found as such).
const STEPS_1: usize = 1440;
const STEPS_2: usize = 48;

/// The extremes of `f(e)` over the revolute joints `joints` (one or two, 0-based), the
/// other variables at `base`; `abs` takes the magnitude (for couplings). `None` for more
/// than two joints or where `e` cannot be evaluated.
pub fn entry_extremes(e: &Expr, base: &Point, joints: &[usize], abs: bool) -> Option<Extremes> {
    let steps = match joints.len() {
        1 => STEPS_1,
        2 => STEPS_2,
        _ => return None,
    };
    let angle = |s: usize| -PI + 2.0 * PI * (s as f64 + 1.0) / steps as f64;
    let dims = joints.len();
    let total = steps.pow(dims as u32);
    let mut values = Vec::with_capacity(total);
    for idx in 0..total {
        let mut p = base.clone();
        let mut rest = idx;
        for &j in joints {
            p.q[j] = angle(rest % steps);
            rest /= steps;
        }
        let v = e.eval(&p).ok()?;
        values.push(if abs { v.abs() } else { v });
    }
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    // Values within 1e-9 of the range are ties (rounding of the evaluation only).
    let tol = 1e-9 * (1.0 + max.abs().max(min.abs()));
    let eval_at = |angles: &[f64]| -> f64 {
        let mut p = base.clone();
        for (&j, &a) in joints.iter().zip(angles) {
            p.q[j] = a;
        }
        let v = e.eval(&p).unwrap_or(f64::NAN);
        if abs { v.abs() } else { v }
    };
    // Each cluster of coarse-grid ties is refined on a local grid 12 times finer (still
    // through every multiple of π/12), keeping the best point: (angles, value).
    let clusters = |target: f64, largest: bool| -> Vec<(Vec<f64>, f64)> {
        let hits: Vec<usize> = (0..total)
            .filter(|&k| (values[k] - target).abs() <= tol)
            .collect();
        // Grid indices per joint of each hit; hits within two grid steps (on the torus)
        // belong to one cluster, represented by its first hit.
        let coords = |k: usize| -> Vec<usize> {
            let mut rest = k;
            (0..dims)
                .map(|_| {
                    let c = rest % steps;
                    rest /= steps;
                    c
                })
                .collect()
        };
        let near = |a: &[usize], b: &[usize]| {
            a.iter().zip(b).all(|(x, y)| {
                let d = x.abs_diff(*y);
                d.min(steps - d) <= 2
            })
        };
        let mut reps: Vec<Vec<usize>> = Vec::new();
        for k in hits {
            let c = coords(k);
            if !reps.iter().any(|r| near(r, &c)) {
                reps.push(c);
            }
        }
        let fine = 2.0 * PI / steps as f64 / 12.0;
        let offsets: Vec<Vec<i32>> = (0..25i32.pow(dims as u32))
            .map(|k| {
                let mut rest = k;
                (0..dims)
                    .map(|_| {
                        let o = rest % 25 - 12;
                        rest /= 25;
                        o
                    })
                    .collect()
            })
            .collect();
        // At most 16 clusters are refined (a page names at most four): a flat
        // extremum, a curve of ties, stays bounded work.
        reps.into_iter()
            .take(16)
            .map(|c| {
                let center: Vec<f64> = c.into_iter().map(angle).collect();
                let mut best = (center.clone(), eval_at(&center));
                for o in &offsets {
                    let a: Vec<f64> = center
                        .iter()
                        .zip(o)
                        .map(|(x, &k)| x + fine * k as f64)
                        .collect();
                    let v = eval_at(&a);
                    let better = if largest {
                        v > best.1 + tol
                    } else {
                        v < best.1 - tol
                    };
                    if better {
                        best = (a, v);
                    }
                }
                best
            })
            .collect()
    };
    let hi = clusters(max, true);
    let lo = clusters(min, false);
    let max = hi.iter().map(|x| x.1).fold(max, f64::max);
    let min = lo.iter().map(|x| x.1).fold(min, f64::min);
    // Keep the refined points that reach the refined extreme (ties of symmetric optima).
    let keep = |v: Vec<(Vec<f64>, f64)>, target: f64| -> Vec<Vec<f64>> {
        v.into_iter()
            .filter(|(_, x)| (x - target).abs() <= tol)
            .map(|(a, _)| a)
            .collect()
    };
    Some(Extremes {
        joints: joints.to_vec(),
        max,
        argmax: keep(hi, max),
        min,
        argmin: keep(lo, min),
    })
}

/// An entry of M that depends on one revolute joint through a single harmonic, written
/// exactly as `e = a + b cos(h q_j) + c sin(h q_j)` with `a, b, c` free of `q_j` (course
/// notes' Q5 answered symbolically: "m_11 is largest at c_2 = 1").
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonic {
    /// The joint (0-based).
    pub joint: usize,
    /// 1 (`c_j`, `s_j`) or 2 (`c_j²`, `s_j c_j`, written through cos 2q_j, sin 2q_j).
    pub order: u32,
    pub a: Expr,
    pub b: Expr,
    pub c: Expr,
}

/// `cos(h q_j)` and `sin(h q_j)` for h = 1, 2 (1-based joint index `i`).
fn harmonic_basis(i: u32, order: u32) -> (Expr, Expr) {
    let (c, s) = (Expr::cos_q(i), Expr::sin_q(i));
    match order {
        1 => (c, s),
        _ => (Expr::int(2) * &c * &c - Expr::one(), Expr::int(2) * &s * &c),
    }
}

/// Decomposes `e` as a single harmonic of the revolute joint `joint` (0-based), exactly:
/// `e + e''/h² = a` must be free of `q_j`; then with `f = e − a`,
/// `b = f cos(hq) − (f'/h) sin(hq)` and `c = f sin(hq) + (f'/h) cos(hq)` (both checked free
/// of `q_j`, and `a + b cos + c sin` checked equal to `e`). `None` when `e` is not of that form
/// (mixed harmonics) for h = 1 and h = 2.
pub fn single_harmonic(e: &Expr, joint: usize) -> Option<Harmonic> {
    let i = joint as u32 + 1;
    for order in [1u32, 2] {
        let d1 = e.diff_q(i);
        let d2 = d1.diff_q(i);
        // a = e + e''/h²
        let a = e + &(&d2 * &Expr::ratio(1, (order * order) as i64));
        if a.depends_on_q(i) {
            continue;
        }
        let f = e - &a;
        let fp = &d1 * &Expr::ratio(1, order as i64);
        let (ch, sh) = harmonic_basis(i, order);
        let b = &(&f * &ch) - &(&fp * &sh);
        let c = &(&f * &sh) + &(&fp * &ch);
        if b.depends_on_q(i) || c.depends_on_q(i) {
            continue;
        }
        if b.is_zero() && c.is_zero() {
            return None;
        }
        if &(&a + &(&b * &ch)) + &(&c * &sh) != *e {
            continue;
        }
        return Some(Harmonic {
            joint,
            order,
            a,
            b,
            c,
        });
    }
    None
}

/// Extremes of a single harmonic at the parameter values of `base`: (max, argmax, min,
/// argmin) with every maximiser and minimiser in (−π, π]. `abs` takes |e| and needs `a = 0`.
pub fn harmonic_extremes(
    hm: &Harmonic,
    base: &Point,
    abs: bool,
) -> Option<(f64, Vec<f64>, f64, Vec<f64>)> {
    let a = hm.a.eval(base).ok()?;
    let b = hm.b.eval(base).ok()?;
    let c = hm.c.eval(base).ok()?;
    let r = b.hypot(c);
    if !r.is_finite() || r == 0.0 {
        return None;
    }
    // The phase φ with (cos φ, sin φ) = (b, c)/r: exact for the axis cases.
    let phi = if c == 0.0 {
        if b > 0.0 { 0.0 } else { PI }
    } else if b == 0.0 {
        if c > 0.0 { PI / 2.0 } else { -PI / 2.0 }
    } else {
        c.atan2(b)
    };
    let wrap = |mut x: f64| {
        while x > PI + 1e-12 {
            x -= 2.0 * PI;
        }
        while x <= -PI + 1e-12 {
            x += 2.0 * PI;
        }
        x
    };
    // h q = φ + 2πk: h solutions in (−π, π].
    let solutions = |angle: f64| -> Vec<f64> {
        let h = hm.order as f64;
        let mut v: Vec<f64> = (0..hm.order)
            .map(|k| wrap((angle + 2.0 * PI * k as f64) / h))
            .collect();
        v.sort_by(|x, y| x.total_cmp(y));
        v
    };
    if abs {
        if hm.a != Expr::zero() {
            return None;
        }
        // |r cos(hq − φ)|: largest r at hq = φ, φ + π; smallest 0 at hq = φ ± π/2.
        let mut max_at = solutions(phi);
        max_at.extend(solutions(phi + PI));
        let mut min_at = solutions(phi + PI / 2.0);
        min_at.extend(solutions(phi - PI / 2.0));
        for v in [&mut max_at, &mut min_at] {
            v.sort_by(|x, y| x.total_cmp(y));
            v.dedup_by(|x, y| (*x - *y).abs() < 1e-12);
        }
        return Some((r, max_at, 0.0, min_at));
    }
    Some((a + r, solutions(phi), a - r, solutions(phi + PI)))
}
