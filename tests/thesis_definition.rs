//! Regression checks: the thesis MAV as an aircraft file (`crates/geometry/data/thesis_mav.json`,
//! the default aircraft `AircraftDefinition::thesis_mav()`) against the built-in model it replaced:
//! the same moving masses (to 1e-12), and the database, trims and longitudinal modes (to 1e-9), as
//! recorded from this code's earlier model in `tests/data/thesis_regression.csv` (numbers of this
//! code, not an independent reference).

use morph_dynamics::control::longitudinal::linearize_longitudinal;
use morph_dynamics::control::modes::modes;
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::TableAero;
use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::morph::{MorphState, Morphing};
use morph_dynamics::dynamics::schedule::{Profile, Schedule};
use morph_dynamics::dynamics::table::CoefficientTables;
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::panel::flight::database;
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics::geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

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
            .select(&morph_dynamics::dynamics::builtin::TABLES)
            .unwrap()
    })
}

/// Through a combined sweep and span morph, the file's masses give the built-in body's mass state
/// (recorded before that body was retired): mass, first moment and its rates, relative angular
/// momentum and its rate, inertia and its rate, to 1e-12.
#[test]
fn the_file_moves_the_same_masses() {
    let (sweep, span) = (
        Schedule::transition(0.0, 0.5, 2.0, 6.0, Profile::Quintic).unwrap(),
        Schedule::ramp(0.0, 1.0, 3.0, 5.0).unwrap(),
    );
    let from_file = definition::body(&file(), &Morphing::from([sweep, span])).unwrap();
    for (i, t) in [0.0, 2.5, 3.7, 4.4, 5.9, 8.0].into_iter().enumerate() {
        let b = from_file.mass_state(t);
        let mut values = vec![b.mass];
        for v in [
            b.first_moment,
            b.first_moment_rate,
            b.first_moment_acceleration,
            b.relative_momentum,
            b.relative_momentum_rate,
        ] {
            values.extend(v.iter());
        }
        values.extend(b.inertia.iter());
        values.extend(b.inertia_rate.iter());
        for (k, x) in values.iter().enumerate() {
            let y = expected("mass_state", &i.to_string(), k);
            assert!((x - y).abs() < 1e-12, "t = {t}: component {k}: {x} vs {y}");
        }
    }
}

/// The file's database over the thesis grid holds the built-in database's thirteen tables.
#[test]
fn the_file_gives_the_same_database() {
    let t = tables();
    for key in morph_dynamics::dynamics::builtin::TABLES {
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
    let target = TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time: 0.0 };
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
