//! Contour (path) error: the distance from the actual position to the reference path
//! (Seethaler 1993, section 4.1.5 and the performance factor of eq 4.9).
//!
//! The path is a polyline through points in N dimensions: the master samples, or the slave reference
//! samples (the splined path the slaves are given). [`distance_to_polyline`] searches a
//! [`SegmentTree`] (a bounding-box hierarchy over the segments, in path order) starting from the previous
//! point's nearest segment, so a run costs `O(points · log segments)`; the result is the exact minimum,
//! the same number as the exhaustive search [`distance_to_polyline_exhaustive`] gives.

use crate::error::{all_finite_rows, invalid, Result};
use crate::segment_tree::{segment_distance2, SegmentTree, BATCH};

/// Check the shapes and values shared by both searches; returns the number of path vertices.
fn check(points: &[f64], path: &[f64], n: usize) -> Result<usize> {
    if n == 0 || points.len() % n != 0 || path.len() % n != 0 {
        return Err(invalid(
            "path error input",
            format!("{} point values, {} path values, {} dimensions", points.len(), path.len(), n),
            "whole rows of n >= 1 values",
        ));
    }
    if path.is_empty() {
        return Err(invalid("path", "0 points", "at least one point"));
    }
    all_finite_rows("points", points, n)?;
    all_finite_rows("path", path, n)?;
    Ok(path.len() / n)
}

/// Distance from each of the points (rows of length `n`, row-major) to the polyline `path` (rows of
/// length `n`). A path of one point is that point; no points give no distances.
///
/// Each point's search starts at the segment nearest to the point before it, and a bounding-box
/// hierarchy proves the minimum (see [`crate::segment_tree`]): the distances equal those of
/// [`distance_to_polyline_exhaustive`] exactly, at a cost that grows as `points · log segments` when
/// successive points lie near successive parts of the path (a run and its reference).
///
/// Every coordinate must be finite (the error names `points[row, column]` or `path[row, column]`).
pub fn distance_to_polyline(points: &[f64], path: &[f64], n: usize) -> Result<Vec<f64>> {
    check(points, path, n)?;
    let scale = points.iter().chain(path).fold(0.0f64, |m, v| m.max(v.abs()));
    let tree = SegmentTree::new(path, n, scale);
    let mut out = vec![0.0; points.len() / n];
    let (mut hint, mut scratch) = (0usize, tree.batch_scratch());
    for (batch, d) in points.chunks(BATCH * n).zip(out.chunks_mut(BATCH)) {
        tree.nearest_batch(batch, &mut hint, d, &mut scratch);
        for v in d.iter_mut() {
            *v = v.sqrt();
        }
    }
    Ok(out)
}

/// The distances of [`distance_to_polyline`] by measuring every point against every segment: the
/// reference the indexed search is tested against (`O(points · segments)`; for small inputs only).
pub fn distance_to_polyline_exhaustive(points: &[f64], path: &[f64], n: usize) -> Result<Vec<f64>> {
    let m = check(points, path, n)?;
    let vertex = |i: usize| &path[i.min(m - 1) * n..i.min(m - 1) * n + n];
    let segs = m.saturating_sub(1).max(1);
    Ok(points
        .chunks_exact(n)
        .map(|p| (0..segs).map(|s| segment_distance2(p, vertex(s), vertex(s + 1))).fold(f64::INFINITY, f64::min).sqrt())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn distance_to_a_corner() {
        let path = [0.0, 0.0, 10.0, 10.0, 20.0, 0.0];
        let d = distance_to_polyline(&[10.0, 12.0, 5.0, 5.0, 25.0, 0.0], &path, 2).unwrap();
        assert!((d[0] - 2.0).abs() < 1e-12);
        assert!(d[1].abs() < 1e-12);
        assert!((d[2] - 5.0).abs() < 1e-12);
    }

    #[test]
    fn a_single_point_path_is_that_point() {
        let d = distance_to_polyline(&[3.0, 4.0, 0.0, 0.0], &[0.0, 0.0], 2).unwrap();
        assert_eq!(d, vec![5.0, 0.0]);
        assert_eq!(d, distance_to_polyline_exhaustive(&[3.0, 4.0, 0.0, 0.0], &[0.0, 0.0], 2).unwrap());
    }

    #[test]
    fn bad_input_is_named() {
        assert!(distance_to_polyline(&[0.0], &[], 1).is_err());
        assert!(distance_to_polyline(&[0.0, 1.0, 2.0], &[0.0, 0.0], 2).is_err());
        let e = distance_to_polyline(&[0.0, f64::NAN], &[0.0, 0.0], 2).unwrap_err();
        assert!(e.to_string().contains("points[0, 1]"), "{e}");
    }

    fn same(points: &[f64], path: &[f64], n: usize) -> std::result::Result<(), TestCaseError> {
        let fast = distance_to_polyline(points, path, n).unwrap();
        let slow = distance_to_polyline_exhaustive(points, path, n).unwrap();
        prop_assert_eq!(fast.len(), slow.len());
        for (i, (a, b)) in fast.iter().zip(&slow).enumerate() {
            // The same formula over a superset of the nearest segments: the same number, not merely close.
            prop_assert!(a.to_bits() == b.to_bits(), "point {}: indexed {} exhaustive {}", i, a, b);
        }
        Ok(())
    }

    /// A deterministic stream of uniform numbers in [-0.5, 0.5).
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        move || {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        }
    }

    /// Points that follow the path (a run and its reference), then a few far away and some at random.
    fn follow(path: &[f64], n: usize, rnd: &mut impl FnMut() -> f64, noise: f64, far: f64) -> Vec<f64> {
        let mut points = Vec::new();
        for row in path.chunks_exact(n) {
            points.extend(row.iter().map(|c| c + noise * rnd()));
        }
        for _ in 0..10 {
            points.extend((0..n).map(|_| far * rnd()));
        }
        points
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn random_walks_in_1_to_4_dimensions(seed in 0u64..u64::MAX, n in 1usize..=4, m in 1usize..300,
                                             noise in 0.0f64..3.0) {
            let mut rnd = uniform(seed);
            let mut path = Vec::new();
            let mut c = vec![0.0f64; n];
            for _ in 0..m { for k in 0..n { c[k] += rnd(); path.push(c[k]); } }
            let points = follow(&path, n, &mut rnd, noise, 40.0);
            same(&points, &path, n)?;
        }

        #[test]
        fn repeated_points_and_stops(seed in 0u64..u64::MAX, m in 1usize..200, repeat in 1usize..20) {
            // Runs of equal vertices (a dwell: segments of no length) between moves.
            let mut rnd = uniform(seed);
            let mut path = Vec::new();
            let mut c = [0.0f64; 3];
            for i in 0..m {
                for k in 0..3 { c[k] += 5.0 * rnd(); }
                for _ in 0..if i % 3 == 0 { repeat } else { 1 } { path.extend_from_slice(&c); }
            }
            let points = follow(&path, 3, &mut rnd, 0.5, 100.0);
            same(&points, &path, 3)?;
        }

        #[test]
        fn a_circle_run_many_times(seed in 0u64..u64::MAX, turns in 1usize..30, per_turn in 3usize..60,
                                   noise in 0.0f64..20.0) {
            // Every pass comes back to the same place; the points run along it in order or jump about.
            let mut rnd = uniform(seed);
            let r = 1000.0 * (1.0 + rnd());
            let mut path = Vec::new();
            for i in 0..turns * per_turn {
                let th = std::f64::consts::TAU * i as f64 / per_turn as f64;
                path.extend_from_slice(&[r * th.cos() + 1e5, r * th.sin() - 2e5, 0.01 * i as f64]);
            }
            let points = follow(&path, 3, &mut rnd, noise, 3000.0);
            same(&points, &path, 3)?;
            let mut shuffled = Vec::new();
            for _ in 0..200 { shuffled.extend_from_slice(&[1e5 + 2.5 * r * rnd(), -2e5 + 2.5 * r * rnd(), rnd()]); }
            same(&shuffled, &path, 3)?;
        }

        #[test]
        fn a_zig_zag(seed in 0u64..u64::MAX, legs in 1usize..200, width in 0.001f64..1e4) {
            // Long parallel legs close together: a window of neighbouring segments is no proof here.
            let mut rnd = uniform(seed);
            let mut path = Vec::new();
            for i in 0..legs {
                let x = if i % 2 == 0 { 0.0 } else { width };
                path.extend_from_slice(&[x, i as f64 * 0.1]);
            }
            let points = follow(&path, 2, &mut rnd, 0.3, 2.0 * width);
            same(&points, &path, 2)?;
        }

        #[test]
        fn points_at_large_coordinates(seed in 0u64..u64::MAX, offset in -1e9f64..1e9, m in 2usize..100) {
            // BLU of a long axis: rounding of large coordinates must not hide the nearest segment.
            let mut rnd = uniform(seed);
            let mut path = Vec::new();
            let mut c = [offset, -offset];
            for _ in 0..m { for k in 0..2 { c[k] += 1e-3 * rnd(); path.push(c[k]); } }
            let points = follow(&path, 2, &mut rnd, 1e-4, 1e-2);
            let points: Vec<f64> = points.iter().enumerate().map(|(i, v)| if i >= 2 * m { v + [offset, -offset][i % 2] } else { *v }).collect();
            same(&points, &path, 2)?;
        }
    }
}
