//! Iterative learning of the nominal torques (course notes, inverse dynamics by repeated
//! trials: `u_k(t) → u_d(t)` as `k → ∞`).

use super::series::joint_names;
use super::{
    Desired, Integrator, Plant, SimError, SimOptions, TimeSeries, Torque, inverse_dynamics,
    simulate, step_count,
};

/// Options of [`learn`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LearningOptions {
    /// Number of trials K (≥ 1).
    pub trials: usize,
    /// Trial length T (s).
    pub duration: f64,
    /// Sampling time `T_c` (s) at which the error is measured and `u_k` is stored.
    pub sample_time: f64,
    /// Simulation steps per sampling interval, so `T_s = T_c / substeps ≤ T_c`.
    pub substeps: usize,
    pub integrator: Integrator,
    /// Learning gains `(K_P, K_D)` of the update `u_{k+1} = u_k + K_P e_k + K_D ė_k`.
    pub gains: (f64, f64),
    /// The update uses the error `lead` samples ahead, `e_k(t_{j+lead})` (clamped at T):
    /// `u(t_j)` acts on the motion only after `t_j`, so with `lead = 0` the sample at
    /// `t = 0`, where `e_k(0) = 0` on every trial, would never be learned. 1 is the usual choice.
    pub lead: usize,
    /// Smooth each correction with the zero-phase filter `(Δ_{j−1} + 2 Δ_j + Δ_{j+1}) / 4`
    /// (a Q-filter): it removes the content near the Nyquist frequency `1/(2 T_c)`, where
    /// the sampled PD update is not contractive, at a cost O(T_c² ü_d) in the limit.
    pub smoothing: bool,
    /// Optional PD feedback `(K_P, K_D)` acting during each trial,
    /// `u = u_k(t) + K_P e + K_D ė`; `None` applies the feedforward `u_k` alone.
    pub feedback: Option<(f64, f64)>,
}

/// The most trials [`LearningOptions::new`] accepts (each trial is a full simulation).
pub const MAX_TRIALS: usize = 1000;

impl LearningOptions {
    /// The options of the CLI and of the book, validated in one place: `trials` in
    /// 1..=[`MAX_TRIALS`], the sampling time `sample_time` (field `tc`) and the step
    /// `dt` finite and > 0 with `dt ≤ tc` (`substeps = round(tc / dt)`), the learning
    /// `gains` and the optional `feedback` gains finite and ≥ 0; `lead = 1` and
    /// smoothing on. Errors name the field (`trials`, `tc`, `dt`, `gains`, `feedback`).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        trials: usize,
        duration: f64,
        sample_time: f64,
        dt: f64,
        integrator: Integrator,
        gains: (f64, f64),
        feedback: Option<(f64, f64)>,
    ) -> Result<LearningOptions, SimError> {
        if !(1..=MAX_TRIALS).contains(&trials) {
            return Err(SimError::option(
                "trials",
                &format!("expected a whole number of trials in 1..={MAX_TRIALS}"),
                trials,
            ));
        }
        if !(sample_time > 0.0 && sample_time.is_finite()) {
            return Err(SimError::option(
                "tc",
                "the sampling time must be a finite number > 0 (s)",
                sample_time,
            ));
        }
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(SimError::option(
                "dt",
                "the step must be a finite number > 0 (s)",
                dt,
            ));
        }
        if dt > sample_time {
            return Err(SimError::option(
                "dt",
                &format!(
                    "the simulation step must not exceed the sampling time T_c = {sample_time} s"
                ),
                dt,
            ));
        }
        for (field, g) in [("gains", Some(gains)), ("feedback", feedback)] {
            if let Some((kp, kd)) = g
                && !(kp >= 0.0 && kd >= 0.0 && kp.is_finite() && kd.is_finite())
            {
                return Err(SimError::option(
                    field,
                    "the gains KP,KD must be finite numbers ≥ 0",
                    format!("{kp},{kd}"),
                ));
            }
        }
        Ok(LearningOptions {
            trials,
            duration,
            sample_time,
            substeps: (sample_time / dt).round().max(1.0) as usize,
            integrator,
            gains,
            lead: 1,
            smoothing: true,
            feedback,
        })
    }
}

/// The outcome of one trial k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trial {
    /// Trial number, 1-based.
    pub index: usize,
    /// `‖e_k‖_rms = (1/T ∫_0^T |q_d − q_k|² dt)^{1/2}` (trapezoid on the `T_c` grid).
    pub error_rms: f64,
    /// `max_t max_i |q_d,i − q_k,i|`.
    pub error_max: f64,
    /// `‖u_k − u_d‖_rms` on the same grid (N m or N).
    pub torque_distance_rms: f64,
    /// `max_t max_i |u_k,i − u_d,i|`.
    pub torque_distance_max: f64,
}

/// The result of [`learn`].
#[derive(Debug, Clone, PartialEq)]
pub struct LearningReport {
    /// One entry per trial, in order.
    pub trials: Vec<Trial>,
    /// The learned feedforward `u_{K+1}` after the last update (columns u1..uN).
    pub learned: TimeSeries,
    /// The analytic `u_d` on the same grid (columns u1..uN).
    pub reference: TimeSeries,
}

/// RMS over `[0, T]` of a sampled non-negative squared norm, by the trapezoid rule.
fn rms(t: &[f64], squared: &[f64]) -> f64 {
    let mut integral = 0.0;
    for i in 1..t.len() {
        integral += 0.5 * (t[i] - t[i - 1]) * (squared[i - 1] + squared[i]);
    }
    let span = t[t.len() - 1] - t[0];
    (integral / span).sqrt()
}

/// Iterative learning control: trial k (k = 1..K) starts at `(q_d(0), q̇_d(0))`, applies
/// `u_k` (interpolated linearly between the `T_c` samples, plus the optional PD feedback),
/// measures `e_k = q_d − q_k` and `ė_k` at the sampling instants `t_j = j T_c` and updates
/// `u_{k+1}(t_j) = u_k(t_j) + K_P e_k(t_{j+l}) + K_D ė_k(t_{j+l})` (l = `lead`) (a PD-type update), starting
/// from `u_1 = 0`. Each trial is compared with the analytic `u_d` of [`inverse_dynamics`].
/// When the update gains equal the feedback gains, `u_{k+1}` is `u_k` plus the feedback
/// effort of trial k, and the fixed point `e ≡ 0` has `u = u_d` (Arimoto-type learning).
pub fn learn<P: Plant + ?Sized>(
    plant: &mut P,
    desired: &Desired,
    options: &LearningOptions,
) -> Result<LearningReport, SimError> {
    let n = plant.dof();
    if options.trials == 0 {
        return Err(SimError::option(
            "trials",
            "at least one trial is needed",
            0,
        ));
    }
    let (kp, kd) = options.gains;
    if !(kp.is_finite() && kd.is_finite()) {
        return Err(SimError::option(
            "gains",
            "the gains must be finite",
            format!("{kp},{kd}"),
        ));
    }
    if options.substeps == 0 {
        return Err(SimError::option(
            "substeps",
            "at least one simulation step per sample",
            0,
        ));
    }
    let (_, h) = step_count(options.duration, options.sample_time)?;
    let reference = inverse_dynamics(plant, desired, options.duration, h)?
        .select(&joint_names("u", n), "u_d")?;
    let samples = reference.len();
    let mut feedforward = reference.clone();
    feedforward.values.fill(0.0);
    let sim = SimOptions {
        duration: options.duration,
        dt: h / options.substeps as f64,
        integrator: options.integrator,
        record_every: options.substeps,
    };
    let (q0, qd0) = desired.initial_state();
    let (mut dq, mut dqd, mut dqdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut trials = Vec::with_capacity(options.trials);
    let (mut e2, mut du2) = (vec![0.0; samples], vec![0.0; samples]);
    let (mut e, mut ed) = (vec![0.0; samples * n], vec![0.0; samples * n]);
    let mut delta = vec![0.0; samples * n];
    for index in 1..=options.trials {
        let torque = match options.feedback {
            Some((fp, fd)) => Torque::Tracking {
                feedforward: &feedforward,
                desired,
                kp: fp,
                kd: fd,
            },
            None => Torque::Table(&feedforward),
        };
        let traj = simulate(plant, &q0, &qd0, &torque, &sim)?;
        debug_assert_eq!(traj.len(), samples);
        // Errors e_k(t_j), ė_k(t_j) on the sampling grid.
        for j in 0..samples {
            desired.eval(reference.t[j], &mut dq, &mut dqd, &mut dqdd);
            let (q, qd) = (traj.q_at(j), traj.qd_at(j));
            for i in 0..n {
                e[j * n + i] = dq[i] - q[i];
                ed[j * n + i] = dqd[i] - qd[i];
            }
        }
        // Corrections Δ_j = K_P e_k(t_{j+l}) + K_D ė_k(t_{j+l}).
        for j in 0..samples {
            let ahead = (j + options.lead).min(samples - 1);
            for i in 0..n {
                delta[j * n + i] = kp * e[ahead * n + i] + kd * ed[ahead * n + i];
            }
        }
        let (mut error_max, mut torque_distance_max) = (0.0f64, 0.0f64);
        for j in 0..samples {
            let (before, after) = (j.saturating_sub(1), (j + 1).min(samples - 1));
            let uk = &mut feedforward.values[j * n..(j + 1) * n];
            let ud = &reference.values[j * n..(j + 1) * n];
            let (mut se, mut su) = (0.0, 0.0);
            for i in 0..n {
                let ej = e[j * n + i];
                se += ej * ej;
                error_max = error_max.max(ej.abs());
                let d = uk[i] - ud[i];
                su += d * d;
                torque_distance_max = torque_distance_max.max(d.abs());
                uk[i] += if options.smoothing {
                    0.25 * (delta[before * n + i] + 2.0 * delta[j * n + i] + delta[after * n + i])
                } else {
                    delta[j * n + i]
                };
            }
            e2[j] = se;
            du2[j] = su;
        }
        trials.push(Trial {
            index,
            error_rms: rms(&reference.t, &e2),
            error_max,
            torque_distance_rms: rms(&reference.t, &du2),
            torque_distance_max,
        });
    }
    Ok(LearningReport {
        trials,
        learned: feedforward,
        reference,
    })
}
