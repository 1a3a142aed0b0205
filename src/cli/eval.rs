//! `dynbook eval`: the dynamic model of a robot at one state.

use dynbook::number::{Style, format};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::bail;
use dynbook::dynamics::{self, Data, NumericModel};
use dynbook::robot::{LoadOptions, Model};
use nalgebra::{DMatrix, DVector};
use serde_json::json;

use super::Outcome;

/// Evaluate M(q), c(q, q̇), g(q), S(q, q̇), the Christoffel matrices C_k, Ṁ and u at one state,
/// or M, c, g and u at every state of a CSV file (--states).
///
/// u = M q̈ + c + g is the generalized force the model needs (q̈ = 0 unless --qdd is given);
/// it equals the sum of the non-conservative forces (motor torques, friction, tip force).
///
/// Batch mode (--states FILE.csv, or - for standard input): one state per line,
/// q1..qN,qd1..qdN[,qdd1..qddN] (an optional header line naming exactly these columns;
/// blank lines and lines starting with # are skipped). Each state is read, evaluated
/// and written before the next one is read, as CSV (a header
/// row,M1_1,..,MN_N,c1..cN,g1..gN,u1..uN; `row` is the line number of the state) or,
/// with --json, as one JSON object {"row","M","c","g","u"} per line. Limits: at most
/// 100000000 states and 65536 bytes per line; every value a finite number. A bad line
/// (too few or too many values, NaN, not a number) stops the batch with a one-line error
/// naming the file and the line (exit 2): with --out FILE nothing is written; on standard
/// output the rows before it have been printed.
///
/// Examples:
///   dynbook eval robots/pr.toml --q 0.1,0.5 --qd 0.3,-0.1
///   dynbook eval robots/pr.toml --q 0.1,0.5 --qd 0.3,-0.1 --set m2=2.5,d_c2=0.4 --json
///   dynbook eval robots/panda.toml --q 0,0,0,-1.5,0,1.5,0 --qd 0,0,0,0,0,0,0 --qdd 1,0,0,0,0,0,0
///   dynbook eval tests/fixtures/arm_chain.urdf --tip tool_tip --gravity 0,0,-9.81 --q 0,0.3,0.1,0 --qd 0,0,0,0
///   dynbook eval robots/rr_planar.toml --states states.csv --out model.csv
///   dynbook eval robots/rr_planar.toml --states - --json < states.csv > model.jsonl
///
/// states.csv:
///   q1,q2,qd1,qd2,qdd1,qdd2
///   0.1,0.5,0.3,-0.1,0,0
///   0.2,0.4,0,0,1,0
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Robot file: a .toml DH description or a .urdf.
    pub robot: PathBuf,
    /// Joint positions q, comma-separated (one per joint).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "Q1,Q2,..",
        required_unless_present = "states"
    )]
    pub q: Option<String>,
    /// Joint velocities q̇, comma-separated.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "QD1,QD2,..",
        required_unless_present = "states"
    )]
    pub qd: Option<String>,
    /// Batch mode: evaluate every state of this CSV file (- for standard input).
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["q", "qd", "qdd"])]
    pub states: Option<PathBuf>,
    /// Batch mode: write to FILE (atomically, when the batch is complete) instead of
    /// standard output.
    #[arg(long, value_name = "FILE", requires = "states")]
    pub out: Option<PathBuf>,
    /// Joint accelerations q̈ for u = M q̈ + c + g (default 0).
    #[arg(long, allow_hyphen_values = true, value_name = "QDD1,QDD2,..")]
    pub qdd: Option<String>,
    #[command(flatten)]
    pub robot_options: RobotOptions,
    /// Print JSON (keys M, c, g, S, C, Mdot, u; matrices as arrays of rows).
    #[arg(long)]
    pub json: bool,
}

/// How to load and resolve a robot file (shared by `eval` and `check`).
#[derive(Debug, clap::Args)]
pub struct RobotOptions {
    /// Override symbol values, e.g. --set m2=2.5,d_c2=0.4.
    #[arg(long, allow_hyphen_values = true, value_name = "SYM=VALUE,..")]
    pub set: Option<String>,
    /// URDF: keep the chain from the root to this link (needed when the URDF is a tree).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Gravity vector in the base frame (default 0,0,-9.81 for URDF; the file's for TOML).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z")]
    pub gravity: Option<String>,
}

/// Parses a comma-separated list of finite numbers (the library's one list parser).
pub(super) fn parse_numbers(flag: &str, text: &str) -> anyhow::Result<Vec<f64>> {
    dynbook::sim::parse_numbers(text).map_err(|e| anyhow::anyhow!("--{flag}: {e}"))
}

fn parse_vector(flag: &str, text: &str, n: usize) -> anyhow::Result<Vec<f64>> {
    let v = parse_numbers(flag, text)?;
    if v.len() != n {
        bail!(
            "--{flag}: the robot has {}, got {}",
            dynbook::number::count(n, "joint"),
            dynbook::number::count(v.len(), "value")
        );
    }
    Ok(v)
}

/// Parses `--set a=1,b=2`.
pub(super) fn parse_set(text: &str) -> anyhow::Result<BTreeMap<String, f64>> {
    let mut out = BTreeMap::new();
    for item in text.split(',') {
        let Some((k, v)) = item.split_once('=') else {
            bail!("--set: `{}` is not of the form SYMBOL=VALUE", item.trim());
        };
        let (k, v) = (k.trim(), v.trim());
        let value = match v.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            Ok(_) => bail!("--set: value of {k}: `{v}` is not a finite number"),
            Err(_) => bail!("--set: value of {k}: `{v}` is not a number"),
        };
        out.insert(k.to_string(), value);
    }
    Ok(out)
}

/// Loads and resolves the robot with the shared options.
pub(super) fn load_robot(
    path: &std::path::Path,
    opts: &RobotOptions,
) -> anyhow::Result<NumericModel> {
    let gravity = match &opts.gravity {
        Some(g) => {
            let v = parse_numbers("gravity", g)?;
            if v.len() != 3 {
                bail!("--gravity: expected 3 values x,y,z, got {}", v.len());
            }
            let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if norm > dynbook::robot::MAX_GRAVITY {
                bail!(
                    "--gravity: |g| = {norm:e} m/s^2 is above the physical bound of {} m/s^2",
                    dynbook::robot::MAX_GRAVITY
                );
            }
            Some([v[0], v[1], v[2]])
        }
        None => None,
    };
    let options = LoadOptions {
        tip: opts.tip.clone(),
        gravity,
    };
    let model = Model::load_with(path, &options)?;
    let overrides = match &opts.set {
        Some(s) => parse_set(s)?,
        None => BTreeMap::new(),
    };
    Ok(model.numeric(&overrides)?)
}

fn rows(m: &DMatrix<f64>) -> serde_json::Value {
    json!(
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

fn vector(v: &DVector<f64>) -> serde_json::Value {
    json!(v.iter().copied().collect::<Vec<_>>())
}

fn fmt_num(x: f64) -> String {
    // Six decimals, "-0.000000" for tiny negative rounding noise shown as 0.
    format!("{:>13}", format(x, Style::Fixed6))
}

fn text_vector(out: &mut String, name: &str, v: &DVector<f64>) {
    let cells: Vec<String> = v.iter().map(|x| fmt_num(*x)).collect();
    let _ = writeln!(out, "{name} = [{} ]", cells.join(""));
}

fn text_matrix(out: &mut String, name: &str, m: &DMatrix<f64>) {
    let _ = writeln!(out, "{name} =");
    for i in 0..m.nrows() {
        let cells: Vec<String> = (0..m.ncols()).map(|j| fmt_num(m[(i, j)])).collect();
        let _ = writeln!(out, "  [{} ]", cells.join(""));
    }
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let model = load_robot(&args.robot, &args.robot_options)?;
    if let Some(states) = &args.states {
        return batch(&model, states, args.out.as_deref(), args.json);
    }
    let n = model.dof();
    let (Some(q), Some(qd)) = (&args.q, &args.qd) else {
        bail!("--q and --qd are needed (or --states FILE.csv)");
    };
    let q = parse_vector("q", q, n)?;
    let qd = parse_vector("qd", qd, n)?;
    let qdd = match &args.qdd {
        Some(t) => parse_vector("qdd", t, n)?,
        None => vec![0.0; n],
    };
    let mut data = Data::new(&model);
    let m = dynamics::crba(&model, &mut data, &q).clone();
    let c = dynamics::coriolis_vector(&model, &mut data, &q, &qd).clone();
    let g = dynamics::gravity(&model, &mut data, &q).clone();
    let ck = dynamics::christoffel(&model, &mut data, &q).to_vec();
    let s = dynamics::factorization_matrix(&model, &mut data, &q, &qd).clone();
    let mdot = dynamics::inertia_matrix_derivative(&model, &mut data, &q, &qd).clone();
    let u = dynamics::rnea(&model, &mut data, &q, &qd, &qdd).clone();
    let tip = dynamics::tip_force(&model, &mut data, &q).clone();
    let mut friction = DVector::zeros(n);
    dynamics::friction_force(&model, &qd, &mut friction);

    let mut out = String::new();
    if args.json {
        let value = json!({
            "robot": model.name,
            "q": q, "qd": qd, "qdd": qdd,
            "M": rows(&m),
            "c": vector(&c),
            "g": vector(&g),
            "S": rows(&s),
            "C": ck.iter().map(rows).collect::<Vec<_>>(),
            "Mdot": rows(&mdot),
            "u": vector(&u),
            "u_friction": vector(&friction),
            "u_tip": vector(&tip),
        });
        out.push_str(&serde_json::to_string_pretty(&value)?);
        out.push('\n');
    } else {
        let _ = writeln!(out, "robot: {} ({n} joints)", model.name);
        text_vector(&mut out, "q", &DVector::from_column_slice(&q));
        text_vector(&mut out, "qd", &DVector::from_column_slice(&qd));
        text_vector(&mut out, "qdd", &DVector::from_column_slice(&qdd));
        text_matrix(&mut out, "M(q)", &m);
        text_vector(&mut out, "c(q,qd)", &c);
        text_vector(&mut out, "g(q)", &g);
        text_matrix(&mut out, "S(q,qd)", &s);
        for (k, ck) in ck.iter().enumerate() {
            text_matrix(&mut out, &format!("C_{}(q)", k + 1), ck);
        }
        text_matrix(&mut out, "Mdot(q,qd)", &mdot);
        text_vector(&mut out, "u = M qdd + c + g", &u);
        text_vector(&mut out, "friction -(b_l + b_m n_r^2) qd", &friction);
        text_vector(&mut out, "tip force J_tip' F", &tip);
    }
    super::print(&out)?;
    Ok(Outcome::Success)
}

/// `eval --states`: streams the batch from `states` to `out` (a temporary file renamed
/// when the batch is complete, or standard output).
fn batch(
    model: &NumericModel,
    states: &std::path::Path,
    out: Option<&std::path::Path>,
    json: bool,
) -> anyhow::Result<Outcome> {
    use anyhow::Context as _;
    use dynbook::export::batch::{BatchError, BatchFormat, StateReader, run};
    use std::io::{BufReader, BufWriter};
    let format = if json {
        BatchFormat::JsonLines
    } else {
        BatchFormat::Csv
    };
    let name = states.display().to_string();
    let input: Box<dyn std::io::BufRead> = if super::is_stdout(states) {
        Box::new(BufReader::new(std::io::stdin().lock()))
    } else {
        let f = std::fs::File::open(states).with_context(|| format!("{name}: cannot read"))?;
        Box::new(BufReader::with_capacity(1 << 16, f))
    };
    let mut reader = StateReader::new(input, &name, model.dof());
    let to_file = out.filter(|p| !super::is_stdout(p));
    match to_file {
        None => {
            let mut w = BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
            match run(model, &mut reader, format, &mut w) {
                Err(BatchError::Write { source }) => {
                    Err(anyhow::Error::new(super::StdoutError(source)))
                }
                r => r.map(|_| Outcome::Success).map_err(Into::into),
            }
        }
        Some(path) => {
            let target = dynbook::fsutil::output_target(path)
                .with_context(|| format!("{}: cannot write", path.display()))?;
            match target {
                dynbook::fsutil::Target::Stream(p) => {
                    let f = std::fs::OpenOptions::new()
                        .write(true)
                        .open(&p)
                        .with_context(|| format!("{}: cannot write", p.display()))?;
                    let mut w = BufWriter::with_capacity(1 << 16, f);
                    run(model, &mut reader, format, &mut w)
                        .with_context(|| format!("{}", path.display()))
                        .map(|_| Outcome::Success)
                }
                dynbook::fsutil::Target::File(p) => {
                    let dir = match p.parent() {
                        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                        _ => PathBuf::from("."),
                    };
                    let tmp = tempfile::NamedTempFile::new_in(&dir)
                        .with_context(|| format!("{}: cannot write", p.display()))?;
                    let mut w = BufWriter::with_capacity(1 << 16, tmp);
                    run(model, &mut reader, format, &mut w)?;
                    let tmp = w
                        .into_inner()
                        .map_err(|e| e.into_error())
                        .with_context(|| format!("{}: cannot write", p.display()))?;
                    tmp.persist(&p)
                        .map_err(|e| e.error)
                        .with_context(|| format!("{}: cannot write", p.display()))?;
                    Ok(Outcome::Success)
                }
            }
        }
    }
}
