//! Allocation budgets: every core call that preallocates an output sized by its input checks the size
//! first and refuses, naming the size it would need, anything over its budget, so that a huge count or a
//! tiny period gives an [`crate::Error`] instead of an aborted process.
//!
//! | output                                              | budget              |
//! |-----------------------------------------------------|---------------------|
//! | a sampled profile, a shaped or interpolated reference | [`MAX_SAMPLES`] per array |
//! | a simulated run (machine, sampled loop, actuator)   | [`MAX_RUN_VALUES`] recorded values, all series |
//! | substeps per sample of any simulation               | [`MAX_SUBSTEPS`]    |
//! | order of a discrete plant or filter                 | [`MAX_ORDER`]       |

use crate::error::{invalid, Result};

/// Most samples one output array of a profile, a shaped reference or an interpolated slave reference may
/// have (10⁸: 800 MB per `f64` array).
pub const MAX_SAMPLES: usize = 100_000_000;

/// Most values (rows × recorded columns, every series of the run counted) that one simulated run may
/// preallocate or grow to: 2·10⁸, at most 1.6 GB were every value an `f64`.
///
/// Sized for an hour-long part program, the longest a contouring run is expected to be (issue 12): three
/// axes at ΔT = 0.5 ms record 7.2·10⁶ rows × 18 columns = 1.3·10⁸ values (1.0 GB, since the reference
/// index and the state line take 4 and 1 bytes), which leaves half as much again for feed holds and
/// settling. A budget ten times larger would let a mistyped period ask for tens of GB, which the
/// operating system grants and then kills the process for, with no message naming the cause.
pub const MAX_RUN_VALUES: usize = 200_000_000;

/// Most integration or plant substeps per controller sample, in every simulation (the plant's step is the
/// period divided by this count, and a step costs time even when it records nothing).
pub const MAX_SUBSTEPS: usize = 100_000;

/// Highest order (states of a discrete plant, coefficients of a discrete filter) the core steps: each
/// sample costs `order²` operations.
pub const MAX_ORDER: usize = 1_000;

/// Refuse more than [`MAX_SUBSTEPS`] substeps per sample (and none).
pub fn check_substeps(name: &str, substeps: usize) -> Result<()> {
    if (1..=MAX_SUBSTEPS).contains(&substeps) {
        return Ok(());
    }
    Err(invalid(name, substeps, format!("an integer in 1..={MAX_SUBSTEPS} (axislab_core::budget::MAX_SUBSTEPS)")))
}

/// Refuse an order above [`MAX_ORDER`].
pub fn check_order(name: &str, order: usize) -> Result<()> {
    if order <= MAX_ORDER {
        return Ok(());
    }
    Err(invalid(name, order, format!("at most {MAX_ORDER} (axislab_core::budget::MAX_ORDER)")))
}

/// A size as text: the whole number when it is one below 10¹⁵, else three significant digits.
pub fn size_text(x: f64) -> String {
    if (0.0..1e15).contains(&x) && x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.3e}")
    }
}

/// Refuse a run whose recorded series would hold more than [`MAX_RUN_VALUES`] values.
///
/// `name` is the quantity to name (the run or the argument that sets its size), `needed` the number of
/// values (as `f64`, so that a size beyond `usize` is still named) and `how` how it is counted, e.g.
/// `"2001 rows x 15 columns"`. NaN counts as too large.
pub fn check_run(name: &str, needed: f64, how: &str) -> Result<()> {
    if needed <= MAX_RUN_VALUES as f64 {
        return Ok(());
    }
    Err(invalid(
        name,
        format!("{how} = {} values", size_text(needed)),
        format!("a run of at most {MAX_RUN_VALUES} recorded values (axislab_core::budget::MAX_RUN_VALUES)"),
    ))
}

/// Refuse an output array of more than [`MAX_SAMPLES`] samples; `how` says how `needed` is counted.
pub fn check_samples(name: &str, needed: f64, how: &str) -> Result<()> {
    if needed <= MAX_SAMPLES as f64 {
        return Ok(());
    }
    Err(invalid(
        name,
        format!("{how} = {} samples", size_text(needed)),
        format!("at most {MAX_SAMPLES} samples per array (axislab_core::budget::MAX_SAMPLES)"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_named() {
        assert_eq!(size_text(15.0), "15");
        assert_eq!(size_text(2.5e20), "2.500e20");
        assert_eq!(size_text(f64::INFINITY), "inf");
        assert!(check_run("run", MAX_RUN_VALUES as f64, "n").is_ok());
        let e = check_run("run", 1e12, "1e6 rows x 1e6 columns").unwrap_err();
        assert_eq!(e.value(), "1e6 rows x 1e6 columns = 1000000000000 values");
        assert!(e.expected().contains("200000000"));
        assert!(check_run("run", f64::NAN, "n").is_err());
        assert!(check_samples("samples", MAX_SAMPLES as f64 + 1.0, "n").is_err());
    }
}
