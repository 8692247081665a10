//! The error type of the panel crate.

use morph_geometry::GeometryError;
use thiserror::Error;

/// Everything that can go wrong while setting up or solving a panel problem.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum PanelError {
    /// The geometry could not be built or panelled.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A section that the 2-D solver cannot solve (too few panels, coincident points, a
    /// Reynolds number or transition criterion out of range).
    #[error("section: {0}")]
    Section(String),
    /// A database shard or grid that does not fit the definition or the other shards.
    #[error("database: {0}")]
    Database(String),
    /// A table or flight-model step failed.
    #[error(transparent)]
    Dynamics(#[from] morph_dynamics_core::DynamicsError),
    /// A flow-condition value was invalid.
    #[error("flow condition: {name} = {value} ({valid})")]
    Flow {
        /// The quantity.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is valid.
        valid: &'static str,
    },
    /// A slender body that cannot be modelled.
    #[error("body {name:?}: {reason}")]
    Body {
        /// The body's name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// A control named in the flow condition does not exist.
    #[error("no control named {0:?} in the geometry")]
    UnknownControl(String),
    /// A reference quantity was not positive and finite.
    #[error("reference {name} = {value} must be finite and positive")]
    Reference {
        /// The quantity.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A control point lies on a vortex segment or a panel edge of another element.
    #[error("control point of panel {panel} lies on a singular element of panel {other}")]
    ControlPointOnSingularity {
        /// The panel whose control point it is.
        panel: usize,
        /// The panel whose element it lies on.
        other: usize,
    },
    /// The influence matrix is singular (coincident or overlapping surfaces).
    #[error("the influence matrix is singular (smallest relative pivot {pivot:e})")]
    Singular {
        /// The smallest pivot divided by the largest.
        pivot: f64,
    },
    /// A closed-body mesh is not watertight.
    #[error("the mesh is not closed: some edge is not shared by exactly two panels, in opposite directions")]
    OpenMesh,
    /// The dense system would need more memory than allowed.
    #[error("{unknowns} unknowns need {bytes} bytes of dense matrices, more than the limit of {limit} bytes (raise `memory_limit` in the options, or use fewer panels)")]
    TooLarge {
        /// Unknowns of the system.
        unknowns: usize,
        /// Bytes its dense matrices need.
        bytes: u64,
        /// The limit in force (the options' limit, or the machine's memory if smaller).
        limit: u64,
    },
    /// The mesh has no panels.
    #[error("the mesh has no panels")]
    Empty,
    /// A surface grid of the unsteady lattice is malformed, or a motion changed its layout.
    #[error("surface grid: {0}")]
    Grid(&'static str),
    /// A surface motion does not fit its lattice (another panel layout, or a bad interval).
    #[error("surface motion: {0}")]
    Motion(&'static str),
    /// An AVL run case whose constraints the Newton iteration could not meet.
    #[error("run case {case} ({name}) did not converge in {steps} Newton steps: its constraints may have no solution")]
    NoRunSolution {
        /// The case's number.
        case: usize,
        /// Its name.
        name: String,
        /// The steps taken.
        steps: usize,
    },
    /// An AVL run case that cannot be taken as asked.
    #[error("run case {case}: {reason}")]
    RunCase {
        /// The case's number.
        case: usize,
        /// Why.
        reason: String,
    },
    /// A model's cache was left poisoned by a panic in another thread.
    #[error("{0} was poisoned by a panic in another thread")]
    Poisoned(&'static str),
    /// A surface's flat wake passes through another surface, where the panel method's
    /// constant interior potential cannot hold.
    #[error("the wake of {wake:?} passes through {surface:?}: the panel method's flat wake cannot pass through a surface (move it out of the wake's path, or use the vortex lattice)")]
    WakeThroughSurface {
        /// The surface whose wake it is.
        wake: String,
        /// The surface it passes through.
        surface: String,
    },
    /// Two surfaces' closed meshes overlap or share a face.
    #[error("surfaces {first:?} and {second:?} overlap or share a face: the panel method needs every closed surface apart (fold one surface about a hinge rather than joining two, and stand a fin on a tail's skin, not inside it)")]
    SurfacesOverlap {
        /// One surface.
        first: String,
        /// The other.
        second: String,
    },
    /// A derivative outside its physical bounds: the solution is not to be trusted.
    #[error("{name} = {value:.4} is outside its physical bounds ({bounds})")]
    Unphysical {
        /// The derivative's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The bounds, in words.
        bounds: String,
    },
    /// An error at one node of a database, named by its parameter values.
    #[error("at {node}: {source}")]
    AtNode {
        /// The node's parameter values, `name = value` each.
        node: String,
        /// What went wrong there.
        source: Box<PanelError>,
    },
    /// A result came out non-finite.
    #[error("the solution is not finite ({0})")]
    NonFinite(&'static str),
}

/// The result type of the panel crate.
pub type Result<T, E = PanelError> = std::result::Result<T, E>;
