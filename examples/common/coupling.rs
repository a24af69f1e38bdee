//! The coupling iterations as positional arguments, for the coupled examples.

use floe::coupling::CouplingIterations;

/// `[ITERATIONS=1]` at positional argument `most`, `[UPDATE=aitken] [TOLERANCE=1e-3]
/// [VELOCITY=end]` from `update` on: the most coupling iterations a step (1: the explicit
/// coupling), the interface update (`aitken` or `quasi-newton`,
/// [`InterfaceUpdate`](floe::coupling::InterfaceUpdate)), the relative velocity tolerance
/// and the velocity matched (`end` or `mean`,
/// [`InterfaceVelocity`](floe::coupling::InterfaceVelocity)), over the default
/// [`CouplingIterations`].
pub fn iterations(most: usize, update: usize) -> Result<CouplingIterations, String> {
    let default = CouplingIterations::default();
    Ok(CouplingIterations {
        max_iterations: crate::common::arg(most, "ITERATIONS", default.max_iterations)?,
        update: crate::common::arg(update, "UPDATE", default.update)?,
        tolerance: crate::common::arg(update + 1, "TOLERANCE", default.tolerance)?,
        velocity: crate::common::arg(update + 2, "VELOCITY", default.velocity)?,
        ..default
    })
}
