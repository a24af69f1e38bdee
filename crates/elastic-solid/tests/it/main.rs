//! The integration tests of `floe-elastic`, one module per subject, built as one test binary
//! (one link instead of one per file keeps CI's build phase short).

mod errors;
mod patch;
mod plate;
mod removal;
mod rigid;
mod sag;
mod supports;
