//! Errors of the design layer: each names the input field it concerns.

use l1sd_lti::LtiError;
use thiserror::Error;

/// A design input that cannot be used, or a numerical failure while designing.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DesignError {
    /// An input field is invalid (the message says why).
    #[error("{field}: {reason}")]
    Invalid {
        /// The scenario field or table, e.g. `[desired]` or `controller.ts`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An LTI computation failed in the named step.
    #[error("{step}: {source}")]
    Lti {
        /// The design step, e.g. `O(s) = C(s)M⁻¹(s)C_m(sI − A_m)⁻¹ (3.7)`.
        step: String,
        /// The underlying error.
        source: LtiError,
    },
}

impl DesignError {
    /// Shorthand for [`DesignError::Invalid`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        DesignError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Attaches a step name to LTI errors.
pub trait Context<T> {
    /// Wraps an error with the design step in which it occurred.
    fn step(self, step: &str) -> Result<T, DesignError>;
}

impl<T> Context<T> for Result<T, LtiError> {
    fn step(self, step: &str) -> Result<T, DesignError> {
        self.map_err(|source| DesignError::Lti {
            step: step.into(),
            source,
        })
    }
}
