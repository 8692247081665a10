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
//!
//! Many targets at once (a free wake's own vertices) go into a tree of their own, and the two trees
//! are walked together ([`SegmentTree::velocities_at`]): a source node is taken whole for a
//! whole target node where the sum of their radii is below θ times their distance, its field and
//! that field's gradient at the target node's centre handed down the node's subtree as a
//! first-order expansion ([`Expansion::Shared`]). A roll-up's leaf-against-leaf sums may run in
//! single precision from the source leaf's centre ([`Near::Single`]).
//!
//! For a few thousand targets that need a small error (a wing's own points, against its far
//! wake), each node also keeps its second moments, and a node far enough from every target of a
//! target leaf is taken at each target to second order ([`Expansion::EachTarget`]): the error
//! falls as θ³ and none comes from the targets' side (on the tests' sheet, a fifth of the shared
//! expansion's error at θ = 0.1), so the walk may open wider for the same error.

use super::sheet::Sheet;
use crate::biot_savart::{reciprocal, segment_relative};
use crate::kernel::segment_lane_own_ends;
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

/// Segments in a leaf.
const LEAF: usize = 8;

/// 1/(4π).
const FOUR_PI_INV: f64 = 0.25 / std::f64::consts::PI;

/// A node's second moments $S_n = \sum_k \alpha_{k,n}\,[\mathbf y_k \mathbf y_k^\mathsf T + \mathbf l_k \mathbf l_k^\mathsf T/12]$,
/// one symmetric matrix for each component n of the elements ($\mathbf y_k$ a segment's midpoint
/// from the centre, $\mathbf l_k$ the segment: its own length's share, exact for a straight
/// segment).
type Second = [Matrix3<f64>; 3];

/// A segment: its ends and strength.
type Segment = (Vector3<f64>, Vector3<f64>, f64);

/// A tree of a sheet's segments (see the [module](self)).
#[derive(Debug, Clone)]
pub(crate) struct SegmentTree {
    segments: Vec<Segment>,
    /// The nodes, root first, each left subtree before its right.
    nodes: Vec<Node>,
    /// Each node's second moments, in the nodes' order: what [`Expansion::EachTarget`] reads.
    second: Vec<Second>,
    /// Each segment's ends from its leaf's centre and its strength over 4π, in single precision,
    /// if [`Self::with_single`] made them: what a near field in [`Near::Single`] reads.
    single: Option<Vec<[f32; 8]>>,
    theta: f64,
}

/// The precision of a grouped walk's near field (leaf against leaf).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Near {
    /// Double precision throughout.
    Double,
    /// Single precision from the leaf's centre, eight targets a vector, each source leaf's sum
    /// added in double precision: for a free wake's roll-up against its far wake, whose
    /// velocities move vertices by a step's share (rounding of 1e-7 of a leaf's share, far below
    /// the walk's own error at θ = 1). Not for targets within a small core of the sources' lines
    /// (the newest wake vertices by the surfaces' side edges), where the velocity depends on the
    /// distance to the line to its last digits.
    Single,
}

/// How a grouped walk takes a source node whole.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Expansion {
    /// For a whole target node at once where the sum of their radii is below θ times their
    /// distance: the source's first moments, expanded to first order about the target node's
    /// centre (the error falls as θ² from both sides). For targets by the thousand.
    Shared,
    /// At each target on its own where the source's radius is below θ times its least distance
    /// to the target node, to second order in the source ([`expansion_lanes`]: the error falls as
    /// θ³ and there is none from the target's side, so the node opens less for the same error).
    /// For a few thousand targets that need a small error: a wing's own points.
    EachTarget,
}

/// A grouped walk's squared core and squared opening angle.
#[derive(Debug, Clone, Copy)]
struct Walk {
    core2: f64,
    theta2: f64,
    near: Near,
    expansion: Expansion,
}

/// A node as the walks read it: its bounding sphere, its children or (a leaf) its segments'
/// range, then its expansion. One record a node: a node taken whole is read from the cache lines
/// its test has just brought in (a separate array of expansions costs a second miss a node taken:
/// 1 000 steps of `free_wake_scaling` took 15 % longer with one).
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    centre: Vector3<f64>,
    radius: f64,
    /// The left child, or a leaf's first segment.
    first: u32,
    /// The right child, or with [`LEAF_FLAG`] set the end of a leaf's segments (a tree holds
    /// fewer than 2³¹ segments: 120 GB of them).
    second: u32,
    /// The elements' sum $\mathbf A$.
    element: Vector3<f64>,
    /// The elements' first moments $T$ about the centre.
    moment: Matrix3<f64>,
}

/// Marks a [`Node`] as a leaf.
const LEAF_FLAG: u32 = 1 << 31;

impl Node {
    fn is_leaf(&self) -> bool {
        self.second & LEAF_FLAG != 0
    }

    /// A leaf's segments in the tree's order.
    fn segments(&self) -> std::ops::Range<usize> {
        self.first as usize..(self.second & !LEAF_FLAG) as usize
    }
}

/// Nodes with more segments than this build their two halves side by side.
const PARALLEL_BUILD: usize = 4096;

impl SegmentTree {
    /// The tree of `sheet`'s segments, opened at angle `theta`. Zero-strength segments are kept:
    /// the tree's shape then follows the geometry alone, not which differences of strengths
    /// round to exactly zero.
    pub(crate) fn new(sheet: &Sheet, theta: f64) -> Self {
        let v = &sheet.vertices;
        let mid: Vec<Vector3<f64>> =
            sheet.segments.par_iter().map(|&(a, b, _)| (v[a as usize] + v[b as usize]) / 2.0).collect();
        let segments: Vec<Segment> = morton_order(&mid)
            .par_iter()
            .map(|&k| {
                let (a, b, g) = sheet.segments[k as usize];
                (v[a as usize], v[b as usize], g)
            })
            .collect();
        let count = if segments.is_empty() { 0 } else { subtree_nodes(segments.len(), LEAF) };
        let mut nodes = vec![Node::default(); count];
        let mut second = vec![Second::default(); count];
        if !segments.is_empty() {
            build(&segments, 0, 0, Parts { nodes: &mut nodes, second: &mut second });
        }
        Self { segments, nodes, second, single: None, theta }
    }

    /// The tree with the single-precision copy of its segments a walk in [`Near::Single`] reads.
    pub(crate) fn with_single(mut self) -> Self {
        // Leaves are consecutive ranges of the order, in the nodes' pre-order.
        let mut single = vec![[0.0f32; 8]; self.segments.len()];
        let mut rest = single.as_mut_slice();
        let mut parts = Vec::new();
        for node in self.nodes.iter().filter(|n| n.is_leaf()) {
            let (part, tail) = std::mem::take(&mut rest).split_at_mut(node.segments().len());
            parts.push((node, part));
            rest = tail;
        }
        let segments = &self.segments;
        parts.into_par_iter().for_each(|(node, part)| {
            let c = node.centre;
            for ((a, b, g), out) in segments[node.segments()].iter().zip(part) {
                let (a, b) = (a - c, b - c);
                *out = [a.x, a.y, a.z, b.x, b.y, b.z, g * FOUR_PI_INV, 0.0].map(|v| v as f32);
            }
        });
        self.single = Some(single);
        self
    }

    /// The opening angle [`Self::velocities`] walks the tree with.
    pub(crate) fn theta(&self) -> f64 {
        self.theta
    }

    /// The velocity the segments induce at each of `targets` (the core's square `core2`), each
    /// target walking the tree on its own: a node is taken whole where its radius is below θ times
    /// its distance to the target.
    pub(crate) fn velocities(&self, targets: &[Vector3<f64>], core2: f64) -> Vec<Vector3<f64>> {
        targets.par_iter().map(|p| self.velocity(p, core2)).collect()
    }

    fn velocity(&self, p: &Vector3<f64>, core2: f64) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        if self.nodes.is_empty() {
            return v;
        }
        let theta2 = self.theta * self.theta;
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i as usize];
            let r = p - node.centre;
            let distance2 = r.norm_squared();
            if node.radius * node.radius < theta2 * distance2 {
                v += far_field(&r, distance2.sqrt(), &node.element, &node.moment);
                continue;
            }
            match node.is_leaf() {
                false => stack.extend([node.first, node.second]),
                true => {
                    for (a, b, g) in &self.segments[node.segments()] {
                        let (r1, r2) = (p - a, p - b);
                        v += segment_relative(&r1, reciprocal(r1.norm()), &r2, reciprocal(r2.norm()), core2) * *g;
                    }
                }
            }
        }
        v
    }

    /// [`Self::velocities`] at many targets at once, as a tree of their own (`points`: one point
    /// tree serves every source tree the targets see), a source node taken whole as `expansion`
    /// says: with [`Expansion::Shared`], for a whole target node where the sum of their radii is
    /// below θ times the distance of their centres (for targets by the thousand, such as a free
    /// wake's own vertices: the walk is shared by a node's targets); with
    /// [`Expansion::EachTarget`], at each target of a leaf to second order. The near field goes
    /// eight targets at a time through a kernel in the processor's widest vectors, in the
    /// precision `near` says ([`Near::Single`] on a tree without [`Self::with_single`]'s copy runs
    /// in double precision).
    pub(crate) fn velocities_at(
        &self,
        points: &PointTree<'_>,
        core2: f64,
        theta: f64,
        near: Near,
        expansion: Expansion,
    ) -> Vec<Vector3<f64>> {
        let mut out = vec![Vector3::zeros(); points.points.len()];
        if self.nodes.is_empty() || points.nodes.is_empty() {
            return out;
        }
        let mut sorted = vec![Vector3::zeros(); out.len()];
        let local = Local { centre: points.nodes[0].centre, value: Vector3::zeros(), gradient: Matrix3::zeros() };
        self.descend(points, 0, vec![0], local, &mut sorted, Walk { core2, theta2: theta * theta, near, expansion });
        for (&k, v) in points.order.iter().zip(sorted) {
            out[k as usize] = v;
        }
        out
    }

    /// The velocity at the targets of target node `t` (into `out`, the node's targets in the
    /// point tree's order) of the source nodes `candidates` and of `local`, the expansion about
    /// the node's parent of every source node taken whole further up.
    fn descend(
        &self,
        points: &PointTree<'_>,
        t: usize,
        candidates: Vec<u32>,
        local: Local,
        out: &mut [Vector3<f64>],
        walk: Walk,
    ) {
        let Walk { core2, theta2, near, expansion } = walk;
        let node = &points.nodes[t];
        let mut local = local.moved_to(node.centre);
        let (mut deeper, mut direct, mut expanded) = (Vec::new(), Vec::new(), Vec::new());
        let mut stack = candidates;
        while let Some(s) = stack.pop() {
            let source = &self.nodes[s as usize];
            let r = node.centre - source.centre;
            let distance2 = r.norm_squared();
            match expansion {
                Expansion::Shared => {
                    let reach = node.radius + source.radius;
                    if reach * reach < theta2 * distance2 {
                        let (value, gradient) =
                            far_field_and_gradient(&r, distance2.sqrt(), &source.element, &source.moment);
                        local.value += value;
                        local.gradient += gradient;
                        continue;
                    }
                }
                Expansion::EachTarget => {
                    let apart = distance2.sqrt() - node.radius;
                    if apart > 0.0 && source.radius * source.radius < theta2 * apart * apart {
                        // Far from every target of the node: each of them takes it at its leaf.
                        match node.children {
                            Some(_) => deeper.push(s),
                            None => expanded.push(s),
                        }
                        continue;
                    }
                }
            }
            match (source.is_leaf(), node.children.is_some()) {
                // Both leaves: segment by segment.
                (true, false) => direct.push(s),
                // The target node is the larger (or the source a leaf): its children look again.
                (true, true) => deeper.push(s),
                (false, true) if node.radius > source.radius => deeper.push(s),
                (false, _) => stack.extend([source.first, source.second]),
            }
        }
        match node.children {
            Some([a, b]) => {
                let split = points.nodes[a].targets.len();
                let (left, right) = out.split_at_mut(split);
                let again = deeper.clone();
                if node.targets.len() > PARALLEL_TARGETS {
                    rayon::join(
                        || self.descend(points, a, again, local, left, walk),
                        || self.descend(points, b, deeper, local, right, walk),
                    );
                } else {
                    self.descend(points, a, again, local, left, walk);
                    self.descend(points, b, deeper, local, right, walk);
                }
            }
            None => {
                let mut targets = [Vector3::zeros(); TARGET_LEAF];
                for (p, &k) in targets.iter_mut().zip(&points.order[node.targets.clone()]) {
                    *p = points.points[k as usize];
                }
                let targets = &targets[..node.targets.len()];
                let op = LeafOp { targets, tree: self, direct: &direct, core2 };
                let far = match expanded.is_empty() {
                    true => [[0.0; TARGET_LEAF]; 3],
                    false => pulp::Arch::new().dispatch(ExpansionOp { targets, tree: self, expanded: &expanded }),
                };
                let near = match (near, &self.single) {
                    (Near::Single, Some(single)) => pulp::Arch::new().dispatch(SingleLeafOp { op, single }),
                    _ => pulp::Arch::new().dispatch(op),
                };
                for (l, v) in out.iter_mut().enumerate() {
                    let p = targets[l];
                    *v = local.value
                        + local.gradient * (p - local.centre)
                        + Vector3::new(near[0][l] + far[0][l], near[1][l] + far[1][l], near[2][l] + far[2][l]);
                }
            }
        }
    }
}

/// The nodes of a subtree of `n` segments, leaves of at most `leaf`.
fn subtree_nodes(n: usize, leaf: usize) -> usize {
    if n <= leaf {
        1
    } else {
        1 + subtree_nodes(n / 2, leaf) + subtree_nodes(n - n / 2, leaf)
    }
}

/// A node's arrays, or a subtree's part of them.
struct Parts<'a> {
    nodes: &'a mut [Node],
    second: &'a mut [Second],
}

impl Parts<'_> {
    /// The first `k` nodes and the rest.
    fn split_at(self, k: usize) -> (Self, Self) {
        let (n, m) = self.nodes.split_at_mut(k);
        let (s, t) = self.second.split_at_mut(k);
        (Parts { nodes: n, second: s }, Parts { nodes: m, second: t })
    }
}

/// A built subtree's box and its expansion about the box's centre, for its parent.
struct Built {
    low: Vector3<f64>,
    high: Vector3<f64>,
    centre: Vector3<f64>,
    element: Vector3<f64>,
    first: Matrix3<f64>,
    second: Second,
}

/// The subtree of `segments` (in the tree's order, the first at `start` of the whole) into
/// `parts` (exactly [`subtree_nodes`] nodes, the first at index `base` of the tree), root first
/// and each left subtree before its right; returns its root. Large nodes build their halves side
/// by side, into their own parts of the arrays.
fn build(segments: &[Segment], start: usize, base: usize, parts: Parts<'_>) -> Built {
    let n = segments.len();
    let (head, rest) = parts.split_at(1);
    let (built, links) = if n <= LEAF {
        (leaf(segments), [start as u32, (start + n) as u32 | LEAF_FLAG])
    } else {
        let middle = n / 2;
        let (left, right) = segments.split_at(middle);
        let (a, b) = rest.split_at(subtree_nodes(middle, LEAF));
        let children = [base + 1, base + 1 + a.nodes.len()];
        let (a, b) = if n > PARALLEL_BUILD {
            rayon::join(|| build(left, start, children[0], a), || build(right, start + middle, children[1], b))
        } else {
            (build(left, start, children[0], a), build(right, start + middle, children[1], b))
        };
        (parent(&a, &b), children.map(|c| c as u32))
    };
    head.nodes[0] = Node {
        centre: built.centre,
        radius: (built.high - built.low).norm() / 2.0,
        first: links[0],
        second: links[1],
        element: built.element,
        moment: built.first,
    };
    head.second[0] = built.second;
    built
}

/// The indices of `points` along their Morton (Z-order) curve, on one scale for every axis (the
/// largest extent over 2²¹ − 1, a 63-bit code: a wake of 100 chords in cells of 5·10⁻⁵ chords,
/// where 16 bits left 1.5·10⁻³): consecutive halves of the order are
/// compact regions, so the tree splits each node's range at its middle without sorting again.
fn morton_order(points: &[Vector3<f64>]) -> Vec<u32> {
    let (mut low, mut high) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for p in points {
        low = low.inf(p);
        high = high.sup(p);
    }
    let extent = (high - low).max();
    let scale = if extent > 0.0 { f64::from((1u32 << 21) - 1) / extent } else { 0.0 };
    // Spreads 21 bits to every third bit.
    let spread = |v: u64| {
        let mut x = v & 0x1f_ffff;
        x = (x | (x << 32)) & 0x001f_0000_0000_ffff;
        x = (x | (x << 16)) & 0x001f_0000_ff00_00ff;
        x = (x | (x << 8)) & 0x100f_00f0_0f00_f00f;
        x = (x | (x << 4)) & 0x10c3_0c30_c30c_30c3;
        (x | (x << 2)) & 0x1249_2492_4924_9249
    };
    let mut keyed: Vec<(u64, u32)> = points
        .par_iter()
        .enumerate()
        .map(|(k, p)| {
            let q = (p - low) * scale;
            let code = spread(q.x as u64) << 2 | spread(q.y as u64) << 1 | spread(q.z as u64);
            (code, k as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_par_iter().map(|(_, k)| k).collect()
}

/// A leaf over `segments`.
fn leaf(segments: &[Segment]) -> Built {
    let (mut low, mut high) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for (a, b, _) in segments {
        low = low.inf(a).inf(b);
        high = high.sup(a).sup(b);
    }
    let centre = (low + high) / 2.0;
    let (mut element, mut first, mut second) = (Vector3::zeros(), Matrix3::zeros(), [Matrix3::zeros(); 3]);
    for (a, b, g) in segments {
        let (l, y) = (b - a, (a + b) / 2.0 - centre);
        let alpha = l * *g;
        element += alpha;
        first += alpha * y.transpose();
        let spread = y * y.transpose() + l * l.transpose() / 12.0;
        for (s, alpha) in second.iter_mut().zip(alpha.iter()) {
            *s += spread * *alpha;
        }
    }
    Built { low, high, centre, element, first, second }
}

/// The node over two children: their box, their elements, and their first moments moved to its
/// centre, $T = \sum_c T_c + \mathbf A_c(\mathbf C_c - \mathbf C)^\mathsf T$.
fn parent(a: &Built, b: &Built) -> Built {
    let (low, high) = (a.low.inf(&b.low), a.high.sup(&b.high));
    let centre = (low + high) / 2.0;
    let first =
        a.first + a.element * (a.centre - centre).transpose() + b.first + b.element * (b.centre - centre).transpose();
    // S_n = Σ S_c,n + T_c,n δᵀ + δ T_c,nᵀ + A_c,n δ δᵀ, with δ a child's centre from this one's
    // and T_c,n the n-th row of its first moments.
    let mut second = [Matrix3::zeros(); 3];
    for child in [a, b] {
        let d = child.centre - centre;
        for (n, s) in second.iter_mut().enumerate() {
            let row = child.first.row(n).transpose();
            *s += child.second[n] + row * d.transpose() + d * row.transpose() + d * d.transpose() * child.element[n];
        }
    }
    Built { low, high, centre, element: a.element + b.element, first, second }
}

/// The velocity at `r` (from the node's centre, `distance` its length) of vortex elements of sum
/// `a` and first moment `t` about the centre: with $\mathbf c = \mathbf A \times \mathbf R$,
/// $\mathbf a = \operatorname{ax}(T)$ and $\mathbf w = (T\mathbf R) \times \mathbf R$,
/// $\mathbf v = \frac{1}{4\pi}[(\mathbf c - \mathbf a)/R^3 + 3\mathbf w/R^5]$ (the expansion of the module
/// docs, $\operatorname{ax}(TJ) = \mathbf a/R^3 - 3\mathbf w/R^5$).
#[inline(always)]
fn far_field(r: &Vector3<f64>, distance: f64, a: &Vector3<f64>, t: &Matrix3<f64>) -> Vector3<f64> {
    let inv = 1.0 / distance;
    let inv3 = inv * inv * inv;
    let w = (t * r).cross(r);
    FOUR_PI_INV * ((a.cross(r) - axial(t)) * inv3 + w * (3.0 * inv3 * inv * inv))
}

/// [`far_field`] and its gradient $G_{ik} = \partial v_i/\partial r_k$:
/// $4\pi G = [\mathbf A]_\times/R^3 + 3[(\mathbf a - \mathbf c)/R^5 - 5\mathbf w/R^7]\mathbf R^\mathsf T
/// + 3([T\mathbf R]_\times - [\mathbf R]_\times T)/R^5$.
fn far_field_and_gradient(
    r: &Vector3<f64>,
    distance: f64,
    a: &Vector3<f64>,
    t: &Matrix3<f64>,
) -> (Vector3<f64>, Matrix3<f64>) {
    let inv = 1.0 / distance;
    let inv2 = inv * inv;
    let inv3 = inv2 * inv;
    let inv5 = inv3 * inv2;
    let (c, ax, u) = (a.cross(r), axial(t), t * r);
    let w = u.cross(r);
    let value = FOUR_PI_INV * ((c - ax) * inv3 + w * (3.0 * inv5));
    let radial = ((ax - c) * (3.0 * inv5) - w * (15.0 * inv5 * inv2)) * r.transpose();
    let gradient = a.cross_matrix() * inv3 + radial + (u.cross_matrix() - r.cross_matrix() * t) * (3.0 * inv5);
    (value, gradient * FOUR_PI_INV)
}

/// The axial vector of a matrix's antisymmetric part, twice over: $(P_{23} - P_{32}, P_{31} -
/// P_{13}, P_{12} - P_{21})$.
#[inline]
fn axial(p: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(p[(1, 2)] - p[(2, 1)], p[(2, 0)] - p[(0, 2)], p[(0, 1)] - p[(1, 0)])
}

/// The velocity the source nodes taken whole induce about a target node's centre, to first order.
#[derive(Debug, Clone, Copy)]
struct Local {
    centre: Vector3<f64>,
    value: Vector3<f64>,
    gradient: Matrix3<f64>,
}

impl Local {
    /// The same expansion about `centre`.
    fn moved_to(self, centre: Vector3<f64>) -> Self {
        Self { centre, value: self.value + self.gradient * (centre - self.centre), gradient: self.gradient }
    }
}

/// Targets in a leaf of the point tree: one pass of the near-field kernel.
const TARGET_LEAF: usize = 8;

/// The velocity the segments of the source leaves `direct` induce at up to [`TARGET_LEAF`]
/// targets, as pulp's operation: compiled for the processor's widest vectors.
#[derive(Clone, Copy)]
struct LeafOp<'a> {
    targets: &'a [Vector3<f64>],
    tree: &'a SegmentTree,
    direct: &'a [u32],
    core2: f64,
}

impl pulp::WithSimd for LeafOp<'_> {
    type Output = [[f64; TARGET_LEAF]; 3];

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        leaf_lanes(self)
    }
}

/// The velocity the source nodes `expanded` induce at up to [`TARGET_LEAF`] targets, each
/// node's expansion to second order at each target ([`Expansion::EachTarget`]), as pulp's
/// operation.
#[derive(Clone, Copy)]
struct ExpansionOp<'a> {
    targets: &'a [Vector3<f64>],
    tree: &'a SegmentTree,
    expanded: &'a [u32],
}

impl pulp::WithSimd for ExpansionOp<'_> {
    type Output = [[f64; TARGET_LEAF]; 3];

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        expansion_lanes(self)
    }
}

/// [`ExpansionOp`]'s body, the targets in lanes, one node at a time. With $\mathbf R$ from the
/// node's centre, to [`far_field`]'s first-order field it adds the second-order one,
/// $-\frac{1}{8\pi}[3\,\mathbf t\times\mathbf R/R^5 + 6\operatorname{ax}(W)/R^5 - 15\,\mathbf u\times\mathbf R/R^7]$
/// with $t_n = \operatorname{tr} S_n$, $u_n = \mathbf R\cdot S_n\mathbf R$ and the rows of $W$ the
/// $S_n\mathbf R$: from $\frac{1}{2}y_iy_j\,\partial_i\partial_j(1/R)$, the third term of $1/|\mathbf R - \mathbf y|$'s
/// expansion, under $-\frac{1}{4\pi}\boldsymbol\alpha\times\nabla$.
#[inline(always)]
fn expansion_lanes(op: ExpansionOp<'_>) -> [[f64; TARGET_LEAF]; 3] {
    let ExpansionOp { targets, tree, expanded } = op;
    let mut sum = [[0.0; TARGET_LEAF]; 3];
    let p = in_lanes(targets);
    let eight_pi_inv = FOUR_PI_INV / 2.0;
    for &s in expanded {
        let node = &tree.nodes[s as usize];
        let c = node.centre;
        let q = tree.second[s as usize].map(|m| m * eight_pi_inv);
        let trace = [q[0].trace(), q[1].trace(), q[2].trace()];
        for l in 0..TARGET_LEAF {
            let (x, y, z) = (p[0][l] - c.x, p[1][l] - c.y, p[2][l] - c.z);
            let distance2 = x * x + y * y + z * z;
            let distance = distance2.sqrt();
            let (inv2, inv) = (1.0 / distance2, 1.0 / distance);
            let inv5 = inv * inv2 * inv2;
            let first = far_field(&Vector3::new(x, y, z), distance, &node.element, &node.moment);
            let mut out = [first.x, first.y, first.z];
            // Second order: W's rows S_n R, u_n = R · S_n R.
            let mut wr = [[0.0; 3]; 3];
            let mut un = [0.0; 3];
            for n in 0..3 {
                let m = &q[n];
                wr[n] = [
                    m[(0, 0)] * x + m[(0, 1)] * y + m[(0, 2)] * z,
                    m[(1, 0)] * x + m[(1, 1)] * y + m[(1, 2)] * z,
                    m[(2, 0)] * x + m[(2, 1)] * y + m[(2, 2)] * z,
                ];
                un[n] = wr[n][0] * x + wr[n][1] * y + wr[n][2] * z;
            }
            let (f3, f6, f15) = (3.0 * inv5, 6.0 * inv5, 15.0 * inv5 * inv2);
            out[0] -= f3 * (trace[1] * z - trace[2] * y) + f6 * (wr[1][2] - wr[2][1]) - f15 * (un[1] * z - un[2] * y);
            out[1] -= f3 * (trace[2] * x - trace[0] * z) + f6 * (wr[2][0] - wr[0][2]) - f15 * (un[2] * x - un[0] * z);
            out[2] -= f3 * (trace[0] * y - trace[1] * x) + f6 * (wr[0][1] - wr[1][0]) - f15 * (un[0] * y - un[1] * x);
            for (sum, o) in sum.iter_mut().zip(out) {
                sum[l] += o;
            }
        }
    }
    sum
}

/// [`LeafOp`] in [`Near::Single`], reading the tree's single-precision segments.
struct SingleLeafOp<'a> {
    op: LeafOp<'a>,
    single: &'a [[f32; 8]],
}

impl pulp::WithSimd for SingleLeafOp<'_> {
    type Output = [[f64; TARGET_LEAF]; 3];

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        single_leaf_lanes(self)
    }
}

/// [`LeafOp`]'s body: the targets in lanes, one segment at a time (no closures: a closure is
/// compiled on its own, without the dispatch's features). Missing lanes repeat the last target.
#[inline(always)]
fn leaf_lanes(op: LeafOp<'_>) -> [[f64; TARGET_LEAF]; 3] {
    let LeafOp { targets, tree, direct, core2 } = op;
    let p = in_lanes(targets);
    let mut sum = [[0.0; TARGET_LEAF]; 3];
    for &leaf in direct {
        for (a, b, g) in &tree.segments[tree.nodes[leaf as usize].segments()] {
            let g = g * FOUR_PI_INV;
            for l in 0..TARGET_LEAF {
                let r1 = [p[0][l] - a.x, p[1][l] - a.y, p[2][l] - a.z];
                let r2 = [p[0][l] - b.x, p[1][l] - b.y, p[2][l] - b.z];
                let v = segment_lane_own_ends(r1, r2, core2, g);
                sum[0][l] += v[0];
                sum[1][l] += v[1];
                sum[2][l] += v[2];
            }
        }
    }
    sum
}

/// [`leaf_lanes`] in single precision: the targets and segments from each source leaf's centre,
/// the leaf's sum carried into double precision.
#[inline(always)]
fn single_leaf_lanes(op: SingleLeafOp<'_>) -> [[f64; TARGET_LEAF]; 3] {
    let SingleLeafOp { op: LeafOp { targets, tree, direct, core2 }, single } = op;
    let core2 = core2 as f32;
    let mut total = [[0.0f64; TARGET_LEAF]; 3];
    for &leaf in direct {
        let node = &tree.nodes[leaf as usize];
        let c = node.centre;
        let mut p = [[0.0f32; TARGET_LEAF]; 3];
        for l in 0..TARGET_LEAF {
            let t = targets[l.min(targets.len() - 1)];
            (p[0][l], p[1][l], p[2][l]) = ((t.x - c.x) as f32, (t.y - c.y) as f32, (t.z - c.z) as f32);
        }
        let mut sum = [[0.0f32; TARGET_LEAF]; 3];
        for s in &single[node.segments()] {
            for l in 0..TARGET_LEAF {
                let r1 = [p[0][l] - s[0], p[1][l] - s[1], p[2][l] - s[2]];
                let r2 = [p[0][l] - s[3], p[1][l] - s[4], p[2][l] - s[5]];
                let v = segment_lane_own_ends(r1, r2, core2, s[6]);
                sum[0][l] += v[0];
                sum[1][l] += v[1];
                sum[2][l] += v[2];
            }
        }
        for (t, s) in total.iter_mut().zip(&sum) {
            for (t, s) in t.iter_mut().zip(s) {
                *t += f64::from(*s);
            }
        }
    }
    total
}

/// Up to [`TARGET_LEAF`] targets in lanes, component by component; missing lanes repeat the last
/// target.
#[inline(always)]
fn in_lanes(targets: &[Vector3<f64>]) -> [[f64; TARGET_LEAF]; 3] {
    let mut p = [[0.0; TARGET_LEAF]; 3];
    for l in 0..TARGET_LEAF {
        let t = targets[l.min(targets.len() - 1)];
        (p[0][l], p[1][l], p[2][l]) = (t.x, t.y, t.z);
    }
    p
}

/// Target nodes with more targets than this descend their two halves side by side.
const PARALLEL_TARGETS: usize = 1024;

/// A node of the targets' tree: its bounding sphere, its children, its targets in the tree's order.
#[derive(Debug, Clone)]
struct PointNode {
    centre: Vector3<f64>,
    radius: f64,
    children: Option<[usize; 2]>,
    targets: std::ops::Range<usize>,
}

/// Targets as a tree, halving their Morton order as the segments' tree does.
#[derive(Debug, Clone)]
pub(crate) struct PointTree<'a> {
    points: &'a [Vector3<f64>],
    order: Vec<u32>,
    nodes: Vec<PointNode>,
}

impl<'a> PointTree<'a> {
    /// The tree of `points`.
    pub(crate) fn new(points: &'a [Vector3<f64>]) -> Self {
        let order = morton_order(points);
        let mut nodes = Vec::with_capacity(2 * points.len() / TARGET_LEAF + 1);
        if !points.is_empty() {
            point_nodes(points, &order, 0, &mut nodes);
        }
        Self { points, order, nodes }
    }
}

/// The nodes over `order[..]` (starting at `start` in the tree's order) into `nodes`, root first;
/// returns the root's index and its box. A parent's box is its children's together: each target
/// is read once.
fn point_nodes(
    points: &[Vector3<f64>],
    order: &[u32],
    start: usize,
    nodes: &mut Vec<PointNode>,
) -> (usize, Vector3<f64>, Vector3<f64>) {
    let index = nodes.len();
    let targets = start..start + order.len();
    nodes.push(PointNode { centre: Vector3::zeros(), radius: 0.0, children: None, targets });
    let (low, high) = if order.len() > TARGET_LEAF {
        let middle = order.len() / 2;
        let (a, low_a, high_a) = point_nodes(points, &order[..middle], start, nodes);
        let (b, low_b, high_b) = point_nodes(points, &order[middle..], start + middle, nodes);
        nodes[index].children = Some([a, b]);
        (low_a.inf(&low_b), high_a.sup(&high_b))
    } else {
        let empty = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        order.iter().fold(empty, |(low, high), &k| (low.inf(&points[k as usize]), high.sup(&points[k as usize])))
    };
    let node = &mut nodes[index];
    (node.centre, node.radius) = ((low + high) / 2.0, (high - low).norm() / 2.0);
    (index, low, high)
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
    fn grouped_targets_take_the_direct_sum_when_opened_and_close_when_not() {
        // The sheet's own vertices (a free wake's targets) and points above it.
        let sheet = sheet(60, 16);
        let mut targets = sheet.vertices.clone();
        targets.extend((0..200).map(|k| Vector3::new(0.1 * k as f64 - 1.0, 0.37 * (k % 11) as f64 - 2.0, 0.3)));
        let exact = sheet.velocities(&targets, 1e-4);
        let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.norm()));
        let error = |theta: f64, expansion: Expansion| {
            let tree = SegmentTree::new(&sheet, theta);
            let grouped = tree.velocities_at(&PointTree::new(&targets), 1e-4, theta, Near::Double, expansion);
            grouped.iter().zip(&exact).fold(0.0f64, |m, (a, b)| m.max((a - b).norm())) / scale
        };
        // Of the largest velocity; measured 9.4e-6, 1.1e-3, 6.2e-3, 2.6e-2 and 8.0e-2 at θ = 0.1,
        // 0.3, 0.5, 0.7 and 1.
        let e: Vec<f64> = [0.0, 0.1, 0.3, 0.5, 0.7, 1.0].iter().map(|&t| error(t, Expansion::Shared)).collect();
        assert!(e[0] < 1e-13, "{e:?}");
        assert!(e.windows(2).all(|w| w[0] <= w[1]), "{e:?}");
        assert!(e[1] < 3e-5 && e[2] < 3e-3 && e[3] < 1.5e-2 && e[4] < 6e-2 && e[5] < 0.2, "{e:?}");
        // Each target on its own, to second order: measured 1.8e-6, 4.7e-5 and 2.7e-4 at θ = 0.1,
        // 0.2 and 0.3 (a fifth and a quarter of the shared expansion's at 0.1 and 0.3).
        let e: Vec<f64> = [0.0, 0.1, 0.2, 0.3].iter().map(|&t| error(t, Expansion::EachTarget)).collect();
        assert!(e[0] < 1e-13, "{e:?}");
        assert!(e.windows(2).all(|w| w[0] <= w[1]), "{e:?}");
        assert!(e[1] < 5e-6 && e[2] < 1e-4 && e[3] < 6e-4, "{e:?}");
    }

    /// The single-precision near field is the double one to single precision's rounding, with
    /// every node opened (all near field) and at the roll-up's θ = 1, at the sheet's own vertices
    /// (a free wake's targets) and at points above it.
    #[test]
    fn the_single_precision_near_field_is_the_double_to_its_rounding() {
        let sheet = sheet(60, 16);
        let mut targets = sheet.vertices.clone();
        targets.extend((0..200).map(|k| Vector3::new(0.1 * k as f64 - 1.0, 0.37 * (k % 11) as f64 - 2.0, 0.3)));
        let points = PointTree::new(&targets);
        for (theta, bound) in [(0.0, 1e-6), (1.0, 1e-6)] {
            let tree = SegmentTree::new(&sheet, theta).with_single();
            let double = tree.velocities_at(&points, 1e-4, theta, Near::Double, Expansion::Shared);
            let single = tree.velocities_at(&points, 1e-4, theta, Near::Single, Expansion::Shared);
            let scale = double.iter().fold(0.0f64, |m, v| m.max(v.norm()));
            let error = double.iter().zip(&single).fold(0.0f64, |m, (a, b)| m.max((a - b).norm())) / scale;
            // Measured 1.6e-7 at both.
            assert!(error < bound && error > 0.0, "θ = {theta}: {error}");
        }
    }

    /// A node's second-order expansion at one target: its error falls as the fifth power of the
    /// distance (the field as the second, the relative error as the third), the first-order one's
    /// as the fourth.
    #[test]
    fn the_second_order_expansion_is_the_sum_to_third_order() {
        let sheet = sheet(6, 4);
        let tree = SegmentTree::new(&sheet, 0.5);
        let root = &tree.nodes[0];
        let direction = Vector3::new(0.6, -0.48, 0.64);
        let errors = |distance: f64| {
            let p = root.centre + direction * distance;
            let exact = sheet.velocities(&[p], 0.0)[0];
            let r = p - root.centre;
            let first = far_field(&r, r.norm(), &root.element, &root.moment);
            let second = expansion_lanes(ExpansionOp { targets: &[p], tree: &tree, expanded: &[0] });
            let second = Vector3::new(second[0][0], second[1][0], second[2][0]);
            ((first - exact).norm(), (second - exact).norm(), exact.norm())
        };
        let (near, far) = (errors(4.0 * root.radius), errors(8.0 * root.radius));
        // Measured (a sheet of strengths of both signs, whose net field is small): at 4 radii 0.48
        // and 0.058 of the field; on doubling the distance they fall by 15.2 and 28.8.
        assert!(near.1 < 0.2 * near.0, "{near:?}");
        assert!(near.0 / far.0 > 12.0 && near.0 / far.0 < 20.0, "{near:?} {far:?}");
        assert!(near.1 / far.1 > 24.0, "{near:?} {far:?}");
    }

    #[test]
    fn the_far_fields_gradient_is_its_derivative() {
        let a = Vector3::new(0.3, -1.1, 0.4);
        let t = Matrix3::new(0.2, -0.5, 0.1, 0.7, 0.05, -0.3, -0.2, 0.4, 0.6);
        let r = Vector3::new(1.7, -0.9, 2.2);
        let (_, gradient) = far_field_and_gradient(&r, r.norm(), &a, &t);
        let h = 1e-6;
        for k in 0..3 {
            let step = Vector3::ith(k, h);
            let (plus, minus) =
                (far_field(&(r + step), (r + step).norm(), &a, &t), far_field(&(r - step), (r - step).norm(), &a, &t));
            let column = (plus - minus) / (2.0 * h);
            assert!(
                (gradient.column(k) - column).norm() < 1e-8 * gradient.norm(),
                "{k}: {} {column}",
                gradient.column(k)
            );
        }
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
