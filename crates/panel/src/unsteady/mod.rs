//! An unsteady vortex-lattice method: vortex rings on surfaces that move and change shape, a wake
//! shed from their trailing edges at every step, and loads with the unsteady pressure term.
//!
//! The solver works in a frame through which the air streams at the airspeed $V$ along +x
//! (geometry axes: x aft, y right, z up); a [`Motion`] places the surfaces in it at each time and
//! gives their corners' velocities. Each surface carries rings laid a quarter panel aft of its
//! panels (Katz & Plotkin's arrangement, §13.12), so that a rigid surface in steady flow is the
//! steady lattice exactly. At each step $\Delta t$:
//!
//! 1. the wake's vertices move with the freestream ([`WakeModel::Prescribed`]) or with the local
//!    velocity ([`WakeModel::Free`]), the row shed last step to a quarter of the step's kinematic
//!    travel behind the trailing edge ([`SHED_FRACTION`]); a new row of wake rings joins the rings'
//!    trailing edge to that row;
//! 2. the rings' strengths satisfy no flow through the surface at the control points,
//!    $(\mathbf V_\infty + \mathbf v - \mathbf V_\text{surface})\cdot\mathbf n = 0$, with the newest wake
//!    row carrying its trailing-edge ring's strength (the Kutta condition, implicit in the step);
//!    older rows keep the strengths they were shed with (Kelvin's theorem);
//! 3. the force is the Kutta–Joukowski force on every bound segment in the flow relative to the
//!    moving surface, $\rho\\,\Gamma\\,(\mathbf V_\infty + \mathbf v - \mathbf V_\text{surface}) \times \mathbf l$, plus the
//!    unsteady pressure jump $\rho\\,\partial\Gamma/\partial t$ over the surface each ring covers along
//!    its normal (the trailing-edge ring's first three quarters: its last lies over the wake), the
//!    rate by second-order backward differences from the third step on (first-order before).
//!
//! ```
//! use morph_panel::unsteady::{RigidMotion, SurfaceGrid, UnsteadyLattice, UvlmOptions};
//! use morph_geometry::Reference;
//! use nalgebra::Vector3;
//!
//! // An impulsively started rectangular wing of aspect ratio 4 at 5°.
//! let grid = SurfaceGrid::rectangular(4.0, 1.0, 4, 12)?;
//! let quarter = Vector3::new(0.25, 0.0, 0.0);
//! let motion = RigidMotion::new(vec![grid], 5f64.to_radians(), quarter, quarter)?;
//! let reference = Reference { area: 4.0, chord: 1.0, span: 4.0, point: quarter };
//! let mut wing = UnsteadyLattice::new(motion, reference, UvlmOptions::new(10.0))?;
//! let history = wing.run_for(2.0)?; // 20 chords of travel
//! let lift: Vec<f64> = history.iter().map(|h| h.loads.coefficients.lift).collect();
//! // The first step carries the start's impulse; then the lift settles towards the steady
//! // lattice's 0.332, rising as the starting vortex recedes.
//! assert!(lift[0] > 2.0 * lift[5] && lift[79] > lift[20] && (lift[79] - 0.332).abs() < 0.003);
//! # Ok::<(), morph_panel::PanelError>(())
//! ```

mod grid;
mod motion;
mod sheet;
pub mod theory;
mod tree;

pub use grid::SurfaceGrid;
pub use motion::{Motion, RigidMotion, SurfaceState};

use crate::biot_savart::{reciprocal, segment_relative};
use crate::error::{PanelError, Result};
use crate::flow::FlowCondition;
use crate::linear::{check_memory, DenseLu, DEFAULT_MEMORY_LIMIT};
use crate::loads::Loads;
use crate::vortex_lattice::VortexCore;
use faer::Mat;
use grid::Rings;
use morph_geometry::Reference;
use nalgebra::Vector3;
use rayon::prelude::*;
use sheet::{ring_velocity, Sheet};
use std::collections::VecDeque;
use tree::{Expansion, Near, PointTree, SegmentTree};

/// Where the vorticity shed over the last step sits: this share of the step's travel at the
/// freestream behind the surface's trailing edge (Katz & Plotkin, §13.7–13.8: 0.2–0.3 of
/// $V_\infty\Delta t$ for the latest shed vortex), for a free wake as for a prescribed one (the
/// local flow moves it from the next step on). It is the lumped-vortex rule carried into the wake: each step's shed
/// sheet, $V_\infty\Delta t$ long, is a vortex at its quarter point, as each panel's bound sheet is
/// a vortex at the panel's quarter chord. Measured from the rings' trailing edge instead (a
/// quarter of the last panel further aft), the wake sat too close to its own shedding by that
/// quarter panel, and the lift at k = 0.5 was 13 % above Theodorsen's with 8 chordwise panels at
/// AR 50, against 1.5 % now; with a whole step, the lift led by 8.5° at k = 0.1.
pub const SHED_FRACTION: f64 = 0.25;

/// How the wake moves once shed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum WakeModel {
    /// With the freestream (a rigid, prescribed wake).
    #[default]
    Prescribed,
    /// With the local velocity, the freestream plus what every ring induces there (a free wake
    /// that rolls up; its cost grows with the square of the wake's size, or about as N log N with
    /// [`UvlmOptions::wake_tree`] and [`UvlmOptions::roll_up_tree`]). The row shed last step sits
    /// where the kinematic velocity puts it (see [`SHED_FRACTION`]); the local flow moves it from
    /// the next step on.
    Free,
}

/// Options of the unsteady lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct UvlmOptions {
    /// Airspeed, m/s, of the air streaming along +x.
    pub airspeed: f64,
    /// Air density, kg/m³.
    pub density: f64,
    /// Time step, s; `None` takes the time the air needs to cross the trailing-edge panels.
    pub step: Option<f64>,
    /// How the wake moves.
    pub wake: WakeModel,
    /// The segments' core: [`VortexCore::Uniform`], a share of the reference chord (the unsteady
    /// lattice has no components, so AVL's core is refused).
    pub core: VortexCore,
    /// Keep at most this many wake rows behind each surface (the oldest are dropped).
    pub max_wake_rows: Option<usize>,
    /// The most memory the dense matrices and the wake's stored influences may take, bytes.
    pub memory_limit: u64,
    /// The wake's far field by a Barnes–Hut tree opened at this angle θ, 0 to 1 (a cluster of the
    /// wake's net vortex segments of radius s at distance R acts as its vortex elements' sum and
    /// first moment where s < θR; the error falls as θ²; θ = 0 is the direct sum); `None` sums
    /// every segment directly. Applies to the old wake's velocity at the surfaces (a prescribed
    /// wake behind still surfaces stores its influences instead; one kept whole behind moving
    /// surfaces goes into tree blocks carried with the flow; otherwise the newest 8 rows
    /// are summed directly and the older go into one tree, each cluster taken at each surface
    /// point to second order, its error falling as θ³) and, for a free wake without
    /// [`UvlmOptions::roll_up_tree`], to every ring's velocity at the wake's vertices.
    pub wake_tree: Option<f64>,
    /// A free wake's roll-up, every ring's velocity at the wake's own vertices, by a tree opened at
    /// this angle, the vertices grouped in a tree of their own (`None` takes
    /// [`UvlmOptions::wake_tree`]). The loads feel the roll-up's error far less than that of the
    /// wake's flow at the surfaces, so this angle can be several times wider (`docs/performance.md`).
    pub roll_up_tree: Option<f64>,
    /// For a rigid motion ([`Motion::is_rigid`]), keep the first step's factorisation and update
    /// it by the change of the newest wake rings' columns (the Woodbury identity) instead of
    /// assembling and factorising every step: the same strengths to rounding.
    pub update_factorisation: bool,
}

impl UvlmOptions {
    /// Sea-level air at `airspeed`, the default step, a prescribed wake kept whole, and the steady
    /// lattice's default core ([`VortexCore::DEFAULT`]).
    pub fn new(airspeed: f64) -> Self {
        Self {
            airspeed,
            density: crate::flow::SEA_LEVEL_DENSITY,
            step: None,
            wake: WakeModel::Prescribed,
            core: VortexCore::DEFAULT,
            max_wake_rows: None,
            memory_limit: DEFAULT_MEMORY_LIMIT,
            update_factorisation: true,
            wake_tree: None,
            roll_up_tree: None,
        }
    }

    /// These options with another density.
    pub fn with_density(self, density: f64) -> Self {
        Self { density, ..self }
    }

    /// These options with a fixed time step, s.
    pub fn with_step(self, step: f64) -> Self {
        Self { step: Some(step), ..self }
    }

    /// These options with another wake model.
    pub fn with_wake(self, wake: WakeModel) -> Self {
        Self { wake, ..self }
    }

    /// These options with another core.
    pub fn with_core(self, core: VortexCore) -> Self {
        Self { core, ..self }
    }

    /// These options with the rigid motion's factorisation update on or off
    /// ([`UvlmOptions::update_factorisation`]).
    pub fn with_factorisation_update(self, update_factorisation: bool) -> Self {
        Self { update_factorisation, ..self }
    }

    /// These options with the wake's far field by a tree opened at `theta` ([`UvlmOptions::wake_tree`]).
    pub fn with_wake_tree(self, theta: f64) -> Self {
        Self { wake_tree: Some(theta), ..self }
    }

    /// These options with a free wake's roll-up by a tree opened at `theta`
    /// ([`UvlmOptions::roll_up_tree`]).
    pub fn with_roll_up_tree(self, theta: f64) -> Self {
        Self { roll_up_tree: Some(theta), ..self }
    }

    /// These options keeping at most `rows` wake rows per surface.
    pub fn with_max_wake_rows(self, rows: usize) -> Self {
        Self { max_wake_rows: Some(rows), ..self }
    }

    /// The uniform core's share of the reference chord; an error for AVL's core.
    fn core_share(&self) -> Result<f64> {
        match self.core {
            VortexCore::Uniform(share) => Ok(share),
            _ => Err(PanelError::Flow {
                name: "core",
                value: f64::NAN,
                valid: "a uniform core (the unsteady lattice has no components for AVL's)",
            }),
        }
    }

    fn check(&self) -> Result<()> {
        let positive = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(PanelError::Flow { name, value, valid: "finite and positive" })
            }
        };
        positive("airspeed", self.airspeed)?;
        positive("density", self.density)?;
        if let Some(step) = self.step {
            positive("time step", step)?;
        }
        let core = self.core_share()?;
        if !(core.is_finite() && core >= 0.0) {
            return Err(PanelError::Flow { name: "core", value: core, valid: "finite and not negative" });
        }
        if self.max_wake_rows == Some(0) {
            return Err(PanelError::Flow { name: "max_wake_rows", value: 0.0, valid: "at least 1" });
        }
        for (name, theta) in
            [("wake tree's opening angle", self.wake_tree), ("roll-up tree's opening angle", self.roll_up_tree)]
        {
            if let Some(theta) = theta {
                if !(0.0..=1.0).contains(&theta) {
                    return Err(PanelError::Flow { name, value: theta, valid: "0 ≤ θ ≤ 1" });
                }
            }
        }
        Ok(())
    }
}

/// The loads at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct UnsteadyLoads {
    /// Time, s.
    pub time: f64,
    /// Force, moment and coefficients; wind axes are the frame's (lift along +z, drag along +x),
    /// the moment is about the motion's reference point, and the drag is the induced drag.
    pub loads: Loads,
    /// The part of the force from the unsteady pressure term $\rho\\,\partial\Gamma/\partial t$, N.
    pub unsteady_force: Vector3<f64>,
}

/// A wake behind one surface: vertex rows from the trailing edge aft, and the strengths of the
/// rings between them (one fewer).
#[derive(Debug, Clone)]
struct Wake {
    rows: VecDeque<Vec<Vector3<f64>>>,
    strengths: VecDeque<Vec<f64>>,
}

impl Wake {
    /// Whether the wake is its own mirror image about y = 0, vertices within `tolerance` and
    /// strengths within 1e-12 of the largest: each row runs from one tip to the other.
    fn is_symmetric(&self, tolerance: f64) -> bool {
        let largest = self.strengths.iter().flatten().fold(0.0f64, |m, g| m.max(g.abs()));
        self.rows.iter().all(|row| {
            row.iter().zip(row.iter().rev()).all(|(a, b)| {
                (a.x - b.x).abs() <= tolerance && (a.y + b.y).abs() <= tolerance && (a.z - b.z).abs() <= tolerance
            })
        }) && self
            .strengths
            .iter()
            .all(|row| row.iter().zip(row.iter().rev()).all(|(a, b)| (a - b).abs() <= 1e-12 * largest))
    }
}

/// The corners, in turning order, of the rings between two rows of vertices.
fn row_rings(front: &[Vector3<f64>], back: &[Vector3<f64>]) -> Vec<[Vector3<f64>; 4]> {
    (0..front.len() - 1).map(|j| [front[j], front[j + 1], back[j + 1], back[j]]).collect()
}

/// For each target on the left (y < 0) whose mirror image is a target on the right, that target;
/// `None` for every other (matched within `tolerance`).
fn mirror_partners(targets: &[Vector3<f64>], tolerance: f64) -> Vec<Option<usize>> {
    // Right-hand targets by position along x, so that a left target's partner is found by a
    // binary search and a short scan.
    let mut right: Vec<usize> = (0..targets.len()).filter(|&i| targets[i].y > tolerance).collect();
    right.sort_by(|&a, &b| targets[a].x.total_cmp(&targets[b].x));
    (0..targets.len())
        .map(|i| {
            let t = targets[i];
            if t.y >= -tolerance {
                return None;
            }
            let from = right.partition_point(|&r| targets[r].x < t.x - tolerance);
            right[from..].iter().take_while(|&&r| targets[r].x <= t.x + tolerance).copied().find(|&r| {
                let p = targets[r];
                (p.y + t.y).abs() <= tolerance && (p.z - t.z).abs() <= tolerance
            })
        })
        .collect()
}

/// The wake rings' influences, kept while the surfaces stand still and the wake is prescribed
/// (a ring of a given age is then always in the same place): for each surface and age, the
/// normal velocity at every control point and the velocity at every force point, per strip.
#[derive(Debug, Clone, Default)]
struct WakeCache {
    normal: Vec<Vec<Vec<f64>>>,
    velocity: Vec<Vec<Vec<Vector3<f64>>>>,
    bytes: u64,
}

/// The velocity every surface ring and newest wake ring induces at unit strength at the force
/// points the loads evaluate, kept while the surfaces stand still (the newest wake row, placed
/// by the kinematic velocity, then stays where it is too): the loads' near field is then a
/// product with the strengths, not a sum over the segments. A trailing-edge ring's column holds
/// its newest wake ring too, which carries its strength; the edge they share cancels between
/// them, as the sheet leaves both out.
#[derive(Debug, Clone, Default)]
struct NearInfluence {
    /// The points it holds, in order (with a mirror image, one of each pair); none if it would
    /// take more memory than allowed.
    points: Vec<Vector3<f64>>,
    /// Point by point, each ring's velocity at unit strength.
    velocity: Vec<Vector3<f64>>,
}

impl NearInfluence {
    /// The velocity at each point of rings of strengths `gamma`.
    fn velocities(&self, gamma: &[f64]) -> Vec<Vector3<f64>> {
        self.velocity
            .par_chunks(gamma.len())
            .map(|row| row.iter().zip(gamma).fold(Vector3::zeros(), |v, (u, g)| v + u * *g))
            .collect()
    }
}

/// The unsteady vortex lattice of a [`Motion`].
#[derive(Debug, Clone)]
pub struct UnsteadyLattice<M: Motion> {
    motion: M,
    options: UvlmOptions,
    reference: Reference,
    step: f64,
    time: f64,
    rings: Vec<Rings>,
    offsets: Vec<usize>,
    gamma: Vec<f64>,
    /// The strengths two steps back (the second-order rate's third point), and how many steps have
    /// been solved.
    earlier: Vec<f64>,
    solves: usize,
    wakes: Vec<Wake>,
    lu: Option<std::sync::Arc<DenseLu>>,
    /// For a rigid motion, the newest wake rings' columns of the factorised matrix.
    shed: Option<Mat<f64>>,
    cache: Option<WakeCache>,
    /// Surfaces that stand still: the loads' near field per unit strength, built at the first
    /// loads.
    near_influence: std::sync::OnceLock<NearInfluence>,
    factorisations: usize,
    /// The prescribed wake's far field with [`UvlmOptions::wake_tree`]: trees of blocks of old
    /// rows, built once and carried with the freestream, and how many of each wake's oldest ring
    /// rows they hold.
    forest: Vec<Block>,
    in_blocks: Vec<usize>,
    /// A free wake's flow at its vertices behind the newest row, evaluated with the last step's
    /// loads (the same sheet the next step convects the wake in).
    wake_flow: Option<Vec<Vector3<f64>>>,
    /// A wake not in blocks, with a tree: the tree of its ring rows older than [`NEAR_ROWS`], built
    /// once a step after the wake moves.
    far: Option<SegmentTree>,
}

/// A block of a prescribed wake's old ring rows as a tree, and the time it was built at: since
/// then its rows have moved with the freestream alone.
#[derive(Debug, Clone)]
struct Block {
    tree: SegmentTree,
    built: f64,
}

/// Ring rows a tree block of a prescribed wake holds; rows newer than twice this are evaluated
/// directly.
const BLOCK_ROWS: usize = 32;

/// Ring rows of a wake that is not in blocks evaluated directly at the surfaces before its older
/// rows go to one tree.
const NEAR_ROWS: usize = 8;

impl<M: Motion> UnsteadyLattice<M> {
    /// The lattice of `motion` at rest at time 0, about to start impulsively.
    pub fn new(motion: M, reference: Reference, options: UvlmOptions) -> Result<Self> {
        options.check()?;
        for (name, value) in [("area", reference.area), ("chord", reference.chord), ("span", reference.span)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PanelError::Reference { name, value });
            }
        }
        let states = motion.surfaces(0.0)?;
        if states.is_empty() {
            return Err(PanelError::Empty);
        }
        let rings = states.iter().map(|s| Rings::new(&s.grid, &s.velocities)).collect::<Result<Vec<_>>>()?;
        let mut offsets = Vec::with_capacity(rings.len());
        let mut unknowns = 0usize;
        for r in &rings {
            offsets.push(unknowns);
            unknowns += r.len();
        }
        check_memory(unknowns, 2.0, options.memory_limit)?;
        let step = match options.step {
            Some(step) => step,
            None => {
                let panel = states
                    .iter()
                    .map(|s| {
                        let (nc, ns) = (s.grid.chordwise(), s.grid.spanwise());
                        (0..=ns).map(|j| (s.grid.point(nc, j) - s.grid.point(nc - 1, j)).norm()).sum::<f64>()
                            / (ns + 1) as f64
                    })
                    .fold(f64::INFINITY, f64::min);
                panel / options.airspeed
            }
        };
        if !(step.is_finite() && step > 0.0) {
            return Err(PanelError::Flow { name: "time step", value: step, valid: "finite and positive" });
        }
        let wakes = rings
            .iter()
            .map(|r| Wake { rows: VecDeque::from([r.trailing_edge().to_vec()]), strengths: VecDeque::new() })
            .collect();
        let cache = (motion.is_stationary() && options.wake == WakeModel::Prescribed).then(WakeCache::default);
        let surfaces = rings.len();
        Ok(Self {
            motion,
            options,
            reference,
            step,
            time: 0.0,
            rings,
            offsets,
            gamma: vec![0.0; unknowns],
            earlier: Vec::new(),
            solves: 0,
            wakes,
            lu: None,
            shed: None,
            cache,
            near_influence: std::sync::OnceLock::new(),
            factorisations: 0,
            forest: Vec::new(),
            in_blocks: vec![0; surfaces],
            wake_flow: None,
            far: None,
        })
    }

    /// The time step, s.
    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// The time of the last step, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The rings on the surfaces.
    pub fn rings(&self) -> usize {
        self.gamma.len()
    }

    /// The influence matrices assembled and factorised so far (one for a stationary or, with
    /// [`UvlmOptions::update_factorisation`], a rigid motion; one a step otherwise).
    pub fn factorisations(&self) -> usize {
        self.factorisations
    }

    /// The rings in the wakes.
    pub fn wake_rings(&self) -> usize {
        self.wakes.iter().map(|w| w.strengths.len() * w.rows[0].len().saturating_sub(1)).sum()
    }

    /// The rings' strengths, m²/s, surface after surface, each row by row from the leading edge.
    pub fn circulation(&self) -> &[f64] {
        &self.gamma
    }

    /// The vertex rows of surface `surface`'s wake, from the trailing edge aft.
    pub fn wake_rows(&self, surface: usize) -> Option<Vec<&[Vector3<f64>]>> {
        self.wakes.get(surface).map(|w| w.rows.iter().map(|r| r.as_slice()).collect())
    }

    /// The motion.
    pub fn motion(&self) -> &M {
        &self.motion
    }

    /// Advances one step and returns the loads at its end.
    pub fn advance(&mut self) -> Result<UnsteadyLoads> {
        let core2 = (self.options.core_share()? * self.reference.chord).powi(2);
        let dt = self.step;
        let freestream = Vector3::new(self.options.airspeed, 0.0, 0.0);

        // 1. Convect the wake with the flow of the step that ends.
        let induced = match self.options.wake {
            WakeModel::Prescribed => None,
            WakeModel::Free => Some(match self.wake_flow.take() {
                Some(flow) => flow,
                None => self.free_wake_flow(core2, self.is_symmetric()),
            }),
        };
        let mut k = 0;
        for (wake, rings) in self.wakes.iter_mut().zip(&self.rings) {
            for (r, row) in wake.rows.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    // The row shed last step goes to the quarter point of the step's travel behind
                    // the trailing edge it left, at the kinematic velocity (Katz & Plotkin §13.8);
                    // older rows move with the flow, a free wake's with what the rings induce.
                    *v = if r == 0 {
                        rings.edge[j] + SHED_FRACTION * dt * freestream
                    } else {
                        let flow = freestream + induced.as_ref().map_or(Vector3::zeros(), |u| u[k]);
                        k += 1;
                        *v + dt * flow
                    };
                }
            }
        }

        // 2. Move the surfaces and shed a new wake row from their trailing edges.
        self.time += dt;
        let states = self.motion.surfaces(self.time)?;
        if states.len() != self.rings.len()
            || states
                .iter()
                .zip(&self.rings)
                .any(|(s, r)| s.grid.chordwise() != r.chordwise || s.grid.spanwise() != r.spanwise)
        {
            return Err(PanelError::Grid("the motion changed the number of surfaces or their panel counts"));
        }
        self.rings = states.iter().map(|s| Rings::new(&s.grid, &s.velocities)).collect::<Result<Vec<_>>>()?;
        for (wake, rings) in self.wakes.iter_mut().zip(&self.rings) {
            wake.rows.push_front(rings.trailing_edge().to_vec());
            wake.strengths.push_front(vec![0.0; rings.spanwise]);
            if let Some(max) = self.options.max_wake_rows {
                while wake.strengths.len() > max {
                    wake.strengths.pop_back();
                    wake.rows.pop_back();
                }
            }
        }

        self.grow_forest();
        self.far = self.far_wake();

        // 3. Solve for the rings' strengths.
        let control: Vec<Vector3<f64>> = self.rings.iter().flat_map(|r| r.control.iter().copied()).collect();
        let normals: Vec<Vector3<f64>> = self.rings.iter().flat_map(|r| r.normals.iter().copied()).collect();
        let control_velocities: Vec<Vector3<f64>> =
            self.rings.iter().flat_map(|r| r.control_velocities.iter().copied()).collect();
        let force_points = self.at_force_points(|r| &r.corners);
        self.extend_cache(&control, &normals, &force_points, core2)?;
        // Without stored influences, the older wake is evaluated once at the control points and
        // the force points together.
        let (wake_at_control, wake_at_force) = if let Some(cache) = &self.cache {
            (self.old_wake_normalwash(cache, control.len()), None)
        } else {
            let targets: Vec<Vector3<f64>> = control.iter().chain(&force_points).copied().collect();
            let mut velocity = self.old_wake_velocities(&targets, core2);
            let at_force = velocity.split_off(control.len());
            (velocity.iter().zip(&normals).map(|(v, n)| v.dot(n)).collect(), Some(at_force))
        };
        let n = control.len();
        let mut rhs = Mat::<f64>::from_fn(n, 1, |i, _| {
            -(freestream - control_velocities[i]).dot(&normals[i]) - wake_at_control[i]
        });
        // Surfaces that stand still keep one matrix: the newest wake row sits where the kinematic
        // velocity puts it.
        let stationary = self.motion.is_stationary();
        let rigid = !stationary && self.motion.is_rigid() && self.options.update_factorisation;
        let updated = match (&self.lu, &self.shed) {
            (Some(lu), _) if stationary => {
                lu.solve_in_place(&mut rhs);
                true
            }
            (Some(lu), Some(shed)) if rigid => {
                let now = self.shed_columns(&control, &normals, core2);
                lu.solve_updated(&(now - shed), &self.trailing_edge_rings(), &mut rhs)
            }
            _ => false,
        };
        if !updated {
            let lu = std::sync::Arc::new(DenseLu::new(self.influence_matrix(&control, &normals, core2))?);
            lu.solve_in_place(&mut rhs);
            self.shed = rigid.then(|| self.shed_columns(&control, &normals, core2));
            self.lu = Some(lu);
            self.factorisations += 1;
        }
        let gamma: Vec<f64> = (0..n).map(|i| rhs[(i, 0)]).collect();
        if gamma.iter().any(|g| !g.is_finite()) {
            return Err(PanelError::NonFinite("ring strengths"));
        }
        let previous = std::mem::replace(&mut self.gamma, gamma);
        for ((wake, rings), offset) in self.wakes.iter_mut().zip(&self.rings).zip(&self.offsets) {
            let te = offset + (rings.chordwise - 1) * rings.spanwise;
            wake.strengths[0].copy_from_slice(&self.gamma[te..te + rings.spanwise]);
        }

        // 4. Loads.
        // The surfaces, wakes and strengths as the roll-up and the loads see them, checked once.
        let symmetric = self.is_symmetric();
        if self.options.wake == WakeModel::Free {
            // The flow the next step moves the wake in: every ring at its strength now.
            self.wake_flow = Some(self.free_wake_flow(core2, symmetric));
        }
        // Two earlier solves give the second-order rate; the strengths before the start are not one.
        let earlier = (self.solves >= 2).then_some(self.earlier.as_slice());
        let loads = self.loads(&previous, earlier, &force_points, wake_at_force, core2, symmetric);
        self.earlier = previous;
        self.solves += 1;
        if !(loads.loads.force.iter().chain(loads.loads.moment.iter()).all(|v| v.is_finite())) {
            return Err(PanelError::NonFinite("the unsteady loads"));
        }
        Ok(loads)
    }

    /// Advances until `duration` seconds have passed since the start, returning every step's loads.
    pub fn run_for(&mut self, duration: f64) -> Result<Vec<UnsteadyLoads>> {
        let steps = self.steps_until(duration)?;
        (0..steps).map(|_| self.advance()).collect()
    }

    /// How many steps [`Self::run_for`] takes to reach time `duration`: the steps from the last
    /// one's time to the first at or past it.
    pub fn steps_until(&self, duration: f64) -> Result<usize> {
        if !duration.is_finite() || duration < 0.0 {
            return Err(PanelError::Flow { name: "duration", value: duration, valid: "finite and not negative" });
        }
        Ok(((duration - self.time) / self.step - 1e-9).ceil().max(0.0) as usize)
    }

    /// Whether the wake's far field goes through tree blocks carried with the flow: a tree, a
    /// prescribed wake kept whole, surfaces that move (a stationary one stores its wake's
    /// influences).
    fn uses_forest(&self) -> bool {
        self.options.wake_tree.is_some()
            && self.options.wake == WakeModel::Prescribed
            && self.options.max_wake_rows.is_none()
            && self.cache.is_none()
    }

    /// Moves each wake's oldest rows into a tree block once more than two blocks' worth lie
    /// outside the blocks.
    fn grow_forest(&mut self) {
        let Some(theta) = self.options.wake_tree.filter(|_| self.uses_forest()) else { return };
        for (wake, blocked) in self.wakes.iter().zip(self.in_blocks.iter_mut()) {
            // Ring rows 1.. are old (row 0 is in the matrix); rows L − blocked .. L − 1 are blocked.
            let free = wake.strengths.len() - *blocked;
            if free < 1 + 2 * BLOCK_ROWS {
                continue;
            }
            let first = free - BLOCK_ROWS;
            let rows: Vec<&[Vector3<f64>]> = (first..=free).map(|r| wake.rows[r].as_slice()).collect();
            let mut sheet = Sheet::default();
            sheet.add(&rows, |r, j| wake.strengths[first + r][j], &[]);
            self.forest.push(Block { tree: SegmentTree::new(&sheet, theta), built: self.time });
            *blocked += BLOCK_ROWS;
        }
    }

    /// The surfaces' bound segments that carry force (every one but the trailing edge's, which
    /// cancels against the newest wake row), with their rings' strengths.
    fn surface_sheet(&self, gamma: &[f64]) -> Sheet {
        let mut sheet = Sheet::default();
        for (rings, offset) in self.rings.iter().zip(&self.offsets) {
            let rows: Vec<&[Vector3<f64>]> = rings.corners.chunks(rings.spanwise + 1).collect();
            sheet.add(&rows, |r, j| gamma[offset + r * rings.spanwise + j], &[rings.chordwise]);
        }
        sheet
    }

    /// A field given at the ring corners (positions or velocities) at the midpoints of the
    /// force-carrying segments, in [`Self::surface_sheet`]'s order.
    fn at_force_points(&self, field: impl Fn(&Rings) -> &[Vector3<f64>]) -> Vec<Vector3<f64>> {
        let mut sheet = Sheet::default();
        for rings in &self.rings {
            let rows: Vec<&[Vector3<f64>]> = field(rings).chunks(rings.spanwise + 1).collect();
            sheet.add(&rows, |_, _| 0.0, &[rings.chordwise]);
        }
        sheet.midpoints()
    }

    /// The normal velocity the wake rings older than the newest row induce at the control points,
    /// from the stored influences.
    fn old_wake_normalwash(&self, cache: &WakeCache, points: usize) -> Vec<f64> {
        let mut out = vec![0.0; points];
        for (s, wake) in self.wakes.iter().enumerate() {
            for (age, strengths) in wake.strengths.iter().enumerate().skip(1) {
                let table = &cache.normal[s][age];
                for (j, g) in strengths.iter().enumerate() {
                    for (o, c) in out.iter_mut().zip(&table[j * points..(j + 1) * points]) {
                        *o += g * c;
                    }
                }
            }
        }
        out
    }

    /// The rings summed directly ([`Self::near_rows`] of each wake): with `surfaces`, every ring
    /// at its strength (the flow a free wake moves in); without, the wake rings older than the
    /// newest row (whose strength is in the matrix).
    fn near_sheet(&self, surfaces: bool) -> Sheet {
        let mut sheet = if surfaces { self.surface_sheet(&self.gamma) } else { Sheet::default() };
        for (wake, blocked) in self.wakes.iter().zip(&self.in_blocks) {
            let rows: Vec<&[Vector3<f64>]> =
                wake.rows.iter().take(self.near_rows(wake, *blocked)).map(|r| r.as_slice()).collect();
            if surfaces {
                // The newest row's leading segments cancel the surfaces' trailing ones.
                sheet.add(&rows, |r, j| wake.strengths[r][j], &[0]);
            } else {
                sheet.add(&rows, |r, j| if r == 0 { 0.0 } else { wake.strengths[r][j] }, &[]);
            }
        }
        sheet
    }

    /// The vertex rows of `wake` summed directly: those not in blocks, and with a tree of the far
    /// wake ([`Self::far_wake`]) only the newest [`NEAR_ROWS`] ring rows.
    fn near_rows(&self, wake: &Wake, blocked: usize) -> usize {
        let loose = wake.rows.len() - blocked;
        if self.whole_wake_tree().is_some() {
            loose.min(NEAR_ROWS + 1)
        } else {
            loose
        }
    }

    /// The opening angle of the tree of a wake not in blocks, if it has one.
    fn whole_wake_tree(&self) -> Option<f64> {
        self.options.wake_tree.filter(|_| !self.uses_forest())
    }

    /// The tree of the wakes' ring rows older than [`NEAR_ROWS`] (`None` without a tree, with the
    /// forest, or with no such rows).
    fn far_wake(&self) -> Option<SegmentTree> {
        let theta = self.whole_wake_tree()?;
        let mut far = Sheet::default();
        for wake in &self.wakes {
            if wake.rows.len() > NEAR_ROWS + 1 {
                let rows: Vec<&[Vector3<f64>]> = wake.rows.iter().skip(NEAR_ROWS).map(|r| r.as_slice()).collect();
                far.add(&rows, |r, j| wake.strengths[NEAR_ROWS + r][j], &[]);
            }
        }
        // A free wake's roll-up walks it in single precision.
        let free = self.options.wake == WakeModel::Free;
        (!far.segments.is_empty()).then(|| {
            let tree = SegmentTree::new(&far, theta);
            if free {
                tree.with_single()
            } else {
                tree
            }
        })
    }

    /// The velocity the wake rings older than the newest row induce at `targets`.
    fn old_wake_velocities(&self, targets: &[Vector3<f64>], core2: f64) -> Vec<Vector3<f64>> {
        let sheet = self.near_sheet(false);
        let speed = self.options.airspeed;
        let field = |points: &[Vector3<f64>]| {
            let mut v = sheet.velocities(points, core2);
            if let Some(far) = &self.far {
                for (v, u) in v.iter_mut().zip(far.velocities_at(
                    &PointTree::new(points),
                    core2,
                    far.theta(),
                    Near::Double,
                    Expansion::EachTarget,
                )) {
                    *v += u;
                }
            }
            for block in &self.forest {
                // The block has moved downstream since it was built: the targets move upstream.
                let shift = Vector3::new(speed * (self.time - block.built), 0.0, 0.0);
                let moved: Vec<Vector3<f64>> = points.iter().map(|p| p - shift).collect();
                for (v, u) in v.iter_mut().zip(block.tree.velocities(&moved, core2)) {
                    *v += u;
                }
            }
            v
        };
        if self.wakes.iter().all(|w| w.is_symmetric(self.mirror_tolerance())) {
            self.mirrored(targets, field)
        } else {
            field(targets)
        }
    }

    /// How far apart a point and a mirror image may lie and still be taken as one.
    fn mirror_tolerance(&self) -> f64 {
        1e-9 * self.reference.span.max(self.reference.chord)
    }

    /// Whether the surfaces and wakes, with their strengths, are their own mirror images about
    /// y = 0 (each surface and wake spanning from one tip to the other).
    fn is_symmetric(&self) -> bool {
        let tolerance = self.mirror_tolerance();
        let largest = self.gamma.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        let mirrored = |a: &[Vector3<f64>]| {
            a.iter().zip(a.iter().rev()).all(|(p, q)| {
                (p.x - q.x).abs() <= tolerance && (p.y + q.y).abs() <= tolerance && (p.z - q.z).abs() <= tolerance
            })
        };
        self.wakes.iter().all(|w| w.is_symmetric(tolerance))
            && self.rings.iter().zip(&self.offsets).all(|(rings, offset)| {
                rings.corners.chunks(rings.spanwise + 1).all(mirrored)
                    && self.gamma[*offset..offset + rings.len()]
                        .chunks(rings.spanwise)
                        .all(|row| row.iter().zip(row.iter().rev()).all(|(a, b)| (a - b).abs() <= 1e-12 * largest))
            })
    }

    /// The vertices of the free wakes' rows behind the newest, in order: the points a step moves
    /// with the local flow.
    fn free_vertices(&self) -> Vec<Vector3<f64>> {
        self.wakes.iter().flat_map(|w| w.rows.iter().skip(1).flatten().copied()).collect()
    }

    /// The velocity every ring at its present strength induces at the free wake's vertices behind
    /// its newest row ([`Self::free_vertices`]): by the wake's tree where one is set, the
    /// vertices as a tree of their own; `symmetric` as [`Self::is_symmetric`] says.
    fn free_wake_flow(&self, core2: f64, symmetric: bool) -> Vec<Vector3<f64>> {
        // The surfaces and the near wake in a tree of their own, its near field in double
        // precision (the newest vertices sit within the core of the surfaces' side edges); the far
        // wake's tree is the step's, its near field in single precision.
        let sheet = self.near_sheet(true);
        let theta = self.options.roll_up_tree.or(self.options.wake_tree);
        let field = |points: &[Vector3<f64>]| match theta {
            Some(theta) => {
                // One tree of the targets for both source trees (a far wake's tree is built only
                // with `wake_tree`, so only with a θ).
                let tree = PointTree::new(points);
                let mut v =
                    SegmentTree::new(&sheet, theta).velocities_at(&tree, core2, theta, Near::Double, Expansion::Shared);
                if let Some(far) = &self.far {
                    for (v, u) in
                        v.iter_mut().zip(far.velocities_at(&tree, core2, theta, Near::Single, Expansion::Shared))
                    {
                        *v += u;
                    }
                }
                v
            }
            None => sheet.velocities(points, core2),
        };
        let targets = self.free_vertices();
        if symmetric {
            // Each row runs from tip to tip: a vertex's mirror image is its row's reverse.
            let mut partners = Vec::with_capacity(targets.len());
            for wake in &self.wakes {
                for row in wake.rows.iter().skip(1) {
                    let (base, width) = (partners.len(), row.len());
                    partners.extend((0..width).map(|j| (j < width - 1 - j).then_some(base + width - 1 - j)));
                }
            }
            self.mirrored_by(&targets, &partners, field)
        } else {
            field(&targets)
        }
    }

    /// A field symmetric about y = 0 at `targets`: it takes at a target's mirror image the mirror
    /// image of its value there, so the targets on the left with a partner on the right are not
    /// evaluated.
    fn mirrored(
        &self,
        targets: &[Vector3<f64>],
        field: impl Fn(&[Vector3<f64>]) -> Vec<Vector3<f64>>,
    ) -> Vec<Vector3<f64>> {
        self.mirrored_by(targets, &mirror_partners(targets, self.mirror_tolerance()), field)
    }

    /// [`Self::mirrored`] with each target's partner given.
    fn mirrored_by(
        &self,
        targets: &[Vector3<f64>],
        partners: &[Option<usize>],
        field: impl Fn(&[Vector3<f64>]) -> Vec<Vector3<f64>>,
    ) -> Vec<Vector3<f64>> {
        let tolerance = self.mirror_tolerance();
        let evaluated: Vec<usize> = (0..targets.len()).filter(|&i| partners[i].is_none()).collect();
        let points: Vec<Vector3<f64>> = evaluated.iter().map(|&i| targets[i]).collect();
        let mut out = vec![Vector3::zeros(); targets.len()];
        for (&i, mut v) in evaluated.iter().zip(field(&points)) {
            // On the plane of symmetry the field has no sideways part (an approximate sum's error
            // would have one, and a free wake would drift off its symmetry).
            if targets[i].y.abs() <= tolerance {
                v.y = 0.0;
            }
            out[i] = v;
        }
        for (i, partner) in partners.iter().enumerate() {
            if let Some(p) = partner {
                let v = out[*p];
                out[i] = Vector3::new(v.x, -v.y, v.z);
            }
        }
        out
    }

    /// The index of each trailing-edge ring, surface after surface: the columns the newest wake
    /// rings join.
    fn trailing_edge_rings(&self) -> Vec<usize> {
        self.rings
            .iter()
            .zip(&self.offsets)
            .flat_map(|(r, o)| (0..r.spanwise).map(move |j| o + (r.chordwise - 1) * r.spanwise + j))
            .collect()
    }

    /// The newest wake rings' part of the influence matrix's trailing-edge columns (n × the
    /// trailing-edge rings): what changes between the steps of a rigid motion, whose surfaces'
    /// influences on one another do not.
    fn shed_columns(&self, control: &[Vector3<f64>], normals: &[Vector3<f64>], core2: f64) -> Mat<f64> {
        let shed: Vec<[Vector3<f64>; 4]> = self
            .wakes
            .iter()
            .flat_map(|w| {
                (0..w.rows[0].len() - 1).map(move |j| [w.rows[0][j], w.rows[0][j + 1], w.rows[1][j + 1], w.rows[1][j]])
            })
            .collect();
        let rows: Vec<Vec<f64>> = control
            .par_iter()
            .zip(normals)
            .map(|(p, n)| shed.iter().map(|c| ring_velocity(p, c, core2).dot(n)).collect())
            .collect();
        Mat::from_fn(control.len(), shed.len(), |i, k| rows[i][k])
    }

    fn influence_matrix(&self, control: &[Vector3<f64>], normals: &[Vector3<f64>], core2: f64) -> Mat<f64> {
        // Every ring's corners, as indices into one table of vertices (a vertex is shared by up
        // to four rings, and its distance to a control point is taken once); a trailing-edge ring
        // joins the newest wake ring behind it.
        let mut vertices: Vec<Vector3<f64>> = Vec::new();
        let mut rings: Vec<Vec<[usize; 4]>> = Vec::with_capacity(control.len());
        for (r, wake) in self.rings.iter().zip(&self.wakes) {
            let (base, width) = (vertices.len(), r.spanwise + 1);
            vertices.extend_from_slice(&r.corners);
            let shed = vertices.len();
            vertices.extend_from_slice(&wake.rows[0]);
            vertices.extend_from_slice(&wake.rows[1]);
            let at = |first: usize, i: usize, j: usize| first + i * width + j;
            for i in 0..r.chordwise {
                for j in 0..r.spanwise {
                    let mut parts =
                        vec![[at(base, i, j), at(base, i, j + 1), at(base, i + 1, j + 1), at(base, i + 1, j)]];
                    if i + 1 == r.chordwise {
                        parts.push([at(shed, 0, j), at(shed, 0, j + 1), at(shed, 1, j + 1), at(shed, 1, j)]);
                    }
                    rings.push(parts);
                }
            }
        }
        let n = control.len();
        let columns: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let relative: Vec<(Vector3<f64>, f64)> = vertices
                    .iter()
                    .map(|v| {
                        let r = control[i] - v;
                        (r, reciprocal(r.norm()))
                    })
                    .collect();
                rings
                    .iter()
                    .map(|parts| {
                        parts
                            .iter()
                            .map(|c| {
                                (0..4).fold(Vector3::zeros(), |sum, k| {
                                    let (a, b) = (&relative[c[k]], &relative[c[(k + 1) % 4]]);
                                    sum + segment_relative(&a.0, a.1, &b.0, b.1, core2)
                                })
                            })
                            .sum::<Vector3<f64>>()
                            .dot(&normals[i])
                    })
                    .collect()
            })
            .collect();
        Mat::from_fn(n, n, |i, j| columns[i][j])
    }

    /// The loads' near field per unit strength at `points` (those the loads evaluate), or none if
    /// it would take more than a quarter of the memory allowed.
    fn near_influence(&self, points: &[Vector3<f64>], core2: f64) -> NearInfluence {
        if (points.len() * self.gamma.len() * 24) as u64 > self.options.memory_limit / 4 {
            return NearInfluence::default();
        }
        // Each ring's corners in turning order, a trailing-edge ring's newest wake ring with it.
        type Corners = [Vector3<f64>; 4];
        let mut rings: Vec<(Corners, Option<Corners>)> = Vec::with_capacity(self.gamma.len());
        for (surface, wake) in self.rings.iter().zip(&self.wakes) {
            let rows: Vec<&[Vector3<f64>]> = surface.corners.chunks(surface.spanwise + 1).collect();
            for (r, pair) in rows.windows(2).enumerate() {
                let shed = (r + 1 == surface.chordwise).then(|| row_rings(&wake.rows[0], &wake.rows[1]));
                for (j, ring) in row_rings(pair[0], pair[1]).into_iter().enumerate() {
                    rings.push((ring, shed.as_ref().map(|shed| shed[j])));
                }
            }
        }
        let velocity = points
            .par_iter()
            .flat_map_iter(|p| {
                rings.iter().map(move |(ring, shed)| {
                    ring_velocity(p, ring, core2) + shed.map_or(Vector3::zeros(), |w| ring_velocity(p, &w, core2))
                })
            })
            .collect();
        NearInfluence { points: points.to_vec(), velocity }
    }

    /// Stores the influences of wake ages not yet seen, while the motion allows.
    fn extend_cache(
        &mut self,
        control: &[Vector3<f64>],
        normals: &[Vector3<f64>],
        force_points: &[Vector3<f64>],
        core2: f64,
    ) -> Result<()> {
        let Some(cache) = &mut self.cache else { return Ok(()) };
        cache.normal.resize(self.wakes.len(), Vec::new());
        cache.velocity.resize(self.wakes.len(), Vec::new());
        for (s, wake) in self.wakes.iter().enumerate() {
            while cache.normal[s].len() < wake.strengths.len() {
                let age = cache.normal[s].len();
                let width = wake.rows[0].len() - 1;
                let bytes = (width * (control.len() + 3 * force_points.len()) * 8) as u64;
                if cache.bytes + bytes > self.options.memory_limit / 2 {
                    self.cache = None;
                    return Ok(());
                }
                cache.bytes += bytes;
                let corners = row_rings(&wake.rows[age], &wake.rows[age + 1]);
                let normal: Vec<f64> = corners
                    .par_iter()
                    .flat_map_iter(|c| control.iter().zip(normals).map(|(p, n)| ring_velocity(p, c, core2).dot(n)))
                    .collect();
                let velocity: Vec<Vector3<f64>> = corners
                    .par_iter()
                    .flat_map_iter(|c| force_points.iter().map(|p| ring_velocity(p, c, core2)))
                    .collect();
                cache.normal[s].push(normal);
                cache.velocity[s].push(velocity);
            }
        }
        Ok(())
    }

    /// The loads at the end of a step from the strengths of the two steps before (`earlier` when
    /// both were solved); `wake_at_force` is the older wake's velocity at the force points when it
    /// was evaluated directly (otherwise the stored influences give it); `symmetric` as
    /// [`Self::is_symmetric`] says.
    fn loads(
        &self,
        previous: &[f64],
        earlier: Option<&[f64]>,
        force_points: &[Vector3<f64>],
        wake_at_force: Option<Vec<Vector3<f64>>>,
        core2: f64,
        symmetric: bool,
    ) -> UnsteadyLoads {
        let rho = self.options.density;
        let freestream = Vector3::new(self.options.airspeed, 0.0, 0.0);
        let sheet = self.surface_sheet(&self.gamma);
        debug_assert_eq!(sheet.segments.len(), force_points.len());
        // The flow at the force points: what the surfaces and the newest wake row induce, and the
        // older wake's share.
        let mut near = sheet.clone();
        for wake in &self.wakes {
            let rows = [wake.rows[0].as_slice(), wake.rows[1].as_slice()];
            near.add(&rows, |_, j| wake.strengths[0][j], &[0]);
        }
        let stationary = self.motion.is_stationary();
        let field = |points: &[Vector3<f64>]| match stationary
            .then(|| self.near_influence.get_or_init(|| self.near_influence(points, core2)))
        {
            Some(stored) if stored.points == points => stored.velocities(&self.gamma),
            _ => near.velocities(points, core2),
        };
        let mut velocity = if symmetric { self.mirrored(force_points, field) } else { field(force_points) };
        match &self.cache {
            Some(cache) => {
                let m = force_points.len();
                let wakes = &self.wakes;
                velocity.par_chunks_mut(256).enumerate().for_each(|(chunk, out)| {
                    let first = chunk * 256;
                    for (s, wake) in wakes.iter().enumerate() {
                        for (age, strengths) in wake.strengths.iter().enumerate().skip(1) {
                            let table = &cache.velocity[s][age];
                            for (j, g) in strengths.iter().enumerate() {
                                let column = &table[j * m + first..j * m + first + out.len()];
                                for (v, c) in out.iter_mut().zip(column) {
                                    *v += c * *g;
                                }
                            }
                        }
                    }
                });
            }
            None => {
                let wake = wake_at_force.unwrap_or_else(|| self.old_wake_velocities(force_points, core2));
                for (v, w) in velocity.iter_mut().zip(wake) {
                    *v += w;
                }
            }
        }
        let surface_velocity = self.at_force_points(|r| &r.corner_velocities);
        let reference = self.motion.reference_point(self.time);
        let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
        for (k, &(a, b, s)) in sheet.segments.iter().enumerate() {
            let l = sheet.vertices[b as usize] - sheet.vertices[a as usize];
            let f = rho * s * (freestream + velocity[k] - surface_velocity[k]).cross(&l);
            force += f;
            moment += (force_points[k] - reference).cross(&f);
        }
        let mut unsteady = Vector3::zeros();
        for (rings, offset) in self.rings.iter().zip(&self.offsets) {
            let mid = |r: usize, j: usize| {
                let row = r * (rings.spanwise + 1) + j;
                0.5 * (rings.corners[row] + rings.corners[row + 1])
            };
            for i in 0..rings.len() {
                let (now, before) = (self.gamma[offset + i], previous[offset + i]);
                let rate = match earlier {
                    Some(earlier) => (3.0 * now - 4.0 * before + earlier[offset + i]) / (2.0 * self.step),
                    None => (now - before) / self.step,
                };
                // A ring's jump acts over the surface it covers, centred at its control point; the
                // trailing-edge ring reaches a quarter panel past the edge, over the wake, which
                // carries no load: only its first three quarters count, centred at 3/8.
                let (share, at) = if i / rings.spanwise == rings.chordwise - 1 {
                    let (front, aft) =
                        (mid(rings.chordwise - 1, i % rings.spanwise), mid(rings.chordwise, i % rings.spanwise));
                    (0.75, front + (aft - front) * 0.375)
                } else {
                    (1.0, rings.control[i])
                };
                let f = rho * rate * share * rings.areas[i] * rings.normals[i];
                unsteady += f;
                moment += (at - reference).cross(&f);
            }
        }
        force += unsteady;
        let flow = FlowCondition { airspeed: self.options.airspeed, density: rho, ..FlowCondition::default() };
        UnsteadyLoads {
            time: self.time,
            loads: Loads::new(force, moment, &flow, &self.reference),
            unsteady_force: unsteady,
        }
    }
}
