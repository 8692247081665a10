//! Cross-crate benchmarks: an AVL file from read to derivatives, the thesis MAV's coefficient
//! database over its 77-configuration morph grid, and the study's trim, linearisation and modes of
//! one configuration from the tables. Each crate's own benchmarks measure its parts against their
//! yardsticks; these measure what a user runs.

use criterion::{criterion_group, criterion_main, Criterion};
use morph_dynamics::control::longitudinal::linearize_longitudinal;
use morph_dynamics::control::modes::modes;
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::morph::MorphState;
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::geometry::AvlGeometry;
use morph_dynamics::panel::flight::database::{self, DatabaseOptions};
use morph_dynamics::panel::{FlowCondition, VlmOptions, VortexLattice};
use std::hint::black_box;
use std::path::Path;

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics::geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("workspace");
    group.sample_size(10);
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/panel/tests/data/avl/wing_tail_elevator.avl");
    let flow = FlowCondition { beta: 2f64.to_radians(), ..FlowCondition::new(1.0, 4f64.to_radians()) };
    group.bench_function("avl_file_to_derivatives", |b| {
        b.iter(|| {
            let g = AvlGeometry::read(&file).unwrap();
            let model = VortexLattice::new(g.lattice().unwrap(), g.reference, VlmOptions::default()).unwrap();
            black_box(model.derivatives(&flow).unwrap())
        })
    });
    let file = AircraftDefinition::thesis_mav();
    let grid = database::grid(&file).unwrap();
    group.bench_function("thesis_database_77", |b| {
        b.iter(|| black_box(database::build(&file, &grid, &DatabaseOptions::default(), &|_, _| {}).unwrap()))
    });
    let tables = database::build(&file, &grid, &DatabaseOptions::default(), &|_, _| {}).unwrap();
    let aero = builtin::aero()
        .unwrap()
        .with_tables(tables.select(&morph_dynamics::dynamics::builtin::TABLES).unwrap())
        .unwrap();
    let target = TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time: 0.0 };
    group.bench_function("trim_linearise_modes", |b| {
        b.iter(|| {
            let state = MorphState::from([15f64.to_radians(), 0.5]);
            let aircraft = definition::aircraft(&file, Morphing::fixed(state).unwrap(), aero.clone()).unwrap();
            let t = trim(&aircraft, &target, &TrimBounds::default()).unwrap();
            black_box(modes(&linearize_longitudinal(&aircraft, &t, 0.0).unwrap().a).unwrap())
        })
    });
    // The second aircraft's database per node: its 27-node grid, the yardstick being one
    // lattice solve with derivatives of its default shape (the database's work per node).
    let glider = AircraftDefinition::from_json(include_str!("../examples/data/aircraft/swept_glider.json")).unwrap();
    let grid = morph_dynamics::panel::flight::database::grid(&glider).unwrap();
    let options = morph_dynamics::panel::flight::database::DatabaseOptions::default();
    group.bench_function("glider_database_27", |b| {
        b.iter(|| {
            black_box(morph_dynamics::panel::flight::database::build(&glider, &grid, &options, &|_, _| {}).unwrap())
        })
    });
    group.bench_function("glider_one_node", |b| {
        b.iter(|| {
            black_box(
                morph_dynamics::panel::flight::database::coefficients(&glider, &glider.defaults(), &options).unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
