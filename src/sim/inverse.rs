//! Inverse dynamics along a desired motion.

use super::integrate::step_count;
use super::series::joint_names;
use super::{Desired, Plant, SimError, TimeSeries, Trajectory};

/// Analytic inverse dynamics along `desired` (course notes: "compute algebraically the
/// values u_d(t) at every time instant"): `u_d = M(q_d) q̈_d + c(q_d, q̇_d) + g(q_d) − f_nc`
/// on the grid `t_i = i h`, `h = T / ⌈T/dt⌉`. Columns `q1..qN, qd1..qdN, qdd1..qddN,
/// u1..uN` (desired position, velocity, acceleration, torque).
pub fn inverse_dynamics<P: Plant + ?Sized>(
    plant: &mut P,
    desired: &Desired,
    duration: f64,
    dt: f64,
) -> Result<TimeSeries, SimError> {
    let n = plant.dof();
    if desired.dof() != n {
        return Err(SimError::option(
            "q0",
            &format!(
                "expected {} one per joint",
                crate::number::count(n, "comma-separated value") + ","
            ),
            crate::number::count(desired.dof(), "value"),
        ));
    }
    let (steps, h) = step_count(duration, dt)?;
    let mut names = joint_names("q", n);
    names.extend(joint_names("qd", n));
    names.extend(joint_names("qdd", n));
    names.extend(joint_names("u", n));
    let mut series = TimeSeries::new(names);
    let mut row = vec![0.0; 4 * n];
    for i in 0..=steps {
        let t = i as f64 * h;
        let (q, rest) = row.split_at_mut(n);
        let (qd, rest) = rest.split_at_mut(n);
        let (qdd, u) = rest.split_at_mut(n);
        desired.eval(t, q, qd, qdd);
        plant.inverse(q, qd, qdd, u);
        if u.iter().any(|x| !x.is_finite()) {
            return Err(SimError::Plant {
                t,
                message: "the inverse dynamics is not finite".to_owned(),
            });
        }
        series.push(t, &row);
    }
    Ok(series)
}

/// The largest deviation of a simulated motion from the desired one over its samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingError {
    /// `max_t max_i |q_d,i(t) − q_i(t)|` (rad or m).
    pub position: f64,
    /// `max_t max_i |q̇_d,i(t) − q̇_i(t)|` (rad/s or m/s).
    pub velocity: f64,
    /// Time of the largest position error (s).
    pub at: f64,
}

/// The tracking error of `trajectory` with respect to `desired`.
pub fn tracking_error(trajectory: &Trajectory, desired: &Desired) -> TrackingError {
    let n = trajectory.dof;
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut err = TrackingError {
        position: 0.0,
        velocity: 0.0,
        at: 0.0,
    };
    for i in 0..trajectory.len() {
        desired.eval(trajectory.t[i], &mut q, &mut qd, &mut qdd);
        for j in 0..n {
            let e = (q[j] - trajectory.q_at(i)[j]).abs();
            if e > err.position {
                err.position = e;
                err.at = trajectory.t[i];
            }
            err.velocity = err.velocity.max((qd[j] - trajectory.qd_at(i)[j]).abs());
        }
    }
    err
}
