//! The unsteady vortex lattice against its limits: the steady lattice, Wagner's two-dimensional
//! indicial lift, and the impulsively started rectangular wing.

use morph_geometry::{Lattice, LiftingSurface, MorphParameters, Reference, Spacing};
use morph_panel::unsteady::theory::{garrick_thrust, theodorsen_lift, wagner};
use morph_panel::unsteady::{
    Motion, RigidMotion, SurfaceGrid, SurfaceState, UnsteadyLattice, UnsteadyLoads, UvlmOptions, WakeModel,
};
use morph_panel::VortexCore;
use morph_panel::{FlowCondition, VlmOptions, VortexLattice};
use nalgebra::Complex;
use nalgebra::Vector3;
use std::f64::consts::PI;

fn reference(span: f64) -> Reference {
    Reference { area: span, chord: 1.0, span, point: Vector3::new(0.25, 0.0, 0.0) }
}

/// A flat rectangular wing of unit chord at `alpha`, with its motion's pivot and reference point
/// at the quarter chord.
fn wing(span: f64, chordwise: usize, spanwise: usize, alpha: f64) -> RigidMotion {
    let grid = SurfaceGrid::rectangular(span, 1.0, chordwise, spanwise).unwrap();
    let quarter = Vector3::new(0.25, 0.0, 0.0);
    RigidMotion::new(vec![grid], alpha, quarter, quarter).unwrap()
}

fn lift(history: &[UnsteadyLoads]) -> Vec<f64> {
    history.iter().map(|h| h.loads.coefficients.lift).collect()
}

/// The steady lattice of the same rings and core, at `alpha`.
fn steady_lift(span: f64, chordwise: usize, strips: usize, alpha: f64) -> morph_panel::VlmSolution {
    let mut surface = LiftingSurface::new(
        MorphParameters::rectangular(span, 1.0, 0.12).wing("wing").unwrap(),
        chordwise,
        strips / 2,
        Spacing::Uniform,
    );
    surface.chord_spacing = Spacing::Uniform;
    let steady = VortexLattice::new(Lattice::new(&[surface]).unwrap(), reference(span), VlmOptions::default()).unwrap();
    steady.solve(&FlowCondition::new(10.0, alpha)).unwrap()
}

#[test]
fn steady_limit_is_the_steady_lattice() {
    // Each wing run 80 chords with a step of one chord, so that its wake is all one strength and
    // long: Katz & Plotkin's AR 4 (4 × 12 rings) and the impulsive starts' AR 5 and 20 (8 × 16).
    // Measured: C_L within 0.13 %, 0.12 %, 0.02 %; C_Di within 0.4 %, 0.4 %, 0.7 %; C_m within 1e-4.
    let alpha = 4f64.to_radians();
    for (span, nc, strips) in [(4.0, 4, 12), (5.0, 8, 16), (20.0, 8, 16)] {
        let mut unsteady =
            UnsteadyLattice::new(wing(span, nc, strips, alpha), reference(span), UvlmOptions::new(10.0).with_step(0.1))
                .unwrap();
        let last = unsteady.run_for(8.0).unwrap().pop().unwrap();
        let s = steady_lift(span, nc, strips, alpha);
        let (cl, cm) = (last.loads.coefficients.lift, last.loads.coefficients.pitch);
        assert!((cl / s.total.coefficients.lift - 1.0).abs() < 0.005, "AR {span}: {cl} {}", s.total.coefficients.lift);
        assert!((last.loads.coefficients.drag / s.total.coefficients.drag - 1.0).abs() < 0.01, "AR {span}");
        assert!((cm - s.total.coefficients.pitch).abs() < 5e-4, "AR {span}");
    }
}

/// Wagner's function in the two-dimensional limit (AR 200, 8 chordwise panels, 16 strips, a
/// panel's crossing a step): the lift after an impulsive start to 2°, as a share of 2πα, is
/// Jones's approximation within 2 % from half a chord to 20 chords of travel (measured: +0.7 %,
/// +0.3 %, −0.7 %, −0.7 %, +0.1 %, −0.8 % at 0.5, 1, 2, 5, 10 and 20 chords).
#[test]
fn impulsive_start_is_wagners_in_the_two_dimensional_limit() {
    let alpha = 2f64.to_radians();
    let options = UvlmOptions::new(1.0).with_step(0.125).with_wake_tree(0.05);
    let mut w = UnsteadyLattice::new(wing(200.0, 8, 16, alpha), reference(200.0), options).unwrap();
    let history = w.run_for(20.0).unwrap();
    for chords in [0.5, 1.0, 2.0, 5.0, 10.0, 20.0] {
        let h = &history[(8.0 * chords) as usize - 1];
        let share = h.loads.coefficients.lift / (2.0 * PI * alpha) / wagner(2.0 * h.time);
        assert!((share - 1.0).abs() < 0.02, "{chords} chords: {share}");
    }
}

/// The lift an impulsively started wing of aspect ratio `ar` at 2° has after `s` semichords of
/// travel (4 chordwise panels, 20 strips, a step of a quarter chord), as a share of $2\pi\alpha$.
fn started_lift(ar: f64, s: &[f64]) -> Vec<f64> {
    let alpha = 2f64.to_radians();
    let mut w = UnsteadyLattice::new(wing(ar, 4, 20, alpha), reference(ar), UvlmOptions::new(1.0)).unwrap();
    let end = s.iter().fold(0.0f64, |a, &b| a.max(b));
    let history = w.run_for(0.5 * end).unwrap();
    s.iter()
        .map(|&s| {
            let k = history.iter().position(|h| 2.0 * h.time >= s - 1e-9).unwrap();
            history[k].loads.coefficients.lift / (2.0 * PI * alpha)
        })
        .collect()
}

#[test]
fn impulsive_start_approaches_wagner_as_the_aspect_ratio_grows() {
    // Wagner's function (Jones's approximation, within 1 % of the exact one) at 8, 16 and 30
    // semichords of travel, where the starting vortex is several chords behind the wing.
    let s = [8.0, 16.0, 30.0];
    let error = |ar: f64| -> f64 {
        started_lift(ar, &s).iter().zip(&s).map(|(cl, &s)| (cl / wagner(s) - 1.0).abs()).fold(0.0, f64::max)
    };
    let (e5, e20, e50) = (error(5.0), error(20.0), error(50.0));
    // At aspect ratio 5 the three-dimensional lift is far from the two-dimensional one (the tip
    // vortices take a third of it); the gap closes as the wing lengthens, to a few percent at 50.
    assert!(e5 > 0.25 && e20 < e5 && e50 < e20 && e50 < 0.04, "{e5} {e20} {e50}");
}

#[test]
fn impulsive_lift_falls_after_the_start_then_rises_to_the_steady_lattice() {
    // An impulsively started rectangular wing (AR 4, α = 5°, Katz & Plotkin's case): the start's
    // impulse, a fall while the tip vortices grow, then a monotonic rise as the starting vortex
    // recedes, towards the steady lattice's lift.
    let alpha = 5f64.to_radians();
    let mut w = UnsteadyLattice::new(wing(4.0, 4, 12, alpha), reference(4.0), UvlmOptions::new(10.0)).unwrap();
    let cl = lift(&w.run_for(3.0).unwrap());
    let lowest = (0..cl.len()).min_by(|&a, &b| cl[a].total_cmp(&cl[b])).unwrap();
    assert!(cl[0] > 2.0 * cl[lowest] && lowest < 8);
    assert!(cl[lowest..].windows(2).all(|p| p[1] >= p[0] - 1e-12));
    let target = steady_lift(4.0, 4, 12, alpha).total.coefficients.lift;
    let last = *cl.last().unwrap();
    // After 30 chords: within 0.5 % (the wake follows the freestream, the steady legs the x axis).
    assert!((last / target - 1.0).abs() < 0.005, "{last} {target}");
}

#[test]
fn a_free_wake_keeps_the_steady_lift_and_stays_finite() {
    // A free wake rolls up behind the tips; in steady flight it moves the lift by well under a
    // percent from the prescribed wake's.
    let alpha = 5f64.to_radians();
    let run = |wake| {
        let options = UvlmOptions::new(10.0).with_step(0.05).with_wake(wake).with_core(VortexCore::Uniform(0.05));
        let mut w = UnsteadyLattice::new(wing(4.0, 3, 8, alpha), reference(4.0), options).unwrap();
        w.run_for(1.5).unwrap().pop().unwrap().loads.coefficients.lift
    };
    let (prescribed, free) = (run(WakeModel::Prescribed), run(WakeModel::Free));
    assert!(free.is_finite() && (free / prescribed - 1.0).abs() < 0.01, "{prescribed} {free}");
}

#[test]
fn a_mirrored_motion_gives_mirrored_loads() {
    // Plunging and pitching a wing at −α mirrors the lift and moment of the wing at +α.
    let run = |alpha: f64, sign: f64| {
        let motion =
            wing(3.0, 3, 6, alpha).with_pitch(sign * 0.05, 2.0).unwrap().with_plunge(sign * 0.02, 2.0).unwrap();
        let mut w = UnsteadyLattice::new(motion, reference(3.0), UvlmOptions::new(5.0)).unwrap();
        w.run_for(0.6).unwrap()
    };
    let (up, down) = (run(0.05, 1.0), run(-0.05, -1.0));
    for (a, b) in up.iter().zip(&down) {
        assert!((a.loads.coefficients.lift + b.loads.coefficients.lift).abs() < 1e-9);
        assert!((a.loads.coefficients.pitch + b.loads.coefficients.pitch).abs() < 1e-9);
        assert!((a.loads.coefficients.drag - b.loads.coefficients.drag).abs() < 1e-9);
    }
}

#[test]
fn bad_input_is_refused() {
    let motion = || wing(3.0, 2, 4, 0.05);
    assert!(UnsteadyLattice::new(motion(), reference(3.0), UvlmOptions::new(0.0)).is_err());
    assert!(UnsteadyLattice::new(motion(), reference(3.0), UvlmOptions::new(f64::NAN)).is_err());
    assert!(UnsteadyLattice::new(motion(), reference(3.0), UvlmOptions::new(1.0).with_step(-1.0)).is_err());
    assert!(UnsteadyLattice::new(motion(), reference(3.0), UvlmOptions::new(1.0).with_max_wake_rows(0)).is_err());
    for theta in [-0.1, 1.5, f64::NAN] {
        assert!(UnsteadyLattice::new(motion(), reference(3.0), UvlmOptions::new(1.0).with_wake_tree(theta)).is_err());
        assert!(UnsteadyLattice::new(motion(), reference(3.0), UvlmOptions::new(1.0).with_roll_up_tree(theta)).is_err());
    }
    let mut w = UnsteadyLattice::new(motion(), reference(3.0), UvlmOptions::new(1.0)).unwrap();
    assert!(w.run_for(f64::INFINITY).is_err());
    assert!(RigidMotion::new(vec![], 0.0, Vector3::zeros(), Vector3::zeros()).is_err());
    // A pitch amplitude of a quarter turn or more is no harmonic pitch of a wing.
    assert!(motion().with_pitch(1e300_f64.to_radians(), 1.0).is_err());
    assert!(motion().with_pitch(std::f64::consts::FRAC_PI_2, 1.0).is_err());
    assert!(motion().with_pitch(0.5, 1.0).is_ok());
}

#[test]
fn a_truncated_wake_keeps_its_length() {
    let options = UvlmOptions::new(1.0).with_max_wake_rows(10);
    let mut w = UnsteadyLattice::new(wing(3.0, 2, 4, 0.05), reference(3.0), options).unwrap();
    w.run_for(10.0).unwrap();
    assert_eq!(w.wake_rings(), 10 * 4);
    assert_eq!(w.rings(), 8);
}

/// The first harmonic of `signal` over its last `per_period` samples (about one period), as the
/// complex amplitude of $e^{i\omega t}$: the least-squares fit of a constant, a cosine and a sine,
/// which a window of not quite a whole period does not bias.
fn harmonic(signal: &[f64], times: &[f64], omega: f64, per_period: usize) -> Complex<f64> {
    let n = signal.len();
    let (mut normal, mut right) = (nalgebra::Matrix3::<f64>::zeros(), nalgebra::Vector3::<f64>::zeros());
    for k in n - per_period..n {
        let row = nalgebra::Vector3::new(1.0, (omega * times[k]).cos(), (omega * times[k]).sin());
        normal += row * row.transpose();
        right += row * signal[k];
    }
    let c = normal.lu().solve(&right).unwrap();
    // a cos ωt + b sin ωt = Re((a − ib) e^{iωt})
    Complex::new(c[1], -c[2])
}

/// A wing of aspect ratio `ar` (unit chord, `chordwise` × 16 rings) pitching about its quarter
/// chord (θ, rad) or plunging (h, chords) by `amplitude` at reduced frequency `k` from α = 0, over
/// three periods of `per_period` steps: its lift per unit complex amplitude of the motion and its
/// mean thrust coefficient over the third period.
fn oscillating(
    ar: f64,
    k: f64,
    plunge: bool,
    chordwise: usize,
    per_period: usize,
    amplitude: f64,
) -> (Complex<f64>, f64) {
    let omega = 2.0 * k;
    let period = 2.0 * PI / omega;
    let motion = wing(ar, chordwise, 16, 0.0);
    let motion =
        if plunge { motion.with_plunge(amplitude, omega) } else { motion.with_pitch(amplitude, omega) }.unwrap();
    let options = UvlmOptions::new(1.0).with_step(period / per_period as f64).with_wake_tree(0.05);
    let mut w = UnsteadyLattice::new(motion, reference(ar), options).unwrap();
    let history = w.run_for(3.0 * period).unwrap();
    let times: Vec<f64> = history.iter().map(|h| h.time).collect();
    let motion = w.motion();
    let input: Vec<f64> = times.iter().map(|&t| if plunge { motion.plunge(t).0 } else { motion.pitch(t).0 }).collect();
    let lift = harmonic(&lift(&history), &times, omega, per_period) / harmonic(&input, &times, omega, per_period);
    let n = history.len();
    let thrust = -history[n - per_period..].iter().map(|h| h.loads.coefficients.drag).sum::<f64>() / per_period as f64;
    (lift, thrust)
}

fn harmonic_lift(ar: f64, k: f64, plunge: bool, chordwise: usize, per_period: usize) -> Complex<f64> {
    oscillating(ar, k, plunge, chordwise, per_period, 0.02).0
}

/// Steps a period for a step of about a panel's crossing (the wake's rows as long as the panels).
fn panel_steps(k: f64, chordwise: usize) -> usize {
    (PI * chordwise as f64 / k).round() as usize
}

#[test]
fn harmonic_lift_phase_approaches_theodorsen_as_the_aspect_ratio_grows() {
    // Theodorsen's lift of the pitching (about the quarter chord) and plunging flat plate at
    // k = 0.1 and 0.5: the lattice's phase comes closer to it at every step from AR 5 to 20 to 50
    // (measured with 4 chordwise panels and 32 steps a period: 8.1°, 2.8°, 1.4° at k = 0.1 and
    // 8.1°, 3.7°, 2.8° at 0.5, for pitch and plunge alike).
    for plunge in [false, true] {
        for k in [0.1, 0.5] {
            let theory = if plunge { theodorsen_lift(k, 0.0, 1.0, 0.25) } else { theodorsen_lift(k, 1.0, 0.0, 0.25) };
            let phase_error = |ar| (harmonic_lift(ar, k, plunge, 4, 32) / theory).arg().abs();
            let (e5, e20, e50) = (phase_error(5.0), phase_error(20.0), phase_error(50.0));
            assert!(e20 < e5 && e50 < e20, "plunge {plunge} k {k}: {e5} {e20} {e50}");
        }
    }
}

/// The two-dimensional limit (AR 50), a step of a panel's crossing, 4 chordwise panels at k = 0.1,
/// 8 at 0.5 and 16 at 1.0: pitch about the quarter chord and plunge give Theodorsen's lift within
/// 3 % in amplitude and 2° in phase (measured: −1.1 %, +1.5° at k = 0.1; +1.5 % (pitch) and
/// +1.8 % (plunge), +1.5° at 0.5; +1.7 % and +2.1 %, +0.7° and +0.5° at 1.0). With the newest
/// shed vortex a quarter step behind the rings' trailing edge instead of the surface's, the
/// amplitude at k = 0.5 was 13 % above Theodorsen's with 8 panels and 8 % with 16, falling as the
/// square root of the panel.
#[test]
fn harmonic_lift_is_theodorsens_in_the_two_dimensional_limit() {
    for plunge in [false, true] {
        for (k, chordwise) in [(0.1, 4), (0.5, 8), (1.0, 16)] {
            let theory = if plunge { theodorsen_lift(k, 0.0, 1.0, 0.25) } else { theodorsen_lift(k, 1.0, 0.0, 0.25) };
            let c = harmonic_lift(50.0, k, plunge, chordwise, panel_steps(k, chordwise)) / theory;
            assert!(
                (c.norm() - 1.0).abs() < 0.03 && c.arg().abs() < 2f64.to_radians(),
                "plunge {plunge}, k {k}: {} %, {}°",
                100.0 * (c.norm() - 1.0),
                c.arg().to_degrees()
            );
        }
    }
}

#[test]
fn harmonic_lift_converges_to_theodorsen_with_the_chordwise_panels() {
    // At k = 1 the apparent mass is most of the lift: the amplitude error falls about as the panel
    // size, 4 to 8 to 16 panels on the chord at AR 50 (measured 10.9 %, 4.1 %, 1.7 %).
    let theory = theodorsen_lift(1.0, 1.0, 0.0, 0.25);
    let errors: Vec<f64> = [4, 8, 16]
        .iter()
        .map(|&n| (harmonic_lift(50.0, 1.0, false, n, panel_steps(1.0, n)).norm() / theory.norm() - 1.0).abs())
        .collect();
    assert!(errors.windows(2).all(|p| p[1] < 0.7 * p[0]), "{errors:?}");
}

/// Garrick's mean thrust of a plunging plate (its leading-edge suction) in the two-dimensional
/// limit (AR 200, a panel's crossing a step, 0.05 chords): within 2 % at k = 0.5 with 8 chordwise
/// panels and at k = 1.0 with 16 (measured −1.2 % and −1.7 %; −2.7 % at k = 1.0 with 8). The
/// lattice's suction is the Kutta–Joukowski force on its bound segments in the flow relative to
/// the moving plate.
#[test]
fn a_plunging_plate_gives_garricks_thrust() {
    for (k, chordwise) in [(0.5, 8), (1.0, 16)] {
        let (_, thrust) = oscillating(200.0, k, true, chordwise, panel_steps(k, chordwise), 0.05);
        let theory = garrick_thrust(k, 0.05);
        assert!((thrust / theory - 1.0).abs() < 0.02, "k {k}: {thrust} against Garrick's {theory}");
    }
}

/// Ptera Software 5.1.0's pitching wing (`tests/data/ptera/pitching.py`: AR 5, 8 × 16 rings, 1°
/// about the quarter chord on 5°, a panel's crossing a step, three periods): the lift's first
/// harmonic over the third period, its amplitude over the quasi-steady one (each code's own
/// steady lift slope) within 5 % and its phase within 5° of Ptera's (measured: 0.971 against
/// 0.964 and 5.0° against 4.4° at k = 0.1; 1.002 against 1.015 and 39.9° against 35.7° at 0.5).
/// Ptera's rate of circulation is a first-order backward difference, which lags by half a step:
/// 3.6° at k = 0.5.
#[test]
fn a_pitching_wing_follows_ptera() {
    let (alpha, amplitude) = (5f64.to_radians(), 1f64.to_radians());
    let ptera_slope = ptera_lift(&ptera_run("impulsive_ar5.json")).last().unwrap() / alpha;
    let our_slope = steady_lift(5.0, 8, 16, alpha).total.coefficients.lift / alpha;
    for (k, file) in [(0.1, "pitching_k0.1.json"), (0.5, "pitching_k0.5.json")] {
        let run = ptera_run(file);
        let (dt, period) = (run["dt"].as_f64().unwrap(), run["period"].as_f64().unwrap());
        let ptera = ptera_lift(&run);
        let per_period = (period / dt).round() as usize;
        let omega = 2.0 * PI / period;
        // Ptera's step i at i steps of travel, its pitch sin(ωt).
        let times: Vec<f64> = (0..ptera.len()).map(|i| i as f64 * dt).collect();
        let input: Vec<f64> = times.iter().map(|t| amplitude * (omega * t).sin()).collect();
        let theirs =
            harmonic(&ptera, &times, omega, per_period) / harmonic(&input, &times, omega, per_period) / ptera_slope;

        let motion = wing(5.0, 8, 16, alpha).with_pitch(amplitude, omega).unwrap();
        let options = UvlmOptions::new(10.0).with_step(dt).with_wake_tree(0.1);
        let mut w = UnsteadyLattice::new(motion, reference(5.0), options).unwrap();
        let history = w.run_for(3.0 * period).unwrap();
        let times: Vec<f64> = history.iter().map(|h| h.time).collect();
        let input: Vec<f64> = times.iter().map(|&t| w.motion().pitch(t).0).collect();
        let ours = harmonic(&lift(&history), &times, omega, per_period)
            / harmonic(&input, &times, omega, per_period)
            / our_slope;
        assert!(
            (ours.norm() / theirs.norm() - 1.0).abs() < 0.05 && (ours / theirs).arg().abs() < 5f64.to_radians(),
            "k {k}: {} at {}° against Ptera's {} at {}°",
            ours.norm(),
            ours.arg().to_degrees(),
            theirs.norm(),
            theirs.arg().to_degrees()
        );
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// Any finite input gives finite loads or an error, never a panic; a sign change of α and of
    /// the motion mirrors the lift.
    #[test]
    fn no_panic_and_mirrored_lift(
        span in -1.0f64..10.0, chord in -0.5f64..3.0, nc in 0usize..4, ns in 0usize..6,
        alpha in -0.5f64..0.5, speed in -5.0f64..50.0, amplitude in -0.2f64..0.2, omega in 0.0f64..20.0,
    ) {
        let build = |sign: f64| -> Option<Vec<UnsteadyLoads>> {
            let grid = SurfaceGrid::rectangular(span, chord, nc, ns).ok()?;
            let point = Vector3::new(0.25 * chord, 0.0, 0.0);
            let motion = RigidMotion::new(vec![grid], sign * alpha, point, point).ok()?.with_pitch(sign * amplitude, omega).ok()?;
            let reference = Reference { area: span * chord, chord, span, point };
            let mut w = UnsteadyLattice::new(motion, reference, UvlmOptions::new(speed)).ok()?;
            w.run_for(5.0 * w.step_size()).ok()
        };
        if let (Some(up), Some(down)) = (build(1.0), build(-1.0)) {
            for (a, b) in up.iter().zip(&down) {
                let (l, m) = (a.loads.coefficients.lift, b.loads.coefficients.lift);
                proptest::prop_assert!(l.is_finite() && (l + m).abs() <= 1e-9 * (1.0 + l.abs()));
            }
        }
    }
}

/// A pitching wing symmetric about y = 0 evaluates its wake at half the targets and mirrors the
/// rest; the same wing moved a micrometre sideways (no longer symmetric, every target evaluated)
/// gives the same loads to 1e-6.
#[test]
fn the_mirrored_wake_evaluation_equals_the_direct_one() {
    let run = |dy: f64| {
        let grid = SurfaceGrid::rectangular(4.0, 1.0, 3, 8).unwrap();
        let points = grid.points().iter().map(|p| p + Vector3::new(0.0, dy, 0.0)).collect();
        let quarter = Vector3::new(0.25, dy, 0.0);
        let motion = RigidMotion::new(vec![grid.with_points(points).unwrap()], 0.05, quarter, quarter)
            .unwrap()
            .with_pitch(0.03, 4.0)
            .unwrap();
        let mut w = UnsteadyLattice::new(motion, reference(4.0), UvlmOptions::new(10.0)).unwrap();
        w.run_for(1.0).unwrap()
    };
    let (symmetric, shifted) = (run(0.0), run(1e-6));
    for (a, b) in symmetric.iter().zip(&shifted) {
        let (a, b) = (&a.loads.coefficients, &b.loads.coefficients);
        approx::assert_relative_eq!(a.lift, b.lift, max_relative = 1e-6, epsilon = 1e-9);
        approx::assert_relative_eq!(a.pitch, b.pitch, max_relative = 1e-6, epsilon = 1e-9);
        assert!(a.side.abs() < 1e-12 && a.roll.abs() < 1e-12, "{a:?}");
    }
}

/// A file of Ptera Software's runs (`tests/data/ptera`, one JSON object a file).
fn ptera_run(file: &str) -> serde_json::Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ptera").join(file);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A run's lift coefficient, step by step.
fn ptera_lift(run: &serde_json::Value) -> Vec<f64> {
    run["CL"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()
}

/// Ptera Software 5.1.0's lift of the same impulsively started wings (`tests/data/ptera`: AR 5 and
/// 20, 8 uniform chordwise panels and 16 spanwise, α = 5°, a panel's crossing per step), each
/// step's as a share of its last, Ptera's step `i` taken at `i` steps of travel as its own
/// convention has it: within 0.03 at 1, 2, 5 and 10 chords of travel (measured: 0.004, 0.002,
/// 0.000, 0.000 on AR 5 and 0.004, 0.002, 0.000, 0.000 on AR 20). With the newest shed vortex a
/// quarter step behind the rings' trailing edge, the lattice's lift was 0.04 ahead after a chord.
#[test]
fn an_impulsive_start_follows_ptera() {
    for (ar, file) in [(5.0, "impulsive_ar5.json"), (20.0, "impulsive_ar20.json")] {
        let ptera = ptera_lift(&ptera_run(file));
        let options = UvlmOptions::new(10.0).with_step(0.0125);
        let mut w = UnsteadyLattice::new(wing(ar, 8, 16, 5f64.to_radians()), reference(ar), options).unwrap();
        let ours = lift(&w.run_for(2.0).unwrap());
        assert_eq!(ours.len(), ptera.len());
        for chords in [1usize, 2, 5, 10] {
            // Ours: step k ends at (k + 1) steps of travel; Ptera's step i at i.
            let (k, i) = (8 * chords - 1, 8 * chords);
            let (a, b) = (ours[k] / ours[ours.len() - 1], ptera[i] / ptera[ptera.len() - 1]);
            assert!((a - b).abs() < 0.03, "AR {ar}, {chords} chords: {a} against Ptera's {b}");
        }
    }
}

/// A rigid motion keeps its first factorisation and updates it for the newest wake rings
/// (Woodbury): the strengths and loads of a pitching and plunging wing, with a prescribed and a
/// free wake, are those of assembling and factorising every step, to 1e-10 of the largest.
#[test]
fn the_rigid_update_gives_the_refactorised_strengths() {
    for wake in [WakeModel::Prescribed, WakeModel::Free] {
        let run = |update: bool| {
            let motion = wing(4.0, 4, 8, 0.05).with_pitch(0.1, 3.0).unwrap().with_plunge(0.05, 2.0).unwrap();
            let options = UvlmOptions::new(5.0).with_wake(wake).with_factorisation_update(update);
            let mut w = UnsteadyLattice::new(motion, reference(4.0), options).unwrap();
            let loads = w.run_for(1.0).unwrap();
            assert_eq!(w.factorisations(), if update { 1 } else { loads.len() });
            (w.circulation().to_vec(), lift(&loads))
        };
        let ((gamma, lift), (gamma0, lift0)) = (run(true), run(false));
        let size = gamma0.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        assert!(gamma.iter().zip(&gamma0).all(|(a, b)| (a - b).abs() <= 1e-10 * size));
        let size = lift0.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        assert!(lift.iter().zip(&lift0).all(|(a, b)| (a - b).abs() <= 1e-10 * size), "{wake:?}");
    }
}

/// The wake's tree (`UvlmOptions::wake_tree`): opened everywhere (θ = 0) it is the direct sum,
/// for a pitching wing's prescribed wake (old rows in tree blocks carried with the flow) and a
/// free wake (one tree a step); at θ = 0.05 the lift stays within 2e-4 of the largest (measured
/// 7e-5 on the 8 × 16 AR 5 case of `docs/performance.md`) and falls as θ shrinks.
#[test]
fn the_wake_tree_is_the_direct_sum_when_opened_and_close_when_not() {
    let run = |wake: WakeModel, tree: Option<f64>, steps: usize| {
        let motion = wing(4.0, 4, 8, 0.05).with_pitch(0.05, 0.8).unwrap();
        let mut options = UvlmOptions::new(1.0).with_wake(wake).with_step(0.125);
        if let Some(theta) = tree {
            options = options.with_wake_tree(theta);
        }
        let mut w = UnsteadyLattice::new(motion, reference(4.0), options).unwrap();
        lift(&(0..steps).map(|_| w.advance().unwrap()).collect::<Vec<_>>())
    };
    let largest_difference = |a: &[f64], b: &[f64]| {
        let size = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / size
    };
    // 160 steps: the prescribed wake has its oldest rows in two blocks by the end.
    let direct = run(WakeModel::Prescribed, None, 160);
    assert!(largest_difference(&direct, &run(WakeModel::Prescribed, Some(0.0), 160)) < 1e-12);
    let (fine, coarse) = (
        largest_difference(&direct, &run(WakeModel::Prescribed, Some(0.05), 160)),
        largest_difference(&direct, &run(WakeModel::Prescribed, Some(0.3), 160)),
    );
    assert!(fine < 2e-4 && fine < coarse, "{fine} {coarse}");
    let free = run(WakeModel::Free, None, 40);
    // The roll-up sums the far wake's leaves in single precision (`Near::Single`), and the free
    // wake carries that rounding from step to step: measured 6.4e-7 (1.8e-12 in double precision).
    let opened = largest_difference(&free, &run(WakeModel::Free, Some(0.0), 40));
    assert!(opened < 3e-6, "{opened}");
    assert!(largest_difference(&free, &run(WakeModel::Free, Some(0.05), 40)) < 2e-4);
}

/// A motion that claims nothing of itself (neither stationary nor rigid): the solver assembles
/// and factorises its matrix at every step.
struct Unknown(RigidMotion);

impl Motion for Unknown {
    fn surfaces(&self, t: f64) -> morph_panel::Result<Vec<SurfaceState>> {
        self.0.surfaces(t)
    }

    fn reference_point(&self, t: f64) -> Vector3<f64> {
        self.0.reference_point(t)
    }
}

/// Surfaces that stand still keep their one factorisation with a free wake too (the newest wake
/// row sits where the kinematic velocity puts it, Katz & Plotkin §13.8), and the loads' near
/// field from its stored influences: the loads are those of assembling and factorising every
/// step and summing the near field over the segments, to 1e-10 of the largest; and a symmetric wing's wake,
/// rolled up by the tree, stays its own mirror image to the last bit.
#[test]
fn a_stationary_free_wake_keeps_one_factorisation_and_its_symmetry() {
    let options = UvlmOptions::new(1.0)
        .with_step(0.25)
        .with_wake(WakeModel::Free)
        .with_core(VortexCore::Uniform(0.05))
        .with_wake_tree(0.2)
        .with_roll_up_tree(0.7);
    let motion = || wing(4.0, 3, 8, 0.08);
    let mut kept = UnsteadyLattice::new(motion(), reference(4.0), options).unwrap();
    let mut assembled = UnsteadyLattice::new(Unknown(motion()), reference(4.0), options).unwrap();
    let (a, b) = (lift(&kept.run_for(10.0).unwrap()), lift(&assembled.run_for(10.0).unwrap()));
    assert_eq!((kept.factorisations(), assembled.factorisations()), (1, a.len()));
    let size = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= 1e-10 * size));
    let rows = kept.wake_rows(0).unwrap();
    assert_eq!(rows.len(), 41);
    for row in rows {
        for (p, q) in row.iter().zip(row.iter().rev()) {
            // To the bit: the mirror image's velocity is its partner's, mirrored.
            assert_eq!(Vector3::new(p.x, -p.y, p.z), *q);
        }
    }
    // The wake did roll up: its tips moved inboard and off the prescribed wake's sheet (which
    // stays at the trailing edge's height).
    let rows = kept.wake_rows(0).unwrap();
    let (edge, last) = (rows[0][0], rows[40][0]);
    assert!(last.y > edge.y + 0.05 && (last.z - edge.z).abs() > 0.02, "{edge} {last}");
}

/// A free wake's roll-up by a tree of its own vertices (`UvlmOptions::roll_up_tree`), the wake's
/// flow at the surfaces summed directly, over 40 steps of a pitching wing with a core of 5 % of the
/// chord: opened everywhere (θ = 0) it is the direct sum to rounding; the lift's difference grows
/// with θ and stays within 5e-5 of the largest at θ = 0.7, 1e-4 at 1 (the wake moves by a step's
/// share of the roll-up's error). Without a core, a wake vortex that passes close to the wing
/// makes the lift jump on any perturbation (2.6e-2 of the largest at one step at θ = 0.2 here).
#[test]
fn the_roll_up_tree_is_the_direct_sum_when_opened_and_close_when_not() {
    let run = |tree: Option<f64>| {
        let motion = wing(4.0, 4, 8, 0.05).with_pitch(0.05, 0.8).unwrap();
        let mut options =
            UvlmOptions::new(1.0).with_wake(WakeModel::Free).with_step(0.125).with_core(VortexCore::Uniform(0.05));
        if let Some(theta) = tree {
            options = options.with_roll_up_tree(theta);
        }
        let mut w = UnsteadyLattice::new(motion, reference(4.0), options).unwrap();
        lift(&(0..40).map(|_| w.advance().unwrap()).collect::<Vec<_>>())
    };
    let direct = run(None);
    let size = direct.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let difference = |other: &[f64]| direct.iter().zip(other).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / size;
    // The tree's kernel rounds otherwise than the direct sum's, and a free wake carries the
    // difference from step to step: measured 3.6e-12.
    let opened = difference(&run(Some(0.0)));
    assert!(opened < 1e-10, "{opened}");
    // Measured 5.1e-8, 5.9e-7, 1.4e-6, 3.7e-6, 1.1e-5 and 2.1e-5 at θ = 0.1, 0.2, 0.3, 0.5, 0.7, 1.
    let e: Vec<f64> = [0.1, 0.3, 0.7, 1.0].iter().map(|&t| difference(&run(Some(t)))).collect();
    assert!(e.windows(2).all(|w| w[0] < w[1]) && e[2] < 5e-5 && e[3] < 1e-4, "{e:?}");
}
