//! The horseshoe kernel, eight target points at a time in structure-of-arrays form so that the
//! compiler vectorises it: the inner loops run over lanes with no data-dependent branches.

use nalgebra::Vector3;
use std::f64::consts::PI;

/// Targets per call.
pub(crate) const LANES: usize = 8;

/// Eight 3-vectors, component by component.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Wide {
    pub x: [f64; LANES],
    pub y: [f64; LANES],
    pub z: [f64; LANES],
}

impl Wide {
    /// Up to eight points; missing lanes repeat the last point (their results are ignored).
    #[inline(always)]
    pub fn gather(points: &[Vector3<f64>]) -> Self {
        let mut w = Self::default();
        for i in 0..LANES {
            let p = points[i.min(points.len() - 1)];
            (w.x[i], w.y[i], w.z[i]) = (p.x, p.y, p.z);
        }
        w
    }

    /// Lane `i` as a vector.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vector3<f64> {
        Vector3::new(self.x[i], self.y[i], self.z[i])
    }

    #[inline(always)]
    fn add_scaled(&mut self, other: &Self, k: f64) {
        for i in 0..LANES {
            self.x[i] += k * other.x[i];
            self.y[i] += k * other.y[i];
            self.z[i] += k * other.z[i];
        }
    }
}

/// The targets relative to one vortex end point, and the reciprocals of their distances.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct End {
    r: Wide,
    inv: [f64; LANES],
}

impl End {
    #[inline(always)]
    fn new(targets: &Wide, a: &Vector3<f64>) -> Self {
        let mut e = Self::default();
        for i in 0..LANES {
            let (x, y, z) = (targets.x[i] - a.x, targets.y[i] - a.y, targets.z[i] - a.z);
            (e.r.x[i], e.r.y[i], e.r.z[i]) = (x, y, z);
            let n = (x * x + y * y + z * z).sqrt();
            e.inv[i] = if n > 0.0 { 1.0 / n } else { 0.0 };
        }
        e
    }
}

const FOUR_PI_INV: f64 = 0.25 / PI;

/// Per-lane squared core radii.
pub(crate) type Cores = [f64; LANES];

/// `out += v` of the unit segment from `a` to `b` (Katz & Plotkin Eq. 10.115 with a core in the
/// denominator, $|\mathbf r_1\times\mathbf r_2|^2 + r_c^2 |\mathbf r_0|^2$); with `soft`, each lane's end
/// distances are also softened to $\sqrt{r^2 + r_s^2}$ by its own $r_s^2$ (zero leaves a lane's
/// distances exactly as they are), as AVL's bound segments are; with `tolerance2`, sets `hit[i]` for
/// targets on the segment.
#[inline(always)]
fn add_segment(
    out: &mut Wide,
    a: &End,
    b: &End,
    core2: &Cores,
    soft: Option<&Cores>,
    tolerance2: Option<(f64, &mut [bool; LANES])>,
) {
    let (r1, r2) = (&a.r, &b.r);
    let mut hit = tolerance2;
    for i in 0..LANES {
        let (x1, y1, z1, x2, y2, z2) = (r1.x[i], r1.y[i], r1.z[i], r2.x[i], r2.y[i], r2.z[i]);
        let (mut i1, mut i2) = (a.inv[i], b.inv[i]);
        if let Some(soft2) = soft {
            i1 /= (1.0 + soft2[i] * i1 * i1).sqrt();
            i2 /= (1.0 + soft2[i] * i2 * i2).sqrt();
        }
        let v = segment_lane([x1, y1, z1], i1, [x2, y2, z2], i2, core2[i], FOUR_PI_INV);
        out.x[i] += v[0];
        out.y[i] += v[1];
        out.z[i] += v[2];
        if let Some((t2, flags)) = hit.as_mut() {
            let (cx, cy, cz) = (y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2);
            let (x0, y0, z0) = (x1 - x2, y1 - y2, z1 - z2);
            let (cross2, length2) = (cx * cx + cy * cy + cz * cz, x0 * x0 + y0 * y0 + z0 * z0);
            flags[i] |= x1 * x2 + y1 * y2 + z1 * z2 < 0.0 && cross2 <= *t2 * length2;
        }
    }
}

/// A segment's velocity at a target from the target's positions relative to the segment's ends,
/// `r1` and `r2`, their reciprocal lengths (zero for zero) and the strength over 4π: one lane of
/// every segment kernel whose targets share the segments' ends (the horseshoes', and the unsteady
/// lattice's sheets), branch-free (a target on the segment's line or at an end gets nothing).
#[inline(always)]
pub(crate) fn segment_lane(r1: [f64; 3], i1: f64, r2: [f64; 3], i2: f64, core2: f64, strength: f64) -> [f64; 3] {
    let (c, d, denominator) = lane_geometry(r1, r2, core2);
    let ([x1, y1, z1], [x2, y2, z2]) = (r1, r2);
    let dot = d[0] * (x1 * i1 - x2 * i2) + d[1] * (y1 * i1 - y2 * i2) + d[2] * (z1 * i1 - z2 * i2);
    let k = if denominator > 0.0 && i1 > 0.0 && i2 > 0.0 { strength * dot / denominator } else { 0.0 };
    [k * c[0], k * c[1], k * c[2]]
}

/// [`segment_lane`] for a segment whose ends are its own (a tree leaf's segments, in no shared
/// vertex order), in either precision, in a form without cancellation. With
/// $\mathbf d = \mathbf r_1 - \mathbf r_2$, $\mathbf c = \mathbf r_1\times\mathbf r_2$ and $|\mathbf c|^2 = (r_1r_2 - \mathbf r_1\cdot\mathbf r_2)(r_1r_2 + \mathbf r_1\cdot\mathbf r_2)$,
/// $\mathbf d\cdot(\mathbf r_1/r_1 - \mathbf r_2/r_2) = (r_1 + r_2)(r_1r_2 - \mathbf r_1\cdot\mathbf r_2)/(r_1r_2)$. Beside the
/// segment ($\mathbf r_1\cdot\mathbf r_2 < 0$) the last factor is taken as it stands; beyond its ends,
/// where it is a difference of nearly equal numbers, as $|\mathbf c|^2/(r_1r_2 + \mathbf r_1\cdot\mathbf r_2)$.
/// The difference form loses its digits at a target near a segment's line beyond its ends (a
/// wake vertex by the line of its own row), the more so in single precision. A lane costs two
/// roots and one division.
#[inline(always)]
pub(crate) fn segment_lane_own_ends<T: Real>(r1: [T; 3], r2: [T; 3], core2: T, strength: T) -> [T; 3] {
    let (c, _, denominator) = lane_geometry(r1, r2, core2);
    let ([x1, y1, z1], [x2, y2, z2]) = (r1, r2);
    let n1 = (x1 * x1 + y1 * y1 + z1 * z1).sqrt();
    let n2 = (x2 * x2 + y2 * y2 + z2 * z2).sqrt();
    let (product, dot) = (n1 * n2, x1 * x2 + y1 * y2 + z1 * z2);
    let cross2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    // (r1 r2 − r1·r2) as `apart / over`.
    let (apart, over) = if dot < T::ZERO { (product - dot, T::ONE) } else { (cross2, product + dot) };
    // Zero when the target is at an end or on the segment's line.
    let whole = denominator * product * over;
    let k = if whole > T::ZERO { strength * (n1 + n2) * apart / whole } else { T::ZERO };
    [k * c[0], k * c[1], k * c[2]]
}

/// What every segment lane needs of `r1` and `r2`: their cross product, their difference (the
/// segment, reversed) and the core-softened denominator $|\mathbf r_1\times\mathbf r_2|^2 + \delta^2 |\mathbf r_1 - \mathbf r_2|^2$.
#[inline(always)]
fn lane_geometry<T: Real>(r1: [T; 3], r2: [T; 3], core2: T) -> ([T; 3], [T; 3], T) {
    let ([x1, y1, z1], [x2, y2, z2]) = (r1, r2);
    let (cx, cy, cz) = (y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2);
    let (dx, dy, dz) = (x1 - x2, y1 - y2, z1 - z2);
    let denominator = cx * cx + cy * cy + cz * cz + core2 * (dx * dx + dy * dy + dz * dz);
    ([cx, cy, cz], [dx, dy, dz], denominator)
}

/// The floating-point types a segment lane runs in.
pub(crate) trait Real:
    Copy
    + PartialOrd
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// The square root.
    fn sqrt(self) -> Self;
}

/// [`Real`] for a primitive float.
macro_rules! real {
    ($($t:ty),*) => {$(
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
        }
    )*};
}

real!(f32, f64);

/// `out += sign · v` of the unit semi-infinite vortex from `a` along +x.
#[inline(always)]
fn add_semi_infinite(out: &mut Wide, a: &End, sign: f64, core2: &Cores) {
    #[allow(clippy::needless_range_loop)] // One index over parallel lane arrays vectorises.
    for i in 0..LANES {
        let (x, y, z) = (a.r.x[i], a.r.y[i], a.r.z[i]);
        let denominator = y * y + z * z + core2[i];
        let k = if denominator > 0.0 && a.inv[i] != 0.0 {
            sign * FOUR_PI_INV * (1.0 + x * a.inv[i]) / denominator
        } else {
            0.0
        };
        out.y[i] -= k * z;
        out.z[i] += k * y;
    }
}

/// Per-thread scratch: a strip's end points, and its per-row velocities (the output of [`strip`]).
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    ends: Vec<[End; 2]>,
    /// Velocities of each row's horseshoe at the eight targets.
    pub out: Vec<Wide>,
}

/// A strip's horseshoes as the kernel sees them: the bound-segment ends of its rows on each edge
/// (trailing-edge points last), whether they shed a wake, and whether both edges run along x
/// (AVL's chord-surface lattice), so that each leg is one semi-infinite line from its bound end.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StripShape<'a> {
    pub left: &'a [Vector3<f64>],
    pub right: &'a [Vector3<f64>],
    pub wake: bool,
    pub straight: bool,
}

/// Velocities at eight targets of a strip's unit horseshoes: `out[k]` for row `k`. The
/// horseshoes share the edge segments, summed from the trailing edge forward, so each costs three
/// segments; on a straight strip with a wake each leg is one semi-infinite line from its bound end
/// (the same velocity: the chained legs along x telescope), and the edges' distances are shared by
/// every row. `core2` holds each target's squared core radius for this strip; with `soft`, the
/// bound segments soften their end distances by each lane's radius there (see [`add_segment`]). With `tolerance`,
/// returns the first (row, lane) whose target lies on a bound segment.
pub(crate) fn strip(
    shape: StripShape<'_>,
    targets: &Wide,
    core2: &Cores,
    soft: Option<&Cores>,
    scratch: &mut Scratch,
    tolerance: Option<f64>,
) -> Option<(usize, usize)> {
    // The same code compiled for the widest vectors the processor has (pulp's runtime dispatch:
    // AVX2 or AVX-512 instead of the baseline's SSE2). Rust does not contract multiplies and adds
    // into fused ones, so every lane's arithmetic, and every result, is the same to the bit.
    pulp::Arch::new().dispatch(StripOp { shape, targets, core2, soft, scratch, tolerance })
}

/// [`strip`]'s arguments as pulp's operation: its body inlined into each compilation.
struct StripOp<'a, 's> {
    shape: StripShape<'a>,
    targets: &'a Wide,
    core2: &'a Cores,
    soft: Option<&'a Cores>,
    scratch: &'s mut Scratch,
    tolerance: Option<f64>,
}

impl pulp::WithSimd for StripOp<'_, '_> {
    type Output = Option<(usize, usize)>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        strip_lanes(self)
    }
}

/// [`strip`]'s body, inlined into each of its compilations.
#[inline(always)]
fn strip_lanes(op: StripOp<'_, '_>) -> Option<(usize, usize)> {
    // No closures here: a closure is compiled on its own, without the dispatch's features.
    let StripOp { shape, targets, core2, soft, scratch, tolerance } = op;
    let StripShape { left, right, wake, straight } = shape;
    let Scratch { ends, out } = scratch;
    let n = left.len() - 1;
    ends.clear();
    let rows = if straight && wake { n } else { n + 1 };
    for k in 0..rows {
        ends.push([End::new(targets, &left[k]), End::new(targets, &right[k])]);
    }
    out.clear();
    out.resize(n, Wide::default());
    let mut hit = None;
    if straight && wake {
        let (el, er) = (edge_line(targets, &left[0], core2), edge_line(targets, &right[0], core2));
        for k in 0..n {
            let [l0, r0] = &ends[k];
            let mut v = Wide::default();
            for i in 0..LANES {
                let kl = if l0.inv[i] != 0.0 { -(1.0 + l0.r.x[i] * l0.inv[i]) * el[2][i] } else { 0.0 };
                let kr = if r0.inv[i] != 0.0 { (1.0 + r0.r.x[i] * r0.inv[i]) * er[2][i] } else { 0.0 };
                v.y[i] = -kl * el[1][i] - kr * er[1][i];
                v.z[i] = kl * el[0][i] + kr * er[0][i];
            }
            add_bound(&mut v, l0, r0, core2, soft, tolerance, k, &mut hit);
            out[k] = v;
        }
        return hit;
    }
    let mut trailing = Wide::default();
    let [ln, rn] = &ends[n];
    if wake {
        add_semi_infinite(&mut trailing, rn, 1.0, core2);
        add_semi_infinite(&mut trailing, ln, -1.0, core2);
    } else {
        add_segment(&mut trailing, rn, ln, core2, soft, None);
    }
    for k in (0..n).rev() {
        let ([l0, r0], [l1, r1]) = (&ends[k], &ends[k + 1]);
        add_segment(&mut trailing, r0, r1, core2, None, None);
        add_segment(&mut trailing, l1, l0, core2, None, None);
        let mut v = trailing;
        add_bound(&mut v, l0, r0, core2, soft, tolerance, k, &mut hit);
        out[k] = v;
    }
    hit
}

/// `v +=` row `k`'s bound segment; with `tolerance`, records in `hit` the first (row, lane) whose
/// target lies on it.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // The kernel's state, passed rather than captured (see above).
fn add_bound(
    v: &mut Wide,
    l0: &End,
    r0: &End,
    core2: &Cores,
    soft: Option<&Cores>,
    tolerance: Option<f64>,
    k: usize,
    hit: &mut Option<(usize, usize)>,
) {
    let Some(t) = tolerance else {
        add_segment(v, l0, r0, core2, soft, None);
        return;
    };
    let mut flags = [false; LANES];
    add_segment(v, l0, r0, core2, soft, Some((t * t, &mut flags)));
    if hit.is_none() {
        for (lane, &on) in flags.iter().enumerate() {
            if on {
                *hit = Some((k, lane));
                break;
            }
        }
    }
}

/// $1/(4\pi(\rho^2 + \delta^2))$ of a straight strip's edge line through `p` along x, with $\rho$
/// each target's distance from it in the y–z plane: (Δy, Δz, the factor) per lane.
#[inline(always)]
fn edge_line(targets: &Wide, p: &Vector3<f64>, core2: &Cores) -> [[f64; LANES]; 3] {
    let (mut dy, mut dz, mut w) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for i in 0..LANES {
        (dy[i], dz[i]) = (targets.y[i] - p.y, targets.z[i] - p.z);
        let d = dy[i] * dy[i] + dz[i] * dz[i] + core2[i];
        w[i] = if d > 0.0 { FOUR_PI_INV / d } else { 0.0 };
    }
    [dy, dz, w]
}

/// Products of a stored table and strengths: `out[a * w + c]` $= \sum_i$ `table[a * n + i] · strengths[c][i]`
/// for each of the table's columns `a` (n values each, contiguous) and each of the `w` strength
/// columns, two strength columns a pass so that each table column is read once a pair.
pub(crate) fn table_products(table: &[f64], n: usize, strengths: &[Vec<f64>], out: &mut [f64]) {
    pulp::Arch::new().dispatch(TableProducts { table, n, strengths, out })
}

/// [`table_products`]'s arguments as pulp's operation.
struct TableProducts<'a> {
    table: &'a [f64],
    n: usize,
    strengths: &'a [Vec<f64>],
    out: &'a mut [f64],
}

impl pulp::WithSimd for TableProducts<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let Self { table, n, strengths, out } = self;
        let w = strengths.len();
        if n == 0 || w == 0 {
            return;
        }
        for (a, column) in table.chunks_exact(n).enumerate() {
            for c in (0..w).step_by(2) {
                let (s0, s1) = (&strengths[c], &strengths[(c + 1).min(w - 1)]);
                // Lane-wise partial sums (a vector's worth each) that the compiler keeps in registers.
                let (mut p0, mut p1) = ([0.0; LANES], [0.0; LANES]);
                let (t, a0, a1) = (column.chunks_exact(LANES), s0.chunks_exact(LANES), s1.chunks_exact(LANES));
                let tail = (t.remainder(), a0.remainder(), a1.remainder());
                for ((t, a0), a1) in t.zip(a0).zip(a1) {
                    for k in 0..LANES {
                        p0[k] += t[k] * a0[k];
                        p1[k] += t[k] * a1[k];
                    }
                }
                for ((t, a0), a1) in tail.0.iter().zip(tail.1).zip(tail.2) {
                    p0[0] += t * a0;
                    p1[0] += t * a1;
                }
                let (mut x0, mut x1) = (0.0, 0.0);
                for k in 0..LANES {
                    x0 += p0[k];
                    x1 += p1[k];
                }
                out[a * w + c] = x0;
                if c + 1 < w {
                    out[a * w + c + 1] = x1;
                }
            }
        }
    }
}

/// `sums[c] += Σ_k out[k] · weights[k · w + c]` over a strip's rows `k`, with `w = sums.len()`:
/// the velocities of [`strip`] weighted by each column of strengths (a row's `w` strengths
/// contiguous), through pulp's dispatch as the kernel is.
pub(crate) fn accumulate_rows(sums: &mut [Wide], out: &[Wide], weights: &[f64]) {
    pulp::Arch::new().dispatch(Accumulate { sums, out, weights })
}

/// [`accumulate_rows`]'s arguments as pulp's operation.
struct Accumulate<'a> {
    sums: &'a mut [Wide],
    out: &'a [Wide],
    weights: &'a [f64],
}

impl pulp::WithSimd for Accumulate<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let Self { sums, out, weights } = self;
        let w = sums.len();
        if w == 0 {
            return;
        }
        // Column by column into a local sum, which the compiler keeps in registers (through the
        // slices it could not rule out that `sums` and `out` overlap).
        for (c, sum) in sums.iter_mut().enumerate() {
            let mut acc = *sum;
            for (v, row) in out.iter().zip(weights.chunks_exact(w)) {
                acc.add_scaled(v, row[c]);
            }
            *sum = acc;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::biot_savart::{segment, semi_infinite, soft_segment};
    use approx::assert_relative_eq;

    /// The dispatched kernel (the processor's widest vectors) gives the baseline compilation's
    /// results to the bit, with and without cores, softening and the singularity check.
    #[test]
    fn dispatched_kernel_is_the_baseline_to_the_bit() {
        let left: Vec<Vector3<f64>> =
            (0..5).map(|i| Vector3::new(0.25 * f64::from(i), 0.1 * f64::from(i), 0.01 * f64::from(i * i))).collect();
        let right: Vec<Vector3<f64>> = left.iter().map(|p| p + Vector3::new(0.05, 0.4, 0.02)).collect();
        let points: Vec<Vector3<f64>> = (0..8)
            .map(|i| Vector3::new(0.3 * f64::from(i) - 0.4, 0.9 - 0.2 * f64::from(i), 0.05 * f64::from(i % 3)))
            .collect();
        let targets = Wide::gather(&points);
        for (wake, straight, soft, core) in
            [(true, false, false, 1e-4), (true, false, true, 0.05), (false, false, true, 0.02)]
        {
            let shape = StripShape { left: &left, right: &right, wake, straight };
            let cores = [core * core; LANES];
            // Softened in every other lane.
            let soft2: Cores = std::array::from_fn(|i| if i % 2 == 0 { 0.0 } else { cores[i] });
            let soft = soft.then_some(&soft2);
            let (mut a, mut b) = (Scratch::default(), Scratch::default());
            let hit_a = strip(shape, &targets, &cores, soft, &mut a, Some(1e-9));
            let baseline =
                StripOp { shape, targets: &targets, core2: &cores, soft, scratch: &mut b, tolerance: Some(1e-9) };
            let hit_b = strip_lanes(baseline);
            assert_eq!(hit_a, hit_b);
            // A lane not softened is the unsoftened kernel's to the bit, whatever its neighbours.
            let mut c = Scratch::default();
            strip(shape, &targets, &cores, None, &mut c, Some(1e-9));
            if soft.is_some() {
                for (va, vc) in a.out.iter().zip(&c.out) {
                    for lane in (0..LANES).step_by(2) {
                        assert_eq!(va.lane(lane).map(f64::to_bits), vc.lane(lane).map(f64::to_bits));
                    }
                }
            }
            for (va, vb) in a.out.iter().zip(&b.out) {
                for lane in 0..LANES {
                    assert_eq!(va.lane(lane).map(f64::to_bits), vb.lane(lane).map(f64::to_bits));
                }
            }
        }
    }

    /// The lane with the lengths over one denominator is the lane with their reciprocals to
    /// rounding, with and without a core, and gives nothing at an end.
    #[test]
    fn a_segments_own_ends_lane_is_the_shared_ends_lane() {
        let (a, b) = (Vector3::new(0.1, -0.2, 0.05), Vector3::new(0.4, 0.3, -0.1));
        let lane = |p: Vector3<f64>, core2: f64| {
            let (r1, r2) = (p - a, p - b);
            let (i1, i2) = (1.0 / r1.norm(), 1.0 / r2.norm());
            let (r1, r2) = ([r1.x, r1.y, r1.z], [r2.x, r2.y, r2.z]);
            (segment_lane(r1, i1, r2, i2, core2, 0.7), segment_lane_own_ends(r1, r2, core2, 0.7))
        };
        for (k, core2) in (0..40).zip([0.0, 1e-4].into_iter().cycle()) {
            let t = f64::from(k);
            let p = Vector3::new((0.7 * t).sin() * 3.0, (0.3 * t).cos() * 2.0, 0.1 * t - 2.0);
            let (shared, own) = lane(p, core2);
            let size = shared.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(shared.iter().zip(&own).all(|(x, y)| (x - y).abs() <= 1e-13 * size), "{shared:?} {own:?}");
        }
        for p in [a, b] {
            assert!(lane(p, 0.0).1.iter().all(|v| *v == 0.0));
        }
        // In single precision beyond the ends, near the segment's line (where a difference of the
        // two ends' terms would lose every digit), within 1e-5 of a segment's velocity at its own
        // length's distance (measured 2.4e-8).
        let size = {
            let p = 0.5 * (a + b) + (b - a).norm() * Vector3::z();
            lane(p, 0.0).0.iter().fold(0.0f64, |m, v| m.max(v.abs()))
        };
        let single = |v: Vector3<f64>| [v.x as f32, v.y as f32, v.z as f32];
        for (k, offset) in (0..30).zip([1e-2, 1e-4, 1e-6].into_iter().cycle()) {
            let along = if k % 2 == 0 { 1.5 + 0.2 * f64::from(k) } else { -0.5 - 0.2 * f64::from(k) };
            let p = a + (b - a) * along + offset * Vector3::new(0.3, -0.1, 1.0);
            for core2 in [1e-8, 1e-4] {
                let double = lane(p, core2).1;
                let f = segment_lane_own_ends(single(p - a), single(p - b), core2 as f32, 0.7f32);
                let error = double.iter().zip(&f).fold(0.0f64, |m, (d, f)| m.max((d - f64::from(*f)).abs()));
                assert!(error < 1e-5 * size, "{k} {offset} {core2}: {double:?} {f:?}");
            }
        }
    }

    #[test]
    fn wide_kernel_equals_scalar_segments() {
        let left = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.3, 0.0, 0.01), Vector3::new(1.0, 0.0, 0.0)];
        let right = [Vector3::new(0.05, 0.5, 0.0), Vector3::new(0.35, 0.5, 0.02), Vector3::new(1.05, 0.5, 0.0)];
        let points: Vec<Vector3<f64>> =
            (0..5).map(|i| Vector3::new(0.2 * f64::from(i), 0.7 - 0.3 * f64::from(i), 0.1)).collect();
        let core = 1e-3;
        let mut scratch = Scratch::default();
        let shape = StripShape { left: &left, right: &right, wake: true, straight: false };
        let cores = [core * core; LANES];
        strip(shape, &Wide::gather(&points), &cores, Some(&cores), &mut scratch, None);
        let out = &scratch.out;
        for (lane, p) in points.iter().enumerate() {
            for k in 0..2 {
                let mut v = soft_segment(p, &left[k], &right[k], core)
                    + semi_infinite(p, &right[2], &Vector3::x(), core)
                    - semi_infinite(p, &left[2], &Vector3::x(), core);
                for m in k..2 {
                    v += segment(p, &right[m], &right[m + 1], core) + segment(p, &left[m + 1], &left[m], core);
                }
                assert_relative_eq!(out[k].lane(lane), v, epsilon = 1e-13);
            }
        }
        // A straight strip's semi-infinite legs equal its chained legs along x.
        let straight_l = [Vector3::new(0.1, 0.0, 0.02), Vector3::new(0.4, 0.0, 0.02), Vector3::new(1.0, 0.0, 0.02)];
        let straight_r = [Vector3::new(0.2, 0.5, 0.07), Vector3::new(0.45, 0.5, 0.07), Vector3::new(1.1, 0.5, 0.07)];
        let wide = Wide::gather(&points);
        let (mut a, mut b) = (Scratch::default(), Scratch::default());
        for soft in [None, Some(&cores)] {
            let chained = StripShape { left: &straight_l, right: &straight_r, wake: true, straight: false };
            strip(chained, &wide, &cores, soft, &mut a, None);
            strip(StripShape { straight: true, ..chained }, &wide, &cores, soft, &mut b, None);
            for (va, vb) in a.out.iter().zip(&b.out) {
                for lane in 0..points.len() {
                    assert_relative_eq!(va.lane(lane), vb.lane(lane), epsilon = 1e-13);
                }
            }
        }
        // A target on a bound segment is reported.
        let on = [0.5 * (left[1] + right[1])];
        assert_eq!(strip(shape, &Wide::gather(&on), &cores, Some(&cores), &mut scratch, Some(1e-9)), Some((1, 0)));
    }
}
