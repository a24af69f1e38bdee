//! The integration tests of `floe-kernel`, one module per subject, built as one test binary
//! (one link instead of one per file keeps CI's build phase short).

mod kernels;
mod multigrid;
mod neighbours;
mod operators;
mod sparse;
mod storage;
