//! Validation of trim, linearisation, modes, pole placement and the altitude-hold SAS.

use approx::assert_relative_eq;
use morph_control::longitudinal::{dimensional_derivatives, linearize_longitudinal, DimensionalDerivatives};
use morph_control::modes::{modes, ModeKind};
use morph_control::place::{place, Method};
use morph_control::sas::AltitudeHold;
use morph_control::trim::{trim, Trim, TrimBounds, TrimTarget};
use morph_control::ControlError;
use morph_dynamics_core::aero::TableAero;
use morph_dynamics_core::aircraft::Aircraft;
use morph_dynamics_core::builtin;
use morph_dynamics_core::integrate::rk4;
use morph_dynamics_core::morph::{MorphState, Morphing};
use morph_dynamics_core::schedule::Schedule;
use morph_dynamics_core::table::Grid;
use nalgebra::{Complex, DMatrix, DVector};
use proptest::prelude::*;

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics_core::morph_geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

fn aircraft(sweep_deg: f64, span: f64) -> Aircraft<TableAero> {
    builtin::aircraft(Morphing::fixed(MorphState::from([sweep_deg.to_radians(), span])).unwrap()).unwrap()
}

fn cruise(time: f64) -> TrimTarget {
    TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time }
}

fn trimmed(a: &Aircraft<TableAero>) -> Trim {
    trim(a, &cruise(0.0), &TrimBounds::default()).unwrap()
}

/// The thesis MAV trims at each of its four end configurations with every residual below 1e-10.
#[test]
fn trims_the_four_end_configurations() {
    for (sweep, span) in [(0.0, 0.0), (0.0, 1.0), (30.0, 0.0), (30.0, 1.0)] {
        let t = trimmed(&aircraft(sweep, span));
        assert!(t.residuals.iter().all(|r| r.abs() < 1e-10), "{sweep}° {span}: {:?}", t.residuals);
        assert!(t.alpha.abs() < 0.2 && t.controls.throttle > 0.0 && t.controls.throttle < 1.0);
    }
    // A climb needs more throttle than level flight.
    let a = aircraft(0.0, 0.0);
    let climb = trim(&a, &TrimTarget { flight_path_angle: 0.05, ..cruise(0.0) }, &TrimBounds::default()).unwrap();
    assert!(climb.controls.throttle > trimmed(&a).controls.throttle);
}

#[test]
fn impossible_trims_are_typed_errors() {
    let a = aircraft(0.0, 0.0);
    // Too slow: the wing cannot lift the weight within the angle-of-attack range.
    for airspeed in [2.0, 5.0] {
        let slow = trim(&a, &TrimTarget { airspeed, ..cruise(0.0) }, &TrimBounds::default());
        match slow {
            Err(ControlError::InsufficientLift { required, available, .. }) => assert!(available < required),
            other => panic!("{airspeed} m/s: {other:?}"),
        }
    }
    // Too fast, or too steep a climb, for the engine.
    for target in [TrimTarget { airspeed: 60.0, ..cruise(0.0) }, TrimTarget { flight_path_angle: 0.6, ..cruise(0.0) }] {
        match trim(&a, &target, &TrimBounds::default()) {
            Err(ControlError::InsufficientThrust { required, available, .. }) => assert!(required > available),
            other => panic!("{target:?}: {other:?}"),
        }
    }
    assert!(trim(&a, &TrimTarget { airspeed: f64::NAN, ..cruise(0.0) }, &TrimBounds::default()).is_err());
}

/// The analytic longitudinal A (dimensional derivatives from the table coefficients) equals the
/// numerical linearisation of the nonlinear model on the thesis MAV.
#[test]
fn analytic_and_numerical_longitudinal_models_agree() {
    let a = aircraft(0.0, 0.0);
    let t = trimmed(&a);
    let numerical = linearize_longitudinal(&a, &t, 0.0).unwrap().a;
    let analytic = dimensional_derivatives(&a, &t, 0.0).unwrap().a_matrix();
    let scale = numerical.amax();
    for (n, an) in numerical.iter().zip(analytic.iter()) {
        assert_relative_eq!(n, an, epsilon = 1e-6 * scale, max_relative = 1e-5);
    }
    let m = modes(&numerical).unwrap();
    assert_eq!(m.iter().filter(|x| x.kind == ModeKind::ShortPeriod).count(), 1);
    assert_eq!(m.iter().filter(|x| x.kind == ModeKind::Phugoid).count(), 1);
    assert!(m.iter().any(|x| x.kind == ModeKind::Neutral), "the altitude root at the origin");
}

/// Nelson, *Flight Stability and Automatic Control* (2nd ed.), Example 4.2, the Navion at 176 ft/s
/// ([`DimensionalDerivatives::navion`], in SI): printed roots short period −2.51 ± 2.59i, phugoid
/// −0.017 ± 0.213i (we get −2.489 ± 2.601i and −0.01705 ± 0.2134i; the roots, per second, do not
/// depend on the length unit).
#[test]
fn navion_longitudinal_modes() {
    let d = DimensionalDerivatives::navion();
    let m = modes(&d.a_matrix()).unwrap();
    let sp = m.iter().find(|x| x.kind == ModeKind::ShortPeriod).unwrap().eigenvalue;
    let ph = m.iter().find(|x| x.kind == ModeKind::Phugoid).unwrap().eigenvalue;
    // The book rounds its derivatives to two or three figures: the roots agree to 1.2 %.
    assert_relative_eq!(sp.re, -2.51, max_relative = 0.012);
    assert_relative_eq!(sp.im, 2.59, max_relative = 0.012);
    assert_relative_eq!(ph.re, -0.017, epsilon = 0.001);
    assert_relative_eq!(ph.im, 0.213, epsilon = 0.001);
}

fn targets(reals: &[f64], pairs: &[(f64, f64)]) -> Vec<Complex<f64>> {
    let mut t: Vec<Complex<f64>> = reals.iter().map(|&r| Complex::new(r, 0.0)).collect();
    for &(re, im) in pairs {
        t.push(Complex::new(re, im));
        t.push(Complex::new(re, -im));
    }
    t
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Bass–Gura equals Ackermann to 1e-10 relative on random controllable systems, and the
    /// closed-loop eigenvalues equal the targets to the accuracy the problem allows: an
    /// eigenvalue of A − BK moves by about the conditioning of the placement times the rounding
    /// of K (1e-12 per unit of condition and of gain, a hundred times the rounding).
    #[test]
    fn bass_gura_equals_ackermann(entries in prop::collection::vec(-2.0f64..2.0, 25), b in prop::collection::vec(-1.0f64..1.0, 5), poles in prop::collection::vec(0.5f64..4.0, 5)) {
        let a = DMatrix::from_row_slice(5, 5, &entries);
        let b = DVector::from_vec(b);
        // Well separated targets: near-repeated ones are ill-conditioned whatever the method.
        let t = targets(&[-0.5 - 0.25 * poles[0]], &[(-1.5 - 0.25 * poles[1], 1.0 + 0.25 * poles[2]), (-4.0 - 0.25 * poles[3], 3.0 + 0.25 * poles[4])]);
        let bg = place(&a, &b, &t, Method::BassGura);
        prop_assume!(bg.is_ok() && bg.as_ref().unwrap().condition < 1e4);
        let bg = bg.unwrap();
        let ack = place(&a, &b, &t, Method::Ackermann).unwrap();
        let scale = bg.gain.amax();
        for (x, y) in bg.gain.iter().zip(ack.gain.iter()) {
            prop_assert!((x - y).abs() <= 1e-10 * scale.max(1.0), "{x} vs {y}");
        }
        // Each target matched to its nearest closed-loop eigenvalue, each used once.
        let mut remaining = bg.closed_loop.clone();
        for y in &t {
            let (k, x) = remaining.iter().enumerate().min_by(|a, b| (a.1 - y).norm().total_cmp(&(b.1 - y).norm())).map(|(k, x)| (k, *x)).unwrap();
            let tolerance = (1e-12 * bg.condition * (1.0 + scale)).max(1e-10) * y.norm().max(1.0);
            prop_assert!((x - y).norm() <= tolerance, "{x} vs {y} (condition {})", bg.condition);
            remaining.remove(k);
        }
    }
}

/// The altitude-hold SAS designed about the full-span trim holds the altitude after a span morph
/// (the thesis's Fig. 3.17 behaviour), where the open-loop aircraft climbs away; engaging it during
/// the morph keeps the excursion smaller than engaging it after.
#[test]
fn altitude_hold_after_a_span_morph() {
    let (start, end) = (11.0, 20.0);
    let morphing = Morphing::from([Schedule::constant(0.0).unwrap(), Schedule::ramp(0.0, 1.0, start, end).unwrap()]);
    let flying = builtin::aircraft(morphing).unwrap();
    let initial = trim(&flying, &cruise(0.0), &TrimBounds::default()).unwrap();
    let target = trim(&flying, &cruise(end), &TrimBounds::default()).unwrap();
    let poles = targets(&[-0.4], &[(-14.0, 4.0), (-0.6, 0.6)]);
    let run = |engage: f64| {
        let sas = AltitudeHold::design(&flying, &target, end, &poles, Method::BassGura, engage).unwrap();
        rk4(|t, x| flying.derivative(t, x, &sas.controls(t, x, &initial.controls)), 0.0, initial.state, 90.0, 0.01, 100)
            .unwrap()
    };
    let open = rk4(|t, x| flying.derivative(t, x, &initial.controls), 0.0, initial.state, 90.0, 0.01, 100).unwrap();
    let h0 = CRUISE.altitude;
    let climb = -open.states.last().unwrap()[11] - h0;
    assert!(climb > 10.0, "open loop climbs: {climb}");
    let excursion = |r: &morph_dynamics_core::integrate::Trajectory<12>| {
        r.states.iter().map(|x| (-x[11] - h0).abs()).fold(0.0, f64::max)
    };
    let (after, during) = (run(end), run(start));
    let final_error = (-after.states.last().unwrap()[11] - h0).abs();
    assert!(final_error < 0.5, "altitude held to {final_error} m");
    assert!(excursion(&during) < excursion(&after), "{} vs {}", excursion(&during), excursion(&after));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Non-finite trim targets, pole targets and state matrices are typed errors at every entry
    /// point of the crate (never a hang or a panic).
    #[test]
    fn non_finite_inputs_are_typed_errors(field in 0usize..3, k in 0usize..3, row in 0usize..2, col in 0usize..2) {
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k];
        let mut target = cruise(0.0);
        *[&mut target.airspeed, &mut target.altitude, &mut target.flight_path_angle][field] = bad;
        let trimmed = trim(&aircraft(0.0, 0.0), &target, &TrimBounds::default());
        prop_assert!(matches!(trimmed, Err(ControlError::TrimTarget { .. })), "{trimmed:?}");
        let (a, b) = (DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -0.5]), DVector::from_vec(vec![0.0, 1.0]));
        let mut poles = vec![Complex::new(-1.0, 0.0), Complex::new(-2.0, 0.0)];
        poles[row].re = bad;
        prop_assert!(place(&a, &b, &poles, Method::BassGura).is_err());
        let mut nan_a = a.clone();
        nan_a[(row, col)] = bad;
        prop_assert!(place(&nan_a, &b, &[Complex::new(-1.0, 0.0), Complex::new(-2.0, 0.0)], Method::Ackermann).is_err());
        prop_assert!(matches!(modes(&nan_a), Err(ControlError::NonFinite(_))));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// LQR on random multi-input systems: P symmetric positive definite (Q is) and A − BK stable
    /// always; where the problem is well conditioned (controllability matrix below 1e4, as for pole
    /// placement, and ‖P‖ below 1e4 ‖Q‖) the Riccati residual is below 1e-10 of the equation's
    /// largest term. (Three unstable modes on one input give ‖P‖ ≈ 1e7 and residuals near 2e-10:
    /// the equation's own conditioning.)
    #[test]
    fn lqr_solves_the_riccati_equation(
        n in 2usize..7, m in 1usize..4, seed in proptest::collection::vec(-2.0f64..2.0, 7 * 7 + 7 * 3 + 7),
    ) {
        let a = DMatrix::from_fn(n, n, |i, j| seed[i * 7 + j]);
        let b = DMatrix::from_fn(n, m, |i, j| seed[49 + i * 3 + j]);
        let q = DMatrix::from_fn(n, n, |i, j| if i == j { 0.5 + seed[70 + i].abs() } else { 0.0 });
        let r = DMatrix::identity(m, m) * 0.7;
        let mut c = DMatrix::zeros(n, n * m);
        let mut power = b.clone();
        for k in 0..n {
            c.view_mut((0, k * m), (n, m)).copy_from(&power);
            power = &a * power;
        }
        let sv = c.singular_values();
        prop_assume!(sv.min() > 1e-4 * sv.max());
        let d = morph_control::lqr::lqr(&a, &b, &q, &r).unwrap();
        prop_assert!((&d.p - d.p.transpose()).amax() <= 1e-12 * d.p.amax());
        prop_assert!(d.p.clone().cholesky().is_some());
        prop_assert!(d.closed_loop.iter().all(|e| e.re < 0.0));
        if d.p.amax() < 1e4 * q.amax() {
            prop_assert!(d.residual < 1e-10, "residual {}", d.residual);
        }
    }
}

/// The grid of the scheduled altitude-hold tests: sweep (degrees) and span change.
const GRID_SWEEPS_DEG: [f64; 3] = [0.0, 15.0, 30.0];
const GRID_SPANS: [f64; 3] = [0.0, 0.5, 1.0];

/// The target poles of the scheduled altitude-hold tests.
fn grid_poles() -> Vec<Complex<f64>> {
    targets(&[-0.4], &[(-14.0, 4.0), (-0.6, 0.6)])
}

/// The altitude hold designed at every point of the test grid, each shape trimmed at cruise.
fn scheduled_grid() -> morph_control::sas::ScheduledAltitudeHold {
    let poles = grid_poles();
    let design = |s: MorphState| {
        let a = aircraft(s[0].to_degrees(), s[1]);
        AltitudeHold::design(&a, &trimmed(&a), 0.0, &poles, Method::BassGura, 0.0)
    };
    let grid = Grid::sweep_span(GRID_SWEEPS_DEG.map(f64::to_radians).to_vec(), GRID_SPANS.to_vec()).unwrap();
    morph_control::sas::ScheduledAltitudeHold::design(&grid, 0.0, &design).unwrap()
}

/// The altitude hold scheduled over a sweep × span grid places the closed-loop poles of the
/// linear model at the targets at every grid point (to 1e-9 of their size), where one fixed gain,
/// designed at the baseline shape, lets them drift.
#[test]
fn scheduled_altitude_hold_places_its_poles_at_every_grid_point() {
    use morph_control::longitudinal::linearize_longitudinal;
    let (poles, sweeps, spans) = (grid_poles(), GRID_SWEEPS_DEG.map(f64::to_radians), GRID_SPANS);
    let scheduled = scheduled_grid();
    let fixed = scheduled.at_node(&[0, 0]).unwrap().gain.clone();
    let mut largest_drift: f64 = 0.0;
    for (i, &sweep) in sweeps.iter().enumerate() {
        for (j, &span) in spans.iter().enumerate() {
            let a = aircraft(sweep.to_degrees(), span);
            let model = linearize_longitudinal(&a, &trimmed(&a), 0.0).unwrap();
            let b = model.input_column("elevator").unwrap();
            let (gain, ..) = scheduled.interpolate(MorphState::from([sweep, span])).unwrap();
            let closest = |k: &DVector<f64>| -> f64 {
                let eig = (&model.a - &b * k.transpose()).complex_eigenvalues();
                poles
                    .iter()
                    .map(|p| eig.iter().map(|e| (e - p).norm()).fold(f64::INFINITY, f64::min) / p.norm())
                    .fold(0.0, f64::max)
            };
            assert!(closest(&gain) < 1e-9, "scheduled at ({i}, {j}): {}", closest(&gain));
            largest_drift = largest_drift.max(closest(&fixed));
        }
    }
    assert!(largest_drift > 1e-2, "the fixed gain's poles drift: {largest_drift}");
}

/// The LTV model along a span morph predicts the nonlinear model's response to a small
/// perturbation: below 1 % at Δw = 0.05 m/s, and halving when the perturbation halves (the terms it
/// neglects are second order in the perturbation, so their share is first order: the LTV model's
/// own discretisation adds nothing visible). The frozen-time model's error does not shrink so.
#[test]
fn ltv_model_predicts_small_perturbations_through_a_morph() {
    use morph_control::frozen::{along_trajectory, prediction_errors};
    let (t0, duration) = (1.0, 4.0);
    let morphing =
        Morphing::from([Schedule::constant(0.0).unwrap(), Schedule::ramp(0.0, 1.0, t0, t0 + duration).unwrap()]);
    let flying = builtin::aircraft(morphing).unwrap();
    let initial = trimmed(&flying);
    let f = |t: f64, x: &morph_dynamics_core::aircraft::State| flying.derivative(t, x, &initial.controls);
    let nominal = rk4(f, t0, initial.state, t0 + 12.0, 0.01, 10).unwrap();
    let a = along_trajectory(&flying, &nominal.times, &nominal.states, &|_, _| initial.controls).unwrap();
    let errors = |dw: f64| {
        let (frozen, ltv) =
            prediction_errors(&flying, &nominal.times, &nominal.states, &a, &initial.controls, dw, 0.01, 10).unwrap();
        (ltv, frozen)
    };
    let ((ltv, frozen), (ltv_half, _)) = (errors(0.05), errors(0.025));
    assert!(ltv < 0.01, "LTV error {ltv}");
    assert!(ltv_half < 0.6 * ltv && ltv_half > 0.4 * ltv, "first order in the size: {ltv} then {ltv_half}");
    assert!(frozen > 5.0 * ltv, "frozen {frozen} vs LTV {ltv}");
}

/// At a grid point's shape the online altitude hold designs the same gain as the scheduled one's
/// design there (the same model about the same trim), and it holds that gain for its control period.
#[test]
fn online_altitude_hold_equals_the_scheduled_design_at_a_grid_point() {
    use morph_control::linearize::StateSpace;
    use morph_control::sas::OnlineAltitudeHold;
    let poles = grid_poles();
    let scheduled = scheduled_grid();
    let flying = aircraft(15.0, 0.5);
    let targets_of = |_: &StateSpace| Ok(poles.clone());
    let online = OnlineAltitudeHold::new(&flying, &scheduled, &targets_of, Method::BassGura, 0.1).unwrap();
    let node = scheduled.at_node(&[1, 1]).unwrap();
    let x = node.target.state;
    let mut probe = x;
    probe[2] += 1.0;
    let u = online.controls(0.3, &probe, &node.target.controls).unwrap();
    let expected = node.target.controls.elevator - node.gain[1];
    assert!((u.elevator - expected).abs() < 1e-9 * (1.0 + expected.abs()), "{} vs {expected}", u.elevator);
    online.controls(0.35, &x, &node.target.controls).unwrap();
    assert_eq!(online.designs(), 1, "one design per control period");
    assert!(OnlineAltitudeHold::new(&flying, &scheduled, &targets_of, Method::BassGura, 0.0).is_err());
}
