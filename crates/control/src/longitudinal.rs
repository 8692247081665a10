//! The longitudinal linear model $(\Delta u, \Delta w, \Delta q, \Delta\theta, \Delta h)$ of an aircraft
//! about a trim: numerically from the full nonlinear model, and analytically from the dimensional
//! derivatives as in the thesis (its §3.3), each a check on the other.

use crate::error::{ControlError, Result};
use crate::linearize::{linearize, Options, StateSpace};
use crate::trim::Trim;
use morph_dynamics_core::aero::{AeroInput, AeroModel, Controls, TableAero};
use morph_dynamics_core::aircraft::{Aircraft, State};
use morph_dynamics_core::atmosphere::isa;
use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
use morph_dynamics_core::units::FOOT;
use nalgebra::{DMatrix, DVector, Vector3};

/// The longitudinal states.
pub const STATES: [&str; 5] = ["u", "w", "q", "theta", "h"];
/// The longitudinal inputs.
pub const INPUTS: [&str; 2] = ["elevator", "throttle"];

/// The longitudinal model about `trim` by central differences of the nonlinear six-degree-of-freedom
/// model at time `time` (lateral states held at their trim values).
pub fn linearize_longitudinal<A: AeroModel>(aircraft: &Aircraft<A>, trim: &Trim, time: f64) -> Result<StateSpace> {
    linearize_longitudinal_at(aircraft, &trim.state, &trim.controls, time)
}

/// The longitudinal model about any state and controls at time `time`, not only a trim: about a
/// point of a simulated trajectory it is the frozen-time $A(t)$, $B(t)$ of the linear time-varying
/// model, with the morph's time-varying inertia (its $\dot I$ and the parts' relative momentum)
/// in it through the nonlinear model's mass state at `time`.
pub fn linearize_longitudinal_at<A: AeroModel>(
    aircraft: &Aircraft<A>,
    state: &State,
    controls: &Controls,
    time: f64,
) -> Result<StateSpace> {
    let base = *state;
    let f = |x: &DVector<f64>, u: &DVector<f64>| -> Result<DVector<f64>> {
        let mut s: State = base;
        s[0] = x[0];
        s[2] = x[1];
        s[4] = x[2];
        s[7] = x[3];
        s[11] = -x[4];
        let c = Controls { elevator: u[0], throttle: u[1], ..*controls };
        let d = aircraft.derivative(time, &s, &c)?;
        Ok(DVector::from_vec(vec![d[0], d[2], d[4], d[7], -d[11]]))
    };
    let x0 = DVector::from_vec(vec![base[0], base[2], base[4], base[7], -base[11]]);
    let u0 = DVector::from_vec(vec![controls.elevator, controls.throttle]);
    let options = Options {
        state_scale: Some(vec![1.0, 1.0, 0.1, 0.1, 10.0]),
        input_scale: Some(vec![0.1, 0.1]),
        ..Options::default()
    };
    linearize(f, &x0, &u0, &STATES, &INPUTS, &options)
}

/// Dimensional stability derivatives (per unit mass or inertia; SI) and the trim they belong to.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DimensionalDerivatives {
    /// $X_u$, 1/s.
    pub x_u: f64,
    /// $X_w$, 1/s.
    pub x_w: f64,
    /// $X_q$, m/s.
    pub x_q: f64,
    /// $X_h$, 1/s².
    pub x_h: f64,
    /// $Z_u$, 1/s.
    pub z_u: f64,
    /// $Z_w$, 1/s.
    pub z_w: f64,
    /// $Z_{\dot w}$ (dimensionless).
    pub z_wdot: f64,
    /// $Z_q$, m/s.
    pub z_q: f64,
    /// $Z_h$, 1/s².
    pub z_h: f64,
    /// $M_u$, 1/(m·s).
    pub m_u: f64,
    /// $M_w$, 1/(m·s).
    pub m_w: f64,
    /// $M_{\dot w}$, 1/m.
    pub m_wdot: f64,
    /// $M_q$, 1/s.
    pub m_q: f64,
    /// $M_h$, 1/(m·s²).
    pub m_h: f64,
    /// Trim body velocity $u_0$, m/s.
    pub u0: f64,
    /// Trim body velocity $w_0$, m/s.
    pub w0: f64,
    /// Trim pitch angle, rad.
    pub theta0: f64,
    /// Gravity, m/s².
    pub gravity: f64,
}

impl DimensionalDerivatives {
    /// The Navion at 176 ft/s and sea level, Nelson, *Flight Stability and Automatic Control*
    /// (2nd ed.), Example 4.2, converted to SI (the book's derivatives per foot divided by
    /// [`FOOT`], its 176 ft/s and 32.2 ft/s² multiplied by it; derivatives per second unchanged). The
    /// book prints the roots −2.51 ± 2.59i (short period) and −0.017 ± 0.213i (phugoid).
    pub fn navion() -> Self {
        Self {
            x_u: -0.045,
            x_w: 0.036,
            z_u: -0.369,
            z_w: -2.02,
            m_w: -0.05 / FOOT,
            m_wdot: -0.0051 / FOOT,
            m_q: -2.05,
            u0: 176.0 * FOOT,
            gravity: 32.2 * FOOT,
            ..Self::default()
        }
    }

    /// The longitudinal A matrix for $(u, w, q, \theta, h)$:
    /// $$\dot u = X_u u + X_w w + (X_q - w_0) q - g\cos\theta_0\\,\theta + X_h h,$$
    /// $$(1 - Z_{\dot w})\dot w = Z_u u + Z_w w + (Z_q + u_0) q - g\sin\theta_0\\,\theta + Z_h h,$$
    /// $$\dot q = M_u u + M_w w + M_q q + M_h h + M_{\dot w}\dot w,\quad \dot\theta = q,\quad
    /// \dot h = \sin\theta_0\\,u - \cos\theta_0\\,w + (u_0\cos\theta_0 + w_0\sin\theta_0)\\,\theta.$$
    pub fn a_matrix(&self) -> DMatrix<f64> {
        let (s, c) = self.theta0.sin_cos();
        let g = self.gravity;
        let xrow = [self.x_u, self.x_w, self.x_q - self.w0, -g * c, self.x_h];
        let k = 1.0 / (1.0 - self.z_wdot);
        let zrow = [self.z_u * k, self.z_w * k, (self.z_q + self.u0) * k, -g * s * k, self.z_h * k];
        let mrow: Vec<f64> =
            [self.m_u, self.m_w, self.m_q, 0.0, self.m_h].iter().zip(&zrow).map(|(m, z)| m + self.m_wdot * z).collect();
        let hrow = [s, -c, 0.0, self.u0 * c + self.w0 * s, 0.0];
        let mut a = DMatrix::zeros(5, 5);
        for j in 0..5 {
            a[(0, j)] = xrow[j];
            a[(1, j)] = zrow[j];
            a[(2, j)] = mrow[j];
            a[(4, j)] = hrow[j];
        }
        a[(3, 2)] = 1.0;
        a
    }
}

/// The dimensional derivatives of an aircraft with table aerodynamics at a trim, from its
/// coefficients: with $X = T + \bar qS(C_L\sin\alpha - C_D\cos\alpha)$, $Z = -\bar qS(C_L\cos\alpha + C_D\sin\alpha)$,
/// $M = \bar qS\bar c\\,C_m$, the chain rule through $V = \sqrt{u^2 + w^2}$ and $\alpha = \operatorname{atan2}(w, u)$
/// ($\partial V/\partial u = \cos\alpha$, $\partial\alpha/\partial u = -\sin\alpha/V$, …) and the density
/// gradient of the standard atmosphere. The table has no $\dot\alpha$ derivatives, so $Z_{\dot w} = M_{\dot w} = 0$.
/// Valid with the centre of gravity at the body origin (the default aircraft's baseline).
pub fn dimensional_derivatives(
    aircraft: &Aircraft<TableAero>,
    trim: &Trim,
    time: f64,
) -> Result<DimensionalDerivatives> {
    let x = &trim.state;
    let (u0, w0, theta0, h) = (x[0], x[2], x[7], -x[11]);
    let mass = aircraft.body.mass_state(time);
    if mass.first_moment.norm() > 1e-9 * mass.mass {
        return Err(ControlError::Assumption("the analytic model needs the centre of gravity at the body origin"));
    }
    let (m, iyy) = (mass.mass, mass.inertia[(1, 1)]);
    let air = isa(h)?;
    let dh = 1.0;
    let density_gradient = (isa(h + dh)?.density - isa(h - dh)?.density) / (2.0 * dh) / air.density;
    let input = AeroInput::from_velocity(
        &Vector3::new(u0, 0.0, w0),
        Vector3::zeros(),
        air.density,
        trim.controls,
        aircraft.morphing.at(time),
    )?;
    let (v, alpha) = (input.airspeed, input.alpha);
    let aero = &aircraft.aero;
    let morph = &input.morph;
    let [area, chord, _] = aero.reference_at(morph)?;
    let t = |load, per| aero.coefficient(&Coefficient::of(load, per), morph);
    let (cl_a, cl_q, cd_a) =
        (t(Load::Lift, Variable::Alpha)?, t(Load::Lift, Variable::PitchRate)?, t(Load::Drag, Variable::Alpha)?);
    let (cm_a, cm_q) = (t(Load::Pitch, Variable::Alpha)?, t(Load::Pitch, Variable::PitchRate)?);
    let [cl, cd, _, _, cm, _] = aero.coefficients(&input)?;
    let q = input.dynamic_pressure();
    let (sa, ca) = alpha.sin_cos();
    // Body-axis aerodynamic force coefficients and their α derivatives.
    let fx = cl * sa - cd * ca;
    let fz = -(cl * ca + cd * sa);
    let fx_a = cl_a * sa + cl * ca - cd_a * ca + cd * sa;
    let fz_a = -(cl_a * ca - cl * sa + cd_a * sa + cd * ca);
    let thrust_v = trim.controls.throttle * aircraft.propulsion.thrust_per_speed;
    let rho = air.density;
    // ∂/∂V and ∂/∂α of X, Z, M.
    let (x_v, x_alpha) = (rho * v * area * fx + thrust_v, q * area * fx_a);
    let (z_v, z_alpha) = (rho * v * area * fz, q * area * fz_a);
    let (m_v, m_alpha) = (rho * v * area * chord * cm, q * area * chord * cm_a);
    let rate = chord / (2.0 * v);
    let (du_v, du_a, dw_v, dw_a) = (ca, -sa / v, sa, ca / v);
    Ok(DimensionalDerivatives {
        x_u: (x_v * du_v + x_alpha * du_a) / m,
        x_w: (x_v * dw_v + x_alpha * dw_a) / m,
        x_q: q * area * cl_q * rate * sa / m,
        x_h: density_gradient * q * area * fx / m,
        z_u: (z_v * du_v + z_alpha * du_a) / m,
        z_w: (z_v * dw_v + z_alpha * dw_a) / m,
        z_wdot: 0.0,
        z_q: -q * area * cl_q * rate * ca / m,
        z_h: density_gradient * q * area * fz / m,
        m_u: (m_v * du_v + m_alpha * du_a) / iyy,
        m_w: (m_v * dw_v + m_alpha * dw_a) / iyy,
        m_wdot: 0.0,
        m_q: q * area * chord * cm_q * rate / iyy,
        m_h: density_gradient * q * area * chord * cm / iyy,
        u0,
        w0,
        theta0,
        gravity: aircraft.gravity,
    })
}
