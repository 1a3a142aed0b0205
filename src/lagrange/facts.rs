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
