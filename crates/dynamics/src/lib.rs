//! Flight dynamics of morphing aircraft for the `morph-dynamics` workspace.
//!
//! * [`body`]: rigid bodies with moving parts, the 6 × 6 equations of motion about a body-fixed
//!   point with the first moment, the inertia and the relative angular momentum and their rates;
//!   Henry & Pines's moment equations and their morphing terms ΔL, ΔM, ΔN.
//! * [`aircraft`]: the six-degree-of-freedom aircraft with Euler angles or a quaternion;
//!   [`longitudinal`]: the slides' longitudinal model with $I_{yy}(t)$; [`roll`]: the
//!   one-degree-of-freedom span-morphing roll and its closed form.
//! * [`morph`]: the morph state of any number of named parameters and its schedules;
//!   [`aero`], [`coefficient`] and [`table`]: aerodynamics behind one trait, typed coefficient
//!   names, coefficient tables over N morph parameters with multilinear interpolation (the
//!   thesis's SURFACES tables among them); [`drag`]: induced and strip profile drag over the morph
//!   grid at any speed; [`schedule`]: morph schedules; [`atmosphere`]: ISA; [`integrate`]: RK4 and
//!   Dormand–Prince 5(4); [`builtin`]: the default aircraft (its file and tables); [`history`]: time histories and CSV;
//!   [`lag`]: a quasi-steady model with the lag of a shape change.
//!
//! ```
//! use morph_dynamics_core::aero::{AeroInput, Controls, TableAero};
//! use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
//! use morph_dynamics_core::morph::MorphState;
//! use morph_dynamics_core::nalgebra::Vector3;
//! use morph_dynamics_core::table::{CoefficientTables, Grid};
//!
//! // A rigid aircraft's table aerodynamics (a grid of no morph axes holds constants).
//! let mut tables = CoefficientTables::new(Grid::new(vec![])?);
//! tables.insert(Coefficient::of(Load::Lift, Variable::Alpha), vec![5.0])?;
//! tables.insert(Coefficient::of(Load::Pitch, Variable::Alpha), vec![-0.8])?;
//! let aero = TableAero::new(tables, [0.5, 0.2, 2.5], &[(Coefficient::of(Load::Drag, Variable::Constant), 0.03)])?;
//! let flow = AeroInput::from_velocity(&Vector3::new(15.0, 0.0, 1.0), Vector3::zeros(), 1.2, Controls::default(), MorphState::default())?;
//! let [cl, cd, ..] = aero.coefficients(&flow)?;
//! assert!((cl - 5.0 * flow.alpha).abs() < 1e-12 && (cd - 0.03).abs() < 1e-12);
//! # Ok::<(), morph_dynamics_core::DynamicsError>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

/// The geometry crate whose aircraft definitions this crate's [`definition`] module flies: use this
/// re-export to get the matching version.
pub use morph_geometry;
/// The linear-algebra crate whose vectors and matrices this crate's API takes: use this re-export
/// to get the matching version (a major version change of it is a breaking release of this crate).
pub use nalgebra;

pub mod aero;
pub mod aircraft;
pub mod atmosphere;
pub mod body;
#[cfg(feature = "files")]
#[cfg_attr(docsrs, doc(cfg(feature = "files")))]
pub mod builtin;
pub mod coefficient;
pub mod definition;
pub mod drag;
pub mod error;
pub mod history;
pub mod integrate;
pub mod lag;
pub mod longitudinal;
mod memo;
pub mod morph;
pub mod roll;
pub mod scenario;
pub mod schedule;
pub mod table;
pub mod units;

pub use error::{DynamicsError, Result};
