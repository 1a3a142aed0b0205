//! Display simplification: a short, textbook-like form of a value, checked to be
//! exactly equal to it before it is printed.
//!
//! The normal form (module doc of [`super`]) is right for deciding equality and
//! wrong for reading: `s_{23}^2` is stored as `c_2^2 + c_3^2 − 2c_2^2c_3^2 +
//! 2c_2c_3s_2s_3`. This pass chooses, among forms equal to the normal form, a
//! short one, and represents it as a small display tree ([`DisplayTree`]: sum, product,
//! power, atom, number) that prints to LaTeX and to the plain-text syntax:
//!
//! 1. *Trigonometric fitting.* The value is split by its non-trigonometric
//!    monomials (parameters, `q`, `q̇`, `q̈`); each coefficient `T`, a polynomial in
//!    `c_i, s_i`, is rewritten greedily as a sum of products of angle-sum atoms
//!    `c_S = cos(Σ_{j∈S} q_j)`, `s_S` for any joint set `S` (not only consecutive
//!    joints), their squares and pairwise products (`s_{23}^2`, `c_2c_{23}`) and
//!    `s_j^2 = 1 − c_j^2` (Pythagoras, the normal form's rule read backwards):
//!    a candidate `r·C` (a monomial `r` of `T` times a candidate `C`) replaces
//!    the terms of its expansion when that removes at least two terms. Each step
//!    subtracts an exact expansion, so the rewritten sum equals `T`.
//! 2. *Factoring.* Common factors are pulled out of sums (monomial content with
//!    its rational gcd, e.g. `g_0` or `m_2 l_1 d_{c2} s_2`), terms are collected by
//!    the inertial parameters (`m_i`, `I_{ci,..}`) as textbooks do, perfect
//!    squares `A^2 ± 2AB + B^2 → (A ± B)^2` are recognised, and inside a group a
//!    factor shared by several terms is collected.
//! 3. *Check.* The tree is printed in the plain-text syntax, parsed back and
//!    compared with the normal form; a mismatch is a [`DisplayError`], never a
//!    printed formula.
//!
//! The pass is bounded: values above [`MAX_TERMS`] terms print in the plain form,
//! and the fitting stops after [`WORK_LIMIT`] + [`WORK_PER_TERM`]·terms
//! units of work (terms of candidate expansions examined) per value and keeps the terms it has
//! not rewritten as they are, so its cost does not grow with the size of the
//! search, only with the size of the value.
//!
//! Operation counts ([`DisplayTree::count_ops`]) follow SymPy's `count_ops`: one per
//! `+`, `−`, `×`, `/`, power and function application.

use std::collections::{BTreeMap, HashMap};

use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::Expr;
use super::accum::Acc;
use super::atom::{self, Factor, Kind, f_atom, f_exp, kind};
use super::coeff::Coeff;
use super::print::{DAtom, DFactor, Latex, PRINT_REBASE_LIMIT, Syntax, Text};

/// Work bound of the trigonometric fitting per value: terms of candidate
/// expansions examined, at most this many plus [`WORK_PER_TERM`] per term of the
/// value. Past it the remaining terms are displayed as they are.
pub const WORK_LIMIT: u64 = 5_000;
/// See [`WORK_LIMIT`].
pub const WORK_PER_TERM: u64 = 100;

/// Values with more terms than this are displayed in the plain form (angle sums
/// of consecutive joints recombined, terms collected by masses and inertias),
/// without fitting, factoring or the parse-back check.
pub const MAX_TERMS: usize = 64;

fn work_limit(e: &Expr) -> u64 {
    WORK_LIMIT + WORK_PER_TERM * e.n_terms() as u64
}

/// Candidates per joint set of a coefficient (angle sums, squares, products).
const MAX_CANDIDATES: usize = 400;

/// Joint sets of any size up to this are candidates; longer ones only as runs of
/// consecutive joints (the angle sums of planar chains).
const MAX_SUBSET: usize = 3;
const MAX_RUN: usize = 8;

/// The displayed form did not normalise back to the value (a bug in a rewrite
/// rule); the formula is not printed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("display form {display:?} is not equal to the value {value:?}")]
pub struct DisplayError {
    pub display: String,
    pub value: String,
}

/// A display tree: what is printed, exactly equal to the value it shows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DisplayTree(pub(super) N);

#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum N {
    Num(Coeff),
    Atom(DAtom),
    Pow(Box<N>, u32),
    /// A product; a number, if any, comes first.
    Prod(Vec<N>),
    Sum(Vec<N>),
}

/// The rewrite rules the pass uses: the expansions of `cos` and `sin` of an
/// angle sum. A test injects a wrong one to show that the check catches it.
#[derive(Clone, Copy)]
pub(super) struct Rules {
    pub(super) cos_sin_of_sum: fn(&[u32]) -> (Expr, Expr),
    /// `−(x_1 + … + x_n)` term by term, for the `−(a − d)` form.
    pub(super) negate_sum: fn(&[N]) -> Vec<N>,
}

/// `−x_k` for every term.
fn true_negate(v: &[N]) -> Vec<N> {
    v.iter().map(neg_node).collect()
}

/// A deliberately wrong negation for tests: the last term keeps its sign.
fn wrong_negate(v: &[N]) -> Vec<N> {
    let mut out: Vec<N> = v.iter().map(neg_node).collect();
    if let (Some(last), Some(orig)) = (out.last_mut(), v.last()) {
        *last = orig.clone();
    }
    out
}

/// `(cos Σ_{j∈S} q_j, sin Σ_{j∈S} q_j)` by the addition theorems.
fn true_sum(s: &[u32]) -> (Expr, Expr) {
    let (mut c, mut sn) = (Expr::one(), Expr::zero());
    for &j in s {
        let (cj, sj) = (Expr::cos_q(j), Expr::sin_q(j));
        let nc = &(&c * &cj) - &(&sn * &sj);
        let ns = &(&sn * &cj) + &(&c * &sj);
        c = nc;
        sn = ns;
    }
    (c, sn)
}

/// A deliberately wrong rule for tests: `cos(a + b) = cos a cos b + sin a sin b`.
fn wrong_sum(s: &[u32]) -> (Expr, Expr) {
    let (mut c, mut sn) = (Expr::one(), Expr::zero());
    for &j in s {
        let (cj, sj) = (Expr::cos_q(j), Expr::sin_q(j));
        let nc = &(&c * &cj) + &(&sn * &sj);
        let ns = &(&sn * &cj) + &(&c * &sj);
        c = nc;
        sn = ns;
    }
    (c, sn)
}

pub(super) const TRUE_RULES: Rules = Rules {
    cos_sin_of_sum: true_sum,
    negate_sum: true_negate,
};

// ---------------------------------------------------------------------------
// Display terms

/// A term `coeff · Π factors` over display atoms, factors sorted.
#[derive(Clone, Debug, PartialEq, Eq)]
struct DT {
    coeff: BigRational,
    f: Vec<DFactor>,
}

fn datom_of(a: atom::Atom) -> DAtom {
    let i = atom::index(a);
    match kind(a) {
        Kind::Param => DAtom::Param(atom::param_name(a)),
        Kind::Q => DAtom::Q(i),
        Kind::Cos => DAtom::Cos(vec![i]),
        Kind::Sin => DAtom::Sin(vec![i]),
        Kind::Qd => DAtom::Qd(i),
        Kind::Qdd => DAtom::Qdd(i),
    }
}

fn is_trig(a: atom::Atom) -> bool {
    matches!(kind(a), Kind::Cos | Kind::Sin)
}

/// Multiplies sorted factor lists (adding exponents of equal atoms).
fn mul_factors(a: &[DFactor], b: &[DFactor]) -> Vec<DFactor> {
    let mut out: Vec<DFactor> = a.to_vec();
    for g in b {
        match out.iter_mut().find(|x| x.atom == g.atom) {
            Some(x) => x.exp += g.exp,
            None => out.push(g.clone()),
        }
    }
    out.sort();
    out
}

fn expr_from(terms: &[(Vec<Factor>, Coeff)]) -> Expr {
    let mut acc = Acc::with_capacity(terms.len());
    for (f, c) in terms {
        acc.add_raw(atom::hash_of(f), f, c.clone());
    }
    acc.finish()
}

// ---------------------------------------------------------------------------
// Trigonometric fitting

struct Cand {
    /// The display factors of the candidate (e.g. `s_{23}^2`).
    f: Vec<DFactor>,
    /// Its normal form.
    exp: Expr,
    /// The terms of `exp`.
    terms: Vec<(Vec<Factor>, Coeff)>,
    /// The term of `exp` used as anchor: factors and coefficient.
    lead: (Vec<Factor>, Coeff),
}

/// The candidates of a joint set, indexed by their anchor monomial.
struct CandSet {
    cands: Vec<Cand>,
    by_lead: HashMap<Vec<Factor>, Vec<usize>>,
}

fn cand_set(cands: Vec<Cand>) -> CandSet {
    let mut by_lead: HashMap<Vec<Factor>, Vec<usize>> = HashMap::new();
    for (i, c) in cands.iter().enumerate() {
        by_lead.entry(c.lead.0.clone()).or_default().push(i);
    }
    CandSet { cands, by_lead }
}

fn trig_atom(is_sin: bool, s: &[u32]) -> DAtom {
    if is_sin {
        DAtom::Sin(s.to_vec())
    } else {
        DAtom::Cos(s.to_vec())
    }
}

/// Joint sets for the candidates of a coefficient over the joints `j`.
fn joint_sets(j: &[u32]) -> Vec<Vec<u32>> {
    let n = j.len();
    let mut sets: Vec<Vec<u32>> = Vec::new();
    if n <= 16 {
        for size in 2..=MAX_SUBSET.min(n) {
            for mask in 0u32..(1 << n) {
                if mask.count_ones() as usize == size {
                    sets.push(
                        (0..n)
                            .filter(|&k| mask & (1 << k) != 0)
                            .map(|k| j[k])
                            .collect(),
                    );
                }
            }
        }
    }
    for len in (MAX_SUBSET + 1)..=MAX_RUN.min(n) {
        for w in j.windows(len) {
            if w.windows(2).all(|p| p[1] == p[0] + 1) {
                sets.push(w.to_vec());
            }
        }
    }
    sets
}

fn candidates(j: &[u32], rules: &Rules) -> Vec<Cand> {
    let sets = joint_sets(j);
    let mut sums: Vec<(Vec<u32>, Expr, Expr)> = Vec::new();
    for s in &sets {
        let (c, sn) = (rules.cos_sin_of_sum)(s);
        sums.push((s.clone(), c, sn));
    }
    let singles: Vec<(Vec<u32>, Expr, Expr)> = j
        .iter()
        .map(|&i| (vec![i], Expr::cos_q(i), Expr::sin_q(i)))
        .collect();
    let mut out: Vec<(Vec<DFactor>, Expr)> = Vec::new();
    // Degree 1: the angle sums.
    for (s, c, sn) in &sums {
        out.push((vec![f1(trig_atom(false, s), 1)], c.clone()));
        out.push((vec![f1(trig_atom(true, s), 1)], sn.clone()));
    }
    // Pythagoras: s_j^2 = 1 − c_j^2.
    for (s, _, sn) in &singles {
        out.push((vec![f1(trig_atom(true, s), 2)], sn * sn));
    }
    // Squares and c_S s_S of the sums.
    for (s, c, sn) in &sums {
        out.push((vec![f1(trig_atom(false, s), 2)], c * c));
        out.push((vec![f1(trig_atom(true, s), 2)], sn * sn));
        out.push((
            vec![f1(trig_atom(false, s), 1), f1(trig_atom(true, s), 1)],
            c * sn,
        ));
    }
    // A single joint times a sum, then two sums.
    'outer: for (a, b) in [(&singles, &sums), (&sums, &sums)] {
        for (x, (sa, ca, sna)) in a.iter().enumerate() {
            for (y, (sb, cb, snb)) in b.iter().enumerate() {
                if std::ptr::eq(a, b) && y <= x {
                    continue;
                }
                for (ia, ea) in [(false, ca), (true, sna)] {
                    for (ib, eb) in [(false, cb), (true, snb)] {
                        if out.len() >= MAX_CANDIDATES {
                            break 'outer;
                        }
                        let mut f = vec![f1(trig_atom(ia, sa), 1), f1(trig_atom(ib, sb), 1)];
                        f.sort();
                        out.push((f, ea * eb));
                    }
                }
            }
        }
    }
    out.truncate(MAX_CANDIDATES);
    out.into_iter()
        .filter(|(_, e)| e.n_terms() >= 2)
        .map(|(f, exp)| {
            let lead = exp
                .iter()
                .max_by_key(|(m, _)| m.factors().len())
                .map(|(m, c)| (m.factors().to_vec(), c.clone()))
                .unwrap_or((Vec::new(), Coeff::ONE));
            let terms = exp
                .iter()
                .map(|(m, c)| (m.factors().to_vec(), c.clone()))
                .collect();
            Cand {
                f,
                exp,
                terms,
                lead,
            }
        })
        .collect()
}

fn f1(atom: DAtom, exp: u32) -> DFactor {
    DFactor { atom, exp }
}

fn mono_expr(f: &[Factor]) -> Expr {
    expr_from(&[(f.to_vec(), Coeff::ONE)])
}

fn dfactors_of(f: &[Factor]) -> Vec<DFactor> {
    let mut v: Vec<DFactor> = f
        .iter()
        .map(|&x| f1(datom_of(f_atom(x)), f_exp(x)))
        .collect();
    v.sort();
    v
}

/// Candidates by (rule, joint set).
type GlobalCache = HashMap<(usize, Vec<u32>), std::rc::Rc<CandSet>>;

thread_local! {
    /// Candidates by joint set and rule, shared by all values a thread displays
    /// (a handful of joint sets per robot).
    static CANDIDATES: std::cell::RefCell<GlobalCache> =
        std::cell::RefCell::new(HashMap::new());
}

fn cached_candidates(joints: &[u32], rules: &Rules) -> std::rc::Rc<CandSet> {
    let key = (rules.cos_sin_of_sum as usize, joints.to_vec());
    if let Some(c) = CANDIDATES.with(|m| m.borrow().get(&key).cloned()) {
        return c;
    }
    let c = std::rc::Rc::new(cand_set(candidates(joints, rules)));
    CANDIDATES.with(|m| {
        let mut m = m.borrow_mut();
        // Bounded: joint sets of one robot are few; start afresh past 256.
        if m.len() >= 256 {
            m.clear();
        }
        m.insert(key, c.clone());
    });
    c
}

/// The candidates of each joint set met while displaying one value.
type CandCache = HashMap<Vec<u32>, std::rc::Rc<CandSet>>;

/// Rewrites the trigonometric polynomial `t` as a short sum of display terms
/// (see the module doc, step 1); `work` counts against `limit`.
fn fit(t: &Expr, rules: &Rules, cache: &mut CandCache, work: &mut u64, limit: u64) -> Vec<DT> {
    let mut out: Vec<DT> = Vec::new();
    let mut t = t.clone();
    if t.n_terms() >= 2 {
        let mut joints: Vec<u32> = t
            .iter()
            .flat_map(|(m, _)| m.factors().iter().map(|&f| atom::index(f_atom(f))))
            .collect();
        joints.sort_unstable();
        joints.dedup();
        let cands = cache
            .entry(joints.clone())
            .or_insert_with(|| cached_candidates(&joints, rules))
            .clone();
        let mut buf: Vec<Factor> = Vec::new();
        loop {
            if *work > limit || t.n_terms() < 2 {
                break;
            }
            let map: HashMap<Vec<Factor>, Coeff> = t
                .iter()
                .map(|(m, c)| (m.factors().to_vec(), c.clone()))
                .collect();
            let mut order: Vec<(Vec<Factor>, Coeff)> = t
                .iter()
                .map(|(m, c)| (m.factors().to_vec(), c.clone()))
                .collect();
            // Trigonometric atom ids are fixed (kind, joint): a deterministic order.
            order.sort_unstable_by(|a, b| a.0.cmp(&b.0));
            // (gain, multiplier, candidate, alpha)
            let mut best: Option<(i64, Vec<Factor>, usize, Coeff)> = None;
            'search: for (m, cm) in &order {
                // Every divisor d of m that anchors a candidate: r = m / d.
                let exps: Vec<u32> = m.iter().map(|&f| f_exp(f)).collect();
                let n_div: u64 = exps.iter().map(|&e| u64::from(e) + 1).product();
                if n_div > 1024 {
                    continue;
                }
                let mut divisor_exps = vec![0u32; m.len()];
                for _ in 0..n_div {
                    // Next exponent vector (mixed radix), d = Π f^divisor_exps.
                    *work += 1;
                    let d: Vec<Factor> = m
                        .iter()
                        .zip(&divisor_exps)
                        .filter(|&(_, &k)| k > 0)
                        .map(|(&f, &k)| atom::factor(f_atom(f), k))
                        .collect();
                    let r: Vec<Factor> = m
                        .iter()
                        .zip(&divisor_exps)
                        .filter(|&(&f, &k)| f_exp(f) > k)
                        .map(|(&f, &k)| atom::factor(f_atom(f), f_exp(f) - k))
                        .collect();
                    for k in 0..divisor_exps.len() {
                        if divisor_exps[k] < exps[k] {
                            divisor_exps[k] += 1;
                            break;
                        }
                        divisor_exps[k] = 0;
                    }
                    let Some(idx) = cands.by_lead.get(&d) else {
                        continue;
                    };
                    for &ci in idx {
                        let cand = &cands.cands[ci];
                        *work += cand.terms.len() as u64;
                        if *work > limit {
                            break 'search;
                        }
                        let alpha = cm.mul(&cand.lead.1.recip().unwrap_or(Coeff::ONE));
                        let (mut matched, mut absent) = (0i64, 0i64);
                        let mut reduced = false;
                        for (f, c) in &cand.terms {
                            let merged = atom::merge_into(&r, f, &mut buf);
                            if merged.sin || merged.overflow {
                                // r·C has sin² to reduce: not compared term by term.
                                reduced = true;
                                break;
                            }
                            match map.get(buf.as_slice()) {
                                Some(have) if *have == alpha.mul(c) => matched += 1,
                                Some(_) => {}
                                None => absent += 1,
                            }
                        }
                        let gain = matched - absent - 1;
                        if !reduced && gain >= 1 && best.as_ref().is_none_or(|b| gain > b.0) {
                            best = Some((gain, r.clone(), ci, alpha));
                        }
                    }
                }
            }
            let Some((_, r, ci, alpha)) = best else {
                break;
            };
            let cand = &cands.cands[ci];
            let rc = if r.is_empty() {
                cand.exp.clone()
            } else {
                &mono_expr(&r) * &cand.exp
            };
            t -= &rc.scale(&alpha);
            out.push(DT {
                coeff: alpha.to_big(),
                f: mul_factors(&dfactors_of(&r), &cand.f),
            });
        }
    }
    for (m, c) in t.iter() {
        out.push(DT {
            coeff: c.to_big(),
            f: dfactors_of(m.factors()),
        });
    }
    merge(out)
}

/// Adds up terms with equal factors, drops zeros, sorts.
fn merge(terms: Vec<DT>) -> Vec<DT> {
    let mut map: BTreeMap<Vec<DFactor>, BigRational> = BTreeMap::new();
    for t in terms {
        *map.entry(t.f).or_insert_with(BigRational::zero) += t.coeff;
    }
    let mut v: Vec<DT> = map
        .into_iter()
        .filter(|(_, c)| !c.is_zero())
        .map(|(f, coeff)| DT { coeff, f })
        .collect();
    sort_terms(&mut v);
    v
}

/// Display order of terms: by factors, constants last.
fn sort_terms(v: &mut [DT]) {
    v.sort_by(|a, b| match (a.f.is_empty(), b.f.is_empty()) {
        (true, true) => std::cmp::Ordering::Equal,
        (true, false) => std::cmp::Ordering::Greater,
        (false, true) => std::cmp::Ordering::Less,
        _ => a.f.cmp(&b.f),
    });
}

/// The trigonometric parts of the terms sharing a non-trigonometric monomial.
type TrigTerms = Vec<(Vec<Factor>, Coeff)>;

/// Step 1 for the whole value: the display terms.
fn fitted_terms(e: &Expr, rules: &Rules) -> Vec<DT> {
    let mut by_key: BTreeMap<Vec<Factor>, TrigTerms> = BTreeMap::new();
    for (m, c) in e.iter() {
        let (trig, rest): (Vec<Factor>, Vec<Factor>) =
            m.factors().iter().partition(|&&f| is_trig(f_atom(f)));
        by_key.entry(rest).or_default().push((trig, c.clone()));
    }
    // Parameter ids are process-local: order the keys by their display factors.
    let mut keyed: Vec<(Vec<DFactor>, TrigTerms)> = by_key
        .into_iter()
        .map(|(k, v)| (dfactors_of(&k), v))
        .collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0));
    let mut work = 0u64;
    let limit = work_limit(e);
    let mut cache = CandCache::new();
    let mut out = Vec::new();
    for (key, trig) in keyed {
        for t in fit(&expr_from(&trig), rules, &mut cache, &mut work, limit) {
            out.push(DT {
                coeff: t.coeff,
                f: mul_factors(&key, &t.f),
            });
        }
    }
    merge(out)
}

// ---------------------------------------------------------------------------
// Factoring into a tree

fn is_collected(a: &DAtom) -> bool {
    super::print::is_collected(a)
}

fn num(c: &BigRational) -> N {
    N::Num(Coeff::from_big(c.clone()))
}

/// A term as a tree node.
fn term_node(t: &DT) -> N {
    let mut v: Vec<N> = Vec::new();
    if !t.coeff.is_one() || t.f.is_empty() {
        v.push(num(&t.coeff));
    }
    for f in &t.f {
        v.push(factor_node(f));
    }
    prod(v)
}

fn factor_node(f: &DFactor) -> N {
    let a = N::Atom(f.atom.clone());
    if f.exp == 1 {
        a
    } else {
        N::Pow(Box::new(a), f.exp)
    }
}

/// A product, flattened: `Prod([x])` is `x`.
fn prod(mut v: Vec<N>) -> N {
    let mut flat = Vec::with_capacity(v.len());
    for x in v.drain(..) {
        match x {
            N::Prod(inner) => flat.extend(inner),
            x => flat.push(x),
        }
    }
    // Numbers first, multiplied together.
    let mut c = BigRational::one();
    let mut rest = Vec::with_capacity(flat.len());
    for x in flat {
        match x {
            N::Num(k) => c *= k.to_big(),
            x => rest.push(x),
        }
    }
    if c.is_zero() {
        return N::Num(Coeff::from_big(c));
    }
    if !c.is_one() || rest.is_empty() {
        rest.insert(0, num(&c));
    }
    if rest.len() == 1 {
        rest.pop().unwrap_or(N::Num(Coeff::ONE))
    } else {
        N::Prod(rest)
    }
}

fn sum(v: Vec<N>) -> N {
    let mut flat = Vec::with_capacity(v.len());
    for x in v {
        match x {
            N::Sum(inner) => flat.extend(inner),
            x => flat.push(x),
        }
    }
    match flat.len() {
        0 => N::Num(Coeff::from_big(BigRational::zero())),
        1 => flat.pop().unwrap_or(N::Num(Coeff::ONE)),
        _ => N::Sum(flat),
    }
}

fn rat_gcd(a: &BigRational, b: &BigRational) -> BigRational {
    BigRational::new(a.numer().gcd(b.numer()), a.denom().lcm(b.denom()))
}

/// The common factor of the terms: atoms with their least exponent, and the
/// rational gcd of the coefficients (negative when every term is).
fn content(terms: &[DT]) -> DT {
    let mut f: Vec<DFactor> = terms[0].f.clone();
    for t in &terms[1..] {
        f.retain_mut(|x| match t.f.iter().find(|y| y.atom == x.atom) {
            Some(y) => {
                x.exp = x.exp.min(y.exp);
                true
            }
            None => false,
        });
    }
    let mut g = terms[0].coeff.abs();
    for t in &terms[1..] {
        g = rat_gcd(&g, &t.coeff);
    }
    // A number is pulled out only when it is one of the coefficients, so that some
    // term is left with ±1 (`½(2q̇_1 + q̇_2)`, `0.3(q̇_1 + q̇_2)`); a gcd that is none of
    // them (`0.1(−10q_3 + 3)` for `−q_3 + 0.3`, `⅙(2a + 3b)`) is not.
    if !terms.iter().any(|t| t.coeff.abs() == g) {
        g = BigRational::one();
    }
    if terms.iter().all(|t| t.coeff.is_negative()) {
        g = -g;
    }
    DT { coeff: g, f }
}

fn divide_term(t: &DT, c: &DT) -> DT {
    let mut f = Vec::with_capacity(t.f.len());
    for x in &t.f {
        match c.f.iter().find(|y| y.atom == x.atom) {
            Some(y) if y.exp == x.exp => {}
            Some(y) => f.push(f1(x.atom.clone(), x.exp - y.exp)),
            None => f.push(x.clone()),
        }
    }
    DT {
        coeff: &t.coeff / &c.coeff,
        f,
    }
}

/// `√t` when `t` is the square of a monomial with positive rational coefficient.
fn sqrt_term(t: &DT) -> Option<DT> {
    if !t.coeff.is_positive() || t.f.iter().any(|x| x.exp % 2 != 0) {
        return None;
    }
    let root = |n: &num_bigint::BigInt| {
        let r = n.sqrt();
        (&r * &r == *n).then_some(r)
    };
    let (p, q) = (root(t.coeff.numer())?, root(t.coeff.denom())?);
    Some(DT {
        coeff: BigRational::new(p, q),
        f: t.f.iter().map(|x| f1(x.atom.clone(), x.exp / 2)).collect(),
    })
}

fn mul_terms(a: &DT, b: &DT) -> DT {
    DT {
        coeff: &a.coeff * &b.coeff,
        f: mul_factors(&a.f, &b.f),
    }
}

/// `±(A ± B)^2` when the three terms are `±(A^2 ± 2AB + B^2)`.
fn perfect_square(terms: &[DT]) -> Option<N> {
    if terms.len() != 3 {
        return None;
    }
    if terms.iter().filter(|t| t.coeff.is_negative()).count() >= 2 {
        let neg: Vec<DT> = terms
            .iter()
            .map(|t| DT {
                coeff: -t.coeff.clone(),
                f: t.f.clone(),
            })
            .collect();
        return positive_square(&neg).map(|sq| prod(vec![N::Num(Coeff::int(-1)), sq]));
    }
    positive_square(terms)
}

fn positive_square(terms: &[DT]) -> Option<N> {
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let (Some(a), Some(b)) = (sqrt_term(&terms[i]), sqrt_term(&terms[j])) else {
            continue;
        };
        let mut ab = mul_terms(&a, &b);
        ab.coeff *= BigRational::from_integer(2.into());
        let cross = &terms[k];
        if ab.f != cross.f || ab.coeff.abs() != cross.coeff.abs() {
            continue;
        }
        let mut b = b;
        if cross.coeff.is_negative() {
            b.coeff = -b.coeff;
        }
        let (a, b) = if a.f <= b.f || a.f.is_empty() {
            (a, b)
        } else {
            (b, a)
        };
        let (a, b) = if b.f.is_empty() || !a.f.is_empty() {
            (a, b)
        } else {
            (b, a)
        };
        // (−A + B)^2 reads better as (A − B)^2.
        let (a, b) = if a.coeff.is_negative() {
            (
                DT {
                    coeff: -a.coeff,
                    f: a.f,
                },
                DT {
                    coeff: -b.coeff,
                    f: b.f,
                },
            )
        } else {
            (a, b)
        };
        return Some(N::Pow(Box::new(sum(vec![term_node(&a), term_node(&b)])), 2));
    }
    None
}

/// The tree of a sum of terms: content first, then the inertial groups.
fn build_top(mut terms: Vec<DT>) -> N {
    if terms.is_empty() {
        return N::Num(Coeff::from_big(BigRational::zero()));
    }
    if terms.len() == 1 {
        return term_node(&terms[0]);
    }
    sort_terms(&mut terms);
    let c = content(&terms);
    if !c.f.is_empty() {
        let inner: Vec<DT> = terms.iter().map(|t| divide_term(t, &c)).collect();
        return prod(vec![term_node(&c), build_groups(inner)]);
    }
    build_groups(terms)
}

/// Collects by the inertial parameters (`m_i`, `I_..`) in display order.
fn build_groups(terms: Vec<DT>) -> N {
    let mut map: BTreeMap<Vec<DFactor>, Vec<DT>> = BTreeMap::new();
    for t in terms {
        let (key, rest): (Vec<DFactor>, Vec<DFactor>) =
            t.f.into_iter().partition(|f| is_collected(&f.atom));
        map.entry(key).or_default().push(DT {
            coeff: t.coeff,
            f: rest,
        });
    }
    if map.len() == 1 && map.keys().all(Vec::is_empty) {
        // No mass or inertia to collect by (e.g. inside g_0 or m_1 already pulled out).
        let inner = map.into_values().next().unwrap_or_default();
        return build_inner(inner, 0);
    }
    let mut items: Vec<(Vec<DFactor>, N)> = Vec::new();
    for (key, inner) in map {
        if key.is_empty() || inner.len() == 1 {
            for t in inner {
                let full = DT {
                    coeff: t.coeff,
                    f: mul_factors(&key, &t.f),
                };
                items.push((full.f.clone(), term_node(&full)));
            }
        } else {
            let k = DT {
                coeff: BigRational::one(),
                f: key.clone(),
            };
            items.push((key, prod(vec![term_node(&k), build_inner(inner, 0)])));
        }
    }
    items.sort_by(|a, b| match (a.0.is_empty(), b.0.is_empty()) {
        (true, true) => std::cmp::Ordering::Equal,
        (true, false) => std::cmp::Ordering::Greater,
        (false, true) => std::cmp::Ordering::Less,
        _ => a.0.cmp(&b.0),
    });
    sum(items.into_iter().map(|(_, n)| n).collect())
}

/// A sum inside a group: content, perfect square, then collection by the factor
/// shared by most terms (at least two).
fn build_inner(mut terms: Vec<DT>, depth: usize) -> N {
    if terms.len() == 1 {
        return term_node(&terms[0]);
    }
    sort_terms(&mut terms);
    let c = content(&terms);
    if !c.f.is_empty() {
        let inner: Vec<DT> = terms.iter().map(|t| divide_term(t, &c)).collect();
        return prod(vec![term_node(&c), build_inner(inner, depth + 1)]);
    }
    if let Some(sq) = perfect_square(&terms) {
        return sq;
    }
    if depth < 8 {
        // The atom in most terms (ties: display order), among atoms with the same
        // exponent in every term that has them (collecting `l_1` out of `l_1^2 +
        // 2l_1d_{c2}c_2` would split a power, which no textbook does).
        let mut counts: BTreeMap<DAtom, (usize, Option<u32>)> = BTreeMap::new();
        for t in &terms {
            for f in &t.f {
                let e = counts.entry(f.atom.clone()).or_insert((0, Some(f.exp)));
                e.0 += 1;
                if e.1 != Some(f.exp) {
                    e.1 = None;
                }
            }
        }
        let best = counts
            .iter()
            .filter(|&(_, &(n, e))| n >= 2 && e.is_some())
            .max_by(|a, b| a.1.0.cmp(&b.1.0).then(b.0.cmp(a.0)))
            .map(|(a, _)| a.clone());
        if let Some(a) = best {
            let (with, without): (Vec<DT>, Vec<DT>) = terms
                .into_iter()
                .partition(|t| t.f.iter().any(|f| f.atom == a));
            // Everything the terms with `a` share, sign included.
            let k = content(&with);
            let inner: Vec<DT> = with.iter().map(|t| divide_term(t, &k)).collect();
            let collected = prod(vec![term_node(&k), build_inner(inner, depth + 1)]);
            let rest = if without.is_empty() {
                Vec::new()
            } else {
                vec![build_inner(without, depth + 1)]
            };
            let mut v = vec![collected];
            v.extend(rest);
            return sum(v);
        }
    }
    sum(terms.iter().map(term_node).collect())
}

/// `−x`.
fn neg_node(x: &N) -> N {
    prod(vec![N::Num(Coeff::int(-1)), x.clone()])
}

/// The `−(a − d)` form: a sum that is a factor of a product and starts with a minus
/// sign, with at least as many negative terms as positive ones, is negated and its
/// sign moved to the product (`c_2 s_1(−a_2 + d_{c2})` → `−c_2 s_1(a_2 − d_{c2})`), as
/// textbooks write it — where the product's sign costs nothing: at the top of the
/// formula or after another term of a sum, where it only turns `+` into `−`. A product
/// that leads a sum inside parentheses is left with its sign (its sums are negated in
/// pairs, or to cancel its own minus), so that a minus never moves to the front of an
/// enclosing parenthesis. Bottom-up, so inner sums are settled first. The same pass
/// letting every sign move (a minus moved to the front of a parenthesis may be settled
/// there in turn: `c_1(s_{23}(−a_3 + d_{c3}) − a_2 s_2)` → `−c_1(s_{23}(a_3 − d_{c3}) +
/// a_2 s_2)`) is taken instead when it leaves fewer parentheses that open with a minus.
fn lead_positive(n: N, rules: &Rules) -> N {
    let careful = settle(n.clone(), true, false, rules);
    let cascade = settle(n, true, true, rules);
    if minus_parens(&cascade, false) < minus_parens(&careful, false) {
        cascade
    } else {
        careful
    }
}

/// Sums in parentheses (`paren`: `n` is inside a product or a power) whose first term
/// is negative.
fn minus_parens(n: &N, paren: bool) -> usize {
    match n {
        N::Sum(v) => {
            usize::from(paren && v.first().is_some_and(N::is_negative))
                + v.iter().map(|x| minus_parens(x, false)).sum::<usize>()
        }
        N::Pow(b, _) => minus_parens(b, true),
        N::Prod(v) => v.iter().map(|x| minus_parens(x, true)).sum(),
        _ => 0,
    }
}

/// [`lead_positive`] of `n`; `free`: a change of sign of `n` is free (always, with
/// `cascade`).
fn settle(n: N, free: bool, cascade: bool, rules: &Rules) -> N {
    let free = free || cascade;
    match n {
        // Inside a sum, the terms after the first carry a free sign; so does the
        // first when the sum is not in parentheses (`free` here: the top).
        N::Sum(v) => sum(v
            .into_iter()
            .enumerate()
            .map(|(k, x)| settle(x, k > 0 || free, cascade, rules))
            .collect()),
        N::Pow(b, e) => N::Pow(Box::new(settle(*b, false, cascade, rules)), e),
        N::Prod(v) => {
            let v: Vec<N> = v
                .into_iter()
                .map(|x| settle(x, false, cascade, rules))
                .collect();
            let negative = matches!(v.first(), Some(N::Num(c)) if c.is_negative());
            let flippable: Vec<usize> = (0..v.len())
                .filter(|&k| matches!(&v[k], N::Sum(t) if leads_negative(t)))
                .collect();
            // How many to negate: all, unless that would give a product leading a
            // parenthesis a new minus sign; then all but the first.
            let odd = flippable.len() % 2 == 1;
            let skip = usize::from(!free && odd && !negative);
            let mut flip = vec![false; v.len()];
            for &k in &flippable[skip..] {
                flip[k] = true;
            }
            let flips = flippable.len() - skip;
            let mut out = Vec::with_capacity(v.len() + 1);
            if flips % 2 == 1 {
                out.push(N::Num(Coeff::int(-1)));
            }
            for (x, f) in v.into_iter().zip(flip) {
                match x {
                    N::Sum(terms) if f => out.push(sum((rules.negate_sum)(&terms))),
                    x => out.push(x),
                }
            }
            prod(out)
        }
        x => x,
    }
}

/// The first term is negative and negatives are at least half of the terms.
fn leads_negative(terms: &[N]) -> bool {
    let neg = terms.iter().filter(|x| x.is_negative()).count();
    terms.first().is_some_and(N::is_negative) && 2 * neg >= terms.len()
}

// ---------------------------------------------------------------------------
// Printing and counting

impl N {
    /// True when the node prints with a leading minus sign.
    fn is_negative(&self) -> bool {
        match self {
            N::Num(c) => c.is_negative(),
            N::Prod(v) => matches!(v.first(), Some(N::Num(c)) if c.is_negative()),
            _ => false,
        }
    }

    /// The node without its sign.
    fn abs(&self) -> N {
        match self {
            N::Num(c) => N::Num(c.abs()),
            N::Prod(v) => prod(
                v.iter()
                    .map(|x| match x {
                        N::Num(c) => N::Num(c.abs()),
                        x => x.clone(),
                    })
                    .collect(),
            ),
            x => x.clone(),
        }
    }

    fn print<S: Syntax>(&self, syn: &S) -> String {
        match self {
            N::Num(c) => {
                // In the syntax's number style, as in the flat form.
                let s = super::round::coeff_str(syn, &c.abs());
                if c.is_negative() { format!("-{s}") } else { s }
            }
            N::Atom(a) => syn.atom(a),
            N::Pow(b, e) => match &**b {
                N::Atom(a) => syn.power(syn.atom(a), *e),
                b => syn.power(syn.paren(b.print(syn)), *e),
            },
            N::Prod(v) => {
                let mut parts: Vec<String> = Vec::new();
                let mut sign = "";
                let last = |x: &N| match x {
                    N::Atom(a) => syn.goes_last(a),
                    N::Pow(b, _) => matches!(&**b, N::Atom(a) if syn.goes_last(a)),
                    _ => false,
                };
                let mut order: Vec<(usize, &N)> = v.iter().enumerate().collect();
                order.sort_by_key(|&(_, x)| last(x));
                for (k, x) in order {
                    match x {
                        N::Num(c) if k == 0 => {
                            if c.is_negative() {
                                sign = "-";
                            }
                            let a = c.abs();
                            if !a.is_one() {
                                parts.push(N::Num(a).print(syn));
                            }
                        }
                        N::Sum(_) => parts.push(syn.paren(x.print(syn))),
                        x => parts.push(x.print(syn)),
                    }
                }
                format!("{sign}{}", parts.join(syn.times()))
            }
            N::Sum(v) => {
                let mut out = String::new();
                for (k, x) in v.iter().enumerate() {
                    let neg = x.is_negative();
                    match (k, neg) {
                        (0, true) => out.push('-'),
                        (0, false) => {}
                        (_, true) => out.push_str(" - "),
                        (_, false) => out.push_str(" + "),
                    }
                    out.push_str(&x.abs().print(syn));
                }
                out
            }
        }
    }

    /// Operations in SymPy's `count_ops` convention (see [`DisplayTree::count_ops`]).
    fn ops(&self) -> usize {
        match self {
            N::Num(c) => {
                let (_, d) = c.parts();
                usize::from(c.is_negative()) + usize::from(d != "1")
            }
            N::Atom(DAtom::Cos(v) | DAtom::Sin(v)) => v.len(),
            N::Atom(_) => 0,
            N::Pow(b, _) => 1 + b.ops(),
            N::Prod(v) => {
                let (c, rest): (Option<&Coeff>, &[N]) = match v.split_first() {
                    Some((N::Num(c), rest)) => (Some(c), rest),
                    _ => (None, v.as_slice()),
                };
                let mut n: usize = rest.iter().map(N::ops).sum();
                let mut args = rest.len();
                if let Some(c) = c {
                    n += usize::from(c.is_negative());
                    let (p, d) = c.abs().parts();
                    if d != "1" {
                        n += 1;
                    }
                    if p != "1" {
                        args += 1;
                    }
                }
                n + args.saturating_sub(1)
            }
            N::Sum(v) => {
                let all_neg = v.iter().all(N::is_negative);
                v.len() - 1 + usize::from(all_neg) + v.iter().map(|x| x.abs().ops()).sum::<usize>()
            }
        }
    }
}

impl DisplayTree {
    /// The plain-text syntax read by [`parse`](super::parse).
    pub fn to_text(&self) -> String {
        self.0.print(&Text)
    }

    /// LaTeX in the course notes' notation.
    pub fn to_latex(&self) -> String {
        self.0.print(&Latex)
    }

    pub(super) fn print_with<S: Syntax>(&self, syn: &S) -> String {
        self.0.print(syn)
    }

    /// The number of operations in the sense of SymPy's `count_ops`
    /// (`sympy.count_ops(expr)`, visual=False): one per `+` or `−` between terms,
    /// `×` between factors, `/` of a fraction, power, function application
    /// (`cos(q2 + q3)` is two: the cosine and the `+`) and unary minus (a leading
    /// negative coefficient). `scripts/count-ops-sympy` checks this against SymPy
    /// on the printed text.
    pub fn count_ops(&self) -> usize {
        self.0.ops()
    }
}

/// The display tree of `e` with the given rules, checked against `e`.
pub(super) fn display_with(e: &Expr, rules: &Rules) -> Result<DisplayTree, DisplayError> {
    checked(unchecked_display(e, rules), e)
}

/// The display tree of `e` with the given rules, not yet checked ([`checked`]).
fn unchecked_display(e: &Expr, rules: &Rules) -> DisplayTree {
    DisplayTree(lead_positive(build_top(fitted_terms(e, rules)), rules))
}

/// `node` if its printed text normalises back to `e`, else the mismatch as an error.
fn checked(node: DisplayTree, e: &Expr) -> Result<DisplayTree, DisplayError> {
    let text = node.to_text();
    // The check: the printed text normalises back to the value. Parsing cannot
    // exceed the budget that produced `e` by more than the terms of `e` times
    // the expansions of the fitted atoms; a parse failure is a mismatch too.
    let unbounded = super::Budget::unbounded();
    match super::parse_within(&text, unbounded) {
        Ok(back) if back == *e => Ok(node),
        _ => Err(DisplayError {
            display: text,
            value: e.to_text(),
        }),
    }
}

// ---------------------------------------------------------------------------
// Memo

/// Results of the bounded pass by value, while a [`DisplayTree::with_memo`] scope is open.
type Memo = super::ExprMap<Result<DisplayTree, DisplayError>>;

thread_local! {
    /// The memo of the open [`DisplayTree::with_memo`] scope of this thread, if any.
    static MEMO: std::cell::RefCell<Option<Memo>> = const { std::cell::RefCell::new(None) };
}

/// The checked display tree of `e` (at most [`MAX_TERMS`] terms), from the memo when
/// a [`DisplayTree::with_memo`] scope is open and `e` was displayed in it.
fn display_memoized(e: &Expr) -> Result<DisplayTree, DisplayError> {
    let hash = memo_hash(e);
    if let Some(r) = memo_get(hash, e) {
        return r;
    }
    let r = display_with(e, &TRUE_RULES);
    memo_insert(hash, e, &r);
    r
}

/// The key of `e` in the open [`DisplayTree::with_memo`] scope (`None` outside one,
/// where nothing is hashed).
fn memo_hash(e: &Expr) -> Option<u64> {
    MEMO.with(|m| m.borrow().is_some().then(|| Memo::hash_of(e)))
}

/// The memoized display of `e` (key `hash`), if any.
fn memo_get(hash: Option<u64>, e: &Expr) -> Option<Result<DisplayTree, DisplayError>> {
    let hash = hash?;
    MEMO.with(|m| m.borrow().as_ref().and_then(|m| m.get(hash, e).cloned()))
}

/// Records the checked display of `e` (key `hash`) in the open
/// [`DisplayTree::with_memo`] scope.
fn memo_insert(hash: Option<u64>, e: &Expr, r: &Result<DisplayTree, DisplayError>) {
    let Some(hash) = hash else { return };
    MEMO.with(|m| {
        if let Some(m) = m.borrow_mut().as_mut() {
            m.insert(hash, e.clone(), r.clone());
        }
    });
}

impl DisplayTree {
    /// Runs `f` with a memo of display results: inside it, the display form of a value
    /// (through [`Expr::display_bounded`], hence every `to_latex`, `to_display_text`) is
    /// computed and checked once and reused for every equal value (a page shows the same
    /// entry of M in M, Ṁ, the Euler–Lagrange steps and the JSON fields). The memo is
    /// keyed by the exact value ([`Expr`]'s `Eq`, not only its hash), so a hit returns the
    /// tree that was checked against an equal value; it holds only values of at most
    /// [`MAX_TERMS`] terms and is dropped when `f` returns (or unwinds). Nested scopes share
    /// the outer memo.
    pub fn with_memo<R>(f: impl FnOnce() -> R) -> R {
        /// Closes the scope on return and on unwinding.
        struct Close;
        impl Drop for Close {
            fn drop(&mut self) {
                MEMO.with(|m| *m.borrow_mut() = None);
            }
        }
        if MEMO.with(|m| m.borrow().is_some()) {
            return f();
        }
        MEMO.with(|m| *m.borrow_mut() = Some(Memo::new()));
        let _close = Close;
        f()
    }

    /// Test hook: the number of values in the open memo scope (`None` outside one).
    #[doc(hidden)]
    pub fn memo_len() -> Option<usize> {
        MEMO.with(|m| m.borrow().as_ref().map(Memo::len))
    }
}

/// What printing `e` in `syn` gives (the checked display form where
/// [`Expr::display_bounded`] gives one, else the plain form), or `None` as soon as that
/// text is known to be longer than `max_len` bytes. A display form that is too long is
/// not checked: it is never printed.
pub(super) fn print_within<S: Syntax>(e: &Expr, syn: &S, max_len: usize) -> Option<String> {
    let plain = || {
        syn.restart();
        super::print::render_plain_within(syn, e, max_len)
    };
    let fits = |s: String| (s.len() <= max_len).then_some(s);
    if e.basis != 0 && e.has_block_atoms() {
        return match e.in_joint_angles_within(PRINT_REBASE_LIMIT) {
            Some(x) if x.n_terms() <= MAX_TERMS => print_within(&x, syn, max_len),
            _ => match unchecked_in_blocks(e) {
                None => plain(),
                Some(node) => {
                    let s = fits(node.print_with(syn))?;
                    match checked_in_blocks(node, e) {
                        Ok(_) => Some(s),
                        Err(_) => plain(),
                    }
                }
            },
        };
    }
    if e.n_terms() > MAX_TERMS {
        return plain();
    }
    if e.basis != 0 {
        return print_within(&e.clone().relabel(0), syn, max_len);
    }
    let hash = memo_hash(e);
    match memo_get(hash, e) {
        Some(Ok(t)) => fits(t.print_with(syn)),
        Some(Err(_)) => plain(),
        None => {
            let node = unchecked_display(e, &TRUE_RULES);
            let s = fits(node.print_with(syn))?;
            let r = checked(node, e);
            memo_insert(hash, e, &r);
            match r {
                Ok(_) => Some(s),
                Err(_) => plain(),
            }
        }
    }
}

impl Expr {
    /// The display form (see [`mod@self`]): a short form checked to equal `self`;
    /// `Ok(None)` for a value above [`MAX_TERMS`] terms, which prints in the plain form.
    /// Inside [`DisplayTree::with_memo`] an equal value is displayed (and checked) only once.
    pub fn display_bounded(&self) -> Result<Option<DisplayTree>, DisplayError> {
        if self.basis != 0 && self.has_block_atoms() {
            // The rewrite rules read angle sums off products of `cos q_i`, `sin q_i`:
            // a value in a basis of absolute angles is displayed through the default
            // basis when that stays small, else in the plain form.
            return match self.in_joint_angles_within(PRINT_REBASE_LIMIT) {
                Some(e) if e.n_terms() <= MAX_TERMS => e.display_bounded(),
                _ => display_in_blocks(self),
            };
        }
        if self.n_terms() > MAX_TERMS {
            return Ok(None);
        }
        if self.basis != 0 {
            return self.clone().relabel(0).display_bounded();
        }
        display_memoized(self).map(Some)
    }

    /// The display form (see [`mod@self`]): a short form checked to equal `self`,
    /// whatever its size (see [`Expr::display_bounded`] for the bounded pass).
    pub fn display(&self) -> Result<DisplayTree, DisplayError> {
        if self.basis != 0 {
            return self.rebase(0).display();
        }
        display_with(self, &TRUE_RULES)
    }

    /// Test hook: the display pass with a deliberately wrong angle-sum rule
    /// (`cos(a + b)` expanded with `+ sin a sin b`), so that suites can show that
    /// the check catches a wrong rewrite. Not for use outside tests.
    #[doc(hidden)]
    pub fn display_with_wrong_rule(&self) -> Result<DisplayTree, DisplayError> {
        if self.basis != 0 {
            return self.rebase(0).display_with_wrong_rule();
        }
        display_with(
            self,
            &Rules {
                cos_sin_of_sum: wrong_sum,
                negate_sum: true_negate,
            },
        )
    }

    /// Test hook: the display pass with a deliberately wrong negation in the `−(a − d)`
    /// form (the last term of the sum keeps its sign), so that suites can show that the
    /// check catches it. Not for use outside tests.
    #[doc(hidden)]
    pub fn display_with_wrong_negation(&self) -> Result<DisplayTree, DisplayError> {
        display_with(
            self,
            &Rules {
                cos_sin_of_sum: true_sum,
                negate_sum: wrong_negate,
            },
        )
    }
}

// ---------------------------------------------------------------------------
// Values in a basis of absolute angles

/// Integer weights `(re, im)` of exponentials keyed by their harmonic.
type Exponentials = BTreeMap<Vec<(u32, i64)>, (i64, i64)>;

/// The trigonometric factors of one block, `Π cos^a φ_j sin^b φ_j` of total degree
/// `d`, as a sum of exponentials `2^(−d) Σ (re_k + i im_k) e^{i k·φ}` with integer
/// weights (`cos x = (e^{ix} + e^{−ix})/2`, `sin x = (−i e^{ix} + i e^{−ix})/2`), keyed
/// by the harmonic `k` over the block's joints. `None` past degree 60, where the
/// weights (binomial coefficients) could leave `i64`.
fn exponentials(factors: &[(u32, bool, u32)]) -> Option<(u32, Exponentials)> {
    let degree: u32 = factors.iter().map(|&(_, _, e)| e).sum();
    if degree > 60 {
        return None;
    }
    let mut acc: Exponentials = BTreeMap::new();
    acc.insert(Vec::new(), (1, 0));
    for &(j, is_sin, e) in factors {
        for _ in 0..e {
            let mut next: Exponentials = BTreeMap::new();
            for (k, &(re, im)) in &acc {
                for step in [1i64, -1] {
                    // Times 1 (cos, both exponentials) or −i·step (sin: −i for e^{+ix},
                    // +i for e^{−ix}); (re + i im)(−i s) = s·im − i s·re.
                    let w = if is_sin {
                        (step * im, -step * re)
                    } else {
                        (re, im)
                    };
                    let mut k2 = k.clone();
                    match k2.iter_mut().find(|(jj, _)| *jj == j) {
                        Some(x) => x.1 += step,
                        None => k2.push((j, step)),
                    }
                    k2.retain(|&(_, v)| v != 0);
                    k2.sort_unstable();
                    let slot = next.entry(k2).or_insert((0, 0));
                    slot.0 += w.0;
                    slot.1 += w.1;
                }
            }
            next.retain(|_, c| *c != (0, 0));
            acc = next;
        }
    }
    Some((degree, acc))
}

/// A real harmonic of a block: `cos` (false) or `sin` (true) of `k·φ`, with `k` over
/// the block's joints and its first entry positive.
type BlockHarmonic = (u32, Vec<(u32, i64)>, bool);

/// The real harmonics of one block's factors: `(coefficient, harmonic)`, `None` for
/// the constant; `None` overall past the degree [`exponentials`] handles.
fn block_harmonics(
    factors: &[(u32, bool, u32)],
    first: u32,
) -> Option<Vec<(Coeff, Option<BlockHarmonic>)>> {
    let (degree, exps) = exponentials(factors)?;
    let den = 1i128 << degree;
    let mut out = Vec::new();
    for (k, &(re, im)) in &exps {
        if k.is_empty() {
            // The constant: a real function's constant exponential is real.
            if re != 0 {
                out.push((Coeff::from_i128(re as i128, den), None));
            }
            continue;
        }
        // Pair k with −k (a real value has both, with conjugate weights): keep the one
        // whose first entry is positive; c e^{ikφ} + c̄ e^{−ikφ} = 2 Re c cos kφ − 2 Im c sin kφ.
        if k[0].1 < 0 {
            continue;
        }
        if re != 0 {
            out.push((
                Coeff::from_i128(2 * re as i128, den),
                Some((first, k.clone(), false)),
            ));
        }
        if im != 0 {
            out.push((
                Coeff::from_i128(-2 * im as i128, den),
                Some((first, k.clone(), true)),
            ));
        }
    }
    Some(out)
}

/// The display factor of a block harmonic: `cos`/`sin` of a sum of distinct joint
/// angles with its sign (`sin(−x) = −sin x`), or `None` when `k·φ` written in the
/// joint angles (`q_m` enters every `φ_j` with `j ≥ m`) has a coefficient other than ±1
/// or mixed signs (`cos 2φ_j`).
fn harmonic_factor(h: &BlockHarmonic) -> Option<(i64, DFactor)> {
    let (first, k, is_sin) = h;
    let last = k.iter().map(|&(j, _)| j).max()?;
    let coefs: Vec<(u32, i64)> = (*first..=last)
        .map(|m| (m, k.iter().filter(|&&(j, _)| j >= m).map(|&(_, v)| v).sum()))
        .filter(|&(_, v)| v != 0)
        .collect();
    let sign = match coefs.first() {
        Some(&(_, v)) if v < 0 => -1,
        Some(_) => 1,
        None => return None,
    };
    if coefs.iter().any(|&(_, v)| v * sign != 1) {
        return None;
    }
    let joints: Vec<u32> = coefs.iter().map(|&(m, _)| m).collect();
    Some(if *is_sin {
        (sign, f1(DAtom::Sin(joints), 1))
    } else {
        (1, f1(DAtom::Cos(joints), 1))
    })
}

/// The display terms of a value in a basis of absolute angles, written through the
/// harmonics of each block: `c_φi c_φj + s_φi s_φj = cos(φ_j − φ_i) = c_{i+1..j}`, the
/// angle sums of the textbook. The harmonics of all terms are added first (most of
/// them cancel); `None` when a surviving one is not a sum of distinct joint angles.
fn harmonic_terms(e: &Expr) -> Option<Vec<DT>> {
    let bl = super::basis::blocks(e.basis);
    type Key = (Vec<Factor>, Vec<BlockHarmonic>);
    let mut acc: BTreeMap<Key, Coeff> = BTreeMap::new();
    for (m, c) in e.iter() {
        let mut rest = Vec::new();
        let mut per_block: BTreeMap<u32, Vec<(u32, bool, u32)>> = BTreeMap::new();
        for &f in m.factors() {
            let a = f_atom(f);
            let j = atom::index(a);
            match super::basis::block_of(&bl, j) {
                Some((first, _)) if is_trig(a) => {
                    per_block
                        .entry(first)
                        .or_default()
                        .push((j, kind(a) == Kind::Sin, f_exp(f)))
                }
                _ => rest.push(f),
            }
        }
        let mut partial: Vec<(Coeff, Vec<BlockHarmonic>)> = vec![(c.clone(), Vec::new())];
        for (first, fs) in &per_block {
            let hs = block_harmonics(fs, *first)?;
            let mut next = Vec::with_capacity(partial.len() * hs.len());
            for (pc, ph) in &partial {
                for (hc, h) in &hs {
                    let mut ph = ph.clone();
                    ph.extend(h.clone());
                    next.push((pc.mul(hc), ph));
                }
            }
            partial = next;
            if partial.len() > 4 * MAX_HARMONIC_TERMS {
                return None;
            }
        }
        for (pc, ph) in partial {
            acc.entry((rest.clone(), ph))
                .or_insert_with(|| Coeff::int(0))
                .add_assign(&pc);
        }
        if acc.len() > 8 * MAX_HARMONIC_TERMS {
            return None;
        }
    }
    let mut out = Vec::new();
    for ((rest, hs), c) in acc {
        if c.is_zero() {
            continue;
        }
        let mut f = dfactors_of(&rest);
        let mut coeff = c.to_big();
        for h in &hs {
            let (sign, x) = harmonic_factor(h)?;
            if sign < 0 {
                coeff = -coeff;
            }
            f = mul_factors(&f, std::slice::from_ref(&x));
        }
        out.push(DT { coeff, f });
    }
    Some(merge(out))
}

/// The display of a value in a basis of absolute angles ([`harmonic_terms`]), checked
/// by parsing the printed text back in the same basis.
fn display_in_blocks(e: &Expr) -> Result<Option<DisplayTree>, DisplayError> {
    match unchecked_in_blocks(e) {
        Some(node) => checked_in_blocks(node, e).map(Some),
        None => Ok(None),
    }
}

/// The display tree of [`display_in_blocks`] before its check; `None` when the value
/// has too many display terms (it prints in the plain form).
fn unchecked_in_blocks(e: &Expr) -> Option<DisplayTree> {
    let terms = harmonic_terms(e)?;
    if terms.len() > MAX_HARMONIC_TERMS {
        return None;
    }
    Some(DisplayTree(build_top(terms)))
}

/// `node` if its printed text parses back to `e` in `e`'s basis, else the mismatch.
fn checked_in_blocks(node: DisplayTree, e: &Expr) -> Result<DisplayTree, DisplayError> {
    let text = node.to_text();
    let unbounded = super::Budget::unbounded();
    match super::parse::parse_in_basis(&text, unbounded, e.basis) {
        Ok(back) if back == *e => Ok(node),
        _ => Err(DisplayError {
            display: text,
            value: e.to_text(),
        }),
    }
}

/// Values in a basis of absolute angles with more display terms than this print in
/// the plain form.
const MAX_HARMONIC_TERMS: usize = 400;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::AngleBasis;

    /// The fit counts every divisor it tries against its work limit, whether or not a
    /// candidate is anchored there: in s1 + 1 the monomial s1 has the divisors 1 and s1,
    /// the constant has one, and no candidate of joint 1 (only s1² = 1 − c1², anchored
    /// at c1²) matches any of them, so one round costs exactly 3.
    #[test]
    fn fit_counts_every_divisor_it_tries() {
        let t = &Expr::sin_q(1) + &Expr::one();
        let mut work = 0;
        let out = fit(&t, &TRUE_RULES, &mut CandCache::new(), &mut work, u64::MAX);
        assert_eq!(work, 3);
        assert_eq!(out.len(), 2, "nothing fitted");
    }

    /// The check of a display in a basis of absolute angles refuses a tree of another
    /// value, and passes the tree of the value itself.
    #[test]
    fn block_display_check_refuses_another_value() {
        let b = AngleBasis::with_blocks(&[(1, 3)]).unwrap();
        let sum = |s: &str| crate::symbolic::parse(s).unwrap().to_basis(&b);
        let (e, other) = (sum("m1*cos(q2+q3)"), sum("m1*sin(q2+q3)"));
        let node = unchecked_in_blocks(&e).expect("a display in blocks");
        let wrong = unchecked_in_blocks(&other).expect("a display in blocks");
        assert!(checked_in_blocks(node, &e).is_ok());
        let err = checked_in_blocks(wrong, &e).unwrap_err();
        assert!(err.display.contains("sin"), "{}", err.display);
    }
}
