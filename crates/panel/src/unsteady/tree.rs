//! A Barnes–Hut tree of vortex segments: the velocity a large wake induces at many points in
//! O(log W) a point instead of O(W).
//!
//! The tree holds a [`Sheet`]'s net segments (each inner edge of a ring sheet carries the
//! difference of its two rings' strengths, so a smooth wake's interior carries little and its
//! edges and starting rows most). Far away, a segment of strength Γ from $\mathbf a$ to
//! $\mathbf b$ induces what a vortex element $\boldsymbol\alpha = \Gamma(\mathbf b - \mathbf a)$ at its
//! midpoint does, $\mathbf v = \frac{1}{4\pi}\,\boldsymbol\alpha \times \mathbf R / R^3$ (its own next term
//! falls as $(L/R)^2$). The segments are sorted along a Morton (Z-order) curve of their midpoints
//! and the tree halves each node's range of that order; each node keeps the sum of its elements $\mathbf A$ about its centre
//! $\mathbf C$ and their first moments $T = \sum_k \boldsymbol\alpha_k \otimes (\mathbf c_k - \mathbf C)$, so a
//! node seen from $\mathbf r$ induces $\frac{1}{4\pi}[\mathbf A \times \mathbf f(\mathbf R) - \operatorname{ax}(T J(\mathbf R))]$
//! with $\mathbf R = \mathbf r - \mathbf C$, $\mathbf f = \mathbf R / R^3$, $J = \partial\mathbf f/\partial\mathbf R$ and
//! $\operatorname{ax}(P) = (P_{23} - P_{32}, P_{31} - P_{13}, P_{12} - P_{21})$: the error of a node of
//! radius $s$ at distance $R$ falls as $(s/R)^2$. A node is taken whole where $s < \theta R$ (the
//! opening angle θ, the one parameter of the error), otherwise opened; a leaf's segments are
//! evaluated exactly, with the core.

use super::sheet::Sheet;
use crate::biot_savart::{reciprocal, segment_relative};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

/// Segments in a leaf.
const LEAF: usize = 8;

/// 1/(4π).
const FOUR_PI_INV: f64 = 0.25 / std::f64::consts::PI;

/// One node: its bounding sphere, its expansion, and its children or (a leaf) its segments.
#[derive(Debug, Clone)]
struct Node {
    low: Vector3<f64>,
    high: Vector3<f64>,
    centre: Vector3<f64>,
    radius: f64,
    element: Vector3<f64>,
    first: Matrix3<f64>,
    children: Option<[usize; 2]>,
    segments: std::ops::Range<usize>,
}

/// A segment: its ends and strength.
type Segment = (Vector3<f64>, Vector3<f64>, f64);

/// A tree of a sheet's segments (see the [module](self)).
#[derive(Debug, Clone)]
pub(crate) struct SegmentTree {
    segments: Vec<Segment>,
    nodes: Vec<Node>,
    theta: f64,
}

/// Nodes with more segments than this build their two halves side by side.
const PARALLEL_BUILD: usize = 4096;

impl SegmentTree {
    /// The tree of `sheet`'s segments, opened at angle `theta`. Zero-strength segments are kept:
    /// the tree's shape then follows the geometry alone, not which differences of strengths
    /// round to exactly zero.
    pub(crate) fn new(sheet: &Sheet, theta: f64) -> Self {
        let all: Vec<Segment> = sheet
            .segments
            .iter()
            .map(|&(a, b, g)| (sheet.vertices[a as usize], sheet.vertices[b as usize], g))
            .collect();
        let mid: Vec<Vector3<f64>> = all.iter().map(|(a, b, _)| (a + b) / 2.0).collect();
        let mut order = morton_order(&mid);
        let nodes = if all.is_empty() { Vec::new() } else { build(&all, &mid, &mut order, 0) };
        let segments = order.iter().map(|&k| all[k as usize]).collect();
        Self { segments, nodes, theta }
    }

    /// The velocity the segments induce at each of `targets` (the core's square `core2`).
    pub(crate) fn velocities(&self, targets: &[Vector3<f64>], core2: f64) -> Vec<Vector3<f64>> {
        targets.par_iter().map(|p| self.velocity(p, core2)).collect()
    }

    fn velocity(&self, p: &Vector3<f64>, core2: f64) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        if self.nodes.is_empty() {
            return v;
        }
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            let r = p - node.centre;
            let distance = r.norm();
            if node.radius < self.theta * distance {
                v += far_field(&r, distance, &node.element, &node.first);
                continue;
            }
            match node.children {
                Some([a, b]) => stack.extend([a, b]),
                None => {
                    for (a, b, g) in &self.segments[node.segments.clone()] {
                        let (r1, r2) = (p - a, p - b);
                        v += segment_relative(&r1, reciprocal(r1.norm()), &r2, reciprocal(r2.norm()), core2) * *g;
                    }
                }
            }
        }
        v
    }
}

/// The subtree of the segments `order` (indices into `all`, whose midpoints are `mid`), which
/// start at `start` in the tree's order: its nodes, root first (children's indices relative to
/// the root). `order` is left in the tree's order. Large nodes build their halves side by side.
fn build(all: &[Segment], mid: &[Vector3<f64>], order: &mut [u32], start: usize) -> Vec<Node> {
    let n = order.len();
    if n <= PARALLEL_BUILD {
        let mut nodes = Vec::with_capacity(2 * n / LEAF + 1);
        build_into(all, mid, order, start, &mut nodes);
        return nodes;
    }
    let middle = n / 2;
    let (left, right) = order.split_at_mut(middle);
    let (a, b) = rayon::join(|| build(all, mid, left, start), || build(all, mid, right, start + middle));
    let (first, second) = (1, 1 + a.len());
    let mut nodes = Vec::with_capacity(1 + a.len() + b.len());
    nodes.push(parent(&a[0], &b[0], [first, second], start..start + n));
    let shift = |by: usize| {
        move |mut node: Node| {
            node.children = node.children.map(|[x, y]| [x + by, y + by]);
            node
        }
    };
    nodes.extend(a.into_iter().map(shift(first)));
    nodes.extend(b.into_iter().map(shift(second)));
    nodes
}

/// [`build`] into `nodes`, sequentially; returns the subtree's root index.
fn build_into(all: &[Segment], mid: &[Vector3<f64>], order: &mut [u32], start: usize, nodes: &mut Vec<Node>) -> usize {
    let n = order.len();
    let index = nodes.len();
    if n <= LEAF {
        nodes.push(leaf(all, mid, order, start));
        return index;
    }
    let middle = n / 2;
    let (left, right) = order.split_at_mut(middle);
    // A placeholder, replaced once the children exist.
    nodes.push(leaf(all, mid, &[], start));
    let a = build_into(all, mid, left, start, nodes);
    let b = build_into(all, mid, right, start + middle, nodes);
    nodes[index] = parent(&nodes[a], &nodes[b], [a, b], start..start + n);
    index
}

/// The indices of `points` along their Morton (Z-order) curve, on one scale for every axis (the
/// largest extent over 2¹⁶): consecutive halves of the order are compact regions, so the tree
/// splits each node's range at its middle without sorting again.
fn morton_order(points: &[Vector3<f64>]) -> Vec<u32> {
    let (mut low, mut high) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for p in points {
        low = low.inf(p);
        high = high.sup(p);
    }
    let extent = (high - low).max();
    let scale = if extent > 0.0 { 65535.0 / extent } else { 0.0 };
    // Spreads 16 bits to every third bit.
    let spread = |v: u64| {
        let mut x = v & 0xffff;
        x = (x | (x << 16)) & 0x0000_ff00_00ff;
        x = (x | (x << 8)) & 0x00f0_0f00_f00f;
        x = (x | (x << 4)) & 0x0c30_c30c_30c3;
        (x | (x << 2)) & 0x2492_4924_9249
    };
    let mut keyed: Vec<(u64, u32)> = points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let q = (p - low) * scale;
            let code = spread(q.x as u64) << 2 | spread(q.y as u64) << 1 | spread(q.z as u64);
            (code, k as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|(_, k)| k).collect()
}

/// A leaf of the segments `order`.
fn leaf(all: &[Segment], mid: &[Vector3<f64>], order: &[u32], start: usize) -> Node {
    let (mut low, mut high) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for &k in order {
        let (a, b, _) = &all[k as usize];
        low = low.inf(a).inf(b);
        high = high.sup(a).sup(b);
    }
    let centre = (low + high) / 2.0;
    let (mut element, mut first) = (Vector3::zeros(), Matrix3::zeros());
    for &k in order {
        let (a, b, g) = &all[k as usize];
        let alpha = (b - a) * *g;
        element += alpha;
        first += alpha * (mid[k as usize] - centre).transpose();
    }
    let radius = (high - low).norm() / 2.0;
    Node { low, high, centre, radius, element, first, children: None, segments: start..start + order.len() }
}

/// The node over two children: their box, their elements, and their first moments moved to its
/// centre, $T = \sum_c T_c + \mathbf A_c(\mathbf C_c - \mathbf C)^\mathsf T$.
fn parent(a: &Node, b: &Node, children: [usize; 2], segments: std::ops::Range<usize>) -> Node {
    let (low, high) = (a.low.inf(&b.low), a.high.sup(&b.high));
    let centre = (low + high) / 2.0;
    let first =
        a.first + a.element * (a.centre - centre).transpose() + b.first + b.element * (b.centre - centre).transpose();
    Node {
        low,
        high,
        centre,
        radius: (high - low).norm() / 2.0,
        element: a.element + b.element,
        first,
        children: Some(children),
        segments,
    }
}

/// The velocity at `r` (from the node's centre, `distance` its length) of vortex elements of sum
/// `a` and first moment `t` about the centre.
fn far_field(r: &Vector3<f64>, distance: f64, a: &Vector3<f64>, t: &Matrix3<f64>) -> Vector3<f64> {
    let inv = 1.0 / distance;
    let inv3 = inv * inv * inv;
    let f = r * inv3;
    // J = ∂(R/R³)/∂R = I/R³ − 3 R Rᵀ/R⁵.
    let j = Matrix3::identity() * inv3 - (r * r.transpose()) * (3.0 * inv3 * inv * inv);
    let p = t * j;
    let axial = Vector3::new(p[(1, 2)] - p[(2, 1)], p[(2, 0)] - p[(0, 2)], p[(0, 1)] - p[(1, 0)]);
    FOUR_PI_INV * (a.cross(&f) - axial)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wavy sheet of rings with strengths of both signs, like a pitching wing's wake.
    fn sheet(rows: usize, columns: usize) -> Sheet {
        let points: Vec<Vec<Vector3<f64>>> = (0..=rows)
            .map(|i| {
                (0..=columns)
                    .map(|j| {
                        let (x, y) = (0.3 * i as f64, 0.25 * j as f64 - 2.0);
                        Vector3::new(x, y, 0.2 * (0.5 * x).sin() + 0.05 * y * y)
                    })
                    .collect()
            })
            .collect();
        let refs: Vec<&[Vector3<f64>]> = points.iter().map(|r| r.as_slice()).collect();
        let mut sheet = Sheet::default();
        sheet.add(&refs, |i, j| (0.4 * i as f64).cos() * (1.0 - (j as f64 / columns as f64 - 0.5).powi(2)), &[]);
        sheet
    }

    #[test]
    fn a_far_segment_is_its_vortex_element() {
        let (a, b) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.1, 0.05, 0.0));
        let p = Vector3::new(3.0, -2.0, 4.0);
        let (r1, r2) = (p - a, p - b);
        let exact = segment_relative(&r1, reciprocal(r1.norm()), &r2, reciprocal(r2.norm()), 0.0) * 2.0;
        let r = p - (a + b) / 2.0;
        let far = far_field(&r, r.norm(), &((b - a) * 2.0), &Matrix3::zeros());
        assert!((far - exact).norm() < 1e-3 * exact.norm(), "{far} {exact}");
    }

    #[test]
    fn the_error_falls_with_the_opening_angle_and_vanishes_when_every_node_is_opened() {
        let sheet = sheet(60, 16);
        let targets: Vec<Vector3<f64>> =
            (0..40).map(|k| Vector3::new(-1.0 + 0.5 * k as f64, 0.37 * (k % 7) as f64 - 1.2, 0.3)).collect();
        let exact = sheet.velocities(&targets, 1e-4);
        let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.norm()));
        let error = |theta: f64| {
            let tree = SegmentTree::new(&sheet, theta);
            tree.velocities(&targets, 1e-4).iter().zip(&exact).fold(0.0f64, |m, (a, b)| m.max((a - b).norm())) / scale
        };
        // Targets 0.3 above a sheet of 0.3 × 0.25 rings, of the largest velocity: measured 5.7e-5,
        // 2.3e-3, 4.1e-2 and 0.26 at θ = 0.1, 0.25, 0.5 and 1.
        let e: Vec<f64> = [0.0, 0.1, 0.25, 0.5, 1.0].iter().map(|&t| error(t)).collect();
        assert!(e[0] < 1e-13, "{e:?}");
        assert!(e.windows(2).all(|w| w[0] < w[1]), "{e:?}");
        assert!(e[1] < 1e-4 && e[2] < 5e-3 && e[3] < 6e-2, "{e:?}");
    }
}
