//! # floe-isph — incompressible SPH fluid by projection
//!
//! The incompressible fluid of Meylan, Tran-Duc & Thamwattana (eqs. 1–7), on top of
//! `floe-kernel` only: a prediction–correction (projection) step with a pressure Poisson
//! equation solved on faer sparse matrices, free-surface detection, wall boundaries and an
//! adaptive time step. See [`Isph::step`] for the algorithm and `PHYSICS.md` §2 for the
//! equations.

#![warn(missing_docs)]

pub mod cases;
pub mod error;
pub mod params;
pub mod ppe;
pub mod solver;
pub mod step;

pub use error::{Error, Result};
pub use params::{
    ArtificialViscosity, CAVITATION_PRESSURE, Divergence, FluidParams, LANDING_STEPS, PpeSource,
    PressureGradient, Shifting, TimeStepControl, landing_step,
};
pub use solver::{
    ConjugateGradient, MULTIGRID_FROM, Preconditioner, PressureSolver, SparseCholesky,
};
pub use step::{Boundary, Fluid, Isph, IsphState, StepReport};
