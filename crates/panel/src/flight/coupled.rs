//! Free flight with the unsteady vortex lattice: the lattice in the loop
//! ([`LatticeInTheLoop`]) with the unsteady lattice's departure from it added, for the surfaces
//! that shed a wake.
//!
//! The unsteady lattice ([`crate::unsteady`]) of the chosen surfaces (the wing, say) flies the
//! aircraft's angle of attack, pitch rate and morph ([`FlownMotion`]). At every one of its steps it
//! is set to the flight's state at that instant and advanced (explicit coupling), and the
//! difference between its coefficients and the steady lattice's of the same surfaces at the same
//! instant (same rings, same core, same surface velocities) is held as an increment until the
//! next step. The aircraft's loads are the lattice in the loop's plus that increment: what the
//! shed wake adds to the quasi-steady aircraft, and nothing where the flow is steady.
//!
//! - Before the flight the unsteady lattice sheds its wake for `settle` seconds at the start's
//!   attitude; the small static difference left then (the converged wake against the steady
//!   lattice's straight legs) is taken as zero, so a trimmed start stays trimmed.
//! - **Step-size limit**: the increment lags the flight by one step, so the step must be short
//!   against the short period: $\Delta t\,\omega_{sp} \le 0.25$ ([`CouplingOptions::step`],
//!   0.02 s by default, against the default aircraft's $\omega_{sp}$ of 10–12 rad/s). There,
//!   halving the step changes the coupled flight through the combined 2 s morph by 0.02 m and
//!   0.009° over 8 s, 1.5 % of what the wake changes (1.45 m and 0.83°).
//! - The unsteady lattice holds the start's airspeed; the increments are coefficients, applied at
//!   each evaluation's dynamic pressure. The wake is convected straight aft in the air frame (small
//!   disturbances of the flight path).

use super::adapter;
use super::in_the_loop::{LatticeInTheLoop, LoopOptions};
use super::morphing::{FlownMotion, MorphingMotion};
use crate::error::{PanelError, Result};
use crate::flow::FlowCondition;
use crate::loads::Coefficients;
use crate::surface_motion::SurfaceMotion;
use crate::unsteady::{UnsteadyLattice, UvlmOptions};
use crate::vortex_lattice::{VlmOptions, VortexCore, VortexLattice};
use morph_dynamics_core::aero::{AeroInput, AeroLoads, AeroModel};
use morph_dynamics_core::morph::Morphing;
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::Reference;
use nalgebra::Vector3;
use std::sync::Mutex;

/// How the unsteady lattice is coupled.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingOptions {
    /// The definition's surfaces that shed a wake (all for none).
    pub surfaces: Vec<String>,
    /// The unsteady lattice's step and the coupling's, s.
    pub step: f64,
    /// Wake rows kept behind each surface.
    pub wake_rows: usize,
    /// Time the wake is shed before the flight starts, s.
    pub settle: f64,
    /// The segments' core, the steady and the unsteady lattice's.
    pub core: VortexCore,
}

impl Default for CouplingOptions {
    /// The wing alone, a 0.02 s step, 40 wake rows, a second to settle, the steady lattice's core.
    fn default() -> Self {
        Self { surfaces: vec!["wing".into()], step: 0.02, wake_rows: 40, settle: 1.0, core: VortexCore::DEFAULT }
    }
}

/// The unsteady lattice, the time of its next step (flight time), the increment in force, and the
/// steady lattice of the last shape.
#[derive(Debug)]
struct Coupling {
    wake: UnsteadyLattice<FlownMotion>,
    next: f64,
    increment: Coefficients,
    offset: Coefficients,
    steady: Option<Steady>,
}

/// The steady lattice of the unsteady lattice's rings at one shape (its values and rates, bit for
/// bit), factorised, and its surfaces' motion: rebuilt only when the shape changes.
#[derive(Debug)]
struct Steady {
    key: Vec<u64>,
    model: VortexLattice,
    motion: SurfaceMotion,
}

/// The lattice in the loop with the unsteady lattice's increment (see the [module](self)).
#[derive(Debug)]
pub struct UnsteadyInTheLoop {
    quasi: LatticeInTheLoop,
    morphing: Morphing,
    options: CouplingOptions,
    airspeed: f64,
    density: f64,
    reference: Reference,
    coupling: Mutex<Coupling>,
}

impl UnsteadyInTheLoop {
    /// The model of `definition` under `morphing` (the lattice in the loop with `options`), its
    /// unsteady lattice started at the flow of `start` (its time, airspeed, angle of attack and
    /// density: the trim the flight starts from) with `coupling`.
    pub fn new(
        definition: &AircraftDefinition,
        morphing: Morphing,
        options: LoopOptions,
        coupling: CouplingOptions,
        start: &AeroInput,
    ) -> Result<Self> {
        let quasi = LatticeInTheLoop::new(definition, morphing, options)?;
        if !(coupling.step.is_finite() && coupling.step > 0.0) {
            return Err(PanelError::Flow { name: "coupling step", value: coupling.step, valid: "finite and > 0" });
        }
        if !(coupling.settle.is_finite() && coupling.settle >= 0.0) || coupling.wake_rows == 0 {
            return Err(PanelError::Flow {
                name: "settling time",
                value: coupling.settle,
                valid: "finite and ≥ 0, with wake rows",
            });
        }
        let names: Vec<&str> = coupling.surfaces.iter().map(String::as_str).collect();
        let shape = MorphingMotion::new(definition, morphing, &names, start.alpha)?;
        let p0 = morphing.at(start.time);
        let [area, chord, span] = definition.reference_at(p0.values())?;
        let reference = Reference { area, chord, span, point: definition.centre_of_gravity(p0.values())? };
        // The unsteady lattice's clock leads the flight's by the settling time, a whole number of
        // steps so that its steps fall on the flight's.
        let step = coupling.step;
        let settle = (coupling.settle / coupling.step).round() * coupling.step;
        let lead = settle - start.time;
        let uvlm = UvlmOptions::new(start.airspeed)
            .with_density(start.density)
            .with_step(coupling.step)
            .with_max_wake_rows(coupling.wake_rows)
            .with_core(coupling.core);
        let mut wake = UnsteadyLattice::new(FlownMotion::new(shape, lead), reference, uvlm)?;
        let settled = wake.run_for(settle)?;
        let model = Self {
            quasi,
            morphing,
            options: coupling,
            airspeed: start.airspeed,
            density: start.density,
            reference,
            coupling: Mutex::new(Coupling {
                wake,
                next: start.time + step,
                increment: Coefficients::default(),
                offset: Coefficients::default(),
                steady: None,
            }),
        };
        if let Some(last) = settled.last() {
            let mut c = model.coupling.lock().map_err(|_| PanelError::Poisoned("the coupling"))?;
            c.offset = model.departure(&mut c, &last.loads.coefficients, start.time, start.alpha, 0.0)?;
        }
        Ok(model)
    }

    /// The lattice in the loop underneath.
    pub fn quasi_steady(&self) -> &LatticeInTheLoop {
        &self.quasi
    }

    /// The increment in force (coefficients on the start's reference), and the unsteady
    /// lattice's rings and wake rings.
    pub fn increment(&self) -> (Coefficients, usize, usize) {
        self.coupling
            .lock()
            .map_or((Coefficients::default(), 0, 0), |c| (c.increment, c.wake.rings(), c.wake.wake_rings()))
    }

    /// The unsteady lattice's coefficients less the steady lattice's of the same rings at flight
    /// time `t`, angle of attack `alpha` and pitch rate `q` (the steady lattice kept in `c` while
    /// the shape holds).
    fn departure(&self, c: &mut Coupling, unsteady: &Coefficients, t: f64, alpha: f64, q: f64) -> Result<Coefficients> {
        let (state, rates) = (self.morphing.at(t), self.morphing.rates_at(t));
        let (p, rates) = (state.values(), rates.values());
        let key: Vec<u64> = p.iter().chain(rates).map(|v| v.to_bits()).collect();
        if c.steady.as_ref().is_none_or(|s| s.key != key) {
            let shape = c.wake.motion().shape();
            let cg = shape.definition().centre_of_gravity(p)?;
            let lattice_at = |values: &[f64]| shape.lattice(values, cg);
            let motion = SurfaceMotion::of_shape_change(lattice_at, p, rates)?;
            let options = VlmOptions::default().with_core(self.options.core);
            let model = VortexLattice::new(lattice_at(p)?, Reference { point: cg, ..self.reference }, options)?;
            c.steady = Some(Steady { key, model, motion });
        }
        let steady = c.steady.as_ref().expect("the steady lattice was just set");
        let flow = FlowCondition {
            rates: Vector3::new(0.0, q, 0.0),
            density: self.density,
            ..FlowCondition::new(self.airspeed, alpha)
        };
        let s = steady.model.solve_moving(&flow, &steady.motion)?.total.coefficients;
        Ok(unsteady.plus(s.scaled(-1.0)))
    }

    /// Advances the unsteady lattice through every step due by `input`'s time, at its flow.
    fn catch_up(&self, input: &AeroInput) -> Result<Coefficients> {
        let mut c = self.coupling.lock().map_err(|_| PanelError::Poisoned("the coupling"))?;
        while input.time >= c.next - 1e-9 * self.options.step {
            let t = c.next;
            c.wake.motion().set(input.alpha, input.rates.y);
            let loads = c.wake.advance()?;
            let d = self.departure(&mut c, &loads.loads.coefficients, t, input.alpha, input.rates.y)?;
            c.increment = d.plus(c.offset.scaled(-1.0));
            c.next = t + self.options.step;
        }
        Ok(c.increment)
    }
}

impl AeroModel for UnsteadyInTheLoop {
    /// The lattice in the loop's loads plus the unsteady increment of the last step due.
    fn loads(&self, input: &AeroInput) -> morph_dynamics_core::Result<AeroLoads> {
        let quasi = self.quasi.loads(input)?;
        let increment = self.catch_up(input).map_err(adapter::aero_error)?;
        let r = &self.reference;
        let extra = adapter::loads(input, [r.area, r.chord, r.span], &increment);
        Ok(AeroLoads { force: quasi.force + extra.force, moment: quasi.moment + extra.moment })
    }
}
