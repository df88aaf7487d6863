//! A bounding-box hierarchy over the segments of a polyline, in path order, for the nearest segment of a
//! point (the path error of [`crate::metrics`]).
//!
//! Leaves are runs of [`LEAF`] consecutive segments; each level above joins two neighbours, so a node's
//! box bounds a contiguous stretch of the path. A query first measures a window of segments around a hint
//! (the previous point's nearest segment: successive samples of a run lie near successive samples of its
//! reference), then walks the tree from the root, skipping every node whose box is farther than the best
//! distance found so far. The skip is conservative by a rounding margin (see [`SegmentTree::new`]), so the
//! minimum is taken over every segment whose computed distance could be the smallest: the result is the
//! same number the exhaustive search gives, bit for bit. A point near the path visits about two nodes a
//! level, so a run costs `O(points · log segments)` instead of `O(points · segments)`; a path that comes
//! back to the same place (a circle run many times) adds one descent per visit, as it must.
//! [`SegmentTree::nearest_batch`] shares one walk among [`BATCH`] successive points, which is what
//! [`crate::metrics::distance_to_polyline`] uses: about 0.2 µs a point on a run's 3-axis reference.

/// Segments per leaf.
pub const LEAF: usize = 8;

/// Segments on either side of the hint measured before the walk.
const WINDOW: usize = 1;

/// Squared distance from `p` to the segment `a`–`b` (to `a` if the segment has no length). This one
/// formula is used by every search, so that they agree exactly: the segment's direction `b − a` and the
/// reciprocal of its squared length are computed by [`segment_terms`] (the tree computes them once per
/// segment, the exhaustive search per pair: the same bits) and the distance by [`terms_distance2`].
#[inline(always)]
pub fn segment_distance2(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let n = p.len();
    let mut terms = [0.0f64; MAX_TERMS + 1];
    if n <= MAX_TERMS {
        let inv = segment_terms(a, b, &mut terms[..n]);
        terms_distance2::<0>(p, a, &terms[..n], inv)
    } else {
        let mut s = vec![0.0; n];
        let inv = segment_terms(a, b, &mut s);
        terms_distance2::<0>(p, a, &s, inv)
    }
}

/// Coordinates of a segment whose terms [`segment_distance2`] keeps on the stack.
const MAX_TERMS: usize = 8;

/// The direction `b − a` of a segment into `s`, and the reciprocal of its squared length (0 for a segment
/// of no length, or one so short that the reciprocal overflows: the distance is then to `a`, within the
/// segment's length, below 1e-154).
#[inline(always)]
pub fn segment_terms(a: &[f64], b: &[f64], s: &mut [f64]) -> f64 {
    let mut ss = 0.0;
    for k in 0..s.len() {
        s[k] = b[k] - a[k];
        ss += s[k] * s[k];
    }
    let inv = 1.0 / ss;
    if ss > 0.0 && inv.is_finite() {
        inv
    } else {
        0.0
    }
}

/// The larger of two finite numbers: one `maxsd`, where `f64::max` also orders NaNs (every coordinate a
/// search sees has been checked finite, so the answers agree).
#[inline(always)]
fn fmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `x` if positive, else 0 (see [`fmax`]).
#[inline(always)]
fn pos(x: f64) -> f64 {
    fmax(x, 0.0)
}

/// The length of a row: `N`, known at compile time for the common dimensions, or `n` when `N` is 0.
#[inline(always)]
fn dim<const N: usize>(n: usize) -> usize {
    if N == 0 {
        n
    } else {
        N
    }
}

/// Squared distance from `p` to the segment from `a` along `s` (`inv` the reciprocal of `|s|²`, from
/// [`segment_terms`]), with the row length `N` fixed (0: the slices' length); the operations and their
/// order do not depend on `N`, so neither does the result.
#[inline(always)]
#[allow(clippy::manual_clamp)] // clamp's NaN handling is not needed here (finite inputs) and costs
fn terms_distance2<const N: usize>(p: &[f64], a: &[f64], s: &[f64], inv: f64) -> f64 {
    let n = dim::<N>(p.len());
    let (p, a, s) = (&p[..n], &a[..n], &s[..n]);
    let mut ds = 0.0;
    for k in 0..n {
        ds += (p[k] - a[k]) * s[k];
    }
    let t = ds * inv;
    // `clamp(0, 1)` for the finite `t` the terms give (the same values; no NaN ordering on the way).
    let t = if t < 0.0 {
        0.0
    } else if t > 1.0 {
        1.0
    } else {
        t
    };
    let mut d2 = 0.0;
    for k in 0..n {
        let d = p[k] - (a[k] + t * s[k]);
        d2 += d * d;
    }
    d2
}

/// `(a, q)`: the coordinate of `p` along the unit vector `u` from `o`, and its distance from that line
/// (the perpendicular part formed explicitly, not as a difference of squares, so that it keeps its
/// precision near the line).
#[inline(always)]
fn along_across(p: &[f64], o: &[f64], u: &[f64]) -> (f64, f64) {
    let n = u.len();
    let mut a = 0.0;
    for k in 0..n {
        a += (p[k] - o[k]) * u[k];
    }
    let mut q2 = 0.0;
    for k in 0..n {
        let w = (p[k] - o[k]) - a * u[k];
        q2 += w * w;
    }
    (a, q2.sqrt())
}

/// One entry of a search's stack: a node's box distance², its level and its index in the level.
pub type Pending = (f64, u32, usize);

/// The hierarchy over the segments of one polyline (`path`: rows of `n` values, at least one row; a
/// single point is one segment of no length).
pub struct SegmentTree<'a> {
    path: &'a [f64],
    n: usize,
    segments: usize,
    /// Per node, `n` lower then `n` upper bounds; level 0 (the leaves) first.
    boxes: Vec<f64>,
    /// First node of each level in `boxes` (in nodes), and one past the last level.
    level_start: Vec<usize>,
    /// Absolute rounding margin [path units] added to the best distance before a node is skipped.
    slack: f64,
    /// Per segment, its direction `b − a` (`n` values) and the reciprocal of its squared length
    /// ([`segment_terms`]).
    terms: Vec<f64>,
    /// Per leaf, a box along its chord ([`SegmentTree::strip_distance2`]): the origin (`n` values), the
    /// chord's unit direction `u` (`n`), the range of the vertices' coordinates along `u` and the largest
    /// distance of a vertex from the chord's line (3 values).
    strips: Vec<f64>,
    /// Per segment, the range of its two vertices' coordinates along its leaf's `u`.
    spans: Vec<f64>,
    /// Per leaf, whether its segments' spans rise with the segment (both ends in order): a straight or
    /// gently bent stretch traversed one way, where the spans near a point are found by bisection.
    ordered: Vec<bool>,
}

impl<'a> SegmentTree<'a> {
    /// Build the boxes. `scale` is the largest coordinate magnitude of the path and of the points that
    /// will be queried: the computed distance of a point to a segment can fall below the true distance to
    /// the segment's box by a few roundings of numbers that large, so a node is skipped only when its box is
    /// farther than the best distance plus `64 n ε scale` (and a relative `64 n ε`), far above those
    /// roundings and far below any distance that matters.
    pub fn new(path: &'a [f64], n: usize, scale: f64) -> Self {
        let vertices = path.len() / n;
        let segments = vertices.saturating_sub(1).max(1);
        let vertex = |i: usize| &path[i.min(vertices - 1) * n..i.min(vertices - 1) * n + n];
        let leaves = segments.div_ceil(LEAF);
        let mut level_start = vec![0, leaves];
        let mut count = leaves;
        while count > 1 {
            count = count.div_ceil(2);
            level_start.push(level_start[level_start.len() - 1] + count);
        }
        let total = *level_start.last().unwrap_or(&0);
        let mut boxes = vec![0.0; total * 2 * n];
        for leaf in 0..leaves {
            let b = &mut boxes[leaf * 2 * n..(leaf + 1) * 2 * n];
            b[..n].fill(f64::INFINITY);
            b[n..].fill(f64::NEG_INFINITY);
            let (s0, s1) = (leaf * LEAF, ((leaf + 1) * LEAF).min(segments));
            for v in s0..=s1 {
                let x = vertex(v);
                for k in 0..n {
                    b[k] = b[k].min(x[k]);
                    b[n + k] = b[n + k].max(x[k]);
                }
            }
        }
        for l in 1..level_start.len() - 1 {
            let (below, here, end) = (level_start[l - 1], level_start[l], level_start[l + 1]);
            for i in 0..end - here {
                let (c0, c1) = (below + 2 * i, (below + 2 * i + 1).min(here - 1));
                for k in 0..n {
                    let lo = boxes[c0 * 2 * n + k].min(boxes[c1 * 2 * n + k]);
                    let hi = boxes[c0 * 2 * n + n + k].max(boxes[c1 * 2 * n + n + k]);
                    boxes[(here + i) * 2 * n + k] = lo;
                    boxes[(here + i) * 2 * n + n + k] = hi;
                }
            }
        }
        let slack = 64.0 * n as f64 * f64::EPSILON * scale;
        let mut terms = vec![0.0; segments * (n + 1)];
        for (sg, t) in terms.chunks_exact_mut(n + 1).enumerate() {
            t[n] = segment_terms(vertex(sg), vertex(sg + 1), &mut t[..n]);
        }
        let mut strips = vec![0.0; leaves * (2 * n + 3)];
        for (leaf, st) in strips.chunks_exact_mut(2 * n + 3).enumerate() {
            let (v0, v1) = (leaf * LEAF, ((leaf + 1) * LEAF).min(segments));
            let (o, rest) = st.split_at_mut(n);
            let (u, range) = rest.split_at_mut(n);
            o.copy_from_slice(vertex(v0));
            let mut len2 = 0.0;
            for k in 0..n {
                u[k] = vertex(v1)[k] - o[k];
                len2 += u[k] * u[k];
            }
            let len = len2.sqrt();
            for x in u.iter_mut() {
                *x = if len > 0.0 && len.is_finite() { *x / len } else { 0.0 };
            }
            let (mut lo, mut hi, mut r) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
            for v in v0..=v1 {
                let (a, q) = along_across(vertex(v), o, u);
                lo = lo.min(a);
                hi = hi.max(a);
                r = r.max(q);
            }
            range.copy_from_slice(&[lo, hi, r]);
        }
        let mut spans = vec![0.0; 2 * segments];
        for (sg, sp) in spans.chunks_exact_mut(2).enumerate() {
            let st = &strips[(sg / LEAF) * (2 * n + 3)..(sg / LEAF + 1) * (2 * n + 3)];
            let (a0, _) = along_across(vertex(sg), &st[..n], &st[n..2 * n]);
            let (a1, _) = along_across(vertex(sg + 1), &st[..n], &st[n..2 * n]);
            sp.copy_from_slice(&[a0.min(a1), a0.max(a1)]);
        }
        let ordered = (0..leaves)
            .map(|leaf| {
                let sp = &spans[2 * leaf * LEAF..2 * ((leaf + 1) * LEAF).min(segments)];
                sp.chunks_exact(2).zip(sp.chunks_exact(2).skip(1)).all(|(x, y)| x[0] <= y[0] && x[1] <= y[1])
            })
            .collect();
        Self { path, n, segments, boxes, level_start, slack, terms, strips, spans, ordered }
    }

    /// Number of segments (a single-point path has one, of no length).
    pub fn segments(&self) -> usize {
        self.segments
    }

    #[inline(always)]
    fn box_distance2<const N: usize>(&self, node: usize, p: &[f64]) -> f64 {
        let n = dim::<N>(self.n);
        let b = &self.boxes[node * 2 * n..(node + 1) * 2 * n];
        let (lo, hi, p) = (&b[..n], &b[n..2 * n], &p[..n]);
        let mut lb = 0.0;
        for k in 0..n {
            let d = pos(fmax(lo[k] - p[k], p[k] - hi[k]));
            lb += d * d;
        }
        lb
    }

    /// [`SegmentTree::scan`] of the segments of `leaf` that may be nearer than `bound` (the skip distance
    /// of `best`, updated with it), judged from the box along the leaf's chord: every point of a segment
    /// lies (as a convex combination of its vertices) within its vertices' range `[lo, hi]` along `u` and
    /// within the leaf's `r` of the chord's line, so its distance from `p` is at least
    /// `√(gap² + (q − r)²)`, `gap` the distance of `p`'s coordinate along `u` from the range and `q` its
    /// distance from the line. Of a leaf of nearly collinear segments (a straight stretch of a sampled
    /// reference, at any angle, where a box along the axes of a diagonal stretch is as wide as it is long)
    /// only the segment under `p`'s foot on the line and its neighbours are measured. Rounding in `a` and
    /// `q` is a few `ε` times the coordinates, within the skip's margin ([`SegmentTree::new`]).
    #[inline(always)]
    fn scan_leaf<const N: usize>(&self, p: &[f64], leaf: usize, best: &mut f64, at: &mut usize, bound: &mut f64) {
        let n = dim::<N>(self.n);
        let st = &self.strips[leaf * (2 * n + 3)..(leaf + 1) * (2 * n + 3)];
        let (a, q) = along_across(&p[..n], &st[..n], &st[n..2 * n]);
        let (lo, hi, r) = (st[2 * n], st[2 * n + 1], st[2 * n + 2]);
        let across = pos(q - r);
        let across2 = across * across;
        let gap = pos(fmax(lo - a, a - hi));
        if gap * gap + across2 > *bound {
            return;
        }
        let mut s0 = leaf * LEAF;
        let s1 = ((leaf + 1) * LEAF).min(self.segments);
        let ordered = self.ordered[leaf];
        if ordered {
            // The spans that end before `a` by more than the bound allows come first: skip them by
            // bisection (their skip test is the same one the loop below makes).
            let spans = &self.spans[2 * s0..2 * s1];
            let behind = |k: usize| {
                let g = a - spans[2 * k + 1];
                g > 0.0 && g * g + across2 > *bound
            };
            let (mut lo, mut hi) = (0, s1 - s0);
            while lo < hi {
                let mid = (lo + hi) / 2;
                if behind(mid) {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            s0 += lo;
        }
        for (sg, span) in (s0..s1).zip(self.spans[2 * s0..2 * s1].chunks_exact(2)) {
            let gap = pos(fmax(span[0] - a, a - span[1]));
            if gap * gap + across2 > *bound {
                // In an ordered leaf a span that starts beyond the bound's reach ends the search.
                if ordered && span[0] > a {
                    break;
                }
                continue;
            }
            let t = &self.terms[sg * (n + 1)..(sg + 1) * (n + 1)];
            let d = terms_distance2::<N>(p, &self.path[sg * n..(sg + 1) * n], &t[..n], t[n]);
            if d < *best {
                *best = d;
                *at = sg;
                *bound = self.bound(d);
            }
        }
    }

    /// The squared distance a box must exceed to be skipped, given the best squared distance so far.
    #[inline(always)]
    fn bound(&self, best: f64) -> f64 {
        let r = best.sqrt() * (1.0 + 64.0 * self.n as f64 * f64::EPSILON) + self.slack;
        r * r
    }

    #[inline(always)]
    fn scan<const N: usize>(&self, p: &[f64], s0: usize, s1: usize, best: &mut f64, at: &mut usize) {
        let n = dim::<N>(self.n);
        for s in s0..s1 {
            let t = &self.terms[s * (n + 1)..(s + 1) * (n + 1)];
            // s < segments <= vertices: the start vertex needs no clamping.
            let d = terms_distance2::<N>(p, &self.path[s * n..(s + 1) * n], &t[..n], t[n]);
            if d < *best {
                *best = d;
                *at = s;
            }
        }
    }

    /// A stack for [`SegmentTree::nearest`], allocated once for every query of this tree.
    pub fn stack(&self) -> Vec<Pending> {
        Vec::with_capacity(self.level_start.len() + 1)
    }

    /// `(squared distance, segment)` of the nearest segment to `p`; `hint` is a segment to measure first
    /// (any index: it only speeds the search). `stack` comes from [`SegmentTree::stack`]; a search never
    /// grows it beyond the capacity given there (one entry a level and the root), so it allocates nothing.
    pub fn nearest(&self, p: &[f64], hint: usize, stack: &mut Vec<Pending>) -> (f64, usize) {
        match self.n {
            1 => self.search::<1>(p, hint, stack),
            2 => self.search::<2>(p, hint, stack),
            3 => self.search::<3>(p, hint, stack),
            _ => self.search::<0>(p, hint, stack),
        }
    }

    fn search<const N: usize>(&self, p: &[f64], hint: usize, stack: &mut Vec<Pending>) -> (f64, usize) {
        let hint = hint.min(self.segments - 1);
        let (mut best, mut at) = (f64::INFINITY, hint);
        self.scan::<N>(p, hint.saturating_sub(WINDOW), (hint + WINDOW + 1).min(self.segments), &mut best, &mut at);
        let mut bound = self.bound(best);
        // Depth-first, nearer child first. Each pop pushes at most two children of the next level down, so
        // the stack holds at most one entry per level plus one.
        stack.clear();
        stack.push((0.0, (self.level_start.len() - 2) as u32, 0));
        while let Some((lb, level, i)) = stack.pop() {
            if lb > bound {
                continue;
            }
            if level == 0 {
                self.scan_leaf::<N>(p, i, &mut best, &mut at, &mut bound);
                continue;
            }
            let below = self.level_start[level as usize - 1];
            let width = self.level_start[level as usize] - below;
            let (c0, c1) = (2 * i, 2 * i + 1);
            let d0 = self.box_distance2::<N>(below + c0, p);
            if c1 < width {
                let d1 = self.box_distance2::<N>(below + c1, p);
                let (near, far) = if d0 <= d1 { ((d0, c0), (d1, c1)) } else { ((d1, c1), (d0, c0)) };
                if far.0 <= bound {
                    stack.push((far.0, level - 1, far.1));
                }
                if near.0 <= bound {
                    stack.push((near.0, level - 1, near.1));
                }
            } else if d0 <= bound {
                stack.push((d0, level - 1, c0));
            }
        }
        (best, at)
    }

    /// Scratch space for [`SegmentTree::nearest_batch`], allocated once for every batch of this tree.
    pub fn batch_scratch(&self) -> BatchScratch {
        BatchScratch { leaves: Vec::with_capacity(MAX_CANDIDATES), stack: self.stack() }
    }

    /// The squared distance from each of up to [`BATCH`] successive points (rows of `n`) to its nearest
    /// segment, into `out`; `hint` is the segment to start from and comes back as the last point's
    /// nearest segment. Allocates nothing.
    ///
    /// One walk of the tree serves the whole batch: each point first measures the segments around the
    /// previous point's nearest one, and a node is skipped when the box of the batch's points is farther
    /// from its box than the largest of those distances (with the margin of [`SegmentTree::new`]), since
    /// then it is farther from every point of the batch than that point's own best. The leaves left are
    /// the candidates of every point, each skipped by its own box distance. When successive points lie
    /// near successive parts of the path (a run and its reference) the candidates are a few leaves;
    /// when they are many (points scattered), each point is searched alone.
    pub fn nearest_batch(&self, points: &[f64], hint: &mut usize, out: &mut [f64], scratch: &mut BatchScratch) {
        match self.n {
            1 => self.batch::<1>(points, hint, out, scratch),
            2 => self.batch::<2>(points, hint, out, scratch),
            3 => self.batch::<3>(points, hint, out, scratch),
            _ => self.batch::<0>(points, hint, out, scratch),
        }
    }

    fn batch<const N: usize>(&self, points: &[f64], hint: &mut usize, out: &mut [f64], scratch: &mut BatchScratch) {
        let n = dim::<N>(self.n);
        let count = points.len() / n;
        debug_assert!(count <= BATCH && out.len() >= count);
        let mut at = [0usize; BATCH];
        let mut bound = [0.0f64; BATCH];
        let mut lo = [f64::INFINITY; MAX_BOX_DIMS];
        let mut hi = [f64::NEG_INFINITY; MAX_BOX_DIMS];
        let mut reach = 0.0f64;
        let mut h = (*hint).min(self.segments - 1);
        for i in 0..count {
            let p = &points[i * n..(i + 1) * n];
            let (mut best, mut a) = (f64::INFINITY, h);
            // The hint's segment and the next: a run moves forward along its reference, about a segment
            // a row, so the nearest is one of these two (any other is found below, only slower).
            self.scan::<N>(p, h, (h + 2).min(self.segments), &mut best, &mut a);
            h = a;
            out[i] = best;
            at[i] = a;
            bound[i] = self.bound(best);
            reach = fmax(reach, bound[i]);
            for k in 0..n.min(MAX_BOX_DIMS) {
                lo[k] = -fmax(-lo[k], -p[k]);
                hi[k] = fmax(hi[k], p[k]);
            }
        }
        // The leaves that may hold a nearer segment for some point of the batch. (Beyond MAX_BOX_DIMS
        // coordinates the batch box is unbounded there: a weaker but still valid skip.)
        let leaves = &mut scratch.leaves;
        leaves.clear();
        let stack = &mut scratch.stack;
        stack.clear();
        stack.push((0.0, (self.level_start.len() - 2) as u32, 0));
        let mut crowded = false;
        while let Some((_, level, i)) = stack.pop() {
            let node = self.level_start[level as usize] + i;
            if self.box_gap2::<N>(node, &lo, &hi) > reach {
                continue;
            }
            if level == 0 {
                if leaves.len() == MAX_CANDIDATES {
                    crowded = true;
                    break;
                }
                leaves.push(i);
                continue;
            }
            let width = self.level_start[level as usize] - self.level_start[level as usize - 1];
            if 2 * i + 1 < width {
                stack.push((0.0, level - 1, 2 * i + 1));
            }
            stack.push((0.0, level - 1, 2 * i));
        }
        for i in 0..count {
            let p = &points[i * n..(i + 1) * n];
            if crowded {
                let (best, a) = self.search::<N>(p, at[i], &mut scratch.stack);
                out[i] = best;
                at[i] = a;
                continue;
            }
            let (mut best, mut a) = (out[i], at[i]);
            for &leaf in leaves.iter() {
                // The box along the axes first: it costs no square root and rejects the far leaves.
                if self.box_distance2::<N>(leaf, p) <= bound[i] {
                    self.scan_leaf::<N>(p, leaf, &mut best, &mut a, &mut bound[i]);
                }
            }
            out[i] = best;
            at[i] = a;
        }
        if count > 0 {
            *hint = at[count - 1];
        }
    }

    /// Squared distance between a node's box and the box `lo`–`hi` (its first [`MAX_BOX_DIMS`]
    /// coordinates), a lower bound on the distance from any point of the one to any of the other.
    #[inline(always)]
    fn box_gap2<const N: usize>(&self, node: usize, lo: &[f64; MAX_BOX_DIMS], hi: &[f64; MAX_BOX_DIMS]) -> f64 {
        let n = dim::<N>(self.n);
        let b = &self.boxes[node * 2 * n..(node + 1) * 2 * n];
        let mut lb = 0.0;
        for k in 0..n.min(MAX_BOX_DIMS) {
            let d = pos(fmax(b[k] - hi[k], lo[k] - b[n + k]));
            lb += d * d;
        }
        lb
    }
}

/// Points searched together by [`SegmentTree::nearest_batch`].
pub const BATCH: usize = 32;

/// Most candidate leaves of a batch before its points are searched one by one.
const MAX_CANDIDATES: usize = 64;

/// Coordinates of a batch's box (the others are left unbounded).
const MAX_BOX_DIMS: usize = 8;

/// The candidate leaves and the stack of a batch search (see [`SegmentTree::batch_scratch`]).
pub struct BatchScratch {
    leaves: Vec<usize>,
    stack: Vec<Pending>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_join_their_children() {
        // 21 segments in leaves of 8: 3 leaves, then 2 nodes, then the root, which bounds every vertex.
        let path: Vec<f64> = (0..22).flat_map(|i| [i as f64, (i * i) as f64]).collect();
        let t = SegmentTree::new(&path, 2, 500.0);
        assert_eq!(t.level_start, vec![0, 3, 5, 6]);
        assert_eq!(&t.boxes[5 * 4..6 * 4], &[0.0, 0.0, 21.0, 441.0]);
        // The last leaf holds segments 16..21, vertices 16..=21.
        assert_eq!(&t.boxes[2 * 4..3 * 4], &[16.0, 256.0, 21.0, 441.0]);
    }

    #[test]
    fn a_wrong_hint_still_finds_the_nearest() {
        let path: Vec<f64> = (0..1000).flat_map(|i| [i as f64, 0.0]).collect();
        let t = SegmentTree::new(&path, 2, 1000.0);
        let (d2, s) = t.nearest(&[700.5, 3.0], 0, &mut t.stack());
        assert_eq!(d2, 9.0);
        assert_eq!(s, 700);
    }
}
