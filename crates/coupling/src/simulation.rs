//! The coupled time loop: [`Simulation`], its [`SimulationBuilder`], the [`Observer`] hook
//! and the per-step [`StepReport`] (`DESIGN.md`, "One coupled step"; PHYSICS.md §5).

use crate::{Error, Module, Result};
use floe_elastic::{Motion, Structure};
use floe_heat::{Heat, ThermalMaterial, ThermalSet};
use floe_isph::{Boundary, Fluid, Isph};
use floe_kernel::{CellGrid, Kernel, NeighbourList, ParticleSet, Periodicity, Permutation, Vector};

mod contact;
mod fixed_point;
mod interface;
mod mooring;
mod state;

pub use contact::{CONTACT_OMEGA_DT, wall_contact_force};
use fixed_point::FixedPoint;
pub use fixed_point::{InterfaceUpdate, InterfaceVelocity, Unconverged};
pub use interface::{
    InterfacePressure, SCALE_BOUNDS, interface_pressure_force, interface_viscous_force,
    uniform_pressure_scale,
};
pub use mooring::Mooring;
pub use state::{HeatState, SimulationState, SolidState, WallState};

/// Default steps between sorts of the fluid particles
/// ([`SimulationBuilder::sort_fluid_every`]).
pub const DEFAULT_SORT_INTERVAL: u64 = 10;

/// Read access to the whole state after each step: probes, output, checkpoints (the
/// scenario crate's). Called by [`Simulation::run`] once per successful step, in order.
pub trait Observer<K: Kernel<D>, const D: usize> {
    /// Looks at the state after a step.
    ///
    /// # Errors
    /// A message; the run stops with [`Error::Observer`] naming the step and the observer.
    fn observe(
        &mut self,
        sim: &Simulation<K, D>,
        report: &StepReport<D>,
    ) -> std::result::Result<(), String>;
}

/// Which limit set the step's `Δt`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DtLimit {
    /// The fluid's adaptive step [`Isph::stable_dt`] (Courant, viscous, force limits and the
    /// fluid's own maximum). Structures sub-step and never shorten it.
    Fluid,
    /// The simulation's maximum step ([`SimulationBuilder::max_dt`]).
    MaxStep,
    /// Shortened to land on the end time of [`Simulation::run`].
    EndTime,
}

/// What one coupled step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport<const D: usize> {
    /// Steps completed, this one included.
    pub step: u64,
    /// Simulated time at the end of the step (s).
    pub time: f64,
    /// The step taken (s).
    pub dt: f64,
    /// Which limit set `dt`.
    pub limit: DtLimit,
    /// The fluid's own report (PPE size, iterations, residual, timings); its
    /// [`squeezed`](floe_isph::StepReport::squeezed) also counts the particles squeezed by
    /// the end-of-step push out of the advanced structures.
    pub fluid: floe_isph::StepReport,
    /// Largest number of sub-steps any structure took over `dt` (0 without structures).
    pub max_substeps: usize,
    /// Total interface force on all structures' particles, `Σ_s Σ_a F_a` (pressure and
    /// viscous, eqs. 13–14; N, per unit depth in 2-D).
    pub force_on_structures: Vector<D>,
    /// Total of the pairwise opposite forces on the fluid particles, `Σ_f F_f` (N). With
    /// `force_on_structures` it sums to zero to round-off (Newton's third law).
    pub force_on_fluid: Vector<D>,
    /// The heat solver's report (its explicit limit, sub-steps or implicit iterations, melted
    /// mass); `None` with heat off.
    pub heat: Option<floe_heat::StepReport>,
    /// Melted structure particles converted into fluid particles in this step.
    pub converted: usize,
    /// Their mass (kg; per unit depth in 2-D).
    pub converted_mass: f64,
    /// Total contact force of the walls on the structures ([`wall_contact_force`]; N, per
    /// unit depth in 2-D); zero while no structure touches a wall.
    pub contact_on_structures: Vector<D>,
    /// Coupling iterations taken ([`SimulationBuilder::coupling_iterations`]; 1 for the
    /// explicit coupling).
    pub coupling_iterations: usize,
    /// The last coupling iteration's relative velocity residual
    /// `rms(ṽ − v_b) / max(rms ṽ, |g| Δt)` (0 for the explicit coupling).
    pub coupling_residual: f64,
    /// Whether the coupling iterations met their tolerance (`false` only when they ended at
    /// `max_iterations` above it and [`Unconverged::Accept`] took the step; always `true`
    /// for the explicit coupling).
    pub coupling_converged: bool,
    /// Wall time of the structures' advance, all structures and iterations (s).
    pub structure_seconds: f64,
    /// Wall time of the whole coupled step (s); the fluid's and the heat's shares are in
    /// their reports.
    pub step_seconds: f64,
}

/// What a scene switched on, as reported by [`SimulationBuilder::modules`] and
/// [`Simulation::modules`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Modules {
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Number of wall sets (fixed or moving).
    pub wall_sets: usize,
    /// How many of them move with a prescribed [`Motion`].
    pub moving_walls: usize,
    /// Wall particles over all sets.
    pub wall_particles: usize,
    /// Number of structures (rigid or elastic).
    pub structures: usize,
    /// Structure particles over all structures.
    pub structure_particles: usize,
    /// Structures on a [`Mooring`] ([`SimulationBuilder::moor`]).
    pub moored_structures: usize,
    /// Whether heat conduction is on ([`SimulationBuilder::heat`]).
    pub heat: bool,
    /// Structures that take part in heat conduction
    /// ([`SimulationBuilder::thermal_structure`]).
    pub thermal_structures: usize,
    /// How many of those melt (their material melts; melted particles become fluid).
    pub melting_structures: usize,
}

impl std::fmt::Display for Modules {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "fluid: {} particles; walls: {} sets ({} moving), {} particles; structures: {}",
            self.fluid_particles,
            self.wall_sets,
            self.moving_walls,
            self.wall_particles,
            self.structures
        )?;
        if self.structures > 0 {
            write!(f, " ({} particles", self.structure_particles)?;
            if self.moored_structures > 0 {
                write!(f, ", {} moored", self.moored_structures)?;
            }
            write!(f, ")")?;
        } else {
            write!(f, " (off)")?;
        }
        if self.heat {
            write!(
                f,
                "; heat: on (fluid and {} structures, {} melting into the fluid; walls adiabatic)",
                self.thermal_structures, self.melting_structures
            )
        } else {
            write!(f, "; heat: off")
        }
    }
}

/// A wall set: particles the fluid treats as boundary, and their extrapolated pressures
/// (written by the fluid each step). A fixed wall keeps its particles where they were
/// given; a moving one ([`SimulationBuilder::moving_wall`]) follows its [`Motion`].
#[derive(Debug)]
pub struct WallSet<const D: usize> {
    /// The wall particles: positions and velocities at the current time (a fixed wall keeps
    /// the velocities it was given, usually zero).
    pub particles: ParticleSet<D>,
    /// Pressure of each wall particle after the last step (Pa).
    pub pressure: Vec<f64>,
    motion: Option<WallMotion<D>>,
}

/// The prescribed motion of a moving wall set, with its particles' reference positions and
/// their mean acceleration over the last step.
struct WallMotion<const D: usize> {
    motion: Box<dyn Motion<D>>,
    /// Reference positions `X` of the particles (as handed to the builder).
    reference: Vec<Vector<D>>,
    /// `(v(t + Δt) − v(t))/Δt` of each particle over the last step.
    acceleration: Vec<Vector<D>>,
}

impl<const D: usize> std::fmt::Debug for WallMotion<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WallMotion")
            .field("particles", &self.reference.len())
            .finish_non_exhaustive()
    }
}

impl<const D: usize> WallSet<D> {
    /// Whether the set moves with a prescribed motion.
    pub fn is_moving(&self) -> bool {
        self.motion.is_some()
    }

    /// The reference positions `X` of a moving set's particles (the positions handed to
    /// [`SimulationBuilder::moving_wall`]); `None` for a fixed set.
    pub fn reference_positions(&self) -> Option<&[Vector<D>]> {
        self.motion.as_ref().map(|m| m.reference.as_slice())
    }

    /// A moving set's acceleration over the last step, `(v(t + Δt) − v(t))/Δt` per particle
    /// (what the fluid's wall condition used); `None` for a fixed set.
    pub fn acceleration(&self) -> Option<&[Vector<D>]> {
        self.motion.as_ref().map(|m| m.acceleration.as_slice())
    }

    /// Moves a moving set to time `t` (positions and velocities from the motion) and records
    /// the mean acceleration since the last call, `(v(t) − v_old)/dt`. Fixed sets are left.
    fn move_to(&mut self, t: f64, dt: f64) {
        if let Some(m) = &mut self.motion {
            let p = &mut self.particles;
            for (((x, v), a), x0) in p
                .position
                .iter_mut()
                .zip(p.velocity.iter_mut())
                .zip(m.acceleration.iter_mut())
                .zip(&m.reference)
            {
                let v_new = m.motion.velocity(x0, t);
                *a = (v_new - *v) / dt;
                *x = m.motion.position(x0, t);
                *v = v_new;
            }
        }
    }
}

/// One structure with the coupling's buffers for it.
struct Solid<const D: usize> {
    body: Box<dyn Structure<D>>,
    /// The structure's index when the simulation was built (structures that melt away
    /// leave, the others move down).
    id: usize,
    /// The build-time index of each of its particles (melting removes particles).
    origin: Vec<usize>,
    /// The fluid's view: positions and velocities of the body, mass `ρ₀ V`, density `ρ₀`
    /// (the fluid treats boundary particles at its own density, with the body's volumes).
    view: ParticleSet<D>,
    pressure: Vec<f64>,
    acceleration: Vec<Vector<D>>,
    previous_velocity: Vec<Vector<D>>,
    force: Vec<Vector<D>>,
    /// The (relaxed) forces handed to the body.
    applied: Vec<Vector<D>>,
    grid: CellGrid<D>,
    /// Solid particles → fluid neighbours.
    to_fluid: NeighbourList,
    /// Fluid particles → this solid's neighbours.
    from_fluid: NeighbourList,
    /// Contact forces from the walls ([`wall_contact_force`]), handed to the body with the
    /// interface forces.
    contact: Vec<Vector<D>>,
    /// Solid particles → one wall set's neighbours (reused over the wall sets).
    to_wall: NeighbourList,
    /// The body's mooring ([`SimulationBuilder::moor`]) with its anchor, and the forces it
    /// exerts on the particles.
    mooring: Option<(Mooring, Vector<D>)>,
    mooring_force: Vec<Vector<D>>,
    /// The body's thermal state, if it conducts heat.
    thermal: Option<SolidThermal>,
}

/// A structure's thermal state: material, specific enthalpy per particle (J/kg) and the
/// densities `m/V` handed to the heat solver.
#[derive(Debug)]
struct SolidThermal {
    material: Box<dyn ThermalMaterial>,
    enthalpy: Vec<f64>,
    density: Vec<f64>,
}

/// The heat model of a simulation: the solver, the fluid's material and enthalpies, and the
/// conversions so far.
#[derive(Debug)]
struct Thermal<K: Kernel<D>, const D: usize> {
    solver: Heat<K, D>,
    fluid_material: Box<dyn ThermalMaterial>,
    fluid_enthalpy: Vec<f64>,
    /// Which structure each thermal set after the fluid's is (set `k + 1` ↔ `sets[k]`).
    sets: Vec<usize>,
    converted: usize,
    converted_mass: f64,
}

/// The state at the start of the last step that was attempted: after a failed step, the
/// last good state (`DESIGN.md`: "the state at the last good step stays available").
#[derive(Debug, Clone, Default)]
pub struct Snapshot<const D: usize> {
    /// Steps completed when the snapshot was taken.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// The fluid particles.
    pub fluid: ParticleSet<D>,
    /// The fluid pressure (Pa).
    pub pressure: Vec<f64>,
    /// Each structure's particles: positions, velocities, masses; densities `m / V`.
    pub structures: Vec<ParticleSet<D>>,
    /// The fluid's specific enthalpies (J/kg); empty with heat off.
    pub fluid_enthalpy: Vec<f64>,
    /// Each structure's specific enthalpies (J/kg); empty for a structure without heat.
    pub structure_enthalpy: Vec<Vec<f64>>,
}

/// A thermal law and the initial specific enthalpy of each particle (J/kg).
type ThermalInit = (Box<dyn ThermalMaterial>, Vec<f64>);

/// Strong coupling of the fluid and the structures: each step is taken again from its start
/// until the structures' velocities `ṽ` (at the step's end, or their mean over the step:
/// [`InterfaceVelocity`]) agree with the boundary velocities `v_b` the fluid step was given
/// (a Dirichlet–Neumann fixed point on the interface velocity). Iteration `k` hands the
/// fluid `v_b⁽ᵏ⁾`, computes the interface forces, advances the structures from the step's
/// start under them and updates `v_b` from `r_k = ṽ⁽ᵏ⁾ − v_b⁽ᵏ⁾` ([`InterfaceUpdate`]: the
/// first update `v_b + ω_0 r_0`, then Aitken's dynamic relaxation or the quasi-Newton
/// update). The first iteration hands the fluid the velocities at the step's start, so one
/// iteration is the explicit coupling. It stops when `rms r ≤ tolerance · max(rms ṽ, |g| Δt)`
/// or after `max_iterations`, where [`on_unconverged`](Self::on_unconverged) says whether
/// the step is taken or fails.
///
/// An incompressible fluid loads a light structure with its added mass at once: the
/// explicit coupling amplifies a velocity error by about the added-mass ratio `m_a / m_s`
/// per step whatever `Δt` (Causin, Gerbeau & Nobile 2005), while the iteration converges for
/// any ratio once `ω` has fallen below about `2 / (1 + m_a/m_s)`, which Aitken's estimate
/// finds in two iterations for the dominant mode. Measured (`docs/ARCHITECTURE.md`): a
/// floating box of density 0.2 that the explicit coupling blows up floats in 3 iterations
/// per step, the elastic gate runs without relaxation in 10 (6–7 with the quasi-Newton
/// update); the stiff plate under a 2 m column (hydrostatic plate, E = 67.5 GPa) does not
/// converge on its end-of-step velocity, whose fast modes the fluid's step does not resolve,
/// and does on its step mean ([`InterfaceVelocity::StepMean`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingIterations {
    /// Most iterations per step (default 1: the explicit coupling).
    pub max_iterations: usize,
    /// Relative velocity tolerance (default 1e-3).
    pub tolerance: f64,
    /// Relaxation of each step's first update, `ω_0 ∈ (0, 1]` (default 0.5).
    pub initial_relaxation: f64,
    /// How the iterations after the first update the interface velocity (default
    /// [`InterfaceUpdate::Aitken`]).
    pub update: InterfaceUpdate,
    /// Which velocity of the structures is matched (default
    /// [`InterfaceVelocity::EndOfStep`]).
    pub velocity: InterfaceVelocity,
    /// What a step does whose iterations end at `max_iterations` above the tolerance
    /// (default [`Unconverged::Accept`]: taken, and reported in
    /// [`StepReport::coupling_converged`]).
    pub on_unconverged: Unconverged,
}

impl CouplingIterations {
    /// At most `max_iterations` a step, with the default tolerance and update.
    ///
    /// ```
    /// use floe_coupling::CouplingIterations;
    /// let c = CouplingIterations::up_to(30);
    /// assert_eq!(c.max_iterations, 30);
    /// assert_eq!(c.tolerance, CouplingIterations::default().tolerance);
    /// ```
    pub fn up_to(max_iterations: usize) -> Self {
        Self {
            max_iterations,
            ..Self::default()
        }
    }
}

impl Default for CouplingIterations {
    fn default() -> Self {
        Self {
            max_iterations: 1,
            tolerance: 1e-3,
            initial_relaxation: 0.5,
            update: InterfaceUpdate::Aitken,
            velocity: InterfaceVelocity::EndOfStep,
            on_unconverged: Unconverged::Accept,
        }
    }
}

/// Builds a [`Simulation`]: a fluid with its solver, then any number of wall sets and
/// structures. [`modules`](Self::modules) tells what the scene switched on.
pub struct SimulationBuilder<K: Kernel<D>, const D: usize> {
    isph: Isph<K, D>,
    fluid: Fluid<D>,
    walls: Vec<(ParticleSet<D>, Option<Box<dyn Motion<D>>>)>,
    structures: Vec<(Box<dyn Structure<D>>, Option<ThermalInit>)>,
    moorings: Vec<(usize, Mooring)>,
    heat: Option<(Heat<K, D>, ThermalInit)>,
    max_dt: f64,
    boundary_acceleration: bool,
    relaxation: f64,
    coupling: CouplingIterations,
    interface_pressure: InterfacePressure,
    sort_interval: u64,
}

impl<K: Kernel<D>, const D: usize> SimulationBuilder<K, D> {
    /// A scene with the fluid `fluid` advanced by `isph`.
    pub fn new(isph: Isph<K, D>, fluid: Fluid<D>) -> Self {
        Self {
            isph,
            fluid,
            walls: Vec::new(),
            structures: Vec::new(),
            moorings: Vec::new(),
            heat: None,
            max_dt: f64::INFINITY,
            boundary_acceleration: false,
            relaxation: 1.0,
            coupling: CouplingIterations::default(),
            interface_pressure: InterfacePressure::default(),
            sort_interval: DEFAULT_SORT_INTERVAL,
        }
    }

    /// Sorts the fluid particles along the cells of the neighbour grid every `steps` steps,
    /// before the step (0: never); default [`DEFAULT_SORT_INTERVAL`]. Particles that are
    /// neighbours in space are then close in memory, which every pair loop of the step
    /// reads faster. The fluid's particle indices change at each sort; its fields
    /// (positions, velocities, pressures, free-surface flags, enthalpies, interface forces)
    /// move with their particles.
    pub fn sort_fluid_every(mut self, steps: u64) -> Self {
        self.sort_interval = steps;
        self
    }

    /// How the interface pressure force is summed ([`InterfacePressure`]); default
    /// [`InterfacePressure::Renormalised`], which does not depend on the water–solid gap.
    pub fn interface_pressure(mut self, form: InterfacePressure) -> Self {
        self.interface_pressure = form;
        self
    }

    /// Strong coupling by iterations within each step ([`CouplingIterations`]); default one
    /// iteration, the explicit coupling. Use it with `force_relaxation` 1.
    pub fn coupling_iterations(mut self, iterations: CouplingIterations) -> Self {
        self.coupling = iterations;
        self
    }

    /// Relaxation `ω ∈ (0, 1]` of the interface forces handed to the structures:
    /// `F̃ⁿ = ω Fⁿ + (1 − ω) F̃ⁿ⁻¹` per particle (`F̃⁰ = F⁰`); default 1 (no relaxation).
    /// A stabiliser for light structures (see `docs/ARCHITECTURE.md`, added-mass
    /// instability): it damps a force that alternates from step to step, is exact at steady
    /// state, and lags the force by about `(1 − ω)/ω` steps. With `ω < 1` the force applied to
    /// a structure in one step is no longer the pairwise opposite of that on the fluid; the
    /// reports keep the unrelaxed pair sums.
    pub fn force_relaxation(mut self, omega: f64) -> Self {
        self.relaxation = omega;
        self
    }

    /// Whether the structures' accelerations `aⁿ = (vⁿ − vⁿ⁻¹)/Δtⁿ⁻¹` of the last step are
    /// handed to the fluid (its wall condition `P_w = P_i + ρ₀ (g − a_w)·(r_w − r_i)` and the
    /// boundary-pressure extrapolation). Default `false`: the fluid sees the solids' positions
    /// and velocities only. With the lagged acceleration the explicit coupling is unstable
    /// for the floating box of [`cases::floating_box`](crate::cases::floating_box)
    /// (density ratio 0.5, 20 particles over the depth): the vertical force alternates in
    /// sign and grows about twofold per step until the fluid blows up at step 31; without it
    /// the same run settles.
    pub fn boundary_acceleration(mut self, on: bool) -> Self {
        self.boundary_acceleration = on;
        self
    }

    /// Adds a fixed wall set.
    pub fn wall(mut self, particles: ParticleSet<D>) -> Self {
        self.walls.push((particles, None));
        self
    }

    /// Adds a wall set that moves with the prescribed `motion` (a piston, a shaken tank).
    ///
    /// The positions in `particles` are the reference positions `X` of the motion: when the
    /// simulation is built each particle is placed at `motion.position(X, 0)` with velocity
    /// `motion.velocity(X, 0)`. At every step (DESIGN.md step 2, before the fluid step) the
    /// set is moved to `t + Δt`, `x = motion.position(X, t + Δt)`,
    /// `v = motion.velocity(X, t + Δt)`, so the fluid sees the wall where it is at the end of
    /// the step and with its velocity there (no-slip in the viscous term and the wall's
    /// `u*_w` in the PPE source, floe-isph). The fluid's wall condition
    /// `P_w = P_i + ρ₀ (g − a_w)·(r_w − r_i)` gets the wall's mean acceleration over the
    /// step, `a_w = (v(t + Δt) − v(t))/Δt`, which makes it the hydrostatic balance of the
    /// wall's own accelerating frame (tested with a heaving tank, `tests/it/moving_wall.rs`).
    ///
    /// ```
    /// use floe_coupling::{SimulationBuilder, cases::water_tank};
    /// use floe_elastic::HarmonicTranslation;
    /// use floe_kernel::Vector;
    ///
    /// // A small tank whose walls and floor heave by 1 mm at 2 Hz.
    /// let tank = water_tank(0.1, 0.05, 0.1, 0.01, true, |_| false).unwrap();
    /// let motion = HarmonicTranslation {
    ///     amplitude: Vector::<2>::new(0.0, 1e-3),
    ///     omega: 4.0 * std::f64::consts::PI,
    ///     phase: 0.0,
    /// };
    /// let mut sim = SimulationBuilder::new(tank.isph, tank.fluid)
    ///     .moving_wall(tank.walls, Box::new(motion))
    ///     .build()
    ///     .unwrap();
    /// let report = sim.step().unwrap();
    /// let wall = &sim.walls()[0];
    /// let x0 = wall.reference_positions().unwrap()[0];
    /// let expected = floe_elastic::Motion::position(&motion, &x0, report.time);
    /// assert_eq!(wall.particles.position[0], expected);
    /// ```
    pub fn moving_wall(mut self, particles: ParticleSet<D>, motion: Box<dyn Motion<D>>) -> Self {
        self.walls.push((particles, Some(motion)));
        self
    }

    /// Adds a structure (a [`RigidBody`](floe_elastic::RigidBody), an
    /// [`ElasticBody`](floe_elastic::ElasticBody) or any other [`Structure`]).
    pub fn structure(mut self, body: Box<dyn Structure<D>>) -> Self {
        self.structures.push((body, None));
        self
    }

    /// Adds a structure that conducts heat: `material` is its thermal law and `enthalpy` the
    /// specific enthalpy of each of its particles (J/kg, e.g.
    /// `vec![ice.enthalpy(-1.0, 0.0); n]`). Needs [`heat`](Self::heat). If the material
    /// melts ([`ThermalMaterial::melts`], e.g. [`MeltingSolid::ice`](floe_heat::MeltingSolid::ice)),
    /// a particle whose liquid fraction reaches `φ ≥ 1` leaves the structure and becomes a
    /// fluid particle (see [`Simulation`], step 6). The material must share the fluid's
    /// enthalpy reference (the floe-heat presets do: `e = 0` for ice at 0 °C), so that a
    /// melted particle keeps its enthalpy as it joins the fluid.
    pub fn thermal_structure(
        mut self,
        body: Box<dyn Structure<D>>,
        material: Box<dyn ThermalMaterial>,
        enthalpy: Vec<f64>,
    ) -> Self {
        self.structures.push((body, Some((material, enthalpy))));
        self
    }

    /// Moors structure `structure` (its index in the order added) with a weak horizontal
    /// spring and dashpot on its centre of mass ([`Mooring`]), anchored where the centre of
    /// mass is when the simulation is built. A structure has at most one mooring (a second
    /// call replaces the first).
    pub fn moor(mut self, structure: usize, mooring: Mooring) -> Self {
        self.moorings.retain(|(i, _)| *i != structure);
        self.moorings.push((structure, mooring));
        self
    }

    /// Switches heat conduction on (PHYSICS.md §3, eqs. 11–12 as corrected there): `solver`
    /// conducts heat across the fluid (thermal law `fluid_material`, specific enthalpy
    /// `fluid_enthalpy` per fluid particle, J/kg) and the structures added with
    /// [`thermal_structure`](Self::thermal_structure). Walls and the other structures take
    /// no part: they are adiabatic, an insulated tank. The solver's kernel should be the
    /// fluid's (its support sets the reach of the conduction sum).
    pub fn heat(
        mut self,
        solver: Heat<K, D>,
        fluid_material: Box<dyn ThermalMaterial>,
        fluid_enthalpy: Vec<f64>,
    ) -> Self {
        self.heat = Some((solver, (fluid_material, fluid_enthalpy)));
        self
    }

    /// Caps the coupled step at `max_dt` seconds (default: no cap beyond the fluid's).
    pub fn max_dt(mut self, max_dt: f64) -> Self {
        self.max_dt = max_dt;
        self
    }

    /// What the scene switches on.
    pub fn modules(&self) -> Modules {
        Modules {
            fluid_particles: self.fluid.particles.len(),
            wall_sets: self.walls.len(),
            moving_walls: self.walls.iter().filter(|(_, m)| m.is_some()).count(),
            wall_particles: self.walls.iter().map(|(p, _)| p.len()).sum(),
            structures: self.structures.len(),
            structure_particles: self.structures.iter().map(|(s, _)| s.len()).sum(),
            moored_structures: self
                .moorings
                .iter()
                .filter(|(i, _)| *i < self.structures.len())
                .count(),
            heat: self.heat.is_some(),
            thermal_structures: self.structures.iter().filter(|(_, t)| t.is_some()).count(),
            melting_structures: self
                .structures
                .iter()
                .filter(|(_, t)| t.as_ref().is_some_and(|(m, _)| m.melts()))
                .count(),
        }
    }

    /// The simulation.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `max_dt` not `> 0` (or NaN), an empty structure, a
    /// wall set whose particle data are invalid or a mooring of no structure or with negative
    /// coefficients; [`Error::Interface`] if no neighbour grid can
    /// be made for the kernel's support.
    pub fn build(self) -> Result<Simulation<K, D>> {
        if !(self.relaxation > 0.0 && self.relaxation <= 1.0) {
            return Err(Error::InvalidParameter {
                name: "force_relaxation",
                value: self.relaxation,
                rule: "must be in (0, 1]",
            });
        }
        let c = self.coupling;
        let bad = |name, value| Error::InvalidParameter {
            name,
            value,
            rule: "coupling iterations: max_iterations >= 1, tolerance > 0, ω₀ in (0, 1]",
        };
        if c.max_iterations == 0 {
            return Err(bad("coupling.max_iterations", 0.0));
        }
        if !(c.tolerance > 0.0 && c.tolerance.is_finite()) {
            return Err(bad("coupling.tolerance", c.tolerance));
        }
        if !(c.initial_relaxation > 0.0 && c.initial_relaxation <= 1.0) {
            return Err(bad("coupling.initial_relaxation", c.initial_relaxation));
        }
        if self.max_dt.is_nan() || self.max_dt <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "max_dt",
                value: self.max_dt,
                rule: "must be > 0",
            });
        }
        for (i, (w, _)) in self.walls.iter().enumerate() {
            if w.validate().is_err() {
                return Err(Error::InvalidParameter {
                    name: "wall set (index in value)",
                    value: i as f64,
                    rule: "wall particle data must be valid (finite, m > 0, ρ > 0)",
                });
            }
        }
        let modules = self.modules();
        let support = self.isph.kernel().support_radius();
        let grid = |step| {
            CellGrid::new(support, Periodicity::none()).map_err(|source| Error::Interface {
                step,
                time: 0.0,
                module: Module::Interface,
                source,
            })
        };
        if let Some((_, (_, e))) = &self.heat
            && e.len() != self.fluid.particles.len()
        {
            return Err(Error::InvalidParameter {
                name: "fluid_enthalpy (its length in value)",
                value: e.len() as f64,
                rule: "one enthalpy per fluid particle",
            });
        }
        if self.heat.is_none() && modules.thermal_structures > 0 {
            return Err(Error::InvalidParameter {
                name: "thermal_structure (count in value)",
                value: modules.thermal_structures as f64,
                rule: "thermal structures need heat switched on (SimulationBuilder::heat)",
            });
        }
        for (i, m) in &self.moorings {
            if *i >= self.structures.len() {
                return Err(Error::InvalidParameter {
                    name: "moor: structure index (in value)",
                    value: *i as f64,
                    rule: "must name a structure added before build",
                });
            }
            m.validate()?;
        }
        let mut solids = Vec::with_capacity(self.structures.len());
        for (i, (body, thermal)) in self.structures.into_iter().enumerate() {
            if body.is_empty() {
                return Err(Error::InvalidParameter {
                    name: "structure (index in value)",
                    value: i as f64,
                    rule: "a structure must hold at least one particle",
                });
            }
            let n = body.len();
            if let Some((_, e)) = &thermal
                && e.len() != n
            {
                return Err(Error::InvalidParameter {
                    name: "thermal_structure enthalpy (structure index in value)",
                    value: i as f64,
                    rule: "one enthalpy per structure particle",
                });
            }
            let mooring = self
                .moorings
                .iter()
                .find(|(j, _)| *j == i)
                .map(|(_, m)| (*m, mooring::centre_of_mass(body.masses(), body.positions())));
            solids.push(Solid {
                body,
                id: i,
                origin: (0..n).collect(),
                view: ParticleSet::new(),
                pressure: vec![0.0; n],
                acceleration: vec![Vector::zeros(); n],
                previous_velocity: Vec::new(),
                force: vec![Vector::zeros(); n],
                applied: Vec::new(),
                grid: grid(0)?,
                to_fluid: NeighbourList::new(),
                from_fluid: NeighbourList::new(),
                contact: Vec::new(),
                to_wall: NeighbourList::new(),
                mooring,
                mooring_force: Vec::new(),
                thermal: thermal.map(|(material, enthalpy)| SolidThermal {
                    material,
                    enthalpy,
                    density: Vec::new(),
                }),
            });
        }
        let thermal = self
            .heat
            .map(|(solver, (fluid_material, fluid_enthalpy))| Thermal {
                solver,
                fluid_material,
                fluid_enthalpy,
                sets: Vec::new(),
                converted: 0,
                converted_mass: 0.0,
            });
        let wall_grids = (0..self.walls.len())
            .map(|_| grid(0))
            .collect::<Result<Vec<_>>>()?;
        Ok(Simulation {
            fluid_grid: grid(0)?,
            wall_grids,
            isph: self.isph,
            fluid: self.fluid,
            walls: self
                .walls
                .into_iter()
                .map(|(mut particles, motion)| {
                    let motion = motion.map(|motion| {
                        let reference = particles.position.clone();
                        for ((x, v), x0) in particles
                            .position
                            .iter_mut()
                            .zip(particles.velocity.iter_mut())
                            .zip(&reference)
                        {
                            *x = motion.position(x0, 0.0);
                            *v = motion.velocity(x0, 0.0);
                        }
                        WallMotion {
                            motion,
                            acceleration: vec![Vector::zeros(); reference.len()],
                            reference,
                        }
                    });
                    WallSet {
                        pressure: vec![0.0; particles.len()],
                        particles,
                        motion,
                    }
                })
                .collect(),
            solids,
            thermal,
            fluid_force: Vec::new(),
            interface_pressure: self.interface_pressure,
            interface_scale: Vec::new(),
            max_dt: self.max_dt,
            boundary_acceleration: self.boundary_acceleration,
            relaxation: self.relaxation,
            coupling: self.coupling,
            time: 0.0,
            steps: 0,
            last_good: Snapshot::default(),
            halted: None,
            modules,
            sort_interval: self.sort_interval,
            order: Permutation::identity(0),
        })
    }
}

/// What steps 0–4 of a coupled step produced ([`Simulation::fluid_and_structures`]).
struct Exchange<const D: usize> {
    fluid: floe_isph::StepReport,
    on_solids: Vector<D>,
    on_fluid: Vector<D>,
    contact: Vector<D>,
    max_substeps: usize,
    structure_seconds: f64,
}

/// A fluid (with its [`Isph`] solver), wall sets (fixed or moving) and any number of
/// structures advanced together, one coupled step at a time (`DESIGN.md`, "One coupled
/// step", PHYSICS.md §5):
///
/// 0. moving wall sets are moved to `t + Δt` ([`SimulationBuilder::moving_wall`]);
/// 1. each structure is handed to the fluid as a moving [`Boundary`]: its current positions
///    and velocities (and, if [`SimulationBuilder::boundary_acceleration`] is on, its
///    acceleration `(vⁿ − vⁿ⁻¹)/Δtⁿ⁻¹` of the last step);
/// 2. the fluid step [`Isph::step`] (neighbours, predictor, PPE over fluid, walls and
///    solids, corrector, shifting; the fluid writes each boundary particle's pressure `P_a`);
/// 3. interface forces on the solid particles: pressure ([`interface_pressure_force`],
///    eq. 13) and viscous ([`interface_viscous_force`], eq. 14), pairwise opposite;
/// 4. each structure advances over the same `Δt` in its own sub-steps under those forces
///    (with [`CouplingIterations`], steps 0–4 are repeated to the interface's fixed point);
///    then fluid particles less than half a spacing in front of a structure where it now
///    is are moved back out of it ([`Isph::push_out_of_moved_boundaries`]);
/// 5. heat, if on ([`SimulationBuilder::heat`]): the enthalpy of the fluid and the thermal
///    structures advances over `Δt` at the end-of-step positions (floe-heat's [`Heat::step`]:
///    explicit sub-steps at its stability limit, or implicit); walls are adiabatic;
/// 6. melting conversion: every particle of a melting structure with liquid fraction
///    `φ ≥ 1` leaves its structure and becomes a fluid particle at its position with its
///    mass, velocity and specific enthalpy, at the fluid's rest density (volume `m/ρ₀`):
///    mass, momentum and enthalpy are moved, not changed; [`StepReport::converted`] counts
///    them;
/// 7. observers ([`run`](Self::run)).
///
/// The fluid's `Δt` drives the loop; structures and heat sub-step within it. Partitioned,
/// explicit coupling: the fluid step sees the solids fixed in their current state; the
/// solids then follow.
pub struct Simulation<K: Kernel<D>, const D: usize> {
    isph: Isph<K, D>,
    fluid: Fluid<D>,
    walls: Vec<WallSet<D>>,
    solids: Vec<Solid<D>>,
    thermal: Option<Thermal<K, D>>,
    fluid_grid: CellGrid<D>,
    /// One grid per wall set for the structures' contact with it.
    wall_grids: Vec<CellGrid<D>>,
    /// Per fluid particle, the sum of the interface forces the solids exert on it.
    fluid_force: Vec<Vector<D>>,
    interface_pressure: InterfacePressure,
    /// Per fluid particle, the scale of its interface pressure pairs in the last step.
    interface_scale: Vec<f64>,
    max_dt: f64,
    boundary_acceleration: bool,
    relaxation: f64,
    coupling: CouplingIterations,
    time: f64,
    steps: u64,
    last_good: Snapshot<D>,
    halted: Option<(u64, f64)>,
    modules: Modules,
    /// Steps between sorts of the fluid (0: never) and the permutation's buffer.
    sort_interval: u64,
    order: Permutation,
}

impl<K: Kernel<D>, const D: usize> Simulation<K, D> {
    /// What the scene switched on.
    pub fn modules(&self) -> Modules {
        self.modules
    }

    /// The fluid.
    pub fn fluid(&self) -> &Fluid<D> {
        &self.fluid
    }

    /// The fluid's solver.
    pub fn isph(&self) -> &Isph<K, D> {
        &self.isph
    }

    /// The wall sets, with their pressures of the last step.
    pub fn walls(&self) -> &[WallSet<D>] {
        &self.walls
    }

    /// Number of structures.
    pub fn n_structures(&self) -> usize {
        self.solids.len()
    }

    /// Structure `i`, or `None` if there is no such structure.
    pub fn structure(&self, i: usize) -> Option<&dyn Structure<D>> {
        self.solids.get(i).map(|s| s.body.as_ref())
    }

    /// The boundary pressures of structure `i`'s particles written by the last fluid step.
    pub fn structure_pressure(&self, i: usize) -> Option<&[f64]> {
        self.solids.get(i).map(|s| s.pressure.as_slice())
    }

    /// The interface forces on structure `i`'s particles of the last step (eqs. 13–14).
    pub fn structure_forces(&self, i: usize) -> Option<&[Vector<D>]> {
        self.solids.get(i).map(|s| s.force.as_slice())
    }

    /// Per fluid particle, the sum of the interface forces the structures exerted on it in
    /// the last step (the pairwise opposites of [`structure_forces`](Self::structure_forces)).
    /// Recorded, not added to the fluid: the fluid feels the solids through the PPE.
    pub fn fluid_interface_forces(&self) -> &[Vector<D>] {
        &self.fluid_force
    }

    /// The heat solver; `None` with heat off.
    pub fn heat(&self) -> Option<&Heat<K, D>> {
        self.thermal.as_ref().map(|t| &t.solver)
    }

    /// The fluid's thermal law; `None` with heat off.
    pub fn fluid_material(&self) -> Option<&dyn ThermalMaterial> {
        self.thermal.as_ref().map(|t| t.fluid_material.as_ref())
    }

    /// The fluid particles' specific enthalpies (J/kg); `None` with heat off.
    pub fn fluid_enthalpy(&self) -> Option<&[f64]> {
        self.thermal.as_ref().map(|t| t.fluid_enthalpy.as_slice())
    }

    /// Structure `i`'s thermal law; `None` if it takes no part in heat conduction.
    pub fn structure_material(&self, i: usize) -> Option<&dyn ThermalMaterial> {
        self.solids
            .get(i)?
            .thermal
            .as_ref()
            .map(|t| t.material.as_ref())
    }

    /// Structure `i`'s specific enthalpies (J/kg); `None` if it takes no part in heat
    /// conduction.
    pub fn structure_enthalpy(&self, i: usize) -> Option<&[f64]> {
        self.solids
            .get(i)?
            .thermal
            .as_ref()
            .map(|t| t.enthalpy.as_slice())
    }

    /// Total enthalpy `Σ m e` of the fluid and the thermal structures (J; per unit depth in
    /// 2-D), summed in index order; `None` with heat off. Walls are adiabatic, so in an
    /// insulated tank it is constant up to round-off, melting conversions included.
    pub fn thermal_energy(&self) -> Option<f64> {
        let th = self.thermal.as_ref()?;
        let dot = |m: &[f64], e: &[f64]| m.iter().zip(e).map(|(m, e)| m * e).sum::<f64>();
        let solids: f64 = self
            .solids
            .iter()
            .filter_map(|s| Some(dot(s.body.masses(), &s.thermal.as_ref()?.enthalpy)))
            .sum();
        Some(dot(&self.fluid.particles.mass, &th.fluid_enthalpy) + solids)
    }

    /// Structure particles converted into fluid particles so far, and their mass (kg).
    pub fn converted(&self) -> (usize, f64) {
        self.thermal
            .as_ref()
            .map_or((0, 0.0), |t| (t.converted, t.converted_mass))
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps completed.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The state at the start of the last attempted step: after a step error, the last good
    /// state. Empty before the first step.
    pub fn last_good(&self) -> &Snapshot<D> {
        &self.last_good
    }

    /// Whether a step failed (the simulation then takes no more steps).
    pub fn is_halted(&self) -> bool {
        self.halted.is_some()
    }

    /// Copies the current state into the snapshot, reusing its buffers.
    fn save_snapshot(&mut self) {
        let s = &mut self.last_good;
        s.step = self.steps;
        s.time = self.time;
        copy_set(&mut s.fluid, &self.fluid.particles);
        s.pressure.clone_from(&self.fluid.pressure);
        s.structures
            .resize_with(self.solids.len(), ParticleSet::new);
        for (set, solid) in s.structures.iter_mut().zip(&self.solids) {
            let b = solid.body.as_ref();
            set.position.clone_from_slice_resized(b.positions());
            set.velocity.clone_from_slice_resized(b.velocities());
            set.mass.clone_from_slice_resized(b.masses());
            set.density.clear();
            set.density
                .extend(b.masses().iter().zip(b.volumes()).map(|(m, v)| m / v));
        }
        match &self.thermal {
            Some(th) => s.fluid_enthalpy.clone_from(&th.fluid_enthalpy),
            None => s.fluid_enthalpy.clear(),
        }
        s.structure_enthalpy
            .resize_with(self.solids.len(), Vec::new);
        for (e, solid) in s.structure_enthalpy.iter_mut().zip(&self.solids) {
            match &solid.thermal {
                Some(t) => e.clone_from(&t.enthalpy),
                None => e.clear(),
            }
        }
    }

    /// One coupled step of the fluid's stable `Δt` (capped by the maximum step).
    ///
    /// # Errors
    /// A module's error wrapped with the step, time and module ([`Error::Fluid`],
    /// [`Error::Structure`], [`Error::Interface`]); [`Error::Halted`] after an earlier
    /// failure. After an error, [`last_good`](Self::last_good) holds the state at the start
    /// of the failed step.
    pub fn step(&mut self) -> Result<StepReport<D>> {
        let (dt, limit) = self.next_dt();
        self.step_dt(dt, limit)
    }

    /// Sorts the fluid particles along the cells of the fluid grid (a stable counting sort
    /// by cell, so a sort of sorted particles changes nothing), with every per-particle
    /// field the simulation keeps for the fluid.
    fn sort_fluid(&mut self) -> Result<()> {
        let (step, time) = (self.steps, self.time);
        let interface = |source| Error::Interface {
            step,
            time,
            module: Module::Interface,
            source,
        };
        self.fluid_grid
            .build(&self.fluid.particles.position)
            .map_err(interface)?;
        self.fluid_grid.cell_order_into(&mut self.order);
        let order = &mut self.order;
        let n = order.len();
        if order
            .as_slice()
            .iter()
            .enumerate()
            .all(|(k, &o)| k == o as usize)
        {
            return Ok(());
        }
        self.fluid.reorder(order).map_err(|source| Error::Fluid {
            step,
            time,
            module: Module::Fluid,
            source,
        })?;
        if self.fluid_force.len() == n {
            order.apply(&mut self.fluid_force).map_err(interface)?;
        }
        if let Some(th) = &mut self.thermal {
            order
                .apply(&mut th.fluid_enthalpy)
                .map_err(|source| Error::Heat {
                    step,
                    time,
                    module: Module::Heat,
                    source: source.into(),
                })?;
        }
        Ok(())
    }

    fn next_dt(&self) -> (f64, DtLimit) {
        let dt = self.isph.stable_dt(&self.fluid);
        if self.max_dt < dt {
            (self.max_dt, DtLimit::MaxStep)
        } else {
            (dt, DtLimit::Fluid)
        }
    }

    /// One coupled step of exactly `dt` seconds (for users composing their own loop).
    ///
    /// # Errors
    /// As [`step`](Self::step); [`Error::InvalidParameter`] for `dt` not finite and `> 0`.
    pub fn step_with(&mut self, dt: f64) -> Result<StepReport<D>> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidParameter {
                name: "dt",
                value: dt,
                rule: "must be finite and > 0",
            });
        }
        self.step_dt(dt, DtLimit::MaxStep)
    }

    fn step_dt(&mut self, dt: f64, limit: DtLimit) -> Result<StepReport<D>> {
        if let Some((step, time)) = self.halted {
            return Err(Error::Halted { step, time });
        }
        if self.sort_interval > 0 && self.steps % self.sort_interval == 0 {
            self.sort_fluid()?;
        }
        self.save_snapshot();
        let (step, time) = (self.steps, self.time);
        let result = floe_kernel::in_pool(|| self.advance(dt, limit));
        if result.is_err() {
            self.halted = Some((step, time));
        }
        result
    }

    fn advance(&mut self, dt: f64, limit: DtLimit) -> Result<StepReport<D>> {
        let started = std::time::Instant::now();
        let c = self.coupling;
        let iterate = c.max_iterations > 1 && !self.solids.is_empty();
        let start = iterate.then(|| self.state());
        let scale_floor = self.isph.params().gravity.norm() * dt;
        let mut guess: Option<Vec<Vec<Vector<D>>>> = None;
        let mut fixed_point = FixedPoint::new(c.update, c.initial_relaxation);
        let (mut iterations, mut residual, mut structure_seconds) = (0, 0.0, 0.0);
        let exchange = loop {
            iterations += 1;
            let exchange = self.fluid_and_structures(dt, guess.as_deref())?;
            structure_seconds += exchange.structure_seconds;
            let Some(start) = &start else {
                break exchange;
            };
            // x = v_b, y = ṽ over all solid particles, in a fixed order; r = y − x.
            let (mut x, mut y) = (Vec::new(), Vec::new());
            for s in &self.solids {
                let b = s.body.as_ref();
                x.extend_from_slice(&s.view.velocity);
                match c.velocity {
                    InterfaceVelocity::EndOfStep => y.extend_from_slice(b.velocities()),
                    InterfaceVelocity::StepMean => y.extend(
                        b.positions()
                            .iter()
                            .zip(&s.view.position)
                            .map(|(end, start)| (end - start) / dt),
                    ),
                }
            }
            let r2: f64 = y
                .iter()
                .zip(&x)
                .map(|(v, vb)| (v - vb).norm_squared())
                .sum();
            let v2: f64 = y.iter().map(|v| v.norm_squared()).sum();
            let n = x.len().max(1) as f64;
            residual = (r2 / n).sqrt() / (v2 / n).sqrt().max(scale_floor).max(f64::MIN_POSITIVE);
            if residual <= c.tolerance || iterations >= c.max_iterations {
                break exchange;
            }
            let mut flat = fixed_point.next(&x, &y).into_iter();
            let next: Vec<Vec<Vector<D>>> = self
                .solids
                .iter()
                .map(|s| flat.by_ref().take(s.view.velocity.len()).collect())
                .collect();
            guess = Some(next);
            self.rewind(start)?;
        };
        let (step, time) = (self.steps, self.time);
        let converged = start.is_none() || residual <= c.tolerance;
        if !converged && c.on_unconverged == Unconverged::Fail {
            return Err(Error::CouplingNotConverged {
                step,
                time,
                iterations,
                residual,
                tolerance: c.tolerance,
            });
        }
        // 4b. The fluid moved out of the structures where they are at the step's end.
        let squeezed = self
            .push_fluid_out_of_structures()
            .map_err(|source| Error::Fluid {
                step,
                time,
                module: Module::Fluid,
                source,
            })?;
        // 5. Heat over the fluid and the thermal structures; 6. melted particles to the fluid.
        let heat = self.conduct(dt).map_err(|source| Error::Heat {
            step,
            time,
            module: Module::Heat,
            source,
        })?;
        let (converted, converted_mass) = if heat.is_some() {
            self.convert_melted()
                .map_err(|(i, source)| Error::Structure {
                    step,
                    time,
                    module: Module::Structure(i),
                    source,
                })?
        } else {
            (0, 0.0)
        };
        self.steps += 1;
        self.time += dt;
        Ok(StepReport {
            step: self.steps,
            time: self.time,
            dt,
            limit,
            fluid: floe_isph::StepReport {
                squeezed: exchange.fluid.squeezed + squeezed,
                ..exchange.fluid
            },
            max_substeps: exchange.max_substeps,
            force_on_structures: exchange.on_solids,
            force_on_fluid: exchange.on_fluid,
            contact_on_structures: exchange.contact,
            heat,
            converted,
            converted_mass,
            coupling_iterations: iterations,
            coupling_residual: residual,
            coupling_converged: converged,
            structure_seconds,
            step_seconds: started.elapsed().as_secs_f64(),
        })
    }

    /// Steps 0–4 of a coupled step: wall motions, the solids as boundaries (with the
    /// boundary velocities `guess` in place of their current ones, if given), the fluid step,
    /// the interface and wall-contact forces and the structures' advance.
    fn fluid_and_structures(
        &mut self,
        dt: f64,
        guess: Option<&[Vec<Vector<D>>]>,
    ) -> Result<Exchange<D>> {
        let (step, time) = (self.steps, self.time);
        let rho0 = self.isph.params().rest_density;
        // 0. Prescribed wall motions to t + dt.
        for w in &mut self.walls {
            w.move_to(time + dt, dt);
        }
        // 1. The solids as moving boundaries: current positions and velocities, the body's
        //    volumes at the fluid's density.
        for s in &mut self.solids {
            let b = s.body.as_ref();
            s.view.position.clone_from_slice_resized(b.positions());
            s.view.velocity.clone_from_slice_resized(b.velocities());
            s.view.mass.clear();
            s.view.mass.extend(b.volumes().iter().map(|v| rho0 * v));
            s.view.density.clear();
            s.view.density.resize(b.len(), rho0);
            s.pressure.resize(b.len(), 0.0);
            s.acceleration.resize(b.len(), Vector::zeros());
        }
        if let Some(g) = guess {
            for (s, v) in self.solids.iter_mut().zip(g) {
                s.view.velocity.copy_from_slice(v);
            }
        }
        // 2. The fluid step.
        let with_accel = step > 0 && self.boundary_acceleration;
        let fluid_report = {
            let mut boundaries = boundary_views(&mut self.walls, &mut self.solids, with_accel);
            self.isph
                .step(&mut self.fluid, &mut boundaries, dt)
                .map_err(|source| Error::Fluid {
                    step,
                    time,
                    module: Module::Fluid,
                    source,
                })?
        };
        // 3. Interface forces (eq. 13), pairwise opposite.
        let (on_solids, on_fluid) = self.interface_forces().map_err(|source| Error::Interface {
            step,
            time,
            module: Module::Interface,
            source,
        })?;
        let contact = self.wall_contacts(dt).map_err(|source| Error::Interface {
            step,
            time,
            module: Module::Interface,
            source,
        })?;
        // 4. Structures advance over dt in their own sub-steps.
        let structures_started = std::time::Instant::now();
        let mut max_substeps = 0;
        for (i, s) in self.solids.iter_mut().enumerate() {
            let omega = self.relaxation;
            if s.applied.len() == s.force.len() {
                for (a, f) in s.applied.iter_mut().zip(&s.force) {
                    *a = f * omega + *a * (1.0 - omega);
                }
            } else {
                s.applied.clone_from_slice_resized(&s.force);
            }
            s.mooring_force.clear();
            if let Some((m, anchor)) = &s.mooring {
                let b = s.body.as_ref();
                m.forces(
                    b.masses(),
                    [b.positions(), b.velocities(), &s.acceleration],
                    anchor,
                    dt,
                    &mut s.mooring_force,
                );
            }
            s.mooring_force.resize(s.applied.len(), Vector::zeros());
            for (((e, a), c), m) in s
                .body
                .external_forces_mut()
                .iter_mut()
                .zip(&s.applied)
                .zip(&s.contact)
                .zip(&s.mooring_force)
            {
                *e = a + c + m;
            }
            s.previous_velocity
                .clone_from_slice_resized(s.body.velocities());
            let n = s.body.advance(dt).map_err(|source| Error::Structure {
                step,
                time,
                module: Module::Structure(i),
                source,
            })?;
            max_substeps = max_substeps.max(n);
            for ((a, v), v0) in s
                .acceleration
                .iter_mut()
                .zip(s.body.velocities())
                .zip(&s.previous_velocity)
            {
                *a = (v - v0) / dt;
            }
        }
        Ok(Exchange {
            fluid: fluid_report,
            on_solids,
            on_fluid,
            contact,
            max_substeps,
            structure_seconds: structures_started.elapsed().as_secs_f64(),
        })
    }

    /// Step 4b: with the fluid's no-penetration safeguard on, fluid particles less than half a
    /// spacing in front of a structure at its end-of-step position are moved back out of it
    /// ([`Isph::push_out_of_moved_boundaries`]); the safeguard of the fluid step saw the
    /// structures where they were before they advanced. Nothing without structures. Returns
    /// how many were squeezed between two boundaries and moved out of the gap.
    fn push_fluid_out_of_structures(&mut self) -> floe_isph::Result<usize> {
        if self.solids.is_empty() || !self.isph.params().no_penetration {
            return Ok(0);
        }
        for s in &mut self.solids {
            s.view.position.copy_from_slice(s.body.positions());
        }
        let boundaries = boundary_views(&mut self.walls, &mut self.solids, false);
        self.isph
            .push_out_of_moved_boundaries(&mut self.fluid, &boundaries)
    }

    /// Heat conduction over `dt` across the fluid and the thermal structures (walls and the
    /// other structures adiabatic), with neighbour lists for the current positions, offered
    /// to the fluid solver ([`Isph::offer_neighbours`]); `None` with heat off.
    fn conduct(&mut self, dt: f64) -> floe_heat::Result<Option<floe_heat::StepReport>> {
        let Some(th) = &mut self.thermal else {
            return Ok(None);
        };
        let mut sets = Vec::with_capacity(1 + self.solids.len());
        sets.push(ThermalSet::new(
            &self.fluid.particles,
            &mut th.fluid_enthalpy,
            th.fluid_material.as_ref(),
        ));
        th.sets.clear();
        for (i, s) in self.solids.iter_mut().enumerate() {
            let Solid {
                body,
                thermal: Some(t),
                ..
            } = s
            else {
                continue;
            };
            t.density.clear();
            t.density
                .extend(body.masses().iter().zip(body.volumes()).map(|(m, v)| m / v));
            th.sets.push(i);
            sets.push(ThermalSet {
                position: body.positions(),
                mass: body.masses(),
                density: &t.density,
                enthalpy: &mut t.enthalpy,
                material: t.material.as_ref(),
                boundary: floe_heat::ThermalBoundary::Conducting,
                heat_input: None,
            });
        }
        th.solver.update_neighbours(&sets)?;
        let report = th.solver.step(&mut sets, dt)?;
        drop(sets);
        // The fluid's lists within itself are the next fluid step's predictor lists, unless
        // the fluid is sorted or gains melted particles before it.
        if let Some(list) = th.solver.neighbour_list(0, 0) {
            let radius = th.solver.kernel().support_radius();
            self.isph.offer_neighbours(
                &self.fluid.particles.position,
                radius,
                th.solver.periodicity(),
                list,
            );
        }
        Ok(Some(report))
    }

    /// Moves the particles the heat solver found melted (`φ ≥ 1`) from their structures to
    /// the fluid: each becomes a fluid particle at its position, with its velocity, mass,
    /// specific enthalpy and boundary pressure (the PPE's warm start), at the fluid's rest
    /// density (so its volume is `m/ρ₀`). Mass, momentum `Σ m v` and enthalpy `Σ m e` move
    /// unchanged; the structure keeps its other particles with their velocities. A structure
    /// whose particles have all melted leaves the simulation (the structures after it move
    /// down one index). Returns the number converted and their mass; on a removal error, the
    /// structure's index and its error.
    fn convert_melted(
        &mut self,
    ) -> std::result::Result<(usize, f64), (usize, floe_elastic::Error)> {
        let Some(th) = &mut self.thermal else {
            return Ok((0, 0.0));
        };
        let rho0 = self.isph.params().rest_density;
        let (mut count, mut mass) = (0, 0.0);
        let mut gone = Vec::new();
        let melted = th.solver.melted();
        let mut start = 0;
        while start < melted.len() {
            let set = melted[start].set;
            let end = start + melted[start..].partition_point(|r| r.set == set);
            let (group, next) = (&melted[start..end], end);
            start = next;
            // Set 0 is the fluid; set k + 1 is structure th.sets[k].
            let Some(&i) = set.checked_sub(1).and_then(|k| th.sets.get(k)) else {
                continue;
            };
            let s = &mut self.solids[i];
            let Some(t) = &mut s.thermal else { continue };
            let indices: Vec<usize> = group.iter().map(|r| r.particle).collect();
            let body = s.body.as_ref();
            for &a in &indices {
                let m = body.masses()[a];
                self.fluid
                    .particles
                    .push(body.positions()[a], body.velocities()[a], m, rho0);
                self.fluid.pressure.push(s.pressure[a]);
                self.fluid.free_surface.push(false);
                self.fluid_force.push(Vector::zeros());
                th.fluid_enthalpy.push(t.enthalpy[a]);
                count += 1;
                mass += m;
            }
            if indices.len() == body.len() {
                gone.push(i);
                continue;
            }
            s.body.remove_particles(&indices).map_err(|e| (i, e))?;
            remove_sorted(&mut t.enthalpy, &indices);
            remove_sorted(&mut s.origin, &indices);
            remove_sorted(&mut s.pressure, &indices);
            remove_sorted(&mut s.acceleration, &indices);
            remove_sorted(&mut s.force, &indices);
            remove_sorted(&mut s.applied, &indices);
        }
        for &i in gone.iter().rev() {
            self.solids.remove(i);
        }
        th.solver.record_converted_mass(mass);
        th.converted += count;
        th.converted_mass += mass;
        Ok((count, mass))
    }

    /// Runs until `t_end`, calling each observer after every step; the last steps are evened
    /// out to land on `t_end` ([`floe_isph::landing_step`]). Returns the number of steps taken.
    ///
    /// # Errors
    /// As [`step`](Self::step); [`Error::InvalidParameter`] for a non-finite `t_end`;
    /// [`Error::Observer`] if an observer fails.
    pub fn run(&mut self, t_end: f64, observers: &mut [&mut dyn Observer<K, D>]) -> Result<u64> {
        if !t_end.is_finite() {
            return Err(Error::InvalidParameter {
                name: "t_end",
                value: t_end,
                rule: "must be finite",
            });
        }
        let start = self.steps;
        // Stop within a relative 1e-12 of the end (no step of round-off size).
        while self.time < t_end * (1.0 - 1e-12) - f64::MIN_POSITIVE {
            let (mut dt, mut limit) = self.next_dt();
            // The last steps even out to land on the end (`floe_isph::landing_step`).
            let landed = floe_isph::landing_step(dt, t_end - self.time);
            if landed < dt {
                dt = landed;
                limit = DtLimit::EndTime;
            }
            let report = self.step_dt(dt, limit)?;
            for (index, o) in observers.iter_mut().enumerate() {
                o.observe(self, &report)
                    .map_err(|message| Error::Observer {
                        step: report.step,
                        time: report.time,
                        index,
                        message,
                    })?;
            }
        }
        Ok(self.steps - start)
    }
}

/// Removes the elements at `indices` (ascending, no duplicates) from `v`, keeping the order
/// of the others.
fn remove_sorted<T>(v: &mut Vec<T>, indices: &[usize]) {
    let (mut k, mut i) = (0, 0);
    v.retain(|_| {
        let drop = indices.get(k) == Some(&i);
        k += usize::from(drop);
        i += 1;
        !drop
    });
}

/// `Vec::clone_from_slice` that resizes first (allocation-free once the size is reached).
trait CloneFromResized<T> {
    fn clone_from_slice_resized(&mut self, src: &[T]);
}

impl<T: Clone> CloneFromResized<T> for Vec<T> {
    fn clone_from_slice_resized(&mut self, src: &[T]) {
        self.clear();
        self.extend_from_slice(src);
    }
}

fn copy_set<const D: usize>(dst: &mut ParticleSet<D>, src: &ParticleSet<D>) {
    dst.position.clone_from_slice_resized(&src.position);
    dst.velocity.clone_from_slice_resized(&src.velocity);
    dst.mass.clone_from_slice_resized(&src.mass);
    dst.density.clone_from_slice_resized(&src.density);
}

/// The fluid's view of the wall sets (with their prescribed accelerations) and then the
/// structures (their particle views; the accelerations of the last step if
/// `with_acceleration`), in the order the fluid's neighbour lists keep them.
fn boundary_views<'a, const D: usize>(
    walls: &'a mut [WallSet<D>],
    solids: &'a mut [Solid<D>],
    with_acceleration: bool,
) -> Vec<Boundary<'a, D>> {
    let mut boundaries = Vec::with_capacity(walls.len() + solids.len());
    for w in walls {
        boundaries.push(Boundary {
            particles: &w.particles,
            acceleration: w.motion.as_ref().map(|m| m.acceleration.as_slice()),
            pressure: &mut w.pressure,
        });
    }
    for s in solids {
        boundaries.push(Boundary {
            particles: &s.view,
            acceleration: with_acceleration.then_some(s.acceleration.as_slice()),
            pressure: &mut s.pressure,
        });
    }
    boundaries
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use floe_kernel::CubicSpline;

    /// Totals `(particles, Σ m, Σ m v, Σ m e)` over the fluid and the structures.
    fn books(sim: &Simulation<CubicSpline<2>, 2>) -> (usize, f64, Vector<2>, f64) {
        let f = &sim.fluid.particles;
        let mut n = f.len();
        let mut m: f64 = f.mass.iter().sum();
        let mut p = f
            .mass
            .iter()
            .zip(&f.velocity)
            .fold(Vector::<2>::zeros(), |s, (m, v)| s + v * *m);
        for s in &sim.solids {
            let b = s.body.as_ref();
            n += b.len();
            m += b.masses().iter().sum::<f64>();
            p = b
                .masses()
                .iter()
                .zip(b.velocities())
                .fold(p, |s, (m, v)| s + v * *m);
        }
        (n, m, p, sim.thermal_energy().unwrap())
    }

    /// The conversion moves mass, momentum and enthalpy from a spinning, drifting rigid ice
    /// body to the fluid: the melted particles (a third of the body, `e > L`) join the fluid
    /// with their velocities, the survivors keep theirs; a body whose particles all melt
    /// leaves the simulation. Checked against the totals before and after, to round-off.
    #[test]
    fn conversion_moves_mass_momentum_and_enthalpy_to_the_fluid() {
        use floe_elastic::{Constraint, RigidBody};
        use floe_heat::{HeatParams, MeltingSolid, SinglePhase};
        use floe_isph::{ConjugateGradient, FluidParams};
        use floe_kernel::lattice;
        let dx = 0.01;
        let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
        let isph = Isph::new(
            kernel,
            FluidParams::water(),
            Periodicity::none(),
            Box::new(ConjugateGradient::default()),
        )
        .unwrap();
        let water = lattice::fill_box(Vector::zeros(), Vector::<2>::new(0.1, 0.03), dx).unwrap();
        let fluid = Fluid::new(ParticleSet::from_lattice(water, dx, 1000.0).unwrap()).unwrap();
        let nf = fluid.particles.len();
        let (h2o, ice) = (SinglePhase::water(), MeltingSolid::ice());
        let body = |lo: f64| {
            let points = lattice::fill_box(
                Vector::<2>::new(lo, 0.1),
                Vector::<2>::new(lo + 0.03, 0.13),
                dx,
            )
            .unwrap();
            let mut b =
                RigidBody::from_lattice(points, dx, 917.0, Constraint::Free, Vector::zeros())
                    .unwrap();
            b.set_centre_velocity(Vector::<2>::new(0.3, -0.2));
            b.set_angular_velocity(nalgebra::Vector3::new(0.0, 0.0, 2.0));
            b
        };
        let (a, b) = (body(0.0), body(0.2));
        // Body a: its first row (3 of 9 particles) melted with 100 J/kg to spare; body b: all.
        let melted = ice.enthalpy(0.0, 1.0) + 100.0;
        let mut e_a = vec![ice.enthalpy(-1.0, 0.0); 9];
        e_a[..3].fill(melted);
        let heat = Heat::new(kernel, HeatParams::default(), Periodicity::none()).unwrap();
        let mut sim = SimulationBuilder::new(isph, fluid)
            .thermal_structure(Box::new(a), Box::new(ice.clone()), e_a)
            .thermal_structure(Box::new(b), Box::new(ice.clone()), vec![melted; 9])
            .heat(
                heat,
                Box::new(h2o.clone()),
                vec![h2o.enthalpy(20.0, 1.0); nf],
            )
            .build()
            .unwrap();
        let survivors: Vec<Vector<2>> = sim.solids[0].body.velocities()[3..].to_vec();
        let before = books(&sim);
        // A heat step too short to change any enthalpy noticeably lists the melted particles.
        sim.conduct(1e-12).unwrap();
        let (count, mass) = sim.convert_melted().unwrap();
        let after = books(&sim);
        assert_eq!(
            (count, sim.solids.len(), sim.fluid.particles.len()),
            (12, 1, nf + 12)
        );
        assert_eq!(before.0, after.0);
        assert_relative_eq!(mass, 12.0 * 917.0 * dx * dx, max_relative = 1e-14);
        assert_relative_eq!(before.1, after.1, max_relative = 1e-14);
        assert_relative_eq!(before.2, after.2, epsilon = 1e-15, max_relative = 1e-13);
        assert_relative_eq!(before.3, after.3, max_relative = 1e-13);
        // The rigid body recomputes its survivors' velocities from its new centre: equal to
        // round-off.
        for (v, v0) in sim.solids[0].body.velocities().iter().zip(&survivors) {
            assert_relative_eq!(v, v0, epsilon = 1e-15);
        }
        let e = sim.fluid_enthalpy().unwrap();
        assert!(e[nf..].iter().all(|&e| (e - melted).abs() < 1e-6));
    }

    /// Both pair forces are exactly (bit for bit) opposite when the pair is swapped, and the
    /// viscous one is a drag: it opposes the solid particle's velocity relative to the fluid.
    #[test]
    fn pair_forces_are_exactly_opposite_and_viscosity_drags() {
        let k = CubicSpline::<2>::new(0.013).unwrap();
        let (xa, xf) = (Vector::<2>::new(0.1, 0.2), Vector::<2>::new(0.1093, 0.1921));
        let (r_af, r_fa) = (xa - xf, xf - xa);
        let (ua, uf) = (Vector::<2>::new(0.3, -0.1), Vector::<2>::new(-0.05, 0.02));
        let (va, vf, pa, pf) = (1e-4, 0.98e-4, 1520.0, 1490.0);
        let eps2 = (1e-3 * 0.013_f64).powi(2);
        let p_af = interface_pressure_force(&k, va, vf, pa, pf, &r_af, r_af.norm());
        let p_fa = interface_pressure_force(&k, vf, va, pf, pa, &r_fa, r_fa.norm());
        assert_eq!(p_af, -p_fa);
        // Pressure pushes the solid particle away from the fluid particle.
        assert!(p_af.dot(&r_af) > 0.0);
        let v_af = interface_viscous_force(&k, 1e-3, eps2, va, vf, ua - uf, r_af.norm());
        let v_fa = interface_viscous_force(&k, 1e-3, eps2, vf, va, uf - ua, r_fa.norm());
        assert_eq!(v_af, -v_fa);
        assert!(v_af.dot(&(ua - uf)) < 0.0);
    }
}
