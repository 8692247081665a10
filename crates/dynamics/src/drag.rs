//! The drag of every shape at every speed: a solver's induced drag and its strips' profile drag,
//! tabulated over the morph grid, so that trimmed drag, power and the best shape can be found
//! away from the cruise condition the coefficient tables are linearised at.
//!
//! At each node of the grid a [`DragNode`] holds what the lattice gives, speed-free:
//! - the induced (inviscid near-field) drag as a quadratic in the angle of attack α and the pitch
//!   control δ, $C_{Di} = c_0 + c_\alpha\alpha + c_\delta\delta + c_{\alpha\alpha}\alpha^2 +
//!   c_{\alpha\delta}\alpha\delta + c_{\delta\delta}\delta^2$ (the induced drag is a quadratic form
//!   in the circulation, which is linear in α and δ);
//! - every strip's lift coefficient, linear in α and δ, its chord, its share of the reference area
//!   and its section polar ([`StripPolar`]).
//!
//! The drag at a speed is then $C_D = C_{Di} + \sum_k (S_k/S)\,c_{d,k}(c_{l,k}, Re_k) + C_{D0}$, each
//! strip at its own Reynolds number $\rho V c_k/\mu$, and the constant $C_{D0}$ (the aircraft file's
//! `cd0`: what no surface's polar holds) on top. Between nodes the ingredients are blended with the
//! grid's smooth (C¹ cubic Hermite) weights ([`Grid::smooth_weights`]) — the induced drag's
//! coefficients, and each strip's lift plane, chord and area — and each strip's drag is taken from
//! the nodes' polars at its blended lift and Reynolds number, so that the drag is a smooth
//! function of the shape and its minimum over the shape need not sit on a node (as a multilinear
//! blend's kinks would put it).
//! [`crate::aero::TableAero::with_drag`] puts this drag into a table model's loads.

use crate::error::{DynamicsError, Result};
use crate::morph::MorphState;
use crate::table::{Bounds, Grid};
use morph_geometry::{PolarTable, StripPolar};
use std::sync::Arc;

/// One strip of a [`DragNode`].
#[derive(Debug, Clone, PartialEq)]
pub struct DragStrip {
    /// Chord, m.
    pub chord: f64,
    /// Area over the node's reference area.
    pub area: f64,
    /// Lift coefficient $c_l = l_0 + l_\alpha\alpha + l_\delta\delta$: `[l0, l_alpha, l_delta]`.
    pub lift: [f64; 3],
    /// The section polar; `None` for no profile drag (the constant $C_{D0}$ covers it).
    pub polar: Option<StripPolar>,
}

impl DragStrip {
    /// The strip's lift coefficient at α and δ.
    #[inline]
    pub fn cl(&self, alpha: f64, delta: f64) -> f64 {
        self.lift[0] + self.lift[1] * alpha + self.lift[2] * delta
    }
}

/// What a node of [`DragTables`] holds.
#[derive(Debug, Clone, PartialEq)]
pub struct DragNode {
    /// The induced drag's quadratic: `[c0, c_alpha, c_delta, c_alpha_alpha, c_alpha_delta,
    /// c_delta_delta]`.
    pub induced: [f64; 6],
    /// The strips.
    pub strips: Vec<DragStrip>,
}

/// The drag coefficient's parts at one flight condition.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragBreakdown {
    /// The induced drag.
    pub induced: f64,
    /// The strips' profile drag.
    pub profile: f64,
    /// The constant $C_{D0}$.
    pub constant: f64,
}

impl DragBreakdown {
    /// The whole drag coefficient.
    pub fn total(&self) -> f64 {
        self.induced + self.profile + self.constant
    }
}

/// The air a drag is taken in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// True airspeed, m/s.
    pub airspeed: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Dynamic viscosity, Pa·s.
    pub viscosity: f64,
}

/// [`DragNode`]s over a morph grid, with the constant drag.
#[derive(Debug, Clone, PartialEq)]
pub struct DragTables {
    grid: Grid,
    nodes: Vec<DragNode>,
    constant: f64,
    viscosity: f64,
}

/// Sea-level air's dynamic viscosity (ISA, Sutherland's law), Pa·s.
pub const SEA_LEVEL_VISCOSITY: f64 = 1.7894e-5;

impl DragTables {
    /// The tables of `nodes` (in the grid's node order) with the constant drag `constant`; an
    /// error unless there is a node per grid node and every number is finite.
    pub fn new(grid: Grid, nodes: Vec<DragNode>, constant: f64) -> Result<Self> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let bad = nodes.iter().filter(|n| {
            !finite(&n.induced)
                || n.strips.iter().any(|s| !(finite(&s.lift) && s.chord > 0.0 && s.area.is_finite() && s.area >= 0.0))
        });
        let non_finite = bad.count();
        if let Some(first) = nodes.first() {
            if nodes.iter().any(|n| n.strips.len() != first.strips.len()) {
                return Err(DynamicsError::TableValues {
                    name: "drag strips (the same number at every node)".into(),
                    expected: first.strips.len(),
                    found: nodes.iter().map(|n| n.strips.len()).find(|&l| l != first.strips.len()).unwrap_or(0),
                    non_finite: 0,
                });
            }
        }
        if nodes.len() != grid.node_count() || non_finite > 0 || !constant.is_finite() {
            return Err(DynamicsError::TableValues {
                name: "drag".into(),
                expected: grid.node_count(),
                found: nodes.len(),
                non_finite,
            });
        }
        Ok(Self { grid, nodes, constant, viscosity: SEA_LEVEL_VISCOSITY })
    }

    /// The same with the viscosity a flight model's drag is taken at (the flight model's input has
    /// the density but not the temperature): the cruise altitude's, say.
    pub fn with_viscosity(self, viscosity: f64) -> Self {
        Self { viscosity, ..self }
    }

    /// The viscosity a flight model's drag is taken at, Pa·s ([`SEA_LEVEL_VISCOSITY`] unless set).
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The nodes, in the grid's order.
    pub fn nodes(&self) -> &[DragNode] {
        &self.nodes
    }

    /// The constant drag coefficient.
    pub fn constant(&self) -> f64 {
        self.constant
    }

    /// The drag's parts at morph state `morph`, angle of attack `alpha`, pitch control `delta`
    /// (rad) and `air`; a morph state off the grid is an error ([`Bounds::Error`]).
    pub fn drag(&self, morph: &MorphState, alpha: f64, delta: f64, air: &Air) -> Result<DragBreakdown> {
        self.drag_within(Bounds::Error, morph, alpha, delta, air)
    }

    /// [`DragTables::drag`] with another out-of-grid rule.
    pub fn drag_within(
        &self,
        bounds: Bounds,
        morph: &MorphState,
        alpha: f64,
        delta: f64,
        air: &Air,
    ) -> Result<DragBreakdown> {
        Ok(self.drag_weighted(&self.grid.smooth_weights(morph, bounds)?, alpha, delta, air))
    }

    /// The drag's parts with the grid's smooth weights of the morph state already found (a table
    /// model on the same grid finds them once for both).
    pub(crate) fn drag_weighted(&self, weights: &[(usize, f64)], alpha: f64, delta: f64, air: &Air) -> DragBreakdown {
        let mut induced = 0.0;
        for &(n, w) in weights {
            let [c0, ca, cd, caa, cad, cdd] = self.nodes[n].induced;
            induced +=
                w * (c0 + ca * alpha + cd * delta + caa * alpha * alpha + cad * alpha * delta + cdd * delta * delta);
        }
        let mut profile = 0.0;
        self.for_each_strip(weights, alpha, delta, air, |strip| {
            profile +=
                strip.area * strip.polars.iter().map(|(p, w)| w * p.drag(strip.cl, strip.reynolds).0).sum::<f64>();
        });
        DragBreakdown { induced, profile, constant: self.constant }
    }

    /// The largest ratio of a strip's lift coefficient to the most its section's polar holds
    /// attached at its Reynolds number (the upper end of its table,
    /// [`morph_geometry::PolarTable::lift_range`]), over the strips with tabulated polars: 1 where
    /// the first strip reaches its $c_{l,max}$. `None` where no strip has a table.
    pub fn stall_ratio(&self, morph: &MorphState, alpha: f64, delta: f64, air: &Air) -> Result<Option<f64>> {
        let weights = self.grid.smooth_weights(morph, Bounds::Error)?;
        let mut out: Option<f64> = None;
        self.for_each_strip(&weights, alpha, delta, air, |strip| {
            let (mut top, mut weight) = (0.0, 0.0);
            for (p, w) in strip.polars {
                if let Some(c) = p.lift_max(strip.reynolds) {
                    top += w * c;
                    weight += w;
                }
            }
            if weight > 0.0 && top > 0.0 {
                let r = strip.cl / (top / weight);
                out = Some(out.map_or(r, |o: f64| o.max(r)));
            }
        });
        Ok(out)
    }

    /// Calls `f` with every strip blended by `weights` at α, δ and `air`.
    fn for_each_strip(
        &self,
        weights: &[(usize, f64)],
        alpha: f64,
        delta: f64,
        air: &Air,
        mut f: impl FnMut(&Blended<'_>),
    ) {
        let per_chord = air.density * air.airspeed / air.viscosity;
        let count = self.nodes.first().map_or(0, |n| n.strips.len());
        let mut polars: Vec<(&StripPolar, f64)> = Vec::with_capacity(4);
        for k in 0..count {
            let (mut cl, mut chord, mut area) = (0.0, 0.0, 0.0);
            polars.clear();
            for &(n, w) in weights {
                let s = &self.nodes[n].strips[k];
                cl += w * s.cl(alpha, delta);
                chord += w * s.chord;
                area += w * s.area;
                if let Some(p) = &s.polar {
                    match polars.iter_mut().find(|(q, _)| same(q, p)) {
                        Some(slot) => slot.1 += w,
                        None => polars.push((p, w)),
                    }
                }
            }
            if !polars.is_empty() {
                f(&Blended { cl, reynolds: per_chord * chord.max(0.0), area, polars: &polars });
            }
        }
    }
}

/// A strip blended across nodes: its lift coefficient, Reynolds number and area share, and the
/// nodes' distinct polars with their summed weights.
struct Blended<'a> {
    cl: f64,
    reynolds: f64,
    area: f64,
    polars: &'a [(&'a StripPolar, f64)],
}

/// Whether two strip polars are the same one: the same tables (by identity) at the same fraction,
/// or equal typed polars.
fn same(a: &StripPolar, b: &StripPolar) -> bool {
    let one = |x: &Option<Arc<PolarTable>>, y: &Option<Arc<PolarTable>>| match (x, y) {
        (Some(x), Some(y)) => Arc::ptr_eq(x, y),
        (None, None) => true,
        _ => false,
    };
    match (a, b) {
        (StripPolar::Typed(x), StripPolar::Typed(y)) => x == y,
        (
            StripPolar::Table { inner: i1, outer: o1, fraction: f1 },
            StripPolar::Table { inner: i2, outer: o2, fraction: f2 },
        ) => one(i1, i2) && one(o1, o2) && f1.to_bits() == f2.to_bits(),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Axis;
    use approx::assert_relative_eq;
    use morph_geometry::{Cdcl, PolarCurve};

    fn node(k: f64) -> DragNode {
        let table =
            PolarTable::new(vec![PolarCurve { reynolds: 1e5, points: vec![[0.0, 0.01], [1.0, 0.02]] }]).unwrap();
        DragNode {
            induced: [0.001, 0.0, 0.0, k, 0.0, 0.0],
            strips: vec![
                DragStrip {
                    chord: 0.2,
                    area: 0.5,
                    lift: [0.2, 5.0, 0.0],
                    polar: Some(StripPolar::Table { inner: Some(Arc::new(table)), outer: None, fraction: 0.0 }),
                },
                DragStrip {
                    chord: 0.2,
                    area: 0.5,
                    lift: [0.2, 5.0, 1.0],
                    polar: Some(StripPolar::Typed(Cdcl::from_points([-0.5, 0.02, 0.2, 0.01, 1.0, 0.03]).unwrap())),
                },
            ],
        }
    }

    fn tables() -> DragTables {
        let grid = Grid::new(vec![Axis::new("span", vec![0.0, 1.0]).unwrap()]).unwrap();
        DragTables::new(grid, vec![node(0.5), node(0.3)], 0.004).unwrap()
    }

    /// The parts at a node, and the blend between nodes at the same α, δ and speed.
    #[test]
    fn induced_profile_and_constant() {
        let t = tables();
        let air = Air { airspeed: 10.0, density: 1.2, viscosity: 1.2e-4 };
        let alpha = 0.04;
        let d = t.drag(&MorphState::from([0.0]), alpha, 0.0, &air).unwrap();
        assert_relative_eq!(d.induced, 0.001 + 0.5 * alpha * alpha, epsilon = 1e-15);
        // The tabulated strip at c_l 0.4: 0.014; the typed one at 0.4: its parabola.
        let typed = Cdcl::from_points([-0.5, 0.02, 0.2, 0.01, 1.0, 0.03]).unwrap().drag(0.4).0;
        assert_relative_eq!(d.profile, 0.5 * 0.014 + 0.5 * typed, epsilon = 1e-12);
        assert_relative_eq!(d.total(), d.induced + d.profile + 0.004);
        let half = t.drag(&MorphState::from([0.5]), alpha, 0.0, &air).unwrap();
        assert_relative_eq!(half.induced, 0.001 + 0.4 * alpha * alpha, epsilon = 1e-15);
        assert!(t.drag(&MorphState::from([1.5]), alpha, 0.0, &air).is_err());
        // The tabulated strip's c_l over its table's top (1.0).
        assert_relative_eq!(t.stall_ratio(&MorphState::from([0.0]), alpha, 0.0, &air).unwrap().unwrap(), 0.4);
    }

    #[test]
    fn refuses_a_node_count_off_the_grid() {
        let grid = Grid::new(vec![Axis::new("span", vec![0.0, 1.0]).unwrap()]).unwrap();
        assert!(DragTables::new(grid.clone(), vec![node(0.5)], 0.0).is_err());
        assert!(DragTables::new(grid, vec![node(0.5), node(f64::NAN)], 0.0).is_err());
    }
}
