//! The figures of direct and inverse dynamics (energy, torques, learning curves) and the
//! book directive that inlines them as SVG.

use super::analytic::{Pendulum, PlanarRR};
use super::defaults;
use super::plot::{Chart, Curve, render_svg};
use super::{
    Desired, Integrator, LearningOptions, LearningReport, Plant, SimError, SimOptions, TimeSeries,
    Torque, Trajectory, Trial, format_number, inverse_dynamics, learn, parse_numbers, simulate,
    tracking_error,
};

/// The energy figure: T, U, E over time, and E(t) − E(0) against the work of the
/// non-conservative forces.
pub fn energy_charts(traj: &Trajectory, name: &str) -> Vec<Chart> {
    let kinetic: Vec<f64> = traj.energy.iter().map(|e| e.kinetic).collect();
    let potential: Vec<f64> = traj.energy.iter().map(|e| e.potential).collect();
    let total = traj.total_energy();
    let change: Vec<f64> = total.iter().map(|e| e - total[0]).collect();
    vec![
        Chart {
            title: format!("Energy of the {name}"),
            x_label: "time t [s]".into(),
            y_label: "energy [J]".into(),
            curves: vec![
                Curve::new("kinetic T", &traj.t, &kinetic),
                Curve::new("potential U", &traj.t, &potential),
                Curve::new("total E = T + U", &traj.t, &total),
            ],
            log_y: false,
        },
        Chart {
            title: "Energy balance: E(t) - E(0) and the work of u and friction".into(),
            x_label: "time t [s]".into(),
            y_label: "energy [J]".into(),
            curves: vec![
                Curve::new("E(t) - E(0)", &traj.t, &change),
                Curve::new("work of u + f_nc", &traj.t, &traj.work()),
            ],
            log_y: false,
        },
    ]
}

/// The chart of the torques u_d(t).
pub fn torque_chart(series: &TimeSeries, n: usize, name: &str) -> Chart {
    let curves = (1..=n)
        .map(|i| {
            let j = series
                .names
                .iter()
                .position(|c| *c == format!("u{i}"))
                .expect("u columns");
            Curve::new(&format!("u{i}"), &series.t, &series.column(j))
        })
        .collect();
    Chart {
        title: format!("Inverse dynamics of the {name}: u_d = M q''_d + c + g - f_nc"),
        x_label: "time t [s]".into(),
        y_label: "torque u_d [N m] (force [N] for prismatic joints)".into(),
        curves,
        log_y: false,
    }
}

/// The learning curves: position error and distance from u_d per trial (log scale).
pub fn learning_charts(report: &LearningReport, name: &str) -> Vec<Chart> {
    let k: Vec<f64> = report.trials.iter().map(|t| t.index as f64).collect();
    let col = |f: fn(&Trial) -> f64| report.trials.iter().map(f).collect::<Vec<f64>>();
    vec![
        Chart {
            title: format!("Iterative learning on the {name}: tracking error per trial"),
            x_label: "trial k".into(),
            y_label: "position error [rad] (log)".into(),
            curves: vec![
                Curve::new("RMS of e_k over [0, T]", &k, &col(|t| t.error_rms)),
                Curve::new("max |e_k|", &k, &col(|t| t.error_max)),
            ],
            log_y: true,
        },
        Chart {
            title: "Distance of the learned torque u_k from the analytic u_d".into(),
            x_label: "trial k".into(),
            y_label: "torque [N m] (log)".into(),
            curves: vec![
                Curve::new("RMS of u_k - u_d", &k, &col(|t| t.torque_distance_rms)),
                Curve::new("max |u_k - u_d|", &k, &col(|t| t.torque_distance_max)),
            ],
            log_y: true,
        },
    ]
}

/// Wraps rendered charts as an HTML figure that Markdown passes through unchanged (the SVG
/// has no blank line).
pub fn figure(charts: &[Chart], caption: &str) -> Result<String, SimError> {
    let svg = render_svg(charts, 900, 380)?;
    Ok(format!(
        "<figure class=\"dynbook-plot\">\n{}\n<figcaption>{caption}</figcaption>\n</figure>\n",
        svg.trim_end()
    ))
}

/// A built-in closed-form plant by name (`builtin:pendulum`, `builtin:rr-planar`).
pub fn builtin_plant(name: &str) -> Option<Box<dyn Plant>> {
    match name {
        "builtin:pendulum" => Some(Box::new(Pendulum::course_values())),
        "builtin:rr-planar" => Some(Box::new(PlanarRR::course_values())),
        _ => None,
    }
}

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
    // Library errors name fields (`dt`); the book shows them as directive keys (`dt=`).
    directive(kind, robot, plant, args).map_err(|e| e.with_field_form(|f| format!("{f}=")))
}

fn directive(
    kind: &str,
    robot: &str,
    plant: &mut dyn Plant,
    args: &[&str],
) -> Result<String, SimError> {
    let n = plant.dof();
    // The name comes from a chapter (a directive path): escaped for the HTML
    // caption, and reduced to harmless characters for the chart titles.
    let raw = robot.trim_start_matches("builtin:");
    let safe: String = raw
        .chars()
        .filter(|c| !matches!(c, '<' | '>' | '&' | '"' | '\'' | '$' | '\\') && !c.is_control())
        .collect();
    let name = safe.as_str();
    let mut kv = std::collections::BTreeMap::new();
    for a in args {
        let (k, v) = a
            .split_once('=')
            .ok_or_else(|| SimError::option(a, "expected key=value", a))?;
        kv.insert(k, v);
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
            figure(&energy_charts(&traj, name), &caption)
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
            figure(&[torque_chart(&series, n, name)], &caption)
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
            figure(&learning_charts(&report, name), &caption)
        }
        other => Err(SimError::option(
            other,
            "expected simulate, inverse or learn",
            other,
        )),
    }
}
