//! Flying a scenario: an aircraft, its control law, a start and a duration, integrated by
//! fixed-step RK4 and recorded as a [`TimeHistory`] with typed, named channels.

use crate::aero::{AeroModel, Controls};
use crate::aircraft::{Aircraft, State};
use crate::error::Result;
use crate::history::TimeHistory;
use crate::integrate::rk4;

/// A control law: the controls at a time and state.
pub type ControlLaw<'a> = dyn Fn(f64, &State) -> Result<Controls> + 'a;

/// What to fly: when, how long, the step and how often to record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scenario {
    /// Start time, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// Integration step, s.
    pub step: f64,
    /// Record every this many steps.
    pub record_every: usize,
}

impl Default for Scenario {
    /// 60 s from t = 0 at 100 Hz, recorded at 10 Hz.
    fn default() -> Self {
        Self { start: 0.0, duration: 60.0, step: 0.01, record_every: 10 }
    }
}

/// The channels [`fly`] records before the morph parameters (named after them): time, the twelve
/// states, airspeed, flow angles, altitude, thrust and the four controls.
pub const CHANNELS: [&str; 22] = [
    "t_s",
    "u_mps",
    "v_mps",
    "w_mps",
    "p_radps",
    "q_radps",
    "r_radps",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "x_N_m",
    "y_E_m",
    "z_D_m",
    "V_mps",
    "alpha_rad",
    "beta_rad",
    "h_m",
    "thrust_N",
    "elevator_rad",
    "aileron_rad",
    "rudder_rad",
    "throttle",
];

/// Flies `aircraft` from `x0` under `law`, recording the states, the flight quantities, the
/// controls (channels [`CHANNELS`]) and each morph parameter (channels named `parameters`).
pub fn fly<A: AeroModel>(
    aircraft: &Aircraft<A>,
    x0: &State,
    law: &ControlLaw,
    scenario: &Scenario,
    parameters: &[String],
) -> Result<TimeHistory> {
    let run = rk4(
        |t, x| aircraft.derivative(t, x, &law(t, x)?),
        scenario.start,
        *x0,
        scenario.start + scenario.duration,
        scenario.step,
        scenario.record_every,
    )?;
    let mut channels: Vec<&str> = CHANNELS.to_vec();
    channels.extend(parameters.iter().map(String::as_str));
    let mut history = TimeHistory::new(&channels);
    for (t, x) in run.times.iter().zip(&run.states) {
        let c = law(*t, x)?;
        let f = aircraft.flight(*t, x, &c)?;
        let mut row = Vec::with_capacity(channels.len());
        row.push(*t);
        row.extend(x.iter());
        row.extend([f.airspeed, f.alpha, f.beta, f.altitude, f.thrust, c.elevator, c.aileron, c.rudder, c.throttle]);
        row.extend(f.morph.values().iter().take(parameters.len()));
        row.resize(channels.len(), f64::NAN);
        history.push(row)?;
    }
    Ok(history)
}
