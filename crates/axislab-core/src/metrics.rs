//! Contour (path) error: the distance from the actual position to the reference path
//! (Seethaler 1993, section 4.1.5 and the performance factor of eq 4.9).
//!
//! The path is a polyline through points in N dimensions: the master samples, or the slave reference
//! samples (the splined path the slaves are given). Segments are grouped in blocks with bounding boxes so
//! that a query skips every block that cannot hold a nearer point; the result is the exact minimum.

use crate::error::{all_finite_rows, invalid, Result};

/// Segments per bounding-box block.
const BLOCK: usize = 32;

#[inline(always)]
fn segment_distance2(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let (mut ds, mut ss) = (0.0, 0.0);
    for k in 0..p.len() {
        let s = b[k] - a[k];
        ds += (p[k] - a[k]) * s;
        ss += s * s;
    }
    let t = if ss > 0.0 { (ds / ss).clamp(0.0, 1.0) } else { 0.0 };
    let mut d2 = 0.0;
    for k in 0..p.len() {
        let d = p[k] - (a[k] + t * (b[k] - a[k]));
        d2 += d * d;
    }
    d2
}

/// Distance from each of the points (rows of length `n`, row-major) to the polyline `path` (rows of
/// length `n`). A path of one point is that point; no points give no distances.
///
/// Every coordinate must be finite (the error names `points[row, column]` or `path[row, column]`).
pub fn distance_to_polyline(points: &[f64], path: &[f64], n: usize) -> Result<Vec<f64>> {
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
    let m = path.len() / n;
    let segs = m.saturating_sub(1).max(1);
    let vertex = |i: usize| &path[i.min(m - 1) * n..i.min(m - 1) * n + n];
    // Bounding box of each block of segments (vertices start..=end).
    let nblocks = segs.div_ceil(BLOCK);
    let mut lo = vec![f64::INFINITY; nblocks * n];
    let mut hi = vec![f64::NEG_INFINITY; nblocks * n];
    for b in 0..nblocks {
        let (s0, s1) = (b * BLOCK, ((b + 1) * BLOCK).min(segs));
        for v in s0..=s1.min(m - 1) {
            for k in 0..n {
                lo[b * n + k] = lo[b * n + k].min(vertex(v)[k]);
                hi[b * n + k] = hi[b * n + k].max(vertex(v)[k]);
            }
        }
    }
    let block_min = |b: usize, best: &mut f64, p: &[f64]| {
        let (s0, s1) = (b * BLOCK, ((b + 1) * BLOCK).min(segs));
        for s in s0..s1 {
            let d = segment_distance2(p, vertex(s), vertex(s + 1));
            if d < *best {
                *best = d;
            }
        }
    };
    let mut out = Vec::with_capacity(points.len() / n);
    let mut hint = 0usize;
    for p in points.chunks_exact(n) {
        let mut best = f64::INFINITY;
        block_min(hint, &mut best, p);
        let mut best_block = hint;
        for b in 0..nblocks {
            if b == hint {
                continue;
            }
            let mut lb = 0.0;
            for k in 0..n {
                let d = (lo[b * n + k] - p[k]).max(p[k] - hi[b * n + k]).max(0.0);
                lb += d * d;
            }
            if lb < best {
                let before = best;
                block_min(b, &mut best, p);
                if best < before {
                    best_block = b;
                }
            }
        }
        hint = best_block;
        out.push(best.sqrt());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(points: &[f64], path: &[f64], n: usize) -> Vec<f64> {
        let m = path.len() / n;
        points
            .chunks_exact(n)
            .map(|p| {
                (0..m.saturating_sub(1).max(1))
                    .map(|s| segment_distance2(p, &path[s * n..s * n + n], &path[(s + 1).min(m - 1) * n..(s + 1).min(m - 1) * n + n]))
                    .fold(f64::INFINITY, f64::min)
                    .sqrt()
            })
            .collect()
    }

    #[test]
    fn distance_to_a_corner() {
        let path = [0.0, 0.0, 10.0, 10.0, 20.0, 0.0];
        let d = distance_to_polyline(&[10.0, 12.0, 5.0, 5.0, 25.0, 0.0], &path, 2).unwrap();
        assert!((d[0] - 2.0).abs() < 1e-12);
        assert!(d[1].abs() < 1e-12);
        assert!((d[2] - 5.0).abs() < 1e-12);
    }

    proptest::proptest! {
        #[test]
        fn blocks_find_the_exact_minimum(seed in 0u64..1000) {
            // A wiggly 3-D path of 200 vertices and 50 points, checked against a brute-force search.
            let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let mut rnd = || { x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5 };
            let mut path = Vec::new();
            let mut c = [0.0f64; 3];
            for _ in 0..200 { for k in 0..3 { c[k] += rnd(); path.push(c[k]); } }
            let points: Vec<f64> = (0..150).map(|_| 8.0 * rnd()).collect();
            let fast = distance_to_polyline(&points, &path, 3).unwrap();
            let slow = brute(&points, &path, 3);
            for (a, b) in fast.iter().zip(&slow) { proptest::prop_assert!((a - b).abs() < 1e-12); }
        }
    }
}
