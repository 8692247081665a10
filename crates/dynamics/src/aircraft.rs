//! The six-degree-of-freedom aircraft: a body with moving parts, an aerodynamic model, a propulsion
//! model and the morph schedules, with the thesis's twelve states
//! $\mathbf x = (u, v, w, p, q, r, \phi, \theta, \psi, x_N, y_E, z_D)$ and 3-2-1 Euler angles, or
//! thirteen with a unit quaternion for all-attitude runs.

use crate::aero::{flow_angles, AeroInput, AeroModel, Controls};
use crate::atmosphere::isa;
use crate::body::Body;
use crate::error::Result;
use crate::morph::{MorphState, Morphing};
use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3, Vector4};

/// The twelve-element state.
pub type State = SVector<f64, 12>;
/// The thirteen-element quaternion state $(u, v, w, p, q, r, q_0, q_1, q_2, q_3, x_N, y_E, z_D)$.
pub type QuaternionState = SVector<f64, 13>;

/// Names of the twelve states, in order.
pub const STATE_NAMES: [&str; 12] = ["u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "x_N", "y_E", "z_D"];

/// Thrust along the body x axis through the centre of gravity: $T = \delta_T\\,\max(T_0 + T_V V, 0)$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propulsion {
    /// Static thrust at full throttle, N.
    pub static_thrust: f64,
    /// Change of full-throttle thrust with airspeed, N/(m/s) (zero or negative for a propeller).
    pub thrust_per_speed: f64,
}

impl Propulsion {
    /// Thrust at a throttle setting and airspeed, N.
    #[inline]
    pub fn thrust(&self, throttle: f64, airspeed: f64) -> f64 {
        throttle * (self.static_thrust + self.thrust_per_speed * airspeed).max(0.0)
    }
}

/// Which moment equation to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InertiaModel {
    /// The full equations of a body with moving parts ([`MassState::accelerations`](crate::body::MassState::accelerations)).
    #[default]
    MovingParts,
    /// Henry & Pines's $I\dot\omega + \dot I\omega + \omega\times I\omega$ about a fixed centre of gravity.
    Plain,
}

/// A six-degree-of-freedom aircraft.
#[derive(Debug, Clone)]
pub struct Aircraft<A> {
    /// Its parts, about the body-axis origin (body axes: x forward, y right, z down).
    pub body: Body,
    /// Its aerodynamics, with moments about the centre of gravity.
    pub aero: A,
    /// Its propulsion.
    pub propulsion: Propulsion,
    /// Its morph schedules.
    pub morphing: Morphing,
    /// Gravity, m/s².
    pub gravity: f64,
    /// The moment equation.
    pub inertia_model: InertiaModel,
}

/// Quantities derived from a state, for outputs and trims.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Thrust, N.
    pub thrust: f64,
    /// Morph state.
    pub morph: MorphState,
}

/// Direction cosines from NED to body axes for 3-2-1 Euler angles.
pub fn ned_to_body(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    direction_cosines(phi.sin_cos(), theta.sin_cos(), psi.sin_cos())
}

/// [`ned_to_body`] from the angles' sines and cosines.
#[inline]
fn direction_cosines((sp, cp): (f64, f64), (st, ct): (f64, f64), (ss, cs): (f64, f64)) -> Matrix3<f64> {
    Matrix3::new(
        ct * cs,
        ct * ss,
        -st,
        sp * st * cs - cp * ss,
        sp * st * ss + cp * cs,
        sp * ct,
        cp * st * cs + sp * ss,
        cp * st * ss - sp * cs,
        cp * ct,
    )
}

impl<A: AeroModel> Aircraft<A> {
    /// Airspeed, flow angles, altitude and thrust at a state.
    pub fn flight(&self, t: f64, x: &State, controls: &Controls) -> Result<Flight> {
        let (airspeed, alpha, beta) = flow_angles(&Vector3::new(x[0], x[1], x[2]))?;
        Ok(Flight {
            airspeed,
            alpha,
            beta,
            altitude: -x[11],
            thrust: self.propulsion.thrust(controls.throttle, airspeed),
            morph: self.morphing.at(t),
        })
    }

    /// Body-axis accelerations $(\dot{\mathbf v}_O, \dot{\boldsymbol\omega})$ for a velocity, body
    /// rates and attitude (the gravity direction in body axes) at time `t` and altitude `h`.
    pub fn accelerations(
        &self,
        t: f64,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        gravity_body: &Vector3<f64>,
        h: f64,
        controls: &Controls,
    ) -> Result<(Vector3<f64>, Vector3<f64>)> {
        let mass = self.body.mass_state(t);
        let morph = self.morphing.at(t);
        let density = isa(h)?.density;
        let cg = mass.cg();
        // Air velocity at the centre of gravity (no wind).
        let air = v + w.cross(&cg);
        let input = AeroInput { time: t, ..AeroInput::from_velocity(&air, *w, density, *controls, morph)? };
        let aero = self.aero.loads(&input)?;
        let thrust = Vector3::new(self.propulsion.thrust(controls.throttle, input.airspeed), 0.0, 0.0);
        let weight = gravity_body * (mass.mass * self.gravity);
        let force = aero.force + thrust + weight;
        let moment = aero.moment + cg.cross(&force);
        match self.inertia_model {
            InertiaModel::MovingParts => mass.accelerations(v, w, &force, &moment),
            InertiaModel::Plain => mass.plain_accelerations(v, w, &force, &moment),
        }
    }

    /// $\dot{\mathbf x}$ for the Euler-angle state.
    pub fn derivative(&self, t: f64, x: &State, controls: &Controls) -> Result<State> {
        let v = Vector3::new(x[0], x[1], x[2]);
        let w = Vector3::new(x[3], x[4], x[5]);
        let (phi, theta) = (x[6].sin_cos(), x[7].sin_cos());
        let c = direction_cosines(phi, theta, x[8].sin_cos());
        let (vdot, wdot) = self.accelerations(t, &v, &w, &(c * Vector3::z()), -x[11], controls)?;
        let (sp, cp) = phi;
        let (tt, ct) = (theta.0 / theta.1, theta.1);
        let euler = Vector3::new(w.x + (w.y * sp + w.z * cp) * tt, w.y * cp - w.z * sp, (w.y * sp + w.z * cp) / ct);
        let position = c.transpose() * v;
        let mut dx = State::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&vdot);
        dx.fixed_rows_mut::<3>(3).copy_from(&wdot);
        dx.fixed_rows_mut::<3>(6).copy_from(&euler);
        dx.fixed_rows_mut::<3>(9).copy_from(&position);
        Ok(dx)
    }

    /// $\dot{\mathbf x}$ for the quaternion state (the quaternion is renormalised on read;
    /// $\dot{\mathbf q} = \tfrac12\\,\mathbf q\otimes(0, \boldsymbol\omega)$).
    pub fn quaternion_derivative(&self, t: f64, x: &QuaternionState, controls: &Controls) -> Result<QuaternionState> {
        let v = Vector3::new(x[0], x[1], x[2]);
        let w = Vector3::new(x[3], x[4], x[5]);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(x[6], x[7], x[8], x[9]));
        // q turns body vectors into NED ones.
        let c = q.to_rotation_matrix().matrix().transpose();
        let (vdot, wdot) = self.accelerations(t, &v, &w, &(c * Vector3::z()), -x[12], controls)?;
        let mut dx = QuaternionState::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&vdot);
        dx.fixed_rows_mut::<3>(3).copy_from(&wdot);
        dx.fixed_rows_mut::<4>(6).copy_from(&quaternion_rate(&q, &w));
        dx.fixed_rows_mut::<3>(10).copy_from(&(q * v));
        Ok(dx)
    }
}

/// $\dot{\mathbf q} = \tfrac12\\,\mathbf q\otimes(0, \boldsymbol\omega)$ for an attitude `q` (body to
/// NED) and body rates `w`, as $(\dot q_0, \dot q_1, \dot q_2, \dot q_3)$, scalar first.
pub fn quaternion_rate(q: &UnitQuaternion<f64>, w: &Vector3<f64>) -> Vector4<f64> {
    let r = q.quaternion() * Quaternion::new(0.0, w.x, w.y, w.z) * 0.5;
    Vector4::new(r.w, r.i, r.j, r.k)
}

/// The quaternion state equivalent to an Euler-angle state.
pub fn to_quaternion_state(x: &State) -> QuaternionState {
    let q = UnitQuaternion::from_euler_angles(x[6], x[7], x[8]);
    let mut out = QuaternionState::zeros();
    out.fixed_rows_mut::<6>(0).copy_from(&x.fixed_rows::<6>(0));
    out[6] = q.w;
    out[7] = q.i;
    out[8] = q.j;
    out[9] = q.k;
    out.fixed_rows_mut::<3>(10).copy_from(&x.fixed_rows::<3>(9));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn direction_cosines_match_the_rotation() {
        let (phi, theta, psi) = (0.3, -0.2, 1.1);
        let expected = nalgebra::Rotation3::from_euler_angles(phi, theta, psi).matrix().transpose();
        assert_relative_eq!(ned_to_body(phi, theta, psi), expected, epsilon = 1e-15);
    }
}
