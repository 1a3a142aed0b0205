//! The fast `f64` algorithms: CRBA, RNEA, gravity, Christoffel symbols, forward dynamics,
//! energies. All work in base-frame spatial coordinates (Featherstone 2008, ch. 5–6) with
//! fixed-size 3D storage and write into a preallocated [`Data`]; none allocates.

use nalgebra::{DMatrix, DVector};

use super::kinematics::{body_inertias, composite_inertias, kinematics};
use super::spatial::{Force, Motion};
use super::{Data, NumericModel};

fn check_len(name: &str, v: &[f64], n: usize) {
    assert_eq!(v.len(), n, "{name} must have {n} entries (got {})", v.len());
}

/// Inertia matrix M(q) (N×N) by the composite-rigid-body algorithm:
/// `m_ij = S_iᵀ I^c_j S_j` for i ≤ j, with `I^c_j = Σ_{k≥j} I_k` the composite inertia of
/// links j..N and `S_i` the joint motion subspace, plus the rotor term `I_m n_r²` on the
/// diagonal (course notes, pendulum). Reference: Featherstone (2008) §6.2.
/// `q`: N entries. Result in `data.m`.
pub fn crba<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    let n = model.dof();
    kinematics(model, data, q);
    body_inertias(model, data);
    composite_inertias(model, data);
    for j in 0..n {
        let f = data.composite[j].apply(&data.motion[j]);
        data.composite_axis[j] = f;
        for i in 0..j {
            let v = data.motion[i].dot(&f);
            data.m[(i, j)] = v;
            data.m[(j, i)] = v;
        }
        data.m[(j, j)] = data.motion[j].dot(&f) + model.joints[j].rotor_inertia;
    }
    &data.m
}

/// Recursive Newton–Euler pass in base coordinates; leaves in `data.force[i]` the total
/// spatial force transmitted by joint i (links i..N).
/// `v_i = v_{i-1} + S_i q̇_i`, `a_i = a_{i-1} + S_i q̈_i + v_i × S_i q̇_i`, `a_0 = (0, −g)`,
/// `f_i = I_i a_i + v_i ×* I_i v_i`, `F_i = f_i + F_{i+1}`. Featherstone (2008) §5.3.
fn newton_euler(
    model: &NumericModel,
    data: &mut Data,
    qd: &[f64],
    qdd: Option<&[f64]>,
    with_gravity: bool,
) {
    let n = model.dof();
    let mut v = Motion::ZERO;
    let mut a = if with_gravity {
        Motion {
            w: nalgebra::Vector3::zeros(),
            v: -model.gravity,
        }
    } else {
        Motion::ZERO
    };
    for i in 0..n {
        let s = data.motion[i];
        let sqd = s.scale(qd[i]);
        v = v.add(&sqd);
        a = a.add(&v.cross(&sqd));
        if let Some(qdd) = qdd {
            a = a.add(&s.scale(qdd[i]));
        }
        let inertia = &data.body[i];
        let h = inertia.apply(&v);
        data.force[i] = inertia.apply(&a).add(&v.cross_force(&h));
    }
    for i in (0..n.saturating_sub(1)).rev() {
        let next = data.force[i + 1];
        data.force[i] = data.force[i].add(&next);
    }
}

/// Inverse dynamics `u = M(q) q̈ + c(q, q̇) + g(q)` by the recursive Newton–Euler algorithm
/// (`u_i = S_iᵀ F_i + I_m n_r² q̈_i`); Featherstone (2008) §5.3, Siciliano et al. §7.5.
/// `q`, `qd`, `qdd`: N entries. Result in `data.u`.
pub fn rnea<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'a DVector<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    check_len("qdd", qdd, n);
    kinematics(model, data, q);
    body_inertias(model, data);
    newton_euler(model, data, qd, Some(qdd), true);
    for i in 0..n {
        data.u[i] = data.motion[i].dot(&data.force[i]) + model.joints[i].rotor_inertia * qdd[i];
    }
    &data.u
}

/// Coriolis and centrifugal vector `c(q, q̇)` with `c_k = q̇ᵀ C_k(q) q̇` (course notes), computed
/// independently of the Christoffel symbols as the Newton–Euler pass with q̈ = 0 and
/// without gravity. `q`, `qd`: N entries. Result in `data.c`.
pub fn coriolis_vector<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DVector<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    kinematics(model, data, q);
    body_inertias(model, data);
    newton_euler(model, data, qd, None, false);
    for i in 0..n {
        data.c[i] = data.motion[i].dot(&data.force[i]);
    }
    &data.c
}

/// Gravity vector `g(q) = (∂U/∂q)ᵀ` with `U = −Σ m_i gᵀ r_ci`: `g_i = S_iᵀ F_i` where
/// `F_i = (−H_i × g, −M_i g)`, `M_i = Σ_{k≥i} m_k`, `H_i = Σ_{k≥i} m_k r_ck` (the Newton–Euler
/// pass at rest). `q`: N entries. Result in `data.g`.
pub fn gravity<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a DVector<f64> {
    let n = model.dof();
    kinematics(model, data, q);
    let g = model.gravity;
    let mut mass = 0.0;
    let mut h = nalgebra::Vector3::zeros();
    for i in (0..n).rev() {
        let m = model.links[i].mass;
        mass += m;
        h += data.com[i] * m;
        let f = Force {
            n: -h.cross(&g),
            f: -g * mass,
        };
        data.g[i] = data.motion[i].dot(&f);
    }
    &data.g
}

/// The partial derivatives `∂M/∂q_k` (N matrices N×N), exact, in closed form from the
/// composite inertias. With `S_i` the joint motion subspaces, `F_j = I^c_j S_j` and
/// `∂S_i/∂q_k = S_k × S_i` (k < i), for i ≤ j:
///
/// * k ≤ i: `∂m_ij/∂q_k = 0` (so M never depends on q_1);
/// * i < k ≤ j: `∂m_ij/∂q_k = −(S_k × S_i)ᵀ F_j`;
/// * j < k: `∂m_ij/∂q_k = −(S_k × S_i)ᵀ I^c_k S_j − (S_k × S_j)ᵀ I^c_k S_i`.
///
/// Derived by differentiating `m_ij = S_iᵀ I^c_j S_j` with `∂I/∂q_k = S_k×* I − I S_k×`
/// (cf. Featherstone 2008 §6.2 and Carpentier & Mansard 2018). `q`: N entries.
/// Result in `data.dm`.
pub fn inertia_matrix_partials<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
) -> &'a [DMatrix<f64>] {
    let n = model.dof();
    kinematics(model, data, q);
    body_inertias(model, data);
    composite_inertias(model, data);
    for j in 0..n {
        data.composite_axis[j] = data.composite[j].apply(&data.motion[j]);
    }
    for k in 0..n {
        let sk = data.motion[k];
        for i in 0..k {
            // I^c_k S_i and S_k × S_i for the links before k.
            data.scratch_force[i] = data.composite[k].apply(&data.motion[i]);
            data.acc[i] = sk.cross(&data.motion[i]);
        }
        let dm = &mut data.dm[k];
        dm.fill(0.0);
        for i in 0..k {
            let xi = data.acc[i];
            for j in i..n {
                let v = if k <= j {
                    -xi.dot(&data.composite_axis[j])
                } else {
                    -xi.dot(&data.scratch_force[j]) - data.acc[j].dot(&data.scratch_force[i])
                };
                dm[(i, j)] = v;
                dm[(j, i)] = v;
            }
        }
    }
    &data.dm
}

/// Christoffel symbols of the first kind, `c_kij = ½ (∂m_kj/∂q_i + ∂m_ki/∂q_j − ∂m_ij/∂q_k)`,
/// as the N symmetric matrices `C_k(q) = ½ (∂M_k/∂q + (∂M_k/∂q)ᵀ − ∂M/∂q_k)`, entry (i, j) =
/// `c_kij` (course notes). Exact, from [`inertia_matrix_partials`]. `q`: N entries.
/// Result in `data.christoffel` (also fills `data.dm`).
pub fn christoffel<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a [DMatrix<f64>] {
    let n = model.dof();
    inertia_matrix_partials(model, data, q);
    for k in 0..n {
        for i in 0..n {
            for j in i..n {
                let v = 0.5 * (data.dm[i][(k, j)] + data.dm[j][(k, i)] - data.dm[k][(i, j)]);
                data.christoffel[k][(i, j)] = v;
                data.christoffel[k][(j, i)] = v;
            }
        }
    }
    &data.christoffel
}

/// Factorization matrix `S(q, q̇)` with `s_kj = Σ_i c_kij q̇_i`, so that `c = S q̇` and
/// `Ṁ − 2S` is skew-symmetric (course notes). `q`, `qd`: N entries. Result in `data.s`.
pub fn factorization_matrix<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DMatrix<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    christoffel(model, data, q);
    for k in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for i in 0..n {
                s += data.christoffel[k][(i, j)] * qd[i];
            }
            data.s[(k, j)] = s;
        }
    }
    &data.s
}

/// Time derivative of the inertia matrix, `Ṁ(q, q̇) = Σ_k (∂M/∂q_k) q̇_k`.
/// `q`, `qd`: N entries. Result in `data.mdot`.
pub fn inertia_matrix_derivative<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DMatrix<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    inertia_matrix_partials(model, data, q);
    data.mdot.fill(0.0);
    for k in 0..n {
        let (dm, mdot) = (&data.dm[k], &mut data.mdot);
        for (o, d) in mdot.iter_mut().zip(dm.iter()) {
            *o += qd[k] * d;
        }
    }
    &data.mdot
}

/// Error of [`forward_dynamics`]: M(q) is not numerically positive definite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the inertia matrix is not positive definite (pivot {pivot} of the Cholesky factorization is {value:e})"
)]
pub struct NotPositiveDefinite {
    pub pivot: usize,
    pub value: f64,
}

/// Forward dynamics `q̈ = M(q)⁻¹ (u − c(q, q̇) − g(q))`: M by [`crba`], `c + g` by one
/// Newton–Euler pass with q̈ = 0, then an in-place Cholesky solve `M = L Lᵀ`
/// (Featherstone 2008 §6.1). `q`, `qd`, `u`: N entries. Result in `data.qdd`.
pub fn forward_dynamics<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
) -> Result<&'a DVector<f64>, NotPositiveDefinite> {
    let n = model.dof();
    check_len("u", u, n);
    crba(model, data, q);
    newton_euler(model, data, qd, None, true);
    for i in 0..n {
        data.rhs[i] = u[i] - data.motion[i].dot(&data.force[i]);
    }
    // Cholesky M = L Lᵀ, L stored in the lower triangle of data.chol.
    let (l, m) = (&mut data.chol, &data.m);
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > 0.0) {
            return Err(NotPositiveDefinite {
                pivot: j + 1,
                value: d,
            });
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    // Solve L y = rhs, then Lᵀ x = y.
    let x = &mut data.qdd;
    for i in 0..n {
        let mut s = data.rhs[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    Ok(&data.qdd)
}

/// Kinetic energy `T = ½ q̇ᵀ M(q) q̇` (includes the rotors). `q`, `qd`: N entries.
pub fn kinetic_energy(model: &NumericModel, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    let n = model.dof();
    check_len("qd", qd, n);
    crba(model, data, q);
    let mut t = 0.0;
    for i in 0..n {
        for j in 0..n {
            t += qd[i] * data.m[(i, j)] * qd[j];
        }
    }
    0.5 * t
}

/// Potential energy of gravity `U = −Σ m_i gᵀ r_ci` (reference `U_0 = 0` at the base origin).
/// `q`: N entries.
pub fn gravitational_energy(model: &NumericModel, data: &mut Data, q: &[f64]) -> f64 {
    kinematics(model, data, q);
    let mut u = 0.0;
    for i in 0..model.dof() {
        u -= model.links[i].mass * model.gravity.dot(&data.com[i]);
    }
    u
}

/// Viscous friction force `−(b_l + b_m n_r²) q̇_i` per joint (course notes, pendulum), written
/// into `out` (N entries).
pub fn friction_force(model: &NumericModel, qd: &[f64], out: &mut DVector<f64>) {
    for (i, j) in model.joints.iter().enumerate() {
        out[i] = -j.damping * qd[i];
    }
}

/// Generalized force of the tip force, `J_tip(q)ᵀ F` (zero without a tip force), where
/// `J_tip` is the linear Jacobian of the tip point (course notes: `l cos θ F_x` for the
/// pendulum). `q`: N entries. Result in `data.tip`.
pub fn tip_force<'a>(model: &NumericModel, data: &'a mut Data, q: &[f64]) -> &'a DVector<f64> {
    let n = model.dof();
    data.tip.fill(0.0);
    let Some(tip) = &model.tip else {
        return &data.tip;
    };
    kinematics(model, data, q);
    let p = data.origin[n - 1] + data.rotation[n - 1] * tip.point;
    for i in 0..n {
        let s = &data.motion[i];
        let column = s.v + s.w.cross(&p);
        data.tip[i] = column.dot(&tip.force);
    }
    &data.tip
}
