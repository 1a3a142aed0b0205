//! The interface between a robot model and the time-domain algorithms.

/// Kinetic and potential energy at one state (J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// `T = ½ q̇ᵀ M(q) q̇`.
    pub kinetic: f64,
    /// `U(q)`, gravity only.
    pub potential: f64,
}

impl Energy {
    /// `E = T + U`.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }
}

/// A robot model seen by the simulator: the Lagrangian dynamics
/// `M(q) q̈ + c(q, q̇) + g(q) = u + f_nc(q, q̇)` (course notes), where `u` is the applied
/// actuator torque and `f_nc` collects the other non-conservative generalized forces
/// (viscous friction `−(b_l + b_m n_r²) q̇`, a tip force `J_tipᵀ F`).
///
/// Every slice has `dof()` entries. Methods take `&mut self` so implementations can keep
/// a preallocated workspace.
pub trait Plant {
    /// Number of joints N.
    fn dof(&self) -> usize;

    /// Forward dynamics `q̈ = M(q)⁻¹ (u + f_nc − c − g)`, written into `qdd`.
    fn acceleration(
        &mut self,
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), String>;

    /// Inverse dynamics `u = M(q) q̈ + c(q, q̇) + g(q) − f_nc(q, q̇)`: the actuator torque that
    /// produces `qdd` at `(q, qd)`, written into `u`.
    fn inverse(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], u: &mut [f64]);

    /// Gravity vector `g(q) = (∂U/∂q)ᵀ`, written into `out`.
    fn gravity(&mut self, q: &[f64], out: &mut [f64]);

    /// The non-conservative generalized forces `f_nc(q, q̇)` other than `u`, written into
    /// `out`; their power `q̇ᵀ f_nc` plus `q̇ᵀ u` is `Ė` (course notes, energy conservation).
    fn nonconservative(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]);

    /// Kinetic and potential energy at `(q, qd)`.
    fn energy(&mut self, q: &[f64], qd: &[f64]) -> Energy;
}
