//! Figures of robots: model → geometry → scene → SVG or LaTeX.
//!
//! * [`geometry`]: plain data in the world frame W (frames, joint axes, link polylines,
//!   centres of mass, DH lengths), from the forward kinematics the derivation uses
//!   ([`crate::dynamics::forward_kinematics`]); nothing is computed twice.
//! * [`scene`]: the projection (the arm's plane, as the course notes draw planar arms,
//!   or an axonometric view with painter's order for spatial arms), the shapes in
//!   pixels and the labels, placed so that no two overlap.
//! * [`svg`] and [`tex`] write a scene: a static SVG whose drawn points carry their
//!   model coordinates (`data-model`), and a `picture` for pdflatex drawn with PDF
//!   operators and labelled in the document's math.
//!
//! Labels follow the page's notation: the joint variables are `q_i` or the names the
//! robot file gives (`Model::joint_variables`, as `robot_page::notation`), the lengths
//! the file's symbols (`l_1`, `a_2`, `d_{c1}`).
//!
//! Work is bounded by the model's size (N ≤ [`crate::robot::MAX_DOF`]): a figure has
//! O(N) shapes and the label placement tries 112 places per label against O(N) boxes.

pub mod animate;
pub mod geometry;
pub mod label;
pub mod scene;
pub mod svg;
pub mod tex;

use std::collections::BTreeMap;

pub use geometry::Geometry;
pub use label::Label;
pub use scene::Scene;

use crate::dynamics::{JointGeometry, NumericModel};
use crate::robot::{JointKind, Model, ModelError};
use crate::symbolic::Notation;

/// Errors of a figure (bad configurations; the model's own errors).
#[derive(Debug, thiserror::Error)]
pub enum DrawError {
    #[error("{file}: --q: the robot has {expected} joints, got {got} values")]
    Length {
        file: String,
        expected: usize,
        got: usize,
    },
    #[error("{file}: --q: value {index} is {value}, expected a finite number")]
    NotFinite {
        file: String,
        index: usize,
        value: f64,
    },
    #[error("{file}: joint {joint}: its DH values or its link's CoM are not finite numbers")]
    Geometry { file: String, joint: usize },
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The angles of the default configuration, cycled over the revolute joints: far enough
/// from 0 that every angle arc is visible, alternating so the arm does not curl up.
const DEFAULT_ANGLES: [f64; 7] = [
    std::f64::consts::FRAC_PI_6,
    std::f64::consts::FRAC_PI_4,
    -std::f64::consts::FRAC_PI_3,
    std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_6,
    -std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_3,
];

/// The configuration a figure shows by default: revolute joints at ± [`DEFAULT_ANGLES`]
/// (by joint number), prismatic joints extended by 0.4 of the arm's typical length
/// (the largest |a_i|, |d_i| or CoM offset; 0.5 m when all are 0). The sign of each
/// angle is chosen joint by joint, in order, to raise the arm's end and stretch it out
/// (the larger height + 1.2 × horizontal reach from the base, up = −g or z; the
/// pattern's sign on a tie), so a PUMA does not hang down and an elbow does not fold.
/// Deterministic.
pub fn default_configuration(model: &Model, numeric: &NumericModel) -> Vec<f64> {
    let mut length: f64 = 0.0;
    for (j, l) in numeric.joints.iter().zip(&numeric.links) {
        if let JointGeometry::Dh { a, d, .. } = &j.geometry {
            length = length.max(a.abs()).max(d.abs());
        }
        length = length.max(l.com.amax());
    }
    if length <= 0.0 {
        length = 0.5;
    }
    let mut q: Vec<f64> = numeric
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| match j.kind {
            JointKind::Revolute => DEFAULT_ANGLES[i % DEFAULT_ANGLES.len()],
            JointKind::Prismatic => 0.4 * length,
        })
        .collect();
    let n = Notation::exact();
    let score = |q: &[f64]| -> f64 {
        let g = geometry::geometry(model, numeric, q, &n);
        let up = if g.gravity.norm() > 1e-12 {
            -g.gravity.normalize()
        } else {
            nalgebra::Vector3::z()
        };
        let base = g.frames[0].origin;
        let end = g
            .links
            .iter()
            .rev()
            .find_map(|l| l.last().copied())
            .unwrap_or(base)
            - base;
        let height = end.dot(&up);
        height + 1.2 * (end - up * height).norm()
    };
    for i in 0..q.len() {
        if numeric.joints[i].kind != JointKind::Revolute {
            continue;
        }
        let keep = score(&q);
        let mut flipped = q.clone();
        flipped[i] = -flipped[i];
        if score(&flipped) > keep + 1e-9 * length {
            q = flipped;
        }
    }
    q
}

/// The notation of the figure's labels: the joint variables of the robot page.
pub fn notation(model: &Model) -> Notation {
    Notation::exact().with_joints(model.joint_variables())
}

/// A figure: its geometry and its laid-out scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub geometry: Geometry,
    pub scene: Scene,
}

impl Figure {
    /// The SVG document (ids prefixed with `id_prefix`).
    pub fn svg(&self, id_prefix: &str) -> String {
        svg::svg(&self.scene, id_prefix)
    }

    /// The LaTeX block (a `center` with a `picture`).
    pub fn tex(&self) -> String {
        tex::tex(&self.scene)
    }
}

/// The model resolved for drawing: every parameter a number, the geometry (DH values,
/// placements, CoMs) finite. The physics (positive masses, physical inertias) is not
/// the figure's business: an exercise may draw a robot whose inertia is made up.
pub fn resolve(
    model: &Model,
    overrides: &BTreeMap<String, f64>,
) -> Result<NumericModel, DrawError> {
    let values = model.symbol_values(overrides)?;
    let numeric = NumericModel::from_model(model, &values)?;
    for (i, (j, l)) in numeric.joints.iter().zip(&numeric.links).enumerate() {
        let finite = j.geometry_is_finite();
        if !finite || !l.com.iter().all(|v| v.is_finite()) {
            return Err(DrawError::Geometry {
                file: model.source.clone(),
                joint: i + 1,
            });
        }
    }
    Ok(numeric)
}

/// The figure of `model` (symbols resolved with `overrides`) at `q`, or at
/// [`default_configuration`] when `q` is `None`.
pub fn figure(
    model: &Model,
    overrides: &BTreeMap<String, f64>,
    q: Option<&[f64]>,
) -> Result<Figure, DrawError> {
    let numeric = resolve(model, overrides)?;
    let q = match q {
        Some(q) => {
            check_configuration(model, &numeric, q)?;
            q.to_vec()
        }
        None => default_configuration(model, &numeric),
    };
    let geometry = geometry::geometry(model, &numeric, &q, &notation(model));
    let scene = scene::scene(&geometry);
    Ok(Figure { geometry, scene })
}

/// The figure as a Markdown block for a book page: the inline SVG in a `<figure>` with
/// a caption naming the configuration.
pub fn markdown(fig: &Figure, id_prefix: &str) -> String {
    let q: Vec<String> = fig
        .geometry
        .joints
        .iter()
        .map(|j| {
            let value = match j.kind {
                JointKind::Revolute => format!("{}°", format_trim(j.q.to_degrees(), 1)),
                JointKind::Prismatic => format!("{} m", format_trim(j.q, 3)),
            };
            let name: String = j
                .label
                .runs
                .iter()
                .map(|(t, sub)| {
                    if *sub {
                        format!("<sub>{}</sub>", svg::escape(t))
                    } else {
                        svg::escape(t)
                    }
                })
                .collect();
            format!("{name} = {value}")
        })
        .collect();
    format!(
        "<figure class=\"dynbook-figure\">\n{}<figcaption>{} at {}: the DH frames (x<sub>i</sub>, z<sub>i</sub>), the joint variables, the DH lengths and the centres of mass.</figcaption>\n</figure>\n\n",
        fig.svg(id_prefix),
        svg::escape(&fig.geometry.name),
        q.join(", ")
    )
}

/// A configuration to draw: one finite value per joint.
pub(crate) fn check_configuration(
    model: &Model,
    numeric: &NumericModel,
    q: &[f64],
) -> Result<(), DrawError> {
    if q.len() != numeric.dof() {
        return Err(DrawError::Length {
            file: model.source.clone(),
            expected: numeric.dof(),
            got: q.len(),
        });
    }
    if let Some((i, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(DrawError::NotFinite {
            file: model.source.clone(),
            index: i + 1,
            value: *v,
        });
    }
    Ok(())
}

fn format_trim(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    };
    if s == "-0" { "0".to_owned() } else { s }
}
