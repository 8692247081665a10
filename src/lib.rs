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
