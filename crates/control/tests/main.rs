//! The integration tests of `morph-control`, one module a file, built into one test binary (linking one
//! binary instead of one a file is most of the test build's time).

mod control;
mod lateral_hold;
mod navion;
mod six_dof;
