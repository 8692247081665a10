//! Geometry of morphing wings for the `morph-dynamics` workspace.
//!
//! NACA 4-digit sections from their closed-form equations, wings made of sections joined by straight
//! segments (mirrored, or with independent halves for asymmetric morphing), the shape freedoms of a
//! morphing wing as one parameter struct, the thesis's pivoting-sweep and Henry & Pines's
//! telescoping-span mechanisms, and from any morph state a vortex lattice (in AVL's placement by
//! default, or on the mean surface) and a closed surface mesh with its wake. Mass properties of components that move with the morph,
//! AVL geometry input and VTK output complete it.
//!
//! Units are SI and angles radians; the body axes are AVL's (x aft, y right, z up).
//!
//! ```
//! use morph_geometry::{Lattice, LiftingSurface, MorphParameters, Spacing, SurfaceMesh};
//!
//! // The thesis MAV's wing swept back 20° and extended to 4.1 ft.
//! let state = MorphParameters {
//!     sweep: 20f64.to_radians(),
//!     span: 4.1 * morph_geometry::FOOT,
//!     ..MorphParameters::default()
//! };
//! let wing = state.wing("wing")?;
//! assert!((wing.aspect_ratio() - 4.1).abs() < 1e-12);
//!
//! let surface = LiftingSurface::new(wing, 8, 12, Spacing::Cosine);
//! let lattice = Lattice::new(std::slice::from_ref(&surface))?;
//! assert_eq!(lattice.len(), 8 * 24);
//!
//! let mesh = SurfaceMesh::closed(&[surface], 20.0)?;
//! assert!(mesh.is_watertight());
//! # Ok::<(), morph_geometry::GeometryError>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

/// The linear-algebra crate whose vectors and matrices this crate's API takes: use this re-export
/// to get the matching version (a major version change of it is a breaking release of this crate).
pub use nalgebra;

pub mod airfoil;
pub mod avl;
pub mod avl_mass;
mod avl_placement;
pub mod avl_run;
pub mod axes;
pub mod body;
mod crossing;
pub mod definition;
pub mod error;
pub mod lattice;
pub mod mesh;
pub mod morph;
pub mod naca;
pub mod polar;
pub mod spacing;
pub mod spline;
pub mod surface;
pub mod vtk;
pub mod wing;

pub use airfoil::{Airfoil, CoordinateAirfoil};
pub use avl::{read_avl_print, AvlGeometry};
pub use avl_mass::AvlMass;
pub use avl_run::{parse_run_cases, Constraint, RunCase};
pub use body::{BodyShape, SlenderBody};
pub use error::{GeometryError, Result};
pub use lattice::{ControlGroup, ControlPanel, Lattice, LatticePanel, LatticeSurface, Strip, VortexPlacement};
pub use mesh::{MeshConflicts, MeshPanel, PanelGrid, PanelKind, SurfaceMesh, WakePanel};
pub use morph::{MorphParameters, PivotingWing, TelescopingWing};
pub use naca::{Naca4, TrailingEdge};
pub use polar::{Cdcl, PolarCurve, PolarTable, SectionPolar, StripPolar};
pub use spacing::{avl_chordwise, avl_spacer, avl_spanwise, ChordwisePoints, Spacing};
pub use surface::{Aircraft, LiftingSurface, Reference, Spanwise, MAX_PANELS};
pub use vtk::VtkPolyData;
pub use wing::{Chain, Layout, Section, SectionControl, Wing};

/// One international foot in metres (the thesis's lengths).
pub const FOOT: f64 = 0.3048;
