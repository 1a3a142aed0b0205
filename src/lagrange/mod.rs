//! The exact Lagrangian model of a serial chain, derived the course notes' way and
//! verified; data only (the page that teaches it is [`crate::robot_page`]).
//!
//! [`derive()`] turns a robot file into [`SymbolicData`] of exact values (kinetic energy
//! by König, M(q) from T, U and g, the Christoffel matrices C_k, c, the factorization S
//! and another one S', Ṁ) and checks it ([`verify`]: exact identities, then agreement
//! with the numeric algorithms at random points). A failed check is an error, never a
//! result.

pub(crate) mod chain;
mod check;
pub mod facts;
pub mod json;
mod model;
pub mod sample;
pub mod verify;

pub use chain::{SymbolicRobot, symbolic_robot};
pub use check::LagrangeCheck;
pub use model::{LinkTerms, SymbolicData, symbolic_data};
pub use verify::{Verification, planned_checks};

use crate::robot::{Model, ModelError};

/// Errors of the symbolic derivation.
#[derive(Debug, thiserror::Error)]
pub enum DeriveError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("{file}: {item}: {rule}")]
    Unsupported {
        file: String,
        item: String,
        rule: String,
    },
    #[error("{file}: check failed: {what}: {detail}")]
    CheckFailed {
        file: String,
        what: String,
        detail: String,
    },
    #[error(
        "{file}: the exact derivation is too large: {stage} needs {size} terms, more than the budget of {limit} (raise it with --max-terms or DYNBOOK_MAX_TERMS, or derive with --numeric)"
    )]
    TooLarge {
        file: String,
        stage: String,
        size: u128,
        limit: u128,
    },
}

/// Options of a derivation.
#[derive(Debug, Clone, Copy)]
pub struct DeriveOptions {
    /// Substitute the `[values]` table first (exact rationals from the decimals).
    pub numeric: bool,
    /// Random points of the numeric comparison.
    pub points: usize,
    /// Seed of the random points.
    pub seed: u64,
    /// Largest number of terms of any value the derivation builds (a heavy product may
    /// take 100 × this many term products); the default is the process-wide
    /// [`crate::symbolic::Budget`] (`--max-terms`, 20 000), which every shipped robot
    /// fits in (the largest value of the symbolic Panda has about 10 600 terms).
    pub max_terms: u64,
    /// Called with the name of each stage as it starts (the command line reports them on
    /// stderr when a derivation runs longer than a second).
    pub progress: Option<fn(&str)>,
    /// Write the angles of planar sub-chains (consecutive revolute joints with parallel
    /// axes) as absolute angles ([`crate::symbolic::AngleBasis`], default), which keeps
    /// long planar arms polynomial in size; `false` computes everything over `cos q_i`,
    /// `sin q_i` (the same exact values, compared in the test suites).
    pub absolute_angles: bool,
}

impl Default for DeriveOptions {
    fn default() -> Self {
        DeriveOptions {
            numeric: false,
            points: 5,
            seed: 1,
            max_terms: crate::symbolic::Budget::current().max_terms,
            progress: None,
            absolute_angles: true,
        }
    }
}

/// A derived and verified model.
#[derive(Debug, Clone)]
pub struct Derived {
    pub robot: SymbolicRobot,
    pub data: SymbolicData,
    pub verification: Verification,
}

/// Derives the exact model of the robot `model` and verifies it.
pub fn derive(model: &Model, opts: DeriveOptions) -> Result<Derived, DeriveError> {
    derive_alongside(model, opts, |_| ()).map(|(d, ())| d)
}

/// [`derive`], running `alongside` on the derived model (its data, not yet verified) on
/// a further thread while the checks run, e.g. to prepare the printing of a page. Its
/// result comes back only with a model that passed every check.
pub fn derive_alongside<R: Send>(
    model: &Model,
    opts: DeriveOptions,
    alongside: impl FnOnce(&SymbolicData) -> R + Send,
) -> Result<(Derived, R), DeriveError> {
    let robot = chain::symbolic_robot_in(model, opts.numeric, opts.absolute_angles)?;
    let mut report = |stage: &str| {
        if let Some(p) = opts.progress {
            p(stage)
        }
    };
    let d = model::symbolic_data_within(&robot, opts.max_terms, &mut report).map_err(|e| {
        DeriveError::TooLarge {
            file: model.source.clone(),
            stage: e.stage,
            size: e.size,
            limit: e.limit,
        }
    })?;
    report(&format!(
        "exact checks, and numeric checks at {} points",
        opts.points
    ));
    // The two kinds of checks are independent: the numeric ones run on a second
    // thread, `alongside` on a third. Their results are joined in a fixed order (exact
    // first, and an exact failure is reported before a numeric one), so the outcome
    // does not depend on which finishes first.
    let (exact, numeric, beside) = std::thread::scope(|s| {
        let numeric =
            s.spawn(|| verify::numeric_checks(model, &d, opts.numeric, opts.points, opts.seed));
        let beside = s.spawn(|| alongside(&d));
        let exact = verify::exact_checks(&d, &model.source, &model.joint_variables());
        let numeric = numeric.join();
        let beside = beside.join();
        (
            exact,
            numeric.unwrap_or_else(|p| std::panic::resume_unwind(p)),
            beside.unwrap_or_else(|p| std::panic::resume_unwind(p)),
        )
    });
    let mut checks = exact?;
    checks.extend(numeric?);
    let max_rel_error = checks.iter().map(|c| c.max_rel_err()).fold(0.0, f64::max);
    let derived = Derived {
        robot,
        data: d,
        verification: Verification {
            checks,
            points: opts.points,
            seed: opts.seed,
            max_rel_error,
        },
    };
    Ok((derived, beside))
}
