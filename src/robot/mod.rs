//! Robot models: the fixed description of a serial chain (joints, links, motors,
//! friction, a tip force, gravity and a symbol table), read from a TOML file with a
//! Denavit–Hartenberg table or imported from URDF.
//!
//! A [`Model`] keeps every parameter as written ([`Param`]), so the symbolic derivation
//! can use it exactly; [`Model::numeric`] resolves it to a
//! [`NumericModel`] for the numeric algorithms of [`dynamics`](crate::dynamics).

// `!(x > 0.0)` is the NaN-safe form of a positivity check (NaN must fail it).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod error;
mod numeric;
mod param;
mod shapes;
mod toml_format;
mod urdf;
mod validate;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};

pub use crate::rigid_body::Axis;
pub use error::ModelError;
pub use numeric::{JointGeometry, NumericJoint, NumericLink, NumericModel, NumericTip};
pub use param::Param;
pub use shapes::inertia_tensor;
pub(crate) use toml_format::toml_error;

/// Largest magnitude of the gravity vector accepted, m/s² (about 100 g: anything
/// larger is a typo, and 1e308 would overflow to NaN in the dynamics).
pub const MAX_GRAVITY: f64 = 1000.0;

/// Most joints (degrees of freedom) of a robot file, TOML or URDF: far above any arm of
/// the course (7) or a humanoid's limb, and small enough that every numeric algorithm
/// (the N³ Christoffel symbols, the 11 N-column regressor of `identify`) stays within a
/// few megabytes.
pub const MAX_DOF: usize = 64;

/// Kind of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis; the joint variable is an angle.
    Revolute,
    /// Translation along the joint axis; the joint variable is a length.
    Prismatic,
}

/// Which Denavit–Hartenberg convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DhConvention {
    /// Standard (distal) DH, Siciliano et al. §2.8.2:
    /// `A_i = Rot_z(θ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i)`; joint i moves about/along `z_{i-1}`.
    #[default]
    Standard,
    /// Modified (proximal, Craig) DH:
    /// `A_i = Rot_x(α_{i-1}) Trans_x(a_{i-1}) Rot_z(θ_i) Trans_z(d_i)`; joint i moves about/along `z_i`.
    /// The row of joint i holds `a_{i-1}`, `α_{i-1}`, `d_i`, `θ_i`.
    Modified,
}

/// The DH row of one joint. The joint variable is added to `theta` (revolute) or `d`
/// (prismatic); the written value is the constant offset.
#[derive(Debug, Clone, PartialEq)]
pub struct DhRow {
    pub a: Param,
    pub alpha: Param,
    pub d: Param,
    pub theta: Param,
}

/// A URDF-style joint placement: `child = parent · (rotation, translation) · motion(axis, q)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    pub rotation: Matrix3<f64>,
    pub translation: Vector3<f64>,
    /// Unit joint axis in the child (joint) frame.
    pub axis: Vector3<f64>,
}

/// How a joint places its link frame relative to the previous one.
#[derive(Debug, Clone, PartialEq)]
pub enum JointFrame {
    /// A row of the DH table (convention given by [`Model::convention`]).
    Dh(DhRow),
    /// A general placement (URDF import).
    Placement(Placement),
}

/// An optional motor on a joint: rotor inertia `I_m` about its spin axis and reduction `n_r`
/// (motor angle `θ_m = n_r q`). Simplified model (course notes, pendulum): the rotor
/// adds `I_m n_r²` on the joint's diagonal of M; the rotor's own mass and the gyroscopic
/// coupling with the other links are neglected.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    pub i_m: Param,
    pub n_r: Param,
}

/// Viscous friction on the link side `b_l` and on the motor side `b_m`: the joint receives
/// the non-conservative force `−(b_l + b_m n_r²) q̇` (with `n_r = 1` without a motor).
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    pub b_l: Param,
    pub b_m: Param,
}

/// One joint of the serial chain; joint i moves link i.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub frame: JointFrame,
    pub motor: Option<Motor>,
    pub friction: Option<Friction>,
}

/// Inertia of a link about its CoM, in the link frame: six components or a body primitive.
#[derive(Debug, Clone, PartialEq)]
pub enum InertiaSpec {
    /// `I_xx, I_yy, I_zz, I_xy, I_xz, I_yz` (the products are the matrix entries, i.e.
    /// `I_xy = −∫ x y dm`).
    Components([Param; 6]),
    /// A point mass (zero inertia).
    Point,
    /// A thin homogeneous rod of length `length` along `axis`: `m l²/12` about the other two axes.
    Rod { length: Param, axis: Axis },
    /// A homogeneous box with sides `x`, `y`, `z`: `I_xx = m (y² + z²)/12`, ...
    Cuboid { x: Param, y: Param, z: Param },
    /// A homogeneous solid cylinder: `m r²/2` about `axis`, `m (3 r² + h²)/12` about the others.
    Cylinder {
        radius: Param,
        length: Param,
        axis: Axis,
    },
    /// A homogeneous solid sphere: `2 m r²/5` about every axis.
    Sphere { radius: Param },
}

/// One link: mass, CoM in the link frame, inertia about the CoM in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub name: String,
    pub mass: Param,
    pub com: [Param; 3],
    pub inertia: InertiaSpec,
}

/// A force applied at a point of the last link (the tip), as the pendulum's `F_x`:
/// it contributes `J_tipᵀ F` to the non-conservative generalized forces u.
#[derive(Debug, Clone, PartialEq)]
pub struct TipForce {
    /// Application point in the frame of the last link.
    pub point: [Param; 3],
    /// Force in the base frame.
    pub force: [Param; 3],
}

/// The fixed description of a serial robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub name: String,
    /// The file it was read from (used in error messages).
    pub source: String,
    pub convention: DhConvention,
    /// Gravity acceleration vector in the base frame (e.g. `[0, 0, -g0]`).
    pub gravity: [Param; 3],
    pub joints: Vec<Joint>,
    /// `links[i]` is moved by `joints[i]`.
    pub links: Vec<Link>,
    pub tip: Option<TipForce>,
    /// The constant rotation `^W R_0` of the DH base frame 0 in the world frame W in which
    /// gravity, the tip force and every printed vector are expressed, as rows of a signed
    /// permutation matrix (`None`: W is frame 0). It lets a file draw the robot in the
    /// frames of a textbook figure (the PR robot's rail along x) while its DH table keeps
    /// joint 1 along z_0.
    pub base_rotation: Option<[[i8; 3]; 3]>,
    /// Values of the symbols (the `[values]` table), numbers or π constants.
    pub values: BTreeMap<String, Param>,
}

/// Options for URDF import.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// Keep the chain from the root to this link (needed for trees).
    pub tip: Option<String>,
    /// Gravity in the base frame; default `(0, 0, −9.81)`.
    pub gravity: Option<[f64; 3]>,
}

impl Model {
    /// `^W R_0` as a matrix (the identity when the file gives no `base_rotation`).
    pub fn base_rotation_matrix(&self) -> Matrix3<f64> {
        match &self.base_rotation {
            Some(r) => Matrix3::from_fn(|i, j| r[i][j] as f64),
            None => Matrix3::identity(),
        }
    }

    /// Loads a robot file: `.toml` (DH table) or `.urdf`, chosen by the extension.
    pub fn load(path: impl AsRef<Path>) -> Result<Model, ModelError> {
        Self::load_with(path, &LoadOptions::default())
    }

    /// Loads a robot file with URDF options (ignored, except `gravity`, for TOML files).
    pub fn load_with(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = crate::fsutil::read_text(path).map_err(|e| ModelError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        let mut model = match ext.as_deref() {
            Some("toml") => Self::from_toml_str(&text, &file)?,
            Some("urdf") => Self::from_urdf_str(&text, &file, options)?,
            _ => return Err(ModelError::UnknownFormat { file }),
        };
        if let (Some(g), Some("toml")) = (options.gravity, ext.as_deref()) {
            model.gravity = g.map(Param::number);
        }
        Ok(model)
    }

    /// Parses the TOML robot format; `file` names the source in error messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Model, ModelError> {
        let model = toml_format::parse(text, file)?;
        validate::validate_model(&model)?;
        Ok(model)
    }

    /// Imports a URDF document (numeric parameters only).
    pub fn from_urdf_str(
        text: &str,
        file: &str,
        options: &LoadOptions,
    ) -> Result<Model, ModelError> {
        let model = urdf::import(text, file, options)?;
        validate::validate_model(&model)?;
        Ok(model)
    }

    /// Number of joints N.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The LaTeX names the file gives its joint variables: a joint whose `name` is a
    /// Greek letter ([`crate::symbolic::GREEK`]), optionally followed by digits
    /// (`theta`, `phi2`), is written with that letter (`\theta`, `\phi_{2}`) instead of
    /// `q_i`; other names are labels (`None`).
    pub fn joint_variables(&self) -> Vec<Option<String>> {
        self.joints
            .iter()
            .map(|j| {
                let letters: String = j
                    .name
                    .chars()
                    .take_while(|c| c.is_ascii_alphabetic())
                    .collect();
                let digits = &j.name[letters.len()..];
                (crate::symbolic::GREEK.contains(&letters.as_str())
                    && digits.chars().all(|c| c.is_ascii_digit()))
                .then(|| {
                    if digits.is_empty() {
                        format!("\\{letters}")
                    } else {
                        format!("\\{letters}_{{{digits}}}")
                    }
                })
            })
            .collect()
    }

    /// Every symbol the model uses, sorted.
    pub fn symbols(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        self.for_each_param(|_, p| {
            if let Some(s) = p.symbol_name() {
                out.insert(s.to_string());
            }
        });
        out
    }

    /// Visits every parameter with a description of where it sits (e.g. `link 2: mass`).
    pub fn for_each_param(&self, mut f: impl FnMut(&str, &Param)) {
        for (k, p) in self.gravity.iter().enumerate() {
            f(&format!("gravity[{k}]"), p);
        }
        for (i, j) in self.joints.iter().enumerate() {
            let item = format!("joint {}", i + 1);
            if let JointFrame::Dh(r) = &j.frame {
                f(&format!("{item}: a"), &r.a);
                f(&format!("{item}: alpha"), &r.alpha);
                f(&format!("{item}: d"), &r.d);
                f(&format!("{item}: theta"), &r.theta);
            }
            if let Some(m) = &j.motor {
                f(&format!("{item}: motor I_m"), &m.i_m);
                f(&format!("{item}: motor n_r"), &m.n_r);
            }
            if let Some(fr) = &j.friction {
                f(&format!("{item}: friction b_l"), &fr.b_l);
                f(&format!("{item}: friction b_m"), &fr.b_m);
            }
        }
        for (i, l) in self.links.iter().enumerate() {
            let item = format!("link {}", i + 1);
            f(&format!("{item}: mass"), &l.mass);
            for (k, p) in l.com.iter().enumerate() {
                f(&format!("{item}: com[{k}]"), p);
            }
            for (name, p) in shapes::params(&l.inertia) {
                f(&format!("{item}: inertia {name}"), p);
            }
        }
        if let Some(t) = &self.tip {
            for (k, p) in t.point.iter().enumerate() {
                f(&format!("tip: point[{k}]"), p);
            }
            for (k, p) in t.force.iter().enumerate() {
                f(&format!("tip: force[{k}]"), p);
            }
        }
    }

    /// The numeric values of the symbols: `[values]` overridden by `overrides`.
    ///
    /// An override of a symbol the model does not use is an error (a typo would
    /// otherwise be silently ignored).
    pub fn symbol_values(
        &self,
        overrides: &BTreeMap<String, f64>,
    ) -> Result<BTreeMap<String, f64>, ModelError> {
        let used = self.symbols();
        let mut values = BTreeMap::new();
        for (k, p) in &self.values {
            if let Some(v) = p.constant() {
                values.insert(k.clone(), v);
            }
        }
        for (k, v) in overrides {
            if !used.contains(k) {
                return Err(ModelError::UnknownSymbol {
                    file: self.source.clone(),
                    symbol: k.clone(),
                    known: used.iter().cloned().collect::<Vec<_>>().join(", "),
                });
            }
            if !v.is_finite() {
                return Err(ModelError::Invalid {
                    file: self.source.clone(),
                    item: format!("value of {k}"),
                    rule: format!("must be a finite number (got {v})"),
                });
            }
            values.insert(k.clone(), *v);
        }
        Ok(values)
    }

    /// Resolves every parameter to `f64` (with `--set`-style `overrides`) and validates
    /// the physics (mass > 0, finite numbers, physical inertia).
    pub fn numeric(&self, overrides: &BTreeMap<String, f64>) -> Result<NumericModel, ModelError> {
        let values = self.symbol_values(overrides)?;
        let model = NumericModel::from_model(self, &values)?;
        validate::validate_numeric(self, &model)?;
        Ok(model)
    }
}
