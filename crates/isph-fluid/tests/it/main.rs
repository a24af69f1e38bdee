//! The integration tests of `floe-isph`, one module per subject, built as one test binary
//! (one link instead of one per file keeps CI's build phase short).

mod cavitation;
mod dam_break;
mod hydrostatic;
mod offered;
mod periodic;
mod poiseuille;
mod squeeze;
mod stability;
mod waves;
