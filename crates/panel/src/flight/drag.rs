//! Drag tables ([`DragTables`]) of an aircraft definition over its morph grid, from the vortex
//! lattice with its computed or typed section polars ([`super::polars`]): the induced drag's
//! quadratic in α and the elevator, and every strip's lift line, its chord, area and polar.
//!
//! At each node the lattice of the shape (about its centre of gravity) is solved at nine flows:
//! α of −4°, 2° and 8° by an elevator of −10°, 0 and 10° (α alone on an aircraft with no control
//! named `elevator`). The induced drag (the near-field drag less the strips' viscous drag) is
//! fitted by least squares with its six-term quadratic, exact for a lattice whose circulation is
//! linear in the angles and within the small-angle terms of the onset otherwise; each strip's lift
//! coefficient with a plane.

use super::polars;
use crate::error::{PanelError, Result};
use crate::flow::FlowCondition;
use crate::vortex_lattice::{VlmOptions, VortexLattice};
use morph_dynamics_core::atmosphere::isa;
use morph_dynamics_core::drag::{DragNode, DragStrip, DragTables};
use morph_dynamics_core::table::Grid;
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::Lattice;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The pitch control the drag tables take: the flight model's first channel.
pub const PITCH_CONTROL: &str = morph_dynamics_core::aero::CHANNELS[0];

/// The angles of attack of the fit, degrees.
const ALPHAS: [f64; 3] = [-4.0, 2.0, 8.0];
/// The elevator deflections of the fit, degrees.
const ELEVATORS: [f64; 3] = [-10.0, 0.0, 10.0];

/// The least-squares solution of `rows` · x = `values`.
fn fit(rows: &[Vec<f64>], values: &[f64]) -> Result<Vec<f64>> {
    let a = DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j]);
    let x = a
        .svd(true, true)
        .solve(&DVector::from_column_slice(values), 1e-12)
        .map_err(|e| PanelError::Database(format!("drag fit: {e}")))?;
    Ok(x.iter().copied().collect())
}

/// The drag node of one shape (parameter values `p`).
pub fn node(definition: &AircraftDefinition, p: &[f64]) -> Result<DragNode> {
    definition.check_values(p)?;
    let cg = definition.centre_of_gravity(p)?;
    let geometry = polars::geometry(definition, p, cg)?;
    let lattice = VortexLattice::new(Lattice::new(&geometry.surfaces)?, geometry.reference, VlmOptions::default())?;
    let air = isa(definition.cruise.altitude)?;
    let has_elevator = definition.controls().iter().any(|c| c == PITCH_CONTROL);
    let elevators: &[f64] = if has_elevator { &ELEVATORS } else { &[0.0] };
    let mut induced_rows = Vec::new();
    let mut lift_rows = Vec::new();
    let mut induced = Vec::new();
    let mut strip_cl: Vec<Vec<f64>> = vec![Vec::new(); lattice.lattice().strips.len()];
    for &a in &ALPHAS {
        for &e in elevators {
            let (alpha, delta) = (a.to_radians(), e.to_radians());
            let mut flow = FlowCondition {
                density: air.density,
                viscosity: air.viscosity,
                ..FlowCondition::new(definition.cruise.speed, alpha)
            };
            if has_elevator {
                flow = flow.with_control(PITCH_CONTROL, delta);
            }
            let s = lattice.solve(&flow)?;
            induced.push(s.total.coefficients.drag - s.viscous_drag);
            if has_elevator {
                induced_rows.push(vec![1.0, alpha, delta, alpha * alpha, alpha * delta, delta * delta]);
                lift_rows.push(vec![1.0, alpha, delta]);
            } else {
                induced_rows.push(vec![1.0, alpha, alpha * alpha]);
                lift_rows.push(vec![1.0, alpha]);
            }
            for (cl, load) in strip_cl.iter_mut().zip(&s.strips) {
                cl.push(load.cl);
            }
        }
    }
    let c = fit(&induced_rows, &induced)?;
    let induced = if has_elevator { [c[0], c[1], c[2], c[3], c[4], c[5]] } else { [c[0], c[1], 0.0, c[2], 0.0, 0.0] };
    let area = geometry.reference.area;
    let strips = lattice
        .lattice()
        .strips
        .iter()
        .zip(&strip_cl)
        .map(|(strip, cl)| {
            let l = fit(&lift_rows, cl)?;
            Ok(DragStrip {
                chord: strip.chord,
                area: strip.chord * strip.width / area,
                lift: [l[0], l[1], if has_elevator { l[2] } else { 0.0 }],
                polar: strip.polar.clone(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(DragNode { induced, strips })
}

/// The drag tables of `definition` over `grid` (the definition's constant `cd0` on top, the
/// viscosity of its cruise altitude for flight), the nodes solved in parallel; `progress` is told
/// how many are done after each one.
pub fn build(
    definition: &AircraftDefinition,
    grid: &Grid,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<DragTables> {
    definition.validate()?;
    let states = grid.node_states();
    let done = AtomicUsize::new(0);
    let nodes = states
        .par_iter()
        .map(|s| {
            let n = node(definition, s.values()).map_err(|e| {
                let names = definition.parameters.iter().map(|p| p.name.as_str());
                let at: Vec<String> = names.zip(s.values()).map(|(n, v)| format!("{n} = {v:.6}")).collect();
                PanelError::AtNode { node: at.join(", "), source: Box::new(e) }
            });
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, states.len());
            n
        })
        .collect::<Result<Vec<_>>>()?;
    let viscosity = isa(definition.cruise.altitude)?.viscosity;
    Ok(DragTables::new(grid.clone(), nodes, definition.cd0)?.with_viscosity(viscosity))
}
