//! The inviscid flow about a section: Hess and Smith's panel method (a constant source on each
//! panel, one vortex strength on all of them, the Kutta condition as equal speeds on the two
//! trailing-edge panels; Katz & Plotkin §11.3, Moran ch. 4), with a prescribed normal velocity on
//! each panel so that the boundary layer's displacement can be added as transpiration.
//!
//! The matrix does not depend on the angle of attack or the transpiration, so one factorisation
//! serves a whole polar and every coupling iteration.

use crate::error::{PanelError, Result};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// The panels of a closed section, chord 1, in Selig order (trailing edge, upper surface, leading
/// edge, lower surface, trailing edge), and the factorised influence of their singularities.
#[derive(Debug, Clone)]
pub struct Inviscid {
    /// Panel midpoints.
    pub mid: Vec<[f64; 2]>,
    /// Panel lengths.
    pub length: Vec<f64>,
    /// Unit tangents, in the panels' order (from the upper trailing edge round the nose).
    pub tangent: Vec<[f64; 2]>,
    /// Outward unit normals.
    pub normal: Vec<[f64; 2]>,
    /// Tangential velocity at each midpoint per unit of each right-hand side entry (the normal
    /// velocities to cancel, then the Kutta condition's): the influence of the unknowns times
    /// the inverse of the system, so that a solve is one product.
    response: DMatrix<f64>,
    /// Tangential velocity at each midpoint per unit of the free stream's x and y.
    free: DMatrix<f64>,
    /// The inverse of the system (unknowns per right-hand side entry).
    inverse: DMatrix<f64>,
    points: Vec<[f64; 2]>,
}

/// A straight wake from the trailing edge along the free stream, carrying known sources (the
/// wake layer's displacement), with their influence on the section and on itself.
#[derive(Debug, Clone)]
pub struct Wake {
    /// Panel midpoints.
    pub mid: Vec<[f64; 2]>,
    /// Distance of each midpoint from the trailing edge.
    pub distance: Vec<f64>,
    /// Normal velocity on each section panel per unit source on each wake panel.
    on_body_normal: DMatrix<f64>,
    /// Tangential velocity on each section panel per unit source on each wake panel.
    on_body_tangential: DMatrix<f64>,
    /// Velocity along the wake at each wake midpoint per unit of each right-hand side entry of
    /// the section's system.
    along_rhs: DMatrix<f64>,
    /// The same per unit of the wake's own sources, then of the free stream's x and y.
    along_own: DMatrix<f64>,
}

/// The surface flow at one angle of attack.
#[derive(Debug, Clone)]
pub struct SurfaceFlow {
    /// Tangential velocity at each midpoint along the panel's tangent, over the free stream's.
    pub tangential: Vec<f64>,
    /// Pressure coefficient at each midpoint.
    pub cp: Vec<f64>,
    /// Speed along the wake at each wake midpoint (empty without a wake).
    pub wake_speed: Vec<f64>,
    /// Lift, pressure drag and quarter-chord moment coefficients from the pressures (positive
    /// nose up).
    pub cl: f64,
    /// Pressure drag (zero in inviscid flow but for discretisation).
    pub cd_pressure: f64,
    /// Moment about the quarter chord, positive nose up.
    pub cm: f64,
}

/// Velocity at `p` induced by a unit source (`.0`) and a unit counter-clockwise vortex (`.1`)
/// spread evenly over the panel `a`–`b`; `own` gives the panel's own midpoint its exterior limit.
fn panel_velocity(p: [f64; 2], a: [f64; 2], b: [f64; 2], own: bool) -> ([f64; 2], [f64; 2]) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l = dx.hypot(dy);
    let (c, s) = (dx / l, dy / l);
    // Local frame: x' along the panel from a, y' to its left (the interior for Selig order).
    let (px, py) = (p[0] - a[0], p[1] - a[1]);
    let (x, y) = (px * c + py * s, -px * s + py * c);
    let (u, v) = if own {
        // The exterior limit (y' → 0⁻): half the source's outflow, and no tangential part at the
        // midpoint.
        (0.0, -0.5)
    } else {
        let (r1, r2) = (x.hypot(y), (x - l).hypot(y));
        let dtheta = (y).atan2(x - l) - y.atan2(x);
        // A point beyond the panel's ends in its own line has no jump to resolve.
        let dtheta = if dtheta > PI {
            dtheta - 2.0 * PI
        } else if dtheta < -PI {
            dtheta + 2.0 * PI
        } else {
            dtheta
        };
        ((r1 / r2).ln() / (2.0 * PI), dtheta / (2.0 * PI))
    };
    // Source (u, v) local; counter-clockwise vortex (−v, u) local.
    let global = |u: f64, v: f64| [u * c - v * s, u * s + v * c];
    (global(u, v), global(-v, u))
}

impl Inviscid {
    /// The panels between consecutive `points` (chord 1, Selig order, the first and last at the
    /// trailing edge) and the factorised system.
    pub fn new(points: &[[f64; 2]]) -> Result<Self> {
        let n = points.len().saturating_sub(1);
        let bad = |reason: &str| PanelError::Section(reason.to_string());
        if n < 8 {
            return Err(bad("a section needs at least 8 panels"));
        }
        let (mut mid, mut length, mut tangent, mut normal) = (vec![], vec![], vec![], vec![]);
        for w in points.windows(2) {
            let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
            let l = dx.hypot(dy);
            if !(l > 1e-12) || !l.is_finite() {
                return Err(bad("two consecutive points of the section coincide or are not finite"));
            }
            mid.push([0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])]);
            length.push(l);
            tangent.push([dx / l, dy / l]);
            normal.push([dy / l, -dx / l]);
        }
        // Unknowns: n sources and the vortex. Rows: the normal velocity at each midpoint, then the
        // Kutta condition. Two extra columns of `tangential` hold the free stream's x and y.
        let mut a = DMatrix::zeros(n + 1, n + 1);
        let mut tangential = DMatrix::zeros(n, n + 3);
        for i in 0..n {
            for j in 0..n {
                let (src, vor) = panel_velocity(mid[i], points[j], points[j + 1], i == j);
                let dot = |v: [f64; 2], d: [f64; 2]| v[0] * d[0] + v[1] * d[1];
                a[(i, j)] = dot(src, normal[i]);
                a[(i, n)] += dot(vor, normal[i]);
                tangential[(i, j)] = dot(src, tangent[i]);
                tangential[(i, n)] += dot(vor, tangent[i]);
            }
            tangential[(i, n + 1)] = tangent[i][0];
            tangential[(i, n + 2)] = tangent[i][1];
        }
        // Kutta: the tangential velocities of the first and last panels cancel (equal speeds
        // leaving the trailing edge, the panels running in opposite directions there).
        for j in 0..=n {
            a[(n, j)] = tangential[(0, j)] + tangential[(n - 1, j)];
        }
        let inverse = a.try_inverse().ok_or_else(|| bad("the section's panel system is singular"))?;
        let response = tangential.columns(0, n + 1) * &inverse;
        let free = tangential.columns(n + 1, 2).into_owned();
        Ok(Self { mid, length, tangent, normal, response, free, inverse, points: points.to_vec() })
    }

    /// A wake of `panels` panels over `length` chords from the trailing edge at the angle
    /// `direction` to the chord line, the first as long as the trailing-edge panels, growing
    /// geometrically.
    pub fn wake(&self, direction: f64, length: f64, panels: usize) -> Wake {
        let n = self.len();
        let (first, last) = (self.points[0], self.points[n]);
        let te = [0.5 * (first[0] + last[0]), 0.5 * (first[1] + last[1])];
        let d = [direction.cos(), direction.sin()];
        let start = 0.5 * (self.length[0] + self.length[n - 1]);
        // The growth ratio that fits `panels` panels of first length `start` into `length`.
        let total = |r: f64| {
            if (r - 1.0).abs() < 1e-12 {
                start * panels as f64
            } else {
                start * (r.powi(panels as i32) - 1.0) / (r - 1.0)
            }
        };
        let (mut lo, mut hi) = (1.0, 2.0);
        for _ in 0..60 {
            let r = 0.5 * (lo + hi);
            if total(r) < length {
                lo = r
            } else {
                hi = r
            }
        }
        let ratio = 0.5 * (lo + hi);
        let mut nodes = vec![0.0];
        let mut step = start;
        for _ in 0..panels {
            nodes.push(nodes.last().copied().unwrap_or(0.0) + step);
            step *= ratio;
        }
        let at = |xi: f64| [te[0] + xi * d[0], te[1] + xi * d[1]];
        let mid: Vec<[f64; 2]> = nodes.windows(2).map(|w| at(0.5 * (w[0] + w[1]))).collect();
        let distance: Vec<f64> = nodes.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let dot = |v: [f64; 2], e: [f64; 2]| v[0] * e[0] + v[1] * e[1];
        let (mut on_body_normal, mut on_body_tangential) = (DMatrix::zeros(n, panels), DMatrix::zeros(n, panels));
        for k in 0..panels {
            let (a, b) = (at(nodes[k]), at(nodes[k + 1]));
            for i in 0..n {
                let (src, _) = panel_velocity(self.mid[i], a, b, false);
                on_body_normal[(i, k)] = dot(src, self.normal[i]);
                on_body_tangential[(i, k)] = dot(src, self.tangent[i]);
            }
        }
        let mut along = DMatrix::zeros(panels, n + 1 + panels + 2);
        for (w, p) in mid.iter().enumerate() {
            for j in 0..n {
                let (src, vor) = panel_velocity(*p, self.points[j], self.points[j + 1], false);
                along[(w, j)] = dot(src, d);
                along[(w, n)] += dot(vor, d);
            }
            for k in 0..panels {
                // A source sheet's own midpoint: no velocity along it.
                if k != w {
                    let (src, _) = panel_velocity(*p, at(nodes[k]), at(nodes[k + 1]), false);
                    along[(w, n + 1 + k)] = dot(src, d);
                }
            }
            along[(w, n + 1 + panels)] = d[0];
            along[(w, n + 2 + panels)] = d[1];
        }
        let along_rhs = along.columns(0, n + 1) * &self.inverse;
        let along_own = along.columns(n + 1, panels + 2).into_owned();
        Wake { mid, distance, on_body_normal, on_body_tangential, along_rhs, along_own }
    }

    /// Panels.
    pub fn len(&self) -> usize {
        self.mid.len()
    }

    /// Whether there are no panels (never, for a built section).
    pub fn is_empty(&self) -> bool {
        self.mid.is_empty()
    }

    /// The surface flow at angle of attack `alpha` (rad) with the outward normal velocity
    /// `transpiration` on each panel (over the free stream's; empty for none).
    pub fn solve(&self, alpha: f64, transpiration: &[f64]) -> SurfaceFlow {
        self.solve_with_wake(alpha, transpiration, None)
    }

    /// [`Self::solve`] with the wake's sources `sources` on `wake` (over the free stream's).
    pub fn solve_with_wake(&self, alpha: f64, transpiration: &[f64], wake: Option<(&Wake, &[f64])>) -> SurfaceFlow {
        let n = self.len();
        let (fx, fy) = (alpha.cos(), alpha.sin());
        let wake_normal = wake.map(|(w, q)| &w.on_body_normal * DVector::from_column_slice(q));
        let wake_tangential = wake.map(|(w, q)| &w.on_body_tangential * DVector::from_column_slice(q));
        let mut rhs = DVector::zeros(n + 1);
        for i in 0..n {
            let free = fx * self.normal[i][0] + fy * self.normal[i][1];
            let induced = wake_normal.as_ref().map_or(0.0, |v| v[i]);
            rhs[i] = transpiration.get(i).copied().unwrap_or(0.0) - free - induced;
        }
        let induced = wake_tangential.as_ref().map_or(0.0, |v| v[0] + v[n - 1]);
        rhs[n] = -(fx * (self.tangent[0][0] + self.tangent[n - 1][0])
            + fy * (self.tangent[0][1] + self.tangent[n - 1][1]))
            - induced;
        let stream = nalgebra::Vector2::new(fx, fy);
        let mut vt = &self.response * &rhs + &self.free * stream;
        if let Some(t) = &wake_tangential {
            vt += t;
        }
        let wake_speed = wake.map_or_else(Vec::new, |(w, q)| {
            let mut own = DVector::zeros(q.len() + 2);
            own.rows_mut(0, q.len()).copy_from_slice(q);
            (own[q.len()], own[q.len() + 1]) = (fx, fy);
            (&w.along_rhs * &rhs + &w.along_own * own).iter().map(|v| v.abs()).collect()
        });
        let cp: Vec<f64> = vt.iter().map(|v| 1.0 - v * v).collect();
        let (mut force, mut moment) = ([0.0, 0.0], 0.0);
        for (((c, l), normal), mid) in cp.iter().zip(&self.length).zip(&self.normal).zip(&self.mid) {
            let f = [-c * l * normal[0], -c * l * normal[1]];
            force[0] += f[0];
            force[1] += f[1];
            // Counter-clockwise moment about the quarter chord; nose up is clockwise.
            moment += (mid[0] - 0.25) * f[1] - mid[1] * f[0];
        }
        SurfaceFlow {
            tangential: vt.iter().copied().collect(),
            cp,
            wake_speed,
            cl: -force[0] * fy + force[1] * fx,
            cd_pressure: force[0] * fx + force[1] * fy,
            cm: -moment,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use morph_geometry::{Airfoil, Naca4, Spacing};

    fn section(code: &str, n: usize) -> Inviscid {
        let airfoil = Airfoil::Naca4(Naca4::parse(code).unwrap());
        Inviscid::new(&airfoil.coordinates(n, Spacing::Cosine).unwrap()).unwrap()
    }

    /// A symmetric section at zero incidence carries no lift; its lift slope is the thin-airfoil
    /// 2π raised by thickness, about 2π(1 + 0.77 t/c) (Abbott & von Doenhoff's inviscid slope,
    /// within 2 %), and the quarter-chord moment of a symmetric section is nearly zero.
    #[test]
    fn symmetric_section_lift_slope() {
        let s = section("0012", 100);
        assert!(s.solve(0.0, &[]).cl.abs() < 1e-9);
        let a = 4f64.to_radians();
        let f = s.solve(a, &[]);
        let slope = f.cl / a;
        let expected = 2.0 * PI * (1.0 + 0.77 * 0.12);
        assert!((slope / expected - 1.0).abs() < 0.02, "{slope} against {expected}");
        assert!(f.cm.abs() < 0.01, "cm {}", f.cm);
        assert!(f.cd_pressure.abs() < 2e-3, "cd {}", f.cd_pressure);
    }

    /// Thin-airfoil theory: the zero-lift angle of the NACA 2412 is about −2.1° (Abbott & von
    /// Doenhoff give −2.0° measured), its quarter-chord moment about −0.053.
    #[test]
    fn cambered_section_zero_lift_and_moment() {
        let s = section("2412", 100);
        let (a, b) = (s.solve(0.0, &[]), s.solve(2f64.to_radians(), &[]));
        let zero_lift = -a.cl / ((b.cl - a.cl) / 2.0);
        assert!((zero_lift + 2.1).abs() < 0.3, "zero-lift angle {zero_lift}°");
        assert!((a.cm + 0.053).abs() < 0.01, "cm {}", a.cm);
    }
}
