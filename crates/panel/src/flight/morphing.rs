//! Surfaces of an aircraft definition changing shape with its morph schedules: the unsteady
//! lattice's [`Motion`] of a morphing aircraft at a set attitude in the air frame.

use crate::error::{PanelError, Result};
use crate::unsteady::{Motion, SurfaceGrid, SurfaceState};
use morph_dynamics_core::morph::Morphing;
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::{Lattice, VortexPlacement};
use nalgebra::{Rotation3, Vector3};

/// A definition's surfaces (all, or the ones named) on their mean surfaces, changing shape with the
/// schedules `morphing`, held at angle of attack `alpha` (nose up about the y axis through the
/// first shape's centre of gravity). The corners' velocities are their displacement between the
/// shapes a millisecond either side.
#[derive(Debug, Clone)]
pub struct MorphingMotion {
    definition: AircraftDefinition,
    morphing: Morphing,
    surfaces: Vec<String>,
    alpha: f64,
    pivot: Vector3<f64>,
}

impl MorphingMotion {
    /// The motion of the `surfaces` named (every surface for none) of `definition` under
    /// `morphing` (one schedule per parameter) at `alpha`, rad.
    pub fn new(definition: &AircraftDefinition, morphing: Morphing, surfaces: &[&str], alpha: f64) -> Result<Self> {
        definition.validate()?;
        if morphing.len() != definition.parameters.len() {
            return Err(PanelError::Motion("one morph schedule per parameter of the definition"));
        }
        if let Some(name) = surfaces.iter().find(|n| !definition.surfaces.iter().any(|s| s.name == **n)) {
            return Err(PanelError::Geometry(morph_geometry::GeometryError::Definition {
                field: "surfaces".into(),
                reason: format!("the definition has no surface named {name:?}"),
            }));
        }
        if !alpha.is_finite() {
            return Err(PanelError::Flow { name: "alpha", value: alpha, valid: "finite" });
        }
        let pivot = definition.centre_of_gravity(morphing.at(0.0).values())?;
        let surfaces = surfaces.iter().map(|s| s.to_string()).collect();
        Ok(Self { definition: definition.clone(), morphing, surfaces, alpha, pivot })
    }

    /// The chosen surfaces' lattice on their mean surfaces at parameter values `p`, unrotated,
    /// with its moment reference at `reference_point`: the panels the unsteady lattice's grids are
    /// made of, and the steady lattice of the same rings.
    pub fn lattice(&self, p: &[f64], reference_point: Vector3<f64>) -> Result<Lattice> {
        let geometry = self.definition.geometry(p, reference_point)?;
        let chosen: Vec<_> = geometry
            .surfaces
            .into_iter()
            .filter(|s| self.surfaces.is_empty() || self.surfaces.contains(&s.wing.name))
            .collect();
        Ok(Lattice::with_placement(&chosen, VortexPlacement::MeanSurface)?)
    }

    /// The definition.
    pub fn definition(&self) -> &AircraftDefinition {
        &self.definition
    }

    /// The grids of the chosen surfaces at parameter values `p`, unrotated.
    fn grids(&self, p: &[f64]) -> Result<Vec<SurfaceGrid>> {
        grids_of(&self.lattice(p, self.pivot)?)
    }

    /// The surfaces at the shape of time `t`, turned nose up by `alpha` about the pivot and
    /// pitching at `pitch_rate`, rad/s, about it.
    pub(crate) fn states(&self, t: f64, alpha: f64, pitch_rate: f64) -> Result<Vec<SurfaceState>> {
        let (state, rates) = (self.morphing.at(t), self.morphing.rates_at(t));
        let (p, rates) = (state.values(), rates.values());
        let moving = rates.iter().any(|r| *r != 0.0);
        let now = self.grids(p)?;
        let ([before, after], interval) = crate::surface_motion::straddle(p, rates);
        let (before, after) =
            if moving { (self.grids(&before)?, self.grids(&after)?) } else { (now.clone(), now.clone()) };
        let turn = Rotation3::from_axis_angle(&Vector3::y_axis(), alpha);
        let rotation = Vector3::new(0.0, pitch_rate, 0.0);
        now.iter()
            .zip(before.iter().zip(&after))
            .map(|(grid, (b, a))| {
                let arms: Vec<Vector3<f64>> = grid.points().iter().map(|x| turn * (x - self.pivot)).collect();
                let points = arms.iter().map(|arm| self.pivot + arm).collect();
                let velocities = b
                    .points()
                    .iter()
                    .zip(a.points())
                    .zip(&arms)
                    .map(|((b, a), arm)| turn * ((a - b) / interval) + rotation.cross(arm))
                    .collect();
                Ok(SurfaceState { grid: grid.with_points(points)?, velocities })
            })
            .collect()
    }

    /// The centre of gravity of the shape of time `t`, turned by `alpha` about the pivot.
    pub(crate) fn centre_of_gravity(&self, t: f64, alpha: f64) -> Vector3<f64> {
        let cg = self.definition.centre_of_gravity(self.morphing.at(t).values()).unwrap_or(self.pivot);
        self.pivot + Rotation3::from_axis_angle(&Vector3::y_axis(), alpha) * (cg - self.pivot)
    }
}

impl Motion for MorphingMotion {
    fn surfaces(&self, t: f64) -> Result<Vec<SurfaceState>> {
        self.states(t, self.alpha, 0.0)
    }

    fn reference_point(&self, t: f64) -> Vector3<f64> {
        self.centre_of_gravity(t, self.alpha)
    }
}

/// A [`MorphingMotion`] whose attitude follows a flight: the angle of attack and pitch rate set
/// before each step ([`FlownMotion::set`]), and the motion's clock `lead` seconds ahead of the
/// flight's (the unsteady lattice starts at its own time 0, before the flight, to shed its wake).
#[derive(Debug)]
pub struct FlownMotion {
    shape: MorphingMotion,
    lead: f64,
    attitude: std::sync::Mutex<(f64, f64)>,
}

impl FlownMotion {
    /// `shape`'s surfaces at its angle of attack, not pitching, the clock `lead` seconds ahead.
    pub fn new(shape: MorphingMotion, lead: f64) -> Self {
        let alpha = shape.alpha;
        Self { shape, lead, attitude: std::sync::Mutex::new((alpha, 0.0)) }
    }

    /// Sets the angle of attack and the pitch rate, rad and rad/s, for the steps to come.
    pub fn set(&self, alpha: f64, pitch_rate: f64) {
        if let Ok(mut a) = self.attitude.lock() {
            *a = (alpha, pitch_rate);
        }
    }

    /// The angle of attack and pitch rate in force.
    pub fn attitude(&self) -> (f64, f64) {
        self.attitude.lock().map_or((self.shape.alpha, 0.0), |a| *a)
    }

    /// The surfaces' motion without the attitude.
    pub fn shape(&self) -> &MorphingMotion {
        &self.shape
    }

    /// The flight time of the motion's time `t`.
    pub fn flight_time(&self, t: f64) -> f64 {
        t - self.lead
    }
}

impl Motion for FlownMotion {
    fn surfaces(&self, t: f64) -> Result<Vec<SurfaceState>> {
        let (alpha, q) = self.attitude();
        self.shape.states(self.flight_time(t), alpha, q)
    }

    fn reference_point(&self, t: f64) -> Vector3<f64> {
        self.shape.centre_of_gravity(self.flight_time(t), self.attitude().0)
    }
}

/// The grids of a lattice's surfaces: each surface's strips ordered across the span (along y, or z
/// for a surface taller than it is wide), each run in that direction, joined where they share a
/// station; a surface whose strips do not join (a gap) gives a grid per connected run.
pub fn grids_of(lattice: &Lattice) -> Result<Vec<SurfaceGrid>> {
    let mut out = Vec::new();
    for surface in &lattice.surfaces {
        // Each strip's two stations, leading edge to trailing edge.
        let stations: Vec<[Vec<Vector3<f64>>; 2]> = lattice.strips[surface.strips.clone()]
            .iter()
            .map(|strip| {
                let panels = &lattice.panels[strip.panels.clone()];
                let line = |lead: usize, trail: usize| -> Vec<Vector3<f64>> {
                    panels.iter().map(|p| p.corners[lead]).chain(panels.last().map(|p| p.corners[trail])).collect()
                };
                [line(0, 3), line(1, 2)]
            })
            .collect();
        let Some(first) = stations.first() else { continue };
        let chordwise = first[0].len() - 1;
        if stations.iter().any(|s| s[0].len() != chordwise + 1) {
            return Err(PanelError::Grid("a surface's strips have different chordwise counts"));
        }
        let span: Vector3<f64> = stations.iter().map(|[a, b]| (b[0] - a[0]).abs()).sum();
        let direction = if span.y >= span.z { Vector3::y() } else { Vector3::z() };
        let mut oriented: Vec<[Vec<Vector3<f64>>; 2]> = stations
            .into_iter()
            .map(|[a, b]| if (b[0] - a[0]).dot(&direction) >= 0.0 { [a, b] } else { [b, a] })
            .collect();
        oriented.sort_by(|p, q| p[0][0].dot(&direction).total_cmp(&q[0][0].dot(&direction)));
        let scale = oriented.iter().map(|[a, _]| (a[chordwise] - a[0]).norm()).fold(0.0, f64::max);
        let mut runs: Vec<Vec<Vec<Vector3<f64>>>> = Vec::new();
        for [a, b] in oriented {
            let joins = runs.last().and_then(|r| r.last()).is_some_and(|last: &Vec<Vector3<f64>>| {
                last.iter().zip(&a).all(|(x, y)| (x - y).norm() <= 1e-9 * scale.max(1e-12))
            });
            if joins {
                runs.last_mut().expect("a run").push(b);
            } else {
                runs.push(vec![a, b]);
            }
        }
        for run in runs {
            let spanwise = run.len() - 1;
            let points = (0..=chordwise).flat_map(|i| run.iter().map(move |station| station[i])).collect();
            out.push(SurfaceGrid::new(chordwise, spanwise, points)?);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_wing_is_one_grid_tip_to_tip_and_its_tips_move_out_with_the_span() {
        let file = AircraftDefinition::thesis_mav();
        let morphing = Morphing::from([
            morph_dynamics_core::schedule::Schedule::constant(0.0).unwrap(),
            morph_dynamics_core::schedule::Schedule::ramp(0.0, 1.0, 0.0, 2.0).unwrap(),
        ]);
        let motion = MorphingMotion::new(&file, morphing, &["wing"], 0.0).unwrap();
        let states = motion.surfaces(1.0).unwrap();
        assert_eq!(states.len(), 1);
        let grid = &states[0].grid;
        let ns = grid.spanwise();
        let (left, right) = (grid.point(0, 0), grid.point(0, ns));
        assert!(left.y < 0.0 && right.y > 0.0);
        assert!((left.y + right.y).abs() < 1e-12);
        // The right tip moves right, the left tip left, the root not at all.
        let v = &states[0].velocities;
        assert!(v[ns].y > 0.0 && v[0].y < 0.0 && v[ns / 2].norm() < 1e-9, "{:?}", (v[0], v[ns / 2], v[ns]));
        assert!(MorphingMotion::new(&file, morphing, &["canard"], 0.0).is_err());
    }
}
