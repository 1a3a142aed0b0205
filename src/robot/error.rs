//! Errors of loading and resolving robot models.

/// An error naming the file, the item (joint/link) and the rule that was broken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("{file}: cannot read: {message}")]
    Io { file: String, message: String },
    #[error("{file}: unknown robot format (expected a .toml or .urdf file)")]
    UnknownFormat { file: String },
    #[error("{file}: malformed TOML: {message}")]
    Toml { file: String, message: String },
    #[error("{file}: malformed URDF: {message}")]
    Urdf { file: String, message: String },
    #[error("{file}: {item}: {rule}")]
    Invalid {
        file: String,
        item: String,
        rule: String,
    },
    #[error(
        "{file}: {item}: symbol `{symbol}` has no value (add it to [values] or pass --set {symbol}=VALUE)"
    )]
    UnboundSymbol {
        file: String,
        item: String,
        symbol: String,
    },
    #[error("{file}: unknown symbol `{symbol}` in --set (the robot's symbols: {known})")]
    UnknownSymbol {
        file: String,
        symbol: String,
        known: String,
    },
}

impl ModelError {
    pub(crate) fn invalid(file: &str, item: impl Into<String>, rule: impl Into<String>) -> Self {
        ModelError::Invalid {
            file: file.to_string(),
            item: item.into(),
            rule: rule.into(),
        }
    }
}
