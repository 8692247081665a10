//! The integration tests of `morph-panel`, one module a file, built into one test binary (linking one
//! binary instead of one a file is most of the test build's time).

mod avl_reference;
mod avl_samples;
mod drag_tables;
mod flow_basis;
mod in_the_loop;
mod metamorphic;
mod panel_folds;
mod seam;
mod section_polars;
mod source_doublet;
mod surface_motion;
mod unsteady;
mod viscous_strips;
mod vortex_lattice;
