//! The vortex-lattice method.
//!
//! Each lattice panel carries a horseshoe vortex of strength $\Gamma_i$: a bound segment and two
//! trailing legs that follow the strip's edges to the trailing edge and then run to infinity
//! **along the body x axis** (so the influence matrix is the same for every α and β and is
//! factorised once). Flow tangency at the control points,
//! $$\sum_i \Gamma_i\\,\mathbf v_i(\mathbf c_j)\cdot\mathbf n_j = -\mathbf V_\text{onset}(\mathbf c_j)\cdot\mathbf n_j,$$
//! gives the strengths. The near-field loads are Kutta–Joukowski on the bound segments with the
//! total velocity at their force points, $\mathbf F_i = \rho\Gamma_i\\,\mathbf V(\mathbf m_i)\times\mathbf l_i$, plus,
//! as AVL does, the force on the parts of the trailing legs that lie on the surface (from the bound
//! segment to the trailing edge) with the freestream and rotation velocity only,
//! $\rho\Gamma_i\\,(\mathbf V_\infty + \boldsymbol\Omega\times\mathbf r)\times\mathbf l$ at each part's middle: on a flat wing at
//! incidence these give the lift-dependent $C_{l\beta}$, $C_{Yp}$ and $C_{np}$. The trailing legs in the
//! Trefftz plane give the induced drag.
//!
//! Segments have a finite core ([`VortexCore`]): one radius everywhere, or AVL's, tiny within a
//! component and a quarter of the vortex's chord (or half its span) between components, so that
//! a tail's control points do not feel the wing's trailing legs as line singularities.
//!
//! A control deflection turns the normals of its panels about the hinge axis in the tangency
//! condition's onset term (the small-deflection model AVL uses), so the matrix stays the same.
//!
//! When the lattice is symmetric about y = 0, the problem splits exactly into a symmetric and an
//! antisymmetric half: $(A_{RR} \pm A_{RL})$ over the right-half panels (panels in the plane of
//! symmetry join the antisymmetric half). Each has half the unknowns, so the factorisation costs a
//! quarter of the full one and a symmetric flow needs only one half.
//!
//! Derivatives with respect to α, β, the rates and the controls come from one right-hand side each,
//! solved with the same factorisation, and differentiate the near-field loads exactly.
//!
//! Compressibility ([`VlmOptions::mach`]) is Prandtl–Glauert as AVL applies it: every influence is
//! evaluated in a space stretched by $1/\beta$ along body x, its x velocity scaled by $1/\beta$
//! (Göthert's rule), and the loads are Kutta–Joukowski's with that velocity.

use crate::body::{Bodies, Influence};
use crate::error::{PanelError, Result};
use crate::flow::{stability_to_body, FlowCondition};
use crate::kernel::{self, Scratch, Wide, LANES};
use crate::linear::{check_memory, DenseLu, Precision, DEFAULT_MEMORY_LIMIT};
use crate::loads::{trefftz_drag, trefftz_plane, Coefficients, Frame, Loads, StabilityDerivatives, TrefftzStrip};
use crate::surface_motion::SurfaceMotion;
use faer::prelude::ReborrowMut;
use faer::Mat;
use morph_geometry::axes::flip;
use morph_geometry::{Lattice, Reference, SlenderBody};
use nalgebra::Vector3;
use rayon::prelude::*;

mod flow_basis;
pub use flow_basis::FlowBasis;

/// The core radius of the vortex segments.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum VortexCore {
    /// One radius for every segment, as a fraction of the reference chord.
    Uniform(f64),
    /// AVL's: $10^{-4}$ of a vortex's span (in the y–z plane) where the point is on the vortex's own
    /// component, and $\max(k\\,c, 2k\\,w)$ from another component, with $c$ and $w$ the chord and width
    /// of the vortex's strip and $k$ this fraction (AVL's `VRCORE`, 0.25). The Trefftz plane then has
    /// no core.
    Avl(f64),
}

impl VortexCore {
    /// The workspace's default: a uniform core of 10⁻⁴ reference chords, small enough to leave
    /// the loads unchanged and large enough to keep a point on a segment's line finite.
    pub const DEFAULT: Self = VortexCore::Uniform(1e-4);
}

impl Default for VortexCore {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Options of the vortex-lattice solver.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct VlmOptions {
    /// The segments' core.
    pub core: VortexCore,
    /// Split a symmetric lattice into symmetric and antisymmetric halves.
    pub use_symmetry: bool,
    /// Add the forces on the trailing legs' parts on the surface (AVL's default).
    pub leg_forces: bool,
    /// Take each leg's part on the surface as AVL does: one straight piece along x from the bound
    /// vortex to the trailing edge, its force (with the onset at its middle) acting there (AVL's
    /// `SFFORC`). Otherwise the leg is one piece per panel along the strip's edge, each with its
    /// own onset and arm: the same force in a uniform onset, and the exact moment of the force
    /// that rotation spreads along a long chord (on the 737 sample's 124-inch fuselage plates the
    /// two differ by a factor of two in the cross-coupling rate derivatives $C_{nq}$ and $C_{mr}$).
    pub legs_as_avl: bool,
    /// Turn the controls' normals to first order in the deflection, as AVL does
    /// ([`crate::flow::deflected_normals`]), rather than by the exact rotation.
    pub linear_controls: bool,
    /// The most memory the dense matrices may take, bytes (the machine's memory caps it).
    pub memory_limit: u64,
    /// Keep the velocity every horseshoe induces at every force point (three more n × n matrices,
    /// half that on a symmetric lattice), so that each solve's forces are a pass over that table
    /// instead of the Biot–Savart kernel: for a model solved at many flows (a [`FlowBasis`]
    /// whose flows' deflections change, a simulation's loop).
    pub store_force_influence: bool,
    /// Freestream Mach number for the Prandtl–Glauert correction (0: incompressible). As AVL
    /// applies it: every influence is evaluated with body-x lengths stretched by $1/\beta$,
    /// $\beta = \sqrt{1-M^2}$, and its x velocity scaled by $1/\beta$; the loads are then
    /// Kutta–Joukowski's with that velocity. At most [`MAX_MACH`], where AVL stops.
    pub mach: f64,
    /// Factorise a system of at least [`MIXED_PRECISION_FROM`](crate::linear::MIXED_PRECISION_FROM) unknowns in single precision and
    /// refine each solve to the double-precision answer ([`crate::linear`]): the same results to
    /// about 1e-13, the factorisation in about half the time.
    pub mixed_precision: bool,
}

/// The highest Mach number the Prandtl–Glauert lattice takes (AVL's limit, β ≈ 0.045). The
/// correction is linear theory: well below it (above about 0.7, or wherever the flow on the
/// wing turns sonic) the answers stop being physical, as AVL's do.
pub const MAX_MACH: f64 = 0.999;

impl Default for VlmOptions {
    /// The default core ([`VortexCore::DEFAULT`]), the symmetric split, and the leg forces.
    fn default() -> Self {
        Self {
            core: VortexCore::DEFAULT,
            use_symmetry: true,
            leg_forces: true,
            legs_as_avl: false,
            linear_controls: false,
            memory_limit: DEFAULT_MEMORY_LIMIT,
            store_force_influence: false,
            mach: 0.0,
            mixed_precision: true,
        }
    }
}

impl VlmOptions {
    /// AVL's model: its core ([`VortexCore::Avl`] with 0.25), its leg forces
    /// ([`VlmOptions::legs_as_avl`]) and its linear controls ([`VlmOptions::linear_controls`]),
    /// with the split.
    pub fn avl() -> Self {
        Self { core: VortexCore::Avl(0.25), legs_as_avl: true, linear_controls: true, ..Self::default() }
    }

    /// These options with the symmetric split on or off.
    pub fn with_symmetry(self, use_symmetry: bool) -> Self {
        Self { use_symmetry, ..self }
    }

    /// These options with the trailing-leg forces on or off.
    pub fn with_leg_forces(self, leg_forces: bool) -> Self {
        Self { leg_forces, ..self }
    }

    /// These options with another memory limit, bytes.
    pub fn with_memory_limit(self, memory_limit: u64) -> Self {
        Self { memory_limit, ..self }
    }

    /// These options keeping the force points' influence ([`VlmOptions::store_force_influence`]).
    pub fn with_stored_force_influence(self, store_force_influence: bool) -> Self {
        Self { store_force_influence, ..self }
    }

    /// These options with another core.
    pub fn with_core(self, core: VortexCore) -> Self {
        Self { core, ..self }
    }

    /// These options with mixed-precision factorisation on or off ([`VlmOptions::mixed_precision`]).
    pub fn with_mixed_precision(self, mixed_precision: bool) -> Self {
        Self { mixed_precision, ..self }
    }

    /// These options at a Mach number ([`VlmOptions::mach`]).
    pub fn with_mach(self, mach: f64) -> Self {
        Self { mach, ..self }
    }
}

/// The Prandtl–Glauert stretch of body x, $1/\sqrt{1-M^2}$, applied to lengths and to the x
/// velocity alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stretch(pub(crate) f64);

impl Stretch {
    /// The stretch at Mach `mach`, refused outside [0, [`MAX_MACH`]].
    pub(crate) fn at(mach: f64) -> Result<Self> {
        if !(0.0..=MAX_MACH).contains(&mach) {
            return Err(PanelError::Flow { name: "Mach", value: mach, valid: "0 ≤ Mach ≤ 0.999" });
        }
        Ok(Self(1.0 / (1.0 - mach * mach).sqrt()))
    }

    /// A point, a velocity or a normal with its x component stretched.
    #[inline]
    pub(crate) fn apply(self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(v.x * self.0, v.y, v.z)
    }
}

/// One strip's vortex geometry: the bound-segment ends of its rows on each edge, then its
/// trailing-edge points; its component and squared core radii (for points on its own component,
/// and on others).
#[derive(Debug, Clone)]
struct StripVortices {
    first: usize,
    left: Vec<Vector3<f64>>,
    right: Vec<Vector3<f64>>,
    /// `left` and `right` in the Prandtl–Glauert space the kernel works in.
    kernel_left: Vec<Vector3<f64>>,
    kernel_right: Vec<Vector3<f64>>,
    wake: bool,
    straight: bool,
    component: usize,
    core2: [f64; 2],
}

/// The horseshoe vortices of every strip, and the core radius of the Trefftz plane.
#[derive(Debug, Clone)]
struct Horseshoes {
    strips: Vec<StripVortices>,
    trefftz_core: f64,
    stretch: Stretch,
}

impl Horseshoes {
    /// Velocities of one strip's horseshoes at up to eight targets on the given components (see
    /// [`kernel::strip`]).
    fn strip_wide(
        &self,
        s: &StripVortices,
        targets: &Wide,
        components: &[usize; LANES],
        scratch: &mut Scratch,
        tolerance: Option<f64>,
    ) -> Option<(usize, usize)> {
        let cores = components.map(|c| if c == s.component { s.core2[0] } else { s.core2[1] });
        // AVL softens the bound segments' end distances by the core. Within a component the core
        // is 10⁻⁴ of the vortex's span (it would change a target's influence by about 10⁻⁸), and
        // the softening is left out there lane by lane, so that a target's influence does not
        // depend on which targets share its pass: a mirrored system's halves are then the full
        // system's.
        let different = s.core2[1] > s.core2[0] && components.iter().any(|&c| c != s.component);
        let soft2 = components.map(|c| if c == s.component { 0.0 } else { s.core2[1] });
        let soft = different.then_some(&soft2);
        // Every strip's horseshoes run to infinity; a strip without a wake (AVL's NOWAKE) instead
        // holds its total circulation to zero ([`Horseshoes::columns`]), so their legs cancel
        // beyond its trailing edge.
        let shape =
            kernel::StripShape { left: &s.kernel_left, right: &s.kernel_right, wake: true, straight: s.straight };
        kernel::strip(shape, targets, &cores, soft, scratch, tolerance)
    }

    /// The rows of an influence block: the control points `targets` (in that order) as the kernel
    /// sees them, and which of them hold a strip's total circulation instead of tangency.
    fn rows(&self, lattice: &Lattice, targets: &[usize]) -> Rows {
        // In the stretched space the tangency condition reads v'·(S n) = (S v')·n.
        let stretch = self.stretch;
        let panel = |j: usize| &lattice.panels[j];
        Rows {
            targets: targets.to_vec(),
            points: targets.iter().map(|&j| stretch.apply(&panel(j).control_point)).collect(),
            normals: targets.iter().map(|&j| stretch.apply(&panel(j).normal)).collect(),
            components: targets.iter().map(|&j| component_of(lattice, j)).collect(),
            sums: targets.iter().map(|&j| self.without_equation(lattice, j)).collect(),
        }
    }

    /// The influence of strip `strip`'s horseshoes on `rows`, column-major into `block` (a column a
    /// horseshoe, a row a control point), checking that no control point lies on a bound segment.
    fn strip_block(
        &self,
        strip: usize,
        rows: &Rows,
        tolerance: f64,
        scratch: &mut Scratch,
        block: &mut Vec<f64>,
    ) -> Result<()> {
        let s = &self.strips[strip];
        let (m, count) = (rows.targets.len(), s.left.len() - 1);
        block.clear();
        block.resize(m * count, 0.0);
        for start in (0..m).step_by(LANES) {
            let end = (start + LANES).min(m);
            let wide = Wide::gather(&rows.points[start..end]);
            let lanes = gather_components(&rows.components[start..end]);
            if let Some((k, lane)) = self.strip_wide(s, &wide, &lanes, scratch, Some(tolerance)) {
                if start + lane < end {
                    return Err(PanelError::ControlPointOnSingularity {
                        panel: rows.targets[start + lane],
                        other: s.first + k,
                    });
                }
            }
            for (k, v) in scratch.out.iter().enumerate() {
                for (lane, a) in (start..end).enumerate() {
                    block[k * m + a] = v.lane(lane).dot(&rows.normals[a]);
                }
            }
        }
        // A strip that sheds no wake trades its trailing-edge tangency for a zero total
        // circulation (AVL's NOWAKE), so that its horseshoes' legs cancel beyond it.
        for (a, sum) in rows.sums.iter().enumerate() {
            if let Some(range) = sum {
                for k in 0..count {
                    block[k * m + a] = if range.contains(&(s.first + k)) { 1.0 } else { 0.0 };
                }
            }
        }
        Ok(())
    }

    /// The influence matrix restricted to the control points `targets` (rows, in that order) and all
    /// horseshoes (columns). Assembled in parallel over strips, each writing its own columns.
    fn columns(&self, lattice: &Lattice, tolerance: f64, targets: &[usize]) -> Result<Mat<f64>> {
        let rows = self.rows(lattice, targets);
        let mut matrix = Mat::zeros(targets.len(), lattice.len());
        // The strips cover the columns in order.
        let mut pieces = Vec::with_capacity(self.strips.len());
        let mut rest = matrix.as_mut();
        for s in &self.strips {
            let (piece, tail) = rest.split_at_col_mut(s.left.len() - 1);
            pieces.push(piece);
            rest = tail;
        }
        pieces.into_par_iter().enumerate().try_for_each_init(
            || (Scratch::default(), Vec::new()),
            |(scratch, block), (strip, mut piece)| {
                self.strip_block(strip, &rows, tolerance, scratch, block)?;
                for (k, column) in block.chunks_exact(rows.targets.len().max(1)).enumerate() {
                    contiguous(piece.rb_mut().col_mut(k)).copy_from_slice(column);
                }
                Ok::<(), PanelError>(())
            },
        )?;
        Ok(matrix)
    }

    /// The panels of the strip whose trailing-edge panel `j` is, when that strip sheds no wake
    /// (its row holds the strip's total circulation to zero instead of tangency).
    fn without_equation(&self, lattice: &Lattice, j: usize) -> Option<std::ops::Range<usize>> {
        let strip = &lattice.strips[lattice.panels[j].strip];
        (!self.strips[lattice.panels[j].strip].wake && strip.panels.end == j + 1).then(|| strip.panels.clone())
    }

    /// The full influence matrix.
    fn matrix(&self, lattice: &Lattice, tolerance: f64) -> Result<Mat<f64>> {
        self.columns(lattice, tolerance, &(0..lattice.len()).collect::<Vec<_>>())
    }

    /// Factorises the full system, or its symmetric and antisymmetric halves.
    fn factorise(&self, lattice: &Lattice, tolerance: f64, use_symmetry: bool, mixed: bool) -> Result<System> {
        let lu = |m: Mat<f64>| if mixed { DenseLu::new(m) } else { DenseLu::with_precision(m, Precision::Double) };
        let n = lattice.len();
        let panels = &lattice.panels;
        if !(use_symmetry && lattice.is_symmetric()) {
            return Ok(System::Full(lu(self.matrix(lattice, tolerance)?)?));
        }
        let image: Vec<usize> = panels.iter().map(|p| p.mirror.expect("symmetric lattice")).collect();
        let right: Vec<usize> = (0..n).filter(|&i| image[i] != i && panels[i].control_point.y > 0.0).collect();
        let plane: Vec<usize> = (0..n).filter(|&i| image[i] == i).collect();
        let representatives: Vec<usize> = right.iter().chain(&plane).copied().collect();
        let (symmetric, antisymmetric) = self.halves(lattice, tolerance, &representatives, &image, right.len())?;
        // The two halves factorise side by side: at half size one LU does not fill both cores.
        let (a, b) = rayon::join(|| lu(symmetric), || lu(antisymmetric));
        let (a, b) = (a?, b?);
        Ok(System::Mirror(Box::new(MirrorSystem { symmetric: a, antisymmetric: b, right, image, plane })))
    }

    /// A symmetric lattice's two halves, assembled in parallel without the full rows: with $A$ the
    /// influence on the `representatives` (the `nr` control points of the right half, then those
    /// in the plane), the symmetric half's column $b$ is $A_{:nr,\,i} + A_{:nr,\,i'}$ for the
    /// right panel $i$ and its image $i'$, and the antisymmetric half's is $A_{i} - A_{i'}$, or
    /// $A_i$ for a panel in the plane.
    fn halves(
        &self,
        lattice: &Lattice,
        tolerance: f64,
        representatives: &[usize],
        image: &[usize],
        nr: usize,
    ) -> Result<(Mat<f64>, Mat<f64>)> {
        let rows = self.rows(lattice, representatives);
        let m = representatives.len();
        let (mut symmetric, mut antisymmetric) = (Mat::zeros(nr, nr), Mat::zeros(m, m));
        // Tasks of consecutive columns whose panels share a strip (a strip's panels are
        // consecutive): their symmetric columns (none for the plane) and antisymmetric ones.
        let mut tasks = Vec::new();
        let (mut sym, mut anti) = (symmetric.as_mut(), antisymmetric.as_mut());
        let mut b = 0;
        while b < m {
            let strip = lattice.panels[representatives[b]].strip;
            let paired = b < nr;
            let limit = if paired { nr } else { m };
            let end = (b..limit).find(|&c| lattice.panels[representatives[c]].strip != strip).unwrap_or(limit);
            let (a, rest) = anti.split_at_col_mut(end - b);
            anti = rest;
            let s = if paired {
                let (s, rest) = sym.split_at_col_mut(end - b);
                sym = rest;
                Some(s)
            } else {
                None
            };
            tasks.push((b, strip, s, a));
            b = end;
        }
        tasks.into_par_iter().try_for_each_init(
            || (Scratch::default(), Vec::new(), Vec::new(), None),
            |(scratch, block, images, held), (first, strip, mut sym, mut anti)| {
                self.strip_block(strip, &rows, tolerance, scratch, block)?;
                let own = self.strips[strip].first;
                for c in 0..anti.ncols() {
                    let i = representatives[first + c];
                    let p = &block[(i - own) * m..(i - own + 1) * m];
                    let a = contiguous(anti.rb_mut().col_mut(c));
                    let Some(sym) = sym.as_mut() else {
                        a.copy_from_slice(p);
                        continue;
                    };
                    // The image's strip, evaluated once for its run of columns.
                    let other = lattice.panels[image[i]].strip;
                    if *held != Some(other) {
                        self.strip_block(other, &rows, tolerance, scratch, images)?;
                        *held = Some(other);
                    }
                    let k = image[i] - self.strips[other].first;
                    let q = &images[k * m..(k + 1) * m];
                    for (a, (p, q)) in a.iter_mut().zip(p.iter().zip(q)) {
                        *a = p - q;
                    }
                    for (s, (p, q)) in contiguous(sym.rb_mut().col_mut(c)).iter_mut().zip(p.iter().zip(q)) {
                        *s = p + q;
                    }
                }
                Ok::<(), PanelError>(())
            },
        )?;
        Ok((symmetric, antisymmetric))
    }
}

/// The rows of an influence block ([`Horseshoes::rows`]).
struct Rows {
    targets: Vec<usize>,
    points: Vec<Vector3<f64>>,
    normals: Vec<Vector3<f64>>,
    components: Vec<usize>,
    /// For a row that holds a wakeless strip's total circulation, that strip's panels.
    sums: Vec<Option<std::ops::Range<usize>>>,
}

/// A column of a faer matrix as a slice (an owned matrix's columns are contiguous).
fn contiguous(column: faer::ColMut<'_, f64>) -> &mut [f64] {
    column.try_as_col_major_mut().expect("contiguous column").as_slice_mut()
}

/// Solves the columns of `rhs` that are not all zero (a symmetric flow's antisymmetric half, and
/// the reverse, is zero: its solution is zero without a solve).
fn solve_live_columns(lu: &DenseLu, rhs: &mut Mat<f64>) {
    let live: Vec<usize> = (0..rhs.ncols()).filter(|&c| (0..rhs.nrows()).any(|i| rhs[(i, c)] != 0.0)).collect();
    if live.len() == rhs.ncols() {
        lu.solve_in_place(rhs);
    } else if !live.is_empty() {
        let mut compact = Mat::from_fn(rhs.nrows(), live.len(), |i, c| rhs[(i, live[c])]);
        lu.solve_in_place(&mut compact);
        for (c, &column) in live.iter().enumerate() {
            for i in 0..rhs.nrows() {
                rhs[(i, column)] = compact[(i, c)];
            }
        }
    }
}

/// How the linear system is solved.
#[derive(Debug)]
enum System {
    Full(DenseLu),
    Mirror(Box<MirrorSystem>),
}

/// The symmetric and antisymmetric halves of a symmetric lattice's system.
#[derive(Debug)]
struct MirrorSystem {
    right: Vec<usize>,
    image: Vec<usize>,
    plane: Vec<usize>,
    symmetric: DenseLu,
    antisymmetric: DenseLu,
}

/// A vortex-lattice model of an aircraft, with its influence matrix factorised.
#[derive(Debug)]
pub struct VortexLattice {
    lattice: Lattice,
    reference: Reference,
    horseshoes: Horseshoes,
    system: System,
    leg_forces: bool,
    legs_as_avl: bool,
    linear_controls: bool,
    /// The velocity of every horseshoe at each force point of [`VortexLattice::force_targets`]
    /// by component (a target's n horseshoes after another's), when the options keep it or a flow basis asked for it.
    force_influence: std::sync::OnceLock<[Vec<f64>; 3]>,
    /// Slender bodies beside the surfaces ([`VortexLattice::with_bodies`]).
    bodies: Option<BodyInfluence>,
}

/// The body influence at the mirror image of a point: $R\,W\,\mathrm{diag}(R, -R)$ with $R$ the
/// reflection across y = 0.
fn reflect_influence(w: &Influence) -> Influence {
    let mut out = *w;
    out.row_mut(1).neg_mut();
    for c in [1, 3, 5] {
        out.column_mut(c).neg_mut();
    }
    out
}

/// The bodies and their velocity per unit onset at every control point and force point.
#[derive(Debug)]
struct BodyInfluence {
    bodies: Bodies,
    control: Vec<Influence>,
    force: Vec<Influence>,
}

/// The solution for one flow condition.
#[derive(Debug, Clone, PartialEq)]
pub struct VlmSolution {
    /// Horseshoe strengths, m²/s.
    pub gamma: Vec<f64>,
    /// Near-field loads on the whole aircraft.
    pub total: Loads,
    /// Near-field loads on each surface.
    pub surfaces: Vec<Loads>,
    /// Loads on each body ([`VortexLattice::with_bodies`]), in the totals.
    pub bodies: Vec<Loads>,
    /// The strips' viscous drag from their polars (AVL's `CDvis`), in the totals' drag.
    pub viscous_drag: f64,
    /// Loading of every strip.
    pub strips: Vec<StripLoad>,
    /// Far-field (Trefftz-plane) coefficients: lift and side force from the wake's circulation,
    /// $\rho\\,\mathbf V_\infty\times\sum_j G_j\\,\Delta\mathbf s_j$, and induced drag. Moments are not defined there (zero).
    pub trefftz: Coefficients,
    /// Span efficiency $e = (C_{L,ff}^2 + C_{Y,ff}^2) / (\pi A\\, C_{D,ff})$, with $A = b_\text{ref}^2/S_\text{ref}$, as AVL
    /// defines it (zero without lift).
    pub span_efficiency: f64,
}

/// The loading of one strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripLoad {
    /// Surface index.
    pub surface: usize,
    /// Leading-edge point midway across the strip (geometry axes), m.
    pub position: Vector3<f64>,
    /// Strip chord, m.
    pub chord: f64,
    /// Strip width, m.
    pub width: f64,
    /// $c\\,c_l$: the strip's force normal to the freestream in its own plane, per $q$ and width, m.
    pub ccl: f64,
    /// $c_l$.
    pub cl: f64,
    /// $c_d$: the strip's near-field force along the freestream per $q$ and its area (induced,
    /// and viscous where the strip has a polar).
    pub cd: f64,
    /// Its viscous part (AVL's `cdv`), zero without a polar.
    pub cdv: f64,
    /// $c_{m,c/4}$: the strip's moment about its quarter-chord point, about its spanwise axis
    /// (nose up positive), per $q$, its area and its chord.
    pub cm: f64,
}

impl VortexLattice {
    /// Assembles and factorises the influence matrix of `lattice` for coefficients on `reference`.
    pub fn new(lattice: Lattice, reference: Reference, options: VlmOptions) -> Result<Self> {
        if lattice.is_empty() {
            return Err(PanelError::Empty);
        }
        Self::assemble(lattice, reference, options)
    }

    /// A model of slender bodies alone, without lifting surfaces (an AVL file of a fuselage or a
    /// hull only): their loads and derivatives ([`VortexLattice::with_bodies`]).
    pub fn of_bodies(bodies: &[SlenderBody], reference: Reference, options: VlmOptions) -> Result<Self> {
        if bodies.iter().all(|b| b.nodes.len() < 2) {
            return Err(PanelError::Empty);
        }
        Self::assemble(Lattice::default(), reference, options.with_symmetry(false))?.with_bodies(bodies)
    }

    fn assemble(lattice: Lattice, reference: Reference, options: VlmOptions) -> Result<Self> {
        for (name, value) in [("area", reference.area), ("chord", reference.chord), ("span", reference.span)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PanelError::Reference { name, value });
            }
        }
        if reference.point.iter().any(|x| !x.is_finite()) {
            return Err(PanelError::Reference { name: "point", value: f64::NAN });
        }
        // The influence matrix and its factorisation (the split needs no more).
        check_memory(lattice.len(), if options.store_force_influence { 5.0 } else { 2.0 }, options.memory_limit)?;
        let stretch = Stretch::at(options.mach)?;
        let strips = lattice
            .strips
            .iter()
            .map(|s| {
                let panels = &lattice.panels[s.panels.clone()];
                let last = &panels[panels.len() - 1];
                let mut left: Vec<Vector3<f64>> = panels.iter().map(|p| p.bound[0]).collect();
                let mut right: Vec<Vector3<f64>> = panels.iter().map(|p| p.bound[1]).collect();
                left.push(last.corners[3]);
                right.push(last.corners[2]);
                let core = match options.core {
                    VortexCore::Uniform(fraction) => [fraction * reference.chord; 2],
                    VortexCore::Avl(k) => [1e-4 * s.width, (k * s.chord).max(2.0 * k * s.width)],
                };
                // Edges along x (AVL's chord-surface lattice) let each leg be one line.
                let along_x = |points: &[Vector3<f64>]| {
                    let scale = 1e-12 * (1.0 + points[0].norm());
                    points.iter().all(|p| (p.y - points[0].y).abs() <= scale && (p.z - points[0].z).abs() <= scale)
                };
                let straight = along_x(&left) && along_x(&right);
                StripVortices {
                    first: s.panels.start,
                    straight,
                    kernel_left: left.iter().map(|p| stretch.apply(p)).collect(),
                    kernel_right: right.iter().map(|p| stretch.apply(p)).collect(),
                    left,
                    right,
                    wake: lattice.surfaces[s.surface].wake,
                    component: lattice.surfaces[s.surface].component,
                    core2: core.map(|c| c * c),
                }
            })
            .collect();
        let trefftz_core = match options.core {
            VortexCore::Uniform(fraction) => fraction * reference.chord,
            VortexCore::Avl(_) => 0.0,
        };
        let horseshoes = Horseshoes { strips, trefftz_core, stretch };
        let system =
            horseshoes.factorise(&lattice, tolerance(&reference), options.use_symmetry, options.mixed_precision)?;
        let model = Self {
            lattice,
            reference,
            horseshoes,
            system,
            leg_forces: options.leg_forces,
            legs_as_avl: options.legs_as_avl,
            linear_controls: options.linear_controls,
            force_influence: std::sync::OnceLock::new(),
            bodies: None,
        };
        if options.store_force_influence {
            model.keep_force_influence();
        }
        Ok(model)
    }

    /// The lattice.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// This model with slender bodies beside its surfaces, as AVL models them ([`crate::body`]):
    /// their velocity enters the surfaces' tangency condition and their bound vortices' forces,
    /// and their own loads the totals and every derivative. Each body needs as many radii as
    /// nodes, at least two nodes, finite coordinates and radii that are not negative.
    pub fn with_bodies(mut self, bodies: &[SlenderBody]) -> Result<Self> {
        for b in bodies {
            let bad = |what: &str| Err(PanelError::Body { name: b.name.clone(), reason: what.to_string() });
            if b.nodes.len() != b.radii.len() || b.nodes.len() < 2 {
                return bad("needs at least two nodes and one radius a node");
            }
            if b.nodes.iter().flatten().any(|v| !v.is_finite()) || b.radii.iter().any(|r| !(r.is_finite() && *r >= 0.0))
            {
                return bad("a node is not finite or a radius is negative");
            }
        }
        let bodies = Bodies::new(bodies, self.reference.point, self.horseshoes.stretch);
        if bodies.is_empty() {
            self.bodies = None;
            return Ok(self);
        }
        let panels = &self.lattice.panels;
        // With the bodies and the lattice both symmetric about y = 0, a panel's image sees the
        // reflected field: W(Rx) = R W(x) diag(R, −R) (the rotation is an axial vector).
        let mirrored = bodies.is_symmetric() && self.lattice.is_symmetric();
        let evaluate = |point: &(dyn Fn(usize) -> Vector3<f64> + Sync)| -> Vec<Influence> {
            let own: Vec<Option<Influence>> = (0..panels.len())
                .into_par_iter()
                .map(|j| {
                    let image = panels[j].mirror.unwrap_or(j);
                    (!mirrored || image == j || point(j).y > 0.0).then(|| bodies.influence(&point(j)))
                })
                .collect();
            (0..panels.len())
                .map(|j| {
                    own[j].unwrap_or_else(|| reflect_influence(&own[panels[j].mirror.unwrap_or(j)].unwrap_or_default()))
                })
                .collect()
        };
        let control = evaluate(&|j| panels[j].control_point);
        let force = evaluate(&|j| panels[j].force_point);
        self.bodies = Some(BodyInfluence { bodies, control, force });
        Ok(self)
    }

    /// The reference quantities.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// Number of horseshoe vortices (unknowns).
    pub fn len(&self) -> usize {
        self.lattice.len()
    }

    /// Always false: a model has at least one vortex.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The full influence matrix $A_{ji} = \mathbf v_i(\mathbf c_j)\cdot\mathbf n_j$ (assembled afresh;
    /// the solver itself keeps only its factorisation).
    pub fn influence_matrix(&self) -> Result<Mat<f64>> {
        self.horseshoes.matrix(&self.lattice, tolerance(&self.reference))
    }

    /// The surfaces panelled more coarsely than recommended ([`crate::resolution`]).
    pub fn resolution_warnings(&self) -> Vec<crate::resolution::ResolutionWarning> {
        crate::resolution::lattice_warnings(&self.lattice)
    }

    /// Whether the solver uses the symmetric/antisymmetric split.
    pub fn uses_symmetry(&self) -> bool {
        matches!(self.system, System::Mirror(_))
    }

    /// Solves $A\Gamma = b$ for every column of `rhs` (n × k).
    fn solve_columns(&self, mut rhs: Mat<f64>) -> Mat<f64> {
        match &self.system {
            System::Full(lu) => {
                lu.solve_in_place(&mut rhs);
                rhs
            }
            System::Mirror(mirror) => {
                let MirrorSystem { right, image, plane, symmetric, antisymmetric } = mirror.as_ref();
                let (nr, np, k) = (right.len(), plane.len(), rhs.ncols());
                let mut s = Mat::from_fn(nr, k, |a, c| 0.5 * (rhs[(right[a], c)] + rhs[(image[right[a]], c)]));
                let mut d = Mat::from_fn(nr + np, k, |a, c| {
                    if a < nr {
                        0.5 * (rhs[(right[a], c)] - rhs[(image[right[a]], c)])
                    } else {
                        rhs[(plane[a - nr], c)]
                    }
                });
                // Side by side: each half's refinement reads its matrix, and one core does not
                // fill the memory's bandwidth.
                rayon::join(|| solve_live_columns(symmetric, &mut s), || solve_live_columns(antisymmetric, &mut d));
                for c in 0..k {
                    for a in 0..nr {
                        rhs[(right[a], c)] = s[(a, c)] + d[(a, c)];
                        rhs[(image[right[a]], c)] = s[(a, c)] - d[(a, c)];
                    }
                    for a in 0..np {
                        rhs[(plane[a], c)] = d[(nr + a, c)];
                    }
                }
                rhs
            }
        }
    }

    /// The panel normals with the flow's control deflections applied.
    fn deflected_normals(&self, flow: &FlowCondition) -> Result<Vec<Vector3<f64>>> {
        let linear = self.linear_controls;
        crate::flow::deflected_normals(
            self.lattice.panels.iter().map(|p| p.normal),
            &self.lattice.controls,
            flow,
            linear,
        )
    }

    /// Solves for one flow condition.
    pub fn solve(&self, flow: &FlowCondition) -> Result<VlmSolution> {
        Ok(self.solve_with(flow, &[], None)?.0)
    }

    /// Solves for one flow condition while the surfaces move in the body frame (a morph): the
    /// tangency condition and the forces see the air relative to each moving point,
    /// $\mathbf V_\text{onset} - \mathbf v_\text{surface}$. The motion must be of this lattice's panels.
    pub fn solve_moving(&self, flow: &FlowCondition, motion: &SurfaceMotion) -> Result<VlmSolution> {
        Ok(self.solve_with(flow, &[], Some(motion))?.0)
    }

    /// Solves for one flow condition and the stability and control derivatives about it.
    pub fn derivatives(&self, flow: &FlowCondition) -> Result<(VlmSolution, StabilityDerivatives)> {
        self.derivatives_with(flow, None)
    }

    /// [`VortexLattice::derivatives`] while the surfaces move ([`VortexLattice::solve_moving`]).
    pub fn derivatives_moving(
        &self,
        flow: &FlowCondition,
        motion: &SurfaceMotion,
    ) -> Result<(VlmSolution, StabilityDerivatives)> {
        self.derivatives_with(flow, Some(motion))
    }

    fn derivatives_with(
        &self,
        flow: &FlowCondition,
        motion: Option<&SurfaceMotion>,
    ) -> Result<(VlmSolution, StabilityDerivatives)> {
        let controls: Vec<Variable> = (0..self.lattice.controls.len()).map(Variable::Control).collect();
        let mut variables =
            vec![Variable::Alpha, Variable::Beta, Variable::Rate(0), Variable::Rate(1), Variable::Rate(2)];
        variables.extend(controls);
        let (solution, d, control_trefftz_drag) = self.solve_with(flow, &variables, motion)?;
        let (v, r) = (flow.airspeed, &self.reference);
        let per_rate = |c: Coefficients, length: f64| c.scaled(2.0 * v / length);
        let alpha = d[0];
        let static_margin = crate::loads::static_margin(&alpha);
        Ok((
            solution,
            StabilityDerivatives {
                alpha,
                beta: d[1],
                roll_rate: per_rate(d[2], r.span),
                pitch_rate: per_rate(d[3], r.chord),
                yaw_rate: per_rate(d[4], r.span),
                controls: self.lattice.controls.iter().zip(&d[5..]).map(|(g, c)| (g.name.clone(), *c)).collect(),
                control_trefftz_drag,
                neutral_point: r.point.x + static_margin * r.chord,
                static_margin,
            },
        ))
    }

    fn solve_with(
        &self,
        flow: &FlowCondition,
        variables: &[Variable],
        motion: Option<&SurfaceMotion>,
    ) -> Result<(VlmSolution, Vec<Coefficients>, Vec<f64>)> {
        flow.validate()?;
        let normals = self.deflected_normals(flow)?;
        let n = self.len();
        if motion.is_some_and(|m| m.len() != n) {
            return Err(PanelError::Motion("the motion is of another lattice"));
        }
        let onset = Onset::new(flow, self.reference.point);
        let gamma = self.solve_columns(self.right_hand_sides(&onset, &normals, variables, motion));
        if (0..n).any(|i| (0..=variables.len()).any(|c| !gamma[(i, c)].is_finite())) {
            return Err(PanelError::NonFinite("circulation"));
        }
        let mut loads = self.horseshoe_loads(&onset, &gamma, variables, motion, flow.density);
        let forces: Vec<Vector3<f64>> = loads.iter().map(|l| l[0].0).collect();
        // Each strip's viscous force joins its first panel's loads (its moment taken at the
        // strip's quarter chord), so the totals, surfaces and derivatives hold it.
        let viscous = self.viscous_loads(&onset, &loads, variables, flow);
        for (k, v) in &viscous {
            let first = self.lattice.strips[*k].panels.start;
            for (l, (f, m)) in loads[first].iter_mut().zip(v) {
                *l = (l.0 + f, l.1 + m);
            }
        }
        let body_loads = self.bodies.as_ref().map_or_else(Vec::new, |b| {
            let motions = column_motions(&onset, variables);
            b.bodies.loads(&motions[0], &motions[1..], flow.density)
        });
        let sum = |c: usize, range: std::ops::Range<usize>| {
            range.fold((Vector3::zeros(), Vector3::zeros()), |(f, m), i| (f + loads[i][c].0, m + loads[i][c].1))
        };
        // The totals and their derivatives hold the surfaces whose loads count (AVL's NOLOAD).
        let loaded: Vec<std::ops::Range<usize>> = self.loaded_surfaces().collect();
        let total_of = |c: usize| {
            let surfaces = loaded.iter().fold((Vector3::zeros(), Vector3::zeros()), |(f, m), r| {
                let (df, dm) = sum(c, r.clone());
                (f + df, m + dm)
            });
            body_loads.iter().fold(surfaces, |(f, m), b| (f + b[c].0, m + b[c].1))
        };
        let (force, moment) = total_of(0);
        let total = Loads::new(force, moment, flow, &self.reference);
        let surfaces = self.lattice.surfaces.iter().map(|s| {
            let (f, m) = sum(0, s.panels.clone());
            Loads::new(f, m, flow, &self.reference)
        });
        let q = flow.dynamic_pressure();
        let base = Frame::new(flow.alpha);
        let derivatives = variables
            .iter()
            .enumerate()
            .map(|(c, &variable)| {
                let (df, dm) = total_of(c + 1);
                let d = base.coefficients(&df, &dm, q, &self.reference);
                // The stability axes turn with α (not with β): the loads' own change of frame.
                if variable == Variable::Alpha {
                    d.plus(Frame::d_alpha(flow.alpha).coefficients(&force, &moment, q, &self.reference))
                } else {
                    d
                }
            })
            .collect();
        let gamma0: Vec<f64> = (0..n).map(|i| gamma[(i, 0)]).collect();
        let mut viscous_forces = vec![Vector3::zeros(); self.lattice.strips.len()];
        for (k, v) in &viscous {
            viscous_forces[*k] = v[0].0;
        }
        let strips = self.strip_loads(&forces, &viscous_forces, flow);
        let x_stability = Vector3::new(flow.alpha.cos(), 0.0, flow.alpha.sin());
        let viscous_drag = viscous
            .iter()
            .filter(|(k, _)| self.lattice.surfaces[self.lattice.strips[*k].surface].load)
            .map(|(_, v)| v[0].0.dot(&x_stability))
            .sum::<f64>()
            / (q * self.reference.area);
        let wakes = self.trefftz_strips(&gamma0);
        let trefftz = trefftz_plane(&wakes, flow, &self.reference, self.horseshoes.trefftz_core);
        let control_drag = self.control_trefftz_drag(&wakes, &gamma, variables, flow);
        let finite = |c: &Coefficients| c.values().iter().all(|v| v.is_finite());
        if !finite(&total.coefficients) {
            return Err(PanelError::NonFinite("the loads"));
        }
        if !finite(&trefftz) {
            return Err(PanelError::NonFinite("the Trefftz-plane coefficients"));
        }
        let aspect = self.reference.span.powi(2) / self.reference.area;
        let solution = VlmSolution {
            gamma: gamma0,
            total,
            surfaces: surfaces.collect(),
            bodies: body_loads.iter().map(|b| Loads::new(b[0].0, b[0].1, flow, &self.reference)).collect(),
            viscous_drag,
            strips,
            trefftz,
            span_efficiency: span_efficiency(&trefftz, aspect),
        };
        Ok((solution, derivatives, control_drag))
    }

    /// The tangency condition's right-hand sides: the onset flow through each control point
    /// (column 0), and its rate with respect to each variable (a control's: the normal's turn).
    fn right_hand_sides(
        &self,
        onset: &Onset,
        normals: &[Vector3<f64>],
        variables: &[Variable],
        motion: Option<&SurfaceMotion>,
    ) -> Mat<f64> {
        let panels = &self.lattice.panels;
        // Taken once, not at every entry: the rows that hold a strip's circulation instead of
        // tangency, and each column's onset (freestream and rotation) for the bodies' velocity.
        let silent: Vec<bool> =
            (0..self.len()).map(|j| self.horseshoes.without_equation(&self.lattice, j).is_some()).collect();
        let motions = column_motions(onset, variables);
        Mat::from_fn(self.len(), 1 + variables.len(), |j, c| {
            if silent[j] {
                return 0.0;
            }
            let p = &panels[j].control_point;
            let sees = self.lattice.surfaces[panels[j].surface].freestream_angles;
            // The bodies' velocity acts on every surface, NOALBE or not (as in AVL).
            let body =
                |column: usize| self.bodies.as_ref().map_or(Vector3::zeros(), |b| b.control[j] * motions[column]);
            let air = body(0) + self.surface_air(onset, j, motion);
            if c == 0 {
                return -air.dot(&normals[j]);
            }
            match variables[c - 1] {
                Variable::Control(g) => self.lattice.controls[g]
                    .panels
                    .iter()
                    .filter(|cp| cp.panel == j)
                    // The normal's rate: the hinge turns the deflected normal (or, to first
                    // order, the undeflected one).
                    .map(|cp| {
                        let n = if self.linear_controls { panels[j].normal } else { normals[j] };
                        -air.dot(&(cp.gain * cp.axis.normalize().cross(&n)))
                    })
                    .sum(),
                v => {
                    let rate = if sees { onset.rate(v, p) } else { Vector3::zeros() };
                    -(rate + body(c)).dot(&normals[j])
                }
            }
        })
    }

    /// The panels of the surfaces whose loads count in the totals (not AVL's NOLOAD).
    fn loaded_surfaces(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        self.lattice.surfaces.iter().filter(|s| s.load).map(|s| s.panels.clone())
    }

    /// Whether each panel's loads count in the totals ([`VortexLattice::loaded_surfaces`]).
    fn loaded_panels(&self) -> Vec<bool> {
        let mut loaded = vec![false; self.len()];
        for range in self.loaded_surfaces() {
            loaded[range].fill(true);
        }
        loaded
    }

    /// The air at control point `j` relative to its surface, without the bodies: the onset flow, less
    /// the surface's own velocity in a motion. A surface that does not see the freestream's angles
    /// and rates (AVL's NOALBE) feels only its own motion (and the induced flow).
    fn surface_air(&self, onset: &Onset, j: usize, motion: Option<&SurfaceMotion>) -> Vector3<f64> {
        let panel = &self.lattice.panels[j];
        let surface_velocity = motion.map_or(Vector3::zeros(), |m| m.control(j));
        if self.lattice.surfaces[panel.surface].freestream_angles {
            onset.relative(&panel.control_point, surface_velocity)
        } else {
            -surface_velocity
        }
    }

    /// Near-field forces and moments of every horseshoe (its bound segment with the total
    /// velocity, its legs' parts on the surface with the onset flow only), and their rates: for
    /// each horseshoe, one (force, moment) per column of `gamma`.
    fn horseshoe_loads(
        &self,
        onset: &Onset,
        gamma: &Mat<f64>,
        variables: &[Variable],
        motion: Option<&SurfaceMotion>,
        rho: f64,
    ) -> Vec<Columns> {
        let reference = onset.reference;
        let induced = self.induced_at_force_points(gamma);
        let motions = column_motions(onset, variables);
        (0..self.len())
            .map(|i| {
                let p = &self.lattice.panels[i];
                let (mid, l) = (p.force_point, p.bound[1] - p.bound[0]);
                let body =
                    |column: usize| self.bodies.as_ref().map_or(Vector3::zeros(), |b| b.force[i] * motions[column]);
                let v0 =
                    onset.relative(&mid, motion.map_or(Vector3::zeros(), |m| m.force(i))) + induced[i][0] + body(0);
                let legs = if self.leg_forces { self.leg_pieces(i, motion) } else { Vec::new() };
                let mut out = Vec::with_capacity(1 + variables.len());
                for c in 0..=variables.len() {
                    let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
                    let mut add = |point: &Vector3<f64>, force: Vector3<f64>| {
                        f += force;
                        m += (point - reference).cross(&force);
                    };
                    if c == 0 {
                        add(&mid, rho * gamma[(i, 0)] * v0.cross(&l));
                        for (point, piece, velocity) in &legs {
                            add(point, rho * gamma[(i, 0)] * onset.relative(point, *velocity).cross(piece));
                        }
                    } else {
                        let variable = variables[c - 1];
                        let dv = onset.rate(variable, &mid) + induced[i][c] + body(c);
                        add(&mid, rho * (gamma[(i, c)] * v0.cross(&l) + gamma[(i, 0)] * dv.cross(&l)));
                        for (point, piece, velocity) in &legs {
                            let (v, dv) = (onset.relative(point, *velocity), onset.rate(variable, point));
                            add(point, rho * (gamma[(i, c)] * v.cross(piece) + gamma[(i, 0)] * dv.cross(piece)));
                        }
                    }
                    out.push((f, m));
                }
                out
            })
            .collect()
    }

    /// The Trefftz drag's rate for each control variable: the drag is quadratic in the
    /// circulation, so its rate is the cross terms of the base and the control's columns.
    fn control_trefftz_drag(
        &self,
        wakes: &[TrefftzStrip],
        gamma: &Mat<f64>,
        variables: &[Variable],
        flow: &FlowCondition,
    ) -> Vec<f64> {
        let g0: Vec<f64> = wakes.iter().map(|w| w.circulation).collect();
        let core = self.horseshoes.trefftz_core;
        let qs = flow.dynamic_pressure() * self.reference.area;
        variables
            .iter()
            .enumerate()
            .filter(|(_, v)| matches!(v, Variable::Control(_)))
            .map(|(c, _)| {
                let column: Vec<f64> = (0..self.len()).map(|i| gamma[(i, c + 1)]).collect();
                let dg: Vec<f64> = self.trefftz_strips(&column).iter().map(|w| w.circulation).collect();
                flow.density * (trefftz_drag(wakes, &g0, &dg, core) + trefftz_drag(wakes, &dg, &g0, core)) / qs
            })
            .collect()
    }

    /// The parts of horseshoe `i`'s trailing legs that lie on the surface, from its bound segment to
    /// the trailing edge, as (middle, vector along the circulation's sense, the middle's velocity
    /// in a motion).
    fn leg_pieces(&self, i: usize, motion: Option<&SurfaceMotion>) -> Vec<LegPiece> {
        let strip = &self.horseshoes.strips[self.lattice.panels[i].strip];
        let (row, n) = (i - strip.first, strip.left.len() - 1);
        // The velocities of the strip's edge points, in the order of `strip.left` and `strip.right`.
        let edge = |m: usize, side: usize| match motion {
            None => Vector3::zeros(),
            Some(motion) if m < n => motion.bound(strip.first + m)[side],
            Some(motion) => motion.trailing(strip.first + n - 1)[side],
        };
        if self.legs_as_avl {
            // One piece along x a leg, from the bound vortex's end to the trailing edge.
            let piece = |from: Vector3<f64>, to: Vector3<f64>| Vector3::new(0.5 * (from.x + to.x), from.y, from.z);
            let (l0, ln, r0, rn) = (strip.left[row], strip.left[n], strip.right[row], strip.right[n]);
            return vec![
                (piece(l0, ln), Vector3::new(l0.x - ln.x, 0.0, 0.0), 0.5 * (edge(row, 0) + edge(n, 0))),
                (piece(r0, rn), Vector3::new(rn.x - r0.x, 0.0, 0.0), 0.5 * (edge(row, 1) + edge(n, 1))),
            ];
        }
        let mut pieces = Vec::with_capacity(2 * (n - row));
        for m in row..n {
            let (l0, l1, r0, r1) = (strip.left[m], strip.left[m + 1], strip.right[m], strip.right[m + 1]);
            pieces.push((0.5 * (l0 + l1), l0 - l1, 0.5 * (edge(m, 0) + edge(m + 1, 0))));
            pieces.push((0.5 * (r0 + r1), r1 - r0, 0.5 * (edge(m, 1) + edge(m + 1, 1))));
        }
        pieces
    }

    /// The velocity induced at every bound segment's force point by each column of strengths,
    /// `[panel][column]`. On a symmetric lattice only the right half and the plane are evaluated:
    /// at the image $j'$ of $j$, $\mathbf v(\mathbf m_{j'}) = R\sum_i \gamma'_i\mathbf v_i(\mathbf m_j)$ with $R$ the
    /// reflection, $\gamma'_i = \gamma_{i'}$ for a pair and $-\gamma_i$ for a panel in the plane.
    fn induced_at_force_points(&self, gamma: &Mat<f64>) -> Vec<Velocities> {
        let (n, k) = (self.len(), gamma.ncols());
        let panels = &self.lattice.panels;
        let mirror = self.mirror();
        let targets = self.force_targets();
        let stretch = self.horseshoes.stretch;
        // The strengths to sum: every column, then (for a mirrored lattice) γ'ᵢ for the images,
        // the partner's strength, negated for a panel in the plane. A symmetric column's images
        // are its own strengths and an antisymmetric one's their negatives, exactly: their sums
        // are the column's own, and are not evaluated again.
        let mut columns: Vec<Vec<f64>> = (0..k).map(|c| (0..n).map(|i| gamma[(i, c)]).collect()).collect();
        let images: Vec<Image> = mirror.map_or_else(Vec::new, |m| {
            (0..k)
                .map(|c| {
                    let image: Vec<f64> =
                        (0..n).map(|i| if m.image[i] == i { -gamma[(i, c)] } else { gamma[(m.image[i], c)] }).collect();
                    if image == columns[c] {
                        Image { column: c, negated: false }
                    } else if image.iter().map(|v| -v).eq(columns[c].iter().copied()) {
                        Image { column: c, negated: true }
                    } else {
                        columns.push(image);
                        Image { column: columns.len() - 1, negated: false }
                    }
                })
                .collect()
        });
        let width = columns.len();
        // A target's sums of every column, then the images' (reflected, for the image target).
        let reflect = |v: Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
        let split = |j: usize, sums: Velocities| -> (usize, Velocities, Option<Velocities>) {
            let image = mirror.filter(|m| m.image[j] != j).map(|_| {
                images
                    .iter()
                    .map(|&Image { column, negated }| {
                        let v = reflect(sums[column]);
                        if negated {
                            -v
                        } else {
                            v
                        }
                    })
                    .collect()
            });
            let mut direct = sums;
            direct.truncate(k);
            (j, direct, image)
        };
        if let Some(stored) = self.force_influence.get() {
            // The sums are the stored influence times the strengths, per component.
            let [x, y, z] = stored.each_ref().map(|t| {
                let mut out = vec![0.0; targets.len() * width];
                kernel::table_products(t, n, &columns, &mut out);
                out
            });
            let evaluated = targets
                .iter()
                .enumerate()
                .map(|(a, &j)| {
                    let at = |c: usize| a * width + c;
                    split(j, (0..width).map(|c| Vector3::new(x[at(c)], y[at(c)], z[at(c)])).collect())
                })
                .collect();
            return Self::by_panel(n, mirror, evaluated);
        }
        // Row-major, so that the accumulation below reads a horseshoe's strengths contiguously.
        let weights: Vec<f64> = (0..n).flat_map(|i| columns.iter().map(move |c| c[i])).collect();
        let chunks: Vec<&[usize]> = targets.chunks(LANES).collect();
        let evaluated: Vec<Vec<(usize, Velocities, Option<Velocities>)>> = chunks
            .par_iter()
            .map_init(Scratch::default, |scratch, chunk| {
                let mids: Vec<Vector3<f64>> = chunk.iter().map(|&j| stretch.apply(&panels[j].force_point)).collect();
                let wide = Wide::gather(&mids);
                let components: Vec<usize> = chunk.iter().map(|&j| component_of(&self.lattice, j)).collect();
                let lanes = gather_components(&components);
                let mut sums = vec![Wide::default(); width];
                for s in &self.horseshoes.strips {
                    self.horseshoes.strip_wide(s, &wide, &lanes, scratch, None);
                    let rows = s.first..s.first + scratch.out.len();
                    kernel::accumulate_rows(&mut sums, &scratch.out, &weights[rows.start * width..rows.end * width]);
                }
                chunk
                    .iter()
                    .enumerate()
                    .map(|(lane, &j)| split(j, sums.iter().map(|w| stretch.apply(&w.lane(lane))).collect()))
                    .collect()
            })
            .collect();
        Self::by_panel(n, mirror, evaluated.into_iter().flatten().collect())
    }

    /// The induced velocities of the evaluated targets, and of their images, by panel.
    fn by_panel(
        n: usize,
        mirror: Option<&MirrorSystem>,
        evaluated: Vec<(usize, Velocities, Option<Velocities>)>,
    ) -> Vec<Velocities> {
        let mut out = vec![Vec::new(); n];
        for (j, direct, image) in evaluated {
            out[j] = direct;
            if let (Some(m), Some(image)) = (mirror, image) {
                out[m.image[j]] = image;
            }
        }
        out
    }

    /// The symmetric split, if the system uses it.
    fn mirror(&self) -> Option<&MirrorSystem> {
        match &self.system {
            System::Mirror(m) => Some(m.as_ref()),
            System::Full(_) => None,
        }
    }

    /// The panels whose force points are evaluated: all, or on a symmetric lattice the right half
    /// and the plane (the rest are their images).
    fn force_targets(&self) -> Vec<usize> {
        match self.mirror() {
            Some(m) => m.right.iter().chain(&m.plane).copied().collect(),
            None => (0..self.len()).collect(),
        }
    }

    /// Computes and keeps [`VortexLattice::force_influence`] (once): each later pass over the force
    /// points reads it instead of evaluating the kernel ([`VlmOptions::store_force_influence`]).
    pub(crate) fn keep_force_influence(&self) {
        self.force_influence.get_or_init(|| self.force_influence());
    }

    /// The velocity of every horseshoe (unit strength) at each of [`VortexLattice::force_targets`]'s
    /// force points, by component, a target's horseshoes after another's.
    fn force_influence(&self) -> [Vec<f64>; 3] {
        let (n, panels) = (self.len(), &self.lattice.panels);
        let targets = self.force_targets();
        let stretch = self.horseshoes.stretch;
        // Each chunk of targets writes its own rows of the three tables in place.
        // (A lattice of bodies alone has no targets: its chunk size is only kept nonzero.)
        let rows = (LANES * n).max(1);
        let [mut x, mut y, mut z] = [0, 1, 2].map(|_| vec![0.0; targets.len() * n]);
        x.par_chunks_mut(rows)
            .zip(y.par_chunks_mut(rows))
            .zip(z.par_chunks_mut(rows))
            .zip(targets.par_chunks(LANES))
            .for_each_init(Scratch::default, |scratch, (((x, y), z), chunk)| {
                let mids: Vec<Vector3<f64>> = chunk.iter().map(|&j| stretch.apply(&panels[j].force_point)).collect();
                let components: Vec<usize> = chunk.iter().map(|&j| component_of(&self.lattice, j)).collect();
                let (wide, lanes) = (Wide::gather(&mids), gather_components(&components));
                for s in &self.horseshoes.strips {
                    self.horseshoes.strip_wide(s, &wide, &lanes, scratch, None);
                    for (row, v) in scratch.out.iter().enumerate() {
                        for lane in 0..chunk.len() {
                            let v = stretch.apply(&v.lane(lane));
                            let at = lane * n + s.first + row;
                            (x[at], y[at], z[at]) = (v.x, v.y, v.z);
                        }
                    }
                }
            });
        [x, y, z]
    }

    /// The viscous force of every strip with a polar ([`morph_geometry::StripPolar`]), as AVL
    /// applies it: the strip's lift coefficient $c_l$ (its inviscid force along its lift direction,
    /// the stability x axis crossed with its spanwise axis, per $q$ and its area) and, for a
    /// tabulated polar, its Reynolds number $\rho |\mathbf V| c/\mu$ give $c_d(c_l, Re)$, and
    /// the force $\frac12\rho S c_d |\mathbf V|\mathbf V$ acts along the onset $\mathbf V$ (freestream and
    /// rotation) at the quarter-chord point of its control station. Its rates are exact through
    /// $c_l$'s rate (its force's, and its lift direction's turn with α) and the onset's, with the
    /// Reynolds number held (a rate changes a strip's speed by a small fraction, and the drag's
    /// dependence on Re is weak).
    /// `(strip, [(force, moment about the reference) per column])`.
    fn viscous_loads(
        &self,
        onset: &Onset,
        loads: &[Columns],
        variables: &[Variable],
        flow: &FlowCondition,
    ) -> Vec<(usize, Columns)> {
        let (q, half_rho) = (flow.dynamic_pressure(), 0.5 * flow.density);
        let (sa, ca) = flow.alpha.sin_cos();
        let (x_stability, d_x_stability) = (Vector3::new(ca, 0.0, sa), Vector3::new(-sa, 0.0, ca));
        let reference = onset.reference;
        self.lattice
            .strips
            .iter()
            .enumerate()
            .filter_map(|(k, strip)| {
                let polar = strip.polar.as_ref()?;
                let panel = &self.lattice.panels[strip.panels.start];
                let along = panel.bound[1] - panel.bound[0];
                let span = Vector3::new(0.0, along.y, along.z).try_normalize(1e-300)?;
                let raw = x_stability.cross(&span);
                let (lift_axis, raw_norm) = (raw.try_normalize(1e-300)?, raw.norm());
                let area = strip.chord * strip.width;
                let force_of = |c: usize| -> Vector3<f64> { strip.panels.clone().map(|i| loads[i][c].0).sum() };
                let f0 = force_of(0);
                let cl = f0.dot(&lift_axis) / (q * area);
                let point = strip.leading_edge + Vector3::new(0.25 * strip.chord, 0.0, 0.0);
                let v = onset.relative(&point, Vector3::zeros());
                let speed = v.norm();
                let (cd, cd_cl) = polar.drag(cl, flow.density * speed * strip.chord / flow.viscosity);
                let arm = point - reference;
                let mut out = Vec::with_capacity(1 + variables.len());
                let f = half_rho * area * cd * speed * v;
                out.push((f, arm.cross(&f)));
                for (c, &variable) in variables.iter().enumerate() {
                    let mut d_cl = force_of(c + 1).dot(&lift_axis);
                    if variable == Variable::Alpha {
                        let d_raw = d_x_stability.cross(&span);
                        let d_axis = (d_raw - lift_axis * lift_axis.dot(&d_raw)) / raw_norm;
                        d_cl += f0.dot(&d_axis);
                    }
                    let d_cl = d_cl / (q * area);
                    let dv = onset.rate(variable, &point);
                    let d_speed_v = speed * dv + v * (v.dot(&dv) / speed);
                    let df = half_rho * area * (cd_cl * d_cl * speed * v + cd * d_speed_v);
                    out.push((df, arm.cross(&df)));
                }
                Some((k, out))
            })
            .collect()
    }

    /// Each strip's loading from its panels' forces and its viscous force (at its quarter chord).
    fn strip_loads(&self, forces: &[Vector3<f64>], viscous: &[Vector3<f64>], flow: &FlowCondition) -> Vec<StripLoad> {
        let q = flow.dynamic_pressure();
        let drag = flow.freestream().normalize();
        self.lattice
            .strips
            .iter()
            .zip(viscous)
            .map(|(s, fv)| {
                let f: Vector3<f64> = s.panels.clone().map(|i| forces[i]).sum::<Vector3<f64>>() + fv;
                let panel = &self.lattice.panels[s.panels.start];
                // The strip's "up": its normal with the freestream part removed.
                let up = (panel.normal - drag * panel.normal.dot(&drag)).normalize();
                let ccl = f.dot(&up) / (q * s.width);
                // Its spanwise axis, the right way for a wing (pitch nose up positive).
                let along = (panel.bound[1] - panel.bound[0]).normalize();
                let along = if along.y < 0.0 { -along } else { along };
                let quarter = s.leading_edge + Vector3::new(0.25 * s.chord, 0.0, 0.0);
                let moment: Vector3<f64> =
                    s.panels.clone().map(|i| (self.lattice.panels[i].force_point - quarter).cross(&forces[i])).sum();
                let area = s.chord * s.width;
                StripLoad {
                    surface: s.surface,
                    position: s.leading_edge,
                    chord: s.chord,
                    width: s.width,
                    ccl,
                    cl: ccl / s.chord,
                    cd: f.dot(&drag) / (q * area),
                    cdv: fv.dot(&drag) / (q * area),
                    cm: moment.dot(&along) / (q * area * s.chord),
                }
            })
            .collect()
    }

    /// The wake strips of the Trefftz plane ([`trefftz_plane`]) for horseshoe strengths `gamma`: each
    /// strip's trailing legs with its total circulation, its normalwash taken at its control station.
    fn trefftz_strips(&self, gamma: &[f64]) -> Vec<TrefftzStrip> {
        self.horseshoes
            .strips
            .iter()
            .zip(&self.lattice.strips)
            // A surface whose loads do not count is out of the Trefftz plane too, as in AVL.
            .filter(|(s, strip)| s.wake && self.lattice.surfaces[strip.surface].load)
            .map(|(s, strip)| {
                let n = s.left.len() - 1;
                TrefftzStrip {
                    left: s.left[n],
                    right: s.right[n],
                    station: strip.station,
                    circulation: gamma[s.first..s.first + n].iter().sum(),
                }
            })
            .collect()
    }
}

/// $e = (C_{L,ff}^2 + C_{Y,ff}^2)/(\pi A C_{D,ff})$, zero where the Trefftz drag vanishes (no lift),
/// as AVL reports it.
fn span_efficiency(trefftz: &Coefficients, aspect: f64) -> f64 {
    let e = (trefftz.lift.powi(2) + trefftz.side.powi(2)) / (std::f64::consts::PI * aspect * trefftz.drag);
    if e.is_finite() {
        e
    } else {
        0.0
    }
}

/// The component of panel `j`'s surface.
fn component_of(lattice: &Lattice, j: usize) -> usize {
    lattice.surfaces[lattice.panels[j].surface].component
}

/// Up to eight components; missing lanes repeat the last (as [`Wide::gather`] does).
fn gather_components(components: &[usize]) -> [usize; LANES] {
    std::array::from_fn(|i| components[i.min(components.len() - 1)])
}

/// A piece of a trailing leg on the surface: its middle, its vector and its middle's velocity.
type LegPiece = (Vector3<f64>, Vector3<f64>, Vector3<f64>);

/// A force and a moment for each column (the loads, then their rate along each variable).
pub(crate) type Columns = Vec<(Vector3<f64>, Vector3<f64>)>;

/// Induced velocities, one per right-hand side.
type Velocities = Vec<Vector3<f64>>;

/// Where the sums of a column's mirror-image strengths come from: the column's own sums (a
/// symmetric column), their negatives (an antisymmetric one), or a column of their own.
#[derive(Debug, Clone, Copy)]
struct Image {
    /// The summed column that holds them.
    column: usize,
    /// Whether they are that column's negatives.
    negated: bool,
}

/// How close a control point may come to a bound segment: 1e-9 reference chords.
fn tolerance(reference: &Reference) -> f64 {
    1e-9 * reference.chord
}

/// The onset flow of a solve, its parts taken once (it is evaluated at every point of every leg):
/// the freestream, the body's rotation about the reference point, and their constant rates with
/// respect to α, β and the unit stability-axis rates.
struct Onset {
    freestream: Vector3<f64>,
    rotation: Vector3<f64>,
    reference: Vector3<f64>,
    freestream_rate: [Vector3<f64>; 2],
    unit_rotation: [Vector3<f64>; 3],
}

impl Onset {
    fn new(flow: &FlowCondition, reference: Vector3<f64>) -> Self {
        Self {
            freestream: flow.freestream(),
            rotation: flow.rotation(),
            reference,
            freestream_rate: [
                flow.airspeed * Frame::d_alpha_wind(flow.alpha, flow.beta),
                flow.airspeed * Frame::d_beta_wind(flow.alpha, flow.beta),
            ],
            unit_rotation: std::array::from_fn(|axis| flip(stability_to_body(flow.alpha, Vector3::ith(axis, 1.0)))),
        }
    }

    /// A steady onset of this freestream and rotation (no rates with respect to the variables).
    fn of_motion(freestream: Vector3<f64>, rotation: Vector3<f64>, reference: Vector3<f64>) -> Self {
        let zero = Vector3::zeros();
        Self { freestream, rotation, reference, freestream_rate: [zero; 2], unit_rotation: [zero; 3] }
    }

    /// The air relative to a point moving with the surface at `velocity`.
    #[inline]
    fn relative(&self, point: &Vector3<f64>, velocity: Vector3<f64>) -> Vector3<f64> {
        self.freestream - self.rotation.cross(&(point - self.reference)) - velocity
    }

    /// The freestream and the rotation (`None`), or their rates with respect to a variable.
    fn motion(&self, variable: Option<Variable>) -> Motion {
        let (v, w) = match variable {
            None => (self.freestream, self.rotation),
            Some(Variable::Alpha) => (self.freestream_rate[0], Vector3::zeros()),
            Some(Variable::Beta) => (self.freestream_rate[1], Vector3::zeros()),
            Some(Variable::Rate(axis)) => (Vector3::zeros(), self.unit_rotation[axis]),
            Some(Variable::Control(_)) => (Vector3::zeros(), Vector3::zeros()),
        };
        Motion::from_column_slice(&[v.x, v.y, v.z, w.x, w.y, w.z])
    }

    /// The rate of the onset flow at a point with respect to a variable.
    #[inline]
    fn rate(&self, variable: Variable, point: &Vector3<f64>) -> Vector3<f64> {
        match variable {
            Variable::Alpha => self.freestream_rate[0],
            Variable::Beta => self.freestream_rate[1],
            Variable::Rate(axis) => -self.unit_rotation[axis].cross(&(point - self.reference)),
            Variable::Control(_) => Vector3::zeros(),
        }
    }
}

/// The freestream and the rotation, stacked (geometry axes).
type Motion = nalgebra::SMatrix<f64, 6, 1>;

/// Each column's onset motion: the flow's (column 0), then its rate along each variable.
fn column_motions(onset: &Onset, variables: &[Variable]) -> Vec<Motion> {
    std::iter::once(None).chain(variables.iter().map(|&v| Some(v))).map(|v| onset.motion(v)).collect()
}

/// A flow variable to differentiate with respect to.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Variable {
    Alpha,
    Beta,
    /// Stability-axis rate 0 (p), 1 (q) or 2 (r).
    Rate(usize),
    Control(usize),
}
