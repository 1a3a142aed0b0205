//! Rounding of coefficients to a number of significant digits, for printing numeric
//! models compactly (the exact value is kept for every check).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::Expr;
use super::coeff::Coeff;
use super::print::Syntax;
use crate::number::Coefficients;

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
        // The coefficients rounded are those of the printed form: a value in a block
        // basis that prints through the joint angles is rounded there.
        let mut e = match self.in_joint_angles_within(super::print::PRINT_REBASE_LIMIT) {
            Some(x) => x,
            None => self.clone(),
        };
        let basis = e.basis;
        e.terms.retain_mut(|t| {
            t.coeff = Coeff::from_big(round_significant(&t.coeff.to_big(), digits.max(1)));
            !t.coeff.is_zero()
        });
        e.relabel(basis)
    }
}

/// `r` as a terminating decimal (`0.5`, `-1.7616`, `12`) when its reduced denominator is
/// `2^a 5^b`, else `None`.
pub(super) fn decimal(r: &BigRational) -> Option<String> {
    let (two, five) = (BigInt::from(2), BigInt::from(5));
    let mut d = r.denom().clone();
    let (mut a, mut b) = (0usize, 0usize);
    while (&d % &two).is_zero() {
        d /= &two;
        a += 1;
    }
    while (&d % &five).is_zero() {
        d /= &five;
        b += 1;
    }
    if !d.is_one() {
        return None;
    }
    // n / (2^a 5^b) = n 2^(k-a) 5^(k-b) / 10^k with k = max(a, b).
    let k = a.max(b);
    let scaled = r.numer().abs() * num_traits::pow(two, k - a) * num_traits::pow(five, k - b);
    // Zero-padded to k + 1 digits by hand: `format!` widths stop at 65 535.
    let mut digits = scaled.to_string();
    if digits.len() < k + 1 {
        digits.insert_str(0, &"0".repeat(k + 1 - digits.len()));
    }
    let sign = if r.is_negative() { "-" } else { "" };
    if k == 0 {
        return Some(format!("{sign}{digits}"));
    }
    let (int, frac) = digits.split_at(digits.len() - k);
    Some(format!("{sign}{int}.{frac}"))
}

/// A coefficient as printed in a style: its magnitude, and whether it was rounded.
pub(super) enum Printed {
    /// An integer or a decimal, ready to print.
    Plain(String),
    /// Numerator and denominator of a fraction.
    Fraction(String, String),
}

/// `|c|` in the style `style` (see [`Coefficients`]); `true` when the printed number
/// is rounded. The one place that decides how a coefficient prints.
pub(super) fn magnitude(c: &Coeff, style: Coefficients) -> (Printed, bool) {
    let c = c.abs();
    if let Some(n) = c.as_i64() {
        return (Printed::Plain(n.to_string()), false);
    }
    match style {
        Coefficients::Exact => match c.terminating_decimal() {
            Some(d) => (Printed::Plain(d), false),
            None => {
                let (n, d) = c.parts();
                if d == "1" {
                    (Printed::Plain(n), false)
                } else {
                    (Printed::Fraction(n, d), false)
                }
            }
        },
        Coefficients::Decimal { digits, .. } => {
            let exact = c.to_big();
            let r = round_significant(&exact, digits.max(1));
            // `r` has a denominator 10^k, so it always terminates.
            let text = decimal(&r).unwrap_or_else(|| r.to_string());
            (Printed::Plain(text), r != exact)
        }
    }
}

/// `|c|` in the syntax `syn` and its number style; `syn` is told when the number is
/// rounded.
pub(super) fn coeff_str<S: Syntax>(syn: &S, c: &Coeff) -> String {
    let style = syn.coefficients();
    match magnitude(c, style) {
        (Printed::Plain(s), rounded) => {
            if rounded {
                syn.rounded();
            }
            s
        }
        (Printed::Fraction(n, d), _) => syn.fraction(&n, &d),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn decimals_of_terminating_fractions() {
        assert_eq!(decimal(&q(1, 2)).as_deref(), Some("0.5"));
        assert_eq!(decimal(&q(-1101, 625)).as_deref(), Some("-1.7616"));
        assert_eq!(decimal(&q(12, 1)).as_deref(), Some("12"));
        assert_eq!(decimal(&q(1, 3)), None);
        assert_eq!(decimal(&q(1, 1000)).as_deref(), Some("0.001"));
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
