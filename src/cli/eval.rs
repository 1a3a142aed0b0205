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

/// Evaluate M(q), c(q, q̇), g(q), S(q, q̇), the Christoffel matrices C_k, Ṁ and u at one state.
///
/// u = M q̈ + c + g is the generalized force the model needs (q̈ = 0 unless --qdd is given);
/// it equals the sum of the non-conservative forces (motor torques, friction, tip force).
///
/// Examples:
///   dynbook eval robots/pr.toml --q 0.1,0.5 --qd 0.3,-0.1
///   dynbook eval robots/pr.toml --q 0.1,0.5 --qd 0.3,-0.1 --set m2=2.5,d_c2=0.4 --json
///   dynbook eval robots/panda.toml --q 0,0,0,-1.5,0,1.5,0 --qd 0,0,0,0,0,0,0 --qdd 1,0,0,0,0,0,0
///   dynbook eval tests/fixtures/arm_chain.urdf --tip tool_tip --gravity 0,0,-9.81 --q 0,0.3,0.1,0 --qd 0,0,0,0
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Robot file: a .toml DH description or a .urdf.
    pub robot: PathBuf,
    /// Joint positions q, comma-separated (one per joint).
    #[arg(long, allow_hyphen_values = true, value_name = "Q1,Q2,..")]
    pub q: String,
    /// Joint velocities q̇, comma-separated.
    #[arg(long, allow_hyphen_values = true, value_name = "QD1,QD2,..")]
    pub qd: String,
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
fn parse_set(text: &str) -> anyhow::Result<BTreeMap<String, f64>> {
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
    let n = model.dof();
    let q = parse_vector("q", &args.q, n)?;
    let qd = parse_vector("qd", &args.qd, n)?;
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
