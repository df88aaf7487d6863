//! The core's guards: budgets refused before anything is allocated (axislab_core::budget), bad arrays
//! named by their first bad index, and no NaN or infinity out of any call that accepts finite input.

use axislab_core::actuator::{self, ActuatorConfig, GainSign, PaschController};
use axislab_core::axis::{HybridParams, THESIS_AXIS, THESIS_DAC, THESIS_ENCODER};
use axislab_core::budget::{MAX_ORDER, MAX_RUN_VALUES, MAX_SAMPLES, MAX_SUBSTEPS};
use axislab_core::control::DiscreteTf;
use axislab_core::feed_hold::{Allowance, Criterion};
use axislab_core::integrate::Method;
use axislab_core::interp::{interpolate, PositionSpline, SlaveReference};
use axislab_core::lti::DiscreteLti;
use axislab_core::machine::{max_rows, run_columns, simulate, AxisConfig, MachineConfig};
use axislab_core::profile;
use axislab_core::sampled_loop::{self as sampled, Controller, LoopConfig, LoopStatus};
use axislab_core::Error;
use proptest::prelude::*;

fn axis(name: &str) -> AxisConfig {
    AxisConfig {
        name: name.into(),
        plant: THESIS_AXIS,
        dac: THESIS_DAC,
        encoder: THESIS_ENCODER,
        filter: (34.0, 0.9015, -0.3333),
        pid: None,
        allowance: Allowance { phase_lag: 3.75e-3, delta_static: 0.0 },
        feedforward_lag: 0.0,
        disturbance: None,
        clamp: None,
    }
}

fn config(criterion: Criterion, slave_period: f64, max_time: f64) -> MachineConfig {
    MachineConfig {
        slave_period,
        substeps: 3,
        method: Method::Rk2,
        criterion,
        hold_timeout: 1.0,
        settle_time: 0.0,
        max_time,
        divergence_limit: 1e9,
    }
}

/// A 2-axis ramp of `n` slave samples.
fn ramp(n: usize) -> Vec<SlaveReference> {
    (0..2)
        .map(|_| SlaveReference { position: (0..n).map(|k| k as f64).collect(), velocity: vec![0.0; n] })
        .collect()
}

fn key(e: Error) -> String {
    e.key().to_string()
}

fn filter_loop(gain: f64) -> (DiscreteLti, Controller) {
    (DiscreteLti::new(&[1.0], &[0.1], &[1.0], 0.0).unwrap(), Controller::Filter(DiscreteTf::new(&[gain], &[1.0]).unwrap()))
}

fn loop_config(substeps: usize) -> LoopConfig {
    LoopConfig { substeps, input_limit: None, resolution: None, divergence_limit: 1e9 }
}

fn pasch() -> PaschController {
    PaschController {
        gain: 0.75,
        g: [1.0, 0.0, 0.0],
        bias: 128.0,
        hold_band: 2.0,
        hold_current: 2.0,
        counts_per_radian: 636.0,
        quantize: true,
        start_holding: true,
        gain_sign: GainSign::Motion,
    }
}

#[test]
fn an_oversized_machine_run_is_refused_naming_its_size() {
    // A hold criterion can hold every sample until the timeout: 10^12 rows by max_time, 50 * (10^6 + 2)
    // + 1 by the reference; 13 columns for two axes. Refused before the first allocation.
    let cfg = MachineConfig { hold_timeout: 1.0, ..config(Criterion::VelocitySpline, 1e-6, 1e6) };
    let e = simulate(&[axis("x"), axis("y")], &ramp(50), &cfg).unwrap_err();
    assert_eq!(e.key(), "machine run");
    assert_eq!(e.value(), "50000101 rows x 13 columns = 650001313 values");
    // The simple servo never holds: the same settings need only the reference's 50 rows.
    let run = simulate(&[axis("x"), axis("y")], &ramp(50), &config(Criterion::None, 1e-6, 1e6)).unwrap();
    assert_eq!(run.len(), 50);
}

#[test]
fn huge_times_do_not_wrap_the_row_count() {
    // settle and max times of 10^300 s: the counts saturate instead of overflowing, and are refused.
    let cfg = MachineConfig { settle_time: 1e300, ..config(Criterion::None, 1e-3, 1e300) };
    assert_eq!(key(simulate(&[axis("x"), axis("y")], &ramp(5), &cfg).unwrap_err()), "machine run");
    // A huge settle time under a small max time is bounded by max time: it runs and stops there.
    let cfg = MachineConfig { settle_time: 1e300, ..config(Criterion::None, 1e-3, 0.01) };
    let run = simulate(&[axis("x"), axis("y")], &ramp(5), &cfg).unwrap();
    assert!(run.len() <= 11);
}

#[test]
fn substeps_and_orders_have_budgets() {
    let cfg = MachineConfig { substeps: MAX_SUBSTEPS + 1, ..config(Criterion::None, 1e-3, 1.0) };
    assert_eq!(key(simulate(&[axis("x")], &ramp(5)[..1], &cfg).unwrap_err()), "integration substeps");
    let (mut p, mut c) = filter_loop(1.0);
    assert_eq!(key(sampled::run(&mut p, &mut c, &[1.0], &loop_config(MAX_SUBSTEPS + 1)).unwrap_err()), "substeps");
    let n = MAX_ORDER + 1;
    assert_eq!(key(DiscreteLti::new(&vec![0.0; n * n], &vec![0.0; n], &vec![0.0; n], 0.0).unwrap_err()), "plant order");
    assert_eq!(key(DiscreteTf::new(&[1.0], &vec![1.0; n + 1]).unwrap_err()), "filter order");
}

#[test]
fn oversized_loops_and_actuator_runs_are_refused() {
    let (mut p, mut c) = filter_loop(1.0);
    // 20 000 samples x 10 000 substeps + 2 x 20 000 values: just over the budget of 2e8.
    let reference = vec![0.0; 20_000];
    let e = sampled::run(&mut p, &mut c, &reference, &loop_config(10_000)).unwrap_err();
    assert_eq!(e.key(), "reference");
    assert!(e.value().ends_with("= 200040000 values"), "{}", e.value());
    let cfg = ActuatorConfig { period: 2e-3, substeps: 10_000, speed_limit: 1e4 };
    let e = actuator::run(&HybridParams::example(), &pasch(), &cfg, &reference, &reference).unwrap_err();
    assert_eq!(e.key(), "reference");
    assert!(e.expected().contains(&MAX_RUN_VALUES.to_string()));
}

#[test]
fn oversized_interpolation_and_profiles_are_refused() {
    let e = interpolate(&[0.0; 1001], 1_000_000, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap_err();
    assert_eq!(e.key(), "slave reference");
    assert_eq!(e.value(), "(1001 master samples - 1) x 1000000 steps + 1 = 1000000001 samples");
    assert_eq!(key(profile::step(1.0, 1e-3, MAX_SAMPLES + 1).unwrap_err()), "samples");
    let e = profile::trapezoid(1.0, 1.0, 1.0, 1e-12).unwrap_err();
    assert!(e.expected().contains("it would need"), "{}", e.expected());
}

#[test]
fn bad_arrays_are_named_by_their_first_bad_index() {
    let mut refs = ramp(10);
    refs[1].velocity[4] = f64::NAN;
    let e = simulate(&[axis("x"), axis("y")], &refs, &config(Criterion::None, 1e-3, 1.0)).unwrap_err();
    assert_eq!(e.key(), "velocity[4, 1]");
    let empty = vec![SlaveReference { position: vec![], velocity: vec![] }];
    assert_eq!(key(simulate(&[axis("x")], &empty, &config(Criterion::None, 1e-3, 1.0)).unwrap_err()), "reference");
    let e = interpolate(&[0.0, 1.0, f64::INFINITY], 4, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap_err();
    assert_eq!((e.key(), e.value()), ("master[2]", "inf"));
    let (mut p, mut c) = filter_loop(1.0);
    assert_eq!(key(sampled::run(&mut p, &mut c, &[], &loop_config(1)).unwrap_err()), "reference");
    assert_eq!(key(sampled::run(&mut p, &mut c, &[0.0, f64::NAN], &loop_config(1)).unwrap_err()), "reference[1]");
    let cfg = ActuatorConfig { period: 2e-3, substeps: 2, speed_limit: 1e4 };
    let e = actuator::run(&HybridParams::example(), &pasch(), &cfg, &[1.0, 2.0], &[0.0, f64::NAN]).unwrap_err();
    assert_eq!(e.key(), "disturbance[1]");
    assert_eq!(key(DiscreteLti::new(&[1.0, 0.0, 0.0, f64::NAN], &[0.0; 2], &[0.0; 2], 0.0).unwrap_err()), "a[1, 1]");
    assert_eq!(key(DiscreteTf::new(&[1.0, f64::NAN], &[1.0]).unwrap_err()), "numerator[1]");
}

#[test]
fn a_zero_order_plant_is_refused() {
    // With no state the loop's output is always 0 (the hold's input is applied after sampling).
    let mut p = DiscreteLti::new(&[], &[], &[], 5.0).unwrap();
    let mut c = Controller::Filter(DiscreteTf::new(&[1.0], &[1.0]).unwrap());
    assert_eq!(key(sampled::run(&mut p, &mut c, &[1.0], &loop_config(1)).unwrap_err()), "plant order");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// A run is refused up front exactly when its bound exceeds the budget, and an accepted run never
    /// records more rows than the bound.
    #[test]
    fn the_machine_budget_is_refused_or_respected(
        log_dt in -6.0f64..-2.5, log_t in -2.0f64..4.0, n in 2usize..200, hold in any::<bool>(),
    ) {
        let criterion = if hold { Criterion::VelocitySpline } else { Criterion::None };
        let cfg = config(criterion, 10f64.powf(log_dt), 10f64.powf(log_t));
        let bound = max_rows(n, &cfg);
        match simulate(&[axis("x"), axis("y")], &ramp(n), &cfg) {
            Ok(run) => {
                prop_assert!(bound * run_columns(2) as f64 <= MAX_RUN_VALUES as f64);
                prop_assert!(run.len() as f64 <= bound);
            }
            Err(e) => {
                prop_assert_eq!(e.key(), "machine run");
                prop_assert!(bound * run_columns(2) as f64 > MAX_RUN_VALUES as f64);
            }
        }
    }

    /// Finite master samples give a finite slave reference through its knots (Seethaler 1993, eq 3.9
    /// and eqs A2.1-A2.10 both pass through the master samples at tau = 1).
    #[test]
    fn interpolation_of_finite_samples_is_finite_through_the_knots(
        x in proptest::collection::vec(-1e6f64..1e6, 1..40), m in 1usize..12, log_dt in -4.0f64..-1.0,
        jerk in any::<bool>(),
    ) {
        let spline = if jerk { PositionSpline::ConstantJerk { max_acceleration: 1e9 } } else { PositionSpline::ConstantAcceleration };
        let r = interpolate(&x, m, 10f64.powf(log_dt), spline, 2).unwrap();
        prop_assert_eq!(r.position.len(), (x.len() - 1) * m + 1);
        prop_assert!(r.position.iter().chain(&r.velocity).all(|v| v.is_finite()));
        for (i, xi) in x.iter().enumerate() {
            // A few roundings of values up to 4·10⁶ (the spline's terms) at each knot.
            prop_assert!((r.position[i * m] - xi).abs() <= 1e-8);
        }
    }

    /// Whatever finite gain and plant, a loop records only finite numbers: an overflow ends it as
    /// diverged before a non-finite value is recorded.
    #[test]
    fn a_sampled_loop_records_no_nan(
        a in proptest::collection::vec(-1.5f64..1.5, 4), b in proptest::collection::vec(-1.0f64..1.0, 2),
        c in proptest::collection::vec(-1.0f64..1.0, 2), log_gain in 0.0f64..300.0, neg in any::<bool>(),
        substeps in 1usize..6, reference in proptest::collection::vec(-1e3f64..1e3, 1..60),
    ) {
        let gain = if neg { -10f64.powf(log_gain) } else { 10f64.powf(log_gain) };
        let mut p = DiscreteLti::new(&a, &b, &c, 0.0).unwrap();
        let mut ctrl = Controller::Filter(DiscreteTf::new(&[gain], &[1.0]).unwrap());
        let cfg = LoopConfig { substeps, input_limit: None, resolution: None, divergence_limit: 1e300 };
        let run = sampled::run(&mut p, &mut ctrl, &reference, &cfg).unwrap();
        prop_assert!(run.output.iter().chain(&run.command).all(|v| v.is_finite()));
        if run.status == LoopStatus::Ok {
            prop_assert_eq!(run.output.len(), reference.len() * substeps);
        }
    }

    /// The actuator records only finite numbers, even with a period or gain large enough to overflow
    /// within a period.
    #[test]
    fn the_actuator_records_no_nan(
        log_period in -4.0f64..300.0, log_gain in -2.0f64..300.0, substeps in 1usize..8,
        reference in proptest::collection::vec(-500.0f64..500.0, 1..30),
    ) {
        let cfg = ActuatorConfig { period: 10f64.powf(log_period), substeps, speed_limit: 1e300 };
        let ctrl = PaschController { gain: 10f64.powf(log_gain), ..pasch() };
        let d = vec![0.0; reference.len()];
        let run = actuator::run(&HybridParams::example(), &ctrl, &cfg, &reference, &d).unwrap();
        let series = [&run.position, &run.speed, &run.coil_current, &run.brake_torque, &run.motor_torque, &run.pressure, &run.dac];
        prop_assert!(series.iter().all(|s| s.iter().all(|v| v.is_finite())));
    }

    /// A profile of finite limits is either refused or entirely finite, from 10⁻³⁰⁰ to 10³⁰⁰.
    #[test]
    fn profiles_are_finite_or_refused(
        ld in -300.0f64..300.0, la in -300.0f64..300.0, lv in -300.0f64..300.0, lj in -300.0f64..300.0,
        lp in -300.0f64..0.0,
    ) {
        let (d, a, v, j, p) = (10f64.powf(ld), 10f64.powf(la), 10f64.powf(lv), 10f64.powf(lj), 10f64.powf(lp));
        // Keep the sampled ones small (the budget itself is tested above): at most 10⁵ samples.
        let small = |duration: f64| duration / p <= 1e5;
        let mut runs = vec![profile::step(d, p, 3)];
        if small(profile::Trapezoid::new(d, a, v).unwrap().duration()) {
            runs.push(profile::trapezoid(d, a, v, p));
        }
        if small(profile::SCurve::new(d, a, v, j).unwrap().duration()) {
            runs.push(profile::s_curve(d, a, v, j, p));
        }
        for prof in runs.into_iter().flatten() {
            prop_assert!(prof.position.iter().chain(&prof.velocity).all(|x| x.is_finite()));
            prop_assert!(prof.position.len() <= MAX_SAMPLES);
        }
    }
}
