//! Where a straight line enters and leaves the closed surfaces of a mesh: how a panel mesh finds a
//! wake sheet that passes through another surface, and surfaces that overlap.

use crate::mesh::SurfaceMesh;
use nalgebra::Vector3;

/// One surface's panels and the box around them.
struct Body {
    surface: usize,
    low: Vector3<f64>,
    high: Vector3<f64>,
    triangles: Vec<[Vector3<f64>; 3]>,
}

/// The closed surfaces of a mesh, each as triangles (a quadrilateral split along a diagonal), for
/// line crossings.
pub(crate) struct Bodies(Vec<Body>);

impl Bodies {
    /// Every surface of `mesh`.
    pub fn of(mesh: &SurfaceMesh) -> Self {
        let count = mesh.panels.iter().map(|p| p.surface + 1).max().unwrap_or(0);
        let bodies = (0..count)
            .map(|surface| {
                let mut triangles = Vec::new();
                let (mut low, mut high) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
                for p in mesh.panels.iter().filter(|p| p.surface == surface) {
                    let v = p.vertices.map(|i| mesh.vertices[i]);
                    for c in &v {
                        low = low.inf(c);
                        high = high.sup(c);
                    }
                    for t in [[v[0], v[1], v[2]], [v[0], v[2], v[3]]] {
                        // A triangle-shaped quadrilateral repeats a vertex: skip its empty half.
                        if (t[1] - t[0]).cross(&(t[2] - t[0])).norm_squared() > 0.0 {
                            triangles.push(t);
                        }
                    }
                }
                Body { surface, low, high, triangles }
            })
            .collect();
        Self(bodies)
    }

    /// The stretches `[enter, leave]` of the line `start + t·direction`, `t > 0`, that lie inside
    /// each surface other than `own`, with the surface, in order of `t`; the start is taken to be
    /// outside every surface (a wake leaving a trailing edge).
    pub fn inside_along(&self, start: Vector3<f64>, direction: Vector3<f64>, own: usize) -> Vec<(usize, [f64; 2])> {
        let mut stretches: Vec<(usize, [f64; 2])> = Vec::new();
        for body in self.0.iter().filter(|b| b.surface != own) {
            // A line along a coordinate axis misses a box it runs beside.
            let misses = (0..3).any(|k| direction[k] == 0.0 && (start[k] < body.low[k] || start[k] > body.high[k]));
            if !misses {
                stretches.extend(body.stretches(start, direction).into_iter().map(|s| (body.surface, s)));
            }
        }
        stretches.sort_by(|a, b| a.1[0].total_cmp(&b.1[0]));
        stretches
    }

    /// The surface other than `own` that `point` lies inside, if any (the crossings of a ray along
    /// +x from it counted).
    pub fn containing(&self, point: Vector3<f64>, own: usize) -> Option<usize> {
        self.0.iter().filter(|b| b.surface != own).find_map(|b| {
            let inside_box = (0..3).all(|k| point[k] >= b.low[k] && point[k] <= b.high[k]);
            (inside_box && b.crossings(point, Vector3::x()).len() % 2 == 1).then_some(b.surface)
        })
    }
}

impl Body {
    /// Every crossing of `start + t·direction`, `t > 0`, in order, with whether it enters there
    /// (against the outward normal); a line through a shared edge or vertex counted once.
    fn crossings(&self, start: Vector3<f64>, direction: Vector3<f64>) -> Vec<(f64, bool)> {
        let mut hits: Vec<(f64, bool)> =
            self.triangles.iter().filter_map(|t| crossing(t, start, direction)).filter(|h| h.0 > 0.0).collect();
        // At equal distances an entry sorts first: a line grazing an edge enters and leaves there.
        hits.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        let scale = (self.high - self.low).norm().max(f64::MIN_POSITIVE) / direction.norm();
        hits.dedup_by(|b, a| (b.0 - a.0).abs() <= 1e-9 * scale && b.1 == a.1);
        hits
    }

    /// The stretches of `start + t·direction` inside this closed surface, for `t > 0`, from a
    /// start outside it.
    fn stretches(&self, start: Vector3<f64>, direction: Vector3<f64>) -> Vec<[f64; 2]> {
        let mut inside_from = None;
        let mut out = Vec::new();
        for (t, enters) in self.crossings(start, direction) {
            match (inside_from, enters) {
                (None, true) => inside_from = Some(t),
                (Some(from), false) => {
                    if t > from {
                        out.push([from, t]);
                    }
                    inside_from = None;
                }
                _ => {}
            }
        }
        out
    }
}

/// Where `start + t·direction` crosses triangle `t` (Möller–Trumbore), with whether it enters the
/// surface there (the triangle's corners counter-clockwise seen from outside).
fn crossing(t: &[Vector3<f64>; 3], start: Vector3<f64>, direction: Vector3<f64>) -> Option<(f64, bool)> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = direction.cross(&e2);
    let det = e1.dot(&p);
    if det.abs() <= 1e-14 * e1.norm() * e2.norm() * direction.norm() {
        return None;
    }
    let s = start - t[0];
    let u = s.dot(&p) / det;
    let q = s.cross(&e1);
    let v = direction.dot(&q) / det;
    // Edges count as part of the triangle so that a line through one is not missed by both sides.
    let edge = 1e-12;
    if u < -edge || v < -edge || u + v > 1.0 + edge {
        return None;
    }
    let along = e2.dot(&q) / det;
    // det = −direction·(e1 × e2): positive where the line runs against the outward normal.
    Some((along, det > 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::airfoil::Airfoil;
    use crate::mesh::SurfaceMesh;
    use crate::morph::MorphParameters;
    use crate::spacing::Spacing;
    use crate::surface::LiftingSurface;
    use crate::wing::{Layout, Section, Wing};
    use approx::assert_relative_eq;

    fn wing_at(z: f64) -> LiftingSurface {
        let airfoil = Airfoil::Naca4(MorphParameters::rectangular(2.0, 0.5, 0.12).section().unwrap());
        let section = |y: f64| Section::new(Vector3::new(1.0, y, z), 0.5, 0.0, airfoil.clone()).unwrap();
        let wing = Wing::new("w", vec![section(0.0), section(1.0)], Layout::Mirrored).unwrap();
        LiftingSurface::new(wing, 8, 4, Spacing::Cosine)
    }

    #[test]
    fn a_line_through_a_wing_is_inside_over_its_thickness_or_chord() {
        let mesh = SurfaceMesh::closed(&[wing_at(0.0)], 10.0).unwrap();
        let bodies = Bodies::of(&mesh);
        // Along the chord line at mid-semispan: the whole chord.
        let chord = bodies.inside_along(Vector3::new(0.0, 0.5, 0.0), Vector3::x(), 99);
        assert_eq!(chord.len(), 1);
        assert_eq!(chord[0].0, 0);
        assert_relative_eq!(chord[0].1[0], 1.0, epsilon = 1e-9);
        assert_relative_eq!(chord[0].1[1], 1.5, epsilon = 1e-9);
        // Up through the section's thickest point (30 % chord of a NACA 0012): 12 % of the chord,
        // within the panels' chordwise resolution.
        let up = bodies.inside_along(Vector3::new(1.15, 0.5, -1.0), Vector3::z(), 99);
        assert_eq!(up.len(), 1);
        assert_relative_eq!(up[0].1[1] - up[0].1[0], 0.06, epsilon = 2e-3);
        // Its own surface is not counted, nor a line that passes beside it.
        assert!(bodies.inside_along(Vector3::new(0.0, 0.5, 0.0), Vector3::x(), 0).is_empty());
        assert!(bodies.inside_along(Vector3::new(0.0, 1.5, 0.0), Vector3::x(), 99).is_empty());
        assert!(bodies.inside_along(Vector3::new(0.0, 0.5, 0.2), Vector3::x(), 99).is_empty());
        assert_eq!(bodies.containing(Vector3::new(1.2, 0.3, 0.0), 99), Some(0));
        assert_eq!(bodies.containing(Vector3::new(1.2, 0.3, 0.1), 99), None);
    }
}
