//! Smooth desired motions `q_d(t)` with their derivatives.

use super::SimError;

/// A desired joint motion with closed-form `q_d`, `q̇_d`, `q̈_d`.
#[derive(Debug, Clone, PartialEq)]
pub enum Desired {
    /// Rest-to-rest quintic from `start` to `goal` in `duration` seconds:
    /// `q_d = q_0 + (q_1 − q_0)(10 s³ − 15 s⁴ + 6 s⁵)`, `s = t / T`, so velocity and
    /// acceleration vanish at both ends (Siciliano et al. §4.2.1); held at `goal` after `T`.
    Quintic {
        start: Vec<f64>,
        goal: Vec<f64>,
        duration: f64,
    },
    /// `q_d = center + amplitude · sin(2π f t)` per joint.
    Sine {
        center: Vec<f64>,
        amplitude: Vec<f64>,
        frequency: f64,
    },
}

impl Desired {
    /// A quintic after checking sizes and values (fields `q0`, `q1`, `t`).
    pub fn quintic(start: Vec<f64>, goal: Vec<f64>, duration: f64) -> Result<Desired, SimError> {
        check_vector("q1", &goal, start.len())?;
        check_vector("q0", &start, start.len())?;
        if !(duration > 0.0 && duration.is_finite()) {
            return Err(SimError::option(
                "t",
                "the duration must be a finite number > 0",
                duration,
            ));
        }
        Ok(Desired::Quintic {
            start,
            goal,
            duration,
        })
    }

    /// A sine after checking sizes and values (fields `q0`, `amplitude`, `frequency`).
    pub fn sine(
        center: Vec<f64>,
        amplitude: Vec<f64>,
        frequency: f64,
    ) -> Result<Desired, SimError> {
        check_vector("q0", &center, center.len())?;
        check_vector("amplitude", &amplitude, center.len())?;
        if !(frequency > 0.0 && frequency.is_finite()) {
            return Err(SimError::option(
                "frequency",
                "the frequency must be a finite number > 0 (Hz)",
                frequency,
            ));
        }
        Ok(Desired::Sine {
            center,
            amplitude,
            frequency,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        match self {
            Desired::Quintic { start, .. } => start.len(),
            Desired::Sine { center, .. } => center.len(),
        }
    }

    /// `q_d(t)`, `q̇_d(t)`, `q̈_d(t)` written into the three slices (`dof()` entries each).
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        match self {
            Desired::Quintic {
                start,
                goal,
                duration,
            } => {
                let s = (t / duration).clamp(0.0, 1.0);
                let (s2, s3) = (s * s, s * s * s);
                let p = s3 * (10.0 - 15.0 * s + 6.0 * s2);
                let dp = 30.0 * s2 * (1.0 - 2.0 * s + s2) / duration;
                let ddp = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2) / (duration * duration);
                for i in 0..start.len() {
                    let delta = goal[i] - start[i];
                    q[i] = start[i] + delta * p;
                    qd[i] = delta * dp;
                    qdd[i] = delta * ddp;
                }
            }
            Desired::Sine {
                center,
                amplitude,
                frequency,
            } => {
                let w = 2.0 * std::f64::consts::PI * frequency;
                let (s, c) = (w * t).sin_cos();
                for i in 0..center.len() {
                    q[i] = center[i] + amplitude[i] * s;
                    qd[i] = amplitude[i] * w * c;
                    qdd[i] = -amplitude[i] * w * w * s;
                }
            }
        }
    }

    /// `(q_d(0), q̇_d(0))`, the initial state of a trial.
    pub fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.dof();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.eval(0.0, &mut q, &mut qd, &mut qdd);
        (q, qd)
    }
}

/// Checks that `v` has `n` finite entries; `option` names the option in the error.
pub(crate) fn check_vector(option: &str, v: &[f64], n: usize) -> Result<(), SimError> {
    if v.len() != n {
        return Err(SimError::option(
            option,
            &format!(
                "expected {} one per joint",
                crate::number::count(n, "comma-separated value") + ","
            ),
            crate::number::count(v.len(), "value"),
        ));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(SimError::option(
            option,
            "every value must be a finite number",
            x,
        ));
    }
    Ok(())
}
