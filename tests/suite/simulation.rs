//! Direct and inverse dynamics over time: energy conservation and the integrators' orders,
//! dissipation, the work–energy balance, simulate(inverse(q_d)) ≈ q_d, iterative learning,
//! CSV and plots. Reference models are the closed-form pendulum and planar RR arm of the
//! course notes (`dynbook::sim::analytic`), themselves checked against finite differences.

use crate::common::proptest_config;
use crate::common::robot_strategies;

use dynbook::sim::analytic::{Pendulum, PlanarRR};
use dynbook::sim::plot::{Chart, Curve, render_svg};
use dynbook::sim::{
    Desired, Energy, Integrator, LearningOptions, MAX_TRIALS, Plant, RobotPlant, SimError,
    SimOptions, TimeSeries, Torque, inverse_dynamics, learn, parse_numbers, simulate, step_count,
    tracking_error,
};
use proptest::prelude::*;

const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

fn run(
    plant: &mut dyn Plant,
    q0: &[f64],
    qd0: &[f64],
    torque: &Torque,
    t: f64,
    dt: f64,
    integrator: Integrator,
) -> dynbook::sim::Trajectory {
    simulate(plant, q0, qd0, torque, &SimOptions::new(t, dt, integrator)).expect("simulation runs")
}

fn u_columns(series: &TimeSeries, n: usize) -> TimeSeries {
    let names: Vec<String> = (1..=n).map(|i| format!("u{i}")).collect();
    series.select(&names, "u_d").unwrap()
}

/// The RR arm with the Coriolis/centrifugal vector dropped: a deliberately wrong plant.
struct NoCoriolis(PlanarRR);

impl Plant for NoCoriolis {
    fn dof(&self) -> usize {
        2
    }
    fn acceleration(
        &mut self,
        q: &[f64],
        _qd: &[f64],
        u: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), String> {
        let m = self.0.inertia_matrix(q);
        let g = self.0.gravity_vector(q);
        let b = [u[0] - g[0], u[1] - g[1]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        qdd[0] = (m[1][1] * b[0] - m[0][1] * b[1]) / det;
        qdd[1] = (m[0][0] * b[1] - m[1][0] * b[0]) / det;
        Ok(())
    }
    fn inverse(&mut self, q: &[f64], _qd: &[f64], qdd: &[f64], u: &mut [f64]) {
        let m = self.0.inertia_matrix(q);
        let g = self.0.gravity_vector(q);
        for i in 0..2 {
            u[i] = m[i][0] * qdd[0] + m[i][1] * qdd[1] + g[i];
        }
    }
    fn gravity(&mut self, q: &[f64], out: &mut [f64]) {
        self.0.gravity(q, out)
    }
    fn nonconservative(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        self.0.nonconservative(q, qd, out)
    }
    fn energy(&mut self, q: &[f64], qd: &[f64]) -> Energy {
        self.0.energy(q, qd)
    }
}

/// Energy scale of the RR arm: the largest change of U, `2 g0 ((m1 d_c1 + m2 l1) + m2 d_c2)`.
fn rr_energy_scale(p: &PlanarRR) -> f64 {
    2.0 * p.g0 * (p.m1 * p.d_c1 + p.m2 * p.l1 + p.m2 * p.d_c2)
}

/// Fastest small-oscillation frequency scale of the RR arm, `√(E_scale / (½ m_22))` bounded
/// below by the hanging frequencies; used to make step sizes dimensionless.
fn rr_frequency(p: &PlanarRR) -> f64 {
    let m22 = p.i2 + p.m2 * p.d_c2 * p.d_c2;
    (p.m2 * p.d_c2 * p.g0 / m22)
        .sqrt()
        .max(((p.m1 * p.d_c1 + p.m2 * p.l1) * p.g0 / p.inertia_matrix(&[0.0, 0.0])[0][0]).sqrt())
}

// ---------------------------------------------------------------- the reference plants

#[test]
fn analytic_rr_matches_finite_differences_of_its_energies() {
    // Independent second computation: c_k = Σ_ij c_kij q̇_i q̇_j with the Christoffel symbols
    // from central differences of M, and g = ∂U/∂q from central differences of U.
    let p = PlanarRR::course_values();
    let mut plant = p;
    let (q, qd) = ([0.4, -0.9], [1.3, -0.7]);
    let h = 1e-6;
    let dm = |k: usize| {
        let (mut a, mut b) = (q, q);
        a[k] += h;
        b[k] -= h;
        let (ma, mb) = (p.inertia_matrix(&a), p.inertia_matrix(&b));
        [
            [
                (ma[0][0] - mb[0][0]) / (2.0 * h),
                (ma[0][1] - mb[0][1]) / (2.0 * h),
            ],
            [
                (ma[1][0] - mb[1][0]) / (2.0 * h),
                (ma[1][1] - mb[1][1]) / (2.0 * h),
            ],
        ]
    };
    let d = [dm(0), dm(1)];
    let c = p.coriolis(&q, &qd);
    for k in 0..2 {
        let mut ck = 0.0;
        for i in 0..2 {
            for j in 0..2 {
                ck += 0.5 * (d[i][k][j] + d[j][k][i] - d[k][i][j]) * qd[i] * qd[j];
            }
        }
        // Central differences: error O(h²) ≈ 1e-12 times the scale of M'' (≈ 0.2), plus
        // rounding ε·|M|/h ≈ 1e-10; 1e-7 leaves a wide margin.
        assert!((ck - c[k]).abs() < 1e-7, "c_{k}: {ck} vs {}", c[k]);
        let (mut a, mut b) = (q, q);
        a[k] += h;
        b[k] -= h;
        let du = (plant.energy(&a, &[0.0; 2]).potential - plant.energy(&b, &[0.0; 2]).potential)
            / (2.0 * h);
        assert!((du - p.gravity_vector(&q)[k]).abs() < 1e-6 * rr_energy_scale(&p));
    }
}

// ---------------------------------------------------------------- energy conservation

#[test]
fn rk4_conserves_energy_within_its_fourth_order_bound() {
    // Global error of RK4 over [0, T] is ≤ C (ω h)⁴ ω T relative to the energy scale; with
    // C = 1 (the local error constant of RK4 is 1/120..1/24 of (ωh)⁵) the bound is safe.
    let mut p = Pendulum::course_values().frictionless();
    let w = p.natural_frequency();
    let scale = p.mass * p.g0 * p.com_distance;
    for q0 in [0.5, 2.0, 3.0] {
        let (t, h) = (5.0, 0.005);
        let drift = run(&mut p, &[q0], &[0.0], &Torque::Zero, t, h, Integrator::Rk4).energy_drift();
        let bound = scale * (w * h).powi(4) * w * t;
        assert!(drift < bound, "q0 = {q0}: drift {drift:e} ≥ {bound:e}");
    }
}

#[test]
fn halving_the_step_shrinks_rk4_drift_by_about_sixteen() {
    // Global error O(h⁴): drift(h)/drift(h/2) → 2⁴ = 16 as h → 0, with a relative correction
    // O(ω h) (≈ 5 % here); [12, 20] also rules out orders 3 (8) and 5 (32).
    let mut p = Pendulum::course_values().frictionless();
    let d = |p: &mut Pendulum, h| {
        run(p, &[3.0], &[0.0], &Torque::Zero, 5.0, h, Integrator::Rk4).energy_drift()
    };
    let ratio = d(&mut p, 0.005) / d(&mut p, 0.0025);
    assert!((12.0..20.0).contains(&ratio), "pendulum ratio {ratio}");
    let mut rr = PlanarRR::course_values();
    let d = |p: &mut PlanarRR, h| {
        run(
            p,
            &[0.3, 1.0],
            &[0.0, 0.0],
            &Torque::Zero,
            2.0,
            h,
            Integrator::Rk4,
        )
        .energy_drift()
    };
    let ratio = d(&mut rr, 0.0025) / d(&mut rr, 0.00125);
    assert!((12.0..20.0).contains(&ratio), "RR ratio {ratio}");
}

#[test]
fn semi_implicit_euler_is_first_order_and_its_energy_error_stays_bounded() {
    let mut p = Pendulum::course_values().frictionless();
    let w = p.natural_frequency();
    let scale = p.mass * p.g0 * p.com_distance;
    // First order: the energy error is O(h), so halving h halves it (ratio 2 ± 10 %, the
    // O(h) relative correction being ωh ≈ 3.5 %).
    let d = |p: &mut Pendulum, h| {
        run(
            p,
            &[2.0],
            &[0.0],
            &Torque::Zero,
            5.0,
            h,
            Integrator::SemiImplicitEuler,
        )
        .energy_drift()
    };
    let ratio = d(&mut p, 0.01) / d(&mut p, 0.005);
    assert!((1.8..2.2).contains(&ratio), "ratio {ratio}");
    // Symplectic (M constant): the error oscillates with amplitude O(ωh) E_scale and does not
    // grow; over 60 s (≈ 33 periods) the last 10 s are no worse than the first 10 s + 20 %.
    let h = 0.01;
    let traj = run(
        &mut p,
        &[2.0],
        &[0.0],
        &Torque::Zero,
        60.0,
        h,
        Integrator::SemiImplicitEuler,
    );
    let e = traj.total_energy();
    let window = |a: f64, b: f64| {
        traj.t
            .iter()
            .zip(&e)
            .filter(|(t, _)| **t >= a && **t <= b)
            .map(|(_, x)| (x - e[0]).abs())
            .fold(0.0, f64::max)
    };
    let (first, last) = (window(0.0, 10.0), window(50.0, 60.0));
    assert!(
        last <= 1.2 * first,
        "energy error grows: {first:e} then {last:e}"
    );
    assert!(first < scale * w * h, "{first:e} exceeds the O(ωh) bound");
    // RK4, not symplectic, drifts monotonically instead: the contrast is visible.
    let rk = run(
        &mut p,
        &[2.0],
        &[0.0],
        &Torque::Zero,
        60.0,
        0.05,
        Integrator::Rk4,
    );
    let er = rk.total_energy();
    assert!(
        er[er.len() - 1] < er[er.len() / 2] && er[er.len() / 2] < er[0],
        "RK4 dissipates numerically"
    );
}

#[test]
fn a_dropped_coriolis_term_breaks_energy_conservation() {
    // Without c the model violates q̇ᵀ(Ṁ − 2S)q̇ = 0, so E changes at O(1), far above the
    // RK4 bound that the correct plant meets.
    let p = PlanarRR::course_values();
    let (t, h) = (2.0, 0.002);
    let bound = rr_energy_scale(&p) * (rr_frequency(&p) * h).powi(4) * rr_frequency(&p) * t;
    let good = run(
        &mut p.clone(),
        &[0.3, 1.0],
        &[1.0, -1.0],
        &Torque::Zero,
        t,
        h,
        Integrator::Rk4,
    )
    .energy_drift();
    let bad = run(
        &mut NoCoriolis(p),
        &[0.3, 1.0],
        &[1.0, -1.0],
        &Torque::Zero,
        t,
        h,
        Integrator::Rk4,
    )
    .energy_drift();
    assert!(good < bound, "{good:e} ≥ {bound:e}");
    assert!(
        bad > 1e3 * bound,
        "the wrong plant went unnoticed: {bad:e} vs {bound:e}"
    );
}

proptest! {
    #![proptest_config(proptest_config::config("simulation", 24))]

    #[test]
    fn rr_energy_is_conserved_for_random_arms_and_states(
        m1 in 0.5..5.0f64, m2 in 0.5..5.0f64, l1 in 0.2..1.0f64, f1 in 0.1..0.9f64, d_c2 in 0.05..0.6f64,
        k1 in 0.02..0.2f64, k2 in 0.02..0.2f64,
        q1 in -3.0..3.0f64, q2 in -3.0..3.0f64, v1 in -2.0..2.0f64, v2 in -2.0..2.0f64,
    ) {
        // Physically valid: CoM inside link 1, positive masses, inertias of rods/boxes
        // I = k m l² with k in [0.02, 0.2] (a thin rod about its centre has 1/12).
        let p = PlanarRR { m1, m2, l1, d_c1: f1 * l1, d_c2, i1: k1 * m1 * l1 * l1, i2: k2 * m2 * d_c2 * d_c2 * 4.0, g0: 9.81, damping: [0.0; 2] };
        let mut plant = p;
        let (t, h) = (1.0, 0.002);
        let traj = run(&mut plant, &[q1, q2], &[v1, v2], &Torque::Zero, t, h, Integrator::Rk4);
        // Scale: potential range plus initial kinetic energy; frequency: the larger of the
        // gravity frequency and the fastest joint rate reached (an ill-conditioned M lets a
        // light link whip around), twice for the two links.
        let scale = rr_energy_scale(&p) + traj.energy[0].kinetic;
        let fastest = traj.qd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let w = rr_frequency(&p).max(fastest) * 2.0;
        let bound = scale * (w * h).powi(4) * w * t;
        prop_assert!(traj.energy_drift() < bound, "drift {:e} bound {:e}", traj.energy_drift(), bound);
    }
}

// ---------------------------------------------------------------- dissipation and work

#[test]
fn friction_makes_energy_non_increasing() {
    // Ė = −q̇ᵀ D q̇ ≤ 0 with u = 0. Between samples RK4 adds an error of O((ωh)⁵) E_scale per
    // step, so E may rise by at most that (1e-12 E_scale here) from one sample to the next.
    let mut p = Pendulum::course_values();
    let traj = run(
        &mut p,
        &[2.5],
        &[0.0],
        &Torque::Zero,
        10.0,
        0.001,
        Integrator::Rk4,
    );
    let e = traj.total_energy();
    let tol = 1e-12 * p.mass * p.g0 * p.com_distance;
    assert!(e.windows(2).all(|w| w[1] <= w[0] + tol));
    assert!(
        e[e.len() - 1] < e[0] - 0.1,
        "friction must dissipate visibly"
    );
    let mut rr = PlanarRR {
        damping: [0.3, 0.2],
        ..PlanarRR::course_values()
    };
    let traj = run(
        &mut rr,
        &[0.3, 1.0],
        &[0.0, 0.0],
        &Torque::Zero,
        3.0,
        0.001,
        Integrator::Rk4,
    );
    let e = traj.total_energy();
    let tol = 1e-10 * rr_energy_scale(&rr);
    assert!(e.windows(2).all(|w| w[1] <= w[0] + tol));
}

#[test]
fn the_work_of_u_and_friction_equals_the_change_of_energy() {
    // E(t) − E(0) = ∫ q̇ᵀ(u + f_nc) dt (course notes). The trapezoid rule errs by
    // ≤ T h²/12 max|P̈|; with P ≈ amplitude × frequency², max|P̈| ≤ ω_u² max|P| and the
    // bound below takes ω_u = 10 rad/s, the fastest rate in the motion.
    let mut p = Pendulum::course_values();
    let h = 0.001;
    let mut u = TimeSeries::new(vec!["u1".into()]);
    for j in 0..=4000 {
        let t = j as f64 * h;
        u.push(t, &[3.0 * (3.0 * t).sin()]);
    }
    let traj = run(
        &mut p,
        &[0.5],
        &[0.0],
        &Torque::Table(&u),
        4.0,
        h,
        Integrator::Rk4,
    );
    let e = traj.total_energy();
    let w = traj.work();
    let max_power = (0..traj.len())
        .map(|i| (traj.qd_at(i)[0] * (traj.u_at(i)[0] + traj.f_nc[i])).abs())
        .fold(0.0, f64::max);
    let bound = 4.0 * h * h / 12.0 * 100.0 * max_power + 1e-9;
    for i in 0..traj.len() {
        assert!(
            (e[i] - e[0] - w[i]).abs() < bound,
            "t = {}: ΔE {} vs W {}",
            traj.t[i],
            e[i] - e[0],
            w[i]
        );
    }
    // Deliberately wrong: forgetting the friction power misses the balance by far.
    let mut without = traj.clone();
    without.f_nc.fill(0.0);
    let w_bad = without.work();
    let n = traj.len() - 1;
    assert!((e[n] - e[0] - w_bad[n]).abs() > 1e3 * bound);
}

// ---------------------------------------------------------------- inverse dynamics

fn hanging_rr_motion() -> Desired {
    Desired::quintic(vec![-HALF_PI, 0.0], vec![-HALF_PI + 1.0, 0.8], 2.0).unwrap()
}

#[test]
fn simulating_the_inverse_dynamics_reproduces_the_desired_motion() {
    // u_d is interpolated linearly between samples, an O(h²) error in u, hence O(h²) in q:
    // halving h divides the tracking error by ≈ 4 (range [3, 5]). Absolute bounds: the
    // torque error h²/8 · max|ü_d| acts for T = 2 s on the inertia, ≈ 1e-4 rad at h = 0.01.
    let cases: Vec<(Box<dyn Plant>, Desired, f64)> = vec![
        (
            Box::new(Pendulum::course_values()),
            Desired::quintic(vec![0.0], vec![2.0], 2.0).unwrap(),
            2e-4,
        ),
        (
            Box::new(Pendulum::course_values()),
            Desired::sine(vec![0.3], vec![1.0], 0.5).unwrap(),
            2e-4,
        ),
        (
            Box::new(PlanarRR {
                damping: [0.1, 0.1],
                ..PlanarRR::course_values()
            }),
            hanging_rr_motion(),
            1e-3,
        ),
    ];
    for (mut plant, desired, tol) in cases {
        let n = plant.dof();
        let mut error = |h: f64| {
            let u = u_columns(
                &inverse_dynamics(plant.as_mut(), &desired, 2.0, h).unwrap(),
                n,
            );
            let (q0, qd0) = desired.initial_state();
            let traj = run(
                plant.as_mut(),
                &q0,
                &qd0,
                &Torque::Table(&u),
                2.0,
                h,
                Integrator::Rk4,
            );
            tracking_error(&traj, &desired).position
        };
        let (e1, e2) = (error(0.01), error(0.005));
        assert!(e1 < tol, "{desired:?}: {e1:e}");
        assert!(
            (3.0..5.0).contains(&(e1 / e2)),
            "{desired:?}: ratio {}",
            e1 / e2
        );
    }
}

#[test]
fn inverse_dynamics_without_coriolis_fails_to_reproduce_the_motion() {
    let desired = hanging_rr_motion();
    let mut good = PlanarRR::course_values();
    let u = u_columns(
        &inverse_dynamics(&mut NoCoriolis(good), &desired, 2.0, 0.005).unwrap(),
        2,
    );
    let (q0, qd0) = desired.initial_state();
    let traj = run(
        &mut good,
        &q0,
        &qd0,
        &Torque::Table(&u),
        2.0,
        0.005,
        Integrator::Rk4,
    );
    assert!(tracking_error(&traj, &desired).position > 1e-2);
}

#[test]
fn inverse_dynamics_satisfies_the_forward_model_at_every_sample() {
    // Independent check: the forward dynamics of u_d gives back q̈_d (M⁻¹ versus M).
    let mut p = PlanarRR {
        damping: [0.2, 0.1],
        ..PlanarRR::course_values()
    };
    let desired = Desired::sine(vec![0.2, -0.4], vec![0.8, 1.2], 0.7).unwrap();
    let s = inverse_dynamics(&mut p, &desired, 1.5, 0.01).unwrap();
    let mut qdd = [0.0; 2];
    for i in 0..s.len() {
        let r = s.row(i);
        p.acceleration(&r[0..2], &r[2..4], &r[6..8], &mut qdd)
            .unwrap();
        for k in 0..2 {
            assert!((qdd[k] - r[4 + k]).abs() < 1e-10 * (1.0 + r[4 + k].abs()));
        }
    }
}

proptest! {
    #![proptest_config(proptest_config::config("simulation", 16))]

    #[test]
    fn inverse_then_simulate_tracks_random_quintics_of_random_arms(
        m1 in 0.5..5.0f64, m2 in 0.5..5.0f64, l1 in 0.2..1.0f64, f1 in 0.1..0.9f64, d_c2 in 0.05..0.6f64,
        a in -0.8..0.8f64, b in -0.8..0.8f64,
    ) {
        let p = PlanarRR { m1, m2, l1, d_c1: f1 * l1, d_c2, i1: 0.08 * m1 * l1 * l1, i2: 0.3 * m2 * d_c2 * d_c2, g0: 9.81, damping: [0.05; 2] };
        let mut plant = p;
        let desired = Desired::quintic(vec![-HALF_PI, 0.0], vec![-HALF_PI + a, b], 1.0).unwrap();
        let u = u_columns(&inverse_dynamics(&mut plant, &desired, 1.0, 0.002).unwrap(), 2);
        let (q0, qd0) = desired.initial_state();
        let traj = run(&mut plant, &q0, &qd0, &Torque::Table(&u), 1.0, 0.002, Integrator::Rk4);
        // O(h² ü/8) torque error over ≤ 1 s near the stable hanging posture: 1e-3 rad of
        // a motion of ≤ 0.8 rad is a generous bound.
        prop_assert!(tracking_error(&traj, &desired).position < 1e-3);
    }
}

// ---------------------------------------------------------------- iterative learning

fn options(trials: usize, gains: (f64, f64)) -> LearningOptions {
    LearningOptions {
        trials,
        duration: 2.0,
        sample_time: 0.01,
        substeps: 10,
        integrator: Integrator::Rk4,
        gains,
        lead: 1,
        smoothing: true,
        feedback: Some((100.0, 20.0)),
    }
}

fn assert_converges(plant: &mut dyn Plant, desired: &Desired, trials: usize) {
    let report = learn(plant, desired, &options(trials, (100.0, 20.0))).unwrap();
    let e: Vec<f64> = report.trials.iter().map(|t| t.error_rms).collect();
    let du: Vec<f64> = report
        .trials
        .iter()
        .map(|t| t.torque_distance_rms)
        .collect();
    // Decreasing over the trials, and after K trials the error is 1e-4 of the first one.
    assert!(
        e.windows(2).all(|w| w[1] < w[0]),
        "error not decreasing: {e:?}"
    );
    assert!(e[trials - 1] < 1e-4 * e[0], "{e:?}");
    // u_k approaches the analytic u_d: the distance shrinks by 1e-2 at least (the limit is
    // the O(T_c²) smoothing bias, not zero).
    assert!(du[trials - 1] < 1e-2 * du[0], "{du:?}");
    let ud_rms = (report.reference.values.iter().map(|x| x * x).sum::<f64>()
        / report.reference.len() as f64)
        .sqrt();
    assert!(du[trials - 1] < 1e-2 * ud_rms);
}

#[test]
fn learning_converges_on_the_pendulum() {
    assert_converges(
        &mut Pendulum::course_values(),
        &Desired::quintic(vec![0.0], vec![2.0], 2.0).unwrap(),
        8,
    );
}

#[test]
fn learning_converges_on_the_rr_arm() {
    assert_converges(&mut PlanarRR::course_values(), &hanging_rr_motion(), 10);
}

#[test]
fn a_wrong_sign_in_the_learning_update_is_caught() {
    let report = learn(
        &mut Pendulum::course_values(),
        &Desired::quintic(vec![0.0], vec![2.0], 2.0).unwrap(),
        &options(4, (-100.0, -20.0)),
    );
    let grows = match report {
        Ok(r) => r.trials[3].error_rms > r.trials[0].error_rms,
        Err(SimError::Diverged { .. }) => true,
        Err(e) => panic!("{e}"),
    };
    assert!(grows, "u_(k+1) = u_k − L e_k must not converge");
}

// ---------------------------------------------------------------- files and plots

#[test]
fn csv_round_trips_exactly_and_bad_files_are_rejected() {
    let mut p = PlanarRR::course_values();
    let traj = run(
        &mut p,
        &[0.1, 0.2],
        &[0.3, -0.4],
        &Torque::GravityCompensation,
        0.05,
        0.01,
        Integrator::Rk4,
    );
    let text = traj.to_csv();
    assert!(text.starts_with("t,q1,q2,qd1,qd2,u1,u2,T,U,E\n"));
    let back = TimeSeries::from_csv(&text, "traj.csv").unwrap();
    assert_eq!(back.to_csv(), text, "formatting is a lossless round trip");
    assert_eq!(back.row(3)[0], traj.q_at(3)[0]);
    for (bad, rule) in [
        ("t,u1\n0,1,2\n", "3 columns, but the header has 2"),
        ("t,u1\n0,abc\n", "'abc' is not a number"),
        ("t,u1\n0,NaN\n", "not finite"),
        ("t,u1\n0,1\n0,2\n", "strictly increase"),
        ("time,u1\n0,1\n", "first column must be 't'"),
        ("t,u1\n", "no data line"),
    ] {
        let err = TimeSeries::from_csv(bad, "u.csv").unwrap_err().to_string();
        assert!(
            err.starts_with("u.csv: line ") && err.contains(rule),
            "{err}"
        );
    }
}

#[test]
fn bad_options_are_rejected_with_the_option_and_rule() {
    // The library names fields (`dt: ...`); only the CLI writes flags (`--dt`).
    for (t, dt, field) in [
        (1.0, 0.0, "dt: "),
        (1.0, -1e-3, "dt: "),
        (1.0, f64::NAN, "dt: "),
        (0.0, 1e-3, "t: "),
        (f64::INFINITY, 1e-3, "t: "),
    ] {
        let err = step_count(t, dt).unwrap_err().to_string();
        assert!(
            err.starts_with(field) && err.contains("> 0") && !err.contains("--"),
            "{err}"
        );
    }
    let mut p = PlanarRR::course_values();
    let err = simulate(
        &mut p,
        &[0.0],
        &[0.0, 0.0],
        &Torque::Zero,
        &SimOptions::new(1.0, 0.01, Integrator::Rk4),
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("q0: expected 2 comma-separated values"),
        "{err}"
    );
    assert!(
        "euler"
            .parse::<Integrator>()
            .unwrap_err()
            .to_string()
            .contains("rk4 or semi-implicit-euler")
    );
    let (n, h) = step_count(5.0, 1e-3).unwrap();
    assert_eq!(n, 5000);
    assert!(h <= 1e-3 && (n as f64 * h - 5.0).abs() < 1e-12);
    let (n, h) = step_count(1.0, 0.3).unwrap();
    assert!(n == 4 && h <= 0.3);
}

#[test]
fn plots_are_deterministic_and_labelled() {
    let mut p = Pendulum::course_values();
    let traj = run(
        &mut p,
        &[1.0],
        &[0.0],
        &Torque::Zero,
        2.0,
        0.01,
        Integrator::Rk4,
    );
    let chart = || Chart {
        title: "Energy of the pendulum".into(),
        x_label: "time t [s]".into(),
        y_label: "energy [J]".into(),
        curves: vec![
            Curve::new(
                "T",
                &traj.t,
                &traj.energy.iter().map(|e| e.kinetic).collect::<Vec<_>>(),
            ),
            Curve::new("E = T + U", &traj.t, &traj.total_energy()),
        ],
        log_y: false,
    };
    let log = Chart {
        title: "Learning".into(),
        x_label: "trial k".into(),
        y_label: "error [rad]".into(),
        curves: vec![Curve::new("e", &[1.0, 2.0, 3.0], &[1.0, 1e-2, 1e-4])],
        log_y: true,
    };
    let a = render_svg(&[chart(), log.clone()], 800, 360).unwrap();
    let b = render_svg(&[chart(), log], 800, 360).unwrap();
    assert_eq!(a, b);
    for text in [
        "<svg",
        "Energy of the pendulum",
        "time t [s]",
        "energy [J]",
        "E = T + U",
        "trial k",
    ] {
        assert!(a.contains(text), "missing {text}");
    }
    assert!(
        !a.contains("\n\n"),
        "no blank line, so the SVG can be inlined in Markdown"
    );
}

#[test]
fn book_directives_render_deterministic_inline_figures() {
    use dynbook::book::figures::book_directive;
    use dynbook::sim::figures::builtin_plant;
    for (kind, robot, args) in [
        (
            "simulate",
            "builtin:pendulum",
            vec!["q0=1.5", "t=2", "dt=0.01"],
        ),
        (
            "inverse",
            "builtin:rr-planar",
            vec!["q0=-1.5708,0", "q1=-0.5708,0.8", "dt=0.01"],
        ),
        (
            "learn",
            "builtin:pendulum",
            vec!["q1=2", "trials=3", "dt=0.002"],
        ),
    ] {
        let render =
            || book_directive(kind, robot, builtin_plant(robot).unwrap().as_mut(), &args).unwrap();
        let a = render();
        assert_eq!(a, render(), "{kind}");
        assert!(
            a.starts_with("<figure") && a.contains("<svg") && a.contains("<figcaption>"),
            "{kind}"
        );
        assert!(
            !a.contains("\n\n"),
            "{kind}: a blank line would end the HTML block"
        );
    }
    let err = book_directive(
        "simulate",
        "builtin:pendulum",
        builtin_plant("builtin:pendulum").unwrap().as_mut(),
        &["dt=0"],
    )
    .unwrap_err();
    // The book writes the field as its directive key.
    assert!(err.to_string().starts_with("dt=: "), "{err}");
    assert!(!err.to_string().contains("--"), "{err}");
}

/// One constructor validates the learning options of the CLI and of the book: negative
/// gains, zero or too many trials and a step above the sampling time are rejected, by
/// field name, and a valid set gets `substeps = round(tc / dt)`.
#[test]
fn learning_options_are_validated_in_one_place() {
    let new = |trials, tc, dt, gains, feedback| {
        LearningOptions::new(trials, 2.0, tc, dt, Integrator::Rk4, gains, feedback)
    };
    let ok = new(10, 1e-2, 1e-3, (100.0, 20.0), None).unwrap();
    assert_eq!((ok.substeps, ok.lead, ok.smoothing), (10, 1, true));
    for (err, field) in [
        (new(0, 1e-2, 1e-3, (1.0, 1.0), None), "trials: "),
        (
            new(MAX_TRIALS + 1, 1e-2, 1e-3, (1.0, 1.0), None),
            "trials: ",
        ),
        (new(5, 0.0, 1e-3, (1.0, 1.0), None), "tc: "),
        (new(5, 1e-2, f64::NAN, (1.0, 1.0), None), "dt: "),
        (new(5, 1e-3, 1e-2, (1.0, 1.0), None), "dt: "),
        (new(5, 1e-2, 1e-3, (-1.0, 1.0), None), "gains: "),
        (
            new(5, 1e-2, 1e-3, (1.0, 1.0), Some((1.0, -1.0))),
            "feedback: ",
        ),
    ] {
        let err = err.unwrap_err().to_string();
        assert!(err.starts_with(field) && !err.contains("--"), "{err}");
    }
    // The book goes through the same constructor: negative gains are rejected there too.
    let err = dynbook::book::figures::book_directive(
        "learn",
        "builtin:pendulum",
        dynbook::sim::figures::builtin_plant("builtin:pendulum")
            .unwrap()
            .as_mut(),
        &["gains=-1,2", "trials=2"],
    )
    .unwrap_err();
    assert!(err.to_string().starts_with("gains=: "), "{err}");
}

/// The one comma-list parser names the bad entry; the book adds its key.
#[test]
fn comma_lists_have_one_parser() {
    assert_eq!(parse_numbers("0.5, -1"), Ok(vec![0.5, -1.0]));
    assert_eq!(
        parse_numbers("1,x").unwrap_err().to_string(),
        "`x` is not a number"
    );
    let err = dynbook::book::figures::book_directive(
        "simulate",
        "builtin:rr-planar",
        dynbook::sim::figures::builtin_plant("builtin:rr-planar")
            .unwrap()
            .as_mut(),
        &["q0=1,x"],
    )
    .unwrap_err();
    assert!(
        err.to_string().starts_with("q0=: `x` is not a number"),
        "{err}"
    );
}

// ---------------------------------------------------------------- robot models

fn robot_file(name: &str) -> RobotPlant {
    let path = format!("{}/robots/{name}", env!("CARGO_MANIFEST_DIR"));
    let model = dynbook::robot::Model::load(&path)
        .unwrap()
        .numeric(&Default::default())
        .unwrap();
    RobotPlant::new(model)
}

proptest! {
    #![proptest_config(proptest_config::config("simulation", 24))]

    #[test]
    fn robot_files_agree_with_the_closed_form_models(
        q1 in -3.0..3.0f64, q2 in -3.0..3.0f64, v1 in -3.0..3.0f64, v2 in -3.0..3.0f64, u1 in -5.0..5.0f64, u2 in -5.0..5.0f64,
    ) {
        // Two independent computations: spatial-algebra CRBA/RNEA on the TOML files versus
        // the closed forms of the course notes. Relative agreement 1e-9 (rounding only).
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
        let mut file = robot_file("rr_planar.toml");
        let mut closed = PlanarRR::course_values();
        let (q, qd, u) = ([q1, q2], [v1, v2], [u1, u2]);
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        file.acceleration(&q, &qd, &u, &mut a).unwrap();
        closed.acceleration(&q, &qd, &u, &mut b).unwrap();
        prop_assert!(close(a[0], b[0]) && close(a[1], b[1]), "{a:?} vs {b:?}");
        file.inverse(&q, &qd, &u, &mut a);
        closed.inverse(&q, &qd, &u, &mut b);
        prop_assert!(close(a[0], b[0]) && close(a[1], b[1]), "{a:?} vs {b:?}");
        let (ef, ec) = (file.energy(&q, &qd), closed.energy(&q, &qd));
        prop_assert!(close(ef.kinetic, ec.kinetic) && close(ef.potential, ec.potential));
        let mut pf = robot_file("pendulum.toml");
        let mut pc = Pendulum::course_values();
        let (mut x, mut y) = ([0.0], [0.0]);
        pf.acceleration(&[q1], &[v1], &[u1], &mut x).unwrap();
        pc.acceleration(&[q1], &[v1], &[u1], &mut y).unwrap();
        prop_assert!(close(x[0], y[0]), "{x:?} vs {y:?}");
        let (ef, ec) = (pf.energy(&[q1], &[v1]), pc.energy(&[q1], &[v1]));
        prop_assert!(close(ef.total(), ec.total()));
    }
}

proptest! {
    #![proptest_config(proptest_config::config("simulation", 12))]

    #[test]
    fn random_robots_balance_energy_and_reproduce_inverse_dynamics(
        model in robot_strategies::robot_with(1..=7),
        seed in 0.0..1.0f64,
    ) {
        // Random valid robots (N ≤ 7, SPD inertias, motors and friction as generated):
        // E(T) − E(0) = ∫ q̇ᵀ(u + f_nc) dt within the trapezoid error, and
        // simulate(inverse(q_d)) ≈ q_d for a small, slow quintic.
        let n = model.dof();
        let mut plant = RobotPlant::new(model);
        let q0: Vec<f64> = (0..n).map(|i| (seed * 7.0 + i as f64).sin()).collect();
        // The step comes from the model: a random robot can be stiff (see
        // `the_stiff_coaxial_robot_needs_a_step_from_the_model`).
        let h = step_for(&mut plant, &q0);
        prop_assume!(h >= 1e-5, "too stiff for a test of this length (h = {:e})", h);
        let traj = simulate(&mut plant, &q0, &vec![0.0; n], &Torque::Zero, &SimOptions::new(0.2, h, Integrator::Rk4)).unwrap();
        let e = traj.total_energy();
        let w = traj.work();
        let last = traj.len() - 1;
        let scale = e.iter().chain(traj.energy.iter().map(|x| &x.kinetic)).fold(1e-3f64, |m, x| m.max(x.abs()));
        prop_assert!((e[last] - e[0] - w[last]).abs() < 1e-4 * scale, "ΔE {} W {}", e[last] - e[0], w[last]);
        let goal: Vec<f64> = q0.iter().map(|q| q + 0.05).collect();
        let desired = Desired::quintic(q0.clone(), goal, 0.3).unwrap();
        let u = u_columns(&inverse_dynamics(&mut plant, &desired, 0.3, h).unwrap(), n);
        let (a, b) = desired.initial_state();
        let traj = simulate(&mut plant, &a, &b, &Torque::Table(&u), &SimOptions::new(0.3, h, Integrator::Rk4)).unwrap();
        prop_assert!(tracking_error(&traj, &desired).position < 1e-4 * 0.05 + 1e-6);
    }
}

#[test]
fn the_panda_conserves_energy_and_learning_converges_on_the_rr_file() {
    let mut panda = robot_file("panda.toml");
    let q0 = [0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8];
    let d = |p: &mut RobotPlant, h| {
        run(p, &q0, &[0.0; 7], &Torque::Zero, 0.5, h, Integrator::Rk4).energy_drift()
    };
    let (a, b) = (d(&mut panda, 2e-3), d(&mut panda, 1e-3));
    // Fourth order (ratio ≈ 16, see above), unless both are at rounding level.
    prop_assert_ratio(a, b);
    assert_converges(&mut robot_file("rr_planar.toml"), &hanging_rr_motion(), 10);
}

/// An RK4 step for `plant` near `q0`, from the model: the fastest rates of the
/// linearised dynamics, ρ_v = ‖∂q̈/∂q̇‖_∞ (damping over inertia, a decay rate) and
/// ρ_q = ‖∂q̈/∂q‖_∞ (a squared frequency), by central differences. The infinity norm
/// bounds the spectral radius; RK4 is stable for |λ h| < 2.78 and accurate to a few
/// 1e-5 per unit time for |λ h| ≤ 0.1, hence h = min(1e-3, 0.1/ρ_v, 0.1/√ρ_q).
fn step_for(plant: &mut dyn Plant, q0: &[f64]) -> f64 {
    let n = q0.len();
    let (qd0, u) = (vec![0.0; n], vec![0.0; n]);
    let eps = 1e-6;
    let mut acc = |q: &[f64], qd: &[f64]| {
        let mut a = vec![0.0; n];
        plant.acceleration(q, qd, &u, &mut a).unwrap();
        a
    };
    let (mut jq, mut jv) = (vec![0.0f64; n], vec![0.0f64; n]);
    for k in 0..n {
        let (mut qp, mut qm) = (q0.to_vec(), q0.to_vec());
        qp[k] += eps;
        qm[k] -= eps;
        let (ap, am) = (acc(&qp, &qd0), acc(&qm, &qd0));
        let (mut vp, mut vm) = (qd0.clone(), qd0.clone());
        vp[k] += eps;
        vm[k] -= eps;
        let (bp, bm) = (acc(q0, &vp), acc(q0, &vm));
        for i in 0..n {
            jq[i] += ((ap[i] - am[i]) / (2.0 * eps)).abs();
            jv[i] += ((bp[i] - bm[i]) / (2.0 * eps)).abs();
        }
    }
    let rho_q = jq.iter().fold(0.0f64, |m, &x| m.max(x));
    let rho_v = jv.iter().fold(0.0f64, |m, &x| m.max(x));
    (1e-3f64)
        .min(0.1 / rho_v.max(1e-12))
        .min(0.1 / rho_q.sqrt().max(1e-12))
}

/// The random robot that made the suite fail on a fresh clone (issue 13), kept by
/// name: at the old fixed step RK4 blows up and `simulate` says so (suggesting a
/// smaller --dt); at the step chosen from the model the work–energy balance holds.
#[test]
fn the_stiff_coaxial_robot_needs_a_step_from_the_model() {
    let path = format!(
        "{}/tests/fixtures/stiff_coaxial.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let model = dynbook::robot::Model::load(&path)
        .unwrap()
        .numeric(&Default::default())
        .unwrap();
    let mut plant = RobotPlant::new(model);
    let (q0, qd0) = ([0.5, 0.2, 0.1], [1.0, 0.0, -1.0]);
    let fixed = simulate(
        &mut plant,
        &q0,
        &qd0,
        &Torque::Zero,
        &SimOptions::new(0.2, 1e-3, Integrator::Rk4),
    );
    let err = fixed.unwrap_err();
    assert!(matches!(err, SimError::Diverged { .. }), "{err}");
    assert!(err.to_string().contains("smaller step dt"), "{err}");
    let h = step_for(&mut plant, &q0);
    assert!(h < 1e-3 && h > 1e-6, "h = {h:e}");
    let traj = run(
        &mut plant,
        &q0,
        &qd0,
        &Torque::Zero,
        0.2,
        h,
        Integrator::Rk4,
    );
    let (e, w) = (traj.total_energy(), traj.work());
    let last = traj.len() - 1;
    // Same bound as the random suite: the trapezoid rule on the work integral.
    let scale = e.iter().fold(1e-3f64, |m, x| m.max(x.abs()));
    assert!(
        (e[last] - e[0] - w[last]).abs() < 1e-4 * scale,
        "ΔE {} W {}",
        e[last] - e[0],
        w[last]
    );
}

fn prop_assert_ratio(a: f64, b: f64) {
    assert!(
        b < 1e-9 || (12.0..20.0).contains(&(a / b)),
        "drift {a:e} then {b:e}"
    );
}
