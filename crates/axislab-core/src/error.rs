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

impl Error {
    /// The quantity refused (the Python exception's `key`), e.g. `axis 1 inertia` or `reference[3, 0]`.
    pub fn key(&self) -> &str {
        match self {
            Error::InvalidInput { name, .. } => name,
        }
    }

    /// The refused value as text (the Python exception's `value`).
    pub fn value(&self) -> &str {
        match self {
            Error::InvalidInput { value, .. } => value,
        }
    }

    /// What would have been accepted (the Python exception's `expected`).
    pub fn expected(&self) -> &str {
        match self {
            Error::InvalidInput { expected, .. } => expected,
        }
    }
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

/// Check that every value is finite; the error names `name[i]` for the first that is not.
pub fn all_finite(name: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(invalid(format!("{name}[{i}]"), values[i], "a finite number")),
    }
}

/// Check that every value of a row-major array with `columns` columns is finite; the error names
/// `name[row, column]` for the first that is not.
pub fn all_finite_rows(name: &str, values: &[f64], columns: usize) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => {
            let (r, c) = match i.checked_div(columns) {
                Some(r) => (r, i % columns),
                None => (i, 0),
            };
            Err(invalid(format!("{name}[{r}, {c}]"), values[i], "a finite number"))
        }
    }
}

/// Check a count against `min`; `what` says what is counted (`"samples"`), for the message.
pub fn at_least(name: &str, count: usize, min: usize, what: &str) -> Result<()> {
    ensure!(count >= min, name, format!("{count} {what}"), format!("at least {min}"));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_bad_value_is_named_with_its_index() {
        let e = all_finite("master", &[0.0, 1.0, f64::NAN, f64::INFINITY]).unwrap_err();
        assert_eq!((e.key(), e.value(), e.expected()), ("master[2]", "NaN", "a finite number"));
        assert_eq!(e.to_string(), "master[2] = NaN: expected a finite number");
        let e = all_finite_rows("reference", &[0.0, 1.0, 2.0, f64::NEG_INFINITY], 2).unwrap_err();
        assert_eq!(e.key(), "reference[1, 1]");
        assert!(all_finite("x", &[]).is_ok() && all_finite_rows("x", &[1.0], 1).is_ok());
        assert_eq!(at_least("reference", 0, 1, "samples").unwrap_err().to_string(), "reference = 0 samples: expected at least 1");
    }
}
