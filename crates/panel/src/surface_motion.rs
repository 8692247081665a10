//! The velocity of a lattice's own points while its shape changes: what a wing sweeping back or a
//! tip sliding out adds to the flow its panels see.
//!
//! A morphing surface moves through the air even when the aircraft does not: the air velocity
//! relative to a panel is the onset flow minus the panel's own velocity in the body frame. The
//! velocities come from the lattice at two nearby shapes ([`SurfaceMotion::between`]), so any
//! shape freedom of any definition gives them without a formula of its own.

use crate::error::{PanelError, Result};
use morph_geometry::Lattice;
use nalgebra::Vector3;

/// Body-frame velocities, m/s (geometry axes), of every panel's control point, force point,
/// bound-segment ends and trailing corners.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceMotion {
    control: Vec<Vector3<f64>>,
    force: Vec<Vector3<f64>>,
    bound: Vec<[Vector3<f64>; 2]>,
    trailing: Vec<[Vector3<f64>; 2]>,
}

impl SurfaceMotion {
    /// No motion: every point at rest in the body frame.
    pub fn still(lattice: &Lattice) -> Self {
        let n = lattice.len();
        Self {
            control: vec![Vector3::zeros(); n],
            force: vec![Vector3::zeros(); n],
            bound: vec![[Vector3::zeros(); 2]; n],
            trailing: vec![[Vector3::zeros(); 2]; n],
        }
    }

    /// The velocities of a lattice moving from `before` to `after` in `interval` seconds, each point
    /// its displacement over the interval (a central difference when the two shapes straddle the
    /// instant). An error when the two lattices do not have the same panels or the interval is not
    /// positive and finite.
    pub fn between(before: &Lattice, after: &Lattice, interval: f64) -> Result<Self> {
        if !(interval.is_finite() && interval > 0.0) {
            return Err(PanelError::Motion("the interval between the two shapes must be finite and positive"));
        }
        if before.len() != after.len()
            || before.strips.len() != after.strips.len()
            || before.panels.iter().zip(&after.panels).any(|(a, b)| a.strip != b.strip)
        {
            return Err(PanelError::Motion("the two shapes' lattices have different panels"));
        }
        let rate = |a: &Vector3<f64>, b: &Vector3<f64>| (b - a) / interval;
        let pairs = || before.panels.iter().zip(&after.panels);
        Ok(Self {
            control: pairs().map(|(a, b)| rate(&a.control_point, &b.control_point)).collect(),
            force: pairs().map(|(a, b)| rate(&a.force_point, &b.force_point)).collect(),
            bound: pairs().map(|(a, b)| [0, 1].map(|k| rate(&a.bound[k], &b.bound[k]))).collect(),
            trailing: pairs().map(|(a, b)| [3, 2].map(|k| rate(&a.corners[k], &b.corners[k]))).collect(),
        })
    }

    /// The motion of the lattice `lattice_at` gives for parameter values `values` changing at
    /// `rates` (per second): the two shapes a millisecond either side ([`straddle`]).
    pub fn of_shape_change(
        lattice_at: impl Fn(&[f64]) -> Result<Lattice>,
        values: &[f64],
        rates: &[f64],
    ) -> Result<Self> {
        let ([before, after], interval) = straddle(values, rates);
        Self::between(&lattice_at(&before)?, &lattice_at(&after)?, interval)
    }

    /// Number of panels.
    pub fn len(&self) -> usize {
        self.control.len()
    }

    /// True for a motion of no panels.
    pub fn is_empty(&self) -> bool {
        self.control.is_empty()
    }

    /// Velocity of panel `i`'s control point.
    pub fn control(&self, i: usize) -> Vector3<f64> {
        self.control[i]
    }

    /// Velocity of panel `i`'s force point (the middle of its bound segment).
    pub fn force(&self, i: usize) -> Vector3<f64> {
        self.force[i]
    }

    /// Velocities of panel `i`'s bound-segment ends (left, right).
    pub fn bound(&self, i: usize) -> [Vector3<f64>; 2] {
        self.bound[i]
    }

    /// Velocities of panel `i`'s trailing corners (left, right).
    pub fn trailing(&self, i: usize) -> [Vector3<f64>; 2] {
        self.trailing[i]
    }

    /// The largest speed of any point, m/s.
    pub fn largest_speed(&self) -> f64 {
        self.control
            .iter()
            .chain(&self.force)
            .chain(self.bound.iter().flatten())
            .chain(self.trailing.iter().flatten())
            .map(|v| v.norm())
            .fold(0.0, f64::max)
    }
}

/// The half interval of the central difference that gives a shape change's velocities, s: short
/// against any morph, long enough for the positions' rounding (1e-13 of a metre over a millisecond).
const HALF_INTERVAL: f64 = 1e-3;

/// The parameter values a millisecond before and after `values` changing at `rates`, and the
/// interval between them, s: the two shapes whose difference is the shape's velocity.
pub fn straddle(values: &[f64], rates: &[f64]) -> ([Vec<f64>; 2], f64) {
    let shifted = |sign: f64| values.iter().zip(rates).map(|(v, r)| v + sign * r * HALF_INTERVAL).collect();
    ([shifted(-1.0), shifted(1.0)], 2.0 * HALF_INTERVAL)
}

#[cfg(test)]
mod tests {
    use super::*;
    use morph_geometry::{LiftingSurface, MorphParameters, Spacing};

    fn lattice(span: f64) -> Lattice {
        let wing = MorphParameters::rectangular(span, 1.0, 0.0).wing("wing").unwrap();
        Lattice::new(&[LiftingSurface::new(wing, 2, 4, Spacing::Uniform)]).unwrap()
    }

    #[test]
    fn a_growing_span_moves_the_tips_outward_and_the_root_not_at_all() {
        let motion = SurfaceMotion::between(&lattice(4.0), &lattice(4.2), 0.1).unwrap();
        let l = lattice(4.0);
        for (i, p) in l.panels.iter().enumerate() {
            let v = motion.control(i);
            // Each point's spanwise speed is its share of the half-span's growth (1 m/s at the tip).
            approx::assert_relative_eq!(v.y, p.control_point.y / 2.0, epsilon = 1e-9);
            approx::assert_relative_eq!(v.x, 0.0, epsilon = 1e-9);
        }
        approx::assert_relative_eq!(motion.largest_speed(), 1.0, epsilon = 1e-9);
    }

    #[test]
    fn mismatched_lattices_and_bad_intervals_are_refused() {
        let wing = MorphParameters::rectangular(4.0, 1.0, 0.0).wing("wing").unwrap();
        let other = Lattice::new(&[LiftingSurface::new(wing, 3, 4, Spacing::Uniform)]).unwrap();
        assert!(SurfaceMotion::between(&lattice(4.0), &other, 0.1).is_err());
        assert!(SurfaceMotion::between(&lattice(4.0), &lattice(4.0), 0.0).is_err());
        assert!(SurfaceMotion::between(&lattice(4.0), &lattice(4.0), f64::NAN).is_err());
        assert!(SurfaceMotion::still(&lattice(4.0)).largest_speed().abs() < 1e-300);
    }
}
