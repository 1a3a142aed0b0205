//! Checks run before anything is printed: exact identities in the normal form, and
//! agreement with the numeric algorithms at random points with random parameter values.

use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use serde::ser::SerializeStruct;

use super::LagrangeCheck as L;
use super::model::SymbolicData;
use super::{DeriveError, sample};
use crate::dynamics::{self, Data, NumericModel};
use crate::page::{Check, CheckId, Outcome};
use crate::robot::Model;
use crate::symbolic::{Expr, Point, Symbol, is_skew_symmetric, is_symmetric};

/// Relative tolerance of the numeric agreement. Errors are measured relative to
/// `1 + Σ|terms|` of the symbolic entry at the point (its magnitude), so cancellation
/// inside a large entry is not mistaken for a disagreement. Both sides are computed
/// with a few hundred floating-point operations (≈1e-14 relative); 1e-9 leaves a wide
/// margin and still catches any wrong coefficient, sign or index.
pub const NUMERIC_TOL: f64 = 1e-9;

/// All checks of one derivation, in the order they were made.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Verification {
    #[serde(serialize_with = "serialize_checks")]
    pub checks: Vec<Check>,
    pub points: usize,
    pub seed: u64,
    pub max_rel_error: f64,
}

/// The JSON form of a check record, stable since the first `derive --format json`:
/// `{key, what, exact, max_rel_error, tolerance, points}`.
struct JsonCheck<'a>(&'a Check);

impl Serialize for JsonCheck<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let c = self.0;
        let key = match c.id {
            CheckId::Lagrange(k) => k.key(),
            CheckId::Local(_) => "local",
        };
        let (exact, err, tol, points) = match c.outcome {
            Outcome::Exact => (true, 0.0, 0.0, 0),
            Outcome::Positive { points, .. } | Outcome::Agree { points } => {
                (false, 0.0, 0.0, points)
            }
            Outcome::Numeric {
                points,
                max_rel_err,
                tol,
            } => (false, max_rel_err, tol, points),
        };
        let mut st = s.serialize_struct("Check", 6)?;
        st.serialize_field("key", key)?;
        st.serialize_field("what", &c.what.source())?;
        st.serialize_field("exact", &exact)?;
        st.serialize_field("max_rel_error", &err)?;
        st.serialize_field("tolerance", &tol)?;
        st.serialize_field("points", &points)?;
        st.end()
    }
}

fn serialize_checks<S: serde::Serializer>(checks: &[Check], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(checks.iter().map(JsonCheck))
}

impl Verification {
    /// The record of check `id`, if it was made.
    pub fn get(&self, id: L) -> Option<&Check> {
        self.checks.iter().find(|c| c.id == CheckId::Lagrange(id))
    }
}

fn exact(key: L, what: &str, holds: bool, file: &str) -> Result<Check, DeriveError> {
    if holds {
        Ok(Check::exact(CheckId::Lagrange(key), what))
    } else {
        Err(DeriveError::CheckFailed {
            file: file.to_owned(),
            what: what.to_owned(),
            detail: "the exact identity does not hold".to_owned(),
        })
    }
}

/// The total time derivative of `e` (the entry `what` of the model), for a check: one
/// that does not exist (an acceleration inside `e`) fails the check, never reads as 0.
fn time_derivative(e: &Expr, what: &str, file: &str) -> Result<Expr, DeriveError> {
    e.time_derivative().map_err(|err| DeriveError::CheckFailed {
        file: file.to_owned(),
        what: format!("the time derivative of {what}"),
        detail: err.to_string(),
    })
}

/// The checks [`exact_checks`] and then [`numeric_checks`] report for `d` when every
/// one passes, in their order: what a page can be laid out for before the checks have
/// run (`tests/suite/lagrange.rs` compares it with the verification of every robot).
pub fn planned_checks(d: &SymbolicData) -> Vec<CheckId> {
    let mut ids = vec![
        L::KineticEnergy,
        L::MSymmetric,
        L::MIndependentOfQ1,
        L::MNNConstant,
        L::ChristoffelSymmetric,
        L::CiiiZero,
        L::CEqualsSQd,
        L::Skew,
        L::MDot,
        L::JacobianForm,
        L::EulerLagrange,
        L::VectorCEqualsSQd,
        L::EnergyRate,
    ];
    if d.s_alt.is_some() {
        ids.extend([L::AltEnergy, L::AltCEqualsSQd, L::AltNotSkew]);
    }
    ids.extend(NUMERIC_KEYS);
    ids.push(L::PositiveDefinite);
    ids.into_iter().map(CheckId::Lagrange).collect()
}

/// The comparisons of [`numeric_checks`], in their order (then positive definiteness).
const NUMERIC_KEYS: [L; 6] = [
    L::NumericM,
    L::NumericG,
    L::NumericChristoffel,
    L::NumericC,
    L::NumericMDot,
    L::NumericU,
];

/// The quadratic form `q̇ᵀ A q̇ = Σ_i a_ii q̇_i² + Σ_{i<j} (a_ij + a_ji) q̇_i q̇_j` of an
/// `n × n` matrix `a`, `qd` holding the symbols `q̇_1 … q̇_n`: each entry is multiplied
/// by a monomial once, with no row-vector intermediate (for a skew-symmetric `a` every
/// coefficient `a_ij + a_ji` is zero before any product).
fn quadratic_form(a: &DMatrix<Expr>, qd: &DVector<Expr>) -> Expr {
    let n = a.nrows();
    let mut parts = Vec::with_capacity(n * (n + 1) / 2);
    for i in 0..n {
        parts.push(&a[(i, i)] * &(&qd[i] * &qd[i]));
        for j in i + 1..n {
            let c = &a[(i, j)] + &a[(j, i)];
            if !c.is_zero() {
                parts.push(c * (&qd[i] * &qd[j]));
            }
        }
    }
    parts.into_iter().sum()
}

/// The exact identities every Lagrangian model satisfies; `joints` names the joint
/// variables in the records' text ([`crate::robot::Model::joint_variables`]).
pub fn exact_checks(
    d: &SymbolicData,
    file: &str,
    joints: &[Option<String>],
) -> Result<Vec<Check>, DeriveError> {
    let q1 = crate::symbolic::Notation::exact()
        .with_joints(joints.to_vec())
        .q(1);
    let n = d.n;
    let qd = DVector::from_fn(n, |i, _| Expr::qd(i as u32 + 1));
    let half = Expr::ratio(1, 2);
    let quad = quadratic_form(&d.m, &qd) * half;
    let sum_t: Expr = d.links.iter().map(|l| l.kinetic.clone()).sum::<Expr>()
        + d.rotor_kinetic.iter().cloned().sum::<Expr>();
    let mut out = vec![
        exact(
            L::KineticEnergy,
            "$T = \\frac12 \\dot q^T M(q) \\dot q$",
            quad == d.t && sum_t == d.t,
            file,
        )?,
        exact(L::MSymmetric, "$M(q) = M^T(q)$", is_symmetric(&d.m), file)?,
        exact(
            L::MIndependentOfQ1,
            &format!("$M$ does not depend on ${q1}$"),
            d.m.iter().all(|e| !e.depends_on_q(1)),
            file,
        )?,
        exact(
            L::MNNConstant,
            &format!("$m_{{{n}{n}}}$ does not depend on $q$"),
            (1..=n as u32).all(|i| !d.m[(n - 1, n - 1)].depends_on_q(i)),
            file,
        )?,
        exact(
            L::ChristoffelSymmetric,
            "$C_k = C_k^T$ for every $k$",
            d.christoffel.iter().all(is_symmetric),
            file,
        )?,
        exact(
            L::CiiiZero,
            "$c_{iii} = 0$ for every $i$",
            (0..n).all(|i| d.christoffel[i][(i, i)].is_zero()),
            file,
        )?,
    ];
    let s_qd = &d.s * &qd;
    out.push(exact(
        L::CEqualsSQd,
        "$c(q,\\dot q) = S(q,\\dot q)\\,\\dot q$",
        s_qd == d.c,
        file,
    )?);
    let n_mat = &d.mdot - &d.s * Expr::int(2);
    out.push(exact(
        L::Skew,
        "$\\dot M - 2S$ is skew-symmetric",
        is_skew_symmetric(&n_mat),
        file,
    )?);
    let mut time_dot = DMatrix::from_element(n, n, Expr::zero());
    for k in 0..n {
        for j in 0..n {
            time_dot[(k, j)] =
                time_derivative(&d.m[(k, j)], &format!("m_{}{}", k + 1, j + 1), file)?;
        }
    }
    out.push(exact(
        L::MDot,
        "$\\dot M = \\sum_i \\frac{\\partial M}{\\partial q_i}\\dot q_i = \\frac{d}{dt} M(q)$",
        time_dot == d.mdot,
        file,
    )?);
    // M assembled from the partial Jacobians against M from ∂²T/∂q̇∂q̇.
    let mut m_jac = DMatrix::from_element(n, n, Expr::zero());
    for l in &d.links {
        let jl = DMatrix::from_iterator(3, n, l.j_l.iter().cloned());
        let ja = DMatrix::from_iterator(3, n, l.j_a.iter().cloned());
        let r = DMatrix::from_iterator(3, 3, l.rotation.iter().cloned());
        let i_c = DMatrix::from_iterator(3, 3, l.inertia.iter().cloned());
        m_jac += jl.transpose() * &jl * l.mass.clone();
        m_jac += ja.transpose() * &r * i_c * r.transpose() * &ja;
    }
    for (k, rotor) in d.rotor_kinetic.iter().enumerate() {
        // ½ I_m n_r² q̇_k² adds I_m n_r² on the diagonal.
        m_jac[(k, k)] += rotor.diff_qd(k as u32 + 1).diff_qd(k as u32 + 1);
    }
    out.push(exact(
        L::JacobianForm,
        "$M = \\sum_i m_i J_{Li}^T J_{Li} + J_{Ai}^T\\,{}^0R_i\\,{}^iI_{ci}\\,{}^0R_i^T J_{Ai}$",
        m_jac == d.m,
        file,
    )?);
    // The Euler–Lagrange equations computed from T and U directly give the model
    // assembled from M, the Christoffel symbols and g: two computations of one thing.
    let qdd = DVector::from_fn(n, |i, _| Expr::qdd(i as u32 + 1));
    let m_qdd = &d.m * &qdd;
    out.push(exact(
        L::EulerLagrange,
        "$\\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} - \\frac{\\partial L}{\\partial q_k} = \\sum_j m_{kj}\\ddot q_j + c_k + g_k$ for every $k$",
        (0..n).all(|k| {
            let el = &d.euler_lagrange[k];
            &el.ddt_dl_dqd - &el.dl_dq == &m_qdd[k] + &d.c[k] + &d.g[k]
        }),
        file,
    )?);
    out.push(exact(
        L::VectorCEqualsSQd,
        "$c(q,\\dot q) = S_v(q,\\dot q)\\,\\dot q$",
        (&d.s_vector * &qd) == d.c,
        file,
    )?);
    // Ė along the motion: d/dt(T + U) with the q̈ of the model left symbolic.
    let e_dot = time_derivative(&(&d.t + &d.u), "T + U", file)?;
    let qd_t = qd.transpose();
    let m_term = (&qd_t * &m_qdd)[(0, 0)].clone();
    let mdot_term = quadratic_form(&d.mdot, &qd) * Expr::ratio(1, 2);
    let g_term = (&qd_t * &d.g)[(0, 0)].clone();
    let skew_form = quadratic_form(&n_mat, &qd);
    out.push(exact(
        L::EnergyRate,
        "$\\dot E = \\dot q^T M\\ddot q + \\frac12 \\dot q^T \\dot M \\dot q + \\dot q^T g$ and $\\dot q^T(\\dot M - 2S)\\dot q = 0$",
        e_dot == m_term + mdot_term + g_term && skew_form.is_zero(),
        file,
    )?);
    if let Some(s_alt) = &d.s_alt {
        // Checked first: with c = S'q̇ (checked next) it follows from the energy identity
        // above, so only this order lets a wrong S' be caught by this check itself.
        let n_alt = &d.mdot - s_alt * Expr::int(2);
        out.push(exact(
            L::AltEnergy,
            "$\\dot q^T(\\dot M - 2S')\\dot q = 0$",
            quadratic_form(&n_alt, &qd).is_zero(),
            file,
        )?);
        out.push(exact(
            L::AltCEqualsSQd,
            "$c(q,\\dot q) = S'(q,\\dot q)\\,\\dot q$",
            (s_alt * &qd) == d.c,
            file,
        )?);
        out.push(exact(
            L::AltNotSkew,
            "$\\dot M - 2S'$ is not skew-symmetric",
            !is_skew_symmetric(&(&d.mdot - s_alt * Expr::int(2))),
            file,
        )?);
    }
    Ok(out)
}

fn compare(
    what: &str,
    file: &str,
    sym: &[&Expr],
    num: &[f64],
    point: &Point,
) -> Result<f64, DeriveError> {
    let mut worst: f64 = 0.0;
    for (e, &x) in sym.iter().zip(num) {
        let (v, err) =
            super::sample::compare_at(e, x, point).map_err(|err| DeriveError::CheckFailed {
                file: file.to_owned(),
                what: what.to_owned(),
                detail: err.to_string(),
            })?;
        if err > NUMERIC_TOL {
            return Err(DeriveError::CheckFailed {
                file: file.to_owned(),
                what: what.to_owned(),
                detail: format!(
                    "symbolic {v:.12e} vs numeric {x:.12e} (relative error {err:.2e} > {NUMERIC_TOL:.0e}) at q = {:?}, qd = {:?}",
                    point.q, point.qd
                ),
            });
        }
        worst = worst.max(err);
    }
    Ok(worst)
}

fn entries(m: &DMatrix<Expr>) -> Vec<&Expr> {
    m.iter().collect()
}

/// The entries on and above the diagonal of a square symbolic matrix and of its numeric
/// counterpart. Used for M and the C_k, whose exact symmetry is an exact check
/// ([`exact_checks`], joined with these results before anything is printed): with it,
/// agreement above the diagonal is agreement everywhere, and each distinct entry is
/// evaluated once instead of twice.
fn upper_triangle<'a>(sym: &'a DMatrix<Expr>, num: &DMatrix<f64>) -> (Vec<&'a Expr>, Vec<f64>) {
    let mut s = Vec::new();
    let mut x = Vec::new();
    for j in 0..sym.ncols() {
        for i in 0..=j {
            s.push(&sym[(i, j)]);
            x.push(num[(i, j)]);
        }
    }
    (s, x)
}

/// Compares the exact model with the numeric algorithms (CRBA, gravity, Christoffel
/// symbols from the closed-form ∂M/∂q, the Coriolis vector, friction and tip force) at
/// `points` random configurations and velocities.
pub fn numeric_checks(
    model: &Model,
    d: &SymbolicData,
    numeric: bool,
    points: usize,
    seed: u64,
) -> Result<Vec<Check>, DeriveError> {
    let file = model.source.as_str();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = d.n;
    let keys = NUMERIC_KEYS;
    let names = [
        "$M(q)$ against the composite-rigid-body algorithm",
        "$g(q)$ against the Newton–Euler gravity pass",
        "$C_k(q)$ against Christoffel symbols of the closed-form $\\partial M/\\partial q_k$",
        "$c(q,\\dot q)$ against the numeric Coriolis vector",
        "$\\dot M$ against the numeric $\\dot M$",
        "non-conservative terms against the numeric friction and tip force",
    ];
    let mut worst = [0.0f64; 6];
    let mut min_ratio = f64::INFINITY;
    for _ in 0..points {
        let (values, q, qd, point) = sample::random_point(model, &mut rng, !numeric);
        let nm = NumericModel::from_model(model, &values)?;
        let mut data = Data::new(&nm);
        let m = dynamics::crba(&nm, &mut data, &q).clone();
        // Positive definiteness where it was computed: λ_min/λ_max of the numeric M.
        // Below 1e-12 the matrix is singular to working precision (e.g. a point mass on
        // the axis of a revolute joint): an error naming the configuration.
        let eig = m.clone().symmetric_eigenvalues();
        let (lo, hi) = eig.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| {
            (lo.min(x), hi.max(x.abs()))
        });
        let ratio = if hi > 0.0 { lo / hi } else { f64::NAN };
        if ratio.is_nan() || ratio <= 1e-12 {
            return Err(DeriveError::CheckFailed {
                file: file.to_owned(),
                what: "M(q) positive definite".to_owned(),
                detail: format!(
                    "M is singular or not positive definite at q = {q:?} (smallest/largest eigenvalue {ratio:.2e}): check for a link whose mass lies on the axis of its joint with zero inertia about it"
                ),
            });
        }
        min_ratio = min_ratio.min(ratio);
        let (sym_m, num_m) = upper_triangle(&d.m, &m);
        worst[0] = worst[0].max(compare(names[0], file, &sym_m, &num_m, &point)?);
        let g = dynamics::gravity(&nm, &mut data, &q).clone();
        let gs: Vec<&Expr> = d.g.iter().collect();
        worst[1] = worst[1].max(compare(names[1], file, &gs, g.as_slice(), &point)?);
        let ck: Vec<DMatrix<f64>> = dynamics::christoffel(&nm, &mut data, &q).to_vec();
        for (sym_k, num_k) in d.christoffel.iter().zip(&ck) {
            let (sym_k, num_k) = upper_triangle(sym_k, num_k);
            let e = compare(names[2], file, &sym_k, &num_k, &point)?;
            worst[2] = worst[2].max(e);
        }
        let c = dynamics::coriolis_vector(&nm, &mut data, &q, &qd).clone();
        let cs: Vec<&Expr> = d.c.iter().collect();
        worst[3] = worst[3].max(compare(names[3], file, &cs, c.as_slice(), &point)?);
        let mdot = dynamics::inertia_matrix_derivative(&nm, &mut data, &q, &qd).clone();
        worst[4] = worst[4].max(compare(
            names[4],
            file,
            &entries(&d.mdot),
            mdot.as_slice(),
            &point,
        )?);
        // Non-conservative terms: −(b_l + b_m n_r²) q̇ + J_tipᵀ F.
        let mut fric = DVector::zeros(n);
        dynamics::friction_force(&nm, &qd, &mut fric);
        let tip = dynamics::tip_force(&nm, &mut data, &q).clone();
        let sym_nc: Vec<Expr> = (0..n)
            .map(|k| {
                let mut e = Expr::zero();
                if let Some(b) = &d.damping[k] {
                    e -= b * Expr::qd(k as u32 + 1);
                }
                if let Some(t) = &d.tip_torque {
                    e += &t[k];
                }
                e
            })
            .collect();
        let num_nc: Vec<f64> = (0..n).map(|k| fric[k] + tip[k]).collect();
        let refs: Vec<&Expr> = sym_nc.iter().collect();
        worst[5] = worst[5].max(compare(names[5], file, &refs, &num_nc, &point)?);
    }
    let mut out: Vec<Check> = names
        .iter()
        .zip(keys)
        .zip(worst)
        .map(|((what, key), e)| Check {
            id: CheckId::Lagrange(key),
            what: crate::page::Prose::trusted(what),
            outcome: Outcome::Numeric {
                points,
                max_rel_err: e,
                tol: NUMERIC_TOL,
            },
        })
        .collect();
    out.push(Check {
        id: CheckId::Lagrange(L::PositiveDefinite),
        what: crate::page::Prose::trusted(
            "$M(q)$ positive definite: $\\lambda_{\\min}/\\lambda_{\\max}$ of the numeric $M$",
        ),
        outcome: Outcome::Positive {
            points,
            min: min_ratio,
        },
    });
    Ok(out)
}

/// Which joint variables an expression depends on (1-based indices).
pub fn joint_dependencies(e: &Expr) -> Vec<u32> {
    e.symbols()
        .into_iter()
        .filter_map(|s| match s {
            Symbol::Q(i) => Some(i),
            _ => None,
        })
        .collect()
}
