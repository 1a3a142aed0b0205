//! `dynbook inverse`, and the desired-motion options shared with `learn`.

use std::path::PathBuf;

use dynbook::sim::plot::render_svg;
use dynbook::sim::{
    Desired, SimOptions, Torque, format_number, inverse_dynamics, simulate, tracking_error,
};
use dynbook::sim::{defaults, figures};

use super::Outcome;
use super::simulate::{flag_form, load_plant, parse_integrator, parse_vector};

/// The desired motion q_d(t).
#[derive(Debug, clap::Args)]
pub struct MotionArgs {
    /// quintic (rest to rest from --q0 to --q1 in --t s) or sine (q0 + A sin(2π f t)).
    #[arg(long, value_name = "quintic|sine")]
    trajectory: String,
    /// Start (quintic) or centre (sine) positions, comma-separated (default 0).
    #[arg(long, value_name = "Q1,..,QN", allow_hyphen_values = true)]
    q0: Option<String>,
    /// Goal positions of the quintic (default q0 + 1 per joint).
    #[arg(long, value_name = "Q1,..,QN", allow_hyphen_values = true)]
    q1: Option<String>,
    /// Sine amplitudes A per joint (default 0.5).
    #[arg(long, value_name = "A1,..,AN", allow_hyphen_values = true)]
    amplitude: Option<String>,
    /// Sine frequency f in Hz.
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = defaults::SINE_FREQUENCY,
        allow_hyphen_values = true
    )]
    frequency: f64,
    /// Duration T of the motion in s.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = defaults::MOTION_DURATION,
        allow_hyphen_values = true
    )]
    t: f64,
}

impl MotionArgs {
    /// The desired motion for a robot with `n` joints.
    pub(super) fn desired(&self, n: usize) -> anyhow::Result<Desired> {
        let q0 = parse_vector("--q0", self.q0.as_deref(), n, 0.0)?;
        match self.trajectory.as_str() {
            "quintic" => {
                let q1 = match &self.q1 {
                    Some(_) => parse_vector("--q1", self.q1.as_deref(), n, 0.0)?,
                    None => q0.iter().map(|q| q + 1.0).collect(),
                };
                Ok(Desired::quintic(q0, q1, self.t).map_err(flag_form)?)
            }
            "sine" => {
                let amplitude = parse_vector(
                    "--amplitude",
                    self.amplitude.as_deref(),
                    n,
                    defaults::SINE_AMPLITUDE,
                )?;
                if !(self.t > 0.0 && self.t.is_finite()) {
                    anyhow::bail!(
                        "--t: the duration must be a finite number > 0 (s) (got {})",
                        self.t
                    );
                }
                Ok(Desired::sine(q0, amplitude, self.frequency).map_err(flag_form)?)
            }
            other => anyhow::bail!("--trajectory: expected quintic or sine (got {other})"),
        }
    }

    pub(super) fn duration(&self) -> f64 {
        self.t
    }
}

/// Inverse dynamics along a desired motion: u_d = M(q_d) q̈_d + c(q_d, q̇_d) + g(q_d) − f_nc.
///
/// Writes a CSV with columns t,q1..qN,qd1..qdN,qdd1..qddN,u1..uN (the desired motion and
/// its torques; `dynbook simulate --torque` reads the u columns), then simulates the
/// robot with u_d from q_d(0) and reports the largest tracking error.
///
/// Examples:
///   dynbook inverse builtin:pendulum --trajectory quintic --q0 0 --q1 2 --t 2 --out u.csv
///   dynbook inverse builtin:rr-planar --trajectory sine --q0 -1.57,0 --amplitude 0.5,0.8 --plot u.svg
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot (a file, or builtin:pendulum / builtin:rr-planar).
    robot: String,
    #[command(flatten)]
    robot_options: super::eval::RobotOptions,
    #[command(flatten)]
    motion: MotionArgs,
    /// Sampling step of u_d and integration step of the check in s.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = defaults::DT,
        allow_hyphen_values = true
    )]
    dt: f64,
    /// Integrator of the check simulation: rk4 or semi-implicit-euler.
    #[arg(long, value_name = "METHOD", default_value = "rk4")]
    integrator: String,
    /// Write the CSV here instead of standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write an SVG plot of u_d(t) here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let mut plant = load_plant(&args.robot, &args.robot_options)?;
    let n = plant.dof();
    let desired = args.motion.desired(n)?;
    let integrator = parse_integrator(&args.integrator)?;
    let duration = args.motion.duration();
    let series =
        inverse_dynamics(plant.as_mut(), &desired, duration, args.dt).map_err(flag_form)?;
    let names: Vec<String> = (1..=n).map(|i| format!("u{i}")).collect();
    let u = series.select(&names, "u_d")?;
    let (q0, qd0) = desired.initial_state();
    let traj = simulate(
        plant.as_mut(),
        &q0,
        &qd0,
        &Torque::Table(&u),
        &SimOptions::new(duration, args.dt, integrator),
    )
    .map_err(flag_form)?;
    let err = tracking_error(&traj, &desired);
    let svg = match &args.plot {
        Some(_) => Some(render_svg(
            &[figures::torque_chart(
                &series,
                n,
                args.robot.trim_start_matches("builtin:"),
            )],
            900,
            420,
        )?),
        None => None,
    };
    let plot = args.plot.as_deref().zip(svg.as_deref().map(str::as_bytes));
    super::emit_with_plot(args.out.as_deref(), series.to_csv().as_bytes(), plot)?;
    let summary = format!(
        "{}: u_d at {} samples; simulating with u_d ({}) reproduces q_d within max |q_d - q| = {} at t = {} s, max |qd_d - qd| = {}",
        args.robot,
        series.len(),
        integrator.name(),
        format_number(err.position),
        format_number(err.at),
        format_number(err.velocity),
    );
    if args.out.as_deref().is_some_and(|p| !super::is_stdout(p)) {
        super::println(&summary)?;
    } else {
        eprintln!("{summary}");
    }
    Ok(Outcome::Success)
}
