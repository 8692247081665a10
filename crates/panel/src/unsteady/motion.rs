//! How the surfaces move: the [`Motion`] trait and the rigid pitch-and-plunge motion.

use super::grid::SurfaceGrid;
use crate::error::{PanelError, Result};
use nalgebra::{Rotation3, Vector3};

/// A surface's corner positions and velocities at one instant, in the air-frame axes.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceState {
    /// The corner positions.
    pub grid: SurfaceGrid,
    /// The velocity of each corner, m/s, in the same order.
    pub velocities: Vec<Vector3<f64>>,
}

/// The motion of the lifting surfaces in a frame through which the air streams at the airspeed
/// along +x (geometry axes: x aft, y right, z up). Surfaces may translate, rotate and change shape;
/// their number and each one's panel counts must stay the same.
pub trait Motion {
    /// Every surface's corners and their velocities at time `t`, s.
    fn surfaces(&self, t: f64) -> Result<Vec<SurfaceState>>;

    /// The moment reference point at time `t`.
    fn reference_point(&self, t: f64) -> Vector3<f64>;

    /// Whether the surfaces stand still in this frame at every time; the solver then reuses its
    /// factorisation and the wake's influences (a prescribed wake only translates).
    fn is_stationary(&self) -> bool {
        false
    }

    /// Whether the surfaces move together as one rigid body at every time (translating and
    /// rotating, not changing shape or their places on one another): their influences on one
    /// another then never change, and the solver updates its factorisation for the wake alone.
    fn is_rigid(&self) -> bool {
        self.is_stationary()
    }
}

/// A rigid set of surfaces at angle of attack `alpha` (nose up about the y axis through the
/// pivot), optionally pitching about the pivot by $\theta(t) = A\sin\omega t$ and plunging (up) by
/// $h(t) = H\sin\omega_h t$.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidMotion {
    surfaces: Vec<SurfaceGrid>,
    alpha: f64,
    pivot: Vector3<f64>,
    reference: Vector3<f64>,
    pitch: Option<(f64, f64)>,
    plunge: Option<(f64, f64)>,
}

impl RigidMotion {
    /// The surfaces held at `alpha`, rad, about `pivot`, with the moment reference point
    /// `reference` (both given in the surfaces' own coordinates, and moving with them).
    pub fn new(surfaces: Vec<SurfaceGrid>, alpha: f64, pivot: Vector3<f64>, reference: Vector3<f64>) -> Result<Self> {
        if surfaces.is_empty() {
            return Err(PanelError::Empty);
        }
        check("alpha", alpha)?;
        if !pivot.iter().chain(reference.iter()).all(|c| c.is_finite()) {
            return Err(PanelError::Grid("the pivot or the reference point is not finite"));
        }
        Ok(Self { surfaces, alpha, pivot, reference, pitch: None, plunge: None })
    }

    /// This motion with a harmonic pitch of amplitude `amplitude`, rad (below a quarter turn), at
    /// `omega`, rad/s.
    pub fn with_pitch(self, amplitude: f64, omega: f64) -> Result<Self> {
        check("pitch amplitude", amplitude)?;
        if amplitude.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(PanelError::Flow { name: "pitch amplitude", value: amplitude, valid: "below a quarter turn" });
        }
        check("pitch frequency", omega)?;
        Ok(Self { pitch: Some((amplitude, omega)), ..self })
    }

    /// This motion with a harmonic plunge (positive up) of amplitude `amplitude`, m, at `omega`,
    /// rad/s.
    pub fn with_plunge(self, amplitude: f64, omega: f64) -> Result<Self> {
        check("plunge amplitude", amplitude)?;
        check("plunge frequency", omega)?;
        Ok(Self { plunge: Some((amplitude, omega)), ..self })
    }

    /// The pitch angle above `alpha` and its rate at `t`.
    pub fn pitch(&self, t: f64) -> (f64, f64) {
        self.pitch.map_or((0.0, 0.0), |(a, w)| (a * (w * t).sin(), a * w * (w * t).cos()))
    }

    /// The plunge height and its rate at `t`.
    pub fn plunge(&self, t: f64) -> (f64, f64) {
        self.plunge.map_or((0.0, 0.0), |(h, w)| (h * (w * t).sin(), h * w * (w * t).cos()))
    }

    fn place(&self, p: &Vector3<f64>, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (theta, theta_rate) = self.pitch(t);
        let (h, h_rate) = self.plunge(t);
        let arm = Rotation3::from_axis_angle(&Vector3::y_axis(), self.alpha + theta) * (p - self.pivot);
        let lift = Vector3::new(0.0, 0.0, h);
        let velocity = Vector3::new(0.0, theta_rate, 0.0).cross(&arm) + Vector3::new(0.0, 0.0, h_rate);
        (self.pivot + arm + lift, velocity)
    }
}

fn check(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PanelError::Flow { name, value, valid: "finite" })
    }
}

impl Motion for RigidMotion {
    fn surfaces(&self, t: f64) -> Result<Vec<SurfaceState>> {
        self.surfaces
            .iter()
            .map(|grid| {
                let (points, velocities) = grid.points().iter().map(|p| self.place(p, t)).unzip();
                Ok(SurfaceState { grid: grid.with_points(points)?, velocities })
            })
            .collect()
    }

    fn reference_point(&self, t: f64) -> Vector3<f64> {
        self.place(&self.reference, t).0
    }

    fn is_stationary(&self) -> bool {
        self.pitch.is_none() && self.plunge.is_none()
    }

    fn is_rigid(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nose_up_pitch_raises_the_leading_edge_and_moves_it_up() {
        let grid = SurfaceGrid::rectangular(2.0, 1.0, 1, 1).unwrap();
        let pivot = Vector3::new(0.5, 0.0, 0.0);
        let motion = RigidMotion::new(vec![grid], 0.1, pivot, pivot).unwrap().with_pitch(0.05, 2.0).unwrap();
        let state = &motion.surfaces(0.0).unwrap()[0];
        let leading = state.grid.point(0, 0);
        assert!((leading.z - 0.5 * 0.1f64.sin()).abs() < 1e-12);
        // θ' = 0.1 rad/s at t = 0: the leading edge, 0.5 m ahead of the pivot, rises at 0.05 m/s.
        assert!((state.velocities[0].z - 0.5 * 0.1 * 0.1f64.cos()).abs() < 1e-12);
        assert!(!motion.is_stationary());
    }
}
