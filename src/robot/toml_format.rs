//! The TOML robot format (documented in `book/src/robot-format.md`).

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Value;

use super::Axis;
use super::{
    DhConvention, DhRow, Friction, InertiaSpec, Joint, JointFrame, JointKind, Link, Model,
    ModelError, Motor, Param, TipForce,
};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: String,
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    #[serde(default)]
    dh: Option<String>,
    #[serde(default)]
    gravity: Option<Vec<Value>>,
    #[serde(default)]
    values: BTreeMap<String, Value>,
    #[serde(default)]
    joints: Vec<RawJoint>,
    #[serde(default)]
    links: Vec<RawLink>,
    #[serde(default)]
    tip: Option<RawTip>,
    #[serde(default)]
    base_rotation: Option<Vec<Vec<Value>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    #[serde(default)]
    name: Option<String>,
    kind: String,
    #[serde(default)]
    a: Option<Value>,
    #[serde(default)]
    alpha: Option<Value>,
    #[serde(default)]
    d: Option<Value>,
    #[serde(default)]
    theta: Option<Value>,
    #[serde(default)]
    motor: Option<RawMotor>,
    #[serde(default)]
    friction: Option<RawFriction>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotor {
    #[serde(rename = "I_m")]
    i_m: Value,
    n_r: Value,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFriction {
    #[serde(default)]
    b_l: Option<Value>,
    #[serde(default)]
    b_m: Option<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    #[serde(default)]
    name: Option<String>,
    mass: Value,
    #[serde(default)]
    com: Option<Vec<Value>>,
    inertia: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTip {
    point: Vec<Value>,
    force: Vec<Value>,
}

/// `line L, column C: MESSAGE` for a TOML error in `text` (line and column 1-based,
/// the column in characters; the message's first line only), or just the message when
/// the error has no position.
pub(crate) fn toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().lines().next().unwrap_or("").trim();
    match e.span() {
        Some(span) => {
            let mut start = span.start.min(text.len());
            while !text.is_char_boundary(start) {
                start -= 1;
            }
            let before = &text[..start];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
            format!("line {line}, column {column}: {msg}")
        }
        None => msg.to_owned(),
    }
}

fn param(file: &str, item: &str, v: &Value) -> Result<Param, ModelError> {
    match v {
        Value::Integer(i) => Ok(Param::Number {
            value: *i as f64,
            text: i.to_string(),
        }),
        Value::Float(f) if f.is_finite() => Ok(Param::number(*f)),
        Value::Float(f) => Err(ModelError::invalid(
            file,
            item,
            format!("must be finite (got {f})"),
        )),
        Value::String(s) => Param::parse(s).map_err(|e| ModelError::invalid(file, item, e)),
        other => Err(ModelError::invalid(
            file,
            item,
            format!(
                "must be a number, a symbol or a pi constant (got {})",
                other.type_str()
            ),
        )),
    }
}

fn opt_param(file: &str, item: &str, v: &Option<Value>) -> Result<Param, ModelError> {
    match v {
        Some(v) => param(file, item, v),
        None => Ok(Param::zero()),
    }
}

fn vec3(file: &str, item: &str, v: &[Value]) -> Result<[Param; 3], ModelError> {
    if v.len() != 3 {
        return Err(ModelError::invalid(
            file,
            item,
            format!("must have 3 entries (got {})", v.len()),
        ));
    }
    Ok([
        param(file, &format!("{item}[0]"), &v[0])?,
        param(file, &format!("{item}[1]"), &v[1])?,
        param(file, &format!("{item}[2]"), &v[2])?,
    ])
}

fn inertia(file: &str, item: &str, t: &toml::Table) -> Result<InertiaSpec, ModelError> {
    let get = |key: &str| -> Result<Param, ModelError> {
        match t.get(key) {
            Some(v) => param(file, &format!("{item}: inertia {key}"), v),
            None => Err(ModelError::invalid(
                file,
                format!("{item}: inertia"),
                format!("missing `{key}`"),
            )),
        }
    };
    let axis = |default: Axis| -> Result<Axis, ModelError> {
        match t.get("axis") {
            None => Ok(default),
            Some(Value::String(s)) => Axis::parse(s).ok_or_else(|| {
                ModelError::invalid(
                    file,
                    format!("{item}: inertia axis"),
                    format!("must be \"x\", \"y\" or \"z\" (got \"{s}\")"),
                )
            }),
            Some(_) => Err(ModelError::invalid(
                file,
                format!("{item}: inertia axis"),
                "must be \"x\", \"y\" or \"z\"",
            )),
        }
    };
    let allowed: &[&str] = match t.get("shape") {
        None => &["xx", "yy", "zz", "xy", "xz", "yz"],
        Some(Value::String(s)) => match s.as_str() {
            "point" => &["shape"],
            "rod" => &["shape", "length", "axis"],
            "box" => &["shape", "x", "y", "z"],
            "cylinder" => &["shape", "radius", "length", "axis"],
            "sphere" => &["shape", "radius"],
            other => {
                return Err(ModelError::invalid(
                    file,
                    format!("{item}: inertia shape"),
                    format!("unknown shape \"{other}\" (known: point, rod, box, cylinder, sphere)"),
                ));
            }
        },
        Some(_) => {
            return Err(ModelError::invalid(
                file,
                format!("{item}: inertia shape"),
                "must be a string",
            ));
        }
    };
    if let Some(k) = t.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(ModelError::invalid(
            file,
            format!("{item}: inertia"),
            format!("unknown key `{k}` (allowed here: {})", allowed.join(", ")),
        ));
    }
    let spec = match t.get("shape").and_then(|v| v.as_str()) {
        None => {
            let off = |key: &str| -> Result<Param, ModelError> {
                match t.get(key) {
                    Some(v) => param(file, &format!("{item}: inertia {key}"), v),
                    None => Ok(Param::zero()),
                }
            };
            InertiaSpec::Components([
                get("xx")?,
                get("yy")?,
                get("zz")?,
                off("xy")?,
                off("xz")?,
                off("yz")?,
            ])
        }
        Some("point") => InertiaSpec::Point,
        Some("rod") => InertiaSpec::Rod {
            length: get("length")?,
            axis: axis(Axis::X)?,
        },
        Some("box") => InertiaSpec::Cuboid {
            x: get("x")?,
            y: get("y")?,
            z: get("z")?,
        },
        Some("cylinder") => InertiaSpec::Cylinder {
            radius: get("radius")?,
            length: get("length")?,
            axis: axis(Axis::Z)?,
        },
        Some(_) => InertiaSpec::Sphere {
            radius: get("radius")?,
        },
    };
    Ok(spec)
}

/// Parses the TOML text into a [`Model`] (structure only; [`super::validate`] checks physics).
pub(crate) fn parse(text: &str, file: &str) -> Result<Model, ModelError> {
    let raw: RawRobot = toml::from_str(text).map_err(|e| {
        let message = toml_error(text, &e);
        if text.parse::<toml::Table>().is_ok() {
            // Well-formed TOML: an unknown field, a missing one or a wrong type.
            let (item, rule) = message.split_once(": ").unwrap_or(("file", &message));
            ModelError::invalid(file, item, rule)
        } else {
            ModelError::Toml {
                file: file.to_string(),
                message,
            }
        }
    })?;
    let convention = match raw.dh.as_deref() {
        None | Some("standard") => DhConvention::Standard,
        Some("modified") => DhConvention::Modified,
        Some(other) => {
            return Err(ModelError::invalid(
                file,
                "dh",
                format!("must be \"standard\" or \"modified\" (got \"{other}\")"),
            ));
        }
    };
    let gravity = match &raw.gravity {
        Some(g) => vec3(file, "gravity", g)?,
        None => [Param::zero(), Param::zero(), Param::number(-9.81)],
    };
    let mut values = BTreeMap::new();
    for (k, v) in &raw.values {
        let item = format!("values: {k}");
        let p = param(file, &item, v)?;
        if p.symbol_name().is_some() {
            return Err(ModelError::invalid(
                file,
                item,
                "must be a number or a pi constant, not a symbol",
            ));
        }
        if Param::parse(k)
            .ok()
            .and_then(|p| p.symbol_name().map(str::to_string))
            .as_deref()
            != Some(k.as_str())
        {
            return Err(ModelError::invalid(
                file,
                item,
                "is not a valid symbol name (letters, digits, _; starting with a letter)",
            ));
        }
        values.insert(k.clone(), p);
    }
    let mut joints = Vec::new();
    for (i, j) in raw.joints.iter().enumerate() {
        let item = format!("joint {}", i + 1);
        let kind = match j.kind.as_str() {
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            other => {
                return Err(ModelError::invalid(
                    file,
                    format!("{item}: kind"),
                    format!("must be \"revolute\" or \"prismatic\" (got \"{other}\")"),
                ));
            }
        };
        let row = DhRow {
            a: opt_param(file, &format!("{item}: a"), &j.a)?,
            alpha: opt_param(file, &format!("{item}: alpha"), &j.alpha)?,
            d: opt_param(file, &format!("{item}: d"), &j.d)?,
            theta: opt_param(file, &format!("{item}: theta"), &j.theta)?,
        };
        let motor = match &j.motor {
            Some(m) => Some(Motor {
                i_m: param(file, &format!("{item}: motor I_m"), &m.i_m)?,
                n_r: param(file, &format!("{item}: motor n_r"), &m.n_r)?,
            }),
            None => None,
        };
        let friction = match &j.friction {
            Some(f) => {
                if f.b_m.is_some() && motor.is_none() {
                    return Err(ModelError::invalid(
                        file,
                        format!("{item}: friction b_m"),
                        "motor-side friction needs a motor (add motor = { I_m = ..., n_r = ... })",
                    ));
                }
                Some(Friction {
                    b_l: opt_param(file, &format!("{item}: friction b_l"), &f.b_l)?,
                    b_m: opt_param(file, &format!("{item}: friction b_m"), &f.b_m)?,
                })
            }
            None => None,
        };
        joints.push(Joint {
            name: j.name.clone().unwrap_or_else(|| format!("q{}", i + 1)),
            kind,
            frame: JointFrame::Dh(row),
            motor,
            friction,
        });
    }
    let mut links = Vec::new();
    for (i, l) in raw.links.iter().enumerate() {
        let item = format!("link {}", i + 1);
        let com = match &l.com {
            Some(c) => vec3(file, &format!("{item}: com"), c)?,
            None => [Param::zero(), Param::zero(), Param::zero()],
        };
        links.push(Link {
            name: l.name.clone().unwrap_or_else(|| format!("link{}", i + 1)),
            mass: param(file, &format!("{item}: mass"), &l.mass)?,
            com,
            inertia: inertia(file, &item, &l.inertia)?,
        });
    }
    let tip = match &raw.tip {
        Some(t) => Some(TipForce {
            point: vec3(file, "tip: point", &t.point)?,
            force: vec3(file, "tip: force", &t.force)?,
        }),
        None => None,
    };
    let base_rotation = match &raw.base_rotation {
        Some(rows) => Some(base_rotation(file, rows)?),
        None => None,
    };
    Ok(Model {
        name: raw.name,
        source: file.to_string(),
        convention,
        gravity,
        joints,
        links,
        tip,
        base_rotation,
        values,
    })
}

/// `base_rotation`: the rows of `^W R_0`, a signed permutation matrix (entries −1, 0, 1, one
/// non-zero per row and column) with determinant +1, so that it is exactly a rotation and
/// the exact derivation stays free of irrational constants.
fn base_rotation(file: &str, rows: &[Vec<Value>]) -> Result<[[i8; 3]; 3], ModelError> {
    let item = "base_rotation";
    let shape = || {
        ModelError::invalid(
            file,
            item,
            "must be three rows of three integers -1, 0 or 1 (the rows of the rotation from frame 0 to the world frame)",
        )
    };
    if rows.len() != 3 || rows.iter().any(|r| r.len() != 3) {
        return Err(shape());
    }
    let mut r = [[0i8; 3]; 3];
    for (i, row) in rows.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            r[i][j] = match v {
                Value::Integer(x) if (-1..=1).contains(x) => *x as i8,
                _ => return Err(shape()),
            };
        }
    }
    let ones_per_row = r
        .iter()
        .all(|row| row.iter().filter(|x| **x != 0).count() == 1);
    let ones_per_col = (0..3).all(|j| r.iter().filter(|row| row[j] != 0).count() == 1);
    if !ones_per_row || !ones_per_col {
        return Err(ModelError::invalid(
            file,
            item,
            "must have exactly one non-zero entry in every row and every column (each axis of frame 0 along one world axis)",
        ));
    }
    let det = |m: &[[i8; 3]; 3]| -> i32 {
        let m = |i: usize, j: usize| m[i][j] as i32;
        m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
            - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
            + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
    };
    if det(&r) != 1 {
        return Err(ModelError::invalid(
            file,
            item,
            "has determinant -1, a reflection: flip the sign of one row to make it a rotation",
        ));
    }
    Ok(r)
}
