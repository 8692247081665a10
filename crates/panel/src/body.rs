//! Slender bodies beside the vortex lattice, as AVL models them: each body is a line of sources
//! and doublets along its thread line ([`SlenderBody`]), with slender-body theory's strengths set
//! by the local onset flow $\mathbf u$ (freestream and rotation) on each segment of length $L$ and
//! unit axis $\mathbf e$ between nodes of radii $r_1$, $r_2$:
//! - a source of total strength $Q = \Delta A\\,(\mathbf u\cdot\mathbf e)$, $\Delta A = \pi(r_2^2 - r_1^2)$ (the axial
//!   flow displaced by the growing section);
//! - a doublet of total moment $\boldsymbol\mu = -2\bar A L\\,\mathbf u_n$, $\bar A = \frac\pi2(r_1^2+r_2^2)$,
//!   $\mathbf u_n = \mathbf u - (\mathbf u\cdot\mathbf e)\mathbf e$ (the cross-flow round a circle; the
//!   moment points from sink to source).
//!
//! Their velocity, from the line integrals of a source and of its gradient along the segment with
//! a core of 0.75 times the segment's mean radius (AVL's `SRCORE`), enters the surfaces' tangency
//! condition and the velocity at their bound vortices, so that a wing feels the fuselage. Each
//! segment carries the force $\mathbf F = \rho\\,\mathbf u_n Q$ at its middle (AVL's `BDFORC`: the
//! lift of a growing section in cross-flow; for a closed body the forces cancel and leave the Munk
//! moment). The wings' induced velocity does not act on the body, as in AVL. Under the
//! Prandtl–Glauert correction lengths, the onset and the induced velocity are taken in the
//! stretched space as the lattice's are.
//!
//! Drela & Youngren, *AVL 3.3 User Primer* (the body model); Katz & Plotkin, *Low-Speed
//! Aerodynamics*, §3.5 and §10.4 (source and doublet lines); the facts of AVL's `SRDSET`,
//! `VSRD` and `BDFORC` (its core, its strengths and its segment force).

use crate::vortex_lattice::{Columns, Stretch};
use morph_geometry::SlenderBody;
use nalgebra::{Matrix3, SMatrix, Vector3};
use std::f64::consts::PI;

/// AVL's source-line core radius over the segment's mean radius (`SRCORE`).
pub const CORE_OVER_RADIUS: f64 = 0.75;

/// The velocity of every body per unit onset: a 3 × 6 map from the freestream $\mathbf V$ and the
/// rotation $\boldsymbol\omega$ (geometry axes) to the velocity at one point.
pub(crate) type Influence = SMatrix<f64, 3, 6>;

/// One segment of a source line, in the stretched space.
#[derive(Debug, Clone)]
struct Segment {
    /// Its ends.
    a: Vector3<f64>,
    b: Vector3<f64>,
    /// Its middle in the geometry's own space, relative to the moment reference point.
    arm: Vector3<f64>,
    /// $\Delta A$.
    area_change: f64,
    /// Unit axis.
    axis: Vector3<f64>,
    core2: f64,
    /// The stretched onset at the segment per unit freestream and rotation.
    onset: Influence,
    /// The source strength Q and the doublet moment μ per unit freestream and rotation.
    source_per_onset: SMatrix<f64, 1, 6>,
    doublet_per_onset: Influence,
}

/// The bodies of a model: their segments, and which segments make each body.
#[derive(Debug, Clone)]
pub(crate) struct Bodies {
    segments: Vec<Segment>,
    ranges: Vec<std::ops::Range<usize>>,
    stretch: Stretch,
}

impl Bodies {
    /// The source lines of `bodies` about the moment reference point `reference`, in the lattice's
    /// Prandtl–Glauert space.
    pub(crate) fn new(bodies: &[SlenderBody], reference: Vector3<f64>, stretch: Stretch) -> Self {
        let mut segments = Vec::new();
        let mut ranges = Vec::with_capacity(bodies.len());
        for body in bodies {
            let start = segments.len();
            for (p, r) in body.nodes.windows(2).zip(body.radii.windows(2)) {
                let (a, b) = (stretch.apply(&p[0]), stretch.apply(&p[1]));
                let length = (b - a).norm();
                let (r1, r2) = (r[0] * r[0], r[1] * r[1]);
                let axis = if length > 0.0 { (b - a) / length } else { Vector3::zeros() };
                let onset = onset_map(0.5 * (p[0] + p[1]) - reference, stretch);
                let (area_change, doublet_scale) = (PI * (r2 - r1), 2.0 * 0.5 * PI * (r1 + r2) * length);
                let normal = Matrix3::identity() - axis * axis.transpose();
                segments.push(Segment {
                    a,
                    b,
                    source_per_onset: area_change * axis.transpose() * onset,
                    doublet_per_onset: -doublet_scale * normal * onset,
                    arm: 0.5 * (p[0] + p[1]) - reference,
                    area_change,
                    axis,
                    core2: CORE_OVER_RADIUS.powi(2) * 0.5 * (r1 + r2),
                    onset,
                });
            }
            ranges.push(start..segments.len());
        }
        Self { segments, ranges, stretch }
    }

    /// Whether the bodies are symmetric about y = 0: each one on the plane, or with its image
    /// among them.
    pub(crate) fn is_symmetric(&self) -> bool {
        let close = |a: &Segment, b: &Segment| {
            let r = |v: Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
            let tol = 1e-9 * (1.0 + a.a.norm() + a.b.norm());
            (r(a.a) - b.a).norm() < tol && (r(a.b) - b.b).norm() < tol && (a.area_change - b.area_change).abs() < tol
        };
        self.ranges.iter().all(|ra| {
            self.ranges.iter().any(|rb| {
                ra.len() == rb.len()
                    && self.segments[ra.clone()].iter().zip(&self.segments[rb.clone()]).all(|(a, b)| close(a, b))
            })
        })
    }

    /// Whether there is any segment.
    pub(crate) fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// The velocity of every body at `point` per unit freestream and rotation.
    pub(crate) fn influence(&self, point: &Vector3<f64>) -> Influence {
        let x = self.stretch.apply(point);
        let mut total = Influence::zeros();
        for s in &self.segments {
            let (source, doublet) = line_source_and_doublet(&x, &s.a, &s.b, s.core2);
            // The source's Q and the doublet's μ per unit freestream and rotation.
            total += source * s.source_per_onset + doublet * s.doublet_per_onset;
        }
        total.row_mut(0).scale_mut(self.stretch.0);
        total
    }

    /// Each body's force and moment (about the reference point) for the onset `motion` (V, ω), and
    /// their rates along `rates` (one (dV, dω) per variable): `[body][column]`, column 0 the loads.
    pub(crate) fn loads(&self, motion: &SMatrix<f64, 6, 1>, rates: &[SMatrix<f64, 6, 1>], rho: f64) -> Vec<Columns> {
        self.ranges
            .iter()
            .map(|range| {
                let mut out = vec![(Vector3::zeros(), Vector3::zeros()); 1 + rates.len()];
                for s in &self.segments[range.clone()] {
                    let map = s.onset;
                    let u = map * motion;
                    let (q, un) = (s.area_change * u.dot(&s.axis), u - s.axis * u.dot(&s.axis));
                    let mut add = |c: usize, f: Vector3<f64>| {
                        out[c].0 += f;
                        out[c].1 += s.arm.cross(&f);
                    };
                    add(0, rho * un * q);
                    for (c, rate) in rates.iter().enumerate() {
                        let du = map * rate;
                        let (dq, dun) = (s.area_change * du.dot(&s.axis), du - s.axis * du.dot(&s.axis));
                        add(c + 1, rho * (dun * q + un * dq));
                    }
                }
                out
            })
            .collect()
    }
}

/// The onset at a point `arm` from the reference point per unit freestream and rotation, in the
/// stretched space: $S[\\,I \mid [\mathbf r]_\times]$ with $\mathbf u = \mathbf V + \mathbf r\times\boldsymbol\omega$.
fn onset_map(arm: Vector3<f64>, stretch: Stretch) -> Influence {
    let mut m = Influence::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&arm.cross_matrix());
    m.row_mut(0).scale_mut(stretch.0);
    m
}

/// The velocity at `x` of a uniform source line from `a` to `b` of unit total strength (outflow
/// positive), and of a uniform doublet line of unit total moment along each axis (column j: the
/// moment along j, a source displaced along j over a sink), with a core of squared radius `core2`:
/// the closed forms of $\frac1{4\pi}\int_0^1 (\mathbf x - \mathbf p(t))\\,(|\mathbf x - \mathbf p|^2 + r_c^2)^{-3/2}\\,dt$ along
/// $\mathbf p(t) = \mathbf a + t(\mathbf b - \mathbf a)$, and of its derivative with respect to a shift of the line.
pub(crate) fn line_source_and_doublet(
    x: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    core2: f64,
) -> (Vector3<f64>, Matrix3<f64>) {
    let r1 = a - x;
    let d = b - a;
    let (aa, bb, cc) = (d.norm_squared(), r1.dot(&d), r1.norm_squared() + core2);
    let det = aa * cc - bb * bb;
    if !(det > 1e-300 * (1.0 + aa * cc)) {
        return (Vector3::zeros(), Matrix3::zeros());
    }
    // f(t) = |r1 + t d|² + rc²; G, H are the antiderivatives of f^(-3/2) and t f^(-3/2), and
    // their gradients with respect to r1 (a shift of the line) follow from ∂det = 2 aa r1 − 2 bb d
    // and ∂f(t) = 2 R(t), R(t) = r1 + t d. Each end once.
    let d_det = (2.0 * aa * r1 - 2.0 * bb * d) / det;
    let end = |t: f64| {
        let f = aa * t * t + 2.0 * bb * t + cc;
        let inv = 1.0 / (det * f.sqrt());
        let (g, h) = ((aa * t + bb) * inv, -(bb * t + cc) * inv);
        let spread = d_det + (r1 + t * d) / f;
        let d_g = d * inv - g * spread;
        let d_h = -(t * d + 2.0 * r1) * inv - h * spread;
        (g, h, d_g, d_h)
    };
    let ((g0, h0, dg0, dh0), (g1, h1, dg1, dh1)) = (end(0.0), end(1.0));
    let (j0, j1) = (g1 - g0, h1 - h0);
    let factor = -1.0 / (4.0 * PI);
    let source = factor * (r1 * j0 + d * j1);
    let (d_j0, d_j1) = (dg1 - dg0, dh1 - dh0);
    let doublet = factor * (Matrix3::identity() * j0 + r1 * d_j0.transpose() + d * d_j1.transpose());
    (source, doublet)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Far from a short segment the source is a point source and the doublet a point doublet.
    #[test]
    fn far_field_of_a_point_source_and_doublet() {
        let (a, b) = (Vector3::new(-0.01, 0.0, 0.0), Vector3::new(0.01, 0.0, 0.0));
        let x = Vector3::new(1.0, 2.0, -1.5);
        let (source, doublet) = line_source_and_doublet(&x, &a, &b, 0.0);
        let r = x;
        let point = r / (4.0 * PI * r.norm().powi(3));
        assert_relative_eq!(source, point, max_relative = 1e-4);
        // A point doublet of moment m (source on its + side): v = (3 (m·r̂) r̂ − m)/(4π r³).
        for j in 0..3 {
            let m = Vector3::ith(j, 1.0);
            let rh = r.normalize();
            let exact = (3.0 * m.dot(&rh) * rh - m) / (4.0 * PI * r.norm().powi(3));
            assert_relative_eq!(doublet.column(j).into_owned(), exact, max_relative = 1e-3, epsilon = 1e-9);
        }
    }

    /// The doublet columns are the source's rate with respect to a shift of the line (the
    /// closed forms against central differences), with and without a core.
    #[test]
    fn doublet_is_the_shifted_source() {
        let (a, b) = (Vector3::new(0.0, 0.1, 0.0), Vector3::new(1.5, 0.0, 0.2));
        let x = Vector3::new(0.7, 0.4, -0.3);
        for core2 in [0.0, 0.05] {
            let (_, doublet) = line_source_and_doublet(&x, &a, &b, core2);
            for j in 0..3 {
                let e = Vector3::ith(j, 1e-6);
                let plus = line_source_and_doublet(&x, &(a + e), &(b + e), core2).0;
                let minus = line_source_and_doublet(&x, &(a - e), &(b - e), core2).0;
                let numeric = (plus - minus) / 2e-6;
                assert_relative_eq!(doublet.column(j).into_owned(), numeric, max_relative = 1e-6, epsilon = 1e-9);
            }
        }
    }

    /// Slender-body theory's cross-flow: on a long cylinder (no core) the doublet line cancels
    /// the normal velocity at the surface of the mid-section, all round, to 0.5 %.
    #[test]
    fn a_long_cylinder_has_no_flow_through_its_side() {
        let radius = 0.1;
        let nodes: Vec<Vector3<f64>> = (0..=400).map(|i| Vector3::new(f64::from(i) * 0.1 - 20.0, 0.0, 0.0)).collect();
        let body = SlenderBody { name: "cylinder".into(), radii: vec![radius; nodes.len()], nodes };
        let mut bodies = Bodies::new(&[body], Vector3::zeros(), Stretch(1.0));
        for s in &mut bodies.segments {
            s.core2 = 0.0;
        }
        let freestream = Vector3::new(1.0, 0.0, 0.3);
        let motion =
            SMatrix::<f64, 6, 1>::from_column_slice(&[freestream.x, freestream.y, freestream.z, 0.0, 0.0, 0.0]);
        for k in 0..8 {
            let theta = f64::from(k) * PI / 4.0 + 0.1;
            let normal = Vector3::new(0.0, theta.cos(), theta.sin());
            let point = Vector3::new(0.05, 0.0, 0.0) + radius * normal;
            let v = freestream + bodies.influence(&point) * motion;
            assert!(v.dot(&normal).abs() < 0.005 * 0.3, "θ = {theta}: v·n = {}", v.dot(&normal));
        }
    }
}
