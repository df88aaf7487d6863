//! Steps per second of the 2-axis corner run (simple servo), timed in Rust alone:
//! `cargo run --release -p axislab-core --example corner_speed`. The run is timed as Python calls it:
//! `simulate_rows` over the reference rows, laid out once beforehand.

use axislab_core::axis::{THESIS_AXIS, THESIS_DAC, THESIS_ENCODER};
use axislab_core::feed_hold::{Allowance, Criterion};
use axislab_core::integrate::Method;
use axislab_core::interp::{interpolate, PositionSpline};
use axislab_core::machine::{simulate, simulate_rows, AxisConfig, MachineConfig, References};
use std::time::Instant;

fn main() {
    let axis = |name: &str| AxisConfig {
        name: name.into(),
        plant: THESIS_AXIS,
        dac: THESIS_DAC,
        encoder: THESIS_ENCODER,
        filter: (33.98971469575208, 0.9014942452054795, -0.33333333333333337),
        pid: None,
        allowance: Allowance { phase_lag: 0.0, delta_static: 0.0 },
        feedforward_lag: 0.0,
        disturbance: None,
        clamp: None,
    };
    // The corner of sample.m, its legs repeated 40 times.
    let legs: Vec<usize> = [4, 6, 4].repeat(40);
    let (mut x, mut y) = (vec![1066.0], vec![1066.0]);
    for (k, n) in legs.iter().enumerate() {
        for _ in 0..*n {
            x.push(x.last().unwrap() + 533.0);
            y.push(y.last().unwrap() + if k % 2 == 0 { 533.0 } else { -533.0 });
        }
    }
    let refs: Vec<_> = [x, y].iter().map(|m| interpolate(m, 32, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap()).collect();
    let axes = [axis("x"), axis("y")];
    let cfg = MachineConfig {
        slave_period: 0.5e-3,
        substeps: 3,
        method: Method::Rk2,
        criterion: Criterion::None,
        hold_timeout: 1.0,
        settle_time: 0.0,
        max_time: 100.0,
        divergence_limit: 1e9,
    };
    // The (samples, axes) rows a numpy array hands the binding.
    let n = refs[0].position.len();
    let rows = |f: fn(&axislab_core::interp::SlaveReference) -> &Vec<f64>| -> Vec<f64> {
        (0..n).flat_map(|k| refs.iter().map(move |r| f(r)[k])).collect()
    };
    let (position, velocity) = (rows(|r| &r.position), rows(|r| &r.velocity));
    let view = References { n_axes: 2, position: &position, velocity: &velocity };
    assert_eq!(simulate_rows(&axes, view, &cfg, None).unwrap(), simulate(&axes, &refs, &cfg).unwrap());
    let mut best = f64::INFINITY;
    let mut steps = 0;
    for _ in 0..200 {
        let t = Instant::now();
        let run = simulate_rows(&axes, view, &cfg, None).unwrap();
        best = best.min(t.elapsed().as_secs_f64());
        steps = run.len();
    }
    println!("{steps} steps, best {:.3} ms, {:.3e} steps/s, {:.1} ns/step", best * 1e3, steps as f64 / best, best / steps as f64 * 1e9);
}
