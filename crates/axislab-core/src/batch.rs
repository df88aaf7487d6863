//! Many runs of one machine in one call: the state-line settings, the filters and the reference vary
//! from point to point, every point runs [`crate::machine::simulate_rows`] (the same code, so the same
//! numbers as a single run), and only each point's figures are kept (no time series).
//!
//! The figures are those `axislab.contour.run.Run` reports for a run of the master/slave machine
//! (Seethaler 1993, chapter 3): how the run ended, the traverse and hold times, the settling after the
//! traverse, the largest and RMS distance from the polyline through the slave reference (section 4.1.5),
//! the stop error (the final overshoot past the end point, kept apart from the path error), the peak
//! current and the time at the current limit. Each is computed as that class computes it, operation for
//! operation (the RMS with numpy's pairwise summation, [`pairwise_sum`]), so that a point's figures are
//! bit for bit those of `Machine.run` on the same configuration.
//!
//! Points are spread over a rayon pool of `threads` workers. A point that diverges, holds past the
//! timeout or reaches the time limit is recorded with that status; a point the core refuses (a filter
//! it cannot run, a reference index out of range) is recorded as [`BatchStatus::Invalid`] with the
//! refusal, and the other points go on.

use rayon::prelude::*;

use crate::error::{invalid, Error, Result};
use crate::feed_hold::{Allowance, Criterion};
use crate::machine::{simulate_rows_for_figures, AxisConfig, MachineConfig, References, Run, Status};
use crate::metrics::distance_to_polyline;
use crate::segment_tree::{SegmentTree, BATCH};

/// One shared reference of a batch: the slave reference the machine runs, the polyline its path error
/// is measured against, and the settings that come with the reference (its slave period and time limit).
#[derive(Debug, Clone, Copy)]
pub struct BatchReference<'a> {
    /// The commanded slave reference, `(samples, axes)` rows.
    pub refs: References<'a>,
    /// The slave reference path the path error is measured against, `(samples, axes)` rows (the
    /// commanded reference itself unless a mismatch compensation or a prefilter changed the commands).
    pub path: &'a [f64],
    /// The master polyline (`(master samples, axes)` rows) to measure the path error against as well,
    /// if asked (`Run.path_error_master`; it costs a second search).
    pub master: Option<&'a [f64]>,
    /// Slave period ΔT [s] the reference was interpolated for.
    pub slave_period: f64,
    /// Upper bound on the simulated time [s].
    pub max_time: f64,
}

/// The per-point inputs, as flat arrays: `reference` and `criterion` one value per point, the rest one
/// row of `n_axes` values per point (`point * n_axes + axis`).
#[derive(Debug, Clone, Copy)]
pub struct BatchPoints<'a> {
    /// Index of the point's reference in the batch's references.
    pub reference: &'a [u32],
    /// State-line criterion per point ([`criterion_code`]).
    pub criterion: &'a [u8],
    /// Lead-lag filter `Kp` (Seethaler 1993, eq 3.3) per point and axis.
    pub kp: &'a [f64],
    /// Lead-lag filter `A` per point and axis.
    pub a: &'a [f64],
    /// Lead-lag filter `B` per point and axis.
    pub b: &'a [f64],
    /// Phase lag `φ` [s] of the allowed error (allowance × ramp lag, eq 3.8) per point and axis.
    pub phase_lag: &'a [f64],
    /// `δ_static` [BLU] per point and axis.
    pub delta_static: &'a [f64],
    /// Velocity feedforward gain [s] per point and axis (0 for none).
    pub feedforward_lag: &'a [f64],
}

impl BatchPoints<'_> {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.reference.len()
    }
    /// Whether there is no point.
    pub fn is_empty(&self) -> bool {
        self.reference.is_empty()
    }
}

/// How a run is judged once the core has ended it (what `Machine` and `Run` add to the core's status).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judging {
    /// Following error [BLU] within which an axis counts as settled.
    pub settle_band: f64,
    /// A path tolerance [BLU]: a run whose path or stop error exceeds it is `OutOfTolerance`.
    pub tolerance: Option<f64>,
}

/// How a point ended: the core's [`Status`], then what the judging adds, or a refused point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum BatchStatus {
    /// Traversed and settled (and within the tolerance, if one is given).
    Ok = 0,
    /// The state line stayed low longer than the hold timeout.
    FeedHoldTimeout = 1,
    /// A state left its bounds.
    Diverged = 2,
    /// The time limit was reached before the traverse.
    TimeLimit = 3,
    /// The path or stop error exceeded the tolerance.
    OutOfTolerance = 4,
    /// The axes did not settle within the settle time.
    NotSettled = 5,
    /// The core refused the point's parameters.
    Invalid = 6,
}

/// Points run between two layouts of their results into the output arrays.
const CHUNK: usize = 1 << 14;

/// The status names, indexed by [`BatchStatus`] code (those of `Run.status`, and `invalid`).
pub const STATUS_NAMES: [&str; 7] =
    ["ok", "feed_hold_timeout", "diverged", "time_limit", "out_of_tolerance", "not_settled", "invalid"];

/// The criterion of a point's code: 0 none, 1 static (eq 4.1), 2 absolute (eq 3.12), 3 velocity
/// spline (eq 3.15).
pub fn criterion_code(code: u8) -> Option<Criterion> {
    match code {
        0 => Some(Criterion::None),
        1 => Some(Criterion::Static),
        2 => Some(Criterion::Absolute),
        3 => Some(Criterion::VelocitySpline),
        _ => None,
    }
}

/// The figures of one point. Measures of a run with no recorded row (diverged at once) are NaN, as
/// `Run.to_dict` gives None for them; times that do not apply are NaN too.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    /// How the point ended.
    pub status: BatchStatus,
    /// The axis that held the line or diverged (core statuses only), else None.
    pub status_axis: Option<usize>,
    /// When the core stopped the run, where the error beyond tolerance was largest, or the end of an
    /// unsettled run [s]; NaN for an ok run.
    pub status_time: f64,
    /// When the last reference sample was released [s]; NaN if never.
    pub traverse_time: f64,
    /// Time with the state line low [s].
    pub hold_time: f64,
    /// From the traverse until the axes stay within the settle band [s]; NaN if not settled.
    pub settle_time: f64,
    /// Largest distance from the slave reference path, the final overshoot aside [BLU].
    pub max_path_error: f64,
    /// RMS over time of that distance [BLU].
    pub rms_path_error: f64,
    /// Largest overshoot past the end point [BLU].
    pub stop_error: f64,
    /// Largest distance from the master polyline over the same rows [BLU] (NaN if not asked).
    pub max_path_error_master: f64,
    /// RMS distance from the master polyline [BLU] (NaN if not asked).
    pub rms_path_error_master: f64,
    /// Largest current magnitude on any axis [A].
    pub peak_current: f64,
    /// Time with at least one axis at its current limit [s].
    pub saturated_time: f64,
    /// Rows of the run as judged (up to where the axes settled).
    pub steps: usize,
    /// Largest current magnitude per axis [A].
    pub axis_peak_current: Vec<f64>,
}

/// The figures of every point, as arrays (one value per point; `axis_peak_current` one row of `n_axes`
/// per point), and the refusals of the invalid points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BatchFigures {
    /// Number of axes.
    pub n_axes: usize,
    /// [`BatchStatus`] code per point.
    pub status: Vec<u8>,
    /// Axis of the status, -1 for none.
    pub status_axis: Vec<i32>,
    /// See [`Figures`].
    pub status_time: Vec<f64>,
    /// See [`Figures`].
    pub traverse_time: Vec<f64>,
    /// See [`Figures`].
    pub hold_time: Vec<f64>,
    /// See [`Figures`].
    pub settle_time: Vec<f64>,
    /// See [`Figures`].
    pub max_path_error: Vec<f64>,
    /// See [`Figures`].
    pub rms_path_error: Vec<f64>,
    /// See [`Figures`].
    pub stop_error: Vec<f64>,
    /// See [`Figures`].
    pub max_path_error_master: Vec<f64>,
    /// See [`Figures`].
    pub rms_path_error_master: Vec<f64>,
    /// See [`Figures`].
    pub peak_current: Vec<f64>,
    /// See [`Figures`].
    pub saturated_time: Vec<f64>,
    /// See [`Figures`].
    pub steps: Vec<u32>,
    /// Peak current per point and axis.
    pub axis_peak_current: Vec<f64>,
    /// `(point, refusal)` of every invalid point, in point order.
    pub invalid: Vec<(usize, Error)>,
}

impl BatchFigures {
    fn with_capacity(n: usize, na: usize) -> Self {
        BatchFigures {
            n_axes: na,
            status: Vec::with_capacity(n),
            status_axis: Vec::with_capacity(n),
            status_time: Vec::with_capacity(n),
            traverse_time: Vec::with_capacity(n),
            hold_time: Vec::with_capacity(n),
            settle_time: Vec::with_capacity(n),
            max_path_error: Vec::with_capacity(n),
            rms_path_error: Vec::with_capacity(n),
            stop_error: Vec::with_capacity(n),
            max_path_error_master: Vec::with_capacity(n),
            rms_path_error_master: Vec::with_capacity(n),
            peak_current: Vec::with_capacity(n),
            saturated_time: Vec::with_capacity(n),
            steps: Vec::with_capacity(n),
            axis_peak_current: Vec::with_capacity(n * na),
            invalid: Vec::new(),
        }
    }

    fn push(&mut self, index: usize, outcome: Result<Figures>) {
        let f = match outcome {
            Ok(f) => f,
            Err(e) => {
                self.invalid.push((index, e));
                invalid_figures(self.n_axes)
            }
        };
        self.status.push(f.status as u8);
        self.status_axis.push(f.status_axis.map_or(-1, |a| a as i32));
        self.status_time.push(f.status_time);
        self.traverse_time.push(f.traverse_time);
        self.hold_time.push(f.hold_time);
        self.settle_time.push(f.settle_time);
        self.max_path_error.push(f.max_path_error);
        self.rms_path_error.push(f.rms_path_error);
        self.stop_error.push(f.stop_error);
        self.max_path_error_master.push(f.max_path_error_master);
        self.rms_path_error_master.push(f.rms_path_error_master);
        self.peak_current.push(f.peak_current);
        self.saturated_time.push(f.saturated_time);
        self.steps.push(f.steps as u32);
        self.axis_peak_current.extend_from_slice(&f.axis_peak_current);
    }
}

fn invalid_figures(na: usize) -> Figures {
    Figures {
        status: BatchStatus::Invalid,
        status_axis: None,
        status_time: f64::NAN,
        traverse_time: f64::NAN,
        hold_time: f64::NAN,
        settle_time: f64::NAN,
        max_path_error: f64::NAN,
        rms_path_error: f64::NAN,
        stop_error: f64::NAN,
        max_path_error_master: f64::NAN,
        rms_path_error_master: f64::NAN,
        peak_current: f64::NAN,
        saturated_time: f64::NAN,
        steps: 0,
        axis_peak_current: vec![f64::NAN; na],
    }
}

/// The slave reference path of one reference, indexed once for all the points that run it.
struct PathIndex<'a> {
    path: &'a [f64],
    tree: SegmentTree<'a>,
    /// The coordinate magnitude the tree's rounding margin covers (twice the path's).
    scale: f64,
}

impl<'a> PathIndex<'a> {
    fn new(path: &'a [f64], na: usize) -> Self {
        let scale = 2.0 * path.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        PathIndex { path, tree: SegmentTree::new(path, na, scale), scale }
    }

    /// [`distance_to_polyline`] of the points: the same numbers (both are the exhaustive minimum, bit for
    /// bit, whenever the tree's margin covers the points), without building a tree per run; points beyond
    /// the margin get a tree of their own, as `distance_to_polyline` builds it.
    fn distances(&self, points: &[f64], na: usize) -> Result<Vec<f64>> {
        let scale = points.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(scale <= self.scale) {
            return distance_to_polyline(points, self.path, na);
        }
        let mut out = vec![0.0; points.len() / na];
        let (mut hint, mut scratch) = (0usize, self.tree.batch_scratch());
        for (batch, d) in points.chunks(BATCH * na).zip(out.chunks_mut(BATCH)) {
            self.tree.nearest_batch(batch, &mut hint, d, &mut scratch);
            for v in d.iter_mut() {
                *v = v.sqrt();
            }
        }
        Ok(out)
    }
}

/// Check the arrays' lengths against the point count and the axes, and each reference's shape.
fn check_batch(axes: &[AxisConfig], references: &[BatchReference<'_>], points: &BatchPoints<'_>) -> Result<()> {
    let (n, na) = (points.len(), axes.len());
    if na == 0 {
        return Err(invalid("axes", 0, "at least one axis"));
    }
    if points.criterion.len() != n {
        return Err(invalid("criterion", format!("{} values", points.criterion.len()), format!("{n}, one per point")));
    }
    for (name, values) in [
        ("kp", points.kp),
        ("a", points.a),
        ("b", points.b),
        ("phase_lag", points.phase_lag),
        ("delta_static", points.delta_static),
        ("feedforward_lag", points.feedforward_lag),
    ] {
        if values.len() != n * na {
            return Err(invalid(
                name,
                format!("{} values", values.len()),
                format!("{} ({n} points x {na} axes)", n * na),
            ));
        }
    }
    for (k, r) in references.iter().enumerate() {
        let master_ok = match r.master {
            Some(m) => m.len() % na == 0 && !m.is_empty(),
            None => true,
        };
        if r.refs.n_axes != na || r.path.len() % na != 0 || r.path.is_empty() || !master_ok {
            return Err(invalid(
                format!("references[{k}]"),
                format!("{} axes, a path of {} values", r.refs.n_axes, r.path.len()),
                format!("{na} axes and a path (and master, if given) of whole rows of {na}, at least one"),
            ));
        }
    }
    Ok(())
}

/// Run every point of the batch on `threads` workers (0: one per core) and return their figures in
/// point order.
///
/// `axes` and `config` are the machine; each point replaces the axes' filters, allowances and
/// feedforward, the criterion, and (through its reference) the slave period and the time limit.
/// The batch itself is refused only for arrays of the wrong length or a reference of the wrong shape;
/// a point's own refusal makes it [`BatchStatus::Invalid`].
pub fn run_batch(
    axes: &[AxisConfig],
    config: &MachineConfig,
    references: &[BatchReference<'_>],
    points: &BatchPoints<'_>,
    judging: &Judging,
    threads: usize,
) -> Result<BatchFigures> {
    check_batch(axes, references, points)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| invalid("threads", threads, format!("a pool that can be started ({e})")))?;
    let n = points.len();
    let na = axes.len();
    let indices: Vec<(PathIndex, Option<PathIndex>)> =
        references.iter().map(|r| (PathIndex::new(r.path, na), r.master.map(|m| PathIndex::new(m, na)))).collect();
    let mut out = BatchFigures::with_capacity(n, axes.len());
    // In chunks, so that the per-point results held before they are laid out as arrays stay a few MB
    // whatever the batch's size (each chunk is thousands of runs: the pool's tail at its end is nothing).
    for start in (0..n).step_by(CHUNK) {
        let outcomes: Vec<Result<Figures>> = pool.install(|| {
            (start..(start + CHUNK).min(n))
                .into_par_iter()
                .with_min_len(16)
                .map_init(|| axes.to_vec(), |mine, p| run_point(mine, config, references, &indices, points, judging, p))
                .collect()
        });
        for (p, o) in (start..).zip(outcomes) {
            out.push(p, o);
        }
    }
    Ok(out)
}

/// One point: its axes and settings written over the worker's copy of the machine, run, and judged.
fn run_point(
    axes: &mut [AxisConfig],
    config: &MachineConfig,
    references: &[BatchReference<'_>],
    indices: &[(PathIndex<'_>, Option<PathIndex<'_>>)],
    points: &BatchPoints<'_>,
    judging: &Judging,
    p: usize,
) -> Result<Figures> {
    let na = axes.len();
    let k = points.reference[p] as usize;
    let reference = references.get(k).ok_or_else(|| {
        invalid("reference", k, format!("an index below {} (the batch's references)", references.len()))
    })?;
    let criterion = criterion_code(points.criterion[p])
        .ok_or_else(|| invalid("criterion", points.criterion[p], "0 (none), 1 (static), 2 (absolute) or 3 (velocity_spline)"))?;
    for (i, a) in axes.iter_mut().enumerate() {
        let j = p * na + i;
        a.filter = (points.kp[j], points.a[j], points.b[j]);
        a.allowance = Allowance { phase_lag: points.phase_lag[j], delta_static: points.delta_static[j] };
        a.feedforward_lag = points.feedforward_lag[j];
    }
    let cfg = MachineConfig { criterion, slave_period: reference.slave_period, max_time: reference.max_time, ..*config };
    let run = simulate_rows_for_figures(axes, reference.refs, &cfg, None)?;
    let (slave, master) = &indices[k];
    let master = master.as_ref().map(|m| move |position: &[f64]| m.distances(position, na));
    judge(&run, axes, &cfg, reference.path, judging, |position| slave.distances(position, na), master)
}

/// Numpy's sum of a contiguous float64 array (`np.add.reduce`: pairwise summation in blocks of 8 below
/// 128 values, halves above), from 0.0: the same number, bit for bit, so that an RMS agrees with
/// `np.sqrt(np.mean(e**2))`.
pub fn pairwise_sum(a: &[f64]) -> f64 {
    let n = a.len();
    if n < 8 {
        let mut res = 0.0;
        for &x in a {
            res += x;
        }
        res
    } else if n <= 128 {
        let mut r = [0.0f64; 8];
        r.copy_from_slice(&a[..8]);
        let mut i = 8;
        while i < n - (n % 8) {
            for j in 0..8 {
                r[j] += a[i + j];
            }
            i += 8;
        }
        let mut res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        while i < n {
            res += a[i];
            i += 1;
        }
        res
    } else {
        let mut n2 = n / 2;
        n2 -= n2 % 8;
        pairwise_sum(&a[..n2]) + pairwise_sum(&a[n2..])
    }
}

/// Python's `round` of a float to an integer (halves to even).
fn round_half_even(x: f64) -> f64 {
    let r = x.round();
    if (x - x.trunc()).abs() == 0.5 {
        2.0 * (x / 2.0).round()
    } else {
        r
    }
}

/// `(settle time, end row)` after the traverse: `axislab.contour.run.settling` on the run's time and
/// following error (the first row from which every axis stays within `band`, then a hold of at least
/// 20 samples or 10 ms); `(None, rows)` when the axes do not settle in the simulated time.
fn settling(run: &Run, traverse: f64, band: f64, period: f64) -> (Option<f64>, usize) {
    let (n, na) = (run.len(), run.n_axes);
    let hold = (round_half_even(0.01 / period) as usize).max(20);
    let from = traverse - 1e-9 * traverse.max(1.0);
    let k0 = run.time.partition_point(|&t| t < from);
    let mut i = k0;
    for r in (k0..n).rev() {
        if run.error[r * na..(r + 1) * na].iter().any(|e| !(e.abs() <= band)) {
            i = r + 1;
            break;
        }
    }
    if i + hold > n {
        return (None, n);
    }
    (Some(run.time[i] - traverse), i + hold)
}

/// Unit direction of the last segment of the path that moves (`_last_direction` of run.py), or None.
fn last_direction(path: &[f64], na: usize) -> Option<Vec<f64>> {
    let m = path.len() / na;
    for s in (1..m).rev() {
        let d: Vec<f64> = (0..na).map(|i| path[s * na + i] - path[(s - 1) * na + i]).collect();
        let mut ss = 0.0;
        for x in &d {
            ss += x * x;
        }
        let norm = ss.sqrt();
        if norm > 0.0 {
            return Some(d.iter().map(|x| x / norm).collect());
        }
    }
    None
}

/// A run's figures, as `axislab.contour.run.Run` computes them from the core's result (`cfg` the run's
/// settings, `path` the slave reference path of its path error, `master` the master polyline if its
/// path error is asked too).
pub fn figures(
    run: &Run,
    axes: &[AxisConfig],
    cfg: &MachineConfig,
    path: &[f64],
    master: Option<&[f64]>,
    judging: &Judging,
) -> Result<Figures> {
    let na = axes.len();
    let master = master.map(|m| move |position: &[f64]| distance_to_polyline(position, m, na));
    judge(run, axes, cfg, path, judging, |position| distance_to_polyline(position, path, na), master)
}

/// [`figures`] with the path error of the judged rows' positions given by `distances`.
fn judge(
    run: &Run,
    axes: &[AxisConfig],
    cfg: &MachineConfig,
    path: &[f64],
    judging: &Judging,
    distances: impl Fn(&[f64]) -> Result<Vec<f64>>,
    master: Option<impl Fn(&[f64]) -> Result<Vec<f64>>>,
) -> Result<Figures> {
    let na = axes.len();
    let (mut status, status_axis, mut status_time) = match run.status {
        Status::Ok => (BatchStatus::Ok, None, f64::NAN),
        Status::FeedHoldTimeout { axis, time } => (BatchStatus::FeedHoldTimeout, Some(axis), time),
        Status::Diverged { axis, time } => (BatchStatus::Diverged, Some(axis), time),
        Status::TimeLimit { time } => (BatchStatus::TimeLimit, None, time),
    };
    let waited = cfg.settle_time > 0.0;
    let (mut settle, mut end) = (None, run.len());
    if let (Status::Ok, Some(t), true) = (run.status, run.traverse_time, waited) {
        (settle, end) = settling(run, t, judging.settle_band, cfg.slave_period);
    }
    let position = &run.position[..end * na];
    let current = &run.current[..end * na];
    let error = if end > 0 { distances(position)? } else { Vec::new() };
    // The rows past the end point, nearest to it: the final stop's overshoot (`Run._beyond_end`).
    let mut beyond = vec![false; end];
    let direction = last_direction(path, na);
    if let (Some(traverse), true, Some(u)) = (run.traverse_time, path.len() / na >= 2, direction) {
        let last = &path[path.len() - na..];
        let (hi, lo) = path.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(h, l), &x| (h.max(x), l.min(x)));
        let scale = 1e-9 * hi.max(-lo).max(1.0);
        let after = run.time[..end].partition_point(|&t| t <= traverse);
        for r in after..end {
            let (mut along, mut ss) = (0.0, 0.0);
            for i in 0..na {
                let rel = position[r * na + i] - last[i];
                along += rel * u[i];
                ss += rel * rel;
            }
            let to_end = ss.sqrt();
            beyond[r] = along > 0.0 && (error[r] - to_end).abs() <= scale + 1e-9 * to_end;
        }
    }
    let (mut max_e, mut stop) = (0.0f64, 0.0f64);
    let mut squares = Vec::with_capacity(end);
    for (r, &e) in error.iter().enumerate() {
        if beyond[r] {
            stop = stop.max(e);
        } else {
            max_e = max_e.max(e);
            squares.push(e * e);
        }
    }
    let rms = if squares.is_empty() { 0.0 } else { (pairwise_sum(&squares) / squares.len() as f64).sqrt() };
    // The master polyline's error over the same rows (the final overshoot aside, as `Run` takes it).
    let (mut max_master, mut rms_master) = (f64::NAN, f64::NAN);
    if let (Some(distances), true) = (master, end > 0) {
        let d = distances(position)?;
        squares.clear();
        max_master = 0.0;
        for (r, &e) in d.iter().enumerate() {
            if !beyond[r] {
                max_master = max_master.max(e);
                squares.push(e * e);
            }
        }
        rms_master = if squares.is_empty() { 0.0 } else { (pairwise_sum(&squares) / squares.len() as f64).sqrt() };
    }
    if status == BatchStatus::Ok {
        if judging.tolerance.is_some_and(|tol| max_e.max(stop) > tol) {
            status = BatchStatus::OutOfTolerance;
            // The first row of the largest error (np.argmax of max(e, 0)).
            let mut worst = 0;
            for (r, &e) in error.iter().enumerate() {
                if e.max(0.0) > error[worst].max(0.0) {
                    worst = r;
                }
            }
            status_time = run.time[worst];
        } else if run.traverse_time.is_some() && settle.is_none() && waited {
            status = BatchStatus::NotSettled;
            status_time = run.time[end - 1];
        }
    }
    let limits: Vec<f64> = axes.iter().map(|a| a.plant.current_limit * (1.0 - 1e-9)).collect();
    let mut axis_peak = vec![0.0f64; na];
    let mut saturated = 0usize;
    for row in current.chunks_exact(na) {
        let mut at_limit = false;
        for i in 0..na {
            axis_peak[i] = axis_peak[i].max(row[i].abs());
            at_limit |= row[i].abs() >= limits[i];
        }
        saturated += at_limit as usize;
    }
    let peak = axis_peak.iter().fold(0.0f64, |m, &x| m.max(x));
    let measured = |x: f64| if end > 0 { x } else { f64::NAN };
    Ok(Figures {
        status,
        status_axis: if matches!(status, BatchStatus::FeedHoldTimeout | BatchStatus::Diverged) { status_axis } else { None },
        status_time,
        traverse_time: run.traverse_time.unwrap_or(f64::NAN),
        hold_time: run.hold_time,
        settle_time: settle.unwrap_or(f64::NAN),
        max_path_error: measured(max_e),
        rms_path_error: measured(rms),
        stop_error: measured(stop),
        max_path_error_master: max_master,
        rms_path_error_master: rms_master,
        peak_current: measured(peak),
        saturated_time: measured(saturated as f64 * cfg.slave_period),
        steps: end,
        axis_peak_current: if end > 0 { axis_peak } else { vec![f64::NAN; na] },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairwise_sum_is_numpys_order() {
        // 0.1 added 200 times: sequential summation gives 20.000000000000014 (Python's sum([0.1] * 200));
        // numpy's pairwise order gives 20.0 (np.sum(np.full(200, 0.1)) on numpy 2.4).
        let a = vec![0.1f64; 200];
        let sequential = a.iter().fold(0.0, |s, x| s + x);
        assert_ne!(pairwise_sum(&a), sequential);
        assert_eq!(sequential, 20.000000000000014);
        assert_eq!(pairwise_sum(&a), 20.0);
        assert_eq!(pairwise_sum(&[1.0, 2.0, 3.0]), 6.0);
        assert_eq!(pairwise_sum(&[]), 0.0);
    }

    #[test]
    fn python_round_halves_to_even() {
        assert_eq!(round_half_even(20.0), 20.0);
        assert_eq!(round_half_even(2.5), 2.0);
        assert_eq!(round_half_even(3.5), 4.0);
        assert_eq!(round_half_even(3.4), 3.0);
    }
}
