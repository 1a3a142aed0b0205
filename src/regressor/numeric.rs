//! Numeric base parameters (Gautier's method) for any numeric robot, DH or URDF.
//!
//! The standard parameters of link i are the ten numbers
//! π_i = (m, m r_x, m r_y, m r_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz), with r the CoM and I
//! the inertia about the link frame's origin, both in the link frame; joint k with a motor
//! adds I_m n_r² (the rotor term of M). The torques u = M q̈ + c + g are linear in them:
//! u = W(q, q̇, q̈) π. Base parameters are the fewest linear combinations β of π with
//! u = W_B β: found from W stacked at random states, by QR (Gram–Schmidt) taking the
//! columns in order and keeping each that is not (to a relative 1e-8) in the span of those
//! kept, then β = π_B + K π_D with W_D = W_B K (Gautier 1990; Gautier & Khalil 1990).

use nalgebra::{DMatrix, DVector, Matrix3, Matrix3x6, SMatrix, Vector3};
use rand::{Rng, SeedableRng};

use crate::dynamics::spatial::{Force, Motion};
use crate::dynamics::{Data, kinematics, rnea};
use crate::rigid_body::skew;
use crate::robot::NumericModel;

/// Names of the ten standard parameters of a link, in the order of π_i.
pub const STANDARD: [&str; 10] = [
    "m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz",
];

/// Errors of the numeric identification machinery.
#[derive(Debug, thiserror::Error)]
pub enum NumericError {
    #[error("{robot}: {what}")]
    Invalid { robot: String, what: String },
    #[error("{robot}: check failed: {what}: relative error {rel:.3e} above {tol:.1e}")]
    CheckFailed {
        robot: String,
        what: String,
        rel: f64,
        tol: f64,
    },
}

impl NumericError {
    /// The same error naming `file` (the robot file) instead of the model's name.
    pub fn in_file(self, file: &str) -> NumericError {
        match self {
            NumericError::Invalid { what, .. } => NumericError::Invalid {
                robot: file.to_owned(),
                what,
            },
            NumericError::CheckFailed { what, rel, tol, .. } => NumericError::CheckFailed {
                robot: file.to_owned(),
                what,
                rel,
                tol,
            },
        }
    }
}

/// The standard parameters of `model`: ten per link, then I_m n_r² of each joint with a
/// motor (their names in [`standard_names`]).
pub fn standard_parameters(model: &NumericModel) -> Vec<f64> {
    let mut p = Vec::with_capacity(10 * model.dof() + model.dof());
    for l in &model.links {
        let h = l.com * l.mass;
        // Steiner: I_o = I_c + m (rᵀr 1 − r rᵀ).
        let io = l.inertia
            + (Matrix3::identity() * l.com.dot(&l.com) - l.com * l.com.transpose()) * l.mass;
        p.extend([
            l.mass,
            h.x,
            h.y,
            h.z,
            io[(0, 0)],
            io[(0, 1)],
            io[(0, 2)],
            io[(1, 1)],
            io[(1, 2)],
            io[(2, 2)],
        ]);
    }
    for j in &model.joints {
        if j.motor.is_some() {
            p.push(j.rotor_inertia);
        }
    }
    p
}

/// The names of [`standard_parameters`]: `m1`, `mx1`, ..., `Izz1`, ..., `Irot2`.
pub fn standard_names(model: &NumericModel) -> Vec<String> {
    let mut names = Vec::new();
    for i in 1..=model.links.len() {
        names.extend(STANDARD.iter().map(|s| format!("{s}{i}")));
    }
    for (k, j) in model.joints.iter().enumerate() {
        if j.motor.is_some() {
            names.push(format!("Irot{}", k + 1));
        }
    }
    names
}

/// The model with link `i`'s standard parameters set to `pi` (m > 0 required).
fn with_link(model: &mut NumericModel, i: usize, pi: &[f64; 10]) {
    let m = pi[0];
    let h = Vector3::new(pi[1], pi[2], pi[3]);
    let io = Matrix3::new(
        pi[4], pi[5], pi[6], pi[5], pi[7], pi[8], pi[6], pi[8], pi[9],
    );
    let r = h / m;
    let l = &mut model.links[i];
    l.mass = m;
    l.com = r;
    l.inertia = io - (Matrix3::identity() * r.dot(&r) - r * r.transpose()) * m;
}

const UNIT: [f64; 10] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0];

/// The model with the reference parameters π⁰ on every link and no rotors.
fn reference_model(model: &NumericModel) -> NumericModel {
    let mut reference = model.clone();
    for i in 0..model.links.len() {
        with_link(&mut reference, i, &UNIT);
    }
    for j in reference.joints.iter_mut() {
        j.rotor_inertia = 0.0;
    }
    reference
}

/// The torques u(π⁰) of the reference parameters at one state: every column of
/// [`rnea_column_regressor`] is a difference against them, so it carries an absolute
/// rounding error of a few ε |u(π⁰)|, and W β one of a few ε |u(π⁰)| Σ|β_j|. |u(π⁰)| is
/// also the size of the entries of W itself (unit parameters), so tolerances use this
/// scale for either construction.
pub fn reference_torques(model: &NumericModel, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
    let reference = reference_model(model);
    let mut data = Data::new(&reference);
    rnea(&reference, &mut data, q, qd, qdd).clone()
}

/// The 6 × 10 Newton–Euler block of one link, f = A(v, a) π_i: the spatial force
/// f = (n, f) the link needs (moment about its frame origin, in its frame) for the spatial
/// velocity v = (ω, v_O) and spatial acceleration a = (ω̇, a_O) of its frame (gravity
/// included in a as a_0 = (0, −g)), linear in its ten standard parameters
/// π_i = (m, h = m r, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz) (I about the frame origin):
///
/// f = m α + ω̇ × h + ω × (ω × h),  n = h × α + I ω̇ + ω × (I ω),  α = a_O + ω × v_O,
///
/// α being the classical acceleration of the frame origin. This is Featherstone's
/// f = I a + v ×* I v (2008, §2.13) with the ω × (h × v) + v × (ω × h) = h × (ω × v)
/// (Jacobi identity) collected; Atkeson, An & Hollerbach (1986), Khalil & Dombre (2002) §14.3.
/// Columns in the order of [`STANDARD`], rows (n, f).
pub fn link_regressor(v: &Motion, a: &Motion) -> LinkBlock {
    let (w, wd) = (v.w, a.w);
    let alpha = a.v + w.cross(&v.v);
    // I x = L(x) (I_xx, I_xy, I_xz, I_yy, I_yz, I_zz)ᵀ.
    let l = |x: &Vector3<f64>| {
        Matrix3x6::new(
            x.x, x.y, x.z, 0.0, 0.0, 0.0, //
            0.0, x.x, 0.0, x.y, x.z, 0.0, //
            0.0, 0.0, x.x, 0.0, x.y, x.z,
        )
    };
    let sw = skew(&w);
    let mut y = LinkBlock::zeros();
    y.fixed_view_mut::<3, 1>(3, 0).copy_from(&alpha);
    y.fixed_view_mut::<3, 3>(0, 1).copy_from(&(-skew(&alpha)));
    y.fixed_view_mut::<3, 3>(3, 1)
        .copy_from(&(skew(&wd) + sw * sw));
    y.fixed_view_mut::<3, 6>(0, 4)
        .copy_from(&(l(&wd) + sw * l(&w)));
    y
}

/// The block of one link's spatial force in its ten parameters (6 × 10, rows (n, f)).
pub type LinkBlock = SMatrix<f64, 6, 10>;

/// A link block algorithm, (v, a) ↦ A(v, a): [`link_regressor`], or another one under test.
pub type LinkRegressor = fn(&Motion, &Motion) -> LinkBlock;

/// The regressor of the standard parameters at one state by the direct Newton–Euler
/// construction: W (N × P) with u = M q̈ + c + g = W π. A forward pass gives each link's
/// spatial velocity and acceleration (v_i = v_{i−1} + S_i q̇_i, a_i = a_{i−1} + S_i q̈_i +
/// v_i × S_i q̇_i, a_0 = (0, −g), base coordinates), moved into the link frame
/// (ω_L = Rᵀω, v_L = Rᵀ(v_O + ω × p)); its block A_i = `link`(v_L, a_L) (6 × 10) is moved back
/// to base coordinates (n_O = R n + p × R f) and projected on the joint axes by the backward
/// pass u_k = S_kᵀ Σ_{i ≥ k} f_i: W[k, 10 i + j] = S_kᵀ X_iᵀ A_i e_j for k ≤ i, 0 above.
/// The rotor column of joint k is q̈_k in row k. Atkeson, An & Hollerbach (1986); Khalil &
/// Dombre (2002) §14.3. `q`, `qd`, `qdd`: N entries; `data` a workspace for `model`.
pub fn newton_euler_regressor_with(
    model: &NumericModel,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    link: LinkRegressor,
) -> DMatrix<f64> {
    let n = model.dof();
    assert!(
        qd.len() == n && qdd.len() == n,
        "qd and qdd must have {n} entries"
    );
    kinematics(model, data, q);
    let motors = model.joints.iter().filter(|j| j.motor.is_some()).count();
    let mut w = DMatrix::zeros(n, 10 * n + motors);
    let mut v = Motion::ZERO;
    let mut a = Motion {
        w: Vector3::zeros(),
        v: -model.gravity,
    };
    for i in 0..n {
        let s = data.motion[i];
        let sqd = s.scale(qd[i]);
        v = v.add(&sqd);
        a = a.add(&v.cross(&sqd)).add(&s.scale(qdd[i]));
        let (r, p) = (&data.rotation[i], &data.origin[i]);
        let rt = r.transpose();
        let to_link = |m: &Motion| Motion {
            w: rt * m.w,
            v: rt * (m.v + m.w.cross(p)),
        };
        let block = link(&to_link(&v), &to_link(&a));
        for j in 0..10 {
            let f = r * block.fixed_view::<3, 1>(3, j);
            let force = Force {
                n: r * block.fixed_view::<3, 1>(0, j) + p.cross(&f),
                f,
            };
            for k in 0..=i {
                w[(k, 10 * i + j)] = data.motion[k].dot(&force);
            }
        }
    }
    let mut c = 10 * n;
    for k in 0..n {
        if model.joints[k].motor.is_some() {
            w[(k, c)] = qdd[k];
            c += 1;
        }
    }
    w
}

/// [`newton_euler_regressor_with`] the block [`link_regressor`]: the standard regressor
/// W (N × P) at one state, u = W π.
pub fn newton_euler_regressor(
    model: &NumericModel,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> DMatrix<f64> {
    newton_euler_regressor_with(model, data, q, qd, qdd, link_regressor)
}

/// The regressor of the standard parameters at one state: W (N × P) with
/// u = M q̈ + c + g = W π, by [`newton_euler_regressor`] (a fresh workspace; loops should
/// call that with one). `q`, `qd`, `qdd`: N entries.
pub fn standard_regressor(
    model: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> DMatrix<f64> {
    let mut data = Data::new(model);
    newton_euler_regressor(model, &mut data, q, qd, qdd)
}

/// The same regressor by 10 N + 1 RNEA calls (the independent second computation of the
/// tests; slow): column (i, k) is u(π⁰ + e_k on link i) − u(π⁰) for the reference
/// parameters π⁰ (unit mass, CoM at the origin, unit inertia on every link), exact by
/// linearity of the Newton–Euler equations in π up to the rounding of two RNEA calls
/// (an absolute error of a few ε |u(π⁰)|, see [`reference_torques`]).
/// `q`, `qd`, `qdd`: N entries.
pub fn rnea_column_regressor(
    model: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> DMatrix<f64> {
    let n = model.dof();
    let mut reference = model.clone();
    for i in 0..model.links.len() {
        with_link(&mut reference, i, &UNIT);
    }
    for j in reference.joints.iter_mut() {
        j.rotor_inertia = 0.0;
    }
    let mut data = Data::new(&reference);
    let u0 = rnea(&reference, &mut data, q, qd, qdd).clone();
    let motors: Vec<usize> = (0..n)
        .filter(|&k| model.joints[k].motor.is_some())
        .collect();
    let mut w = DMatrix::zeros(n, 10 * model.links.len() + motors.len());
    let mut trial = reference.clone();
    for i in 0..model.links.len() {
        for k in 0..10 {
            let mut pi = UNIT;
            pi[k] += 1.0;
            with_link(&mut trial, i, &pi);
            let u = rnea(&trial, &mut data, q, qd, qdd);
            w.column_mut(10 * i + k).copy_from(&(u - &u0));
        }
        with_link(&mut trial, i, &UNIT);
    }
    for (c, &k) in motors.iter().enumerate() {
        w[(k, 10 * model.links.len() + c)] = qdd[k];
    }
    w
}

/// Base parameters: which standard parameters are kept, and how the others regroup.
#[derive(Debug, Clone)]
pub struct BaseParameters {
    /// Names of the standard parameters.
    pub names: Vec<String>,
    /// Their values for the model.
    pub standard: Vec<f64>,
    /// Indices (into `standard`) of the kept columns, in order.
    pub base: Vec<usize>,
    /// Indices of the standard parameters that never enter the model (zero columns).
    pub absent: Vec<usize>,
    /// The grouping relations: β_j = π_{base[j]} + Σ_d `relations[(j, d)]` π_{dependent[d]}
    /// (coefficients below 1e-10 of the largest shown as 0; `beta` is computed with the
    /// relations as solved).
    pub dependent: Vec<usize>,
    pub relations: DMatrix<f64>,
    /// The base parameter values β for the model.
    pub beta: Vec<f64>,
    /// The largest relative error of W_B β against RNEA at fresh random states.
    pub max_rel_err: f64,
    /// The tolerance that error was checked against (from the elimination cut and the
    /// condition of W_B, see [`base_parameters`]).
    pub tolerance: f64,
}

impl BaseParameters {
    /// The regressor of the base parameters at one state (N × p): the kept columns of
    /// [`standard_regressor`].
    pub fn regressor(
        &self,
        model: &NumericModel,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> DMatrix<f64> {
        self.regressor_with(model, &mut Data::new(model), q, qd, qdd)
    }

    /// [`BaseParameters::regressor`] with the workspace `data` (for loops over samples).
    pub fn regressor_with(
        &self,
        model: &NumericModel,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> DMatrix<f64> {
        newton_euler_regressor(model, data, q, qd, qdd).select_columns(&self.base)
    }

    /// The relations as text, one line per base parameter: `beta3 = Izz2 + 0.25 m2 ...`,
    /// a coefficient that is a short rational to the accuracy of the least squares (see
    /// [`exact_ratio`]) as that rational (`25/9`, `0.25`), any other one rounded.
    pub fn relations_text(&self) -> Vec<String> {
        (0..self.base.len())
            .map(|j| {
                let mut s = format!("beta{} = {}", j + 1, self.names[self.base[j]]);
                for (d, &pd) in self.dependent.iter().enumerate() {
                    let k = self.relations[(j, d)];
                    if k != 0.0 {
                        let sign = if k < 0.0 { " - " } else { " + " };
                        let shown = match exact_ratio(k.abs()) {
                            Some((1, 1)) => String::new(),
                            Some((p, 1)) => format!("{p} "),
                            Some((p, q)) if terminates(q) => format!("{} ", p as f64 / q as f64),
                            Some((p, q)) => format!("{p}/{q} "),
                            None => format!("{} ", crate::page::tex::num(k.abs())),
                        };
                        s.push_str(&format!("{sign}{shown}{}", self.names[pd]));
                    }
                }
                s
            })
            .collect()
    }
}

/// Largest denominator [`exact_ratio`] tries: products and squares of lengths with two
/// decimals (0.45² = 81/400) stay under it.
pub const MAX_RATIO_DENOMINATOR: u64 = 10_000;

/// The rational p/q (q ≤ [`MAX_RATIO_DENOMINATOR`], lowest terms) that `x ≥ 0` equals to
/// 1e-11 of max(1, x), if any: the first convergent of the continued fraction of `x` that
/// close. The grouping coefficients come from a least-squares fit accurate to about 1e-14
/// relative, so an exact ratio of the robot's numbers (1/0.36 = 25/9) is found, while a
/// number that is no short ratio has a convergent that close only by a coincidence of
/// odds about q²·1e-11 ≤ 1e-3.
pub fn exact_ratio(x: f64) -> Option<(u64, u64)> {
    if !(0.0..=1e12).contains(&x) {
        return None;
    }
    let tol = 1e-11 * x.max(1.0);
    // Convergents h/k of the continued fraction of x.
    let (mut h0, mut h1) = (0u64, 1u64);
    let (mut k0, mut k1) = (1u64, 0u64);
    let mut r = x;
    for _ in 0..64 {
        let a = r.floor();
        let a_int = a as u64;
        let h = a_int.checked_mul(h1)?.checked_add(h0)?;
        let k = a_int.checked_mul(k1)?.checked_add(k0)?;
        if k > MAX_RATIO_DENOMINATOR {
            return None;
        }
        if (x - h as f64 / k as f64).abs() <= tol {
            return Some((h, k));
        }
        (h0, h1, k0, k1) = (h1, h, k1, k);
        let frac = r - a;
        if frac <= 0.0 {
            return None;
        }
        r = 1.0 / frac;
    }
    None
}

/// True when 1/q has a finite decimal expansion (q = 2^a 5^b).
fn terminates(mut q: u64) -> bool {
    while q.is_multiple_of(2) {
        q /= 2;
    }
    while q.is_multiple_of(5) {
        q /= 5;
    }
    q == 1
}

/// A random state (q, q̇, q̈) with entries in [−π, π], [−2, 2], [−2, 2] (lengths N).
pub fn random_state(rng: &mut impl Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = (0..n)
        .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
        .collect();
    let qd = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
    let qdd = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
    (q, qd, qdd)
}

/// Relative threshold of the rank decision: a column whose distance to the span of
/// the kept ones is below 1e-8 of its norm is dependent (the regressor is accurate to
/// about 1e-15 relative, and a well-excited independent column is far above 1e-8).
const RANK_TOL: f64 = 1e-8;

/// Most entries of a stacked regressor (random states × joints × standard parameters in
/// [`base_parameters`], samples × joints × base parameters in `identify`): 2·10⁷ f64,
/// 160 MB, and a QR of at most a few seconds. The default 60 states of a 7-joint arm
/// need 60 · 7 · 77 ≈ 3·10⁴.
pub const MAX_STACKED_ENTRIES: usize = 20_000_000;

/// The check of [`base_parameters`] allows CHECK_FACTOR × the largest relative residual
/// of a column the elimination counted as dependent (see there).
const CHECK_FACTOR: f64 = 100.0;

/// The base parameters of `model` from `samples` random states (seeded by `seed`), checked
/// at as many fresh states: W_B β must equal RNEA's M q̈ + c + g relative to the scale
/// Σ_j |W_Bj β_j| + Σ_i |W_i π_i| + |u|, within a tolerance that follows the elimination
/// (the largest residual of a column counted as dependent, the condition of W_B) with a
/// floor of 1e-12 per joint for the rounding of the recursions; see the comments inside.
pub fn base_parameters(
    model: &NumericModel,
    samples: usize,
    seed: u64,
) -> Result<BaseParameters, NumericError> {
    let n = model.dof();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let names = standard_names(model);
    let pcount = names.len();
    let samples = samples.max(pcount.div_ceil(n.max(1)) * 2);
    let entries = samples.saturating_mul(n).saturating_mul(pcount);
    if entries > MAX_STACKED_ENTRIES {
        return Err(NumericError::Invalid {
            robot: model.name.clone(),
            what: format!(
                "{samples} random states of {n} joints and {pcount} standard parameters need a regressor of {entries} entries, above the limit of {MAX_STACKED_ENTRIES} (use fewer --states)"
            ),
        });
    }
    let mut stacked = DMatrix::zeros(samples * n, pcount);
    let mut data = Data::new(model);
    for s in 0..samples {
        let (q, qd, qdd) = random_state(&mut rng, n);
        let w = newton_euler_regressor(model, &mut data, &q, &qd, &qdd);
        stacked.rows_mut(s * n, n).copy_from(&w);
    }
    let max_norm = (0..pcount)
        .map(|c| stacked.column(c).norm())
        .fold(0.0, f64::max);
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let (mut base, mut dependent, mut absent) = (Vec::new(), Vec::new(), Vec::new());
    // The largest relative distance (below RANK_TOL) of a column declared dependent to
    // the span of the kept ones: what the regrouping leaves out, so the final check
    // must allow it (an exactly dependent column leaves ~1e-15).
    let mut cut: f64 = 0.0;
    for c in 0..pcount {
        let w = stacked.column(c).into_owned();
        let norm = w.norm();
        if norm <= 1e-12 * max_norm {
            absent.push(c);
            continue;
        }
        let mut r = w.clone();
        for _ in 0..2 {
            for b in &basis {
                let d = b.dot(&r);
                r -= b * d;
            }
        }
        let rn = r.norm();
        if rn > RANK_TOL * norm {
            basis.push(r / rn);
            base.push(c);
        } else {
            cut = cut.max(rn / norm);
            dependent.push(c);
        }
    }
    let wb = stacked.select_columns(&base);
    let wd = stacked.select_columns(&dependent);
    // The relations as solved (for β) and with the rounding noise of exact zeros
    // cleared (for the printed relations): clearing a tiny true coefficient (a product
    // of millimetre offsets in a URDF) must not change β, or the check below would
    // measure the clearing instead of the model.
    let (raw, relations) = if dependent.is_empty() {
        (DMatrix::zeros(base.len(), 0), DMatrix::zeros(base.len(), 0))
    } else {
        let svd = wb.clone().svd(true, true);
        let solve = |rhs: &DMatrix<f64>| {
            svd.solve(rhs, 1e-12).map_err(|e| NumericError::Invalid {
                robot: model.name.clone(),
                what: format!("grouping relations: {e}"),
            })
        };
        let mut k = solve(&wd)?;
        // One step of iterative refinement: K += W_B⁺ (W_D − W_B K).
        let correction = solve(&(&wd - &wb * &k))?;
        k += correction;
        // Relations are exact small numbers; clear the rounding noise of exact zeros.
        let raw = k.clone();
        let scale = k.amax().max(1.0);
        k.apply(|x| {
            if x.abs() < 1e-10 * scale {
                *x = 0.0
            }
        });
        (raw, k)
    };
    let standard = standard_parameters(model);
    let beta: Vec<f64> = (0..base.len())
        .map(|j| {
            standard[base[j]]
                + dependent
                    .iter()
                    .enumerate()
                    .map(|(d, &pd)| raw[(j, d)] * standard[pd])
                    .sum::<f64>()
        })
        .collect();
    let mut bp = BaseParameters {
        names,
        standard,
        base,
        absent,
        dependent,
        relations,
        beta,
        max_rel_err: 0.0,
        tolerance: 0.0,
    };
    // Verification at fresh states against RNEA of the model itself. The tolerance is
    // the one the elimination used: a column counted as dependent may lie up to `cut`
    // (≤ RANK_TOL) of its norm off the span of the kept ones, and its term π_d w_d is
    // then carried by β with that relative error; the scale holds every standard term
    // |w_i π_i| as well as the base terms and |u|. CHECK_FACTOR covers the gap between a
    // column norm over the stacked states and one entry at a fresh state; 1e-12 is the
    // floor for exactly dependent columns (both sides are sums of a few hundred rounded
    // products, ~1e-14).
    //
    // The relations K solve W_B K = W_D by least squares, which loses cond(W_B) · ε
    // (columns scaled to unit norm, so the units of the parameters do not count): a
    // well-conditioned arm keeps the floor, a real one (xarm7: links from 0.1 to 2 kg,
    // offsets of mm to 0.3 m) needs a little more.
    let cond = {
        let mut scaled = wb.clone();
        for mut c in scaled.column_iter_mut() {
            let norm = c.norm();
            if norm > 0.0 {
                c /= norm;
            }
        }
        let sv = scaled.singular_values();
        if sv.is_empty() {
            1.0
        } else {
            sv.max() / sv.min()
        }
    };
    //
    // The floor is the rounding of the two recursions themselves, which the scale of
    // the terms does not see: each of the N link transforms rounds quantities (spatial
    // forces on long levers, the gravity of the links beyond) that can be far larger than
    // the torque they project to, so it grows with N: 1e-12 per joint (xarm7 reaches
    // 1.1e-12 on some seeds with exactly dependent columns and a condition of 5).
    let rounding = CHECK_FACTOR * f64::EPSILON * cond;
    let floor = 1e-12 * n.max(1) as f64;
    let tol = (CHECK_FACTOR * cut)
        .max(rounding)
        .clamp(floor, CHECK_FACTOR * RANK_TOL);
    for _ in 0..samples.min(20) {
        let (q, qd, qdd) = random_state(&mut rng, n);
        let w = newton_euler_regressor(model, &mut data, &q, &qd, &qdd);
        let u = rnea(model, &mut data, &q, &qd, &qdd).clone();
        for k in 0..n {
            let terms: Vec<f64> = (0..bp.base.len())
                .map(|j| w[(k, bp.base[j])] * bp.beta[j])
                .collect();
            let ya: f64 = terms.iter().sum();
            let standard_terms: f64 = (0..pcount)
                .map(|i| (w[(k, i)] * bp.standard[i]).abs())
                .sum();
            let scale = terms.iter().map(|t| t.abs()).sum::<f64>()
                + standard_terms
                + u[k].abs()
                + f64::MIN_POSITIVE;
            bp.max_rel_err = bp.max_rel_err.max((ya - u[k]).abs() / scale);
        }
    }
    bp.tolerance = tol;
    if bp.max_rel_err > tol {
        return Err(NumericError::CheckFailed {
            robot: model.name.clone(),
            what: format!(
                "W_B beta = M qdd + c + g at random states (tolerance from the elimination cut {cut:.1e} and the condition {cond:.1e} of W_B)"
            ),
            rel: bp.max_rel_err,
            tol,
        });
    }
    Ok(bp)
}
