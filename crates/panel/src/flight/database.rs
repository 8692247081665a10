//! Coefficient databases of an aircraft definition over a grid of its morph parameters, from
//! either solver: the bridge from the shape to the tables the flight model reads.
//!
//! At every node the definition's geometry is solved about that shape's centre of gravity, and
//! the coefficients of all six loads are tabulated — their values with every variable zero and
//! their derivatives per α, β, $\hat p$, $\hat q$, $\hat r$ and per radian of each control — with
//! the reference area, chord and span, in the flight model's convention (the solvers', see
//! [`super::adapter`]). $C_{D0}$ and $C_{D\alpha}$ are the tangent of the induced drag at the
//! linearisation angle, plus the definition's profile drag, which acts along the wind and so adds
//! its share to $C_{Y\beta}$ ([`adapter::profile_drag_per_beta`]). The lattice is the default
//! one ([`VlmOptions::default`], a uniform core of [`crate::VortexCore::DEFAULT`]). Nodes are independent, so
//! a grid builds in parallel, or in shards on many machines ([`build_shard`], [`merge`]).

use super::adapter;
use crate::error::{PanelError, Result};
use crate::flow::FlowCondition;
use crate::loads::{Coefficients, StabilityDerivatives};
use crate::source_doublet::{PanelMethod, PanelOptions};
use crate::vortex_lattice::{VlmOptions, VortexLattice};
use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
use morph_dynamics_core::morph::MorphState;
use morph_dynamics_core::table::{Axis, CoefficientTables, Grid};
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::{Lattice, SurfaceMesh};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Which solver a database uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The vortex lattice ([`VortexLattice`]).
    #[default]
    VortexLattice,
    /// The source–doublet panel method ([`PanelMethod`]) on the thick surfaces, its controls
    /// deflected by turning the normals of the panels aft of each hinge, upper and lower; the
    /// drag's derivatives from the Trefftz plane.
    Panel,
}

/// How to build a database.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DatabaseOptions {
    /// The solver.
    pub method: Method,
    /// Angle of attack of the linearisation, rad.
    pub alpha: f64,
    /// Wake length of the panel method's meshes, in reference spans.
    pub wake_spans: f64,
    /// The panel method's mesh density relative to each surface's lattice: chordwise panels (per
    /// side of the closed section) and spanwise strips are multiplied by these. A closed section
    /// needs several times the panels a camber line does to resolve its leading edge.
    pub panel_refinement: [usize; 2],
    /// Mach number of the vortex lattice's Prandtl–Glauert correction ([`VlmOptions::mach`]); the
    /// panel method is incompressible and refuses any other than 0.
    pub mach: f64,
}

impl Default for DatabaseOptions {
    fn default() -> Self {
        Self {
            method: Method::VortexLattice,
            alpha: 2f64.to_radians(),
            wake_spans: 20.0,
            panel_refinement: [3, 2],
            mach: 0.0,
        }
    }
}

impl DatabaseOptions {
    /// These options with another solver.
    pub fn with_method(self, method: Method) -> Self {
        Self { method, ..self }
    }

    /// These options at a Mach number ([`DatabaseOptions::mach`]).
    pub fn with_mach(self, mach: f64) -> Self {
        Self { mach, ..self }
    }
}

/// The grid of the definition's parameters, each on its own evenly spaced `grid` points.
pub fn grid(definition: &AircraftDefinition) -> Result<Grid> {
    let axes = definition
        .parameters
        .iter()
        .map(|p| Axis::new(&p.name, p.grid_values()))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    Ok(Grid::new(axes)?)
}

/// The variables of the table, in the order of [`coefficients`]' derivative blocks.
const FLOW: [Variable; 5] =
    [Variable::Alpha, Variable::Beta, Variable::RollRate, Variable::PitchRate, Variable::YawRate];

/// The position of β in [`FLOW`].
const FLOW_BETA: usize = 1;
const _: () = assert!(matches!(FLOW[FLOW_BETA], Variable::Beta));

/// The tabulated coefficients of a definition: the six loads' values and their flow derivatives,
/// each control's derivatives (control `k` in the order of [`AircraftDefinition::controls`]), and
/// the reference quantities.
pub fn keys(definition: &AircraftDefinition) -> Vec<Coefficient> {
    let per = std::iter::once(Variable::Constant)
        .chain(FLOW)
        .chain((0..definition.controls().len()).map(Variable::Control))
        .collect::<Vec<_>>();
    let mut keys: Vec<Coefficient> =
        Load::ALL.into_iter().flat_map(|l| per.iter().map(move |v| Coefficient::of(l, *v))).collect();
    keys.extend([Coefficient::ReferenceArea, Coefficient::ReferenceChord, Coefficient::ReferenceSpan]);
    keys
}

/// The names of [`keys`], as the tables name them (`CL0`, `Cm_alpha`, `Cl_delta_aileron`, …).
pub fn key_names(definition: &AircraftDefinition, grid: &Grid) -> Result<Vec<String>> {
    let named = CoefficientTables::new(grid.clone()).with_controls(definition.controls())?;
    Ok(keys(definition).iter().map(|k| named.name(k)).collect())
}

fn of(c: &Coefficients, load: Load) -> f64 {
    c.values()[load.index()]
}

/// The coefficients of one shape (parameter values `p`), in the order of [`keys`].
pub fn coefficients(definition: &AircraftDefinition, p: &[f64], options: &DatabaseOptions) -> Result<Vec<f64>> {
    definition.check_values(p)?;
    let cg = definition.centre_of_gravity(p)?;
    let geometry = super::polars::geometry(definition, p, cg)?;
    let speed = definition.cruise.speed;
    let air = morph_dynamics_core::atmosphere::isa(definition.cruise.altitude)?;
    // The cruise air: the strips' Reynolds numbers of computed polars follow it.
    let at = |alpha: f64| FlowCondition {
        density: air.density,
        viscosity: air.viscosity,
        ..FlowCondition::new(speed, alpha)
    };
    let (zero, at, d) = match options.method {
        Method::VortexLattice => {
            let vlm = VlmOptions::default().with_mach(options.mach);
            let lattice = VortexLattice::new(Lattice::new(&geometry.surfaces)?, geometry.reference, vlm)?;
            let zero = lattice.solve(&at(0.0))?.total.coefficients;
            let (at, d) = lattice.derivatives(&at(options.alpha))?;
            (zero, at.total.coefficients, d)
        }
        Method::Panel => {
            if options.mach != 0.0 {
                return Err(PanelError::Flow {
                    name: "Mach",
                    value: options.mach,
                    valid: "0: the panel method is incompressible",
                });
            }
            let [chordwise, spanwise] = options.panel_refinement.map(|k| k.max(1));
            let refined: Vec<_> = definition
                .surfaces
                .iter()
                .zip(&geometry.surfaces)
                .map(|(s, g)| {
                    let (c, n) = (s.lattice.chordwise * chordwise, s.lattice.spanwise * spanwise);
                    morph_geometry::definition::SurfaceDefinition::panelled(g.wing.clone(), c, n)
                })
                .collect();
            let mesh = SurfaceMesh::closed(&refined, options.wake_spans * geometry.reference.span)?;
            let panels = PanelMethod::new(mesh, geometry.reference, PanelOptions::default())?;
            // Pressure integration gives the forces; the far field gives the induced drag.
            let with_far_field_drag =
                |s: crate::PanelSolution| Coefficients { drag: s.trefftz.drag, ..s.total.coefficients };
            let zero = with_far_field_drag(panels.solve(&FlowCondition::new(speed, 0.0))?);
            let (at, mut d) = panels.derivatives(&FlowCondition::new(speed, options.alpha))?;
            let h = 1e-4;
            let drag = |a: f64| -> Result<f64> { Ok(panels.solve(&FlowCondition::new(speed, a))?.trefftz.drag) };
            d.alpha.drag = (drag(options.alpha + h)? - drag(options.alpha - h)?) / (2.0 * h);
            for ((_, c), drag) in d.controls.iter_mut().zip(&d.control_trefftz_drag) {
                c.drag = *drag;
            }
            (zero, with_far_field_drag(at), d)
        }
    };
    physical_bounds(&geometry, &d)?;
    Ok(row(definition, &zero, &at, &d, options.alpha, &geometry.reference))
}

/// How far above its upper bound (from lifting-line and strip theory) a derivative may lie before
/// the solution is called unphysical: the bounds already assume the most lift a section can give.
const BOUND_MARGIN: f64 = 1.3;

/// Refuses derivatives no attached potential flow of this geometry can give, so that a solver
/// failing on a shape is an error rather than a number in a table:
/// $0 \le C_{L\alpha} \le 1.3\sum_i 2\pi \frac{A_i}{A_i + 2}\frac{S_i}{S}$ over the
/// surfaces (each with its own area $S_i$ and aspect ratio $A_i$), and
/// $|C_{l_p}| \le 1.3\,\frac{4\pi}{S b^2}\int c\,r^2\,ds$, strip theory's roll damping at a lift
/// slope of $2\pi$ with every strip at its whole distance $r$ from the roll axis.
pub fn physical_bounds(geometry: &morph_geometry::Aircraft, d: &StabilityDerivatives) -> Result<()> {
    let r = &geometry.reference;
    let lift_slope: f64 = geometry
        .surfaces
        .iter()
        .map(|s| {
            let (area, aspect) = (s.wing.area(), s.wing.aspect_ratio());
            2.0 * std::f64::consts::PI * aspect / (aspect + 2.0) * area / r.area
        })
        .sum();
    let cla = d.alpha.lift;
    if !(0.0..=BOUND_MARGIN * lift_slope).contains(&cla) {
        return Err(PanelError::Unphysical {
            name: "CL_alpha",
            value: cla,
            bounds: format!("0 to {:.3} /rad, 1.3 times the surfaces' lifting-line slopes", BOUND_MARGIN * lift_slope),
        });
    }
    // ∫ c r² ds over every segment by Simpson's rule (exact: c is linear and r² quadratic along it).
    let mut moment = 0.0;
    for surface in &geometry.surfaces {
        for half in surface.wing.halves() {
            for pair in half.sections.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                let quarter = |f: f64| {
                    let le = a.leading_edge + (b.leading_edge - a.leading_edge) * f;
                    let c = a.chord + (b.chord - a.chord) * f;
                    let at = le + nalgebra::Vector3::x() * (0.25 * c) - r.point;
                    c * (at.y * at.y + at.z * at.z)
                };
                let d = b.leading_edge - a.leading_edge;
                moment += d.y.hypot(d.z) / 6.0 * (quarter(0.0) + 4.0 * quarter(0.5) + quarter(1.0));
            }
        }
    }
    let strip = 4.0 * std::f64::consts::PI * moment / (r.area * r.span * r.span);
    let clp = d.roll_rate.roll;
    if !(clp.abs() <= BOUND_MARGIN * strip) {
        return Err(PanelError::Unphysical {
            name: "Cl_p",
            value: clp,
            bounds: format!("|Cl_p| up to {:.3}, 1.3 times strip theory's at a lift slope of 2π", BOUND_MARGIN * strip),
        });
    }
    Ok(())
}

fn row(
    definition: &AircraftDefinition,
    zero: &Coefficients,
    at: &Coefficients,
    d: &StabilityDerivatives,
    alpha: f64,
    r: &morph_geometry::Reference,
) -> Vec<f64> {
    let controls = definition.controls();
    let flow = [&d.alpha, &d.beta, &d.roll_rate, &d.pitch_rate, &d.yaw_rate];
    let mut out = Vec::new();
    for load in Load::ALL {
        out.push(match load {
            // The tangent of the drag polar at the linearisation angle, plus the profile drag.
            Load::Drag => at.drag - d.alpha.drag * alpha + definition.cd0,
            _ => of(zero, load),
        });
        out.extend(flow.iter().map(|c| of(c, load)));
        if load == Load::Side {
            // C_Yβ: the profile drag's share along body y.
            let k = out.len() - flow.len() + FLOW_BETA;
            out[k] += adapter::profile_drag_per_beta(definition.cd0);
        }
        out.extend(
            controls.iter().map(|name| d.controls.iter().find(|(n, _)| n == name).map_or(0.0, |(_, c)| of(c, load))),
        );
    }
    out.extend([r.area, r.chord, r.span]);
    out
}

/// One shard of a database: the coefficients of a contiguous range of the grid's nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Shard {
    /// The nodes, in the grid's row-major numbering.
    pub nodes: Range<usize>,
    /// Each node's coefficients, in the order of [`keys`].
    pub rows: Vec<Vec<f64>>,
}

/// The nodes of shard `index` of `count` (0-based) of a grid of `total` nodes: contiguous, the
/// first `total % count` shards one node larger.
pub fn shard_nodes(total: usize, index: usize, count: usize) -> Result<Range<usize>> {
    if count == 0 || index >= count {
        return Err(PanelError::Database(format!("shard {index} of {count} (0 <= index < count)")));
    }
    let (size, extra) = (total / count, total % count);
    let start = index * size + index.min(extra);
    Ok(start..start + size + usize::from(index < extra))
}

/// Shard `index` of `count` of the database over `grid`, solved in parallel; `progress` is told how
/// many of the shard's nodes are done after each one.
pub fn build_shard(
    definition: &AircraftDefinition,
    grid: &Grid,
    options: &DatabaseOptions,
    (index, count): (usize, usize),
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Shard> {
    definition.validate()?;
    if grid.axes().len() != definition.parameters.len() {
        return Err(PanelError::Database(format!(
            "a grid of {} axes for {} morph parameters",
            grid.axes().len(),
            definition.parameters.len()
        )));
    }
    let nodes = shard_nodes(grid.node_count(), index, count)?;
    let states = grid.node_states();
    let rows =
        node_rows(definition, &states[nodes.clone()], options, progress).into_iter().collect::<Result<Vec<_>>>()?;
    Ok(Shard { nodes, rows })
}

/// The coefficients of each of the morph states `states` (in the order of [`keys`]), solved in
/// parallel, each node's own result: an error names its node's parameter values
/// ([`PanelError::AtNode`]), and the other nodes are solved all the same (what a caller writes
/// when some fail). `progress` is told how many are done after each one.
pub fn node_rows(
    definition: &AircraftDefinition,
    states: &[MorphState],
    options: &DatabaseOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Result<Vec<f64>>> {
    let done = AtomicUsize::new(0);
    states
        .par_iter()
        .map(|s| {
            let row = coefficients(definition, s.values(), options).map_err(|e| {
                let names = definition.parameters.iter().map(|p| p.name.as_str());
                let node: Vec<String> = names.zip(s.values()).map(|(n, v)| format!("{n} = {v:.6}")).collect();
                PanelError::AtNode { node: node.join(", "), source: Box::new(e) }
            });
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, states.len());
            row
        })
        .collect()
}

/// The database over `grid` in one piece.
pub fn build(
    definition: &AircraftDefinition,
    grid: &Grid,
    options: &DatabaseOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<CoefficientTables> {
    merge(definition, grid, &[build_shard(definition, grid, options, (0, 1), progress)?])
}

/// The tables of a grid from shards that together cover every node once.
pub fn merge(definition: &AircraftDefinition, grid: &Grid, shards: &[Shard]) -> Result<CoefficientTables> {
    let keys = keys(definition);
    let total = grid.node_count();
    let mut columns = vec![vec![f64::NAN; total]; keys.len()];
    let mut seen = vec![false; total];
    for shard in shards {
        if shard.nodes.end > total || shard.rows.len() != shard.nodes.len() {
            return Err(PanelError::Database(format!("a shard of nodes {:?} for a grid of {total}", shard.nodes)));
        }
        for (node, row) in shard.nodes.clone().zip(&shard.rows) {
            if seen[node] || row.len() != keys.len() {
                return Err(PanelError::Database(format!("node {node} given twice or with missing coefficients")));
            }
            seen[node] = true;
            for (column, v) in columns.iter_mut().zip(row) {
                column[node] = *v;
            }
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(PanelError::Database(format!("node {missing} is in no shard")));
    }
    let mut tables = CoefficientTables::new(grid.clone()).with_controls(definition.controls())?;
    for (key, values) in keys.into_iter().zip(columns) {
        tables.insert(key, values)?;
    }
    Ok(tables)
}

#[cfg(test)]
mod tests {
    use super::*;
    use morph_geometry::definition::SurfaceDefinition;

    /// The bounds pass the lattice's own derivatives of a plain wing and refuse a lift slope or a
    /// roll damping no potential flow of it gives. A rectangle of aspect ratio 8: lifting line
    /// 2π·8/10 = 5.03 /rad; strip theory's |Cl_p| = 2π/6 = 1.047 (exact for a rectangle).
    #[test]
    fn physical_bounds_pass_the_lattice_and_refuse_a_spike() {
        let p = morph_geometry::MorphParameters::rectangular(2.0, 0.25, 0.12);
        let surface = SurfaceDefinition::wing("wing", p);
        let wing = surface.build(&[], &[]).unwrap();
        let geometry =
            morph_geometry::Aircraft::from_surfaces("wing", vec![SurfaceDefinition::panelled(wing, 6, 12)]).unwrap();
        let lattice =
            VortexLattice::new(Lattice::new(&geometry.surfaces).unwrap(), geometry.reference, VlmOptions::default())
                .unwrap();
        let (_, d) = lattice.derivatives(&FlowCondition::new(10.0, 0.05)).unwrap();
        physical_bounds(&geometry, &d).unwrap();
        let spiked = StabilityDerivatives { alpha: Coefficients { lift: 1.31 * 5.0265, ..d.alpha }, ..d.clone() };
        assert!(matches!(physical_bounds(&geometry, &spiked), Err(PanelError::Unphysical { name: "CL_alpha", .. })));
        let damped = StabilityDerivatives {
            roll_rate: Coefficients { roll: -1.31 * std::f64::consts::FRAC_PI_3, ..d.roll_rate },
            ..d
        };
        assert!(matches!(physical_bounds(&geometry, &damped), Err(PanelError::Unphysical { name: "Cl_p", .. })));
    }
}
