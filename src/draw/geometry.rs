//! The geometry of a figure: plain data in the world frame W, metres, computed from the
//! forward kinematics of the derivation ([`crate::dynamics::forward_kinematics`] on the
//! DH table, [`crate::dynamics::kinematics`] for URDF placements).

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::label::{Label, param_label, symbol_label};
use crate::dynamics::{self, Data, JointGeometry, NumericModel};
use crate::robot::{DhConvention, JointFrame, JointKind, Model, Param};
use crate::symbolic::Notation;

/// A frame `i` (0 = the base): origin and unit axes x_i, z_i in W.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub index: usize,
    pub origin: Vector3<f64>,
    pub x: Vector3<f64>,
    pub z: Vector3<f64>,
}

/// Joint `index` (1-based): where its axis is drawn and how it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub index: usize,
    pub kind: JointKind,
    /// A point of the axis: the origin of the frame whose z is the axis (O_{i-1} in
    /// standard DH, O_i in modified DH) for a revolute joint, the sliding block (the
    /// origin of link i's frame moved along the axis) for a prismatic one.
    pub centre: Vector3<f64>,
    /// Unit axis in W.
    pub axis: Vector3<f64>,
    /// The joint variable q_i at the drawn configuration.
    pub q: f64,
    /// Revolute: the direction (⟂ axis) x_i has at q_i = 0, from which the angle q_i is
    /// measured. Prismatic: unused (the axis).
    pub reference: Vector3<f64>,
    /// Prismatic: the start of the rail (the block at q_i = 0 is `centre − q axis`).
    pub rail_start: Vector3<f64>,
    /// The joint variable's label (the page's notation).
    pub label: Label,
}

/// A centre of mass, measured from the centre of its joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Com {
    pub index: usize,
    pub position: Vector3<f64>,
    pub from: Vector3<f64>,
    pub label: Label,
}

/// A DH length drawn as a dimension line (a_i or d_i).
#[derive(Debug, Clone, PartialEq)]
pub struct Dimension {
    pub id: String,
    pub from: Vector3<f64>,
    pub to: Vector3<f64>,
    pub label: Label,
}

/// Everything a figure draws, in W.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    pub name: String,
    pub q: Vec<f64>,
    pub frames: Vec<Frame>,
    pub joints: Vec<Joint>,
    /// The polyline of each link (index 0: the fixed part on the ground, may be a point).
    pub links: Vec<Vec<Vector3<f64>>>,
    pub coms: Vec<Com>,
    pub dimensions: Vec<Dimension>,
    /// Gravity in W (zero for a horizontal arm).
    pub gravity: Vector3<f64>,
}

/// A characteristic length of the arm (m): the largest distance between drawn points,
/// or 0.5 m for an arm whose points all coincide.
pub fn extent(points: &[Vector3<f64>]) -> f64 {
    let mut best: f64 = 0.0;
    for a in points {
        for b in points {
            best = best.max((a - b).norm());
        }
    }
    if best > 1e-9 { best } else { 0.5 }
}

/// The rotation of a vector `v` about the unit `axis` by `angle`.
pub fn rotate(axis: &Vector3<f64>, angle: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(*axis), angle) * v
}

/// Rotations and origins of frames 0..N and the CoMs of links 1..N, in W.
type Frames = (Vec<Matrix3<f64>>, Vec<Vector3<f64>>, Vec<Vector3<f64>>);

/// The geometry of `model` (resolved as `numeric`) at `q`, labelled in `notation`.
pub fn geometry(model: &Model, numeric: &NumericModel, q: &[f64], notation: &Notation) -> Geometry {
    let n = numeric.dof();
    let base = model.base_rotation_matrix();
    // Frames 0..N in W, from the derivation's forward kinematics (DH), or the fast
    // kinematics for placements.
    let (rotations, origins, coms): Frames = match dynamics::chain_values(numeric, q) {
        Some(mut chain) => {
            chain.base = base;
            let k = dynamics::forward_kinematics(&chain);
            (k.rotations, k.origins, k.coms)
        }
        None => {
            let mut data = Data::new(numeric);
            dynamics::kinematics(numeric, &mut data, q);
            let mut r = vec![base];
            let mut o = vec![Vector3::zeros()];
            r.extend(data.rotation.iter().map(|m| base * m));
            o.extend(data.origin.iter().map(|p| base * p));
            (r, o, data.com.iter().map(|p| base * p).collect())
        }
    };
    let frames: Vec<Frame> = (0..=n)
        .map(|i| Frame {
            index: i,
            origin: origins[i],
            x: rotations[i].column(0).into_owned(),
            z: rotations[i].column(2).into_owned(),
        })
        .collect();
    let mut links: Vec<Vec<Vector3<f64>>> = vec![Vec::new(); n + 1];
    links[0].push(origins[0]);
    let mut joints = Vec::with_capacity(n);
    let mut dimensions = Vec::new();
    for i in 1..=n {
        let nj = &numeric.joints[i - 1];
        let (prev, this) = (&frames[i - 1], &frames[i]);
        let axis_w = rotations[i] * nj.axis;
        let row = match &model.joints[i - 1].frame {
            JointFrame::Dh(r) => Some(r),
            JointFrame::Placement(_) => None,
        };
        let (a, d) = match &nj.geometry {
            JointGeometry::Dh { a, d, .. } => (*a, *d),
            JointGeometry::Placement { .. } => (0.0, 0.0),
        };
        let d_total = match nj.kind {
            JointKind::Prismatic => d + q[i - 1],
            JointKind::Revolute => d,
        };
        // The corner of the DH polyline between O_{i-1} and O_i.
        let (corner, conv) = match (&nj.geometry, row) {
            (JointGeometry::Dh { convention, .. }, Some(_)) => match convention {
                DhConvention::Standard => (this.origin - this.x * a, *convention),
                DhConvention::Modified => (this.origin - this.z * d_total, *convention),
            },
            _ => (this.origin, DhConvention::Modified),
        };
        let centre = match (nj.kind, conv) {
            (JointKind::Revolute, DhConvention::Standard) => prev.origin,
            (JointKind::Revolute, DhConvention::Modified) => this.origin,
            (JointKind::Prismatic, DhConvention::Standard) => corner,
            (JointKind::Prismatic, DhConvention::Modified) => this.origin,
        };
        let qi = q[i - 1];
        let reference = {
            // x_i at q_i = 0, projected on the plane of the angle.
            let x0 = rotate(&axis_w, -qi, &this.x);
            let p = x0 - axis_w * axis_w.dot(&x0);
            if p.norm() > 1e-9 {
                p.normalize()
            } else {
                let y = rotations[i].column(1).into_owned();
                (y - axis_w * axis_w.dot(&y)).normalize()
            }
        };
        let rail_start = match conv {
            DhConvention::Standard => prev.origin,
            DhConvention::Modified => corner,
        };
        joints.push(Joint {
            index: i,
            kind: nj.kind,
            centre,
            axis: axis_w,
            q: qi,
            reference,
            rail_start,
            label: Label::from_latex(&notation.q(i)),
        });
        // The link polylines: the DH corner and the next origin belong to the link the
        // segment moves with; a prismatic joint's travel along its axis is its rail.
        match conv {
            DhConvention::Standard => {
                if nj.kind == JointKind::Revolute {
                    links[i].push(prev.origin);
                }
                links[i].push(corner);
                links[i].push(this.origin);
            }
            DhConvention::Modified => {
                links[i - 1].push(corner);
                if nj.kind == JointKind::Revolute {
                    links[i].push(corner);
                }
                links[i].push(this.origin);
            }
        }
        if let Some(row) = row {
            let index_a = match conv {
                DhConvention::Standard => i,
                DhConvention::Modified => i - 1,
            };
            let (a_from, a_to, d_from, d_to) = match conv {
                DhConvention::Standard => (corner, this.origin, prev.origin, corner),
                DhConvention::Modified => (prev.origin, corner, corner, this.origin),
            };
            if a.abs() > 1e-12 {
                dimensions.push(Dimension {
                    id: format!("a{i}"),
                    from: a_from,
                    to: a_to,
                    label: param_label(&row.a, "a", index_a),
                });
            }
            if nj.kind == JointKind::Revolute && d.abs() > 1e-12 {
                dimensions.push(Dimension {
                    id: format!("d{i}"),
                    from: d_from,
                    to: d_to,
                    label: param_label(&row.d, "d", i),
                });
            }
        }
    }
    // Revolute links whose polyline has no length (the PR's arm) and a last link off its
    // CoM (a modified table ends at the last joint) are drawn to twice their CoM, so the
    // figure shows a body for each; a prismatic link is its slider block.
    for i in 1..=n {
        let c = coms[i - 1];
        let last = *links[i].last().expect("a link starts at a point");
        let on_link = distance_to_polyline(&c, &links[i]) < 1e-9 * (1.0 + c.norm());
        let revolute = numeric.joints[i - 1].kind == JointKind::Revolute;
        if revolute && !on_link && (i == n || polyline_length(&links[i]) < 1e-9) {
            links[i].push(last + (c - last) * 2.0);
        }
    }
    let com_list = (1..=n)
        .map(|i| Com {
            index: i,
            position: coms[i - 1],
            from: joints[i - 1].centre,
            label: com_label(&model.links[i - 1].com, i),
        })
        .collect();
    Geometry {
        name: model.name.clone(),
        q: q.to_vec(),
        frames,
        joints,
        links,
        coms: com_list,
        dimensions,
        gravity: base * numeric.gravity,
    }
}

/// The label of a CoM distance: the file's symbol when the CoM lies on one axis of the
/// link frame at a symbolic distance (`d_c1`, `-d_c2`, `d2`), else `d_{ci}`.
fn com_label(com: &[Param; 3], i: usize) -> Label {
    let nonzero: Vec<&Param> = com.iter().filter(|p| p.constant() != Some(0.0)).collect();
    match nonzero.as_slice() {
        [p] => match p.symbol_name() {
            Some(s) => symbol_label(s),
            None => Label::from_latex(&format!("d_{{c{i}}}")),
        },
        _ => Label::from_latex(&format!("d_{{c{i}}}")),
    }
}

fn polyline_length(p: &[Vector3<f64>]) -> f64 {
    p.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

fn distance_to_polyline(c: &Vector3<f64>, p: &[Vector3<f64>]) -> f64 {
    if p.len() == 1 {
        return (c - p[0]).norm();
    }
    p.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let ab = b - a;
            let t = if ab.norm_squared() > 0.0 {
                ((c - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (c - (a + ab * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}
