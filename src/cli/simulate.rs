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
/// Prints a summary (the final state and the energy balance) or, with --out FILE or
/// --format csv, writes the whole series as a CSV with header t,q1..qN,qd1..qdN,u1..uN,T,U,E
/// (kinetic, potential and total energy in J). Friction and the tip force of the model act as non-conservative forces;
/// u is the actuator torque: zero, gravity compensation g(q), or a table read from a CSV
/// file with columns t,u1..uN (linear interpolation between its rows).
///
/// ROBOT is a robot file, or one of the closed-form models of the course notes:
/// builtin:pendulum (the actuated pendulum) or builtin:rr-planar (the planar RR arm).
///
/// Examples:
///   dynbook simulate robots/pendulum.toml --q0 1.5                 # the summary
///   dynbook simulate builtin:pendulum --q0 1.5 --t 5 --out traj.csv --plot energy.svg
///   dynbook simulate builtin:rr-planar --q0 0.3,1 --torque gravity --integrator semi-implicit-euler
///   dynbook inverse builtin:rr-planar --trajectory quintic --q0 -1.5708,0 --q1 -0.5708,0.8 --out u.csv
///   dynbook simulate builtin:rr-planar --q0 -1.5708,0 --torque u.csv --out traj.csv
///   dynbook simulate robots/rr_planar.toml --q0 1,0 --t 3 --animate rr-motion.svg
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
    /// Write the trajectory CSV here (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// What standard output shows without --out: a summary table, or the whole CSV.
    #[arg(long, value_enum, default_value = "table")]
    format: SimFormat,
    /// Write an SVG plot of the energies and of the energy balance here.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write an animated SVG of the arm moving along the simulated trajectory here (a
    /// robot file only; SMIL, with play/pause and a time slider; offline).
    #[arg(long, value_name = "FILE.svg")]
    animate: Option<PathBuf>,
}

/// The output of `simulate` on standard output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SimFormat {
    /// The final state and the energy balance.
    Table,
    /// The whole series (as --out writes it).
    Csv,
}

/// `x` with six significant digits for the terminal (exponent form outside
/// [1e-4, 1e6)); the CSV keeps every digit.
fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if (-4..6).contains(&mag) {
        let decimals = (5 - mag).max(0) as usize;
        let s = format!("{x:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        };
        if s == "-0" { "0".to_owned() } else { s }
    } else {
        format!("{x:.5e}")
    }
}

/// The final state of `traj` and its energy balance, as a short table for the terminal.
fn summary_table(robot: &str, traj: &dynbook::sim::Trajectory, head: &str) -> String {
    let last = traj.len() - 1;
    let e = traj.total_energy();
    let work = traj.work()[last];
    let mut out = format!("{head}\n\nfinal state at t = {} s:\n", num(traj.t[last]));
    let cells: Vec<[String; 4]> = (0..traj.dof)
        .map(|j| {
            [
                (j + 1).to_string(),
                num(traj.q_at(last)[j]),
                num(traj.qd_at(last)[j]),
                num(traj.u_at(last)[j]),
            ]
        })
        .collect();
    let header = ["joint", "q", "qd", "u"].map(str::to_owned);
    let widths: Vec<usize> = (0..4)
        .map(|c| {
            cells
                .iter()
                .chain(std::iter::once(&header))
                .map(|r| r[c].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for row in std::iter::once(&header).chain(&cells) {
        let line: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(cell, w)| format!("{cell:>w$}"))
            .collect();
        out.push_str(&format!("  {}\n", line.join("  ")));
    }
    out.push_str(&format!(
        "\nenergy (J): E(0) = {}, E(T) = {}, max |E - E(0)| = {}\n\
         work W of u + f_nc (J): {}\n\
         energy drift (J): E(T) - E(0) - W = {} (zero for an exact integration)\n\
         \n{robot}: the whole series with --out FILE.csv or --format csv\n",
        num(e[0]),
        num(e[last]),
        num(traj.energy_drift()),
        num(work),
        num(e[last] - e[0] - work),
    ));
    out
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
            "{option}: expected {}, one per joint (got {})",
            dynbook::number::count(n, "comma-separated value"),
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
    let svg = match &args.plot {
        Some(_) => Some(render_svg(
            &figures::energy_charts(&traj, args.robot.trim_start_matches("builtin:")),
            900,
            380,
        )?),
        None => None,
    };
    if let Some(path) = &args.animate {
        let svg = animation(&args.robot, &args.robot_options, &traj)?;
        dynbook::fsutil::write_atomic(path, svg.as_bytes())
            .with_context(|| format!("{}: cannot write", path.display()))?;
    }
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
    if args.out.is_none() && args.format == SimFormat::Table {
        let head = format!(
            "{}: {} steps of {} s ({})",
            args.robot,
            last,
            dynbook::sim::format_number(duration / last as f64),
            integrator.name(),
        );
        let table = summary_table(&args.robot, &traj, &head);
        if let Some((path, bytes)) = plot {
            dynbook::fsutil::write_atomic(path, bytes)
                .with_context(|| format!("{}: cannot write", path.display()))?;
        }
        super::print(&table)?;
        return Ok(Outcome::Success);
    }
    let csv = traj.to_csv();
    super::emit_with_plot(args.out.as_deref(), csv.as_bytes(), plot)?;
    if args.out.as_deref().is_some_and(|p| !super::is_stdout(p)) {
        super::println(&summary)?;
    } else {
        eprintln!("{summary}");
    }
    Ok(Outcome::Success)
}

/// The animated SVG of `--animate` ([`dynbook::draw::animate`]): the robot file's arm
/// along the trajectory.
fn animation(
    robot: &str,
    options: &RobotOptions,
    traj: &dynbook::sim::Trajectory,
) -> anyhow::Result<String> {
    if robot.starts_with("builtin:") {
        anyhow::bail!("--animate: {robot} has no robot file to draw (give robots/... instead)");
    }
    let model = dynbook::robot::Model::load(Path::new(robot))?;
    let overrides = match &options.set {
        Some(s) => super::eval::parse_set(s)?,
        None => Default::default(),
    };
    let qs: Vec<Vec<f64>> = traj.q.chunks(traj.dof).map(<[f64]>::to_vec).collect();
    Ok(dynbook::draw::animate::animated_svg(
        &model, &overrides, &traj.t, &qs, "motion",
    )?)
}
