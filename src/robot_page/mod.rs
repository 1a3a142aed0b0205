//! The page that teaches a robot's derived model: the setup, the link energies, M(q),
//! U and g, the Christoffel symbols, the factorizations and the answers to Q1–Q5, each
//! step shown with the checks of [`crate::lagrange::verify`] that cover it.
//!
//! One file per section; this one assembles the page. Every value is printed through
//! the page's [`Printer`] in the page's [`Notation`] (joint names from the robot file,
//! the number style of [`number_style`]), so nothing is renamed or rewritten after it
//! is printed, and every check is placed by [`place::place`], whose `match` is
//! exhaustive over [`LagrangeCheck`].

mod christoffel;
mod energy;
mod euler_lagrange;
mod factorization;
mod gravity;
mod inertia;
mod links;
mod model;
mod pendulum;
mod place;
mod printer;
mod q3;
mod q5;
mod setup;
mod structure;

use crate::lagrange::{DeriveError, DeriveOptions, Derived, SymbolicData, Verification};
use crate::number::{self, Coefficients};
use crate::page::{CheckId, Page, Prose};
use crate::robot::{JointKind, Model};
use crate::symbolic::{Expr, ExprMap, Notation, Printed};

use place::Checks;
use printer::Printer;

/// The number style of a robot's page: a *numeric* page, whose formulas contain no
/// parameter (every value of the file is a number, or `--numeric` substituted them),
/// prints every coefficient as a decimal, rounded to [`number::PAGE_DIGITS`]
/// significant digits when it does not terminate sooner, as the file gave its
/// values; a page with parameters keeps the exact fractions of the formulas (`\frac12
/// m_1`), as the course notes write them.
pub fn number_style(d: &SymbolicData) -> Coefficients {
    let has_param = |e: &Expr| {
        e.symbols()
            .iter()
            .any(|s| matches!(s, crate::symbolic::Symbol::Param(_)))
    };
    let optional = |v: &[Option<Expr>]| v.iter().flatten().any(has_param);
    let numeric = !d.m.iter().any(has_param)
        && !has_param(&d.u)
        && !optional(&d.damping)
        && !optional(&d.n_r)
        && !d.tip_torque.iter().flat_map(|t| t.iter()).any(has_param);
    if numeric {
        Coefficients::Decimal {
            digits: number::PAGE_DIGITS,
        }
    } else {
        Coefficients::Exact
    }
}

/// The notation of a robot's page: the joint variables the file names
/// ([`Model::joint_variables`]) and the number style of [`number_style`].
pub fn notation(model: &Model, d: &SymbolicData) -> Notation {
    Notation::exact()
        .with_joints(model.joint_variables())
        .with_coefficients(number_style(d))
}

/// The page of a derived model (see the module doc for what it contains). Every
/// check of the verification is shown on the step of the quantity it covers.
pub fn page(model: &Model, derived: &Derived) -> Page {
    page_prepared(model, derived, Prepared::default())
}

/// Derives the model of `model` ([`crate::lagrange::derive`]) and builds its page, as
/// `dynbook derive` does: the page is built while the checks run, on a further thread
/// ([`prepare`]), and returned only for a model that passed every check.
pub fn derive_page(model: &Model, opts: DeriveOptions) -> Result<Page, DeriveError> {
    let (derived, prepared) = crate::lagrange::derive_alongside(model, opts, |d| {
        prepare(model, d, opts.points, opts.seed)
    })?;
    Ok(page_prepared(model, &derived, prepared))
}

/// A page of a model built ahead of its verification ([`prepare`]), e.g. while the
/// model's checks run, with the printed form of every value it shows.
#[derive(Default)]
pub struct Prepared {
    /// The page, built for the checks the verification is expected to report
    /// ([`crate::lagrange::planned_checks`]), with placeholders for their records.
    page: Option<Page>,
    planned: Vec<CheckId>,
    points: usize,
    seed: u64,
    memo: ExprMap<Option<Printed>>,
}

/// Builds the page of `model` with the (not yet verified) data `d`, for
/// [`page_prepared`]: for the checks that a verification at `points` points with
/// `seed` reports when every check passes, with placeholder records.
///
/// Nothing of a page but its check records and their places depends on the
/// verification: the printed form of a value depends only on the value and the
/// notation, fixed by `model` and `d`. So when the verification reports the planned
/// checks, the prepared page with the real records is the page; otherwise the page is
/// built again, from the values printed here.
pub fn prepare(model: &Model, d: &SymbolicData, points: usize, seed: u64) -> Prepared {
    let planned = crate::lagrange::planned_checks(d);
    let verification = Verification {
        checks: planned
            .iter()
            .map(|&id| crate::page::Check::exact(id, ""))
            .collect(),
        points,
        seed,
        max_rel_error: 0.0,
    };
    let (page, memo) = crate::symbolic::DisplayTree::with_memo(|| {
        page_of(model, d, &verification, ExprMap::new())
    });
    Prepared {
        page: Some(page),
        planned,
        points,
        seed,
        memo,
    }
}

/// [`page`], from the page (or at least the printed values) in `prepared`.
pub fn page_prepared(model: &Model, derived: &Derived, prepared: Prepared) -> Page {
    page_prepared_reused(model, derived, prepared).0
}

impl Prepared {
    /// Test hook: how many printed values the prepared page left for a rebuild.
    #[doc(hidden)]
    pub fn printed_values(&self) -> usize {
        self.memo.len()
    }
}

/// Test hook: [`page_prepared`], and whether the prepared page was the page (`false`:
/// it was built again). Not for use outside tests.
#[doc(hidden)]
pub fn page_prepared_reused(model: &Model, derived: &Derived, prepared: Prepared) -> (Page, bool) {
    let v = &derived.verification;
    let ids: Vec<CheckId> = v.checks.iter().map(|c| c.id).collect();
    if let Some(mut page) = prepared.page
        && prepared.planned == ids
        && (prepared.points, prepared.seed) == (v.points, v.seed)
        && page.checks.len() >= v.checks.len()
    {
        // The page's own (local) checks follow the verification's.
        page.checks
            .splice(0..v.checks.len(), v.checks.iter().cloned());
        return (page, true);
    }
    // One display pass per distinct value: the page shows the same entries in M, Ṁ,
    // S and the Euler–Lagrange steps.
    let (page, _) = crate::symbolic::DisplayTree::with_memo(|| {
        page_of(model, &derived.data, &derived.verification, prepared.memo)
    });
    (page, false)
}

/// The page, printed from the values of `memo` on, and the values printed.
fn page_of(
    model: &Model,
    d: &SymbolicData,
    verification: &Verification,
    memo: ExprMap<Option<Printed>>,
) -> (Page, ExprMap<Option<Printed>>) {
    let pr = Printer::new(notation(model, d), memo);
    let page = sections(model, d, verification, &pr);
    (page, pr.into_memo())
}

fn sections(model: &Model, d: &SymbolicData, verification: &Verification, pr: &Printer) -> Page {
    let n = d.n;
    let checks = Checks::of(verification);
    let kinds: Vec<&str> = d
        .kinds
        .iter()
        .map(|k| match k {
            JointKind::Revolute => "R",
            JointKind::Prismatic => "P",
        })
        .collect();
    // The robot's name comes from the user's file: plain text, escaped per format.
    let title = Prose::trusted("Dynamic model: ")
        .then(Prose::plain(&model.name))
        .then(Prose::trusted(&format!(" ({})", kinds.concat())));
    let symbols: Vec<String> = model
        .symbols()
        .iter()
        .filter_map(|s| {
            Expr::try_param(s)
                .ok()
                .map(|e| format!("${}$", e.to_latex()))
        })
        .collect();
    let style = pr.nt.coefficients;
    let statement = format!(
        "Derive the Lagrangian dynamic model $M(q)\\ddot q + c(q,\\dot q) + g(q) = u$ of this {n}-joint serial chain from its kinetic and potential energy, with exact symbolic expressions.{}",
        if symbols.is_empty() {
            " All its parameters are numbers.".to_owned()
        } else if matches!(style, Coefficients::Decimal { .. }) {
            // `--numeric`: the symbols were replaced by the file's values.
            format!(
                " Its parameters {} take the numbers of the file's values table.",
                symbols.join(", ")
            )
        } else {
            format!(" Its parameters are {}.", symbols.join(", "))
        }
    );
    let mut p = Page::new(
        &format!("derive-{}", model.name),
        title,
        Prose::trusted(&statement),
    );
    p.checks = verification.checks.clone();

    setup::setup(&mut p, model, d, pr);
    links::links(&mut p, d, model.base_rotation.as_ref(), pr);
    inertia::inertia(&mut p, d, &checks, pr);
    gravity::gravity(&mut p, d, &checks, pr);
    euler_lagrange::euler_lagrange(&mut p, d, &checks, pr);
    christoffel::christoffel(&mut p, d, &checks, pr);
    factorization::factorization(&mut p, d, &checks, pr);
    model::full_model(&mut p, d, &checks, pr);
    energy::energy(&mut p, &checks);
    structure::structure(&mut p, model, d, &checks, pr);

    // Every check has a place; should a branch above not print the step of its place,
    // the check is still shown rather than silently dropped.
    let shown: Vec<CheckId> = p.shown_checks().collect();
    let unshown: Vec<CheckId> = p
        .checks
        .iter()
        .map(|c| c.id)
        .filter(|id| !shown.contains(id))
        .collect();
    if !unshown.is_empty() {
        p.section("Further checks", None);
        p.step_checked_by(
            crate::page::Display::tex("M(q)\\ddot q + c(q,\\dot q) + g(q) = u"),
            "Identities of the model verified for this robot whose quantities are not printed above.",
            unshown,
        );
    }

    let v = verification;
    // Said once, at the top: how the numbers of a numeric page are printed.
    if let Coefficients::Decimal { digits } = style {
        let how = if p.rounded() {
            format!(
                " Its coefficients are printed as decimals, like the file's values: exactly when they have at most {digits} significant digits, otherwise rounded to {digits} (a relative error of at most $5 \\cdot 10^{{{}}}$), and a formula showing a rounded number is written with $\\approx$. The derivation and every check use the exact values.",
                -(digits as i64)
            )
        } else {
            " Its coefficients are printed as decimals, like the file's values, and all of them exactly.".to_owned()
        };
        p.statement = Prose::trusted(&format!("{statement}{how}"));
    }
    p.note = Some(Prose::trusted(&format!(
        "Exact checks compare normal forms of the symbolic algebra; numeric checks evaluate the formulas at {} random configurations and velocities with random parameter values (seed {}) and compare them with the numeric algorithms.",
        v.points, v.seed
    )));
    p
}

/// Whether `e` depends on no joint variable.
fn joint_deps_empty(e: &Expr) -> bool {
    crate::lagrange::verify::joint_dependencies(e).is_empty()
}
