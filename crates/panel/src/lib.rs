//! Aerodynamic solvers for the `morph-dynamics` workspace: a vortex-lattice method on the mean
//! surfaces of `morph-geometry`'s lattices, with loads, Trefftz-plane induced drag, span loading and
//! stability and control derivatives from one factorisation ([`vortex_lattice`]); and the slides'
//! constant-strength source–doublet panel method on closed meshes of thick wings and bodies
//! ([`source_doublet`]). Both return the same flow-condition, load and derivative types. An unsteady
//! vortex lattice ([`unsteady`]) sheds a wake from surfaces that move and change shape in time.
//!
//! ```
//! use morph_geometry::{Lattice, LiftingSurface, MorphParameters, Reference, Spacing};
//! use morph_panel::{FlowCondition, VlmOptions, VortexLattice};
//!
//! // A flat rectangular wing of aspect ratio 5.
//! let wing = MorphParameters::rectangular(5.0, 1.0, 0.12)
//!     .wing("wing")?;
//! let surface = LiftingSurface::new(wing, 6, 16, Spacing::Cosine);
//! let lattice = Lattice::new(&[surface])?;
//! let reference = Reference { area: 5.0, chord: 1.0, span: 5.0, point: Default::default() };
//! let model = VortexLattice::new(lattice, reference, VlmOptions::default())?;
//!
//! let (solution, d) = model.derivatives(&FlowCondition::new(20.0, 4f64.to_radians()))?;
//! // Helmbold's estimate is 4.25 per radian; a lifting surface sits a few percent below it.
//! assert!(d.alpha.lift > 3.9 && d.alpha.lift < 4.25);
//! assert!((solution.span_efficiency - 1.0).abs() < 0.05);
//! # Ok::<(), morph_panel::PanelError>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

/// The linear-algebra crate whose vectors and matrices this crate's API takes: use this re-export
/// to get the matching version (a major version change of it is a breaking release of this crate).
pub use nalgebra;

pub mod avl_model;
pub mod avl_names;
pub mod avl_run;
pub mod biot_savart;
pub mod body;
pub mod error;
pub mod flight;
pub mod flow;
mod kernel;
pub mod linear;
pub mod loads;
pub mod panel_influence;
pub mod resolution;
pub mod section;
pub mod source_doublet;
pub mod surface_motion;
pub mod unsteady;
pub mod vortex_lattice;

pub use avl_model::avl_model;
pub use avl_names::{against_avl_print, avl_quantities, compare_with_avl, Agreement};
pub use error::{PanelError, Result};
pub use flow::{FlowCondition, SEA_LEVEL_DENSITY, SEA_LEVEL_VISCOSITY};
pub use loads::{Coefficients, Loads, StabilityDerivatives};
pub use resolution::ResolutionWarning;
pub use source_doublet::{PanelMethod, PanelOptions, PanelSolution};
pub use surface_motion::SurfaceMotion;
pub use vortex_lattice::{StripLoad, VlmOptions, VlmSolution, VortexCore, VortexLattice, MAX_MACH};
