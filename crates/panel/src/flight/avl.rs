//! Level flight of an aircraft given by an AVL geometry file and an AVL mass file: the vortex
//! lattice of the geometry (in AVL's placement, with AVL's core and trailing-leg forces) as the
//! aerodynamic model of the rigid six-degree-of-freedom aircraft ([`avl_aircraft`]), and the
//! lifting surfaces' flat-plate apparent mass ([`apparent_mass`]). `morph_control::level` trims it
//! in level flight, linearises it and names its modes; the `avl_case` example does both.
//!
//! The model, and what is and is not AVL's (`MODE` command):
//! - The loads are the lattice's at each state (quasi-steady: no apparent mass, no wake lag), about
//!   the mass file's centre of gravity, with the geometry file's `CDp` as drag along the wind; AVL
//!   takes its derivatives about the same point.
//! - The flight path is level (γ = 0, θ = α). AVL's level-flight menu sets θ = 0 instead, so that
//!   its baseline descends at γ = −α; the difference moves the phugoid and the spiral most.
//! - Thrust along the body x axis balances the drag at the trim and does not change with speed;
//!   AVL models no thrust in `MODE`.
//! - AVL's `MODE` itself linearises about a run case as it stands: [`run_case_state`] gives that
//!   state (the case solved on the lattice, at its velocity, elevation and bank, its own mass
//!   properties through `AvlMass::as_in_run_case`), and `morph_control::level::modes_about` its
//!   modes; on AVL's six samples with mass and run files they are AVL 3.32's within 0.5 % on the
//!   short period, roll and dutch roll (`tests/avl_flight.rs`).
//! - Air density and gravity are the mass file's, constant with altitude; the states are
//!   $(u, v, w, p, q, r, \phi, \theta)$ in body axes, without heading and position (their roots
//!   are zero).
//! - Apparent mass: AVL adds each strip's flat-plate apparent mass $\rho\pi c^2/4$ per unit span
//!   along its normal and its apparent inertia to the rigid body. [`apparent_mass`] gives it two
//!   ways ([`ApparentMass`]): AVL's block-diagonal matrix, its rate block about the geometry's
//!   origin, which reproduces `MODE` with apparent mass; and the plates' full matrix about the
//!   centre of gravity with its velocity–rate coupling, which moves the short period further
//!   (`docs/validation.md`). The level-flight analysis adds either to the body's mass matrix in
//!   the linearised equations (its momentum terms in the rotating frame are left out, as AVL
//!   leaves them).
//!
//! On the repository's small plane the short-period, roll and dutch-roll roots are AVL 3.40's
//! within 0.02 % without apparent mass and within 0.33 % with AVL's (`tests/avl_flight.rs`).

use super::adapter;
use crate::avl_run::solve_avl_run_case;
use crate::error::{PanelError, Result};
use crate::flow::FlowCondition;
use crate::vortex_lattice::VortexLattice;
use morph_dynamics_core::aero::{AeroInput, AeroLoads, AeroModel, Controls};
use morph_dynamics_core::aircraft::{Aircraft, InertiaModel, Propulsion};
use morph_dynamics_core::body::{Body, Motion, Part};
use morph_dynamics_core::morph::Morphing;
use morph_geometry::axes::{flip, flip_tensor};
use morph_geometry::{AvlGeometry, AvlMass, Reference, RunCase};
use nalgebra::{Matrix6, Vector3};
use std::ops::AddAssign;

/// The vortex lattice of an AVL geometry as an aerodynamic model of the flight-dynamics crate:
/// loads in body axes about the centre of gravity, in SI units.
#[derive(Debug)]
pub struct LatticeAero {
    model: VortexLattice,
    /// The elevator, flown by the first surface channel.
    channels: [String; 1],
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
    pub fn new(geometry: &AvlGeometry, mass: &AvlMass, elevator: Option<&str>) -> Result<Self> {
        let lattice = geometry.lattice()?;
        let names = || lattice.controls.iter().map(|c| c.name.as_str());
        let elevator = match elevator {
            Some(name) => names().find(|n| *n == name),
            None => names().find(|n| n.to_lowercase().contains("elev")),
        }
        .ok_or_else(|| PanelError::UnknownControl(elevator.unwrap_or("a control named elev…").to_string()))?
        .to_string();
        let reference = Reference { point: mass.cg_in_file_units(), ..geometry.reference };
        let model = crate::avl_model::avl_model(geometry, reference, geometry.mach)?;
        let l = mass.length_unit;
        Ok(Self {
            model,
            channels: [elevator],
            cdp: geometry.cdp,
            density: mass.density,
            length_unit: l,
            reference: [reference.area * l * l, reference.chord * l, reference.span * l],
        })
    }

    /// The control it trims with.
    pub fn elevator(&self) -> &str {
        &self.channels[0]
    }

    /// The lattice.
    pub fn lattice(&self) -> &VortexLattice {
        &self.model
    }

    /// The lift coefficient at a flow state (for reports).
    pub fn lift_coefficient(&self, input: &AeroInput) -> Result<f64> {
        Ok(self.model.solve(&self.flow(input))?.total.coefficients.lift)
    }

    /// The flow of an input, in the mass file's air; the lattice's lengths are in the file's
    /// unit.
    fn flow(&self, input: &AeroInput) -> FlowCondition {
        adapter::flow(&self.in_file_air(input), &self.channels, self.length_unit)
    }

    fn in_file_air(&self, input: &AeroInput) -> AeroInput {
        AeroInput { density: self.density, ..*input }
    }
}

impl AeroModel for LatticeAero {
    /// The lattice's loads with the file's profile drag `CDp` along the relative wind.
    fn loads(&self, input: &AeroInput) -> morph_dynamics_core::Result<AeroLoads> {
        let solution = self.model.solve(&self.flow(input)).map_err(adapter::aero_error)?;
        let c = adapter::with_profile_drag(solution.total.coefficients, self.cdp, input.beta);
        Ok(adapter::loads(&self.in_file_air(input), self.reference, &c))
    }
}

/// The angle-of-attack range, rad, a level-flight trim of an AVL case searches (wider than a
/// morphing MAV's: AVL cases include slow, high-lift aircraft).
pub const TRIM_ALPHA: (f64, f64) = (-15.0 * std::f64::consts::PI / 180.0, 25.0 * std::f64::consts::PI / 180.0);
/// The elevator range, rad, of the same trim.
pub const TRIM_ELEVATOR: (f64, f64) = (-40.0 * std::f64::consts::PI / 180.0, 40.0 * std::f64::consts::PI / 180.0);

/// The rigid aircraft of `geometry` and `mass` (body axes, origin at the mass file's centre of
/// gravity) with the lattice as its aerodynamics, trimming with the control named `elevator` (or
/// the first whose name contains "elev"), and thrust up to its weight along the body axis.
pub fn avl_aircraft(geometry: &AvlGeometry, mass: &AvlMass, elevator: Option<&str>) -> Result<Aircraft<LatticeAero>> {
    let aero = LatticeAero::new(geometry, mass, elevator)?;
    let body = Body::new(vec![Part {
        name: "aircraft".into(),
        mass: mass.mass,
        inertia: flip_tensor(&mass.inertia),
        motion: Motion::Fixed(Vector3::zeros()),
    }])?;
    Ok(Aircraft {
        body,
        aero,
        propulsion: Propulsion { static_thrust: mass.mass * mass.gravity, thrust_per_speed: 0.0 },
        // A rigid aircraft: no morph parameters.
        morphing: Morphing::new(&[])?,
        gravity: mass.gravity,
        inertia_model: InertiaModel::Plain,
    })
}

/// The state and controls of an AVL run case, as AVL's `MODE` linearises about it: the case
/// solved on the lattice (its α, β and elevator, [`solve_avl_run_case`]), flown at the case's
/// velocity (in SI from its unit), banked by its `bank` and pitched by its `elevation` (AVL's
/// θ), untrimmed — AVL does not require its lift to carry the weight. Only a straight case (no
/// rates, no control but the aircraft's elevator deflected) is taken: `morph_control::level::modes_about`
/// then gives AVL's modes.
pub fn run_case_state(
    geometry: &AvlGeometry,
    aircraft: &Aircraft<LatticeAero>,
    case: &RunCase,
) -> Result<(morph_dynamics_core::aircraft::State, Controls)> {
    let r = solve_avl_run_case(geometry, case)?;
    let refuse = |why: &str| PanelError::RunCase { case: case.number, reason: why.to_string() };
    if r.rates.iter().any(|w| w.abs() > 1e-9) {
        return Err(refuse("it has rates (a turn or a roll), not a straight flight to linearise about"));
    }
    let elevator = aircraft.aero.elevator();
    if r.flow.controls.iter().any(|(name, d)| name != elevator && d.abs() > 1e-6) {
        return Err(refuse("it deflects a control other than the elevator, which this flight model does not fly"));
    }
    let velocity = case.parameter_si("velocity").ok_or_else(|| refuse("no velocity in units it names"))?;
    let angle =
        |name: &str| case.parameters.get(name).map_or(0.0, |(v, unit)| if unit == "deg" { v.to_radians() } else { *v });
    let (alpha, beta) = (r.flow.alpha, r.flow.beta);
    let mut x = morph_dynamics_core::aircraft::State::zeros();
    (x[0], x[1], x[2]) =
        (velocity * alpha.cos() * beta.cos(), velocity * beta.sin(), velocity * alpha.sin() * beta.cos());
    (x[6], x[7]) = (angle("bank"), angle("elevation"));
    let controls = Controls { elevator: r.flow.controls.get(elevator).copied().unwrap_or(0.0), ..Controls::default() };
    Ok((x, controls))
}

/// Which apparent mass of the lifting surfaces [`apparent_mass`] gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ApparentMass {
    /// Each strip a flat plate: $\rho\pi c^2/4$ per unit span along its normal, acting at its
    /// half chord, and its own pitch inertia $\rho\pi c^4/128$ per unit span about its spanwise
    /// axis; the full 6 × 6 matrix about the centre of gravity, with the coupling between velocity
    /// and rates that a plate off the centre of gravity makes.
    #[default]
    FlatPlate,
    /// AVL's (its `APPGET`): the same plates, but block-diagonal, the rate block taken about the
    /// geometry's origin rather than the centre of gravity and no velocity–rate coupling, so that
    /// `MODE` with apparent mass can be reproduced.
    Avl,
}

/// The lifting surfaces' apparent mass and inertia as a 6 × 6 matrix on (velocity, rates) in body
/// axes, about the centre of gravity of `mass` (for [`ApparentMass::Avl`], the rate block about
/// the geometry's origin, as AVL takes it).
pub fn apparent_mass(aero: &LatticeAero, mass: &AvlMass, model: ApparentMass) -> Matrix6<f64> {
    let l = mass.length_unit;
    let about = match model {
        ApparentMass::FlatPlate => mass.cg_in_file_units(),
        ApparentMass::Avl => Vector3::zeros(),
    };
    let mut added = Matrix6::<f64>::zeros();
    let lattice = aero.lattice().lattice();
    for strip in &lattice.strips {
        let panels = &lattice.panels[strip.panels.clone()];
        // The strip's normal and half-chord point: its panels' area-weighted normal and centroid.
        let (sum_n, sum_r, area) = panels.iter().fold((Vector3::zeros(), Vector3::zeros(), 0.0), |(n, r, a), p| {
            let centre = p.corners.iter().sum::<Vector3<f64>>() / 4.0;
            (n + p.normal * p.area, r + centre * p.area, a + p.area)
        });
        let Some(first) = panels.first() else { continue };
        let span = first.corners[1] - first.corners[0];
        if !(area > 0.0 && sum_n.norm() > 0.0 && span.norm() > 0.0) {
            continue;
        }
        let (chord, width) = (strip.chord * l, strip.width * l);
        let m = mass.density * std::f64::consts::PI * chord * chord / 4.0 * width;
        let (n, s) = (flip(sum_n.normalize()), flip(span.normalize()));
        let arm = flip((sum_r / area - about) * l).cross(&n);
        let g = nalgebra::Vector6::new(n.x, n.y, n.z, arm.x, arm.y, arm.z);
        let mut plate = g * g.transpose() * m;
        if model == ApparentMass::Avl {
            plate.fixed_view_mut::<3, 3>(0, 3).fill(0.0);
            plate.fixed_view_mut::<3, 3>(3, 0).fill(0.0);
        }
        // The plate's own pitch inertia about its half chord, ρπc⁴/128 per unit span.
        plate.fixed_view_mut::<3, 3>(3, 3).add_assign(&(s * s.transpose() * (m * chord * chord / 32.0)));
        added += plate;
    }
    added
}
