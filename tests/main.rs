//! The integration tests of `morph-dynamics`, one module a file, built into one test binary (linking one
//! binary instead of one a file is most of the test build's time).

mod aircraft_definition;
mod avl_flight;
mod thesis_definition;
mod thesis_study;
