//! The exact Lagrangian model: kinetic energy by König, M(q), g(q), Christoffel
//! symbols, c, S, Ṁ, and the non-conservative terms.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix3xX, Vector3};

use super::chain::SymbolicRobot;
use crate::dynamics::{com_jacobians, potential_energy};
use crate::robot::JointKind;
use crate::symbolic::Expr;

/// Per-link kinematic and energy terms.
#[derive(Debug, Clone)]
pub struct LinkTerms {
    /// CoM position r_{0,ci}(q) in the base frame.
    pub r_c: Vector3<Expr>,
    /// CoM velocity v_ci = J_Li q̇ in the base frame.
    pub v_c: Vector3<Expr>,
    /// Angular velocity ω_i = J_Ai q̇ in the base frame.
    pub omega: Vector3<Expr>,
    /// Angular velocity expressed in the link frame, ^iω_i = R_iᵀ ω_i.
    pub omega_local: Vector3<Expr>,
    /// T_i = ½ m_i v_ciᵀ v_ci + ½ ^iω_iᵀ I_ci ^iω_i.
    pub kinetic: Expr,
    /// The partial Jacobians J_Li(q), J_Ai(q) (3 × N, zero columns past joint i).
    pub j_l: Matrix3xX<Expr>,
    pub j_a: Matrix3xX<Expr>,
    /// ^0R_i(q), the orientation of the link frame.
    pub rotation: Matrix3<Expr>,
    /// m_i and the constant ^iI_ci in the link frame.
    pub mass: Expr,
    pub inertia: Matrix3<Expr>,
}

/// The terms of the k-th Euler–Lagrange equation, d/dt(∂L/∂q̇_k) − ∂L/∂q_k = u_k, with
/// L = T − U (course notes, "Applying Euler–Lagrange equations").
#[derive(Debug, Clone)]
pub struct EulerLagrangeTerms {
    /// ∂L/∂q̇_k = Σ_j m_kj q̇_j.
    pub dl_dqd: Expr,
    /// d/dt(∂L/∂q̇_k) = Σ_j m_kj q̈_j + Σ_{i,j} ∂m_kj/∂q_i q̇_i q̇_j.
    pub ddt_dl_dqd: Expr,
    /// ∂L/∂q_k = ½ Σ_{i,j} ∂m_ij/∂q_k q̇_i q̇_j − ∂U/∂q_k.
    pub dl_dq: Expr,
}

/// Everything the derivation states, as exact values.
#[derive(Debug, Clone)]
pub struct SymbolicData {
    pub n: usize,
    pub kinds: Vec<JointKind>,
    pub links: Vec<LinkTerms>,
    /// Kinetic energy of the rotors, ½ I_m n_r² q̇_k², per joint (zero without motor).
    pub rotor_kinetic: Vec<Expr>,
    /// T = Σ T_i + rotors.
    pub t: Expr,
    /// M(q), from T: m_kj = ∂²T/∂q̇_k∂q̇_j.
    pub m: DMatrix<Expr>,
    /// U(q) = −Σ m_i gᵀ r_{0,ci}.
    pub u: Expr,
    /// g(q) = (∂U/∂q)ᵀ.
    pub g: DVector<Expr>,
    /// ∂M/∂q_k, k = 1..N.
    pub dm: Vec<DMatrix<Expr>>,
    /// C_k(q), entry (i, j) = c_kij.
    pub christoffel: Vec<DMatrix<Expr>>,
    /// c_k = q̇ᵀ C_k q̇.
    pub c: DVector<Expr>,
    /// S with s_kj = Σ_i c_kij q̇_i.
    pub s: DMatrix<Expr>,
    /// Another factorization of c (c = S' q̇), with Ṁ − 2S' not skew-symmetric where one
    /// exists (None for N = 1, where the factorization is unique).
    pub s_alt: Option<DMatrix<Expr>>,
    /// Ṁ = Σ_i ∂M/∂q_i q̇_i.
    pub mdot: DMatrix<Expr>,
    /// The Euler–Lagrange equations applied to L = T − U, one entry per joint, computed
    /// directly from T and U (not from M, C_k and g).
    pub euler_lagrange: Vec<EulerLagrangeTerms>,
    /// The factorization of the course notes' vector-format derivation (appendix):
    /// S_v = Σ_i (∂M_i/∂q − ½ (∂M_i/∂q)ᵀ) q̇_i, with M_i the i-th column of M.
    pub s_vector: DMatrix<Expr>,
    /// Viscous friction coefficient on the link side per joint: b_l + b_m n_r².
    pub damping: Vec<Option<Expr>>,
    /// Reduction ratio per joint with a motor.
    pub n_r: Vec<Option<Expr>>,
    /// J_tipᵀ F for a tip force, if any.
    pub tip_torque: Option<DVector<Expr>>,
    /// The tip force components, if any.
    pub tip_force: Option<Vector3<Expr>>,
    /// The gravity vector as the robot file writes it ([`SymbolicRobot::gravity_written`]).
    pub gravity_written: Vector3<Expr>,
}

/// ½ xᵀ A y for vectors of expressions.
fn dot(a: &Vector3<Expr>, b: &Vector3<Expr>) -> Expr {
    a.iter().zip(b.iter()).map(|(x, y)| x * y).sum()
}

/// Derives the model of `robot` (built by [`super::chain::symbolic_robot`]), without a
/// size limit.
pub fn symbolic_data(robot: &SymbolicRobot) -> SymbolicData {
    symbolic_data_within(robot, u64::MAX, &mut |_| {})
        .expect("an unlimited derivation has no budget to exceed")
}

/// A derivation stopped by its term budget: `stage` needed `size` terms (or term
/// products), more than `limit` allows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TooLarge {
    pub stage: String,
    pub size: u128,
    pub limit: u128,
}

/// Bounds the work of one derivation: every value it builds has at most `max_terms`
/// terms, and every heavy product (the squares of the velocities in T) at most
/// 100 × `max_terms` term products, checked *before* it is formed.
struct Guard {
    max_terms: u128,
}

impl Guard {
    fn value(&self, stage: impl Fn() -> String, e: &Expr) -> Result<(), TooLarge> {
        let size = e.n_terms() as u128;
        if size > self.max_terms {
            return Err(TooLarge {
                stage: stage(),
                size,
                limit: self.max_terms,
            });
        }
        Ok(())
    }

    fn product(
        &self,
        stage: impl Fn() -> String,
        a: &[&Expr],
        b: &[&Expr],
    ) -> Result<(), TooLarge> {
        let work: u128 = a
            .iter()
            .zip(b)
            .map(|(x, y)| x.n_terms() as u128 * y.n_terms() as u128)
            .sum();
        let limit = self.max_terms.saturating_mul(100);
        if work > limit {
            return Err(TooLarge {
                stage: stage(),
                size: work,
                limit,
            });
        }
        Ok(())
    }
}

/// [`symbolic_data`] with a term budget (`max_terms` per value, see `Guard`) and a
/// progress report: `progress` is called with the name of each stage as it starts.
pub fn symbolic_data_within(
    robot: &SymbolicRobot,
    max_terms: u64,
    progress: &mut dyn FnMut(&str),
) -> Result<SymbolicData, TooLarge> {
    let guard = Guard {
        max_terms: max_terms as u128,
    };
    let chain = &robot.chain;
    let n = chain.joints.len();
    let qd = DVector::from_fn(n, |i, _| Expr::qd(i as u32 + 1));
    let jac = com_jacobians(chain);
    let half = Expr::ratio(1, 2);

    let mut links = Vec::with_capacity(n);
    let mut t = Expr::zero();
    for i in 0..n {
        progress(&format!("kinetic energy of link {} of {n}", i + 1));
        let link = &chain.links[i];
        let v_c: Vector3<Expr> = &jac.linear[i] * &qd;
        let omega: Vector3<Expr> = &jac.angular[i] * &qd;
        let r = &jac.kinematics.rotations[i + 1];
        let omega_local: Vector3<Expr> = r.transpose() * &omega;
        let stage = || format!("the kinetic energy of link {}", i + 1);
        let v: Vec<&Expr> = v_c.iter().collect();
        guard.product(stage, &v, &v)?;
        let trans = &half * &link.mass * dot(&v_c, &v_c);
        let i_omega = &link.inertia * &omega_local;
        let w: Vec<&Expr> = omega_local.iter().collect();
        let iw: Vec<&Expr> = i_omega.iter().collect();
        guard.product(stage, &w, &iw)?;
        let rot = &half * dot(&omega_local, &i_omega);
        let kinetic = trans + rot;
        guard.value(stage, &kinetic)?;
        t += &kinetic;
        guard.value(|| "the kinetic energy T".to_owned(), &t)?;
        links.push(LinkTerms {
            r_c: jac.kinematics.coms[i].clone(),
            v_c,
            omega,
            omega_local,
            kinetic,
            j_l: jac.linear[i].clone(),
            j_a: jac.angular[i].clone(),
            rotation: r.clone(),
            mass: link.mass.clone(),
            inertia: link.inertia.clone(),
        });
    }
    let mut rotor_kinetic = Vec::with_capacity(n);
    for (k, motor) in chain.motors.iter().enumerate() {
        let e = match motor {
            Some((i_m, n_r)) => &half * i_m * n_r * n_r * Expr::qd(k as u32 + 1).pow(2),
            None => Expr::zero(),
        };
        t += &e;
        rotor_kinetic.push(e);
    }

    progress("inertia matrix M(q) and gravity g(q)");
    // m_kj = ∂²T/∂q̇_k ∂q̇_j (T is a quadratic form in q̇).
    let dt: Vec<Expr> = (0..n).map(|k| t.diff_qd(k as u32 + 1)).collect();
    let mut m = DMatrix::from_element(n, n, Expr::zero());
    for k in 0..n {
        for j in k..n {
            let e = dt[k].diff_qd(j as u32 + 1);
            m[(j, k)] = e.clone();
            m[(k, j)] = e;
        }
    }

    let u = potential_energy(chain);
    let g = DVector::from_fn(n, |k, _| u.diff_q(k as u32 + 1));

    for e in g.iter() {
        guard.value(|| "g(q)".to_owned(), e)?;
    }
    progress("Christoffel symbols and c(q, q̇)");
    let dm: Vec<DMatrix<Expr>> = (0..n).map(|k| m.map(|e| e.diff_q(k as u32 + 1))).collect();
    let christoffel: Vec<DMatrix<Expr>> = (0..n)
        .map(|k| {
            DMatrix::from_fn(n, n, |i, j| {
                &half * (&dm[j][(i, k)] + &dm[i][(j, k)] - &dm[k][(i, j)])
            })
        })
        .collect();
    let c = DVector::from_fn(n, |k, _| {
        let ck = &christoffel[k];
        let mut sum = Expr::zero();
        for i in 0..n {
            for j in 0..n {
                if !ck[(i, j)].is_zero() {
                    sum += &ck[(i, j)] * &qd[i] * &qd[j];
                }
            }
        }
        sum
    });
    for e in c.iter() {
        guard.value(|| "c(q, q̇)".to_owned(), e)?;
    }
    progress("factorizations S, S' and Ṁ");
    let s = DMatrix::from_fn(n, n, |k, j| {
        (0..n).map(|i| &christoffel[k][(i, j)] * &qd[i]).sum()
    });
    let mut mdot = DMatrix::from_element(n, n, Expr::zero());
    for (i, d) in dm.iter().enumerate() {
        mdot += d * qd[i].clone();
    }
    let s_alt = alternative_factorization(&dm, &qd, &s, &mdot);
    progress("Euler–Lagrange equations");
    let euler_lagrange = (0..n)
        .map(|k| {
            let dl_dqd = dt[k].clone();
            // T is polynomial in q, q̇ and the trigonometric functions of q: its time
            // derivative always exists.
            let ddt_dl_dqd = dl_dqd.time_derivative().unwrap_or_else(|_| Expr::zero());
            let dl_dq = t.diff_q(k as u32 + 1) - &g[k];
            EulerLagrangeTerms {
                dl_dqd,
                ddt_dl_dqd,
                dl_dq,
            }
        })
        .collect();
    // (∂M_i/∂q)_{kj} = ∂m_ki/∂q_j, so (S_v)_{kj} = Σ_i (∂m_ki/∂q_j − ½ ∂m_ji/∂q_k) q̇_i.
    let s_vector = DMatrix::from_fn(n, n, |k, j| {
        (0..n)
            .map(|i| (&dm[j][(k, i)] - &half * &dm[k][(j, i)]) * &qd[i])
            .sum::<Expr>()
    });

    let n_r = chain
        .motors
        .iter()
        .map(|m| m.as_ref().map(|(_, n)| n.clone()))
        .collect();

    let damping = robot.damping.clone();
    let (tip_torque, tip_force) = match &robot.tip {
        Some((point, force)) => {
            let last = n;
            let p = &jac.kinematics.origins[last] + &jac.kinematics.rotations[last] * point;
            let tau = DVector::from_fn(n, |k, _| {
                (0..3).map(|r| p[r].diff_q(k as u32 + 1) * &force[r]).sum()
            });
            (Some(tau), Some(force.clone()))
        }
        None => (None, None),
    };

    Ok(SymbolicData {
        n,
        kinds: chain.joints.iter().map(|j| j.kind).collect(),
        links,
        rotor_kinetic,
        t,
        m,
        u,
        g,
        dm,
        christoffel,
        c,
        s,
        s_alt,
        mdot,
        euler_lagrange,
        s_vector,
        damping,
        n_r,
        tip_torque,
        tip_force,
        gravity_written: robot.gravity_written.clone(),
    })
}

/// The factorization of the scalar derivation, s'_kj = Σ_i (∂m_kj/∂q_i − ½ ∂m_ij/∂q_k) q̇_i:
/// it also satisfies c = S' q̇ but in general not the skew-symmetry of Ṁ − 2S'. When it
/// happens to coincide with a skew-compatible one (e.g. constant M), S + X with
/// X = (q̇_2 e_1ᵀ − q̇_1 e_1 e_2ᵀ ...) is used instead: X q̇ = 0 and Ṁ − 2X is not skew.
fn alternative_factorization(
    dm: &[DMatrix<Expr>],
    qd: &DVector<Expr>,
    s: &DMatrix<Expr>,
    mdot: &DMatrix<Expr>,
) -> Option<DMatrix<Expr>> {
    let n = qd.len();
    if n < 2 {
        return None;
    }
    let half = Expr::ratio(1, 2);
    let scalar = DMatrix::from_fn(n, n, |k, j| {
        (0..n)
            .map(|i| (&dm[i][(k, j)] - &half * &dm[k][(i, j)]) * &qd[i])
            .sum::<Expr>()
    });
    let skew = |a: &DMatrix<Expr>| crate::symbolic::is_skew_symmetric(&(mdot - a * Expr::int(2)));
    if !skew(&scalar) {
        return Some(scalar);
    }
    let mut x = s.clone();
    x[(0, 0)] += &qd[1];
    x[(0, 1)] -= &qd[0];
    Some(x)
}
