//! Python bindings of axislab-core (`axislab._core`): conversion and error mapping only, no numerics.

use axislab_core::axis::{table::Table, Dac, DcServoParams, Disturbance, DisturbanceVariable, Encoder};
use axislab_core::feed_hold::{Allowance, Criterion};
use axislab_core::integrate::Method;
use axislab_core::interp::{self, PositionSpline, SlaveReference};
use axislab_core::actuator::{self, ActuatorConfig, ActuatorStatus, PaschController};
use axislab_core::axis::HybridParams;
use axislab_core::control::{DifferenceFeedback, DiscreteTf, PidCard, PidGains};
use axislab_core::lti::DiscreteLti;
use axislab_core::machine::{self, AxisConfig, CrossCoupling, MachineConfig, Status};
use axislab_core::profile::{self, Profile};
use axislab_core::sampled_loop::{self as sampled, Controller, LoopConfig, LoopStatus};
use axislab_core::{metrics, Error};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The one place where core errors become Python exceptions.
fn to_py(e: Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn bad(name: &str, value: &str, expected: &str) -> PyErr {
    PyValueError::new_err(format!("{name} = {value}: expected {expected}"))
}

/// One axis as a dict of plain numbers (built by `axislab.contour.machine`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct AxisSpec {
    name: String,
    torque_constant: f64,
    inertia: f64,
    amplifier_gain: f64,
    tach_gain: f64,
    encoder_gain: f64,
    current_limit: f64,
    amplifier_time_constant: f64,
    dac_gain: f64,
    dac_max_counts: f64,
    dac_quantize: bool,
    encoder_resolution: f64,
    kp: f64,
    a: f64,
    b: f64,
    phase_lag: f64,
    delta_static: f64,
    feedforward_lag: f64,
    disturbance_variable: Option<String>,
    disturbance_x: Vec<f64>,
    disturbance_y: Vec<f64>,
    clamp: Option<f64>,
    /// `[Kp, Ki, Kd, FF1, FF2]` of a PID law replacing the lead-lag filter, or None.
    pid: Option<Vec<f64>>,
}

/// Machine settings as a dict of plain values.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct ConfigSpec {
    slave_period: f64,
    substeps: usize,
    method: String,
    criterion: String,
    hold_timeout: f64,
    settle_time: f64,
    max_time: f64,
    divergence_limit: f64,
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
            let table = Table::new(&format!("{} disturbance", s.name), s.disturbance_x, s.disturbance_y).map_err(to_py)?;
            Some(Disturbance { variable, table })
        }
    };
    Ok(AxisConfig {
        plant: DcServoParams {
            torque_constant: s.torque_constant,
            inertia: s.inertia,
            amplifier_gain: s.amplifier_gain,
            tach_gain: s.tach_gain,
            encoder_gain: s.encoder_gain,
            current_limit: s.current_limit,
            amplifier_time_constant: s.amplifier_time_constant,
        },
        dac: Dac { gain: s.dac_gain, max_counts: s.dac_max_counts, quantize: s.dac_quantize },
        encoder: Encoder { resolution: s.encoder_resolution },
        filter: (s.kp, s.a, s.b),
        pid: match s.pid.as_deref() {
            None => None,
            Some(&[kp, ki, kd, ff1, ff2]) => Some(PidGains { kp, ki, kd, ff1, ff2 }),
            Some(other) => return Err(bad(&format!("{} pid", s.name), &format!("{other:?}"), "[Kp, Ki, Kd, FF1, FF2]")),
        },
        allowance: Allowance { phase_lag: s.phase_lag, delta_static: s.delta_static },
        feedforward_lag: s.feedforward_lag,
        disturbance,
        clamp: s.clamp,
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
        slave_period: c.slave_period,
        substeps: c.substeps,
        method,
        criterion,
        hold_timeout: c.hold_timeout,
        settle_time: c.settle_time,
        max_time: c.max_time,
        divergence_limit: c.divergence_limit,
    })
}

/// Slave reference `(position, velocity)` of one axis from its master samples (see `axislab_core::interp`).
#[pyfunction]
#[pyo3(signature = (master, steps, master_period, spline, max_acceleration, velocity_average))]
fn interpolate<'py>(
    py: Python<'py>,
    master: PyReadonlyArray1<'py, f64>,
    steps: usize,
    master_period: f64,
    spline: &str,
    max_acceleration: f64,
    velocity_average: usize,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
    let spline = match spline {
        "constant_acceleration" => PositionSpline::ConstantAcceleration,
        "constant_jerk" => PositionSpline::ConstantJerk { max_acceleration },
        other => return Err(bad("spline", other, "'constant_acceleration' or 'constant_jerk'")),
    };
    let x = master.as_slice()?;
    let r = interp::interpolate(x, steps, master_period, spline, velocity_average).map_err(to_py)?;
    Ok((r.position.into_pyarray(py), r.velocity.into_pyarray(py)))
}

fn rows<'py>(py: Python<'py>, v: Vec<f64>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let r = v.len() / n;
    let a = Array2::from_shape_vec((r, n), v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py))
}

/// Run the master/slave machine (see `axislab_core::machine::simulate_coupled`); returns a dict of arrays.
/// `coupling` is `(gains [Kp, Ki, Kd, FF1, FF2], normals (samples, axes), tangents or None, curvature or
/// None)` for cross-coupled control (tangents and curvature: the variable-gain form).
#[pyfunction]
#[pyo3(signature = (axes, reference, velocity, config, coupling=None))]
fn simulate<'py>(
    py: Python<'py>,
    axes: Vec<AxisSpec>,
    reference: PyReadonlyArray2<'py, f64>,
    velocity: PyReadonlyArray2<'py, f64>,
    config: ConfigSpec,
    coupling: Option<(Vec<f64>, PyReadonlyArray2<'py, f64>, Option<PyReadonlyArray2<'py, f64>>, Option<Vec<f64>>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let axes: Vec<AxisConfig> = axes.into_iter().map(axis_config).collect::<PyResult<_>>()?;
    let cfg = machine_config(config)?;
    let (pos, vel) = (reference.as_array(), velocity.as_array());
    if pos.shape() != vel.shape() || pos.shape()[1] != axes.len() {
        return Err(bad(
            "reference shape",
            &format!("{:?} and {:?}", pos.shape(), vel.shape()),
            &format!("two (samples, {}) arrays", axes.len()),
        ));
    }
    let refs: Vec<SlaveReference> = (0..axes.len())
        .map(|i| SlaveReference { position: pos.column(i).to_vec(), velocity: vel.column(i).to_vec() })
        .collect();
    let coupling = match coupling {
        None => None,
        Some((g, c, t, k)) => {
            let gains = match g.as_slice() {
                &[kp, ki, kd, ff1, ff2] => PidGains { kp, ki, kd, ff1, ff2 },
                other => return Err(bad("coupling gains", &format!("{other:?}"), "[Kp, Ki, Kd, FF1, FF2]")),
            };
            Some(CrossCoupling {
                gains,
                coefficients: c.as_array().iter().copied().collect(),
                tangents: t.map(|t| t.as_array().iter().copied().collect()).unwrap_or_default(),
                curvature: k.unwrap_or_default(),
            })
        }
    };
    let run = py
        .allow_threads(|| machine::simulate_coupled(&axes, &refs, &cfg, coupling.as_ref()))
        .map_err(to_py)?;
    let na = run.n_axes;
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
    d.set_item("reference", rows(py, run.reference, na)?)?;
    d.set_item("position", rows(py, run.position, na)?)?;
    d.set_item("error", rows(py, run.error, na)?)?;
    d.set_item("filter_output", rows(py, run.filter_output, na)?)?;
    d.set_item("voltage", rows(py, run.voltage, na)?)?;
    d.set_item("current", rows(py, run.current, na)?)?;
    Ok(d)
}

/// Distance from each row of `points` to the polyline through the rows of `path`.
#[pyfunction]
fn distance_to_polyline<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    path: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let n = points.shape()[1];
    if path.shape()[1] != n {
        return Err(bad("path dimensions", &path.shape()[1].to_string(), &format!("{n}, as the points")));
    }
    let (p, q) = (points.as_slice()?, path.as_slice()?);
    let d = py.allow_threads(|| metrics::distance_to_polyline(p, q, n)).map_err(to_py)?;
    Ok(d.into_pyarray(py))
}

/// The controller of a sampled loop as a dict of plain values (built by `axislab.design.sampled`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct ControllerSpec {
    kind: String,
    kp: i64,
    ki: i64,
    kd: i64,
    lim: usize,
    counts_per_unit: f64,
    output_scale: f64,
    gain: f64,
    kv: f64,
    ka: f64,
    period: f64,
    numerator: Vec<f64>,
    denominator: Vec<f64>,
}

fn controller(c: ControllerSpec) -> PyResult<Controller> {
    Ok(match c.kind.as_str() {
        "card" => Controller::Card {
            filter: PidCard::new(c.kp, c.ki, c.kd, c.lim).map_err(to_py)?,
            counts_per_unit: c.counts_per_unit,
            output_scale: c.output_scale,
        },
        "feedback" => Controller::Feedback(DifferenceFeedback::new(c.gain, c.kv, c.ka, c.period).map_err(to_py)?),
        "filter" => Controller::Filter(DiscreteTf::new(&c.numerator, &c.denominator).map_err(to_py)?),
        other => return Err(bad("controller kind", other, "one of card, feedback, filter")),
    })
}

/// Run a sampled-data loop (see `axislab_core::sampled_loop::run`) on a plant discretised at
/// `period / substeps`; returns a dict with `output`, `command`, `saturated` and `status`.
#[pyfunction]
#[pyo3(signature = (a, b, c, d, controller_spec, reference, substeps, input_limit, resolution, divergence_limit))]
#[allow(clippy::too_many_arguments)]
fn sampled_loop<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    controller_spec: ControllerSpec,
    reference: PyReadonlyArray1<'py, f64>,
    substeps: usize,
    input_limit: Option<f64>,
    resolution: Option<f64>,
    divergence_limit: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let a = a.as_array().iter().copied().collect::<Vec<f64>>();
    let mut plant = DiscreteLti::new(&a, &b, &c, d).map_err(to_py)?;
    let mut ctrl = controller(controller_spec)?;
    let reference = reference.as_slice()?.to_vec();
    let cfg = LoopConfig { substeps, input_limit, resolution, divergence_limit };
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
    inertia: f64,
    damping: f64,
    motor_curve_speed: Vec<f64>,
    motor_curve_torque: Vec<f64>,
    valve_delay: f64,
    pressure_time_constant: f64,
    brake_max_torque: f64,
    brake_saturation_current: Option<f64>,
    brake_hysteresis: f64,
    brake_offset_current: f64,
    brake_max_current: f64,
    brake_min_current: f64,
    coil_time_constant: f64,
    velocity_per_count: f64,
    velocity_loop_gain: f64,
    velocity_loop_damping: f64,
    brake_coulomb: bool,
}

/// The digital controller of appendix iii and the run's sampling, as a dict.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct PaschSpec {
    gain: f64,
    g0: f64,
    g1: f64,
    g2: f64,
    bias: f64,
    hold_band: f64,
    hold_current: f64,
    counts_per_radian: f64,
    quantize: bool,
    start_holding: bool,
    period: f64,
    substeps: usize,
    speed_limit: f64,
}

/// Run the hybrid actuator under its digital controller (see `axislab_core::actuator::run`).
#[pyfunction]
fn hybrid_actuator<'py>(
    py: Python<'py>,
    plant: HybridSpec,
    controller_spec: PaschSpec,
    reference: PyReadonlyArray1<'py, f64>,
    disturbance: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let curve = Table::new("motor curve", plant.motor_curve_speed, plant.motor_curve_torque).map_err(to_py)?;
    let params = HybridParams {
        inertia: plant.inertia,
        damping: plant.damping,
        motor_curve: curve,
        valve_delay: plant.valve_delay,
        pressure_time_constant: plant.pressure_time_constant,
        brake_max_torque: plant.brake_max_torque,
        brake_saturation_current: plant.brake_saturation_current,
        brake_hysteresis: plant.brake_hysteresis,
        brake_offset_current: plant.brake_offset_current,
        brake_max_current: plant.brake_max_current,
        brake_min_current: plant.brake_min_current,
        coil_time_constant: plant.coil_time_constant,
        velocity_per_count: plant.velocity_per_count,
        velocity_loop_gain: plant.velocity_loop_gain,
        velocity_loop_damping: plant.velocity_loop_damping,
        brake_coulomb: plant.brake_coulomb,
    };
    let c = &controller_spec;
    let ctrl = PaschController {
        gain: c.gain,
        g: [c.g0, c.g1, c.g2],
        bias: c.bias,
        hold_band: c.hold_band,
        hold_current: c.hold_current,
        counts_per_radian: c.counts_per_radian,
        quantize: c.quantize,
        start_holding: c.start_holding,
    };
    let cfg = ActuatorConfig { period: c.period, substeps: c.substeps, speed_limit: c.speed_limit };
    let (r, d) = (reference.as_slice()?.to_vec(), disturbance.as_slice()?.to_vec());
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

/// Position and velocity arrays of a sampled profile.
type ProfileArrays<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

fn profile_arrays(py: Python<'_>, p: Profile) -> ProfileArrays<'_> {
    (p.position.into_pyarray(py), p.velocity.into_pyarray(py))
}

/// Position step of `distance` over `samples` samples (see `axislab_core::profile::step`).
#[pyfunction]
#[pyo3(signature = (distance, period, samples))]
fn profile_step(py: Python<'_>, distance: f64, period: f64, samples: usize) -> PyResult<ProfileArrays<'_>> {
    Ok(profile_arrays(py, profile::step(distance, period, samples).map_err(to_py)?))
}

/// Half-sine move (Oei 1996 section 4.3; see `axislab_core::profile::half_sine`): (position, velocity).
#[pyfunction]
#[pyo3(signature = (distance, rise_time, period, samples))]
fn profile_half_sine(
    py: Python<'_>,
    distance: f64,
    rise_time: f64,
    period: f64,
    samples: usize,
) -> PyResult<ProfileArrays<'_>> {
    Ok(profile_arrays(py, profile::half_sine(distance, rise_time, period, samples).map_err(to_py)?))
}

/// Trapezoidal velocity profile (Oei 1996 section 4.4; see `axislab_core::profile::trapezoid`).
#[pyfunction]
#[pyo3(signature = (distance, acceleration, speed, period))]
fn profile_trapezoid(
    py: Python<'_>,
    distance: f64,
    acceleration: f64,
    speed: f64,
    period: f64,
) -> PyResult<ProfileArrays<'_>> {
    Ok(profile_arrays(py, profile::trapezoid(distance, acceleration, speed, period).map_err(to_py)?))
}

/// Jerk-limited seven-phase profile (see `axislab_core::profile::s_curve`): (position, velocity).
#[pyfunction]
#[pyo3(signature = (distance, acceleration, speed, jerk, period))]
fn profile_s_curve(
    py: Python<'_>,
    distance: f64,
    acceleration: f64,
    speed: f64,
    jerk: f64,
    period: f64,
) -> PyResult<ProfileArrays<'_>> {
    Ok(profile_arrays(py, profile::s_curve(distance, acceleration, speed, jerk, period).map_err(to_py)?))
}

/// Convolution of sampled `samples` with an impulse train (see `axislab_core::profile::shape`).
#[pyfunction]
#[pyo3(signature = (samples, period, amplitudes, times))]
fn profile_shape<'py>(
    py: Python<'py>,
    samples: PyReadonlyArray1<'py, f64>,
    period: f64,
    amplitudes: Vec<f64>,
    times: Vec<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = samples.as_slice()?;
    Ok(profile::shape(x, period, &amplitudes, &times).map_err(to_py)?.into_pyarray(py))
}

/// The compiled core of axislab.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(interpolate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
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
