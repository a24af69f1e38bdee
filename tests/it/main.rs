//! The integration tests of `floe`, one module per subject, built as one test binary
//! (one link instead of one per file keeps CI's build phase short).

mod convergence;
mod errors;
mod floe_cli;
