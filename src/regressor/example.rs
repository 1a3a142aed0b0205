//! A worked identification experiment: an excitation trajectory, its torques by inverse
//! dynamics with seeded measurement noise, and the least-squares estimate of the base
//! parameters compared with the truth.

use rand::{Rng, SeedableRng};

use super::identify::{Estimate, IdentifyError, Samples, identify};
use super::numeric::{BaseParameters, NumericError, base_parameters};
use crate::dynamics::{Data, rnea};
use crate::robot::NumericModel;

/// Harmonics of the excitation trajectory.
pub const HARMONICS: usize = 5;
/// Fundamental frequency ω_f of the excitation (rad/s): period 10 s.
pub const OMEGA_F: f64 = 2.0 * std::f64::consts::PI / 10.0;

/// Errors of the experiment.
#[derive(Debug, thiserror::Error)]
pub enum ExampleError {
    #[error(transparent)]
    Numeric(#[from] NumericError),
    #[error(transparent)]
    Identify(#[from] IdentifyError),
    #[error("{robot}: noise level must be a finite number in [0, 1] (got {noise})")]
    Noise { robot: String, noise: f64 },
}

/// An excitation trajectory sampled at `m` instants t_s = s T / m over one period
/// T = 2π/ω_f: the finite Fourier series of Swevers et al. (1997),
/// q_i(t) = q_i0 + Σ_{l=1}^{L} (a_il sin(l ω_f t) − b_il cos(l ω_f t)) / (l ω_f), with q̇ and
/// q̈ its exact derivatives. The amplitudes a_il, b_il (uniform in ±0.16 ω_f √l, so
/// |q̇_i| < 1.7, |q_i − q_i0| < 1.1 and |q̈_i| < 3.6) and offsets q_i0 (uniform in ±1) are
/// drawn from `rng`. N = `n` joints; returns `m` samples with empty torques.
pub fn excitation(rng: &mut impl Rng, n: usize, m: usize) -> Samples {
    let l_max = HARMONICS;
    let mut coef = Vec::with_capacity(n);
    for _ in 0..n {
        let q0: f64 = rng.random_range(-1.0..1.0);
        let ab: Vec<(f64, f64)> = (1..=l_max)
            .map(|l| {
                let amp = 0.8 / l_max as f64 * OMEGA_F * (l as f64).sqrt();
                (rng.random_range(-amp..amp), rng.random_range(-amp..amp))
            })
            .collect();
        coef.push((q0, ab));
    }
    let period = 2.0 * std::f64::consts::PI / OMEGA_F;
    let mut s = Samples::default();
    for k in 0..m {
        let t = k as f64 * period / m as f64;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (i, (q0, ab)) in coef.iter().enumerate() {
            q[i] = *q0;
            for (l, (a, b)) in ab.iter().enumerate() {
                let w = (l + 1) as f64 * OMEGA_F;
                let (sn, cs) = (w * t).sin_cos();
                q[i] += (a * sn - b * cs) / w;
                qd[i] += a * cs + b * sn;
                qdd[i] += w * (-a * sn + b * cs);
            }
        }
        s.q.push(q);
        s.qd.push(qd);
        s.qdd.push(qdd);
    }
    s
}

/// One identification run and its comparison with the truth.
#[derive(Debug, Clone)]
pub struct Run {
    /// σ of the Gaussian noise added to every torque sample (N·m or N).
    pub sigma: f64,
    pub estimate: Estimate,
}

/// The experiment: the base parameters, their true values, and a run without and a run
/// with noise on the same trajectory.
#[derive(Debug, Clone)]
pub struct Experiment {
    pub base: BaseParameters,
    pub samples: usize,
    /// RMS of the noise-free torques.
    pub u_rms: f64,
    pub clean: Run,
    pub noisy: Run,
}

/// A standard normal number by the Box–Muller transform of two uniform ones.
fn gaussian(rng: &mut impl Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // in (0, 1]
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Samples per experiment.
pub const SAMPLES: usize = 400;

/// Runs the experiment on `model` with seed `seed`: [`SAMPLES`] samples of an
/// [`excitation`], u = RNEA(q, q̇, q̈) (the "measurement"), then Gaussian noise of σ =
/// `noise` × RMS(u) on every torque (Box–Muller on the seeded ChaCha8 generator), and
/// [`identify`] on both. Deterministic in (`model`, `seed`, `noise`).
pub fn experiment(model: &NumericModel, seed: u64, noise: f64) -> Result<Experiment, ExampleError> {
    if !(noise.is_finite() && (0.0..=1.0).contains(&noise)) {
        return Err(ExampleError::Noise {
            robot: model.name.clone(),
            noise,
        });
    }
    let n = model.dof();
    let base = base_parameters(model, 60, seed)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut clean = excitation(&mut rng, n, SAMPLES);
    let mut data = Data::new(model);
    for s in 0..SAMPLES {
        let u = rnea(model, &mut data, &clean.q[s], &clean.qd[s], &clean.qdd[s]);
        clean.u.push(u.as_slice().to_vec());
    }
    let u_rms =
        (clean.u.iter().flatten().map(|x| x * x).sum::<f64>() / (SAMPLES * n) as f64).sqrt();
    let sigma = noise * u_rms;
    let mut noisy = clean.clone();
    for u in noisy.u.iter_mut().flatten() {
        *u += sigma * gaussian(&mut rng);
    }
    let file = format!("{}: simulated excitation", model.name);
    let run = |s: &Samples, sigma: f64| -> Result<Run, ExampleError> {
        Ok(Run {
            sigma,
            estimate: identify(model, &base, s, &file)?,
        })
    };
    Ok(Experiment {
        clean: run(&clean, 0.0)?,
        noisy: run(&noisy, sigma)?,
        base,
        samples: SAMPLES,
        u_rms,
    })
}
