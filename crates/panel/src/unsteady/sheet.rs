//! Vortex sheets of rings as net segments, and their induced velocities.

use crate::biot_savart::{reciprocal, segment_relative};
use crate::kernel::segment_lane;

/// Targets per kernel pass.
const LANES: usize = 8;
const FOUR_PI_INV: f64 = 0.25 / std::f64::consts::PI;
use nalgebra::Vector3;
use rayon::prelude::*;

/// A lattice of vortex rings over `rows` rows of `columns + 1` vertices, as the net segments of
/// adjacent rings: each inner edge carries the difference of its two rings' strengths.
#[derive(Debug, Clone, Default)]
pub(crate) struct Sheet {
    pub vertices: Vec<Vector3<f64>>,
    /// Start vertex, end vertex, strength.
    pub segments: Vec<(u32, u32, f64)>,
}

impl Sheet {
    /// Adds `rows.len() - 1` rows of rings between consecutive vertex rows, ring `(r, j)` of
    /// strength `strength(r, j)` turning from vertex `(r, j)` to `(r, j + 1)` to `(r + 1, j + 1)`
    /// to `(r + 1, j)`. Spanwise segments of rows listed in `skip_rows` are left out; the order of
    /// the segments depends on the layout alone (a zero net strength is kept).
    pub fn add(&mut self, rows: &[&[Vector3<f64>]], strength: impl Fn(usize, usize) -> f64, skip_rows: &[usize]) {
        let Some(first) = rows.first() else { return };
        let width = first.len();
        let base = self.vertices.len() as u32;
        for row in rows {
            self.vertices.extend_from_slice(row);
        }
        let rings = rows.len() - 1;
        let columns = width - 1;
        let g = |r: isize, j: isize| {
            if r < 0 || j < 0 || r as usize >= rings || j as usize >= columns {
                0.0
            } else {
                strength(r as usize, j as usize)
            }
        };
        let at = |r: usize, j: usize| base + (r * width + j) as u32;
        for r in 0..rows.len() {
            if skip_rows.contains(&r) {
                continue;
            }
            for j in 0..columns {
                let s = g(r as isize, j as isize) - g(r as isize - 1, j as isize);
                self.segments.push((at(r, j), at(r, j + 1), s));
            }
        }
        for r in 0..rings {
            for c in 0..width {
                let s = g(r as isize, c as isize - 1) - g(r as isize, c as isize);
                self.segments.push((at(r, c), at(r + 1, c), s));
            }
        }
    }

    /// The midpoint of every segment, in order.
    pub fn midpoints(&self) -> Vec<Vector3<f64>> {
        self.segments.iter().map(|&(a, b, _)| 0.5 * (self.vertices[a as usize] + self.vertices[b as usize])).collect()
    }

    /// The velocity the sheet induces at each target, with squared core radius `core2`; targets
    /// go eight at a time through a branch-free kernel the compiler vectorises, in the
    /// processor's widest vectors.
    pub fn velocities(&self, targets: &[Vector3<f64>], core2: f64) -> Vec<Vector3<f64>> {
        // The nonzero segments, their strengths over 4π.
        let active: Vec<(u32, u32, f64)> =
            self.segments.iter().filter(|s| s.2 != 0.0).map(|&(a, b, g)| (a, b, g * FOUR_PI_INV)).collect();
        targets
            .par_chunks(LANES * 4)
            .flat_map_iter(|chunk| {
                let mut rel = vec![[[0.0; LANES]; 4]; self.vertices.len()];
                let mut out = Vec::with_capacity(chunk.len());
                for block in chunk.chunks(LANES) {
                    let op = BlockOp { block, vertices: &self.vertices, active: &active, rel: &mut rel, core2 };
                    let sum = pulp::Arch::new().dispatch(op);
                    out.extend((0..block.len()).map(|l| Vector3::new(sum[0][l], sum[1][l], sum[2][l])));
                }
                out
            })
            .collect()
    }
}

/// Up to [`LANES`] targets' velocities from a sheet's nonzero segments (strengths over 4π), as
/// pulp's operation: compiled for the processor's widest vectors. `rel` is scratch, a slot per
/// vertex.
struct BlockOp<'a> {
    block: &'a [Vector3<f64>],
    vertices: &'a [Vector3<f64>],
    active: &'a [(u32, u32, f64)],
    rel: &'a mut [[[f64; LANES]; 4]],
    core2: f64,
}

impl pulp::WithSimd for BlockOp<'_> {
    type Output = [[f64; LANES]; 3];

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        block_lanes(self)
    }
}

/// [`BlockOp`]'s body (no closures: a closure is compiled on its own, without the dispatch's
/// features). Missing lanes repeat the last target.
#[inline(always)]
fn block_lanes(op: BlockOp<'_>) -> [[f64; LANES]; 3] {
    let BlockOp { block, vertices, active, rel, core2 } = op;
    // The targets in lane arrays first: gathered inside the vertex loop, they kept it scalar.
    let mut p = [[0.0; LANES]; 3];
    for l in 0..LANES {
        let t = block[l.min(block.len() - 1)];
        (p[0][l], p[1][l], p[2][l]) = (t.x, t.y, t.z);
    }
    for (slot, v) in rel.iter_mut().zip(vertices) {
        for l in 0..LANES {
            let (x, y, z) = (p[0][l] - v.x, p[1][l] - v.y, p[2][l] - v.z);
            let n = (x * x + y * y + z * z).sqrt();
            slot[0][l] = x;
            slot[1][l] = y;
            slot[2][l] = z;
            slot[3][l] = if n > 0.0 { 1.0 / n } else { 0.0 };
        }
    }
    let mut sum = [[0.0; LANES]; 3];
    for &(a, b, strength) in active {
        let (p, q) = (&rel[a as usize], &rel[b as usize]);
        for l in 0..LANES {
            let v = segment_lane(
                [p[0][l], p[1][l], p[2][l]],
                p[3][l],
                [q[0][l], q[1][l], q[2][l]],
                q[3][l],
                core2,
                strength,
            );
            sum[0][l] += v[0];
            sum[1][l] += v[1];
            sum[2][l] += v[2];
        }
    }
    sum
}

/// The velocity of a unit ring with corners `c` (in turning order) at `p`.
pub(crate) fn ring_velocity(p: &Vector3<f64>, c: &[Vector3<f64>; 4], core2: f64) -> Vector3<f64> {
    let r = c.map(|v| {
        let r = p - v;
        (r, reciprocal(r.norm()))
    });
    (0..4).fold(Vector3::zeros(), |sum, k| {
        let (a, b) = (&r[k], &r[(k + 1) % 4]);
        sum + segment_relative(&a.0, a.1, &b.0, b.1, core2)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sheet_of_equal_rings_induces_what_its_outline_does() {
        let rows: Vec<Vec<Vector3<f64>>> =
            (0..3).map(|i| (0..4).map(|j| Vector3::new(i as f64, j as f64, 0.0)).collect()).collect();
        let refs: Vec<&[Vector3<f64>]> = rows.iter().map(|r| r.as_slice()).collect();
        let mut sheet = Sheet::default();
        sheet.add(&refs, |_, _| 1.5, &[]);
        // Only the outline carries strength: 3 + 3 spanwise and 2 + 2 streamwise segments.
        assert_eq!(sheet.segments.len(), 17);
        assert_eq!(sheet.segments.iter().filter(|s| s.2 != 0.0).count(), 10);
        let p = Vector3::new(0.7, 1.3, 0.4);
        let mut direct = Vector3::zeros();
        for i in 0..2 {
            for j in 0..3 {
                let c = [rows[i][j], rows[i][j + 1], rows[i + 1][j + 1], rows[i + 1][j]];
                direct += ring_velocity(&p, &c, 0.0) * 1.5;
            }
        }
        assert!((sheet.velocities(&[p], 0.0)[0] - direct).norm() < 1e-14);
    }
}
