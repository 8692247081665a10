//! Trim for straight flight: level, climbing or descending at a flight-path angle γ.
//!
//! The thesis's three longitudinal equilibrium equations (its §3.2), $\dot u = \dot w = \dot q = 0$
//! with $q = 0$, $\theta = \alpha + \gamma$, $u = V\cos\alpha$, $w = V\sin\alpha$, are solved on the full
//! nonlinear model for α, δe and the throttle by Newton's method with a backtracking line search on
//! the residual norm (Jacobian by central differences).

use crate::error::{ControlError, Result};
use morph_dynamics_core::aero::{AeroModel, Controls};
use morph_dynamics_core::aircraft::{Aircraft, State};
use nalgebra::{DMatrix, DVector, Vector3};

/// What to trim for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimTarget {
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Flight-path angle, rad (positive climbing).
    pub flight_path_angle: f64,
    /// Time at which the aircraft's morph schedules are read, s.
    pub time: f64,
}

/// Limits of the trim variables.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TrimBounds {
    /// Angle of attack range, rad (the model's validity: beyond it lift would stall).
    pub alpha: (f64, f64),
    /// Elevator range, rad.
    pub elevator: (f64, f64),
    /// Throttle range.
    pub throttle: (f64, f64),
}

impl Default for TrimBounds {
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self { alpha: (-10.0 * deg, 14.0 * deg), elevator: (-25.0 * deg, 25.0 * deg), throttle: (0.0, 1.0) }
    }
}

/// A trimmed flight condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Trim {
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Pitch angle, rad.
    pub theta: f64,
    /// The controls.
    pub controls: Controls,
    /// The full state.
    pub state: State,
    /// Residuals $(\dot u, \dot w, \dot q)$ at the solution, m/s², m/s², rad/s².
    pub residuals: [f64; 3],
    /// Newton iterations used.
    pub iterations: usize,
}

impl std::fmt::Display for Trim {
    /// `alpha 2.71 deg, theta 2.71 deg, elevator -2.59 deg, throttle 0.412, aileron 0.00 deg,
    /// rudder 0.00 deg, airspeed 18.00 m/s`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (c, deg) = (&self.controls, 180.0 / std::f64::consts::PI);
        write!(
            f,
            "alpha {:.2} deg, theta {:.2} deg, elevator {:.2} deg, throttle {:.3}, aileron {:.2} deg, rudder {:.2} deg, airspeed {:.2} m/s",
            self.alpha * deg,
            self.theta * deg,
            c.elevator * deg,
            c.throttle,
            c.aileron * deg,
            c.rudder * deg,
            self.state.fixed_rows::<3>(0).norm()
        )
    }
}

fn state_of(target: &TrimTarget, alpha: f64) -> State {
    let mut x = State::zeros();
    x[0] = target.airspeed * alpha.cos();
    x[2] = target.airspeed * alpha.sin();
    x[7] = alpha + target.flight_path_angle;
    x[11] = -target.altitude;
    x
}

/// Trims `aircraft` at `target` within `bounds`. Where no trim exists because the wing cannot make
/// the lift or the engine the thrust, the error says which ([`ControlError::InsufficientLift`],
/// [`ControlError::InsufficientThrust`]) instead of how the iteration failed.
pub fn trim<A: AeroModel>(aircraft: &Aircraft<A>, target: &TrimTarget, bounds: &TrimBounds) -> Result<Trim> {
    match solve(aircraft, target, bounds) {
        Err(
            e @ (ControlError::NotConverged { .. }
            | ControlError::NoControlAuthority { .. }
            | ControlError::TrimOutOfBounds { .. }),
        ) => Err(diagnose(aircraft, target, bounds)?.unwrap_or(e)),
        other => other,
    }
}

/// Why a straight-flight trim cannot exist, if the reason is lift or thrust: the most lift within
/// the angle-of-attack range (any elevator setting in range, full-throttle thrust's share along
/// the lift) against the weight's share across the path, then the thrust needed where the lift
/// balances that share against the engine's full-throttle thrust.
fn diagnose<A: AeroModel>(
    aircraft: &Aircraft<A>,
    target: &TrimTarget,
    bounds: &TrimBounds,
) -> Result<Option<ControlError>> {
    let v = target.airspeed;
    let density = morph_dynamics_core::atmosphere::isa(target.altitude)?.density;
    let morph = aircraft.morphing.at(target.time);
    let weight = aircraft.body.mass_state(target.time).mass * aircraft.gravity;
    let thrust = aircraft.propulsion.thrust(bounds.throttle.1, v);
    let gamma = target.flight_path_angle;
    // Lift (perpendicular to the path, up) and drag (along it) at an angle of attack and elevator.
    let forces = |alpha: f64, elevator: f64| -> Result<(f64, f64)> {
        let (sa, ca) = alpha.sin_cos();
        let controls = Controls { elevator, throttle: 0.0, ..Controls::default() };
        let input = morph_dynamics_core::aero::AeroInput::from_velocity(
            &Vector3::new(v * ca, 0.0, v * sa),
            Vector3::zeros(),
            density,
            controls,
            morph,
        )?;
        let f = aircraft.aero.loads(&input)?.force;
        Ok((f.x * sa - f.z * ca, -(f.x * ca + f.z * sa)))
    };
    let needed = weight * gamma.cos();
    let mut available = f64::NEG_INFINITY;
    for elevator in [bounds.elevator.0, 0.0f64.clamp(bounds.elevator.0, bounds.elevator.1), bounds.elevator.1] {
        let alpha = bounds.alpha.1;
        available = available.max(forces(alpha, elevator)?.0 + thrust * alpha.sin());
    }
    if available < needed {
        return Ok(Some(ControlError::InsufficientLift { airspeed: v, required: needed, available }));
    }
    // The angle of attack where the lift (elevator neutral) balances the weight, by bisection.
    let (mut low, mut high) = bounds.alpha;
    if forces(low, 0.0)?.0 > needed {
        return Ok(None);
    }
    for _ in 0..60 {
        let mid = 0.5 * (low + high);
        if forces(mid, 0.0)?.0 < needed {
            low = mid;
        } else {
            high = mid;
        }
    }
    let alpha = 0.5 * (low + high);
    let required = (forces(alpha, 0.0)?.1 + weight * gamma.sin()) / alpha.cos();
    Ok((required > thrust).then_some(ControlError::InsufficientThrust { airspeed: v, required, available: thrust }))
}

/// Refuses a non-finite target value (each named) or an airspeed that is not positive.
fn check_target(airspeed: f64, values: &[(&'static str, f64)]) -> Result<()> {
    for &(name, value) in [("airspeed", airspeed)].iter().chain(values) {
        if !value.is_finite() {
            return Err(ControlError::TrimTarget { name, value, valid: "finite" });
        }
    }
    if !(airspeed > 0.0) {
        return Err(ControlError::TrimTarget { name: "airspeed", value: airspeed, valid: "positive" });
    }
    Ok(())
}

/// The first trim variable outside its bounds, as an error.
fn outside(checks: &[(&'static str, f64, (f64, f64), &'static str)]) -> Option<ControlError> {
    checks
        .iter()
        .find(|(_, v, (min, max), _)| v < min || v > max)
        .map(|&(variable, value, (min, max), hint)| ControlError::TrimOutOfBounds { variable, value, min, max, hint })
}

fn solve<A: AeroModel>(aircraft: &Aircraft<A>, target: &TrimTarget, bounds: &TrimBounds) -> Result<Trim> {
    check_target(target.airspeed, &[("altitude", target.altitude), ("flight-path angle", target.flight_path_angle)])?;
    let residual = |z: &Vector3<f64>| -> Result<Vector3<f64>> {
        let controls = Controls { elevator: z[1], throttle: z[2], ..Controls::default() };
        let dx = aircraft.derivative(target.time, &state_of(target, z[0]), &controls)?;
        Ok(Vector3::new(dx[0], dx[2], dx[4]))
    };
    let z0 = Vector3::new(
        0.5 * (bounds.alpha.0 + bounds.alpha.1).clamp(-0.05, 0.1),
        0.0,
        0.5 * (bounds.throttle.0 + bounds.throttle.1),
    );
    let dynamic =
        |z: &DVector<f64>| residual(&Vector3::new(z[0], z[1], z[2])).map(|r| DVector::from_column_slice(r.as_slice()));
    let (z, r, iterations) =
        newton(&dynamic, DVector::from_column_slice(z0.as_slice()), &|z: &DVector<f64>| z[0].abs() < 1.2)?;
    if let Some(e) = outside(&[
        ("angle of attack", z[0], bounds.alpha, " (the lift required is beyond the model's range)"),
        ("elevator", z[1], bounds.elevator, ""),
        ("throttle", z[2], bounds.throttle, ""),
    ]) {
        return Err(e);
    }
    let controls = Controls { elevator: z[1], throttle: z[2], ..Controls::default() };
    Ok(Trim {
        alpha: z[0],
        theta: z[0] + target.flight_path_angle,
        controls,
        state: state_of(target, z[0]),
        residuals: [r[0], r[1], r[2]],
        iterations,
    })
}

/// Newton's method with a central-difference Jacobian and a backtracking line search on the
/// residual norm, from `z`, staying where `admissible` holds: the root, its residual and the
/// iterations used. A singular Jacobian is [`ControlError::NoControlAuthority`]; a residual norm
/// above 1e-9 where the search stalls is [`ControlError::NotConverged`].
fn newton(
    residual: &dyn Fn(&DVector<f64>) -> Result<DVector<f64>>,
    mut z: DVector<f64>,
    admissible: &dyn Fn(&DVector<f64>) -> bool,
) -> Result<(DVector<f64>, DVector<f64>, usize)> {
    let n = z.len();
    let mut r = residual(&z)?;
    let mut iterations = 0;
    const MAX: usize = 60;
    while r.norm() > 1e-12 && iterations < MAX {
        iterations += 1;
        let h = 1e-7;
        let mut jacobian = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            let mut plus = z.clone();
            plus[j] += h;
            let mut minus = z.clone();
            minus[j] -= h;
            jacobian.set_column(j, &((residual(&plus)? - residual(&minus)?) / (2.0 * h)));
        }
        let step = jacobian.lu().solve(&(-&r)).ok_or(ControlError::NoControlAuthority { iteration: iterations })?;
        // Backtracking: halve the step until the residual norm falls.
        let mut t = 1.0;
        let mut accepted = false;
        while t > 1e-6 {
            let candidate = &z + &step * t;
            if admissible(&candidate) {
                if let Ok(rc) = residual(&candidate) {
                    if rc.norm() < r.norm() {
                        z = candidate;
                        r = rc;
                        accepted = true;
                        break;
                    }
                }
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    if !(r.norm() <= 1e-9) {
        return Err(ControlError::NotConverged { iterations, residual: r.norm() });
    }
    Ok((z, r, iterations))
}

/// A steady manoeuvre to trim for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Manoeuvre {
    /// Straight flight at a sideslip, rad (positive with the wind from the right), wings banked
    /// as the side force needs.
    Straight {
        /// Sideslip, rad.
        sideslip: f64,
    },
    /// A coordinated turn (no sideslip) at a bank angle, rad (positive right wing down, turning
    /// right).
    Turn {
        /// Bank angle, rad.
        bank: f64,
    },
}

/// A steady flight condition: airspeed, altitude, flight-path angle and manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyTarget {
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Flight-path angle, rad (positive climbing).
    pub flight_path_angle: f64,
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// Time at which the aircraft's morph schedules are read, s.
    pub time: f64,
}

/// A trimmed steady manoeuvre.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyTrim {
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Bank angle, rad.
    pub bank: f64,
    /// Pitch angle, rad.
    pub theta: f64,
    /// Turn rate $\dot\psi$, rad/s.
    pub turn_rate: f64,
    /// Every control (elevator, throttle, aileron, rudder).
    pub controls: Controls,
    /// The full state (heading 0, at the origin).
    pub state: State,
    /// Residuals $(\dot u, \dot v, \dot w, \dot p, \dot q, \dot r)$ and the flight-path angle's, SI.
    pub residuals: [f64; 7],
    /// Newton iterations used.
    pub iterations: usize,
}

/// The steady manoeuvre `target` of `aircraft` with every control: the six accelerations zero
/// and the flight path at its angle, solved for α, θ, the four controls and the bank (straight,
/// sideslipping flight) or the turn rate (a coordinated turn) by Newton's method. The body rates
/// of a turn are $\dot\psi(-\sin\theta, \sin\phi\cos\theta, \cos\phi\cos\theta)$. The elevator's,
/// aileron's and rudder's bounds are `bounds.elevator`; a result beyond them, or beyond the angle of
/// attack's or the throttle's, is [`ControlError::TrimOutOfBounds`].
pub fn trim_steady<A: AeroModel>(
    aircraft: &Aircraft<A>,
    target: &SteadyTarget,
    bounds: &TrimBounds,
) -> Result<SteadyTrim> {
    let (given, name) = match target.manoeuvre {
        Manoeuvre::Straight { sideslip } => (sideslip, "sideslip"),
        Manoeuvre::Turn { bank } => (bank, "bank"),
    };
    check_target(
        target.airspeed,
        &[("altitude", target.altitude), ("flight-path angle", target.flight_path_angle), (name, given)],
    )?;
    if given.abs() >= 1.4 {
        return Err(ControlError::TrimTarget { name, value: given, valid: "below 1.4 rad (80°) in size" });
    }
    // z = (α, θ, elevator, aileron, rudder, throttle, bank or turn rate).
    let state = |z: &DVector<f64>| -> (State, f64, f64, f64) {
        let (alpha, theta) = (z[0], z[1]);
        let (beta, phi, turn) = match target.manoeuvre {
            Manoeuvre::Straight { sideslip } => (sideslip, z[6], 0.0),
            Manoeuvre::Turn { bank } => (0.0, bank, z[6]),
        };
        let v = target.airspeed;
        let mut x = State::zeros();
        x[0] = v * alpha.cos() * beta.cos();
        x[1] = v * beta.sin();
        x[2] = v * alpha.sin() * beta.cos();
        x[3] = -turn * theta.sin();
        x[4] = turn * phi.sin() * theta.cos();
        x[5] = turn * phi.cos() * theta.cos();
        x[6] = phi;
        x[7] = theta;
        x[11] = -target.altitude;
        (x, beta, phi, turn)
    };
    let controls_of = |z: &DVector<f64>| Controls {
        elevator: z[2],
        aileron: z[3],
        rudder: z[4],
        throttle: z[5],
        ..Controls::default()
    };
    let residual = |z: &DVector<f64>| -> Result<DVector<f64>> {
        let (x, ..) = state(z);
        let dx = aircraft.derivative(target.time, &x, &controls_of(z))?;
        // The climb rate −ż_D against V sin γ.
        let climb = (-dx[11] / target.airspeed) - target.flight_path_angle.sin();
        Ok(DVector::from_column_slice(&[dx[0], dx[1], dx[2], dx[3], dx[4], dx[5], climb]))
    };
    let alpha0 = 0.5 * (bounds.alpha.0 + bounds.alpha.1).clamp(-0.05, 0.1);
    let seventh = match target.manoeuvre {
        Manoeuvre::Straight { .. } => 0.0,
        Manoeuvre::Turn { bank } => aircraft.gravity * bank.tan() / target.airspeed,
    };
    let z0 = DVector::from_column_slice(&[
        alpha0,
        alpha0 + target.flight_path_angle,
        0.0,
        0.0,
        0.0,
        0.5 * (bounds.throttle.0 + bounds.throttle.1),
        seventh,
    ]);
    let (z, r, iterations) =
        newton(&residual, z0, &|z: &DVector<f64>| z[0].abs() < 1.2 && z[1].abs() < 1.5 && z[6].abs() < 10.0)?;
    if let Some(e) = outside(&[
        ("angle of attack", z[0], bounds.alpha, ""),
        ("elevator", z[2], bounds.elevator, ""),
        ("aileron", z[3], bounds.elevator, ""),
        ("rudder", z[4], bounds.elevator, ""),
        ("throttle", z[5], bounds.throttle, ""),
    ]) {
        return Err(e);
    }
    let (x, beta, bank, turn_rate) = state(&z);
    Ok(SteadyTrim {
        alpha: z[0],
        beta,
        bank,
        theta: z[1],
        turn_rate,
        controls: controls_of(&z),
        state: x,
        residuals: [r[0], r[1], r[2], r[3], r[4], r[5], r[6]],
        iterations,
    })
}
