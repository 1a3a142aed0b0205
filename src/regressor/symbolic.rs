//! The exact minimal parametrization τ = Y(q, q̇, q̈) a of a derived model.

use std::collections::{BTreeMap, HashMap};

use nalgebra::DMatrix;
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Zero};

use super::RegressorError;
use crate::lagrange::SymbolicData;
use crate::symbolic::{AtomName, Budget, Expr, Monomial};

/// A sparse polynomial in the parameters: parameter monomial → rational coefficient.
type Poly = BTreeMap<Monomial, BigRational>;
/// Coordinates in the coefficients a_1..a_p found so far: index → rational.
type Coords = BTreeMap<usize, BigRational>;
/// The sort key of a candidate column, see [`column_key`].
type ColumnKey = (usize, u8, Monomial, u32, Monomial);

/// τ = M(q) q̈ + c(q, q̇) + g(q), entry k = Σ_j m_kj q̈_j + c_k + g_k (course notes, the
/// dynamic model in matrix form; the sizes are those of `data`: M N × N, c and g N).
pub fn torque(data: &SymbolicData) -> Vec<Expr> {
    (0..data.n)
        .map(|k| {
            let mut t = &data.c[k] + &data.g[k];
            for j in 0..data.n {
                if !data.m[(k, j)].is_zero() {
                    t += &data.m[(k, j)] * Expr::qdd(j as u32 + 1);
                }
            }
            t
        })
        .collect()
}

/// Where a coefficient comes from: a_j is (a rational multiple of) the coefficient of
/// the state monomial `state` in τ_k.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pivot {
    /// The joint k (1-based).
    pub joint: usize,
    /// The state monomial (in q, cos q, sin q, q̇, q̈).
    pub state: Monomial,
    /// a_j = (coefficient of `state` in τ_k) / `scale`.
    pub scale: BigRational,
}

/// A minimal linear parametrization τ = Y a.
#[derive(Debug, Clone)]
pub struct Parametrization {
    /// The torques τ = M q̈ + c + g (N).
    pub tau: Vec<Expr>,
    /// The coefficients a_1..a_p, polynomials in the robot file's parameters.
    pub a: Vec<Expr>,
    /// The regressor Y (N × p), entries in q, q̇, q̈ only.
    pub y: DMatrix<Expr>,
    /// The origin of each coefficient.
    pub pivots: Vec<Pivot>,
}

/// The order of the candidate columns (k, s): joint k first; then inertial terms (with
/// some q̈), velocity terms (with some q̇), configuration terms (gravity); within each,
/// by the q̈/q̇ factors, then by the degree of the configuration factors, then by names.
/// The first independent column in this order becomes a coefficient, so a_1 is the
/// constant part of m_11, as in the course's planar 2R example.
fn column_key(k: usize, s: &Monomial) -> ColumnKey {
    let (rates, config): (Vec<_>, Vec<_>) =
        s.0.iter()
            .cloned()
            .partition(|(a, _)| matches!(a, AtomName::Qd(_) | AtomName::Qdd(_)));
    let class = if rates.iter().any(|(a, _)| matches!(a, AtomName::Qdd(_))) {
        0
    } else if rates.is_empty() {
        2
    } else {
        1
    };
    let config = Monomial(config);
    (k, class, Monomial(rates), config.degree(), config)
}

/// The integer content of `p`: the positive integer g, the gcd of the numerators of its
/// coefficients (in lowest terms), so that p / g has no common integer factor left while
/// keeping the fractions a parameter brings (`13/12 l_1^2 m_1` of a rod stays).
fn content(p: &Poly) -> BigRational {
    let mut num = BigInt::zero();
    for c in p.values() {
        num = num.gcd(c.numer());
    }
    if num.is_zero() {
        num = BigInt::one();
    }
    BigRational::from_integer(num)
}

/// `x / κ` as an expression, where κ is ± the integer [`content`] of `x`, with the sign
/// that makes the printed form (as the pages print it) start with a plus: the first term
/// a reader sees is positive. Returns the expression and κ.
fn normalized(x: &Poly, budget: Budget) -> Result<(Expr, BigRational), RegressorError> {
    let kappa = content(x);
    let terms: Vec<(Monomial, BigRational)> =
        x.iter().map(|(m, c)| (m.clone(), c / &kappa)).collect();
    let e = Expr::from_monomials(terms.iter().map(|(m, c)| (m, c)));
    budget.check(&e)?;
    if e.to_latex().trim_start().starts_with('-') {
        Ok((-e, -kappa))
    } else {
        Ok((e, kappa))
    }
}

/// One reduced basis vector of the span of the columns found so far.
struct Basis {
    pivot: Monomial,
    /// The vector, 1 at `pivot` and 0 at every other basis vector's pivot.
    v: Poly,
    /// The same vector in the coordinates of the coefficients a_j.
    w: Coords,
}

fn axpy<K: Ord + Clone>(
    x: &mut BTreeMap<K, BigRational>,
    f: &BigRational,
    y: &BTreeMap<K, BigRational>,
) {
    for (k, c) in y {
        let e = x.entry(k.clone()).or_insert_with(BigRational::zero);
        *e -= f * c;
        if e.is_zero() {
            x.remove(k);
        }
    }
}

/// The minimal linear parametrization of τ (N entries, polynomials in parameters and
/// joint variables): τ = Y(q, q̇, q̈) a with a_1..a_p polynomials in the parameters.
///
/// Method: every term of τ_k is (rational) × (parameter monomial μ) × (state monomial s);
/// the coefficient of s in τ_k is a polynomial P_ks in the parameters. The span of all
/// P_ks (as vectors over the monomials μ) has a dimension p, found exactly by Gaussian
/// elimination over ℚ taking the P_ks in the order of [`column_key`]: each one outside
/// the span of the previous becomes a coefficient a_j = P_ks / κ (κ ± its integer content,
/// the sign making the printed a_j start with a positive term), every other one gets its
/// coordinates,
/// P_ks = Σ_j C_j,(k,s) a_j, and Y_kj = Σ_s C_j,(k,s) s. The state monomials are linearly
/// independent functions (normal form of [`Expr`]), so this is a factorization of τ's
/// coefficient matrix through its rank: minimal (see [`super::check::check`], which
/// verifies the result independently).
///
/// References: Siciliano et al., *Robotics*, §7.2.1 (linearity in the dynamic
/// parameters); Gautier & Khalil (1990) for minimal ("base") parameter sets.
pub fn parametrize(tau: &[Expr], budget: Budget) -> Result<Parametrization, RegressorError> {
    let n = tau.len();
    // Candidate columns: (k, s) → P_ks.
    let mut columns: BTreeMap<ColumnKey, (Monomial, Poly)> = BTreeMap::new();
    for (k, tk) in tau.iter().enumerate() {
        for (m, c) in tk.monomials() {
            let (mu, s) = m.split_params();
            let key = column_key(k, &s);
            let entry = columns.entry(key).or_insert_with(|| (s, Poly::new()));
            *entry.1.entry(mu).or_insert_with(BigRational::zero) += c;
        }
    }
    let mut basis: Vec<Basis> = Vec::new();
    let mut pivot_index: BTreeMap<Monomial, usize> = BTreeMap::new();
    let mut raw_a: Vec<Poly> = Vec::new();
    let mut pivots: Vec<(usize, Monomial)> = Vec::new();
    // Coordinates of every column; equal polynomials share them.
    let mut seen: HashMap<Vec<(Monomial, BigRational)>, Coords> = HashMap::new();
    let mut coords_of: Vec<(usize, Monomial, Coords)> = Vec::with_capacity(columns.len());
    for ((k, ..), (s, x)) in columns {
        let x: Poly = x.into_iter().filter(|(_, c)| !c.is_zero()).collect();
        if x.is_empty() {
            continue;
        }
        let key: Vec<(Monomial, BigRational)> =
            x.iter().map(|(m, c)| (m.clone(), c.clone())).collect();
        if let Some(w) = seen.get(&key) {
            coords_of.push((k, s, w.clone()));
            continue;
        }
        let mut r = x.clone();
        let mut w = Coords::new();
        for (mu, c) in &x {
            if let Some(&b) = pivot_index.get(mu) {
                let f = c.clone();
                axpy(&mut r, &f, &basis[b].v);
                let neg = -&f;
                axpy(&mut w, &neg, &basis[b].w);
            }
        }
        let coords = if r.is_empty() {
            w
        } else {
            let j = raw_a.len();
            // r = x − Σ f b.v, i.e. in coordinates e_j − w.
            let mut rw: Coords = w.iter().map(|(i, c)| (*i, -c)).collect();
            rw.insert(j, BigRational::one());
            let (pivot, pc) = r
                .iter()
                .next()
                .map(|(m, c)| (m.clone(), c.clone()))
                .expect("nonempty");
            for c in r.values_mut() {
                *c /= &pc;
            }
            for c in rw.values_mut() {
                *c /= &pc;
            }
            for b in basis.iter_mut() {
                if let Some(g) = b.v.get(&pivot).cloned() {
                    axpy(&mut b.v, &g, &r);
                    axpy(&mut b.w, &g, &rw);
                }
            }
            pivot_index.insert(pivot.clone(), basis.len());
            basis.push(Basis { pivot, v: r, w: rw });
            raw_a.push(x.clone());
            pivots.push((k, s.clone()));
            Coords::from([(j, BigRational::one())])
        };
        seen.insert(key, coords.clone());
        coords_of.push((k, s, coords));
    }
    debug_assert!(basis.iter().all(|b| b.v.contains_key(&b.pivot)));
    let p = raw_a.len();
    let (a, scales): (Vec<Expr>, Vec<BigRational>) = raw_a
        .iter()
        .map(|x| normalized(x, budget))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    // Y_kj = Σ_s C_j,(k,s) s with C = coordinates × κ_j.
    let mut entries: Vec<Vec<(Monomial, BigRational)>> = vec![Vec::new(); n * p];
    for (k, s, w) in coords_of {
        for (j, c) in w {
            entries[k * p + j].push((s.clone(), c * &scales[j]));
        }
    }
    let mut y = DMatrix::from_element(n, p, Expr::zero());
    for k in 0..n {
        for j in 0..p {
            let e = Expr::from_monomials(entries[k * p + j].iter().map(|(m, c)| (m, c)));
            budget.check(&e)?;
            y[(k, j)] = e;
        }
    }
    let pivots = pivots
        .into_iter()
        .zip(&scales)
        .map(|((joint, state), scale)| Pivot {
            joint: joint + 1,
            state,
            scale: scale.clone(),
        })
        .collect();
    Ok(Parametrization {
        tau: tau.to_vec(),
        a,
        y,
        pivots,
    })
}
