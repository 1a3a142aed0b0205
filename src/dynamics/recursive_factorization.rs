//! The factorization matrix S(q, q̇) by a recursive O(N²) algorithm over spatial quantities
//! (the route of Pinocchio's `computeCoriolisMatrix`), without the N³ Christoffel symbols.

use nalgebra::DMatrix;

use super::check_len;
use super::kinematics::{body_inertias, composite_inertias, kinematics};
use super::spatial::{Force, SpatialInertia};
use super::{Data, NumericModel};

/// Factorization matrix `S(q, q̇)` (N×N) by a recursive algorithm; it is the **Christoffel**
/// S of the course notes, `s_kj = Σ_i c_kij q̇_i`, entry by entry (shown below), computed in
/// O(N²) instead of the O(N³) of [`factorization_matrix`](super::factorization_matrix).
/// `q`, `qd`: N entries. Result in `data.s`.
///
/// **Derivation.** In base coordinates, with `J_k = [S_1 ⋯ S_k 0 ⋯ 0]` the Jacobian of link
/// k (joint motion subspaces `S_i`), `I_k` its spatial inertia and `v_k = J_k q̇` its
/// velocity, `M = Σ_k J_kᵀ I_k J_k` (plus the constant rotor terms, which do not enter S).
/// Echeandia & Wensing (2021) factor the body terms with
///
/// `B_k = ½ (v_k ×* I_k − I_k v_k× + (I_k v_k) ×̄*)`, where `(f ×̄*) x = x ×* f`,
///
/// and set `S = Σ_k J_kᵀ (B_k J_k + I_k J̇_k)`. Then
/// * `S q̇ = Σ_k J_kᵀ (v_k ×* I_k v_k + I_k J̇_k q̇) = c`, the Newton–Euler bias force;
/// * `Ṁ − 2S = Σ_k (J̇_kᵀ I_k J_k − J_kᵀ I_k J̇_k) − J_kᵀ ((I_k v_k) ×̄*) J_k` is
///   skew-symmetric, because `İ_k = v_k ×* I_k − I_k v_k×` and `u · (f ×̄* w) = (u × w) · f`
///   is antisymmetric in (u, w);
/// * `S(q, u) w = S(q, w) u` for all u, w: with `U = J_k u`, `W = J_k w`,
///   `B_k(U) W − B_k(W) U = −I_k (U × W)` while `J̇_k(u) w − J̇_k(w) u = U × W`
///   (from `Ṡ_i = v_i × S_i`). A factorization that is symmetric in this sense and makes
///   `Ṁ − 2S` skew-symmetric is unique — `∂m_ij/∂q_k = Γ_ijk + Γ_jik` with `Γ_ijk = Γ_ikj`
///   solves to the Christoffel symbols, as for the Levi-Civita connection — so this S is
///   the Christoffel one (the property tests compare it with that route).
///
/// **Recursion.** With `B_k = ½ (İ_k + (I_k v_k) ×̄*)` and the composites
/// `I^c_j = Σ_{k≥j} I_k`, `İ^c_j = Σ_{k≥j} İ_k`, `H^c_j = Σ_{k≥j} I_k v_k` (one backward
/// sweep), the transpose `((f ×̄*))ᵀ = −(f ×̄*)` and the per-joint forces
/// `F_j = I^c_j S_j`, `D_j = İ^c_j S_j`, `G_j = S_j ×* H^c_j`, `E_j = I^c_j Ṡ_j`:
///
/// * `s_ij = S_iᵀ (½ (D_j + G_j) + E_j)` for i ≤ j,
/// * `s_ji = S_iᵀ ½ (D_j − G_j) + Ṡ_iᵀ F_j` for i < j.
///
/// References: S. Echeandia and P. M. Wensing, "Numerical methods to compute the Coriolis
/// matrix and Christoffel symbols for rigid-body systems", J. Comput. Nonlinear Dynam. 16
/// (2021) 091004; Featherstone (2008) §2.12–2.14 (spatial cross products, İ), §6.2.
pub fn recursive_factorization_matrix<'a>(
    model: &NumericModel,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DMatrix<f64> {
    let n = model.dof();
    check_len("qd", qd, n);
    coriolis_quantities(model, data, q, qd);
    for j in 0..n {
        let sj = &data.motion[j];
        let d = data.composite_rate[j].apply(sj);
        let g = sj.cross_force(&data.composite_momentum[j]);
        let e = data.composite[j].apply(&data.motion_rate[j]);
        let f = data.composite[j].apply(sj);
        let upper = Force {
            n: (d.n + g.n) * 0.5 + e.n,
            f: (d.f + g.f) * 0.5 + e.f,
        };
        let lower = Force {
            n: (d.n - g.n) * 0.5,
            f: (d.f - g.f) * 0.5,
        };
        for i in 0..j {
            data.s[(i, j)] = data.motion[i].dot(&upper);
            data.s[(j, i)] = data.motion[i].dot(&lower) + data.motion_rate[i].dot(&f);
        }
        data.s[(j, j)] = sj.dot(&upper);
    }
    &data.s
}

/// The spatial quantities shared by the recursive S and Ṁ: kinematics, body and composite
/// inertias `I^c_j`, link velocities `v_j = v_{j−1} + S_j q̇_j`, `Ṡ_j = v_j × S_j`, and the
/// composites `İ^c_j = Σ_{k≥j} İ_k` and `H^c_j = Σ_{k≥j} I_k v_k` (one forward and one
/// backward sweep, O(N)). `q`, `qd`: N entries.
#[inline]
pub(super) fn coriolis_quantities(model: &NumericModel, data: &mut Data, q: &[f64], qd: &[f64]) {
    let n = model.dof();
    kinematics(model, data, q);
    body_inertias(model, data);
    composite_inertias(model, data);
    let mut v = super::spatial::Motion::ZERO;
    for j in 0..n {
        let sj = data.motion[j];
        v = v.add(&sj.scale(qd[j]));
        data.velocity[j] = v;
        data.motion_rate[j] = v.cross(&sj);
    }
    let mut rate = SpatialInertia::default();
    let mut momentum = Force::ZERO;
    for j in (0..n).rev() {
        let body = &data.body[j];
        let vj = &data.velocity[j];
        rate.add_assign(&body.rate(vj));
        momentum = momentum.add(&body.apply(vj));
        data.composite_rate[j] = rate;
        data.composite_momentum[j] = momentum;
    }
}
