//! Errors of the simulation module.

/// A simulation, trajectory or file error; every message names the field or file and
/// the rule that was broken. Fields are named as in the library (`dt`, `q0`); the CLI
/// shows them as flags (`--dt`) and the book as directive keys (`dt=`), see
/// [`SimError::with_field_form`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A field outside its domain (`dt`, `t`, a gain, a vector length, ...).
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
        "the simulation diverged at t = {t} s (the state blew up, as an explicit integrator does on a stiff model; try a smaller step dt)"
    )]
    Diverged { t: f64 },
    /// Drawing a chart failed.
    #[error("plot '{title}': {message}")]
    Plot { title: String, message: String },
}

impl SimError {
    /// The same error with the field name of [`SimError::InvalidOption`] written by
    /// `form` (e.g. `|f| format!("--{f}")` for the CLI, `|f| format!("{f}=")` for the
    /// book); other errors are unchanged.
    pub fn with_field_form(self, form: impl Fn(&str) -> String) -> SimError {
        match self {
            SimError::InvalidOption {
                option,
                rule,
                value,
            } => SimError::InvalidOption {
                option: form(&option),
                rule,
                value,
            },
            other => other,
        }
    }

    pub(crate) fn option(option: &str, rule: &str, value: impl std::fmt::Display) -> SimError {
        SimError::InvalidOption {
            option: option.to_owned(),
            rule: rule.to_owned(),
            value: value.to_string(),
        }
    }
}
