//! Aerodynamic coefficient databases over a morph grid, computed by this workspace's
//! vortex-lattice solver: the glue between `morph-panel` and `morph-dynamics-core`.
//!
//! At every grid point (sweep, span change) the thesis MAV ([`geometry::thesis::mav`]) is solved
//! about that configuration's centre of gravity (from the default aircraft's moving mass model, so
//! the battery tray's travel is in it), and the thesis's eight longitudinal coefficients are taken
//! from one factorisation: $C_{L0}$ and $C_{m0}$ at α = 0; $C_{L\alpha}$, $C_{m\alpha}$, $C_{Lq}$,
//! $C_{mq}$, $C_{L\delta_e}$, $C_{m\delta_e}$ from the derivative right-hand sides at the linearisation
//! angle; $C_{D\alpha}$ and $C_{D0}$ as the tangent of the induced drag there, plus the profile drag.
//! The reference area, chord and span are the wing's own at each point, as in the thesis's trends.

use crate::dynamics::coefficient::{Coefficient, Load, Variable};
use crate::dynamics::mav::ThesisMav;
use crate::dynamics::morph::MorphState;
use crate::dynamics::morph::Morphing;
use crate::dynamics::table::{CoefficientTables, Grid};
use crate::geometry::thesis::{mav, MavLattice, MavState};
use crate::geometry::Lattice;
use crate::panel::{FlowCondition, VlmOptions, VortexLattice};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The tables a database holds (the elevator is its control 0).
pub const COEFFICIENTS: [Coefficient; 13] = [
    Coefficient::of(Load::Lift, Variable::Constant),
    Coefficient::of(Load::Lift, Variable::Alpha),
    Coefficient::of(Load::Lift, Variable::PitchRate),
    Coefficient::of(Load::Lift, Variable::Control(0)),
    Coefficient::of(Load::Drag, Variable::Constant),
    Coefficient::of(Load::Drag, Variable::Alpha),
    Coefficient::of(Load::Pitch, Variable::Constant),
    Coefficient::of(Load::Pitch, Variable::Alpha),
    Coefficient::of(Load::Pitch, Variable::PitchRate),
    Coefficient::of(Load::Pitch, Variable::Control(0)),
    Coefficient::ReferenceArea,
    Coefficient::ReferenceChord,
    Coefficient::ReferenceSpan,
];

/// The control the database's control derivatives are of.
pub const ELEVATOR: &str = "elevator";

/// How to build a database.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DatabaseOptions {
    /// Lattice density.
    pub lattice: MavLattice,
    /// Angle of attack of the linearisation, rad (near the cruise trim).
    pub alpha: f64,
    /// Airspeed of the solution, m/s (coefficients do not depend on it).
    pub airspeed: f64,
}

impl Default for DatabaseOptions {
    fn default() -> Self {
        Self { lattice: MavLattice::default(), alpha: 2f64.to_radians(), airspeed: crate::dynamics::mav::CRUISE_SPEED }
    }
}

/// An error building a database.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DatabaseError {
    /// The geometry failed.
    #[error(transparent)]
    Geometry(#[from] crate::geometry::GeometryError),
    /// The solver failed.
    #[error(transparent)]
    Panel(#[from] crate::panel::PanelError),
    /// The mass model or the tables failed.
    #[error(transparent)]
    Dynamics(#[from] crate::dynamics::DynamicsError),
    /// The geometry has no control surface of a channel the database tabulates.
    #[error("the geometry has no control surface {name:?}")]
    MissingControl {
        /// The channel.
        name: &'static str,
    },
}

/// The centre of gravity of the default aircraft at a morph state, in the geometry's axes (x aft,
/// z up, origin at the wing root's leading edge).
pub fn centre_of_gravity(aircraft: &ThesisMav, state: MorphState) -> Result<Vector3<f64>, DatabaseError> {
    // Body axes (x forward, z down) from the baseline cg, which is given from the pivot, the wing
    // root's quarter chord.
    let body = aircraft.body(&Morphing::fixed(state)?)?;
    let cg = aircraft.baseline_cg()? + body.mass_state(0.0).cg();
    Ok(Vector3::new(0.25 * aircraft.chord - cg.x, cg.y, -cg.z))
}

/// The coefficients at one morph state, in the order of [`COEFFICIENTS`].
pub fn coefficients(
    aircraft: &ThesisMav,
    state: MorphState,
    options: &DatabaseOptions,
) -> Result<[f64; 13], DatabaseError> {
    let cg = centre_of_gravity(aircraft, state)?;
    let (sweep, span_change) = ThesisMav::parameters(&state)?;
    let geometry = mav(MavState { sweep, span_change }, options.lattice, cg)?;
    let model = VortexLattice::new(Lattice::new(&geometry.surfaces)?, geometry.reference, VlmOptions::default())?;
    let zero = model.solve(&FlowCondition::new(options.airspeed, 0.0))?.total.coefficients;
    let (at, d) = model.derivatives(&FlowCondition::new(options.airspeed, options.alpha))?;
    let elevator = d
        .controls
        .iter()
        .find(|(n, _)| n == ELEVATOR)
        .map(|(_, c)| *c)
        .ok_or(DatabaseError::MissingControl { name: ELEVATOR })?;
    let cd_alpha = d.alpha.drag;
    let cd0 = at.total.coefficients.drag - cd_alpha * options.alpha + aircraft.cd0;
    let r = geometry.reference;
    Ok([
        zero.lift,
        d.alpha.lift,
        d.pitch_rate.lift,
        elevator.lift,
        cd0,
        cd_alpha,
        zero.pitch,
        d.alpha.pitch,
        d.pitch_rate.pitch,
        elevator.pitch,
        r.area,
        r.chord,
        r.span,
    ])
}

/// The database over a sweep (rad) × span change (fraction) grid, solved in parallel; `progress`
/// is told how many configurations are done after each one.
pub fn build(
    aircraft: &ThesisMav,
    grid: &Grid,
    options: &DatabaseOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<CoefficientTables, DatabaseError> {
    let points = grid.node_states();
    let done = AtomicUsize::new(0);
    let rows: Vec<[f64; 13]> = points
        .par_iter()
        .map(|&state| {
            let c = coefficients(aircraft, state, options);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, points.len());
            c
        })
        .collect::<Result<_, _>>()?;
    let mut tables = CoefficientTables::new(grid.clone()).with_controls(vec![ELEVATOR.to_string()])?;
    for (k, key) in COEFFICIENTS.iter().enumerate() {
        tables.insert(*key, rows.iter().map(|r| r[k]).collect())?;
    }
    Ok(tables)
}

/// The thesis's grid: sweep 0–30° by 5°, span change 0–100 % by 10 %.
pub fn thesis_grid() -> Grid {
    Grid::sweep_span(
        (0..=6).map(|i| f64::from(5 * i).to_radians()).collect(),
        (0..=10).map(|j| f64::from(j) / 10.0).collect(),
    )
    .expect("the thesis grid is increasing")
}
