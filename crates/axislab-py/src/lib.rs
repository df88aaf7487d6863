//! Python bindings of axislab-core (`axislab._core`): conversion and error mapping only, no numerics.
//!
//! Every refusal, the core's and the bindings' own, reaches Python as one exception class,
//! `axislab._core.CoreInputError`, created here at import as a subclass of `axislab.exceptions.InputError`
//! (itself a `ValueError`), with the core error's fields as `key`, `value` and `expected` (`to_py`, the one mapping).
//! Scalars arrive through `Real` and `Int` so that an out-of-range Python int is refused by name
//! instead of raising `OverflowError`; arrays are borrowed when contiguous and copied otherwise.

use std::borrow::Cow;

use axislab_core::actuator::{self, ActuatorConfig, ActuatorStatus, GainSign, PaschController};
use axislab_core::axis::{table::Table, Dac, DcServoParams, Disturbance, DisturbanceVariable, Encoder, HybridParams};
use axislab_core::batch::{self, BatchPoints, BatchReference, Judging};
use axislab_core::budget;
use axislab_core::control::{DifferenceFeedback, DiscreteTf, PidCard, PidGains};
use axislab_core::error::invalid;
use axislab_core::feed_hold::{Allowance, Criterion};
use axislab_core::integrate::Method;
use axislab_core::interp::{self, PositionSpline};
use axislab_core::lti::DiscreteLti;
use axislab_core::machine::{self, AxisConfig, CrossCoupling, MachineConfig, References, Status};
use axislab_core::profile::{self, Profile};
use axislab_core::sampled_loop::{self as sampled, Controller, LoopConfig, LoopStatus};
use axislab_core::{metrics, Error};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOverflowError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyDict, PyType};

/// `axislab._core.CoreInputError`, made once at import ([`core_input_error`]).
static CORE_INPUT_ERROR: GILOnceCell<Py<PyType>> = GILOnceCell::new();

/// The docstring of `CoreInputError`.
const CORE_INPUT_ERROR_DOC: &std::ffi::CStr = pyo3::ffi::c_str!(
    "A value refused by the compiled core, named with its key, its value (as text) and what was expected.\n\n\
     Subclasses axislab.exceptions.InputError (a ValueError): the message is\n\
     ``\"{key} = {value}: expected {expected}\"``."
);

/// The exception class, created on first use with `axislab.exceptions.InputError` as its base.
fn core_input_error(py: Python<'_>) -> PyResult<&Py<PyType>> {
    CORE_INPUT_ERROR.get_or_try_init(py, || {
        let base = py.import("axislab.exceptions")?.getattr("InputError")?.downcast_into::<PyType>()?;
        PyErr::new_type(
            py,
            pyo3::ffi::c_str!("axislab._core.CoreInputError"),
            Some(CORE_INPUT_ERROR_DOC),
            Some(&base),
            None,
        )
    })
}

/// The one place where core errors become Python exceptions: a `CoreInputError` with `key`, `value`
/// and `expected` set from the error's fields and the message `"{key} = {value}: expected {expected}"`.
fn to_py(e: Error) -> PyErr {
    Python::with_gil(|py| {
        let made = core_input_error(py).and_then(|ty| {
            let kwargs = PyDict::new(py);
            kwargs.set_item("message", e.to_string())?;
            ty.bind(py).call((e.key(), e.value(), e.expected()), Some(&kwargs))
        });
        match made {
            Ok(instance) => PyErr::from_value(instance),
            // Only if axislab.exceptions cannot be imported: still a ValueError with the same text.
            Err(_) => PyValueError::new_err(e.to_string()),
        }
    })
}

/// A refusal by the bindings themselves (a shape, a name, a count), raised like the core's.
fn bad(name: &str, value: impl std::fmt::Display, expected: impl Into<String>) -> PyErr {
    to_py(invalid(name, value, expected))
}

/// A float argument. A Python int too large for a float is taken as ±infinity (which every finiteness
/// check then refuses by name) instead of raising `OverflowError`; other types raise `TypeError`.
#[derive(Debug, Clone, Copy)]
struct Real(f64);

impl<'py> FromPyObject<'py> for Real {
    fn extract_bound(ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        match ob.extract::<f64>() {
            Ok(x) => Ok(Real(x)),
            Err(e) if e.is_instance_of::<PyOverflowError>(ob.py()) => {
                Ok(Real(if ob.lt(0)? { f64::NEG_INFINITY } else { f64::INFINITY }))
            }
            Err(e) => Err(e),
        }
    }
}

/// A sequence of floats, each as [`Real`].
#[derive(Debug, Clone, Default)]
struct Reals(Vec<f64>);

impl<'py> FromPyObject<'py> for Reals {
    fn extract_bound(ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        Ok(Reals(ob.extract::<Vec<Real>>()?.into_iter().map(|r| r.0).collect()))
    }
}

/// An integer argument: its value when it fits an `i64`, else its text for the message (so that
/// `-1` or `10**400` for a count is refused by name, not with `OverflowError`).
#[derive(Debug, Clone)]
struct Int(Result<i64, String>);

impl<'py> FromPyObject<'py> for Int {
    fn extract_bound(ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        match ob.extract::<i64>() {
            Ok(n) => Ok(Int(Ok(n))),
            Err(e) if e.is_instance_of::<PyOverflowError>(ob.py()) => {
                let text = ob.str().map(|s| s.to_string()).unwrap_or_default();
                let text = if !text.is_empty() && text.len() <= 30 {
                    text
                } else {
                    let bits = ob.call_method0("bit_length").and_then(|b| b.extract::<u64>()).unwrap_or(0);
                    format!("an integer of {bits} bits")
                };
                Ok(Int(Err(text)))
            }
            Err(e) => Err(e),
        }
    }
}

impl Int {
    /// The value as an `i64`, or the typed error naming `name`.
    fn int(&self, name: &str, expected: &str) -> PyResult<i64> {
        match &self.0 {
            Ok(n) => Ok(*n),
            Err(text) => Err(bad(name, text, expected)),
        }
    }

    /// The value as a count (`>= 0`), or the typed error naming `name` with `expected`.
    fn count(&self, name: &str, expected: &str) -> PyResult<usize> {
        match &self.0 {
            Ok(n) => usize::try_from(*n).map_err(|_| bad(name, n, expected)),
            Err(text) => Err(bad(name, text, expected)),
        }
    }
}

/// A 1-D array's values, borrowed when contiguous.
fn values1<'a>(a: &'a PyReadonlyArray1<'_, f64>) -> Cow<'a, [f64]> {
    match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
    }
}

/// A 2-D array's values in row-major order, borrowed when C-contiguous.
fn values2<'a>(a: &'a PyReadonlyArray2<'_, f64>) -> Cow<'a, [f64]> {
    match a.as_slice() {
        Ok(s) if a.is_c_contiguous() => Cow::Borrowed(s),
        _ => Cow::Owned(a.as_array().iter().copied().collect()),
    }
}

/// Refuse a 2-D array whose shape is not `(rows, columns)`; `None` accepts any length on that axis.
fn check_shape(name: &str, shape: &[usize], rows: Option<usize>, columns: usize, expected: &str) -> PyResult<()> {
    if shape[1] != columns || rows.is_some_and(|r| shape[0] != r) {
        return Err(bad(name, format!("an array of shape ({}, {})", shape[0], shape[1]), expected));
    }
    Ok(())
}

/// One axis as a dict of plain numbers (built by `axislab.contour.machine`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct AxisSpec {
    name: String,
    torque_constant: Real,
    inertia: Real,
    amplifier_gain: Real,
    tach_gain: Real,
    encoder_gain: Real,
    current_limit: Real,
    amplifier_time_constant: Real,
    dac_gain: Real,
    dac_max_counts: Real,
    dac_quantize: bool,
    encoder_resolution: Real,
    kp: Real,
    a: Real,
    b: Real,
    phase_lag: Real,
    delta_static: Real,
    feedforward_lag: Real,
    disturbance_variable: Option<String>,
    disturbance_x: Reals,
    disturbance_y: Reals,
    clamp: Option<Real>,
    /// `[Kp, Ki, Kd, FF1, FF2]` of a PID law replacing the lead-lag filter, or None.
    pid: Option<Reals>,
}

/// Machine settings as a dict of plain values.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct ConfigSpec {
    slave_period: Real,
    substeps: Int,
    method: String,
    criterion: String,
    hold_timeout: Real,
    settle_time: Real,
    max_time: Real,
    divergence_limit: Real,
}

/// `[Kp, Ki, Kd, FF1, FF2]` as gains, or the typed error naming `name`.
fn pid_gains(name: &str, g: &[f64]) -> PyResult<PidGains> {
    match *g {
        [kp, ki, kd, ff1, ff2] => Ok(PidGains { kp, ki, kd, ff1, ff2 }),
        _ => Err(bad(name, format!("{g:?}"), "[Kp, Ki, Kd, FF1, FF2]")),
    }
}

fn axis_config(s: AxisSpec) -> PyResult<AxisConfig> {
    let disturbance = match s.disturbance_variable.as_deref() {
        None => None,
        Some(v) => {
            let variable = match v {
                "time" => DisturbanceVariable::Time,
                "position" => DisturbanceVariable::Position,
                other => return Err(bad(&format!("{} disturbance variable", s.name), other, "'time' or 'position'")),
            };
            let table =
                Table::new(&format!("{} disturbance", s.name), s.disturbance_x.0, s.disturbance_y.0).map_err(to_py)?;
            Some(Disturbance { variable, table })
        }
    };
    Ok(AxisConfig {
        plant: DcServoParams {
            torque_constant: s.torque_constant.0,
            inertia: s.inertia.0,
            amplifier_gain: s.amplifier_gain.0,
            tach_gain: s.tach_gain.0,
            encoder_gain: s.encoder_gain.0,
            current_limit: s.current_limit.0,
            amplifier_time_constant: s.amplifier_time_constant.0,
        },
        dac: Dac { gain: s.dac_gain.0, max_counts: s.dac_max_counts.0, quantize: s.dac_quantize },
        encoder: Encoder { resolution: s.encoder_resolution.0 },
        filter: (s.kp.0, s.a.0, s.b.0),
        pid: match &s.pid {
            None => None,
            Some(g) => Some(pid_gains(&format!("{} pid", s.name), &g.0)?),
        },
        allowance: Allowance { phase_lag: s.phase_lag.0, delta_static: s.delta_static.0 },
        feedforward_lag: s.feedforward_lag.0,
        disturbance,
        clamp: s.clamp.map(|c| c.0),
        name: s.name,
    })
}

fn machine_config(c: ConfigSpec) -> PyResult<MachineConfig> {
    let method = match c.method.as_str() {
        "rk2" => Method::Rk2,
        "rk4" => Method::Rk4,
        other => return Err(bad("integration", other, "'rk2' or 'rk4'")),
    };
    let criterion = match c.criterion.as_str() {
        "none" => Criterion::None,
        "static" => Criterion::Static,
        "absolute" => Criterion::Absolute,
        "velocity_spline" => Criterion::VelocitySpline,
        other => return Err(bad("criterion", other, "'none', 'static', 'absolute' or 'velocity_spline'")),
    };
    Ok(MachineConfig {
        slave_period: c.slave_period.0,
        substeps: c.substeps.count("integration substeps", "an integer >= 1")?,
        method,
        criterion,
        hold_timeout: c.hold_timeout.0,
        settle_time: c.settle_time.0,
        max_time: c.max_time.0,
        divergence_limit: c.divergence_limit.0,
    })
}

/// Slave reference `(position, velocity)` of one axis from its master samples (Seethaler 1993: the
/// position spline of eq 3.9 or eqs A2.1-A2.10, the velocity spline of eq 3.11; see
/// `axislab_core::interp::interpolate`).
#[pyfunction]
#[pyo3(signature = (master, steps, master_period, spline, max_acceleration, velocity_average))]
fn interpolate<'py>(
    py: Python<'py>,
    master: PyReadonlyArray1<'py, f64>,
    steps: Int,
    master_period: Real,
    spline: &str,
    max_acceleration: Real,
    velocity_average: Int,
) -> PyResult<ProfileArrays<'py>> {
    let spline = match spline {
        "constant_acceleration" => PositionSpline::ConstantAcceleration,
        "constant_jerk" => PositionSpline::ConstantJerk { max_acceleration: max_acceleration.0 },
        other => return Err(bad("spline", other, "'constant_acceleration' or 'constant_jerk'")),
    };
    let steps = steps.count("steps", "at least 1 slave step per master period")?;
    let average = velocity_average.count(
        "velocity spline average",
        &format!("an even number of master periods from 2 to {}", interp::MAX_VELOCITY_AVERAGE),
    )?;
    let x = values1(&master);
    // Without the GIL, so that a machine's axes can be interpolated on threads at once.
    let r = py.allow_threads(|| interp::interpolate(&x, steps, master_period.0, spline, average)).map_err(to_py)?;
    Ok((r.position.into_pyarray(py), r.velocity.into_pyarray(py)))
}

/// A run's interleaved series (`row * n + column`) as a `(rows, n)` array.
fn rows<'py>(py: Python<'py>, v: Vec<f64>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let r = v.len().checked_div(n).unwrap_or(0);
    let a = Array2::from_shape_vec((r, n), v).map_err(|e| bad("run columns", n, format!("whole rows ({e})")))?;
    Ok(a.into_pyarray(py))
}

/// The cross-coupling tuple of [`simulate`]: gains, normals, tangents or None, curvature or None.
type CouplingSpec<'py> = (Reals, PyReadonlyArray2<'py, f64>, Option<PyReadonlyArray2<'py, f64>>, Option<Reals>);

/// Check the coupling's shapes against the reference (`n` samples, `na` axes) and flatten it.
fn cross_coupling(c: CouplingSpec<'_>, n: usize, na: usize) -> PyResult<CrossCoupling> {
    let (g, normals, tangents, curvature) = c;
    let expected = format!("an array of shape ({n}, {na}), one row per reference sample");
    check_shape("coupling normals", normals.shape(), Some(n), na, &expected)?;
    if let Some(t) = &tangents {
        check_shape("coupling tangents", t.shape(), Some(n), na, &expected)?;
    }
    if tangents.is_some() != curvature.is_some() {
        return Err(bad(
            "coupling curvature",
            if curvature.is_some() { "given without tangents" } else { "None with tangents given" },
            "tangents and curvature together (the variable-gain form) or neither",
        ));
    }
    if let Some(k) = &curvature {
        if k.0.len() != n {
            return Err(bad("coupling curvature", format!("{} values", k.0.len()), format!("{n} values, one per sample")));
        }
    }
    Ok(CrossCoupling {
        gains: pid_gains("coupling gains", &g.0)?,
        coefficients: values2(&normals).into_owned(),
        tangents: tangents.as_ref().map(|t| values2(t).into_owned()).unwrap_or_default(),
        curvature: curvature.map(|k| k.0).unwrap_or_default(),
    })
}

/// Run the master/slave machine (Seethaler 1993, chapter 3; see `axislab_core::machine::simulate_rows`);
/// returns a dict of arrays. The reference position is not among them: row `k`'s is `reference[reference_index[k]]`. `coupling` is `(gains [Kp, Ki, Kd, FF1, FF2], normals (samples, axes),
/// tangents (samples, axes) or None, curvature (samples) or None)` for cross-coupled control (section 2.6;
/// tangents and curvature: the variable-gain form).
#[pyfunction]
#[pyo3(signature = (axes, reference, velocity, config, coupling=None))]
fn simulate<'py>(
    py: Python<'py>,
    axes: Vec<AxisSpec>,
    reference: PyReadonlyArray2<'py, f64>,
    velocity: PyReadonlyArray2<'py, f64>,
    config: ConfigSpec,
    coupling: Option<CouplingSpec<'py>>,
) -> PyResult<Bound<'py, PyDict>> {
    let axes: Vec<AxisConfig> = axes.into_iter().map(axis_config).collect::<PyResult<_>>()?;
    let cfg = machine_config(config)?;
    let na = axes.len();
    if na == 0 {
        return Err(bad("axes", "0 axes", "at least one axis"));
    }
    let n = reference.shape()[0];
    let expected = format!("an array of shape (samples >= 1, {na}), one column per axis");
    check_shape("reference", reference.shape(), None, na, &expected)?;
    if n == 0 {
        return Err(bad("reference", format!("an array of shape (0, {na})"), expected));
    }
    check_shape("velocity", velocity.shape(), Some(n), na, &format!("an array of shape ({n}, {na}), as the reference"))?;
    // Borrowed as the (samples, axes) rows the core reads, not copied: an hour's reference is 0.36 GB.
    let (pos, vel) = (values2(&reference), values2(&velocity));
    let refs = References { n_axes: na, position: &pos, velocity: &vel };
    let coupling = coupling.map(|c| cross_coupling(c, n, na)).transpose()?;
    let run = py
        .allow_threads(|| machine::simulate_rows(&axes, refs, &cfg, coupling.as_ref()))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    let (status, axis, time) = match run.status {
        Status::Ok => ("ok", None, None),
        Status::FeedHoldTimeout { axis, time } => ("feed_hold_timeout", Some(axis), Some(time)),
        Status::Diverged { axis, time } => ("diverged", Some(axis), Some(time)),
        Status::TimeLimit { time } => ("time_limit", None, Some(time)),
    };
    d.set_item("status", status)?;
    d.set_item("status_axis", axis)?;
    d.set_item("status_time", time)?;
    d.set_item("traverse_time", run.traverse_time)?;
    d.set_item("hold_time", run.hold_time)?;
    d.set_item("time", run.time.into_pyarray(py))?;
    d.set_item("reference_index", run.reference_index.into_pyarray(py))?;
    d.set_item("state_line", run.state_line.into_pyarray(py))?;
    d.set_item("position", rows(py, run.position, na)?)?;
    d.set_item("error", rows(py, run.error, na)?)?;
    d.set_item("filter_output", rows(py, run.filter_output, na)?)?;
    d.set_item("voltage", rows(py, run.voltage, na)?)?;
    d.set_item("current", rows(py, run.current, na)?)?;
    Ok(d)
}

/// One shared reference of [`simulate_batch`]: commanded position and velocity `(samples, axes)`, the
/// slave reference path the path error is measured against `(samples, axes)`, the slave period [s], the
/// time limit [s], and the master polyline `(master samples, axes)` or None.
type BatchReferenceSpec<'py> = (
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray2<'py, f64>,
    Real,
    Real,
    Option<PyReadonlyArray2<'py, f64>>,
);

/// A `(points, axes)` array of per-point values, refused by name if its shape is not that.
fn point_rows<'a>(name: &str, a: &'a PyReadonlyArray2<'_, f64>, n: usize, na: usize) -> PyResult<Cow<'a, [f64]>> {
    check_shape(name, a.shape(), Some(n), na, &format!("an array of shape ({n}, {na}), one row per point"))?;
    Ok(values2(a))
}

/// Run many configurations of one machine (see `axislab_core::batch::run_batch`) without the GIL, on
/// `threads` workers (None or 0: one per core), recording only each point's figures; returns a dict of arrays
/// (`status` codes indexed into `status_names`, `status_axis` -1 for none, NaN for times and measures
/// that do not apply) and `invalid`, the `(point, message)` of every point the core refused.
///
/// `axes` and `config` are the machine as `simulate` takes them (their filter, allowance, feedforward,
/// criterion, slave period and time limit are replaced point by point); `references` a list of
/// `(position, velocity, path, slave_period, max_time, master or None)`; `reference` (points,) the index of each point's
/// reference; `criterion` (points,) its code (0 none, 1 static, 2 absolute, 3 velocity_spline); the
/// rest `(points, axes)` arrays.
#[pyfunction]
#[pyo3(signature = (axes, config, references, reference, criterion, kp, a, b, phase_lag, delta_static,
                    feedforward_lag, settle_band, tolerance=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn simulate_batch<'py>(
    py: Python<'py>,
    axes: Vec<AxisSpec>,
    config: ConfigSpec,
    references: Vec<BatchReferenceSpec<'py>>,
    reference: PyReadonlyArray1<'py, u32>,
    criterion: PyReadonlyArray1<'py, u8>,
    kp: PyReadonlyArray2<'py, f64>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    phase_lag: PyReadonlyArray2<'py, f64>,
    delta_static: PyReadonlyArray2<'py, f64>,
    feedforward_lag: PyReadonlyArray2<'py, f64>,
    settle_band: Real,
    tolerance: Option<Real>,
    threads: Option<Int>,
) -> PyResult<Bound<'py, PyDict>> {
    let axes: Vec<AxisConfig> = axes.into_iter().map(axis_config).collect::<PyResult<_>>()?;
    let cfg = machine_config(config)?;
    let na = axes.len();
    if na == 0 {
        return Err(bad("axes", "0 axes", "at least one axis"));
    }
    let threads = match threads {
        None => 0,
        Some(t) => t.count("threads", "None or 0 (one per core), or a number of threads >= 1")?,
    };
    let n = reference.len();
    if criterion.len() != n {
        return Err(bad("criterion", format!("{} values", criterion.len()), format!("{n}, one per point")));
    }
    let owned = |x: &PyReadonlyArray1<'py, u32>| x.as_array().iter().copied().collect::<Vec<u32>>();
    let index: Cow<[u32]> = match reference.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(owned(&reference)),
    };
    let codes: Cow<[u8]> = match criterion.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(criterion.as_array().iter().copied().collect()),
    };
    let per_point: Vec<Cow<[f64]>> = [("kp", &kp), ("a", &a), ("b", &b), ("phase_lag", &phase_lag),
        ("delta_static", &delta_static), ("feedforward_lag", &feedforward_lag)]
        .into_iter()
        .map(|(name, x)| point_rows(name, x, n, na))
        .collect::<PyResult<_>>()?;
    let mut arrays = Vec::with_capacity(references.len());
    for (k, (pos, vel, path, _, _, master)) in references.iter().enumerate() {
        let m = pos.shape()[0];
        let expected = format!("an array of shape (samples >= 1, {na}), one column per axis");
        check_shape(&format!("references[{k}] position"), pos.shape(), None, na, &expected)?;
        check_shape(&format!("references[{k}] velocity"), vel.shape(), Some(m), na, &expected)?;
        check_shape(&format!("references[{k}] path"), path.shape(), None, na, &expected)?;
        if let Some(m) = master {
            check_shape(&format!("references[{k}] master"), m.shape(), None, na, &expected)?;
        }
        arrays.push((values2(pos), values2(vel), values2(path), master.as_ref().map(values2)));
    }
    let refs: Vec<BatchReference> = arrays
        .iter()
        .zip(&references)
        .map(|((p, v, q, m), spec)| BatchReference {
            refs: References { n_axes: na, position: p, velocity: v },
            path: q,
            master: m.as_deref(),
            slave_period: spec.3 .0,
            max_time: spec.4 .0,
        })
        .collect();
    let points = BatchPoints {
        reference: &index,
        criterion: &codes,
        kp: &per_point[0],
        a: &per_point[1],
        b: &per_point[2],
        phase_lag: &per_point[3],
        delta_static: &per_point[4],
        feedforward_lag: &per_point[5],
    };
    let judging = Judging { settle_band: settle_band.0, tolerance: tolerance.map(|t| t.0) };
    let f = py.allow_threads(|| batch::run_batch(&axes, &cfg, &refs, &points, &judging, threads)).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("status", f.status.into_pyarray(py))?;
    d.set_item("status_names", batch::STATUS_NAMES.to_vec())?;
    d.set_item("status_axis", f.status_axis.into_pyarray(py))?;
    d.set_item("status_time", f.status_time.into_pyarray(py))?;
    d.set_item("traverse_time", f.traverse_time.into_pyarray(py))?;
    d.set_item("hold_time", f.hold_time.into_pyarray(py))?;
    d.set_item("settle_time", f.settle_time.into_pyarray(py))?;
    d.set_item("max_path_error", f.max_path_error.into_pyarray(py))?;
    d.set_item("rms_path_error", f.rms_path_error.into_pyarray(py))?;
    d.set_item("stop_error", f.stop_error.into_pyarray(py))?;
    d.set_item("max_path_error_master", f.max_path_error_master.into_pyarray(py))?;
    d.set_item("rms_path_error_master", f.rms_path_error_master.into_pyarray(py))?;
    d.set_item("peak_current", f.peak_current.into_pyarray(py))?;
    d.set_item("saturated_time", f.saturated_time.into_pyarray(py))?;
    d.set_item("steps", f.steps.into_pyarray(py))?;
    d.set_item("axis_peak_current", rows(py, f.axis_peak_current, na)?)?;
    let refused: Vec<(usize, String)> = f.invalid.into_iter().map(|(p, e)| (p, e.to_string())).collect();
    d.set_item("invalid", refused)?;
    Ok(d)
}

/// Distance from each row of `points` to the polyline through the rows of `path` (the contour error of
/// Seethaler 1993, section 4.1.5; see `axislab_core::metrics::distance_to_polyline`). `exhaustive`
/// measures every point against every segment instead (the same numbers, for tests; quadratic).
#[pyfunction]
#[pyo3(signature = (points, path, exhaustive = false))]
fn distance_to_polyline<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    path: PyReadonlyArray2<'py, f64>,
    exhaustive: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let n = points.shape()[1];
    if n == 0 {
        return Err(bad("points", format!("an array of shape ({}, 0)", points.shape()[0]), "at least one coordinate per point"));
    }
    check_shape("path", path.shape(), None, n, &format!("an array of shape (points >= 1, {n}), as the points"))?;
    let (p, q) = (values2(&points), values2(&path));
    let search = if exhaustive { metrics::distance_to_polyline_exhaustive } else { metrics::distance_to_polyline };
    let d = py.allow_threads(|| search(&p, &q, n)).map_err(to_py)?;
    Ok(d.into_pyarray(py))
}

/// The controller of a sampled loop as a dict of plain values (built by `axislab.design.sampled`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct ControllerSpec {
    kind: String,
    kp: Int,
    ki: Int,
    kd: Int,
    lim: Int,
    counts_per_unit: Real,
    output_scale: Real,
    gain: Real,
    kv: Real,
    ka: Real,
    period: Real,
    numerator: Reals,
    denominator: Reals,
}

fn controller(c: ControllerSpec) -> PyResult<Controller> {
    let gain = |name: &str, g: &Int| g.int(name, &format!("an integer in 0..={}", axislab_core::control::pid_card::MAX_GAIN));
    Ok(match c.kind.as_str() {
        "card" => Controller::Card {
            filter: PidCard::new(
                gain("Kp", &c.kp)?,
                gain("Ki", &c.ki)?,
                gain("Kd", &c.kd)?,
                c.lim.count("lim", "an integer in 0..=32767")?,
            )
            .map_err(to_py)?,
            counts_per_unit: c.counts_per_unit.0,
            output_scale: c.output_scale.0,
        },
        "feedback" => {
            Controller::Feedback(DifferenceFeedback::new(c.gain.0, c.kv.0, c.ka.0, c.period.0).map_err(to_py)?)
        }
        "filter" => Controller::Filter(DiscreteTf::new(&c.numerator.0, &c.denominator.0).map_err(to_py)?),
        other => return Err(bad("controller kind", other, "one of card, feedback, filter")),
    })
}

/// Run a sampled-data loop (see `axislab_core::sampled_loop::run`) on a plant discretised at
/// `period / substeps` (ZOH, Oei 1996 eqs 3.7-3.8); returns a dict with `output`, `command`,
/// `saturated` and `status`.
#[pyfunction]
#[pyo3(signature = (a, b, c, d, controller_spec, reference, substeps, input_limit, resolution, divergence_limit))]
#[allow(clippy::too_many_arguments)]
fn sampled_loop<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: Reals,
    c: Reals,
    d: Real,
    controller_spec: ControllerSpec,
    reference: PyReadonlyArray1<'py, f64>,
    substeps: Int,
    input_limit: Option<Real>,
    resolution: Option<Real>,
    divergence_limit: Real,
) -> PyResult<Bound<'py, PyDict>> {
    let n = b.0.len();
    check_shape("a", a.shape(), Some(n), n, &format!("an array of shape ({n}, {n}) for len(b) = {n} states"))?;
    let mut plant = DiscreteLti::new(&values2(&a), &b.0, &c.0, d.0).map_err(to_py)?;
    let mut ctrl = controller(controller_spec)?;
    let reference = values1(&reference);
    let cfg = LoopConfig {
        substeps: substeps.count("substeps", "an integer >= 1")?,
        input_limit: input_limit.map(|r| r.0),
        resolution: resolution.map(|r| r.0),
        divergence_limit: divergence_limit.0,
    };
    let run = py.allow_threads(|| sampled::run(&mut plant, &mut ctrl, &reference, &cfg)).map_err(to_py)?;
    let out = PyDict::new(py);
    let (status, sample) = match run.status {
        LoopStatus::Ok => ("ok", None),
        LoopStatus::Diverged { sample } => ("diverged", Some(sample)),
    };
    out.set_item("status", status)?;
    out.set_item("status_sample", sample)?;
    out.set_item("output", run.output.into_pyarray(py))?;
    out.set_item("command", run.command.into_pyarray(py))?;
    out.set_item("saturated", run.saturated.into_pyarray(py))?;
    Ok(out)
}

/// The hybrid actuator's constants as a dict (built by `axislab.actuators.hybrid`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct HybridSpec {
    inertia: Real,
    damping: Real,
    motor_curve_speed: Reals,
    motor_curve_torque: Reals,
    valve_delay: Real,
    pressure_time_constant: Real,
    brake_max_torque: Real,
    brake_saturation_current: Option<Real>,
    brake_hysteresis: Real,
    brake_offset_current: Real,
    brake_max_current: Real,
    brake_min_current: Real,
    coil_time_constant: Real,
    velocity_per_count: Real,
    velocity_loop_gain: Real,
    velocity_loop_damping: Real,
    brake_coulomb: bool,
}

/// The digital controller of appendix iii and the run's sampling, as a dict.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct PaschSpec {
    gain: Real,
    g0: Real,
    g1: Real,
    g2: Real,
    bias: Real,
    hold_band: Real,
    hold_current: Real,
    counts_per_radian: Real,
    quantize: bool,
    start_holding: bool,
    gain_sign: String,
    period: Real,
    substeps: Int,
    speed_limit: Real,
}

/// Run the hybrid actuator under its digital controller (Pasch 1984, ch. 6 and appendix iii; see
/// `axislab_core::actuator::run`); returns a dict of arrays and the status.
#[pyfunction]
#[pyo3(signature = (plant, controller_spec, reference, disturbance))]
fn hybrid_actuator<'py>(
    py: Python<'py>,
    plant: Bound<'py, PyDict>,
    controller_spec: PaschSpec,
    reference: PyReadonlyArray1<'py, f64>,
    disturbance: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    // The coil's sections, drive limit and particle lag are optional keys: without them, the pure lag
    // and the drive bounded at full braking of the earlier model.
    let coil_sections: Vec<(f64, f64)> = match plant.get_item("coil_sections")? {
        Some(v) => v.extract()?,
        None => Vec::new(),
    };
    let coil_drive_limit: Option<f64> = match plant.get_item("coil_drive_limit")? {
        Some(v) => v.extract()?,
        None => None,
    };
    let particle_time_constant: f64 = match plant.get_item("particle_time_constant")? {
        Some(v) => v.extract()?,
        None => 0.0,
    };
    let plant: HybridSpec = plant.extract()?;
    let curve = Table::new("motor curve", plant.motor_curve_speed.0, plant.motor_curve_torque.0).map_err(to_py)?;
    let params = HybridParams {
        inertia: plant.inertia.0,
        damping: plant.damping.0,
        motor_curve: curve,
        valve_delay: plant.valve_delay.0,
        pressure_time_constant: plant.pressure_time_constant.0,
        brake_max_torque: plant.brake_max_torque.0,
        brake_saturation_current: plant.brake_saturation_current.map(|r| r.0),
        brake_hysteresis: plant.brake_hysteresis.0,
        brake_offset_current: plant.brake_offset_current.0,
        brake_max_current: plant.brake_max_current.0,
        brake_min_current: plant.brake_min_current.0,
        coil_time_constant: plant.coil_time_constant.0,
        coil_sections,
        coil_drive_limit: coil_drive_limit.unwrap_or(plant.brake_max_current.0),
        particle_time_constant,
        velocity_per_count: plant.velocity_per_count.0,
        velocity_loop_gain: plant.velocity_loop_gain.0,
        velocity_loop_damping: plant.velocity_loop_damping.0,
        brake_coulomb: plant.brake_coulomb,
    };
    let c = &controller_spec;
    let gain_sign = match c.gain_sign.as_str() {
        "motion" => GainSign::Motion,
        "set_point" => GainSign::SetPoint,
        "fixed" => GainSign::Fixed,
        other => {
            return Err(to_py(invalid("gain sign", other, "'motion', 'set_point' or 'fixed'")));
        }
    };
    let ctrl = PaschController {
        gain: c.gain.0,
        g: [c.g0.0, c.g1.0, c.g2.0],
        bias: c.bias.0,
        hold_band: c.hold_band.0,
        hold_current: c.hold_current.0,
        counts_per_radian: c.counts_per_radian.0,
        quantize: c.quantize,
        start_holding: c.start_holding,
        gain_sign,
    };
    let cfg = ActuatorConfig {
        period: c.period.0,
        substeps: c.substeps.count("substeps", "an integer >= 1")?,
        speed_limit: c.speed_limit.0,
    };
    let (r, d) = (values1(&reference), values1(&disturbance));
    let run = py.allow_threads(|| actuator::run(&params, &ctrl, &cfg, &r, &d)).map_err(to_py)?;
    let out = PyDict::new(py);
    let (status, sample) = match run.status {
        Some(ActuatorStatus::Diverged { sample }) => ("diverged", Some(sample)),
        _ => ("ok", None),
    };
    out.set_item("status", status)?;
    out.set_item("status_sample", sample)?;
    out.set_item("position", run.position.into_pyarray(py))?;
    out.set_item("speed", run.speed.into_pyarray(py))?;
    out.set_item("coil_current", run.coil_current.into_pyarray(py))?;
    out.set_item("brake_torque", run.brake_torque.into_pyarray(py))?;
    out.set_item("motor_torque", run.motor_torque.into_pyarray(py))?;
    out.set_item("pressure", run.pressure.into_pyarray(py))?;
    out.set_item("dac", run.dac.into_pyarray(py))?;
    out.set_item("holding", run.holding.into_pyarray(py))?;
    out.set_item("valve", run.valve.into_pyarray(py))?;
    Ok(out)
}

/// Position and velocity arrays of a sampled profile or an interpolated reference.
type ProfileArrays<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

fn profile_arrays(py: Python<'_>, p: Profile) -> ProfileArrays<'_> {
    (p.position.into_pyarray(py), p.velocity.into_pyarray(py))
}

/// The expected text for a profile's sample count.
fn samples_expected() -> String {
    format!("between 1 and {}", budget::MAX_SAMPLES)
}

/// Position step of `distance` over `samples` samples (see `axislab_core::profile::step`).
#[pyfunction]
#[pyo3(signature = (distance, period, samples))]
fn profile_step(py: Python<'_>, distance: Real, period: Real, samples: Int) -> PyResult<ProfileArrays<'_>> {
    let samples = samples.count("samples", &samples_expected())?;
    Ok(profile_arrays(py, profile::step(distance.0, period.0, samples).map_err(to_py)?))
}

/// Half-sine move (Oei 1996 section 4.3; see `axislab_core::profile::half_sine`): (position, velocity).
#[pyfunction]
#[pyo3(signature = (distance, rise_time, period, samples))]
fn profile_half_sine(
    py: Python<'_>,
    distance: Real,
    rise_time: Real,
    period: Real,
    samples: Int,
) -> PyResult<ProfileArrays<'_>> {
    let samples = samples.count("samples", &samples_expected())?;
    Ok(profile_arrays(py, profile::half_sine(distance.0, rise_time.0, period.0, samples).map_err(to_py)?))
}

/// Trapezoidal velocity profile (Oei 1996 section 4.4; see `axislab_core::profile::trapezoid`).
#[pyfunction]
#[pyo3(signature = (distance, acceleration, speed, period))]
fn profile_trapezoid(
    py: Python<'_>,
    distance: Real,
    acceleration: Real,
    speed: Real,
    period: Real,
) -> PyResult<ProfileArrays<'_>> {
    Ok(profile_arrays(py, profile::trapezoid(distance.0, acceleration.0, speed.0, period.0).map_err(to_py)?))
}

/// Jerk-limited seven-phase profile (see `axislab_core::profile::s_curve`): (position, velocity).
#[pyfunction]
#[pyo3(signature = (distance, acceleration, speed, jerk, period))]
fn profile_s_curve(
    py: Python<'_>,
    distance: Real,
    acceleration: Real,
    speed: Real,
    jerk: Real,
    period: Real,
) -> PyResult<ProfileArrays<'_>> {
    Ok(profile_arrays(py, profile::s_curve(distance.0, acceleration.0, speed.0, jerk.0, period.0).map_err(to_py)?))
}

/// Convolution of sampled `samples` with an impulse train (Singer & Seering 1990; see
/// `axislab_core::profile::shape`).
#[pyfunction]
#[pyo3(signature = (samples, period, amplitudes, times))]
fn profile_shape<'py>(
    py: Python<'py>,
    samples: PyReadonlyArray1<'py, f64>,
    period: Real,
    amplitudes: Reals,
    times: Reals,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = values1(&samples);
    Ok(profile::shape(&x, period.0, &amplitudes.0, &times.0).map_err(to_py)?.into_pyarray(py))
}

/// The compiled core of axislab: simulations, interpolation, profiles and path error; every refusal is
/// a `CoreInputError` (an `axislab.exceptions.InputError`). The budgets are exported as
/// `MAX_SAMPLES`, `MAX_RUN_VALUES`, `MAX_SUBSTEPS` and `MAX_ORDER`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("CoreInputError", core_input_error(py)?.clone_ref(py))?;
    m.add("MAX_SAMPLES", budget::MAX_SAMPLES)?;
    m.add("MAX_RUN_VALUES", budget::MAX_RUN_VALUES)?;
    m.add("MAX_SUBSTEPS", budget::MAX_SUBSTEPS)?;
    m.add("MAX_ORDER", budget::MAX_ORDER)?;
    m.add_function(wrap_pyfunction!(interpolate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(distance_to_polyline, m)?)?;
    m.add_function(wrap_pyfunction!(sampled_loop, m)?)?;
    m.add_function(wrap_pyfunction!(hybrid_actuator, m)?)?;
    m.add_function(wrap_pyfunction!(profile_step, m)?)?;
    m.add_function(wrap_pyfunction!(profile_half_sine, m)?)?;
    m.add_function(wrap_pyfunction!(profile_trapezoid, m)?)?;
    m.add_function(wrap_pyfunction!(profile_s_curve, m)?)?;
    m.add_function(wrap_pyfunction!(profile_shape, m)?)?;
    Ok(())
}
