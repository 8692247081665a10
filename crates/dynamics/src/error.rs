//! The error type of the dynamics crate.

use thiserror::Error;

/// Everything that can go wrong in a dynamics model or an integration.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A parameter was outside its valid range (or not finite).
    #[error("{name} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is valid.
        valid: &'static str,
    },
    /// An inertia tensor is not symmetric positive definite or breaks the triangle inequality.
    #[error("inertia tensor of {part:?} is not physical: {reason}")]
    Inertia {
        /// The part it belongs to.
        part: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A schedule runs backwards in time.
    #[error("schedule ends at t = {end} s before it starts at t = {start} s")]
    Backwards {
        /// Start time, s.
        start: f64,
        /// End time, s.
        end: f64,
    },
    /// The airspeed is too small for the angle of attack to be defined.
    #[error("airspeed {airspeed} m/s is too small to define the angle of attack")]
    NoAirspeed {
        /// The airspeed, m/s.
        airspeed: f64,
    },
    /// A morph parameter lies outside a table's grid.
    #[error("{name} = {value} lies outside the table's grid [{min}, {max}]")]
    OutsideTable {
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
        /// Smallest grid value.
        min: f64,
        /// Largest grid value.
        max: f64,
    },
    /// A table grid axis that is not two or more increasing finite values.
    #[error("the {axis} grid must hold two or more increasing finite values")]
    TableGrid {
        /// The axis.
        axis: String,
    },
    /// Tables whose axes are not an aircraft's morph parameters.
    #[error("tables on the axes {found:?} for an aircraft with the morph parameters {expected:?}")]
    TableAxes {
        /// The tables' axes.
        found: Vec<String>,
        /// The aircraft's parameters.
        expected: Vec<String>,
    },
    /// An aircraft definition that cannot be built.
    #[error(transparent)]
    Geometry(#[from] morph_geometry::GeometryError),
    /// A morph state with another number of parameters than the model or table expects.
    #[error("a morph state of {found} parameters where {expected} are expected")]
    MorphDimension {
        /// The parameters expected.
        expected: usize,
        /// The parameters given.
        found: usize,
    },
    /// A table with the wrong number of values, or a non-finite one.
    #[error("table {name:?} needs {expected} finite values, found {found} ({non_finite} not finite)")]
    TableValues {
        /// The table's name.
        name: String,
        /// The values its grid needs.
        expected: usize,
        /// The values given.
        found: usize,
        /// How many of them are not finite.
        non_finite: usize,
    },
    /// A coefficient table that is needed but absent.
    #[error("no table named {name:?}")]
    MissingTable {
        /// The table's name.
        name: String,
    },
    /// More control-surface channels than a flight model flies.
    #[error("{found} control-surface channels, more than the {most} a flight model flies")]
    TooManyChannels {
        /// The channels asked for.
        found: usize,
        /// The most there can be.
        most: usize,
    },
    /// A coefficient-table CSV that cannot be read.
    #[error("table CSV, line {line}: {problem}")]
    TableCsv {
        /// The 1-based line (0 for a file with no header).
        line: usize,
        /// What is wrong there.
        problem: &'static str,
    },
    /// The state or its derivative became non-finite.
    #[error("non-finite {what} at t = {time} s (state {state:?})")]
    NonFinite {
        /// What was non-finite.
        what: &'static str,
        /// The time, s.
        time: f64,
        /// The state at that time.
        state: Vec<f64>,
    },
    /// The adaptive step fell below its minimum.
    #[error("step size {step:e} s too small at t = {time} s")]
    StepTooSmall {
        /// The time, s.
        time: f64,
        /// The rejected step, s.
        step: f64,
    },
    /// An aerodynamic model could not evaluate its loads: its own error as the source (downcast
    /// it to the model's error type, e.g. the panel crate's `PanelError`).
    #[error("aerodynamic model failed: {0}")]
    Aerodynamics(#[source] std::sync::Arc<dyn std::error::Error + Send + Sync>),
    /// A morph parameter named that the aircraft does not have.
    #[error("the aircraft has no morph parameter {0:?}")]
    UnknownParameter(String),
    /// The system of equations for the accelerations is singular.
    #[error("the mass matrix is singular")]
    SingularMassMatrix,
    /// A file could not be written.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The message.
        message: String,
    },
}

/// The result type of the dynamics crate.
pub type Result<T, E = DynamicsError> = std::result::Result<T, E>;

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DynamicsError::OutOfRange { name, value, valid: "finite" })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DynamicsError::OutOfRange { name, value, valid: "finite and > 0" })
    }
}
