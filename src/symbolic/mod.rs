//! Exact symbolic algebra for robot dynamics: canonical trigonometric polynomials.
//!
//! An [`Expr`] is a polynomial with exact rational coefficients (arbitrary size,
//! no overflow) in the *atoms*
//!
//! * named parameters: `m1`, `l1`, `d_c2`, `I_c2zz`, `g0`, `n_r`, ...;
//! * joint coordinates `q_i` (used as such by prismatic joints);
//! * `cos q_i` and `sin q_i` of the joint coordinates;
//! * joint velocities `q̇_i` and accelerations `q̈_i`.
//!
//! Joint indices are 1-based, as in the course notes.
//!
//! # Normal form
//!
//! Every value is kept in a unique normal form, so the derived `==` and `Hash`
//! are mathematical equality (as functions of independent `q_i, q̇_i, q̈_i` and
//! parameters):
//!
//! 1. a value is a list of terms `c · Π a^e`, sorted by monomial, with each
//!    monomial occurring once;
//! 2. a monomial lists its atoms sorted, each once, with exponent `e ≥ 1`;
//! 3. a zero coefficient is never stored (zero is the empty list);
//! 4. `sin q_i` occurs with exponent at most 1: `sin² q_i` is rewritten as
//!    `1 − cos² q_i` whenever it appears;
//! 5. coefficients are reduced fractions with positive denominator, stored inline
//!    when they fit in `i64` and as big rationals otherwise.
//!
//! Rule 4 is the only relation between the atoms (`q_i`, `cos q_i` and `sin q_i`
//! are otherwise algebraically independent), so the monomials of the normal form
//! are linearly independent functions and two values are equal exactly when their
//! normal forms are. Angle sums such as `cos(q1+q2)` and constant offsets that are
//! multiples of π/2 are expanded on construction; they reappear only in printing
//! ([`Expr::to_latex`], [`Expr::to_display_text`]), which never changes the value.
//!
//! Monomials are ordered by an additive hash (`Σ e · w(atom)` with a fixed
//! pseudo-random weight per atom id, so the hash of a product is the sum of the
//! hashes), then lexicographically by factors. The storage order of terms thus
//! depends on process-local parameter ids and is not observable: printed output
//! is sorted by names.

mod accum;
mod atom;
mod basis;
mod budget;
mod calculus;
mod coeff;
mod display;
mod matrix;
mod memo;
mod notation;
mod parse;
mod print;
mod round;
mod split;
mod trig;

use std::fmt;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use num_rational::BigRational;
use num_traits::{One, Zero};

use accum::Acc;
use atom::{Factor, Kind, MonoRef, atom, f_atom, f_exp, kind};
use coeff::Coeff;

pub use basis::AngleBasis;
pub use budget::Budget;
pub use calculus::{Point, Symbol};
pub use display::{DisplayError, DisplayTree};
pub use matrix::{ExprMatrix, eval_matrix, is_skew_symmetric, is_symmetric};
pub use memo::ExprMap;
pub use notation::{GREEK, Notation, Printed, Syntax};
pub use parse::{ParseError, parse, parse_within};
pub use round::round_significant;
pub use split::{AtomName, Monomial};
pub use trig::PiMultiple;

/// How a parameter name prints in LaTeX: `I_c2zz` → `I_{c2,zz}`, `m2` → `m_2`,
/// `theta` → `\theta` (the notation of the course notes).
pub fn param_latex(name: &str) -> String {
    print::latex_param(name)
}

/// Errors of the symbolic algebra (other than parsing, see [`ParseError`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SymbolicError {
    /// Evaluation needs a value the point does not provide.
    #[error("no value for {symbol} in the evaluation point")]
    MissingValue { symbol: String },
    /// A value at the evaluation point is NaN or infinite.
    #[error("the value of {symbol} is not finite")]
    NonFinite { symbol: String },
    /// A trigonometric function of a constant angle that is not rational.
    #[error("{function}({angle}) is not a rational number; offsets must be multiples of pi/2")]
    IrrationalTrig {
        function: &'static str,
        angle: String,
    },
    /// The time derivative of an acceleration (jerk) is not representable.
    #[error("time derivative of an expression containing the acceleration qdd{joint}")]
    AccelerationInTimeDerivative { joint: u32 },
    /// A parameter name that is not an identifier or is reserved.
    #[error("invalid parameter name {name:?}: {rule}")]
    InvalidName { name: String, rule: &'static str },
    /// A joint index outside `1..=2^20`.
    #[error("joint index {index} out of range (joints are numbered from 1)")]
    JointIndex { index: u64 },
    /// A malformed decimal literal.
    #[error("invalid decimal number {literal:?}")]
    InvalidDecimal { literal: String },
    /// Blocks of an angle basis that share a joint.
    #[error(
        "angle blocks {first}..={last} and one before it share a joint (blocks must be disjoint)"
    )]
    OverlappingBlocks { first: u32, last: u32 },
    /// A product whose exponent does not fit the representation.
    #[error("exponent overflow: a power above {limit} is not representable")]
    ExponentOverflow { limit: u32 },
    /// A value larger than the [`Budget`] allows.
    #[error(
        "{what} of {size}, above the limit of {limit} (raise it with --{flag} or {})",
        budget::env_name(flag)
    )]
    Budget {
        what: &'static str,
        size: String,
        limit: u64,
        flag: &'static str,
    },
}

/// A polynomial in parameters, `q_i`, `cos q_i`, `sin q_i`, `q̇_i`, `q̈_i` with
/// exact rational coefficients, in the normal form described in the module doc.
///
/// Storage: the sorted terms refer to their factor lists in one arena per value,
/// so a value costs two allocations however many terms it has. The arena may
/// hold unreferenced factors (left by cancellations); equality and hashing look
/// only at the terms.
#[derive(Clone, Default)]
pub struct Expr {
    terms: Vec<Term>,
    arena: Vec<Factor>,
    /// The angle basis of the trigonometric atoms ([`AngleBasis`]; 0 is the default).
    basis: basis::BasisId,
}

/// A term `coeff · Π factors`, its factors at `arena[start..start + len]`.
#[derive(Clone, Debug)]
struct Term {
    /// The additive hash of the monomial ([`atom::hash_of`]).
    hash: u64,
    start: u32,
    len: u32,
    coeff: Coeff,
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        if self.basis != other.basis {
            let (a, b) = basis::harmonize(self, other);
            return a.same_terms(&b);
        }
        self.same_terms(other)
    }
}

impl Expr {
    /// Term-by-term equality of two values in the same basis.
    fn same_terms(&self, other: &Expr) -> bool {
        self.terms.len() == other.terms.len()
            && self.terms.iter().zip(&other.terms).all(|(a, b)| {
                a.hash == b.hash && a.coeff == b.coeff && self.factors(a) == other.factors(b)
            })
    }
}

impl Eq for Expr {}

impl std::hash::Hash for Expr {
    /// Hashes invariants of the value that do not depend on its angle basis, so that
    /// equal values in different bases hash alike without converting them: for each
    /// monomial in the parameters and joint variables other than the trigonometric
    /// atoms (the same in every basis), its trigonometric coefficient evaluated exactly
    /// at two points (all joint angles 0, and all π/2, where every cosine and sine of a
    /// sum of joint angles is 0 or ±1).
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        let bl = basis::blocks(self.basis);
        let mut rows: Vec<(u64, Coeff, Coeff)> = Vec::with_capacity(self.terms.len());
        for t in &self.terms {
            let (mut rest, mut at0, mut at90) = (t.hash, true, Coeff::ONE);
            for &f in self.factors(t) {
                let a = f_atom(f);
                let k = kind(a);
                if !matches!(k, Kind::Cos | Kind::Sin) {
                    continue;
                }
                let e = f_exp(f);
                rest = rest.wrapping_sub((e as u64).wrapping_mul(atom::weight(a)));
                let j = atom::index(a);
                // The angle at the second point: (number of joints in it) · π/2.
                let quarter = (j - basis::start_in(&bl, j) + 1) % 4;
                let (c, s) = [(1, 0), (0, 1), (-1, 0), (0, -1)][quarter as usize];
                let v = if k == Kind::Cos { c } else { s };
                if k == Kind::Sin {
                    at0 = false;
                }
                // v^e for v ∈ {−1, 0, 1} and e ≥ 1.
                let ve = if v == 0 {
                    0
                } else if e % 2 == 1 {
                    v
                } else {
                    1
                };
                at90 = at90.mul(&Coeff::int(ve));
            }
            let v0 = if at0 { t.coeff.clone() } else { Coeff::int(0) };
            rows.push((rest, v0, at90.mul(&t.coeff)));
        }
        rows.sort_unstable_by_key(|r| r.0);
        let mut merged: Vec<(u64, Coeff, Coeff)> = Vec::with_capacity(rows.len());
        for (h, a, b) in rows {
            match merged.last_mut() {
                Some(last) if last.0 == h => {
                    last.1.add_assign(&a);
                    last.2.add_assign(&b);
                }
                _ => merged.push((h, a, b)),
            }
        }
        state.write_usize(merged.len());
        for (h, a, b) in &merged {
            state.write_u64(*h);
            a.hash(state);
            b.hash(state);
        }
    }
}

fn joint(i: u32) -> u32 {
    assert!(
        (1..=atom::MAX_JOINT).contains(&i),
        "joint index {i} out of range (joints are numbered from 1)"
    );
    i
}

impl Expr {
    /// The value 0.
    pub fn zero() -> Expr {
        Expr::default()
    }

    /// The value 1.
    pub fn one() -> Expr {
        Expr::constant(Coeff::ONE)
    }

    fn constant(c: Coeff) -> Expr {
        if c.is_zero() {
            Expr::zero()
        } else {
            Expr {
                terms: vec![Term {
                    hash: 0,
                    start: 0,
                    len: 0,
                    coeff: c,
                }],
                arena: Vec::new(),
                basis: 0,
            }
        }
    }

    fn atom_expr(a: atom::Atom) -> Expr {
        let f = [atom::factor(a, 1)];
        Expr {
            terms: vec![Term {
                hash: atom::hash_of(&f),
                start: 0,
                len: 1,
                coeff: Coeff::ONE,
            }],
            arena: f.to_vec(),
            basis: 0,
        }
    }

    /// The integer `n`.
    pub fn int(n: i64) -> Expr {
        Expr::constant(Coeff::int(n))
    }

    /// The exact rational `r`.
    pub fn rational(r: BigRational) -> Expr {
        Expr::constant(Coeff::from_big(r))
    }

    /// The rational `p / q`. Panics if `q == 0`.
    pub fn ratio(p: i64, q: i64) -> Expr {
        assert!(q != 0, "Expr::ratio: zero denominator");
        Expr::constant(Coeff::from_i128(p as i128, q as i128))
    }

    /// The exact value of a decimal literal such as `0.375`, `-12`, `1.5e-3`.
    pub fn from_decimal_str(s: &str) -> Result<Expr, SymbolicError> {
        parse::decimal(s.trim())
            .map(Expr::rational)
            .ok_or_else(|| SymbolicError::InvalidDecimal {
                literal: s.to_string(),
            })
    }

    /// The parameter `name`. Panics if the name is invalid (see [`Expr::try_param`]).
    pub fn param(name: &str) -> Expr {
        match Expr::try_param(name) {
            Ok(e) => e,
            Err(e) => panic!("{e}"),
        }
    }

    /// The parameter `name`: an ASCII identifier (`[A-Za-z_][A-Za-z0-9_]*`) that
    /// is not `sin`, `cos`, `pi` or a joint variable `q<i>`, `qd<i>`, `qdd<i>`.
    pub fn try_param(name: &str) -> Result<Expr, SymbolicError> {
        parse::check_param_name(name)?;
        Ok(Expr::atom_expr(atom::param_atom(name)))
    }

    /// The joint coordinate `q_i` (1-based). Panics for `i == 0` or `i > 2^20`.
    pub fn q(i: u32) -> Expr {
        Expr::atom_expr(atom(Kind::Q, joint(i)))
    }

    /// `cos q_i`.
    pub fn cos_q(i: u32) -> Expr {
        Expr::atom_expr(atom(Kind::Cos, joint(i)))
    }

    /// `sin q_i`.
    pub fn sin_q(i: u32) -> Expr {
        Expr::atom_expr(atom(Kind::Sin, joint(i)))
    }

    /// The joint velocity `q̇_i`.
    pub fn qd(i: u32) -> Expr {
        Expr::atom_expr(atom(Kind::Qd, joint(i)))
    }

    /// The joint acceleration `q̈_i`.
    pub fn qdd(i: u32) -> Expr {
        Expr::atom_expr(atom(Kind::Qdd, joint(i)))
    }

    /// Number of terms of the normal form.
    pub fn n_terms(&self) -> usize {
        self.terms.len()
    }

    /// True for the value 0.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// True when the value is a rational constant (including 0).
    pub fn is_constant(&self) -> bool {
        self.terms.is_empty() || (self.terms.len() == 1 && self.terms[0].len == 0)
    }

    /// The value as a rational number, if constant.
    pub fn as_rational(&self) -> Option<BigRational> {
        match self.terms.as_slice() {
            [] => Some(BigRational::zero()),
            [t] if t.len == 0 => Some(t.coeff.to_big()),
            _ => None,
        }
    }

    /// `self^n` (with `x^0 = 1`); an error instead of an exponent overflow.
    pub fn checked_pow(&self, mut n: u32) -> Result<Expr, SymbolicError> {
        let mut base = self.clone();
        let mut acc = Expr::one();
        while n > 0 {
            if n & 1 == 1 {
                acc = acc.checked_mul(&base)?;
            }
            n >>= 1;
            if n > 0 {
                base = base.checked_mul(&base)?;
            }
        }
        Ok(acc)
    }

    /// `self · other`; an error instead of an exponent overflow (the `*`
    /// operator panics on overflow, it never wraps).
    pub fn checked_mul(&self, other: &Expr) -> Result<Expr, SymbolicError> {
        self.mul_checked(other)
    }

    /// `self^n` (with `x^0 = 1`). Panics on exponent overflow (see [`Expr::checked_pow`]).
    pub fn pow(&self, mut n: u32) -> Expr {
        let mut base = self.clone();
        let mut acc = Expr::one();
        while n > 0 {
            if n & 1 == 1 {
                acc = &acc * &base;
            }
            n >>= 1;
            if n > 0 {
                base = &base * &base;
            }
        }
        acc
    }

    /// The factors of the term `t` of `self`.
    fn factors(&self, t: &Term) -> &[Factor] {
        &self.arena[t.start as usize..(t.start + t.len) as usize]
    }

    /// The terms as (monomial, coefficient), in storage order.
    fn iter(&self) -> impl Iterator<Item = (MonoRef<'_>, &Coeff)> {
        self.terms.iter().map(move |t| {
            (
                MonoRef {
                    hash: t.hash,
                    f: self.factors(t),
                },
                &t.coeff,
            )
        })
    }

    /// The terms in the order of their factors in the arena, for passes that do
    /// not care about term order (they feed an [`Acc`]): large values produced
    /// by an `Acc` keep factors in insertion order, and reading them in term
    /// order would be a cache miss per term.
    fn arena_order(&self) -> Vec<&Term> {
        let mut v: Vec<&Term> = self.terms.iter().collect();
        if v.len() > 2048 && !v.is_sorted_by_key(|t| t.start) {
            v.sort_unstable_by_key(|t| t.start);
        }
        v
    }

    /// Multiplies every coefficient by `c`.
    fn scale(&self, c: &Coeff) -> Expr {
        if c.is_zero() {
            return Expr::zero();
        }
        let mut e = self.clone();
        for t in &mut e.terms {
            t.coeff = t.coeff.mul(c);
        }
        e
    }

    /// `self ± other` by merging the sorted term lists; `self` is consumed and
    /// its arena reused.
    fn add_owned(mut self, other: &Expr, negate: bool) -> Expr {
        if other.is_zero() {
            return self;
        }
        if self.basis != other.basis {
            if self.is_zero() {
                return if negate {
                    -other.clone()
                } else {
                    other.clone()
                };
            }
            let b = std::mem::take(&mut self);
            let (a, b2) = basis::harmonize(&b, other);
            return a.into_owned().add_owned(&b2, negate);
        }
        let nb = |c: &Coeff| if negate { c.neg() } else { c.clone() };
        let a = std::mem::take(&mut self.terms);
        let mut arena = std::mem::take(&mut self.arena);
        let b = &other.terms;
        let mut terms = Vec::with_capacity(a.len() + b.len());
        let mut live = 0usize;
        let mut j = 0;
        let push_b = |terms: &mut Vec<Term>, arena: &mut Vec<Factor>, t: &Term, coeff: Coeff| {
            let start = arena.len();
            arena.extend_from_slice(other.factors(t));
            terms.push(Term {
                hash: t.hash,
                start: arena_index(start),
                len: t.len,
                coeff,
            });
        };
        for mut ta in a {
            while j < b.len() {
                let tb = &b[j];
                let ord = atom::cmp_mono(
                    ta.hash,
                    &arena[ta.start as usize..(ta.start + ta.len) as usize],
                    tb.hash,
                    other.factors(tb),
                );
                match ord {
                    std::cmp::Ordering::Less => break,
                    std::cmp::Ordering::Greater => {
                        live += tb.len as usize;
                        push_b(&mut terms, &mut arena, tb, nb(&tb.coeff));
                        j += 1;
                    }
                    std::cmp::Ordering::Equal => {
                        ta.coeff.add_assign(&nb(&tb.coeff));
                        j += 1;
                        break;
                    }
                }
            }
            if !ta.coeff.is_zero() {
                live += ta.len as usize;
                terms.push(ta);
            }
        }
        for tb in &b[j..] {
            live += tb.len as usize;
            push_b(&mut terms, &mut arena, tb, nb(&tb.coeff));
        }
        let mut e = Expr {
            terms,
            arena,
            basis: self.basis,
        };
        if e.arena.len() > 2 * live + 64 {
            e.compact();
        }
        e
    }

    /// Drops unreferenced factors from the arena.
    fn compact(&mut self) {
        let mut arena = Vec::with_capacity(self.terms.iter().map(|t| t.len as usize).sum());
        for t in &mut self.terms {
            let start = arena.len();
            arena.extend_from_slice(&self.arena[t.start as usize..(t.start + t.len) as usize]);
            t.start = arena_index(start);
        }
        self.arena = arena;
    }

    fn add_ref(&self, other: &Expr, negate: bool) -> Expr {
        if self.terms.len() < other.terms.len() && !negate {
            return other.clone().add_owned(self, false);
        }
        self.clone().add_owned(other, negate)
    }

    fn mul_ref(&self, other: &Expr) -> Expr {
        match self.mul_checked(other) {
            Ok(e) => e,
            Err(e) => panic!("{e}"),
        }
    }

    fn mul_checked(&self, other: &Expr) -> Result<Expr, SymbolicError> {
        if self.is_zero() || other.is_zero() {
            return Ok(Expr::zero());
        }
        if self.is_constant() {
            return Ok(other.scale(&self.terms[0].coeff));
        }
        if other.is_constant() {
            return Ok(self.scale(&other.terms[0].coeff));
        }
        if self.basis != other.basis {
            let (a, b) = basis::harmonize(self, other);
            return a.mul_checked(&b);
        }
        let len = |e: &Expr| e.arena.len() / e.terms.len();
        let (na, nb) = (self.terms.len(), other.terms.len());
        // Products often collapse: start from a modest table and let it grow.
        let mut acc = Acc::with_capacity_factors(
            na.saturating_mul(nb).min(16 * (na + nb)),
            na.saturating_mul(nb),
            len(self) + len(other),
        );
        let bt = other.arena_order();
        for ta in self.arena_order() {
            let fa = self.factors(ta);
            for &tb in &bt {
                let h = ta.hash.wrapping_add(tb.hash);
                acc.add_product(h, fa, other.factors(tb), ta.coeff.mul(&tb.coeff));
            }
        }
        Ok(acc.finish_checked()?.relabel(self.basis))
    }

    /// Test hook: the product computed *without* the `sin² → 1 − cos²` rule,
    /// i.e. a deliberately wrong normal form, so that suites can show that they
    /// catch it. Not for use outside tests.
    #[doc(hidden)]
    pub fn mul_without_sine_reduction(&self, other: &Expr) -> Expr {
        let mut acc = Acc::with_capacity(self.terms.len() * other.terms.len());
        let mut buf = Vec::new();
        for ta in &self.terms {
            for tb in &other.terms {
                let m = atom::merge_into(self.factors(ta), other.factors(tb), &mut buf);
                assert!(!m.overflow, "exponent overflow");
                let h = ta.hash.wrapping_add(tb.hash);
                acc.add_raw(h, &buf, ta.coeff.mul(&tb.coeff));
            }
        }
        acc.finish().relabel(self.basis)
    }

    /// Test hook: the terms as `(factors, coefficient)` in storage order, each
    /// factor as (atom, exponent) with the atom spelled `p:<name>`, `q:<i>`,
    /// `c:<i>`, `s:<i>`, `qd:<i>` or `qdd:<i>`, so that suites can compare
    /// against an independent implementation. Not for use outside tests.
    #[doc(hidden)]
    pub fn terms_for_test(&self) -> Vec<(Vec<(String, u32)>, BigRational)> {
        self.iter()
            .map(|(m, c)| {
                let f = m
                    .factors()
                    .iter()
                    .map(|&f| {
                        let a = f_atom(f);
                        let i = atom::index(a);
                        let name = match kind(a) {
                            Kind::Param => format!("p:{}", atom::param_name(a)),
                            Kind::Q => format!("q:{i}"),
                            Kind::Cos => format!("c:{i}"),
                            Kind::Sin => format!("s:{i}"),
                            Kind::Qd => format!("qd:{i}"),
                            Kind::Qdd => format!("qdd:{i}"),
                        };
                        (name, f_exp(f))
                    })
                    .collect();
                (f, c.to_big())
            })
            .collect()
    }

    /// Checks every rule of the normal form; `Err` names the first violation.
    /// Used by the test suites on every computed value.
    #[doc(hidden)]
    pub fn check_normal_form(&self) -> Result<(), String> {
        for t in &self.terms {
            if (t.start + t.len) as usize > self.arena.len() {
                return Err("factors out of the arena".into());
            }
        }
        for w in self.terms.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if atom::cmp_mono(a.hash, self.factors(a), b.hash, self.factors(b)).is_ge() {
                return Err("terms not strictly sorted".into());
            }
        }
        for (m, c) in self.iter() {
            if c.is_zero() {
                return Err("zero coefficient stored".into());
            }
            if !c.is_canonical() {
                return Err("coefficient not canonical".into());
            }
            if m.hash != atom::hash_of(m.factors()) {
                return Err("stale monomial hash".into());
            }
            for w in m.factors().windows(2) {
                if f_atom(w[0]) >= f_atom(w[1]) {
                    return Err("monomial atoms not strictly sorted".into());
                }
            }
            for &f in m.factors() {
                if f_exp(f) == 0 {
                    return Err("zero exponent stored".into());
                }
                if kind(f_atom(f)) == Kind::Sin && f_exp(f) >= 2 {
                    return Err("sin^2 not reduced".into());
                }
            }
        }
        Ok(())
    }
}

/// An arena position as stored in a [`Term`].
fn arena_index(i: usize) -> u32 {
    u32::try_from(i).expect("symbolic expression too large (more than 2^32 factors)")
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Expr({})", self.to_text())
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_text())
    }
}

macro_rules! binop {
    ($tr:ident, $m:ident, $body:expr) => {
        impl $tr<&Expr> for &Expr {
            type Output = Expr;
            fn $m(self, rhs: &Expr) -> Expr {
                let f: fn(&Expr, &Expr) -> Expr = $body;
                f(self, rhs)
            }
        }
        impl $tr<Expr> for Expr {
            type Output = Expr;
            fn $m(self, rhs: Expr) -> Expr {
                (&self).$m(&rhs)
            }
        }
        impl $tr<&Expr> for Expr {
            type Output = Expr;
            fn $m(self, rhs: &Expr) -> Expr {
                (&self).$m(rhs)
            }
        }
        impl $tr<Expr> for &Expr {
            type Output = Expr;
            fn $m(self, rhs: Expr) -> Expr {
                self.$m(&rhs)
            }
        }
    };
}

macro_rules! addop {
    ($tr:ident, $m:ident, $neg:expr) => {
        impl $tr<&Expr> for &Expr {
            type Output = Expr;
            fn $m(self, rhs: &Expr) -> Expr {
                self.add_ref(rhs, $neg)
            }
        }
        impl $tr<Expr> for Expr {
            type Output = Expr;
            fn $m(self, rhs: Expr) -> Expr {
                if !$neg && self.terms.len() < rhs.terms.len() {
                    rhs.add_owned(&self, false)
                } else {
                    self.add_owned(&rhs, $neg)
                }
            }
        }
        impl $tr<&Expr> for Expr {
            type Output = Expr;
            fn $m(self, rhs: &Expr) -> Expr {
                self.add_owned(rhs, $neg)
            }
        }
        impl $tr<Expr> for &Expr {
            type Output = Expr;
            fn $m(self, rhs: Expr) -> Expr {
                if $neg {
                    self.add_ref(&rhs, true)
                } else {
                    rhs.add_owned(self, false)
                }
            }
        }
    };
}

addop!(Add, add, false);
addop!(Sub, sub, true);
binop!(Mul, mul, |a, b| a.mul_ref(b));

macro_rules! assignop {
    ($tr:ident, $m:ident, $op:tt) => {
        impl $tr<Expr> for Expr {
            fn $m(&mut self, rhs: Expr) {
                *self = &*self $op &rhs;
            }
        }
        impl $tr<&Expr> for Expr {
            fn $m(&mut self, rhs: &Expr) {
                *self = &*self $op rhs;
            }
        }
    };
}

macro_rules! add_assignop {
    ($tr:ident, $m:ident, $neg:expr) => {
        impl $tr<Expr> for Expr {
            fn $m(&mut self, rhs: Expr) {
                *self = std::mem::take(self).add_owned(&rhs, $neg);
            }
        }
        impl $tr<&Expr> for Expr {
            fn $m(&mut self, rhs: &Expr) {
                *self = std::mem::take(self).add_owned(rhs, $neg);
            }
        }
    };
}

add_assignop!(AddAssign, add_assign, false);
add_assignop!(SubAssign, sub_assign, true);
assignop!(MulAssign, mul_assign, *);

impl Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        -self.clone()
    }
}

impl Neg for Expr {
    type Output = Expr;
    fn neg(mut self) -> Expr {
        for t in &mut self.terms {
            t.coeff = t.coeff.neg();
        }
        self
    }
}

impl Zero for Expr {
    fn zero() -> Expr {
        Expr::zero()
    }
    fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
}

impl One for Expr {
    fn one() -> Expr {
        Expr::one()
    }
}

impl std::iter::Sum for Expr {
    /// Adds pairwise (a balanced tree): a sum is a merge of sorted term lists, so a
    /// left fold would copy the growing partial sum once per summand, the tree copies
    /// every term about log₂ k times for k summands.
    fn sum<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        let mut level: Vec<Expr> = iter.collect();
        while level.len() > 1 {
            let mut next = Vec::with_capacity(level.len().div_ceil(2));
            let mut it = level.into_iter();
            while let Some(a) = it.next() {
                next.push(match it.next() {
                    Some(b) => a + b,
                    None => a,
                });
            }
            level = next;
        }
        level.pop().unwrap_or_else(Expr::zero)
    }
}

impl std::iter::Product for Expr {
    fn product<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        iter.fold(Expr::one(), |a, b| a * b)
    }
}

impl From<i64> for Expr {
    fn from(n: i64) -> Expr {
        Expr::int(n)
    }
}

impl crate::scalar::Scalar for Expr {
    fn from_ratio(p: i64, q: i64) -> Self {
        Expr::ratio(p, q)
    }
}
