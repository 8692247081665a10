//! Closed surface meshes of thick wings: quadrilaterals over the upper and lower surfaces, tip caps
//! and (for an open trailing edge) base panels, all with outward normals; the trailing-edge
//! upper/lower panel pairs; and flat wake panels behind the trailing edge.

use crate::error::{GeometryError, Result};
use crate::lattice::{mark_controls, ControlGroup};
use crate::surface::{chain_stations, station_curves, LiftingSurface};
use nalgebra::Vector3;
use std::collections::HashMap;

/// What part of the surface a panel covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelKind {
    /// A panel of the wrapped surface grid: `around` counts from the upper trailing edge over the
    /// leading edge to the lower trailing edge, `span` along the chain.
    Surface {
        /// Index of the grid in [`SurfaceMesh::grids`].
        grid: usize,
        /// Position around the section.
        around: usize,
        /// Spanwise strip.
        span: usize,
    },
    /// A panel closing a blunt (open) trailing edge.
    Base,
    /// A panel closing a tip (a triangle at the leading edge, and at a closed trailing edge).
    Tip,
}

/// A quadrilateral of the closed mesh (a triangle repeats a vertex).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshPanel {
    /// Vertex indices into [`SurfaceMesh::vertices`], counter-clockwise seen from outside.
    pub vertices: [usize; 4],
    /// Centroid (mean of the distinct corners).
    pub centroid: Vector3<f64>,
    /// Outward unit normal.
    pub normal: Vector3<f64>,
    /// Area, m².
    pub area: f64,
    /// Index of the lifting surface.
    pub surface: usize,
    /// Which part of the surface.
    pub kind: PanelKind,
}

/// A wrapped grid of surface panels: panel `(around, span)` is `first + span * around_count + around`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PanelGrid {
    /// Index of the lifting surface.
    pub surface: usize,
    /// First panel.
    pub first: usize,
    /// Panels around a section (the base panel included when the trailing edge is open).
    pub around: usize,
    /// Spanwise strips.
    pub span: usize,
    /// Whether the trailing edge is closed (the grid's ring is then closed through it).
    pub closed_trailing_edge: bool,
    /// Whether the `around` direction is periodic for differencing (a body of revolution); a wing's
    /// is not: the doublet strength jumps across its trailing edge.
    pub wraps: bool,
}

impl PanelGrid {
    /// The panel at `(around, span)`.
    pub fn panel(&self, around: usize, span: usize) -> usize {
        self.first + span * self.around + around
    }
}

/// A flat wake panel behind one strip, carrying the difference of the strip's trailing-edge panels.
#[derive(Debug, Clone, PartialEq)]
pub struct WakePanel {
    /// Corners: trailing edge at the strip's first and second station, then far downstream.
    pub corners: [Vector3<f64>; 4],
    /// The upper trailing-edge panel.
    pub upper: usize,
    /// The lower trailing-edge panel.
    pub lower: usize,
}

/// Where a mesh's closed surfaces meet each other or a wake ([`SurfaceMesh::conflicts`]); the
/// panel method needs both lists empty.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshConflicts {
    /// Pairs of surfaces (by index, the lower first) whose closed meshes overlap or share a face:
    /// a panel's centroid, moved a hair outward, lies inside the other surface (two surfaces
    /// meeting at a fold, a fin standing inside a tail).
    pub overlaps: Vec<(usize, usize)>,
    /// Pairs (surface whose wake, surface it passes through) where a wake panel, thickened by half
    /// its width either side, runs through another closed surface. A flat doublet wake through a
    /// body whose interior potential the panel method holds constant makes that condition
    /// impossible to meet, and the solution spikes with the shape there.
    pub wake_crossings: Vec<(usize, usize)>,
}

/// A closed surface mesh with its wake.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SurfaceMesh {
    /// Shared vertices.
    pub vertices: Vec<Vector3<f64>>,
    /// Panels.
    pub panels: Vec<MeshPanel>,
    /// The wrapped grids of surface panels.
    pub grids: Vec<PanelGrid>,
    /// Wake panels.
    pub wake: Vec<WakePanel>,
    /// The surfaces' names, by index ([`MeshPanel::surface`]).
    pub surface_names: Vec<String>,
    /// The controls and the upper- and lower-surface panels they deflect (the same rule as the
    /// vortex lattice's: each panel by its share of chord behind the hinge), in order of first
    /// appearance.
    pub controls: Vec<ControlGroup>,
}

impl SurfaceMesh {
    /// Meshes every surface closed, with `chordwise` panels on each side, and a wake of length
    /// `wake_length` (m) along +x from every trailing edge of a surface that sheds one.
    pub fn closed(surfaces: &[LiftingSurface], wake_length: f64) -> Result<Self> {
        crate::error::positive("wake length", wake_length)?;
        crate::surface::check_panel_count(surfaces, 2)?;
        let mut mesh = SurfaceMesh::default();
        for (index, surface) in surfaces.iter().enumerate() {
            mesh.add_surface(index, surface, wake_length)?;
            mesh.surface_names.push(surface.wing.name.clone());
        }
        Ok(mesh)
    }

    /// Where the closed surfaces conflict with each other or with a wake ([`MeshConflicts`]),
    /// each surface's panels triangulated once for both tests.
    pub fn conflicts(&self) -> MeshConflicts {
        let bodies = crate::crossing::Bodies::of(self);
        MeshConflicts { overlaps: self.overlaps(&bodies), wake_crossings: self.wake_crossings(&bodies) }
    }

    fn wake_crossings(&self, bodies: &crate::crossing::Bodies) -> Vec<(usize, usize)> {
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        for w in &self.wake {
            let own = self.panels[w.upper].surface;
            let [p, q, _, far] = w.corners;
            let (length, x) = ((far - p).norm(), (far - p).normalize());
            // The sheet thickened by half its strip's width either side: a sheet that close to a
            // skin puts its edges' vortex lines beside the skin's control points.
            let h = 0.5 * (q - p).norm() * (q - p).cross(&x).normalize();
            let lines =
                [0.0, 0.25, 0.5, 0.75, 1.0].into_iter().flat_map(|f| [-1.0, 0.0, 1.0].map(|k| p + (q - p) * f + h * k));
            for start in lines {
                for (body, stretch) in bodies.inside_along(start, x, own) {
                    if stretch[0] < length && !pairs.contains(&(own, body)) {
                        pairs.push((own, body));
                    }
                }
            }
        }
        pairs
    }

    fn overlaps(&self, bodies: &crate::crossing::Bodies) -> Vec<(usize, usize)> {
        let size = self.vertices.iter().fold(0.0f64, |m, v| m.max(v.amax())).max(1e-12);
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        for panel in &self.panels {
            let point = panel.centroid + panel.normal * (1e-7 * size);
            if let Some(other) = bodies.containing(point, panel.surface) {
                let pair = (panel.surface.min(other), panel.surface.max(other));
                if !pairs.contains(&pair) {
                    pairs.push(pair);
                }
            }
        }
        pairs
    }

    fn add_surface(&mut self, index: usize, surface: &LiftingSurface, wake_length: f64) -> Result<()> {
        let xi = surface.chord_stations()?;
        let n = surface.chordwise;
        // A joined chain runs over the left half's segments, then the right's: each half's own
        // controls (the left's with their duplicate sign) act on its segments.
        let halves = surface.wing.halves();
        let joined = halves.len() == 2 && surface.wing.chains().len() == 1;
        let left_segments = halves.last().map_or(0, |h| h.sections.len().saturating_sub(1));
        for (chain, stations) in chain_stations(surface, true)? {
            if let Some(thin) = chain.sections.iter().find(|s| s.airfoil.max_thickness() <= 1e-9) {
                return Err(GeometryError::ZeroThickness { name: thin.airfoil.name() });
            }
            let closed = chain.sections.iter().all(|s| {
                let (u, l) = (s.airfoil.upper(1.0), s.airfoil.lower(1.0));
                (u[0] - l[0]).hypot(u[1] - l[1]) <= 1e-9
            });
            // Ring order: upper trailing edge, over the leading edge, to the lower trailing edge.
            let around_points = 2 * n + 1;
            let rings = station_curves(&chain, &stations, around_points, |s, a| {
                if a <= n {
                    s.airfoil.upper(xi[n - a])
                } else {
                    s.airfoil.lower(xi[a - n])
                }
            });
            let ring_len = if closed { 2 * n } else { 2 * n + 1 };
            let base = self.vertices.len();
            for ring in &rings {
                self.vertices.extend_from_slice(&ring[..ring_len]);
            }
            let v = |j: usize, a: usize| base + j * ring_len + a % ring_len;
            let grid = PanelGrid {
                surface: index,
                first: self.panels.len(),
                around: ring_len,
                span: rings.len() - 1,
                closed_trailing_edge: closed,
                wraps: false,
            };
            let grid_index = self.grids.len();
            for j in 0..grid.span {
                for a in 0..ring_len {
                    let kind = if a == 2 * n {
                        PanelKind::Base
                    } else {
                        PanelKind::Surface { grid: grid_index, around: a, span: j }
                    };
                    self.push(index, [v(j, a), v(j + 1, a), v(j + 1, a + 1), v(j, a + 1)], kind, &surface.wing.name)?;
                }
                // The strip's upper panels run from the trailing edge forward, its lower ones aft.
                let segment = stations[j + 1].0;
                let eta0 = if stations[j].0 == segment { stations[j].1 } else { 0.0 };
                let first = grid.first + j * ring_len;
                let intervals = (0..2 * n).map(|a| match a < n {
                    true => (first + a, xi[n - a - 1], xi[n - a]),
                    false => (first + a, xi[a - n], xi[a - n + 1]),
                });
                let (half, k) = match joined {
                    true if segment < left_segments => (&halves[1], segment),
                    true => (&halves[0], segment - left_segments),
                    false => (&chain, segment),
                };
                mark_controls(&mut self.controls, half, k, 0.5 * (eta0 + stations[j + 1].1), intervals);
            }
            // Tip caps: upper point of station i is ring index n − i, lower point n + i.
            let last = grid.span;
            for i in 0..n {
                let (u0, u1, l1, l0) = (n - i, n - i - 1, n + i + 1, n + i);
                self.push(
                    index,
                    [v(last, u0), v(last, u1), v(last, l1), v(last, l0)],
                    PanelKind::Tip,
                    &surface.wing.name,
                )?;
                self.push(index, [v(0, l0), v(0, l1), v(0, u1), v(0, u0)], PanelKind::Tip, &surface.wing.name)?;
            }
            if surface.wake {
                for j in 0..grid.span {
                    let te = |j: usize| 0.5 * (self.vertices[v(j, 0)] + self.vertices[v(j, 2 * n)]);
                    let (p, q) = (te(j), te(j + 1));
                    let far = Vector3::x() * wake_length;
                    self.wake.push(WakePanel {
                        corners: [p, q, q + far, p + far],
                        upper: grid.panel(0, j),
                        lower: grid.panel(2 * n - 1, j),
                    });
                }
            }
            self.grids.push(grid);
        }
        Ok(())
    }

    fn push(&mut self, surface: usize, vertices: [usize; 4], kind: PanelKind, name: &str) -> Result<()> {
        let p = vertices.map(|i| self.vertices[i]);
        let cross = 0.5 * (p[2] - p[0]).cross(&(p[3] - p[1]));
        let area = cross.norm();
        let scale = (p[2] - p[0]).norm_squared().max((p[3] - p[1]).norm_squared());
        if area.is_nan() || area <= 1e-12 * scale {
            return Err(GeometryError::DegeneratePanel { surface: name.to_string(), panel: self.panels.len(), area });
        }
        let mut distinct: Vec<usize> = vertices.to_vec();
        distinct.dedup();
        if distinct.len() > 1 && distinct[0] == distinct[distinct.len() - 1] {
            distinct.pop();
        }
        let centroid = distinct.iter().map(|&i| self.vertices[i]).sum::<Vector3<f64>>() / distinct.len() as f64;
        self.panels.push(MeshPanel { vertices, centroid, normal: cross / area, area, surface, kind });
        Ok(())
    }

    /// A sphere of `radius` centred at the origin: `rings` bands of latitude (the first and last of
    /// triangles at the poles) by `sectors` of longitude, outward normals, no wake. Its grid runs
    /// `around` in longitude (periodic) and `span` from pole to pole.
    pub fn sphere(radius: f64, rings: usize, sectors: usize) -> Result<Self> {
        crate::error::positive("radius", radius)?;
        if rings < 2 || sectors < 3 {
            return Err(GeometryError::TooFew {
                name: "sphere rings (2) and sectors (3)",
                min: 3,
                found: rings.min(sectors),
            });
        }
        let mut mesh = SurfaceMesh::default();
        // Vertex rows from the north pole (θ = 0) to the south pole (θ = π); the poles once.
        let pi = std::f64::consts::PI;
        let vertex = |i: usize, k: usize| -> usize {
            match i {
                0 => 0,
                _ if i == rings => 1 + (rings - 1) * sectors,
                _ => 1 + (i - 1) * sectors + k % sectors,
            }
        };
        mesh.vertices.push(Vector3::new(0.0, 0.0, radius));
        for i in 1..rings {
            let theta = pi * i as f64 / rings as f64;
            for k in 0..sectors {
                let phi = 2.0 * pi * k as f64 / sectors as f64;
                mesh.vertices
                    .push(radius * Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()));
            }
        }
        mesh.vertices.push(Vector3::new(0.0, 0.0, -radius));
        let grid =
            PanelGrid { surface: 0, first: 0, around: sectors, span: rings, closed_trailing_edge: true, wraps: true };
        for i in 0..rings {
            for k in 0..sectors {
                // Counter-clockwise seen from outside: down the meridian, then east.
                let quad = [vertex(i, k), vertex(i + 1, k), vertex(i + 1, k + 1), vertex(i, k + 1)];
                mesh.push(0, quad, PanelKind::Surface { grid: 0, around: k, span: i }, "sphere")?;
            }
        }
        mesh.grids.push(grid);
        Ok(mesh)
    }

    /// The corner points of a panel.
    pub fn corners(&self, panel: usize) -> [Vector3<f64>; 4] {
        self.panels[panel].vertices.map(|i| self.vertices[i])
    }

    /// $\sum_k \mathbf n_k\\,\Delta S_k$: zero for a closed surface.
    pub fn vector_area(&self) -> Vector3<f64> {
        self.panels.iter().map(|p| p.normal * p.area).sum()
    }

    /// Enclosed volume, exact for the mesh split into triangles (positive for outward normals).
    pub fn volume(&self) -> f64 {
        self.panels
            .iter()
            .map(|panel| {
                let p = panel.vertices.map(|i| self.vertices[i]);
                (p[0].dot(&p[1].cross(&p[2])) + p[0].dot(&p[2].cross(&p[3]))) / 6.0
            })
            .sum()
    }

    /// True when every edge is shared by exactly two panels, traversed in opposite directions.
    pub fn is_watertight(&self) -> bool {
        let mut edges: HashMap<(usize, usize), i32> = HashMap::new();
        for panel in &self.panels {
            for k in 0..4 {
                let (a, b) = (panel.vertices[k], panel.vertices[(k + 1) % 4]);
                if a != b {
                    *edges.entry((a, b)).or_insert(0) += 1;
                }
            }
        }
        edges.iter().all(|(&(a, b), &count)| count == 1 && edges.get(&(b, a)) == Some(&1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::morph::MorphParameters;
    use crate::naca::TrailingEdge;
    use crate::spacing::Spacing;
    use approx::assert_relative_eq;

    fn rectangular(thickness: f64, nc: usize, ns: usize) -> LiftingSurface {
        let p = MorphParameters::rectangular(2.0, 1.0, thickness);
        LiftingSurface::new(p.wing("wing").unwrap(), nc, ns, Spacing::Cosine)
    }

    /// A flap with duplicate sign −1 (an aileron) marks the upper and lower panels aft of its
    /// hinge on both halves, with opposite gains, and nothing else; the same chord shares as the
    /// lattice.
    #[test]
    fn controls_mark_both_sides_of_the_chord_aft_of_the_hinge() {
        use crate::wing::{Layout, Section, SectionControl, Wing};
        let mut s = rectangular(0.12, 8, 6);
        let control =
            SectionControl { name: "aileron".into(), gain: 1.0, hinge: 0.7, axis: None, duplicate_sign: -1.0 };
        let sections: Vec<Section> =
            s.wing.sections().iter().map(|x| x.clone().with_control(control.clone())).collect();
        s.wing = Wing::new("wing", sections, Layout::Mirrored).unwrap();
        let mesh = SurfaceMesh::closed(std::slice::from_ref(&s), 20.0).unwrap();
        let group = &mesh.controls[0];
        assert_eq!(group.name, "aileron");
        let xi = s.chord_stations().unwrap();
        // Panels whose chord lies wholly or partly behind 0.7, upper and lower, on every strip.
        let aft = xi.windows(2).filter(|w| w[1] > 0.7).count();
        assert_eq!(group.panels.len(), 2 * aft * 2 * 6);
        for c in &group.panels {
            let p = &mesh.panels[c.panel];
            assert!(matches!(p.kind, PanelKind::Surface { .. }));
            assert!(p.centroid.x > 0.6, "{:?}", p.centroid);
            assert!(
                c.gain.abs() <= 1.0 + 1e-12 && c.gain.signum() == p.centroid.y.signum(),
                "{c:?} at {:?}",
                p.centroid
            );
            assert!(c.axis.y > 0.99);
        }
        let moment: f64 = group.panels.iter().map(|c| c.gain * mesh.panels[c.panel].area).sum();
        assert_relative_eq!(moment, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn closed_mesh_is_watertight_with_outward_normals() {
        let mesh = SurfaceMesh::closed(&[rectangular(0.12, 10, 6)], 20.0).unwrap();
        assert!(mesh.is_watertight());
        assert_relative_eq!(mesh.vector_area().norm(), 0.0, epsilon = 1e-12);
        assert!(mesh.volume() > 0.0);
        // An upper-surface panel points up, a lower one down.
        let g = mesh.grids[0];
        assert!(mesh.panels[g.panel(5, 3)].normal.z > 0.9);
        assert!(mesh.panels[g.panel(15, 3)].normal.z < -0.9);
        assert_eq!(mesh.wake.len(), 12);
    }

    #[test]
    fn volume_converges_to_the_section_area_integral() {
        // ∫ 2 y_t dx for the closed-TE coefficients: 10 t (0.2969·2/3 − 0.126/2 − 0.3516/3 + 0.2843/4 − 0.1036/5).
        let t = 0.12;
        let exact = 2.0 * 10.0 * t * (0.2969 * 2.0 / 3.0 - 0.126 / 2.0 - 0.3516 / 3.0 + 0.2843 / 4.0 - 0.1036 / 5.0);
        let errors: Vec<f64> = [8, 16, 32]
            .iter()
            .map(|&n| (SurfaceMesh::closed(&[rectangular(t, n, 4)], 10.0).unwrap().volume() - exact).abs())
            .collect();
        assert!(errors[1] < errors[0] && errors[2] < errors[1], "{errors:?}");
        assert!(errors[2] / exact < 2e-3, "{errors:?}");
    }

    #[test]
    fn open_trailing_edge_gets_base_panels() {
        let mut s = rectangular(0.12, 8, 4);
        let open = crate::naca::Naca4::parse("0012").unwrap().with_trailing_edge(TrailingEdge::Open);
        let sections =
            s.wing.sections().iter().map(|x| crate::wing::Section { airfoil: open.into(), ..x.clone() }).collect();
        s.wing = crate::wing::Wing::new("wing", sections, crate::wing::Layout::Mirrored).unwrap();
        let mesh = SurfaceMesh::closed(&[s], 10.0).unwrap();
        assert!(mesh.is_watertight());
        assert!(mesh.panels.iter().any(|p| p.kind == PanelKind::Base));
        assert_relative_eq!(mesh.vector_area().norm(), 0.0, epsilon = 1e-12);
    }

    #[test]
    fn sphere_is_closed_with_the_right_volume() {
        let mesh = SurfaceMesh::sphere(1.0, 24, 48).unwrap();
        assert!(mesh.is_watertight());
        assert_relative_eq!(mesh.vector_area().norm(), 0.0, epsilon = 1e-12);
        assert_relative_eq!(mesh.volume(), 4.0 / 3.0 * std::f64::consts::PI, max_relative = 0.01);
        assert!(mesh.panels.iter().all(|p| p.normal.dot(&p.centroid) > 0.0));
    }

    #[test]
    fn zero_thickness_is_an_error() {
        assert!(matches!(
            SurfaceMesh::closed(&[rectangular(0.0, 8, 4)], 10.0),
            Err(GeometryError::ZeroThickness { .. })
        ));
    }
}
