//! The N-axis master/slave machine with its shared state line (Seethaler 1993, chapter 3,
//! Figs 3.1-3.3 and `position.m` of appendix 3).
//!
//! Every slave period ΔT each slave measures its encoder, forms its following error against its current
//! reference sample, and the state line is evaluated: if no slave holds it low, every slave advances to its
//! next reference sample; otherwise every slave repeats its current one. Each slave then runs its lead-lag
//! filter, its D/A converter, and the plant is integrated over the period.

use crate::axis::{Dac, DcServo, DcServoParams, Disturbance, Encoder};
use crate::control::{LeadLag, Pid, PidGains};
use crate::budget;
use crate::error::{invalid, Result};
use crate::feed_hold::{Allowance, Criterion};
use crate::integrate::Method;
use crate::interp::SlaveReference;

mod references;
pub use references::References;
use references::{interleave, validate, validate_rows};

/// Everything one slave axis needs.
#[derive(Debug, Clone)]
pub struct AxisConfig {
    /// Name used in messages and statuses.
    pub name: String,
    /// The plant constants.
    pub plant: DcServoParams,
    /// The D/A converter between the filter and the amplifier.
    pub dac: Dac,
    /// The encoder.
    pub encoder: Encoder,
    /// Lead-lag filter `(Kp, A, B)` of Seethaler (1993), eq 3.3.
    pub filter: (f64, f64, f64),
    /// A PID law with feedforward (section 2.4) that replaces the lead-lag filter when set.
    pub pid: Option<PidGains>,
    /// Allowed-error constants for the state-line criterion.
    pub allowance: Allowance,
    /// Velocity feedforward gain [s]: `φ_ff · v` is added to the error (section 4.1.3); 0 for none.
    pub feedforward_lag: f64,
    /// Disturbance torque, if any.
    pub disturbance: Option<Disturbance>,
    /// Position [BLU] from which the axis is clamped still, if any.
    pub clamp: Option<f64>,
}

/// Cross-coupled control (Seethaler 1993 section 2.6): a PID on the contour error `ε`, its output added back to
/// each axis along the path's normal `n`. `coefficients` holds `n` for every reference sample
/// (row-major, samples × axes). With `tangents` and `curvature` (the variable-gain form, Koren and Lo)
/// the error model is second order, `ε = n·e + κ (t·e)²/2`, exact to O(e³) on a circle; without them
/// it is `ε = n·e`, exact on a line.
#[derive(Debug, Clone)]
pub struct CrossCoupling {
    /// Gains of the contour-error PID (output in D/A counts, error in BLU).
    pub gains: PidGains,
    /// The path's unit normal per reference sample and axis.
    pub coefficients: Vec<f64>,
    /// The path's unit tangent per reference sample and axis (empty: the first-order model).
    pub tangents: Vec<f64>,
    /// The path's signed curvature per reference sample [1/BLU] (with `tangents`).
    pub curvature: Vec<f64>,
}

/// The law that turns one slave's error into its D/A command.
#[derive(Debug, Clone, Copy)]
enum Law {
    LeadLag(LeadLag),
    Pid(Pid),
}

impl Law {
    #[inline]
    fn step(&mut self, e: f64, v: f64) -> f64 {
        match self {
            Law::LeadLag(f) => f.step(e),
            Law::Pid(p) => p.step(e, v),
        }
    }
}

/// Settings shared by all slaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MachineConfig {
    /// Slave period ΔT [s].
    pub slave_period: f64,
    /// Integration substeps per slave period (3 in `position.m`).
    pub substeps: usize,
    /// Integration rule.
    pub method: Method,
    /// State-line criterion, the same for every slave.
    pub criterion: Criterion,
    /// A continuous hold longer than this [s] ends the run with [`Status::FeedHoldTimeout`].
    pub hold_timeout: f64,
    /// Time [s] simulated after the last reference sample has been released.
    pub settle_time: f64,
    /// Upper bound on the simulated time [s]; reaching it ends the run with [`Status::TimeLimit`].
    pub max_time: f64,
    /// A following error larger than this [BLU], a filter output beyond 10⁶ times the D/A range, or any
    /// non-finite state ends the run as diverged.
    pub divergence_limit: f64,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Status {
    /// The reference was traversed and the settle time simulated.
    Ok,
    /// The state line stayed low longer than the timeout; `axis` was holding it.
    FeedHoldTimeout {
        /// Index of the axis holding the line.
        axis: usize,
        /// Time [s] at which the run was stopped.
        time: f64,
    },
    /// A state left its bounds or became non-finite on `axis`.
    Diverged {
        /// Index of the axis that diverged.
        axis: usize,
        /// Time [s] of the last finite sample.
        time: f64,
    },
    /// The run reached `max_time` before the reference was traversed.
    TimeLimit {
        /// Time [s] at which the run was stopped.
        time: f64,
    },
}

/// The time series of a run, one row per slave period, axes interleaved (`row * n_axes + axis`).
///
/// Row `k` is the instant `t = k ΔT`: the reference sample issued then (`reference_index`), the position
/// measured then, the error, the filter output and the voltage applied over the following period, and the
/// current at that instant. The reference position itself is not recorded: it is the caller's own input
/// at `reference_index` (every axis's sample `reference_index[k]`), and a copy would be an eighth of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Number of axes.
    pub n_axes: usize,
    /// Time [s] per row.
    pub time: Vec<f64>,
    /// Index of the slave reference sample issued per row.
    pub reference_index: Vec<u32>,
    /// State line per row: 1 high (references advance), 0 low.
    pub state_line: Vec<u8>,
    /// Actual (continuous) position [BLU].
    pub position: Vec<f64>,
    /// Following error: reference minus measured position [BLU].
    pub error: Vec<f64>,
    /// Filter output [D/A counts].
    pub filter_output: Vec<f64>,
    /// Command voltage out of the D/A [V].
    pub voltage: Vec<f64>,
    /// Motor current [A].
    pub current: Vec<f64>,
    /// How the run ended.
    pub status: Status,
    /// Time [s] at which the last reference sample was released, if it was.
    pub traverse_time: Option<f64>,
    /// Time [s] with the state line low before the reference was traversed.
    pub hold_time: f64,
}

impl Run {
    /// An empty run of `n_axes` axes with room for `rows` rows (no allocation while it runs).
    fn with_capacity(n_axes: usize, rows: usize) -> Run {
        Run {
            n_axes,
            time: Vec::with_capacity(rows),
            reference_index: Vec::with_capacity(rows),
            state_line: Vec::with_capacity(rows),
            position: Vec::with_capacity(rows * n_axes),
            error: Vec::with_capacity(rows * n_axes),
            filter_output: Vec::with_capacity(rows * n_axes),
            voltage: Vec::with_capacity(rows * n_axes),
            current: Vec::with_capacity(rows * n_axes),
            status: Status::Ok,
            traverse_time: None,
            hold_time: 0.0,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// Whether the run has no rows.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

/// Recorded columns of a run with `n_axes` axes: time, reference index and state line, and five series
/// per axis (position, error, filter output, voltage, current).
pub fn run_columns(n_axes: usize) -> usize {
    5 * n_axes + 3
}

/// The most rows a run can record, as `f64` so that any input gives a number: the smaller of
/// `⌈max_time/ΔT⌉ + 1` and what the reference can take (every sample issued once, each held at most
/// until the hold timeout unless the criterion never holds, then the settle time).
pub fn max_rows(n_ref: usize, cfg: &MachineConfig) -> f64 {
    let dt = cfg.slave_period;
    let by_time = (cfg.max_time / dt).ceil() + 1.0;
    let per_sample = if cfg.criterion == Criterion::None { 1.0 } else { (cfg.hold_timeout / dt).ceil() + 2.0 };
    let by_reference = n_ref as f64 * per_sample + (cfg.settle_time / dt).round() + 1.0;
    by_time.min(by_reference)
}

/// Check the cross-coupling data against the reference: `n_ref × n_axes` normals, and tangents and
/// curvatures together or not at all, every value finite (named by `[sample, axis]`).
fn validate_coupling(c: &CrossCoupling, n_ref: usize, na: usize) -> Result<()> {
    if c.coefficients.len() != n_ref * na {
        return Err(invalid(
            "coupling normals",
            format!("{} values", c.coefficients.len()),
            format!("{} values ({n_ref} samples x {na} axes)", n_ref * na),
        ));
    }
    crate::error::all_finite_rows("coupling normals", &c.coefficients, na)?;
    if c.tangents.is_empty() != c.curvature.is_empty()
        || (!c.tangents.is_empty() && (c.tangents.len() != n_ref * na || c.curvature.len() != n_ref))
    {
        return Err(invalid(
            "coupling tangents and curvature",
            format!("{} and {} values", c.tangents.len(), c.curvature.len()),
            format!("both empty, or {} tangent values ({n_ref} x {na}) and {n_ref} curvatures", n_ref * na),
        ));
    }
    crate::error::all_finite_rows("coupling tangents", &c.tangents, na)?;
    crate::error::all_finite("coupling curvature", &c.curvature)?;
    Ok(())
}

/// Simulate the machine over the slave references (one per axis, from [`crate::interp::interpolate`]):
/// the state line of Seethaler (1993, section 3.4, Figs 3.1-3.3) over lead-lag filters (eq 3.3) and the
/// plant of Figs 3.3-3.5.
///
/// Each axis starts at rest at its first reference sample. The references must be non-empty, of one
/// length and finite (the error names `reference[sample, axis]` or `velocity[sample, axis]`); a run that
/// could record more than [`budget::MAX_RUN_VALUES`] values ([`max_rows`] × [`run_columns`]) is refused
/// before anything is allocated.
pub fn simulate(axes: &[AxisConfig], refs: &[SlaveReference], cfg: &MachineConfig) -> Result<Run> {
    simulate_coupled(axes, refs, cfg, None)
}

/// [`simulate`] with cross-coupled control of the contour error (Seethaler 1993, section 2.6) when
/// `coupling` is set; its normals (and tangents and curvature, if given) are checked against the
/// reference's length.
pub fn simulate_coupled(
    axes: &[AxisConfig],
    refs: &[SlaveReference],
    cfg: &MachineConfig,
    coupling: Option<&CrossCoupling>,
) -> Result<Run> {
    let n_ref = validate(axes, refs, cfg)?;
    let (position, velocity) = interleave(refs);
    let refs = References { n_axes: axes.len(), position: &position, velocity: &velocity };
    run_checked::<true>(axes, refs, n_ref, cfg, coupling)
}

/// [`simulate_coupled`] over references borrowed as rows (a `(samples, axes)` array, not copied): the
/// same run, bit for bit. The references are checked as [`simulate`] checks them.
pub fn simulate_rows(
    axes: &[AxisConfig],
    refs: References<'_>,
    cfg: &MachineConfig,
    coupling: Option<&CrossCoupling>,
) -> Result<Run> {
    rows_run::<true>(axes, refs, cfg, coupling)
}

/// [`simulate_rows`] recording only what a run's figures are computed from: time, position, following
/// error and current, with the status and times; `filter_output`, `voltage`, `reference_index` and
/// `state_line` are left empty. Every recorded value is the one [`simulate_rows`] records, bit for bit
/// (the arithmetic is the same; a batch of many runs only skips storing what it never reads).
pub fn simulate_rows_for_figures(
    axes: &[AxisConfig],
    refs: References<'_>,
    cfg: &MachineConfig,
    coupling: Option<&CrossCoupling>,
) -> Result<Run> {
    rows_run::<false>(axes, refs, cfg, coupling)
}

/// The references checked as rows, then the run, every column recorded if `FULL`.
fn rows_run<const FULL: bool>(
    axes: &[AxisConfig],
    refs: References<'_>,
    cfg: &MachineConfig,
    coupling: Option<&CrossCoupling>,
) -> Result<Run> {
    let n_ref = validate_rows(axes, &refs, cfg)?;
    run_checked::<FULL>(axes, refs, n_ref, cfg, coupling)
}

/// The run of [`simulate_rows`] once the settings, the axes and the `n_ref` reference rows are checked.
fn run_checked<const FULL: bool>(
    axes: &[AxisConfig],
    refs: References<'_>,
    n_ref: usize,
    cfg: &MachineConfig,
    coupling: Option<&CrossCoupling>,
) -> Result<Run> {
    // The axis count fixed at compile time for the common machines, so that the per-axis loops of a row
    // unroll and index without bounds checks; the arithmetic, and so the run, is the same for any `N`.
    match axes.len() {
        2 => run_axes::<2, FULL>(axes, refs, n_ref, cfg, coupling),
        3 => run_axes::<3, FULL>(axes, refs, n_ref, cfg, coupling),
        _ => run_axes::<0, FULL>(axes, refs, n_ref, cfg, coupling),
    }
}

/// The number of axes: `N`, or the slices' count when `N` is 0.
#[inline(always)]
fn axes_n<const N: usize>(na: usize) -> usize {
    if N == 0 {
        na
    } else {
        N
    }
}

/// [`run_checked`] for `N` axes (0: any number), recording every column if `FULL`.
fn run_axes<const N: usize, const FULL: bool>(
    axes: &[AxisConfig],
    refs: References<'_>,
    n_ref: usize,
    cfg: &MachineConfig,
    coupling: Option<&CrossCoupling>,
) -> Result<Run> {
    let na = axes_n::<N>(axes.len());
    let axes = &axes[..na];
    let dt = cfg.slave_period;
    let (mut plant_vec, mut filter_vec) = slaves(axes, &refs, cfg)?;
    let (plants, filters) = (&mut plant_vec[..na], &mut filter_vec[..na]);
    let mut ccc = match coupling {
        Some(c) => {
            validate_coupling(c, n_ref, na)?;
            let limit = axes.iter().map(|a| a.dac.max_counts).fold(f64::INFINITY, f64::min);
            Some((Pid::new(c.gains, cfg.slave_period, limit, "contour")?, c))
        }
        None => None,
    };
    // The budget, checked on the most rows the run can reach before anything is allocated.
    let rows = max_rows(n_ref, cfg);
    let cols = run_columns(na);
    budget::check_run(
        "machine run",
        rows * cols as f64,
        &format!("{} rows x {cols} columns", budget::size_text(rows)),
    )?;
    // Within the budget every count below fits a usize; saturate anyway so that no sum can wrap.
    let settle_steps = (cfg.settle_time / dt).round() as usize;
    let timeout_steps = (cfg.hold_timeout / dt).ceil() as usize;
    let max_steps = (cfg.max_time / dt).ceil() as usize;
    let cap = (n_ref.saturating_add(settle_steps).saturating_add(1)).min(max_steps.saturating_add(1)).min(rows as usize);
    let mut run = Run::with_capacity(na, cap);
    let (mut sign_vec, mut measured_vec) = (vec![0.0f64; na], vec![0.0f64; na]);
    let (sign_v, measured) = (&mut sign_vec[..na], &mut measured_vec[..na]);
    let last = n_ref - 1;
    let mut idx = 0usize;
    let mut held_for = 0usize;
    let mut held_total = 0usize;
    let mut finished_at: Option<usize> = None;
    let mut k = 0usize;
    loop {
        let t = k as f64 * dt;
        for i in 0..na {
            measured[i] = axes[i].encoder.measure(plants[i].theta());
        }
        let holder = line_holder::<N>(axes, &refs, cfg, measured, sign_v, idx, finished_at.is_some());
        let line_high = holder.is_none();
        if finished_at.is_none() {
            if line_high {
                held_for = 0;
                if idx < last {
                    idx += 1;
                } else {
                    finished_at = Some(k);
                    run.traverse_time = Some(t);
                }
            } else {
                held_for += 1;
                held_total += 1;
                if held_for > timeout_steps {
                    run.status = Status::FeedHoldTimeout { axis: holder.unwrap_or(0), time: t };
                    break;
                }
            }
        }
        if let Some(f) = finished_at {
            if k >= f.saturating_add(settle_steps) {
                // Record the final instant (a divergence found there sets the status itself), then stop.
                let now = Instant { idx, t, line_high, at_rest: true };
                let _ = record_row::<N, FULL>(&mut run, axes, &refs, plants, filters, &mut ccc, measured, now, cfg, false);
                break;
            }
        }
        if k >= max_steps {
            run.status = Status::TimeLimit { time: t };
            break;
        }
        let now = Instant { idx, t, line_high, at_rest: finished_at.is_some() };
        if record_row::<N, FULL>(&mut run, axes, &refs, plants, filters, &mut ccc, measured, now, cfg, true).is_err() {
            break;
        }
        k += 1;
    }
    run.hold_time = held_total as f64 * dt;
    Ok(run)
}

/// Each slave's plant and control law (the lead-lag filter of eq 3.3, or a PID), at rest on its first
/// reference sample.
fn slaves(axes: &[AxisConfig], refs: &References<'_>, cfg: &MachineConfig) -> Result<(Vec<DcServo>, Vec<Law>)> {
    let mut plants = Vec::with_capacity(axes.len());
    let mut filters = Vec::with_capacity(axes.len());
    for (a, &start) in axes.iter().zip(&refs.position[..axes.len()]) {
        plants.push(DcServo::new(a.plant, start, a.disturbance.clone(), a.clamp, &a.name)?);
        filters.push(match a.pid {
            Some(g) => Law::Pid(Pid::new(g, cfg.slave_period, a.dac.max_counts, &a.name)?),
            None => {
                let (kp, aa, bb) = a.filter;
                Law::LeadLag(LeadLag::new(kp, aa, bb, &a.name)?)
            }
        });
    }
    Ok((plants, filters))
}

/// The first axis that holds the state line low on the sample `idx` currently issued (Seethaler 1993,
/// eqs 3.12-3.15; `errflag.m`), or None when the line is high. `sign_v` keeps each axis's last sign of
/// velocity; once the reference is traversed (`at_rest`) it stands still and its velocity is zero.
fn line_holder<const N: usize>(
    axes: &[AxisConfig],
    refs: &References<'_>,
    cfg: &MachineConfig,
    measured: &[f64],
    sign_v: &mut [f64],
    idx: usize,
    at_rest: bool,
) -> Option<usize> {
    let na = axes_n::<N>(axes.len());
    let (axes, measured, sign_v) = (&axes[..na], &measured[..na], &mut sign_v[..na]);
    let (position, velocity) = (&refs.position[idx * na..][..na], &refs.velocity[idx * na..][..na]);
    let mut holder = None;
    for i in 0..na {
        let v = if at_rest { 0.0 } else { velocity[i] };
        if v != 0.0 {
            sign_v[i] = v.signum();
        }
        let e = position[i] - measured[i] + axes[i].feedforward_lag * v;
        if holder.is_none() && cfg.criterion.holds(e, v, sign_v[i], &axes[i].allowance) {
            holder = Some(i);
        }
    }
    holder
}

/// Most axes of a run recorded for its figures only ([`simulate_rows_for_figures`]).
const LEAN_AXES: usize = 8;

/// One slave instant: the reference sample issued, the time, the state line, and whether the last
/// sample has been issued (then the reference stands still and its velocity is zero).
#[derive(Clone, Copy)]
struct Instant {
    idx: usize,
    t: f64,
    line_high: bool,
    at_rest: bool,
}

/// Run every slave's filter and D/A for the instant `now`, record the row, and (if `advance`) integrate
/// the plants over the next period. A divergence sets the status and returns `Err(())` without recording.
#[allow(clippy::too_many_arguments)]
#[inline]
fn record_row<const N: usize, const FULL: bool>(
    run: &mut Run,
    axes: &[AxisConfig],
    refs: &References<'_>,
    plants: &mut [DcServo],
    filters: &mut [Law],
    ccc: &mut Option<(Pid, &CrossCoupling)>,
    measured: &[f64],
    now: Instant,
    cfg: &MachineConfig,
    advance: bool,
) -> std::result::Result<(), ()> {
    let Instant { idx, t, line_high, at_rest } = now;
    let na = axes_n::<N>(axes.len());
    let (axes, plants, filters, measured) = (&axes[..na], &mut plants[..na], &mut filters[..na], &measured[..na]);
    let base = run.position.len();
    let (position, velocity) = (&refs.position[idx * na..][..na], &refs.velocity[idx * na..][..na]);
    // The contour error and its PID's correction, shared out along the coupling coefficients.
    let correction = match ccc {
        Some((pid, c)) => {
            let row = &c.coefficients[idx * na..(idx + 1) * na];
            let err = |i: usize| position[i] - measured[i];
            let mut eps: f64 = (0..na).map(|i| row[i] * err(i)).sum();
            if !c.tangents.is_empty() {
                let t = &c.tangents[idx * na..(idx + 1) * na];
                let along: f64 = (0..na).map(|i| t[i] * err(i)).sum();
                eps += 0.5 * c.curvature[idx] * along * along;
            }
            Some((pid.step(eps, 0.0), row))
        }
        None => None,
    };
    // Without the full record the row's voltages wait here for the plants (machines of up to
    // LEAN_AXES axes; a larger one is recorded in full).
    let lean = !FULL && na <= LEAN_AXES;
    let mut row_volts = [0.0f64; LEAN_AXES];
    for i in 0..na {
        let e = position[i] - measured[i];
        let v = if at_rest { 0.0 } else { velocity[i] };
        let e_loop = e + axes[i].feedforward_lag * v;
        let mut o = filters[i].step(e_loop, v);
        if let Some((u, row)) = correction {
            o += row[i] * u;
        }
        let volts = axes[i].dac.volts(o);
        let theta = plants[i].theta();
        let current = plants[i].current();
        let finite = theta.is_finite() && plants[i].omega().is_finite() && o.is_finite() && volts.is_finite() && current.is_finite();
        // A filter output a million times past the D/A range cannot come back in any useful time: an
        // unstable filter (a pole outside the unit circle) is caught here before it overflows.
        let runaway = o.abs() > 1e6 * axes[i].dac.max_counts;
        if !finite || runaway || e.abs() > cfg.divergence_limit {
            // Drop this row's partial values so that no non-finite number reaches the output.
            run.position.truncate(base);
            run.error.truncate(base);
            run.filter_output.truncate(base);
            run.voltage.truncate(base);
            run.current.truncate(base);
            let time = run.time.last().copied().unwrap_or(0.0);
            run.status = Status::Diverged { axis: i, time };
            return Err(());
        }
        run.position.push(theta);
        run.error.push(e);
        if lean {
            row_volts[i] = volts;
        } else {
            run.filter_output.push(o);
            run.voltage.push(volts);
        }
        run.current.push(current);
    }
    run.time.push(t);
    if !lean {
        run.reference_index.push(idx as u32);
        run.state_line.push(line_high as u8);
    }
    if advance {
        for i in 0..na {
            let volts = if lean { row_volts[i] } else { run.voltage[base + i] };
            plants[i].step(volts, t, cfg.slave_period, cfg.substeps, cfg.method);
        }
    }
    Ok(())
}
