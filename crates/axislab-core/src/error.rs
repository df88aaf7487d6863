//! The one error type of the core, and helpers to build it.

/// Every way a core call can refuse its input.
///
/// Simulation outcomes (a feed hold that timed out, a loop that diverged) are not errors: they are a
/// [`crate::machine::Status`] carried by the run, so that the data up to that point is kept.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An input value outside its domain. `name` is the quantity (with the axis where there is one).
    #[error("{name} = {value}: expected {expected}")]
    InvalidInput {
        /// The quantity, e.g. `axis 1 inertia`.
        name: String,
        /// The offending value as text.
        value: String,
        /// What would have been accepted.
        expected: String,
    },
}

/// Result type of the core.
pub type Result<T> = std::result::Result<T, Error>;

/// Build an [`Error::InvalidInput`].
pub fn invalid(name: impl Into<String>, value: impl std::fmt::Display, expected: impl Into<String>) -> Error {
    Error::InvalidInput { name: name.into(), value: value.to_string(), expected: expected.into() }
}

/// Return an [`Error::InvalidInput`] unless `cond` holds.
#[macro_export]
macro_rules! ensure {
    ($cond:expr, $name:expr, $value:expr, $expected:expr) => {
        if !$cond {
            return Err($crate::error::invalid($name, $value, $expected));
        }
    };
}

/// Check that `x` is finite and strictly positive.
pub fn positive(name: &str, x: f64) -> Result<()> {
    ensure!(x.is_finite() && x > 0.0, name, x, "a finite number > 0");
    Ok(())
}

/// Check that `x` is finite and not negative.
pub fn non_negative(name: &str, x: f64) -> Result<()> {
    ensure!(x.is_finite() && x >= 0.0, name, x, "a finite number >= 0");
    Ok(())
}

/// Check that `x` is finite.
pub fn finite(name: &str, x: f64) -> Result<()> {
    ensure!(x.is_finite(), name, x, "a finite number");
    Ok(())
}
