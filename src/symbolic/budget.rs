//! Size budgets for values built from user input (the parser, and through it
//! `expr`, `grade` and every other command that reads an expression).
//!
//! The algebra itself is exact and unbounded in principle; these limits make a
//! hostile or mistyped input fail fast with a one-line error instead of taking
//! minutes or gigabytes. Each operation the parser performs is checked *before*
//! it runs (from the sizes of its operands) and its result is checked after.
//!
//! | limit | default | raise with |
//! |---|---|---|
//! | terms of a value | 20 000 | `--max-terms`, `DYNBOOK_MAX_TERMS` |
//! | exponent of one atom | 1 000 | `--max-exponent`, `DYNBOOK_MAX_EXPONENT` |
//! | bits of a coefficient (numerator + denominator) | 4 096 | `--max-coeff-bits`, `DYNBOOK_MAX_COEFF_BITS` |
//!
//! The work of one product (terms of `a` × terms of `b`) is bounded by 100 × the
//! term budget.

use std::sync::atomic::{AtomicU64, Ordering};

use num_traits::Zero;

use super::atom::f_exp;
use super::coeff::Coeff;
use super::{Expr, SymbolicError};

/// Limits on the size of values built from user input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Largest number of terms of a value.
    pub max_terms: u64,
    /// Largest exponent of one atom in a monomial.
    pub max_exponent: u64,
    /// Largest size of a coefficient, bits of numerator plus bits of denominator.
    pub max_coeff_bits: u64,
}

impl Default for Budget {
    fn default() -> Budget {
        Budget {
            max_terms: 20_000,
            max_exponent: 1_000,
            max_coeff_bits: 4_096,
        }
    }
}

/// Work of one product (terms × terms), as a multiple of the term budget.
const WORK_PER_TERM: u64 = 100;
/// Work of one whole expression (the sum over its products, each term product
/// weighted by the 64-bit words of its coefficients), as a multiple of the term
/// budget: 20 000 × 25 = 5e5 weighted term products, well under a second.
const TOTAL_WORK_PER_TERM: u64 = 25;

static TERMS: AtomicU64 = AtomicU64::new(0);
static EXPONENT: AtomicU64 = AtomicU64::new(0);
static BITS: AtomicU64 = AtomicU64::new(0);

impl Budget {
    /// No practical limit (the largest values that cannot overflow the size
    /// arithmetic): for internal computations whose size is bounded by their inputs
    /// (angle-sum expansions, parsing back a display form of a value already built).
    pub(crate) fn unbounded() -> Budget {
        Budget {
            max_terms: u64::MAX / 128,
            max_exponent: u64::MAX / 2,
            max_coeff_bits: u64::MAX / 2,
        }
    }

    /// The process-wide budget used by [`super::parse`]: the default unless
    /// [`Budget::install`] set another.
    pub fn current() -> Budget {
        let d = Budget::default();
        let get = |a: &AtomicU64, dflt: u64| match a.load(Ordering::Relaxed) {
            0 => dflt,
            v => v,
        };
        Budget {
            max_terms: get(&TERMS, d.max_terms),
            max_exponent: get(&EXPONENT, d.max_exponent),
            max_coeff_bits: get(&BITS, d.max_coeff_bits),
        }
    }

    /// Makes `self` the process-wide budget (the command line does this once).
    pub fn install(self) {
        TERMS.store(self.max_terms.max(1), Ordering::Relaxed);
        EXPONENT.store(self.max_exponent.max(1), Ordering::Relaxed);
        BITS.store(self.max_coeff_bits.max(1), Ordering::Relaxed);
    }

    fn exceeded(what: &'static str, size: u128, limit: u64, flag: &'static str) -> SymbolicError {
        SymbolicError::Budget {
            what,
            size: size.to_string(),
            limit,
            flag,
        }
    }

    /// Checks a value against the budget.
    pub fn check(&self, e: &Expr) -> Result<(), SymbolicError> {
        let s = Size::of(e);
        if s.terms > self.max_terms as u128 {
            return Err(Budget::exceeded(
                "a term count",
                s.terms,
                self.max_terms,
                "max-terms",
            ));
        }
        if s.exponent > self.max_exponent as u128 {
            return Err(Budget::exceeded(
                "an exponent",
                s.exponent,
                self.max_exponent,
                "max-exponent",
            ));
        }
        if s.bits > self.max_coeff_bits as u128 {
            return Err(Budget::exceeded(
                "a coefficient size in bits",
                s.bits,
                self.max_coeff_bits,
                "max-coeff-bits",
            ));
        }
        Ok(())
    }
}

/// A [`Budget`] and the work spent so far on one expression: every operation of
/// the parser goes through a meter, so the budget bounds the whole computation and
/// not only each step.
pub(crate) struct Meter {
    budget: Budget,
    work: std::cell::Cell<u128>,
}

impl Meter {
    pub(crate) fn new(budget: Budget) -> Meter {
        Meter {
            budget,
            work: std::cell::Cell::new(0),
        }
    }

    /// Checks, before computing it, that `a · b` stays within the budget
    /// (exponents add, coefficient sizes add, work is the product of the term counts).
    fn check_mul(&self, a: &Expr, b: &Expr) -> Result<(), SymbolicError> {
        let (sa, sb) = (Size::of(a), Size::of(b));
        let exponent = sa.exponent + sb.exponent;
        if exponent > self.budget.max_exponent as u128 {
            return Err(Budget::exceeded(
                "an exponent",
                exponent,
                self.budget.max_exponent,
                "max-exponent",
            ));
        }
        let bits = sa.bits + sb.bits;
        if bits > self.budget.max_coeff_bits as u128 {
            return Err(Budget::exceeded(
                "a coefficient size in bits",
                bits,
                self.budget.max_coeff_bits,
                "max-coeff-bits",
            ));
        }
        let work = sa.terms * sb.terms;
        let max_work = self.budget.max_terms.saturating_mul(WORK_PER_TERM);
        if work > max_work as u128 {
            return Err(Budget::exceeded(
                "a product of term counts",
                work,
                max_work,
                "max-terms",
            ));
        }
        // Big coefficients cost a word-by-word multiplication per term product.
        let total = self.work.get() + work * (1 + (sa.bits + sb.bits) / 64);
        let max_total = self.budget.max_terms.saturating_mul(TOTAL_WORK_PER_TERM);
        if total > max_total as u128 {
            return Err(Budget::exceeded(
                "a total work (term products)",
                total,
                max_total,
                "max-terms",
            ));
        }
        self.work.set(total);
        Ok(())
    }

    /// `a · b`, checked before and after.
    pub fn mul(&self, a: &Expr, b: &Expr) -> Result<Expr, SymbolicError> {
        self.check_mul(a, b)?;
        let r = a.checked_mul(b)?;
        self.budget.check(&r)?;
        Ok(r)
    }

    /// `a ± b`, checked after (the sum has at most the terms of both).
    pub fn add(&self, a: &Expr, b: &Expr, negate: bool) -> Result<Expr, SymbolicError> {
        let r = if negate { a - b } else { a + b };
        self.budget.check(&r)?;
        Ok(r)
    }

    /// `a^n` by repeated squaring, every product checked.
    pub fn pow(&self, a: &Expr, mut n: u64) -> Result<Expr, SymbolicError> {
        let mut base = a.clone();
        let mut acc = Expr::one();
        // Exponent check up front, so `x^huge` fails without any work.
        let e = Size::of(a).exponent.saturating_mul(n as u128);
        if e > self.budget.max_exponent as u128 {
            return Err(Budget::exceeded(
                "an exponent",
                e,
                self.budget.max_exponent,
                "max-exponent",
            ));
        }
        while n > 0 {
            if n & 1 == 1 {
                acc = self.mul(&acc, &base)?;
            }
            n >>= 1;
            if n > 0 {
                base = self.mul(&base, &base)?;
            }
        }
        Ok(acc)
    }
}

/// The size measures of a value.
struct Size {
    terms: u128,
    exponent: u128,
    bits: u128,
}

impl Size {
    fn of(e: &Expr) -> Size {
        let mut exponent = 0u128;
        let mut bits = 0u128;
        for (m, c) in e.iter() {
            for &f in m.factors() {
                exponent = exponent.max(f_exp(f) as u128);
            }
            bits = bits.max(coeff_bits(c));
        }
        Size {
            terms: e.n_terms() as u128,
            exponent,
            bits,
        }
    }
}

/// Bits of the numerator plus bits of the denominator.
fn coeff_bits(c: &Coeff) -> u128 {
    match c {
        Coeff::Small(n, d) => {
            (128 - (n.unsigned_abs() as u128).leading_zeros() + 128 - (*d as u128).leading_zeros())
                as u128
        }
        Coeff::Big(r) => {
            let n = if r.numer().is_zero() {
                0
            } else {
                r.numer().bits()
            };
            (n + r.denom().bits()) as u128
        }
    }
}

/// The environment variable that sets the limit of the flag `--<flag>`:
/// `max-terms` → `DYNBOOK_MAX_TERMS`.
pub(crate) fn env_name(flag: &str) -> String {
    format!("DYNBOOK_{}", flag.replace('-', "_").to_uppercase())
}
