//! A factorised lattice's loads at any onset flow from a few solves made once ([`FlowBasis`]).

use super::{LegPiece, Onset, VortexLattice};
use crate::error::{PanelError, Result};
use crate::flow::FlowCondition;
use crate::loads::Loads;
use crate::surface_motion::SurfaceMotion;
use faer::Mat;
use nalgebra::{Matrix3, Vector3};
use std::collections::BTreeMap;
use std::sync::Arc;

/// The near-field loads of a [`VortexLattice`] as an exact function of the flow: equal to
/// [`VortexLattice::solve`]'s (or [`VortexLattice::solve_moving`]'s) total loads to rounding, for
/// every airspeed, angle, rate, density and deflection.
///
/// The strengths are linear in the onset: the freestream $\mathbf V$ and the rotation
/// $\boldsymbol\omega$ (six numbers in geometry axes) and, on a moving surface, its own velocity (a
/// seventh column of weight one). The near-field loads (Kutta–Joukowski on the bound segments with
/// the total velocity, and on the legs' parts on the surface with the onset) are bilinear in the
/// strengths and the velocities, so with $\mu = (\mathbf V, \boldsymbol\omega, 1)$ they are a
/// quadratic form, $\mathbf F = \rho\sum_{ab}\mu_a\mu_b\\,\mathbf F_{ab}$ and the same for the moment: the
/// columns solved once with their induced velocities, each flow costs 49 terms instead of a solve.
///
/// A deflection turns the normals of its panels in the tangency condition only. A flow whose
/// deflections are not the basis's adds the strengths of the change on those rows (one column
/// solved with the same factorisation) and their loads, one pass over the force points: exact,
/// and still cheaper than a solve. Bodies and section polars make the loads other than quadratic
/// in the onset; a lattice with either is solved in full at every flow.
///
/// ```
/// use morph_geometry::{Lattice, LiftingSurface, MorphParameters, Reference, Spacing};
/// use morph_panel::vortex_lattice::FlowBasis;
/// use morph_panel::{FlowCondition, VlmOptions, VortexLattice};
/// use nalgebra::Vector3;
/// use std::sync::Arc;
///
/// let wing = MorphParameters::rectangular(5.0, 1.0, 0.12).wing("wing")?;
/// let lattice = Lattice::new(&[LiftingSurface::new(wing, 6, 16, Spacing::Cosine)])?;
/// let reference = Reference { area: 5.0, chord: 1.0, span: 5.0, point: Default::default() };
/// let model = Arc::new(VortexLattice::new(lattice, reference, VlmOptions::default())?);
/// let basis = FlowBasis::new(model.clone(), &Default::default(), None)?;
/// let flow = FlowCondition { beta: 0.05, rates: Vector3::new(0.3, 0.1, -0.2), ..FlowCondition::new(30.0, 0.07) };
/// let (fast, full) = (basis.loads(&flow)?, model.solve(&flow)?.total);
/// assert!((fast.force - full.force).norm() < 1e-10 * full.force.norm());
/// assert!((fast.moment - full.moment).norm() < 1e-10 * full.moment.norm());
/// # Ok::<(), morph_panel::PanelError>(())
/// ```
#[derive(Debug)]
pub struct FlowBasis {
    model: Arc<VortexLattice>,
    deflections: BTreeMap<String, f64>,
    motion: Option<SurfaceMotion>,
    /// `None` where the loads are not quadratic in the onset (bodies, section polars).
    form: Option<Form>,
}

/// The solved columns and the loads' quadratic form.
#[derive(Debug)]
struct Form {
    /// Columns: the six unit onsets, then the surfaces' motion if they move.
    columns: usize,
    /// The normals the columns were solved with (the basis's deflections).
    normals: Vec<Vector3<f64>>,
    /// Rows holding a strip's circulation instead of tangency (AVL's NOWAKE).
    silent: Vec<bool>,
    /// Each control point's air velocity per column, `[panel * columns + column]`.
    air: Vec<Vector3<f64>>,
    /// Strengths per column, `[panel * columns + column]`.
    gamma: Vec<f64>,
    /// The force and moment (without ρ) per unit strength of a loaded panel in each column's
    /// velocity, `[panel * columns + column]` (zero on a surface whose loads do not count).
    per_strength: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// $\mathbf F_{ab}$ and the moment's, `[a * columns + b]`.
    quadratic: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl FlowBasis {
    /// Solves the columns of `model` with the control deflections `deflections` (rad, by name; a
    /// flow with others is still exact) and the surfaces' motion `motion`, if they move (then
    /// [`FlowBasis::loads`] equals [`VortexLattice::solve_moving`]'s). An error for an unknown
    /// control, a motion of another lattice or strengths that are not finite.
    pub fn new(
        model: Arc<VortexLattice>,
        deflections: &BTreeMap<String, f64>,
        motion: Option<SurfaceMotion>,
    ) -> Result<Self> {
        if motion.as_ref().is_some_and(|m| m.len() != model.len()) {
            return Err(PanelError::Motion("the motion is of another lattice"));
        }
        let flow = FlowCondition { controls: deflections.clone(), ..FlowCondition::default() };
        let normals = model.deflected_normals(&flow)?;
        let quadratic = model.bodies.is_none() && model.lattice.strips.iter().all(|s| s.polar.is_none());
        let form = if quadratic { Some(Form::new(&model, normals, motion.as_ref())?) } else { None };
        Ok(Self { model, deflections: deflections.clone(), motion, form })
    }

    /// The lattice.
    pub fn model(&self) -> &Arc<VortexLattice> {
        &self.model
    }

    /// The deflections the columns were solved with.
    pub fn deflections(&self) -> &BTreeMap<String, f64> {
        &self.deflections
    }

    /// Whether the loads are the quadratic form (false: each flow is solved in full, for a lattice
    /// with bodies or section polars).
    pub fn is_quadratic(&self) -> bool {
        self.form.is_some()
    }

    /// The near-field loads at `flow` (about the reference point, drag with the profile drag of
    /// any polar): [`VortexLattice::solve`]'s `total` to rounding.
    pub fn loads(&self, flow: &FlowCondition) -> Result<Loads> {
        let model = &*self.model;
        let Some(form) = &self.form else {
            let solution = match &self.motion {
                Some(motion) => model.solve_moving(flow, motion)?,
                None => model.solve(flow)?,
            };
            return Ok(solution.total);
        };
        flow.validate()?;
        let k = form.columns;
        let (v, w) = (flow.freestream(), flow.rotation());
        let mu = [v.x, v.y, v.z, w.x, w.y, w.z, 1.0];
        let mu = &mu[..k];
        let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
        for (a, &ma) in mu.iter().enumerate() {
            for (b, &mb) in mu.iter().enumerate() {
                let (f, m) = &form.quadratic[a * k + b];
                force += (ma * mb) * f;
                moment += (ma * mb) * m;
            }
        }
        let normals = model.deflected_normals(flow)?;
        if normals != form.normals {
            let (df, dm) = form.deflection_loads(model, &normals, mu)?;
            (force, moment) = (force + df, moment + dm);
        }
        let loads = Loads::new(flow.density * force, flow.density * moment, flow, &model.reference);
        if loads.coefficients.values().iter().any(|c| !c.is_finite()) {
            return Err(PanelError::NonFinite("the loads"));
        }
        Ok(loads)
    }
}

/// The sums over a horseshoe's leg pieces on the surface (arm $\mathbf r$ from the reference point,
/// vector $\mathbf q$, velocity $\mathbf v$ in a motion) that give their force and moment per unit
/// strength in each column's onset: in a unit freestream $\mathbf e$, $\mathbf e\times\sum\mathbf q$ and
/// $\sum\mathbf r\times(\mathbf e\times\mathbf q) = \mathbf e\,s - \sum\mathbf q\,(\mathbf r\cdot\mathbf e)$ with $s = \sum\mathbf r\cdot\mathbf q$; in a
/// unit rotation, onset $-\mathbf e\times\mathbf r$, $\mathbf e\,s - \sum\mathbf r\,(\mathbf q\cdot\mathbf e)$ and
/// $\big(\sum\mathbf r\,(\mathbf r\cdot\mathbf q)\big)\times\mathbf e$; in the motion, $-\sum\mathbf v\times\mathbf q$ and its moment.
struct LegSums {
    q: Vector3<f64>,
    s: f64,
    /// $\sum\mathbf r\,\mathbf q^T$.
    rq: Matrix3<f64>,
    t: Vector3<f64>,
    motion: (Vector3<f64>, Vector3<f64>),
}

impl LegSums {
    fn new(pieces: &[LegPiece], reference: Vector3<f64>) -> Self {
        let mut sums =
            Self { q: Vector3::zeros(), s: 0.0, rq: Matrix3::zeros(), t: Vector3::zeros(), motion: Default::default() };
        for (point, q, v) in pieces {
            let r = point - reference;
            let rq = r.dot(q);
            let f = -v.cross(q);
            sums.q += q;
            sums.s += rq;
            sums.rq += r * q.transpose();
            sums.t += rq * r;
            sums.motion = (sums.motion.0 + f, sums.motion.1 + r.cross(&f));
        }
        sums
    }

    /// The force and moment per unit strength in column `b`'s onset.
    fn column(&self, b: usize) -> (Vector3<f64>, Vector3<f64>) {
        match b {
            0..3 => {
                let e = Vector3::ith(b, 1.0);
                (e.cross(&self.q), e * self.s - self.rq.row(b).transpose())
            }
            3..6 => {
                let e = Vector3::ith(b - 3, 1.0);
                (e * self.s - self.rq.column(b - 3), self.t.cross(&e))
            }
            _ => self.motion,
        }
    }
}

impl Form {
    fn new(model: &VortexLattice, normals: Vec<Vector3<f64>>, motion: Option<&SurfaceMotion>) -> Result<Self> {
        let (n, reference) = (model.len(), model.reference.point);
        let columns = if motion.is_some() { 7 } else { 6 };
        // Each column's onset: a unit freestream or rotation component, or the motion alone.
        let onsets: Vec<(Onset, Option<&SurfaceMotion>)> = (0..columns)
            .map(|a| {
                let unit = |c: usize| Vector3::from_fn(|i, _| if a == c + i { 1.0 } else { 0.0 });
                (Onset::of_motion(unit(0), unit(3), reference), motion.filter(|_| a == 6))
            })
            .collect();
        let silent: Vec<bool> =
            (0..n).map(|j| model.horseshoes.without_equation(&model.lattice, j).is_some()).collect();
        let air: Vec<Vector3<f64>> =
            (0..n).flat_map(|j| onsets.iter().map(move |(onset, m)| model.surface_air(onset, j, *m))).collect();
        let rhs = Mat::from_fn(n, columns, |j, a| if silent[j] { 0.0 } else { -air[j * columns + a].dot(&normals[j]) });
        let solved = model.solve_columns(rhs);
        let gamma: Vec<f64> =
            (0..n).flat_map(|i| (0..columns).map(move |a| (i, a))).map(|(i, a)| solved[(i, a)]).collect();
        if gamma.iter().any(|g| !g.is_finite()) {
            return Err(PanelError::NonFinite("circulation"));
        }
        let induced = model.induced_at_force_points(&solved);
        let loaded = model.loaded_panels();
        let mut per_strength = vec![(Vector3::zeros(), Vector3::zeros()); n * columns];
        for i in (0..n).filter(|&i| loaded[i]) {
            let p = &model.lattice.panels[i];
            let (mid, l) = (p.force_point, p.bound[1] - p.bound[0]);
            let legs = if model.leg_forces { model.leg_pieces(i, motion) } else { Vec::new() };
            let legs = LegSums::new(&legs, reference);
            for (b, (onset, m)) in onsets.iter().enumerate() {
                let bound =
                    (onset.relative(&mid, m.map_or(Vector3::zeros(), |m| m.force(i))) + induced[i][b]).cross(&l);
                let (f, moment) = legs.column(b);
                per_strength[i * columns + b] = (bound + f, (mid - reference).cross(&bound) + moment);
            }
        }
        let mut quadratic = vec![(Vector3::zeros(), Vector3::zeros()); columns * columns];
        for i in 0..n {
            for a in 0..columns {
                let g = gamma[i * columns + a];
                for b in 0..columns {
                    let (f, m) = per_strength[i * columns + b];
                    let q = &mut quadratic[a * columns + b];
                    q.0 += g * f;
                    q.1 += g * m;
                }
            }
        }
        Ok(Self { columns, normals, silent, air, gamma, per_strength, quadratic })
    }

    /// The loads (without ρ) the change of the normals from the basis's to `normals` adds at
    /// the onset weights `mu`: the strengths of the change $\Delta\Gamma$, and their force with the
    /// basis's velocities, the basis's strengths' with theirs, and their own.
    fn deflection_loads(
        &self,
        model: &VortexLattice,
        normals: &[Vector3<f64>],
        mu: &[f64],
    ) -> Result<(Vector3<f64>, Vector3<f64>)> {
        let (k, n) = (self.columns, model.len());
        let weighted = |values: &[Vector3<f64>], i: usize| -> Vector3<f64> {
            mu.iter().enumerate().map(|(a, m)| *m * values[i * k + a]).sum()
        };
        let rhs = Mat::from_fn(n, 1, |j, _| {
            if self.silent[j] || normals[j] == self.normals[j] {
                0.0
            } else {
                -weighted(&self.air, j).dot(&(normals[j] - self.normals[j]))
            }
        });
        let change = model.solve_columns(rhs);
        if (0..n).any(|i| !change[(i, 0)].is_finite()) {
            return Err(PanelError::NonFinite("circulation"));
        }
        let induced = model.induced_at_force_points(&change);
        let reference = model.reference.point;
        let loaded = model.loaded_panels();
        let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
        for i in (0..n).filter(|&i| loaded[i]) {
            let p = &model.lattice.panels[i];
            let (mid, l) = (p.force_point, p.bound[1] - p.bound[0]);
            let g: f64 = mu.iter().enumerate().map(|(a, m)| m * self.gamma[i * k + a]).sum();
            let dg = change[(i, 0)];
            let (f, m) = mu.iter().enumerate().fold((Vector3::zeros(), Vector3::zeros()), |(f, m), (b, w)| {
                let (pf, pm) = self.per_strength[i * k + b];
                (f + *w * pf, m + *w * pm)
            });
            let own = (g + dg) * induced[i][0].cross(&l);
            force += dg * f + own;
            moment += dg * m + (mid - reference).cross(&own);
        }
        Ok((force, moment))
    }
}
