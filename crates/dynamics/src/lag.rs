//! Quasi-steady aerodynamics with the lag of a shape change: any model evaluated at the shape the
//! schedules gave a moment earlier.
//!
//! A wing changing shape at a finite rate carries loads that trail (or lead) the quasi-steady
//! loads of its instantaneous shape: its surfaces move through the air and its wake takes time to
//! follow. For morphs slow against the air's transit time the departure is a rate term,
//! $C(t) \approx C_\text{qs}(t) - \tau\,\dot C_\text{qs}(t) \approx C_\text{qs}(\mathbf p(t - \tau))$, with a
//! lag τ per coefficient that the unsteady lattice gives for each morph path (the `morph_rates`
//! example fits it; negative τ is a lead). [`MorphLag`] puts it back into a table model: the forces
//! from the model at the shape of $t - \tau_F$, the moments at the shape of $t - \tau_M$.

use crate::aero::{AeroInput, AeroLoads, AeroModel};
use crate::error::{finite, Result};
use crate::morph::Morphing;

/// `inner` (a model whose shape is the input's morph state, such as a table model) with its forces
/// and moments taken at the shapes the schedules `morphing` gave `force_lag` and `moment_lag`
/// seconds earlier.
///
/// ```
/// use morph_dynamics_core::aero::{AeroInput, AeroModel, Controls, TableAero};
/// use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
/// use morph_dynamics_core::lag::MorphLag;
/// use morph_dynamics_core::morph::Morphing;
/// use morph_dynamics_core::nalgebra::Vector3;
/// use morph_dynamics_core::schedule::Schedule;
/// use morph_dynamics_core::table::{Axis, CoefficientTables, Grid};
///
/// // Lift falling with sweep, swept 0.5 rad in 2 s.
/// let mut tables = CoefficientTables::new(Grid::new(vec![Axis::new("sweep", vec![0.0, 0.5])?])?);
/// tables.insert(Coefficient::of(Load::Lift, Variable::Constant), vec![0.3, 0.2])?;
/// tables.insert(Coefficient::of(Load::Lift, Variable::Alpha), vec![4.0, 4.0])?;
/// tables.insert(Coefficient::of(Load::Pitch, Variable::Alpha), vec![-0.5, -0.5])?;
/// let morphing = Morphing::from([Schedule::ramp(0.0, 0.5, 0.0, 2.0)?]);
/// let lagged = MorphLag::new(TableAero::new(tables, [1.0; 3], &[])?, morphing, -0.04, 0.06)?;
/// let mut input = AeroInput::from_velocity(
///     &Vector3::new(18.0, 0.0, 0.0), Vector3::zeros(), 1.2, Controls::default(), morphing.at(1.0))?;
/// input.time = 1.0;
/// // A lead of 0.04 s: the lift of the shape 0.04 s ahead, 0.002 lower in C_L.
/// let lift = |l: morph_dynamics_core::aero::AeroLoads| -l.force.z / (input.dynamic_pressure());
/// assert!((lift(lagged.loads(&input)?) - (0.25 - 0.002)).abs() < 1e-12);
/// # Ok::<(), morph_dynamics_core::DynamicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MorphLag<A> {
    inner: A,
    morphing: Morphing,
    force_lag: f64,
    moment_lag: f64,
}

impl<A: AeroModel> MorphLag<A> {
    /// The lagged model; an error for a lag that is not finite.
    pub fn new(inner: A, morphing: Morphing, force_lag: f64, moment_lag: f64) -> Result<Self> {
        finite("force lag", force_lag)?;
        finite("moment lag", moment_lag)?;
        Ok(Self { inner, morphing, force_lag, moment_lag })
    }

    /// The model underneath.
    pub fn inner(&self) -> &A {
        &self.inner
    }

    /// The lags of the forces and the moments, s.
    pub fn lags(&self) -> (f64, f64) {
        (self.force_lag, self.moment_lag)
    }
}

impl<A: AeroModel> AeroModel for MorphLag<A> {
    fn loads(&self, input: &AeroInput) -> Result<AeroLoads> {
        let at = |lag: f64| -> Result<AeroLoads> {
            self.inner.loads(&AeroInput { morph: self.morphing.at(input.time - lag), ..*input })
        };
        let with_force_lag = at(self.force_lag)?;
        // One evaluation when the two lags are the same.
        let moment = if self.moment_lag.to_bits() == self.force_lag.to_bits() {
            with_force_lag.moment
        } else {
            at(self.moment_lag)?.moment
        };
        let force = with_force_lag.force;
        Ok(AeroLoads { force, moment })
    }
}

/// One sample of a coefficient through a morph: the time, the morph's progress (0 at its start,
/// 1 at its end), the quasi-steady value (the frozen shape's) and the value whose lag is fitted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagSample {
    /// Time, s.
    pub time: f64,
    /// The morph's progress, 0 to 1.
    pub progress: f64,
    /// The quasi-steady coefficient of the instant's shape.
    pub quasi_steady: f64,
    /// The coefficient fitted.
    pub value: f64,
}

/// A coefficient's departure from its quasi-steady value through a morph, as a static part linear
/// in the morph's progress $f$ and a lag: $C - C_\text{qs} \approx a + b f - \tau\,\dot C_\text{qs}$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagFit {
    /// The lag τ, s (negative: a lead); [`MorphLag`] takes it.
    pub lag: f64,
    /// The static departure at the start, $a$ (a model's own offset at a still shape).
    pub static_start: f64,
    /// Its change to the end, $b$.
    pub static_change: f64,
}

impl LagFit {
    /// The static part of the departure at a progress $f$: $a + b f$.
    pub fn static_part(&self, progress: f64) -> f64 {
        self.static_start + self.static_change * progress
    }
}

/// The lag of `samples` (in time order, the first and last at still shapes): the static part from
/// the first and last samples' departures, the lag the least-squares fit of the rest against the
/// quasi-steady rate (central differences of neighbouring samples). An error for fewer than three
/// samples or times out of order; a zero lag where the quasi-steady value does not change.
pub fn fit_lag(samples: &[LagSample]) -> Result<LagFit> {
    if samples.len() < 3 || samples.windows(2).any(|w| !(w[1].time > w[0].time)) {
        return Err(crate::DynamicsError::OutOfRange {
            name: "lag samples",
            value: samples.len() as f64,
            valid: "at least three, in time order",
        });
    }
    let departure = |s: &LagSample| s.value - s.quasi_steady;
    let (a, last) = (departure(&samples[0]), departure(&samples[samples.len() - 1]));
    let b = last - a;
    let (mut num, mut den) = (0.0, 0.0);
    for w in samples.windows(3) {
        let rate = (w[2].quasi_steady - w[0].quasi_steady) / (w[2].time - w[0].time);
        num += (departure(&w[1]) - a - b * w[1].progress) * rate;
        den += rate * rate;
    }
    Ok(LagFit { lag: if den > 0.0 { -num / den } else { 0.0 }, static_start: a, static_change: b })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::{Controls, TableAero};
    use crate::coefficient::{Coefficient, Load, Variable};
    use crate::schedule::Schedule;
    use crate::table::{Axis, CoefficientTables, Grid};
    use approx::assert_relative_eq;
    use nalgebra::Vector3;

    fn table() -> TableAero {
        let grid = Grid::new(vec![Axis::new("sweep", vec![0.0, 0.5]).unwrap()]).unwrap();
        let mut tables = CoefficientTables::new(grid);
        tables.insert(Coefficient::of(Load::Lift, Variable::Constant), vec![0.3, 0.2]).unwrap();
        tables.insert(Coefficient::of(Load::Lift, Variable::Alpha), vec![4.0, 4.0]).unwrap();
        tables.insert(Coefficient::of(Load::Pitch, Variable::Constant), vec![0.0, -0.02]).unwrap();
        tables.insert(Coefficient::of(Load::Pitch, Variable::Alpha), vec![-0.5, -0.5]).unwrap();
        TableAero::new(tables, [1.0; 3], &[]).unwrap()
    }

    #[test]
    fn each_load_is_the_model_at_its_lagged_shape_and_no_lag_is_the_model() {
        let morphing = Morphing::from([Schedule::ramp(0.0, 0.5, 0.0, 2.0).unwrap()]);
        let input = |t: f64| AeroInput {
            time: t,
            ..AeroInput::from_velocity(
                &Vector3::new(18.0, 0.0, 1.0),
                Vector3::zeros(),
                1.2,
                Controls::default(),
                morphing.at(t),
            )
            .unwrap()
        };
        let plain = table();
        let lagged = MorphLag::new(table(), morphing, 0.1, -0.2).unwrap();
        let at =
            |t: f64, shape_time: f64| plain.loads(&AeroInput { morph: morphing.at(shape_time), ..input(t) }).unwrap();
        let l = lagged.loads(&input(1.0)).unwrap();
        assert_relative_eq!(l.force, at(1.0, 0.9).force, epsilon = 1e-12);
        assert_relative_eq!(l.moment, at(1.0, 1.2).moment, epsilon = 1e-12);
        // After the morph the lag changes nothing.
        assert_eq!(lagged.loads(&input(3.0)).unwrap(), plain.loads(&input(3.0)).unwrap());
        let none = MorphLag::new(table(), morphing, 0.0, 0.0).unwrap();
        assert_eq!(none.loads(&input(1.0)).unwrap(), plain.loads(&input(1.0)).unwrap());
        assert!(MorphLag::new(table(), morphing, f64::NAN, 0.0).is_err());
    }

    /// A value that is the quasi-steady one of a moment earlier, plus a static offset growing with
    /// the morph: the fit gives back the delay (to its second-order error, (τ/T)²) and the offset.
    #[test]
    fn the_fit_recovers_a_delay_and_a_static_offset() {
        let (tau, duration) = (0.03, 2.0);
        let smooth = |t: f64| {
            let f = (t / duration).clamp(0.0, 1.0);
            f * f * (3.0 - 2.0 * f)
        };
        let samples: Vec<LagSample> = (0..=400)
            .map(|k| {
                let time = -0.5 + 3.0 * f64::from(k) / 400.0;
                let progress = smooth(time);
                let quasi_steady = 0.4 - 0.1 * progress;
                let value = 0.4 - 0.1 * smooth(time - tau) + 0.002 + 0.001 * progress;
                LagSample { time, progress, quasi_steady, value }
            })
            .collect();
        let fit = fit_lag(&samples).unwrap();
        assert!((fit.lag - tau).abs() < 1e-3 * tau, "{fit:?}");
        assert!((fit.static_part(0.0) - 0.002).abs() < 1e-12 && (fit.static_change - 0.001).abs() < 1e-12, "{fit:?}");
        assert!(fit_lag(&samples[..2]).is_err());
    }
}
