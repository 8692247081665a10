//! The vortex lattice against AVL 3.32 on public AVL files (`tests/data/avl`, with AVL's own output
//! beside each file and the commands that made it in its README).
//!
//! Every quantity AVL prints — CL, CD, CY, the stability-axis moments, CLff, CDff, CYff, e, every
//! derivative in the α, β, p, q, r and control columns, and Xnp — must lie within 1 % of AVL's
//! value or within 10⁻⁴ of it, and have its sign where |AVL| > 10⁻⁴. (AVL prints the totals to
//! 10⁻⁵ and the derivatives to 10⁻⁶, but runs in single precision, and its camber slopes are Akima
//! fits of the NACA mean line, which the closed form here differs from by up to 10⁻³ near the
//! maximum camber.) Measured: all 160 quantities of the four cases pass; 142 are within 0.5 %,
//! 145 within 1 %, and the other 15 are below 10⁻³ in size and within 5·10⁻⁵ of AVL's
//! (`validation_report` counts them).

use morph_geometry::{read_avl_print, AvlGeometry};
use morph_panel::{avl_quantities, FlowCondition, VlmOptions, VortexLattice};
use std::collections::HashMap;
use std::path::Path;

fn check(file: &str, alpha_deg: f64, beta_deg: f64) {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl");
    let geometry = AvlGeometry::read(&folder.join(format!("{file}.avl"))).unwrap();
    let text = std::fs::read_to_string(folder.join(format!("{file}_alpha{alpha_deg}_beta{beta_deg}.txt"))).unwrap();
    let (avl, controls) = read_avl_print(&text);
    let avl: HashMap<String, f64> = avl.into_iter().collect();
    let model = VortexLattice::new(geometry.lattice().unwrap(), geometry.reference, VlmOptions::avl()).unwrap();
    assert_eq!(model.lattice().controls.iter().map(|c| c.name.clone()).collect::<Vec<_>>(), controls);
    let flow = FlowCondition { beta: beta_deg.to_radians(), ..FlowCondition::new(1.0, alpha_deg.to_radians()) };
    let (s, d) = model.derivatives(&flow).unwrap();
    // These files have no polar: their CDvis is zero here and in AVL, and not counted.
    let ours: Vec<(String, f64)> =
        avl_quantities(&s, &d, flow.alpha).into_iter().filter(|(k, _)| k != "CDvis").collect();
    let mut failures = Vec::new();
    for (name, value) in &ours {
        let reference = *avl.get(name).unwrap_or_else(|| panic!("AVL prints {name}"));
        let tolerance = (0.01 * reference.abs()).max(1e-4);
        let sign_differs = reference.abs() > 1e-4 && value.signum() != reference.signum();
        if !((value - reference).abs() <= tolerance) || sign_differs {
            failures.push(format!("{name}: AVL {reference}, here {value}"));
        }
    }
    assert_eq!(ours.len(), 37 + 6 * controls.len(), "quantities compared");
    assert!(failures.is_empty(), "{file} at α = {alpha_deg}°, β = {beta_deg}°: {failures:#?}");
}

#[test]
fn dihedral_cambered_wing_at_zero_incidence() {
    check("dihedral_4412", 0.0, 2.0);
}

#[test]
fn dihedral_cambered_wing_at_four_degrees() {
    check("dihedral_4412", 4.0, 2.0);
}

#[test]
fn wing_tail_fin_and_elevator_at_zero_incidence() {
    check("wing_tail_elevator", 0.0, 2.0);
}

#[test]
fn wing_tail_fin_and_elevator_at_four_degrees() {
    check("wing_tail_elevator", 4.0, 2.0);
}
