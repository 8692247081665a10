//! A lateral-directional stability augmentation: yaw damper and roll-attitude hold by full-state
//! feedback of the lateral errors $(\Delta v, \Delta p, \Delta r, \Delta\phi)$ to the aileron and
//! the rudder, $\mathbf u = \mathbf u_\text{trim} - K(\mathbf x - \mathbf x_\text{trim})$, with $K$ the
//! LQR gain on the lateral block of the full linear model about a trim ([`LateralHold`]); and the
//! same design at every point of a sweep × span grid, its gain interpolated at the current shape
//! ([`ScheduledLateralHold`]).

use crate::error::Result;
use crate::linearize::{Scheme, StateSpace};
use crate::lqr::lqr;
use crate::sas::DesignGrid;
use crate::six_dof::{linearize_six_dof, Positions};
use crate::trim::Trim;
use morph_dynamics_core::aero::{AeroModel, Controls};
use morph_dynamics_core::aircraft::{Aircraft, State};
use morph_dynamics_core::morph::MorphState;
use morph_dynamics_core::table::Grid;
use morph_dynamics_core::Result as DynamicsResult;
use nalgebra::{Complex, DMatrix};

/// The lateral states fed back, as named in the full linear model.
pub const STATES: [&str; 4] = ["v", "p", "r", "phi"];
/// The inputs.
pub const INPUTS: [&str; 2] = ["aileron", "rudder"];
/// Indices of [`STATES`] in the six-degree-of-freedom state.
const INDEX: [usize; 4] = [1, 3, 5, 6];

/// The LQR weights, diagonal, by Bryson's rule: one over the square of the largest acceptable
/// excursion of each state and input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralWeights {
    /// Largest acceptable side velocity (m/s), roll rate, yaw rate (rad/s) and bank (rad).
    pub states: [f64; 4],
    /// Largest acceptable aileron and rudder deflections, rad.
    pub inputs: [f64; 2],
}

impl Default for LateralWeights {
    /// 1 m/s of side velocity, 0.5 rad/s of roll rate, 0.2 rad/s of yaw rate, 5° of bank; 10° of
    /// either surface.
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self { states: [1.0, 0.5, 0.2, 5.0 * deg], inputs: [10.0 * deg, 10.0 * deg] }
    }
}

/// A yaw damper and roll-attitude hold about a trim.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralHold {
    /// The gain (aileron and rudder rows, [`STATES`] columns).
    pub gain: DMatrix<f64>,
    /// The trim it holds (wings level).
    pub target: Trim,
    /// When it engages, s.
    pub engage_time: f64,
    /// The lateral model it was designed on.
    pub model: StateSpace,
    /// Eigenvalues of the closed loop.
    pub closed_loop: Vec<Complex<f64>>,
}

impl LateralHold {
    /// The LQR design on `aircraft` at `time` about `target`.
    pub fn design<A: AeroModel>(
        aircraft: &Aircraft<A>,
        target: &Trim,
        time: f64,
        weights: &LateralWeights,
        engage_time: f64,
    ) -> Result<Self> {
        let full =
            linearize_six_dof(aircraft, &target.state, &target.controls, time, Positions::Dropped, Scheme::Central)?;
        let model = full.select(&STATES, &INPUTS)?;
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(4, weights.states.iter().map(|s| s.powi(-2))));
        let r = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(2, weights.inputs.iter().map(|s| s.powi(-2))));
        let design = lqr(&model.a, &model.b, &q, &r)?;
        Ok(Self { gain: design.gain, target: target.clone(), engage_time, model, closed_loop: design.closed_loop })
    }

    /// The controls at time `t` and state `x`: `open_loop` before engagement, then the feedback
    /// aileron and rudder (the other controls as `open_loop` gives them).
    pub fn controls(&self, t: f64, x: &State, open_loop: &Controls) -> Controls {
        if t < self.engage_time {
            return *open_loop;
        }
        feedback(&self.gain, &self.target, x, open_loop)
    }
}

fn feedback(gain: &DMatrix<f64>, target: &Trim, x: &State, open_loop: &Controls) -> Controls {
    let error = nalgebra::DVector::from_iterator(4, INDEX.iter().map(|&i| x[i] - target.state[i]));
    let u = gain * error;
    Controls { aileron: target.controls.aileron - u[0], rudder: target.controls.rudder - u[1], ..*open_loop }
}

/// The lateral hold designed at every node of a morph grid, its gain interpolated multilinearly at
/// the current shape (clamped to the grid).
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledLateralHold {
    grid: DesignGrid<LateralHold>,
    engage_time: f64,
}

impl ScheduledLateralHold {
    /// Designs at every grid point (`design(state)` returns that shape's controller).
    pub fn design(grid: &Grid, engage_time: f64, design: &dyn Fn(MorphState) -> Result<LateralHold>) -> Result<Self> {
        Ok(Self { grid: DesignGrid::new(grid, design)?, engage_time })
    }

    /// The design at the grid node of these per-axis indices.
    pub fn at_node(&self, indices: &[usize]) -> Option<&LateralHold> {
        self.grid.at_node(indices)
    }

    /// The interpolated gain at `shape`.
    pub fn gain(&self, shape: MorphState) -> DynamicsResult<DMatrix<f64>> {
        Ok(self.grid.weighted(shape)?.iter().fold(DMatrix::zeros(2, 4), |k, (d, w)| k + &d.gain * *w))
    }

    /// The controls at time `t`, state `x` and shape `shape`: `open_loop` before engagement, then
    /// the interpolated gain's feedback about wings-level flight at the trim `target`.
    pub fn controls(
        &self,
        t: f64,
        x: &State,
        shape: MorphState,
        target: &Trim,
        open_loop: &Controls,
    ) -> DynamicsResult<Controls> {
        if t < self.engage_time {
            return Ok(*open_loop);
        }
        Ok(feedback(&self.gain(shape)?, target, x, open_loop))
    }
}
