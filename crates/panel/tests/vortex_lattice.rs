//! Validation of the vortex-lattice solver against published results and closed forms.

use approx::assert_relative_eq;
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::{
    Airfoil, Lattice, Layout, LiftingSurface, MorphParameters, Reference, Section, Spacing, Spanwise, VortexPlacement,
    Wing,
};
use morph_panel::flow::stability_to_body;
use morph_panel::{Coefficients, FlowCondition, PanelError, StabilityDerivatives, VlmOptions, VortexLattice};
use nalgebra::Vector3;

fn flat_wing(aspect: f64, sweep: f64, nc: usize, ns: usize, spacing: Spacing) -> (LiftingSurface, Reference) {
    let p = MorphParameters { sweep, ..MorphParameters::rectangular(aspect, 1.0, 0.12) };
    let mut s = LiftingSurface::new(p.wing("wing").unwrap(), nc, ns, spacing);
    s.chord_spacing = if nc == 1 { Spacing::Uniform } else { Spacing::Cosine };
    (s, Reference { area: aspect, chord: 1.0, span: aspect, point: Vector3::zeros() })
}

fn model(surfaces: &[LiftingSurface], reference: Reference) -> VortexLattice {
    VortexLattice::new(Lattice::new(surfaces).unwrap(), reference, VlmOptions::default()).unwrap()
}

fn helmbold(aspect: f64) -> f64 {
    2.0 * std::f64::consts::PI * aspect / (2.0 + (aspect * aspect + 4.0).sqrt())
}

/// Bertin & Smith, Aerodynamics for Engineers, Example 7.2: flat wing, AR 5, quarter-chord sweep
/// 45°, taper 1, one chordwise and four spanwise horseshoes per semispan (uniform). Published:
/// C_L = 3.443 α and Γ_n / (4π b U∞ α) = 0.0273, 0.0287, 0.0286, 0.0250 from root to tip.
/// Bertin computes the lift from the circulation, ρU∞∫Γ dy: our far-field (Trefftz) lift.
#[test]
fn bertin_smith_swept_wing() {
    let (surface, reference) = flat_wing(5.0, 45f64.to_radians(), 1, 4, Spacing::Uniform);
    let m = model(&[surface], reference);
    let (speed, alpha) = (10.0, 1f64.to_radians());
    let s = m.solve(&FlowCondition::new(speed, alpha)).unwrap();
    assert_relative_eq!(s.trefftz.lift / alpha, 3.443, max_relative = 1e-3);
    let published = [0.0273, 0.0287, 0.0286, 0.0250];
    for (gamma, expected) in s.gamma[..4].iter().zip(published) {
        let b = reference.span;
        assert_relative_eq!(gamma / (4.0 * std::f64::consts::PI * b * speed * alpha), expected, epsilon = 6e-5);
    }
}

/// Flat rectangular wings: C_Lα lies below Helmbold's estimate 2πA/(2 + √(A² + 4)) by the few
/// percent a lifting-surface solution sits below it (< 8 %), and converges monotonically under
/// refinement, in both placements.
#[test]
fn rectangular_wings_below_helmbold_and_converging() {
    // Observed orders (measured): AVL's placement about 2.6, the mean surface about 0.9.
    for (placement, min_order) in [(VortexPlacement::Avl, 2.0), (VortexPlacement::MeanSurface, 0.5)] {
        for aspect in [3.5, 5.0, 10.0] {
            let slopes: Vec<f64> = [(2, 8), (4, 16), (8, 32)]
                .iter()
                .map(|&(nc, ns)| {
                    let (s, r) = flat_wing(aspect, 0.0, nc, ns, Spacing::Cosine);
                    let lattice = Lattice::with_placement(&[s], placement).unwrap();
                    let m = VortexLattice::new(lattice, r, VlmOptions::default()).unwrap();
                    m.derivatives(&FlowCondition::new(10.0, 0.05)).unwrap().1.alpha.lift
                })
                .collect();
            let h = helmbold(aspect);
            let finest = slopes[2];
            assert!(finest < h && finest > 0.92 * h, "{placement:?} AR {aspect}: {finest} vs Helmbold {h}");
            let (d1, d2) = (slopes[0] - slopes[1], slopes[1] - slopes[2]);
            let order = (d1 / d2).log2();
            assert!(
                d1 * d2 > 0.0 && order > min_order,
                "{placement:?} AR {aspect}: {slopes:?}, observed order {order}"
            );
        }
    }
}

/// An elliptic wing (AR 10.2, straight quarter-chord line, sections at y = s·sin θ) with
/// `n` strips per half and `nc` chordwise panels; returns the solution and the aspect ratio.
fn elliptic(n: u32, nc: usize) -> (morph_panel::VlmSolution, f64) {
    let (semispan, root) = (4.0, 1.0);
    let sections: Vec<Section> = (0..=n)
        .map(|k| {
            let y = semispan * (std::f64::consts::FRAC_PI_2 * f64::from(k) / f64::from(n)).sin();
            let c = (root * (1.0 - (y / semispan).powi(2)).max(0.0).sqrt()).max(1e-3 * root);
            Section::new(Vector3::new(0.25 * (root - c), y, 0.0), c, 0.0, Airfoil::default()).unwrap()
        })
        .collect();
    let wing = Wing::new("ellipse", sections, Layout::Mirrored).unwrap();
    let area = wing.area();
    let mut surface = LiftingSurface::new(wing, nc, 0, Spacing::Uniform);
    surface.spanwise = Spanwise::PerSegment(vec![(1, Spacing::Uniform); n as usize]);
    let reference = Reference { area, chord: root, span: 2.0 * semispan, point: Vector3::zeros() };
    (model(&[surface], reference).solve(&FlowCondition::new(10.0, 0.08)).unwrap(), reference.span.powi(2) / area)
}

/// An elliptic planform: e within 1 % of 1 (it converges to 1 at first order in the strip count,
/// from 1.03 at 20 strips per half), the Trefftz-plane drag within 1 % of the elliptic load's
/// closed form C_L²/(πA), and the near-field drag within 3 % of it (two chordwise panels).
#[test]
fn elliptic_wing_has_unit_span_efficiency() {
    let (s, aspect) = elliptic(100, 2);
    assert_relative_eq!(s.span_efficiency, 1.0, epsilon = 0.01);
    let cl = s.trefftz.lift;
    assert_relative_eq!(s.trefftz.drag, cl * cl / (std::f64::consts::PI * aspect), max_relative = 0.01);
    assert_relative_eq!(s.total.coefficients.drag, s.trefftz.drag, max_relative = 0.03);
    let errors: Vec<f64> = [25, 50, 100].iter().map(|&n| (elliptic(n, 1).0.span_efficiency - 1.0).abs()).collect();
    assert!(errors[1] < 0.7 * errors[0] && errors[2] < 0.7 * errors[1], "{errors:?}");
}

/// The default aircraft (the thesis MAV's file) at a sweep (rad) and span change, its lattices
/// coarsened to `[wing chordwise, wing spanwise, tails chordwise, tails spanwise]`, about `point`.
fn thesis_geometry(
    sweep: f64,
    span: f64,
    [wc, ws, tc, ts]: [usize; 4],
    point: Vector3<f64>,
) -> morph_geometry::Aircraft {
    let mut file = AircraftDefinition::thesis_mav();
    for (k, s) in file.surfaces.iter_mut().enumerate() {
        (s.lattice.chordwise, s.lattice.spanwise) = if k == 0 { (wc, ws) } else { (tc, ts) };
    }
    file.geometry(&[sweep, span], point).unwrap()
}

fn thesis_aircraft(sweep: f64, span: f64) -> VortexLattice {
    let a = thesis_geometry(sweep, span, [4, 8, 2, 3], Vector3::new(0.1, 0.0, 0.0));
    VortexLattice::new(Lattice::new(&a.surfaces).unwrap(), a.reference, VlmOptions::default()).unwrap()
}

#[test]
fn linear_in_alpha_at_small_angles() {
    let (s, r) = flat_wing(5.0, 0.2, 4, 8, Spacing::Cosine);
    let m = model(&[s], r);
    let cl = |deg: f64| m.solve(&FlowCondition::new(10.0, deg.to_radians())).unwrap().total.coefficients.lift;
    assert_relative_eq!(cl(2.0), 2.0 * cl(1.0), max_relative = 1e-3);
    assert_relative_eq!(cl(-1.0), -cl(1.0), max_relative = 1e-12);
}

#[test]
fn symmetric_flow_gives_no_lateral_loads() {
    let m = thesis_aircraft(0.3, 0.5);
    assert!(m.uses_symmetry());
    let flow = FlowCondition::new(18.0, 0.06).with_control("elevator", -0.05);
    let c = m.solve(&flow).unwrap().total.coefficients;
    assert!(c.lift > 0.1);
    for v in [c.side, c.roll, c.yaw] {
        assert!(v.abs() < 1e-12, "{c:?}");
    }
}

#[test]
fn symmetric_split_equals_full_solve() {
    let a = thesis_geometry(0.2, 0.3, [3, 6, 2, 3], Vector3::new(0.1, 0.0, 0.02));
    let lattice = Lattice::new(&a.surfaces).unwrap();
    let split = VortexLattice::new(lattice.clone(), a.reference, VlmOptions::default()).unwrap();
    let full = VortexLattice::new(lattice, a.reference, VlmOptions::default().with_symmetry(false)).unwrap();
    assert!(split.uses_symmetry() && !full.uses_symmetry());
    let flow = FlowCondition { beta: 0.05, rates: Vector3::new(0.3, -0.2, 0.1), ..FlowCondition::new(15.0, 0.07) };
    let (s1, d1) = split.derivatives(&flow).unwrap();
    let (s2, d2) = full.derivatives(&flow).unwrap();
    for (g1, g2) in s1.gamma.iter().zip(&s2.gamma) {
        assert_relative_eq!(g1, g2, epsilon = 1e-10, max_relative = 1e-9);
    }
    assert_relative_eq!(d1.beta.yaw, d2.beta.yaw, max_relative = 1e-9);
    assert_relative_eq!(d1.roll_rate.roll, d2.roll_rate.roll, max_relative = 1e-9);
}

/// The split's halves, assembled without the full rows, on AVL's own files: the Boeing 737 (a
/// centreline fin in the plane of symmetry, a wakeless surface whose rows hold its strips' total
/// circulation) and the wind-tunnel test (a tunnel of walls, a component of its own): every
/// circulation and derivative equals the full f64 solve's (1e-10 of the largest circulation).
#[test]
fn symmetric_split_equals_full_solve_on_avls_files() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl_samples");
    for name in ["b737.avl", "ttest.avl"] {
        let geometry = morph_geometry::AvlGeometry::read(&folder.join(name)).unwrap();
        let lattice = geometry.lattice().unwrap();
        let split = VortexLattice::new(lattice.clone(), geometry.reference, VlmOptions::avl()).unwrap();
        let options = VlmOptions::avl().with_symmetry(false).with_mixed_precision(false);
        let full = VortexLattice::new(lattice, geometry.reference, options).unwrap();
        assert!(split.uses_symmetry() && !full.uses_symmetry(), "{name}");
        let flow = FlowCondition { beta: 0.04, rates: Vector3::new(0.2, -0.1, 0.15), ..FlowCondition::new(1.0, 0.06) };
        let (s1, d1) = split.derivatives(&flow).unwrap();
        let (s2, d2) = full.derivatives(&flow).unwrap();
        let largest = s2.gamma.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        for (g1, g2) in s1.gamma.iter().zip(&s2.gamma) {
            assert!((g1 - g2).abs() <= 1e-10 * largest, "{name}: {g1} against {g2}");
        }
        let rates = |d: &StabilityDerivatives| [d.alpha, d.beta, d.roll_rate, d.pitch_rate, d.yaw_rate];
        for (a, b) in rates(&d1).iter().zip(rates(&d2)) {
            for (x, y) in a.values().iter().zip(b.values()) {
                assert_relative_eq!(*x, y, epsilon = 1e-9, max_relative = 1e-8);
            }
        }
    }
}

/// Every right-hand-side derivative equals a central difference of the full solve (1e-6 relative).
#[test]
fn derivatives_equal_finite_differences() {
    let base = FlowCondition { beta: 0.03, rates: Vector3::new(0.1, 0.05, -0.08), ..FlowCondition::new(18.0, 0.05) }
        .with_control("elevator", 0.02);
    assert_derivatives_are_rates(&thesis_aircraft(0.25, 0.7), &base);
}

/// The same with a fuselage beside the surfaces and a drag polar on every strip (AVL's
/// Bubble Dancer sailplane `bd.avl` with its pod, and a typed CDCL polar, in stall on some
/// strips): the bodies' and the viscous forces' rates are exact too.
#[test]
fn derivatives_with_bodies_and_polars_equal_finite_differences() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl_samples");
    let geometry = morph_geometry::AvlGeometry::read(&folder.join("bd.avl")).unwrap();
    assert!(!geometry.bodies.is_empty());
    let mut lattice = geometry.lattice().unwrap();
    let polar = morph_geometry::Cdcl::from_points([-0.2, 0.02, 0.3, 0.01, 0.45, 0.015]).unwrap();
    for strip in &mut lattice.strips {
        strip.polar = Some(morph_geometry::StripPolar::Typed(polar));
    }
    let model = VortexLattice::new(lattice, geometry.reference, VlmOptions::avl().with_mach(0.3))
        .unwrap()
        .with_bodies(&geometry.bodies)
        .unwrap();
    let base = FlowCondition { beta: 0.05, rates: Vector3::new(0.3, 0.2, -0.25), ..FlowCondition::new(18.0, 0.06) }
        .with_control("elevator", 0.02);
    let (s, _) = model.derivatives(&base).unwrap();
    assert!(s.viscous_drag > 0.01 && s.bodies.len() == 1, "{} {:?}", s.viscous_drag, s.bodies);
    assert_derivatives_are_rates(&model, &base);
}

fn assert_derivatives_are_rates(m: &VortexLattice, base: &FlowCondition) {
    let (_, d) = m.derivatives(base).unwrap();
    let h = 1e-5;
    let c = |flow: &FlowCondition| m.solve(flow).unwrap().total.coefficients;
    let central = |plus: FlowCondition, minus: FlowCondition, scale: f64| {
        let (a, b) = (c(&plus), c(&minus));
        let f = |x: f64, y: f64| (x - y) / (2.0 * h) * scale;
        Coefficients {
            lift: f(a.lift, b.lift),
            drag: f(a.drag, b.drag),
            side: f(a.side, b.side),
            roll: f(a.roll, b.roll),
            pitch: f(a.pitch, b.pitch),
            yaw: f(a.yaw, b.yaw),
        }
    };
    let with = |f: &dyn Fn(&mut FlowCondition, f64)| {
        let (mut p, mut q) = (base.clone(), base.clone());
        f(&mut p, h);
        f(&mut q, -h);
        (p, q)
    };
    let rate = |axis: usize| {
        move |flow: &mut FlowCondition, step: f64| flow.rates += stability_to_body(flow.alpha, Vector3::ith(axis, step))
    };
    let (v, r) = (base.airspeed, m.reference());
    let cases: Vec<(&str, Coefficients, Coefficients)> = vec![
        ("alpha", d.alpha, {
            let (p, q) = with(&|f, s| f.alpha += s);
            central(p, q, 1.0)
        }),
        ("beta", d.beta, {
            let (p, q) = with(&|f, s| f.beta += s);
            central(p, q, 1.0)
        }),
        ("p", d.roll_rate, {
            let (p, q) = with(&rate(0));
            central(p, q, 2.0 * v / r.span)
        }),
        ("q", d.pitch_rate, {
            let (p, q) = with(&rate(1));
            central(p, q, 2.0 * v / r.chord)
        }),
        ("r", d.yaw_rate, {
            let (p, q) = with(&rate(2));
            central(p, q, 2.0 * v / r.span)
        }),
        ("elevator", d.controls[0].1, {
            let (p, q) = with(&|f, s| *f.controls.get_mut("elevator").unwrap() += s);
            central(p, q, 1.0)
        }),
    ];
    for (name, analytic, numeric) in cases {
        let pairs = [
            (analytic.lift, numeric.lift),
            (analytic.drag, numeric.drag),
            (analytic.side, numeric.side),
            (analytic.roll, numeric.roll),
            (analytic.pitch, numeric.pitch),
            (analytic.yaw, numeric.yaw),
        ];
        for (k, (a, n)) in pairs.into_iter().enumerate() {
            assert!(
                approx::relative_eq!(a, n, epsilon = 1e-7, max_relative = 1e-6),
                "{name}, load {k}: {a} against {n}"
            );
        }
    }
}

/// AVL's NOALBE and NOLOAD: a surface that sees no freestream carries no circulation of its own
/// (far from the wing, only what the wing induces there), and one whose loads do not count leaves the totals and the
/// Trefftz plane: a wing beside a far NOALBE, NOLOAD plate gives the wing's loads alone.
#[test]
fn surfaces_without_freestream_or_load_are_as_avl_has_them() {
    let (wing, reference) = flat_wing(5.0, 0.0, 4, 8, Spacing::Cosine);
    let (mut plate, _) = flat_wing(5.0, 0.0, 4, 8, Spacing::Cosine);
    let lifted = plate.wing.sections().iter().cloned().map(|mut s| {
        s.leading_edge.z += 200.0;
        s
    });
    plate.wing = Wing::new("plate", lifted.collect(), Layout::Mirrored).unwrap();
    (plate.load, plate.freestream_angles, plate.component) = (false, false, 1);
    let flow = FlowCondition { beta: 0.05, rates: Vector3::new(0.1, 0.2, 0.0), ..FlowCondition::new(10.0, 0.1) };
    let alone = model(std::slice::from_ref(&wing), reference).solve(&flow).unwrap();
    let both = model(&[wing, plate], reference).solve(&flow).unwrap();
    let plate_gamma = both.gamma[alone.gamma.len()..].iter().fold(0.0f64, |m, g| m.max(g.abs()));
    // Only what the wing induces 40 spans away: below (span / distance)² of the wing's own.
    let bound = (5.0f64 / 200.0).powi(2) * alone.gamma.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    assert!(plate_gamma < bound, "{plate_gamma} against {bound}");
    assert_relative_eq!(both.total.force, alone.total.force, epsilon = 1e-6 * alone.total.force.norm());
    assert_relative_eq!(both.trefftz.drag, alone.trefftz.drag, max_relative = 1e-6);
}

/// Edge-on to the flow (α = 90°) a flat wing's lift does not respond to α: the neutral point and
/// the static margin are undefined (NaN), not a ratio of noise.
#[test]
fn the_neutral_point_is_undefined_where_the_lift_slope_vanishes() {
    let (surface, reference) = flat_wing(5.0, 0.0, 4, 8, Spacing::Cosine);
    let m = model(&[surface], reference);
    let (_, d) = m.derivatives(&FlowCondition::new(10.0, std::f64::consts::FRAC_PI_2)).unwrap();
    assert!(d.alpha.lift.abs() < morph_panel::loads::MIN_LIFT_SLOPE, "{}", d.alpha.lift);
    assert!(d.neutral_point.is_nan() && d.static_margin.is_nan());
    let (_, d) = m.derivatives(&FlowCondition::new(10.0, 0.05)).unwrap();
    assert!(d.neutral_point.is_finite());
}

#[test]
fn derivatives_have_the_expected_signs() {
    let m = thesis_aircraft(0.0, 0.0);
    let (_, d) = m.derivatives(&FlowCondition::new(18.0, 0.04)).unwrap();
    assert!(d.alpha.lift > 3.0 && d.alpha.lift < 6.0);
    assert!(d.pitch_rate.pitch < 0.0, "Cmq {}", d.pitch_rate.pitch);
    assert!(d.roll_rate.roll < 0.0, "Clp {}", d.roll_rate.roll);
    assert!(d.beta.yaw > 0.0, "Cnβ {}", d.beta.yaw);
    assert!(d.yaw_rate.yaw < 0.0, "Cnr {}", d.yaw_rate.yaw);
    assert!(d.beta.side < 0.0, "CYβ {}", d.beta.side);
    let elevator = d.controls[0].1;
    assert!(elevator.lift > 0.0 && elevator.pitch < 0.0, "{elevator:?}");
    // Moving the reference point aft by the static margin times the chord puts it on the neutral point.
    assert!(d.neutral_point > m.reference().point.x);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let (s, r) = flat_wing(5.0, 0.0, 1, 4, Spacing::Uniform);
    let m = model(std::slice::from_ref(&s), r);
    assert!(matches!(m.solve(&FlowCondition::new(f64::NAN, 0.0)), Err(PanelError::Flow { .. })));
    assert!(matches!(m.solve(&FlowCondition::new(-1.0, 0.0)), Err(PanelError::Flow { .. })));
    assert!(matches!(
        m.solve(&FlowCondition::new(10.0, 0.0).with_control("flap", 0.1)),
        Err(PanelError::UnknownControl(_))
    ));
    // A second wing half a chord behind the first: its bound vortices pass through the first's
    // control points.
    let mut behind = s.clone();
    let sections = s
        .wing
        .sections()
        .iter()
        .map(|x| Section { leading_edge: x.leading_edge + Vector3::x() * 0.5, ..x.clone() })
        .collect();
    behind.wing = Wing::new("behind", sections, Layout::Mirrored).unwrap();
    let err = VortexLattice::new(Lattice::new(&[s.clone(), behind]).unwrap(), r, VlmOptions::default()).unwrap_err();
    assert!(matches!(err, PanelError::ControlPointOnSingularity { .. }), "{err:?}");
    // The same wing twice: a singular system.
    let err = VortexLattice::new(Lattice::new(&[s.clone(), s.clone()]).unwrap(), r, VlmOptions::default()).unwrap_err();
    assert!(matches!(err, PanelError::Singular { .. } | PanelError::ControlPointOnSingularity { .. }), "{err:?}");
    let bad_reference = Reference { area: 0.0, ..r };
    assert!(matches!(
        VortexLattice::new(Lattice::new(&[s]).unwrap(), bad_reference, VlmOptions::default()),
        Err(PanelError::Reference { .. })
    ));
}

/// A dense system larger than the memory limit is refused before it is allocated, with its size.
#[test]
fn refuses_a_system_beyond_the_memory_limit() {
    let (s, r) = flat_wing(5.0, 0.0, 4, 8, Spacing::Cosine);
    let lattice = Lattice::new(&[s]).unwrap();
    let n = lattice.len();
    match VortexLattice::new(lattice, r, VlmOptions::default().with_memory_limit(1 << 10)) {
        Err(PanelError::TooLarge { unknowns, bytes, limit }) => {
            assert_eq!(unknowns, n);
            assert!(bytes > limit && limit <= 1 << 10);
        }
        other => panic!("{:?}", other.map(|m| m.len())),
    }
}

mod non_finite {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any field of a flow condition non-finite is a typed error naming it, from the solve and
        /// from the derivatives alike.
        #[test]
        fn flow_conditions_are_checked(field in 0usize..7, k in 0usize..3) {
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k];
            let (s, r) = flat_wing(5.0, 0.0, 2, 4, Spacing::Cosine);
            let m = model(&[s], r);
            let mut flow = FlowCondition::new(10.0, 0.05);
            match field {
                0 => flow.airspeed = bad,
                1 => flow.alpha = bad,
                2 => flow.beta = bad,
                3 => flow.density = bad,
                4..=6 => flow.rates[field - 4] = bad,
                _ => unreachable!(),
            }
            let (solved, derived) = (m.solve(&flow), m.derivatives(&flow));
            prop_assert!(matches!(solved, Err(PanelError::Flow { .. })), "{:?}", solved.map(|s| s.gamma.len()));
            prop_assert!(matches!(derived, Err(PanelError::Flow { .. })), "{:?}", derived.map(|d| d.1.static_margin));
        }
    }
}

/// Coarse surfaces are reported, with their counts, by both solvers; converged ones are not.
#[test]
fn coarse_surfaces_are_reported() {
    let (coarse, r) = flat_wing(5.0, 0.0, 2, 3, Spacing::Cosine);
    let warnings = model(&[coarse], r).resolution_warnings();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings.iter().any(|w| w.what == "chordwise vortices" && w.found == 2));
    assert!(warnings.iter().any(|w| w.what == "strips per half" && w.found == 3));
    let (fine, r) = flat_wing(5.0, 0.0, 6, 8, Spacing::Cosine);
    assert!(model(&[fine], r).resolution_warnings().is_empty());
}

/// Prandtl–Glauert as Göthert's rule: a planar wing at Mach M carries the circulation, and so the
/// forces, of the same wing with its chords stretched by 1/β in incompressible flow (its induced
/// velocity has no x part in its own plane, so the correction's scaling of u changes no force);
/// the same forces act at x rather than x/β; per its own area the lift slope is then $C_{L\alpha}(M, A) = C_{L\alpha,0}(\beta A)/\beta$. Closed form,
/// to 1e-10 on a rectangular wing of aspect ratio 6 at Mach 0.5, and the slope between the
/// incompressible one and 1/β times it.
#[test]
fn prandtl_glauert_is_gotherts_stretched_wing() {
    let (mach, aspect) = (0.5f64, 6.0);
    let beta = (1.0 - mach * mach).sqrt();
    let surface = |chord: f64| {
        let p = MorphParameters::rectangular(aspect, chord, 0.12);
        let mut s = LiftingSurface::new(p.wing("wing").unwrap(), 6, 12, Spacing::Cosine);
        s.chord_spacing = Spacing::Uniform;
        s
    };
    let reference = Reference { area: aspect, chord: 1.0, span: aspect, point: Vector3::zeros() };
    let at = |chord: f64, mach: f64| {
        let options = VlmOptions::default().with_mach(mach);
        let model = VortexLattice::new(Lattice::new(&[surface(chord)]).unwrap(), reference, options).unwrap();
        model.derivatives(&FlowCondition::new(30.0, 0.05)).unwrap()
    };
    let (compressible, d) = at(1.0, mach);
    let (stretched, ds) = at(1.0 / beta, 0.0);
    let c = compressible.total.coefficients;
    assert_relative_eq!(c.lift, stretched.total.coefficients.lift, max_relative = 1e-10);
    // The same forces at x/β: the moment about the leading edge is β times the stretched wing's.
    assert_relative_eq!(c.pitch, beta * stretched.total.coefficients.pitch, max_relative = 1e-9);
    assert_relative_eq!(compressible.trefftz.drag, stretched.trefftz.drag, max_relative = 1e-10);
    assert_relative_eq!(d.alpha.lift, ds.alpha.lift, max_relative = 1e-10);
    let incompressible = at(1.0, 0.0).1.alpha.lift;
    assert!(d.alpha.lift > incompressible && d.alpha.lift < incompressible / beta, "{}", d.alpha.lift);
}

/// Mach numbers outside [0, 0.999] (AVL's limits) are refused.
#[test]
fn mach_outside_the_subsonic_range_is_refused() {
    let (s, reference) = flat_wing(6.0, 0.0, 2, 4, Spacing::Cosine);
    for mach in [-0.1, 1.0, 1.5, f64::NAN] {
        let options = VlmOptions::default().with_mach(mach);
        let e = VortexLattice::new(Lattice::new(std::slice::from_ref(&s)).unwrap(), reference, options);
        assert!(matches!(e, Err(PanelError::Flow { name: "Mach", .. })), "{mach}");
    }
}

/// Mixed precision (f32 factors, f64 refinement) gives the double-precision factorisation's
/// answers: every coefficient and derivative of the thesis wing's derivative set (NACA 2412,
/// swept 0.3 rad, 10 × 40 per half: halves of 400 unknowns, the mixed path) to 1e-10 of the
/// largest of its kind, symmetric split and full system alike.
#[test]
fn mixed_precision_gives_the_double_precision_derivatives() {
    let p = MorphParameters { sweep: 0.3, ..Default::default() };
    let wing = p.wing("wing").unwrap();
    let reference = Reference { area: wing.area(), chord: p.root_chord, span: wing.span(), point: Default::default() };
    let lattice = Lattice::new(&[LiftingSurface::new(wing, 10, 40, Spacing::Cosine)]).unwrap();
    let flow = FlowCondition { beta: 0.03, ..FlowCondition::new(18.0, 0.05) };
    for symmetry in [true, false] {
        let options = VlmOptions::default().with_symmetry(symmetry);
        let solve = |mixed: bool| {
            let m = VortexLattice::new(lattice.clone(), reference, options.with_mixed_precision(mixed)).unwrap();
            m.derivatives(&flow).unwrap()
        };
        let ((s, d), (s64, d64)) = (solve(true), solve(false));
        let sets = [
            (s.total.coefficients, s64.total.coefficients),
            (d.alpha, d64.alpha),
            (d.beta, d64.beta),
            (d.roll_rate, d64.roll_rate),
            (d.pitch_rate, d64.pitch_rate),
            (d.yaw_rate, d64.yaw_rate),
        ];
        for (mixed, double) in sets {
            let size = double.values().iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in mixed.values().iter().zip(double.values()) {
                assert!((a - b).abs() <= 1e-10 * size, "{a} against {b} (symmetry {symmetry})");
            }
        }
        let size = s64.gamma.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        assert!(s.gamma.iter().zip(&s64.gamma).all(|(a, b)| (a - b).abs() <= 1e-10 * size));
    }
}
