//! The error type of the control crate.

use morph_dynamics_core::DynamicsError;
use thiserror::Error;

/// Everything that can go wrong in trim, linearisation, modal analysis or pole placement.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// The model could not be evaluated.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A trim target that is not finite or not physical.
    #[error("trim target: {name} = {value} ({valid})")]
    TrimTarget {
        /// The target's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        valid: &'static str,
    },
    /// The trim equations are singular: the controls used cannot change the forces and moments
    /// that must balance.
    #[error("no trim: the trim equations are singular at iteration {iteration} (no control authority)")]
    NoControlAuthority {
        /// The Newton iteration where it happened.
        iteration: usize,
    },
    /// The wing cannot lift the weight at this airspeed within the angle-of-attack range.
    #[error("no trim at {airspeed} m/s: the lift needed is {required:.4} N, and at most {available:.4} N can be made within the angle-of-attack range (fly faster)")]
    InsufficientLift {
        /// Airspeed, m/s.
        airspeed: f64,
        /// Lift needed, N.
        required: f64,
        /// The most lift the model gives at the largest angle of attack, N.
        available: f64,
    },
    /// The propulsion cannot balance the drag (and the climb) at this airspeed.
    #[error("no trim at {airspeed} m/s: the thrust needed is {required:.4} N, and the engine gives at most {available:.4} N there")]
    InsufficientThrust {
        /// Airspeed, m/s.
        airspeed: f64,
        /// Thrust needed, N.
        required: f64,
        /// Full-throttle thrust at this airspeed, N.
        available: f64,
    },
    /// The trim needs a variable beyond its bounds.
    #[error("no trim: the {variable} needed, {value:.4}, is outside [{min:.4}, {max:.4}]{hint}")]
    TrimOutOfBounds {
        /// The variable.
        variable: &'static str,
        /// The value the trim needs.
        value: f64,
        /// Its lower bound.
        min: f64,
        /// Its upper bound.
        max: f64,
        /// What it means physically (empty where nothing more can be said).
        hint: &'static str,
    },
    /// The trim iteration did not converge.
    #[error("trim did not converge in {iterations} iterations (residual {residual:e})")]
    NotConverged {
        /// Iterations made.
        iterations: usize,
        /// The last residual norm.
        residual: f64,
    },
    /// The pair (A, b) is not controllable (or too close to it to place poles reliably).
    #[error("(A, b) is not controllable: rank {rank} of {size}, condition number {condition:e}")]
    Uncontrollable {
        /// Numerical rank of the controllability matrix.
        rank: usize,
        /// State dimension.
        size: usize,
        /// Its condition number.
        condition: f64,
    },
    /// A complex target pole has no conjugate partner.
    #[error("target pole {index} ({re} + {im}i) has no complex conjugate among the targets")]
    UnpairedPole {
        /// Its index.
        index: usize,
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// Sizes that do not match.
    #[error("dimension mismatch: {what}: expected {expected}, found {found}")]
    Dimension {
        /// What was counted.
        what: &'static str,
        /// The size expected.
        expected: usize,
        /// The size given.
        found: usize,
    },
    /// A state or input name that the model does not have.
    #[error("no {kind} named {name:?}")]
    UnknownName {
        /// State or input.
        kind: &'static str,
        /// The name asked for.
        name: String,
    },
    /// A weight of the LQR that must be positive definite is not.
    #[error("the LQR weight {weight} is not symmetric positive definite")]
    WeightNotDefinite {
        /// Which weight.
        weight: &'static str,
    },
    /// The Riccati equation's Hamiltonian has eigenvalues on (or numerically at) the imaginary
    /// axis: a mode on the axis that Q does not see, or that the inputs cannot move.
    #[error("no stabilising Riccati solution: the Hamiltonian has an eigenvalue on the imaginary axis (nearest |Re λ| / |λ|max = {distance:e})")]
    ImaginaryAxisEigenvalue {
        /// The smallest |real part| of its eigenvalues relative to the largest modulus.
        distance: f64,
    },
    /// The Riccati solution found does not stabilise the loop: an unstable mode the inputs cannot
    /// reach, or one that Q does not penalise.
    #[error("no stabilising Riccati solution: the closed loop's largest real part is {largest_real_part:e} (residual {residual:e})")]
    NoStabilisingSolution {
        /// The largest real part of the closed loop's eigenvalues.
        largest_real_part: f64,
        /// The relative Riccati residual reached.
        residual: f64,
    },
    /// A model outside the assumptions of the analysis asked for.
    #[error("{0}")]
    Assumption(&'static str),
    /// A value was not finite.
    #[error("non-finite {0}")]
    NonFinite(&'static str),
    /// An analysis's input that does not fit it (no drag tables, no feasible shape, a speed at
    /// which the aircraft does not fly), said in a sentence.
    #[error("{0}")]
    Input(String),
    /// No shape meets the constraints at a flight condition.
    #[error("no feasible shape at {airspeed} m/s: the least violating breaks {}", violated.join(", "))]
    Infeasible {
        /// Airspeed, m/s.
        airspeed: f64,
        /// The constraints the least violating shape breaks (`throttle`, `stall`, …; `trim` where
        /// no shape trims).
        violated: Vec<String>,
    },
}

/// The result type of the control crate.
pub type Result<T, E = ControlError> = std::result::Result<T, E>;
