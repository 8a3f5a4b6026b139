//! Errors of the library.

use thiserror::Error;

/// Every error the library reports. Messages name the offending field and the reason.
#[derive(Debug, Error)]
pub enum Error {
    /// A case file or argument is invalid; `field` is the dotted path of the value.
    #[error("invalid `{field}`: {reason}")]
    Invalid {
        /// Dotted path of the offending value, e.g. `structure.airfoil_mass_kg`.
        field: String,
        /// Why it is invalid.
        reason: String,
    },
    /// The case file is not valid TOML or does not match the schema.
    #[error("case file: {0}")]
    Parse(String),
    /// A numerical procedure failed (no convergence, non-finite result).
    #[error("numerical failure: {0}")]
    Numerical(String),
}

impl Error {
    /// An [`Error::Invalid`] for `field`.
    pub fn invalid(field: &str, reason: impl Into<String>) -> Self {
        Error::Invalid {
            field: field.to_string(),
            reason: reason.into(),
        }
    }

    /// True if the error is the user's (bad input), as opposed to a numerical failure.
    pub fn is_user_error(&self) -> bool {
        matches!(self, Error::Invalid { .. } | Error::Parse(_))
    }
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, Error>;

/// `v` must be finite.
pub(crate) fn check_finite(field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be a finite number, got {v}"),
        ))
    }
}

/// `v` must be finite and > 0.
pub(crate) fn check_positive(field: &str, v: f64) -> Result<()> {
    check_finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(field, format!("must be > 0, got {v}")))
    }
}
