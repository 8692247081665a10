//! The morph state: the values of an aircraft's morph parameters (as many as it has, up to
//! [`MAX_PARAMETERS`]), and the schedules that move them in time.
//!
//! The parameters are positional: parameter `k` is the `k`-th axis of the aircraft's coefficient
//! tables ([`crate::table::CoefficientTables::axes`]) and the `k`-th schedule of its [`Morphing`].
//! Both types are `Copy` and hold their values inline, so reading them on the evaluation path
//! allocates nothing.

use crate::error::{DynamicsError, Result};
use crate::schedule::{Sample, Schedule};

/// The most morph parameters one state holds.
pub const MAX_PARAMETERS: usize = 8;

/// The values of the morph parameters at one instant, in the order of the aircraft's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MorphState {
    values: [f64; MAX_PARAMETERS],
    len: usize,
}

impl MorphState {
    /// A state from its values; an error for more than [`MAX_PARAMETERS`].
    pub fn new(values: &[f64]) -> Result<Self> {
        if values.len() > MAX_PARAMETERS {
            return Err(too_many(values.len()));
        }
        let mut state = Self { values: [0.0; MAX_PARAMETERS], len: values.len() };
        state.values[..values.len()].copy_from_slice(values);
        Ok(state)
    }

    /// The values.
    #[inline]
    pub fn values(&self) -> &[f64] {
        &self.values[..self.len]
    }

    /// The number of parameters.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the state has no parameters (a rigid aircraft).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The value of parameter `k`.
    #[inline]
    pub fn get(&self, k: usize) -> Option<f64> {
        self.values().get(k).copied()
    }

    /// The same state with parameter `k` set to `value`; an error when there is no parameter `k`.
    pub fn with(mut self, k: usize, value: f64) -> Result<Self> {
        *self.values[..self.len].get_mut(k).ok_or_else(|| no_parameter(k, self.len))? = value;
        Ok(self)
    }
}

impl<const N: usize> From<[f64; N]> for MorphState {
    /// A state from an array of at most [`MAX_PARAMETERS`] values (a longer one does not compile).
    fn from(values: [f64; N]) -> Self {
        const { assert!(N <= MAX_PARAMETERS, "a morph state holds at most MAX_PARAMETERS values") };
        let mut state = Self { values: [0.0; MAX_PARAMETERS], len: N };
        state.values[..N].copy_from_slice(&values);
        state
    }
}

impl std::ops::Index<usize> for MorphState {
    type Output = f64;

    /// Parameter `k` (panics past the last one, as a slice does; [`MorphState::get`] does not).
    #[inline]
    fn index(&self, k: usize) -> &f64 {
        &self.values()[k]
    }
}

/// One schedule per morph parameter, in the order of the aircraft's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Morphing {
    schedules: [Schedule; MAX_PARAMETERS],
    len: usize,
}

impl Morphing {
    /// Schedules for the parameters in order; an error for more than [`MAX_PARAMETERS`].
    pub fn new(schedules: &[Schedule]) -> Result<Self> {
        if schedules.len() > MAX_PARAMETERS {
            return Err(too_many(schedules.len()));
        }
        let mut out = Self { schedules: [Schedule::STILL; MAX_PARAMETERS], len: schedules.len() };
        out.schedules[..schedules.len()].copy_from_slice(schedules);
        Ok(out)
    }

    /// Every parameter held at the value of `state`.
    pub fn fixed(state: MorphState) -> Result<Self> {
        let mut out = Self::new(&[])?;
        for &v in state.values() {
            out.schedules[out.len] = Schedule::constant(v)?;
            out.len += 1;
        }
        Ok(out)
    }

    /// The schedules.
    #[inline]
    pub fn schedules(&self) -> &[Schedule] {
        &self.schedules[..self.len]
    }

    /// The schedule of parameter `k`.
    #[inline]
    pub fn schedule(&self, k: usize) -> Option<Schedule> {
        self.schedules().get(k).copied()
    }

    /// The same with the schedule of parameter `k` replaced; an error when there is no parameter `k`.
    pub fn with(mut self, k: usize, schedule: Schedule) -> Result<Self> {
        *self.schedules[..self.len].get_mut(k).ok_or_else(|| no_parameter(k, self.len))? = schedule;
        Ok(self)
    }

    /// The number of parameters.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no parameters.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The morph state at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> MorphState {
        let mut state = MorphState { values: [0.0; MAX_PARAMETERS], len: self.len };
        for (v, s) in state.values.iter_mut().zip(self.schedules()) {
            *v = s.at(t).value;
        }
        state
    }

    /// Every parameter's rate of change at time `t`, per second, as a state of the same parameters.
    #[inline]
    pub fn rates_at(&self, t: f64) -> MorphState {
        let mut state = MorphState { values: [0.0; MAX_PARAMETERS], len: self.len };
        for (v, s) in state.values.iter_mut().zip(self.schedules()) {
            *v = s.at(t).rate;
        }
        state
    }

    /// Value, rate and acceleration of parameter `k` at time `t`.
    #[inline]
    pub fn sample(&self, k: usize, t: f64) -> Option<Sample> {
        self.schedules().get(k).map(|s| s.at(t))
    }
}

impl<const N: usize> From<[Schedule; N]> for Morphing {
    /// Schedules from an array of at most [`MAX_PARAMETERS`] (a longer one does not compile).
    fn from(schedules: [Schedule; N]) -> Self {
        const { assert!(N <= MAX_PARAMETERS, "a morphing holds at most MAX_PARAMETERS schedules") };
        let still = schedules.first().copied().unwrap_or(Schedule::STILL);
        let mut out = Self { schedules: [still; MAX_PARAMETERS], len: N };
        out.schedules[..N].copy_from_slice(&schedules);
        out
    }
}

fn too_many(count: usize) -> DynamicsError {
    DynamicsError::OutOfRange {
        name: "number of morph parameters",
        value: count as f64,
        valid: "at most MAX_PARAMETERS (8)",
    }
}

fn no_parameter(k: usize, len: usize) -> DynamicsError {
    DynamicsError::OutOfRange { name: "morph parameter index", value: k as f64, valid: valid_index(len) }
}

/// The valid range of an index into `len` parameters, as a static description.
fn valid_index(len: usize) -> &'static str {
    const RANGES: [&str; MAX_PARAMETERS + 1] =
        ["none (no parameters)", "0", "0 to 1", "0 to 2", "0 to 3", "0 to 4", "0 to 5", "0 to 6", "0 to 7"];
    RANGES[len.min(MAX_PARAMETERS)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn states_hold_their_values_and_refuse_too_many() {
        let s = MorphState::from([0.1, 0.5, -2.0]);
        assert_eq!(s.values(), &[0.1, 0.5, -2.0]);
        assert_eq!(s.len(), 3);
        assert_eq!(s.get(3), None);
        assert!(s.with(3, 1.0).is_err());
        assert_eq!(s.with(1, 0.7).unwrap().values(), &[0.1, 0.7, -2.0]);
        assert!(MorphState::new(&[0.0; 9]).is_err());
        assert_eq!(MorphState::new(&[1.0, 2.0]).unwrap(), MorphState::from([1.0, 2.0]));
    }

    #[test]
    fn morphing_follows_each_schedule() {
        let m =
            Morphing::new(&[Schedule::constant(0.3).unwrap(), Schedule::ramp(0.0, 1.0, 1.0, 3.0).unwrap()]).unwrap();
        assert_eq!(m.at(2.0).values(), &[0.3, 0.5]);
        assert_eq!(m.sample(1, 2.0).map(|s| s.rate), Some(0.5));
        assert_eq!(Morphing::fixed(MorphState::from([0.2, 0.4])).unwrap().at(7.0).values(), &[0.2, 0.4]);
        assert!(m.with(2, Schedule::constant(0.0).unwrap()).is_err());
    }
}
