//! The aircraft definition through the whole chain: the shipped file reads and writes back, bad
//! files name their field, the database of a definition is its lattice's solution node by node and
//! the same whole or in shards, and the aircraft it defines trims and has named modes.

use approx::assert_relative_eq;
use morph_dynamics::control::level::level_flight;
use morph_dynamics::control::linearize::Scheme;
use morph_dynamics::control::modes::{modes_by_states, ModeKind};
use morph_dynamics::control::six_dof::{linearize_six_dof, Positions};
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::{AeroInput, Controls, TableAero};
use morph_dynamics::dynamics::coefficient::{Coefficient, Load, Variable};
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::morph::{MorphState, Morphing};
use morph_dynamics::dynamics::nalgebra::Vector3;
use morph_dynamics::dynamics::table::{Axis, Bounds, CoefficientTables, Grid};
use morph_dynamics::geometry::definition::{AircraftDefinition, ControlDefinition, Value};
use morph_dynamics::geometry::{GeometryError, Lattice};
use morph_dynamics::panel::flight::database::{self, DatabaseOptions, Method};
use morph_dynamics::panel::{FlowCondition, VlmOptions, VortexLattice};
use proptest::prelude::*;

const GLIDER: &str = include_str!("../examples/data/aircraft/swept_glider.json");

fn glider() -> AircraftDefinition {
    AircraftDefinition::from_json(GLIDER).unwrap()
}

/// A coarse grid: two points per parameter.
fn coarse(def: &AircraftDefinition) -> Grid {
    Grid::new(def.parameters.iter().map(|p| Axis::new(&p.name, vec![p.min, p.max]).unwrap()).collect()).unwrap()
}

#[test]
fn the_shipped_file_reads_and_writes_back() {
    let def = glider();
    assert_eq!(def.parameters.len(), 3);
    assert_eq!(def.controls(), ["aileron", "elevator", "rudder"]);
    assert_eq!(AircraftDefinition::from_json(&def.to_json().unwrap()).unwrap(), def);
}

#[test]
fn bad_files_name_the_field_and_the_reason() {
    let field = |text: &str| match AircraftDefinition::from_json(text) {
        Err(GeometryError::Definition { field, reason }) => format!("{field}: {reason}"),
        other => panic!("expected a definition error, got {other:?}"),
    };
    let misspelt = GLIDER.replace("\"per\": { \"span\": 0.4 }", "\"per\": { \"spam\": 0.4 }");
    assert!(field(&misspelt).starts_with("surfaces[0].shape.span.per.spam: names no morph parameter"));
    let heavy = GLIDER.replace("\"mass\": 0.9,", "\"mass\": -0.9,");
    assert!(field(&heavy).starts_with("mass[0].mass"));
    let range = GLIDER.replace("\"default\": 0.0524", "\"default\": 0.5");
    assert!(field(&range).starts_with("parameters[2].default"));
    let missing = GLIDER.replace("\"root_chord\": 0.22,", "");
    assert!(field(&missing).contains("missing field `root_chord`"), "{}", field(&missing));
    // A misspelt key is refused with its path; a wrong-length array names its field.
    let unknown = GLIDER.replacen("\"root_chord\": 0.22,", "\"root_chrod\": 0.22, \"root_chord\": 0.22,", 1);
    let message = field(&unknown);
    assert!(message.starts_with("surfaces[0].shape") && message.contains("unknown field `root_chrod`"), "{message}");
    let long = GLIDER.replacen("\"inertia\": [", "\"inertia\": [0.0, ", 1);
    let message = field(&long);
    assert!(message.starts_with("mass[0].inertia") && message.contains("trailing"), "{message}");
    let folded = GLIDER.replace("\"sweep\": 0.35", "\"sweep\": 1.6");
    assert!(field(&folded).starts_with("surfaces[2]"), "{}", field(&folded));
    // A left half that does not share the right's root section.
    let mut def = glider();
    let mut left = def.surfaces[0].shape.clone();
    left.root_chord = Value::Fixed(0.3);
    def.surfaces[0].left = Some(left);
    match def.validate() {
        Err(GeometryError::Definition { field, reason }) => {
            assert!(field.starts_with("surfaces[0]") && reason.contains("share their root"), "{field}: {reason}");
        }
        other => panic!("{other:?}"),
    }
}

/// Legal but suspicious: a mass 10²⁰ m away and a chord of 4·10⁹ m are named by the warnings; the
/// shipped file has none.
#[test]
fn far_off_dimensions_are_warned_of() {
    assert!(glider().warnings().unwrap().is_empty());
    let mut def = glider();
    def.mass[0].position[0] = Value::Fixed(1e20);
    def.surfaces[1].shape.root_chord = Value::Fixed(4e9);
    def.surfaces[1].shape.tip_chord = Value::Fixed(4e9);
    let warnings = def.warnings().unwrap();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].starts_with("mass[0]") && warnings[1].starts_with("surfaces[1]"), "{warnings:?}");
}

/// At a node the table holds what the lattice of that shape, solved about that shape's centre of
/// gravity, gives (to the last digit: it is the same solve).
#[test]
fn the_database_is_the_lattice_at_every_node() {
    let def = glider();
    let grid = coarse(&def);
    let options = DatabaseOptions::default();
    let tables = database::build(&def, &grid, &options, &|_, _| {}).unwrap();
    let node = [1.0, 0.0, 0.1745];
    let cg = def.centre_of_gravity(&node).unwrap();
    let geometry = def.geometry(&node, cg).unwrap();
    let lattice =
        VortexLattice::new(Lattice::new(&geometry.surfaces).unwrap(), geometry.reference, VlmOptions::default())
            .unwrap();
    let (_, d) = lattice.derivatives(&FlowCondition::new(def.cruise.speed, options.alpha)).unwrap();
    let at = |key| tables.at(&key, &MorphState::new(&node).unwrap(), Bounds::Error).unwrap();
    assert_relative_eq!(at(Coefficient::of(Load::Lift, Variable::Alpha)), d.alpha.lift, max_relative = 1e-12);
    assert_relative_eq!(at(Coefficient::of(Load::Roll, Variable::Beta)), d.beta.roll, max_relative = 1e-12);
    assert_relative_eq!(at(Coefficient::of(Load::Yaw, Variable::YawRate)), d.yaw_rate.yaw, max_relative = 1e-12);
    let aileron = d.controls.iter().find(|(n, _)| n == "aileron").unwrap().1;
    assert_relative_eq!(at(Coefficient::of(Load::Roll, Variable::Control(0))), aileron.roll, max_relative = 1e-12);
    assert_relative_eq!(at(Coefficient::ReferenceSpan), geometry.reference.span, max_relative = 1e-12);
    // Dihedral gives the wing its roll stiffness: C_lβ more negative at 10° than at 0°.
    let flat =
        tables.at(&Coefficient::of(Load::Roll, Variable::Beta), &MorphState::from([1.0, 0.0, 0.0]), Bounds::Error);
    assert!(at(Coefficient::of(Load::Roll, Variable::Beta)) < flat.unwrap() - 0.01);
    // The long CSV reads back to the same tables.
    let back = CoefficientTables::from_csv(&tables.to_csv("round trip"), grid.clone(), def.controls()).unwrap();
    for key in tables.keys() {
        for (a, b) in back.values(key).unwrap().iter().zip(tables.values(key).unwrap()) {
            assert_relative_eq!(a, b, max_relative = 1e-11);
        }
    }
}

/// A database at a Mach number is the Prandtl–Glauert lattice's at every node (its lift slope
/// above the incompressible one and below 1/β times it), a surface polar's profile drag joins its
/// drag, and the panel method refuses a Mach number.
#[test]
fn the_database_takes_mach_and_surface_polars() {
    let mut def = glider();
    let node = [1.0, 0.0, 0.1745];
    let slope = |def: &AircraftDefinition, mach: f64| {
        let options = DatabaseOptions::default().with_mach(mach);
        let keys = database::keys(def);
        let values = database::coefficients(def, &node, &options).unwrap();
        let k = keys.iter().position(|k| *k == Coefficient::of(Load::Lift, Variable::Alpha)).unwrap();
        let d = keys.iter().position(|k| *k == Coefficient::of(Load::Drag, Variable::Constant)).unwrap();
        (values[k], values[d])
    };
    let (incompressible, drag) = slope(&def, 0.0);
    let beta = (1.0f64 - 0.5 * 0.5).sqrt();
    let (compressible, _) = slope(&def, 0.5);
    assert!(compressible > incompressible && compressible < incompressible / beta, "{compressible} {incompressible}");
    def.surfaces[0].polar =
        Some(morph_dynamics::geometry::definition::PolarModel::Typed([-0.5, 0.02, 0.2, 0.01, 1.2, 0.03]));
    let (_, with_polar) = slope(&def, 0.0);
    // At zero lift the wing's strips sit near their polar's minimum drag, 0.01 on its area.
    assert!(with_polar > drag + 0.005, "{with_polar} against {drag}");
    let panel = DatabaseOptions::default().with_method(Method::Panel).with_mach(0.3);
    assert!(database::coefficients(&def, &node, &panel).is_err());
}

#[test]
fn shards_merge_into_the_whole_database() {
    let def = glider();
    let grid = coarse(&def);
    let options = DatabaseOptions::default();
    let whole = database::build(&def, &grid, &options, &|_, _| {}).unwrap();
    let shards: Vec<_> =
        (0..3).map(|i| database::build_shard(&def, &grid, &options, (i, 3), &|_, _| {}).unwrap()).collect();
    assert_eq!(database::merge(&def, &grid, &shards).unwrap(), whole);
    assert!(database::merge(&def, &grid, &shards[..2]).is_err(), "a missing shard");
    assert!(database::merge(
        &def,
        &grid,
        &[shards[0].clone(), shards[0].clone(), shards[1].clone(), shards[2].clone()]
    )
    .is_err());
    assert!(database::build_shard(&def, &grid, &options, (3, 3), &|_, _| {}).is_err());
}

/// The aircraft the definition defines, with its database, trims in level flight (every balance to
/// 1e-8 of the weight), and its eight rigid-body roots are named.
#[test]
fn the_defined_aircraft_trims_and_has_its_modes() {
    let def = glider();
    let tables = database::build(&def, &coarse(&def), &DatabaseOptions::default(), &|_, _| {}).unwrap();
    let state = definition::morph_state(&def, &[("sweep", 0.2)]).unwrap();
    let reference = [Coefficient::ReferenceArea, Coefficient::ReferenceChord, Coefficient::ReferenceSpan]
        .map(|k| tables.at(&k, &state, Bounds::Error).unwrap());
    let aero = TableAero::new(tables, reference, &[]).unwrap();
    let aircraft = definition::aircraft(&def, Morphing::fixed(state).unwrap(), aero).unwrap();
    let target =
        TrimTarget { airspeed: def.cruise.speed, altitude: def.cruise.altitude, flight_path_angle: 0.0, time: 0.0 };
    let t = trim(&aircraft, &target, &TrimBounds::default()).unwrap();
    let dx = aircraft.derivative(0.0, &t.state, &t.controls).unwrap();
    assert!(dx.fixed_rows::<6>(0).amax() < 1e-8, "{dx} at {:?}", t.state);
    let states = ["u", "v", "w", "p", "q", "r", "phi", "theta"];
    let full = linearize_six_dof(&aircraft, &t.state, &t.controls, 0.0, Positions::Dropped, Scheme::Central).unwrap();
    let modes = modes_by_states(&full.select(&states, &["elevator"]).unwrap().a, &states).unwrap();
    for kind in [ModeKind::ShortPeriod, ModeKind::Phugoid, ModeKind::DutchRoll, ModeKind::Roll, ModeKind::Spiral] {
        assert_eq!(modes.iter().filter(|m| m.kind == kind).count(), 1, "{kind:?} in {modes:?}");
    }
    // Sweeping moves the battery aft: the centre of gravity at 0.2 rad is behind the default one.
    assert!(definition::cg_offset(&def, &state).unwrap().x < -0.05);
}

/// A control that is no primary channel (a flap) is tabulated and flown as a channel of its own,
/// and a surface cut at four control ends still panels with few strips.
#[test]
fn any_set_of_controls_panels_and_flies() {
    let mut def = glider();
    let flap =
        ControlDefinition { name: "flap".into(), from: 0.1, to: 0.5, hinge: 0.7, gain: 1.0, duplicate_sign: 1.0 };
    def.surfaces[0].controls.push(flap);
    def.surfaces[0].lattice.spanwise = 6;
    def.validate().unwrap();
    assert_eq!(def.controls(), ["aileron", "flap", "elevator", "rudder"]);
    let tables = database::build(&def, &coarse(&def), &DatabaseOptions::default(), &|_, _| {}).unwrap();
    let flap_lift = tables.key("CL_delta_flap").unwrap();
    let state = definition::morph_state(&def, &[]).unwrap();
    assert!(tables.at(&flap_lift, &state, Bounds::Error).unwrap() > 0.5, "a trailing-edge flap adds lift");
    let cl_flap = tables.at(&flap_lift, &state, Bounds::Error).unwrap();
    let aero = TableAero::new(tables, [1.0; 3], &[]).unwrap();
    assert_eq!(aero.channels().collect::<Vec<_>>(), ["elevator", "aileron", "rudder", "flap"]);
    let flap_channel = aero.channel("flap").unwrap();
    // The flap's lift is its derivative times its deflection, on top of everything else.
    let input = |flap: f64| {
        let mut controls = Controls { elevator: 0.02, aileron: 0.01, ..Controls::default() };
        controls.set_surface(flap_channel, flap).unwrap();
        AeroInput::from_velocity(&Vector3::new(15.0, 0.5, 1.0), Vector3::new(0.1, 0.2, 0.05), 1.2, controls, state)
            .unwrap()
    };
    let [up, down] = [0.0, 0.1].map(|flap| aero.coefficients(&input(flap)).unwrap());
    assert_relative_eq!(down[0] - up[0], 0.1 * cl_flap, max_relative = 1e-12);
    let aircraft = definition::aircraft(&def, Morphing::fixed(state).unwrap(), aero).unwrap();
    let target =
        TrimTarget { airspeed: def.cruise.speed, altitude: def.cruise.altitude, flight_path_angle: 0.0, time: 0.0 };
    assert!(trim(&aircraft, &target, &TrimBounds::default()).is_ok());
}

/// The numbers of the shipped file, replaceable one at a time.
fn numbers_of(text: &str) -> Vec<std::ops::Range<usize>> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k].is_ascii_digit() || (bytes[k] == b'-' && bytes.get(k + 1).is_some_and(u8::is_ascii_digit)) {
            let start = k;
            k += 1;
            while k < bytes.len() && (bytes[k].is_ascii_digit() || b".eE-+".contains(&bytes[k])) {
                k += 1;
            }
            out.push(start..k);
        } else {
            k += 1;
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A mutated aircraft file (a number replaced by any other, or a cut with junk inserted) reads
    /// as a definition or an error, never a panic; one that reads builds its default shape's
    /// lattice and warnings or says why not.
    #[test]
    fn mutated_aircraft_files_never_panic(
        which in 0usize..1000,
        value in prop_oneof![Just(0.0), Just(-1.0), Just(1e300), Just(-1e-300), -1e3f64..1e3],
        cut in 0usize..4000,
        junk in "[a-z0-9{}\\[\\],:\" .-]{0,12}",
        numeric in any::<bool>(),
    ) {
        let text = if numeric {
            let numbers = numbers_of(GLIDER);
            let r = numbers[which % numbers.len()].clone();
            format!("{}{value:e}{}", &GLIDER[..r.start], &GLIDER[r.end..])
        } else {
            let cut = (0..=cut.min(GLIDER.len())).rev().find(|&i| GLIDER.is_char_boundary(i)).unwrap_or(0);
            format!("{}{junk}{}", &GLIDER[..cut], &GLIDER[cut..])
        };
        if let Ok(def) = AircraftDefinition::from_json(&text) {
            let _ = def.warnings();
            if let Ok(cg) = def.centre_of_gravity(&def.defaults()) {
                if let Ok(g) = def.geometry(&def.defaults(), cg) {
                    let _ = Lattice::new(&g.surfaces);
                }
            }
        }
    }

    /// Shards of any count cover the nodes once each, in order.
    #[test]
    fn shards_cover_every_node_once(total in 0usize..500, count in 1usize..40) {
        let mut next = 0;
        for i in 0..count {
            let r = database::shard_nodes(total, i, count).unwrap();
            prop_assert_eq!(r.start, next);
            next = r.end;
        }
        prop_assert_eq!(next, total);
    }
}

/// The glider with its left wing half on a span parameter of its own, `left_span` (its tip mass
/// with it): asymmetric span morphing.
fn asymmetric_glider() -> AircraftDefinition {
    glider().with_left_half_on("wing", "span", "left_span", &["left tip"]).unwrap()
}

/// The lattice of the asymmetric shape, whole: with equal halves it is the symmetric glider (every
/// coefficient of the database row to 1e-9), the mirror-image morph flips the lateral loads and
/// keeps the longitudinal ones (1e-9), and extending the right tip alone rolls the aircraft left.
#[test]
fn asymmetric_morphs_are_the_lattice_of_the_asymmetric_shape() {
    let (sym, asym) = (glider(), asymmetric_glider());
    let options = DatabaseOptions::default();
    let keys: Vec<String> = database::keys(&asym).iter().map(|k| k.name(&asym.controls())).collect();
    let row = |def: &AircraftDefinition, p: &[f64]| database::coefficients(def, p, &options).unwrap();
    let (a, b) = (row(&sym, &[0.6, 0.2, 0.1]), row(&asym, &[0.6, 0.2, 0.1, 0.6]));
    for ((x, y), name) in a.iter().zip(&b).zip(&keys) {
        assert!(approx::relative_eq!(x, y, epsilon = 1e-9, max_relative = 1e-9), "{name}: {x} against {y}");
    }
    let value = |row: &[f64], name: &str| row[keys.iter().position(|k| k == name).unwrap()];
    let (right, left) = (row(&asym, &[1.0, 0.2, 0.1, 0.0]), row(&asym, &[0.0, 0.2, 0.1, 1.0]));
    for name in ["CL0", "CD0", "Cm0", "CL_alpha", "Cm_alpha"] {
        assert_relative_eq!(value(&right, name), value(&left, name), epsilon = 1e-9, max_relative = 1e-9);
    }
    for name in ["CY0", "Cl0", "Cn0", "Cl_alpha", "Cn_alpha"] {
        assert_relative_eq!(value(&right, name), -value(&left, name), epsilon = 1e-9, max_relative = 1e-9);
    }
    assert!(value(&right, "Cl0") < -1e-3, "Cl0 {}", value(&right, "Cl0"));
    // The panel method's closed mesh joins the halves at their shared root, controls and all.
    let panel = DatabaseOptions::default().with_method(Method::Panel);
    let (a, b) = (
        database::coefficients(&sym, &[0.6, 0.2, 0.1], &panel).unwrap(),
        database::coefficients(&asym, &[0.6, 0.2, 0.1, 0.6], &panel).unwrap(),
    );
    for (x, y) in a.iter().zip(&b) {
        assert_relative_eq!(x, y, epsilon = 1e-9, max_relative = 1e-9);
    }
}

/// An asymmetric shape flies level with every control: with the right tip extended the trim holds
/// all six accelerations to 1e-8 with aileron against the longer half's roll, and names every mode.
#[test]
fn an_asymmetric_shape_trims_with_every_control() {
    let def = asymmetric_glider();
    let tables = database::build(&def, &coarse(&def), &DatabaseOptions::default(), &|_, _| {}).unwrap();
    let state = definition::morph_state(&def, &[("span", 1.0)]).unwrap();
    let aero = TableAero::new(tables, [1.0; 3], &definition::constants(&def).unwrap()).unwrap();
    let aircraft = definition::aircraft(&def, Morphing::fixed(state).unwrap(), aero).unwrap();
    let target =
        TrimTarget { airspeed: def.cruise.speed, altitude: def.cruise.altitude, flight_path_angle: 0.0, time: 0.0 };
    let level = level_flight(&aircraft, &target, &TrimBounds::default(), None).unwrap();
    let dx = aircraft.derivative(0.0, &level.trim.state, &level.trim.controls).unwrap();
    for k in 0..6 {
        assert!(dx[k].abs() < 1e-8, "acceleration {k}: {}", dx[k]);
    }
    // The longer right half rolls the aircraft left; the aileron (right trailing edge down
    // positive) answers with the right trailing edge up.
    assert!(level.trim.controls.aileron < -0.01, "aileron {}", level.trim.controls.aileron);
    for kind in [ModeKind::ShortPeriod, ModeKind::Phugoid, ModeKind::DutchRoll, ModeKind::Roll, ModeKind::Spiral] {
        assert_eq!(level.modes.iter().filter(|m| m.kind == kind).count(), 1, "{kind:?} in {:?}", level.modes);
    }
}
