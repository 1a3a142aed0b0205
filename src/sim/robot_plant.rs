//! The adapter from the numeric robot model of [`crate::dynamics`] to [`Plant`].

use nalgebra::DVector;

use super::{Energy, Plant};
use crate::dynamics::{
    Data, NumericModel, forward_dynamics, friction_force, gravitational_energy, gravity,
    kinetic_energy, rnea, tip_force,
};

/// A robot model with its workspace, simulated through [`crate::dynamics`]:
/// `f_nc = −(b_l + b_m n_r²) q̇ + J_tipᵀ F` (friction and the tip force), forward dynamics by
/// CRBA + Cholesky ([`forward_dynamics`]), inverse dynamics by RNEA ([`rnea`]).
#[derive(Debug, Clone)]
pub struct RobotPlant {
    pub model: NumericModel,
    pub data: Data,
    friction: DVector<f64>,
    total: Vec<f64>,
}

impl RobotPlant {
    /// The plant of `model` with a fresh workspace.
    pub fn new(model: NumericModel) -> RobotPlant {
        let n = model.dof();
        let data = Data::new(&model);
        RobotPlant {
            model,
            data,
            friction: DVector::zeros(n),
            total: vec![0.0; n],
        }
    }

    /// Writes `f_nc(q, q̇)` into `self.total`.
    fn update_nonconservative(&mut self, q: &[f64], qd: &[f64]) {
        friction_force(&self.model, qd, &mut self.friction);
        self.total.copy_from_slice(self.friction.as_slice());
        if self.model.tip.is_some() {
            let tip = tip_force(&self.model, &mut self.data, q);
            for (t, f) in self.total.iter_mut().zip(tip.iter()) {
                *t += f;
            }
        }
    }
}

impl Plant for RobotPlant {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    fn acceleration(
        &mut self,
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), String> {
        self.update_nonconservative(q, qd);
        for (t, ui) in self.total.iter_mut().zip(u) {
            *t += ui;
        }
        let a = forward_dynamics(&self.model, &mut self.data, q, qd, &self.total)
            .map_err(|e| e.to_string())?;
        qdd.copy_from_slice(a.as_slice());
        Ok(())
    }

    fn inverse(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], u: &mut [f64]) {
        self.update_nonconservative(q, qd);
        let tau = rnea(&self.model, &mut self.data, q, qd, qdd);
        for ((o, t), f) in u.iter_mut().zip(tau.iter()).zip(&self.total) {
            *o = t - f;
        }
    }

    fn gravity(&mut self, q: &[f64], out: &mut [f64]) {
        out.copy_from_slice(gravity(&self.model, &mut self.data, q).as_slice());
    }

    fn nonconservative(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        self.update_nonconservative(q, qd);
        out.copy_from_slice(&self.total);
    }

    fn energy(&mut self, q: &[f64], qd: &[f64]) -> Energy {
        Energy {
            kinetic: kinetic_energy(&self.model, &mut self.data, q, qd),
            potential: gravitational_energy(&self.model, &mut self.data, q),
        }
    }
}
