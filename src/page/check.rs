//! The one verification record of every page: which identity or comparison was checked,
//! and how it came out.

use serde::Serialize;

use super::Prose;
use crate::lagrange::LagrangeCheck;

/// Names one check record of a page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum CheckId {
    /// A check of the robot derivation.
    Lagrange(LagrangeCheck),
    /// A check made by the page's own builder while it added a step (homework items,
    /// exercise keys), numbered in order.
    Local(u32),
}

/// How a check came out (it passed; a failed check is an error, never a record).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Outcome {
    /// An equality of exact symbolic normal forms.
    Exact,
    /// A numeric comparison of two independent computations at `points` evaluation
    /// points (1 for a single instance), with the largest relative error found.
    Numeric {
        points: usize,
        max_rel_err: f64,
        tol: f64,
    },
    /// A quantity that must be positive, evaluated numerically at `points` points: its
    /// smallest value found (dimensionless).
    Positive { points: usize, min: f64 },
    /// Qualitative answers (which variables, whether a term is present) derived exactly
    /// and numerically, found to agree at `points` points.
    Agree { points: usize },
}

/// The record of one check that passed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    pub id: CheckId,
    /// What was compared with what.
    pub what: Prose,
    pub outcome: Outcome,
}

impl Check {
    /// The record of an exact identity that holds.
    pub fn exact(id: CheckId, what: &str) -> Self {
        Check {
            id,
            what: Prose::trusted(what),
            outcome: Outcome::Exact,
        }
    }

    /// The largest relative error (0 for exact checks).
    pub fn max_rel_err(&self) -> f64 {
        match self.outcome {
            Outcome::Exact => 0.0,
            Outcome::Numeric { max_rel_err, .. } => max_rel_err,
            Outcome::Positive { .. } | Outcome::Agree { .. } => 0.0,
        }
    }
}

/// Errors raised while a page is built.
#[derive(Debug, thiserror::Error)]
pub enum PageError {
    /// A numeric check of a derived formula did not hold.
    #[error(
        "derivation '{page}': check failed for {what}: relative error {rel_error:.3e} exceeds tolerance {tolerance:.1e}"
    )]
    CheckFailed {
        page: String,
        what: String,
        rel_error: f64,
        tolerance: f64,
    },
    /// Two computations meant to be compared have different sizes.
    #[error("derivation '{page}': check of {what} compares {left} values with {right}")]
    SizeMismatch {
        page: String,
        what: String,
        left: usize,
        right: usize,
    },
}

/// Two independent computations of one quantity, to be compared.
#[derive(Debug, Clone)]
pub struct Comparison<'a> {
    /// What is compared with what (dynbook's prose, math between `$`).
    pub what: String,
    pub left: &'a [f64],
    pub right: &'a [f64],
    /// The size of the quantity; errors are measured relative to it.
    pub scale: f64,
    pub tolerance: f64,
}

impl<'a> Comparison<'a> {
    /// Compares `left` with `right` relative to `scale`, within `tolerance`.
    pub fn new(
        what: impl Into<String>,
        left: &'a [f64],
        right: &'a [f64],
        scale: f64,
        tolerance: f64,
    ) -> Self {
        Comparison {
            what: what.into(),
            left,
            right,
            scale,
            tolerance,
        }
    }

    /// The largest entry-wise error relative to the scale. A non-finite entry on either
    /// side counts as an infinite error.
    pub fn rel_error(&self) -> f64 {
        let scale = if self.scale.is_finite() && self.scale > 0.0 {
            self.scale
        } else {
            1.0
        };
        self.left
            .iter()
            .zip(self.right)
            .map(|(a, b)| {
                let e = (a - b).abs() / scale;
                if e.is_nan() { f64::INFINITY } else { e }
            })
            .fold(0.0, f64::max)
    }

    /// Runs the comparison for page `page`, recording it as check `id`.
    pub fn run(&self, page: &str, id: CheckId) -> Result<Check, PageError> {
        if self.left.len() != self.right.len() {
            return Err(PageError::SizeMismatch {
                page: page.to_owned(),
                what: self.what.clone(),
                left: self.left.len(),
                right: self.right.len(),
            });
        }
        let rel_error = self.rel_error();
        if rel_error <= self.tolerance {
            Ok(Check {
                id,
                what: Prose::trusted(&self.what),
                outcome: Outcome::Numeric {
                    points: 1,
                    max_rel_err: rel_error,
                    tol: self.tolerance,
                },
            })
        } else {
            Err(PageError::CheckFailed {
                page: page.to_owned(),
                what: self.what.clone(),
                rel_error,
                tolerance: self.tolerance,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::page::Display;
    use crate::page::Page;

    #[test]
    fn a_failing_check_adds_no_step() {
        let mut p = Page::new("t", Prose::plain("T"), Prose::plain("s"));
        let err = p
            .checked_step(
                Display::tex("1 = 2"),
                "wrong",
                Comparison::new("one", &[1.0], &[2.0], 1.0, 1e-9),
            )
            .unwrap_err();
        assert!(matches!(err, PageError::CheckFailed { .. }));
        assert_eq!(p.checks.len(), 0);
        assert_eq!(p.steps().count(), 0);
        p.checked_step(
            Display::tex("1 = 1"),
            "right",
            Comparison::new("one", &[1.0], &[1.0], 1.0, 1e-9),
        )
        .unwrap();
        assert_eq!(p.checks.len(), 1);
        assert_eq!(
            p.shown_checks().collect::<Vec<_>>(),
            vec![CheckId::Local(0)]
        );
    }

    #[test]
    fn nan_never_passes() {
        let c = Comparison::new("nan", &[f64::NAN], &[f64::NAN], 1.0, 1.0);
        assert!(c.run("t", CheckId::Local(0)).is_err());
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let c = Comparison::new("x", &[1.0, 2.0], &[1.0], 1.0, 1.0);
        assert!(matches!(
            c.run("t", CheckId::Local(0)),
            Err(PageError::SizeMismatch { .. })
        ));
    }

    #[test]
    fn json_keys_are_distinct() {
        use std::collections::BTreeSet;
        let all = [
            LagrangeCheck::KineticEnergy,
            LagrangeCheck::MSymmetric,
            LagrangeCheck::MIndependentOfQ1,
            LagrangeCheck::MNNConstant,
            LagrangeCheck::ChristoffelSymmetric,
            LagrangeCheck::CiiiZero,
            LagrangeCheck::CEqualsSQd,
            LagrangeCheck::Skew,
            LagrangeCheck::MDot,
            LagrangeCheck::AltCEqualsSQd,
            LagrangeCheck::AltNotSkew,
            LagrangeCheck::EulerLagrange,
            LagrangeCheck::VectorCEqualsSQd,
            LagrangeCheck::AltEnergy,
            LagrangeCheck::EnergyRate,
            LagrangeCheck::JacobianForm,
            LagrangeCheck::PositiveDefinite,
            LagrangeCheck::NumericM,
            LagrangeCheck::NumericG,
            LagrangeCheck::NumericChristoffel,
            LagrangeCheck::NumericC,
            LagrangeCheck::NumericMDot,
            LagrangeCheck::NumericU,
        ];
        let keys: BTreeSet<&str> = all.iter().map(|c| c.key()).collect();
        assert_eq!(keys.len(), all.len());
    }
}
