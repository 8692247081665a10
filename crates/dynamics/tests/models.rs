//! The reduced models against the six-degree-of-freedom one and against their closed forms, and
//! property tests of the equations of motion.

use approx::assert_relative_eq;
use morph_dynamics_core::aero::{loads_from_coefficients, AeroInput, AeroLoads, AeroModel, Controls};
use morph_dynamics_core::aircraft::{Aircraft, InertiaModel, Propulsion, State};
use morph_dynamics_core::body::{check_inertia, Body, Motion, Part};
use morph_dynamics_core::integrate::rk4;
use morph_dynamics_core::longitudinal::{Longitudinal, LongitudinalState};
use morph_dynamics_core::morph::MorphState;
use morph_dynamics_core::morph::Morphing;
use morph_dynamics_core::roll::RollModel;
use morph_dynamics_core::schedule::{Profile, Schedule};
use morph_dynamics_core::{DynamicsError, Result};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

/// Linear longitudinal aerodynamics about the centre of gravity.
struct LinearAero;

impl AeroModel for LinearAero {
    fn loads(&self, i: &AeroInput) -> Result<AeroLoads> {
        let q_hat = i.rates.y * 0.3 / (2.0 * i.airspeed);
        let cl = 0.15 + 4.0 * i.alpha + 7.0 * q_hat + 0.5 * i.controls.elevator;
        let cd = 0.03 + 0.2 * i.alpha * i.alpha;
        let cm = 0.02 - 0.5 * i.alpha - 12.0 * q_hat - 1.5 * i.controls.elevator;
        Ok(loads_from_coefficients(i, [0.33, 0.3, 1.1], [cl, cd, 0.0, 0.0, cm, 0.0]))
    }
}

/// An airframe and two equal masses sliding fore and aft symmetrically: the centre of gravity stays at
/// O while the pitch inertia changes.
fn pitch_morphing_body() -> Body {
    sliding_body(0.15)
}

/// The same body with the masses sliding by `travel`, m (0: a rigid aircraft).
fn sliding_body(travel: f64) -> Body {
    let schedule = Schedule::transition(0.0, travel, 2.0, 5.0, Profile::Smoothstep).unwrap();
    let slide = |name: &str, side: f64| {
        Part::point(
            name,
            0.3,
            Motion::Slide {
                base: Vector3::new(side * 0.2, 0.0, 0.0),
                direction: Vector3::new(side, 0.0, 0.0),
                schedule,
            },
        )
    };
    Body::new(vec![
        Part {
            name: "airframe".into(),
            mass: 1.4,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.03, 0.08, 0.1)),
            motion: Motion::Fixed(Vector3::zeros()),
        },
        slide("front", 1.0),
        slide("back", -1.0),
    ])
    .unwrap()
}

/// The longitudinal model and the six-degree-of-freedom model held in the plane of symmetry follow
/// the same trajectory to 1e-9 (RK4, the same steps).
#[test]
fn longitudinal_equals_six_dof_in_the_plane() {
    let body = pitch_morphing_body();
    let propulsion = Propulsion { static_thrust: 6.0, thrust_per_speed: 0.0 };
    let morphing = Morphing::fixed(MorphState::from([0.0, 0.0])).unwrap();
    let controls = Controls { elevator: 0.01, throttle: 0.4, ..Controls::default() };
    let six = Aircraft {
        body: body.clone(),
        aero: LinearAero,
        propulsion,
        morphing,
        gravity: 9.81,
        inertia_model: InertiaModel::MovingParts,
    };
    let long = Longitudinal { body, aero: LinearAero, propulsion, morphing, gravity: 9.81 };
    let (u0, w0, theta0, h0) = (18.0, 0.6, 0.04, 60.0);
    let mut x6 = State::zeros();
    x6[0] = u0;
    x6[2] = w0;
    x6[7] = theta0;
    x6[11] = -h0;
    let x5 = LongitudinalState::new(u0, w0, 0.0, theta0, h0);
    let a = rk4(|t, x| six.derivative(t, x, &controls), 0.0, x6, 8.0, 0.01, 100).unwrap();
    let b = rk4(|t, x| long.derivative(t, x, &controls).map(|d| d.0), 0.0, x5, 8.0, 0.01, 100).unwrap();
    for (p, q) in a.states.iter().zip(&b.states) {
        let pairs = [(p[0], q[0]), (p[2], q[1]), (p[4], q[2]), (p[7], q[3]), (-p[11], q[4])];
        for (x, y) in pairs {
            assert_relative_eq!(x, y, epsilon = 1e-9, max_relative = 1e-9);
        }
        assert!(p[1].abs() < 1e-12 && p[3].abs() < 1e-12 && p[5].abs() < 1e-12);
    }
    // The morph did change the motion: the same run with the masses held still ends elsewhere.
    let rigid = Aircraft { body: sliding_body(0.0), ..six };
    let c = rk4(|t, x| rigid.derivative(t, x, &controls), 0.0, x6, 8.0, 0.01, 100).unwrap();
    let (morphed, still) = (a.states.last().unwrap(), c.states.last().unwrap());
    assert!((morphed[7] - still[7]).abs() > 1e-4, "θ {} against {} without the slide", morphed[7], still[7]);
}

/// The one-degree-of-freedom roll integrates to its closed form.
#[test]
fn roll_integration_equals_closed_form() {
    let roll = RollModel::span(0.06, 3.0, 0.04, -0.35, 0.08, 0.45, 0.1).unwrap();
    let run = rk4(
        |_, p: &nalgebra::Vector1<f64>| Ok(nalgebra::Vector1::new(roll.acceleration(p[0]))),
        0.0,
        nalgebra::Vector1::new(0.0),
        2.0,
        1e-3,
        50,
    )
    .unwrap();
    for (t, p) in run.times.iter().zip(&run.states) {
        assert_relative_eq!(p[0], roll.rate(0.0, *t), epsilon = 1e-9);
    }
    assert_relative_eq!(roll.rate(0.0, 50.0 * roll.time_constant()), roll.steady_rate(), max_relative = 1e-12);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let still = Motion::Fixed(Vector3::zeros());
    assert!(Body::new(vec![Part::point("p", -1.0, still.clone())]).is_err());
    assert!(Body::new(vec![Part {
        name: "p".into(),
        mass: 1.0,
        inertia: Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 5.0)),
        motion: still
    }])
    .is_err());
    assert!(matches!(Schedule::ramp(0.0, 1.0, 3.0, 2.0), Err(DynamicsError::Backwards { .. })));
    let zero = AeroInput::from_velocity(
        &Vector3::zeros(),
        Vector3::zeros(),
        1.2,
        Controls::default(),
        MorphState::from([0.0, 0.0]),
    );
    assert!(matches!(zero, Err(DynamicsError::NoAirspeed { .. })));
    let six = Aircraft {
        body: pitch_morphing_body(),
        aero: LinearAero,
        propulsion: Propulsion { static_thrust: 0.0, thrust_per_speed: 0.0 },
        morphing: Morphing::fixed(MorphState::from([0.0, 0.0])).unwrap(),
        gravity: 9.81,
        inertia_model: InertiaModel::MovingParts,
    };
    let mut x = State::zeros();
    x[0] = f64::NAN;
    assert!(six.derivative(0.0, &x, &Controls::default()).is_err());
    x[0] = 10.0;
    x[11] = -50_000.0;
    assert!(six.derivative(0.0, &x, &Controls::default()).is_err(), "altitude beyond the atmosphere model");
}

fn part() -> impl Strategy<Value = Part> {
    (0.01f64..5.0, prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-1.0f64..1.0), 0.1f64..3.0, 0usize..3)
        .prop_map(|(mass, base, direction, duration, kind)| {
            let schedule = Schedule::transition(0.0, 0.7, 0.0, duration, Profile::Quintic).unwrap();
            let (base, direction) = (Vector3::from(base), Vector3::from(direction));
            let motion = match kind {
                0 => Motion::Fixed(base),
                1 => Motion::Slide { base, direction, schedule },
                _ => Motion::Pivot {
                    pivot: base * 0.1,
                    arm: base,
                    axis: direction + Vector3::x() * 1.5,
                    schedule,
                    slide: direction * 0.2,
                    extension: schedule,
                },
            };
            Part::point("p", mass, motion)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// With no force or moment, the accelerations keep the total momentum and angular momentum
    /// of every random body with moving parts constant: Σ mᵢaᵢ = 0 and Σ ρᵢ × mᵢaᵢ = 0.
    #[test]
    fn free_bodies_conserve_momentum(parts in prop::collection::vec(part(), 2..6), t in 0.0f64..3.0, v in prop::array::uniform3(-20.0f64..20.0), w in prop::array::uniform3(-3.0f64..3.0)) {
        let body = Body::new(parts).unwrap();
        let (v, w) = (Vector3::from(v), Vector3::from(w));
        let m = body.mass_state(t);
        if let Ok((vdot, wdot)) = m.accelerations(&v, &w, &Vector3::zeros(), &Vector3::zeros()) {
            let motions = body.part_motions(t);
            let a = body.part_accelerations(t, &v, &w, &vdot, &wdot);
            let scale: f64 = motions.iter().zip(&a).map(|(p, a)| p.mass * a.norm() * (1.0 + p.position.norm())).sum::<f64>() + 1.0;
            let f: Vector3<f64> = motions.iter().zip(&a).map(|(p, a)| p.mass * a).sum();
            let mo: Vector3<f64> = motions.iter().zip(&a).map(|(p, a)| p.position.cross(&(p.mass * a))).sum();
            prop_assert!(f.norm() <= 1e-9 * scale, "{f:?}");
            prop_assert!(mo.norm() <= 1e-9 * scale, "{mo:?}");
        }
    }

    #[test]
    fn inertia_check_never_panics(entries in prop::array::uniform9(-10.0f64..10.0)) {
        let _ = check_inertia("random", &Matrix3::from_row_slice(&entries));
    }
}

/// The quaternion attitude gives the same flight as the Euler angles (a pitching, rolling run).
#[test]
fn quaternion_and_euler_states_agree() {
    use morph_dynamics_core::aircraft::to_quaternion_state;
    use morph_dynamics_core::builtin;
    let a = builtin::aircraft(Morphing::fixed(MorphState::from([0.2, 0.4])).unwrap()).unwrap();
    let cruise = builtin::definition().cruise;
    let controls = |t: f64| Controls {
        elevator: if t < 1.0 { -0.05 } else { 0.0 },
        throttle: 0.3,
        aileron: 0.02,
        rudder: 0.0,
        ..Controls::default()
    };
    let mut x = State::zeros();
    x[0] = cruise.speed;
    x[2] = 0.8;
    x[7] = 0.04;
    x[11] = -cruise.altitude;
    let euler = rk4(|t, s| a.derivative(t, s, &controls(t)), 0.0, x, 5.0, 0.005, 100).unwrap();
    let quaternion =
        rk4(|t, s| a.quaternion_derivative(t, s, &controls(t)), 0.0, to_quaternion_state(&x), 5.0, 0.005, 100).unwrap();
    for (e, q) in euler.states.iter().zip(&quaternion.states) {
        for k in 0..6 {
            assert_relative_eq!(e[k], q[k], epsilon = 1e-8, max_relative = 1e-8);
        }
        let attitude = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[7], q[8], q[9]));
        let (phi, theta, psi) = attitude.euler_angles();
        assert_relative_eq!(phi, e[6], epsilon = 1e-8);
        assert_relative_eq!(theta, e[7], epsilon = 1e-8);
        assert_relative_eq!(psi, e[8], epsilon = 1e-8);
        assert_relative_eq!(q[12], e[11], epsilon = 1e-7);
    }
    assert!(euler.states.last().unwrap()[6].abs() > 1e-3, "the run rolls");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Non-finite schedules, morph states and altitudes are typed errors.
    #[test]
    fn non_finite_inputs_are_typed_errors(field in 0usize..4, k in 0usize..3) {
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k];
        let mut args = [0.0, 1.0, 2.0, 3.0];
        args[field] = bad;
        prop_assert!(Schedule::ramp(args[0], args[1], args[2], args[3]).is_err());
        prop_assert!(Schedule::constant(bad).is_err());
        let state = if field % 2 == 0 { MorphState::from([bad, 0.0]) } else { MorphState::from([0.0, bad]) };
        prop_assert!(Morphing::fixed(state).is_err());
        prop_assert!(morph_dynamics_core::atmosphere::isa(bad).is_err());
    }
}
