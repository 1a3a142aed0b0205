//! Physical validation of robot models.

use std::collections::BTreeMap;

use super::{InertiaSpec, Model, ModelError, NumericModel};
use crate::rigid_body::validate_inertia;

/// Structure checks, then (when every symbol has a value) the numeric checks, so a bad
/// number in a file is reported when the file is loaded.
pub(crate) fn validate_model(model: &Model) -> Result<(), ModelError> {
    let file = &model.source;
    if model.joints.len() > super::MAX_DOF {
        return Err(ModelError::invalid(
            file,
            "joints",
            format!(
                "{} joints, more than the {} a robot may have",
                model.joints.len(),
                super::MAX_DOF
            ),
        ));
    }
    if model.joints.is_empty() {
        return Err(ModelError::invalid(
            file,
            "joints",
            "a robot needs at least one joint",
        ));
    }
    if model.links.len() != model.joints.len() {
        return Err(ModelError::invalid(
            file,
            "links",
            format!(
                "need one link per joint ({} joints, {} links)",
                model.joints.len(),
                model.links.len()
            ),
        ));
    }
    check_names(model)?;
    if model.symbols().iter().all(|s| model.values.contains_key(s)) {
        model.numeric(&BTreeMap::new())?;
    }
    Ok(())
}

/// What a parameter name looks like on a page: its LaTeX without braces and `\mathrm`
/// (`I_c2zz` → `I_c2,zz`, `m_1` and `m1` → `m_1`).
fn printed(name: &str) -> String {
    crate::symbolic::param_latex(name)
        .replace("\\mathrm", "")
        .replace(['{', '}'], "")
}

/// The page's shorthand a printed name would be mistaken for: `c_2` (cos q_2), `s_12`
/// (sin(q_1 + q_2)) or a joint variable `q_3`.
fn shorthand(printed: &str) -> Option<&'static str> {
    let (base, sub) = printed.split_once('_')?;
    if sub.is_empty() || !sub.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    match base {
        "c" => Some("cos"),
        "s" => Some("sin"),
        "q" => Some("joint variable"),
        _ => None,
    }
}

/// Parameter names must print unambiguously: not like the trigonometric shorthand of
/// the pages (`c2` would read as cos q_2), and no two alike (`m1` and `m_1` both print
/// as m_1). Both are refused when the file is read, naming the parameters.
fn check_names(model: &Model) -> Result<(), ModelError> {
    let file = &model.source;
    let mut seen: BTreeMap<String, String> = BTreeMap::new();
    for name in model.symbols() {
        let shown = printed(&name);
        if let Some(what) = shorthand(&shown) {
            let joints = &shown[2..];
            let meaning = match what {
                "joint variable" => format!("the joint variable q_{joints}"),
                f => {
                    let angles: Vec<String> = joints.chars().map(|d| format!("q_{d}")).collect();
                    format!("the pages' shorthand for {f}({})", angles.join(" + "))
                }
            };
            return Err(ModelError::invalid(
                file,
                format!("parameter `{name}`"),
                format!("prints as {shown}, {meaning}; choose another name (e.g. `{name}x`)"),
            ));
        }
        if let Some(other) = seen.get(&shown) {
            return Err(ModelError::invalid(
                file,
                format!("parameters `{other}` and `{name}`"),
                format!("both print as {shown}; rename one of them"),
            ));
        }
        seen.insert(shown, name);
    }
    Ok(())
}

/// Checks masses, inertias, motors and friction of a resolved model.
pub(crate) fn validate_numeric(model: &Model, num: &NumericModel) -> Result<(), ModelError> {
    let file = &model.source;
    for (i, (link, l)) in model.links.iter().zip(&num.links).enumerate() {
        // Named as the file names it: URDF links by name, TOML links by number.
        let item = if file.to_ascii_lowercase().ends_with(".urdf") && !link.name.is_empty() {
            format!("link {}", link.name)
        } else {
            format!("link {}", i + 1)
        };
        if !(l.mass > 0.0) {
            return Err(ModelError::invalid(
                file,
                item,
                format!("mass must be > 0 (got {})", l.mass),
            ));
        }
        if l.com.iter().any(|v| !v.is_finite()) || l.inertia.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::invalid(
                file,
                item,
                "CoM and inertia must be finite numbers",
            ));
        }
        let dimensions = match &link.inertia {
            InertiaSpec::Components(_) => vec![],
            spec => super::shapes::params(spec),
        };
        for (name, p) in dimensions {
            let v = p
                .resolve(&num.values)
                .expect("resolved when the numeric model was built");
            if !(v > 0.0) {
                return Err(ModelError::invalid(
                    file,
                    format!("{item}: inertia {name}"),
                    format!("must be > 0 (got {v})"),
                ));
            }
        }
        // A point mass and a thin rod are idealisations with a (semi-)definite zero
        // moment; every other inertia must pass the one physical test of `rigid_body`.
        if !matches!(link.inertia, InertiaSpec::Point | InertiaSpec::Rod { .. }) {
            validate_inertia(&l.inertia)
                .map_err(|e| ModelError::invalid(file, item.as_str(), e.to_string()))?;
        }
    }
    for (i, j) in num.joints.iter().enumerate() {
        let item = format!("joint {}", i + 1);
        if let Some((i_m, n_r)) = j.motor {
            if !(i_m >= 0.0) {
                return Err(ModelError::invalid(
                    file,
                    format!("{item}: motor I_m"),
                    format!("must be >= 0 (got {i_m})"),
                ));
            }
            if !(n_r != 0.0 && n_r.is_finite()) {
                return Err(ModelError::invalid(
                    file,
                    format!("{item}: motor n_r"),
                    format!("must be non-zero (got {n_r})"),
                ));
            }
        }
        if let Some((b_l, b_m)) = j.friction_coefficients
            && (!(b_l >= 0.0) || !(b_m >= 0.0))
        {
            return Err(ModelError::invalid(
                file,
                format!("{item}: friction"),
                format!("b_l and b_m must be >= 0 (got {b_l}, {b_m})"),
            ));
        }
        if !j.is_finite() {
            return Err(ModelError::invalid(
                file,
                item,
                "joint parameters must be finite numbers",
            ));
        }
    }
    if num.gravity.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::invalid(
            file,
            "gravity",
            "must be finite numbers",
        ));
    }
    if num.gravity.iter().map(|v| v * v).sum::<f64>().sqrt() > super::MAX_GRAVITY {
        return Err(ModelError::invalid(
            file,
            "gravity",
            "must have a magnitude of at most 1000 m/s^2 (about 100 g)",
        ));
    }
    Ok(())
}
