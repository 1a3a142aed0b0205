//! Rounding of coefficients to a number of significant digits, for printing numeric
//! models compactly (the exact value is kept for every check).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::Expr;
use super::coeff::Coeff;

/// `10^k` as a big integer.
fn pow10(k: u32) -> BigInt {
    num_traits::pow(BigInt::from(10), k as usize)
}

/// `⌊log10 |r|⌋` for `r ≠ 0`.
fn floor_log10(r: &BigRational) -> i64 {
    let r = r.abs();
    // The digit counts bound the logarithm to within one; then correct.
    let digits = |n: &BigInt| n.to_string().len() as i64;
    let mut e = digits(r.numer()) - digits(r.denom());
    let ten_to = |e: i64| -> BigRational {
        if e >= 0 {
            BigRational::from_integer(pow10(e as u32))
        } else {
            BigRational::new(BigInt::one(), pow10((-e) as u32))
        }
    };
    while ten_to(e) > r {
        e -= 1;
    }
    while ten_to(e + 1) <= r {
        e += 1;
    }
    e
}

/// `r` rounded to `digits ≥ 1` significant decimal digits, halves away from zero
/// (`1101/625 = 1.7616` stays, `2/3` becomes `0.666667` with 6 digits). The error is
/// at most `½ · 10^(1 − digits) · |r|`.
pub fn round_significant(r: &BigRational, digits: u32) -> BigRational {
    if r.is_zero() {
        return r.clone();
    }
    let shift = digits as i64 - 1 - floor_log10(r);
    let scale = if shift >= 0 {
        BigRational::from_integer(pow10(shift as u32))
    } else {
        BigRational::new(BigInt::one(), pow10((-shift) as u32))
    };
    let scaled = r * &scale;
    // Round half away from zero: sign · ⌊|x| + 1/2⌋.
    let half = BigRational::new(BigInt::one(), BigInt::from(2));
    let mag = (scaled.abs() + half).floor();
    let rounded = if scaled.is_negative() { -mag } else { mag };
    rounded / scale
}

impl Expr {
    /// The value with every coefficient rounded to `digits ≥ 1` significant digits
    /// ([`round_significant`]): at any point, `|rounded − self|` is at most
    /// `½ · 10^(1 − digits)` times the sum of the absolute values of the terms
    /// ([`Expr::eval_magnitude`]). Used only for printing numeric models.
    pub fn round_coefficients(&self, digits: u32) -> Expr {
        // Rounding changes coefficients only: the monomials, their order and the
        // basis stay; coefficients that round to zero are dropped.
        let mut e = self.clone();
        e.terms.retain_mut(|t| {
            t.coeff = Coeff::from_big(round_significant(&t.coeff.to_big(), digits.max(1)));
            !t.coeff.is_zero()
        });
        e.relabel(self.basis)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn rounds_to_significant_digits() {
        assert_eq!(round_significant(&q(1101, 625), 6), q(1101, 625));
        assert_eq!(round_significant(&q(2, 3), 6), q(666667, 1000000));
        assert_eq!(round_significant(&q(-2, 3), 2), q(-67, 100));
        assert_eq!(round_significant(&q(12345, 1), 2), q(12000, 1));
        assert_eq!(round_significant(&q(25, 1000), 1), q(3, 100));
        assert_eq!(round_significant(&q(1, 1000), 3), q(1, 1000));
        assert_eq!(floor_log10(&q(1, 1000)), -3);
        assert_eq!(floor_log10(&q(999, 1000)), -1);
        assert_eq!(floor_log10(&q(1000, 1)), 3);
    }
}
