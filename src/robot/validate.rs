//! Physical validation of robot models.

use std::collections::BTreeMap;

use super::{InertiaSpec, Model, ModelError, NumericModel};
use crate::rigid_body::validate_inertia;

/// Structure checks, then (when every symbol has a value) the numeric checks, so a bad
/// number in a file is reported when the file is loaded.
pub(crate) fn validate_model(model: &Model) -> Result<(), ModelError> {
    let file = &model.source;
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
    if model.symbols().iter().all(|s| model.values.contains_key(s)) {
        model.numeric(&BTreeMap::new())?;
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
