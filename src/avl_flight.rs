//! Level flight and the modes of an aircraft given by an AVL geometry file and an AVL mass file:
//! the vortex lattice of the geometry (in AVL's placement, with AVL's core and trailing-leg forces)
//! as the aerodynamic model of the rigid six-degree-of-freedom aircraft, trimmed in level flight
//! with the elevator, linearised, and its modes named.
//!
//! The model, and what is and is not AVL's (`MODE` command):
//! - The loads are the lattice's at each state (quasi-steady: no apparent mass, no wake lag), about
//!   the mass file's centre of gravity, with the geometry file's `CDp` as drag along the wind; AVL
//!   takes its derivatives about the same point.
//! - The flight path is level (γ = 0, θ = α). AVL's level-flight menu sets θ = 0 instead, so that
//!   its baseline descends at γ = −α; the difference moves the phugoid and the spiral most.
//! - Thrust along the body x axis balances the drag at the trim and does not change with speed;
//!   AVL models no thrust and no profile drag in `MODE`.
//! - Air density and gravity are the mass file's, constant with altitude; the states are
//!   $(u, v, w, p, q, r, \phi, \theta)$ in body axes, without heading and position (their roots
//!   are zero).
//! - Apparent mass (`apparent_mass` in [`AvlFlightOptions`](crate::avl_flight::AvlFlightOptions)): AVL adds the flat-plate apparent mass
//!   $\rho\pi c^2/4$ per unit span of each strip along its normal, and its apparent inertia, to the
//!   rigid body. Here the same 6 × 6 added-mass matrix joins the body's mass matrix in the
//!   linearised equations (its momentum terms in the rotating frame are left out).

use crate::control::linearize::{Scheme, StateSpace};
use crate::control::modes::{modes_by_states, Mode};
use crate::control::six_dof::{linearize_six_dof, Positions};
use crate::control::trim::{trim, Trim, TrimBounds, TrimTarget};
use crate::control::ControlError;
use crate::dynamics::aero::{AeroInput, AeroLoads, AeroModel};
use crate::dynamics::aircraft::{Aircraft, InertiaModel, Propulsion};
use crate::dynamics::body::{Body, Motion, Part};
use crate::dynamics::morph::MorphState;
use crate::dynamics::morph::Morphing;
use crate::dynamics::DynamicsError;
use crate::geometry::{AvlGeometry, AvlMass, Reference};
use crate::panel::flow::flip;
use crate::panel::{FlowCondition, PanelError, VlmOptions, VortexLattice};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3};

/// What can go wrong building or trimming the aircraft.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AvlFlightError {
    /// The lattice could not be built or solved.
    #[error(transparent)]
    Panel(#[from] PanelError),
    /// The rigid body or its equations failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// The trim, the linearisation or the modes failed.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// No control surface can serve as the elevator.
    #[error("the geometry has no control named {0:?} to trim with (name one with an elevator option)")]
    NoElevator(String),
    /// The airspeed is not positive and finite.
    #[error("airspeed {0} m/s must be finite and positive")]
    Airspeed(f64),
}

/// Options of [`level_flight_modes`] (by default: the elevator found by name, no apparent mass).
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct AvlFlightOptions {
    /// The control to trim with; `None` takes the first whose name contains "elev" (any case).
    pub elevator: Option<String>,
    /// Add the lifting surfaces' flat-plate apparent mass and inertia to the rigid body.
    pub apparent_mass: bool,
}

/// The vortex lattice of an AVL geometry as an aerodynamic model of the flight-dynamics crate:
/// loads in body axes about the centre of gravity, in SI units.
#[derive(Debug)]
pub struct LatticeAero {
    model: VortexLattice,
    elevator: String,
    cdp: f64,
    density: f64,
    length_unit: f64,
    /// Area, chord and span, SI.
    reference: [f64; 3],
}

impl LatticeAero {
    /// The lattice of `geometry` about the centre of gravity of `mass`, trimming with the control
    /// named `elevator` (or, for `None`, the first whose name contains "elev", any case); the air
    /// density is the mass file's.
    pub fn new(geometry: &AvlGeometry, mass: &AvlMass, elevator: Option<&str>) -> Result<Self, AvlFlightError> {
        let lattice = geometry.lattice().map_err(PanelError::from)?;
        let names = || lattice.controls.iter().map(|c| c.name.as_str());
        let elevator = match elevator {
            Some(name) => names().find(|n| *n == name),
            None => names().find(|n| n.to_lowercase().contains("elev")),
        }
        .ok_or_else(|| AvlFlightError::NoElevator(elevator.unwrap_or("elevator").to_string()))?
        .to_string();
        let reference = Reference { point: mass.cg_in_file_units(), ..geometry.reference };
        let model = VortexLattice::new(lattice, reference, VlmOptions::avl())?;
        let l = mass.length_unit;
        Ok(Self {
            model,
            elevator,
            cdp: geometry.cdp,
            density: mass.density,
            length_unit: l,
            reference: [reference.area * l * l, reference.chord * l, reference.span * l],
        })
    }

    /// The control it trims with.
    pub fn elevator(&self) -> &str {
        &self.elevator
    }

    /// The lattice.
    pub fn lattice(&self) -> &VortexLattice {
        &self.model
    }

    /// The lift coefficient at a flow state (for reports).
    pub fn lift_coefficient(&self, input: &AeroInput) -> Result<f64, PanelError> {
        Ok(self.model.solve(&self.flow(input))?.total.coefficients.lift)
    }

    fn flow(&self, input: &AeroInput) -> FlowCondition {
        // The lattice's lengths are in the file's unit: rates scale so that Ω × r stays the same.
        let mut flow = FlowCondition { beta: input.beta, ..FlowCondition::new(input.airspeed, input.alpha) };
        flow.rates = input.rates * self.length_unit;
        flow.density = self.density;
        flow.controls.insert(self.elevator.clone(), input.controls.elevator);
        flow
    }
}

impl AeroModel for LatticeAero {
    fn loads(&self, input: &AeroInput) -> crate::dynamics::Result<AeroLoads> {
        let solution = self.model.solve(&self.flow(input)).map_err(|e| DynamicsError::Aerodynamics(e.to_string()))?;
        let q = 0.5 * self.density * input.airspeed * input.airspeed;
        let [area, chord, span] = self.reference;
        let [cx, cy, cz, cl, cm, cn] = solution.total.body;
        // Profile drag along the relative wind (body axes: the air comes from ahead).
        let wind = input.velocity / input.airspeed;
        let force = Vector3::new(cx, cy, cz) * (q * area) - wind * (q * area * self.cdp);
        let moment = Vector3::new(cl * span, cm * chord, cn * span) * (q * area);
        Ok(AeroLoads { force, moment })
    }
}

/// A trimmed level flight and its modes.
#[derive(Debug, Clone)]
pub struct LevelFlightModes {
    /// The trim (α, elevator deflection in `controls.elevator`, throttle).
    pub trim: Trim,
    /// The lift coefficient at the trim.
    pub lift_coefficient: f64,
    /// The linear model, states $(u, v, w, p, q, r, \phi, \theta)$, input the elevator.
    pub state_space: StateSpace,
    /// Every mode, named by where its eigenvector lives (short period, phugoid, dutch roll, roll,
    /// spiral, or real and oscillatory where no name fits), each complex pair once.
    pub modes: Vec<Mode>,
    /// The control trimmed with.
    pub elevator: String,
}

/// The states of the linear model.
pub const STATES: [&str; 8] = ["u", "v", "w", "p", "q", "r", "phi", "theta"];

/// Trims the aircraft of `geometry` and `mass` in level flight at `airspeed`, m/s, with its
/// elevator, linearises it and names its modes.
pub fn level_flight_modes(
    geometry: &AvlGeometry,
    mass: &AvlMass,
    airspeed: f64,
    options: &AvlFlightOptions,
) -> Result<LevelFlightModes, AvlFlightError> {
    if !(airspeed.is_finite() && airspeed > 0.0) {
        return Err(AvlFlightError::Airspeed(airspeed));
    }
    let aero = LatticeAero::new(geometry, mass, options.elevator.as_deref())?;
    // Body axes (x forward, z down) with the origin at the centre of gravity.
    let inertia = flip_tensor(&mass.inertia);
    let body = Body::new(vec![Part {
        name: "aircraft".into(),
        mass: mass.mass,
        inertia,
        motion: Motion::Fixed(Vector3::zeros()),
    }])?;
    let weight = mass.mass * mass.gravity;
    let aircraft = Aircraft {
        body,
        aero,
        propulsion: Propulsion { static_thrust: weight, thrust_per_speed: 0.0 },
        morphing: Morphing::fixed(MorphState::from([0.0, 0.0]))?,
        gravity: mass.gravity,
        inertia_model: InertiaModel::Plain,
    };
    let deg = std::f64::consts::PI / 180.0;
    let mut bounds = TrimBounds::default();
    bounds.alpha = (-15.0 * deg, 25.0 * deg);
    bounds.elevator = (-40.0 * deg, 40.0 * deg);
    let target = TrimTarget { airspeed, altitude: 0.0, flight_path_angle: 0.0, time: 0.0 };
    let trim = trim(&aircraft, &target, &bounds)?;

    let full = linearize_six_dof(&aircraft, &trim.state, &trim.controls, 0.0, Positions::Dropped, Scheme::Central)?;
    let mut state_space = full.select(&STATES, &["elevator"])?;
    if options.apparent_mass {
        add_apparent_mass(&mut state_space, &aircraft.aero, mass, &inertia)?;
    }
    let modes = modes_by_states(&state_space.a, &STATES)?;
    let input = AeroInput::from_velocity(
        &Vector3::new(trim.state[0], trim.state[1], trim.state[2]),
        Vector3::zeros(),
        mass.density,
        trim.controls,
        MorphState::from([0.0, 0.0]),
    )?;
    let lift_coefficient = aircraft.aero.lift_coefficient(&input)?;
    let elevator = aircraft.aero.elevator().to_string();
    Ok(LevelFlightModes { trim, lift_coefficient, state_space, modes, elevator })
}

/// A tensor from AVL's axes (x aft, z up) to body axes (x forward, z down).
fn flip_tensor(i: &Matrix3<f64>) -> Matrix3<f64> {
    let t = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0));
    t * i * t
}

/// Replaces the velocity and rate rows of the linear model, $M\dot{\mathbf x} = \dots$, by those of
/// $(M + M_a)\dot{\mathbf x} = \dots$ with the strips' flat-plate added mass $M_a$ (body axes, about
/// the centre of gravity).
fn add_apparent_mass(
    model: &mut StateSpace,
    aero: &LatticeAero,
    mass: &AvlMass,
    inertia: &Matrix3<f64>,
) -> Result<(), AvlFlightError> {
    let l = mass.length_unit;
    let cg = mass.cg_in_file_units();
    let mut added = Matrix6::<f64>::zeros();
    let lattice = aero.lattice().lattice();
    for strip in &lattice.strips {
        let panels = &lattice.panels[strip.panels.clone()];
        let (sum_n, sum_r) = panels.iter().fold((Vector3::zeros(), Vector3::zeros()), |(n, r), p| {
            (n + p.normal * p.area, r + p.control_point * p.area)
        });
        let area: f64 = panels.iter().map(|p| p.area).sum();
        if !(area > 0.0 && sum_n.norm() > 0.0) {
            continue;
        }
        let (chord, width) = (strip.chord * l, strip.width * l);
        let m = mass.density * std::f64::consts::PI * chord * chord / 4.0 * width;
        let n = flip(sum_n.normalize());
        let r = flip((sum_r / area - cg) * l);
        let arm = r.cross(&n);
        let g = nalgebra::Vector6::new(n.x, n.y, n.z, arm.x, arm.y, arm.z);
        added += g * g.transpose() * m;
    }
    let mut rigid = Matrix6::<f64>::zeros();
    rigid.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mass.mass));
    rigid.fixed_view_mut::<3, 3>(3, 3).copy_from(inertia);
    let total = rigid + added;
    let scale = total.try_inverse().ok_or(DynamicsError::SingularMassMatrix)? * rigid;
    let scale = DMatrix::from_fn(6, 6, |i, j| scale[(i, j)]);
    let rows_a = scale.clone() * model.a.rows(0, 6);
    let rows_b = scale * model.b.rows(0, 6);
    model.a.rows_mut(0, 6).copy_from(&rows_a);
    model.b.rows_mut(0, 6).copy_from(&rows_b);
    Ok(())
}
