//! The thesis study's qualitative results on a coarse database (3 × 3 grid, coarse lattices):
//! a span increase makes the aircraft climb, a sweep increase makes it descend, a faster morph gives a
//! larger angle-of-attack excursion, and the SAS engaged during the morph holds the altitude closer
//! than engaged after it.

use morph_dynamics::control::place::Method;
use morph_dynamics::control::sas::AltitudeHold;
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::{Controls, TableAero};
use morph_dynamics::dynamics::aircraft::{Aircraft, State};
use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::integrate::{rk4, Trajectory};
use morph_dynamics::dynamics::table::Grid;
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::nalgebra::Complex;
use morph_dynamics::panel::flight::database::{self, DatabaseOptions};
use std::sync::OnceLock;

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics::geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

const START: f64 = 11.0;

/// The default aircraft's file with coarser lattices: wing chordwise and spanwise, tails chordwise
/// and spanwise.
fn coarse([wc, ws, tc, ts]: [usize; 4]) -> AircraftDefinition {
    let mut def = AircraftDefinition::thesis_mav();
    for (k, s) in def.surfaces.iter_mut().enumerate() {
        (s.lattice.chordwise, s.lattice.spanwise) = if k == 0 { (wc, ws) } else { (tc, ts) };
    }
    def
}

fn aero() -> &'static TableAero {
    static AERO: OnceLock<TableAero> = OnceLock::new();
    AERO.get_or_init(|| {
        let grid = Grid::sweep_span(vec![0.0, 15f64.to_radians(), 30f64.to_radians()], vec![0.0, 0.5, 1.0]).unwrap();
        let tables = database::build(&coarse([4, 8, 2, 3]), &grid, &DatabaseOptions::default(), &|_, _| {}).unwrap();
        builtin::aero_of(tables.select(&builtin::TABLES).unwrap()).unwrap()
    })
}

fn aircraft(sweep_to: f64, span_to: f64, duration: f64) -> Aircraft<TableAero> {
    let morphing = builtin::thesis_morph(sweep_to, span_to, START, duration).unwrap();
    definition::aircraft(&builtin::definition(), morphing, aero().clone()).unwrap()
}

fn cruise(time: f64) -> TrimTarget {
    TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time }
}

fn fly(a: &Aircraft<TableAero>, law: &dyn Fn(f64, &State) -> Controls, t_end: f64) -> Trajectory<12> {
    let initial = trim(a, &cruise(0.0), &TrimBounds::default()).unwrap();
    rk4(|t, x| a.derivative(t, x, &law(t, x)), 0.0, initial.state, t_end, 0.01, 10).unwrap()
}

fn open_loop(a: &Aircraft<TableAero>, t_end: f64) -> Trajectory<12> {
    let controls = trim(a, &cruise(0.0), &TrimBounds::default()).unwrap().controls;
    fly(a, &|_, _| controls, t_end)
}

fn altitude_change(run: &Trajectory<12>) -> f64 {
    -run.states.last().unwrap()[11] - CRUISE.altitude
}

#[test]
fn span_increase_climbs_and_sweep_increase_descends() {
    assert!(altitude_change(&open_loop(&aircraft(0.0, 1.0, 9.0), 120.0)) > 1.0);
    assert!(altitude_change(&open_loop(&aircraft(30f64.to_radians(), 0.0, 9.0), 120.0)) < -1.0);
}

#[test]
fn faster_morph_gives_larger_alpha_excursion() {
    let excursion = |duration: f64| {
        let run = open_loop(&aircraft(30f64.to_radians(), 0.0, duration), 60.0);
        let alpha: Vec<f64> = run.states.iter().map(|x| x[2].atan2(x[0])).collect();
        alpha.iter().map(|a| (a - alpha[0]).abs()).fold(0.0, f64::max)
    };
    assert!(excursion(2.0) > excursion(36.0));
}

#[test]
fn sas_during_the_morph_holds_altitude_closer_than_after() {
    let duration = 9.0;
    let a = aircraft(0.0, 1.0, duration);
    let end = START + duration;
    let initial = trim(&a, &cruise(0.0), &TrimBounds::default()).unwrap();
    let target = trim(&a, &cruise(end), &TrimBounds::default()).unwrap();
    let poles = [
        Complex::new(-10.0, 8.0),
        Complex::new(-10.0, -8.0),
        Complex::new(-0.56, 0.57),
        Complex::new(-0.56, -0.57),
        Complex::new(-0.4, 0.0),
    ];
    let excursion = |engage: f64| {
        let sas = AltitudeHold::design(&a, &target, end, &poles, Method::BassGura, engage).unwrap();
        let run = fly(&a, &|t, x| sas.controls(t, x, &initial.controls), 80.0);
        run.states.iter().map(|x| (-x[11] - CRUISE.altitude).abs()).fold(0.0, f64::max)
    };
    let (during, after) = (excursion(START), excursion(end));
    assert!(during < after, "{during} vs {after}");
}

/// The parallel database build gives bit-identical tables run after run (every configuration is
/// solved on its own, and the results are gathered in grid order).
#[test]
fn database_build_is_bit_identical_run_to_run() {
    let grid = Grid::sweep_span(vec![0.0, 30f64.to_radians()], vec![0.0, 0.5, 1.0]).unwrap();
    let def = coarse([3, 6, 2, 3]);
    let build = || database::build(&def, &grid, &DatabaseOptions::default(), &|_, _| {}).unwrap();
    let (a, b) = (build(), build());
    let bits = |t: &morph_dynamics::dynamics::table::CoefficientTables| -> Vec<u64> {
        t.keys()
            .iter()
            .flat_map(|key| t.values(key).unwrap_or(&[]).iter().map(|v| v.to_bits()).collect::<Vec<_>>())
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
}
