//! The thesis's altitude-hold stability augmentation: full-state feedback of the five longitudinal
//! errors $(\Delta u, \Delta w, \Delta q, \Delta\theta, \Delta h)$ to the elevator alone,
//! $\delta_e = \delta_{e,\text{trim}} - K(\mathbf x - \mathbf x_\text{trim})$, with $K$ placed by
//! Bass–Gura on the linear model about the target trim, engaged at a chosen time; and the same
//! controller scheduled over the morph grid ([`ScheduledAltitudeHold`]): designs at the grid
//! points, gains, trim state and trim controls interpolated multilinearly at the current shape; and
//! the online variant ([`OnlineAltitudeHold`]) that recomputes its gain at each control step from
//! the current shape's linear model.

use crate::error::ControlError;
use crate::error::Result;
use crate::linearize::StateSpace;
use crate::longitudinal::linearize_longitudinal;
use crate::longitudinal::linearize_longitudinal_at;
use crate::place::{place, Method, Placement};
use crate::trim::Trim;
use morph_dynamics_core::aero::{AeroModel, Controls};
use morph_dynamics_core::aircraft::{Aircraft, State};
use morph_dynamics_core::morph::MorphState;
use morph_dynamics_core::table::{Bounds, Grid};
use morph_dynamics_core::Result as DynamicsResult;
use nalgebra::{Complex, DVector};
use std::cell::RefCell;

/// An altitude-hold controller about a target trim.
#[derive(Debug, Clone, PartialEq)]
pub struct AltitudeHold {
    /// The gain on $(\Delta u, \Delta w, \Delta q, \Delta\theta, \Delta h)$.
    pub gain: DVector<f64>,
    /// The trim it holds.
    pub target: Trim,
    /// When it engages, s.
    pub engage_time: f64,
    /// The placement it came from (closed-loop eigenvalues of the linear model).
    pub placement: Placement,
}

impl AltitudeHold {
    /// Designs the gain on `aircraft` (in its target configuration at `time`) about `target`.
    pub fn design<A: AeroModel>(
        aircraft: &Aircraft<A>,
        target: &Trim,
        time: f64,
        poles: &[Complex<f64>],
        method: Method,
        engage_time: f64,
    ) -> Result<Self> {
        let model = linearize_longitudinal(aircraft, target, time)?;
        let placement = place(&model.a, &model.input_column("elevator")?, poles, method)?;
        Ok(Self { gain: placement.gain.clone(), target: target.clone(), engage_time, placement })
    }

    /// The controls at time `t` and state `x`: `open_loop` before engagement, then the feedback
    /// elevator with the target's throttle.
    pub fn controls(&self, t: f64, x: &State, open_loop: &Controls) -> Controls {
        if t < self.engage_time {
            return *open_loop;
        }
        let trim = &self.target.state;
        let error = [x[0] - trim[0], x[2] - trim[2], x[4] - trim[4], x[7] - trim[7], -(x[11] - trim[11])];
        let feedback: f64 = self.gain.iter().zip(error).map(|(k, e)| k * e).sum();
        Controls {
            elevator: self.target.controls.elevator - feedback,
            throttle: self.target.controls.throttle,
            ..*open_loop
        }
    }
}

/// The altitude hold designed at every node of a morph grid and interpolated at the current shape:
/// gain, trim state and trim controls multilinear in the morph parameters, clamped to the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledAltitudeHold {
    grid: DesignGrid<AltitudeHold>,
    engage_time: f64,
}

impl ScheduledAltitudeHold {
    /// Designs at every grid point: `design(state)` returns the point's controller (its aircraft
    /// fixed at that shape, trimmed, with its poles placed). Both axes strictly increasing.
    pub fn design(grid: &Grid, engage_time: f64, design: &dyn Fn(MorphState) -> Result<AltitudeHold>) -> Result<Self> {
        Ok(Self { grid: DesignGrid::new(grid, design)?, engage_time })
    }

    /// The design at the grid node of these per-axis indices.
    pub fn at_node(&self, indices: &[usize]) -> Option<&AltitudeHold> {
        self.grid.at_node(indices)
    }

    /// The morph grid.
    pub fn grid(&self) -> &Grid {
        self.grid.grid()
    }

    /// The interpolated gain, trim state, trim elevator and throttle at `shape`.
    pub fn interpolate(&self, shape: MorphState) -> DynamicsResult<(DVector<f64>, State, f64, f64)> {
        let n = self.grid.designs[0].gain.len();
        let (mut gain, mut state, mut elevator, mut throttle) = (DVector::zeros(n), State::zeros(), 0.0, 0.0);
        for (d, w) in self.grid.weighted(shape)? {
            gain += &d.gain * w;
            state += d.target.state * w;
            elevator += d.target.controls.elevator * w;
            throttle += d.target.controls.throttle * w;
        }
        Ok((gain, state, elevator, throttle))
    }

    /// The controls at time `t`, state `x` and current shape `shape`: `open_loop` before engagement,
    /// then the interpolated design's feedback about its interpolated trim; an error for a shape of
    /// another dimension than the grid's, or not a number.
    pub fn controls(&self, t: f64, x: &State, shape: MorphState, open_loop: &Controls) -> DynamicsResult<Controls> {
        if t < self.engage_time {
            return Ok(*open_loop);
        }
        let (gain, trim, elevator, throttle) = self.interpolate(shape)?;
        let error = [x[0] - trim[0], x[2] - trim[2], x[4] - trim[4], x[7] - trim[7], -(x[11] - trim[11])];
        let feedback: f64 = gain.iter().zip(error).map(|(k, e)| k * e).sum();
        Ok(Controls { elevator: elevator - feedback, throttle, ..*open_loop })
    }
}

/// Designs at every node of a morph grid, in node order, interpolated multilinearly (clamped to the
/// grid) by the schedules built on it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DesignGrid<T> {
    grid: Grid,
    designs: Vec<T>,
}

impl<T> DesignGrid<T> {
    /// `design` at every node.
    pub fn new(grid: &Grid, design: &dyn Fn(MorphState) -> Result<T>) -> Result<Self> {
        let designs = grid.node_states().into_iter().map(design).collect::<Result<Vec<_>>>()?;
        Ok(Self { grid: grid.clone(), designs })
    }

    /// The design at the node of these per-axis indices.
    pub fn at_node(&self, indices: &[usize]) -> Option<&T> {
        self.designs.get(self.grid.node(indices)?)
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The designs around `shape` with their multilinear weights.
    pub fn weighted(&self, shape: MorphState) -> DynamicsResult<Vec<(&T, f64)>> {
        let cell = self.grid.cell(&shape, Bounds::Clamp)?;
        Ok(cell.corners().map(|(node, w)| (&self.designs[node], w)).collect())
    }
}

/// The altitude hold recomputed online: at each control step (a zero-order hold of `period`
/// seconds) the longitudinal model of the aircraft at that instant (its current shape and mass
/// state) about the current shape's trim (interpolated over the grid of a
/// [`ScheduledAltitudeHold`]) is linearised and its poles placed again by `method` at the targets
/// `poles(model)` gives.
pub struct OnlineAltitudeHold<'a, A: AeroModel> {
    aircraft: &'a Aircraft<A>,
    trims: &'a ScheduledAltitudeHold,
    poles: &'a dyn Fn(&StateSpace) -> Result<Vec<Complex<f64>>>,
    method: Method,
    period: f64,
    /// The step of the gain in use, and the gain.
    held: RefCell<Option<(i64, DVector<f64>)>>,
    /// Designs made so far.
    designs: RefCell<usize>,
}

impl<'a, A: AeroModel> OnlineAltitudeHold<'a, A> {
    /// An online altitude hold flying `aircraft`, with trims from `trims`, redesigning every
    /// `period` seconds.
    pub fn new(
        aircraft: &'a Aircraft<A>,
        trims: &'a ScheduledAltitudeHold,
        poles: &'a dyn Fn(&StateSpace) -> Result<Vec<Complex<f64>>>,
        method: Method,
        period: f64,
    ) -> Result<Self> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ControlError::TrimTarget { name: "control period", value: period, valid: "finite and > 0" });
        }
        Ok(Self { aircraft, trims, poles, method, period, held: RefCell::new(None), designs: RefCell::new(0) })
    }

    /// The designs made so far (one per control step flown after engagement).
    pub fn designs(&self) -> usize {
        *self.designs.borrow()
    }

    /// The controls at time `t` and state `x`: `open_loop` before the trims' engagement time, then
    /// the feedback with the gain of the current control step (designed on the step's first call;
    /// a design that fails keeps the previous gain, or the interpolated one); an error when the
    /// aircraft's morph state does not fit the trims' grid.
    pub fn controls(&self, t: f64, x: &State, open_loop: &Controls) -> DynamicsResult<Controls> {
        if t < self.trims.engage_time {
            return Ok(*open_loop);
        }
        let shape = self.aircraft.morphing.at(t);
        let (scheduled, trim, elevator, throttle) = self.trims.interpolate(shape)?;
        let step = (t / self.period + 1e-9).floor() as i64;
        let current = self.held.borrow().as_ref().filter(|(k, _)| *k == step).map(|(_, g)| g.clone());
        let gain = current.unwrap_or_else(|| {
            let trim_controls = Controls { elevator, throttle, ..*open_loop };
            let designed = linearize_longitudinal_at(self.aircraft, &trim, &trim_controls, t).and_then(|model| {
                let targets = (self.poles)(&model)?;
                Ok(place(&model.a, &model.input_column("elevator")?, &targets, self.method)?.gain)
            });
            let previous = self.held.borrow().as_ref().map(|(_, g)| g.clone());
            let gain = designed.ok().or(previous).unwrap_or(scheduled);
            *self.held.borrow_mut() = Some((step, gain.clone()));
            *self.designs.borrow_mut() += 1;
            gain
        });
        let error = [x[0] - trim[0], x[2] - trim[2], x[4] - trim[4], x[7] - trim[7], -(x[11] - trim[11])];
        let feedback: f64 = gain.iter().zip(error).map(|(k, e)| k * e).sum();
        Ok(Controls { elevator: elevator - feedback, throttle, ..*open_loop })
    }
}
