//! AVL's run cases solved on the vortex lattice, as AVL's `OPER` then `X` solves them: each of the
//! variables α, β, $p'b/2V$, $qc/2V$, $r'b/2V$ and every control is driven to its constraint (its
//! own value, or a lift, side-force or moment coefficient), by Newton's method with the lattice's
//! derivatives and its exact solve at each iterate.

use crate::avl_model::avl_model;
use crate::error::{PanelError, Result};
use crate::flow::{stability_to_body, FlowCondition};
use crate::loads::{Coefficients, StabilityDerivatives};
use crate::vortex_lattice::{VlmSolution, VortexLattice};
use morph_geometry::{AvlGeometry, Constraint, Reference, RunCase};
use nalgebra::{DMatrix, DVector, Vector3};

/// A run case's converged state and its solution.
#[derive(Debug, Clone)]
pub struct RunSolution {
    /// The flow of the converged state (body rates; controls by name, rad).
    pub flow: FlowCondition,
    /// The stability-axis rates $p'b/2V$, $qc/2V$, $r'b/2V$.
    pub rates: [f64; 3],
    /// The solution there.
    pub solution: VlmSolution,
    /// Its derivatives.
    pub derivatives: StabilityDerivatives,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// The most Newton iterations before a case counts as having no solution.
const MOST_ITERATIONS: usize = 40;

/// Solves `case` for the AVL geometry `geometry`: its model ([`avl_model`]) at the case's Mach, about
/// the case's centre of gravity (`X_cg`, `Y_cg`, `Z_cg`, the file's lengths) where it gives one —
/// AVL takes the moments of a run case about it — else the file's reference point.
pub fn solve_avl_run_case(geometry: &AvlGeometry, case: &RunCase) -> Result<RunSolution> {
    let p = geometry.reference.point;
    let point = Vector3::new(
        case.parameter("X_cg").unwrap_or(p.x),
        case.parameter("Y_cg").unwrap_or(p.y),
        case.parameter("Z_cg").unwrap_or(p.z),
    );
    let reference = Reference { point, ..geometry.reference };
    let model = avl_model(geometry, reference, case.parameter("Mach").unwrap_or(geometry.mach))?;
    solve_run_case(&model, case)
}

/// Solves `case` on `model` at airspeed 1 (coefficients do not depend on it), its moments about
/// the model's reference point: every variable of the lattice (α, β, the three rates, each
/// control) held to its constraint, a variable the case does not name held at zero. An error for
/// a constraint on a control the lattice lacks, a singular set of constraints, or no convergence.
pub fn solve_run_case(model: &VortexLattice, case: &RunCase) -> Result<RunSolution> {
    let controls: Vec<String> = model.lattice().controls.iter().map(|c| c.name.clone()).collect();
    let mut names: Vec<String> = ["alpha", "beta", "pb/2V", "qc/2V", "rb/2V"].map(String::from).to_vec();
    names.extend(controls.iter().cloned());
    let index = |c: &Constraint| -> Result<Option<usize>> {
        Ok(match c {
            Constraint::Alpha => Some(0),
            Constraint::Beta => Some(1),
            Constraint::RollRate => Some(2),
            Constraint::PitchRate => Some(3),
            Constraint::YawRate => Some(4),
            Constraint::Control(n) => {
                Some(5 + controls.iter().position(|c| c == n).ok_or_else(|| PanelError::UnknownControl(n.clone()))?)
            }
            _ => None,
        })
    };
    // Each variable's constraint: the case's, or its own value held at zero.
    let mut constraints = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let given = case.constraints.iter().find(|(v, _, _)| v == name);
        constraints.push(match given {
            Some((_, c, v)) => (c.clone(), *v, index(c)?),
            None => (Constraint::Control(String::new()), 0.0, Some(k)),
        });
    }
    if let Some((v, _, _)) = case.constraints.iter().find(|(v, _, _)| !names.contains(v)) {
        return Err(PanelError::UnknownControl(v.clone()));
    }
    let reference = model.reference();
    let flow_of = |x: &DVector<f64>| {
        let stability =
            Vector3::new(2.0 * x[2] / reference.span, 2.0 * x[3] / reference.chord, 2.0 * x[4] / reference.span);
        let mut flow =
            FlowCondition { beta: x[1], rates: stability_to_body(x[0], stability), ..FlowCondition::new(1.0, x[0]) };
        for (k, name) in controls.iter().enumerate() {
            flow.controls.insert(name.clone(), x[5 + k]);
        }
        flow
    };
    let n = names.len();
    let mut x = DVector::<f64>::zeros(n);
    for iteration in 0..=MOST_ITERATIONS {
        let flow = flow_of(&x);
        let (solution, d) = model.derivatives(&flow)?;
        let c = solution.total.coefficients;
        let mut residual = DVector::<f64>::zeros(n);
        let mut jacobian = DMatrix::<f64>::zeros(n, n);
        for (row, (constraint, value, variable)) in constraints.iter().enumerate() {
            if let Some(k) = variable {
                residual[row] = x[*k] - value;
                jacobian[(row, *k)] = 1.0;
                continue;
            }
            let pick = |c: &Coefficients| match constraint {
                Constraint::Lift => c.lift,
                Constraint::Side => c.side,
                Constraint::Roll => c.roll,
                Constraint::Pitch => c.pitch,
                _ => c.yaw,
            };
            residual[row] = pick(&c) - value;
            let columns = [&d.alpha, &d.beta, &d.roll_rate, &d.pitch_rate, &d.yaw_rate];
            for (k, column) in columns.into_iter().enumerate() {
                jacobian[(row, k)] = pick(column);
            }
            for (k, (_, column)) in d.controls.iter().enumerate() {
                jacobian[(row, 5 + k)] = pick(column);
            }
        }
        if residual.amax() < 1e-10 {
            return Ok(RunSolution {
                rates: [x[2], x[3], x[4]],
                flow,
                solution,
                derivatives: d,
                iterations: iteration,
            });
        }
        let step = jacobian.lu().solve(&-residual).ok_or(PanelError::Singular { pivot: 0.0 })?;
        // The angles move by at most 0.2 rad a step, so a poor first guess does not fly off.
        let largest = step.rows(0, 2).amax();
        x += if largest > 0.2 { step * (0.2 / largest) } else { step };
        if x.iter().any(|v| !v.is_finite()) {
            return Err(PanelError::NonFinite("the run case's iterate"));
        }
    }
    Err(PanelError::NoRunSolution { case: case.number, name: case.name.clone(), steps: MOST_ITERATIONS })
}
