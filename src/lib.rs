//! Aerodynamics and flight dynamics of morphing aircraft.
//!
//! This umbrella crate re-exports the workspace's libraries, each behind a feature of the same name
//! (all on by default):
//!
//! | module | crate | what it holds |
//! |---|---|---|
//! | [`geometry`] | `morph-geometry` | NACA sections, morphing wings, aircraft definitions (JSON files with `files`), lattices and closed meshes, AVL/VTK files |
//! | [`panel`] | `morph-panel` | vortex-lattice, source–doublet and unsteady solvers, loads, stability derivatives, databases of aircraft definitions, the AVL flight model |
//! | [`dynamics`] | `morph-dynamics-core` | 6-DOF with moving parts and time-varying inertia, N-parameter morph states and tables, flight from a definition, reduced models, integrators |
//! | [`control`] | `morph-control` | trim, linearisation, modes, level-flight analysis, pole placement and LQR, the SAS designs |
//!
//! ```
//! # #[cfg(feature = "geometry")] {
//! use morph_dynamics::geometry::{MorphParameters, FOOT};
//!
//! let wing = MorphParameters { span: 4.1 * FOOT, ..MorphParameters::default() }.wing("wing")?;
//! assert!((wing.aspect_ratio() - 4.1).abs() < 1e-12);
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The whole chain, from an aircraft file to a flight under an LQR on every control
//! (`examples/chain.rs` is the same as a program):
//!
//! ```
//! # #[cfg(all(feature = "panel", feature = "control", feature = "files"))] {
//! use morph_dynamics::control::{feedback::StateFeedback, level::level_flight, lqr::lqr, trim};
//! use morph_dynamics::dynamics::{aero::TableAero, definition, scenario};
//! use morph_dynamics::geometry::definition::AircraftDefinition;
//! use morph_dynamics::nalgebra::DMatrix;
//! use morph_dynamics::panel::flight::database::{self, DatabaseOptions};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/aircraft/folding_tip.json");
//! let file = AircraftDefinition::from_json(&std::fs::read_to_string(path)?)?;
//! let tables = database::build(&file, &database::grid(&file)?, &DatabaseOptions::default(), &|_, _| {})?;
//! // The tips folded half way, held there.
//! let aircraft = definition::aircraft_at(&file, &[("fold", 0.785)], TableAero::from_definition(&file, tables)?)?;
//! let target = trim::TrimTarget { airspeed: 18.0, altitude: 100.0, flight_path_angle: 0.0, time: 0.0 };
//! let flight = level_flight(&aircraft, &target, &trim::TrimBounds::default(), None)?;
//! println!("{flight}"); // the trim, then each mode named
//! let model = &flight.state_space; // u, v, w, p, q, r, φ, θ; elevator, throttle, aileron, rudder
//! let design = lqr(&model.a, &model.b, &DMatrix::identity(8, 8), &DMatrix::identity(4, 4))?;
//! assert!(design.closed_loop.iter().all(|z| z.re < 0.0));
//! let law = StateFeedback::new(model, &design.gain, &flight.trim)?;
//! let mut start = flight.trim.state;
//! start[3] += 0.2; // a roll-rate disturbance, rad/s
//! let run = scenario::Scenario { duration: 10.0, ..scenario::Scenario::default() };
//! let history = scenario::fly(&aircraft, &start, &law.law(), &run, &file.parameter_names())?;
//! let bank = history.channel("phi_rad").and_then(|c| c.last().copied()).unwrap_or(f64::NAN);
//! assert!(bank.abs() < 1e-3, "bank after 10 s: {bank} rad");
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

/// The linear-algebra crate whose vectors and matrices the API takes: use this re-export to get the
/// matching version (a major version change of it is a breaking release of this crate).
pub use nalgebra;
/// Complex numbers of eigenvalues and pole targets (nalgebra's, from `num-complex`).
pub use nalgebra::Complex;

/// Geometry: sections, wings, morph parameters, meshes, mass properties and files.
#[cfg(feature = "geometry")]
#[cfg_attr(docsrs, doc(cfg(feature = "geometry")))]
pub mod geometry {
    pub use morph_geometry::*;
}

/// Aerodynamics: vortex-lattice and source–doublet panel solvers.
#[cfg(feature = "panel")]
#[cfg_attr(docsrs, doc(cfg(feature = "panel")))]
pub mod panel {
    pub use morph_panel::*;
}

/// Flight dynamics with time-varying inertia.
#[cfg(feature = "dynamics")]
#[cfg_attr(docsrs, doc(cfg(feature = "dynamics")))]
pub mod dynamics {
    pub use morph_dynamics_core::*;
}

/// Trim, linearisation, modal analysis and pole placement.
#[cfg(feature = "control")]
#[cfg_attr(docsrs, doc(cfg(feature = "control")))]
pub mod control {
    pub use morph_control::*;
}
