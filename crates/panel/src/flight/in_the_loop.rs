//! The vortex lattice inside the simulation: an aerodynamic model of the flight-dynamics crate that
//! solves the lattice of an aircraft definition's current shape while it flies, with the velocity of
//! the moving surfaces in the tangency condition and the forces.
//!
//! Table models read coefficients made at frozen shapes, so a morph reaches the flight only through
//! the shape's values. [`LatticeInTheLoop`] builds the lattice of the shape the morph schedules give
//! (at every evaluation, or at a fixed aerodynamic rate, [`Refresh`]) and the velocity of each of its
//! points from the schedules' rates ([`SurfaceMotion`]): a wing sweeping back moves its panels
//! through the air. Between updates the held shape is solved at each evaluation's flow, or its
//! loads are held or extended to the current flow by its derivatives ([`Between`]).
//!
//! Solving the held shape is exact and costs little: each shape's [`FlowBasis`] solves the
//! lattice once for the six unit onsets and its own motion, after which an evaluation's loads are
//! a quadratic form of its flow (and, where its deflections are not the basis's, one more column
//! for the change). A new shape's lattice, factorisation and basis are the cost, and at a
//! [`Refresh::Rate`] the next updates' shapes, which the schedules give, are built beside it
//! ([`LoopOptions::ahead`]): several lattices side by side keep both cores busier than one.
//!
//! What it is and is not:
//! - Quasi-steady: the lattice of each instant with that instant's surface velocities, no shed
//!   wake and no $\partial\Gamma/\partial t$ term (the unsteady lattice, [`crate::unsteady`], has
//!   both). At the thesis's morph rates the reduced frequency of the shape change is below 0.01.
//! - The same lattice, centre of gravity, profile drag and reference quantities as a database of
//!   the same definition ([`super::database::coefficients`]): at a node shape, without motion,
//!   its loads are the lattice's own where the table's are their linearisation.
//! - The definition's constant `coefficients` (for table models without a table of them) are not
//!   used: the lattice gives every load.
//!
//! ```
//! use morph_dynamics_core::aero::{AeroInput, AeroModel, Controls};
//! use morph_dynamics_core::morph::Morphing;
//! use morph_dynamics_core::schedule::Schedule;
//! use morph_geometry::definition::AircraftDefinition;
//! use morph_panel::flight::in_the_loop::{LatticeInTheLoop, LoopOptions};
//! use nalgebra::Vector3;
//!
//! let file = AircraftDefinition::thesis_mav();
//! // Sweep back 30° over 2 s from t = 1 s; no span change.
//! let morphing = Morphing::from([
//!     Schedule::ramp(0.0, 30f64.to_radians(), 1.0, 3.0)?,
//!     Schedule::constant(0.0)?,
//! ]);
//! let aero = LatticeInTheLoop::new(&file, morphing, LoopOptions::default())?;
//! let mut input = AeroInput::from_velocity(
//!     &Vector3::new(18.0, 0.0, 1.0), Vector3::zeros(), 1.2, Controls::default(), morphing.at(2.0))?;
//! input.time = 2.0;
//! let loads = aero.loads(&input)?;
//! assert!(loads.force.z < 0.0); // lift, up
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::adapter;
use crate::error::{PanelError, Result};
use crate::flow::{body_to_stability, FlowCondition};
use crate::loads::{Coefficients, StabilityDerivatives};
use crate::surface_motion::SurfaceMotion;
use crate::vortex_lattice::{FlowBasis, VlmOptions, VortexLattice};
use morph_dynamics_core::aero::{AeroInput, AeroLoads, AeroModel};
use morph_dynamics_core::morph::Morphing;
use morph_dynamics_core::DynamicsError;
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::Lattice;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// When the model builds the lattice of a new shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Refresh {
    /// At every evaluation (a shape that has not changed is not rebuilt).
    EveryEvaluation,
    /// At this rate, Hz: the shape and its surface velocities at the last multiple of the period.
    Rate(f64),
}

/// What the model does between two updates of a [`Refresh::Rate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Between {
    /// Solves the held shape at each evaluation's flow (by its [`FlowBasis`]): exact in the flow
    /// and the deflections (the direct solve's loads to 10⁻¹⁰).
    #[default]
    Solve,
    /// Extends the coefficients of the update's flow to each evaluation's flow by their derivatives
    /// in α, β, the rates and the controls (a first-order model about the update).
    Linearised,
    /// Holds the coefficients of the update's flow (the loads follow the dynamic pressure and the
    /// wind axes only).
    Hold,
}

/// Options of [`LatticeInTheLoop`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct LoopOptions {
    /// When to rebuild the lattice.
    pub refresh: Refresh,
    /// What to do between updates.
    pub between: Between,
    /// Include the surfaces' own velocity (from the schedules' rates) in the flow they see.
    pub surface_motion: bool,
    /// How many later updates' shapes are built with each new one, at a [`Refresh::Rate`] (the
    /// schedules give them): lattices built side by side use the cores better than one alone. At
    /// most 8.
    pub ahead: usize,
    /// The lattice's options.
    pub vlm: VlmOptions,
}

impl Default for LoopOptions {
    /// A 50 Hz update, each evaluation solved, with the surfaces' motion, on the default lattice.
    fn default() -> Self {
        Self {
            refresh: Refresh::Rate(50.0),
            between: Between::Solve,
            surface_motion: true,
            ahead: AHEAD,
            vlm: VlmOptions::default(),
        }
    }
}

impl LoopOptions {
    /// These options with another refresh.
    pub fn with_refresh(self, refresh: Refresh) -> Self {
        Self { refresh, ..self }
    }

    /// These options with another treatment between updates.
    pub fn with_between(self, between: Between) -> Self {
        Self { between, ..self }
    }

    /// These options building `ahead` later updates' shapes with each new one.
    pub fn with_ahead(self, ahead: usize) -> Self {
        Self { ahead, ..self }
    }

    /// These options with the surfaces' motion on or off.
    pub fn with_surface_motion(self, surface_motion: bool) -> Self {
        Self { surface_motion, ..self }
    }
}

/// How much work a model has done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LoopStatistics {
    /// Lattices built and factorised.
    pub shapes: usize,
    /// Solves (each one flow, or one flow and its derivatives).
    pub solves: usize,
    /// Evaluations.
    pub evaluations: usize,
}

/// One shape's factorised lattice, its motion and its reference area, chord and span, and for
/// [`Between::Solve`] its flow basis (the loads at any flow from the columns solved once).
#[derive(Debug)]
struct Shape {
    key: Vec<u64>,
    model: Arc<VortexLattice>,
    motion: Option<SurfaceMotion>,
    reference: [f64; 3],
    basis: Option<FlowBasis>,
}

/// The coefficients of an update's flow, and their derivatives for [`Between::Linearised`].
#[derive(Debug)]
struct Held {
    slot: i64,
    shape: Arc<Shape>,
    flow: FlowCondition,
    coefficients: Coefficients,
    derivatives: Option<StabilityDerivatives>,
}

/// The lattice of an aircraft definition's current shape as the aerodynamic model of a simulation
/// (see the [module](self)).
#[derive(Debug)]
pub struct LatticeInTheLoop {
    definition: AircraftDefinition,
    morphing: Morphing,
    options: LoopOptions,
    /// The definition's control driven by each surface channel ([`Controls::surface`](morph_dynamics_core::aero::Controls::surface)).
    channels: Vec<String>,
    shapes: Mutex<Vec<Arc<Shape>>>,
    held: Mutex<Option<Held>>,
    counts: [AtomicUsize; 3],
}

/// How many recent shapes are kept besides those built ahead (a step's stages straddle at most
/// two updates).
const KEPT_SHAPES: usize = 2;

/// The default [`LoopOptions::ahead`].
const AHEAD: usize = 1;

/// The most [`LoopOptions::ahead`] may be (more only holds more shapes).
const MAX_AHEAD: usize = 8;

impl Clone for LatticeInTheLoop {
    /// A model with the same definition, schedules and options, and no shapes built yet.
    fn clone(&self) -> Self {
        Self::from_parts(self.definition.clone(), self.morphing, self.options, self.channels.clone())
    }
}

impl LatticeInTheLoop {
    /// The model of `definition` flying the morph schedules `morphing` (the aircraft's own, in the
    /// order of the definition's parameters: they give the shape at a [`Refresh::Rate`] update and
    /// the surfaces' velocities). Its controls are flown by the channels of the same names
    /// ([`CHANNELS`](morph_dynamics_core::aero::CHANNELS)), then the others in the definition's order ([`Controls::other`](morph_dynamics_core::aero::Controls::other)).
    pub fn new(definition: &AircraftDefinition, morphing: Morphing, options: LoopOptions) -> Result<Self> {
        definition.validate()?;
        if morphing.len() != definition.parameters.len() {
            return Err(PanelError::Dynamics(DynamicsError::OutOfRange {
                name: "number of morph schedules",
                value: morphing.len() as f64,
                valid: "one per parameter of the definition",
            }));
        }
        if options.ahead > MAX_AHEAD {
            return Err(PanelError::Dynamics(DynamicsError::OutOfRange {
                name: "shapes built ahead",
                value: options.ahead as f64,
                valid: "at most 8",
            }));
        }
        if let Refresh::Rate(hz) = options.refresh {
            if !(hz.is_finite() && hz > 0.0) {
                return Err(PanelError::Flow { name: "aerodynamic rate", value: hz, valid: "finite and > 0" });
            }
        }
        let channels = adapter::channels(&definition.controls())?;
        Ok(Self::from_parts(definition.clone(), morphing, options, channels))
    }

    fn from_parts(
        definition: AircraftDefinition,
        morphing: Morphing,
        options: LoopOptions,
        channels: Vec<String>,
    ) -> Self {
        Self {
            definition,
            morphing,
            options,
            channels,
            shapes: Mutex::new(Vec::new()),
            held: Mutex::new(None),
            counts: Default::default(),
        }
    }

    /// The options.
    pub fn options(&self) -> LoopOptions {
        self.options
    }

    /// The controls this model flies, in the order of [`Controls::surface`](morph_dynamics_core::aero::Controls::surface) (empty where the
    /// definition has no control of a primary channel's name).
    pub fn channels(&self) -> impl Iterator<Item = &str> {
        self.channels.iter().map(String::as_str)
    }

    /// The work done so far.
    pub fn statistics(&self) -> LoopStatistics {
        let [shapes, solves, evaluations] = self.counts.each_ref().map(|c| c.load(Ordering::Relaxed));
        LoopStatistics { shapes, solves, evaluations }
    }

    /// The shape (values and rates) an evaluation at `input` sees, and the update slot it is in.
    fn shape_at(&self, input: &AeroInput) -> (Vec<f64>, Vec<f64>, i64) {
        match self.options.refresh {
            Refresh::EveryEvaluation => {
                (input.morph.values().to_vec(), self.morphing.rates_at(input.time).values().to_vec(), 0)
            }
            Refresh::Rate(hz) => {
                // The last update instant; a stage a rounding error short of it belongs to it.
                let slot = (input.time * hz + 1e-9).floor() as i64;
                let (values, rates) = self.slot_state(hz, slot);
                (values, rates, slot)
            }
        }
    }

    /// The schedules' shape (values and rates) at update `slot` of a rate `hz`.
    fn slot_state(&self, hz: f64, slot: i64) -> (Vec<f64>, Vec<f64>) {
        let t = slot as f64 / hz;
        (self.morphing.at(t).values().to_vec(), self.morphing.rates_at(t).values().to_vec())
    }

    /// What identifies a shape: its values, and its rates if its surfaces' motion counts.
    fn key(&self, values: &[f64], rates: &[f64]) -> Vec<u64> {
        let moving = self.moving(rates);
        values.iter().chain(rates.iter().filter(|_| moving)).map(|v| v.to_bits()).collect()
    }

    /// Whether a shape changing at `rates` moves its surfaces through the air, as the options count it.
    fn moving(&self, rates: &[f64]) -> bool {
        self.options.surface_motion && rates.iter().any(|r| *r != 0.0)
    }

    /// The factorised lattice of a shape, built unless one of the last is the same; with it, at a
    /// [`Refresh::Rate`], the shapes of the next [`LoopOptions::ahead`] updates (the schedules give
    /// them). Bases ([`Between::Solve`]) are solved with the deflections of `flow`.
    fn shape(&self, values: &[f64], rates: &[f64], slot: i64, flow: &FlowCondition) -> Result<Arc<Shape>> {
        let key = self.key(values, rates);
        let mut shapes = self.shapes.lock().map_err(|_| PanelError::Poisoned("the lattice in the loop's shapes"))?;
        if let Some(s) = shapes.iter().find(|s| s.key == key) {
            return Ok(s.clone());
        }
        let mut wanted = vec![(key, values.to_vec(), rates.to_vec())];
        if let Refresh::Rate(hz) = self.options.refresh {
            for ahead in 1..=self.options.ahead {
                let (v, r) = self.slot_state(hz, slot.saturating_add(ahead as i64));
                let k = self.key(&v, &r);
                if !shapes.iter().any(|s| s.key == k) && !wanted.iter().any(|w| w.0 == k) {
                    wanted.push((k, v, r));
                }
            }
        }
        // Several lattices built side by side keep both cores busier than one lattice's own
        // parallel parts. A later shape that fails is dropped, and built again (and its error
        // returned) when the flight reaches it.
        let built: Vec<Result<Shape>> =
            wanted.into_par_iter().map(|(k, v, r)| self.build(k, &v, &r, &flow.controls)).collect();
        let mut built = built.into_iter();
        let shape = Arc::new(built.next().expect("the shape asked for")?);
        let later: Vec<Arc<Shape>> = built.filter_map(|s| s.ok().map(Arc::new)).collect();
        self.counts[0].fetch_add(1 + later.len(), Ordering::Relaxed);
        shapes.splice(0..0, std::iter::once(shape.clone()).chain(later));
        shapes.truncate(KEPT_SHAPES + self.options.ahead);
        Ok(shape)
    }

    /// Builds the lattice of a shape, its motion and, for [`Between::Solve`], its basis.
    fn build(
        &self,
        key: Vec<u64>,
        values: &[f64],
        rates: &[f64],
        deflections: &BTreeMap<String, f64>,
    ) -> Result<Shape> {
        let moving = self.moving(rates);
        let definition = &self.definition;
        let cg = definition.centre_of_gravity(values)?;
        let lattice_at =
            |p: &[f64]| -> Result<Lattice> { Ok(Lattice::new(&super::polars::geometry(definition, p, cg)?.surfaces)?) };
        let geometry = super::polars::geometry(definition, values, cg)?;
        let lattice = Lattice::new(&geometry.surfaces)?;
        let motion = if moving { Some(SurfaceMotion::of_shape_change(lattice_at, values, rates)?) } else { None };
        // The force points' influence (kept) makes the basis's columns' velocities, and each
        // change of deflection's, a matrix product.
        let every = self.options.refresh == Refresh::EveryEvaluation;
        let store = every || self.options.between == Between::Solve;
        let model = Arc::new(VortexLattice::new(
            lattice,
            geometry.reference,
            self.options.vlm.with_stored_force_influence(store),
        )?);
        let basis = if self.options.between == Between::Solve && !every {
            Some(FlowBasis::new(model.clone(), deflections, motion.clone())?)
        } else {
            None
        };
        let r = geometry.reference;
        Ok(Shape { key, model, motion, reference: [r.area, r.chord, r.span], basis })
    }

    /// The coefficients (drag with the profile drag) of a shape at a flow.
    fn solve(&self, shape: &Shape, flow: &FlowCondition) -> Result<Coefficients> {
        self.counts[1].fetch_add(1, Ordering::Relaxed);
        if let Some(basis) = &shape.basis {
            return Ok(basis.loads(flow)?.coefficients);
        }
        let solution = match &shape.motion {
            Some(motion) => shape.model.solve_moving(flow, motion)?,
            None => shape.model.solve(flow)?,
        };
        Ok(solution.total.coefficients)
    }

    /// The coefficients at `flow` from the update of its slot, held or extended to the flow.
    fn at_update(&self, slot: i64, shape: &Arc<Shape>, flow: &FlowCondition) -> Result<Coefficients> {
        let mut held = self.held.lock().map_err(|_| PanelError::Poisoned("the lattice in the loop's update"))?;
        let current = held.as_ref().filter(|h| h.slot == slot && Arc::ptr_eq(&h.shape, shape));
        let h = match current {
            Some(h) => h,
            None => {
                let (coefficients, derivatives) = if self.options.between == Between::Linearised {
                    self.counts[1].fetch_add(1, Ordering::Relaxed);
                    let (s, d) = match &shape.motion {
                        Some(motion) => shape.model.derivatives_moving(flow, motion)?,
                        None => shape.model.derivatives(flow)?,
                    };
                    (s.total.coefficients, Some(d))
                } else {
                    (self.solve(shape, flow)?, None)
                };
                held.insert(Held { slot, shape: shape.clone(), flow: flow.clone(), coefficients, derivatives })
            }
        };
        let Some(d) = &h.derivatives else { return Ok(h.coefficients) };
        // The first-order change from the update's flow: angles, stability-axis rates per
        // b/2V, c/2V, b/2V, and each control.
        let [_, chord, span] = shape.reference;
        let hat = |f: &FlowCondition| {
            let s = body_to_stability(f.alpha, f.rates);
            [s.x * span, s.y * chord, s.z * span].map(|r| r / (2.0 * f.airspeed))
        };
        let (now, then) = (hat(flow), hat(&h.flow));
        let mut c = h.coefficients;
        let terms = [
            (&d.alpha, flow.alpha - h.flow.alpha),
            (&d.beta, flow.beta - h.flow.beta),
            (&d.roll_rate, now[0] - then[0]),
            (&d.pitch_rate, now[1] - then[1]),
            (&d.yaw_rate, now[2] - then[2]),
        ];
        for (per, change) in terms {
            c = c.plus(per.scaled(change));
        }
        for (name, per) in &d.controls {
            let at = |f: &FlowCondition| f.controls.get(name).copied().unwrap_or(0.0);
            c = c.plus(per.scaled(at(flow) - at(&h.flow)));
        }
        Ok(c)
    }
}

impl AeroModel for LatticeInTheLoop {
    /// The loads at the input's flow, controls and time (the shape from the input's morph state
    /// for [`Refresh::EveryEvaluation`], from the schedules at the update otherwise), in body axes
    /// about the shape's centre of gravity.
    fn loads(&self, input: &AeroInput) -> morph_dynamics_core::Result<AeroLoads> {
        self.counts[2].fetch_add(1, Ordering::Relaxed);
        let evaluate = || -> Result<([f64; 3], Coefficients)> {
            let (values, rates, slot) = self.shape_at(input);
            let flow = adapter::flow(input, &self.channels, 1.0);
            let shape = self.shape(&values, &rates, slot, &flow)?;
            let c = match (self.options.refresh, self.options.between) {
                (Refresh::EveryEvaluation, _) | (_, Between::Solve) => self.solve(&shape, &flow)?,
                _ => self.at_update(slot, &shape, &flow)?,
            };
            Ok((shape.reference, c))
        };
        let (reference, c) = evaluate().map_err(adapter::aero_error)?;
        let c = adapter::with_profile_drag(c, self.definition.cd0, input.beta);
        Ok(adapter::loads(input, reference, &c))
    }
}
