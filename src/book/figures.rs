//! The book's figure directives, `{{#dynbook simulate|inverse|learn ROBOT key=value ...}}`:
//! the directive's keys become the simulation's options (with the same defaults and
//! validation as the command line, [`crate::sim::defaults`] and the options'
//! constructors), and the result an inline SVG figure with a one-line summary.

use crate::sim::figures::{energy_charts, figure, learning_charts, torque_chart};
use crate::sim::{
    Desired, Integrator, LearningOptions, Plant, SimError, SimOptions, Torque, Trajectory,
    defaults, format_number, inverse_dynamics, learn, parse_numbers, simulate, tracking_error,
};

fn vector(key: &str, text: &str, n: usize) -> Result<Vec<f64>, SimError> {
    let v = parse_numbers(text).map_err(|e| SimError::option(key, &e.to_string(), text))?;
    if v.len() != n {
        return Err(SimError::option(
            key,
            &format!("expected {n} finite values, one per joint"),
            text,
        ));
    }
    Ok(v)
}

fn number(key: &str, text: &str) -> Result<f64, SimError> {
    text.parse()
        .map_err(|_| SimError::option(key, "expected a number", text))
}

/// Expands the book directive `KIND ROBOT key=value...` into Markdown with an inline SVG
/// figure and a one-line summary. `plant` is the robot's plant (see [`builtin_plant`]).
///
/// * `simulate`: keys `q0`, `qd0`, `t` (5), `dt` (1e-3), `torque` (`zero`|`gravity`),
///   `integrator` (`rk4`); energy and energy-balance plots.
/// * `inverse`: keys `trajectory` (`quintic`|`sine`), `q0`, `q1`, `amplitude`,
///   `frequency` (0.5), `t` (2), `dt` (1e-3); the torques u_d(t) and the tracking error.
/// * `learn`: the keys of `inverse` plus `trials` (10), `gains` (`100,20`), `tc` (1e-2);
///   the learning curves.
pub fn book_directive(
    kind: &str,
    robot: &str,
    plant: &mut dyn Plant,
    args: &[&str],
) -> Result<String, SimError> {
    book_directive_with_trajectory(kind, robot, plant, args).map(|(text, _)| text)
}

/// [`book_directive`], and for `simulate` the simulated trajectory (for an animation of
/// the arm beside the energy plot).
pub fn book_directive_with_trajectory(
    kind: &str,
    robot: &str,
    plant: &mut dyn Plant,
    args: &[&str],
) -> Result<(String, Option<Trajectory>), SimError> {
    // Library errors name fields (`dt`); the book shows them as directive keys (`dt=`).
    directive(kind, robot, plant, args).map_err(|e| e.with_field_form(|f| format!("{f}=")))
}

fn directive(
    kind: &str,
    robot: &str,
    plant: &mut dyn Plant,
    args: &[&str],
) -> Result<(String, Option<Trajectory>), SimError> {
    let n = plant.dof();
    // The name comes from a chapter (a directive path): escaped for the HTML
    // caption, and reduced to harmless characters for the chart titles.
    let raw = robot.trim_start_matches("builtin:");
    let safe: String = raw
        .chars()
        .filter(|c| !matches!(c, '<' | '>' | '&' | '"' | '\'' | '$' | '\\') && !c.is_control())
        .collect();
    let name = safe.as_str();
    // The keys of each directive: `learn` takes those of `inverse` and its own.
    const INVERSE: &[&str] = &[
        "q0",
        "t",
        "dt",
        "integrator",
        "trajectory",
        "q1",
        "amplitude",
        "frequency",
    ];
    let learn_keys: Vec<&str> = INVERSE
        .iter()
        .copied()
        .chain(["gains", "tc", "trials"])
        .collect();
    let known: &[&str] = match kind {
        "simulate" => &["q0", "qd0", "t", "dt", "integrator", "torque"],
        "inverse" => INVERSE,
        _ => &learn_keys,
    };
    let mut kv = std::collections::BTreeMap::new();
    for a in args {
        let (k, v) = a
            .split_once('=')
            .ok_or_else(|| SimError::option(a, "expected key=value", a))?;
        if !known.contains(&k) {
            return Err(SimError::option(
                k,
                &format!("unknown key for {kind} (known: {})", known.join(", ")),
                v,
            ));
        }
        if kv.insert(k, v).is_some() {
            return Err(SimError::option(k, "given more than once", v));
        }
    }
    let get = |k: &str, d: &str| kv.get(k).copied().unwrap_or(d).to_owned();
    let zeros = vec!["0"; n].join(",");
    let q0 = vector("q0", &get("q0", &zeros), n)?;
    let duration = match kind {
        "simulate" => defaults::SIMULATE_DURATION,
        _ => defaults::MOTION_DURATION,
    };
    let duration = number("t", &get("t", &format_number(duration)))?;
    let dt = number("dt", &get("dt", &format_number(defaults::DT)))?;
    let integrator: Integrator = get("integrator", "rk4").parse()?;
    let desired = || -> Result<Desired, SimError> {
        match get("trajectory", "quintic").as_str() {
            "quintic" => {
                let ones: Vec<String> = q0.iter().map(|q| format_number(q + 1.0)).collect();
                Desired::quintic(
                    q0.clone(),
                    vector("q1", &get("q1", &ones.join(",")), n)?,
                    duration,
                )
            }
            "sine" => Desired::sine(
                q0.clone(),
                vector(
                    "amplitude",
                    &get(
                        "amplitude",
                        &vec![format_number(defaults::SINE_AMPLITUDE); n].join(","),
                    ),
                    n,
                )?,
                number(
                    "frequency",
                    &get("frequency", &format_number(defaults::SINE_FREQUENCY)),
                )?,
            ),
            other => Err(SimError::option(
                "trajectory",
                "expected quintic or sine",
                other,
            )),
        }
    };
    match kind {
        "simulate" => {
            let qd0 = vector("qd0", &get("qd0", &zeros), n)?;
            let torque = match get("torque", "zero").as_str() {
                "zero" => Torque::Zero,
                "gravity" => Torque::GravityCompensation,
                other => {
                    return Err(SimError::option(
                        "torque",
                        "expected zero or gravity",
                        other,
                    ));
                }
            };
            let traj = simulate(
                plant,
                &q0,
                &qd0,
                &torque,
                &SimOptions::new(duration, dt, integrator),
            )?;
            let e = traj.total_energy();
            let last = traj.len() - 1;
            let caption = format!(
                "{name}, {}, step {} s: E(0) = {:.4} J, E(T) − E(0) = {:.3e} J, work of u and friction = {:.3e} J.",
                integrator.name(),
                format_number(dt),
                e[0],
                e[last] - e[0],
                traj.work()[last]
            );
            Ok((figure(&energy_charts(&traj, name), &caption)?, Some(traj)))
        }
        "inverse" => {
            let desired = desired()?;
            let series = inverse_dynamics(plant, &desired, duration, dt)?;
            let names: Vec<String> = (1..=n).map(|i| format!("u{i}")).collect();
            let u = series.select(&names, "u_d")?;
            let (a, b) = desired.initial_state();
            let traj = simulate(
                plant,
                &a,
                &b,
                &Torque::Table(&u),
                &SimOptions::new(duration, dt, integrator),
            )?;
            let err = tracking_error(&traj, &desired);
            let caption = format!(
                "{name}: u_d along the desired motion; replaying u_d open loop ({}, step {} s) reproduces q_d within {:.2e} rad.",
                integrator.name(),
                format_number(dt),
                err.position
            );
            Ok((figure(&[torque_chart(&series, n, name)], &caption)?, None))
        }
        "learn" => {
            let desired = desired()?;
            let gains = vector("gains", &get("gains", defaults::LEARNING_GAINS), 2)?;
            let tc = number("tc", &get("tc", &format_number(defaults::SAMPLE_TIME)))?;
            let trials = number("trials", &get("trials", &defaults::TRIALS.to_string()))?;
            if !(trials >= 1.0 && trials.fract() == 0.0) {
                return Err(SimError::option(
                    "trials",
                    "expected a whole number",
                    trials,
                ));
            }
            let gains = (gains[0], gains[1]);
            let options = LearningOptions::new(
                trials.min(usize::MAX as f64) as usize,
                duration,
                tc,
                dt,
                integrator,
                gains,
                Some(gains),
            )?;
            let report = learn(plant, &desired, &options)?;
            let (first, last) = (report.trials[0], report.trials[report.trials.len() - 1]);
            let caption = format!(
                "{name}: {} trials, T_c = {} s; RMS error {:.2e} → {:.2e} rad, RMS of u_k − u_d {:.2e} → {:.2e} N m.",
                report.trials.len(),
                format_number(tc),
                first.error_rms,
                last.error_rms,
                first.torque_distance_rms,
                last.torque_distance_rms
            );
            Ok((figure(&learning_charts(&report, name), &caption)?, None))
        }
        other => Err(SimError::option(
            other,
            "expected simulate, inverse or learn",
            other,
        )),
    }
}
