//! Control design for the `morph-dynamics` workspace: [`trim`] for straight level, climbing or
//! descending flight; [`linearize`] any model by central differences, and the thesis's
//! [`longitudinal`] model numerically and analytically; [`modes`]; single-input pole placement by
//! Bass–Gura and Ackermann ([`place`]); multi-input linear-quadratic regulators ([`lqr`]); and the
//! altitude-hold stability augmentation ([`sas`]); the frozen-time modes of a morph ([`frozen`]).
//!
//! ```
//! use morph_control::place::{place, Method};
//! use nalgebra::{Complex, DMatrix, DVector};
//!
//! // A double integrator placed at s = −1 ± 2i: K = [5, 2].
//! let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
//! let b = DVector::from_vec(vec![0.0, 1.0]);
//! let p = place(&a, &b, &[Complex::new(-1.0, 2.0), Complex::new(-1.0, -2.0)], Method::BassGura)?;
//! assert!((p.gain[0] - 5.0).abs() < 1e-12 && (p.gain[1] - 2.0).abs() < 1e-12);
//! # Ok::<(), morph_control::ControlError>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

/// The linear-algebra crate whose vectors and matrices this crate's API takes: use this re-export
/// to get the matching version (a major version change of it is a breaking release of this crate).
pub use nalgebra;
/// Complex numbers of eigenvalues and pole targets (nalgebra's, from `num-complex`).
pub use nalgebra::Complex;

pub mod error;
pub mod feedback;
pub mod frozen;
pub mod lateral_hold;
pub mod level;
pub mod linearize;
pub mod longitudinal;
pub mod lqr;
pub mod modes;
pub mod optimal;
pub mod performance;
pub mod place;
pub mod sas;
pub mod six_dof;
pub mod speed_change;
pub mod trim;

pub use error::{ControlError, Result};
