//! The batch entry (axislab_core::batch): each point's figures are those of a single run of the same
//! configuration (Seethaler 1993, chapter 3), whatever the threads, and a refused point leaves the others
//! as they are.

use axislab_core::axis::{THESIS_AXIS, THESIS_DAC, THESIS_ENCODER};
use axislab_core::batch::{figures, run_batch, BatchPoints, BatchReference, BatchStatus, Judging};
use axislab_core::feed_hold::{Allowance, Criterion};
use axislab_core::integrate::Method;
use axislab_core::interp::{interpolate, PositionSpline};
use axislab_core::machine::{simulate_rows, simulate_rows_for_figures, AxisConfig, MachineConfig, References};
use axislab_core::metrics::distance_to_polyline_exhaustive;
use proptest::prelude::*;

fn axis(name: &str) -> AxisConfig {
    AxisConfig {
        name: name.into(),
        plant: THESIS_AXIS,
        dac: THESIS_DAC,
        encoder: THESIS_ENCODER,
        filter: (34.0, 0.9015, -0.3333),
        pid: None,
        allowance: Allowance { phase_lag: 3.75e-3, delta_static: 10.0 },
        feedforward_lag: 0.0,
        disturbance: None,
        clamp: None,
    }
}

fn config(settle_time: f64, hold_timeout: f64) -> MachineConfig {
    MachineConfig {
        slave_period: 0.5e-3,
        substeps: 3,
        method: Method::Rk2,
        criterion: Criterion::VelocitySpline,
        hold_timeout,
        settle_time,
        max_time: 20.0,
        divergence_limit: 1e9,
    }
}

/// The corner of `sample.m` (Seethaler 1993, appendix 3) at `inc` BLU per master period, interpolated
/// by the velocity spline (eq 3.11) into `(samples, axes)` rows.
fn corner_rows(inc: f64) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..15).map(|k| inc * k as f64).collect();
    let y: Vec<f64> =
        (0..15).map(|k: i32| inc * (if k <= 4 { k } else if k <= 10 { 8 - k } else { k - 12 }) as f64).collect();
    let refs: Vec<_> =
        [x, y].iter().map(|m| interpolate(m, 32, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap()).collect();
    let n = refs[0].position.len();
    let (mut p, mut v) = (Vec::with_capacity(2 * n), Vec::with_capacity(2 * n));
    for k in 0..n {
        for r in &refs {
            p.push(r.position[k]);
            v.push(r.velocity[k]);
        }
    }
    (p, v)
}

/// The master samples of [`corner_rows`], as `(samples, axes)` rows.
fn corner_master(inc: f64) -> Vec<f64> {
    (0..15i32)
        .flat_map(|k| [inc * k as f64, inc * (if k <= 4 { k } else if k <= 10 { 8 - k } else { k - 12 }) as f64])
        .collect()
}

/// One point's parameters: criterion code, filter `(Kp, A, B)`, phase lag, δ, feedforward, reference.
#[derive(Debug, Clone)]
struct Point {
    criterion: u8,
    filter: (f64, f64, f64),
    phase_lag: f64,
    delta: f64,
    feedforward: f64,
    reference: u32,
}

fn point() -> impl Strategy<Value = Point> {
    (0u8..4, 10.0f64..80.0, 0.85f64..0.95, -0.6f64..-0.1, 0.0f64..6e-3, -5.0f64..60.0, any::<bool>(), 0u32..3).prop_map(
        |(criterion, kp, a, b, phase_lag, delta, ff, reference)| Point {
            criterion,
            filter: (kp, a, b),
            phase_lag,
            delta,
            feedforward: if ff { 3e-3 } else { 0.0 },
            reference,
        },
    )
}

fn flat(points: &[Point]) -> [Vec<f64>; 6] {
    let mut out: [Vec<f64>; 6] = Default::default();
    for p in points {
        for _ in 0..2 {
            out[0].push(p.filter.0);
            out[1].push(p.filter.1);
            out[2].push(p.filter.2);
            out[3].push(p.phase_lag);
            out[4].push(p.delta);
            out[5].push(p.feedforward);
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A random batch over two references (and an index past them) equals, point by point and bit for
    /// bit, one `simulate_rows` of the point's configuration judged by `figures`; on one thread and two.
    #[test]
    fn batch_figures_are_single_runs(points in proptest::collection::vec(point(), 1..24),
                                     settle in prop_oneof![Just(0.0), Just(0.05), Just(0.3)],
                                     hold in prop_oneof![Just(0.02), Just(1.0)],
                                     tolerance in prop_oneof![Just(None), Just(Some(15.0))]) {
        let axes = [axis("x"), axis("y")];
        let cfg = config(settle, hold);
        let rows = [corner_rows(533.0), corner_rows(900.0)];
        let masters = [corner_master(533.0), corner_master(900.0)];
        let references: Vec<BatchReference> = rows.iter().enumerate().map(|(k, (p, v))| BatchReference {
            refs: References { n_axes: 2, position: p, velocity: v }, path: p, master: Some(masters[k].as_slice()),
            slave_period: 0.5e-3, max_time: 20.0,
        }).collect();
        let index: Vec<u32> = points.iter().map(|p| p.reference).collect();
        let codes: Vec<u8> = points.iter().map(|p| p.criterion).collect();
        let f = flat(&points);
        let batch = BatchPoints { reference: &index, criterion: &codes, kp: &f[0], a: &f[1], b: &f[2],
                                  phase_lag: &f[3], delta_static: &f[4], feedforward_lag: &f[5] };
        let judging = Judging { settle_band: 2.0, tolerance };
        let two = run_batch(&axes, &cfg, &references, &batch, &judging, 2).unwrap();
        let one = run_batch(&axes, &cfg, &references, &batch, &judging, 1).unwrap();
        // Debug text: floats print as their shortest exact form, and NaN equals NaN there.
        prop_assert_eq!(format!("{one:?}"), format!("{two:?}"));
        let mut invalid = Vec::new();
        for (k, p) in points.iter().enumerate() {
            let mut mine = axes.to_vec();
            for a in &mut mine {
                a.filter = p.filter;
                a.allowance = Allowance { phase_lag: p.phase_lag, delta_static: p.delta };
                a.feedforward_lag = p.feedforward;
            }
            let criterion = [Criterion::None, Criterion::Static, Criterion::Absolute, Criterion::VelocitySpline][p.criterion as usize];
            let c = MachineConfig { criterion, ..cfg };
            let single = match references.get(p.reference as usize) {
                None => None,
                Some(r) => simulate_rows(&mine, r.refs, &c, None).ok().map(|run| (run, r.path, r.master)),
            };
            let Some((run, path, master)) = single else {
                prop_assert_eq!(two.status[k], BatchStatus::Invalid as u8);
                invalid.push(k);
                continue;
            };
            let fig = figures(&run, &mine, &c, path, master, &judging).unwrap();
            prop_assert_eq!(two.status[k], fig.status as u8);
            for (got, want) in [(two.traverse_time[k], fig.traverse_time), (two.hold_time[k], fig.hold_time),
                                (two.max_path_error[k], fig.max_path_error), (two.rms_path_error[k], fig.rms_path_error),
                                (two.stop_error[k], fig.stop_error), (two.peak_current[k], fig.peak_current),
                                (two.saturated_time[k], fig.saturated_time), (two.settle_time[k], fig.settle_time),
                                (two.status_time[k], fig.status_time),
                                (two.max_path_error_master[k], fig.max_path_error_master),
                                (two.rms_path_error_master[k], fig.rms_path_error_master)] {
                prop_assert_eq!(got.to_bits(), want.to_bits());
            }
            // The core's own times, unchanged by the judging.
            prop_assert_eq!(two.traverse_time[k].to_bits(), run.traverse_time.unwrap_or(f64::NAN).to_bits());
            prop_assert_eq!(two.hold_time[k], run.hold_time);
            // Without a settle time no row is cut: the peak current is the run's, and the path error the
            // exhaustive distance's largest (the overshoot past the end aside, so at most that).
            if settle == 0.0 && !run.is_empty() {
                let peak = run.current.iter().fold(0.0f64, |m, c| m.max(c.abs()));
                prop_assert_eq!(two.peak_current[k], peak);
                let d = distance_to_polyline_exhaustive(&run.position, path, 2).unwrap();
                let largest = d.iter().fold(0.0f64, |m, &x| m.max(x));
                prop_assert!(two.max_path_error[k] <= largest && two.stop_error[k] <= largest);
                prop_assert_eq!(two.max_path_error[k].max(two.stop_error[k]), largest);
                prop_assert!(two.rms_path_error[k] <= two.max_path_error[k]);
            }
        }
        let refused: Vec<usize> = two.invalid.iter().map(|(k, _)| *k).collect();
        prop_assert_eq!(refused, invalid);
    }
}

#[test]
fn a_run_for_figures_records_the_full_runs_columns() {
    // With and without settling, and with a 20 ms hold timeout at δ = 0: the columns a
    // run for figures keeps are the full run's, bit for bit, and the others are left empty.
    let (p, v) = corner_rows(533.0);
    for (settle, hold, delta) in [(0.0, 1.0, 10.0), (0.3, 1.0, 10.0), (0.0, 0.02, 0.0)] {
        let mut axes = [axis("x"), axis("y")];
        for a in &mut axes {
            a.allowance.delta_static = delta;
        }
        let refs = References { n_axes: 2, position: &p, velocity: &v };
        let full = simulate_rows(&axes, refs, &config(settle, hold), None).unwrap();
        let lean = simulate_rows_for_figures(&axes, refs, &config(settle, hold), None).unwrap();
        assert!(!full.time.is_empty());
        assert_eq!(format!("{:?}", (full.status, full.traverse_time, full.hold_time)),
                   format!("{:?}", (lean.status, lean.traverse_time, lean.hold_time)));
        for (a, b) in [(&full.time, &lean.time), (&full.position, &lean.position), (&full.error, &lean.error),
                       (&full.current, &lean.current)] {
            assert_eq!(a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), b.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
        }
        assert!(lean.voltage.is_empty() && lean.filter_output.is_empty());
        assert!(lean.reference_index.is_empty() && lean.state_line.is_empty());
    }
}

#[test]
fn a_negative_delta_is_its_points_refusal() {
    let axes = [axis("x"), axis("y")];
    let (p, v) = corner_rows(533.0);
    let refs = [BatchReference {
        refs: References { n_axes: 2, position: &p, velocity: &v },
        path: &p,
        master: None,
        slave_period: 0.5e-3,
        max_time: 20.0,
    }];
    let pts: Vec<Point> = [10.0, -1.0, 10.0]
        .iter()
        .map(|&delta| Point { criterion: 3, filter: (34.0, 0.9015, -0.3333), phase_lag: 3.75e-3, delta, feedforward: 0.0, reference: 0 })
        .collect();
    let f = flat(&pts);
    let batch = BatchPoints { reference: &[0, 0, 0], criterion: &[3, 3, 3], kp: &f[0], a: &f[1], b: &f[2],
                              phase_lag: &f[3], delta_static: &f[4], feedforward_lag: &f[5] };
    let out = run_batch(&axes, &config(0.0, 1.0), &refs, &batch, &Judging { settle_band: 2.0, tolerance: None }, 0).unwrap();
    assert_eq!(out.status, vec![0, BatchStatus::Invalid as u8, 0]);
    assert_eq!(out.invalid.len(), 1);
    assert!(out.invalid[0].1.to_string().contains("delta_static"), "{}", out.invalid[0].1);
    assert_eq!(out.traverse_time[0], out.traverse_time[2]);
    assert!(out.traverse_time[1].is_nan());
    // No master polyline given: its error is not measured.
    assert!(out.max_path_error_master[0].is_nan());
    // The velocity spline at 500 RPM with δ = 10 BLU traverses later than the 0.224 s programmed.
    assert!(out.traverse_time[0] > 0.224);
}

#[test]
fn arrays_of_the_wrong_length_refuse_the_batch() {
    let axes = [axis("x"), axis("y")];
    let (p, v) = corner_rows(533.0);
    let refs = [BatchReference {
        refs: References { n_axes: 2, position: &p, velocity: &v },
        path: &p,
        master: None,
        slave_period: 0.5e-3,
        max_time: 20.0,
    }];
    let two = [1.0, 1.0];
    let batch = BatchPoints { reference: &[0], criterion: &[3], kp: &[34.0], a: &two, b: &two, phase_lag: &two,
                              delta_static: &two, feedforward_lag: &two };
    let e = run_batch(&axes, &config(0.0, 1.0), &refs, &batch, &Judging { settle_band: 2.0, tolerance: None }, 1)
        .unwrap_err();
    assert_eq!(e.key(), "kp");
}

#[test]
fn a_batch_larger_than_a_chunk_keeps_every_point_in_its_place() {
    // 20 000 points (more than the 16 384 laid out at a time) of a short move, δ 0 and 40 BLU by turns
    // (neighbours differ): each point's figures are its own single run's, on either side of the boundary.
    let axes = [axis("x"), axis("y")];
    let (x, y) = (vec![0.0, 300.0, 600.0, 900.0], vec![0.0, 300.0, 300.0, 300.0]);
    let refs: Vec<_> =
        [x, y].iter().map(|m| interpolate(m, 32, 0.016, PositionSpline::ConstantAcceleration, 2).unwrap()).collect();
    let n_ref = refs[0].position.len();
    let p: Vec<f64> = (0..n_ref).flat_map(|k| [refs[0].position[k], refs[1].position[k]]).collect();
    let v: Vec<f64> = (0..n_ref).flat_map(|k| [refs[0].velocity[k], refs[1].velocity[k]]).collect();
    let reference = BatchReference {
        refs: References { n_axes: 2, position: &p, velocity: &v },
        path: &p,
        master: None,
        slave_period: 0.5e-3,
        max_time: 2.0,
    };
    let n = 20_000;
    let pts: Vec<Point> = (0..n)
        .map(|k| Point {
            criterion: 3,
            filter: (34.0, 0.9015, -0.3333),
            phase_lag: 3.75e-3,
            delta: if k % 2 == 0 { 0.0 } else { 40.0 },
            feedforward: 0.0,
            reference: 0,
        })
        .collect();
    let f = flat(&pts);
    let (index, codes) = (vec![0u32; n], vec![3u8; n]);
    let batch = BatchPoints { reference: &index, criterion: &codes, kp: &f[0], a: &f[1], b: &f[2],
                              phase_lag: &f[3], delta_static: &f[4], feedforward_lag: &f[5] };
    let cfg = config(0.0, 1.0);
    let judging = Judging { settle_band: 2.0, tolerance: None };
    let out = run_batch(&axes, &cfg, &[reference], &batch, &judging, 2).unwrap();
    assert_eq!(out.status.len(), n);
    assert_ne!(out.traverse_time[16_383].to_bits(), out.traverse_time[16_384].to_bits());
    for k in [0, 16_383, 16_384, 16_385, n - 1] {
        let mut mine = axes.to_vec();
        for a in &mut mine {
            a.allowance.delta_static = pts[k].delta;
        }
        let run = simulate_rows(&mine, reference.refs, &cfg, None).unwrap();
        let fig = figures(&run, &mine, &cfg, &p, None, &judging).unwrap();
        assert_eq!(out.traverse_time[k].to_bits(), fig.traverse_time.to_bits(), "point {k}");
        assert_eq!(out.max_path_error[k].to_bits(), fig.max_path_error.to_bits(), "point {k}");
        assert_eq!(out.rms_path_error[k].to_bits(), fig.rms_path_error.to_bits(), "point {k}");
    }
}
