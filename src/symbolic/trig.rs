//! Trigonometric functions of joint angles with constant offsets, expanded exactly.

use std::fmt;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};

use super::budget::Meter;
use super::{Budget, Expr, SymbolicError};

/// A constant angle `r·π` with `r` rational, kept reduced to `0 ≤ r < 2`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct PiMultiple(BigRational);

impl PiMultiple {
    /// The angle `num/den · π`. Panics if `den == 0`.
    pub fn new(num: i64, den: i64) -> PiMultiple {
        assert!(den != 0, "PiMultiple::new: zero denominator");
        PiMultiple::from_rational(BigRational::new(num.into(), den.into()))
    }

    /// The angle `r·π`.
    pub fn from_rational(r: BigRational) -> PiMultiple {
        let two = BigRational::from_integer(BigInt::from(2));
        let k = (&r / &two).floor();
        PiMultiple(r - k * two)
    }

    /// The angle 0.
    pub fn zero() -> PiMultiple {
        PiMultiple(BigRational::zero())
    }

    /// `r` in `r·π`, with `0 ≤ r < 2`.
    pub fn ratio(&self) -> &BigRational {
        &self.0
    }

    /// The angle in radians.
    pub fn to_f64(&self) -> f64 {
        self.0.to_f64().unwrap_or(f64::NAN) * std::f64::consts::PI
    }

    /// `self + other`.
    pub fn add(&self, other: &PiMultiple) -> PiMultiple {
        PiMultiple::from_rational(&self.0 + &other.0)
    }

    /// `−self`.
    pub fn neg(&self) -> PiMultiple {
        PiMultiple::from_rational(-&self.0)
    }

    /// `k` with `self = k·π/6` if `self` is a multiple of `π/6`.
    fn sixths(&self) -> Option<i64> {
        let s = &self.0 * BigRational::from_integer(BigInt::from(6));
        if s.is_integer() {
            s.to_integer().to_i64()
        } else {
            None
        }
    }
}

impl fmt::Display for PiMultiple {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_zero() {
            return f.write_str("0");
        }
        let (n, d) = (self.0.numer(), self.0.denom());
        match (n.is_one(), d.is_one()) {
            (true, true) => f.write_str("pi"),
            (true, false) => write!(f, "pi/{d}"),
            (false, true) => write!(f, "{n}*pi"),
            (false, false) => write!(f, "{n}*pi/{d}"),
        }
    }
}

/// `cos(k·π/6)` for the `k` (mod 12) where it is rational, by Niven's theorem.
fn cos_sixths(k: i64) -> Option<Expr> {
    match k.rem_euclid(12) {
        0 => Some(Expr::one()),
        2 | 10 => Some(Expr::ratio(1, 2)),
        3 | 9 => Some(Expr::zero()),
        4 | 8 => Some(Expr::ratio(-1, 2)),
        6 => Some(Expr::int(-1)),
        _ => None,
    }
}

impl Expr {
    /// `cos a` of a constant angle: exact when rational (multiples of π/2, and
    /// ±π/3, ±2π/3), otherwise [`SymbolicError::IrrationalTrig`].
    pub fn cos_const(a: &PiMultiple) -> Result<Expr, SymbolicError> {
        a.sixths()
            .and_then(cos_sixths)
            .ok_or_else(|| SymbolicError::IrrationalTrig {
                function: "cos",
                angle: a.to_string(),
            })
    }

    /// `sin a` of a constant angle: exact when rational (multiples of π/2, and
    /// π/6, 5π/6, 7π/6, 11π/6), otherwise [`SymbolicError::IrrationalTrig`].
    pub fn sin_const(a: &PiMultiple) -> Result<Expr, SymbolicError> {
        // sin a = cos(a − π/2)
        a.sixths()
            .and_then(|k| cos_sixths(k - 3))
            .ok_or_else(|| SymbolicError::IrrationalTrig {
                function: "sin",
                angle: a.to_string(),
            })
    }

    /// `cos(q_i + offset)`, expanded as `cos q_i cos a − sin q_i sin a`; the
    /// offset must be a multiple of π/2 (so that both constants are rational).
    pub fn cos_angle(i: u32, offset: &PiMultiple) -> Result<Expr, SymbolicError> {
        Ok(Expr::trig_sum(&[(i, 1)], offset)?.0)
    }

    /// `sin(q_i + offset)`, expanded as `sin q_i cos a + cos q_i sin a`.
    pub fn sin_angle(i: u32, offset: &PiMultiple) -> Result<Expr, SymbolicError> {
        Ok(Expr::trig_sum(&[(i, 1)], offset)?.1)
    }

    /// `(cos θ, sin θ)` of `θ = Σ k_j q_j + offset` for `(j, k_j)` in `angles`,
    /// expanded with the angle-sum formulas. The constant part must have rational
    /// cosine and sine, i.e. be a multiple of π/2.
    pub fn trig_sum(
        angles: &[(u32, i64)],
        offset: &PiMultiple,
    ) -> Result<(Expr, Expr), SymbolicError> {
        let unbounded = Budget::unbounded();
        Expr::trig_sum_within(angles, offset, &Meter::new(unbounded))
    }

    /// [`Expr::trig_sum`] with every intermediate value checked against `budget`.
    pub(crate) fn trig_sum_within(
        angles: &[(u32, i64)],
        offset: &PiMultiple,
        budget: &Meter,
    ) -> Result<(Expr, Expr), SymbolicError> {
        let (mut c, mut s) = match (Expr::cos_const(offset), Expr::sin_const(offset)) {
            (Ok(c), Ok(s)) => (c, s),
            (Err(e), _) | (_, Err(e)) => return Err(e),
        };
        for &(j, k) in angles {
            // (cos k q_j, sin k q_j) first, by repeated angle addition: these have
            // at most k + 1 terms, so the expensive products below happen once
            // per joint, not once per unit of k.
            let (cj, sj) = (Expr::cos_q(j), Expr::sin_q(j));
            let sj = if k < 0 { -sj } else { sj };
            let (mut ck, mut sk) = (Expr::one(), Expr::zero());
            for _ in 0..k.unsigned_abs() {
                // cos(x + y) = cos x cos y − sin x sin y, sin(x + y) = sin x cos y + cos x sin y
                let nc = budget.add(&budget.mul(&ck, &cj)?, &budget.mul(&sk, &sj)?, true)?;
                let ns = budget.add(&budget.mul(&sk, &cj)?, &budget.mul(&ck, &sj)?, false)?;
                ck = nc;
                sk = ns;
            }
            let nc = budget.add(&budget.mul(&c, &ck)?, &budget.mul(&s, &sk)?, true)?;
            let ns = budget.add(&budget.mul(&s, &ck)?, &budget.mul(&c, &sk)?, false)?;
            c = nc;
            s = ns;
        }
        Ok((c, s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Signed;

    #[test]
    fn constants() {
        assert_eq!(
            Expr::cos_const(&PiMultiple::new(1, 2)).unwrap(),
            Expr::zero()
        );
        assert_eq!(
            Expr::sin_const(&PiMultiple::new(1, 2)).unwrap(),
            Expr::one()
        );
        assert_eq!(
            Expr::sin_const(&PiMultiple::new(-1, 2)).unwrap(),
            Expr::int(-1)
        );
        assert_eq!(
            Expr::cos_const(&PiMultiple::new(1, 3)).unwrap(),
            Expr::ratio(1, 2)
        );
        assert!(Expr::sin_const(&PiMultiple::new(1, 3)).is_err());
        assert!(Expr::cos_const(&PiMultiple::new(1, 4)).is_err());
        assert!(Expr::cos_angle(1, &PiMultiple::new(1, 3)).is_err());
        assert_eq!(
            Expr::cos_angle(1, &PiMultiple::new(1, 2)).unwrap(),
            -Expr::sin_q(1)
        );
        assert_eq!(PiMultiple::new(-1, 2), PiMultiple::new(3, 2));
        assert!(PiMultiple::new(5, 2).ratio().is_positive());
    }
}
