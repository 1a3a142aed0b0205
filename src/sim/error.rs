//! Errors of the simulation module.

/// A simulation, trajectory or file error; every message names the option or file and
/// the rule that was broken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A numeric option outside its domain (`--dt`, `--t`, a gain, a vector length, ...).
    #[error("{option}: {rule} (got {value})")]
    InvalidOption {
        option: String,
        rule: String,
        value: String,
    },
    /// A malformed CSV file.
    #[error("{file}: line {line}: {rule}")]
    Csv {
        file: String,
        line: usize,
        rule: String,
    },
    /// The plant could not evaluate its dynamics (e.g. M(q) not positive definite).
    #[error("at t = {t} s: {message}")]
    Plant { t: f64, message: String },
    /// The state left the finite numbers (the motion diverged).
    #[error(
        "the simulation diverged at t = {t} s (the state blew up, as an explicit integrator does on a stiff model; try a smaller --dt)"
    )]
    Diverged { t: f64 },
    /// Drawing a chart failed.
    #[error("plot '{title}': {message}")]
    Plot { title: String, message: String },
}

impl SimError {
    pub(crate) fn option(option: &str, rule: &str, value: impl std::fmt::Display) -> SimError {
        SimError::InvalidOption {
            option: option.to_owned(),
            rule: rule.to_owned(),
            value: value.to_string(),
        }
    }
}
