//! Properties of the N-axis master/slave loop (Seethaler 1993, chapter 3).

use axislab_core::axis::{THESIS_AXIS, THESIS_DAC, THESIS_ENCODER};
use axislab_core::feed_hold::{Allowance, Criterion};
use axislab_core::integrate::Method;
use axislab_core::interp::{interpolate, PositionSpline};
use axislab_core::machine::{simulate, AxisConfig, MachineConfig, Status};
use proptest::prelude::*;

fn axis(name: &str, kp: f64, b: f64, delta: f64) -> AxisConfig {
    AxisConfig {
        name: name.into(),
        plant: THESIS_AXIS,
        dac: THESIS_DAC,
        encoder: THESIS_ENCODER,
        // Table 4.4 filter, designed for ζ = 1 and φss = 3 ms.
        filter: (kp, 0.9015, b),
        pid: None,
        allowance: Allowance { phase_lag: 3.75e-3, delta_static: delta },
        feedforward_lag: 0.0,
        disturbance: None,
        clamp: None,
    }
}

fn config(criterion: Criterion) -> MachineConfig {
    MachineConfig {
        slave_period: 0.5e-3,
        substeps: 3,
        method: Method::Rk2,
        criterion,
        hold_timeout: 1.0,
        settle_time: 0.0,
        max_time: 20.0,
        divergence_limit: 1e9,
    }
}

fn corner(inc: f64) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..15).map(|k| inc * k as f64).collect();
    let y: Vec<f64> = (0..15).map(|k: i32| inc * (if k <= 4 { k } else if k <= 10 { 8 - k } else { k - 12 }) as f64).collect();
    (x, y)
}

#[test]
fn simple_servo_traverses_in_the_programmed_time() {
    // Table 4.1: 14 master periods of 16 ms, the simple servo never holds.
    let (x, y) = corner(533.0);
    let refs: Vec<_> =
        [x, y].iter().map(|m| interpolate(m, 32, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap()).collect();
    let axes = [axis("x", 34.0, -0.3333, 0.0), axis("y", 34.0, -0.3333, 0.0)];
    let run = simulate(&axes, &refs, &config(Criterion::None)).unwrap();
    assert_eq!(run.status, Status::Ok);
    assert!((run.traverse_time.unwrap() - 0.224).abs() < 1e-12);
    assert_eq!(run.hold_time, 0.0);
}

#[test]
fn unstable_filter_is_reported_as_diverged() {
    let (x, y) = corner(533.0);
    let refs: Vec<_> =
        [x, y].iter().map(|m| interpolate(m, 32, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap()).collect();
    let axes = [axis("x", 34.0, -1.5, 0.0), axis("y", 34.0, -1.5, 0.0)];
    let run = simulate(&axes, &refs, &config(Criterion::None)).unwrap();
    assert!(matches!(run.status, Status::Diverged { .. }));
    assert!(run.position.iter().chain(&run.filter_output).all(|v| v.is_finite()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn a_held_reference_never_moves(inc in 100.0f64..1200.0, delta in 0.0f64..40.0, jerk in any::<bool>()) {
        let (x, y) = corner(inc);
        let spline = if jerk { PositionSpline::ConstantJerk { max_acceleration: 1.96e6 } } else { PositionSpline::ConstantAcceleration };
        let refs: Vec<_> = [x, y].iter().map(|m| interpolate(m, 32, 0.016, spline, 2).unwrap()).collect();
        let axes = [axis("x", 34.0, -0.3333, delta), axis("y", 34.0, -0.3333, delta)];
        let run = simulate(&axes, &refs, &config(Criterion::VelocitySpline)).unwrap();
        prop_assert!(run.position.iter().chain(&run.error).chain(&run.current).all(|v| v.is_finite()));
        for k in 1..run.len() {
            let step = run.reference_index[k] - run.reference_index[k - 1];
            prop_assert!(step <= 1);
            if run.state_line[k] == 0 {
                prop_assert_eq!(step, 0);
                for i in 0..2 {
                    let at = |row: usize| refs[i].position[run.reference_index[row] as usize];
                    prop_assert_eq!(at(k), at(k - 1));
                }
            }
        }
    }
}
