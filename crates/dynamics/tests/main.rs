//! The integration tests of `morph-dynamics-core`, one module a file, built into one test binary (linking one
//! binary instead of one a file is most of the test build's time).

mod models;
mod moving_parts;
mod tables;
