//! The seam between the solvers and the flight model at a sideslip and with body rates: the
//! lattice in the loop, the AVL flight model and a database's table model give the body forces
//! and moments of the lattice's own solve of the same state. The expected values are built here
//! without the adapter: the lattice's body-axis coefficients (`Loads::body`), and the profile drag
//! along the relative wind.

use approx::assert_relative_eq;
use morph_dynamics_core::aero::{AeroInput, AeroLoads, AeroModel, Controls, TableAero};
use morph_dynamics_core::morph::{MorphState, Morphing};
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::{AvlGeometry, AvlMass, Lattice, Reference};
use morph_panel::flight::avl::LatticeAero;
use morph_panel::flight::database::{self, DatabaseOptions};
use morph_panel::flight::in_the_loop::{LatticeInTheLoop, LoopOptions, Refresh};
use morph_panel::{FlowCondition, VlmOptions, VortexLattice};
use nalgebra::Vector3;
use std::path::Path;

const BETA: f64 = 0.1;

fn input(speed: f64, alpha: f64, beta: f64, rates: Vector3<f64>, density: f64, morph: MorphState) -> AeroInput {
    let velocity = speed * Vector3::new(alpha.cos() * beta.cos(), beta.sin(), alpha.sin() * beta.cos());
    AeroInput::from_velocity(&velocity, rates, density, Controls::default(), morph).unwrap()
}

/// The lattice's own body loads at `flow` (lengths in metres per `unit`), with `cd0` along the
/// wind, in SI.
fn lattice_loads(model: &VortexLattice, flow: &FlowCondition, reference: &Reference, unit: f64, cd0: f64) -> AeroLoads {
    let s = model.solve(flow).unwrap();
    let [cx, cy, cz, cl, cm, cn] = s.total.body;
    let qs = flow.dynamic_pressure() * reference.area * unit * unit;
    let wind = Vector3::new(flow.alpha.cos() * flow.beta.cos(), flow.beta.sin(), flow.alpha.sin() * flow.beta.cos());
    AeroLoads {
        force: Vector3::new(cx, cy, cz) * qs - wind * (cd0 * qs),
        moment: Vector3::new(cl * reference.span, cm * reference.chord, cn * reference.span) * (qs * unit),
    }
}

fn assert_same(got: &AeroLoads, want: &AeroLoads, scale: f64) {
    assert_relative_eq!(got.force, want.force, epsilon = 1e-9 * scale);
    assert_relative_eq!(got.moment, want.moment, epsilon = 1e-9 * scale);
}

/// The case: the default aircraft at β = 0.1 with rates. The side force was
/// −0.02785 qS against the lattice's −0.02404 qS when the flight model read the lattice's body-y
/// C_Y as a wind-axis one.
#[test]
fn the_lattice_in_the_loop_gives_the_lattices_own_body_loads() {
    let file = AircraftDefinition::thesis_mav();
    let p = [0.2, 0.6];
    let state = MorphState::new(&p).unwrap();
    let options = LoopOptions::default().with_refresh(Refresh::EveryEvaluation);
    let model = LatticeInTheLoop::new(&file, Morphing::fixed(state).unwrap(), options).unwrap();
    let rates = Vector3::new(0.3, -0.2, 0.15);
    let i = input(18.0, 0.05, BETA, rates, 1.2, state);
    let got = model.loads(&i).unwrap();

    let cg = file.centre_of_gravity(&p).unwrap();
    let geometry = file.geometry(&p, cg).unwrap();
    let lattice =
        VortexLattice::new(Lattice::new(&geometry.surfaces).unwrap(), geometry.reference, VlmOptions::default())
            .unwrap();
    let flow = FlowCondition { beta: BETA, rates, density: 1.2, ..FlowCondition::new(18.0, 0.05) };
    let want = lattice_loads(&lattice, &flow, &geometry.reference, 1.0, file.cd0);
    let qs = i.dynamic_pressure() * geometry.reference.area;
    assert_same(&got, &want, qs);
    // The side force alone, as the issue states it: the lattice's C_Y plus the profile drag's share.
    assert_relative_eq!(got.force.y / qs, want.force.y / qs, epsilon = 1e-9);
    assert!(want.force.y / qs < -0.01, "a side force to the left at β > 0: {}", want.force.y / qs);
}

/// The AVL flight model of the repository's small plane, at β = 0.1 with rates: the lattice's
/// body loads in the mass file's air and units, with `CDp` along the wind.
#[test]
fn the_avl_flight_model_gives_the_lattices_own_body_loads() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/data");
    let geometry = AvlGeometry::read(&data.join("plane.avl")).unwrap();
    let mass = AvlMass::read(&data.join("plane.mass")).unwrap();
    let aero = LatticeAero::new(&geometry, &mass, None).unwrap();
    let rates = Vector3::new(-0.4, 0.25, 0.3);
    let i = input(12.0, 0.07, BETA, rates, 0.9, MorphState::default());
    let got = aero.loads(&i).unwrap();
    let unit = mass.length_unit;
    let flow =
        FlowCondition { beta: BETA, rates: rates * unit, density: mass.density, ..FlowCondition::new(12.0, 0.07) };
    let reference = Reference { point: mass.cg_in_file_units(), ..geometry.reference };
    let want = lattice_loads(aero.lattice(), &flow, &reference, unit, geometry.cdp);
    assert_same(&got, &want, flow.dynamic_pressure() * reference.area * unit * unit);
}

/// A database's table model at a node shape: its body side force, roll and yaw moment change with
/// β, p and r as the lattice's own body loads do (central differences of both, 1e-6 relative,
/// the differences' error). Reading the lattice's body-y C_Yβ as a wind-axis one moved the side
/// force's β slope by C_D, a tenth of it.
#[test]
fn a_database_gives_the_lattices_own_lateral_slopes() {
    let file = AircraftDefinition::thesis_mav();
    let p = [0.0, 0.4];
    let state = MorphState::new(&p).unwrap();
    let grid = database::grid(&file).unwrap();
    let options = DatabaseOptions::default();
    let tables = database::build(&file, &grid, &options, &|_, _| {}).unwrap();
    let reference = file.reference_at(&p).unwrap();
    let aero = TableAero::new(tables, reference, &[]).unwrap();

    let cg = file.centre_of_gravity(&p).unwrap();
    let geometry = file.geometry(&p, cg).unwrap();
    let lattice =
        VortexLattice::new(Lattice::new(&geometry.surfaces).unwrap(), geometry.reference, VlmOptions::default())
            .unwrap();
    let (speed, alpha, h) = (file.cruise.speed, options.alpha, 1e-5);
    let table = |beta: f64, rates: Vector3<f64>| aero.loads(&input(speed, alpha, beta, rates, 1.2, state)).unwrap();
    let own = |beta: f64, rates: Vector3<f64>| {
        let flow = FlowCondition { beta, rates, density: 1.2, ..FlowCondition::new(speed, alpha) };
        lattice_loads(&lattice, &flow, &geometry.reference, 1.0, file.cd0)
    };
    let slope = |f: &dyn Fn(f64, Vector3<f64>) -> AeroLoads, k: usize| {
        let at = |s: f64| if k == 0 { f(s, Vector3::zeros()) } else { f(0.0, Vector3::ith(k - 1, s)) };
        let (up, down) = (at(h), at(-h));
        let per = |a: Vector3<f64>, b: Vector3<f64>| (a - b) / (2.0 * h);
        (per(up.force, down.force), per(up.moment, down.moment))
    };
    for k in [0, 1, 3] {
        let ((tf, tm), (of, om)) = (slope(&table, k), slope(&own, k));
        assert_relative_eq!(tf.y, of.y, max_relative = 1e-6);
        assert_relative_eq!(tm.x, om.x, max_relative = 1e-6);
        assert_relative_eq!(tm.z, om.z, max_relative = 1e-6);
    }
}
