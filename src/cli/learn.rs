//! `dynbook learn`.

use std::fmt::Write as _;
use std::path::PathBuf;

use dynbook::sim::plot::render_svg;
use dynbook::sim::{LearningOptions, LearningReport, format_number, learn};
use dynbook::sim::{defaults, figures};

use super::Outcome;
use super::inverse::MotionArgs;
use super::simulate::{flag_form, load_plant, parse_integrator, parse_vector};

/// Iterative learning of the nominal torques (course notes): u_k(t) -> u_d(t).
///
/// Trial k starts at q_d(0) and applies u_k (u_1 = 0) plus a stabilising PD feedback;
/// the error e_k = q_d - q_k and its derivative are measured over [0, T] every T_c, and
/// u_{k+1}(t_j) = u_k(t_j) + KP e_k(t_{j+1}) + KD ė_k(t_{j+1}) (PD-type update with a
/// one-sample lead, smoothed by the zero-phase filter (1, 2, 1)/4). Prints, per trial,
/// the RMS and largest position error and the distance of u_k from the analytic u_d.
///
/// Examples:
///   dynbook learn builtin:pendulum --trajectory quintic --q1 2 --trials 8 --plot learning.svg
///   dynbook learn builtin:rr-planar --trajectory quintic --q0 -1.5708,0 --q1 -0.5708,0.8 --trials 10
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot (a file, or builtin:pendulum / builtin:rr-planar).
    robot: String,
    #[command(flatten)]
    robot_options: super::eval::RobotOptions,
    #[command(flatten)]
    motion: MotionArgs,
    /// Number of trials K.
    #[arg(long, value_name = "K", default_value_t = defaults::TRIALS)]
    trials: usize,
    /// Learning gains KP,KD of the update (≥ 0).
    #[arg(
        long,
        value_name = "KP,KD",
        default_value = defaults::LEARNING_GAINS,
        allow_hyphen_values = true
    )]
    gains: String,
    /// Gains KP,KD of the PD feedback within each trial, or `none` for the feedforward
    /// alone (default: the learning gains).
    #[arg(long, value_name = "KP,KD|none", allow_hyphen_values = true)]
    feedback: Option<String>,
    /// Sampling time T_c of the measurements and of u_k, in s.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = defaults::SAMPLE_TIME,
        allow_hyphen_values = true
    )]
    tc: f64,
    /// Simulation step T_s ≤ T_c in s (T_c / T_s is rounded to a whole number).
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = defaults::DT,
        allow_hyphen_values = true
    )]
    dt: f64,
    /// rk4 or semi-implicit-euler.
    #[arg(long, value_name = "METHOD", default_value = "rk4")]
    integrator: String,
    /// Write the per-trial table as CSV here.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write an SVG plot of the learning curves here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

fn parse_gains(option: &str, text: &str) -> anyhow::Result<(f64, f64)> {
    let v = parse_vector(option, Some(text), 2, 0.0).map_err(|_| {
        anyhow::anyhow!("{option}: expected two finite numbers KP,KD ≥ 0 (got {text})")
    })?;
    Ok((v[0], v[1]))
}

/// The per-trial table as CSV.
pub(super) fn learning_csv(report: &LearningReport) -> String {
    let mut s = String::from("trial,e_rms,e_max,du_rms,du_max\n");
    for t in &report.trials {
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            t.index,
            format_number(t.error_rms),
            format_number(t.error_max),
            format_number(t.torque_distance_rms),
            format_number(t.torque_distance_max)
        );
    }
    s
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let mut plant = load_plant(&args.robot, &args.robot_options)?;
    let n = plant.dof();
    let desired = args.motion.desired(n)?;
    let integrator = parse_integrator(&args.integrator)?;
    let gains = parse_gains("--gains", &args.gains)?;
    let feedback = match args.feedback.as_deref() {
        None => Some(gains),
        Some("none") => None,
        Some(text) => Some(parse_gains("--feedback", text)?),
    };
    let options = LearningOptions::new(
        args.trials,
        args.motion.duration(),
        args.tc,
        args.dt,
        integrator,
        gains,
        feedback,
    )
    .map_err(flag_form)?;
    let report = learn(plant.as_mut(), &desired, &options).map_err(flag_form)?;
    let csv = learning_csv(&report);
    let svg = match &args.plot {
        Some(_) => Some(render_svg(
            &figures::learning_charts(&report, args.robot.trim_start_matches("builtin:")),
            900,
            380,
        )?),
        None => None,
    };
    // The CSV goes only to --out (the table below goes to standard output); the plot
    // and the CSV are written together.
    let plot = args.plot.as_deref().zip(svg.as_deref().map(str::as_bytes));
    match (args.out.as_deref(), plot) {
        (Some(out), plot) => super::emit_with_plot(Some(out), csv.as_bytes(), plot)?,
        (None, Some((path, bytes))) => super::write_file(Some(path), bytes)?,
        (None, None) => {}
    }
    let mut table =
        String::from("trial  rms |e_k| [rad]  max |e_k| [rad]  rms |u_k - u_d|  max |u_k - u_d|\n");
    for t in &report.trials {
        let _ = writeln!(
            table,
            "{:>5}  {:>15.3e}  {:>15.3e}  {:>15.3e}  {:>15.3e}",
            t.index, t.error_rms, t.error_max, t.torque_distance_rms, t.torque_distance_max
        );
    }
    super::emit(None, &table)
}
