//! The numeric model: every parameter of a [`Model`] resolved to `f64`.
//!
//! It lives in `robot` (not `dynamics`) so the pipeline reads one way, rigid_body →
//! robot → dynamics: a robot resolves and validates itself, and the numeric algorithms
//! of [`dynamics`](crate::dynamics) consume the result (re-exported there).

use std::collections::BTreeMap;

use nalgebra::{Matrix3, Vector3};

use super::{DhConvention, JointFrame, JointKind, Model, ModelError, Param, inertia_tensor};

/// The fixed geometry of a joint.
#[derive(Debug, Clone, PartialEq)]
pub enum JointGeometry {
    /// A DH row; `theta` (revolute) or `d` (prismatic) is the constant offset the joint
    /// variable is added to.
    Dh {
        convention: DhConvention,
        a: f64,
        alpha: f64,
        d: f64,
        theta: f64,
        cos_alpha: f64,
        sin_alpha: f64,
    },
    /// `child = parent · (rotation, translation) · motion(axis, q)` (URDF).
    Placement {
        rotation: Matrix3<f64>,
        translation: Vector3<f64>,
        axis: Vector3<f64>,
    },
}

/// One joint with resolved parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericJoint {
    pub name: String,
    pub kind: JointKind,
    pub geometry: JointGeometry,
    /// Unit joint axis in the frame of the link it moves (constant).
    pub axis: Vector3<f64>,
    /// A point of the joint axis in the frame of the link it moves (constant).
    pub axis_point: Vector3<f64>,
    /// `(I_m, n_r)` when the joint has a motor.
    pub motor: Option<(f64, f64)>,
    /// `(b_l, b_m)` when the joint has friction.
    pub friction_coefficients: Option<(f64, f64)>,
    /// Rotor contribution `I_m n_r²` to the diagonal of M (0 without motor).
    pub rotor_inertia: f64,
    /// Viscous coefficient `b_l + b_m n_r²` (0 without friction).
    pub damping: f64,
}

impl NumericJoint {
    pub(crate) fn is_finite(&self) -> bool {
        self.geometry_is_finite() && self.rotor_inertia.is_finite() && self.damping.is_finite()
    }

    /// Whether the joint's placement (DH row or transform and axis) is finite.
    pub(crate) fn geometry_is_finite(&self) -> bool {
        match &self.geometry {
            JointGeometry::Dh {
                a, alpha, d, theta, ..
            } => [*a, *alpha, *d, *theta].iter().all(|v| v.is_finite()),
            JointGeometry::Placement {
                rotation,
                translation,
                axis,
            } => rotation
                .iter()
                .chain(translation.iter())
                .chain(axis.iter())
                .all(|v| v.is_finite()),
        }
    }
}

/// One link with resolved parameters (link frame).
#[derive(Debug, Clone, PartialEq)]
pub struct NumericLink {
    pub name: String,
    pub mass: f64,
    pub com: Vector3<f64>,
    /// Inertia about the CoM, link frame.
    pub inertia: Matrix3<f64>,
}

/// A tip force: application point in the last link frame, force in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericTip {
    pub point: Vector3<f64>,
    pub force: Vector3<f64>,
}

/// A robot model with all parameters resolved to `f64`; fixed while configurations vary
/// (the per-configuration storage is [`Data`](crate::dynamics::Data)).
#[derive(Debug, Clone, PartialEq)]
pub struct NumericModel {
    pub name: String,
    pub joints: Vec<NumericJoint>,
    pub links: Vec<NumericLink>,
    /// Gravity acceleration in the base frame.
    pub gravity: Vector3<f64>,
    pub tip: Option<NumericTip>,
    /// The symbol values used to resolve the model.
    pub values: BTreeMap<String, f64>,
}

impl NumericModel {
    /// Number of joints N.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// True when every joint is a DH row (so [`chain_values`](crate::dynamics::chain_values) applies).
    pub fn is_dh(&self) -> bool {
        self.joints
            .iter()
            .all(|j| matches!(j.geometry, JointGeometry::Dh { .. }))
    }

    /// Resolves `model` with the symbol table `values`.
    pub fn from_model(
        model: &Model,
        values: &BTreeMap<String, f64>,
    ) -> Result<NumericModel, ModelError> {
        // Report the first symbol without a value, naming where it is used.
        let mut missing: Option<(String, String)> = None;
        model.for_each_param(|item, p| {
            if missing.is_none() && p.resolve(values).is_none() {
                missing = Some((item.to_string(), p.symbol_name().unwrap_or("").to_string()));
            }
        });
        if let Some((item, symbol)) = missing {
            return Err(ModelError::UnboundSymbol {
                file: model.source.clone(),
                item,
                symbol,
            });
        }
        let r = |p: &Param| p.resolve(values).expect("checked above");
        // Gravity and the tip force are given in the world frame; the numeric algorithms
        // work in the DH base frame 0: v_0 = ^W R_0ᵀ v_W.
        let base = model.base_rotation_matrix();
        let to_frame0 = |v: Vector3<f64>| base.transpose() * v;
        let v3 = |p: &[Param; 3]| Vector3::new(r(&p[0]), r(&p[1]), r(&p[2]));
        let mut joints = Vec::with_capacity(model.joints.len());
        for j in &model.joints {
            let (geometry, axis, axis_point) = match &j.frame {
                JointFrame::Dh(row) => {
                    let alpha = r(&row.alpha);
                    let (sin_alpha, cos_alpha) = exact_sin_cos(&row.alpha, alpha);
                    let a = r(&row.a);
                    let (axis, point) = match model.convention {
                        DhConvention::Standard => (
                            Vector3::new(0.0, sin_alpha, cos_alpha),
                            Vector3::new(-a, 0.0, 0.0),
                        ),
                        DhConvention::Modified => (Vector3::z(), Vector3::zeros()),
                    };
                    (
                        JointGeometry::Dh {
                            convention: model.convention,
                            a,
                            alpha,
                            d: r(&row.d),
                            theta: r(&row.theta),
                            cos_alpha,
                            sin_alpha,
                        },
                        axis,
                        point,
                    )
                }
                JointFrame::Placement(p) => (
                    JointGeometry::Placement {
                        rotation: p.rotation,
                        translation: p.translation,
                        axis: p.axis,
                    },
                    p.axis,
                    Vector3::zeros(),
                ),
            };
            let motor = j.motor.as_ref().map(|m| (r(&m.i_m), r(&m.n_r)));
            let friction_coefficients = j.friction.as_ref().map(|f| (r(&f.b_l), r(&f.b_m)));
            let n_r = motor.map(|m| m.1).unwrap_or(1.0);
            joints.push(NumericJoint {
                name: j.name.clone(),
                kind: j.kind,
                geometry,
                axis,
                axis_point,
                motor,
                friction_coefficients,
                rotor_inertia: motor.map(|(i_m, n_r)| i_m * n_r * n_r).unwrap_or(0.0),
                damping: friction_coefficients
                    .map(|(b_l, b_m)| b_l + b_m * n_r * n_r)
                    .unwrap_or(0.0),
            });
        }
        let links = model
            .links
            .iter()
            .map(|l| {
                let mass = r(&l.mass);
                NumericLink {
                    name: l.name.clone(),
                    mass,
                    com: v3(&l.com),
                    inertia: inertia_tensor(&l.inertia, mass, r),
                }
            })
            .collect();
        Ok(NumericModel {
            name: model.name.clone(),
            joints,
            links,
            gravity: to_frame0(v3(&model.gravity)),
            tip: model.tip.as_ref().map(|t| NumericTip {
                point: v3(&t.point),
                force: to_frame0(v3(&t.force)),
            }),
            values: values.clone(),
        })
    }
}

/// `(sin, cos)` of an angle, exact for multiples of π/2 written as `pi/2` (so `cos(pi/2)`
/// is exactly 0, as on the symbolic side).
fn exact_sin_cos(p: &Param, value: f64) -> (f64, f64) {
    if let Param::Pi { num, den } = p {
        let quarter_turns = if 2 % den == 0 {
            Some(num * (2 / den))
        } else {
            None
        };
        if let Some(k) = quarter_turns {
            return match k.rem_euclid(4) {
                0 => (0.0, 1.0),
                1 => (1.0, 0.0),
                2 => (0.0, -1.0),
                _ => (-1.0, 0.0),
            };
        }
    }
    if value == 0.0 {
        return (0.0, 1.0);
    }
    value.sin_cos()
}
