//! The whole state of a [`Simulation`] between steps, for checkpoints: [`SimulationState`],
//! [`Simulation::state`] and [`Simulation::restore`].

use super::{Simulation, Solid};
use crate::{Error, Module, Result};
use floe_elastic::StructureState;
use floe_isph::IsphState;
use floe_kernel::{Kernel, ParticleSet, Vector};

/// Everything a [`Simulation`] carries from one step to the next: with it, a simulation
/// built again from the same scene continues bit for bit as the one it was taken from.
/// What is rebuilt at every step (neighbour lists, the fluid's view of the solids, the PPE,
/// the heat solver's lists and buffers) is not in it; what the builder supplies (parameters,
/// materials, prescribed motions, reference configurations) is not either.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationState<const D: usize> {
    /// Steps completed.
    pub steps: u64,
    /// Simulated time (s).
    pub time: f64,
    /// The fluid solver's clock and last accelerations.
    pub isph: IsphState<D>,
    /// The fluid particles.
    pub fluid: ParticleSet<D>,
    /// The fluid pressures (Pa; the PPE's warm start).
    pub pressure: Vec<f64>,
    /// The fluid's free-surface flags of the last step.
    pub free_surface: Vec<bool>,
    /// The interface forces on each fluid particle of the last step (output only).
    pub fluid_force: Vec<Vector<D>>,
    /// The wall sets, in order.
    pub walls: Vec<WallState<D>>,
    /// The structures still in the simulation, in order.
    pub structures: Vec<SolidState<D>>,
    /// The heat model's state; `None` with heat off.
    pub heat: Option<HeatState>,
}

/// A wall set's state.
#[derive(Debug, Clone, PartialEq)]
pub struct WallState<const D: usize> {
    /// Particle positions (m).
    pub position: Vec<Vector<D>>,
    /// Particle velocities (m/s).
    pub velocity: Vec<Vector<D>>,
    /// Pressures of the last step (Pa).
    pub pressure: Vec<f64>,
    /// A moving set's mean acceleration over the last step; `None` for a fixed set.
    pub acceleration: Option<Vec<Vector<D>>>,
}

/// A structure's state: the body's own ([`StructureState`]) and the coupling's per-particle
/// fields. `id` and `particles` say which structure and which of its particles remain, so
/// that a simulation built from the scene can drop those that have melted.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidState<const D: usize> {
    /// The structure's index when the simulation was built.
    pub id: usize,
    /// The build-time index of each remaining particle (ascending).
    pub particles: Vec<usize>,
    /// The body's state.
    pub body: StructureState<D>,
    /// Boundary pressures of the last fluid step (Pa).
    pub pressure: Vec<f64>,
    /// Accelerations of the last step, `(vⁿ − vⁿ⁻¹)/Δt` (handed to the fluid with
    /// `boundary_acceleration`).
    pub acceleration: Vec<Vector<D>>,
    /// Interface forces of the last step (N).
    pub force: Vec<Vector<D>>,
    /// The relaxed forces handed to the body, `F̃ⁿ` (the next step's relaxation starts
    /// from them); empty before the first step.
    pub applied: Vec<Vector<D>>,
    /// Specific enthalpies (J/kg); `None` for a structure without heat.
    pub enthalpy: Option<Vec<f64>>,
}

/// The heat model's state.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatState {
    /// The fluid particles' specific enthalpies (J/kg).
    pub fluid_enthalpy: Vec<f64>,
    /// Structure particles converted into fluid particles so far.
    pub converted: usize,
    /// Their mass (kg).
    pub converted_mass: f64,
}

/// A [`Error::StateMismatch`] saying `what`.
fn mismatch(what: impl Into<String>) -> Error {
    Error::StateMismatch { what: what.into() }
}

/// `Ok` unless `found != expected`, naming `what`.
fn same_len(what: &str, expected: usize, found: usize) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(mismatch(format!(
            "{what}: {found} entries saved, {expected} expected"
        )))
    }
}

impl<K: Kernel<D>, const D: usize> Simulation<K, D> {
    /// A copy of the whole state the next steps depend on (see [`SimulationState`]).
    pub fn state(&self) -> SimulationState<D> {
        SimulationState {
            steps: self.steps,
            time: self.time,
            isph: self.isph.state(),
            fluid: self.fluid.particles.clone(),
            pressure: self.fluid.pressure.clone(),
            free_surface: self.fluid.free_surface.clone(),
            fluid_force: self.fluid_force.clone(),
            walls: self
                .walls
                .iter()
                .map(|w| WallState {
                    position: w.particles.position.clone(),
                    velocity: w.particles.velocity.clone(),
                    pressure: w.pressure.clone(),
                    acceleration: w.motion.as_ref().map(|m| m.acceleration.clone()),
                })
                .collect(),
            structures: self
                .solids
                .iter()
                .map(|s| SolidState {
                    id: s.id,
                    particles: s.origin.clone(),
                    body: s.body.state(),
                    pressure: s.pressure.clone(),
                    acceleration: s.acceleration.clone(),
                    force: s.force.clone(),
                    applied: s.applied.clone(),
                    enthalpy: s.thermal.as_ref().map(|t| t.enthalpy.clone()),
                })
                .collect(),
            heat: self.thermal.as_ref().map(|t| HeatState {
                fluid_enthalpy: t.fluid_enthalpy.clone(),
                converted: t.converted,
                converted_mass: t.converted_mass,
            }),
        }
    }

    /// Puts a freshly built simulation into `state`, taken by [`state`](Self::state) from
    /// a simulation built the same way (the same scene): structures that had melted away
    /// are dropped, the particles that had melted are removed from the others, and every
    /// field is set to its saved bits, so that the next steps repeat those after the state
    /// was taken, bit for bit.
    ///
    /// ```
    /// use floe_coupling::{SimulationBuilder, cases::water_tank};
    /// use floe_elastic::HarmonicTranslation;
    /// use floe_kernel::Vector;
    ///
    /// // A small tank heaving by 1 mm at 2 Hz, built afresh by each call.
    /// let build = || {
    ///     let tank = water_tank(0.1, 0.05, 0.1, 0.01, true, |_| false).unwrap();
    ///     let motion = HarmonicTranslation {
    ///         amplitude: Vector::<2>::new(0.0, 1e-3),
    ///         omega: 4.0 * std::f64::consts::PI,
    ///         phase: 0.0,
    ///     };
    ///     SimulationBuilder::new(tank.isph, tank.fluid)
    ///         .moving_wall(tank.walls, Box::new(motion))
    ///         .build()
    ///         .unwrap()
    /// };
    /// let mut straight = build();
    /// let mut first = build();
    /// for _ in 0..2 {
    ///     straight.step().unwrap();
    ///     first.step().unwrap();
    /// }
    /// let mut resumed = build();
    /// resumed.restore(&first.state()).unwrap();
    /// for _ in 0..2 {
    ///     straight.step().unwrap();
    ///     resumed.step().unwrap();
    /// }
    /// assert_eq!(resumed.state(), straight.state());
    /// ```
    ///
    /// # Errors
    /// [`Error::StateMismatch`] if the simulation has taken a step, or if the state does not
    /// fit it (other particle counts, wall sets, structures or modules); nothing is changed
    /// then. [`Error::Structure`] if a structure refuses its state (another kind of body,
    /// other supports); the simulation is then partly restored and should be built again.
    pub fn restore(&mut self, state: &SimulationState<D>) -> Result<()> {
        self.check_restorable(state)?;
        let keep: Vec<usize> = state.structures.iter().map(|s| s.id).collect();
        let mut k = 0;
        self.solids.retain(|s| {
            let kept = keep.get(k) == Some(&s.id);
            k += usize::from(kept);
            kept
        });
        self.rewind(state)?;
        if let (Some(th), Some(saved)) = (&mut self.thermal, &state.heat) {
            th.fluid_enthalpy.clone_from(&saved.fluid_enthalpy);
            th.converted = saved.converted;
            th.converted_mass = saved.converted_mass;
            // The solver's own total starts at zero: 0 + m is m, bit for bit.
            th.solver.record_converted_mass(saved.converted_mass);
        }
        self.steps = state.steps;
        self.time = state.time;
        self.halted = None;
        Ok(())
    }

    /// Puts the fluid, the walls and the structures back into `state` (their positions,
    /// velocities, pressures, forces and the solvers' own state), leaving heat, the step
    /// count and the time alone: the part of [`restore`](Self::restore) that a coupling
    /// iteration needs to take the same step again from its start
    /// ([`SimulationBuilder::coupling_iterations`](crate::SimulationBuilder::coupling_iterations)).
    /// `state` must have the simulation's particles (taken earlier in the same step).
    pub(super) fn rewind(&mut self, state: &SimulationState<D>) -> Result<()> {
        for (i, (solid, saved)) in self.solids.iter_mut().zip(&state.structures).enumerate() {
            restore_solid(solid, saved).map_err(|source| Error::Structure {
                step: state.steps,
                time: state.time,
                module: Module::Structure(i),
                source,
            })?;
        }
        for (w, saved) in self.walls.iter_mut().zip(&state.walls) {
            w.particles.position.clone_from(&saved.position);
            w.particles.velocity.clone_from(&saved.velocity);
            w.pressure.clone_from(&saved.pressure);
            if let (Some(m), Some(a)) = (&mut w.motion, &saved.acceleration) {
                m.acceleration.clone_from(a);
            }
        }
        self.isph.restore(&state.isph);
        self.fluid.particles.clone_from(&state.fluid);
        self.fluid.pressure.clone_from(&state.pressure);
        self.fluid.free_surface.clone_from(&state.free_surface);
        self.fluid_force.clone_from(&state.fluid_force);
        Ok(())
    }

    /// Every check of [`restore`](Self::restore) that can be made before anything changes.
    fn check_restorable(&self, state: &SimulationState<D>) -> Result<()> {
        if self.steps != 0 || self.converted().0 != 0 {
            return Err(mismatch(
                "a state is restored into a freshly built simulation only",
            ));
        }
        let n = state.fluid.len();
        state
            .fluid
            .validate()
            .map_err(|e| mismatch(format!("fluid particles: {e}")))?;
        same_len("fluid pressure", n, state.pressure.len())?;
        same_len("fluid free-surface flags", n, state.free_surface.len())?;
        // The fluid's accelerations are those of its last step: melted particles that joined
        // the fluid after it have none yet.
        if state.isph.acceleration.len() > n {
            return Err(mismatch(format!(
                "fluid accelerations: {} saved for {n} particles",
                state.isph.acceleration.len()
            )));
        }
        if !state.fluid_force.is_empty() {
            same_len("fluid interface forces", n, state.fluid_force.len())?;
        }
        same_len("wall sets", self.walls.len(), state.walls.len())?;
        for (i, (w, s)) in self.walls.iter().zip(&state.walls).enumerate() {
            let m = w.particles.len();
            same_len(&format!("wall {i} positions"), m, s.position.len())?;
            same_len(&format!("wall {i} velocities"), m, s.velocity.len())?;
            same_len(&format!("wall {i} pressures"), m, s.pressure.len())?;
            match (&w.motion, &s.acceleration) {
                (Some(_), Some(a)) => same_len(&format!("wall {i} accelerations"), m, a.len())?,
                (None, None) => {}
                _ => {
                    return Err(mismatch(format!(
                        "wall {i} is moving in one, fixed in the other"
                    )));
                }
            }
        }
        let mut previous = None;
        for s in &state.structures {
            let Some(solid) = self.solids.get(s.id).filter(|_| previous < Some(s.id)) else {
                return Err(mismatch(format!(
                    "structure {} is not one of the {} built, in order",
                    s.id,
                    self.solids.len()
                )));
            };
            previous = Some(s.id);
            let what = |field: &str| format!("structure {} {field}", s.id);
            let ascending = s.particles.windows(2).all(|p| p[0] < p[1]);
            if s.particles.is_empty()
                || !ascending
                || s.particles.last().is_some_and(|&p| p >= solid.body.len())
            {
                return Err(mismatch(what(
                    "particles: not an ascending, non-empty list of its particles",
                )));
            }
            let m = s.particles.len();
            same_len(&what("pressures"), m, s.pressure.len())?;
            same_len(&what("accelerations"), m, s.acceleration.len())?;
            same_len(&what("forces"), m, s.force.len())?;
            if !s.applied.is_empty() {
                same_len(&what("applied forces"), m, s.applied.len())?;
            }
            match (&solid.thermal, &s.enthalpy) {
                (Some(_), Some(e)) => same_len(&what("enthalpies"), m, e.len())?,
                (None, None) => {}
                _ => return Err(mismatch(what("conducts heat in one, not in the other"))),
            }
        }
        match (&self.thermal, &state.heat) {
            (Some(_), Some(h)) => same_len("fluid enthalpies", n, h.fluid_enthalpy.len()),
            (None, None) => Ok(()),
            _ => Err(mismatch("heat is on in one, off in the other")),
        }
    }
}

/// Removes the particles of `solid` that are not in `saved.particles` (all at once) and
/// restores the body's and the coupling's fields.
fn restore_solid<const D: usize>(
    solid: &mut Solid<D>,
    saved: &SolidState<D>,
) -> floe_elastic::Result<()> {
    let gone: Vec<usize> = (0..solid.body.len())
        .filter(|i| saved.particles.binary_search(i).is_err())
        .collect();
    if !gone.is_empty() {
        solid.body.remove_particles(&gone)?;
    }
    solid.body.restore(&saved.body)?;
    solid.origin.clone_from(&saved.particles);
    solid.pressure.clone_from(&saved.pressure);
    solid.acceleration.clone_from(&saved.acceleration);
    solid.force.clone_from(&saved.force);
    solid.applied.clone_from(&saved.applied);
    if let (Some(t), Some(e)) = (&mut solid.thermal, &saved.enthalpy) {
        t.enthalpy.clone_from(e);
    }
    Ok(())
}
