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
}
