//! Per-configuration workspace, allocated once per model so the algorithms do not allocate.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::NumericModel;
use super::spatial::{Force, Motion, SpatialInertia};

/// Preallocated storage for the algorithms of [`crate::dynamics`] (à la Pinocchio's `Data`).
/// Each algorithm overwrites the fields it computes and returns a reference to its result.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) n: usize,
    /// `R_{0,i}`, base-frame orientation of link frame i (index i−1).
    pub rotation: Vec<Matrix3<f64>>,
    /// Base-frame origin of link frame i (index i−1).
    pub origin: Vec<Vector3<f64>>,
    /// Base-frame CoM position of link i.
    pub com: Vec<Vector3<f64>>,
    /// Joint motion subspace `S_i = (z_i, p_i × z_i)` (revolute) or `(0, z_i)` (prismatic).
    pub motion: Vec<Motion>,
    /// Spatial inertia of link i about the base origin.
    pub body: Vec<SpatialInertia>,
    /// Composite inertia `I^c_i = Σ_{k ≥ i} I_k`.
    pub composite: Vec<SpatialInertia>,
    /// `F_i = I^c_i S_i`.
    pub(crate) composite_axis: Vec<Force>,
    pub(crate) acc: Vec<Motion>,
    pub(crate) force: Vec<Force>,
    pub(crate) scratch_force: Vec<Force>,
    /// Link velocities `v_i = Σ_{k≤i} S_k q̇_k` (recursive S and Ṁ).
    pub(crate) velocity: Vec<Motion>,
    /// `Ṡ_i = v_i × S_i`.
    pub(crate) motion_rate: Vec<Motion>,
    /// `İ^c_i = Σ_{k≥i} İ_k` (mass part 0).
    pub(crate) composite_rate: Vec<SpatialInertia>,
    /// Composite momentum `H^c_i = Σ_{k≥i} I_k v_k`.
    pub(crate) composite_momentum: Vec<Force>,
    /// Inertia matrix M(q).
    pub m: DMatrix<f64>,
    /// `∂M/∂q_k`, k = 1..N (index k−1).
    pub dm: Vec<DMatrix<f64>>,
    /// Christoffel matrices `C_k` with entries `c_kij`.
    pub christoffel: Vec<DMatrix<f64>>,
    /// Factorization matrix S(q, q̇).
    pub s: DMatrix<f64>,
    /// Ṁ(q, q̇).
    pub mdot: DMatrix<f64>,
    /// Coriolis/centrifugal vector c(q, q̇).
    pub c: DVector<f64>,
    /// Gravity vector g(q).
    pub g: DVector<f64>,
    /// Generalized forces u of inverse dynamics.
    pub u: DVector<f64>,
    /// Accelerations q̈ of forward dynamics.
    pub qdd: DVector<f64>,
    /// Generalized force of the tip force, `J_tipᵀ F`.
    pub tip: DVector<f64>,
    pub(crate) chol: DMatrix<f64>,
    pub(crate) rhs: DVector<f64>,
}

impl Data {
    /// Workspace sized for `model`.
    pub fn new(model: &NumericModel) -> Data {
        let n = model.dof();
        Data {
            n,
            rotation: vec![Matrix3::identity(); n],
            origin: vec![Vector3::zeros(); n],
            com: vec![Vector3::zeros(); n],
            motion: vec![Motion::ZERO; n],
            body: vec![SpatialInertia::default(); n],
            composite: vec![SpatialInertia::default(); n],
            composite_axis: vec![Force::ZERO; n],
            acc: vec![Motion::ZERO; n],
            force: vec![Force::ZERO; n],
            scratch_force: vec![Force::ZERO; n],
            velocity: vec![Motion::ZERO; n],
            motion_rate: vec![Motion::ZERO; n],
            composite_rate: vec![SpatialInertia::default(); n],
            composite_momentum: vec![Force::ZERO; n],
            m: DMatrix::zeros(n, n),
            dm: vec![DMatrix::zeros(n, n); n],
            christoffel: vec![DMatrix::zeros(n, n); n],
            s: DMatrix::zeros(n, n),
            mdot: DMatrix::zeros(n, n),
            c: DVector::zeros(n),
            g: DVector::zeros(n),
            u: DVector::zeros(n),
            qdd: DVector::zeros(n),
            tip: DVector::zeros(n),
            chol: DMatrix::zeros(n, n),
            rhs: DVector::zeros(n),
        }
    }

    /// Number of joints the workspace is sized for.
    pub fn dof(&self) -> usize {
        self.n
    }
}
