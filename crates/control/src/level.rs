//! Level flight and its modes for any aircraft: the trim at a flight condition, the full linear
//! model about it on the rigid-body states $(u, v, w, p, q, r, \phi, \theta)$, optionally with an
//! added (apparent) mass, and every mode named.

use crate::error::{ControlError, Result};
use crate::linearize::{Scheme, StateSpace};
use crate::modes::{modes_by_states, Mode};
use crate::six_dof::{linearize_six_dof, Positions};
use crate::trim::{trim, trim_steady, Manoeuvre, SteadyTarget, Trim, TrimBounds, TrimTarget};
use morph_dynamics_core::aero::{AeroModel, Controls};
use morph_dynamics_core::aircraft::{Aircraft, State};
use morph_dynamics_core::DynamicsError;
use nalgebra::{DMatrix, Matrix3, Matrix6};

/// The states of the linear model.
pub const STATES: [&str; 8] = ["u", "v", "w", "p", "q", "r", "phi", "theta"];

/// A trimmed flight and its modes.
#[derive(Debug, Clone)]
pub struct LevelFlight {
    /// The trim.
    pub trim: Trim,
    /// The linear model on [`STATES`], inputs every control ([`crate::six_dof::INPUTS`]:
    /// elevator, throttle, aileron, rudder).
    pub state_space: StateSpace,
    /// Every mode, named by where its eigenvector lives, each complex pair once.
    pub modes: Vec<Mode>,
}

impl std::fmt::Display for LevelFlight {
    /// The trim on one line, then each mode on its own.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.trim)?;
        for mode in &self.modes {
            write!(f, "\n  {mode}")?;
        }
        Ok(())
    }
}

/// Trims `aircraft` at `target` within `bounds` (an asymmetric aircraft with every control and the
/// bank, in straight flight without sideslip), linearises it (central differences) and names its
/// modes; `added_mass`, a 6 × 6 matrix on (velocity, rates) in body axes about the centre of
/// gravity, joins the body's mass matrix in the velocity and rate equations.
pub fn level_flight<A: AeroModel>(
    aircraft: &Aircraft<A>,
    target: &TrimTarget,
    bounds: &TrimBounds,
    added_mass: Option<&Matrix6<f64>>,
) -> Result<LevelFlight> {
    let trim = balanced(aircraft, target, bounds)?;
    let (state_space, modes) = modes_about(aircraft, &trim.state, &trim.controls, target.time, added_mass)?;
    Ok(LevelFlight { trim, state_space, modes })
}

/// The linear model on [`STATES`] (inputs every control, [`crate::six_dof::INPUTS`]) and every
/// mode, named, about any state and
/// controls, trimmed or not: AVL's `MODE` linearises about a run case as it stands (its lift need
/// not carry the weight, its pitch angle is the case's elevation), and this reproduces it.
/// `added_mass` as in [`level_flight`].
pub fn modes_about<A: AeroModel>(
    aircraft: &Aircraft<A>,
    state: &State,
    controls: &Controls,
    time: f64,
    added_mass: Option<&Matrix6<f64>>,
) -> Result<(StateSpace, Vec<Mode>)> {
    let full = linearize_six_dof(aircraft, state, controls, time, Positions::Dropped, Scheme::Central)?;
    let mut state_space = full.select(&STATES, &crate::six_dof::INPUTS)?;
    if let Some(added) = added_mass {
        let m = aircraft.body.mass_state(time);
        let cg = m.cg();
        let inertia = m.inertia - m.mass * (Matrix3::identity() * cg.norm_squared() - cg * cg.transpose());
        add_mass(&mut state_space, m.mass, &inertia, added)?;
    }
    let modes = modes_by_states(&state_space.a, &STATES)?;
    Ok((state_space, modes))
}

/// The level trim; for an aircraft whose shape is not symmetric (one tip extended, one half
/// swept), whose longitudinal trim leaves a side force or a rolling or yawing moment, the steady
/// straight flight without sideslip that every control and the bank balance.
fn balanced<A: AeroModel>(aircraft: &Aircraft<A>, target: &TrimTarget, bounds: &TrimBounds) -> Result<Trim> {
    let level = trim(aircraft, target, bounds)?;
    let dx = aircraft.derivative(target.time, &level.state, &level.controls)?;
    let lateral = (dx[1] / aircraft.gravity).abs().max(dx[3].abs()).max(dx[5].abs());
    if !(lateral > 1e-9) {
        return Ok(level);
    }
    let steady = SteadyTarget {
        airspeed: target.airspeed,
        altitude: target.altitude,
        flight_path_angle: target.flight_path_angle,
        manoeuvre: Manoeuvre::Straight { sideslip: 0.0 },
        time: target.time,
    };
    let s = trim_steady(aircraft, &steady, bounds)?;
    Ok(Trim {
        alpha: s.alpha,
        theta: s.theta,
        controls: s.controls,
        state: s.state,
        residuals: [s.residuals[0], s.residuals[2], s.residuals[4]],
        iterations: s.iterations,
    })
}

/// Replaces the velocity and rate rows of the linear model, $M\dot{\mathbf x} = \dots$, by those of
/// $(M + M_a)\dot{\mathbf x} = \dots$.
fn add_mass(model: &mut StateSpace, mass: f64, inertia: &Matrix3<f64>, added: &Matrix6<f64>) -> Result<()> {
    let mut rigid = Matrix6::<f64>::zeros();
    rigid.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mass));
    rigid.fixed_view_mut::<3, 3>(3, 3).copy_from(inertia);
    let scale = (rigid + added).try_inverse().ok_or(ControlError::Dynamics(DynamicsError::SingularMassMatrix))? * rigid;
    let scale = DMatrix::from_fn(6, 6, |i, j| scale[(i, j)]);
    let rows_a = scale.clone() * model.a.rows(0, 6);
    let rows_b = scale * model.b.rows(0, 6);
    model.a.rows_mut(0, 6).copy_from(&rows_a);
    model.b.rows_mut(0, 6).copy_from(&rows_b);
    Ok(())
}
