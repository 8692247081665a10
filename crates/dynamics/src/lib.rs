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
//!   thesis's SURFACES tables among them); [`schedule`]: morph schedules; [`atmosphere`]: ISA; [`integrate`]: RK4 and
//!   Dormand–Prince 5(4); [`mav`]: the default aircraft; [`history`]: time histories and CSV.
//!
//! ```
//! use morph_dynamics_core::aero::Controls;
//! use morph_dynamics_core::aircraft::State;
//! use morph_dynamics_core::morph::Morphing;
//! use morph_dynamics_core::mav::{ThesisMav, CRUISE_ALTITUDE, CRUISE_SPEED};
//! use morph_dynamics_core::schedule::Schedule;
//!
//! // The default aircraft extending its span from t = 11 s to t = 20 s.
//! let morphing = Morphing::from([Schedule::constant(0.0)?, Schedule::ramp(0.0, 1.0, 11.0, 20.0)?]);
//! let aircraft = ThesisMav::default().aircraft(morphing)?;
//! let mut x = State::zeros();
//! x[0] = CRUISE_SPEED;
//! x[11] = -CRUISE_ALTITUDE;
//! let controls = Controls { throttle: 0.3, ..Controls::default() };
//! let dx = aircraft.derivative(15.0, &x, &controls)?;
//! assert!(dx.iter().all(|v| v.is_finite()));
//! # Ok::<(), morph_dynamics_core::DynamicsError>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

/// The linear-algebra crate whose vectors and matrices this crate's API takes: use this re-export
/// to get the matching version (a major version change of it is a breaking release of this crate).
pub use nalgebra;

pub mod aero;
pub mod aircraft;
pub mod atmosphere;
pub mod body;
pub mod coefficient;
pub mod definition;
pub mod error;
pub mod history;
pub mod integrate;
pub mod longitudinal;
pub mod mav;
mod memo;
pub mod morph;
pub mod roll;
pub mod scenario;
pub mod schedule;
pub mod table;
pub mod units;

pub use error::{DynamicsError, Result};
