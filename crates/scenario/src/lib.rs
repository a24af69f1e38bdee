//! # floe-scenario — scenes, geometry, motions, probes and output
//!
//! What users touch first: geometry builders ([`geometry`]: tanks with wall layers, sloped
//! beaches, piston paddles, floating plates at their draft), prescribed motions
//! ([`motion`]: the paper's piston, eq. 15, a ramped sinusoid, a CSV time series).

#![warn(missing_docs)]

pub mod error;
pub mod geometry;
pub mod motion;

pub use error::{Error, Result};
