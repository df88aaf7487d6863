//! The slave references a machine run reads, and their checks: one [`SlaveReference`] per axis (the
//! Rust API), or every axis's samples borrowed as the rows of a `(samples, axes)` array ([`References`],
//! what the Python binding hands over without copying). Both are checked alike, with the same messages.

use super::{AxisConfig, MachineConfig};
use crate::budget;
use crate::ensure;
use crate::error::{invalid, non_negative, positive, Result};
use crate::interp::SlaveReference;

/// The slave references of every axis, borrowed as a `(samples, axes)` array gives them: row-major,
/// `position[sample * n_axes + axis]` (one row is one instant of the machine, read together).
#[derive(Debug, Clone, Copy)]
pub struct References<'a> {
    /// Number of axes (columns).
    pub n_axes: usize,
    /// Reference position [BLU], samples × axes.
    pub position: &'a [f64],
    /// Expected velocity [BLU/s], samples × axes.
    pub velocity: &'a [f64],
}

impl References<'_> {
    /// Number of reference samples (rows).
    pub fn len(&self) -> usize {
        self.position.len().checked_div(self.n_axes).unwrap_or(0)
    }
    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The settings and the axis count, checked before any reference is read.
fn validate_settings(axes: &[AxisConfig], cfg: &MachineConfig) -> Result<()> {
    positive("slave period", cfg.slave_period)?;
    budget::check_substeps("integration substeps", cfg.substeps)?;
    positive("hold timeout", cfg.hold_timeout)?;
    non_negative("settle time", cfg.settle_time)?;
    positive("max time", cfg.max_time)?;
    positive("divergence limit", cfg.divergence_limit)?;
    if axes.is_empty() {
        return Err(invalid("axes", 0, "at least one axis"));
    }
    Ok(())
}

/// One axis's own constants.
fn validate_axis(a: &AxisConfig) -> Result<()> {
    non_negative(&format!("{} allowance phase lag", a.name), a.allowance.phase_lag)?;
    non_negative(&format!("{} delta_static", a.name), a.allowance.delta_static)?;
    crate::error::finite(&format!("{} feedforward lag", a.name), a.feedforward_lag)?;
    positive(&format!("{} dac gain", a.name), a.dac.gain)?;
    positive(&format!("{} dac max counts", a.name), a.dac.max_counts)?;
    non_negative(&format!("{} encoder resolution", a.name), a.encoder.resolution)?;
    Ok(())
}

/// Check the settings, the axes and their references (one [`SlaveReference`] per axis); returns the
/// number of reference samples.
pub(super) fn validate(axes: &[AxisConfig], refs: &[SlaveReference], cfg: &MachineConfig) -> Result<usize> {
    validate_settings(axes, cfg)?;
    if refs.len() != axes.len() {
        return Err(invalid("references", refs.len(), format!("one per axis ({})", axes.len())));
    }
    let n = refs[0].position.len();
    ensure!(n >= 1, "reference", "0 samples", "at least one reference sample");
    ensure!(n <= u32::MAX as usize, "reference", format!("{n} samples"), format!("at most {} samples", u32::MAX));
    for (i, (a, r)) in axes.iter().zip(refs).enumerate() {
        if r.position.len() != n || r.velocity.len() != n {
            return Err(invalid(
                format!("{} reference length", a.name),
                format!("{} positions and {} velocities", r.position.len(), r.velocity.len()),
                format!("{n} of each, the same for every axis"),
            ));
        }
        for (name, values) in [("reference", &r.position), ("velocity", &r.velocity)] {
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                return Err(invalid(format!("{name}[{k}, {i}]"), values[k], format!("a finite number ({} sample {k})", a.name)));
            }
        }
        validate_axis(a)?;
    }
    Ok(n)
}

/// [`validate`] for references borrowed as rows: the same checks in the same order, with the same
/// messages (a value is named `reference[sample, axis]`).
pub(super) fn validate_rows(axes: &[AxisConfig], refs: &References<'_>, cfg: &MachineConfig) -> Result<usize> {
    validate_settings(axes, cfg)?;
    let na = axes.len();
    if refs.n_axes != na {
        return Err(invalid("references", refs.n_axes, format!("one per axis ({na})")));
    }
    if refs.position.len() % na != 0 || refs.velocity.len() != refs.position.len() {
        return Err(invalid(
            "reference length",
            format!("{} positions and {} velocities", refs.position.len(), refs.velocity.len()),
            format!("whole rows of {na}, as many velocities as positions"),
        ));
    }
    let n = refs.len();
    ensure!(n >= 1, "reference", "0 samples", "at least one reference sample");
    ensure!(n <= u32::MAX as usize, "reference", format!("{n} samples"), format!("at most {} samples", u32::MAX));
    for (i, a) in axes.iter().enumerate() {
        for (name, values) in [("reference", refs.position), ("velocity", refs.velocity)] {
            if let Some(k) = values[i..].iter().step_by(na).position(|v| !v.is_finite()) {
                let v = values[k * na + i];
                return Err(invalid(format!("{name}[{k}, {i}]"), v, format!("a finite number ({} sample {k})", a.name)));
            }
        }
        validate_axis(a)?;
    }
    Ok(n)
}

/// The references of every axis interleaved into rows (`sample * n_axes + axis`), as [`References`]
/// borrows them.
pub(super) fn interleave(refs: &[SlaveReference]) -> (Vec<f64>, Vec<f64>) {
    let (na, n) = (refs.len(), refs.first().map_or(0, |r| r.position.len()));
    let (mut position, mut velocity) = (vec![0.0; n * na], vec![0.0; n * na]);
    for (i, r) in refs.iter().enumerate() {
        for (row, &x) in position.chunks_exact_mut(na).zip(&r.position) {
            row[i] = x;
        }
        for (row, &v) in velocity.chunks_exact_mut(na).zip(&r.velocity) {
            row[i] = v;
        }
    }
    (position, velocity)
}
