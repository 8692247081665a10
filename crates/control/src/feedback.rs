//! A state-feedback law that flies: a gain designed on a linear model about a trim (by
//! [`crate::lqr::lqr`] or [`crate::place`]) applied to the full nonlinear state, each control
//! held within its limits.
//!
//! The gain's columns are the model's states and its rows the model's inputs, by name, so a gain
//! on any subset of the twelve states ([`morph_dynamics_core::aircraft::STATE_NAMES`]) driving any
//! of the four controls ([`crate::six_dof::INPUTS`]) maps onto [`Controls`] without hand work:
//! $u = u_0 - K(x - x_0)$, clamped.

use crate::error::{ControlError, Result};
use crate::linearize::StateSpace;
use crate::six_dof::INPUTS;
use crate::trim::Trim;
use morph_dynamics_core::aero::Controls;
use morph_dynamics_core::aircraft::{State, STATE_NAMES};
use nalgebra::DMatrix;

/// Each control's range: `(min, max)`, rad for the surfaces, 0 to 1 for the throttle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Elevator, rad.
    pub elevator: (f64, f64),
    /// Throttle.
    pub throttle: (f64, f64),
    /// Aileron, rad.
    pub aileron: (f64, f64),
    /// Rudder, rad.
    pub rudder: (f64, f64),
}

impl Default for Limits {
    /// ±25° on every surface, the throttle from 0 to 1.
    fn default() -> Self {
        let d = 25f64.to_radians();
        Self { elevator: (-d, d), throttle: (0.0, 1.0), aileron: (-d, d), rudder: (-d, d) }
    }
}

impl Limits {
    fn of(&self, input: usize) -> (f64, f64) {
        [self.elevator, self.throttle, self.aileron, self.rudder][input]
    }
}

/// $u = u_0 - K(x - x_0)$ about a trim, clamped to [`Limits`].
#[derive(Debug, Clone, PartialEq)]
pub struct StateFeedback {
    trim_state: State,
    trim_controls: Controls,
    /// Each gain column's index in the twelve states.
    states: Vec<usize>,
    /// Each gain row's index in [`INPUTS`].
    inputs: Vec<usize>,
    gain: DMatrix<f64>,
    limits: Limits,
}

impl StateFeedback {
    /// The law of `gain` (inputs × states, for $u = -Kx$ on `model`'s inputs and states) about
    /// `trim`, with the default [`Limits`]. An error names a state or input the full model does
    /// not have, or a gain of the wrong shape.
    pub fn new(model: &StateSpace, gain: &DMatrix<f64>, trim: &Trim) -> Result<Self> {
        let index = |kind: &'static str, names: &[&str], name: &str| {
            names
                .iter()
                .position(|n| *n == name)
                .ok_or_else(|| ControlError::UnknownName { kind, name: name.to_string() })
        };
        let states = model.states.iter().map(|s| index("state", &STATE_NAMES, s)).collect::<Result<Vec<_>>>()?;
        let inputs = model.inputs.iter().map(|u| index("input", &INPUTS, u)).collect::<Result<Vec<_>>>()?;
        for (what, expected, found) in
            [("gain rows (inputs)", inputs.len(), gain.nrows()), ("gain columns (states)", states.len(), gain.ncols())]
        {
            if expected != found {
                return Err(ControlError::Dimension { what, expected, found });
            }
        }
        if gain.iter().any(|k| !k.is_finite()) {
            return Err(ControlError::NonFinite("gain"));
        }
        Ok(Self {
            trim_state: trim.state,
            trim_controls: trim.controls,
            states,
            inputs,
            gain: gain.clone(),
            limits: Limits::default(),
        })
    }

    /// The same law within other limits.
    pub fn with_limits(self, limits: Limits) -> Self {
        Self { limits, ..self }
    }

    /// The controls at state `x`.
    pub fn controls(&self, x: &State) -> Controls {
        let mut u = [
            self.trim_controls.elevator,
            self.trim_controls.throttle,
            self.trim_controls.aileron,
            self.trim_controls.rudder,
        ];
        for (row, &input) in self.inputs.iter().enumerate() {
            let feedback: f64 = self
                .states
                .iter()
                .enumerate()
                .map(|(col, &k)| self.gain[(row, col)] * (x[k] - self.trim_state[k]))
                .sum();
            let (low, high) = self.limits.of(input);
            u[input] = (u[input] - feedback).clamp(low, high);
        }
        Controls { elevator: u[0], throttle: u[1], aileron: u[2], rudder: u[3], other: self.trim_controls.other }
    }

    /// The law as [`morph_dynamics_core::scenario::fly`] takes it.
    pub fn law(&self) -> impl Fn(f64, &State) -> morph_dynamics_core::Result<Controls> + '_ {
        move |_, x| Ok(self.controls(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn trim() -> Trim {
        let mut state = State::zeros();
        state[0] = 15.0;
        state[7] = 0.05;
        let controls = Controls { elevator: -0.02, throttle: 0.4, ..Controls::default() };
        Trim { alpha: 0.05, theta: 0.05, controls, state, residuals: [0.0; 3], iterations: 1 }
    }

    /// The gain acts on its own states and inputs by name, about the trim, and the output is
    /// clamped; a state the model does not have is refused naming it.
    #[test]
    fn the_gain_maps_by_name_about_the_trim_and_saturates() {
        let names = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let model = StateSpace {
            a: DMatrix::zeros(2, 2),
            b: DMatrix::zeros(2, 2),
            states: names(&["q", "theta"]),
            inputs: names(&["elevator", "throttle"]),
        };
        let gain = DMatrix::from_row_slice(2, 2, &[0.5, 2.0, 0.0, -1.0]);
        let law = StateFeedback::new(&model, &gain, &trim()).unwrap();
        let mut x = trim().state;
        assert_eq!(law.controls(&x), trim().controls);
        x[4] = 0.1; // q
        x[7] += 0.01; // θ
        let u = law.controls(&x);
        assert_relative_eq!(u.elevator, -0.02 - (0.5 * 0.1 + 2.0 * 0.01), epsilon = 1e-15);
        assert_relative_eq!(u.throttle, 0.4 + 0.01, epsilon = 1e-15);
        assert_relative_eq!(u.aileron, 0.0);
        x[4] = 10.0;
        assert_relative_eq!(law.controls(&x).elevator, -25f64.to_radians(), epsilon = 1e-15);
        let bad = StateSpace { states: names(&["q", "gamma"]), ..model };
        assert!(
            matches!(StateFeedback::new(&bad, &gain, &trim()), Err(ControlError::UnknownName { name, .. }) if name == "gamma")
        );
    }
}
