//! The lattice in the loop against the lattice itself, the database of the same definition, and
//! the physics of a moving surface.

use approx::assert_relative_eq;
use morph_dynamics_core::aero::{AeroInput, AeroModel, Controls};
use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
use morph_dynamics_core::morph::Morphing;
use morph_dynamics_core::schedule::Schedule;
use morph_geometry::definition::AircraftDefinition;
use morph_panel::flight::database::{self, DatabaseOptions};
use morph_panel::flight::in_the_loop::{Between, LatticeInTheLoop, LoopOptions, Refresh};
use nalgebra::Vector3;

const SPEED: f64 = 18.0;

fn input(alpha: f64, q: f64, elevator: f64, morphing: &Morphing, time: f64) -> AeroInput {
    let velocity = SPEED * Vector3::new(alpha.cos(), 0.0, alpha.sin());
    let controls = Controls { elevator, ..Controls::default() };
    AeroInput {
        time,
        ..AeroInput::from_velocity(&velocity, Vector3::new(0.0, q, 0.0), 1.2, controls, morphing.at(time)).unwrap()
    }
}

fn fixed(values: [f64; 2]) -> Morphing {
    Morphing::from(values.map(|v| Schedule::constant(v).unwrap()))
}

/// At a shape of the grid, without motion, the model's lift and pitching moment are the database
/// row's: at α = 0 its values (1e-9), and about the linearisation angle its slopes (1e-6).
#[test]
fn a_still_shape_gives_its_database_row() {
    let file = AircraftDefinition::thesis_mav();
    let p = [0.2, 0.6];
    let options = DatabaseOptions::default();
    let row = database::coefficients(&file, &p, &options).unwrap();
    let keys = database::keys(&file);
    let value = |load: Load, per: Variable| row[keys.iter().position(|k| *k == Coefficient::of(load, per)).unwrap()];
    let [area, chord, _] = file.reference_at(&p).unwrap();
    let morphing = fixed(p);
    let model = LatticeInTheLoop::new(&file, morphing, LoopOptions::default()).unwrap();
    // Lift and pitching moment coefficients from the body-axis loads (wind and body axes agree
    // at zero incidence; the slopes rotate the force into the wind axes).
    let coefficients = |alpha: f64| {
        let i = input(alpha, 0.0, 0.0, &morphing, 0.0);
        let l = model.loads(&i).unwrap();
        let qs = i.dynamic_pressure() * area;
        let lift = -(l.force.z * alpha.cos() - l.force.x * alpha.sin()) / qs;
        [lift, l.moment.y / (qs * chord)]
    };
    let [cl, cm] = coefficients(0.0);
    assert_relative_eq!(cl, value(Load::Lift, Variable::Constant), epsilon = 1e-9);
    assert_relative_eq!(cm, value(Load::Pitch, Variable::Constant), epsilon = 1e-9);
    let h = 1e-4;
    let (up, down) = (coefficients(options.alpha + h), coefficients(options.alpha - h));
    assert_relative_eq!((up[0] - down[0]) / (2.0 * h), value(Load::Lift, Variable::Alpha), max_relative = 1e-6);
    assert_relative_eq!((up[1] - down[1]) / (2.0 * h), value(Load::Pitch, Variable::Alpha), max_relative = 1e-6);
}

/// At a fixed rate the shape is the one of the last update; every refresh and treatment between
/// updates agree at the update's own flow.
#[test]
fn updates_hold_the_shape_and_agree_at_their_own_flow() {
    let file = AircraftDefinition::thesis_mav();
    let morphing = Morphing::from([Schedule::ramp(0.0, 0.5, 0.0, 2.0).unwrap(), Schedule::constant(0.3).unwrap()]);
    let model = |refresh, between| {
        LatticeInTheLoop::new(&file, morphing, LoopOptions::default().with_refresh(refresh).with_between(between))
            .unwrap()
    };
    let at_rate = model(Refresh::Rate(50.0), Between::Solve);
    let every = model(Refresh::EveryEvaluation, Between::Solve);
    // 1.0 s is an update; 1.013 s holds its shape; the morph state the input carries plays no part.
    let update = input(0.04, 0.1, -0.02, &morphing, 1.0);
    let later = input(0.04, 0.1, -0.02, &morphing, 1.013);
    assert_eq!(at_rate.loads(&update).unwrap(), at_rate.loads(&later).unwrap());
    // The held shape's flow basis against the direct solve of a new shape: rounding apart.
    let (basis, direct) = (at_rate.loads(&update).unwrap(), every.loads(&update).unwrap());
    assert_relative_eq!(basis.force, direct.force, epsilon = 1e-12);
    assert_relative_eq!(basis.moment, direct.moment, epsilon = 1e-12);
    assert_ne!(every.loads(&later).unwrap(), every.loads(&update).unwrap());
    // The update's shape and, built beside it, the next update's.
    assert_eq!(at_rate.statistics().shapes, 1 + LoopOptions::default().ahead);
    // Linearised and held coefficients equal the solve at the flow of the update's first call...
    let exact = at_rate.loads(&update).unwrap();
    for between in [Between::Linearised, Between::Hold] {
        let m = model(Refresh::Rate(50.0), between);
        let first = m.loads(&update).unwrap();
        assert_relative_eq!(first.force, exact.force, max_relative = 1e-12);
        assert_relative_eq!(first.moment, exact.moment, max_relative = 1e-12);
    }
    // ...and the linearised model follows a change of flow to first order, the held one not at all.
    let moved = input(0.06, 0.2, -0.01, &morphing, 1.005);
    let exact = at_rate.loads(&moved).unwrap();
    let linear = model(Refresh::Rate(50.0), Between::Linearised);
    linear.loads(&update).unwrap();
    let near = linear.loads(&moved).unwrap();
    assert_relative_eq!(near.force.z, exact.force.z, max_relative = 2e-3);
    assert_relative_eq!(near.moment.y, exact.moment.y, max_relative = 2e-2, epsilon = 1e-4);
    let held = model(Refresh::Rate(50.0), Between::Hold);
    held.loads(&update).unwrap();
    assert!((held.loads(&moved).unwrap().force.z - exact.force.z).abs() > 0.05 * exact.force.z.abs());
}

/// The held shape's basis is the direct solve of that shape at any flow and deflection (the
/// closed loop's elevator moving at every evaluation), whichever later shapes are built beside it:
/// within 10⁻¹⁰ of the largest load (force in N, moment in N·m; rounding apart, they differ by
/// about 10⁻¹²) of a new shape solved at each evaluation, at update instants where the two see
/// the same shape.
#[test]
fn the_held_shape_is_solved_exactly_whatever_is_built_ahead() {
    let file = AircraftDefinition::thesis_mav();
    let morphing =
        Morphing::from([Schedule::ramp(0.0, 0.5, 0.0, 2.0).unwrap(), Schedule::ramp(0.2, 0.8, 0.5, 1.5).unwrap()]);
    let options = LoopOptions::default();
    let direct = LatticeInTheLoop::new(&file, morphing, options.with_refresh(Refresh::EveryEvaluation)).unwrap();
    for ahead in [0, 1, 3] {
        let held = LatticeInTheLoop::new(&file, morphing, options.with_ahead(ahead)).unwrap();
        for k in 0..12 {
            let time = 0.6 + 0.02 * k as f64;
            let i = input(0.03 + 0.01 * k as f64, 0.2 - 0.05 * k as f64, -0.02 + 0.007 * k as f64, &morphing, time);
            let (a, b) = (held.loads(&i).unwrap(), direct.loads(&i).unwrap());
            let scale = b.force.norm().max(b.moment.norm());
            assert_relative_eq!(a.force, b.force, epsilon = 1e-10 * scale);
            assert_relative_eq!(a.moment, b.moment, epsilon = 1e-10 * scale);
        }
        assert!(held.statistics().shapes >= 12, "ahead {ahead}: {:?}", held.statistics());
    }
}

/// Sweeping back moves the outer panels aft with the air: they see less airspeed and the wing
/// lifts less than the frozen shape, and as much more sweeping forward (odd in the rate to 2 %).
#[test]
fn sweeping_back_lifts_less_than_the_frozen_shape() {
    let file = AircraftDefinition::thesis_mav();
    let (t, duration) = (1.0, 0.5);
    let through = |from: f64, to: f64| {
        Morphing::from([Schedule::ramp(from, to, 0.0, duration).unwrap(), Schedule::constant(0.5).unwrap()])
    };
    let (back, forward) = (through(0.0, 0.5), through(0.5, 0.0));
    let mut back_then = back;
    back_then = back_then.with(0, Schedule::ramp(0.0, 0.5, t - duration / 2.0, t + duration / 2.0).unwrap()).unwrap();
    let mut forward_then = forward;
    forward_then =
        forward_then.with(0, Schedule::ramp(0.5, 0.0, t - duration / 2.0, t + duration / 2.0).unwrap()).unwrap();
    let lift = |m: Morphing, motion: bool| {
        let model = LatticeInTheLoop::new(&file, m, LoopOptions::default().with_surface_motion(motion)).unwrap();
        -model.loads(&input(0.05, 0.0, 0.0, &m, t)).unwrap().force.z
    };
    // Both pass through a sweep of 0.25 rad at t, at ±1 rad/s.
    let frozen = lift(back_then, false);
    assert_relative_eq!(frozen, lift(forward_then, false), max_relative = 1e-12);
    let (b, f) = (lift(back_then, true) - frozen, lift(forward_then, true) - frozen);
    assert!(b < 0.0 && f > 0.0, "{b} {f}");
    assert_relative_eq!(-b, f, max_relative = 0.02);
    // The change is of the order of the tip's speed over the airspeed, not more.
    assert!(b.abs() < 0.05 * frozen, "{b} {frozen}");
}

#[test]
fn bad_models_are_refused() {
    let file = AircraftDefinition::thesis_mav();
    let one = Morphing::from([Schedule::constant(0.0).unwrap()]);
    assert!(LatticeInTheLoop::new(&file, one, LoopOptions::default()).is_err());
    let two = fixed([0.0, 0.0]);
    for hz in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(LatticeInTheLoop::new(&file, two, LoopOptions::default().with_refresh(Refresh::Rate(hz))).is_err());
    }
    assert!(LatticeInTheLoop::new(&file, two, LoopOptions::default().with_ahead(usize::MAX)).is_err());
    let model = LatticeInTheLoop::new(&file, two, LoopOptions::default()).unwrap();
    // An instant no update reaches is still an answer, or an error, not a panic.
    let _ = model.loads(&input(0.0, 0.0, 0.0, &two, f64::MAX));
    let mut bad = input(0.0, 0.0, 0.0, &two, 0.0);
    bad.density = f64::NAN;
    assert!(model.loads(&bad).is_err());
    // The default aircraft has an elevator only.
    assert_eq!(model.channels().collect::<Vec<_>>(), ["elevator", "", ""]);
}

mod coupled {
    use super::*;
    use morph_panel::flight::coupled::{CouplingOptions, UnsteadyInTheLoop};

    fn options() -> CouplingOptions {
        CouplingOptions { wake_rows: 20, step: 0.04, ..CouplingOptions::default() }
    }

    /// A start in steady flight stays steady: the increment is zero at the start and stays within
    /// 1e-5 of it while nothing moves (the wake kept is converged).
    #[test]
    fn steady_flight_gets_no_increment() {
        let file = AircraftDefinition::thesis_mav();
        let morphing = fixed([0.2, 0.4]);
        let start = input(0.045, 0.0, -0.01, &morphing, 0.0);
        let model = UnsteadyInTheLoop::new(&file, morphing, LoopOptions::default(), options(), &start).unwrap();
        assert_eq!(model.loads(&start).unwrap(), model.quasi_steady().loads(&start).unwrap());
        for k in 1..=10 {
            let later = input(0.045, 0.0, -0.01, &morphing, 0.04 * f64::from(k));
            model.loads(&later).unwrap();
        }
        let (increment, rings, wake_rings) = model.increment();
        assert!(increment.values().iter().all(|c| c.abs() < 1e-5), "{increment:?}");
        assert_eq!((rings, wake_rings), (256, 20 * 32));
    }

    /// Sweeping back, the wing lifts more than the quasi-steady lattice of the same instant with
    /// its surfaces' velocities: the falling lift lags, the wake taking back part of the lead the
    /// surfaces' own velocity gives (the morph-rate study: 0.007 s of the 0.035 s for the default
    /// aircraft).
    #[test]
    fn a_fast_sweep_back_lags_the_quasi_steady_lift() {
        let file = AircraftDefinition::thesis_mav();
        let morphing = Morphing::from([Schedule::ramp(0.0, 0.5, 0.2, 0.7).unwrap(), Schedule::constant(0.0).unwrap()]);
        let start = input(0.045, 0.0, 0.0, &morphing, 0.0);
        let model = UnsteadyInTheLoop::new(&file, morphing, LoopOptions::default(), options(), &start).unwrap();
        let mid = input(0.045, 0.0, 0.0, &morphing, 0.48);
        for k in 1..=12 {
            model.loads(&input(0.045, 0.0, 0.0, &morphing, 0.04 * f64::from(k))).unwrap();
        }
        let (increment, ..) = model.increment();
        assert!(increment.lift > 1e-4 && increment.lift < 3e-3, "{increment:?}");
        assert!(model.loads(&mid).unwrap().force.z < model.quasi_steady().loads(&mid).unwrap().force.z);
    }

    #[test]
    fn bad_couplings_are_refused() {
        let file = AircraftDefinition::thesis_mav();
        let morphing = fixed([0.0, 0.0]);
        let start = input(0.04, 0.0, 0.0, &morphing, 0.0);
        let bad =
            |o: CouplingOptions| UnsteadyInTheLoop::new(&file, morphing, LoopOptions::default(), o, &start).is_err();
        assert!(bad(CouplingOptions { step: 0.0, ..options() }));
        assert!(bad(CouplingOptions { settle: f64::NAN, ..options() }));
        assert!(bad(CouplingOptions { wake_rows: 0, ..options() }));
        assert!(bad(CouplingOptions { surfaces: vec!["canard".into()], ..options() }));
    }
}
