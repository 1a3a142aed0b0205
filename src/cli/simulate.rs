//! `dynbook simulate`, and the helpers shared with `inverse` and `learn`.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use dynbook::sim::plot::render_svg;
use dynbook::sim::{
    Integrator, Plant, RobotPlant, SimError, SimOptions, TimeSeries, Torque, parse_numbers,
    simulate,
};
use dynbook::sim::{defaults, figures};

use super::Outcome;
use super::eval::{RobotOptions, load_robot};

/// Direct dynamics: integrate the robot's model M(q) q̈ + c + g = u + f_nc over [0, T].
///
/// Writes a CSV with header t,q1..qN,qd1..qdN,u1..uN,T,U,E (kinetic, potential and total
/// energy in J). Friction and the tip force of the model act as non-conservative forces;
/// u is the actuator torque: zero, gravity compensation g(q), or a table read from a CSV
/// file with columns t,u1..uN (linear interpolation between its rows).
///
/// ROBOT is a robot file, or one of the closed-form models of the course notes:
/// builtin:pendulum (the actuated pendulum) or builtin:rr-planar (the planar RR arm).
///
/// Examples:
///   dynbook simulate robots/pendulum.toml --q0 1.5 --t 5 --out traj.csv --plot energy.svg
///   dynbook simulate builtin:pendulum --q0 1.5 --t 5 --out traj.csv --plot energy.svg
///   dynbook simulate builtin:rr-planar --q0 0.3,1 --torque gravity --integrator semi-implicit-euler
///   dynbook simulate builtin:rr-planar --torque u.csv --out traj.csv
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot (a file, or builtin:pendulum / builtin:rr-planar).
    robot: String,
    #[command(flatten)]
    robot_options: RobotOptions,
    /// Initial joint positions q(0), comma-separated, one per joint (default 0).
    #[arg(long, value_name = "Q1,..,QN", allow_hyphen_values = true)]
    q0: Option<String>,
    /// Initial joint velocities q̇(0), comma-separated (default 0).
    #[arg(long, value_name = "V1,..,VN", allow_hyphen_values = true)]
    qd0: Option<String>,
    /// Applied torque: zero, gravity (u = g(q)), or a CSV file with columns t,u1..uN.
    #[arg(long, value_name = "zero|gravity|FILE.csv", default_value = "zero")]
    torque: String,
    /// Simulated time T in s (default 5, or the end of the torque table).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    t: Option<f64>,
    /// Integration step T_s in s (the step used is T/⌈T/dt⌉ ≤ dt).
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
    /// Write the trajectory CSV here instead of standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write an SVG plot of the energies and of the energy balance here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// The plant of `robot`: a built-in closed-form model or a robot file.
pub(super) fn load_plant(robot: &str, options: &RobotOptions) -> anyhow::Result<Box<dyn Plant>> {
    if let Some(plant) = figures::builtin_plant(robot) {
        return Ok(plant);
    }
    if robot.starts_with("builtin:") {
        anyhow::bail!(
            "{robot}: unknown built-in model (known: builtin:pendulum, builtin:rr-planar)"
        );
    }
    let model = load_robot(Path::new(robot), options)?;
    Ok(Box::new(RobotPlant::new(model)))
}

/// Parses a comma-separated vector of `n` finite numbers given to `option` (the library's
/// one list parser); `None` gives `default` for every entry.
pub(super) fn parse_vector(
    option: &str,
    text: Option<&str>,
    n: usize,
    default: f64,
) -> anyhow::Result<Vec<f64>> {
    let Some(text) = text else {
        return Ok(vec![default; n]);
    };
    let v = parse_numbers(text).map_err(|e| anyhow::anyhow!("{option}: {e}"))?;
    if v.len() != n {
        anyhow::bail!(
            "{option}: expected {n} comma-separated values, one per joint (got {})",
            v.len()
        );
    }
    Ok(v)
}

/// A library error with its field in the command-line form (`dt` → `--dt`).
pub(super) fn flag_form(e: SimError) -> SimError {
    e.with_field_form(|field| format!("--{field}"))
}

/// Parses `--integrator`.
pub(super) fn parse_integrator(text: &str) -> anyhow::Result<Integrator> {
    Ok(text.parse::<Integrator>().map_err(flag_form)?)
}

/// Reads a torque table (columns t,u1..uN, in any order among other columns).
fn read_torque(path: &Path, n: usize) -> anyhow::Result<TimeSeries> {
    let file = path.display().to_string();
    let text = dynbook::fsutil::read_text(path)
        .with_context(|| format!("{file}: cannot read (--torque)"))?;
    let table = TimeSeries::from_csv(&text, &file)?;
    let names: Vec<String> = (1..=n).map(|i| format!("u{i}")).collect();
    Ok(table.select(&names, &file)?)
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let mut plant = load_plant(&args.robot, &args.robot_options)?;
    let n = plant.dof();
    let q0 = parse_vector("--q0", args.q0.as_deref(), n, 0.0)?;
    let qd0 = parse_vector("--qd0", args.qd0.as_deref(), n, 0.0)?;
    let integrator = parse_integrator(&args.integrator)?;
    let table = match args.torque.as_str() {
        "zero" | "gravity" => None,
        path => Some(read_torque(Path::new(path), n)?),
    };
    let duration = match (args.t, &table) {
        (Some(t), _) => t,
        (None, Some(table)) => table.end(),
        (None, None) => defaults::SIMULATE_DURATION,
    };
    if let (Some(table), Some(t)) = (&table, args.t)
        && t > table.end() * (1.0 + 1e-12)
    {
        anyhow::bail!(
            "{}: the torque table ends at t = {} s, before --t {t} s",
            args.torque,
            table.end()
        );
    }
    let torque = match (&table, args.torque.as_str()) {
        (Some(table), _) => Torque::Table(table),
        (None, "gravity") => Torque::GravityCompensation,
        _ => Torque::Zero,
    };
    let options = SimOptions::new(duration, args.dt, integrator);
    let traj = simulate(plant.as_mut(), &q0, &qd0, &torque, &options).map_err(flag_form)?;
    let csv = traj.to_csv();
    let svg = match &args.plot {
        Some(_) => Some(render_svg(
            &figures::energy_charts(&traj, args.robot.trim_start_matches("builtin:")),
            900,
            380,
        )?),
        None => None,
    };
    let e = traj.total_energy();
    let last = traj.len() - 1;
    let work = traj.work()[last];
    let summary = format!(
        "{}: {} steps of {} s ({}), E(0) = {} J, E(T) - E(0) = {} J, work of u + f_nc = {} J, max |E - E(0)| = {} J",
        args.robot,
        last,
        dynbook::sim::format_number(duration / last as f64),
        integrator.name(),
        dynbook::sim::format_number(e[0]),
        dynbook::sim::format_number(e[last] - e[0]),
        dynbook::sim::format_number(work),
        dynbook::sim::format_number(traj.energy_drift()),
    );
    let plot = args.plot.as_deref().zip(svg.as_deref().map(str::as_bytes));
    super::emit_with_plot(args.out.as_deref(), csv.as_bytes(), plot)?;
    if args.out.as_deref().is_some_and(|p| !super::is_stdout(p)) {
        super::println(&summary)?;
    } else {
        eprintln!("{summary}");
    }
    Ok(Outcome::Success)
}
