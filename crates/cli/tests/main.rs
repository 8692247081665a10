//! The integration tests of `morph-dynamics-cli`, one module a file, built into one test binary (linking one
//! binary instead of one a file is most of the test build's time).

mod cli;
mod payoff;
