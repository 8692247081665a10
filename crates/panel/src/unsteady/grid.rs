//! Surface grids and the vortex rings laid on them.

use crate::error::{PanelError, Result};
use nalgebra::Vector3;

/// A lifting surface's panel corners: `chordwise + 1` rows from the leading edge to the trailing
/// edge, each of `spanwise + 1` points from the left tip to the right tip (geometry axes: x aft,
/// y right, z up), stored row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceGrid {
    chordwise: usize,
    spanwise: usize,
    points: Vec<Vector3<f64>>,
}

impl SurfaceGrid {
    /// A grid from its corner points, row by row; refuses empty counts, a wrong number of points
    /// and non-finite coordinates.
    pub fn new(chordwise: usize, spanwise: usize, points: Vec<Vector3<f64>>) -> Result<Self> {
        if chordwise == 0 || spanwise == 0 {
            return Err(PanelError::Grid("it needs at least one panel chordwise and spanwise"));
        }
        let expected = (chordwise + 1).checked_mul(spanwise + 1);
        if expected != Some(points.len()) {
            return Err(PanelError::Grid("the number of points is not (chordwise + 1)(spanwise + 1)"));
        }
        if points.iter().any(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(PanelError::Grid("a corner point is not finite"));
        }
        Ok(Self { chordwise, spanwise, points })
    }

    /// A flat rectangular wing of span `span` and chord `chord`, leading edge on the y axis, with
    /// uniformly spaced panels: `chordwise` along the chord and `spanwise` across the whole span.
    pub fn rectangular(span: f64, chord: f64, chordwise: usize, spanwise: usize) -> Result<Self> {
        for (name, value) in [("span", span), ("chord", chord)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PanelError::Reference { name, value });
            }
        }
        let mut points = Vec::with_capacity((chordwise + 1) * (spanwise + 1));
        for i in 0..=chordwise {
            for j in 0..=spanwise {
                let x = chord * i as f64 / chordwise.max(1) as f64;
                let y = span * (j as f64 / spanwise.max(1) as f64 - 0.5);
                points.push(Vector3::new(x, y, 0.0));
            }
        }
        Self::new(chordwise, spanwise, points)
    }

    /// Panels along the chord.
    pub fn chordwise(&self) -> usize {
        self.chordwise
    }

    /// Panels across the span.
    pub fn spanwise(&self) -> usize {
        self.spanwise
    }

    /// The corner points, row by row.
    pub fn points(&self) -> &[Vector3<f64>] {
        &self.points
    }

    /// Corner `j` of row `i`.
    pub fn point(&self, i: usize, j: usize) -> Vector3<f64> {
        self.points[i * (self.spanwise + 1) + j]
    }

    /// The same layout with other points (a moved or reshaped surface).
    pub fn with_points(&self, points: Vec<Vector3<f64>>) -> Result<Self> {
        Self::new(self.chordwise, self.spanwise, points)
    }
}

/// The rings of one surface at one instant: ring corners a quarter panel aft of the panel corners
/// (the last row a quarter of the last panel behind the trailing edge), control points at the
/// panels' three-quarter chord, and the panels' normals and areas. Any field given at the grid's
/// corners (positions or velocities) maps to the rings by the same weights.
#[derive(Debug, Clone)]
pub(crate) struct Rings {
    pub chordwise: usize,
    pub spanwise: usize,
    /// `(chordwise + 1) × (spanwise + 1)` ring corners, row by row.
    pub corners: Vec<Vector3<f64>>,
    /// Velocities of the ring corners.
    pub corner_velocities: Vec<Vector3<f64>>,
    /// `chordwise × spanwise` control points.
    pub control: Vec<Vector3<f64>>,
    /// Velocities of the control points.
    pub control_velocities: Vec<Vector3<f64>>,
    /// Unit normals of the panels (up for a grid running left to right).
    pub normals: Vec<Vector3<f64>>,
    /// Areas of the panels.
    pub areas: Vec<f64>,
    /// The grid's own trailing edge (a quarter of the last panel ahead of the rings').
    pub edge: Vec<Vector3<f64>>,
}

impl Rings {
    pub fn new(grid: &SurfaceGrid, velocities: &[Vector3<f64>]) -> Result<Self> {
        if velocities.len() != grid.points.len() {
            return Err(PanelError::Grid("a surface's velocities do not match its points"));
        }
        let (nc, ns) = (grid.chordwise, grid.spanwise);
        let corners = ring_corners(&grid.points, nc, ns);
        let corner_velocities = ring_corners(velocities, nc, ns);
        let control = control_points(&grid.points, nc, ns);
        let control_velocities = control_points(velocities, nc, ns);
        let mut normals = Vec::with_capacity(nc * ns);
        let mut areas = Vec::with_capacity(nc * ns);
        for i in 0..nc {
            for j in 0..ns {
                let d1 = grid.point(i + 1, j + 1) - grid.point(i, j);
                let d2 = grid.point(i, j + 1) - grid.point(i + 1, j);
                let n = d1.cross(&d2);
                let twice_area = n.norm();
                if twice_area == 0.0 {
                    return Err(PanelError::Grid("a panel has no area"));
                }
                normals.push(n / twice_area);
                areas.push(0.5 * twice_area);
            }
        }
        Ok(Self {
            chordwise: nc,
            spanwise: ns,
            corners,
            corner_velocities,
            control,
            control_velocities,
            normals,
            areas,
            edge: grid.points[nc * (ns + 1)..].to_vec(),
        })
    }

    pub fn len(&self) -> usize {
        self.chordwise * self.spanwise
    }

    /// The ring corners of the trailing edge, where the wake starts.
    pub fn trailing_edge(&self) -> &[Vector3<f64>] {
        &self.corners[self.chordwise * (self.spanwise + 1)..]
    }
}

fn ring_corners(field: &[Vector3<f64>], nc: usize, ns: usize) -> Vec<Vector3<f64>> {
    let at = |i: usize, j: usize| field[i * (ns + 1) + j];
    let mut out = Vec::with_capacity(field.len());
    for i in 0..=nc {
        for j in 0..=ns {
            out.push(if i < nc {
                at(i, j) + 0.25 * (at(i + 1, j) - at(i, j))
            } else {
                at(nc, j) + 0.25 * (at(nc, j) - at(nc - 1, j))
            });
        }
    }
    out
}

fn control_points(field: &[Vector3<f64>], nc: usize, ns: usize) -> Vec<Vector3<f64>> {
    let at = |i: usize, j: usize| field[i * (ns + 1) + j];
    let mut out = Vec::with_capacity(nc * ns);
    for i in 0..nc {
        for j in 0..ns {
            let front = 0.5 * (at(i, j) + at(i, j + 1));
            let back = 0.5 * (at(i + 1, j) + at(i + 1, j + 1));
            out.push(0.25 * front + 0.75 * back);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangular_rings_sit_a_quarter_panel_aft() {
        let grid = SurfaceGrid::rectangular(4.0, 1.0, 4, 8).unwrap();
        let rings = Rings::new(&grid, &vec![Vector3::zeros(); grid.points().len()]).unwrap();
        assert!((rings.corners[0].x - 0.0625).abs() < 1e-15);
        assert!((rings.corners[4 * (rings.spanwise + 1)].x - 1.0625).abs() < 1e-15);
        assert!((rings.control[0].x - 0.1875).abs() < 1e-15);
        assert!((rings.normals[5].z - 1.0).abs() < 1e-15);
        assert!((rings.areas.iter().sum::<f64>() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn malformed_grids_are_refused() {
        assert!(SurfaceGrid::new(0, 2, vec![]).is_err());
        assert!(SurfaceGrid::new(1, 1, vec![Vector3::zeros(); 3]).is_err());
        assert!(SurfaceGrid::new(1, 1, vec![Vector3::new(f64::NAN, 0.0, 0.0); 4]).is_err());
        assert!(SurfaceGrid::rectangular(-1.0, 1.0, 2, 2).is_err());
        let degenerate = SurfaceGrid::new(1, 1, vec![Vector3::zeros(); 4]).unwrap();
        assert!(Rings::new(&degenerate, &[Vector3::zeros(); 4]).is_err());
    }
}
