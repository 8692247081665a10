//! The bridge from the solvers to the flight model: everything that turns a shape's solution into
//! the loads the flight-dynamics crate reads, and its state into a solver's flow.
//!
//! The solvers speak AVL's convention (geometry axes x aft, y right, z up; $C_L$ and $C_D$ along
//! the wind axes, $C_Y$ along the body y axis, the stability-axis $C_l'$, $C_m$, $C_n'$), and so
//! does the flight model's coefficient set ([`morph_dynamics_core::coefficient::Load`]), so a
//! coefficient crosses unchanged; what changes is said once, in the [`adapter`]: the flow of a
//! flight state, the loads of a solution, the profile drag along the wind, and the solvers' errors
//! as the flight model's sources. Every module here goes through it:
//!
//! - [`database`]: coefficient tables of an aircraft definition over its morph grid;
//! - [`drag`]: its drag tables, the induced and profile drag at any speed;
//! - [`avl`]: the lattice of an AVL geometry and mass file as a rigid aircraft;
//! - [`in_the_loop`]: the lattice of the current shape solved during a simulation;
//! - [`coupled`]: the lattice in the loop with the unsteady lattice's shed-wake departure from it;
//! - [`morphing`]: a definition's surfaces as the unsteady lattice's moving grids;
//! - [`shard_file`]: a database, whole or a shard of it, as one text file;
//! - [`polars`]: computed section polars given to a definition's surfaces.

pub mod adapter;
pub mod avl;
pub mod coupled;
pub mod database;
pub mod drag;
pub mod in_the_loop;
pub mod morphing;
pub mod polars;
pub mod shard_file;

/// The flight crate's types a database returns and takes, so that a user of this crate alone can
/// name them.
pub use morph_dynamics_core::table::{Axis, CoefficientTables, Grid};
