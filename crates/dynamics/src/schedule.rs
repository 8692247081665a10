//! Morph schedules: how a morph parameter goes from one value to another between two times.
//!
//! The thesis's schedule is the linear ramp $b = b_0 + (b_f - b_0)(t - t_0)/T$; the smoother profiles
//! (cubic smoothstep, quintic, cosine) start and end with zero rate, and the quintic also with zero
//! acceleration, so the inertial terms they drive have no jumps. Every schedule gives the value,
//! the rate and the acceleration at any time.

use crate::error::{finite, DynamicsError, Result};
use std::f64::consts::PI;

/// The shape of a transition, as a function $s(\tau)$ from 0 to 1 over $\tau \in [0, 1]$.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Profile {
    /// $s = \tau$: the thesis's ramp (its rate jumps at both ends; the acceleration there is an
    /// impulse, reported as zero).
    #[default]
    Linear,
    /// $s = 3\tau^2 - 2\tau^3$: zero rate at both ends.
    Smoothstep,
    /// $s = 10\tau^3 - 15\tau^4 + 6\tau^5$: zero rate and acceleration at both ends.
    Quintic,
    /// $s = \tfrac12(1 - \cos\pi\tau)$: zero rate at both ends.
    Cosine,
}

impl Profile {
    /// $(s, ds/d\tau, d^2s/d\tau^2)$ at $\tau \in [0, 1]$.
    #[inline]
    fn shape(self, tau: f64) -> [f64; 3] {
        match self {
            Profile::Linear => [tau, 1.0, 0.0],
            Profile::Smoothstep => [tau * tau * (3.0 - 2.0 * tau), 6.0 * tau * (1.0 - tau), 6.0 - 12.0 * tau],
            Profile::Quintic => {
                let t2 = tau * tau;
                [
                    t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2),
                    30.0 * t2 * (1.0 - tau).powi(2),
                    60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau),
                ]
            }
            Profile::Cosine => {
                [0.5 * (1.0 - (PI * tau).cos()), 0.5 * PI * (PI * tau).sin(), 0.5 * PI * PI * (PI * tau).cos()]
            }
        }
    }
}

/// A value with its first two time derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// The value.
    pub value: f64,
    /// Its rate, per second.
    pub rate: f64,
    /// Its acceleration, per second squared.
    pub acceleration: f64,
}

/// The most transitions one [`Schedule`] strings together ([`Schedule::path`]).
pub const MAX_SEGMENTS: usize = 24;

/// One transition: from `from` to `to` over `duration` seconds from `start`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    from: f64,
    to: f64,
    start: f64,
    duration: f64,
    profile: Profile,
}

impl Segment {
    const STILL: Segment = Segment { from: 0.0, to: 0.0, start: 0.0, duration: 1.0, profile: Profile::Linear };

    #[inline]
    fn at(&self, t: f64) -> Sample {
        let tau = (t - self.start) / self.duration;
        let change = self.to - self.from;
        if change == 0.0 || tau <= 0.0 {
            return Sample { value: self.from, rate: 0.0, acceleration: 0.0 };
        }
        if tau >= 1.0 {
            return Sample { value: self.to, rate: 0.0, acceleration: 0.0 };
        }
        let [s, ds, dds] = self.profile.shape(tau);
        Sample {
            value: self.from + change * s,
            rate: change * ds / self.duration,
            acceleration: change * dds / self.duration.powi(2),
        }
    }
}

/// A morph parameter's course in time: constant before its first transition, moving through its
/// transitions one after another (each from where the last ended, over its own interval, with the
/// given profile), constant after the last. Most schedules are one transition
/// ([`Schedule::transition`]); a path through several values is [`Schedule::path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    segments: [Segment; MAX_SEGMENTS],
    count: usize,
}

impl Schedule {
    /// A parameter held at zero.
    pub const STILL: Schedule = Schedule { segments: [Segment::STILL; MAX_SEGMENTS], count: 1 };

    fn one(segment: Segment) -> Self {
        let mut segments = [Segment::STILL; MAX_SEGMENTS];
        segments[0] = segment;
        Self { segments, count: 1 }
    }

    /// A parameter that never moves.
    pub fn constant(value: f64) -> Result<Self> {
        let v = finite("schedule value", value)?;
        Ok(Self::one(Segment { from: v, to: v, start: 0.0, duration: 1.0, profile: Profile::Linear }))
    }

    /// A transition from `from` to `to` between `start` and `end` (s).
    pub fn transition(from: f64, to: f64, start: f64, end: f64, profile: Profile) -> Result<Self> {
        for (name, v) in
            [("schedule from", from), ("schedule to", to), ("schedule start", start), ("schedule end", end)]
        {
            finite(name, v)?;
        }
        if end <= start {
            return Err(DynamicsError::Backwards { start, end });
        }
        Ok(Self::one(Segment { from, to, start, duration: end - start, profile }))
    }

    /// The thesis's linear ramp.
    pub fn ramp(from: f64, to: f64, start: f64, end: f64) -> Result<Self> {
        Self::transition(from, to, start, end, Profile::Linear)
    }

    /// A path through `knots` (time, value), times strictly increasing: a transition with
    /// `profile` between each pair (with [`Profile::Smoothstep`] and the others that start and
    /// end at rest, the rate is continuous and zero at every knot). At least two knots and at most
    /// [`MAX_SEGMENTS`] + 1.
    pub fn path(knots: &[(f64, f64)], profile: Profile) -> Result<Self> {
        if knots.len() < 2 || knots.len() > MAX_SEGMENTS + 1 {
            return Err(DynamicsError::OutOfRange {
                name: "schedule knots",
                value: knots.len() as f64,
                valid: "2 to MAX_SEGMENTS + 1",
            });
        }
        let mut segments = [Segment::STILL; MAX_SEGMENTS];
        for (slot, pair) in segments.iter_mut().zip(knots.windows(2)) {
            let [(t0, v0), (t1, v1)] = [pair[0], pair[1]];
            *slot = Self::transition(v0, v1, t0, t1, profile)?.segments[0];
        }
        Ok(Self { segments, count: knots.len() - 1 })
    }

    /// Value, rate and acceleration at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> Sample {
        let segments = &self.segments[..self.count];
        let k = segments.partition_point(|s| s.start <= t);
        segments[k.saturating_sub(1)].at(t)
    }

    /// The schedule of $a + b\,s(t)$: the same course in time, its values scaled and offset.
    pub fn affine(mut self, offset: f64, scale: f64) -> Result<Self> {
        let (offset, scale) = (finite("schedule offset", offset)?, finite("schedule scale", scale)?);
        for s in &mut self.segments[..self.count] {
            (s.from, s.to) = (offset + scale * s.from, offset + scale * s.to);
        }
        Ok(self)
    }

    /// The final value.
    pub fn end_value(&self) -> f64 {
        self.segments[self.count - 1].to
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn ramp_matches_the_thesis_formula() {
        let s = Schedule::ramp(3.5, 4.1, 11.0, 20.0).unwrap();
        assert_relative_eq!(s.at(0.0).value, 3.5);
        assert_relative_eq!(s.at(15.5).value, 3.8, epsilon = 1e-12);
        assert_relative_eq!(s.at(15.5).rate, 0.6 / 9.0, epsilon = 1e-12);
        assert_relative_eq!(s.at(25.0).value, 4.1);
        assert!(Schedule::ramp(0.0, 1.0, 5.0, 4.0).is_err());
        assert!(Schedule::ramp(0.0, f64::NAN, 0.0, 1.0).is_err());
    }

    #[test]
    fn rates_and_accelerations_are_derivatives() {
        for profile in [Profile::Linear, Profile::Smoothstep, Profile::Quintic, Profile::Cosine] {
            let s = Schedule::transition(1.0, -2.0, 2.0, 6.0, profile).unwrap();
            let h = 1e-6;
            for t in [2.5, 3.7, 5.2] {
                assert_relative_eq!(s.at(t).rate, (s.at(t + h).value - s.at(t - h).value) / (2.0 * h), epsilon = 1e-7);
                assert_relative_eq!(
                    s.at(t).acceleration,
                    (s.at(t + h).rate - s.at(t - h).rate) / (2.0 * h),
                    epsilon = 1e-6
                );
            }
            assert_relative_eq!(s.at(6.0).value, -2.0);
        }
        let q = Schedule::transition(0.0, 1.0, 0.0, 1.0, Profile::Quintic).unwrap();
        assert_relative_eq!(q.at(1e-9).acceleration, 0.0, epsilon = 1e-6);
    }

    /// A path passes through its knots at rest, holds its ends, and is each segment's transition
    /// between them.
    #[test]
    fn a_path_through_knots() {
        let knots = [(1.0, 0.0), (3.0, 2.0), (4.0, 1.0), (6.0, 1.5)];
        let p = Schedule::path(&knots, Profile::Smoothstep).unwrap();
        for (t, v) in knots {
            assert_relative_eq!(p.at(t).value, v, epsilon = 1e-12);
            assert_relative_eq!(p.at(t).rate, 0.0, epsilon = 1e-12);
        }
        assert_relative_eq!(p.at(0.0).value, 0.0);
        assert_relative_eq!(p.at(9.0).value, 1.5);
        assert_relative_eq!(p.end_value(), 1.5);
        let middle = Schedule::transition(2.0, 1.0, 3.0, 4.0, Profile::Smoothstep).unwrap();
        assert_relative_eq!(p.at(3.3).value, middle.at(3.3).value, epsilon = 1e-12);
        assert_relative_eq!(
            p.affine(1.0, 2.0).unwrap().at(3.3).value,
            1.0 + 2.0 * middle.at(3.3).value,
            epsilon = 1e-12
        );
        assert!(Schedule::path(&[(0.0, 1.0)], Profile::Linear).is_err());
        assert!(Schedule::path(&[(0.0, 1.0), (0.0, 2.0)], Profile::Linear).is_err());
    }
}
