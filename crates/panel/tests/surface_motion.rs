//! The vortex lattice with moving surfaces: closed forms of the relative flow (a translating or
//! plunging lattice is the fixed lattice in another freestream), mirror symmetry of a symmetric
//! morph, and the stored force-point influence against the kernel's.

use approx::assert_relative_eq;
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::{Lattice, LiftingSurface, MorphParameters, Reference, Spacing};
use morph_panel::{FlowCondition, SurfaceMotion, VlmOptions, VortexLattice};
use nalgebra::Vector3;

fn wing(aspect: f64, sweep: f64) -> (Lattice, Reference) {
    let p = MorphParameters { sweep, ..MorphParameters::rectangular(aspect, 1.0, 0.12) };
    let s = LiftingSurface::new(p.wing("wing").unwrap(), 4, 8, Spacing::Cosine);
    let reference = Reference { area: aspect, chord: 1.0, span: aspect, point: Vector3::new(0.25, 0.0, 0.0) };
    (Lattice::new(&[s]).unwrap(), reference)
}

/// The lattice moved rigidly by `d` (geometry axes).
fn shifted(lattice: &Lattice, d: Vector3<f64>) -> Lattice {
    let mut out = lattice.clone();
    for p in &mut out.panels {
        p.corners.iter_mut().chain(&mut p.bound).for_each(|x| *x += d);
        p.control_point += d;
        p.force_point += d;
    }
    out
}

/// A lattice flying forward at u through air at rest is the fixed lattice in a freestream u: the
/// same forces as the fixed lattice at V + u.
#[test]
fn a_lattice_moving_forward_sees_the_faster_freestream() {
    let (lattice, reference) = wing(6.0, 0.3);
    let (speed, u, alpha): (f64, f64, f64) = (10.0, 2.0, 0.08);
    // Forward is −x in geometry axes; the velocity of each point is the shift over the interval.
    let motion = SurfaceMotion::between(
        &lattice,
        &shifted(&lattice, Vector3::new(-u * alpha.cos(), 0.0, -u * alpha.sin())),
        1.0,
    )
    .unwrap();
    let model = VortexLattice::new(lattice, reference, VlmOptions::default()).unwrap();
    let moving = model.solve_moving(&FlowCondition::new(speed, alpha), &motion).unwrap();
    let faster = model.solve(&FlowCondition::new(speed + u, alpha)).unwrap();
    assert_relative_eq!(moving.total.force, faster.total.force, max_relative = 1e-12);
    assert_relative_eq!(moving.total.moment, faster.total.moment, epsilon = 1e-12, max_relative = 1e-12);
    // Coefficients stay on the flow's own dynamic pressure.
    let ratio = ((speed + u) / speed).powi(2);
    assert_relative_eq!(moving.total.coefficients.lift, ratio * faster.total.coefficients.lift, max_relative = 1e-12);
}

/// A lattice plunging down at w in a freestream V at zero incidence is the fixed lattice at
/// α = atan(w/V) in a freestream √(V² + w²): the same force vector, leg forces included.
#[test]
fn a_plunging_lattice_sees_the_plunge_angle() {
    let (lattice, reference) = wing(5.0, 0.0);
    let (speed, w) = (12.0, 0.6);
    let motion = SurfaceMotion::between(&lattice, &shifted(&lattice, Vector3::new(0.0, 0.0, -w)), 1.0).unwrap();
    let model = VortexLattice::new(lattice, reference, VlmOptions::default()).unwrap();
    let moving = model.solve_moving(&FlowCondition::new(speed, 0.0), &motion).unwrap();
    let tilted = model.solve(&FlowCondition::new(speed.hypot(w), (w / speed).atan())).unwrap();
    // The legs run along x in both, so the two are the same problem only to first order in the
    // angle: the lift agrees to (w/V)².
    assert_relative_eq!(moving.total.force, tilted.total.force, max_relative = 3e-3);
    assert!(moving.total.coefficients.lift > 0.0);
}

/// A wing whose span grows symmetrically keeps its loads symmetric, and the motion changes them by
/// the moving points' speed over the airspeed: a small term that vanishes with the rate.
#[test]
fn a_symmetric_span_extension_keeps_the_loads_symmetric_and_small() {
    let file = AircraftDefinition::thesis_mav();
    let cg = Vector3::new(0.1, 0.0, 0.0);
    let lattice_at = |span: f64| Lattice::new(&file.geometry(&[0.2, span], cg).unwrap().surfaces).unwrap();
    let a = file.geometry(&[0.2, 0.5], cg).unwrap();
    let model = VortexLattice::new(lattice_at(0.5), a.reference, VlmOptions::default()).unwrap();
    let flow = FlowCondition::new(18.0, 0.05).with_control("elevator", -0.03);
    let still = model.solve(&flow).unwrap().total.coefficients;
    let mut previous = 0.0;
    for rate in [0.5, 1.0, 2.0] {
        let h = 1e-3;
        let motion = SurfaceMotion::between(&lattice_at(0.5 - rate * h), &lattice_at(0.5 + rate * h), 2.0 * h).unwrap();
        let c = model.solve_moving(&flow, &motion).unwrap().total.coefficients;
        for v in [c.side, c.roll, c.yaw] {
            assert!(v.abs() < 1e-12, "{c:?}");
        }
        let change = (c.lift - still.lift).abs();
        assert!(change > previous && change < 0.02 * still.lift, "{rate}: {change}");
        previous = change;
    }
}

/// The stored force-point influence gives the kernel's forces, with and without the split.
#[test]
fn stored_force_influence_equals_the_kernel() {
    let file = AircraftDefinition::thesis_mav();
    let a = file.geometry(&[0.3, 0.4], Vector3::new(0.1, 0.0, 0.0)).unwrap();
    let lattice = Lattice::new(&a.surfaces).unwrap();
    let flow = FlowCondition { beta: 0.04, rates: Vector3::new(0.2, -0.1, 0.3), ..FlowCondition::new(18.0, 0.06) }
        .with_control("elevator", 0.02);
    for symmetry in [true, false] {
        let options = VlmOptions::default().with_symmetry(symmetry);
        let plain = VortexLattice::new(lattice.clone(), a.reference, options).unwrap();
        let stored =
            VortexLattice::new(lattice.clone(), a.reference, options.with_stored_force_influence(true)).unwrap();
        let (s1, d1) = plain.derivatives(&flow).unwrap();
        let (s2, d2) = stored.derivatives(&flow).unwrap();
        assert_relative_eq!(s1.total.force, s2.total.force, max_relative = 1e-12);
        assert_relative_eq!(s1.total.moment, s2.total.moment, max_relative = 1e-12);
        assert_relative_eq!(d1.beta.roll, d2.beta.roll, max_relative = 1e-10);
        assert_relative_eq!(d1.roll_rate.yaw, d2.roll_rate.yaw, max_relative = 1e-10);
    }
}

/// A motion is the velocities of a panel layout: one of another layout (fewer panels) is refused;
/// one of another lattice with the same layout is taken, its velocities being all it carries.
#[test]
fn a_motion_of_another_panel_layout_is_refused() {
    let (lattice, reference) = wing(5.0, 0.0);
    let (other, _) = wing(4.0, 0.0);
    let mut small = other.clone();
    small.panels.truncate(4);
    let model = VortexLattice::new(lattice, reference, VlmOptions::default()).unwrap();
    let flow = FlowCondition::new(10.0, 0.1);
    assert!(model.solve_moving(&flow, &SurfaceMotion::still(&other)).is_ok());
    assert!(model.solve_moving(&flow, &SurfaceMotion::still(&small)).is_err());
}
