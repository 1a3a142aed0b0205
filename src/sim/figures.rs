//! The figures of direct and inverse dynamics (energy, torques, learning curves), shared
//! by the command line's `--plot` and the book's figure directives
//! ([`crate::book::figures`]).

use super::analytic::{Pendulum, PlanarRR};
use super::plot::{Chart, Curve, render_svg};
use super::{LearningReport, Plant, SimError, TimeSeries, Trajectory, Trial};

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
