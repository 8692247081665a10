//! The best shape for every flight condition: at each airspeed, the morph parameters within their
//! bounds that minimise the trimmed drag (at a given speed, the power too: $P = TV$), subject to the
//! constraints the user sets ([`Constraints`]); the schedule of the optimum against speed; the best
//! single fixed shape over a set of speeds; and a brute-force grid to check them by.
//!
//! Each shape is evaluated on the aircraft definition's table model with drag tables
//! ([`morph_dynamics_core::aero::TableAero::with_drag`]), interpolated smoothly between nodes
//! ([`morph_dynamics_core::aero::TableAero::smooth`]: with multilinear interpolation the optimum
//! is drawn onto the nodes), by a level trim ([`crate::performance::point`]). The search is
//! argmin's Nelder–Mead simplex on the parameters scaled to [0, 1] over their bounds, with an
//! exterior quadratic penalty on each violated constraint (scaled by its own tolerance) and on
//! leaving the bounds, from the best point of a coarse grid and restarted twice from its result
//! with smaller simplices. A shape that does not trim within the bounds counts as infeasible.

use crate::error::{ControlError, Result};
use crate::level::modes_about;
use crate::performance::{trimmed_point, PerformancePoint};
use crate::trim::{Trim, TrimBounds};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use morph_dynamics_core::aero::TableAero;
use morph_dynamics_core::aircraft::Aircraft;
use morph_dynamics_core::definition;
use morph_dynamics_core::morph::{MorphState, Morphing};
use morph_dynamics_core::morph_geometry::definition::AircraftDefinition;
use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Which rigid-body modes a shape may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stability {
    /// Any (the modes are not computed).
    Ignored,
    /// Every mode stable, open loop.
    Stable,
    /// Every unstable mode controllable from the elevator, throttle, aileron and rudder (the PBH
    /// test), so that the altitude and lateral holds — any state feedback — can stabilise it.
    #[default]
    Stabilisable,
}

/// The constraints on a shape at a flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Constraints {
    /// The least static margin, $-C_{m\alpha}/C_{L\alpha}$ in reference chords (`None`: any).
    pub min_static_margin: Option<f64>,
    /// The elevator's range at trim, rad.
    pub elevator: (f64, f64),
    /// The largest ratio of a strip's lift coefficient to its section's attached maximum (`None`:
    /// any): 1 keeps every section below $c_{l,max}$, $1/1.2^2$ flies 1.2 times above the stall.
    pub max_stall_ratio: Option<f64>,
    /// The modes allowed.
    pub stability: Stability,
    /// The trim's angle-of-attack range, rad.
    pub alpha: (f64, f64),
}

impl Default for Constraints {
    /// A static margin of at least 5 % of the chord, an elevator within ±15°, every section below
    /// its maximum lift, every unstable mode stabilisable, α from −10° to 14°.
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            min_static_margin: Some(0.05),
            elevator: (-15.0 * deg, 15.0 * deg),
            max_stall_ratio: Some(1.0),
            stability: Stability::Stabilisable,
            alpha: (-10.0 * deg, 14.0 * deg),
        }
    }
}

/// A shape at a flight condition, evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The parameter values.
    pub values: Vec<f64>,
    /// The trimmed point; `None` where it does not trim.
    pub point: Option<PerformancePoint>,
    /// Each constraint's violation over its tolerance (positive: violated), by name.
    pub violations: Vec<(&'static str, f64)>,
}

impl Evaluation {
    /// Whether it trims and meets every constraint (to `slack` of a tolerance).
    pub fn feasible(&self, slack: f64) -> bool {
        self.point.is_some() && self.violations.iter().all(|(_, v)| *v <= slack)
    }

    /// The constraints within `slack` tolerances of their limits (binding), by name.
    pub fn binding(&self, slack: f64) -> Vec<&'static str> {
        self.violations.iter().filter(|(_, v)| v.abs() <= slack).map(|(n, _)| *n).collect()
    }
}

/// The optimum at one airspeed.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalShape {
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// The optimum's evaluation.
    pub evaluation: Evaluation,
    /// The constraints and parameter bounds it sits on (`sweep=max`, `static_margin`, …).
    pub binding: Vec<String>,
    /// Shapes evaluated: the start grid's, the search's and the optimum's.
    pub evaluations: usize,
}

impl OptimalShape {
    /// The trimmed point (an optimum always trims).
    pub fn point(&self) -> &PerformancePoint {
        self.evaluation.point.as_ref().expect("an optimum trims")
    }
}

/// The tolerances the violations are scaled by: a static margin of 0.1 % of the chord, 0.01° of
/// elevator, 0.001 of the stall ratio, a growth rate of 10⁻⁴ /s.
const MARGIN_TOLERANCE: f64 = 1e-3;
const ELEVATOR_TOLERANCE: f64 = 1e-2 * std::f64::consts::PI / 180.0;
const STALL_TOLERANCE: f64 = 1e-3;
const GROWTH_TOLERANCE: f64 = 1e-4;

/// How far within a tolerance a constraint counts as binding, in tolerances.
pub const BINDING_SLACK: f64 = 5.0;

/// The shape problem of an aircraft definition flown on its table model with drag tables.
#[derive(Debug, Clone)]
pub struct ShapeProblem<'a> {
    definition: &'a AircraftDefinition,
    aero: &'a TableAero,
    altitude: f64,
    constraints: Constraints,
}

impl<'a> ShapeProblem<'a> {
    /// The problem of `definition` on `aero` (its database's tables with drag tables) at
    /// `altitude` under `constraints`; an error without drag tables.
    pub fn new(
        definition: &'a AircraftDefinition,
        aero: &'a TableAero,
        altitude: f64,
        constraints: Constraints,
    ) -> Result<Self> {
        if aero.drag_tables().is_none() {
            return Err(ControlError::Input("the shape problem needs drag tables (TableAero::with_drag)".into()));
        }
        Ok(Self { definition, aero, altitude, constraints })
    }

    /// The parameters' bounds.
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        self.definition.parameters.iter().map(|p| (p.min, p.max)).collect()
    }

    /// The aircraft held at shape `values` (every parameter, in order).
    pub fn aircraft(&self, values: &[f64]) -> Result<Aircraft<&'a TableAero>> {
        let morphing = Morphing::fixed(MorphState::new(values)?)?;
        Ok(definition::aircraft(self.definition, morphing, self.aero)?)
    }

    fn trim_bounds(&self) -> TrimBounds {
        // Wide elevator and throttle ranges, so that the constraints measure how far out a shape is.
        let deg = std::f64::consts::PI / 180.0;
        TrimBounds { alpha: self.constraints.alpha, elevator: (-40.0 * deg, 40.0 * deg), throttle: (0.0, 4.0) }
    }

    /// Shape `values` at `airspeed`: its trim and its constraints' violations.
    pub fn evaluate(&self, values: &[f64], airspeed: f64) -> Evaluation {
        let none = Evaluation { values: values.to_vec(), point: None, violations: Vec::new() };
        let Ok(aircraft) = self.aircraft(values) else { return none };
        let Ok((p, trim)) = trimmed_point(&aircraft, airspeed, self.altitude, &self.trim_bounds()) else { return none };
        let c = &self.constraints;
        let mut violations = vec![
            ("throttle", (p.throttle - 1.0) / 1e-3),
            ("elevator", (c.elevator.0 - p.elevator).max(p.elevator - c.elevator.1) / ELEVATOR_TOLERANCE),
        ];
        if let Some(m) = c.min_static_margin {
            violations.push(("static_margin", (m - p.static_margin) / MARGIN_TOLERANCE));
        }
        if let (Some(limit), Some(r)) = (c.max_stall_ratio, p.stall_ratio) {
            violations.push(("stall", (r - limit) / STALL_TOLERANCE));
        }
        if c.stability != Stability::Ignored {
            match self.growth(&aircraft, &trim) {
                Some(g) => violations.push(("stability", g / GROWTH_TOLERANCE)),
                None => return none,
            }
        }
        Evaluation { values: values.to_vec(), point: Some(p), violations }
    }

    /// The largest real part among the modes the stability rule weighs (every mode for
    /// [`Stability::Stable`], the uncontrollable ones for [`Stability::Stabilisable`], −1 where
    /// there are none), s⁻¹: positive is a violation. `None` where it cannot be computed.
    fn growth(&self, aircraft: &Aircraft<&TableAero>, t: &Trim) -> Option<f64> {
        let (ss, modes) = modes_about(aircraft, &t.state, &t.controls, 0.0, None).ok()?;
        // Stable: every mode counts; stabilisable: the uncontrollable ones (none: slack by 1 /s).
        let worst = modes
            .iter()
            .filter(|m| self.constraints.stability == Stability::Stable || !controllable(&ss.a, &ss.b, m.eigenvalue))
            .map(|m| m.eigenvalue.re)
            .fold(f64::NEG_INFINITY, f64::max);
        Some(if worst.is_finite() { worst } else { -1.0 })
    }

    /// The penalised cost of scaled parameters `u` at `airspeed`: the thrust over `scale` plus the
    /// penalties.
    fn cost(&self, u: &[f64], airspeed: f64, scale: f64) -> f64 {
        let (values, outside) = self.scaled(u);
        penalised(&self.evaluate(&values, airspeed), scale) + 1e3 * outside
    }

    /// The parameter values of scaled parameters `u` (0 to 1 over each bound), clamped into the
    /// bounds, and the squared distance of `u` outside them.
    fn scaled(&self, u: &[f64]) -> (Vec<f64>, f64) {
        let mut outside = 0.0;
        let values = u
            .iter()
            .zip(self.bounds())
            .map(|(&x, (lo, hi))| {
                let c = x.clamp(0.0, 1.0);
                outside += (x - c).powi(2);
                lo + c * (hi - lo)
            })
            .collect();
        (values, outside)
    }

    /// The best of a grid of `per_axis` evenly spaced values on every parameter (the whole
    /// space's brute force): the feasible shape of least thrust at `airspeed`, if any.
    pub fn brute_force(&self, airspeed: f64, per_axis: usize) -> Option<Evaluation> {
        let grid = grid_points(&self.bounds(), per_axis.max(2));
        grid.par_iter()
            .map(|v| self.evaluate(v, airspeed))
            .filter(|e| e.feasible(0.0))
            .min_by(|a, b| thrust(a).total_cmp(&thrust(b)))
    }

    /// The optimum at `airspeed`: Nelder–Mead from the best feasible point of a grid of
    /// `per_axis` values a parameter (or the least-violating one, where none is feasible).
    pub fn optimum(&self, airspeed: f64, per_axis: usize) -> Result<OptimalShape> {
        let bounds = self.bounds();
        let n = bounds.len();
        let start = grid_points(&bounds, per_axis.max(2))
            .par_iter()
            .map(|v| self.evaluate(v, airspeed))
            .filter(|e| e.point.is_some())
            .min_by(|a, b| penalised(a, 1.0).total_cmp(&penalised(b, 1.0)))
            .ok_or_else(|| ControlError::Infeasible { airspeed, violated: vec!["trim".into()] })?;
        if n == 0 {
            return Ok(OptimalShape { airspeed, binding: Vec::new(), evaluation: start, evaluations: 1 });
        }
        let scale = thrust(&start).max(1e-9);
        let u0: Vec<f64> = start.values.iter().zip(&bounds).map(|(v, (lo, hi))| (v - lo) / (hi - lo)).collect();
        let (best, searched) = nelder_mead(&|u: &[f64]| self.cost(u, airspeed, scale), u0)?;
        let values: Vec<f64> =
            best.iter().zip(&bounds).map(|(&x, &(lo, hi))| lo + x.clamp(0.0, 1.0) * (hi - lo)).collect();
        let found = self.evaluate(&values, airspeed);
        // The search may end a hair outside a constraint the start met: keep the better feasible.
        let evaluation = match (found.feasible(1.0), start.feasible(1.0)) {
            (true, true) if thrust(&start) < thrust(&found) => start,
            (true, _) => found,
            (false, true) => start,
            (false, false) => {
                let violated = start.violations.iter().filter(|(_, v)| *v > 1.0).map(|(n, _)| n.to_string()).collect();
                return Err(ControlError::Infeasible { airspeed, violated });
            }
        };
        let mut binding: Vec<String> = evaluation.binding(BINDING_SLACK).iter().map(|s| s.to_string()).collect();
        for (p, v) in self.definition.parameters.iter().zip(&evaluation.values) {
            let span = p.max - p.min;
            if (v - p.min).abs() <= 1e-3 * span {
                binding.push(format!("{}=min", p.name));
            } else if (p.max - v).abs() <= 1e-3 * span {
                binding.push(format!("{}=max", p.name));
            }
        }
        let evaluations = per_axis.max(2).pow(n as u32) + searched + 1;
        Ok(OptimalShape { airspeed, evaluation, binding, evaluations })
    }

    /// The optimum at each of `speeds`, in parallel ([`ShapeProblem::optimum`]), each speed's own
    /// result ([`ControlError::Infeasible`] where no shape flies it).
    pub fn schedule(&self, speeds: &[f64], per_axis: usize) -> Vec<Result<OptimalShape>> {
        speeds.par_iter().map(|&v| self.optimum(v, per_axis)).collect()
    }

    /// The one shape that minimises $\sum_i w_i P_i$ over `(airspeed, weight)` pairs, every
    /// constraint met at every speed: Nelder–Mead from the best of a grid of `per_axis` values a
    /// parameter. Its evaluation at each speed, in order.
    pub fn best_fixed(&self, speeds: &[(f64, f64)], per_axis: usize) -> Result<Vec<Evaluation>> {
        let bounds = self.bounds();
        let n = bounds.len();
        let total = |values: &[f64]| -> (f64, Vec<Evaluation>) {
            let e: Vec<Evaluation> = speeds.iter().map(|&(v, _)| self.evaluate(values, v)).collect();
            let cost = e.iter().zip(speeds).map(|(e, &(v, w))| w * v * penalised(e, 1.0)).sum();
            (cost, e)
        };
        let grid = grid_points(&bounds, per_axis.max(2));
        let (start, start_cost) = grid
            .par_iter()
            .map(|v| (v.clone(), total(v).0))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .ok_or_else(|| ControlError::Input("no shape to start from".into()))?;
        if n == 0 || !start_cost.is_finite() {
            return Ok(total(&start).1);
        }
        let u0: Vec<f64> = start.iter().zip(&bounds).map(|(v, (lo, hi))| (v - lo) / (hi - lo)).collect();
        let scale = start_cost.max(1e-9);
        let (best, _) = nelder_mead(
            &|u: &[f64]| {
                let (values, outside) = self.scaled(u);
                total(&values).0 / scale + 1e3 * outside
            },
            u0,
        )?;
        let values: Vec<f64> =
            best.iter().zip(&bounds).map(|(&x, &(lo, hi))| lo + x.clamp(0.0, 1.0) * (hi - lo)).collect();
        let (found, evaluations) = total(&values);
        Ok(if found <= start_cost { evaluations } else { total(&start).1 })
    }
}

/// An evaluation's thrust, N (infinite where it does not trim).
fn thrust(e: &Evaluation) -> f64 {
    e.point.map_or(f64::INFINITY, |p| p.thrust)
}

/// An evaluation's thrust over `scale` plus a quadratic penalty on each violation; a shape that
/// does not trim costs 10⁶.
fn penalised(e: &Evaluation, scale: f64) -> f64 {
    match e.point {
        None => 1e6,
        Some(p) => p.thrust / scale + 1e-2 * e.violations.iter().map(|(_, v)| v.max(0.0).powi(2)).sum::<f64>(),
    }
}

/// Every point of a grid of `per_axis` evenly spaced values on each of `bounds`, row-major.
fn grid_points(bounds: &[(f64, f64)], per_axis: usize) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for &(lo, hi) in bounds {
        out = out
            .into_iter()
            .flat_map(|p| {
                (0..per_axis).map(move |k| {
                    let mut q = p.clone();
                    q.push(lo + (hi - lo) * k as f64 / (per_axis - 1) as f64);
                    q
                })
            })
            .collect();
    }
    out
}

/// Whether the mode of eigenvalue `lambda` is controllable from `b` (the PBH test: the smallest
/// singular value of $[A - \lambda I \;\; B]$ above $10^{-9}$ of the matrix's largest).
fn controllable(a: &DMatrix<f64>, b: &DMatrix<f64>, lambda: Complex<f64>) -> bool {
    let n = a.nrows();
    let m = DMatrix::<Complex<f64>>::from_fn(n, n + b.ncols(), |i, j| {
        if j < n {
            Complex::new(a[(i, j)], 0.0) - if i == j { lambda } else { Complex::new(0.0, 0.0) }
        } else {
            Complex::new(b[(i, j - n)], 0.0)
        }
    });
    let s = m.singular_values();
    let (min, max) = s.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    min > 1e-9 * max
}

/// argmin's Nelder–Mead from `u0` on `cost`, restarted from its result with smaller simplices
/// (steps of 0.15, 0.05 and 0.015 along each axis, inward from a bound) against its stalling
/// short of a minimum: the best point and the evaluations used.
fn nelder_mead(cost: &(dyn Fn(&[f64]) -> f64 + Sync), u0: Vec<f64>) -> Result<(Vec<f64>, usize)> {
    let mut best = u0;
    let mut count = 0;
    for step in [0.15, 0.05, 0.015] {
        let simplex: Vec<Vec<f64>> = std::iter::once(best.clone())
            .chain((0..best.len()).map(|k| {
                let mut u = best.clone();
                u[k] += if u[k] > 0.5 { -step } else { step };
                u
            }))
            .collect();
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-10)
            .map_err(|e| ControlError::Input(format!("Nelder–Mead: {e}")))?;
        let problem = Counted { cost, count: AtomicUsize::new(0) };
        let result = Executor::new(problem, solver)
            .configure(|s| s.max_iters(300))
            .run()
            .map_err(|e| ControlError::Input(format!("Nelder–Mead: {e}")))?;
        count += result.problem().problem.as_ref().map_or(0, |c| c.count.load(Ordering::Relaxed));
        if let Some(b) = result.state().get_best_param() {
            best = b.clone();
        }
    }
    Ok((best, count))
}

/// A cost function for argmin, counting its evaluations.
struct Counted<'c> {
    cost: &'c (dyn Fn(&[f64]) -> f64 + Sync),
    count: AtomicUsize,
}

impl CostFunction for Counted<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        self.count.fetch_add(1, Ordering::Relaxed);
        Ok((self.cost)(u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_points_cover_the_box() {
        let g = grid_points(&[(0.0, 1.0), (10.0, 20.0)], 3);
        assert_eq!(g.len(), 9);
        assert_eq!(g[0], vec![0.0, 10.0]);
        assert_eq!(g[5], vec![0.5, 20.0]);
    }

    /// A double integrator's zero modes are controllable from its force; an input that reaches
    /// only one of two decoupled states leaves the other's mode uncontrollable.
    #[test]
    fn pbh_test() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        assert!(controllable(&a, &b, Complex::new(0.0, 0.0)));
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -2.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        assert!(!controllable(&a, &b, Complex::new(1.0, 0.0)));
        assert!(controllable(&a, &b, Complex::new(-2.0, 0.0)));
    }
}
