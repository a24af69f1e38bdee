//! The integration tests of `floe-coupling`, one module per subject, built as one test binary
//! (one link instead of one per file keeps CI's build phase short).

mod elastic;
mod floating_box;
mod hydrostatic_plate;
mod melting;
mod mooring;
mod moving_wall;
mod simulation;
mod sloshing;
mod state;
mod strong_coupling;
mod three_d;
mod wall_contact;
