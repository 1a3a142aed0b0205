//! URDF import (numeric models), following ROS conventions: joint origins and axes,
//! revolute/continuous/prismatic joints, fixed joints merged into the parent body, and for a
//! tree the chain from the root to `--tip`, with every joint off it locked at zero and its
//! links merged (as Pinocchio's reduced models do).

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::{Matrix3, Rotation3, Vector3};
use urdf_rs::JointType;

use super::{
    DhConvention, InertiaSpec, Joint, JointFrame, JointKind, Link, LoadOptions, Model, ModelError,
    Param, Placement,
};
use crate::rigid_body::{rotate_inertia, steiner};

#[derive(Clone, Copy)]
struct Pose {
    r: Matrix3<f64>,
    p: Vector3<f64>,
}

impl Pose {
    fn identity() -> Pose {
        Pose {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }
    fn from_urdf(o: &urdf_rs::Pose) -> Pose {
        let [x, y, z] = o.xyz.0;
        let [roll, pitch, yaw] = o.rpy.0;
        // URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
        Pose {
            r: Rotation3::from_euler_angles(roll, pitch, yaw).into_inner(),
            p: Vector3::new(x, y, z),
        }
    }
    fn then(&self, o: &Pose) -> Pose {
        Pose {
            r: self.r * o.r,
            p: self.p + self.r * o.p,
        }
    }
}

fn is_moving(t: &JointType) -> bool {
    matches!(
        t,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic
    )
}

/// Mass, CoM and inertia about the CoM of a body, accumulated from its links (body frame).
#[derive(Default, Clone)]
struct Body {
    parts: Vec<(f64, Vector3<f64>, Matrix3<f64>)>,
}

impl Body {
    fn total(&self) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let m: f64 = self.parts.iter().map(|p| p.0).sum();
        if m <= 0.0 {
            let i = self.parts.iter().fold(Matrix3::zeros(), |a, p| a + p.2);
            return (0.0, Vector3::zeros(), i);
        }
        let c = self
            .parts
            .iter()
            .fold(Vector3::zeros(), |a, p| a + p.1 * p.0)
            / m;
        let mut i = Matrix3::zeros();
        for (mi, ci, ii) in &self.parts {
            i += steiner(ii, *mi, &(ci - c));
        }
        (m, c, i)
    }
}

/// Deepest element nesting accepted (real URDFs nest four or five levels).
const MAX_DEPTH: usize = 64;
/// Most elements accepted in one file (the largest robots have a few thousand).
const MAX_ELEMENTS: usize = 200_000;
/// Most joints accepted in one file.
pub(crate) const MAX_JOINTS: usize = 10_000;

/// Checks the raw XML before the parser sees it: bounded nesting (the parser is
/// recursive) and element count, and no entity declarations (so nothing, least of
/// all a file, is ever expanded into the model).
fn precheck(text: &str) -> Result<(), String> {
    if text.contains("<!ENTITY") || text.contains("<!DOCTYPE") {
        return Err(
            "DOCTYPE and entity declarations are not supported (nothing is expanded)".into(),
        );
    }
    let b = text.as_bytes();
    let (mut depth, mut elements) = (0usize, 0usize);
    let mut i = 0;
    while let Some(k) = text[i..].find('<') {
        let s = i + k;
        let Some(e) = text[s..].find('>') else {
            break;
        };
        let tag = &b[s + 1..s + e];
        i = s + e + 1;
        match tag.first() {
            Some(b'/') => depth = depth.saturating_sub(1),
            Some(b'?') | Some(b'!') => {}
            _ => {
                elements += 1;
                if tag.last() != Some(&b'/') {
                    depth += 1;
                }
            }
        }
        if depth > MAX_DEPTH {
            return Err(format!("elements nested more than {MAX_DEPTH} deep"));
        }
        if elements > MAX_ELEMENTS {
            return Err(format!("more than {MAX_ELEMENTS} elements"));
        }
    }
    Ok(())
}

/// Drops `<texture/>` elements without a `filename` (they carry nothing dynbook
/// uses, and the parser rejects them although files such as iCub's have them).
fn drop_empty_textures(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.contains("<texture") {
        return text.into();
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(k) = rest.find("<texture") {
        out.push_str(&rest[..k]);
        let after = &rest[k..];
        match after.find('>') {
            Some(e) if after[..e].ends_with('/') && !after[..e].contains("filename") => {
                rest = &after[e + 1..];
            }
            Some(e) => {
                out.push_str(&after[..=e]);
                rest = &after[e + 1..];
            }
            None => {
                out.push_str(after);
                rest = "";
            }
        }
    }
    out.push_str(rest);
    out.into()
}

pub(crate) fn import(text: &str, file: &str, options: &LoadOptions) -> Result<Model, ModelError> {
    let err = |message: String| ModelError::Urdf {
        file: file.to_string(),
        message,
    };
    precheck(text).map_err(err)?;
    let text = drop_empty_textures(text);
    let robot = urdf_rs::read_from_string(&text)
        .map_err(|e| err(e.to_string().lines().next().unwrap_or("").to_string()))?;
    if robot.joints.len() > MAX_JOINTS {
        return Err(err(format!(
            "{} joints, more than the {MAX_JOINTS} supported",
            robot.joints.len()
        )));
    }
    let links: BTreeMap<&str, &urdf_rs::Link> =
        robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut parent_joint: BTreeMap<&str, usize> = BTreeMap::new();
    let mut children: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for (k, j) in robot.joints.iter().enumerate() {
        for l in [&j.parent.link, &j.child.link] {
            if !links.contains_key(l.as_str()) {
                return Err(ModelError::invalid(
                    file,
                    format!("joint {}", j.name),
                    format!("unknown link `{l}`"),
                ));
            }
        }
        if j.parent.link == j.child.link {
            return Err(ModelError::invalid(
                file,
                format!("joint {}", j.name),
                format!("connects link `{}` to itself", j.child.link),
            ));
        }
        if parent_joint.insert(j.child.link.as_str(), k).is_some() {
            return Err(ModelError::invalid(
                file,
                format!("link {}", j.child.link),
                "has two parent joints (closed chains are not supported)",
            ));
        }
        children.entry(j.parent.link.as_str()).or_default().push(k);
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|l| !parent_joint.contains_key(l))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => return Err(err("no root link (every link has a parent joint)".into())),
        many => return Err(err(format!("several root links: {}", many.join(", ")))),
    };

    // Does the subtree below joint k contain a moving joint (k included)?
    fn has_moving(k: usize, robot: &urdf_rs::Robot, children: &BTreeMap<&str, Vec<usize>>) -> bool {
        let j = &robot.joints[k];
        is_moving(&j.joint_type)
            || children
                .get(j.child.link.as_str())
                .is_some_and(|c| c.iter().any(|&k2| has_moving(k2, robot, children)))
    }

    // The kept chain of joints, root to end.
    let chain: Vec<usize> = match &options.tip {
        Some(tip) => {
            if !links.contains_key(tip.as_str()) {
                return Err(ModelError::invalid(
                    file,
                    "--tip",
                    format!("unknown link `{tip}`"),
                ));
            }
            let mut out = Vec::new();
            let mut cur = tip.as_str();
            while let Some(&k) = parent_joint.get(cur) {
                out.push(k);
                cur = robot.joints[k].parent.link.as_str();
                if out.len() > robot.joints.len() {
                    return Err(ModelError::invalid(
                        file,
                        format!("link {tip}"),
                        "its joints form a cycle (closed chains are not supported)",
                    ));
                }
            }
            out.reverse();
            out
        }
        None => {
            let mut out = Vec::new();
            let mut cur = root;
            loop {
                let moving: Vec<usize> = children
                    .get(cur)
                    .map(|c| {
                        c.iter()
                            .copied()
                            .filter(|&k| has_moving(k, &robot, &children))
                            .collect()
                    })
                    .unwrap_or_default();
                match moving.as_slice() {
                    [] => break,
                    [k] => {
                        out.push(*k);
                        cur = robot.joints[*k].child.link.as_str();
                    }
                    _ => {
                        let names: Vec<&str> = moving
                            .iter()
                            .map(|&k| robot.joints[k].child.link.as_str())
                            .collect();
                        return Err(ModelError::invalid(
                            file,
                            format!("link {cur}"),
                            format!(
                                "the robot is a tree that branches here (into {}); choose the end of the chain with --tip LINK (an option of eval, check, simulate, inverse, learn and identify)",
                                names.join(", ")
                            ),
                        ));
                    }
                }
            }
            out
        }
    };
    let chain_set: BTreeSet<usize> = chain.iter().copied().collect();
    let mut dof_of_joint: BTreeMap<usize, usize> = BTreeMap::new();
    for &k in &chain {
        let j = &robot.joints[k];
        match j.joint_type {
            JointType::Revolute | JointType::Continuous | JointType::Prismatic => {
                if j.mimic.is_some() {
                    return Err(ModelError::invalid(
                        file,
                        format!("joint {}", j.name),
                        "mimic joints are not supported on the chain",
                    ));
                }
                let n = dof_of_joint.len() + 1;
                dof_of_joint.insert(k, n);
            }
            JointType::Fixed => {}
            ref other => {
                return Err(ModelError::invalid(
                    file,
                    format!("joint {}", j.name),
                    format!(
                        "unsupported joint type {other:?} (revolute, continuous, prismatic and fixed are)"
                    ),
                ));
            }
        }
    }
    if dof_of_joint.is_empty() {
        return Err(err(
            "no moving joint (revolute, continuous or prismatic) on the chain".into(),
        ));
    }
    let n = dof_of_joint.len();

    // Walk the tree: each link belongs to the body of the last kept moving joint above it.
    let mut bodies = vec![Body::default(); n + 1];
    let mut joints: Vec<Option<Joint>> = vec![None; n];
    let mut body_link: Vec<String> = vec![root.to_string(); n + 1];
    let mut stack = vec![(root, 0usize, Pose::identity())];
    while let Some((name, body, pose)) = stack.pop() {
        let link = links[name];
        let inertial = &link.inertial;
        let t = &inertial.inertia;
        let has_inertia = [t.ixx, t.iyy, t.izz, t.ixy, t.ixz, t.iyz]
            .iter()
            .any(|&v| v != 0.0);
        // A massless link may still carry rotational inertia (Pinocchio adds it to M).
        if inertial.mass.value != 0.0 || has_inertia {
            let ip = Pose::from_urdf(&inertial.origin);
            let full = pose.then(&ip);
            let t = &inertial.inertia;
            let i_local = Matrix3::new(
                t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
            );
            bodies[body].parts.push((
                inertial.mass.value,
                full.p,
                rotate_inertia(&full.r, &i_local),
            ));
        }
        for &k in children.get(name).map(|c| c.as_slice()).unwrap_or(&[]) {
            let j = &robot.joints[k];
            let origin = Pose::from_urdf(&j.origin);
            let child = j.child.link.as_str();
            match dof_of_joint.get(&k) {
                Some(&dof) if chain_set.contains(&k) => {
                    let placement = pose.then(&origin);
                    let axis = Vector3::from(j.axis.xyz.0);
                    let norm = axis.norm();
                    if !(norm > 0.0) || !norm.is_finite() {
                        return Err(ModelError::invalid(
                            file,
                            format!("joint {}", j.name),
                            "axis must be a non-zero vector",
                        ));
                    }
                    joints[dof - 1] = Some(Joint {
                        name: j.name.clone(),
                        kind: if j.joint_type == JointType::Prismatic {
                            JointKind::Prismatic
                        } else {
                            JointKind::Revolute
                        },
                        frame: JointFrame::Placement(Placement {
                            rotation: placement.r,
                            translation: placement.p,
                            axis: axis / norm,
                        }),
                        motor: None,
                        friction: None,
                    });
                    body_link[dof] = child.to_string();
                    stack.push((child, dof, Pose::identity()));
                }
                // Fixed, or off the chain: locked at zero and merged into this body.
                _ => stack.push((child, body, pose.then(&origin))),
            }
        }
    }
    let mut out_links = Vec::with_capacity(n);
    for (b, body) in bodies.iter().enumerate().skip(1) {
        let (m, c, i) = body.total();
        let point = i.iter().all(|&v| v == 0.0);
        if !(m > 0.0) {
            return Err(ModelError::invalid(
                file,
                format!("link {}", body_link[b]),
                "moving link without inertial data (mass 0); add an <inertial> element",
            ));
        }
        let num = Param::number;
        out_links.push(Link {
            name: body_link[b].clone(),
            mass: num(m),
            com: [num(c.x), num(c.y), num(c.z)],
            inertia: if point {
                InertiaSpec::Point
            } else {
                InertiaSpec::Components([
                    num(i[(0, 0)]),
                    num(i[(1, 1)]),
                    num(i[(2, 2)]),
                    num(i[(0, 1)]),
                    num(i[(0, 2)]),
                    num(i[(1, 2)]),
                ])
            },
        });
    }
    let gravity = options.gravity.unwrap_or([0.0, 0.0, -9.81]);
    Ok(Model {
        name: if robot.name.is_empty() {
            file.to_string()
        } else {
            robot.name.clone()
        },
        source: file.to_string(),
        convention: DhConvention::Standard,
        gravity: gravity.map(Param::number),
        joints: joints
            .into_iter()
            .map(|j| j.expect("every kept joint visited"))
            .collect(),
        links: out_links,
        tip: None,
        base_rotation: None,
        values: BTreeMap::new(),
    })
}
