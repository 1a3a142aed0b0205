//! A derivation is plain data: a statement, then sections of numbered steps, each an
//! equation with its justification in words and, where it makes a claim that can be
//! computed, the numeric check that was passed before the step was accepted.
//!
//! Generators build a [`Derivation`] with [`Derivation::step`] and
//! [`Step::checked`]; a check that fails returns [`DerivationError::CheckFailed`], so a
//! wrong formula can never reach a page. Templates (see [`crate::render`]) only lay the
//! data out; they do not compute anything.

mod number;

pub use number::{fmt_num, tex_matrix, tex_pmatrix, tex_vector};

use serde::Serialize;

/// Errors raised while a derivation is built.
#[derive(Debug, thiserror::Error)]
pub enum DerivationError {
    /// A numeric check of a derived formula did not hold.
    #[error(
        "derivation '{derivation}': check failed for {what}: relative error {rel_error:.3e} exceeds tolerance {tolerance:.1e}"
    )]
    CheckFailed {
        derivation: String,
        what: String,
        rel_error: f64,
        tolerance: f64,
    },
    /// Two computations meant to be compared have different sizes.
    #[error("derivation '{derivation}': check of {what} compares {left} values with {right}")]
    SizeMismatch {
        derivation: String,
        what: String,
        left: usize,
        right: usize,
    },
}

/// The record of one numeric check that passed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// What was compared with what, in words (may contain `$...$` math).
    pub what: String,
    /// Largest error relative to the scale of the quantity.
    pub rel_error: f64,
    /// The tolerance the error had to stay under.
    pub tolerance: f64,
    /// An exact equality of symbolic normal forms rather than a numeric comparison.
    pub exact: bool,
}

impl Check {
    /// The record of an exact identity that holds.
    pub fn exact(what: impl Into<String>) -> Self {
        Check {
            what: what.into(),
            rel_error: 0.0,
            tolerance: 0.0,
            exact: true,
        }
    }
}

/// One numbered step: an equation (LaTeX, displayed) and why it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    /// The equation as LaTeX math, without delimiters.
    pub equation: String,
    /// The justification in words; inline math between `$` signs.
    pub justification: String,
    /// The numeric check this step passed, if it claims something computable.
    pub check: Option<Check>,
}

/// A titled group of steps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    pub title: String,
    /// Optional paragraph before the steps; inline math between `$` signs.
    pub intro: Option<String>,
    pub steps: Vec<Step>,
}

/// A whole worked derivation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derivation {
    pub id: String,
    pub title: String,
    /// The problem statement; paragraphs separated by blank lines, math between `$`.
    pub statement: String,
    pub sections: Vec<Section>,
    /// A closing remark on how the page was verified (math between `$`).
    pub note: Option<String>,
}

impl Derivation {
    /// Starts an empty derivation.
    pub fn new(id: &str, title: &str, statement: &str) -> Self {
        Derivation {
            id: id.to_owned(),
            title: title.to_owned(),
            statement: statement.trim().to_owned(),
            sections: Vec::new(),
            note: None,
        }
    }

    /// Opens a new section; following [`Derivation::step`] calls add to it.
    pub fn section(&mut self, title: &str, intro: Option<&str>) -> &mut Self {
        self.sections.push(Section {
            title: title.to_owned(),
            intro: intro.map(str::to_owned),
            steps: Vec::new(),
        });
        self
    }

    /// Appends an unchecked step (a definition or an algebraic rewrite) to the current
    /// section, opening an untitled one if there is none.
    pub fn step(&mut self, equation: impl Into<String>, justification: impl Into<String>) {
        self.push(Step {
            equation: equation.into(),
            justification: justification.into(),
            check: None,
        });
    }

    /// Appends a step whose claim was verified: `left` and `right` are two independent
    /// computations of the same quantity, compared entry by entry relative to `scale`
    /// (the size of the quantity, e.g. `m L²` for an inertia). Fails, and adds nothing,
    /// when the largest error exceeds `tolerance`.
    pub fn checked_step(
        &mut self,
        equation: impl Into<String>,
        justification: impl Into<String>,
        comparison: Comparison<'_>,
    ) -> Result<(), DerivationError> {
        let check = comparison.run(&self.id)?;
        self.push(Step {
            equation: equation.into(),
            justification: justification.into(),
            check: Some(check),
        });
        Ok(())
    }

    /// Appends a step with an already established check (e.g. an exact identity).
    pub fn step_with(
        &mut self,
        equation: impl Into<String>,
        justification: impl Into<String>,
        check: Option<Check>,
    ) {
        self.push(Step {
            equation: equation.into(),
            justification: justification.into(),
            check,
        });
    }

    fn push(&mut self, step: Step) {
        if self.sections.is_empty() {
            self.section("", None);
        }
        if let Some(last) = self.sections.last_mut() {
            last.steps.push(step);
        }
    }

    /// All checks that were passed, in order.
    pub fn checks(&self) -> impl Iterator<Item = &Check> {
        self.sections
            .iter()
            .flat_map(|s| s.steps.iter())
            .filter_map(|s| s.check.as_ref())
    }
}

/// Two independent computations of one quantity, to be compared.
#[derive(Debug, Clone)]
pub struct Comparison<'a> {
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

    /// Runs the comparison for the derivation `id`.
    pub fn run(&self, id: &str) -> Result<Check, DerivationError> {
        if self.left.len() != self.right.len() {
            return Err(DerivationError::SizeMismatch {
                derivation: id.to_owned(),
                what: self.what.clone(),
                left: self.left.len(),
                right: self.right.len(),
            });
        }
        let rel_error = self.rel_error();
        if rel_error <= self.tolerance {
            Ok(Check {
                what: self.what.clone(),
                rel_error,
                tolerance: self.tolerance,
                exact: false,
            })
        } else {
            Err(DerivationError::CheckFailed {
                derivation: id.to_owned(),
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

    #[test]
    fn a_failing_check_adds_no_step() {
        let mut d = Derivation::new("t", "T", "s");
        let err = d
            .checked_step(
                "1 = 2",
                "wrong",
                Comparison::new("one", &[1.0], &[2.0], 1.0, 1e-9),
            )
            .unwrap_err();
        assert!(matches!(err, DerivationError::CheckFailed { .. }));
        assert_eq!(d.checks().count(), 0);
        d.checked_step(
            "1 = 1",
            "right",
            Comparison::new("one", &[1.0], &[1.0], 1.0, 1e-9),
        )
        .unwrap();
        assert_eq!(d.checks().count(), 1);
    }

    #[test]
    fn nan_never_passes() {
        let c = Comparison::new("nan", &[f64::NAN], &[f64::NAN], 1.0, 1.0);
        assert!(c.run("t").is_err());
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let c = Comparison::new("x", &[1.0, 2.0], &[1.0], 1.0, 1.0);
        assert!(matches!(
            c.run("t"),
            Err(DerivationError::SizeMismatch { .. })
        ));
    }
}
