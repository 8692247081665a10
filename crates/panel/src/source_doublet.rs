//! The constant-strength source–doublet panel method of the slides (Katz & Plotkin §12.4 and
//! Program 14's formulation) on closed meshes of thick wings or bodies.
//!
//! Each panel carries a source $\sigma_j = -\mathbf n_j\cdot\mathbf V_\text{onset}(\mathbf c_j)$ (known) and a
//! doublet $\mu_j$ (unknown). The sign: with outward normals and the source potential
//! $-\sigma/4\pi r$ of Katz & Plotkin's Program 12, zero normal flow through the surface with zero
//! perturbation potential inside needs the outward jump of $\partial\phi/\partial n$, which is σ, to be
//! $-\mathbf n\cdot\mathbf V$; the slides' $\sigma = \mathbf n\cdot\mathbf V_\infty$ holds for normals pointing into the
//! body (checked by the sphere, whose pressure is wrong by $2\sin^2\theta$ with the other sign).
//! The wake's flat panels behind each trailing-edge strip carry
//! $\mu_w = \mu_\text{upper} - \mu_\text{lower}$ (the slides' Kutta condition). The Dirichlet condition —
//! zero perturbation potential inside — at every centroid,
//! $$\sum_j C_{ij}\mu_j + \sum_w C_{iw}\mu_w + \sum_j B_{ij}\sigma_j = 0,$$
//! gives the doublets ([`crate::panel_influence`] holds $C$ and $B$, with $C_{ii} = \tfrac12$). The
//! surface velocity is the onset flow's tangential part plus the doublet gradient over the panel grid,
//! $q_l = -\partial\mu/\partial l$, $q_m = -\partial\mu/\partial m$ (second-order differences, one-sided at the
//! grid's edges and never across a trailing edge), $C_p = 1 - Q^2/V_\infty^2$, and each panel's force
//! $-C_p\\,q_\infty\Delta S\\,\mathbf n$.
//!
//! A control deflection turns the normals the sources see on the panels aft of its hinge, upper and
//! lower ([`morph_geometry::SurfaceMesh::controls`], the vortex lattice's rule): the surface passes
//! the transpiration velocity that turns the flow as the deflected surface would, while its
//! influence matrix, and so its factorisation, stays.
//!
//! The pressure-integrated drag is reported but not to be trusted: it is a small difference of large
//! pressure forces on the front and back of the section, and the pressure errors of a low-order
//! method near the leading edge are of its size. The induced drag comes from the Trefftz plane
//! instead (the wake's circulation, [`crate::loads::trefftz_plane`]), as for the vortex lattice.

use crate::error::{PanelError, Result};
use crate::flow::{stability_to_body, FlowCondition};
use crate::linear::{check_memory, DenseLu, DEFAULT_MEMORY_LIMIT};
use crate::loads::{trefftz_plane, Coefficients, Loads, StabilityDerivatives, TrefftzStrip};
use crate::panel_influence::PanelFrame;
use faer::Mat;
use morph_geometry::{PanelKind, Reference, SurfaceMesh};
use nalgebra::{DVector, Vector3};
use rayon::prelude::*;
use std::collections::HashMap;

/// Options of the panel method.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PanelOptions {
    /// Distance, in panel diameters, beyond which panels act as point sources and doublets.
    pub far_field: f64,
    /// Split a mesh symmetric about y = 0 into symmetric and antisymmetric halves.
    pub use_symmetry: bool,
    /// The most memory the dense matrices may take, bytes (the machine's memory caps it).
    pub memory_limit: u64,
}

impl Default for PanelOptions {
    fn default() -> Self {
        Self { far_field: 6.0, use_symmetry: true, memory_limit: DEFAULT_MEMORY_LIMIT }
    }
}

impl PanelOptions {
    /// These options with the symmetric split on or off.
    pub fn with_symmetry(self, use_symmetry: bool) -> Self {
        Self { use_symmetry, ..self }
    }

    /// These options with another far-field distance, in panel diameters.
    pub fn with_far_field(self, far_field: f64) -> Self {
        Self { far_field, ..self }
    }

    /// These options with another memory limit, bytes.
    pub fn with_memory_limit(self, memory_limit: u64) -> Self {
        Self { memory_limit, ..self }
    }
}

/// How the system is solved: whole, or as the symmetric and antisymmetric halves of a mirrored
/// mesh (half the unknowns each; rows of the source matrix for the right half only).
#[derive(Debug)]
enum System {
    Full { lu: DenseLu, sources: Mat<f64> },
    Mirror { right: Vec<usize>, image: Vec<usize>, symmetric: DenseLu, antisymmetric: DenseLu, sources: Mat<f64> },
}

/// A directional derivative: panels with their weights (the panel itself among them), and the
/// unit direction it is taken along.
type Difference = (Vec<(usize, f64)>, Vector3<f64>);

/// How a panel's doublet gradient is formed.
#[derive(Debug, Clone, PartialEq)]
enum Stencil {
    /// Three-point differences along the two grid directions.
    Grid([Difference; 2]),
    /// Least squares over the panels that share an edge with it.
    Neighbours(Vec<usize>),
}

/// The source–doublet model of a closed mesh, its influence matrix factorised.
#[derive(Debug)]
pub struct PanelMethod {
    mesh: SurfaceMesh,
    reference: Reference,
    frames: Vec<PanelFrame>,
    system: System,
    stencils: Vec<Stencil>,
}

/// The solution for one flow condition.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelSolution {
    /// Doublet strengths, m²/s.
    pub doublets: Vec<f64>,
    /// Pressure coefficient of every panel.
    pub cp: Vec<f64>,
    /// Pressure-integrated loads on the whole body.
    pub total: Loads,
    /// Pressure-integrated loads on each surface.
    pub surfaces: Vec<Loads>,
    /// Far-field coefficients from the wake (lift, side force, induced drag).
    pub trefftz: Coefficients,
}

impl PanelMethod {
    /// Assembles and factorises the problem of `mesh` (which must be closed) for coefficients on
    /// `reference`.
    pub fn new(mesh: SurfaceMesh, reference: Reference, options: PanelOptions) -> Result<Self> {
        for (name, value) in [("area", reference.area), ("chord", reference.chord), ("span", reference.span)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PanelError::Reference { name, value });
            }
        }
        // The doublet and source matrices and the factorisation.
        check_memory(mesh.panels.len(), 3.0, options.memory_limit)?;
        let frames = Self::frames(&mesh)?;
        let mirror = if options.use_symmetry { mirror_map(&frames) } else { None };
        let system = match mirror {
            None => {
                let (a, sources) = Self::influences(&mesh, &frames, options, &(0..frames.len()).collect::<Vec<_>>())?;
                System::Full { lu: DenseLu::new(a)?, sources }
            }
            Some(image) => {
                let right: Vec<usize> = (0..frames.len()).filter(|&i| frames[i].centre.y > 0.0).collect();
                let (a, sources) = Self::influences(&mesh, &frames, options, &right)?;
                let m = right.len();
                let symmetric = Mat::from_fn(m, m, |r, c| a[(r, right[c])] + a[(r, image[right[c]])]);
                let antisymmetric = Mat::from_fn(m, m, |r, c| a[(r, right[c])] - a[(r, image[right[c]])]);
                System::Mirror {
                    symmetric: DenseLu::new(symmetric)?,
                    antisymmetric: DenseLu::new(antisymmetric)?,
                    right,
                    image,
                    sources,
                }
            }
        };
        let stencils = stencils(&mesh);
        Ok(Self { mesh, reference, frames, system, stencils })
    }

    /// Whether the solver uses the symmetric/antisymmetric split.
    pub fn uses_symmetry(&self) -> bool {
        matches!(self.system, System::Mirror { .. })
    }

    /// The panels' frames and the doublet (wake included) and source influence matrices of a closed
    /// mesh at every centroid, after checking it (the whole-system assembly).
    pub fn assemble(mesh: &SurfaceMesh, options: PanelOptions) -> Result<(Vec<PanelFrame>, Mat<f64>, Mat<f64>)> {
        let frames = Self::frames(mesh)?;
        let (a, b) = Self::influences(mesh, &frames, options, &(0..frames.len()).collect::<Vec<_>>())?;
        Ok((frames, a, b))
    }

    /// The panels' frames, after checking the mesh: closed, finite, no degenerate panel.
    fn frames(mesh: &SurfaceMesh) -> Result<Vec<PanelFrame>> {
        let n = mesh.panels.len();
        if n == 0 {
            return Err(PanelError::Empty);
        }
        if mesh.vertices.iter().flat_map(|v| v.iter()).any(|x| !x.is_finite()) {
            return Err(PanelError::NonFinite("mesh vertex"));
        }
        if !mesh.is_watertight() {
            return Err(PanelError::OpenMesh);
        }
        let name = |i: usize| mesh.surface_names.get(i).cloned().unwrap_or_else(|| format!("surface {i}"));
        let conflicts = mesh.conflicts();
        if let Some(&(first, second)) = conflicts.overlaps.first() {
            return Err(PanelError::SurfacesOverlap { first: name(first), second: name(second) });
        }
        if let Some(&(wake, surface)) = conflicts.wake_crossings.first() {
            return Err(PanelError::WakeThroughSurface { wake: name(wake), surface: name(surface) });
        }
        let frames: Vec<PanelFrame> = mesh
            .panels
            .iter()
            .enumerate()
            .map(|(i, p)| PanelFrame::new(&mesh.corners(i), p.centroid, p.normal, p.area))
            .collect();
        if let Some(i) = frames.iter().position(|f| f.corners.len() < 3 || !(f.area > 0.0)) {
            return Err(PanelError::Geometry(morph_geometry::GeometryError::DegeneratePanel {
                surface: String::new(),
                panel: i,
                area: frames[i].area,
            }));
        }
        Ok(frames)
    }

    /// The doublet (wake included) and source influences at the centroids of `targets` (rows, in
    /// that order) of every panel (columns).
    fn influences(
        mesh: &SurfaceMesh,
        frames: &[PanelFrame],
        options: PanelOptions,
        targets: &[usize],
    ) -> Result<(Mat<f64>, Mat<f64>)> {
        let n = frames.len();
        // Wake panels turned counter-clockwise about their (upward) normal.
        let wake: Vec<(PanelFrame, usize, usize)> = mesh
            .wake
            .iter()
            .map(|w| {
                let [a, b, c, d] = w.corners;
                let normal = (c - a).cross(&(b - d));
                let area = 0.5 * normal.norm();
                (PanelFrame::new(&[a, d, c, b], 0.25 * (a + b + c + d), normal / (2.0 * area), area), w.upper, w.lower)
            })
            .collect();
        let far = options.far_field;
        // Column j holds panel j's influence on every centroid: assembled in parallel over panels,
        // each column contiguous.
        let m = targets.len();
        let column = |f: &PanelFrame, own: Option<usize>, other: usize| -> Result<(Vec<f64>, Vec<f64>)> {
            let (mut doublet, mut source) = (vec![0.0; m], vec![0.0; m]);
            for (r, &i) in targets.iter().enumerate() {
                let (s, d) = match f.potentials(&frames[i].centre, far) {
                    Some(v) => v,
                    None if own == Some(i) => (0.0, 0.0),
                    None => return Err(PanelError::ControlPointOnSingularity { panel: i, other }),
                };
                (source[r], doublet[r]) = (s, if own == Some(i) { 0.5 } else { d });
            }
            Ok((doublet, source))
        };
        let columns = frames.par_iter().enumerate().map(|(j, f)| column(f, Some(j), j)).collect::<Result<Vec<_>>>()?;
        let wake_columns =
            wake.par_iter().map(|(f, _, _)| column(f, None, n).map(|c| c.0)).collect::<Result<Vec<_>>>()?;
        let mut a = Mat::zeros(m, n);
        let mut sources = Mat::zeros(m, n);
        for (j, (doublet, source)) in columns.into_iter().enumerate() {
            a.col_mut(j).try_as_col_major_mut().expect("contiguous column").as_slice_mut().copy_from_slice(&doublet);
            sources
                .col_mut(j)
                .try_as_col_major_mut()
                .expect("contiguous column")
                .as_slice_mut()
                .copy_from_slice(&source);
        }
        for ((_, upper, lower), influence) in wake.iter().zip(wake_columns) {
            for (i, d) in influence.into_iter().enumerate() {
                a[(i, *upper)] += d;
                a[(i, *lower)] -= d;
            }
        }
        Ok((a, sources))
    }

    /// The mesh.
    pub fn mesh(&self) -> &SurfaceMesh {
        &self.mesh
    }

    /// The surfaces panelled more coarsely than recommended ([`crate::resolution`]).
    pub fn resolution_warnings(&self) -> Vec<crate::resolution::ResolutionWarning> {
        crate::resolution::mesh_warnings(&self.mesh)
    }

    /// Number of panels (unknowns).
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Always false: a model has at least one panel.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Solves for one flow condition. A control deflection turns the normals its panels' sources
    /// see about the hinge axis (the geometry and its influence matrix stay): the surface then
    /// passes the transpiration velocity a deflected surface would turn the flow by.
    pub fn solve(&self, flow: &FlowCondition) -> Result<PanelSolution> {
        flow.validate()?;
        let n = self.len();
        let reference = self.reference.point;
        let onset: Vec<Vector3<f64>> = self.frames.iter().map(|f| flow.onset(&f.centre, &reference)).collect();
        let normals =
            crate::flow::deflected_normals(self.frames.iter().map(|f| f.normal), &self.mesh.controls, flow, false)?;
        // σ = −n·V for outward normals and the source potential −σ/4πr (see the module docs).
        let sigma = DVector::from_iterator(n, normals.iter().zip(&onset).map(|(normal, v)| -normal.dot(v)));
        let mu = self.doublets(&sigma);
        if mu.iter().any(|m| !m.is_finite()) {
            return Err(PanelError::NonFinite("doublet strength"));
        }
        let v2 = flow.airspeed * flow.airspeed;
        let cp: Vec<f64> = (0..n)
            .map(|i| {
                let normal = self.frames[i].normal;
                let tangential = onset[i] - normal * onset[i].dot(&normal);
                let q = tangential - self.gradient(i, &mu);
                1.0 - q.norm_squared() / v2
            })
            .collect();
        let q = flow.dynamic_pressure();
        let force = |i: usize| -cp[i] * q * self.frames[i].area * self.frames[i].normal;
        let sum = |panels: &mut dyn Iterator<Item = usize>| {
            panels.fold((Vector3::zeros(), Vector3::zeros()), |(f, m), i| {
                let fi = force(i);
                (f + fi, m + (self.frames[i].centre - reference).cross(&fi))
            })
        };
        let (f, m) = sum(&mut (0..n));
        let total = Loads::new(f, m, flow, &self.reference);
        let surfaces = (0..self.mesh.panels.iter().map(|p| p.surface + 1).max().unwrap_or(0))
            .map(|s| {
                let (f, m) = sum(&mut (0..n).filter(|&i| self.mesh.panels[i].surface == s));
                Loads::new(f, m, flow, &self.reference)
            })
            .collect();
        // A wake strip is a vortex ring of strength μ_w turning about its upward normal, which is a
        // horseshoe of circulation −μ_w in the lattice's orientation.
        let strips: Vec<TrefftzStrip> = self
            .mesh
            .wake
            .iter()
            .map(|w| TrefftzStrip {
                left: w.corners[0],
                right: w.corners[1],
                station: 0.5,
                circulation: -(mu[w.upper] - mu[w.lower]),
            })
            .collect();
        let trefftz = trefftz_plane(&strips, flow, &self.reference, 0.0);
        Ok(PanelSolution { doublets: mu, cp, total, surfaces, trefftz })
    }

    /// The doublet strengths for source strengths `sigma`.
    fn doublets(&self, sigma: &DVector<f64>) -> Vec<f64> {
        let n = self.len();
        match &self.system {
            System::Full { lu, sources } => {
                let minus_sigma = Mat::from_fn(n, 1, |j, _| -sigma[j]);
                let mut rhs = sources * &minus_sigma;
                lu.solve_in_place(&mut rhs);
                (0..n).map(|i| rhs[(i, 0)]).collect()
            }
            System::Mirror { right, image, symmetric, antisymmetric, sources } => {
                // Rows of the mirrored centroids: B_{j'i} = B_{j,i'}, so they are the right half's
                // rows applied to the mirrored sources.
                let both = Mat::from_fn(n, 2, |j, c| if c == 0 { -sigma[j] } else { -sigma[image[j]] });
                let b = sources * &both;
                let m = right.len();
                let mut s = Mat::from_fn(m, 1, |r, _| 0.5 * (b[(r, 0)] + b[(r, 1)]));
                let mut a = Mat::from_fn(m, 1, |r, _| 0.5 * (b[(r, 0)] - b[(r, 1)]));
                symmetric.solve_in_place(&mut s);
                antisymmetric.solve_in_place(&mut a);
                let mut mu = vec![0.0; n];
                for (r, &i) in right.iter().enumerate() {
                    mu[i] = s[(r, 0)] + a[(r, 0)];
                    mu[image[i]] = s[(r, 0)] - a[(r, 0)];
                }
                mu
            }
        }
    }

    /// The tangential doublet gradient at panel `i`.
    fn gradient(&self, i: usize, mu: &[f64]) -> Vector3<f64> {
        let normal = self.frames[i].normal;
        match &self.stencils[i] {
            Stencil::Grid([(w1, e1), (w2, e2)]) => {
                let d1: f64 = w1.iter().map(|&(k, w)| w * mu[k]).sum();
                let d2: f64 = w2.iter().map(|&(k, w)| w * mu[k]).sum();
                // g = a e1 + b (n × e1) with g·e1 = d1 and g·e2 = d2.
                let t2 = normal.cross(e1);
                let b = (d2 - d1 * e1.dot(e2)) / t2.dot(e2);
                e1 * d1 + t2 * b
            }
            Stencil::Neighbours(list) => {
                // Least squares over the neighbours' offsets in the tangent plane.
                let [l, m] = self.frames[i].axes;
                let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
                for &k in list {
                    let d = self.frames[k].centre - self.frames[i].centre;
                    let (x, y, f) = (d.dot(&l), d.dot(&m), mu[k] - mu[i]);
                    a11 += x * x;
                    a12 += x * y;
                    a22 += y * y;
                    b1 += x * f;
                    b2 += y * f;
                }
                let det = a11 * a22 - a12 * a12;
                if det.abs() <= 1e-30 {
                    return Vector3::zeros();
                }
                l * ((a22 * b1 - a12 * b2) / det) + m * ((a11 * b2 - a12 * b1) / det)
            }
        }
    }

    /// The solution and the stability derivatives (α, β, the stability-axis rates and each control
    /// of the mesh, per radian and per $pb/2V$, $q\bar c/2V$, $rb/2V$), by central differences of
    /// the full solve: the factorisation serves every right-hand side.
    pub fn derivatives(&self, flow: &FlowCondition) -> Result<(PanelSolution, StabilityDerivatives)> {
        let base = self.solve(flow)?;
        let h = 1e-4;
        // A central difference of the pressure-integrated coefficients, and of the Trefftz drag.
        let difference = |change: &dyn Fn(&mut FlowCondition, f64), scale: f64| -> Result<(Coefficients, f64)> {
            let (mut p, mut m) = (flow.clone(), flow.clone());
            change(&mut p, h);
            change(&mut m, -h);
            let (p, m) = (self.solve(&p)?, self.solve(&m)?);
            let k = scale / (2.0 * h);
            Ok((
                p.total.coefficients.plus(m.total.coefficients.scaled(-1.0)).scaled(k),
                (p.trefftz.drag - m.trefftz.drag) * k,
            ))
        };
        let rate = |axis: usize| {
            move |f: &mut FlowCondition, s: f64| f.rates += stability_to_body(f.alpha, Vector3::ith(axis, s))
        };
        let (v, r) = (flow.airspeed, &self.reference);
        let alpha = difference(&|f, s| f.alpha += s, 1.0)?.0;
        let static_margin = crate::loads::static_margin(&alpha);
        let mut d = StabilityDerivatives {
            alpha,
            beta: difference(&|f, s| f.beta += s, 1.0)?.0,
            roll_rate: difference(&rate(0), 2.0 * v / r.span)?.0,
            pitch_rate: difference(&rate(1), 2.0 * v / r.chord)?.0,
            yaw_rate: difference(&rate(2), 2.0 * v / r.span)?.0,
            controls: Vec::new(),
            control_trefftz_drag: Vec::new(),
            neutral_point: r.point.x + static_margin * r.chord,
            static_margin,
        };
        for group in &self.mesh.controls {
            let (c, drag) = difference(&|f, s| *f.controls.entry(group.name.clone()).or_insert(0.0) += s, 1.0)?;
            d.controls.push((group.name.clone(), c));
            d.control_trefftz_drag.push(drag);
        }
        Ok((base, d))
    }
}

/// The mirror image of every panel across y = 0 (its centroid reflected, within 1e-9 of the mesh
/// size), or `None` when some panel has none or lies in the plane.
fn mirror_map(frames: &[PanelFrame]) -> Option<Vec<usize>> {
    let scale = frames.iter().map(|f| f.centre.norm()).fold(0.0, f64::max).max(1e-12);
    let key = |v: Vector3<f64>| (v / (1e-9 * scale)).map(|x| x.round() as i64);
    let index: HashMap<_, usize> = frames.iter().enumerate().map(|(i, f)| (key(f.centre), i)).collect();
    let image: Vec<usize> = frames
        .iter()
        .map(|f| index.get(&key(Vector3::new(f.centre.x, -f.centre.y, f.centre.z))).copied())
        .collect::<Option<_>>()?;
    let valid = image.iter().enumerate().all(|(i, &j)| j != i && image[j] == i);
    valid.then_some(image)
}

/// Three-point weights for the derivative at position 0 from samples at `s` (sorted or not; three
/// distinct positions including 0), exact for quadratics.
fn three_point(s: [f64; 3]) -> [f64; 3] {
    // Lagrange basis derivatives at 0.
    let [a, b, c] = s;
    [-(b + c) / ((a - b) * (a - c)), -(a + c) / ((b - a) * (b - c)), -(a + b) / ((c - a) * (c - b))]
}

/// Each panel's gradient stencil: grid differences for panels of a grid, least squares over edge
/// neighbours (never across a trailing edge) for the rest.
fn stencils(mesh: &SurfaceMesh) -> Vec<Stencil> {
    let n = mesh.panels.len();
    let kutta: std::collections::HashSet<(usize, usize)> =
        mesh.wake.iter().flat_map(|w| [(w.upper, w.lower), (w.lower, w.upper)]).collect();
    // Ordered, so that the neighbours' order, and the least-squares sums over them, are the same in
    // every run (a hash map's order changes from process to process).
    let mut edges: std::collections::BTreeMap<(usize, usize), Vec<usize>> = std::collections::BTreeMap::new();
    for (i, p) in mesh.panels.iter().enumerate() {
        for k in 0..4 {
            let (a, b) = (p.vertices[k], p.vertices[(k + 1) % 4]);
            if a != b {
                edges.entry((a.min(b), a.max(b))).or_default().push(i);
            }
        }
    }
    let mut neighbours = vec![Vec::new(); n];
    for panels in edges.values() {
        for &a in panels {
            for &b in panels {
                if a != b && !kutta.contains(&(a, b)) && !neighbours[a].contains(&b) {
                    neighbours[a].push(b);
                }
            }
        }
    }
    let centre = |i: usize| mesh.panels[i].centroid;
    (0..n)
        .map(|i| match mesh.panels[i].kind {
            PanelKind::Surface { grid, around, span } => {
                let g = &mesh.grids[grid];
                let line = |count: usize, index: usize, wraps: bool, at: &dyn Fn(usize) -> usize| -> [usize; 3] {
                    if wraps {
                        [at((index + count - 1) % count), at(index), at((index + 1) % count)]
                    } else if index == 0 {
                        [at(0), at(1), at(2)]
                    } else if index + 1 == count {
                        [at(count - 3), at(count - 2), at(count - 1)]
                    } else {
                        [at(index - 1), at(index), at(index + 1)]
                    }
                };
                // Triangles meeting at a pole have no usable around-direction: least squares there.
                let pole = g.wraps && (span == 0 || span + 1 == g.span);
                if g.around < 3 || g.span < 3 || pole {
                    return Stencil::Neighbours(neighbours[i].clone());
                }
                let a = line(g.around, around, g.wraps, &|k| g.panel(k, span));
                let s = line(g.span, span, false, &|k| g.panel(around, k));
                let direction = |p: [usize; 3]| {
                    let d = centre(p[2]) - centre(p[0]);
                    let normal = mesh.panels[i].normal;
                    (d - normal * d.dot(&normal)).normalize()
                };
                let weights = |p: [usize; 3], e: Vector3<f64>| {
                    let positions = p.map(|k| (centre(k) - centre(i)).dot(&e));
                    p.iter().copied().zip(three_point(positions)).collect::<Vec<_>>()
                };
                let (ea, es) = (direction(a), direction(s));
                Stencil::Grid([(weights(a, ea), ea), (weights(s, es), es)])
            }
            _ => Stencil::Neighbours(neighbours[i].clone()),
        })
        .collect()
}
