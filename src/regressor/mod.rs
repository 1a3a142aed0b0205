//! Linear parametrization of the dynamic model: τ = M(q) q̈ + c(q, q̇) + g(q) is linear in
//! a set of dynamic coefficients, τ = Y(q, q̇, q̈) a.
//!
//! [`parametrize`] finds a minimal set exactly, from the derived model
//! ([`crate::lagrange::derive`]): the coefficients a_1..a_p are polynomials in the robot
//! file's parameters, the regressor Y depends on q, q̇, q̈ only, and p is the rank of
//! τ's coefficient matrix over ℚ. [`check::check`] verifies any proposed parametrization
//! (also one a student wrote) independently and exactly: τ = Y a, a free of joint
//! variables, Y free of parameters, columns of Y independent functions and coefficients
//! independent polynomials, which together prove minimality. A failed check is an error,
//! never a result. [`page::page`] explains the result as a [`crate::page::Page`].

pub mod check;
pub mod example;
pub mod identify;
pub mod numeric;
pub mod page;
pub mod symbolic;

pub use check::{Fault, Proof, check};
pub use symbolic::{Parametrization, Pivot, parametrize, torque};

use num_traits::ToPrimitive;

use crate::lagrange::Derived;
use crate::robot::{Model, Param};
use crate::symbolic::{Budget, Expr, Symbol, SymbolicError};

/// Errors of the parametrization.
#[derive(Debug, thiserror::Error)]
pub enum RegressorError {
    /// A value above the size budget.
    #[error(transparent)]
    Symbolic(#[from] SymbolicError),
    /// The parametrization found failed its own exact check (a bug, never output).
    #[error("{file}: regressor: check failed: {fault}")]
    CheckFailed { file: String, fault: Fault },
    /// Writing τ in the joint angles would take more work than the budget allows.
    #[error(
        "{file}: regressor: writing M q̈ + c + g in the joint angles takes up to {work} term products, more than the budget of {limit} (raise it with --max-work; the work grows exponentially with the length of a planar chain)"
    )]
    TooLarge {
        file: String,
        work: u128,
        limit: u128,
    },
    /// `--numeric` needs a value for every parameter of the coefficients.
    #[error(
        "{file}: [values]: no number for '{symbol}', which a coefficient contains (--numeric needs one)"
    )]
    MissingValue { file: String, symbol: String },
}

/// The values of the coefficients `a` from the `[values]` table of `model`: each
/// parameter replaced by the exact rational of its decimal, so the result is exact up
/// to the final rounding to `f64`.
pub fn values(a: &[Expr], model: &Model) -> Result<Vec<f64>, RegressorError> {
    a.iter()
        .map(|aj| {
            let mut e = aj.clone();
            for s in aj.symbols() {
                let Symbol::Param(name) = s else { continue };
                let missing = || RegressorError::MissingValue {
                    file: model.source.clone(),
                    symbol: name.clone(),
                };
                let v = match model.values.get(&name) {
                    Some(Param::Number { text, .. }) => {
                        Expr::from_decimal_str(text).map_err(|_| missing())?
                    }
                    _ => return Err(missing()),
                };
                e = e.subs(&name, &v);
            }
            e.as_rational()
                .and_then(|r| r.to_f64())
                .ok_or_else(|| RegressorError::MissingValue {
                    file: model.source.clone(),
                    symbol: aj.to_text(),
                })
        })
        .collect()
}

/// A minimal parametrization of a derived model, with the proof of its checks.
#[derive(Debug, Clone)]
pub struct Regressor {
    pub parametrization: Parametrization,
    pub proof: Proof,
}

/// Default of [`regressor_within`]'s work budget (`regressor --max-work`): the term
/// products of writing τ in the joint angles, bounded from above before any of it is done
/// ([`Expr::joint_basis_work`]). The parametrization reads τ over `cos q_i`, `sin q_i`,
/// where a planar block of k joints expands `cos φ_k` into 2^(k−1) terms, so the work of
/// a planar chain grows about sixfold per joint: a fully symbolic planar 7R needs
/// 1.4·10⁶, an 8R 8.0·10⁶ (both fit), a 9R about 5·10⁷ and a 10R 2.3·10⁸ (refused at
/// once, instead of running for minutes). Every shipped robot needs at most 3.3·10⁴ (the
/// symbolic Panda). A count of operations, not a time: the outcome does not depend on
/// the machine.
pub const MAX_WORK: u128 = 10_000_000;

/// The minimal parametrization τ = Y a of the derived model `derived` (of the robot file
/// `file`, named in errors), verified by [`check()`], within the default work budget
/// [`MAX_WORK`].
pub fn regressor(
    derived: &Derived,
    file: &str,
    budget: Budget,
) -> Result<Regressor, RegressorError> {
    regressor_within(derived, file, budget, MAX_WORK)
}

/// [`regressor`] with the work budget `max_work` (see [`MAX_WORK`]): past it, a
/// [`RegressorError::TooLarge`] before any of the work is done.
pub fn regressor_within(
    derived: &Derived,
    file: &str,
    budget: Budget,
    max_work: u128,
) -> Result<Regressor, RegressorError> {
    let tau = torque(&derived.data);
    let work = tau
        .iter()
        .fold(0u128, |w, t| w.saturating_add(t.joint_basis_work()));
    if work > max_work {
        return Err(RegressorError::TooLarge {
            file: file.to_owned(),
            work,
            limit: max_work,
        });
    }
    let parametrization = parametrize(&tau, budget)?;
    let proof = check(
        &parametrization.tau,
        &parametrization.a,
        &parametrization.y,
        budget,
    )
    .map_err(|fault| match fault {
        Fault::Budget(e) => RegressorError::Symbolic(e),
        fault => RegressorError::CheckFailed {
            file: file.to_owned(),
            fault,
        },
    })?;
    Ok(Regressor {
        parametrization,
        proof,
    })
}
