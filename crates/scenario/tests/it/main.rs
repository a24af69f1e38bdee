//! The integration tests of `floe-scenario`, one module per subject, built as one test binary
//! (one link instead of one per file keeps CI's build phase short).

mod analysis;
mod checkpoint;
mod geometry;
mod motion;
mod piston_flume;
mod run;
mod scene;
