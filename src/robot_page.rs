//! The page that teaches a robot's derived model: the setup, the link energies, M(q),
//! U and g, the Christoffel symbols, the factorizations and the answers to Q1–Q5, each
//! step shown with the checks of [`crate::lagrange::verify`] that cover it.

use std::collections::BTreeMap;

use nalgebra::{DMatrix, Vector3};

use crate::lagrange::{DeriveError, DeriveOptions, Derived, SymbolicData, Verification, facts};
use crate::number::{self, Coefficients};
use crate::page::{Block, CheckId, Display, LagrangeCheck, Page, Prose, tex};
use crate::robot::{DhConvention, JointFrame, JointKind, Model, Param};
use crate::symbolic::{Expr, ExprMap};

use crate::page::layout;
use tex::equation;

/// Longest expression (in LaTeX characters) printed in full; a longer one is replaced
/// by its term count (the JSON output always has everything).
const MAX_PRINT: usize = 6000;

/// Most Christoffel symbols listed for one joint.
const MAX_LISTED: usize = 40;

thread_local! {
    /// The LaTeX names of the joint variables of the page being built (see
    /// [`joint_names`]); empty outside [`page`].
    static JOINT_NAMES: std::cell::RefCell<Vec<Option<String>>> = const { std::cell::RefCell::new(Vec::new()) };
    /// The number style of the page being built (see [`number_style`]).
    static STYLE: std::cell::Cell<Coefficients> = const { std::cell::Cell::new(Coefficients::Exact) };
}

/// Sets the joint names for the page being built and clears them when dropped.
struct NamesGuard;

impl NamesGuard {
    /// Sets the joint names and number style of the page and opens its LaTeX memo
    /// ([`TEX_MEMO`]) with the values of `memo`, printed with the same names and style.
    fn set(names: Vec<Option<String>>, style: Coefficients, memo: ExprMap<String>) -> NamesGuard {
        JOINT_NAMES.with(|n| *n.borrow_mut() = names);
        STYLE.with(|s| s.set(style));
        TEX_MEMO.with(|m| *m.borrow_mut() = Some(memo));
        NamesGuard
    }

    /// Takes the LaTeX memo out (values printed afterwards are not memoized).
    fn take_memo(&self) -> Option<ExprMap<String>> {
        TEX_MEMO.with(|m| m.borrow_mut().take())
    }
}

impl Drop for NamesGuard {
    fn drop(&mut self) {
        JOINT_NAMES.with(|n| n.borrow_mut().clear());
        STYLE.with(|s| s.set(Coefficients::Exact));
        TEX_MEMO.with(|m| *m.borrow_mut() = None);
    }
}

thread_local! {
    /// [`tex`] of each value printed on the page being built (the joint names are fixed
    /// for the page): the length tests of the layout ([`shorter_than`]) and the printing
    /// of the same entry (M in M, Ṁ, S and the Euler–Lagrange steps) print it once.
    static TEX_MEMO: std::cell::RefCell<Option<ExprMap<String>>> =
        const { std::cell::RefCell::new(None) };
}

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
            mark: true,
        }
    } else {
        Coefficients::Exact
    }
}

/// Writes the relation of every rounded coefficient (marked by the printer with
/// [`number::ROUNDED_MARK`]) as `\approx`: the nearest `=` before it at brace depth 0
/// (in an earlier row of the same display for the continuation rows of a long sum),
/// or after it when there is none (the model in matrix form, `… = u`). Removes the
/// marks; `true` when there was one.
fn approx_rows(rows: &mut [String]) -> bool {
    const SEP: char = '\u{E001}';
    if !rows.iter().any(|r| r.contains(number::ROUNDED_MARK)) {
        return false;
    }
    let joined: Vec<char> = rows.join(&SEP.to_string()).chars().collect();
    // Relations `=` at brace depth 0.
    let mut depth = 0i32;
    let mut eqs = Vec::new();
    for (k, &c) in joined.iter().enumerate() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            '=' if depth == 0 => eqs.push(k),
            _ => {}
        }
    }
    let mut approx = vec![false; joined.len()];
    for (k, &c) in joined.iter().enumerate() {
        if c == number::ROUNDED_MARK {
            let before = eqs.iter().rev().find(|&&e| e < k);
            let after = eqs.iter().find(|&&e| e > k);
            if let Some(&e) = before.or(after) {
                approx[e] = true;
            }
        }
    }
    let mut out = String::with_capacity(joined.len() + 16);
    for (k, &c) in joined.iter().enumerate() {
        match c {
            number::ROUNDED_MARK => {}
            '=' if approx[k] => out.push_str("\\approx"),
            c => out.push(c),
        }
    }
    for (r, new) in rows.iter_mut().zip(out.split(SEP)) {
        *r = new.to_owned();
    }
    true
}

/// [`approx_rows`] for the formulas of a prose; `true` when one was rounded.
fn approx_prose(p: &mut Prose) -> bool {
    let mut any = false;
    for part in &mut p.0 {
        if let crate::page::Inline::Math(m) = part {
            let mut one = [std::mem::take(m)];
            any |= approx_rows(&mut one);
            *m = std::mem::take(&mut one[0]);
        }
    }
    any
}

/// [`approx_rows`] for every formula of the page; `true` when one was rounded.
fn approx_page(p: &mut Page) -> bool {
    let mut any = approx_prose(&mut p.statement);
    for c in &mut p.checks {
        any |= approx_prose(&mut c.what);
    }
    for s in &mut p.sections {
        if let Some(intro) = &mut s.intro {
            any |= approx_prose(intro);
        }
        for b in &mut s.blocks {
            match b {
                Block::Step { step } => {
                    any |= approx_rows(&mut step.math.rows);
                    any |= approx_prose(&mut step.why);
                }
                Block::Math { math } => any |= approx_rows(&mut math.rows),
                Block::Prose { text } => any |= approx_prose(text),
                Block::List { items } => {
                    for i in items {
                        any |= approx_prose(i);
                    }
                }
                Block::Table { .. } | Block::Answer { .. } | Block::Verified { .. } => {}
            }
        }
    }
    any
}

const GREEK: &[&str] = &[
    "alpha", "beta", "gamma", "delta", "epsilon", "eta", "theta", "iota", "kappa", "lambda", "mu",
    "nu", "xi", "rho", "sigma", "tau", "phi", "chi", "psi", "omega",
];

/// The joint variables a robot file names: a joint whose `name` is a Greek letter,
/// optionally followed by digits (`theta`, `phi2`), is written with that letter on the
/// page (`\theta`, `\phi_2`) instead of `q_i`. Other names are labels.
pub fn joint_names(model: &Model) -> Vec<Option<String>> {
    model
        .joints
        .iter()
        .map(|j| {
            let letters: String = j
                .name
                .chars()
                .take_while(|c| c.is_ascii_alphabetic())
                .collect();
            let digits = &j.name[letters.len()..];
            (GREEK.contains(&letters.as_str()) && digits.chars().all(|c| c.is_ascii_digit())).then(
                || {
                    if digits.is_empty() {
                        format!("\\{letters}")
                    } else {
                        format!("\\{letters}_{{{digits}}}")
                    }
                },
            )
        })
        .collect()
}

/// Writes the joint variables that dynbook's own labels name `q_i` with their names.
fn rename_joints(latex: &str, names: &[Option<String>]) -> String {
    let mut out = latex.to_owned();
    for (k, name) in names.iter().enumerate() {
        let Some(name) = name else { continue };
        let i = k + 1;
        for (from, to) in [
            (format!("\\ddot q_{i}"), format!("\\ddot{{{name}}}")),
            (format!("\\ddot q_{{{i}}}"), format!("\\ddot{{{name}}}")),
            (format!("\\dot q_{i}"), format!("\\dot{{{name}}}")),
            (format!("\\dot q_{{{i}}}"), format!("\\dot{{{name}}}")),
            (format!("q_{{{i}}}"), name.clone()),
        ] {
            out = out.replace(&from, &to);
        }
        // `q_1` but not `q_12`.
        let pat = format!("q_{i}");
        let mut res = String::with_capacity(out.len());
        let mut rest = out.as_str();
        while let Some(at) = rest.find(&pat) {
            let after = &rest[at + pat.len()..];
            res.push_str(&rest[..at]);
            if after.starts_with(|c: char| c.is_ascii_digit()) {
                res.push_str(&pat);
            } else {
                res.push_str(name);
            }
            rest = after;
        }
        res.push_str(rest);
        out = res;
    }
    out
}

fn rename_prose(p: &mut Prose, names: &[Option<String>]) {
    for part in &mut p.0 {
        if let crate::page::Inline::Math(m) = part {
            *m = rename_joints(m, names);
        }
    }
}

/// Applies the joint names to every formula of the page.
fn rename_page(p: &mut Page, names: &[Option<String>]) {
    if names.iter().all(Option::is_none) {
        return;
    }
    rename_prose(&mut p.statement, names);
    for c in &mut p.checks {
        rename_prose(&mut c.what, names);
    }
    for s in &mut p.sections {
        if let Some(intro) = &mut s.intro {
            rename_prose(intro, names);
        }
        for b in &mut s.blocks {
            match b {
                Block::Step { step } => {
                    for r in &mut step.math.rows {
                        *r = rename_joints(r, names);
                    }
                    rename_prose(&mut step.why, names);
                }
                Block::Math { math } => {
                    for r in &mut math.rows {
                        *r = rename_joints(r, names);
                    }
                }
                Block::Prose { text } => rename_prose(text, names),
                _ => {}
            }
        }
    }
}

fn tex(e: &Expr) -> String {
    let Some(hash) = TEX_MEMO.with(|m| m.borrow().is_some().then(|| ExprMap::<String>::hash_of(e)))
    else {
        return tex_unmemoized(e);
    };
    if let Some(t) = TEX_MEMO.with(|m| m.borrow().as_ref().and_then(|m| m.get(hash, e).cloned())) {
        return t;
    }
    let t = tex_unmemoized(e);
    TEX_MEMO.with(|m| {
        if let Some(m) = m.borrow_mut().as_mut() {
            m.insert(hash, e.clone(), t.clone());
        }
    });
    t
}

fn tex_unmemoized(e: &Expr) -> String {
    // Past MAX_PRINT bytes the page shows a placeholder: the printer stops there.
    let t = JOINT_NAMES.with(|n| {
        let n = n.borrow();
        match STYLE.with(|s| s.get()) {
            Coefficients::Exact if n.iter().all(Option::is_none) => e.to_latex_within(MAX_PRINT),
            Coefficients::Exact => e.to_latex_named_within(&n, MAX_PRINT),
            style => e.to_latex_styled_within(&n, style, MAX_PRINT),
        }
    });
    t.unwrap_or_else(|| tex::too_long(e.n_terms()))
}

/// A matrix of expressions as a `pmatrix`.
fn matrix(m: &DMatrix<Expr>) -> String {
    tex::pmatrix(m.nrows(), m.ncols(), |r, c| tex(&m[(r, c)]))
}

fn column(v: &[Expr]) -> String {
    tex::pmatrix(v.len(), 1, |r, _| tex(&v[r]))
}

fn vec3(v: &Vector3<Expr>) -> Vec<Expr> {
    v.iter().cloned().collect()
}

/// Whether `Σ weight · (length of the LaTeX of every entry)` over `parts` is below
/// `limit`: the layout's test for printing matrices whole. It stops at the entry that
/// reaches the limit, so the matrices of a large robot that the page does not print
/// (S, Ṁ, S_v, S′ of the PUMA) are not printed just to be measured.
fn shorter_than(parts: &[(usize, &DMatrix<Expr>)], limit: usize) -> bool {
    let mut len = 0usize;
    for (weight, m) in parts {
        for e in m.iter() {
            len = len.saturating_add(weight.saturating_mul(tex(e).len()));
            if len >= limit {
                return false;
            }
        }
    }
    true
}

fn param_tex(p: &Param) -> String {
    match p {
        Param::Number { text, .. } => text.clone(),
        Param::Pi { num, den } => tex::pi_multiple(*num, *den),
        Param::Symbol { name, negated } => {
            let t = Expr::try_param(name)
                .map(|e| e.to_latex())
                // The loader accepts only valid symbol names; should one get here
                // anyway, it is printed as escaped text, never as raw LaTeX.
                .unwrap_or_else(|_| tex::text(name));
            if *negated { format!("-{t}") } else { t }
        }
    }
}

fn with_var(p: &Param, var: &str) -> String {
    let t = param_tex(p);
    if t == "0" {
        var.to_owned()
    } else if t.starts_with('-') {
        format!("{var} {t}")
    } else {
        format!("{var} + {t}")
    }
}

/// The steps of the page that show checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place {
    KineticEnergy,
    InertiaMatrix,
    Gravity,
    Christoffel,
    VelocityTerms,
    Factorization,
    MDot,
    Skew,
    AltNotSkew,
    AltC,
    NonConservative,
    Q1,
    LastDiagonal,
    Q2,
    EulerLagrange,
    JacobianForm,
    VectorForm,
    AltEnergy,
    Energy,
}

/// Where each check of the derivation is shown: where the quantity it covers is
/// printed (a check of a whole matrix once, beside the matrix). The `match` is
/// exhaustive, so a new check must be given a place.
fn place(c: LagrangeCheck) -> Place {
    use LagrangeCheck as L;
    match c {
        L::KineticEnergy => Place::KineticEnergy,
        L::MSymmetric | L::NumericM | L::PositiveDefinite => Place::InertiaMatrix,
        L::NumericG => Place::Gravity,
        L::ChristoffelSymmetric | L::NumericChristoffel => Place::Christoffel,
        L::NumericC => Place::VelocityTerms,
        L::CEqualsSQd => Place::Factorization,
        L::MDot | L::NumericMDot => Place::MDot,
        L::Skew => Place::Skew,
        L::AltNotSkew => Place::AltNotSkew,
        L::EulerLagrange => Place::EulerLagrange,
        L::JacobianForm => Place::JacobianForm,
        L::VectorCEqualsSQd => Place::VectorForm,
        L::AltEnergy => Place::AltEnergy,
        L::EnergyRate => Place::Energy,
        L::AltCEqualsSQd => Place::AltC,
        L::NumericU => Place::NonConservative,
        L::MIndependentOfQ1 => Place::Q1,
        L::MNNConstant => Place::LastDiagonal,
        L::CiiiZero => Place::Q2,
    }
}

struct Checks {
    ids: Vec<LagrangeCheck>,
}

impl Checks {
    /// The checks shown at `p`, in the order they were made.
    fn at(&self, p: Place) -> Vec<CheckId> {
        self.ids
            .iter()
            .filter(|c| place(**c) == p)
            .map(|c| CheckId::Lagrange(*c))
            .collect()
    }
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
/// model's checks run, with the LaTeX of every value it prints.
#[derive(Default)]
pub struct Prepared {
    /// The page, built for the checks the verification is expected to report
    /// ([`crate::lagrange::planned_checks`]), with placeholders for their records.
    page: Option<Page>,
    planned: Vec<CheckId>,
    points: usize,
    seed: u64,
    memo: ExprMap<String>,
}

/// Builds the page of `model` with the (not yet verified) data `d`, for
/// [`page_prepared`]: for the checks that a verification at `points` points with
/// `seed` reports when every check passes, with placeholder records.
///
/// Nothing of a page but its check records and their places depends on the
/// verification: the printed form of a value depends only on the value, the joint
/// names and the number style, fixed by `model` and `d`. So when the verification
/// reports the planned checks, the prepared page with the real records is the page;
/// otherwise the page is built again, with the LaTeX printed here.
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
    let mut memo = None;
    let page = crate::symbolic::DisplayTree::with_memo(|| {
        page_of(model, d, &verification, ExprMap::new(), Some(&mut memo))
    });
    Prepared {
        page: Some(page),
        planned,
        points,
        seed,
        memo: memo.unwrap_or_default(),
    }
}

/// [`page`], from the page (or at least the LaTeX) in `prepared`.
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
    {
        // The records as the page writes them: joints renamed, rounded numbers marked
        // (a record with a rounded number would change the page's statement: build
        // the page again then).
        let names = joint_names(model);
        let mut records = v.checks.clone();
        let mut rounded = false;
        for c in &mut records {
            if names.iter().any(Option::is_some) {
                rename_prose(&mut c.what, &names);
            }
            rounded |= approx_prose(&mut c.what);
        }
        if !rounded && page.checks.len() >= records.len() {
            // The page's own (local) checks follow the verification's.
            page.checks.splice(0..records.len(), records);
            return (page, true);
        }
    }
    // One display pass per distinct value: the page shows the same entries in M, Ṁ,
    // S and the Euler–Lagrange steps.
    let page = crate::symbolic::DisplayTree::with_memo(|| {
        page_of(
            model,
            &derived.data,
            &derived.verification,
            prepared.memo,
            None,
        )
    });
    (page, false)
}

/// The page; `keep` receives the LaTeX memo of the page when it is built.
fn page_of(
    model: &Model,
    d: &SymbolicData,
    verification: &Verification,
    memo: ExprMap<String>,
    keep: Option<&mut Option<ExprMap<String>>>,
) -> Page {
    let names = joint_names(model);
    let style = number_style(d);
    let guard = NamesGuard::set(names.clone(), style, memo);
    let page = page_unmemoized(model, d, verification, &names, style);
    if let Some(keep) = keep {
        *keep = guard.take_memo();
    }
    page
}

fn page_unmemoized(
    model: &Model,
    d: &SymbolicData,
    verification: &Verification,
    names: &[Option<String>],
    style: Coefficients,
) -> Page {
    let n = d.n;
    let checks = Checks {
        ids: verification
            .checks
            .iter()
            .filter_map(|c| match c.id {
                CheckId::Lagrange(l) => Some(l),
                CheckId::Local(_) => None,
            })
            .collect(),
    };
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
    let statement_text = statement;
    p.checks = verification.checks.clone();

    setup(&mut p, model, d);
    links(&mut p, d, model.base_rotation.as_ref());
    inertia(&mut p, d, &checks);
    gravity(&mut p, d, &checks);
    euler_lagrange(&mut p, d, &checks);
    christoffel(&mut p, d, &checks);
    factorization(&mut p, d, &checks);
    full_model(&mut p, model, d, &checks);
    energy(&mut p, &checks);
    structure(&mut p, model, d, &checks);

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
            "M(q)\\ddot q + c(q,\\dot q) + g(q) = u",
            "Identities of the model verified for this robot whose quantities are not printed above.",
            unshown,
        );
    }

    rename_page(&mut p, names);
    let rounded = approx_page(&mut p);
    let v = verification;
    // Said once, at the top: how the numbers of a numeric page are printed.
    if let Coefficients::Decimal { digits, .. } = style {
        let how = if rounded {
            format!(
                " Its coefficients are printed as decimals, like the file's values: exactly when they have at most {digits} significant digits, otherwise rounded to {digits} (a relative error of at most $5 \\cdot 10^{{{}}}$), and a formula showing a rounded number is written with $\\approx$. The derivation and every check use the exact values.",
                -(digits as i64)
            )
        } else {
            " Its coefficients are printed as decimals, like the file's values, and all of them exactly.".to_owned()
        };
        p.statement = Prose::trusted(&format!("{statement_text}{how}"));
    }
    p.note = Some(Prose::trusted(&format!(
        "Exact checks compare normal forms of the symbolic algebra; numeric checks evaluate the formulas at {} random configurations and velocities with random parameter values (seed {}) and compare them with the numeric algorithms.",
        v.points, v.seed
    )));
    p
}

fn setup(p: &mut Page, model: &Model, d: &SymbolicData) {
    let n = d.n;
    let conv = match model.convention {
        DhConvention::Standard => "standard",
        DhConvention::Modified => "modified",
    };
    p.section(
        "Setup",
        Some(&format!(
            "The joint variables are $q = ({})^T$; the frames follow the {conv} Denavit–Hartenberg convention, and every vector below is expressed in the base frame $RF_0$ unless said otherwise.",
            if n <= 3 {
                (1..=n).map(|i| format!("q_{i}")).collect::<Vec<_>>().join(", ")
            } else {
                format!("q_1, \\dots, q_{n}")
            }
        )),
    );
    let mut rows = Vec::new();
    for (k, j) in model.joints.iter().enumerate() {
        let i = k + 1;
        let var = format!("q_{i}");
        if let JointFrame::Dh(r) = &j.frame {
            let (d_col, theta_col) = match j.kind {
                JointKind::Revolute => (param_tex(&r.d), with_var(&r.theta, &var)),
                JointKind::Prismatic => (with_var(&r.d, &var), param_tex(&r.theta)),
            };
            let kind = match j.kind {
                JointKind::Revolute => "R",
                JointKind::Prismatic => "P",
            };
            rows.push(format!(
                "{i} & \\mathrm{{{kind}}} & {} & {} & {} & {} \\\\",
                param_tex(&r.a),
                param_tex(&r.alpha),
                d_col,
                theta_col
            ));
        }
    }
    p.step(
        format!(
            "\\begin{{array}}{{cc|cccc}} i & \\text{{joint}} & {} & d_i & \\theta_i \\\\ \\hline {} \\end{{array}}",
            match model.convention {
                // Modified DH: a and α of row i belong to the axis of joint i − 1.
                DhConvention::Modified => "a_{i-1} & \\alpha_{i-1}",
                DhConvention::Standard => "a_i & \\alpha_i",
            },
            rows.join(" ")
        ),
        "The DH table: each revolute joint adds its variable to $\\theta_i$, each prismatic joint to $d_i$.",
    );
    let g: Vec<Expr> = d.gravity_written.iter().cloned().collect();
    p.step(
        format!("g = {}", column(&g)),
        if g.iter().all(Expr::is_zero) {
            "The robot moves in a horizontal plane (or gravity is ignored): the potential energy is constant."
        } else {
            "The gravity acceleration vector in the base frame."
        },
    );
}

fn links(p: &mut Page, d: &SymbolicData, base: Option<&[[i8; 3]; 3]>) {
    let intro = "For each link, the position of its centre of mass follows from the product of the homogeneous transforms $^0A_1 \\cdots {}^{i-1}A_i$ applied to its constant position in $RF_i$; its velocity is $v_{ci} = J_{Li}(q)\\dot q$ and its angular velocity $\\omega_i = J_{Ai}(q)\\dot q$. The König theorem then gives $T_i = \\frac12 m_i v_{ci}^T v_{ci} + \\frac12 \\omega_i^T I_{ci}\\,\\omega_i$, with $\\omega_i$ and $I_{ci}$ in the same frame (the link frame, where $I_{ci}$ is constant).";
    let intro = match base {
        Some(r) => format!(
            "{intro} The robot file places the DH base frame with a constant rotation, $R_{{\\mathrm{{base}}}} = {}$: every vector below, and gravity, is expressed in the frame the figure draws (called frame 0 on this page), so ${{}}^0R_i = R_{{\\mathrm{{base}}}}\\,{{}}^{{0}}R_i^{{\\mathrm{{DH}}}}$. The dynamic model does not change: $M$, $c$ and $g$ are the same in any fixed frame.",
            tex::pmatrix(3, 3, |i, j| r[i][j].to_string())
        ),
        None => intro.to_owned(),
    };
    p.section("Kinetic energy of each link", Some(intro.as_str()));
    for (k, l) in d.links.iter().enumerate() {
        let i = k + 1;
        p.step(
            format!("r_{{0,c{i}}} = {}", column(&vec3(&l.r_c))),
            format!("Position of the centre of mass of link {i}."),
        );
        let jl = tex::pmatrix(3, d.n, |r, c| tex(&l.j_l[(r, c)]));
        let ja = tex::pmatrix(3, d.n, |r, c| tex(&l.j_a[(r, c)]));
        if d.n <= 3 && jl.len() + ja.len() < 600 {
            p.step(
                format!("J_{{L{i}}}(q) = {jl}, \\qquad J_{{A{i}}}(q) = {ja}"),
                format!(
                    "The partial Jacobians of link {i}: column $j$ is the velocity of the centre of mass (and the angular velocity) when only joint $j$ moves at unit speed{}.",
                    if i < d.n {
                        format!(", so the columns of the joints after {i} are zero")
                    } else {
                        String::new()
                    }
                ),
            );
        }
        p.step(
            format!(
                "v_{{c{i}}} = J_{{L{i}}}\\dot q = {}, \\qquad \\omega_{i} = J_{{A{i}}}\\dot q = {}",
                column(&vec3(&l.v_c)),
                column(&vec3(&l.omega))
            ),
            format!(
                "Linear and angular velocity of link {i}: only the joints up to {i} contribute."
            ),
        );
        let local = column(&vec3(&l.omega_local));
        let inertia = tex::pmatrix(3, 3, |r, c| tex(&l.inertia[(r, c)]));
        if local.len() + inertia.len() < 600 {
            p.step(
                format!("{{}}^{i}\\omega_{i} = {{}}^0R_{i}^T\\,\\omega_{i} = {local}, \\qquad {{}}^{i}I_{{c{i}}} = {inertia}"),
                format!("The angular velocity expressed in the frame of link {i}, where its inertia matrix about the centre of mass is constant."),
            );
        }
        p.step(
            equation(&format!("T_{i}"), &tex(&l.kinetic)),
            format!(
                "Kinetic energy of link {i} by König (angular velocity taken in the link frame)."
            ),
        );
    }
    for (k, r) in d.rotor_kinetic.iter().enumerate() {
        if !r.is_zero() {
            p.step(
                equation(&format!("T_{{m{}}}", k + 1), &tex(r)),
                format!("The rotor of motor {} spins at $n_r \\dot q_{}$ and adds $\\frac12 I_m n_r^2 \\dot q_{}^2$ (its gyroscopic coupling is neglected).", k + 1, k + 1, k + 1),
            );
        }
    }
}

fn inertia(p: &mut Page, d: &SymbolicData, checks: &Checks) {
    let n = d.n;
    p.section(
        "The inertia matrix",
        Some("Adding the link energies gives a quadratic form in the velocities, $T = \\frac12 \\dot q^T M(q)\\dot q = \\frac12 \\sum_{i,j} m_{ij}(q)\\dot q_i \\dot q_j$; its coefficients are $m_{kj} = \\partial^2 T / \\partial \\dot q_k \\partial \\dot q_j$."),
    );
    p.step_checked_by(
        equation("T", &tex(&d.t)),
        "The total kinetic energy.",
        checks.at(Place::KineticEnergy),
    );
    p.step_checked_by(
        "T = \\frac12 \\dot q^T \\left(\\sum_{i=1}^N m_i J_{Li}^T(q) J_{Li}(q) + J_{Ai}^T(q)\\,{}^0R_i(q)\\,{}^iI_{ci}\\,{}^0R_i^T(q)\\,J_{Ai}(q)\\right)\\dot q",
        "Substituting the velocities into König's formula for each link: the matrix in parentheses is $M(q)$, built from the Jacobians above (plus $I_m n_r^2$ on the diagonal for each rotor).",
        checks.at(Place::JacobianForm),
    );
    for k in 0..n {
        for j in k..n {
            p.step(
                equation(&format!("m_{{{}{}}}", k + 1, j + 1), &tex(&d.m[(k, j)])),
                if k == j {
                    format!("Inertia seen at joint {} when it accelerates.", k + 1)
                } else {
                    format!("Inertia seen at joint {} when joint {} accelerates (and, by symmetry, the other way round).", k + 1, j + 1)
                },
            );
        }
    }
    if shorter_than(&[(1, &d.m)], 600) {
        p.step_checked_by(
            format!("M(q) = {}", matrix(&d.m)),
            "The robot inertia matrix: symmetric for every $q$ (an exact identity) and positive definite, as it must be since $T > 0$ for $\\dot q \\ne 0$ (checked numerically at the verification points).",
            checks.at(Place::InertiaMatrix),
        );
    } else {
        p.step_checked_by(
            "M(q) = M^T(q) \\succ 0",
            "The robot inertia matrix is symmetric for every $q$ (an exact identity) and positive definite, as it must be since $T > 0$ for $\\dot q \\ne 0$ (checked numerically at the verification points).",
            checks.at(Place::InertiaMatrix),
        );
    }
}

fn gravity(p: &mut Page, d: &SymbolicData, checks: &Checks) {
    let n = d.n;
    p.section(
        "Potential energy and gravity terms",
        Some("Gravity is the only potential: $U = \\sum_i U_i$ with $U_i = -m_i\\, g^T r_{0,ci}$, and $g(q) = (\\partial U / \\partial q)^T$."),
    );
    p.step(
        equation("U", &tex(&d.u)),
        "The potential energy (up to a constant).",
    );
    let g: Vec<Expr> = d.g.iter().cloned().collect();
    let short: usize = g.iter().map(|e| tex(e).len()).sum();
    if short < 300 {
        p.step_checked_by(
            format!("g(q) = {}", column(&g)),
            "Gradient of $U$.",
            checks.at(Place::Gravity),
        );
    } else {
        // The check covers the whole vector: shown once, under its last entry.
        for k in 0..n {
            p.step_checked_by(
                equation(&format!("g_{}", k + 1), &tex(&d.g[k])),
                format!("$g_{} = \\partial U / \\partial q_{}$.", k + 1, k + 1),
                if k + 1 == n {
                    checks.at(Place::Gravity)
                } else {
                    Vec::new()
                },
            );
        }
    }
}

fn christoffel(p: &mut Page, d: &SymbolicData, checks: &Checks) {
    let n = d.n;
    p.section(
        "Christoffel symbols and the velocity terms",
        Some("The Euler–Lagrange equations give $c_k(q,\\dot q) = \\dot q^T C_k(q)\\dot q$ with $C_k = \\frac12 \\left( \\frac{\\partial M_k}{\\partial q} + \\left(\\frac{\\partial M_k}{\\partial q}\\right)^T - \\frac{\\partial M}{\\partial q_k} \\right)$, where $M_k$ is the $k$-th column of $M$; entry $(i,j)$ of $C_k$ is the Christoffel symbol $c_{kij} = \\frac12\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)$."),
    );
    for k in 0..n {
        let ck = &d.christoffel[k];
        // The checks cover every C_k: shown once, beside the last one.
        let check = if k + 1 == n {
            checks.at(Place::Christoffel)
        } else {
            Vec::new()
        };
        if ck.iter().all(Expr::is_zero) {
            p.step_checked_by(
                format!("C_{} = 0", k + 1),
                format!("No velocity term acts on joint {}.", k + 1),
                check,
            );
        } else if shorter_than(&[(1, ck)], 500) {
            // The notes' construction: the Jacobian of the k-th column of M, its
            // transpose and the derivative of M along q_k, when they fit on a line.
            let dmk = DMatrix::from_fn(n, n, |i, j| d.dm[j][(i, k)].clone());
            if n <= 3 && shorter_than(&[(2, &dmk), (1, &d.dm[k])], 500) {
                p.step(
                    format!(
                        "\\frac{{\\partial M_{k1}}}{{\\partial q}} = {a}, \\qquad \\left(\\frac{{\\partial M_{k1}}}{{\\partial q}}\\right)^T = {at}, \\qquad \\frac{{\\partial M}}{{\\partial q_{k1}}} = {b}",
                        k1 = k + 1,
                        a = matrix(&dmk),
                        at = matrix(&dmk.transpose()),
                        b = matrix(&d.dm[k])
                    ),
                    format!(
                        "Column $j$ of $\\partial M_{k1}/\\partial q$ is the derivative of column {k1} of $M$ with respect to $q_j$; $\\partial M/\\partial q_{k1}$ differentiates every entry of $M$ with respect to $q_{k1}$.",
                        k1 = k + 1
                    ),
                );
            }
            p.step_checked_by(
                format!("C_{} = {}", k + 1, matrix(ck)),
                format!("Christoffel matrix of joint {}; it is symmetric.", k + 1),
                check,
            );
        } else {
            let nonzero: Vec<(usize, usize)> = (0..n)
                .flat_map(|i| (i..n).map(move |j| (i, j)))
                .filter(|&(i, j)| !ck[(i, j)].is_zero())
                .collect();
            let mut entries: Vec<String> = nonzero
                .iter()
                .take(MAX_LISTED)
                .map(|&(i, j)| format!("c_{{{},{}{}}} = {}", k + 1, i + 1, j + 1, tex(&ck[(i, j)])))
                .collect();
            if nonzero.len() > MAX_LISTED {
                entries.push(tex::text(&format!(
                    "and {} more",
                    nonzero.len() - MAX_LISTED
                )));
            }
            p.step_checked_by(
                Display::aligned(entries),
                format!("The non-zero Christoffel symbols $c_{{{},ij}}$, $i \\le j$ (the others follow by symmetry).", k + 1),
                check,
            );
        }
    }
    for k in 0..n {
        p.step_checked_by(
            equation(&format!("c_{}(q,\\dot q)", k + 1), &tex(&d.c[k])),
            format!(
                "Centrifugal and Coriolis terms at joint {}: $c_{}(q,\\dot q) = \\dot q^T C_{}(q) \\dot q$.",
                k + 1,
                k + 1,
                k + 1
            ),
            if k + 1 == n {
                checks.at(Place::VelocityTerms)
            } else {
                Vec::new()
            },
        );
    }
}

/// Lagrange's equations applied term by term, in the course notes' scalar form.
fn euler_lagrange(p: &mut Page, d: &SymbolicData, checks: &Checks) {
    let n = d.n;
    p.section(
        "The Euler–Lagrange equations",
        Some("With the Lagrangian $L = T - U$, the motion of each joint obeys $\\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} - \\frac{\\partial L}{\\partial q_k} = u_k$, $k = 1, \\dots, N$, where $u_k$ is the non-conservative generalized force (active or dissipative) that does work on the coordinate $q_k$."),
    );
    p.step(
        "L(q,\\dot q) = T(q,\\dot q) - U(q) = \\frac12 \\sum_{i,j} m_{ij}(q)\\,\\dot q_i \\dot q_j - U(q)",
        "The Lagrangian, with the kinetic energy written through the elements of $M$.",
    );
    p.step(
        Display::aligned(vec![
            "\\frac{\\partial L}{\\partial \\dot q_k} &= \\sum_j m_{kj}\\dot q_j \\quad\\Rightarrow\\quad \\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} = \\sum_j m_{kj}\\ddot q_j + \\sum_{i,j} \\frac{\\partial m_{kj}}{\\partial q_i}\\dot q_i \\dot q_j".to_owned(),
            "\\frac{\\partial L}{\\partial q_k} &= \\frac12 \\sum_{i,j}\\frac{\\partial m_{ij}}{\\partial q_k}\\dot q_i\\dot q_j - \\frac{\\partial U}{\\partial q_k}".to_owned(),
        ]),
        "$U$ does not depend on the velocities, and $M$ is symmetric; the time derivative acts on $m_{kj}(q(t))$ through the chain rule. The result is linear in the accelerations, quadratic in the velocities and nonlinear in the configuration.",
    );
    let short = n <= 3
        && d.euler_lagrange.iter().all(|el| {
            tex(&el.dl_dqd).len() + tex(&el.ddt_dl_dqd).len() + tex(&el.dl_dq).len() < 900
        });
    if short {
        for (k, el) in d.euler_lagrange.iter().enumerate() {
            let k1 = k + 1;
            p.step(
                equation(
                    &format!("\\frac{{\\partial L}}{{\\partial \\dot q_{k1}}}"),
                    &tex(&el.dl_dqd),
                ),
                format!("Joint {k1}: the generalized momentum, the derivative of $T$ with respect to $\\dot q_{k1}$."),
            );
            p.step(
                equation(
                    &format!("\\frac{{d}}{{dt}}\\frac{{\\partial L}}{{\\partial \\dot q_{k1}}}"),
                    &tex(&el.ddt_dl_dqd),
                ),
                "Its time derivative along the motion: every $q_i$ inside it varies with $\\dot q_i$, every $\\dot q_i$ with $\\ddot q_i$.",
            );
            p.step(
                equation(
                    &format!("\\frac{{\\partial L}}{{\\partial q_{k1}}}"),
                    &tex(&el.dl_dq),
                ),
                format!(
                    "The derivative of $L = T - U$ with respect to $q_{k1}$ at constant velocities."
                ),
            );
        }
    }
    p.step(
        "\\sum_j m_{kj}\\ddot q_j + \\sum_{i,j}\\left(\\frac{\\partial m_{kj}}{\\partial q_i} - \\frac12\\frac{\\partial m_{ij}}{\\partial q_k}\\right)\\dot q_i\\dot q_j + \\frac{\\partial U}{\\partial q_k} = u_k",
        "Subtracting the two gives the $k$-th dynamic equation.",
    );
    p.step(
        Display::aligned(vec![
            "\\sum_{i,j}\\frac{\\partial m_{kj}}{\\partial q_i}\\dot q_i\\dot q_j &= \\frac12\\sum_{i,j}\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j}\\right)\\dot q_i\\dot q_j".to_owned(),
            "\\Rightarrow\\quad c_k(q,\\dot q) &= \\sum_{i,j} c_{kij}\\,\\dot q_i\\dot q_j, \\quad c_{kij} = \\frac12\\left(\\frac{\\partial m_{kj}}{\\partial q_i} + \\frac{\\partial m_{ki}}{\\partial q_j} - \\frac{\\partial m_{ij}}{\\partial q_k}\\right)".to_owned(),
        ]),
        "The indices $i$ and $j$ of the double sum are mute: renaming one as the other does not change the sum, so it equals the average of the two orderings. With the $-\\frac12\\partial m_{ij}/\\partial q_k$ term this gives the Christoffel symbols of the first kind, symmetric in $i$ and $j$.",
    );
    let mut rows = Vec::new();
    if short {
        for (k, el) in d.euler_lagrange.iter().enumerate() {
            let lhs = &el.ddt_dl_dqd - &el.dl_dq;
            rows.push(format!("{} &= u_{}", tex(&lhs), k + 1));
        }
    }
    if rows.is_empty() || rows.iter().map(String::len).sum::<usize>() > 900 {
        p.step_checked_by(
            "\\underbrace{\\sum_j m_{kj}(q)\\ddot q_j}_{\\text{inertial}} + \\underbrace{\\sum_{i,j} c_{kij}(q)\\dot q_i\\dot q_j}_{\\text{centrifugal and Coriolis}} + \\underbrace{\\frac{\\partial U}{\\partial q_k}}_{g_k(q)} = u_k, \\qquad k = 1, \\dots, N",
            "The $k$-th equation in the notes' interpretation. For this robot the expansions of each term are long; the exact check below confirms that the equations computed directly from $T$ and $U$ equal the model assembled from $M$, the Christoffel symbols and $g$ in the next sections.",
            checks.at(Place::EulerLagrange),
        );
    } else {
        p.step_checked_by(
            Display::aligned(rows),
            "The equations of this robot, $\\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} - \\frac{\\partial L}{\\partial q_k} = u_k$; grouped as inertial, centrifugal and Coriolis, and gravity terms they are $\\sum_j m_{kj}\\ddot q_j + c_k(q,\\dot q) + g_k(q) = u_k$, with the entries of the next sections.",
            checks.at(Place::EulerLagrange),
        );
    }
}

/// The energy balance: Ė = q̇ᵀ u, derived from the model.
fn energy(p: &mut Page, checks: &Checks) {
    p.section(
        "Energy",
        Some("The total energy $E = T + U = \\frac12 \\dot q^T M(q)\\dot q + U(q)$ changes only through the work of the non-conservative forces."),
    );
    p.step_checked_by(
        "\\dot E = \\dot q^T M(q)\\ddot q + \\frac12 \\dot q^T \\dot M(q)\\dot q + \\frac{\\partial U}{\\partial q}\\dot q",
        "Differentiating $E$ along the motion, using the symmetry of $M$.",
        checks.at(Place::Energy),
    );
    p.step(
        Display::aligned(vec![
            "\\dot E &= \\dot q^T\\left(u - S(q,\\dot q)\\dot q - g(q)\\right) + \\frac12 \\dot q^T \\dot M \\dot q + \\dot q^T g(q)".to_owned(),
            "&= \\dot q^T u + \\frac12 \\dot q^T\\left(\\dot M - 2S\\right)\\dot q = \\dot q^T u".to_owned(),
        ]),
        "Substituting $M\\ddot q = u - S\\dot q - g$ from the model. Any factorization $c = S\\dot q$ can be used here, because the quadratic form $\\dot q^T(\\dot M - 2S)\\dot q$ vanishes for all of them. With $u = 0$ the energy is constant; in general its rate equals the power of the non-conservative forces.",
    );
}

fn factorization(p: &mut Page, d: &SymbolicData, checks: &Checks) {
    p.section(
        "Factorizations of c",
        Some("The velocity terms can be written $c(q,\\dot q) = S(q,\\dot q)\\dot q$. With the Christoffel symbols, $s_{kj} = \\sum_i c_{kij}\\dot q_i$, and then $\\dot M - 2S$ is skew-symmetric."),
    );
    let short = shorter_than(&[(1, &d.s), (1, &d.mdot)], 700);
    if short {
        p.step_checked_by(
            format!("S(q,\\dot q) = {}", matrix(&d.s)),
            "The factorization from the Christoffel symbols.",
            checks.at(Place::Factorization),
        );
        p.step_checked_by(format!("\\dot M(q) = {}", matrix(&d.mdot)), "The time derivative of the inertia matrix, $\\dot M = \\sum_i \\frac{\\partial M}{\\partial q_i}\\dot q_i$.", checks.at(Place::MDot));
        p.step_checked_by(
            format!("\\dot M - 2S = {}", matrix(&(&d.mdot - &d.s * Expr::int(2)))),
            "Entry by entry, $\\dot m_{kj} - 2 s_{kj} = \\sum_i \\left(\\frac{\\partial m_{ij}}{\\partial q_k} - \\frac{\\partial m_{ki}}{\\partial q_j}\\right)\\dot q_i$, which changes sign when $k$ and $j$ are swapped.",
            checks.at(Place::Skew),
        );
    } else {
        let mut all = checks.at(Place::Factorization);
        all.extend(checks.at(Place::MDot));
        all.extend(checks.at(Place::Skew));
        p.step_checked_by(
            "\\dot M - 2S = -(\\dot M - 2S)^T, \\qquad c = S\\dot q",
            "The factorization from the Christoffel symbols (entries too long to print).",
            all,
        );
    }
    let sv_text = if shorter_than(&[(1, &d.s_vector)], 700) {
        format!(" = {}", matrix(&d.s_vector))
    } else {
        String::new()
    };
    p.step_checked_by(
        format!("S_v(q,\\dot q) = \\sum_i \\left(\\frac{{\\partial M_i}}{{\\partial q}} - \\frac12\\left(\\frac{{\\partial M_i}}{{\\partial q}}\\right)^T\\right)\\dot q_i{sv_text}"),
        "The vector-format derivation of the notes' appendix writes $M = \\sum_i M_i e_i^T$ (its columns times the unit vectors), so that $\\frac{d}{dt}(M\\dot q) = M\\ddot q + \\sum_i \\frac{\\partial M_i}{\\partial q}\\dot q\\,\\dot q_i$ and $(\\partial L/\\partial q)^T$ has the velocity part $\\frac12\\sum_i (\\partial M_i/\\partial q)^T\\dot q_i\\,\\dot q$; collecting $\\dot q$ on the right gives this $S_v$, again with $c = S_v\\dot q$. Taking instead each row as $s_k^T = \\dot q^T C_k$ gives the Christoffel $S$ above.",
        checks.at(Place::VectorForm),
    );
    match &d.s_alt {
        Some(s_alt) => {
            let n_alt = &d.mdot - s_alt * Expr::int(2);
            if shorter_than(&[(1, s_alt), (1, &n_alt)], 700) {
                p.step_checked_by(
                    format!("S'(q,\\dot q) = {}, \\qquad \\dot M - 2S' = {}", matrix(s_alt), matrix(&n_alt)),
                    "Another factorization, read off the scalar form $c_k(q,\\dot q) = \\sum_{i,j}\\left(\\frac{\\partial m_{kj}}{\\partial q_i} - \\frac12\\frac{\\partial m_{ij}}{\\partial q_k}\\right)\\dot q_i\\dot q_j$ before the indices are symmetrized: it gives the same $c = S'\\dot q$, but $\\dot M - 2S'$ is not skew-symmetric. The factorization is not unique, and only the Christoffel one has the structural property.",
                    checks.at(Place::AltNotSkew),
                );
            } else {
                p.step_checked_by(
                    "c = S'\\dot q, \\qquad \\dot M - 2S' \\ne -(\\dot M - 2S')^T",
                    "Another factorization, from the scalar form before symmetrizing the indices, also reproduces $c$ but breaks the skew-symmetry (entries too long to print).",
                    checks.at(Place::AltNotSkew),
                );
            }
            p.step_checked_by(
                "c(q,\\dot q) = S'(q,\\dot q)\\,\\dot q",
                "Both factorizations reproduce the same velocity terms.",
                checks.at(Place::AltC),
            );
            p.step_checked_by(
                "\\dot q^T\\left(\\dot M - 2S'\\right)\\dot q = 0",
                "Yet the energy balance below still holds with $S'$: the quadratic form is taken with the same $\\dot q$ that appears inside $\\dot M$ and $S'$, a weaker property than skew-symmetry, which asks $x^T(\\dot M - 2S)x = 0$ for every $x$.",
                checks.at(Place::AltEnergy),
            );
        }
        None => p.step(
            "S = s_{11}(q,\\dot q) = c_1 / \\dot q_1",
            "With a single joint, $c = s\\,\\dot q$ determines $s$: the factorization is unique.",
        ),
    }
}

fn full_model(p: &mut Page, model: &Model, d: &SymbolicData, checks: &Checks) {
    let n = d.n;
    p.section(
        "The dynamic model",
        Some("Collecting inertial, velocity and gravity terms gives $M(q)\\ddot q + c(q,\\dot q) + g(q) = u$, where $u$ gathers the non-conservative generalized forces that perform work on the joint variables."),
    );
    let qdd: Vec<String> = (1..=n).map(|i| format!("\\ddot q_{i}")).collect();
    let us: Vec<String> = (1..=n).map(|i| format!("u_{i}")).collect();
    let c: Vec<Expr> = d.c.iter().cloned().collect();
    let g: Vec<Expr> = d.g.iter().cloned().collect();
    let mut nc_steps = Vec::new();
    for k in 0..n {
        let i = k + 1;
        let mut terms: Vec<String> = Vec::new();
        match &d.n_r[k] {
            Some(nr) => terms.push(format!("{} \\tau_{{m{i}}}", wrap(nr))),
            None => terms.push(format!("\\tau_{i}")),
        }
        if let Some(b) = &d.damping[k] {
            terms.push(format!("- {} \\dot q_{i}", wrap(b)));
        }
        if let Some(t) = d.tip_torque.as_ref().filter(|t| !t[k].is_zero()) {
            let te = tex(&t[k]);
            if te.starts_with('-') {
                terms.push(te)
            } else {
                terms.push(format!("+ {te}"))
            }
        }
        if terms.len() > 1 || d.n_r[k].is_some() {
            nc_steps.push(format!("u_{i} = {}", terms.join(" ")));
        }
    }
    // Without friction, motors or a tip force there is no step for u: its check (the
    // non-conservative terms vanish, numerically too) goes with the model itself.
    let model_checks = if nc_steps.is_empty() {
        checks.at(Place::NonConservative)
    } else {
        Vec::new()
    };
    let g_zero = g.iter().all(Expr::is_zero);
    let matrix_form = |m: String, c: String, g: String| {
        let g_part = if g_zero {
            String::new()
        } else {
            format!(" + {g}")
        };
        format!(
            "{m} \\begin{{pmatrix}} {} \\end{{pmatrix}} + {c}{g_part} = \\begin{{pmatrix}} {} \\end{{pmatrix}}",
            qdd.join(" \\\\ "),
            us.join(" \\\\ ")
        )
    };
    // The entries themselves when the whole model fits the column; else the matrix
    // form with the entries by name (m_kj, c_k, g_k, derived above); else by the
    // names of the matrices alone.
    let full = matrix_form(matrix(&d.m), column(&c), column(&g));
    let named = matrix_form(
        tex::pmatrix(n, n, |r, c| format!("m_{{{}{}}}", r + 1, c + 1)),
        tex::pmatrix(n, 1, |r, _| format!("c_{}", r + 1)),
        tex::pmatrix(n, 1, |r, _| format!("g_{}", r + 1)),
    );
    if layout::width_em(&full) <= layout::LINE_EM {
        p.step_checked_by(full, "The model in matrix form.", model_checks.clone());
    } else if layout::width_em(&named) <= layout::LINE_EM {
        p.step_checked_by(
            named,
            if g_zero {
                "The model in matrix form, with the elements $m_{kj}$ of $M(q)$ and the velocity terms $c_k$ derived above."
            } else {
                "The model in matrix form, with the elements $m_{kj}$ of $M(q)$, the velocity terms $c_k$ and the gravity terms $g_k$ derived above."
            },
            model_checks.clone(),
        );
    } else {
        p.step_checked_by(
            "M(q)\\ddot q + c(q,\\dot q) + g(q) = u",
            "The model, with the entries derived above.",
            model_checks,
        );
    }
    if !nc_steps.is_empty() {
        p.step_checked_by(
            Display::aligned(nc_steps),
            "The non-conservative forces: a motor torque $\\tau_m$ reaches the link multiplied by the reduction ratio $n_r$, viscous friction on the link side ($b_l$) and on the motor side ($b_m$, moved to the link side with the factor $n_r^2$) opposes the motion, and a force $F$ at the tip acts through the transpose of the tip Jacobian, $J^T F$.",
            checks.at(Place::NonConservative),
        );
    }
    if n == 1 && d.n_r[0].is_some() {
        pendulum_forms(p, model, d);
    }
}

/// Whether `e` depends on no joint variable.
fn joint_deps_empty(e: &Expr) -> bool {
    crate::lagrange::verify::joint_dependencies(e).is_empty()
}

/// Wraps a sum in parentheses for a product.
fn wrap(e: &Expr) -> String {
    let t = tex(e);
    if e.n_terms() > 1 {
        format!("\\left({t}\\right)")
    } else {
        t
    }
}

/// The one-joint model with a motor, in q = θ and in q = θ_m = n_r θ.
fn pendulum_forms(p: &mut Page, _model: &Model, d: &SymbolicData) {
    let theta = |s: String| {
        s.replace("\\ddot q_1", "\\ddot\\theta")
            .replace("\\dot q_1", "\\dot\\theta")
            .replace("s_1", "\\sin\\theta")
            .replace("c_1", "\\cos\\theta")
    };
    let inertia = wrap(&d.m[(0, 0)]);
    let g = tex(&d.g[0]);
    let b = d.damping[0].as_ref().map(wrap);
    let tip = d.tip_torque.as_ref().map(|t| tex(&t[0]));
    // The notes' intermediate results, read off the quantities derived above.
    let link = theta(tex(&d.links[0].kinetic));
    let rotor = theta(tex(&d.rotor_kinetic[0]));
    p.step(
        Display::aligned(vec![
            format!("T_l &= {link}"),
            format!("T_m &= {rotor}"),
            format!(
                "T &= T_l + T_m = \\frac12 I\\,\\dot\\theta^2, \\qquad I = {}",
                theta(tex(&d.m[(0, 0)]))
            ),
        ]),
        "In the notes' terms: the link's kinetic energy $T_l$ carries its own inertia about the centre of mass and the Steiner term $m d^2$ of the offset of the centre of mass from the axis; the rotor, spinning at $\\dot\\theta_m = n_r\\dot\\theta$, adds $T_m = \\frac12 I_m \\dot\\theta_m^2$. Together they give the inertia $I$ seen at the joint.",
    );
    if let Some(t) = &tip {
        p.step(
            format!("J_x F_x = {}", theta(t.clone())),
            "The tip force does work through the Jacobian of the tip position: with $p_x$ the horizontal coordinate of the tip, $J_x = \\partial p_x/\\partial\\theta$ and the generalized force is $J_x F_x$.",
        );
    }
    p.step(
        "u = n_r\\,\\tau_m - b_l\\,\\dot\\theta - n_r\\, b_m\\,\\dot\\theta_m + J_x F_x, \\qquad \\dot\\theta_m = n_r\\dot\\theta",
        "The non-conservative force on the link: the motor torque amplified by the reduction, friction on the link side, friction on the motor side brought through the gear (a torque $b_m\\dot\\theta_m$ at the motor is $n_r b_m\\dot\\theta_m = n_r^2 b_m\\dot\\theta$ at the link) and the tip force.",
    );
    let mut rhs = "n_r \\tau_m".to_owned();
    if let Some(b) = &b {
        rhs.push_str(&format!(" - {b} \\dot\\theta"));
    }
    if let Some(t) = &tip {
        rhs.push_str(&format!(" + {}", theta(t.clone())));
    }
    p.step(
        format!(
            "{} \\ddot\\theta + {} = {}",
            theta(inertia.clone()),
            theta(g.clone()),
            rhs
        ),
        "The model in $q = \\theta$, the link angle.",
    );
    let sub = |s: String| {
        s.replace("\\sin \\theta", "\\sin\\theta")
            .replace("\\cos \\theta", "\\cos\\theta")
            .replace("\\sin\\theta", "\\sin\\frac{\\theta_m}{n_r}")
            .replace("\\cos\\theta", "\\cos\\frac{\\theta_m}{n_r}")
    };
    let mut rhs_m = "\\tau_m".to_owned();
    if let Some(b) = &b {
        rhs_m.push_str(&format!(" - \\frac{{{b}}}{{n_r^2}}\\,\\dot\\theta_m"));
    }
    if let Some(t) = &tip {
        rhs_m.push_str(&format!(
            " + \\frac{{1}}{{n_r}}\\left({}\\right)",
            sub(theta(t.clone()))
        ));
    }
    p.step(
        format!(
            "\\frac{{{}}}{{n_r^2}}\\,\\ddot\\theta_m + \\frac{{1}}{{n_r}}\\left({}\\right) = {}",
            theta(inertia),
            sub(theta(g)),
            rhs_m
        ),
        "Dividing by $n_r$ and substituting $\\theta = \\theta_m / n_r$ gives the model in $q = \\theta_m$, the motor angle: the link inertia is seen from the motor divided by $n_r^2$.",
    );
}

fn structure(p: &mut Page, model: &Model, d: &SymbolicData, checks: &Checks) {
    let n = d.n;
    p.section(
        "Structural properties",
        Some("The answers to the course notes' questions Q1–Q5 for this robot, read off the exact expressions."),
    );
    // Q1
    let deps = facts::inertia_dependencies(d);
    let dep_tex: Vec<String> = deps.iter().map(|i| format!("q_{i}")).collect();
    p.step_checked_by(
        if dep_tex.is_empty() {
            "\\frac{\\partial M}{\\partial q} = 0".to_owned()
        } else {
            format!("M = M({})", dep_tex.join(", "))
        },
        format!(
            "Q1. {} $M$ never depends on $q_1$: moving the first joint displaces the whole chain rigidly with respect to the base, so the kinetic energy for given velocities does not change. In general $m_{{ij}}$ can depend only on the joints after the first of $i, j$.",
            if deps.is_empty() {
                "The inertia matrix is constant.".to_owned()
            } else {
                format!("The inertia matrix depends only on {}.", dep_tex.iter().map(|s| format!("${s}$")).collect::<Vec<_>>().join(", "))
            }
        ),
        checks.at(Place::Q1),
    );
    p.step_checked_by(
        format!("m_{{{n}{n}}} = {}", tex(&d.m[(n - 1, n - 1)])),
        format!("The last diagonal element is constant: when only joint {n} moves, the last link moves about (or along) a fixed axis of its predecessor, whatever the configuration."),
        checks.at(Place::LastDiagonal),
    );
    // Q2
    let (centrifugal, coriolis) = facts::nonzero_christoffel(d);
    let list = |v: &[facts::Symbol3]| -> String {
        v.iter()
            .map(|s| format!("c_{{{},{}{}}} = {}", s.k, s.i, s.j, tex(&s.value)))
            .collect::<Vec<_>>()
            .join(", \\quad ")
    };
    let q2_eq = match (centrifugal.is_empty(), coriolis.is_empty()) {
        (true, true) => Display::line("c(q,\\dot q) = 0"),
        _ => {
            let mut parts = Vec::new();
            if !centrifugal.is_empty() {
                parts.push(format!("\\text{{centrifugal: }} {}", list(&centrifugal)));
            }
            if !coriolis.is_empty() {
                parts.push(format!("\\text{{Coriolis: }} {}", list(&coriolis)));
            }
            if parts.iter().map(String::len).sum::<usize>() > 400 {
                Display::line(format!(
                    "\\#\\{{c_{{kii}} \\ne 0\\}} = {}, \\qquad \\#\\{{c_{{kij}} \\ne 0,\\ i < j\\}} = {}",
                    centrifugal.len(),
                    coriolis.len()
                ))
            } else {
                Display::aligned(parts)
            }
        }
    };
    let why = if coriolis.is_empty() && centrifugal.is_empty() {
        "Q2. There are no centrifugal or Coriolis terms: every Christoffel symbol vanishes because $M$ does not vary with the configuration.".to_owned()
    } else if coriolis.is_empty() {
        "Q2. Only centrifugal terms ($i = j$) appear; every Coriolis symbol $c_{kij}$ with $i \\ne j$ vanishes, because the partial derivatives $\\partial m_{kj}/\\partial q_i$, $\\partial m_{ki}/\\partial q_j$ and $\\partial m_{ij}/\\partial q_k$ that would build it are zero or cancel. As always, $c_{iii} = \\frac12 \\partial m_{ii}/\\partial q_i = 0$.".to_owned()
    } else {
        format!(
            "Q2. The non-zero Christoffel symbols with $i \\le j$: {} centrifugal and {} Coriolis ones; all others vanish because the derivatives of $M$ that build them are zero or cancel. As always, $c_{{iii}} = \\frac12 \\partial m_{{ii}}/\\partial q_i = 0$.",
            centrifugal.len(),
            coriolis.len()
        )
    };
    p.step_checked_by(q2_eq, why, checks.at(Place::Q2));
    // Q3
    let values = model.symbol_values(&BTreeMap::new()).unwrap_or_default();
    let all: Vec<&Expr> = d.m.iter().collect();
    let base = facts::point_for(&values, &all, n);
    if n >= 2 {
        let couplings = facts::couplings(d, &values);
        let mut lines = Vec::new();
        let mut words = Vec::new();
        for cp in &couplings {
            let (i, j) = (cp.from + 1, cp.to + 1);
            let entry = format!("(M^{{-1}})_{{{j}{i}}}");
            let cof = cp.cofactor.as_ref().map(tex);
            if let Some(t) = &cof
                && n >= 3
                && !matches!(cp.kind, facts::CouplingKind::Never)
            {
                lines.push(format!("\\operatorname{{adj}}(M)_{{{j}{i}}} = {t}"));
            }
            words.push(match &cp.kind {
                facts::CouplingKind::Never => format!("${entry} = 0$ identically: a force at joint {i} alone never accelerates joint {j} (nor the other way round)"),
                facts::CouplingKind::Always => format!("${entry} \\ne 0$ for every configuration (with the file's values): joints {i} and {j} always accelerate each other"),
                facts::CouplingKind::VanishesAt { joint, angles } => {
                    let z: Vec<String> = angles
                        .iter()
                        .map(|z| format!("$q_{} = {}$", joint + 1, tex::angle(*z)))
                        .collect();
                    format!("${entry}$ vanishes only at {} (with the file's values, confirmed on the numeric $M^{{-1}}$): only there does a force at joint {i} leave joint {j} at rest", z.join(" and "))
                }
                facts::CouplingKind::Varies { joints } => {
                    let js: Vec<String> = joints.iter().map(|k| format!("$q_{k}$")).collect();
                    format!("${entry}$ depends on {}: the joints are coupled except on the configurations where it vanishes", js.join(", "))
                }
                facts::CouplingKind::Numeric { points, min_rel } => format!(
                    "${entry}$ is non-zero at all {points} configurations tested with the file's values (smallest $|{entry}|$ relative to the largest entry of $M^{{-1}}$: ${}$)",
                    tex::num(*min_rel)
                ),
            });
        }
        let why = if n == 2 {
            format!(
                "Q3. At rest and without gravity, $u = M(q)\\ddot q$, so $\\ddot q = M^{{-1}}u$: a force $u_1$ alone accelerates joint 2 by $\\ddot q_2 = (M^{{-1}})_{{21}}u_1 = -m_{{21}}u_1/\\det M$. {}.",
                words.join("; ")
            )
        } else {
            format!(
                "Q3. At rest and without gravity, $\\ddot q = M^{{-1}}(q)\\,u$: a force at joint $i$ alone accelerates joint $j$ by $(M^{{-1}})_{{ji}}u_i$, with $(M^{{-1}})_{{ji}} = \\operatorname{{adj}}(M)_{{ji}}/\\det M$. With three or more joints this entry, not $m_{{ji}}$, decides the coupling: $m_{{ji}} = 0$ does not stop joint $j$, which is still pushed through the other joints. {}.",
                words.join("; ")
            )
        };
        let math = if n == 2 {
            Display::line(format!(
                "\\ddot q = M^{{-1}}u, \\qquad (M^{{-1}})_{{21}} = -\\frac{{m_{{21}}}}{{\\det M}} = \\frac{{{}}}{{\\det M}}",
                tex(&-d.m[(1, 0)].clone())
            ))
        } else if couplings
            .iter()
            .all(|c| c.kind == facts::CouplingKind::Never)
        {
            Display::line(
                "M^{-1}(q) = \\mathrm{diag}\\left(\\frac{1}{m_{11}}, \\dots, \\frac{1}{m_{NN}}\\right)",
            )
        } else if lines.is_empty() || lines.iter().map(String::len).sum::<usize>() > 600 {
            Display::line(
                "\\ddot q = M^{-1}(q)\\,u = \\frac{\\operatorname{adj} M(q)}{\\det M(q)}\\,u \\quad (\\dot q = 0,\\ g = 0)",
            )
        } else {
            Display::aligned(lines)
        };
        p.step(math, why);
    }
    // Q4
    p.step(
        if n == 1 { "S = s_{11}".to_owned() } else { "S \\ne S', \\qquad S\\dot q = S'\\dot q = c".to_owned() },
        if n == 1 {
            "Q4. With one joint the factorization $c = S\\dot q$ is unique.".to_owned()
        } else {
            "Q4. A factorization $S$ is given by the Christoffel symbols above; it is not unique (the factorization $S'$ above is another one), but it is the one for which $\\dot M - 2S$ is skew-symmetric.".to_owned()
        },
    );
    // Q5
    let config = |joints: &[usize], angles: &[f64]| -> String {
        joints
            .iter()
            .zip(angles)
            .map(|(j, a)| format!("q_{} = {}", j + 1, tex::angle(*a)))
            .collect::<Vec<_>>()
            .join(",\\ ")
    };
    // At most four configurations are named; a flat extremum (a curve of maximisers)
    // is summarised by how many grid points tie.
    let configs = |joints: &[usize], list: &[Vec<f64>]| -> String {
        let mut named: Vec<String> = list.iter().take(4).map(|a| config(joints, a)).collect();
        if list.len() > 4 {
            named.push(format!("{} \\text{{ more}}", list.len() - 4));
        }
        named.join(" \\text{ and } ")
    };
    let mixed = d.kinds.iter().any(|k| *k != d.kinds[0]);
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    let mut exact_rows: Vec<String> = Vec::new();
    let mut extreme_row = |label: String,
                           e: &Expr,
                           abs: bool,
                           rows: &mut Vec<String>,
                           notes: &mut Vec<String>| {
        let deps: Vec<usize> = crate::lagrange::verify::joint_dependencies(e)
            .into_iter()
            .map(|j| j as usize - 1)
            .collect();
        let revolute = deps.iter().all(|&j| facts::is_revolute(d, j));
        let grid = facts::entry_extremes(e, &base, &deps, abs);
        // One angle through one harmonic: the exact form, its extremes in closed form,
        // confirmed by the grid search (the independent computation).
        if let (true, [j], Some(x)) = (revolute, deps.as_slice(), &grid)
            && let Some(hm) = facts::single_harmonic(e, *j)
            && let Some((max, argmax, min, argmin)) = facts::harmonic_extremes(&hm, &base, abs)
            && harmonic_agrees(x, max, &argmax, min, &argmin)
        {
            rows.extend(harmonic_rows(&label, &hm, abs));
            rows.push(format!(
                "\\quad \\max {label} = {} \\text{{ at }} {}, \\quad \\min {label} = {} \\text{{ at }} {}",
                tex::num(max),
                configs(&x.joints, &argmax.iter().map(|a| vec![*a]).collect::<Vec<_>>()),
                tex::num(min),
                configs(&x.joints, &argmin.iter().map(|a| vec![*a]).collect::<Vec<_>>())
            ));
            exact_rows.push(label.clone());
            return;
        }
        match (revolute, grid) {
            (true, Some(x)) => rows.push(format!(
                "{label}: \\ \\max = {} \\text{{ at }} {}, \\quad \\min = {} \\text{{ at }} {}",
                tex::num(x.max),
                configs(&x.joints, &x.argmax),
                tex::num(x.min),
                configs(&x.joints, &x.argmin)
            )),
            (false, _) => notes.push(format!(
                "${label}$ depends on the extension of a prismatic joint ({}), a length without bound, so it has no largest value",
                deps.iter()
                    .filter(|&&j| !facts::is_revolute(d, j))
                    .map(|j| format!("$q_{}$", j + 1))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            (true, None) => notes.push(format!(
                "${label}$ depends on {}: a search over {} angles, not reported here",
                deps.iter().map(|j| format!("$q_{}$", j + 1)).collect::<Vec<_>>().join(", "),
                deps.len()
            )),
        }
    };
    let varying: Vec<usize> = (0..n)
        .filter(|&k| !joint_deps_empty(&d.m[(k, k)]))
        .collect();
    for &k in &varying {
        extreme_row(
            format!("m_{{{}{}}}", k + 1, k + 1),
            &d.m[(k, k)],
            false,
            &mut rows,
            &mut notes,
        );
    }
    if varying.is_empty() && !deps.is_empty() {
        // Only the couplings vary: where are they strongest?
        for k in 0..n {
            for j in (k + 1)..n {
                if !joint_deps_empty(&d.m[(k, j)]) {
                    extreme_row(
                        format!("|m_{{{}{}}}|", k + 1, j + 1),
                        &d.m[(k, j)],
                        true,
                        &mut rows,
                        &mut notes,
                    );
                }
            }
        }
    }
    let units = if mixed {
        " $M$ mixes units (entries of a prismatic joint are masses, of a revolute joint moments of inertia, and the couplings neither), so its eigenvalues or norm would compare unlike quantities: the question is asked of each entry, each of one unit."
    } else {
        " Each entry is the inertia seen at one joint, so it answers the question for that joint."
    };
    let exact_note = if exact_rows.is_empty() {
        String::new()
    } else {
        format!(
            " {} on a single angle through a single harmonic, $a + b\\cos hq_j + c\\sin hq_j$ with $a$, $b$, $c$ free of $q_j$ (found exactly, $a = e + e''/h^2$ for the entry $e$), so the extremes are $a \\pm \\sqrt{{b^2 + c^2}}$ in closed form, where $(\\cos hq_j, \\sin hq_j)$ points along $\\pm(b, c)$: only the signs of $b$ and $c$ come from the file's values, and the grid search agrees.",
            if exact_rows.len() == 1 {
                format!("${}$ depends", exact_rows[0])
            } else {
                format!(
                    "{} each depend",
                    exact_rows
                        .iter()
                        .map(|l| format!("${l}$"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
        )
    };
    let units = format!("{units}{exact_note}");
    let why = if deps.is_empty() {
        "Q5. $M$ is constant: every configuration has the same inertia.".to_owned()
    } else if varying.is_empty() {
        format!(
            "Q5. Every diagonal entry of $M$ is constant: the inertia seen at each joint does not depend on the configuration, only the couplings do, and they are strongest where their magnitude is largest (with the file's values).{units}{}",
            if notes.is_empty() {
                String::new()
            } else {
                format!(" {}.", notes.join("; "))
            }
        )
    } else {
        format!(
            "Q5. The inertia seen at a joint, $m_{{kk}}(q)$, varies with the configuration; with the file's values it is largest and smallest where shown (every maximiser and minimiser, found on a grid of step $\\pi/720$ for one joint and $\\pi/24$ for two, refined twelve times finer).{units}{}",
            if notes.is_empty() {
                String::new()
            } else {
                format!(" {}.", notes.join("; "))
            }
        )
    };
    let math = if rows.is_empty() {
        if deps.is_empty() {
            Display::line("\\frac{\\partial M}{\\partial q} = 0")
        } else {
            Display::line(format!("M = M({})", dep_tex.join(", ")))
        }
    } else {
        Display::aligned(rows)
    };
    p.step(math, why);
}

/// True when the LaTeX `t` is a sum at its top level (a `+` or a binary `−` outside every
/// group), so that a factor after it needs parentheses.
fn top_level_sum(t: &str) -> bool {
    let mut depth = 0i32;
    let mut prev = ' ';
    for (k, ch) in t.char_indices() {
        match ch {
            '{' | '(' => depth += 1,
            '}' | ')' => depth -= 1,
            '+' if depth == 0 => return true,
            '-' if depth == 0 && k > 0 && prev != '{' => return true,
            _ => {}
        }
        if !ch.is_whitespace() {
            prev = ch;
        }
    }
    false
}

/// The grid search and the closed form agree: the same extreme values (to 1e-9 of the
/// entry's scale, the rounding of evaluating it) and the same number of maximisers and
/// minimisers, each within a grid step.
fn harmonic_agrees(
    x: &facts::Extremes,
    max: f64,
    argmax: &[f64],
    min: f64,
    argmin: &[f64],
) -> bool {
    let scale = 1.0 + max.abs().max(min.abs());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * scale;
    let same_points = |grid: &[Vec<f64>], exact: &[f64]| {
        grid.len() == exact.len()
            && exact.iter().all(|e| {
                grid.iter().any(|g| {
                    let d = (g[0] - e).rem_euclid(2.0 * std::f64::consts::PI);
                    d.min(2.0 * std::f64::consts::PI - d) < 1e-2
                })
            })
    };
    close(x.max, max)
        && close(x.min, min)
        && same_points(&x.argmax, argmax)
        && same_points(&x.argmin, argmin)
}

/// `e = a + b cos(h q_j) + c sin(h q_j)` written as a textbook would: with c_j, s_j for
/// h = 1, with c_j² (or s_j c_j) when only one term of the second harmonic is present.
fn harmonic_rows(label: &str, hm: &facts::Harmonic, abs: bool) -> Vec<String> {
    let i = hm.joint as u32 + 1;
    let (cos, sin) = (tex(&Expr::cos_q(i)), tex(&Expr::sin_q(i)));
    let mut terms: Vec<(Expr, String)> = Vec::new();
    match hm.order {
        1 => {
            terms.push((hm.a.clone(), String::new()));
            terms.push((hm.b.clone(), cos));
            terms.push((hm.c.clone(), sin));
        }
        _ if hm.c.is_zero() => {
            // b cos 2q = 2b c² − b
            terms.push((&hm.a - &hm.b, String::new()));
            terms.push((Expr::int(2) * &hm.b, tex(&Expr::cos_q(i).pow(2))));
        }
        _ if hm.b.is_zero() => {
            terms.push((hm.a.clone(), String::new()));
            terms.push((
                Expr::int(2) * &hm.c,
                tex(&(Expr::sin_q(i) * Expr::cos_q(i))),
            ));
        }
        _ => {
            terms.push((hm.a.clone(), String::new()));
            terms.push((hm.b.clone(), format!("\\cos 2q_{{{i}}}")));
            terms.push((hm.c.clone(), format!("\\sin 2q_{{{i}}}")));
        }
    }
    let mut out = String::new();
    for (coef, factor) in terms.iter().filter(|(c, _)| !c.is_zero()) {
        let single = coef.n_terms() == 1;
        let t = tex(coef);
        let (neg, body) = match t.strip_prefix('-') {
            Some(rest) if single => (true, rest.to_owned()),
            _ => (false, t),
        };
        let body = if factor.is_empty() {
            body
        } else if single || !top_level_sum(&body) {
            if body == "1" {
                factor.clone()
            } else {
                format!("{body}\\,{factor}")
            }
        } else {
            format!("\\left({body}\\right){factor}")
        };
        if out.is_empty() {
            out = if neg { format!("-{body}") } else { body };
        } else {
            out.push_str(if neg { " - " } else { " + " });
            out.push_str(&body);
        }
    }
    let lhs = if abs {
        label.trim_matches('|').to_owned()
    } else {
        label.to_owned()
    };
    vec![format!("{lhs} = {out}")]
}
