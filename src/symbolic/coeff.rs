//! Exact rational coefficients with a fast path for small values.
//!
//! A coefficient is `Small(n, d)` whenever the reduced fraction `n / d` has
//! `d > 0` and both parts fit in `i64` with `n != i64::MIN`; otherwise it is
//! `Big`. The representation is canonical, so derived equality and hashing are
//! equality and hashing of the rational number.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Coeff {
    Small(i64, i64),
    Big(Box<BigRational>),
}

/// gcd of machine integers (num-integer's binary algorithm).
fn gcd_u64(a: u64, b: u64) -> u64 {
    num_integer::gcd(a, b)
}

/// gcd of 128-bit integers, through the 64-bit path when both fit.
fn gcd_u128(a: u128, b: u128) -> u128 {
    match (u64::try_from(a), u64::try_from(b)) {
        (Ok(x), Ok(y)) => gcd_u64(x, y) as u128,
        _ => num_integer::gcd(a, b),
    }
}

/// `Small(n, 1)` when `n` is representable.
fn small_int(n: Option<i64>) -> Option<Coeff> {
    match n {
        Some(n) if n != i64::MIN => Some(Coeff::Small(n, 1)),
        _ => None,
    }
}

fn fits(v: i128) -> bool {
    v > i64::MIN as i128 && v <= i64::MAX as i128
}

impl Coeff {
    pub(crate) const ONE: Coeff = Coeff::Small(1, 1);

    pub(crate) fn int(n: i64) -> Coeff {
        Coeff::from_i128(n as i128, 1)
    }

    /// `n / d`, `d != 0`.
    pub(crate) fn from_i128(mut n: i128, mut d: i128) -> Coeff {
        debug_assert!(d != 0);
        if d < 0 {
            // |n|, |d| < 2^127 here for every caller, so negation is safe.
            n = -n;
            d = -d;
        }
        if d != 1 {
            let g = gcd_u128(n.unsigned_abs(), d as u128) as i128;
            if g > 1 {
                n /= g;
                d /= g;
            }
        }
        if fits(n) && fits(d) {
            Coeff::Small(n as i64, d as i64)
        } else {
            Coeff::Big(Box::new(BigRational::new_raw(
                BigInt::from(n),
                BigInt::from(d),
            )))
        }
    }

    /// From a reduced rational with positive denominator (as `BigRational` keeps them).
    pub(crate) fn from_big(r: BigRational) -> Coeff {
        if let (Some(n), Some(d)) = (r.numer().to_i64(), r.denom().to_i64())
            && n != i64::MIN
        {
            return Coeff::Small(n, d);
        }
        Coeff::Big(Box::new(r))
    }

    pub(crate) fn to_big(&self) -> BigRational {
        match self {
            Coeff::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Coeff::Big(r) => (**r).clone(),
        }
    }

    pub(crate) fn is_zero(&self) -> bool {
        matches!(self, Coeff::Small(0, _))
    }

    pub(crate) fn is_one(&self) -> bool {
        matches!(self, Coeff::Small(1, 1))
    }

    pub(crate) fn is_negative(&self) -> bool {
        match self {
            Coeff::Small(n, _) => *n < 0,
            Coeff::Big(r) => r.is_negative(),
        }
    }

    /// The integer value if this is an integer that fits in `i64`.
    pub(crate) fn as_i64(&self) -> Option<i64> {
        match self {
            Coeff::Small(n, 1) => Some(*n),
            _ => None,
        }
    }

    pub(crate) fn add(&self, other: &Coeff) -> Coeff {
        match (self, other) {
            (Coeff::Small(a, 1), Coeff::Small(c, 1)) => small_int(a.checked_add(*c))
                .unwrap_or_else(|| Coeff::from_i128(*a as i128 + *c as i128, 1)),
            (Coeff::Small(a, b), Coeff::Small(c, d)) => {
                if b == d
                    && let Some(n) = a.checked_add(*c)
                    && n != i64::MIN
                {
                    // gcd(n, b) divides both; b > 0, so zero gives Small(0, 1).
                    let g = gcd_u64(n.unsigned_abs(), *b as u64) as i64;
                    return Coeff::Small(n / g, b / g);
                }
                let (a, b, c, d) = (*a as i128, *b as i128, *c as i128, *d as i128);
                Coeff::from_i128(a * d + c * b, b * d)
            }
            _ => Coeff::from_big(self.to_big() + other.to_big()),
        }
    }

    /// `*self = *self + other`.
    pub(crate) fn add_assign(&mut self, other: &Coeff) {
        if let (Coeff::Small(a, 1), Coeff::Small(c, 1)) = (&mut *self, other)
            && let Some(n) = a.checked_add(*c)
            && n != i64::MIN
        {
            *a = n;
            return;
        }
        *self = self.add(other);
    }

    pub(crate) fn mul(&self, other: &Coeff) -> Coeff {
        match (self, other) {
            (Coeff::Small(a, 1), Coeff::Small(c, 1)) => small_int(a.checked_mul(*c))
                .unwrap_or_else(|| Coeff::from_i128(*a as i128 * *c as i128, 1)),
            (Coeff::Small(0, _), _) | (_, Coeff::Small(0, _)) => Coeff::Small(0, 1),
            (Coeff::Small(a, b), Coeff::Small(c, d)) => {
                // Cross-cancel: gcd(a, b) = gcd(c, d) = 1, so the result is reduced.
                let g1 = gcd_u64(a.unsigned_abs(), *d as u64) as i64;
                let g2 = gcd_u64(c.unsigned_abs(), *b as u64) as i64;
                if let (Some(n), Some(m)) =
                    ((a / g1).checked_mul(c / g2), (b / g2).checked_mul(d / g1))
                    && n != i64::MIN
                {
                    return Coeff::Small(n, m);
                }
                Coeff::from_i128(*a as i128 * *c as i128, *b as i128 * *d as i128)
            }
            (Coeff::Small(1, 1), x) | (x, Coeff::Small(1, 1)) => x.clone(),
            _ => Coeff::from_big(self.to_big() * other.to_big()),
        }
    }

    pub(crate) fn neg(&self) -> Coeff {
        match self {
            // n != i64::MIN by the invariant, so -n fits.
            Coeff::Small(n, d) => Coeff::Small(-n, *d),
            Coeff::Big(r) => Coeff::from_big(-(**r).clone()),
        }
    }

    /// `1 / self`, `None` for zero.
    pub(crate) fn recip(&self) -> Option<Coeff> {
        if self.is_zero() {
            return None;
        }
        Some(match self {
            Coeff::Small(n, d) => Coeff::from_i128(*d as i128, *n as i128),
            Coeff::Big(r) => Coeff::from_big(r.recip()),
        })
    }

    pub(crate) fn to_f64(&self) -> f64 {
        match self {
            Coeff::Small(n, 1) => *n as f64,
            Coeff::Small(n, d) => *n as f64 / *d as f64,
            Coeff::Big(r) => r.to_f64().unwrap_or(f64::NAN),
        }
    }

    pub(crate) fn abs(&self) -> Coeff {
        if self.is_negative() {
            self.neg()
        } else {
            self.clone()
        }
    }

    /// Numerator and denominator as decimal strings (denominator > 0).
    pub(crate) fn parts(&self) -> (String, String) {
        match self {
            Coeff::Small(n, d) => (n.to_string(), d.to_string()),
            Coeff::Big(r) => (r.numer().to_string(), r.denom().to_string()),
        }
    }

    /// The value as an exact terminating decimal (`0.96`, `9.81`, `1.7616`) when it came
    /// from decimals: the reduced denominator is `2^a 5^b` with `b ≥ 1`. Fractions with a
    /// power of two alone (`1/2`, `3/4`, from the formulas) and every other denominator
    /// (`1/3`, `1/12`) keep the fraction form; integers return `None`.
    pub(crate) fn terminating_decimal(&self) -> Option<String> {
        let r = self.to_big();
        let d = r.denom();
        if (d % BigInt::from(5)).is_zero() {
            super::round::decimal(&r)
        } else {
            None
        }
    }

    /// Checks the canonical-form invariant (used by tests).
    pub(crate) fn is_canonical(&self) -> bool {
        match self {
            Coeff::Small(n, d) => {
                *d > 0 && *n != i64::MIN && num_integer::gcd(*n, *d) == 1 && (*n != 0 || *d == 1)
            }
            Coeff::Big(r) => {
                r.denom().is_positive()
                    && num_integer::Integer::gcd(r.numer(), r.denom()).is_one()
                    && !(r.numer().to_i64().is_some_and(|n| n != i64::MIN)
                        && r.denom().to_i64().is_some())
                    && !r.numer().is_zero()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The invariant check (behind `Expr::check_normal_form`, which the suites run on
    /// computed values) refuses each way a coefficient can break the normal form.
    #[test]
    fn is_canonical_refuses_every_broken_form() {
        for ok in [Coeff::ONE, Coeff::Small(0, 1), Coeff::Small(-3, 4)] {
            assert!(ok.is_canonical(), "{ok:?}");
        }
        let big = |n: i128, d: i128| {
            Coeff::Big(Box::new(BigRational::new_raw(
                BigInt::from(n),
                BigInt::from(d),
            )))
        };
        assert!(big(i64::MAX as i128 + 1, 3).is_canonical());
        for bad in [
            Coeff::Small(2, 4),                 // not reduced
            Coeff::Small(1, -2),                // negative denominator
            Coeff::Small(0, 2),                 // zero over a denominator other than 1
            Coeff::Small(i64::MIN, 1),          // its negation does not fit
            big(3, 4),                          // small enough for Small
            big(i64::MAX as i128 + 1, -3),      // negative denominator
            big(2 * (i64::MAX as i128 + 1), 4), // not reduced
        ] {
            assert!(!bad.is_canonical(), "{bad:?}");
        }
        // Every value the constructors make passes.
        for (n, d) in [(6, -4), (0, 7), (i64::MIN as i128, 1), (1 << 70, 3)] {
            assert!(Coeff::from_i128(n, d).is_canonical(), "{n}/{d}");
        }
    }
}
