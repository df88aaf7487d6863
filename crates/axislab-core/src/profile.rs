//! Sampled rest-to-rest move profiles and their convolution with an input shaper.
//!
//! Every profile starts at rest at position 0 at `t = 0`, is sampled at `t_k = k·period` (never by
//! accumulating time) and is evaluated in closed form at each sample, so the last sample equals the
//! distance exactly:
//!
//! - [`step`]: the ideal position step (the input Oei rejects in Oei (1996) section 4.3);
//! - [`half_sine`]: half a period of a sinusoid with a DC offset, `x = d·(1 − cos(π t/t_rise))/2`
//!   (Oei 1996 section 4.3, Figure 4.7: 1.375 Hz, so `t_rise = 1/(2·1.375)` s, 3636 samples at 10⁻⁴ s);
//! - [`trapezoid`]: the trapezoidal velocity profile of Oei 1996 section 4.4 (accelerate at `a`, cruise at
//!   `v`, decelerate at `a`; Figure 4.8: `a` = 41.95 rad/s², `v` = 7.34 rad/s, `x` = 90°), a triangle
//!   when `v` is not reached;
//! - [`s_curve`]: the jerk-limited seven-phase profile (jerk ±`j` up to `a`, cruise at `v`, mirrored
//!   deceleration), with the cases where `a` or `v` is not reached;
//! - [`shape`]: the discrete convolution of a sampled reference with an input shaper's impulse train
//!   (Singer & Seering 1990; Singhose et al. 1994), impulse times off the sample grid handled by
//!   linear interpolation between samples.
//!
//! The deceleration half of the symmetric profiles is the mirror image of the acceleration half,
//! `x(t) = d − x(T − t)`, which makes them exactly symmetric and lands them exactly on `d`.

use crate::error::{finite, invalid, positive, Result};

/// Most samples a profile or a shaped reference may have (the budget of [`crate::budget`]).
pub use crate::budget::MAX_SAMPLES;

/// Relative distance to the sample grid under which a time counts as on the grid.
const GRID_TOLERANCE: f64 = 1e-9;

/// Largest deviation of a shaper's amplitude sum from 1.
pub const AMPLITUDE_SUM_TOLERANCE: f64 = 1e-9;

/// A sampled move: position and velocity at `t_k = k·period`, from `t = 0` to the end of the move.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Position at each sample.
    pub position: Vec<f64>,
    /// Velocity at each sample.
    pub velocity: Vec<f64>,
}

/// Position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Position.
    pub position: f64,
    /// Velocity.
    pub velocity: f64,
    /// Acceleration.
    pub acceleration: f64,
}

/// Number of samples `⌈duration/period⌉ + 1` that reach `duration`, a duration within
/// [`GRID_TOLERANCE`] of the grid counting as on it.
fn samples_to_cover(duration: f64, period: f64) -> Result<usize> {
    let q = duration / period;
    let r = q.round();
    let whole = if (q - r).abs() <= GRID_TOLERANCE * r.max(1.0) { r } else { q.ceil() };
    if !(whole + 1.0 <= MAX_SAMPLES as f64) {
        return Err(invalid(
            "period",
            period,
            format!(
                "a period giving at most {MAX_SAMPLES} samples for this move (it would need {} for {} s)",
                crate::budget::size_text(whole + 1.0),
                duration
            ),
        ));
    }
    Ok(whole as usize + 1)
}

/// Check a requested number of samples.
fn sample_count(samples: usize) -> Result<()> {
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(invalid("samples", samples, format!("between 1 and {MAX_SAMPLES}")));
    }
    Ok(())
}

/// Refuse a profile with a non-finite sample: finite inputs whose products overflow (a distance of 10³⁰⁰
/// over a period of 10⁻³⁰⁰) would otherwise hand back infinities.
fn finite_profile(name: &str, p: Profile) -> Result<Profile> {
    for (what, values) in [("position", &p.position), ("velocity", &p.velocity)] {
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(invalid(
                name,
                format!("a {what} of {} at sample {k}", values[k]),
                "a distance, limits and period whose samples stay within the range of f64",
            ));
        }
    }
    Ok(p)
}

/// Sample `state` at `k·period` for `k < n` into preallocated buffers.
fn sample(n: usize, period: f64, state: impl Fn(f64) -> State) -> Profile {
    let mut position = Vec::with_capacity(n);
    let mut velocity = Vec::with_capacity(n);
    for k in 0..n {
        let s = state(k as f64 * period);
        position.push(s.position);
        velocity.push(s.velocity);
    }
    Profile { position, velocity }
}

/// The position step: `distance` at every sample, from rest at 0 before `t = 0`.
///
/// The velocity is the backward difference with the rest before the first sample: a discrete
/// impulse `distance/period` at `k = 0` (area `distance`), zero after.
pub fn step(distance: f64, period: f64, samples: usize) -> Result<Profile> {
    finite("distance", distance)?;
    positive("period", period)?;
    sample_count(samples)?;
    let mut velocity = vec![0.0; samples];
    velocity[0] = distance / period;
    finite_profile("step profile", Profile { position: vec![distance; samples], velocity })
}

/// Half a period of a sinusoid with a DC offset (Oei 1996 section 4.3, Figure 4.7):
/// `x(t) = d·(1 − cos(π t/t_rise))/2` for `t < t_rise`, then `d`; `samples` samples in all.
///
/// Oei's 1.375 Hz input has `t_rise = 1/(2·1.375)` s = 0.3636 s: at 10⁻⁴ s the samples 1 to 3636
/// lie inside the rise (`n_rise = 3636`) and sample 3637 is the first at `d`.
pub fn half_sine(distance: f64, rise_time: f64, period: f64, samples: usize) -> Result<Profile> {
    finite("distance", distance)?;
    positive("rise_time", rise_time)?;
    positive("period", period)?;
    sample_count(samples)?;
    let w = std::f64::consts::PI / rise_time;
    finite_profile("half-sine profile", sample(samples, period, |t| {
        if t < rise_time {
            let (s, c) = (w * t).sin_cos();
            State { position: 0.5 * distance * (1.0 - c), velocity: 0.5 * distance * w * s, acceleration: 0.0 }
        } else {
            State { position: distance, velocity: 0.0, acceleration: 0.0 }
        }
    }))
}

/// Check the limits shared by the trapezoid and the S-curve.
fn check_move(distance: f64, acceleration: f64, speed: f64) -> Result<()> {
    finite("distance", distance)?;
    positive("acceleration", acceleration)?;
    positive("speed", speed)
}

/// The rest-to-rest trapezoidal velocity profile of Oei 1996 section 4.4, in closed form.
///
/// Accelerate at `a` to `v`, cruise, decelerate at `a`; when `v²/a > |d|` the cruise vanishes and the
/// profile is a triangle with peak speed `√(a|d|)`. Negative distances move backwards.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    distance: f64,
    acceleration: f64,
    peak_speed: f64,
    accel_time: f64,
    cruise_time: f64,
}

impl Trapezoid {
    /// Plan a move of `distance` with acceleration `acceleration` and speed limit `speed` (both > 0).
    pub fn new(distance: f64, acceleration: f64, speed: f64) -> Result<Self> {
        check_move(distance, acceleration, speed)?;
        let d = distance.abs();
        let (peak_speed, cruise_time) = if speed * speed <= acceleration * d {
            (speed, (d / speed - speed / acceleration).max(0.0))
        } else {
            ((acceleration * d).sqrt(), 0.0)
        };
        Ok(Self { distance, acceleration, peak_speed, accel_time: peak_speed / acceleration, cruise_time })
    }

    /// Duration of the move: `v/a + d/v` with a cruise, `2√(d/a)` for the triangle.
    pub fn duration(&self) -> f64 {
        2.0 * self.accel_time + self.cruise_time
    }

    /// Highest speed reached (`v`, or `√(a|d|)` for the triangle).
    pub fn peak_speed(&self) -> f64 {
        self.peak_speed
    }

    /// Duration of the constant-speed phase (0 for the triangle).
    pub fn cruise_time(&self) -> f64 {
        self.cruise_time
    }

    /// State of the first half of a move of length `|d|` at `t <= duration/2`.
    fn first_half(&self, t: f64) -> State {
        let (a, ta) = (self.acceleration, self.accel_time);
        if t < ta {
            State { position: 0.5 * a * t * t, velocity: a * t, acceleration: a }
        } else {
            let v = self.peak_speed;
            State { position: 0.5 * v * ta + v * (t - ta), velocity: v, acceleration: 0.0 }
        }
    }

    /// Position, velocity and acceleration at time `t` (at rest at 0 before, at `d` after the move).
    pub fn state(&self, t: f64) -> State {
        mirrored(self.distance, self.duration(), t, |t| self.first_half(t))
    }
}

/// The jerk-limited seven-phase rest-to-rest profile, in closed form.
///
/// Jerk `+j` up to the acceleration `a`, constant `a`, jerk `−j` to the speed `v`, cruise, and the
/// mirror image down to rest. When `v·j < a²` the acceleration never reaches `a` (a triangular
/// acceleration pulse); when the distance is too short for `v` the cruise vanishes and the peak speed
/// is the one whose acceleration and deceleration phases cover `|d|` exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SCurve {
    distance: f64,
    jerk: f64,
    peak_acceleration: f64,
    peak_speed: f64,
    jerk_time: f64,
    accel_time: f64,
    cruise_time: f64,
}

/// Timing `(jerk time, acceleration-phase time, peak acceleration)` of a jerk-limited ramp from rest
/// to `vp`: trapezoidal acceleration when `vp·j >= a²`, triangular otherwise.
fn jerk_ramp(vp: f64, a: f64, j: f64) -> (f64, f64, f64) {
    if vp * j >= a * a {
        (a / j, vp / a + a / j, a)
    } else {
        let tj = (vp / j).sqrt();
        (tj, 2.0 * tj, j * tj)
    }
}

impl SCurve {
    /// Plan a move of `distance` with limits `acceleration`, `speed` and `jerk` (all > 0).
    pub fn new(distance: f64, acceleration: f64, speed: f64, jerk: f64) -> Result<Self> {
        check_move(distance, acceleration, speed)?;
        positive("jerk", jerk)?;
        let (d, a, j) = (distance.abs(), acceleration, jerk);
        // A ramp to vp covers vp·ta/2, so the two ramps cover vp·ta.
        let (tj, ta, ap) = jerk_ramp(speed, a, j);
        let (peak_speed, cruise_time) = if speed * ta <= d {
            (speed, (d / speed - ta).max(0.0))
        } else {
            // vp (vp/a + a/j) = d with a reached; written without cancellation.
            let vp = 2.0 * d / (a / j + (a * a / (j * j) + 4.0 * d / a).sqrt());
            let vp = if vp * j >= a * a { vp } else { (0.25 * d * d * j).cbrt() };
            (vp.min(speed), 0.0)
        };
        let (tj, ta, ap) = if cruise_time > 0.0 { (tj, ta, ap) } else { jerk_ramp(peak_speed, a, j) };
        Ok(Self {
            distance,
            jerk: j,
            peak_acceleration: ap.min(a),
            peak_speed,
            jerk_time: tj,
            accel_time: ta,
            cruise_time,
        })
    }

    /// Duration of the move: two acceleration phases and the cruise.
    pub fn duration(&self) -> f64 {
        2.0 * self.accel_time + self.cruise_time
    }

    /// Highest speed reached.
    pub fn peak_speed(&self) -> f64 {
        self.peak_speed
    }

    /// Highest acceleration reached (`a`, or `√(vp·j)` when the acceleration pulse is a triangle).
    pub fn peak_acceleration(&self) -> f64 {
        self.peak_acceleration
    }

    /// Duration of the constant-speed phase (0 when `v` is not reached).
    pub fn cruise_time(&self) -> f64 {
        self.cruise_time
    }

    /// State of the first half of a move of length `|d|` at `t <= duration/2`: phases 1-3 and the
    /// first half of the cruise. Phase 3 is phase 1 mirrored about the end of the ramp
    /// (`v(ta − σ) = vp − v(σ)`), so the ramp ends exactly at `vp` and `vp·ta/2`.
    fn first_half(&self, t: f64) -> State {
        let (j, tj, ta, ap, vp) = (self.jerk, self.jerk_time, self.accel_time, self.peak_acceleration, self.peak_speed);
        if t < tj {
            State { position: j * t * t * t / 6.0, velocity: 0.5 * j * t * t, acceleration: j * t }
        } else if t < ta - tj {
            let tau = t - tj;
            let (x1, v1) = (j * tj * tj * tj / 6.0, 0.5 * j * tj * tj);
            State { position: x1 + v1 * tau + 0.5 * ap * tau * tau, velocity: v1 + ap * tau, acceleration: ap }
        } else if t < ta {
            let s = ta - t;
            State {
                position: 0.5 * vp * ta - vp * s + j * s * s * s / 6.0,
                velocity: vp - 0.5 * j * s * s,
                acceleration: j * s,
            }
        } else {
            State { position: 0.5 * vp * ta + vp * (t - ta), velocity: vp, acceleration: 0.0 }
        }
    }

    /// Position, velocity and acceleration at time `t` (at rest at 0 before, at `d` after the move).
    pub fn state(&self, t: f64) -> State {
        mirrored(self.distance, self.duration(), t, |t| self.first_half(t))
    }
}

/// A symmetric rest-to-rest move of `distance` over `duration` from its first half (for `|d|`):
/// `x(t) = |d| − x(T − t)` after `T/2`, the sign applied last; rest before 0 and at `d` after `T`.
fn mirrored(distance: f64, duration: f64, t: f64, first_half: impl Fn(f64) -> State) -> State {
    let (d, sign) = (distance.abs(), distance.signum());
    if t <= 0.0 {
        return State { position: 0.0, velocity: 0.0, acceleration: 0.0 };
    }
    if t >= duration {
        return State { position: distance, velocity: 0.0, acceleration: 0.0 };
    }
    let s = if t <= 0.5 * duration {
        first_half(t)
    } else {
        let m = first_half(duration - t);
        State { position: d - m.position, velocity: m.velocity, acceleration: -m.acceleration }
    };
    State { position: sign * s.position, velocity: sign * s.velocity, acceleration: sign * s.acceleration }
}

/// The trapezoidal velocity profile ([`Trapezoid`]) sampled every `period` up to the first sample at
/// or after its end, which is exactly `distance`. More than [`MAX_SAMPLES`] samples, or a sample
/// beyond the range of `f64`, is refused.
pub fn trapezoid(distance: f64, acceleration: f64, speed: f64, period: f64) -> Result<Profile> {
    let plan = Trapezoid::new(distance, acceleration, speed)?;
    positive("period", period)?;
    let n = samples_to_cover(plan.duration(), period)?;
    finite_profile("trapezoid profile", sample(n, period, |t| plan.state(t)))
}

/// The jerk-limited profile ([`SCurve`]) sampled every `period` up to the first sample at or after
/// its end, which is exactly `distance`. More than [`MAX_SAMPLES`] samples, or a sample beyond the
/// range of `f64`, is refused.
pub fn s_curve(distance: f64, acceleration: f64, speed: f64, jerk: f64, period: f64) -> Result<Profile> {
    let plan = SCurve::new(distance, acceleration, speed, jerk)?;
    positive("period", period)?;
    let n = samples_to_cover(plan.duration(), period)?;
    finite_profile("s-curve profile", sample(n, period, |t| plan.state(t)))
}

/// Convolve the sampled reference `samples` (every `period`) with the impulse train `amplitudes` at
/// `times` (an input shaper: Singer & Seering 1990, Singhose et al. 1994).
///
/// `y[k] = Σ_i A_i · x(k·period − t_i)`, where the reference is 0 before its first sample (a causal
/// filter at rest, as `numpy.convolve`) and holds its last value after its end. The output is longer
/// by the shaper's duration, `⌈max(t_i)/period⌉` samples, and ends on the reference's final value.
///
/// Impulse times on the sample grid (within 10⁻⁹ of a period) are exact delays. A time
/// `t_i = (m + f)·period` with `0 < f < 1` is a delay by linear interpolation between samples: the
/// impulse is split into `A_i·(1 − f)` at sample `m` and `A_i·f` at sample `m + 1`, which keeps the
/// amplitude sum (and so the final value) and the mean delay `t_i` of the impulse.
///
/// `samples` must be non-empty and finite (the error names `samples[i]`), the output at most
/// [`MAX_SAMPLES`] samples and finite.
pub fn shape(samples: &[f64], period: f64, amplitudes: &[f64], times: &[f64]) -> Result<Vec<f64>> {
    if samples.is_empty() {
        return Err(invalid("samples", 0, "at least one sample"));
    }
    if let Some(i) = samples.iter().position(|x| !x.is_finite()) {
        return Err(invalid(format!("samples[{i}]"), samples[i], "a finite number"));
    }
    positive("period", period)?;
    if amplitudes.is_empty() {
        return Err(invalid("amplitudes", "[]", "at least one impulse"));
    }
    if times.len() != amplitudes.len() {
        return Err(invalid("times", format!("{} values", times.len()), format!("{} values, one per amplitude", amplitudes.len())));
    }
    if let Some(i) = amplitudes.iter().position(|x| !x.is_finite()) {
        return Err(invalid(format!("amplitudes[{i}]"), amplitudes[i], "a finite number"));
    }
    let sum: f64 = amplitudes.iter().sum();
    if (sum - 1.0).abs() > AMPLITUDE_SUM_TOLERANCE {
        return Err(invalid("amplitudes", format!("values summing to {sum}"), "values summing to 1 (within 1e-9)"));
    }
    if let Some(i) = times.iter().position(|t| !(t.is_finite() && *t >= 0.0)) {
        return Err(invalid(format!("times[{i}]"), times[i], "a finite number >= 0"));
    }
    // Each impulse as (first sample, weight there, weight on the next sample).
    let mut taps = Vec::with_capacity(amplitudes.len());
    let mut extra = 0usize;
    for (&a, &t) in amplitudes.iter().zip(times) {
        let q = t / period;
        let needed = q.ceil() + samples.len() as f64 + 1.0;
        if !(needed <= MAX_SAMPLES as f64) {
            return Err(invalid(
                "times",
                t,
                format!(
                    "delays giving at most {MAX_SAMPLES} samples (this one would need {})",
                    crate::budget::size_text(needed)
                ),
            ));
        }
        let r = q.round();
        let (m, f) = if (q - r).abs() <= GRID_TOLERANCE * r.max(1.0) { (r, 0.0) } else { (q.floor(), q - q.floor()) };
        let m = m as usize;
        extra = extra.max(if f > 0.0 { m + 1 } else { m });
        taps.push((m, a * (1.0 - f), a * f));
    }
    let n = samples.len();
    let last = samples[n - 1];
    // The reference at sample index `i` (0 before the start, held after the end).
    let at = |i: isize| -> f64 {
        if i < 0 {
            0.0
        } else if (i as usize) < n {
            samples[i as usize]
        } else {
            last
        }
    };
    let mut out = Vec::with_capacity(n + extra);
    for k in 0..(n + extra) as isize {
        let mut y = 0.0;
        for &(m, w0, w1) in &taps {
            let i = k - m as isize;
            y += w0 * at(i);
            if w1 != 0.0 {
                y += w1 * at(i - 1);
            }
        }
        out.push(y);
    }
    if let Some(k) = out.iter().position(|v| !v.is_finite()) {
        return Err(invalid(
            "shaped samples",
            format!("{} at sample {k}", out[k]),
            "amplitudes and samples whose products stay within the range of f64",
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Oei 1996 section 4.4, Figure 4.8: a = 41.95 rad/s², v = 7.34 rad/s, x = 90°.
    #[test]
    fn oei_trapezoid_duration_and_end() {
        let d = std::f64::consts::FRAC_PI_2;
        let plan = Trapezoid::new(d, 41.95, 7.34).unwrap();
        assert!((plan.duration() - (7.34 / 41.95 + d / 7.34)).abs() < 1e-15);
        let p = trapezoid(d, 41.95, 7.34, 1e-4).unwrap();
        assert_eq!(*p.position.last().unwrap(), d);
        let t_end = (p.position.len() - 1) as f64 * 1e-4;
        assert!(t_end >= plan.duration() && t_end < plan.duration() + 1e-4);
        let vmax = p.velocity.iter().cloned().fold(0.0, f64::max);
        assert_eq!(vmax, 7.34);
    }

    #[test]
    fn triangle_when_speed_not_reached() {
        let plan = Trapezoid::new(0.5, 2.0, 10.0).unwrap();
        assert_eq!(plan.cruise_time(), 0.0);
        assert!((plan.peak_speed() - 1.0).abs() < 1e-15);
        assert!((plan.duration() - 1.0).abs() < 1e-15);
    }

    /// Oei 1996 section 4.3: 1.375 Hz, n_rise = 3636 samples at 10⁻⁴ s.
    #[test]
    fn oei_half_sine_rise() {
        let p = half_sine(1.0, 1.0 / 2.75, 1e-4, 4000).unwrap();
        let inside = p.position.iter().filter(|&&x| x > 0.0 && x < 1.0).count();
        assert_eq!(inside, 3636);
        assert_eq!(p.position[3637], 1.0);
    }

    #[test]
    fn s_curve_cases_end_on_the_distance() {
        // (a, v, j): all reached; a not reached; v not reached with a reached; neither.
        for &(a, v, j) in &[(2.0, 1.0, 20.0), (2.0, 1.0, 1.0), (2.0, 10.0, 50.0), (2.0, 10.0, 1.0)] {
            let plan = SCurve::new(1.0, a, v, j).unwrap();
            assert!(plan.peak_speed() <= v && plan.peak_acceleration() <= a);
            let end = plan.state(plan.duration() - 1e-12);
            assert!((end.position - 1.0).abs() < 1e-9 && end.velocity.abs() < 1e-9);
            let mid = plan.state(0.5 * plan.duration());
            assert!((mid.position - 0.5).abs() < 1e-12, "{a} {v} {j}: {mid:?}");
        }
    }

    #[test]
    fn shape_on_grid_is_a_staircase() {
        let y = shape(&[1.0; 3], 0.1, &[0.5, 0.5], &[0.0, 0.2]).unwrap();
        assert_eq!(y, vec![0.5, 0.5, 1.0, 1.0, 1.0]);
        let y = shape(&[1.0], 1.0, &[0.5, 0.5], &[0.0, 0.25]).unwrap();
        assert_eq!(y, vec![0.875, 1.0]);
    }

    #[test]
    fn rejects_bad_input_naming_it() {
        let name = |e: crate::Error| match e {
            crate::Error::InvalidInput { name, .. } => name,
        };
        assert_eq!(name(trapezoid(1.0, 0.0, 1.0, 1e-3).unwrap_err()), "acceleration");
        assert_eq!(name(trapezoid(1.0, 1.0, -1.0, 1e-3).unwrap_err()), "speed");
        assert_eq!(name(trapezoid(f64::NAN, 1.0, 1.0, 1e-3).unwrap_err()), "distance");
        assert_eq!(name(s_curve(1.0, 1.0, 1.0, 0.0, 1e-3).unwrap_err()), "jerk");
        assert_eq!(name(s_curve(1.0, 1.0, 1.0, 1.0, 0.0).unwrap_err()), "period");
        assert_eq!(name(half_sine(1.0, f64::INFINITY, 1e-3, 10).unwrap_err()), "rise_time");
        assert_eq!(name(step(1.0, 1e-3, 0).unwrap_err()), "samples");
        assert_eq!(name(shape(&[1.0], 1e-3, &[0.5, 0.4], &[0.0, 1.0]).unwrap_err()), "amplitudes");
        assert_eq!(name(shape(&[1.0], 1e-3, &[0.5, 0.5], &[0.0, -1.0]).unwrap_err()), "times[1]");
        assert_eq!(name(shape(&[1.0], 1e-3, &[1.0], &[0.0, 1.0]).unwrap_err()), "times");
        assert_eq!(name(trapezoid(1.0, 1.0, 1.0, 1e-12).unwrap_err()), "period");
    }
}
