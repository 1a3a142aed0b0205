//! From a robot file to the exact symbolic chain `ChainValues<Expr>`.

use std::collections::BTreeMap;

use nalgebra::{Matrix3, Vector3};

use super::DeriveError;
use crate::dynamics::{ChainValues, JointValues, LinkValues};
use crate::robot::{DhConvention, JointFrame, JointKind, Model, Param, inertia_tensor};
use crate::symbolic::{AngleBasis, Expr, PiMultiple};

/// How parameters become expressions.
pub struct Resolver<'a> {
    model: &'a Model,
    /// Substitute the `[values]` table (exact rationals from the decimals) first.
    numeric: bool,
    values: &'a BTreeMap<String, Param>,
}

impl<'a> Resolver<'a> {
    pub fn new(model: &'a Model, numeric: bool) -> Self {
        Resolver {
            model,
            numeric,
            values: &model.values,
        }
    }

    fn err(&self, item: &str, rule: String) -> DeriveError {
        DeriveError::Unsupported {
            file: self.model.source.clone(),
            item: item.to_owned(),
            rule,
        }
    }

    /// A parameter used as a length, mass or inertia: an exact rational or a symbol.
    pub fn scalar(&self, item: &str, p: &Param) -> Result<Expr, DeriveError> {
        match p {
            Param::Number { text, .. } => Expr::from_decimal_str(text)
                .map_err(|e| self.err(item, format!("number '{text}' is not exact: {e}"))),
            Param::Pi { .. } => Err(self.err(
                item,
                "a multiple of pi is only allowed as an angle (theta, alpha)".to_owned(),
            )),
            Param::Symbol { name, negated } => {
                let value = match (self.numeric, self.values.get(name)) {
                    (true, Some(v)) => self.scalar(&format!("{item} (value of {name})"), v)?,
                    (true, None) => {
                        return Err(self.err(
                            item,
                            format!(
                                "a numeric derivation needs a value for symbol '{name}' in [values]"
                            ),
                        ));
                    }
                    (false, _) => Expr::try_param(name)
                        .map_err(|e| self.err(item, format!("'{name}' cannot be a symbol: {e}")))?,
                };
                Ok(if *negated { -value } else { value })
            }
        }
    }

    /// A constant angle: an exact multiple of π (zero included).
    pub fn angle(&self, item: &str, p: &Param) -> Result<PiMultiple, DeriveError> {
        match p {
            Param::Pi { num, den } => Ok(PiMultiple::new(*num, *den)),
            Param::Number { value, .. } if *value == 0.0 => Ok(PiMultiple::zero()),
            Param::Number { text, .. } => Err(self.err(
                item,
                format!(
                    "the exact derivation needs constant angles as multiples of pi (e.g. \"pi/2\"), got {text}"
                ),
            )),
            Param::Symbol { name, negated } => match self.values.get(name) {
                Some(v @ Param::Pi { .. }) => {
                    let a = self.angle(item, v)?;
                    Ok(if *negated { a.neg() } else { a })
                }
                _ => Err(self.err(
                    item,
                    format!("angle '{name}' must be a multiple of pi for the exact derivation"),
                )),
            },
        }
    }
}

/// A robot file turned into exact values.
#[derive(Debug, Clone)]
pub struct SymbolicRobot {
    /// The chain: joint `i` (1-based) contributes `cos q_i`, `sin q_i` (revolute) or `q_i`
    /// (prismatic).
    pub chain: ChainValues<Expr>,
    /// Viscous friction on the link side per joint, `b_l + b_m n_r²` (course notes'
    /// pendulum; `n_r = 1` without a motor).
    pub damping: Vec<Option<Expr>>,
    /// A tip force: application point in the last link's frame and force in the base frame.
    pub tip: Option<(Vector3<Expr>, Vector3<Expr>)>,
    /// The gravity vector as the file writes it (its symbols kept even in a numeric
    /// derivation), for the page's setup; resolved here so that a failure is an error of
    /// the derivation, never a 0 on the page.
    pub gravity_written: Vector3<Expr>,
}

/// The blocks of consecutive revolute joints with parallel axes (a planar sub-chain):
/// the twist between their axes is zero. In the standard convention joint `i` turns
/// about `z_(i−1)` and row `i`'s α is the twist from `z_(i−1)` to `z_i`, so joints `i`,
/// `i + 1` are parallel when α_i = 0; in the modified convention joint `i` turns about
/// `z_i` and row `i`'s α is the twist from `z_(i−1)` to `z_i`, so joints `i − 1`, `i` are
/// parallel when α_i = 0. The blocks only choose the representation of the angles
/// ([`AngleBasis`]): any choice gives the same exact values, a good one keeps the angle
/// sums of planar sub-chains as single terms.
pub fn parallel_blocks(model: &Model, res: &Resolver) -> Vec<(u32, u32)> {
    let n = model.joints.len();
    let parallel_to_next = |k: usize| -> bool {
        // joints k and k + 1 (0-based)
        let row = match model.convention {
            DhConvention::Standard => k,
            DhConvention::Modified => k + 1,
        };
        let revolute = |j: usize| model.joints[j].kind == JointKind::Revolute;
        if !(revolute(k) && revolute(k + 1)) {
            return false;
        }
        match &model.joints[row].frame {
            JointFrame::Dh(r) => res
                .angle("alpha", &r.alpha)
                .is_ok_and(|a| num_traits::Zero::is_zero(a.ratio())),
            _ => false,
        }
    };
    let mut blocks = Vec::new();
    let mut k = 0;
    while k + 1 < n {
        if parallel_to_next(k) {
            let first = k;
            while k + 1 < n && parallel_to_next(k) {
                k += 1;
            }
            blocks.push((first as u32 + 1, k as u32 + 1));
        }
        k += 1;
    }
    blocks
}

/// The exact symbolic description of `model` (`numeric`: substitute `[values]` first).
///
/// Angles of planar sub-chains are kept as absolute angles ([`parallel_blocks`]), which
/// keeps the model of a long planar arm polynomial in size.
pub fn symbolic_robot(model: &Model, numeric: bool) -> Result<SymbolicRobot, DeriveError> {
    symbolic_robot_in(model, numeric, true)
}

/// [`symbolic_robot`], with `absolute_angles: false` keeping every angle in the default
/// basis of `cos q_i`, `sin q_i`.
pub fn symbolic_robot_in(
    model: &Model,
    numeric: bool,
    absolute_angles: bool,
) -> Result<SymbolicRobot, DeriveError> {
    let res = Resolver::new(model, numeric);
    let basis = if absolute_angles {
        AngleBasis::with_blocks(&parallel_blocks(model, &res))
            .unwrap_or_else(|_| AngleBasis::joint_angles())
    } else {
        AngleBasis::joint_angles()
    };
    let mut joints = Vec::with_capacity(model.joints.len());
    let mut motors = Vec::with_capacity(model.joints.len());
    let mut damping = Vec::with_capacity(model.joints.len());
    for (k, joint) in model.joints.iter().enumerate() {
        let i = k as u32 + 1;
        let item = format!("joint {i}");
        let JointFrame::Dh(row) = &joint.frame else {
            return Err(DeriveError::Unsupported {
                file: model.source.clone(),
                item,
                rule: "the symbolic derivation needs a DH table (URDF models are numeric only; use `dynbook eval`)".to_owned(),
            });
        };
        let alpha = res.angle(&format!("{item}: alpha"), &row.alpha)?;
        let cos_alpha = Expr::cos_const(&alpha).map_err(|e| res.err(&item, e.to_string()))?;
        let sin_alpha = Expr::sin_const(&alpha).map_err(|e| res.err(&item, e.to_string()))?;
        let a = res.scalar(&format!("{item}: a"), &row.a)?;
        let theta = res.angle(&format!("{item}: theta"), &row.theta);
        let (cos_theta, sin_theta, d) = match joint.kind {
            JointKind::Revolute => {
                let theta = theta?;
                let (c, s) = Expr::trig_angle_in(&basis, i, &theta)
                    .map_err(|e| res.err(&item, e.to_string()))?;
                (c, s, res.scalar(&format!("{item}: d"), &row.d)?)
            }
            JointKind::Prismatic => {
                let theta = theta?;
                let trig = |r: Result<Expr, _>| {
                    r.map_err(|e: crate::symbolic::SymbolicError| res.err(&item, e.to_string()))
                };
                (
                    trig(Expr::cos_const(&theta))?,
                    trig(Expr::sin_const(&theta))?,
                    Expr::q(i) + res.scalar(&format!("{item}: d"), &row.d)?,
                )
            }
        };
        joints.push(JointValues {
            kind: joint.kind,
            cos_theta,
            sin_theta,
            d,
            a,
            cos_alpha,
            sin_alpha,
        });
        let motor = match &joint.motor {
            Some(m) => Some((
                res.scalar(&format!("{item}: motor I_m"), &m.i_m)?,
                res.scalar(&format!("{item}: motor n_r"), &m.n_r)?,
            )),
            None => None,
        };
        damping.push(match &joint.friction {
            Some(f) => {
                let b_l = res.scalar(&format!("{item}: friction b_l"), &f.b_l)?;
                let b_m = res.scalar(&format!("{item}: friction b_m"), &f.b_m)?;
                Some(match &motor {
                    Some((_, n_r)) => b_l + b_m * n_r * n_r,
                    None => b_l + b_m,
                })
            }
            None => None,
        });
        motors.push(motor);
    }
    let mut links = Vec::with_capacity(model.links.len());
    for (k, link) in model.links.iter().enumerate() {
        let item = format!("link {}", k + 1);
        let mass = res.scalar(&format!("{item}: mass"), &link.mass)?;
        let com = Vector3::new(
            res.scalar(&format!("{item}: com"), &link.com[0])?,
            res.scalar(&format!("{item}: com"), &link.com[1])?,
            res.scalar(&format!("{item}: com"), &link.com[2])?,
        );
        let mut failure = None;
        let inertia = inertia_tensor(&link.inertia, mass.clone(), |p| {
            res.scalar(&format!("{item}: inertia"), p)
                .unwrap_or_else(|e| {
                    failure.get_or_insert(e);
                    Expr::zero()
                })
        });
        if let Some(e) = failure {
            return Err(e);
        }
        links.push(LinkValues { mass, com, inertia });
    }
    let gravity = Vector3::new(
        res.scalar("gravity", &model.gravity[0])?,
        res.scalar("gravity", &model.gravity[1])?,
        res.scalar("gravity", &model.gravity[2])?,
    );
    let written = Resolver::new(model, false);
    let gravity_written = Vector3::new(
        written.scalar("gravity", &model.gravity[0])?,
        written.scalar("gravity", &model.gravity[1])?,
        written.scalar("gravity", &model.gravity[2])?,
    );
    let tip = match &model.tip {
        Some(t) => {
            let v = |what: &str, p: &[Param; 3]| -> Result<Vector3<Expr>, DeriveError> {
                Ok(Vector3::new(
                    res.scalar(what, &p[0])?,
                    res.scalar(what, &p[1])?,
                    res.scalar(what, &p[2])?,
                ))
            };
            Some((v("tip: point", &t.point)?, v("tip: force", &t.force)?))
        }
        None => None,
    };
    Ok(SymbolicRobot {
        chain: ChainValues {
            convention: model.convention,
            joints,
            links,
            gravity,
            motors,
            base: Matrix3::from_fn(|i, j| match &model.base_rotation {
                Some(r) => Expr::int(r[i][j] as i64),
                None => Expr::int((i == j) as i64),
            }),
        },
        damping,
        tip,
        gravity_written,
    })
}
