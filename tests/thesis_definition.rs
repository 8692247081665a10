//! The thesis MAV as an aircraft file (`examples/data/aircraft/thesis_mav.json`) against the
//! built-in default aircraft: the same moving masses, the same database and the same trims and
//! longitudinal modes, to 1e-9 (the two paths differ only in the order of floating-point
//! operations).

use morph_dynamics::control::longitudinal::linearize_longitudinal;
use morph_dynamics::control::modes::modes;
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::database::{self, DatabaseOptions, COEFFICIENTS};
use morph_dynamics::dynamics::aero::TableAero;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::mav::{ThesisMav, CRUISE_ALTITUDE, CRUISE_SPEED};
use morph_dynamics::dynamics::morph::{MorphState, Morphing};
use morph_dynamics::dynamics::schedule::{Profile, Schedule};
use morph_dynamics::dynamics::table::Bounds;
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::panel::database as any;
use std::sync::OnceLock;

fn file() -> AircraftDefinition {
    AircraftDefinition::from_json(include_str!("../examples/data/aircraft/thesis_mav.json")).unwrap()
}

/// The tables of `t` that the built-in database holds.
fn thirteen(
    t: &morph_dynamics::dynamics::table::CoefficientTables,
) -> morph_dynamics::dynamics::table::CoefficientTables {
    let mut out = morph_dynamics::dynamics::table::CoefficientTables::new(t.grid().clone())
        .with_controls(t.controls().to_vec())
        .unwrap();
    for key in COEFFICIENTS {
        out.insert(key, t.values(&key).unwrap().to_vec()).unwrap();
    }
    out
}

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * (1.0 + a.abs().max(b.abs()))
}

/// Both databases over the thesis grid, built once.
fn tables(
) -> &'static (morph_dynamics::dynamics::table::CoefficientTables, morph_dynamics::dynamics::table::CoefficientTables) {
    static TABLES: OnceLock<(
        morph_dynamics::dynamics::table::CoefficientTables,
        morph_dynamics::dynamics::table::CoefficientTables,
    )> = OnceLock::new();
    TABLES.get_or_init(|| {
        let grid = database::thesis_grid();
        let built_in = database::build(&ThesisMav::default(), &grid, &DatabaseOptions::default(), &|_, _| {}).unwrap();
        let from_file = any::build(&file(), &grid, &any::DatabaseOptions::default(), &|_, _| {}).unwrap();
        (built_in, from_file)
    })
}

/// Through a combined sweep and span morph, the file's masses give the built-in body's mass state:
/// mass, first moment and its rates, inertia and its rate, relative angular momentum and its rate.
#[test]
fn the_file_moves_the_same_masses() {
    let (sweep, span) = (
        Schedule::transition(0.0, 0.5, 2.0, 6.0, Profile::Quintic).unwrap(),
        Schedule::ramp(0.0, 1.0, 3.0, 5.0).unwrap(),
    );
    let morphing = Morphing::from([sweep, span]);
    let built_in = ThesisMav::default().body(&morphing).unwrap();
    let from_file = definition::body(&file(), &morphing).unwrap();
    for t in [0.0, 2.5, 3.7, 4.4, 5.9, 8.0] {
        let (a, b) = (built_in.mass_state(t), from_file.mass_state(t));
        assert!(close(a.mass, b.mass, 1e-12));
        for (x, y) in [
            (a.first_moment, b.first_moment),
            (a.first_moment_rate, b.first_moment_rate),
            (a.first_moment_acceleration, b.first_moment_acceleration),
            (a.relative_momentum, b.relative_momentum),
            (a.relative_momentum_rate, b.relative_momentum_rate),
        ] {
            assert!((x - y).amax() < 1e-12, "t = {t}: {x} vs {y}");
        }
        assert!((a.inertia - b.inertia).amax() < 1e-12, "t = {t}");
        assert!((a.inertia_rate - b.inertia_rate).amax() < 1e-12, "t = {t}");
    }
}

/// The file's database over the thesis grid holds the built-in database's thirteen tables.
#[test]
fn the_file_gives_the_same_database() {
    let (built_in, from_file) = tables();
    for key in COEFFICIENTS {
        let (a, b) = (built_in.values(&key).unwrap(), from_file.values(&key).unwrap());
        for (node, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(close(*x, *y, 1e-9), "{} at node {node}: {x} vs {y}", built_in.name(&key));
        }
    }
}

/// At the four end configurations the two aircraft trim alike and have the same longitudinal
/// modes, the file's aircraft flying the thirteen tables the built-in one has (its database also
/// holds the drag's change with pitch rate and elevator and every lateral table, which the
/// built-in model leaves out).
#[test]
fn the_file_trims_and_has_the_same_longitudinal_modes() {
    let (built_in, from_file) = tables();
    let mav = ThesisMav::default();
    let target = TrimTarget { airspeed: CRUISE_SPEED, altitude: CRUISE_ALTITUDE, flight_path_angle: 0.0, time: 0.0 };
    let def = file();
    for (sweep, span) in [(0.0, 0.0), (0.0, 1.0), (30f64.to_radians(), 0.0), (30f64.to_radians(), 1.0)] {
        let state = MorphState::from([sweep, span]);
        let fixed = Morphing::fixed(state).unwrap();
        let mut a = mav.aircraft(fixed).unwrap();
        a.aero = mav.aero().unwrap().with_tables(built_in.clone()).unwrap();
        let reference = a.aero.reference_at(&state).unwrap();
        let b =
            definition::aircraft(&def, fixed, TableAero::new(thirteen(from_file), reference, &[]).unwrap()).unwrap();
        let (ta, tb) =
            (trim(&a, &target, &TrimBounds::default()).unwrap(), trim(&b, &target, &TrimBounds::default()).unwrap());
        for (x, y) in ta.state.iter().zip(tb.state.iter()) {
            assert!(close(*x, *y, 1e-9), "({sweep}, {span}): trim state {x} vs {y}");
        }
        assert!(close(ta.controls.elevator, tb.controls.elevator, 1e-9));
        assert!(close(ta.controls.throttle, tb.controls.throttle, 1e-9));
        let (ma, mb) = (
            modes(&linearize_longitudinal(&a, &ta, 0.0).unwrap().a).unwrap(),
            modes(&linearize_longitudinal(&b, &tb, 0.0).unwrap().a).unwrap(),
        );
        for (x, y) in ma.iter().zip(&mb) {
            assert_eq!(x.kind, y.kind);
            assert!(close(x.eigenvalue.re, y.eigenvalue.re, 1e-8) && close(x.eigenvalue.im, y.eigenvalue.im, 1e-8));
        }
    }
    // The reference quantities of the file's tables are the wing's own, as the built-in ones.
    let s = MorphState::from([0.2, 0.3]);
    let key = morph_dynamics::dynamics::coefficient::Coefficient::ReferenceSpan;
    assert!(close(
        from_file.at(&key, &s, Bounds::Error).unwrap(),
        built_in.at(&key, &s, Bounds::Error).unwrap(),
        1e-12
    ));
}
