//! `dynbook draw`: a schematic figure of a robot at one configuration.

use std::path::PathBuf;

use dynbook::robot::{LoadOptions, Model};

use super::Outcome;

/// Output formats of `draw`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DrawFormat {
    /// A standalone SVG (the book's inline figures).
    Svg,
    /// A LaTeX `center` block with a `picture` (pdflatex; \input it in a document).
    Tex,
}

/// Draw a robot from its file, at one configuration.
///
/// The figure is computed by the forward kinematics the derivation uses: links as thick
/// segments, revolute joints as circles (axis out of the page) or cylinders, prismatic
/// joints as sliders on a rail, the base on a hatched ground; the DH frames (x_i in red,
/// z_i in blue: an arrow, or a dot/cross when the axis points out of/into the page), the
/// joint variables (green angle arcs measured from where x_i is at q_i = 0, slider
/// lengths), the DH lengths a_i, d_i (the file's symbols, or their numbers) and the
/// centres of mass (black dots) with their distance d_ci from the joint.
///
/// A planar arm (all revolute axes parallel, every point in one plane) is drawn in its
/// plane, as in the course notes; a spatial arm in an axonometric view with the nearer
/// links over the farther ones. Labels use the page's notation: q_i, or the Greek name
/// the file gives a joint (`name = "theta"`).
///
/// The default configuration is deterministic and readable: revolute joints at 30°, 45°,
/// -60°, 45°, 30°, -45°, 60° (cycled), prismatic joints extended by 0.4 of the arm's
/// largest length. --q gives another one (radians for revolute joints, metres for
/// prismatic ones), one value per joint.
///
/// Examples:
///   dynbook draw robots/rr_planar.toml --out rr.svg
///   dynbook draw robots/pr.toml --q 0.3,0.5
///   dynbook draw robots/puma560.toml --format tex --out puma-figure.tex
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The robot file (TOML with a DH table, or URDF).
    robot: PathBuf,
    /// The configuration q1,q2,... (rad or m), one value per joint.
    #[arg(long, allow_hyphen_values = true, value_name = "Q1,Q2,..")]
    q: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "svg")]
    format: DrawFormat,
    /// Write to FILE instead of standard output (atomically).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Override symbol values, e.g. --set l1=0.8.
    #[arg(long, allow_hyphen_values = true, value_name = "SYM=VALUE,..")]
    set: Option<String>,
}

pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let model = Model::load_with(&args.robot, &LoadOptions::default())?;
    let overrides = match &args.set {
        Some(s) => super::eval::parse_set(s)?,
        None => Default::default(),
    };
    let q = match &args.q {
        Some(text) => Some(
            dynbook::sim::parse_numbers(text)
                .map_err(|e| anyhow::anyhow!("{}: --q: {e}", args.robot.display()))?,
        ),
        None => None,
    };
    let fig = dynbook::draw::figure(&model, &overrides, q.as_deref())?;
    let text = match args.format {
        DrawFormat::Svg => fig.svg(""),
        DrawFormat::Tex => fig.tex(),
    };
    super::emit(args.out.as_deref(), &text)
}
