//! The one parser of comma-separated number lists (`1.5,-0.2,3`), shared by the CLI
//! flags and the book directives; callers add the field's name in their own form.

/// Why a comma-separated list is not a list of finite numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NumberListError {
    /// The text is empty or blank.
    #[error("no values given")]
    Empty,
    /// An entry does not parse as a number.
    #[error("`{entry}` is not a number")]
    NotANumber {
        /// The entry, trimmed.
        entry: String,
    },
    /// An entry is NaN or infinite.
    #[error("`{entry}` is not a finite number")]
    NotFinite {
        /// The entry, trimmed.
        entry: String,
    },
}

/// Parses `text` as comma-separated finite numbers (blanks around entries allowed),
/// in order; any count ≥ 1. The length rule belongs to the caller.
pub fn parse_numbers(text: &str) -> Result<Vec<f64>, NumberListError> {
    if text.trim().is_empty() {
        return Err(NumberListError::Empty);
    }
    text.split(',')
        .map(|entry| {
            let entry = entry.trim();
            match entry.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(NumberListError::NotFinite {
                    entry: entry.to_owned(),
                }),
                Err(_) => Err(NumberListError::NotANumber {
                    entry: entry.to_owned(),
                }),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_names_the_bad_entry() {
        assert_eq!(parse_numbers(" 1, -2.5 ,3e-1"), Ok(vec![1.0, -2.5, 0.3]));
        assert_eq!(parse_numbers(" "), Err(NumberListError::Empty));
        assert_eq!(
            parse_numbers("1,abc").unwrap_err().to_string(),
            "`abc` is not a number"
        );
        assert_eq!(
            parse_numbers("NaN").unwrap_err().to_string(),
            "`NaN` is not a finite number"
        );
        assert!(parse_numbers("1,,2").is_err());
    }
}
