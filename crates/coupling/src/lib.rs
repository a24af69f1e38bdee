//! # floe-coupling — the multi-physics time loop
//!
//! [`Simulation`] owns a fluid (`floe-isph`) with its solver, wall sets (fixed, or moving
//! with a prescribed [`Motion`](floe_elastic::Motion)), any number of structures
//! (`floe-elastic`: rigid or elastic bodies behind the [`Structure`](floe_elastic::Structure)
//! trait) and an optional heat model (`floe-heat`), and advances them together, one
//! partitioned step at a time (`DESIGN.md`, "One coupled step"; PHYSICS.md §5): the moving
//! walls are placed at the end of the step, the structures enter the fluid's pressure
//! Poisson equation as moving boundaries, the fluid writes their boundary pressures, the
//! pressure and viscous forces on the solid particles follow from pairwise antisymmetric
//! forms of eqs. (13)–(14) ([`interface_pressure_force`], [`interface_viscous_force`]; the
//! pressure part renormalised per fluid particle so that it does not depend on the
//! water–solid gap, [`InterfacePressure`]), each
//! structure then advances over the fluid's `Δt` in its own sub-steps, heat is conducted
//! across the fluid and the thermal structures (eqs. 11–12), and melted ice particles become
//! fluid particles with their mass, momentum and enthalpy. [`Observer`]s see the whole state
//! after each step.

#![warn(missing_docs)]

pub mod cases;
pub mod error;
pub mod simulation;

pub use error::{Error, Module, Result};
pub use simulation::{
    CONTACT_OMEGA_DT, CouplingIterations, DtLimit, HeatState, InterfacePressure, InterfaceUpdate,
    InterfaceVelocity, Modules, Mooring, Observer, SCALE_BOUNDS, Simulation, SimulationBuilder,
    SimulationState, Snapshot, SolidState, StepReport, Unconverged, WallSet, WallState,
    interface_pressure_force, interface_viscous_force, uniform_pressure_scale, wall_contact_force,
};
