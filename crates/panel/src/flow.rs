//! Flow conditions and the axes they are given in.
//!
//! Geometry is in AVL's axes (x aft, y right, z up). Flight-mechanics quantities are in body axes
//! (x forward, y right, z down): the body rates $p, q, r$, and the moments $C_l, C_m, C_n$. A vector
//! changes between the two by negating its x and z components ([`morph_geometry::axes`]). The freestream seen by the
//! aircraft, in geometry axes, is $V(\cos\alpha\cos\beta,\\,-\sin\beta,\\,\sin\alpha\cos\beta)$, and the
//! onset flow at a point $\mathbf r$ adds $-\boldsymbol\Omega\times(\mathbf r - \mathbf r_\text{ref})$
//! for the body's rotation $\boldsymbol\Omega$ about the **reference point**.

use crate::error::{PanelError, Result};
use morph_geometry::axes::flip;
use morph_geometry::ControlGroup;
use nalgebra::{Rotation3, Unit, Vector3};
use std::collections::BTreeMap;

/// Sea-level density of the International Standard Atmosphere, kg/m³.
pub const SEA_LEVEL_DENSITY: f64 = 1.225;

/// Sea-level dynamic viscosity of the International Standard Atmosphere (Sutherland's law at
/// 288.15 K), Pa·s.
pub const SEA_LEVEL_VISCOSITY: f64 = 1.7894e-5;

/// The state of the flow about the aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowCondition {
    /// True airspeed, m/s.
    pub airspeed: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad (positive with the wind from the right).
    pub beta: f64,
    /// Body rates (p, q, r) about body axes through the reference point, rad/s.
    pub rates: Vector3<f64>,
    /// Air density, kg/m³.
    pub density: f64,
    /// Air's dynamic viscosity, Pa·s: with the density, the airspeed and a strip's chord, the
    /// Reynolds number of a tabulated section polar ([`morph_geometry::StripPolar`]).
    pub viscosity: f64,
    /// Control deflections by name, rad.
    pub controls: BTreeMap<String, f64>,
}

impl Default for FlowCondition {
    fn default() -> Self {
        Self {
            airspeed: 1.0,
            alpha: 0.0,
            beta: 0.0,
            rates: Vector3::zeros(),
            density: SEA_LEVEL_DENSITY,
            viscosity: SEA_LEVEL_VISCOSITY,
            controls: BTreeMap::new(),
        }
    }
}

impl FlowCondition {
    /// A flow at `airspeed` and angle of attack `alpha`, sea-level density, nothing else.
    pub fn new(airspeed: f64, alpha: f64) -> Self {
        Self { airspeed, alpha, ..Self::default() }
    }

    /// The same flow with a control deflected.
    pub fn with_control(mut self, name: &str, deflection: f64) -> Self {
        self.controls.insert(name.to_string(), deflection);
        self
    }

    /// Checks every value is finite and the airspeed and density positive.
    pub fn validate(&self) -> Result<()> {
        let check = |name, value: f64, positive: bool| {
            if value.is_finite() && (!positive || value > 0.0) {
                Ok(())
            } else {
                Err(PanelError::Flow { name, value, valid: if positive { "finite and > 0" } else { "finite" } })
            }
        };
        check("airspeed", self.airspeed, true)?;
        check("density", self.density, true)?;
        check("viscosity", self.viscosity, true)?;
        check("alpha", self.alpha, false)?;
        check("beta", self.beta, false)?;
        for r in self.rates.iter() {
            check("body rate", *r, false)?;
        }
        for d in self.controls.values() {
            check("control deflection", *d, false)?;
        }
        Ok(())
    }

    /// Dynamic pressure $\tfrac12\rho V^2$, Pa.
    pub fn dynamic_pressure(&self) -> f64 {
        0.5 * self.density * self.airspeed * self.airspeed
    }

    /// The freestream velocity in geometry axes, m/s.
    pub fn freestream(&self) -> Vector3<f64> {
        self.airspeed * wind_direction(self.alpha, self.beta)
    }

    /// The body's rotation vector in geometry axes, rad/s.
    pub fn rotation(&self) -> Vector3<f64> {
        flip(self.rates)
    }

    /// Onset velocity at `point` (geometry axes), for rotation about `reference`.
    pub fn onset(&self, point: &Vector3<f64>, reference: &Vector3<f64>) -> Vector3<f64> {
        self.freestream() - self.rotation().cross(&(point - reference))
    }
}

/// Unit vector along the freestream in geometry axes (the drag direction).
pub fn wind_direction(alpha: f64, beta: f64) -> Vector3<f64> {
    Vector3::new(alpha.cos() * beta.cos(), -beta.sin(), alpha.sin() * beta.cos())
}

/// Unit lift direction in geometry axes: normal to the freestream in the body's x–z plane.
pub fn lift_direction(alpha: f64) -> Vector3<f64> {
    Vector3::new(-alpha.sin(), 0.0, alpha.cos())
}

/// Body rates (p, q, r) produced by unit stability-axis rates: the stability axes are the body
/// axes turned by α about y, so $\boldsymbol\omega_b = (p_s\cos\alpha - r_s\sin\alpha,\ q_s,\ p_s\sin\alpha + r_s\cos\alpha)$.
pub fn stability_to_body(alpha: f64, stability_rates: Vector3<f64>) -> Vector3<f64> {
    let (s, c) = alpha.sin_cos();
    let [p, q, r] = [stability_rates.x, stability_rates.y, stability_rates.z];
    Vector3::new(p * c - r * s, q, p * s + r * c)
}

/// A body-axis vector in stability axes (the inverse rotation of [`stability_to_body`]).
pub fn body_to_stability(alpha: f64, v: Vector3<f64>) -> Vector3<f64> {
    let (s, c) = alpha.sin_cos();
    Vector3::new(v.x * c + v.z * s, v.y, -v.x * s + v.z * c)
}

/// The normals the tangency condition sees under the flow's control deflections: each control's
/// panels turned about its hinge axis $\mathbf h$ by gain · δ (AVL's model of a deflected surface:
/// the geometry stays, the boundary condition turns), exactly, or with `linear` to first order
/// as AVL turns them, $\mathbf n + g\delta\,\mathbf h\times\mathbf n$ (its `ENC_D`: the answer linear in δ;
/// at 13° of elevator the two differ by 1 % in the surface's effect). An error for a deflection
/// of a control `groups` lacks.
pub fn deflected_normals(
    normals: impl Iterator<Item = Vector3<f64>>,
    groups: &[ControlGroup],
    flow: &FlowCondition,
    linear: bool,
) -> Result<Vec<Vector3<f64>>> {
    if let Some(name) = flow.controls.keys().find(|name| !groups.iter().any(|g| &g.name == *name)) {
        return Err(PanelError::UnknownControl(name.clone()));
    }
    let mut normals: Vec<Vector3<f64>> = normals.collect();
    for group in groups {
        let delta = flow.controls.get(&group.name).copied().unwrap_or(0.0);
        if delta != 0.0 {
            for c in &group.panels {
                let axis = Unit::new_normalize(c.axis);
                let n = normals[c.panel];
                normals[c.panel] = if linear {
                    n + c.gain * delta * axis.cross(&n)
                } else {
                    Rotation3::from_axis_angle(&axis, c.gain * delta) * n
                };
            }
        }
    }
    Ok(normals)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn pitch_rate_raises_the_tail_angle_of_attack() {
        let flow = FlowCondition { rates: Vector3::new(0.0, 1.0, 0.0), ..FlowCondition::new(10.0, 0.0) };
        let tail = flow.onset(&Vector3::new(2.0, 0.0, 0.0), &Vector3::zeros());
        assert_relative_eq!(tail.z, 2.0);
        let roll = FlowCondition { rates: Vector3::new(1.0, 0.0, 0.0), ..FlowCondition::new(10.0, 0.0) };
        // Right wing down: the right wing sees an upwash.
        assert!(roll.onset(&Vector3::new(0.0, 1.0, 0.0), &Vector3::zeros()).z > 0.0);
    }

    #[test]
    fn stability_axes_round_trip() {
        let v = Vector3::new(0.3, -0.2, 0.9);
        assert_relative_eq!(body_to_stability(0.4, stability_to_body(0.4, v)), v, epsilon = 1e-15);
        assert_relative_eq!(wind_direction(0.2, 0.1).dot(&lift_direction(0.2)), 0.0, epsilon = 1e-15);
    }

    #[test]
    fn invalid_flows_are_errors() {
        assert!(FlowCondition::new(0.0, 0.0).validate().is_err());
        assert!(FlowCondition::new(10.0, f64::NAN).validate().is_err());
        assert!(FlowCondition::new(10.0, 0.1).with_control("e", f64::INFINITY).validate().is_err());
        assert!(FlowCondition::new(10.0, 0.1).validate().is_ok());
    }
}
