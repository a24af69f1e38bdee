//! Validation cases of the coupling, shared by tests (and, later, examples and the
//! validation study).

use crate::{
    CouplingIterations, InterfacePressure, Observer, Result, Simulation, SimulationBuilder,
    SimulationState, StepReport,
};
use floe_elastic::{
    Constraint, ElasticBody, ElasticParams, HarmonicTranslation, Material, RigidBody,
    SaintVenantKirchhoff, Structure,
};
use floe_isph::{
    ArtificialViscosity, CAVITATION_PRESSURE, ConjugateGradient, Fluid, FluidParams, Isph,
    PpeSource,
};
use floe_kernel::{
    CellGrid, CubicSpline, Kernel, NeighbourList, ParticleSet, Periodicity, Vector, lattice,
};
use std::sync::{Arc, Mutex};
use time_mean::{DeflectionIntegral, TimeMeanDeflection, mean_vertical_displacement};

mod tank_heave;
mod time_mean;

/// A tank swaying horizontally as `x(t) = A (1 − cos ωt)`: at rest at t = 0, its speed
/// `A ω sin ωt` ([`HarmonicTranslation`] with phase −π/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sway {
    /// Amplitude `A` (m).
    pub amplitude: f64,
    /// Angular frequency `ω` (rad/s).
    pub omega: f64,
}

/// A 2-D rigid box floating in a tank at rest (issue 6, "floating box at rest").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatingBox {
    /// Tank width (m).
    pub tank_width: f64,
    /// Still-water depth before the box is placed (m).
    pub depth: f64,
    /// Box width and height (m).
    pub size: (f64, f64),
    /// Box density over water density.
    pub density_ratio: f64,
    /// Draft at which the box is released (m), a multiple of the spacing.
    pub initial_draft: f64,
    /// Particles over the depth.
    pub n_depth: usize,
    /// Simulated time (s).
    pub t_end: f64,
    /// Whether the box may also rotate and drift (`false`: heave only).
    pub free: bool,
    /// Interface-force relaxation ([`SimulationBuilder::force_relaxation`]; 1: none).
    pub relaxation: f64,
    /// The coupling iterations of each step ([`CouplingIterations`]: the most iterations,
    /// 1 for the explicit coupling; the tolerance; the interface update).
    pub coupling: CouplingIterations,
    /// The tank's horizontal motion, walls and floor together (`None`: at rest).
    pub sway: Option<Sway>,
    /// Height of a lid that closes the tank (three wall layers above it; a multiple of the
    /// spacing). `None`: an open tank, its walls up to `depth + box height + 4 Δx`.
    pub lid: Option<f64>,
    /// The fluid's cavitation limit (Pa, gauge; [`FluidParams::cavitation_pressure`]):
    /// `f64::NEG_INFINITY` for none (the fluid's default), [`CAVITATION_PRESSURE`] for water
    /// at 20 °C (the sloshing tank: water caught in a slot between the plate and a wall).
    pub cavitation_pressure: f64,
    /// The fluid's PPE source ([`Tank::with_source`]): `PpeSource::DivergenceFree` (the
    /// paper's), or the paper scene's `PpeSource::Blend(0.05)`, whose density memory
    /// removes a spurious particle-scale stiffness from the small-amplitude heave.
    pub source: PpeSource,
    /// Largest coupled step (s; [`SimulationBuilder::max_dt`]); `f64::INFINITY` leaves the
    /// step to the fluid (here its force limit `Δt ≤ 0.25 √(h/g)`, 9.1 ms at Δx = 1 cm). The
    /// blended source's density term is weighted by `1/Δt²`, and the box's equilibrium
    /// depends on the step: at 20 over the depth its draft is −1.9%, +0.4%, +0.6% of
    /// Archimedes at Δt = 9.1, 4.5, 2.25 ms (ratio 0.917).
    pub max_dt: f64,
}

/// One sample of a [`FloatingBox`] run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxSample {
    /// Time (s).
    pub t: f64,
    /// Draft (m): the model's free-surface level (mean height of the free-surface particle
    /// centres more than three spacings from the box, where the fluid imposes `P = 0`) minus
    /// the height of the box's bottom (lowest particle centre minus half a spacing).
    pub draft: f64,
    /// Height of the box's bottom (lowest particle centre minus half a spacing; m).
    pub bottom: f64,
    /// Height of the box's centre of mass (m): its heave, without the roll that moves the
    /// lowest particle.
    pub centre: f64,
    /// Vertical interface force on the box over its weight.
    pub force_over_weight: f64,
    /// Vertical contact force of the walls on the box over its weight
    /// ([`StepReport::contact_on_structures`]).
    pub contact_over_weight: f64,
    /// Largest fluid speed (m/s).
    pub max_speed: f64,
    /// Largest speed of a box particle (m/s).
    pub box_speed: f64,
    /// `|Σ F_solids + Σ F_fluid|` over `Σ |F|` of the pair sums, this step.
    pub newton_residual: f64,
    /// Coupling iterations of the step and the last one's relative velocity residual
    /// ([`StepReport::coupling_iterations`], [`StepReport::coupling_residual`]).
    pub coupling: (usize, f64),
    /// Fluid particles squeezed between two bodies less than a spacing apart and moved
    /// out of the gap by the no-penetration safeguard in this step
    /// ([`floe_isph::StepReport::squeezed`]).
    pub squeezed: usize,
    /// Closest approach of particles of two bodies, over the spacing and capped at 1 (on
    /// the lattice they start one spacing apart): a fluid particle to a wall particle, a
    /// fluid particle to a box particle, a box particle to a wall particle. Below ½ a
    /// particle has entered the other body (issue 6, "no particle penetration into
    /// solids").
    pub gaps: Gaps,
    /// Height of the highest fluid particle centre (m).
    pub crest: f64,
}

/// Result of [`floating_box`].
#[derive(Debug, Clone, PartialEq)]
pub struct FloatingBoxRun {
    /// Archimedes' draft `ρ_s/ρ_f · height` (m).
    pub archimedes: f64,
    /// One sample per step.
    pub samples: Vec<BoxSample>,
    /// Fluid and box particles.
    pub particles: (usize, usize),
    /// Wall time (s).
    pub wall_seconds: f64,
}

/// The closest approaches of a [`BoxSample`] or a [`GateSample`], each over the spacing and
/// capped at 1. The stability criterion of the coupled cases: no fluid particle closer than
/// ½ Δx to a solid particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gaps {
    /// A fluid particle to a wall particle.
    pub fluid_wall: f64,
    /// A fluid particle to a particle of the structure (the box, the gate).
    pub fluid_solid: f64,
    /// A particle of the structure to a wall particle.
    pub solid_wall: f64,
}

impl Gaps {
    /// The smallest of the three.
    pub fn min(&self) -> f64 {
        self.fluid_wall.min(self.fluid_solid).min(self.solid_wall)
    }
}

struct Recorder {
    dx: f64,
    centre_x: f64,
    half_width: f64,
    weight: f64,
    samples: Vec<BoxSample>,
    gaps: GapProbe,
}

/// Measures the [`Gaps`] of a simulation with one structure: cells of one spacing over the
/// solid particles and their fluid and structure neighbours ([`closest_approach`]).
struct GapProbe {
    dx: f64,
    grid: CellGrid<2>,
    near: NeighbourList,
}

impl GapProbe {
    fn new(dx: f64) -> Result<Self> {
        Ok(Self {
            dx,
            grid: CellGrid::new(dx, Periodicity::none()).map_err(|_| {
                crate::Error::InvalidParameter {
                    name: "dx",
                    value: dx,
                    rule: "the particle spacing must be positive and finite",
                }
            })?,
            near: NeighbourList::new(),
        })
    }

    /// The closest approaches between the fluid, the walls and structure 0.
    fn measure<K: Kernel<2>>(
        &mut self,
        sim: &Simulation<K, 2>,
    ) -> std::result::Result<Gaps, String> {
        let fluid = &sim.fluid().particles.position;
        let solid = sim.structure(0).ok_or("no structure")?.positions();
        let walls: Vec<Vector<2>> = sim
            .walls()
            .iter()
            .flat_map(|w| w.particles.position.iter().copied())
            .collect();
        let mut gap = |sources: &[Vector<2>], targets: &[Vector<2>]| {
            closest_approach(&mut self.grid, &mut self.near, sources, targets, self.dx)
        };
        Ok(Gaps {
            fluid_wall: gap(&walls, fluid)?,
            fluid_solid: gap(solid, fluid)?,
            solid_wall: gap(&walls, solid)?,
        })
    }
}

/// The smallest distance over `dx` (capped at 1) from a particle of `targets` to one of
/// `sources`, through `grid` (cells of one spacing, built here over `sources`).
fn closest_approach(
    grid: &mut CellGrid<2>,
    near: &mut NeighbourList,
    sources: &[Vector<2>],
    targets: &[Vector<2>],
    dx: f64,
) -> std::result::Result<f64, String> {
    grid.build(sources).map_err(|e| e.to_string())?;
    grid.neighbours_of(targets, near)
        .map_err(|e| e.to_string())?;
    let mut closest = 1.0f64;
    for (i, x) in targets.iter().enumerate() {
        for &j in near.neighbours(i) {
            closest = closest.min((x - sources[j as usize]).norm() / dx);
        }
    }
    Ok(closest)
}

impl<K: Kernel<2>> Observer<K, 2> for Recorder {
    fn observe(
        &mut self,
        sim: &Simulation<K, 2>,
        report: &StepReport<2>,
    ) -> std::result::Result<(), String> {
        let fluid = sim.fluid();
        let x = &fluid.particles.position;
        let (mut sum, mut n) = (0.0, 0usize);
        for (xi, &fs) in x.iter().zip(&fluid.free_surface) {
            if fs && (xi[0] - self.centre_x).abs() > self.half_width + 3.0 * self.dx {
                sum += xi[1];
                n += 1;
            }
        }
        let body = sim.structure(0).ok_or("no box")?;
        let bottom = body
            .positions()
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min)
            - 0.5 * self.dx;
        let level = if n > 0 { sum / n as f64 } else { f64::NAN };
        let masses = body.masses();
        let centre = body
            .positions()
            .iter()
            .zip(masses)
            .map(|(p, m)| p[1] * m)
            .sum::<f64>()
            / masses.iter().sum::<f64>();
        let scale: f64 = sim
            .structure_forces(0)
            .ok_or("no box")?
            .iter()
            .chain(sim.fluid_interface_forces())
            .map(|f| f.norm())
            .sum();
        let residual = (report.force_on_structures + report.force_on_fluid).norm();
        let gaps = self.gaps.measure(sim)?;
        self.samples.push(BoxSample {
            t: report.time,
            draft: level - bottom,
            bottom,
            centre,
            force_over_weight: report.force_on_structures[1] / self.weight,
            contact_over_weight: report.contact_on_structures[1] / self.weight,
            max_speed: fluid
                .particles
                .velocity
                .iter()
                .map(|u| u.norm())
                .fold(0.0, f64::max),
            box_speed: body
                .velocities()
                .iter()
                .map(|v| v.norm())
                .fold(0.0, f64::max),
            newton_residual: if scale > 0.0 { residual / scale } else { 0.0 },
            coupling: (report.coupling_iterations, report.coupling_residual),
            squeezed: report.fluid.squeezed,
            gaps,
            crest: x.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max),
        });
        Ok(())
    }
}

/// A 2-D tank of water at rest, ready for a [`SimulationBuilder`]: the fluid's solver, the
/// water and the wall particles.
#[derive(Debug)]
pub struct Tank {
    /// The fluid's solver: [`FluidParams::water`] with the artificial viscosity of
    /// [`ArtificialViscosity::for_depth`] (free-surface stability), M4 kernel `h = 1.3 Δx`,
    /// `ConjugateGradient::default()` pressure solve.
    pub isph: Isph<CubicSpline<2>, 2>,
    /// The water (ρ = 1000 kg/m³, pressure 0).
    pub fluid: Fluid<2>,
    /// Three layers of wall particles (ρ = 1000 kg/m³).
    pub walls: ParticleSet<2>,
    /// The kernel (for the structures and the heat solver of the scene).
    pub kernel: CubicSpline<2>,
}

impl Tank {
    /// The same tank with the PPE source `source` (PHYSICS.md §2, eq. 7) in place of
    /// [`FluidParams::water`]'s divergence-free one.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error) naming the source blend if the fluid's
    /// parameter check refuses it (a blend outside `[0, 1]`).
    pub fn with_source(self, source: PpeSource) -> Result<Self> {
        self.with_params(
            |p| p.source = source,
            "source blend",
            source.density_weight(),
        )
    }

    /// The same tank with the cavitation limit `pressure` (Pa, gauge;
    /// [`FluidParams::cavitation_pressure`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error) naming the limit if it is not a tension.
    pub fn with_cavitation(self, pressure: f64) -> Result<Self> {
        self.with_params(
            |p| p.cavitation_pressure = pressure,
            "cavitation_pressure",
            pressure,
        )
    }

    /// The same tank with its fluid parameters changed by `edit`; a refusal of the fluid's
    /// parameter check is reported as the parameter `name` with `value`.
    fn with_params(
        mut self,
        edit: impl FnOnce(&mut FluidParams<2>),
        name: &'static str,
        value: f64,
    ) -> Result<Self> {
        let mut params = self.isph.params().clone();
        edit(&mut params);
        self.isph = tank_solver(self.kernel, params).map_err(|e| match e {
            floe_isph::Error::InvalidParameter { rule, .. } => {
                crate::Error::InvalidParameter { name, value, rule }
            }
            _ => crate::Error::InvalidParameter {
                name,
                value,
                rule: "the fluid solver could not be built with this value",
            },
        })?;
        Ok(self)
    }
}

/// A [`Tank`]'s solver: `params` with `kernel`, no periodicity and the
/// `ConjugateGradient::default()` pressure solve.
fn tank_solver(
    kernel: CubicSpline<2>,
    params: FluidParams<2>,
) -> floe_isph::Result<Isph<CubicSpline<2>, 2>> {
    Isph::new(
        kernel,
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
}

/// The [`Tank`] of water filling `[0, width] × [0, depth]` on the lattice of spacing `dx`
/// except where `solid` holds, with three wall layers beside it up to the height `top` and,
/// if `floor`, under it.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error) naming `dx` if no lattice, kernel or solver can
/// be made from these sizes.
pub fn water_tank(
    width: f64,
    depth: f64,
    top: f64,
    dx: f64,
    floor: bool,
    solid: impl Fn(&Vector<2>) -> bool,
) -> Result<Tank> {
    let bad = || crate::Error::InvalidParameter {
        name: "dx",
        value: dx,
        rule: "no tank scene can be built with this spacing and these sizes",
    };
    let water = lattice::fill_region(
        Vector::<2>::zeros(),
        Vector::<2>::new(width, depth),
        dx,
        |p| !solid(p),
    )
    .map_err(|_| bad())?;
    let t = 3.0 * dx;
    let lowest = if floor { -t } else { 0.0 };
    let walls = lattice::fill_region(
        Vector::<2>::new(-t, lowest),
        Vector::<2>::new(width + t, top),
        dx,
        |p| p[0] < 0.0 || p[0] > width || p[1] < 0.0,
    )
    .map_err(|_| bad())?;
    let mut params = FluidParams::<2>::water();
    params.artificial_viscosity = Some(ArtificialViscosity::for_depth(9.81, depth));
    let kernel = CubicSpline::<2>::new(1.3 * dx).map_err(|_| bad())?;
    let isph = tank_solver(kernel, params).map_err(|_| bad())?;
    let fluid = Fluid::new(ParticleSet::from_lattice(water, dx, 1000.0).map_err(|_| bad())?)
        .map_err(|_| bad())?;
    let walls = ParticleSet::from_lattice(walls, dx, 1000.0).map_err(|_| bad())?;
    Ok(Tank {
        isph,
        fluid,
        walls,
        kernel,
    })
}

/// A structure's construction error as a step-0 error of structure `index`.
fn structure_error(index: usize) -> impl Fn(floe_elastic::Error) -> crate::Error {
    move |source| crate::Error::Structure {
        step: 0,
        time: 0.0,
        module: crate::Module::Structure(index),
        source,
    }
}

/// Runs the floating box: a tank `tank_width` wide with `depth` of water (three wall
/// layers; closed by a lid if `lid`; at rest, or swaying as `sway` — a sloshing tank), the
/// box centred, released at rest at `initial_draft`, water at rest with the
/// artificial viscosity of [`ArtificialViscosity::for_depth`] (free-surface stability),
/// M4 kernel `h = 1.3 Δx`, `ConjugateGradient::default()` pressure solve.
///
/// # Errors
/// Scene construction errors (as [`Error::InvalidParameter`](crate::Error)) and any step
/// error.
pub fn floating_box(case: &FloatingBox) -> Result<FloatingBoxRun> {
    let start = std::time::Instant::now();
    let dx = case.depth / case.n_depth as f64;
    let (bw, bh) = case.size;
    let rho = 1000.0;
    let cx = 0.5 * case.tank_width;
    let bottom = case.depth - case.initial_draft;
    let in_box =
        |p: &Vector<2>| (p[0] - cx).abs() < 0.5 * bw && p[1] > bottom && p[1] < bottom + bh;
    let bad = |name: &'static str, value: f64| crate::Error::InvalidParameter {
        name,
        value,
        rule: "the floating-box scene could not be built from this value",
    };
    let top = case.lid.unwrap_or(case.depth + bh + 4.0 * dx);
    let mut tank = water_tank(case.tank_width, case.depth, top, dx, true, in_box)?
        .with_source(case.source)?
        .with_cavitation(case.cavitation_pressure)?;
    if let Some(lid) = case.lid {
        let t = 3.0 * dx;
        let cover = lattice::fill_box(
            Vector::<2>::new(-t, lid),
            Vector::<2>::new(case.tank_width + t, lid + t),
            dx,
        )
        .map_err(|_| bad("lid", lid))?;
        let mut points = tank.walls.position.clone();
        points.extend(cover);
        tank.walls = ParticleSet::from_lattice(points, dx, rho).map_err(|_| bad("lid", lid))?;
    }
    let box_points = lattice::fill_box(
        Vector::<2>::new(cx - 0.5 * bw, bottom),
        Vector::<2>::new(cx + 0.5 * bw, bottom + bh),
        dx,
    )
    .map_err(|_| bad("size", bw))?;
    let n_box = box_points.len();
    let g = tank.isph.params().gravity;
    let n_fluid = tank.fluid.particles.len();
    let constraint = if case.free {
        Constraint::Free
    } else {
        Constraint::HeaveOnly
    };
    let density = case.density_ratio * rho;
    let body = RigidBody::from_lattice(box_points, dx, density, constraint, g)
        .map_err(structure_error(0))?;
    let weight = body.mass() * g.norm();
    let builder = SimulationBuilder::new(tank.isph, tank.fluid);
    let builder = match case.sway {
        None => builder.wall(tank.walls),
        Some(sway) => builder.moving_wall(
            tank.walls,
            Box::new(HarmonicTranslation {
                amplitude: Vector::<2>::new(sway.amplitude, 0.0),
                omega: sway.omega,
                phase: -std::f64::consts::FRAC_PI_2,
            }),
        ),
    };
    let mut sim = builder
        .structure(Box::new(body))
        .force_relaxation(case.relaxation)
        .coupling_iterations(case.coupling)
        .max_dt(case.max_dt)
        .build()?;
    let mut rec = Recorder {
        dx,
        centre_x: cx,
        half_width: 0.5 * bw,
        weight,
        samples: Vec::new(),
        gaps: GapProbe::new(dx)?,
    };
    sim.run(case.t_end, &mut [&mut rec])?;
    Ok(FloatingBoxRun {
        archimedes: case.density_ratio * bh,
        samples: rec.samples,
        particles: (n_fluid, n_box),
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

/// Angular frequency of a tank's first sloshing mode, `ω₁ = √(g k tanh k d)` with
/// `k = π / W` (linear theory: the standing wave of wavelength `2W`).
///
/// ```
/// let w = floe_coupling::cases::first_sloshing_frequency(0.6, 0.15, 9.81);
/// // k = π/0.6 = 5.236 1/m, tanh(k d) = 0.6558: ω₁ = √(9.81 · 5.236 · 0.6558) = 5.8039 rad/s
/// assert!((w - 5.8039).abs() < 1e-4);
/// ```
pub fn first_sloshing_frequency(width: f64, depth: f64, g: f64) -> f64 {
    let k = std::f64::consts::PI / width;
    (g * k * (k * depth).tanh()).sqrt()
}

/// The violent-sloshing tank with a floating rigid plate of issue 6 ("stability on hard
/// cases"), as a [`FloatingBox`]: a closed tank 0.6 m wide with 0.15 m of water and a lid
/// at 0.4 m (rounded to the lattice), `n_depth` particles over the depth, swayed at the
/// first mode's frequency [`first_sloshing_frequency`] with amplitude `amplitude` for
/// `periods` periods; a free plate 0.24 m × 0.06 m of 0.8 the water's density, released at
/// its Archimedes draft (0.048 m, rounded to the lattice), strongly coupled (up to 30
/// coupling iterations a step: the plate is lighter than the water it moves), the fluid's
/// pressure limited to water's cavitation pressure ([`CAVITATION_PRESSURE`]: water caught in
/// the slot between the plate's end and a wall was otherwise sucked to −3 MPa at 85 s of a
/// 100-period run and spun the plate). Resonant forcing makes the sloshing grow until its
/// waves break and hit the lid; the plate rides them and may strike the walls.
pub fn sloshing_tank(n_depth: usize, amplitude: f64, periods: f64) -> FloatingBox {
    let (width, depth, size, ratio) = (0.6, 0.15, (0.24, 0.06), 0.8);
    let dx = depth / n_depth as f64;
    let omega = first_sloshing_frequency(width, depth, 9.81);
    FloatingBox {
        tank_width: width,
        depth,
        size,
        density_ratio: ratio,
        initial_draft: (ratio * size.1 / dx).round() * dx,
        n_depth,
        t_end: periods * std::f64::consts::TAU / omega,
        free: true,
        relaxation: 1.0,
        coupling: CouplingIterations::up_to(30),
        sway: Some(Sway { amplitude, omega }),
        lid: Some((0.4 / dx).round() * dx),
        cavitation_pressure: CAVITATION_PRESSURE,
        source: PpeSource::DivergenceFree,
        max_dt: f64::INFINITY,
    }
}

/// The hydrostatic plate of O'Connor & Rogers (2021, "A fluid–structure interaction model
/// for free-surface flows and flexible structures using smoothed particle hydrodynamics on a
/// GPU", J. Fluids Struct. 104): a water column `1 m` wide and `2 m` deep resting on an
/// elastic plate `1 m × 0.05 m` clamped at both ends (`ρ_s = 2700 kg/m³`, `E = 67.5 GPa`,
/// `ν = 0.3`), both started at rest under gravity. The mid-span deflection oscillates about
/// the static plate-theory value `w = q L⁴/(384 D)`, `D = E t³/(12 (1 − ν²))`,
/// `q = g (ρ_f H + ρ_s t)` = −7.06·10⁻⁵ m ([`HydrostaticPlate::theory`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticPlate {
    /// Particles across the plate's thickness (≥ 3, so that the plate is a full boundary
    /// for the fluid's kernel support `2.6 Δx`).
    pub n_thick: usize,
    /// Simulated time (s).
    pub t_end: f64,
    /// Interface-force relaxation ([`SimulationBuilder::force_relaxation`]; 1: none).
    pub relaxation: f64,
    /// The coupling iterations of each step ([`CouplingIterations`]: the most iterations,
    /// 1 for the explicit coupling; the tolerance; the interface update).
    pub coupling: CouplingIterations,
    /// Largest coupled step (s; [`SimulationBuilder::max_dt`]); `f64::INFINITY` leaves the
    /// step to the fluid.
    pub max_dt: f64,
    /// The plate's numerical parameters; the case sets their gravity (`−9.81` m/s²
    /// vertically). The coupled run keeps their background damping `γ` (default 0; the
    /// mode-`i` damping ratio is `γ/(2ωᵢ)`, [`HydrostaticPlate::first_mode`]); the dry plate
    /// replaces it by its own.
    pub solid: ElasticParams<2>,
}

/// Span, thickness, water depth and clamp length (m) of [`HydrostaticPlate`].
const PLATE: (f64, f64, f64) = (1.0, 0.05, 2.0);

impl HydrostaticPlate {
    /// The plate-theory mid-span deflection `−q L⁴/(384 D)` of a plate clamped at both ends
    /// under the uniform load `q = g (ρ_f H + ρ_s t)` (m): −7.06·10⁻⁵ m for the paper's
    /// values (plane strain: `D = E t³/(12 (1 − ν²))`).
    pub fn theory() -> f64 {
        let (l, t, depth) = PLATE;
        let q = 9.81 * (1000.0 * depth + Self::material().density * t);
        -q * l.powi(4) / (384.0 * Self::bending_stiffness())
    }

    /// Angular frequency of the dry plate's first clamped–clamped bending mode (rad/s),
    /// `ω₁ = 22.37 √(D/(ρ_s t L⁴))` (Euler–Bernoulli): 1692 rad/s (269 Hz).
    pub fn first_mode() -> f64 {
        let (l, thick, _) = PLATE;
        let mass = Self::material().density * thick;
        22.37 * (Self::bending_stiffness() / (mass * l.powi(4))).sqrt()
    }

    /// The plate's bending stiffness per unit width, `D = E t³/(12 (1 − ν²))` (N·m).
    fn bending_stiffness() -> f64 {
        Self::material().plate_modulus() * PLATE.1.powi(3) / 12.0
    }

    /// The plate's aluminium: `E = 67.5 GPa`, `ν = 0.3`, `ρ_s = 2700 kg/m³`.
    pub fn material() -> Material {
        Material {
            youngs_modulus: 67.5e9,
            poisson_ratio: 0.3,
            density: 2700.0,
        }
    }
}

/// One sample of a [`HydrostaticPlate`] run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateSample {
    /// Time (s).
    pub t: f64,
    /// Mid-span deflection at the step's end (m): mean vertical displacement of the plate's
    /// particles within half a spacing of `x = L/2`.
    pub deflection: f64,
    /// Vertical interface force on the plate over the column's weight `ρ_f g H L`.
    pub force_over_weight: f64,
    /// Solid sub-steps in the step.
    pub substeps: usize,
    /// Time mean of the mid-span deflection over the step's solid sub-steps (m), by the
    /// trapezoidal rule.
    pub step_mean_deflection: f64,
    /// Growth of the water–plate gap over the middle fifth of the span, in spacings: the
    /// mean height of the water's lowest row (particles less than `1.5 Δx` above the
    /// plate's top row) above the plate's top row, less the `Δx` between them at the start. The
    /// interface force falls by about 1.3 times this ([`fixed_floor_load`];
    /// docs/ARCHITECTURE.md, "The water–plate gap"); the water's wall condition does not see
    /// it.
    pub gap: f64,
}

/// Result of [`hydrostatic_plate`].
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticPlateRun {
    /// Particle spacing (m).
    pub dx: f64,
    /// One sample per step.
    pub samples: Vec<PlateSample>,
    /// Fluid and plate particles.
    pub particles: (usize, usize),
    /// Wall time (s).
    pub wall_seconds: f64,
}

impl HydrostaticPlateRun {
    /// Time mean of the mid-span deflection over the steps that end in `(t0, t1]` (m), from
    /// each step's mean over its solid sub-steps ([`PlateSample::step_mean_deflection`]),
    /// weighted by the step's length; NaN if there are none. The end-of-step samples
    /// ([`PlateSample::deflection`]) would alias the plate's ringing, whose period is of the
    /// order of the fluid's step.
    pub fn mean_deflection(&self, t0: f64, t1: f64) -> f64 {
        let mut last = 0.0;
        let (mut integral, mut duration) = (0.0, 0.0);
        for p in &self.samples {
            let dt = p.t - last;
            last = p.t;
            if p.t > t0 && p.t <= t1 {
                integral += p.step_mean_deflection * dt;
                duration += dt;
            }
        }
        integral / duration
    }
}

struct PlateRecorder<'a> {
    mid: Vec<usize>,
    reference: Vec<Vector<2>>,
    /// The plate's top-row particles over the middle fifth of the span.
    top: Vec<usize>,
    dx: f64,
    weight: f64,
    integral: Arc<Mutex<DeflectionIntegral>>,
    samples: Vec<PlateSample>,
    on_sample: &'a mut PlateCallback<'a>,
}

/// What [`hydrostatic_plate_with`] hands each step's sample to, with the simulation after
/// the step (to write the sample out, and a checkpoint of the simulation's state).
pub type PlateCallback<'a> =
    dyn FnMut(&Simulation<CubicSpline<2>, 2>, &PlateSample) -> std::result::Result<(), String> + 'a;

impl Observer<CubicSpline<2>, 2> for PlateRecorder<'_> {
    fn observe(
        &mut self,
        sim: &Simulation<CubicSpline<2>, 2>,
        report: &StepReport<2>,
    ) -> std::result::Result<(), String> {
        let x = sim.structure(0).ok_or("no plate")?.positions();
        let deflection = mean_vertical_displacement(x, &self.mid, &self.reference);
        let step = std::mem::take(&mut *self.integral.lock().map_err(|e| e.to_string())?);
        let sample = PlateSample {
            t: report.time,
            deflection,
            force_over_weight: report.force_on_structures[1] / self.weight,
            substeps: report.max_substeps,
            step_mean_deflection: step.integral / step.duration,
            gap: self.gap(x, &sim.fluid().particles.position),
        };
        (self.on_sample)(sim, &sample)?;
        self.samples.push(sample);
        Ok(())
    }
}

impl PlateRecorder<'_> {
    /// [`PlateSample::gap`] with the plate's particles at `plate` and the water's at `water`.
    fn gap(&self, plate: &[Vector<2>], water: &[Vector<2>]) -> f64 {
        let surface = self.top.iter().map(|&i| plate[i][1]).sum::<f64>() / self.top.len() as f64;
        let (l, _, _) = PLATE;
        let (sum, n) = water
            .iter()
            .filter(|x| (x[0] - 0.5 * l).abs() <= 0.1 * l && x[1] < surface + 1.5 * self.dx)
            .fold((0.0, 0usize), |(s, n), x| (s + x[1], n + 1));
        (sum / n as f64 - surface) / self.dx - 1.0
    }
}

/// The plate's lattice at spacing `dx`: `L × t` and three spacings past each end (the
/// clamps), its top at `y = −drop` (the water's floor at `y = 0`).
fn plate_lattice(dx: f64, drop: f64) -> floe_kernel::Result<Vec<Vector<2>>> {
    let (l, thick, _) = PLATE;
    let clamp = 3.0 * dx;
    lattice::fill_box(
        Vector::<2>::new(-clamp, -thick - drop),
        Vector::<2>::new(l + clamp, -drop),
        dx,
    )
}

/// The water column of [`HydrostaticPlate`] at spacing `dx`: `L` wide, `H` deep, side walls
/// (no floor: the plate is the floor) four spacings higher than the water.
fn plate_tank(dx: f64) -> Result<Tank> {
    let (l, _, depth) = PLATE;
    water_tank(l, depth, depth + 4.0 * dx, dx, false, |_| false)
}

/// The error for a hydrostatic plate with fewer than 3 particles across.
fn bad_thickness(n_thick: usize) -> crate::Error {
    crate::Error::InvalidParameter {
        name: "n_thick",
        value: n_thick as f64,
        rule: "the hydrostatic plate needs at least 3 particles across",
    }
}

/// The spacing `Δx = t / n_thick` of a hydrostatic plate `n_thick` particles across.
///
/// # Errors
/// `n_thick < 3` ([`bad_thickness`]).
fn plate_spacing(n_thick: usize) -> Result<f64> {
    if n_thick < 3 {
        return Err(bad_thickness(n_thick));
    }
    Ok(PLATE.1 / n_thick as f64)
}

/// Load of the water column of [`HydrostaticPlate`] on a fixed floor ([`fixed_floor_load`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorLoad {
    /// Vertical interface force on the whole floor over the column's weight `ρ_f g H L`
    /// (positive downwards).
    pub whole: f64,
    /// The same over the floor's particles between the clamps, `0 < x < L`.
    pub between_clamps: f64,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Steps taken.
    pub steps: u64,
}

/// The load the water column of [`HydrostaticPlate`] at rest puts on a fixed floor: the
/// plate's lattice at `n_thick` particles across (clamps included) made a fixed rigid body
/// and lowered by `drop` spacings under the water's lattice, the interface force of eq. 13
/// summed as `pressure` says ([`InterfacePressure`]) after `t_end` seconds. The water's
/// wall condition keeps it at rest whatever the gap; the symmetric sum falls with the gap,
/// the renormalised one does not (docs/ARCHITECTURE.md, "The water–plate gap").
///
/// # Errors
/// `n_thick < 3`; scene construction errors and any step error.
pub fn fixed_floor_load(
    n_thick: usize,
    drop: f64,
    t_end: f64,
    pressure: InterfacePressure,
) -> Result<FloorLoad> {
    let (l, _, depth) = PLATE;
    let bad = || bad_thickness(n_thick);
    let dx = plate_spacing(n_thick)?;
    let floor = plate_lattice(dx, drop * dx).map_err(|_| bad())?;
    let g = Vector::<2>::new(0.0, -9.81);
    let density = HydrostaticPlate::material().density;
    let body = RigidBody::from_lattice(floor, dx, density, Constraint::Fixed, g)
        .map_err(structure_error(0))?;
    let tank = plate_tank(dx)?;
    let fluid_particles = tank.fluid.particles.len();
    let mut sim = SimulationBuilder::new(tank.isph, tank.fluid)
        .wall(tank.walls)
        .structure(Box::new(body))
        .interface_pressure(pressure)
        .build()?;
    let steps = sim.run(t_end, &mut [])?;
    let (x, f) = (
        sim.structure(0).ok_or(bad())?.positions(),
        sim.structure_forces(0).ok_or(bad())?,
    );
    let weight = 1000.0 * 9.81 * depth * l;
    let whole: f64 = f.iter().map(|f| f[1]).sum();
    let between: f64 = x
        .iter()
        .zip(f)
        .filter(|(x, _)| x[0] > 0.0 && x[0] < l)
        .map(|(_, f)| f[1])
        .sum();
    Ok(FloorLoad {
        whole: -whole / weight,
        between_clamps: -between / weight,
        fluid_particles,
        steps,
    })
}

/// The plate of a [`HydrostaticPlate`] case at its `n_thick` particles across:
/// Saint-Venant–Kirchhoff (`E = 67.5 GPa`, `ν = 0.3`, `ρ_s = 2700 kg/m³`), the case's
/// [`ElasticParams`] with gravity and the background damping `damping` (1/s), M4 kernel `h = 1.3 Δx`, particles at
/// `x < 0` and `x > L` (three spacings each side) clamped, and the particles within half a
/// spacing of mid-span.
struct ClampedPlate {
    body: ElasticBody<CubicSpline<2>, SaintVenantKirchhoff, 2>,
    dx: f64,
    reference: Vec<Vector<2>>,
    mid: Vec<usize>,
}

impl ClampedPlate {
    fn new(case: &HydrostaticPlate, damping: f64) -> Result<Self> {
        let n_thick = case.n_thick;
        let (l, _, _) = PLATE;
        let bad = || bad_thickness(n_thick);
        let dx = plate_spacing(n_thick)?;
        let points = plate_lattice(dx, 0.0).map_err(|_| bad())?;
        let model =
            SaintVenantKirchhoff::new(HydrostaticPlate::material()).map_err(structure_error(0))?;
        let kernel = CubicSpline::<2>::new(1.3 * dx).map_err(|_| bad())?;
        let params = ElasticParams {
            background_damping: damping,
            gravity: Vector::<2>::new(0.0, -9.81),
            ..case.solid
        };
        let mut body = ElasticBody::from_lattice(points, dx, model, kernel, params)
            .map_err(structure_error(0))?;
        body.clamp(|x| x[0] < 0.0 || x[0] > l)
            .map_err(structure_error(0))?;
        let reference = body.reference_positions().to_vec();
        let mid = (0..reference.len())
            .filter(|&i| (reference[i][0] - 0.5 * l).abs() <= 0.5 * dx + 1e-12)
            .collect();
        Ok(Self {
            body,
            dx,
            reference,
            mid,
        })
    }

    fn deflection(&self) -> f64 {
        mean_vertical_displacement(self.body.positions(), &self.mid, &self.reference)
    }
}

/// The dry plate's mid-span deflection (m): the plate of [`hydrostatic_plate`] for `case`
/// (its `n_thick` and solid parameters), without water, under its weight and the column's hydrostatic pressure
/// `ρ_f g H` as forces `ρ_f g H Δx` on its top particles between the clamps, relaxed to rest
/// by dynamic relaxation (background damping `γ = ω₁`, about half critical, for 6 periods of
/// the first clamped–clamped mode [`HydrostaticPlate::first_mode`]). The same solid under the
/// same load as the coupled run: their difference is the coupling's error, their common
/// difference from [`HydrostaticPlate::theory`] the solid's.
///
/// # Errors
/// `n_thick < 3`; any error of the body.
pub fn dry_plate_deflection(case: &HydrostaticPlate) -> Result<f64> {
    let (l, _, depth) = PLATE;
    let omega = HydrostaticPlate::first_mode();
    let mut plate = ClampedPlate::new(case, omega)?;
    let load = 1000.0 * 9.81 * depth * plate.dx;
    let top = -0.5 * plate.dx;
    for (f, x) in plate
        .body
        .external_forces_mut()
        .iter_mut()
        .zip(&plate.reference)
    {
        if (x[1] - top).abs() < 1e-9 && x[0] > 0.0 && x[0] < l {
            *f = Vector::<2>::new(0.0, -load);
        }
    }
    let period = std::f64::consts::TAU / omega;
    for _ in 0..300 {
        plate
            .body
            .advance(period / 50.0)
            .map_err(structure_error(0))?;
    }
    Ok(plate.deflection())
}

/// Runs the hydrostatic plate: the plate (Saint-Venant–Kirchhoff, the case's
/// [`ElasticParams`] with gravity, M4 kernel
/// `h = 1.3 Δx`) is the tank's floor, its particles at `x < 0` and `x > L` (three spacings
/// each side, under the tank's side walls of three layers) clamped; water at rest (pressure
/// 0) with the artificial viscosity of [`ArtificialViscosity::for_depth`]. The plate advances
/// one sub-step at a time so that each sample also carries the deflection's mean over its
/// step ([`PlateSample::step_mean_deflection`]).
///
/// # Errors
/// Scene construction errors and any step error.
pub fn hydrostatic_plate(case: &HydrostaticPlate) -> Result<HydrostaticPlateRun> {
    hydrostatic_plate_with(case, None, &mut |_, _| Ok(()))
}

/// [`hydrostatic_plate`], continued from `resume` (a state of the same case, e.g. from a
/// checkpoint) if given, handing each step's sample with the simulation to `on_sample` as
/// it is taken (to write it out and checkpoint, so that a long run that fails or is stopped
/// keeps its steps). The run's samples are those of the steps it took.
///
/// # Errors
/// As [`hydrostatic_plate`]; a `resume` state that does not fit the case
/// ([`Simulation::restore`]); an error of `on_sample` stops the run
/// ([`crate::Error::Observer`]).
pub fn hydrostatic_plate_with<'a>(
    case: &HydrostaticPlate,
    resume: Option<&SimulationState<2>>,
    on_sample: &'a mut PlateCallback<'a>,
) -> Result<HydrostaticPlateRun> {
    let start = std::time::Instant::now();
    let (l, _, depth) = PLATE;
    let plate = ClampedPlate::new(case, case.solid.background_damping)?;
    let dx = plate.dx;
    let rho = 1000.0;
    let tank = plate_tank(dx)?;
    let ClampedPlate {
        body,
        reference,
        mid,
        ..
    } = plate;
    let n_plate = reference.len();
    let n_fluid = tank.fluid.particles.len();
    let integral = Arc::new(Mutex::new(DeflectionIntegral::default()));
    let body = TimeMeanDeflection {
        body: Box::new(body),
        mid: mid.clone(),
        reference: reference.clone(),
        integral: Arc::clone(&integral),
    };
    let mut sim = SimulationBuilder::new(tank.isph, tank.fluid)
        .wall(tank.walls)
        .structure(Box::new(body))
        .force_relaxation(case.relaxation)
        .coupling_iterations(case.coupling)
        .max_dt(case.max_dt)
        .build()?;
    if let Some(state) = resume {
        sim.restore(state)?;
    }
    let top = (0..reference.len())
        .filter(|&i| {
            let x = reference[i];
            (x[1] + 0.5 * dx).abs() < 1e-9 && (x[0] - 0.5 * l).abs() <= 0.1 * l
        })
        .collect();
    let mut rec = PlateRecorder {
        mid,
        top,
        dx,
        reference,
        weight: rho * 9.81 * depth * l,
        integral,
        samples: Vec::new(),
        on_sample,
    };
    sim.run(case.t_end, &mut [&mut rec])?;
    Ok(HydrostaticPlateRun {
        dx,
        samples: rec.samples,
        particles: (n_fluid, n_plate),
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

/// The heave period of a [`FloatingBox`] run (s): twice the mean spacing of the first
/// crossings of the box's centre of mass ([`BoxSample::centre`]) through its equilibrium
/// height `equilibrium` (linearly interpolated between samples), over the first two periods
/// (five crossings) or as many as there are; `None` with fewer than three crossings.
pub fn heave_period(samples: &[BoxSample], equilibrium: f64) -> Option<f64> {
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        let (a, b) = (w[0].centre - equilibrium, w[1].centre - equilibrium);
        if a != 0.0 && a.signum() != b.signum() {
            crossings.push(w[0].t + (w[1].t - w[0].t) * a / (a - b));
            if crossings.len() == 5 {
                break;
            }
        }
    }
    let n = crossings.len();
    (n >= 3).then(|| 2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as f64)
}

/// The added-mass estimate of a floating box's heave period,
/// `T = 2π √((M + A₃₃)/C)`, `M = ρ_s B H`, `C = ρ g B` (per unit length), with the
/// high-frequency added mass of a 2-D rectangle at a free surface: half that of its double
/// body (beam `B`, height `2T`, `T = (ρ_s/ρ) H` the draft) in an unbounded fluid,
/// `A₃₃ = ½ C_A ρ π (B/2)²`, `C_A` from the table of DNV-RP-C205 (2010, Table D-1,
/// rectangle moving normal to its side `2a = B`, `a/b` = 10, 5, 2, 1, 0.5, 0.2, 0.1 →
/// 1.14, 1.21, 1.36, 1.51, 1.70, 1.98, 2.23), linearly interpolated in `a/b = B/(2T)`.
/// The high-frequency (`φ = 0` on the free surface) limit neglects wave radiation and the
/// tank's confinement, both of which change the added mass at the actual frequency.
pub fn heave_period_estimate(case: &FloatingBox) -> f64 {
    const TABLE: [(f64, f64); 7] = [
        (0.1, 2.23),
        (0.2, 1.98),
        (0.5, 1.70),
        (1.0, 1.51),
        (2.0, 1.36),
        (5.0, 1.21),
        (10.0, 1.14),
    ];
    let (b, h) = case.size;
    let (rho, g) = (1000.0, 9.81);
    let draft = case.density_ratio * h;
    let ratio = (0.5 * b / draft).clamp(TABLE[0].0, TABLE[6].0);
    let k = TABLE
        .windows(2)
        .position(|w| ratio <= w[1].0)
        .unwrap_or(TABLE.len() - 2);
    let ((x0, y0), (x1, y1)) = (TABLE[k], TABLE[k + 1]);
    let c_a = y0 + (y1 - y0) * (ratio - x0) / (x1 - x0);
    let added = 0.5 * c_a * rho * std::f64::consts::PI * (0.5 * b).powi(2);
    let mass = case.density_ratio * rho * b * h;
    std::f64::consts::TAU * ((mass + added) / (rho * g * b)).sqrt()
}

/// The heave of a [`FloatingBox`] by linear potential flow in its closed tank
/// ([`tank_heave`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankHeave {
    /// Natural heave period (s).
    pub period: f64,
    /// Added mass per unit length at that period (kg/m).
    pub added_mass: f64,
}

/// The lowest natural heave period of a [`FloatingBox`] at its Archimedes draft in its
/// closed tank by linear potential flow: `ω² (M + A(ω)) = ρ g B`, with the frequency-
/// dependent added mass `A(ω)` of the box in the tank by matched eigenfunction expansions
/// (30 modes a region; `cases/tank_heave.rs`). Unlike [`heave_period_estimate`] it counts
/// the frequency, the depth under the box and the tank's walls, which return the radiated
/// waves: the box's heave is a mode of box and tank together (for the 0.6 m tank of the
/// tests, 0.711 s at density ratio 0.5 against the estimate's 0.794 s; the tank's first
/// symmetric sloshing mode without the box has 0.63 s). `None` if no root is found below
/// four times `√(ρ g B / M)`.
pub fn tank_heave(case: &FloatingBox) -> Option<TankHeave> {
    let (b, h) = case.size;
    let mass = case.density_ratio * 1000.0 * b * h;
    let draft = case.density_ratio * h;
    let (omega, added_mass) =
        tank_heave::lowest_heave(0.5 * case.tank_width, case.depth, 0.5 * b, draft, mass, 30)?;
    Some(TankHeave {
        period: std::f64::consts::TAU / omega,
        added_mass,
    })
}

/// An ice block held in still warm water in an insulated tank (issue 6, "melting block"):
/// tank `0.08 m` wide with `0.04 m` of water, the block `0.02 m × 0.036 m` with its bottom
/// `0.02 m` below the surface (so its top `0.016 m` is dry), held fixed
/// (`Constraint::Fixed`, ρ = 917 kg/m³), water at `water_temperature`, the block at its
/// initial temperature and liquid fraction ([`MeltingSolid::ice`](floe_heat::MeltingSolid)
/// and [`SinglePhase::water`](floe_heat::SinglePhase) with their common enthalpy reference),
/// walls adiabatic, the default [`HeatParams`](floe_heat::HeatParams) (explicit, harmonic
/// conductivity mean).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeltingBlock {
    /// Particle spacing (m); the geometry is in multiples of 2 mm.
    pub dx: f64,
    /// Water temperature (°C).
    pub water_temperature: f64,
    /// Initial temperature of the block (°C).
    pub ice_temperature: f64,
    /// Initial liquid fraction of the block (used where the temperature is the melting
    /// point).
    pub ice_liquid_fraction: f64,
    /// Simulated time (s).
    pub t_end: f64,
}

/// Geometry of [`MeltingBlock`]: tank width, water depth, block lower and upper corners (m).
pub const MELTING_BLOCK: (f64, f64, [f64; 2], [f64; 2]) = (0.08, 0.04, [0.03, 0.02], [0.05, 0.056]);

/// One sample of a [`MeltingBlock`] run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeltSample {
    /// Time (s).
    pub t: f64,
    /// Particles converted so far.
    pub converted: usize,
    /// Melted mass (kg/m): converted plus `Σ m φ` of the block's particles (floe-heat).
    pub melted_mass: f64,
    /// `(E − E₀)/E₀` of the total enthalpy `Σ m e`.
    pub energy_error: f64,
    /// `(M − M₀)/M₀` of the total mass.
    pub mass_error: f64,
    /// Fluid plus block particles.
    pub particles: usize,
}

/// Result of [`melting_block`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeltingBlockRun {
    /// Mass of the block at the start (kg/m).
    pub block_mass: f64,
    /// Block particles at the start.
    pub block_particles: usize,
    /// One sample per step.
    pub samples: Vec<MeltSample>,
    /// Where each converted particle was when it joined the fluid.
    pub converted_at: Vec<Vector<2>>,
    /// Wall time (s).
    pub wall_seconds: f64,
}

struct MeltRecorder {
    mass0: f64,
    energy0: f64,
    samples: Vec<MeltSample>,
    converted_at: Vec<Vector<2>>,
}

/// Particles and total mass of the fluid and the structures.
fn particle_totals<K: Kernel<2>>(sim: &Simulation<K, 2>) -> (usize, f64) {
    let f = &sim.fluid().particles;
    (0..sim.n_structures())
        .filter_map(|i| sim.structure(i))
        .fold((f.len(), f.mass.iter().sum()), |(n, m), s| {
            (n + s.len(), m + s.masses().iter().sum::<f64>())
        })
}

impl<K: Kernel<2>> Observer<K, 2> for MeltRecorder {
    fn observe(
        &mut self,
        sim: &Simulation<K, 2>,
        report: &StepReport<2>,
    ) -> std::result::Result<(), String> {
        let (particles, mass) = particle_totals(sim);
        let energy = sim.thermal_energy().ok_or("heat is off")?;
        if report.converted > 0 {
            // Converted particles are appended to the fluid.
            let x = &sim.fluid().particles.position;
            self.converted_at
                .extend_from_slice(&x[x.len() - report.converted..]);
        }
        self.samples.push(MeltSample {
            t: report.time,
            converted: sim.converted().0,
            melted_mass: report.heat.ok_or("no heat report")?.melted_mass,
            energy_error: (energy - self.energy0) / self.energy0,
            mass_error: (mass - self.mass0) / self.mass0,
            particles,
        });
        Ok(())
    }
}

/// Runs the melting block (M4 kernel `h = 1.3 Δx` for fluid and heat, the artificial
/// viscosity of [`ArtificialViscosity::for_depth`]).
///
/// # Errors
/// Scene construction errors and any step error.
pub fn melting_block(case: &MeltingBlock) -> Result<MeltingBlockRun> {
    use floe_heat::{Heat, HeatParams, MeltingSolid, SinglePhase, ThermalMaterial};
    let start = std::time::Instant::now();
    let (width, depth, lo, hi) = MELTING_BLOCK;
    let dx = case.dx;
    let bad = |name: &'static str, value: f64| crate::Error::InvalidParameter {
        name,
        value,
        rule: "the melting-block scene could not be built from this value",
    };
    let in_block = |p: &Vector<2>| p[0] > lo[0] && p[0] < hi[0] && p[1] > lo[1] && p[1] < hi[1];
    let tank = water_tank(width, depth, hi[1] + 4.0 * dx, dx, true, in_block)?;
    let block = lattice::fill_box(lo.into(), hi.into(), dx).map_err(|_| bad("dx", dx))?;
    let n_block = block.len();
    let n_fluid = tank.fluid.particles.len();
    let (h2o, ice) = (SinglePhase::water(), MeltingSolid::ice());
    let g = tank.isph.params().gravity;
    let body = RigidBody::from_lattice(block, dx, 917.0, Constraint::Fixed, g)
        .map_err(structure_error(0))?;
    let heat =
        Heat::new(tank.kernel, HeatParams::default(), Periodicity::none()).map_err(|source| {
            crate::Error::Heat {
                step: 0,
                time: 0.0,
                module: crate::Module::Heat,
                source,
            }
        })?;
    let e_ice = ice.enthalpy(case.ice_temperature, case.ice_liquid_fraction);
    let e_water = h2o.enthalpy(case.water_temperature, 1.0);
    let mut sim = SimulationBuilder::new(tank.isph, tank.fluid)
        .wall(tank.walls)
        .thermal_structure(Box::new(body), Box::new(ice), vec![e_ice; n_block])
        .heat(heat, Box::new(h2o), vec![e_water; n_fluid])
        .build()?;
    let (_, mass0) = particle_totals(&sim);
    let block_mass = sim
        .structure(0)
        .map_or(0.0, |s| s.masses().iter().sum::<f64>());
    let mut rec = MeltRecorder {
        mass0,
        energy0: sim.thermal_energy().unwrap_or(f64::NAN),
        samples: Vec::new(),
        converted_at: Vec::new(),
    };
    sim.run(case.t_end, &mut [&mut rec])?;
    Ok(MeltingBlockRun {
        block_mass,
        block_particles: n_block,
        samples: rec.samples,
        converted_at: rec.converted_at,
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

/// The elastic gate of Antoci, Gallati & Sibilla (2007, "Numerical simulation of
/// fluid–structure interaction by SPH", Computers & Structures 85): a water column
/// `0.1 m` wide and `0.14 m` high held behind a rubber gate `0.079 m` long and `0.005 m`
/// thick, clamped at its top and free at its bottom, which the water pushes open; the
/// water then flows out over the floor. The gate's material is a parameter: the published
/// values disagree (`E` = 12 MPa with `ν` = 0.4 in the paper, 10 MPa / 0.49 and
/// 7.8 MPa / 0.47 in later studies); `ρ_s = 1100 kg/m³`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticGate {
    /// Particles across the gate's thickness (≥ 3).
    pub n_thick: usize,
    /// Young's modulus (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Simulated time (s).
    pub t_end: f64,
    /// Interface-force relaxation ([`SimulationBuilder::force_relaxation`]).
    pub relaxation: f64,
    /// The coupling iterations of each step ([`CouplingIterations`]: the most iterations,
    /// 1 for the explicit coupling; the tolerance; the interface update).
    pub coupling: CouplingIterations,
    /// The gate's numerical parameters (reference gradient, hourglass control, clamp
    /// model, damping); the case sets their gravity (`−9.81` m/s² vertically).
    pub solid: ElasticParams<2>,
    /// Closes the floor with a wall at this `x` (m, beyond the gate's `0.105` m) so that the
    /// released water stays in a basin and sloshes back onto the gate, for runs long after
    /// the gate has opened; the basin's walls (its end, the reservoir's left wall and the
    /// wall above the clamp) then rise to [`BASIN_WALLS`] times the column's height, and the
    /// basin is the fluid's domain (`FluidParams::domain`: a particle that leaves it ends the
    /// run with an error). `None`: the experiment's open floor, ending at `x = 0.5` m, off
    /// which the water falls, and walls `4 Δx` above the column.
    pub basin: Option<f64>,
}

/// The height of an [`ElasticGate`] basin's walls over the column's (0.14 m). With walls
/// `4 Δx` above the column (the open case's), the splash off the basin's end wall at 0.5 m
/// threw a particle over it at t ≈ 0.47 s, which then fell freely beyond the basin and set
/// the step: at 10 m/s by t = 1.49 s, `Δt` had fallen from 2e-4 s to 4e-5 s.
pub const BASIN_WALLS: f64 = 4.0;

/// One sample of an [`ElasticGate`] run: the displacement of the gate's free end (mean of
/// its lowest row of particles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GateSample {
    /// Time (s).
    pub t: f64,
    /// Horizontal displacement of the tip (m; positive: opening, downstream).
    pub dx: f64,
    /// Vertical displacement of the tip (m; positive: up).
    pub dy: f64,
    /// Coupling iterations of the step ([`StepReport::coupling_iterations`]).
    pub iterations: usize,
    /// Closest approaches between the water, the walls and the gate.
    pub gaps: Gaps,
}

/// Result of [`elastic_gate`].
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticGateRun {
    /// One sample per step, up to where the run got.
    pub samples: Vec<GateSample>,
    /// The error that stopped the run before `t_end`, if any.
    pub stopped: Option<String>,
    /// Fluid and gate particles.
    pub particles: (usize, usize),
    /// Wall time (s).
    pub wall_seconds: f64,
}

struct GateRecorder<'a> {
    tip: Vec<usize>,
    reference: Vector<2>,
    samples: Vec<GateSample>,
    gaps: GapProbe,
    on_sample: &'a mut GateCallback<'a>,
}

/// What [`elastic_gate_with`] hands each step's sample to, with the simulation after the step.
pub type GateCallback<'a> =
    dyn FnMut(&Simulation<CubicSpline<2>, 2>, &GateSample) -> std::result::Result<(), String> + 'a;

impl Observer<CubicSpline<2>, 2> for GateRecorder<'_> {
    fn observe(
        &mut self,
        sim: &Simulation<CubicSpline<2>, 2>,
        report: &StepReport<2>,
    ) -> std::result::Result<(), String> {
        let x = sim.structure(0).ok_or("no gate")?.positions();
        let tip =
            self.tip.iter().fold(Vector::<2>::zeros(), |s, &i| s + x[i]) / self.tip.len() as f64;
        let d = tip - self.reference;
        let sample = GateSample {
            t: report.time,
            dx: d[0],
            dy: d[1],
            iterations: report.coupling_iterations,
            gaps: self.gaps.measure(sim)?,
        };
        (self.on_sample)(sim, &sample)?;
        self.samples.push(sample);
        Ok(())
    }
}

/// Runs the elastic gate: the water on `[0, 0.1] × [0, 0.14]`, a wall at its left and a floor
/// from `x = −3Δx` to `0.5 m` (three layers; with [`ElasticGate::basin`], to a wall of three
/// layers at the basin's end), the gate at `x ∈ [0.1, 0.105]` from the floor up
/// to `0.079 m` and clamped above that over three spacings, a wall above the clamp; the gate
/// Saint-Venant–Kirchhoff with the case's [`ElasticParams`]
/// and gravity; the water of [`water_tank`]. A step error ends the run early: the samples so
/// far and the error are returned.
///
/// # Errors
/// Scene construction errors.
pub fn elastic_gate(case: &ElasticGate) -> Result<ElasticGateRun> {
    elastic_gate_with(case, None, &mut |_, _| Ok(()))
}

/// [`elastic_gate`], continued from `resume` (a [`Simulation::state`] taken from a run of the
/// same case, whatever its `t_end`) if given, handing each step's sample and the simulation
/// to `on_sample` as soon as the step is taken: for output written as the run goes and for
/// checkpoints, so that nothing is lost if a long run is stopped. The samples returned are
/// those of this call. An error from `on_sample` ends the run like a step error: it is
/// returned in [`ElasticGateRun::stopped`].
///
/// # Errors
/// Scene construction errors; [`Error::StateMismatch`](crate::Error::StateMismatch) if
/// `resume` is not a state of this scene.
pub fn elastic_gate_with<'a>(
    case: &ElasticGate,
    resume: Option<&SimulationState<2>>,
    on_sample: &'a mut GateCallback<'a>,
) -> Result<ElasticGateRun> {
    let start = std::time::Instant::now();
    let (width, height, gate_l, gate_t) = (0.1, 0.14, 0.079, 0.005);
    let bad = |name: &'static str, value: f64| crate::Error::InvalidParameter {
        name,
        value,
        rule: "the elastic-gate scene could not be built from this value",
    };
    if case.n_thick < 3 {
        return Err(bad("n_thick", case.n_thick as f64));
    }
    let dx = gate_t / case.n_thick as f64;
    let t = 3.0 * dx;
    let clamp_top = gate_l + t;
    // The walls' top: with a basin, high enough to hold its splash (a droplet over a wall
    // of the open case's height falls for ever beyond the basin's end and sets the step).
    let top = if case.basin.is_some() {
        BASIN_WALLS * height
    } else {
        height + 4.0 * dx
    };
    // The water and its left wall (the tank's right wall is replaced by the gate).
    let mut tank = water_tank(width, height, top, dx, false, |_| false)?;
    let left: Vec<Vector<2>> = tank
        .walls
        .position
        .iter()
        .copied()
        .filter(|p| p[0] < 0.0)
        .collect();
    let floor_end = match case.basin {
        Some(end) if end.is_finite() && end > width + gate_t + dx => end,
        Some(end) => return Err(bad("basin", end)),
        None => 0.5,
    };
    let wall_end = floor_end + if case.basin.is_some() { t } else { 0.0 };
    if case.basin.is_some() {
        // The basin is the fluid's domain: a particle that leaves it is an error.
        let mut params = tank.isph.params().clone();
        params.domain = Some((
            Vector::<2>::new(-t, -t),
            Vector::<2>::new(wall_end, 2.0 * top),
        ));
        tank.isph = tank_solver(tank.kernel, params).map_err(|_| bad("basin", floor_end))?;
    }
    let mut walls = lattice::fill_region(
        Vector::<2>::new(-t, -t),
        Vector::<2>::new(wall_end, top),
        dx,
        |p| {
            p[1] < 0.0
                || p[0] > floor_end
                || (p[0] > width && p[0] < width + gate_t && p[1] > clamp_top)
        },
    )
    .map_err(|_| bad("n_thick", dx))?;
    walls.extend(left);
    let gate = lattice::fill_box(
        Vector::<2>::new(width, 0.0),
        Vector::<2>::new(width + gate_t, clamp_top),
        dx,
    )
    .map_err(|_| bad("n_thick", dx))?;
    let model = SaintVenantKirchhoff::new(Material {
        youngs_modulus: case.youngs_modulus,
        poisson_ratio: case.poisson_ratio,
        density: 1100.0,
    })
    .map_err(structure_error(0))?;
    let params = ElasticParams {
        gravity: ElasticParams::<2>::with_gravity().gravity,
        ..case.solid
    };
    let mut body = ElasticBody::from_lattice(gate, dx, model, tank.kernel, params)
        .map_err(structure_error(0))?;
    body.clamp(|x| x[1] > gate_l).map_err(structure_error(0))?;
    let reference = body.reference_positions().to_vec();
    let lowest = reference.iter().map(|x| x[1]).fold(f64::INFINITY, f64::min);
    let tip: Vec<usize> = (0..reference.len())
        .filter(|&i| reference[i][1] < lowest + 0.5 * dx)
        .collect();
    let tip_reference = tip
        .iter()
        .fold(Vector::<2>::zeros(), |s, &i| s + reference[i])
        / tip.len() as f64;
    let n_gate = reference.len();
    let n_fluid = tank.fluid.particles.len();
    let mut sim = SimulationBuilder::new(tank.isph, tank.fluid)
        .wall(ParticleSet::from_lattice(walls, dx, 1000.0).map_err(|_| bad("n_thick", dx))?)
        .structure(Box::new(body))
        .force_relaxation(case.relaxation)
        .coupling_iterations(case.coupling)
        .build()?;
    if let Some(state) = resume {
        sim.restore(state)?;
    }
    let mut rec = GateRecorder {
        tip,
        reference: tip_reference,
        samples: Vec::new(),
        gaps: GapProbe::new(dx)?,
        on_sample,
    };
    let stopped = sim
        .run(case.t_end, &mut [&mut rec])
        .err()
        .map(|e| e.to_string());
    Ok(ElasticGateRun {
        samples: rec.samples,
        stopped,
        particles: (n_fluid, n_gate),
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}
