//! The integration tests of `floe-heat`, one module per subject, built as one test binary
//! (one link instead of one per file keeps CI's build phase short).

mod boundaries;
mod conduction;
mod contact;
mod energy;
mod materials;
mod stefan;
