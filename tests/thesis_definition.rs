//! The thesis MAV as an aircraft file (`crates/geometry/data/thesis_mav.json`, the default
//! aircraft `AircraftDefinition::thesis_mav()`) against the built-in model: the same moving
//! masses as `ThesisMav`, and the database, trims and longitudinal modes that the built-in
//! database path gave before the file replaced it (`tests/data/thesis_regression.csv`), to 1e-9.

use morph_dynamics::control::longitudinal::linearize_longitudinal;
use morph_dynamics::control::modes::modes;
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::TableAero;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::mav::{ThesisMav, CRUISE_ALTITUDE, CRUISE_SPEED};
use morph_dynamics::dynamics::morph::{MorphState, Morphing};
use morph_dynamics::dynamics::schedule::{Profile, Schedule};
use morph_dynamics::dynamics::table::CoefficientTables;
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::panel::database;
use std::collections::BTreeMap;
use std::sync::OnceLock;

fn file() -> AircraftDefinition {
    AircraftDefinition::thesis_mav()
}

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * (1.0 + a.abs().max(b.abs()))
}

/// The reference numbers, by (kind, name, index).
fn reference() -> &'static BTreeMap<(String, String, usize), f64> {
    static REFERENCE: OnceLock<BTreeMap<(String, String, usize), f64>> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        include_str!("data/thesis_regression.csv")
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("kind,"))
            .map(|l| {
                let c: Vec<&str> = l.split(',').collect();
                ((c[0].to_string(), c[1].to_string(), c[2].parse().unwrap()), c[3].parse().unwrap())
            })
            .collect()
    })
}

fn expected(kind: &str, name: &str, index: usize) -> f64 {
    reference()[&(kind.to_string(), name.to_string(), index)]
}

/// The file's database over its grid (the thesis's), built once, with only the thirteen tables.
fn tables() -> &'static CoefficientTables {
    static TABLES: OnceLock<CoefficientTables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let def = file();
        let grid = database::grid(&def).unwrap();
        database::build(&def, &grid, &database::DatabaseOptions::default(), &|_, _| {})
            .unwrap()
            .select(&morph_dynamics::dynamics::mav::TABLES)
            .unwrap()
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
    let t = tables();
    for key in morph_dynamics::dynamics::mav::TABLES {
        for (node, x) in t.values(&key).unwrap().iter().enumerate() {
            let y = expected("table", &t.name(&key), node);
            assert!(close(*x, y, 1e-9), "{} at node {node}: {x} vs {y}", t.name(&key));
        }
    }
}

/// At the four end configurations the file's aircraft, flying the thirteen tables, trims as the
/// built-in one did and has its longitudinal modes.
#[test]
fn the_file_trims_and_has_the_same_longitudinal_modes() {
    let def = file();
    let target = TrimTarget { airspeed: CRUISE_SPEED, altitude: CRUISE_ALTITUDE, flight_path_angle: 0.0, time: 0.0 };
    for (c, (sweep, span)) in
        [(0.0, 0.0), (0.0, 1.0), (30f64.to_radians(), 0.0), (30f64.to_radians(), 1.0)].into_iter().enumerate()
    {
        let state = MorphState::from([sweep, span]);
        let aero = TableAero::new(tables().clone(), [1.0; 3], &[]).unwrap();
        let a = definition::aircraft(&def, Morphing::fixed(state).unwrap(), aero).unwrap();
        let t = trim(&a, &target, &TrimBounds::default()).unwrap();
        for (k, x) in t.state.iter().enumerate() {
            let y = expected("trim_state", &c.to_string(), k);
            assert!(close(*x, y, 1e-9), "configuration {c}: trim state {k}: {x} vs {y}");
        }
        assert!(close(t.controls.elevator, expected("trim_elevator", &c.to_string(), 0), 1e-9));
        assert!(close(t.controls.throttle, expected("trim_throttle", &c.to_string(), 0), 1e-9));
        for (k, m) in modes(&linearize_longitudinal(&a, &t, 0.0).unwrap().a).unwrap().iter().enumerate() {
            let (re, im) = (expected("mode_re", &c.to_string(), k), expected("mode_im", &c.to_string(), k));
            assert!(
                close(m.eigenvalue.re, re, 1e-8) && close(m.eigenvalue.im, im, 1e-8),
                "{c}: {} vs {re}{im:+}i",
                m.eigenvalue
            );
        }
    }
}
