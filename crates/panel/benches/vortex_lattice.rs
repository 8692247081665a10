//! Vortex-lattice cost at about 560, 1600 and 3600 vortices (the thesis wing, NACA 2412, with
//! cosine spacing): influence assembly, assembly with factorisation, the whole derivative set
//! (assembly, factorisation, the 5 + controls right-hand sides and the near-field loads), and, as
//! the yardstick, a dense LU of an n × n matrix alone; the derivative set without the trailing-leg
//! forces gives their cost, and the single-precision LU and the double-precision derivative set
//! the mixed-precision factorisation's gain. The unsteady lattice's runs sit in their own group beside the steady solve.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use morph_geometry::{Lattice, LiftingSurface, MorphParameters, Reference, Spacing};
use morph_panel::{FlowCondition, VlmOptions, VortexLattice};
use nalgebra::Vector3;
use std::hint::black_box;

fn case(nc: usize, ns: usize) -> (Lattice, Reference) {
    let p = MorphParameters { sweep: 0.3, ..Default::default() };
    let wing = p.wing("wing").unwrap();
    let reference = Reference { area: wing.area(), chord: p.root_chord, span: wing.span(), point: Default::default() };
    (Lattice::new(&[LiftingSurface::new(wing, nc, ns, Spacing::Cosine)]).unwrap(), reference)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("vortex_lattice");
    group.sample_size(10);
    let flow = FlowCondition::new(18.0, 0.05);
    for (nc, ns) in [(10, 28), (20, 40), (30, 60)] {
        let (lattice, reference) = case(nc, ns);
        let n = lattice.len();
        let full = VlmOptions::default().with_symmetry(false);
        let model = VortexLattice::new(lattice.clone(), reference, full).unwrap();
        let matrix = model.influence_matrix().unwrap();
        group.bench_with_input(BenchmarkId::new("lu_alone", n), &matrix, |b, m| {
            b.iter(|| black_box(m.partial_piv_lu()))
        });
        let single = faer::Mat::<f32>::from_fn(n, n, |i, j| matrix[(i, j)] as f32);
        group.bench_with_input(BenchmarkId::new("lu_alone_single", n), &single, |b, m| {
            b.iter(|| black_box(m.partial_piv_lu()))
        });
        group.bench_with_input(BenchmarkId::new("assembly", n), &model, |b, m| {
            b.iter(|| black_box(m.influence_matrix().unwrap()))
        });
        group.bench_with_input(BenchmarkId::new("assembly_factorisation_full", n), &lattice, |b, l| {
            b.iter(|| black_box(VortexLattice::new(l.clone(), reference, full).unwrap()))
        });
        group.bench_with_input(BenchmarkId::new("derivative_set_full", n), &lattice, |b, l| {
            b.iter(|| black_box(VortexLattice::new(l.clone(), reference, full).unwrap().derivatives(&flow).unwrap()))
        });
        group.bench_with_input(BenchmarkId::new("derivative_set_symmetric", n), &lattice, |b, l| {
            b.iter(|| {
                black_box(
                    VortexLattice::new(l.clone(), reference, VlmOptions::default())
                        .unwrap()
                        .derivatives(&flow)
                        .unwrap(),
                )
            })
        });
        let double = VlmOptions::default().with_mixed_precision(false);
        group.bench_with_input(BenchmarkId::new("derivative_set_symmetric_double", n), &lattice, |b, l| {
            b.iter(|| black_box(VortexLattice::new(l.clone(), reference, double).unwrap().derivatives(&flow).unwrap()))
        });
        let no_legs = VlmOptions::default().with_leg_forces(false);
        group.bench_with_input(BenchmarkId::new("derivative_set_symmetric_no_leg_forces", n), &lattice, |b, l| {
            b.iter(|| black_box(VortexLattice::new(l.clone(), reference, no_legs).unwrap().derivatives(&flow).unwrap()))
        });
    }
    group.finish();
}

/// The unsteady lattice on an 8 × 16-per-half rectangular wing (AR 8): 20 chords of travel after an
/// impulsive start (160 steps, wake kept: the stationary wing reuses its factorisation and the
/// wake's influences), the same run pitching (the first factorisation updated for the newest wake
/// rings each step, and, for comparison, every step assembled and factorised; the wake evaluated
/// directly, and by its tree at θ = 0.1),
/// and the steady lattice's solve of the same wing as the reference.
fn unsteady(c: &mut Criterion) {
    use morph_panel::unsteady::{RigidMotion, SurfaceGrid, UnsteadyLattice, UvlmOptions};
    let mut group = c.benchmark_group("unsteady_lattice_8x32_20_chords");
    group.sample_size(10);
    let quarter = Vector3::new(0.25, 0.0, 0.0);
    let reference = Reference { area: 8.0, chord: 1.0, span: 8.0, point: quarter };
    let motion =
        || RigidMotion::new(vec![SurfaceGrid::rectangular(8.0, 1.0, 8, 32).unwrap()], 0.05, quarter, quarter).unwrap();
    group.bench_function("impulsive", |b| {
        b.iter(|| UnsteadyLattice::new(motion(), reference, UvlmOptions::new(1.0)).unwrap().run_for(20.0).unwrap())
    });
    for (name, update, tree) in
        [("pitching", true, None), ("pitching_refactorised", false, None), ("pitching_wake_tree_0.1", true, Some(0.1))]
    {
        group.bench_function(name, |b| {
            b.iter(|| {
                let m = motion().with_pitch(0.02, 0.5).unwrap();
                let mut options = UvlmOptions::new(1.0).with_factorisation_update(update);
                if let Some(theta) = tree {
                    options = options.with_wake_tree(theta);
                }
                UnsteadyLattice::new(m, reference, options).unwrap().run_for(20.0).unwrap()
            })
        });
    }
    let mut surface = LiftingSurface::new(
        MorphParameters::rectangular(8.0, 1.0, 0.12).wing("wing").unwrap(),
        8,
        16,
        Spacing::Uniform,
    );
    surface.chord_spacing = Spacing::Uniform;
    let lattice = Lattice::new(&[surface]).unwrap();
    group.bench_function("steady_solve_reference", |b| {
        b.iter(|| {
            let model =
                VortexLattice::new(lattice.clone(), reference, VlmOptions::default().with_symmetry(false)).unwrap();
            model.solve(&FlowCondition::new(1.0, 0.05)).unwrap()
        })
    });
    group.finish();
}

/// The lattice in the loop on the default aircraft (328 vortices): one second of flight at 100 Hz
/// (RK4) during its sweep-and-span morph, with the shape updated at 50 Hz, each way between updates,
/// and every evaluation; the same second on the lattice database's tables as the reference. A
/// second of flight in one second of computing is real time.
fn in_the_loop(c: &mut Criterion) {
    use morph_dynamics_core::aero::{Controls, TableAero};
    use morph_dynamics_core::aircraft::State;
    use morph_dynamics_core::definition;
    use morph_dynamics_core::morph::Morphing;
    use morph_dynamics_core::scenario::{fly, Scenario};
    use morph_dynamics_core::schedule::Schedule;
    use morph_geometry::definition::AircraftDefinition;
    use morph_panel::flight::database::{self, DatabaseOptions};
    use morph_panel::flight::in_the_loop::{Between, LatticeInTheLoop, LoopOptions, Refresh};
    let mut group = c.benchmark_group("lattice_in_the_loop_thesis_mav_1s_of_morph");
    group.sample_size(10);
    let file = AircraftDefinition::thesis_mav();
    let morphing = Morphing::from([
        Schedule::ramp(0.0, 30f64.to_radians(), 0.0, 2.0).unwrap(),
        Schedule::ramp(0.0, 1.0, 0.0, 2.0).unwrap(),
    ]);
    let alpha = 2.6f64.to_radians();
    let mut x0 = State::zeros();
    (x0[0], x0[2], x0[7], x0[11]) = (18.288 * alpha.cos(), 18.288 * alpha.sin(), alpha, -60.96);
    let controls = Controls { elevator: -0.4f64.to_radians(), throttle: 0.3, ..Controls::default() };
    let scenario = Scenario { start: 0.5, duration: 1.0, step: 0.01, record_every: 10 };
    let law = move |_: f64, _: &State| Ok(controls);
    let names = file.parameter_names();
    // A closed loop's elevator moves at every evaluation: each is solved with the held basis and
    // the deflection's change.
    let pitch_hold = move |_: f64, x: &State| {
        Ok(Controls { elevator: controls.elevator - 0.5 * (x[7] - alpha) - 0.1 * x[4], ..controls })
    };
    group.bench_function("50_hz_solve_elevator_moving", |b| {
        b.iter(|| {
            let aero = LatticeInTheLoop::new(&file, morphing, LoopOptions::default()).unwrap();
            let aircraft = definition::aircraft(&file, morphing, aero).unwrap();
            fly(&aircraft, &x0, &pitch_hold, &scenario, &names).unwrap()
        })
    });
    for (name, options) in [
        ("50_hz_solve", LoopOptions::default()),
        ("50_hz_solve_none_ahead", LoopOptions::default().with_ahead(0)),
        ("50_hz_solve_three_ahead", LoopOptions::default().with_ahead(3)),
        ("50_hz_linearised", LoopOptions::default().with_between(Between::Linearised)),
        ("50_hz_hold", LoopOptions::default().with_between(Between::Hold)),
        ("every_evaluation", LoopOptions::default().with_refresh(Refresh::EveryEvaluation)),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let aero = LatticeInTheLoop::new(&file, morphing, options).unwrap();
                let aircraft = definition::aircraft(&file, morphing, aero).unwrap();
                fly(&aircraft, &x0, &law, &scenario, &names).unwrap()
            })
        });
    }
    let tables =
        database::build(&file, &database::grid(&file).unwrap(), &DatabaseOptions::default(), &|_, _| ()).unwrap();
    let table = TableAero::from_definition(&file, tables).unwrap();
    let aircraft = definition::aircraft(&file, morphing, table).unwrap();
    group.bench_function("tables_reference", |b| b.iter(|| fly(&aircraft, &x0, &law, &scenario, &names).unwrap()));
    group.finish();
}

/// One shape of the default aircraft in the loop (328 vortices, sweeping and stretching): the
/// flow basis's loads at a flow of its own deflection and of another, against the direct solve of
/// the same model; and what a new shape costs: its lattice, factorisation and stored force-point
/// influence, then its basis.
fn flow_basis(c: &mut Criterion) {
    use morph_geometry::definition::AircraftDefinition;
    use morph_panel::flight::polars::geometry;
    use morph_panel::vortex_lattice::FlowBasis;
    use morph_panel::SurfaceMotion;
    use std::collections::BTreeMap;
    use std::sync::Arc;
    let mut group = c.benchmark_group("flow_basis_thesis_mav");
    let file = AircraftDefinition::thesis_mav();
    let (values, rates) = ([0.2, 0.5], [0.26, 0.5]);
    let cg = file.centre_of_gravity(&values).unwrap();
    let lattice_at = |p: &[f64]| Ok(Lattice::new(&geometry(&file, p, cg)?.surfaces)?);
    let shape = geometry(&file, &values, cg).unwrap();
    let motion = SurfaceMotion::of_shape_change(lattice_at, &values, &rates).unwrap();
    let options = VlmOptions::default().with_stored_force_influence(true);
    let build = || Arc::new(VortexLattice::new(lattice_at(&values).unwrap(), shape.reference, options).unwrap());
    let model = build();
    let basis = FlowBasis::new(model.clone(), &BTreeMap::new(), Some(motion.clone())).unwrap();
    let at = |elevator: f64| FlowCondition {
        controls: BTreeMap::from([("elevator".to_string(), elevator)]),
        rates: Vector3::new(0.1, 0.2, 0.0),
        ..FlowCondition::new(18.0, 0.05)
    };
    group.bench_function("loads_at_its_deflection", |b| b.iter(|| black_box(basis.loads(&at(0.0)).unwrap())));
    group.bench_function("loads_at_another_deflection", |b| b.iter(|| black_box(basis.loads(&at(0.01)).unwrap())));
    group.bench_function("direct_solve_reference", |b| {
        b.iter(|| black_box(model.solve_moving(&at(0.01), &motion).unwrap()))
    });
    group.sample_size(20);
    group.bench_function("new_shape_lattice_and_factorisation", |b| b.iter(|| black_box(build())));
    group.bench_function("new_shape_basis", |b| {
        b.iter(|| black_box(FlowBasis::new(model.clone(), &BTreeMap::new(), Some(motion.clone())).unwrap()))
    });
    group.finish();
}

/// What a body costs: AVL's supra sample (604 vortices, a 27-segment pod), its lattice built and
/// its derivatives solved without the pod (the reference) and with it, interleaved (the machine's
/// drift between two separate benchmarks is larger than the body's share).
fn body(c: &mut Criterion) {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl_samples");
    let geometry = morph_geometry::AvlGeometry::read(&folder.join("supra.avl")).expect("supra.avl");
    let flow = FlowCondition { beta: 0.03, ..FlowCondition::new(1.0, 0.05) };
    let alone = || {
        let m = VortexLattice::new(geometry.lattice().unwrap(), geometry.reference, VlmOptions::avl()).unwrap();
        black_box(m.derivatives(&flow).unwrap());
    };
    let with_body = || {
        let m = VortexLattice::new(geometry.lattice().unwrap(), geometry.reference, VlmOptions::avl())
            .unwrap()
            .with_bodies(&geometry.bodies)
            .unwrap();
        black_box(m.derivatives(&flow).unwrap());
    };
    let mut group = c.benchmark_group("supra_sample_build_and_derivatives");
    // Each pass times one of the two and runs the other untimed between, so that both see the
    // same mix of work.
    let interleaved = |time_body: bool| {
        move |iterations: u64| {
            let mut timed = std::time::Duration::ZERO;
            for _ in 0..iterations {
                let (first, second): (&dyn Fn(), &dyn Fn()) =
                    if time_body { (&alone, &with_body) } else { (&with_body, &alone) };
                first();
                let t = std::time::Instant::now();
                second();
                timed += t.elapsed();
            }
            timed
        }
    };
    group.bench_function("lattice_alone", |b| b.iter_custom(interleaved(false)));
    group.bench_function("lattice_and_body", |b| b.iter_custom(interleaved(true)));
    group.finish();
}

criterion_group!(benches, bench, unsteady, in_the_loop, flow_basis, body);
criterion_main!(benches);
