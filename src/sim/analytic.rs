//! Closed-form plants from the course notes, independent of the robot-model code: the
//! actuated pendulum and the planar RR arm in a vertical plane. They serve as reference
//! models for tests, benchmarks and the book.

use super::{Energy, Plant};

/// The actuated pendulum of the course notes in `q = θ` (θ = 0 hanging down):
/// `I θ̈ + m g0 d sin θ = u − b θ̇`, with `I = I_l + m d² + I_m n_r²` and
/// `b = b_l + b_m n_r²`; `T = ½ I θ̇²`, `U = −m g0 d cos θ` (`U_0 = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// Total inertia about the joint axis, `I = I_l + m d² + I_m n_r²` (kg m²).
    pub inertia: f64,
    /// Mass m (kg).
    pub mass: f64,
    /// Distance d of the CoM from the axis (m).
    pub com_distance: f64,
    /// Gravity acceleration g0 (m/s²).
    pub g0: f64,
    /// Viscous coefficient `b = b_l + b_m n_r²` (N m s/rad).
    pub damping: f64,
}

impl Pendulum {
    /// The values of `robots/pendulum.toml`: `I_l = 0.05`, `m = 2`, `d = 0.3`,
    /// `I_m = 1e-4`, `n_r = 50`, `b_l = 0.01`, `b_m = 1e-4`, `g0 = 9.81`.
    pub fn course_values() -> Pendulum {
        let (i_l, m, d, i_m, n_r, b_l, b_m) = (0.05, 2.0, 0.3, 1e-4, 50.0, 0.01, 1e-4);
        Pendulum {
            inertia: i_l + m * d * d + i_m * n_r * n_r,
            mass: m,
            com_distance: d,
            g0: 9.81,
            damping: b_l + b_m * n_r * n_r,
        }
    }

    /// The same pendulum without friction.
    pub fn frictionless(self) -> Pendulum {
        Pendulum {
            damping: 0.0,
            ..self
        }
    }

    /// Small-oscillation angular frequency `ω = √(m g0 d / I)` (rad/s).
    pub fn natural_frequency(&self) -> f64 {
        (self.mass * self.g0 * self.com_distance / self.inertia).sqrt()
    }
}

impl Plant for Pendulum {
    fn dof(&self) -> usize {
        1
    }

    fn acceleration(
        &mut self,
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), String> {
        let g = self.mass * self.g0 * self.com_distance * q[0].sin();
        qdd[0] = (u[0] - self.damping * qd[0] - g) / self.inertia;
        Ok(())
    }

    fn inverse(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], u: &mut [f64]) {
        u[0] = self.inertia * qdd[0]
            + self.mass * self.g0 * self.com_distance * q[0].sin()
            + self.damping * qd[0];
    }

    fn gravity(&mut self, q: &[f64], out: &mut [f64]) {
        out[0] = self.mass * self.g0 * self.com_distance * q[0].sin();
    }

    fn nonconservative(&mut self, _q: &[f64], qd: &[f64], out: &mut [f64]) {
        out[0] = -self.damping * qd[0];
    }

    fn energy(&mut self, q: &[f64], qd: &[f64]) -> Energy {
        Energy {
            kinetic: 0.5 * self.inertia * qd[0] * qd[0],
            potential: -self.mass * self.g0 * self.com_distance * q[0].cos(),
        }
    }
}

/// The planar RR arm in a vertical plane (gravity along −y0, `q_1` from the horizontal),
/// in closed form (Siciliano et al. 2009, §7.3.2; course notes):
///
/// * `m_11 = I_1 + m_1 d_c1² + I_2 + m_2 (l_1² + d_c2² + 2 l_1 d_c2 cos q_2)`,
///   `m_12 = I_2 + m_2 (d_c2² + l_1 d_c2 cos q_2)`, `m_22 = I_2 + m_2 d_c2²`;
/// * with `h = −m_2 l_1 d_c2 sin q_2`: `c_1 = h (2 q̇_1 q̇_2 + q̇_2²)`, `c_2 = −h q̇_1²`;
/// * `g_1 = (m_1 d_c1 + m_2 l_1) g0 cos q_1 + m_2 d_c2 g0 cos(q_1 + q_2)`,
///   `g_2 = m_2 d_c2 g0 cos(q_1 + q_2)`;
/// * `U = (m_1 d_c1 + m_2 l_1) g0 sin q_1 + m_2 d_c2 g0 sin(q_1 + q_2)`;
/// * viscous friction `f_nc = −(b_1 q̇_1, b_2 q̇_2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarRR {
    pub m1: f64,
    pub m2: f64,
    /// Length of link 1 (m).
    pub l1: f64,
    pub d_c1: f64,
    pub d_c2: f64,
    /// Link inertias about their CoM, `I_c1,zz` and `I_c2,zz` (kg m²).
    pub i1: f64,
    pub i2: f64,
    pub g0: f64,
    /// Viscous coefficients of the two joints (N m s/rad).
    pub damping: [f64; 2],
}

impl PlanarRR {
    /// The values of `robots/rr_planar.toml` (no friction).
    pub fn course_values() -> PlanarRR {
        PlanarRR {
            m1: 2.0,
            m2: 1.5,
            l1: 0.5,
            d_c1: 0.25,
            d_c2: 0.2,
            i1: 0.042,
            i2: 0.02,
            g0: 9.81,
            damping: [0.0, 0.0],
        }
    }

    /// Inertia matrix M(q).
    pub fn inertia_matrix(&self, q: &[f64]) -> [[f64; 2]; 2] {
        let c2 = q[1].cos();
        let m22 = self.i2 + self.m2 * self.d_c2 * self.d_c2;
        let m12 = m22 + self.m2 * self.l1 * self.d_c2 * c2;
        let m11 = self.i1
            + self.m1 * self.d_c1 * self.d_c1
            + self.i2
            + self.m2
                * (self.l1 * self.l1 + self.d_c2 * self.d_c2 + 2.0 * self.l1 * self.d_c2 * c2);
        [[m11, m12], [m12, m22]]
    }

    /// Coriolis and centrifugal vector c(q, q̇).
    pub fn coriolis(&self, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let h = -self.m2 * self.l1 * self.d_c2 * q[1].sin();
        [
            h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            -h * qd[0] * qd[0],
        ]
    }

    /// Gravity vector g(q).
    pub fn gravity_vector(&self, q: &[f64]) -> [f64; 2] {
        let c12 = (q[0] + q[1]).cos();
        let g2 = self.m2 * self.d_c2 * self.g0 * c12;
        [
            (self.m1 * self.d_c1 + self.m2 * self.l1) * self.g0 * q[0].cos() + g2,
            g2,
        ]
    }
}

/// Solves the 2×2 SPD system `M x = b`.
pub(crate) fn solve2(m: [[f64; 2]; 2], b: [f64; 2]) -> Result<[f64; 2], String> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if !(m[0][0] > 0.0 && det > 0.0) {
        return Err(format!(
            "the inertia matrix is not positive definite (det = {det:e})"
        ));
    }
    Ok([
        (m[1][1] * b[0] - m[0][1] * b[1]) / det,
        (m[0][0] * b[1] - m[1][0] * b[0]) / det,
    ])
}

impl Plant for PlanarRR {
    fn dof(&self) -> usize {
        2
    }

    fn acceleration(
        &mut self,
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), String> {
        let m = self.inertia_matrix(q);
        let c = self.coriolis(q, qd);
        let g = self.gravity_vector(q);
        let b = [
            u[0] - self.damping[0] * qd[0] - c[0] - g[0],
            u[1] - self.damping[1] * qd[1] - c[1] - g[1],
        ];
        let x = solve2(m, b)?;
        qdd.copy_from_slice(&x);
        Ok(())
    }

    fn inverse(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], u: &mut [f64]) {
        let m = self.inertia_matrix(q);
        let c = self.coriolis(q, qd);
        let g = self.gravity_vector(q);
        for i in 0..2 {
            u[i] = m[i][0] * qdd[0] + m[i][1] * qdd[1] + c[i] + g[i] + self.damping[i] * qd[i];
        }
    }

    fn gravity(&mut self, q: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.gravity_vector(q));
    }

    fn nonconservative(&mut self, _q: &[f64], qd: &[f64], out: &mut [f64]) {
        out[0] = -self.damping[0] * qd[0];
        out[1] = -self.damping[1] * qd[1];
    }

    fn energy(&mut self, q: &[f64], qd: &[f64]) -> Energy {
        let m = self.inertia_matrix(q);
        let kinetic = 0.5
            * (m[0][0] * qd[0] * qd[0] + 2.0 * m[0][1] * qd[0] * qd[1] + m[1][1] * qd[1] * qd[1]);
        let potential = (self.m1 * self.d_c1 + self.m2 * self.l1) * self.g0 * q[0].sin()
            + self.m2 * self.d_c2 * self.g0 * (q[0] + q[1]).sin();
        Energy { kinetic, potential }
    }
}
