//! # floe-scenario — scenes, geometry, motions, probes and output
//!
//! What users touch first:
//! - [`geometry`]: particles of boxes and polygons on one lattice, tanks with wall layers,
//!   sloped beaches, piston paddles, floating plates at their hydrostatic draft;
//! - [`motion`]: prescribed wall motions (the paper's piston, eq. 15; a ramped sinusoid; a
//!   CSV time series), for the piston's moving wall;
//! - [`scene`]: the [`Scene`] struct, in Rust or TOML, validated before anything runs, and
//!   the bundled scenes; [`build`](mod@build): a scene's [`Simulation`](floe_coupling::Simulation);
//! - [`probes`] and [`output`]: wave gauges, pressure probes, body motion and energies as
//!   CSV, ParaView particle files, PNG pictures, all written atomically;
//! - [`run`](mod@run): a scene's run into its output folder, with its summary;
//!   [`checkpoint`]: the run's state in one file, from which a resumed run continues bit
//!   for bit.

#![warn(missing_docs)]

pub mod analysis;
pub mod build;
pub mod checkpoint;
pub mod error;
pub mod geometry;
pub mod motion;
pub mod output;
pub mod plot;
pub mod probes;
pub mod run;
pub mod scene;

pub use build::{Body, Built, Layout, SceneSimulation};
pub use checkpoint::Checkpoint;
pub use error::{Error, Result};
pub use run::{RunOptions, RunSummary, run_scene, run_scene_with};
pub use scene::Scene;
