//! A speed change flown in six degrees of freedom with the shape following a schedule of the
//! measured airspeed — the optimal schedule ([`crate::optimal`]) or one fixed shape — under a speed
//! and altitude hold, and the energy it uses.
//!
//! The speed command rises smoothly (smooth-step) from `low` to `high`, holds, and returns
//! ([`SpeedProfile`]). The hold is gain-scheduled over seven speeds across the profile, each
//! designed about the level trim at the shape the schedule gives that speed and interpolated in
//! the measured airspeed with its trim: a linear-quadratic regulator on the longitudinal errors
//! $(\Delta u, \Delta w, \Delta q, \Delta\theta, \Delta h)$ from the trim of the speed flown to
//! the elevator (the altitude hold), and a proportional loop on the throttle from the commanded
//! speed's error (time constant [`SPEED_TIME_CONSTANT`]), apart so that the altitude hold stays
//! stable while the throttle is saturated. The aircraft flies the nonlinear model, its moving masses and their
//! inertia terms following the morph.
//!
//! The shape follows the *measured* airspeed: the morph's course in time is the schedule of the
//! airspeed the flight itself flies, found by fixed-point iteration: fly with the shape of the
//! commanded speed; then again with the shape of the airspeed just flown (as a smooth path through
//! knots every [`KNOT_SPACING`] seconds); until the shape moves by less than 10⁻³ of each
//! parameter's range between iterations (at most [`MAX_ITERATIONS`]).

use crate::error::{ControlError, Result};
use crate::longitudinal::linearize_longitudinal;
use crate::lqr::lqr;
use crate::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics_core::aero::{AeroModel, Controls};
use morph_dynamics_core::aircraft::State;
use morph_dynamics_core::definition;
use morph_dynamics_core::history::TimeHistory;
use morph_dynamics_core::morph::{MorphState, Morphing};
use morph_dynamics_core::morph_geometry::definition::AircraftDefinition;
use morph_dynamics_core::scenario::{fly, Scenario};
use morph_dynamics_core::schedule::{Profile, Schedule, MAX_SEGMENTS};
use nalgebra::{DMatrix, DVector};

/// The time between the knots of the morph's path, s.
pub const KNOT_SPACING: f64 = 5.0;

/// The time constant of the throttle's speed loop, s.
pub const SPEED_TIME_CONSTANT: f64 = 4.0;

/// The most fixed-point iterations of the morph's path.
pub const MAX_ITERATIONS: usize = 6;

/// The commanded airspeed against time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedProfile {
    /// The starting (and final) speed, m/s.
    pub low: f64,
    /// The speed reached, m/s.
    pub high: f64,
    /// When the acceleration starts, s.
    pub start: f64,
    /// How long each change takes, s.
    pub ramp: f64,
    /// How long the high speed is held, s.
    pub hold: f64,
    /// How long the flight lasts, s.
    pub duration: f64,
    /// Altitude, m.
    pub altitude: f64,
}

impl SpeedProfile {
    /// The commanded speed at `t`.
    pub fn at(&self, t: f64) -> f64 {
        let s = |tau: f64| {
            let tau = tau.clamp(0.0, 1.0);
            tau * tau * (3.0 - 2.0 * tau)
        };
        let up = s((t - self.start) / self.ramp);
        let down = s((t - self.start - self.ramp - self.hold) / self.ramp);
        self.low + (self.high - self.low) * (up - down)
    }
}

/// The flight's record and what it used.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedChangeFlight {
    /// The time history ([`morph_dynamics_core::scenario::CHANNELS`], each parameter, and
    /// `V_command_mps`).
    pub history: TimeHistory,
    /// The thrust work $\int T V\,dt$, J.
    pub thrust_work: f64,
    /// The fixed-point iterations the morph's path took.
    pub iterations: usize,
}

/// One design point of the hold: its speed, trim state and controls, the elevator's gain on the
/// longitudinal errors and the throttle's on the speed error.
struct Design {
    speed: f64,
    state: State,
    controls: Controls,
    elevator_gain: [f64; 5],
    speed_gain: f64,
    /// The closed loop's fastest root, 1/s.
    fastest: f64,
}

/// The longitudinal errors the hold feeds back.
fn errors(x: &State, reference: &State) -> [f64; 5] {
    [x[0] - reference[0], x[2] - reference[2], x[4] - reference[4], x[7] - reference[7], -(x[11] - reference[11])]
}

/// Flies `profile` on `definition` with `aero`, the shape at each airspeed `shape(V)` (every
/// parameter, in order).
pub fn fly_speed_change<A: AeroModel + Clone>(
    definition: &AircraftDefinition,
    aero: &A,
    shape: &dyn Fn(f64) -> Result<Vec<f64>>,
    profile: &SpeedProfile,
) -> Result<SpeedChangeFlight> {
    if !(profile.low > 0.0 && profile.high > profile.low && profile.ramp > 0.0 && profile.duration > 0.0) {
        return Err(ControlError::Input(
            "a speed profile needs 0 < low < high and a positive ramp and duration".into(),
        ));
    }
    let bounds = TrimBounds::default();
    // The hold's designs across the speeds, each about its shape's trim.
    let designs = (0..7)
        .map(|k| {
            let speed = profile.low + (profile.high - profile.low) * k as f64 / 6.0;
            let at = Morphing::fixed(MorphState::new(&shape(speed)?)?)?;
            let aircraft = definition::aircraft(definition, at, aero.clone())?;
            let target = TrimTarget { airspeed: speed, altitude: profile.altitude, flight_path_angle: 0.0, time: 0.0 };
            let t = trim(&aircraft, &target, &bounds)?;
            let model = linearize_longitudinal(&aircraft, &t, 0.0)?;
            // The elevator's gain by LQR on the elevator alone (Bryson's rule: 1 m/s, 1 m/s,
            // 0.5 rad/s, 0.2 rad, 2 m; 0.2 rad of elevator), so that the loop stays stable when
            // the throttle saturates; the throttle's a proportional speed loop of time constant
            // SPEED_TIME_CONSTANT at the full-throttle thrust there.
            let b = DMatrix::from_columns(&[model.input_column("elevator")?]);
            let q = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 1.0, 4.0, 25.0, 0.25]));
            let r = DMatrix::from_diagonal(&DVector::from_vec(vec![25.0]));
            let design = lqr(&model.a, &b, &q, &r)?;
            let (elevator, fastest) = (design.gain, design.closed_loop.iter().map(|l| l.norm()).fold(0.0, f64::max));
            let mass = aircraft.body.mass_state(0.0).mass;
            let full = aircraft.propulsion.thrust(1.0, speed).max(1e-9);
            let elevator_gain = std::array::from_fn(|j| elevator[(0, j)]);
            let speed_gain = mass / (SPEED_TIME_CONSTANT * full);
            Ok(Design { speed, state: t.state, controls: t.controls, elevator_gain, speed_gain, fastest })
        })
        .collect::<Result<Vec<_>>>()?;
    let law = |t: f64, x: &State| -> morph_dynamics_core::Result<Controls> {
        // Scheduled on the measured airspeed: the altitude hold about the trim of the speed flown,
        // the throttle's speed loop towards the commanded one.
        let v = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let k = designs.partition_point(|d| d.speed <= v).clamp(1, designs.len() - 1);
        let (a, b) = (&designs[k - 1], &designs[k]);
        let f = ((v - a.speed) / (b.speed - a.speed)).clamp(0.0, 1.0);
        let mut reference: State = a.state * (1.0 - f) + b.state * f;
        // The trim's velocity at the speed flown.
        let scale = v / (reference[0].hypot(reference[2])).max(1e-9);
        reference[0] *= scale;
        reference[2] *= scale;
        let blend = |x: f64, y: f64| x * (1.0 - f) + y * f;
        let error = errors(x, &reference);
        let u: f64 = (0..5).map(|j| -blend(a.elevator_gain[j], b.elevator_gain[j]) * error[j]).sum();
        let (elevator, throttle) = (
            blend(a.controls.elevator, b.controls.elevator) + u,
            blend(a.controls.throttle, b.controls.throttle) + blend(a.speed_gain, b.speed_gain) * (profile.at(t) - v),
        );
        Ok(Controls {
            elevator: elevator.clamp(bounds.elevator.0, bounds.elevator.1),
            throttle: throttle.clamp(0.0, 1.0),
            ..Controls::default()
        })
    };
    let names = definition.parameter_names();
    let knots: Vec<f64> = {
        let count = ((profile.duration / KNOT_SPACING).ceil() as usize).clamp(1, MAX_SEGMENTS);
        (0..=count).map(|i| profile.duration * i as f64 / count as f64).collect()
    };
    // RK4 at a step of at most a tenth of the fastest closed-loop root's time (its stability limit
    // is 2.8 of them) and 10 ms, recorded at 10 Hz.
    let fastest = designs.iter().map(|d| d.fastest).fold(0.0, f64::max);
    let per_record = ((0.1 * fastest.max(10.0)).ceil() as usize).max(1);
    let scenario =
        Scenario { start: 0.0, duration: profile.duration, step: 0.1 / per_record as f64, record_every: per_record };
    // The morph's path of an airspeed history (`speed(t)`), every parameter through the knots.
    let path = |speed: &dyn Fn(f64) -> f64| -> Result<Morphing> {
        let shapes = knots.iter().map(|&t| shape(speed(t))).collect::<Result<Vec<_>>>()?;
        let schedules = (0..names.len())
            .map(|k| {
                let points: Vec<(f64, f64)> = knots.iter().zip(&shapes).map(|(&t, s)| (t, s[k])).collect();
                Schedule::path(&points, Profile::Smoothstep)
            })
            .collect::<morph_dynamics_core::Result<Vec<_>>>()?;
        Ok(Morphing::new(&schedules)?)
    };
    let ranges: Vec<f64> = definition.parameters.iter().map(|p| p.max - p.min).collect();
    let x0 = designs[0].state;
    let mut morphing = path(&|t| profile.at(t))?;
    let mut iterations = 0;
    loop {
        iterations += 1;
        let aircraft = definition::aircraft(definition, morphing, aero.clone())?;
        let history = fly(&aircraft, &x0, &law, &scenario, &names)?;
        let (times, speeds) =
            (history.channel("t_s").unwrap_or_default(), history.channel("V_mps").unwrap_or_default());
        let flown = |t: f64| {
            let k = times.partition_point(|&s| s <= t).clamp(1, times.len().max(2) - 1);
            let f = ((t - times[k - 1]) / (times[k] - times[k - 1])).clamp(0.0, 1.0);
            speeds[k - 1] + (speeds[k] - speeds[k - 1]) * f
        };
        let next = path(&flown)?;
        let moved = knots
            .iter()
            .flat_map(|&t| {
                let (a, b) = (morphing.at(t), next.at(t));
                a.values().iter().zip(b.values()).zip(&ranges).map(|((x, y), r)| (x - y).abs() / r).collect::<Vec<_>>()
            })
            .fold(0.0, f64::max);
        if moved < 1e-3 || iterations >= MAX_ITERATIONS {
            let mut history = history;
            history.channels.push("V_command_mps".into());
            for row in &mut history.rows {
                row.push(profile.at(row[0]));
            }
            let thrust = history.channel("thrust_N").unwrap_or_default();
            let time = history.channel("t_s").unwrap_or_default();
            let speed = history.channel("V_mps").unwrap_or_default();
            // The trapezoidal rule on the recorded samples.
            let thrust_work = (1..time.len())
                .map(|i| 0.5 * (thrust[i] * speed[i] + thrust[i - 1] * speed[i - 1]) * (time[i] - time[i - 1]))
                .sum();
            return Ok(SpeedChangeFlight { history, thrust_work, iterations });
        }
        morphing = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_profile_rises_holds_and_returns() {
        let p = SpeedProfile {
            low: 12.0,
            high: 20.0,
            start: 10.0,
            ramp: 20.0,
            hold: 30.0,
            duration: 100.0,
            altitude: 100.0,
        };
        assert_relative_eq!(p.at(0.0), 12.0);
        assert_relative_eq!(p.at(20.0), 16.0);
        assert_relative_eq!(p.at(45.0), 20.0);
        assert_relative_eq!(p.at(70.0), 16.0);
        assert_relative_eq!(p.at(95.0), 12.0);
    }
}
