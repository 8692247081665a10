//! The drag tables against the lattice they come from: the swept glider
//! (`examples/data/aircraft/swept_glider.json`) with computed polars on its wing and tail, its
//! drag at flight conditions the fit did not sample, on a node and between nodes.

use morph_dynamics_core::drag::Air;
use morph_dynamics_core::morph::MorphState;
use morph_dynamics_core::table::{Axis, Grid};
use morph_geometry::definition::{AircraftDefinition, ComputedPolar, PolarModel};
use morph_geometry::Lattice;
use morph_panel::flight::{drag, polars};
use morph_panel::{FlowCondition, VlmOptions, VortexLattice};

fn glider() -> AircraftDefinition {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/data/aircraft/swept_glider.json");
    let mut d = AircraftDefinition::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    for s in &mut d.surfaces {
        s.polar = Some(PolarModel::Computed { computed: ComputedPolar::default() });
    }
    d.cd0 = 0.01;
    d
}

/// The lattice's drag coefficient (induced and viscous) at shape `p`, α, elevator and speed, plus
/// the constant.
fn lattice_drag(d: &AircraftDefinition, p: &[f64], alpha: f64, elevator: f64, speed: f64) -> f64 {
    let cg = d.centre_of_gravity(p).unwrap();
    let g = polars::geometry(d, p, cg).unwrap();
    let vlm = VortexLattice::new(Lattice::new(&g.surfaces).unwrap(), g.reference, VlmOptions::default()).unwrap();
    let air = morph_dynamics_core::atmosphere::isa(d.cruise.altitude).unwrap();
    let flow = FlowCondition { density: air.density, viscosity: air.viscosity, ..FlowCondition::new(speed, alpha) }
        .with_control("elevator", elevator);
    vlm.solve(&flow).unwrap().total.coefficients.drag + d.cd0
}

/// On a node, at α 5° and an elevator of −4° and at 12 m/s (neither the fit's angles nor its
/// cruise speed), the tables' drag is the lattice's within 0.5 % (−0.13 % when written): the
/// fit's quadratic and the strips' lift planes hold between the fit's angles. Between nodes (span
/// 0.5, sweep 0.1, the middle of a cell) within 1 % (−0.26 %): the multilinear blend of the corner
/// nodes' drags.
#[test]
fn the_tables_drag_is_the_lattices() {
    let d = glider();
    let grid = Grid::new(vec![
        Axis::new("span", vec![0.0, 1.0]).unwrap(),
        Axis::new("sweep", vec![0.0, 0.2]).unwrap(),
        Axis::new("dihedral", vec![0.0524, 0.1]).unwrap(),
    ])
    .unwrap();
    let tables = drag::build(&d, &grid, &|_, _| {}).unwrap();
    let air = morph_dynamics_core::atmosphere::isa(d.cruise.altitude).unwrap();
    let (alpha, elevator, speed) = (5f64.to_radians(), -4f64.to_radians(), 12.0);
    let flight = Air { airspeed: speed, density: air.density, viscosity: air.viscosity };
    for (p, tolerance) in [([1.0, 0.2, 0.0524], 0.005), ([0.5, 0.1, 0.0524], 0.01)] {
        let ours = tables.drag(&MorphState::new(&p).unwrap(), alpha, elevator, &flight).unwrap();
        let reference = lattice_drag(&d, &p, alpha, elevator, speed);
        let error = ours.total() / reference - 1.0;
        assert!(error.abs() < tolerance, "{p:?}: {} against the lattice's {reference} ({error:+.4})", ours.total());
        assert!(ours.profile > 0.005 && ours.induced > 0.0, "{ours:?}");
    }
}
