//! Second-stage interpolation in the slave: master samples every Δt become slave references every ΔT.
//!
//! Seethaler (1993): the constant-acceleration position spline (eq 3.9, `subsample.m`), the
//! constant-jerk position spline (appendix 2, eqs A2.1-A2.19, `lsubsample.m`) and the velocity spline
//! (eq 3.11) that the state line's error criterion uses as its expected velocity.
//!
//! Beyond the ends the master samples are taken as repeated (the axis is at rest before the first and
//! after the last sample), as the listings pad them.

use crate::budget;
use crate::ensure;
use crate::error::{invalid, positive, Result};

/// Most master periods the velocity spline may average (each knot sums that many increments; the thesis
/// uses 2, and 4 in section 4.2.1.3).
pub const MAX_VELOCITY_AVERAGE: usize = 1024;

/// Which position spline the slave uses between master samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PositionSpline {
    /// Constant acceleration over each master period (Seethaler 1993, eq 3.9); velocity jumps at the knots.
    ConstantAcceleration,
    /// Constant jerk over each master period (Seethaler 1993, eqs A2.1-A2.10); continuous velocity. Its velocity, with
    /// the acceleration held to `max_acceleration` [BLU/s²] (eqs A2.11-A2.19), is the expected velocity
    /// for the state line; `f64::INFINITY` means no clamp.
    ConstantJerk {
        /// Acceleration clamp [BLU/s²] on the velocity reference.
        max_acceleration: f64,
    },
}

/// Slave reference of one axis: position [BLU] and expected velocity [BLU/s] per slave sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SlaveReference {
    /// Reference position at each slave sample; sample `i·m` is master sample `i`.
    pub position: Vec<f64>,
    /// Expected velocity at each slave sample (velocity spline, Seethaler 1993 eq 3.11, or the clamped
    /// eq A2.4).
    pub velocity: Vec<f64>,
}

/// Master sample `i` with the ends repeated.
#[inline(always)]
fn knot(x: &[f64], i: isize) -> f64 {
    let q = x.len() as isize;
    x[i.clamp(0, q - 1) as usize]
}

/// Mean velocity of master period `i` (from sample `i` to `i+1`) in BLU per master period.
#[inline(always)]
fn period_increment(x: &[f64], i: isize) -> f64 {
    knot(x, i + 1) - knot(x, i)
}

/// The constant-acceleration position spline (Seethaler 1993, eq 3.9) at `tau = t/Δt` in `[0, 1]` over the period from `x0` to `x1`, with neighbours `xm1`, `x2`.
#[inline]
pub fn constant_acceleration(xm1: f64, x0: f64, x1: f64, x2: f64, tau: f64) -> f64 {
    x0 + (x1 - x0) * tau + (x2 - x1 - x0 + xm1) * (tau * tau - tau) / 4.0
}

/// Coefficients `(v0, a0, j0)` of the constant-jerk spline (Seethaler 1993, eqs A2.2, A2.9, A2.10) from the increments
/// `vm1, v, vp1` of the previous, current and next master periods, per master period.
#[inline]
pub fn constant_jerk_coefficients(vm1: f64, v: f64, vp1: f64) -> (f64, f64, f64) {
    (0.5 * (v + vm1), -vp1 + 3.0 * v - 2.0 * vm1, 3.0 * vp1 - 6.0 * v + 3.0 * vm1)
}

/// The constant-jerk coefficients with the acceleration held to `amax` (per master period²; Seethaler
/// 1993, eqs A2.11-A2.19).
///
/// Case 1, `|a0| > amax` at the start of the period: A2.12 gives a new mean velocity and A2.14 the jerk;
/// the start velocity is `(V_i' + V_{i-1})/2`, which equals `(V_{i+1} + 5 V_{i-1} + amax)/6` (the thesis
/// prints `(2 V_{i+1} + 7 V_{i-1} + 2 amax)/6` for A2.13, which does not follow from A2.12).
/// Case 2, `|a0 + j0| > amax` at the end: A2.16-A2.19. As in `lsubsample.m`, case 2 is tested on the
/// unclamped coefficients and takes precedence.
pub fn clamped_jerk_coefficients(vm1: f64, v: f64, vp1: f64, amax: f64) -> (f64, f64, f64) {
    let (v0, a0, j0) = constant_jerk_coefficients(vm1, v, vp1);
    if (a0 + j0).abs() > amax {
        let ae = amax * (a0 + j0).signum();
        let vi = (2.0 * vp1 + vm1 - ae) / 3.0;
        return (0.5 * (vi + vm1), vp1 - vm1 - ae, -vp1 + vm1 + 2.0 * ae);
    }
    if a0.abs() > amax {
        let a_s = amax * a0.signum();
        let vi = (a_s + vp1 + 2.0 * vm1) / 3.0;
        return (0.5 * (vi + vm1), a_s, vp1 - vm1 - 2.0 * a_s);
    }
    (v0, a0, j0)
}

/// Interpolate one axis's master samples `x` (every `dt` seconds) into `m` slave steps per period:
/// the position spline of [`PositionSpline`] (Seethaler 1993, eq 3.9 or eqs A2.1-A2.10) and the velocity
/// spline (eq 3.11) or the clamped jerk spline's velocity (eqs A2.11-A2.19).
///
/// `velocity_average` is the number of master periods the velocity spline averages (2 in the thesis,
/// 4 as the option of section 4.2.1.3); it must be even. The result has `(len(x) - 1)·m + 1` samples, at most
/// [`budget::MAX_SAMPLES`]; `x` must be non-empty and finite (the error names `master[i]`).
pub fn interpolate(
    x: &[f64],
    m: usize,
    dt: f64,
    spline: PositionSpline,
    velocity_average: usize,
) -> Result<SlaveReference> {
    if x.is_empty() {
        return Err(invalid("master", "0 samples", "at least one master sample"));
    }
    if m == 0 {
        return Err(invalid("steps", 0, "at least 1 slave step per master period"));
    }
    positive("master period", dt)?;
    if velocity_average == 0 || velocity_average % 2 != 0 || velocity_average > MAX_VELOCITY_AVERAGE {
        return Err(invalid(
            "velocity spline average",
            velocity_average,
            format!("an even number of master periods from 2 to {MAX_VELOCITY_AVERAGE}"),
        ));
    }
    crate::error::all_finite("master", x)?;
    if let PositionSpline::ConstantJerk { max_acceleration } = spline {
        // Infinity is the documented "no clamp"; NaN or a limit <= 0 would clamp every period to nonsense.
        ensure!(max_acceleration > 0.0, "max acceleration", max_acceleration, "a number > 0 (inf: no clamp)");
    }
    let needed = (x.len() - 1) as f64 * m as f64 + 1.0;
    budget::check_samples("slave reference", needed, &format!("({} master samples - 1) x {m} steps + 1", x.len()))?;
    let q = x.len();
    let n = (q - 1) * m + 1;
    let mut position = Vec::with_capacity(n);
    let mut velocity = Vec::with_capacity(n);
    let half = (velocity_average / 2) as isize;
    // Velocity-spline value at knot j: mean of the increments of the `velocity_average` periods around it.
    let boundary = |j: isize| -> f64 {
        let s: f64 = (j - half..j + half).map(|i| period_increment(x, i)).sum();
        s / velocity_average as f64 / dt
    };
    position.push(x[0]);
    match spline {
        PositionSpline::ConstantAcceleration => velocity.push(boundary(0)),
        PositionSpline::ConstantJerk { max_acceleration } => {
            let amax = max_acceleration * dt * dt;
            let (v0, _, _) = clamped_jerk_coefficients(
                period_increment(x, -1),
                period_increment(x, 0),
                period_increment(x, 1),
                amax,
            );
            velocity.push(v0 / dt);
        }
    }
    for i in 0..(q as isize - 1) {
        let (xm1, x0, x1, x2) = (knot(x, i - 1), knot(x, i), knot(x, i + 1), knot(x, i + 2));
        match spline {
            PositionSpline::ConstantAcceleration => {
                let (vb0, vb1) = (boundary(i), boundary(i + 1));
                for s in 1..=m {
                    let tau = s as f64 / m as f64;
                    position.push(constant_acceleration(xm1, x0, x1, x2, tau));
                    velocity.push(vb0 + (vb1 - vb0) * tau);
                }
            }
            PositionSpline::ConstantJerk { max_acceleration } => {
                let (vm1, v, vp1) = (x0 - xm1, x1 - x0, x2 - x1);
                let (v0, a0, j0) = constant_jerk_coefficients(vm1, v, vp1);
                let (cv0, ca0, cj0) = clamped_jerk_coefficients(vm1, v, vp1, max_acceleration * dt * dt);
                for s in 1..=m {
                    let tau = s as f64 / m as f64;
                    position.push(x0 + tau * (v0 + tau * (a0 / 2.0 + tau * j0 / 6.0)));
                    velocity.push((cv0 + tau * (ca0 + tau * cj0 / 2.0)) / dt);
                }
            }
        }
    }
    // Finite samples whose differences over the period overflow (10³⁰⁰ BLU, or a period of 10⁻³⁰⁰ s)
    // are refused rather than handed on as infinities.
    for (what, values) in [("position", &position), ("velocity", &velocity)] {
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(invalid(
                "master",
                format!("samples giving a slave {what} of {} at slave sample {k}", values[k]),
                "samples and a master period whose spline stays within the range of f64",
            ));
        }
    }
    Ok(SlaveReference { position, velocity })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_lengths_and_knots() {
        let x: Vec<f64> = (2..=16).map(|k| 533.0 * k as f64).collect();
        let r = interpolate(&x, 32, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap();
        assert_eq!(r.position.len(), 14 * 32 + 1);
        for (i, xi) in x.iter().enumerate() {
            assert!((r.position[i * 32] - xi).abs() < 1e-9);
        }
        // Constant speed in the middle: the velocity spline is the master speed.
        assert!((r.velocity[5 * 32] - 533.0 / 0.016).abs() < 1e-9);
        // At the start it averages rest and full speed.
        assert!((r.velocity[0] - 0.5 * 533.0 / 0.016).abs() < 1e-9);
    }

    #[test]
    fn clamped_jerk_respects_the_limit_at_the_ends() {
        // A reversal: increments +1, +1, -1 per period, limit 0.5 per period².
        let (_, a0, j0) = clamped_jerk_coefficients(1.0, 1.0, -1.0, 0.5);
        assert!(a0.abs() <= 0.5 + 1e-12 || (a0 + j0).abs() <= 0.5 + 1e-12);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(interpolate(&[], 32, 0.016, PositionSpline::ConstantAcceleration, 2).is_err());
        assert!(interpolate(&[0.0], 0, 0.016, PositionSpline::ConstantAcceleration, 2).is_err());
        assert!(interpolate(&[0.0], 32, 0.016, PositionSpline::ConstantAcceleration, 3).is_err());
        assert!(interpolate(&[0.0, f64::NAN], 32, 0.016, PositionSpline::ConstantAcceleration, 2).is_err());
    }
}
