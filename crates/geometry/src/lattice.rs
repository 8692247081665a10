//! The vortex lattice of an aircraft, in one of two placements ([`VortexPlacement`]):
//!
//! - **AVL's** ([`VortexPlacement::Avl`], the default, of [`Lattice::new`] and
//!   [`crate::AvlGeometry::lattice`]; it converges much faster under refinement): panels on the
//!   chord surface between the sections' leading edges, bound vortices and control points at AVL's
//!   chordwise fractions, strips bounded by the even points of AVL's spanwise spacing with control
//!   stations on the odd points, incidence and camber as a tilt of the control points' normals, and
//!   control surfaces acting on the share of each element's chord behind the hinge.
//! - **Mean surface** ([`VortexPlacement::MeanSurface`], by [`Lattice::with_placement`]): panels on
//!   the twisted, cambered mean surface, each with its bound segment on its quarter-chord line and
//!   its control point at three quarters of its chord, midway across its strip.

use crate::error::{GeometryError, Result};
use crate::polar::StripPolar;
use crate::surface::{chain_stations, lerp, station_curves, LiftingSurface};
use crate::wing::{Chain, SectionFrame};
use nalgebra::Vector3;
use std::ops::Range;

/// One panel of the lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticePanel {
    /// Corners: leading edge at the strip's first and second station, trailing edge at the
    /// second and first station.
    pub corners: [Vector3<f64>; 4],
    /// Bound segment along the panel's quarter-chord line, from the first station to the second.
    pub bound: [Vector3<f64>; 2],
    /// Control point, where the flow is made tangent to the surface.
    pub control_point: Vector3<f64>,
    /// The point of the bound segment where its force acts and the flow is evaluated (the bound
    /// segment's point at its strip's control station).
    pub force_point: Vector3<f64>,
    /// Unit normal (upward on a wing).
    pub normal: Vector3<f64>,
    /// Area, m².
    pub area: f64,
    /// Index of the surface in [`Lattice::surfaces`].
    pub surface: usize,
    /// Index of the strip in [`Lattice::strips`].
    pub strip: usize,
    /// Chordwise row, 0 at the leading edge.
    pub row: usize,
    /// The panel's mirror image across y = 0 when its surface is mirrored.
    pub mirror: Option<usize>,
}

/// A spanwise strip of panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Strip {
    /// Index of the surface.
    pub surface: usize,
    /// Its panels, leading edge first.
    pub panels: Range<usize>,
    /// Leading-edge point at the strip's control station.
    pub leading_edge: Vector3<f64>,
    /// Chord at the control station, m.
    pub chord: f64,
    /// Width in the y–z plane, m.
    pub width: f64,
    /// Fraction of the way across the strip, from its first edge, of its control station
    /// (½ on the mean surface; AVL's odd spanwise point otherwise).
    pub station: f64,
    /// The strip's drag polar, interpolated between its sections' ([`StripPolar::between`]).
    pub polar: Option<StripPolar>,
}

/// Where a lattice puts its vortices and control points (see the [module documentation](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VortexPlacement {
    /// AVL's placement on the chord surface, with camber and incidence in the normals (the
    /// default: it converges with an observed order near 2.7 against the mean surface's 0.9).
    #[default]
    Avl,
    /// Quarter-chord vortices and three-quarter-chord control points on the mean surface.
    MeanSurface,
}

/// A surface's share of the lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeSurface {
    /// The surface's name.
    pub name: String,
    /// Its panels.
    pub panels: Range<usize>,
    /// Its strips.
    pub strips: Range<usize>,
    /// Whether it sheds a wake.
    pub wake: bool,
    /// Its component index.
    pub component: usize,
    /// Whether its loads count in the totals ([`LiftingSurface::load`]).
    pub load: bool,
    /// Whether it sees the freestream's angles and rates ([`LiftingSurface::freestream_angles`]).
    pub freestream_angles: bool,
}

/// A panel that a control deflects: rotating its normal by `gain · δ` about `axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlPanel {
    /// Panel index.
    pub panel: usize,
    /// Deflection per unit of the control variable.
    pub gain: f64,
    /// Unit hinge axis (right-hand rule: positive turns the trailing edge down on a wing).
    pub axis: Vector3<f64>,
}

/// A named control and the panels it deflects.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlGroup {
    /// The control's name.
    pub name: String,
    /// The panels it deflects.
    pub panels: Vec<ControlPanel>,
}

/// The vortex lattice of an aircraft.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Lattice {
    /// All panels, surface by surface, strip by strip, leading edge first.
    pub panels: Vec<LatticePanel>,
    /// All strips.
    pub strips: Vec<Strip>,
    /// The surfaces.
    pub surfaces: Vec<LatticeSurface>,
    /// The controls, in order of first appearance.
    pub controls: Vec<ControlGroup>,
}

impl Lattice {
    /// Panels every surface in AVL's placement ([`VortexPlacement::Avl`], the default).
    pub fn new(surfaces: &[LiftingSurface]) -> Result<Self> {
        Self::with_placement(surfaces, VortexPlacement::default())
    }

    /// Panels every surface with the given placement.
    pub fn with_placement(surfaces: &[LiftingSurface], placement: VortexPlacement) -> Result<Self> {
        crate::surface::check_panel_count(surfaces, 1)?;
        let mut lattice = Lattice::default();
        for (index, surface) in surfaces.iter().enumerate() {
            match placement {
                VortexPlacement::Avl => lattice.add_surface_avl(index, surface)?,
                VortexPlacement::MeanSurface => lattice.add_surface(index, surface)?,
            }
        }
        Ok(lattice)
    }

    /// The number of panels.
    pub fn len(&self) -> usize {
        self.panels.len()
    }

    /// True when there are no panels.
    pub fn is_empty(&self) -> bool {
        self.panels.is_empty()
    }

    /// Whether every panel has a mirror image (a panel in the plane of symmetry is its own), so
    /// that the lattice is symmetric about y = 0.
    pub fn is_symmetric(&self) -> bool {
        self.panels.iter().all(|p| p.mirror.is_some())
    }

    fn add_surface(&mut self, index: usize, surface: &LiftingSurface) -> Result<()> {
        let xi = surface.chord_stations()?;
        let nc = surface.chordwise;
        let first_panel = self.panels.len();
        let first_strip = self.strips.len();
        let mut half_ranges = Vec::new();
        for (chain, stations) in chain_stations(surface, false)? {
            let curves = station_curves(&chain, &stations, xi.len(), |s, i| [xi[i], s.airfoil.mean_line(xi[i])]);
            let half_start = self.strips.len();
            for j in 0..stations.len() - 1 {
                let segment = stations[j + 1].0;
                let eta0 = if stations[j].0 == segment { stations[j].1 } else { 0.0 };
                let eta_mid = 0.5 * (eta0 + stations[j + 1].1);
                let strip = self.strips.len();
                let panel0 = self.panels.len();
                for i in 0..nc {
                    let corners = [curves[j][i], curves[j + 1][i], curves[j + 1][i + 1], curves[j][i + 1]];
                    let panel = lattice_panel(corners, index, strip, i);
                    let number = panel0 + i - first_panel;
                    if panel.area.is_nan() || panel.area <= 1e-14 * (corners[0] - corners[3]).norm_squared().max(1e-30)
                    {
                        return Err(GeometryError::DegeneratePanel {
                            surface: surface.wing.name.clone(),
                            panel: number,
                            area: panel.area,
                        });
                    }
                    if is_self_intersecting(&panel) {
                        return Err(GeometryError::SelfIntersectingPanel {
                            surface: surface.wing.name.clone(),
                            panel: number,
                        });
                    }
                    self.panels.push(panel);
                }
                let (le, te) = (lerp(curves[j][0], curves[j + 1][0], 0.5), lerp(curves[j][nc], curves[j + 1][nc], 0.5));
                let d = curves[j + 1][0] - curves[j][0];
                self.strips.push(Strip {
                    surface: index,
                    panels: panel0..self.panels.len(),
                    leading_edge: le,
                    chord: (te - le).norm(),
                    width: d.y.hypot(d.z),
                    station: 0.5,
                    polar: StripPolar::between(
                        chain.sections[segment].polar.as_ref(),
                        chain.sections[segment + 1].polar.as_ref(),
                        eta_mid,
                    ),
                });
                let intervals = (0..nc).map(|i| (panel0 + i, xi[i], xi[i + 1]));
                mark_controls(&mut self.controls, &chain, segment, eta_mid, intervals);
            }
            half_ranges.push((half_start, self.strips.len(), chain.is_image));
        }
        self.pair_images(surface, first_panel, first_strip, &half_ranges);
        Ok(())
    }

    /// AVL's placement of one surface: each half's strips from [`crate::avl_placement`], the left
    /// half of a mirrored surface as the image of the right half.
    fn add_surface_avl(&mut self, index: usize, surface: &LiftingSurface) -> Result<()> {
        use crate::avl_placement::{mirrored, strips};
        let halves = surface.wing.halves();
        let right = strips(surface, &halves[0].sections, &surface.spanwise)?;
        let mut parts = vec![right];
        if surface.wing.is_mirrored() {
            let sign = |name: &str| {
                surface
                    .wing
                    .sections()
                    .iter()
                    .flat_map(|s| &s.controls)
                    .find(|c| c.name == name)
                    .map_or(1.0, |c| c.duplicate_sign)
            };
            let image = mirrored(&parts[0], sign);
            parts.push(image);
        } else if halves.len() == 2 {
            // The left half is given root to tip; its chain runs tip to root, so its spanwise
            // division is described from the tip.
            parts.push(strips(surface, &halves[1].sections, &surface.spanwise.reversed())?);
        }
        let (first_panel, first_strip) = (self.panels.len(), self.strips.len());
        let mut half_ranges = Vec::new();
        for (h, part) in parts.into_iter().enumerate() {
            let half_start = self.strips.len();
            for strip in part {
                let (number, panel0) = (self.strips.len(), self.panels.len());
                for mut panel in strip.panels {
                    (panel.surface, panel.strip) = (index, number);
                    if panel.area.is_nan() || panel.area <= 0.0 {
                        return Err(GeometryError::DegeneratePanel {
                            surface: surface.wing.name.clone(),
                            panel: self.panels.len() - first_panel,
                            area: panel.area,
                        });
                    }
                    self.panels.push(panel);
                }
                for (name, mut control) in strip.controls {
                    control.panel += panel0;
                    control_group(&mut self.controls, &name).panels.push(control);
                }
                self.strips.push(Strip {
                    surface: index,
                    panels: panel0..self.panels.len(),
                    leading_edge: strip.leading_edge,
                    chord: strip.chord,
                    width: strip.width,
                    station: strip.station,
                    polar: strip.polar,
                });
            }
            half_ranges.push((half_start, self.strips.len(), h == 1));
        }
        self.pair_images(surface, first_panel, first_strip, &half_ranges);
        Ok(())
    }

    /// Pairs each panel of a mirrored surface with its image, makes a surface in the plane of
    /// symmetry its own image, and records the surface.
    fn pair_images(
        &mut self,
        surface: &LiftingSurface,
        first_panel: usize,
        first_strip: usize,
        half_ranges: &[(usize, usize, bool)],
    ) {
        let nc = surface.chordwise;
        let in_plane = |p: &LatticePanel| p.corners.iter().all(|c| c.y.abs() <= 1e-12);
        if !surface.wing.is_mirrored() && self.panels[first_panel..].iter().all(in_plane) {
            // A surface in the plane of symmetry (a centreline fin) is its own mirror image.
            for i in first_panel..self.panels.len() {
                self.panels[i].mirror = Some(i);
            }
        }
        if surface.wing.is_mirrored() {
            let (r0, r1, _) = half_ranges[0];
            let (l0, l1, _) = half_ranges[1];
            debug_assert_eq!(r1 - r0, l1 - l0);
            for j in 0..r1 - r0 {
                let (right, left) = (r0 + j, l1 - 1 - j);
                for i in 0..nc {
                    let (pr, pl) = (self.strips[right].panels.start + i, self.strips[left].panels.start + i);
                    self.panels[pr].mirror = Some(pl);
                    self.panels[pl].mirror = Some(pr);
                }
            }
        }
        self.surfaces.push(LatticeSurface {
            name: surface.wing.name.clone(),
            panels: first_panel..self.panels.len(),
            strips: first_strip..self.strips.len(),
            wake: surface.wake,
            component: surface.component,
            load: surface.load,
            freestream_angles: surface.freestream_angles,
        });
    }
}

/// The control group of this name in `groups`, added if it is new.
pub(crate) fn control_group<'a>(groups: &'a mut Vec<ControlGroup>, name: &str) -> &'a mut ControlGroup {
    let g = match groups.iter().position(|g| g.name == name) {
        Some(g) => g,
        None => {
            groups.push(ControlGroup { name: name.to_string(), panels: Vec::new() });
            groups.len() - 1
        }
    };
    &mut groups[g]
}

/// Marks the panels of segment `segment` of `chain` (at the fraction `eta` across it) that its
/// controls deflect: each panel of `intervals` (panel, chord fraction where it starts, where it
/// ends) turns by the share of its chord behind the hinge (ahead of it for a negative,
/// leading-edge hinge), so a hinge inside a panel acts where it is. The hinge and gain are
/// interpolated between the segment's end sections, which must both carry the control; the axis
/// is the hinge line between them unless the control gives one. The vortex lattice and the closed
/// panel mesh share this.
pub(crate) fn mark_controls(
    groups: &mut Vec<ControlGroup>,
    chain: &Chain,
    segment: usize,
    eta: f64,
    intervals: impl Iterator<Item = (usize, f64, f64)> + Clone,
) {
    let (a, b) = (&chain.sections[segment], &chain.sections[segment + 1]);
    let (fa, fb) = (SectionFrame::of(chain, segment), SectionFrame::of(chain, segment + 1));
    for ca in &a.controls {
        let Some(cb) = b.controls.iter().find(|c| c.name == ca.name) else { continue };
        let hinge = ca.hinge + (cb.hinge - ca.hinge) * eta;
        let gain = ca.gain + (cb.gain - ca.gain) * eta;
        let axis = match ca.axis {
            Some(axis) if axis.norm() > 0.0 => axis.normalize(),
            _ => (fb.point(b, [cb.hinge, 0.0]) - fa.point(a, [ca.hinge, 0.0])).normalize(),
        };
        let (start, end) = if hinge >= 0.0 { (hinge, 1.0) } else { (0.0, -hinge) };
        let group = control_group(groups, &ca.name);
        for (panel, x0, x1) in intervals.clone() {
            let inside = |x: f64| ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
            let share = inside(end) - inside(start);
            if share > 0.0 {
                group.panels.push(ControlPanel { panel, gain: gain * share, axis });
            }
        }
    }
}

/// A quadrilateral whose corners cross over (a bow tie): one of its corner triangles turns against
/// the panel normal.
fn is_self_intersecting(panel: &LatticePanel) -> bool {
    let [a, b, c, d] = panel.corners;
    (d - a).cross(&(b - a)).dot(&panel.normal) <= 0.0 || (b - c).cross(&(d - c)).dot(&panel.normal) <= 0.0
}

fn lattice_panel(corners: [Vector3<f64>; 4], surface: usize, strip: usize, row: usize) -> LatticePanel {
    let [a, b, c, d] = corners;
    let cross = (c - a).cross(&(b - d));
    let area = 0.5 * cross.norm();
    let bound = [a + (d - a) * 0.25, b + (c - b) * 0.25];
    let control_point = 0.5 * ((a + (d - a) * 0.75) + (b + (c - b) * 0.75));
    let normal = if area > 0.0 { cross / (2.0 * area) } else { Vector3::zeros() };
    let force_point = 0.5 * (bound[0] + bound[1]);
    LatticePanel { corners, bound, control_point, force_point, normal, area, surface, strip, row, mirror: None }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::morph::MorphParameters;
    use crate::spacing::Spacing;
    use crate::wing::{Section, SectionControl};
    use approx::assert_relative_eq;

    fn flat_wing() -> LiftingSurface {
        let p = MorphParameters { camber: 0.0, thickness: 0.0, sweep: 0.3, tip_chord: 0.2, ..Default::default() };
        LiftingSurface::new(p.wing("wing").unwrap(), 4, 6, Spacing::Cosine)
    }

    #[test]
    fn panels_cover_the_planform() {
        let s = flat_wing();
        let lattice = Lattice::new(std::slice::from_ref(&s)).unwrap();
        assert_eq!(lattice.len(), 2 * 4 * 6);
        let area: f64 = lattice.panels.iter().map(|p| p.area).sum();
        assert_relative_eq!(area, s.wing.area(), epsilon = 1e-12);
        assert!(lattice.panels.iter().all(|p| p.normal.z > 0.999));
        assert!(lattice.is_symmetric());
    }

    #[test]
    fn mirror_images_are_reflections() {
        let p = MorphParameters { dihedral: 0.1, twist: -0.05, ..Default::default() };
        let s = LiftingSurface::new(p.wing("wing").unwrap(), 5, 7, Spacing::HalfSine);
        let lattice = Lattice::new(&[s]).unwrap();
        let reflect = |v: Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
        for (i, panel) in lattice.panels.iter().enumerate() {
            let m = &lattice.panels[panel.mirror.unwrap()];
            assert_eq!(m.mirror, Some(i));
            assert_relative_eq!(reflect(panel.control_point), m.control_point, epsilon = 1e-12);
            assert_relative_eq!(reflect(panel.normal), m.normal, epsilon = 1e-12);
            assert_relative_eq!(panel.area, m.area, epsilon = 1e-14);
        }
    }

    #[test]
    fn refuses_more_panels_than_it_builds_before_building_them() {
        let mut s = flat_wing();
        s.chordwise = 100_000;
        s.spanwise = crate::Spanwise::Total { count: 100_000, spacing: Spacing::Cosine };
        for placement in [VortexPlacement::Avl, VortexPlacement::MeanSurface] {
            match Lattice::with_placement(std::slice::from_ref(&s), placement) {
                Err(GeometryError::TooManyPanels { count, max }) => {
                    assert!(count == 2 * 100_000 * 100_000 && max < count)
                }
                other => panic!("{other:?}"),
            }
        }
        assert!(matches!(crate::SurfaceMesh::closed(&[s], 10.0), Err(GeometryError::TooManyPanels { .. })));
    }

    #[test]
    fn centreline_fin_is_its_own_image() {
        let a = Section::new(Vector3::new(1.0, 0.0, 0.0), 0.3, 0.0, crate::Airfoil::default()).unwrap();
        let b = Section::new(Vector3::new(1.1, 0.0, 0.4), 0.2, 0.0, crate::Airfoil::default()).unwrap();
        let fin = crate::wing::Wing::new("fin", vec![a, b], crate::wing::Layout::Single).unwrap();
        let lattice = Lattice::new(&[flat_wing(), LiftingSurface::new(fin, 3, 4, Spacing::Uniform)]).unwrap();
        assert!(lattice.is_symmetric());
        let fin_panels = lattice.surfaces[1].panels.clone();
        assert!(fin_panels.clone().all(|i| lattice.panels[i].mirror == Some(i)));
        assert!(fin_panels.clone().all(|i| lattice.panels[i].normal.y.abs() > 0.999));
    }

    #[test]
    fn controls_mark_panels_aft_of_the_hinge() {
        let mut s = flat_wing();
        let control = SectionControl { name: "flap".into(), gain: 1.0, hinge: 0.7, axis: None, duplicate_sign: -1.0 };
        let sections: Vec<Section> =
            s.wing.sections().iter().map(|x| x.clone().with_control(control.clone())).collect();
        s.wing = crate::wing::Wing::new("wing", sections, crate::wing::Layout::Mirrored).unwrap();
        // Four cosine panels: the last row turns whole, the third by the share of its chord behind
        // the 0.7 hinge. Mean-surface edges 0, 0.146, 0.5, 0.854, 1; AVL's 0, 0.117, 0.5, 0.821, 1.
        let third_edge = |placement| match placement {
            VortexPlacement::MeanSurface => 0.5 * (1.0 + (std::f64::consts::PI / 4.0).cos()),
            VortexPlacement::Avl => 0.5 * (1.0 - (13.0 * std::f64::consts::PI / 18.0).cos()),
        };
        for placement in [VortexPlacement::MeanSurface, VortexPlacement::Avl] {
            let lattice = Lattice::with_placement(std::slice::from_ref(&s), placement).unwrap();
            let group = &lattice.controls[0];
            assert_eq!(group.name, "flap");
            assert_eq!(group.panels.len(), 2 * 2 * 6);
            let edge = third_edge(placement);
            let share = (edge - 0.7) / (edge - 0.5);
            let gains = |row: usize, right: bool| -> Vec<f64> {
                group
                    .panels
                    .iter()
                    .filter(|c| {
                        let p = &lattice.panels[c.panel];
                        p.row == row && (p.control_point.y > 0.0) == right
                    })
                    .map(|c| c.gain)
                    .collect()
            };
            assert!(gains(3, true).iter().all(|&g| (g - 1.0).abs() < 1e-12), "{placement:?}");
            assert!(gains(3, false).iter().all(|&g| (g + 1.0).abs() < 1e-12), "{placement:?}");
            assert!(
                gains(2, true).iter().all(|&g| (g - share).abs() < 1e-12),
                "{placement:?}: {:?} {share}",
                gains(2, true)
            );
            let right = group.panels.iter().find(|c| lattice.panels[c.panel].control_point.y > 0.0).unwrap();
            let left = group.panels.iter().find(|c| lattice.panels[c.panel].control_point.y < 0.0).unwrap();
            assert!(right.axis.y > 0.9 && left.axis.y > 0.9);
        }
    }
}
