//! Direct dynamics: numerical integration of the model under a torque law.

use std::str::FromStr;

use super::desired::check_vector;
use super::series::joint_names;
use super::{Desired, Energy, Plant, SimError, TimeSeries};

/// A one-step integration method for `ẋ = (q̇, q̈(t, q, q̇))`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta: global error O(h⁴), so the energy drift over a
    /// fixed horizon shrinks by ≈ 2⁴ when `h` is halved (Hairer et al., *Solving ODEs I*, §II.1).
    Rk4,
    /// Semi-implicit (symplectic) Euler: `q̇_{n+1} = q̇_n + h q̈(q_n, q̇_n)`,
    /// `q_{n+1} = q_n + h q̇_{n+1}`. First order; symplectic when M is constant (the pendulum),
    /// so the energy error stays bounded, O(h), instead of drifting (Hairer, Lubich, Wanner,
    /// *Geometric Numerical Integration*, §VI.3).
    SemiImplicitEuler,
}

impl Integrator {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::SemiImplicitEuler => "semi-implicit-euler",
        }
    }
}

impl FromStr for Integrator {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Integrator, SimError> {
        match s {
            "rk4" => Ok(Integrator::Rk4),
            "semi-implicit-euler" => Ok(Integrator::SemiImplicitEuler),
            _ => Err(SimError::option(
                "integrator",
                "expected rk4 or semi-implicit-euler",
                s,
            )),
        }
    }
}

/// The applied actuator torque `u(t, q, q̇)`.
#[derive(Debug, Clone, Copy)]
pub enum Torque<'a> {
    /// `u = 0` (free motion).
    Zero,
    /// `u = g(q)`: gravity compensation.
    GravityCompensation,
    /// `u(t)` interpolated linearly in a table with `dof()` columns (open loop).
    Table(&'a TimeSeries),
    /// `u = u_ff(t) + K_P (q_d − q) + K_D (q̇_d − q̇)`: a feedforward table plus PD feedback
    /// around a desired motion.
    Tracking {
        feedforward: &'a TimeSeries,
        desired: &'a Desired,
        kp: f64,
        kd: f64,
    },
}

/// Options of [`simulate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Simulated time T (s), > 0.
    pub duration: f64,
    /// Requested step `T_s` (s), > 0; the step used is `T / ⌈T / T_s⌉ ≤ T_s` (see [`step_count`]).
    pub dt: f64,
    pub integrator: Integrator,
    /// Record one sample every `record_every` steps (≥ 1); the final state is always recorded.
    pub record_every: usize,
}

impl SimOptions {
    /// Options with `record_every = 1`.
    pub fn new(duration: f64, dt: f64, integrator: Integrator) -> SimOptions {
        SimOptions {
            duration,
            dt,
            integrator,
            record_every: 1,
        }
    }
}

/// The number of steps n and the step `h = T / n` for a horizon `duration` and a requested
/// step `dt`: `n = ⌈T/dt⌉` (with a relative tolerance of 1e-9, so `5 / 1e-3` gives 5000
/// steps), hence `h ≤ dt`. Errors name the fields `t` and `dt`.
pub fn step_count(duration: f64, dt: f64) -> Result<(usize, f64), SimError> {
    if !(duration > 0.0 && duration.is_finite()) {
        return Err(SimError::option(
            "t",
            "the duration must be a finite number > 0 (s)",
            duration,
        ));
    }
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(SimError::option(
            "dt",
            "the step must be a finite number > 0 (s)",
            dt,
        ));
    }
    let ratio = duration / dt;
    if ratio > 1e8 {
        return Err(SimError::option(
            "dt",
            "at most 1e8 steps (t / dt) are allowed",
            dt,
        ));
    }
    let n = ((ratio * (1.0 - 1e-9)).ceil() as usize).max(1);
    Ok((n, duration / n as f64))
}

/// Most numbers a recorded trajectory may hold (5e7, 400 MB of `f64`).
pub const MAX_RECORDED_VALUES: usize = 50_000_000;

/// True when a step has clearly left the physical range: a joint rate so large that
/// one step turns the joint by more than 1e3 rad is numerical blow-up (an explicit
/// integrator on a stiff model), not motion; NaN and infinity count too.
fn diverging(qd: &[f64], h: f64) -> bool {
    qd.iter().any(|v| v.is_nan() || v.abs() * h > 1e3)
}

/// The preallocated workspace of one integration step (no allocation per step).
#[derive(Debug, Clone)]
pub struct Stepper {
    n: usize,
    kq: [Vec<f64>; 4],
    kv: [Vec<f64>; 4],
    q_stage: Vec<f64>,
    v_stage: Vec<f64>,
    u: Vec<f64>,
    qd_des: [Vec<f64>; 3],
}

impl Stepper {
    /// Workspace for `n` joints.
    pub fn new(n: usize) -> Stepper {
        let z = || vec![0.0; n];
        Stepper {
            n,
            kq: [z(), z(), z(), z()],
            kv: [z(), z(), z(), z()],
            q_stage: z(),
            v_stage: z(),
            u: z(),
            qd_des: [z(), z(), z()],
        }
    }

    /// Evaluates the torque law at `(t, q, qd)` into `u`.
    fn torque_into<P: Plant + ?Sized>(
        plant: &mut P,
        law: &Torque,
        des: &mut [Vec<f64>; 3],
        t: f64,
        q: &[f64],
        qd: &[f64],
        u: &mut [f64],
    ) {
        match law {
            Torque::Zero => u.fill(0.0),
            Torque::GravityCompensation => plant.gravity(q, u),
            Torque::Table(table) => table.sample(t, u),
            Torque::Tracking {
                feedforward,
                desired,
                kp,
                kd,
            } => {
                feedforward.sample(t, u);
                let [dq, dqd, dqdd] = des;
                desired.eval(t, dq, dqd, dqdd);
                for i in 0..u.len() {
                    u[i] += kp * (dq[i] - q[i]) + kd * (dqd[i] - qd[i]);
                }
            }
        }
    }

    /// The torque `u(t, q, q̇)` of `law`, as applied at the start of a step.
    pub fn torque<P: Plant + ?Sized>(
        &mut self,
        plant: &mut P,
        law: &Torque,
        t: f64,
        q: &[f64],
        qd: &[f64],
    ) -> &[f64] {
        Self::torque_into(plant, law, &mut self.qd_des, t, q, qd, &mut self.u);
        &self.u
    }

    #[allow(clippy::too_many_arguments)]
    fn accel<P: Plant + ?Sized>(
        &mut self,
        plant: &mut P,
        law: &Torque,
        t: f64,
        stage: usize,
        use_stage_state: bool,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(), SimError> {
        let (qs, vs) = if use_stage_state {
            (&self.q_stage[..], &self.v_stage[..])
        } else {
            (q, qd)
        };
        Self::torque_into(plant, law, &mut self.qd_des, t, qs, vs, &mut self.u);
        plant
            .acceleration(qs, vs, &self.u, &mut self.kv[stage])
            .map_err(|message| SimError::Plant { t, message })?;
        self.kq[stage].copy_from_slice(vs);
        Ok(())
    }

    /// Advances `(q, qd)` from `t` to `t + h` in place.
    #[allow(clippy::too_many_arguments)]
    pub fn step<P: Plant + ?Sized>(
        &mut self,
        plant: &mut P,
        law: &Torque,
        integrator: Integrator,
        t: f64,
        h: f64,
        q: &mut [f64],
        qd: &mut [f64],
    ) -> Result<(), SimError> {
        let n = self.n;
        match integrator {
            Integrator::SemiImplicitEuler => {
                self.accel(plant, law, t, 0, false, q, qd)?;
                for i in 0..n {
                    qd[i] += h * self.kv[0][i];
                    q[i] += h * qd[i];
                }
            }
            Integrator::Rk4 => {
                self.accel(plant, law, t, 0, false, q, qd)?;
                for (stage, (c, dt)) in [(0.5, 0.5), (0.5, 0.5), (1.0, 1.0)].into_iter().enumerate()
                {
                    for i in 0..n {
                        self.q_stage[i] = q[i] + c * h * self.kq[stage][i];
                        self.v_stage[i] = qd[i] + c * h * self.kv[stage][i];
                    }
                    self.accel(plant, law, t + dt * h, stage + 1, true, q, qd)?;
                }
                let w = h / 6.0;
                for i in 0..n {
                    q[i] += w
                        * (self.kq[0][i]
                            + 2.0 * self.kq[1][i]
                            + 2.0 * self.kq[2][i]
                            + self.kq[3][i]);
                    qd[i] += w
                        * (self.kv[0][i]
                            + 2.0 * self.kv[1][i]
                            + 2.0 * self.kv[2][i]
                            + self.kv[3][i]);
                }
            }
        }
        if q.iter().chain(qd.iter()).any(|x| !x.is_finite()) {
            return Err(SimError::Diverged { t: t + h });
        }
        Ok(())
    }
}

/// A simulated motion: per recorded sample the time, state, applied torque, the other
/// non-conservative forces and the energies. Vectors are flat, `len() × dof`.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub dof: usize,
    pub t: Vec<f64>,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub u: Vec<f64>,
    /// `f_nc(q, q̇)` (friction, tip force) at each sample.
    pub f_nc: Vec<f64>,
    pub energy: Vec<Energy>,
}

impl Trajectory {
    fn with_capacity(dof: usize, samples: usize) -> Trajectory {
        Trajectory {
            dof,
            t: Vec::with_capacity(samples),
            q: Vec::with_capacity(samples * dof),
            qd: Vec::with_capacity(samples * dof),
            u: Vec::with_capacity(samples * dof),
            f_nc: Vec::with_capacity(samples * dof),
            energy: Vec::with_capacity(samples),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True without samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// `q` at sample `i`.
    pub fn q_at(&self, i: usize) -> &[f64] {
        &self.q[i * self.dof..(i + 1) * self.dof]
    }

    /// `q̇` at sample `i`.
    pub fn qd_at(&self, i: usize) -> &[f64] {
        &self.qd[i * self.dof..(i + 1) * self.dof]
    }

    /// `u` at sample `i`.
    pub fn u_at(&self, i: usize) -> &[f64] {
        &self.u[i * self.dof..(i + 1) * self.dof]
    }

    /// Total energy `E = T + U` per sample.
    pub fn total_energy(&self) -> Vec<f64> {
        self.energy.iter().map(Energy::total).collect()
    }

    /// `max_t |E(t) − E(0)|` (J).
    pub fn energy_drift(&self) -> f64 {
        let e0 = self.energy.first().map_or(0.0, Energy::total);
        self.energy
            .iter()
            .map(|e| (e.total() - e0).abs())
            .fold(0.0, f64::max)
    }

    /// The cumulative work `W(t_i) = ∫_0^{t_i} q̇ᵀ (u + f_nc) dt` of the non-conservative
    /// forces by the trapezoid rule; by `Ė = q̇ᵀ (u + f_nc)` (course notes) it equals
    /// `E(t_i) − E(0)`.
    pub fn work(&self) -> Vec<f64> {
        let n = self.dof;
        let power = |i: usize| -> f64 {
            (0..n)
                .map(|j| self.qd[i * n + j] * (self.u[i * n + j] + self.f_nc[i * n + j]))
                .sum()
        };
        let mut w = Vec::with_capacity(self.len());
        let mut acc = 0.0;
        for i in 0..self.len() {
            if i > 0 {
                acc += 0.5 * (self.t[i] - self.t[i - 1]) * (power(i - 1) + power(i));
            }
            w.push(acc);
        }
        w
    }

    /// The CSV text with header `t,q1..qN,qd1..qdN,u1..uN,T,U,E`.
    pub fn to_csv(&self) -> String {
        let n = self.dof;
        let mut names = joint_names("q", n);
        names.extend(joint_names("qd", n));
        names.extend(joint_names("u", n));
        names.extend(["T", "U", "E"].map(String::from));
        let mut series = TimeSeries::new(names);
        let mut row = Vec::with_capacity(3 * n + 3);
        for i in 0..self.len() {
            row.clear();
            row.extend_from_slice(self.q_at(i));
            row.extend_from_slice(self.qd_at(i));
            row.extend_from_slice(self.u_at(i));
            let e = self.energy[i];
            row.extend_from_slice(&[e.kinetic, e.potential, e.total()]);
            series.push(self.t[i], &row);
        }
        series.to_csv()
    }
}

/// Direct dynamics: integrates `M(q) q̈ + c + g = u + f_nc` from `(q0, qd0)` over
/// `[0, T]` with `n = ⌈T/dt⌉` steps of `h = T/n` under the torque law `torque`
/// (course notes: simulation with step `T_s ≤ T_c`). `q0`, `qd0`: N entries; a torque
/// table must have N columns. Records `t_i = i h` (every `record_every` steps and at T).
pub fn simulate<P: Plant + ?Sized>(
    plant: &mut P,
    q0: &[f64],
    qd0: &[f64],
    torque: &Torque,
    options: &SimOptions,
) -> Result<Trajectory, SimError> {
    let n = plant.dof();
    check_vector("q0", q0, n)?;
    check_vector("qd0", qd0, n)?;
    if let Torque::Table(table)
    | Torque::Tracking {
        feedforward: table, ..
    } = torque
        && table.width() != n
    {
        return Err(SimError::option(
            "torque",
            &format!("the torque table must have {n} columns u1..u{n}"),
            format!("{} columns", table.width()),
        ));
    }
    if let Torque::Tracking {
        desired, kp, kd, ..
    } = torque
    {
        if desired.dof() != n {
            return Err(SimError::option(
                "trajectory",
                &format!("expected {n} joints"),
                desired.dof(),
            ));
        }
        if !(kp.is_finite() && kd.is_finite()) {
            return Err(SimError::option(
                "gains",
                "the gains must be finite",
                format!("{kp},{kd}"),
            ));
        }
    }
    let (steps, h) = step_count(options.duration, options.dt)?;
    let every = options.record_every.max(1);
    // Memory bound: each sample holds t, q, q̇, u, f_nc (4N + 1 numbers) and the energy.
    let samples = steps / every + 2;
    let values = samples.saturating_mul(4 * n + 3);
    if values > MAX_RECORDED_VALUES {
        return Err(SimError::option(
            "t",
            &format!(
                "the trajectory would hold {samples} samples of {n} joints, more than \
                 {MAX_RECORDED_VALUES} numbers in memory; shorten the duration or enlarge the \
                 step"
            ),
            options.duration,
        ));
    }
    let mut traj = Trajectory::with_capacity(n, samples);
    let mut stepper = Stepper::new(n);
    let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
    let mut f_nc = vec![0.0; n];
    let mut record = |traj: &mut Trajectory,
                      stepper: &mut Stepper,
                      plant: &mut P,
                      t: f64,
                      q: &[f64],
                      qd: &[f64]| {
        traj.t.push(t);
        traj.q.extend_from_slice(q);
        traj.qd.extend_from_slice(qd);
        traj.u
            .extend_from_slice(stepper.torque(plant, torque, t, q, qd));
        plant.nonconservative(q, qd, &mut f_nc);
        traj.f_nc.extend_from_slice(&f_nc);
        traj.energy.push(plant.energy(q, qd));
    };
    record(&mut traj, &mut stepper, plant, 0.0, &q, &qd);
    for k in 0..steps {
        let t = k as f64 * h;
        stepper.step(plant, torque, options.integrator, t, h, &mut q, &mut qd)?;
        if diverging(&qd, h) {
            return Err(SimError::Diverged { t: t + h });
        }
        if (k + 1) % every == 0 || k + 1 == steps {
            record(&mut traj, &mut stepper, plant, (k + 1) as f64 * h, &q, &qd);
        }
    }
    Ok(traj)
}
