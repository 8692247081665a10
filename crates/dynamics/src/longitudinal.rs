//! The slides' longitudinal model with a time-varying pitch inertia, states $(u, w, q, \theta, h)$:
//! $$m\dot u = -mqw - mg\sin\theta - D\cos\alpha + L\sin\alpha + T,\qquad
//! m\dot w = mqu + mg\cos\theta - D\sin\alpha - L\cos\alpha,$$
//! $$I_{yy}\dot q = M_A - \dot I_{yy}\\,q,\qquad \dot\theta = q,\qquad \dot h = u\sin\theta - w\cos\theta,$$
//! with $\alpha = \operatorname{atan2}(w, u)$ and $\dot\alpha = (\dot w\cos\alpha - \dot u\sin\alpha)/V$.
//!
//! Two corrections to the slides: they write $\tan\alpha = u/w$, which is the reciprocal of
//! $w/u$; and they carry the thrust into the $\dot w$ equation, where thrust along the body x axis
//! has no component. The centre of gravity is taken as fixed at the body origin.

use crate::aero::{AeroInput, AeroModel, Controls};
use crate::aircraft::Propulsion;
use crate::atmosphere::isa;
use crate::body::Body;
use crate::error::Result;
use crate::morph::Morphing;
use nalgebra::{SVector, Vector3};

/// The five-element longitudinal state $(u, w, q, \theta, h)$.
pub type LongitudinalState = SVector<f64, 5>;

/// The longitudinal model.
#[derive(Debug, Clone)]
pub struct Longitudinal<A> {
    /// The body: its mass and its pitch inertia $I_{yy}(t)$ with the rate $\dot I_{yy}$.
    pub body: Body,
    /// Aerodynamics (moment about the centre of gravity).
    pub aero: A,
    /// Propulsion.
    pub propulsion: Propulsion,
    /// Morph schedules.
    pub morphing: Morphing,
    /// Gravity, m/s².
    pub gravity: f64,
}

impl<A: AeroModel> Longitudinal<A> {
    /// $\dot{\mathbf x}$ and $\dot\alpha$.
    pub fn derivative(&self, t: f64, x: &LongitudinalState, controls: &Controls) -> Result<(LongitudinalState, f64)> {
        let [u, w, q, theta, h] = [x[0], x[1], x[2], x[3], x[4]];
        let mass = self.body.mass_state(t);
        let (m, g) = (mass.mass, self.gravity);
        let input = AeroInput::from_velocity(
            &Vector3::new(u, 0.0, w),
            Vector3::new(0.0, q, 0.0),
            isa(h)?.density,
            *controls,
            self.morphing.at(t),
        )?;
        let loads = self.aero.loads(&input)?;
        let (sa, ca) = input.alpha.sin_cos();
        // Lift and drag from the body-axis force (x forward, z down).
        let (fx, fz) = (loads.force.x, loads.force.z);
        let lift = fx * sa - fz * ca;
        let drag = -fx * ca - fz * sa;
        let thrust = self.propulsion.thrust(controls.throttle, input.airspeed);
        let udot = -q * w - g * theta.sin() + (-drag * ca + lift * sa + thrust) / m;
        let wdot = q * u + g * theta.cos() + (-drag * sa - lift * ca) / m;
        let (iyy, iyy_rate) = (mass.inertia[(1, 1)], mass.inertia_rate[(1, 1)]);
        let qdot = (loads.moment.y - iyy_rate * q) / iyy;
        let hdot = u * theta.sin() - w * theta.cos();
        let alpha_rate = (wdot * ca - udot * sa) / input.airspeed;
        Ok((LongitudinalState::new(udot, wdot, qdot, q, hdot), alpha_rate))
    }
}
