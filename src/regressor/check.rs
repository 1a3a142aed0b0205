//! The checker of a linear parametrization τ = Y a: exact, and independent of how the
//! parametrization was found (it reads only τ, a and Y).

use std::collections::BTreeMap;

use nalgebra::DMatrix;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

use crate::symbolic::{Budget, Expr, Monomial, Symbol, SymbolicError};

/// The property a proposed parametrization τ = Y a fails.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Fault {
    /// τ, Y and a do not have matching sizes.
    #[error("Y is {rows}×{cols} but τ has {n} entries and a has {p}")]
    Size {
        rows: usize,
        cols: usize,
        n: usize,
        p: usize,
    },
    /// A coefficient depends on a joint variable.
    #[error("a_{j} depends on {symbol}, a joint variable (coefficients are parameters only)")]
    CoefficientNotConstant { j: usize, symbol: String },
    /// A regressor entry depends on a parameter.
    #[error("Y_{{{k},{j}}} depends on the parameter {symbol} (Y depends on q, q̇, q̈ only)")]
    RegressorHasParameter { k: usize, j: usize, symbol: String },
    /// (Y a)_k differs from τ_k.
    #[error("(Y a)_{k} differs from τ_{k} = (M q̈ + c + g)_{k}")]
    Mismatch { k: usize },
    /// The columns of Y are linearly dependent functions: fewer coefficients suffice.
    #[error(
        "the {p} columns of Y are linearly dependent functions (rank {rank}): the parametrization is not minimal"
    )]
    DependentColumns { rank: usize, p: usize },
    /// The coefficients are linearly dependent polynomials: fewer coefficients suffice.
    #[error(
        "the {p} coefficients are linearly dependent polynomials (rank {rank}): the parametrization is not minimal"
    )]
    DependentCoefficients { rank: usize, p: usize },
    /// A value exceeded the size budget.
    #[error(transparent)]
    Budget(#[from] SymbolicError),
}

/// What [`check`] proved.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Proof {
    /// Number of coefficients p.
    pub p: usize,
    /// Exact rank of the columns of Y as functions (over the basis of state monomials).
    pub rank_y: usize,
    /// Exact rank of the coefficients as polynomials (over the parameter monomials).
    pub rank_a: usize,
}

/// Checks exactly that `y · a == tau` (N × p times p against N), that every a_j depends
/// on parameters only and every Y_kj on q, q̇, q̈ only, and that the parametrization is
/// minimal.
///
/// Minimality: write a_j = Σ_μ B_μj μ over parameter monomials μ and Y_kj = Σ_s C_j,(k,s)
/// s over state monomials s (linearly independent functions, by the normal form of
/// [`Expr`]). Then τ's coefficient matrix is A = B C. If both B (the a_j are independent
/// polynomials) and C (the columns of Y are independent functions) have rank p, then
/// rank A = p, and any parametrization with p' coefficients factors A through p', so
/// p' ≥ p: no parametrization has fewer coefficients, and dropping any column breaks
/// τ = Y a. Ranks are exact: computed modulo a large prime (a lower bound on the rank
/// over the rationals, so a full rank there is a proof), and over the rationals when the
/// modular rank is not full.
pub fn check(tau: &[Expr], a: &[Expr], y: &DMatrix<Expr>, budget: Budget) -> Result<Proof, Fault> {
    let (n, p) = (tau.len(), a.len());
    if y.nrows() != n || y.ncols() != p {
        return Err(Fault::Size {
            rows: y.nrows(),
            cols: y.ncols(),
            n,
            p,
        });
    }
    for (j, aj) in a.iter().enumerate() {
        if let Some(s) = aj
            .symbols()
            .into_iter()
            .find(|s| !matches!(s, Symbol::Param(_)))
        {
            return Err(Fault::CoefficientNotConstant {
                j: j + 1,
                symbol: s.to_string(),
            });
        }
    }
    for k in 0..n {
        for j in 0..p {
            if let Some(s) = y[(k, j)]
                .symbols()
                .into_iter()
                .find(|s| matches!(s, Symbol::Param(_)))
            {
                return Err(Fault::RegressorHasParameter {
                    k: k + 1,
                    j: j + 1,
                    symbol: s.to_string(),
                });
            }
        }
    }
    for (k, tk) in tau.iter().enumerate() {
        let mut sum = Expr::zero();
        for (j, aj) in a.iter().enumerate() {
            let t = y[(k, j)].checked_mul(aj)?;
            budget.check(&t)?;
            sum += t;
        }
        if &sum != tk {
            return Err(Fault::Mismatch { k: k + 1 });
        }
    }
    // C: row j = column j of Y, over the keys (k, state monomial).
    let rank_y = rank(&column_rows(y));
    if rank_y < p {
        return Err(Fault::DependentColumns { rank: rank_y, p });
    }
    let rows_a: Vec<BTreeMap<Monomial, BigRational>> = a
        .iter()
        .map(|aj| aj.monomials().into_iter().collect())
        .collect();
    let rank_a = rank(&rows_a);
    if rank_a < p {
        return Err(Fault::DependentCoefficients { rank: rank_a, p });
    }
    Ok(Proof { p, rank_y, rank_a })
}

/// The columns of Y as coefficient vectors over the keys (row k, state monomial): the
/// columns are linearly independent functions exactly when these vectors have rank p.
pub fn column_rows(y: &DMatrix<Expr>) -> Vec<BTreeMap<(usize, Monomial), BigRational>> {
    (0..y.ncols())
        .map(|j| {
            let mut row = BTreeMap::new();
            for k in 0..y.nrows() {
                for (m, c) in y[(k, j)].monomials() {
                    row.insert((k, m), c);
                }
            }
            row
        })
        .collect()
}

/// The exact rank of the rows (sparse rational vectors over the keys `K`).
///
/// First modulo the primes 2^61 − 1 and 2^31 − 1 (Gaussian elimination in the prime field;
/// the rank modulo a prime that divides no denominator is at most the rank over ℚ, so a
/// full rank there is exact); when neither gives full rank, exact elimination over ℚ.
pub fn rank<K: Ord + Clone>(rows: &[BTreeMap<K, BigRational>]) -> usize {
    let keys: BTreeMap<&K, usize> = {
        let mut all: Vec<&K> = rows.iter().flat_map(|r| r.keys()).collect();
        all.sort();
        all.dedup();
        all.into_iter().enumerate().map(|(i, k)| (k, i)).collect()
    };
    let mut best = 0;
    for prime in [(1u64 << 61) - 1, (1u64 << 31) - 1] {
        if let Some(r) = rank_mod(rows, &keys, prime) {
            best = best.max(r);
            if r == rows.len() {
                return r;
            }
        }
    }
    let exact = rank_rational(rows);
    debug_assert!(exact >= best);
    exact
}

fn mul_mod(a: u64, b: u64, p: u64) -> u64 {
    ((a as u128 * b as u128) % p as u128) as u64
}

fn pow_mod(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mul_mod(r, a, p);
        }
        a = mul_mod(a, a, p);
        e >>= 1;
    }
    r
}

fn to_mod(x: &BigInt, p: u64) -> u64 {
    let m = BigInt::from(p);
    let r = ((x % &m) + &m) % &m;
    r.to_u64().unwrap_or(0)
}

/// The rank modulo `prime`, or `None` when the prime divides a denominator.
fn rank_mod<K: Ord>(
    rows: &[BTreeMap<K, BigRational>],
    keys: &BTreeMap<&K, usize>,
    prime: u64,
) -> Option<usize> {
    let width = keys.len();
    // Reduced pivot rows: (pivot column, dense row with 1 at the pivot).
    let mut pivots: Vec<(usize, Vec<u64>)> = Vec::new();
    for row in rows {
        let mut v = vec![0u64; width];
        for (k, c) in row {
            let d = to_mod(c.denom(), prime);
            if d == 0 {
                return None;
            }
            v[keys[&k]] = mul_mod(
                to_mod(c.numer(), prime),
                pow_mod(d, prime - 2, prime),
                prime,
            );
        }
        for (col, pr) in &pivots {
            let f = v[*col];
            if f != 0 {
                for (x, y) in v.iter_mut().zip(pr) {
                    if *y != 0 {
                        *x = (*x + prime - mul_mod(f, *y, prime)) % prime;
                    }
                }
            }
        }
        if let Some(col) = v.iter().position(|&x| x != 0) {
            let inv = pow_mod(v[col], prime - 2, prime);
            for x in v.iter_mut() {
                *x = mul_mod(*x, inv, prime);
            }
            pivots.push((col, v));
        }
    }
    Some(pivots.len())
}

/// The rank by exact elimination over ℚ.
fn rank_rational<K: Ord + Clone>(rows: &[BTreeMap<K, BigRational>]) -> usize {
    let mut pivots: Vec<(K, BTreeMap<K, BigRational>)> = Vec::new();
    for row in rows {
        let mut v = row.clone();
        for (col, pr) in &pivots {
            if let Some(f) = v.get(col).cloned() {
                for (k, c) in pr {
                    let e = v.entry(k.clone()).or_insert_with(BigRational::zero);
                    *e -= &f * c;
                    if e.is_zero() {
                        v.remove(k);
                    }
                }
            }
        }
        if let Some((col, c)) = v.iter().next().map(|(k, c)| (k.clone(), c.clone())) {
            for x in v.values_mut() {
                *x /= &c;
            }
            pivots.push((col, v));
        }
    }
    pivots.len()
}
