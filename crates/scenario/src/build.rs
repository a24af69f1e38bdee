//! From a [`Scene`] to a running [`Simulation`]: particles of the tank, beach, paddle,
//! water and plates on one lattice, overlaps resolved and checked, hydrostatic initial
//! pressure, the fluid's and solids' parameters.

use crate::geometry::{
    Beach, FloatingPlate, Paddle, Tank, check_gap, fill_box, hydrostatic_pressure, remove_inside,
};
use crate::motion::{PaperPiston, RampedSinusoid, TimeSeries};
use crate::scene::{PistonMotion, PlateConstraint, PlateModel, Scene};
use crate::{Error, Result};
use floe_coupling::{Mooring, Simulation, SimulationBuilder};
use floe_elastic::{
    Constraint, ElasticBody, ElasticParams, Material, Motion, RigidBody, SaintVenantKirchhoff,
    Structure,
};
use floe_heat::{Heat, HeatParams, MeltingSolid, SinglePhase, ThermalMaterial};
use floe_isph::{ArtificialViscosity, ConjugateGradient, Fluid, FluidParams, Isph, PpeSource};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, Vector};
use std::path::Path;

/// The kernel of the built scenes (the paper's cubic spline, PHYSICS.md §1).
pub type SceneKernel = CubicSpline<2>;

/// The simulation a scene builds.
pub type SceneSimulation = Simulation<SceneKernel, 2>;

/// A plate of a built scene (structure `i` of the simulation is the scene's `plate[i]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Its model.
    pub model: PlateModel,
    /// Particle positions at `t = 0` (m).
    pub initial: Vec<Vector<2>>,
}

/// Where everything of a built scene is, for probes and output.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Particle spacing (m).
    pub dx: f64,
    /// Smoothing length (m).
    pub h: f64,
    /// Still-water depth (m).
    pub depth: f64,
    /// Water density (kg/m³).
    pub rho0: f64,
    /// `|g|` (m/s²).
    pub gravity: f64,
    /// Names of the wall sets, in the simulation's order (`tank`, `beach`, `paddle`).
    pub walls: Vec<&'static str>,
    /// The wall set of the piston paddle, if any.
    pub paddle: Option<usize>,
    /// The plates, in the simulation's structure order.
    pub bodies: Vec<Body>,
    /// Initial temperature of the water (°C).
    pub water_temperature: f64,
    /// Initial temperature of each plate (°C).
    pub body_temperature: Vec<f64>,
    /// Water particles removed where plates are.
    pub removed_fluid: usize,
}

/// A built scene: the simulation at `t = 0` and its layout.
pub struct Built {
    /// The simulation.
    pub simulation: SceneSimulation,
    /// Where everything is.
    pub layout: Layout,
}

impl Scene {
    /// Builds the scene's particles and its [`Simulation`] at `t = 0`:
    ///
    /// 1. tank walls ([`Tank`], no left wall when a piston closes the tank), the beach band
    ///    ([`Beach`]), the paddle ([`Paddle`], face at `x = 0` at `t = 0`), a moving wall
    ///    set driven by its motion (`SimulationBuilder::moving_wall`);
    /// 2. water on the same lattice in `[0, length] × [0, depth]` above the beach; the water
    ///    whose particle centres fall inside a plate is removed;
    /// 3. plates at their hydrostatic draft ([`FloatingPlate`]) on their own lattice, elastic
    ///    (Saint-Venant–Kirchhoff) or rigid;
    /// 4. checks: water and plates at least `Δx/2` from each other and from the walls,
    ///    water and walls at least `Δx` apart (one lattice);
    /// 5. hydrostatic pressure `ρ₀ g (d − y)` in the water; the fluid with artificial
    ///    viscosity `α` and velocity scale `√(g d)` if asked, the PPE source blended with the
    ///    density-invariant one by `water.density_blend` (`PpeSource::Blend`) if it is
    ///    positive, shifting unless `water.shifting` is off, its domain the tank grown by two
    ///    layers (up to twice its height), `Δt ≤ max_dt`;
    /// 6. with `[heat]`: conduction over water and plates (`floe_heat::Heat`, default
    ///    parameters, the fluid's kernel; walls adiabatic), water `SinglePhase::water` at
    ///    its temperature, plates `MeltingSolid::ice` at theirs; melted ice joins the water.
    ///
    /// # Errors
    /// [`Scene::validate`]'s errors; [`Error::Overlap`]; errors of the fluid, the solids,
    /// the CSV motion file and the simulation builder.
    pub fn build(&self) -> Result<Built> {
        self.validate()?;
        let dx = self.resolution.dx;
        let h = self.resolution.h_over_dx * dx;
        let (tank, water) = (&self.tank, &self.water);
        let layers = tank.wall_layers;
        let rho0 = water.density;
        let mut params = FluidParams::<2>::water();
        let g = params.gravity.norm();
        params.rest_density = rho0;
        params.viscosity = water.viscosity;
        params.time_step.max = self.time.max_dt;
        if water.artificial_viscosity > 0.0 {
            params.artificial_viscosity = Some(ArtificialViscosity {
                alpha: water.artificial_viscosity,
                ..ArtificialViscosity::for_depth(g, water.depth)
            });
        }
        params.source = PpeSource::with_density_weight(water.density_blend);
        if !water.shifting {
            params.shifting = None;
        }
        let margin = (layers + 2) as f64 * dx;
        params.domain = Some((
            Vector::<2>::new(-margin, -margin),
            Vector::<2>::new(tank.length + margin, 2.0 * tank.height),
        ));

        // 1. Walls.
        let mut wall_sets: Vec<(&'static str, Vec<Vector<2>>)> = vec![(
            "tank",
            Tank {
                length: tank.length,
                height: tank.height,
                layers,
                left_wall: self.piston.is_none(),
            }
            .walls(dx)?,
        )];
        let beach = self.beach.map(|b| Beach {
            toe: b.toe,
            angle_deg: b.angle_deg,
            layers,
        });
        if let Some(b) = &beach {
            wall_sets.push(("beach", b.walls(dx, tank.length, tank.height)?));
        }

        // 2. Water, 3. plates.
        let mut fluid_points = fill_box(
            Vector::<2>::zeros(),
            Vector::<2>::new(tank.length, water.depth),
            dx,
        )?;
        if let Some(b) = &beach {
            fluid_points.retain(|p| b.is_above(p));
        }
        let mut plates = Vec::with_capacity(self.plate.len());
        let mut removed = 0;
        for p in &self.plate {
            let plate = FloatingPlate {
                centre: p.centre,
                length: p.length,
                thickness: p.thickness,
                density: p.density,
            };
            let (lo, hi) = plate.region(water.depth, rho0);
            removed += remove_inside(&mut fluid_points, |x| {
                (0..2).all(|k| x[k] >= lo[k] && x[k] <= hi[k])
            });
            plates.push(plate.particles(dx, water.depth, rho0)?);
        }

        // 4. Checks.
        let slack = 1.0 - 1e-9;
        for (name, w) in &wall_sets {
            check_gap("water", &fluid_points, name, w, dx * slack)?;
        }
        for (i, pts) in plates.iter().enumerate() {
            let name = format!("plate[{i}]");
            check_gap("water", &fluid_points, &name, pts, 0.5 * dx * slack)?;
            for (wname, w) in &wall_sets {
                check_gap(&name, pts, wname, w, 0.5 * dx * slack)?;
            }
            for (j, other) in plates.iter().enumerate().skip(i + 1) {
                check_gap(&name, pts, &format!("plate[{j}]"), other, 0.5 * dx * slack)?;
            }
        }

        // 5. Fluid, solver and bodies.
        let kernel = CubicSpline::<2>::new(h)?;
        let pressure = hydrostatic_pressure(&fluid_points, water.depth, rho0, g);
        let mut fluid = Fluid::new(ParticleSet::from_lattice(fluid_points, dx, rho0)?)?;
        fluid.pressure = pressure;
        let isph = Isph::new(
            kernel,
            params.clone(),
            Periodicity::none(),
            Box::new(ConjugateGradient::default()),
        )?;
        let mut builder = SimulationBuilder::new(isph, fluid)
            .max_dt(self.time.max_dt)
            .force_relaxation(self.coupling.relaxation)
            .coupling_iterations(self.coupling.iterations());
        let mut walls = Vec::new();
        for (name, w) in wall_sets {
            if !w.is_empty() {
                builder = builder.wall(ParticleSet::from_lattice(w, dx, rho0)?);
                walls.push(name);
            }
        }
        let mut paddle_set = None;
        if let Some(p) = &self.piston {
            let motion: Box<dyn Motion<2>> = match p.motion {
                PistonMotion::Paper => Box::new(PaperPiston {
                    stroke: p.stroke,
                    period: p.period,
                }),
                PistonMotion::Ramped => Box::new(RampedSinusoid {
                    amplitude: p.stroke,
                    period: p.period,
                    ramp_periods: p.ramp_periods,
                }),
                PistonMotion::Csv => Box::new(TimeSeries::from_csv(Path::new(&p.file))?),
            };
            let paddle = Paddle {
                face: 0.0,
                height: p.height.unwrap_or(tank.height),
                layers,
            };
            let points = ParticleSet::from_lattice(paddle.particles(dx)?, dx, rho0)?;
            builder = builder.moving_wall(points, motion);
            paddle_set = Some(walls.len());
            walls.push("paddle");
        }
        let mut bodies = Vec::new();
        let mut body_temperature = Vec::new();
        let ice = MeltingSolid::ice();
        if self.heat.is_some() {
            let water_law = SinglePhase::water();
            let e = water_law.enthalpy(water.temperature, 1.0);
            let n = builder.modules().fluid_particles;
            let solver = Heat::new(
                CubicSpline::<2>::new(h)?,
                HeatParams::default(),
                Periodicity::none(),
            )?;
            builder = builder.heat(solver, Box::new(water_law), vec![e; n]);
        }
        for (spec, pts) in self.plate.iter().zip(plates) {
            let initial = pts.clone();
            let body: Box<dyn Structure<2>> = match spec.model {
                PlateModel::Elastic => {
                    let material =
                        Material::new(spec.youngs_modulus, spec.poisson_ratio, spec.density)?;
                    Box::new(ElasticBody::from_lattice(
                        pts,
                        dx,
                        SaintVenantKirchhoff::new(material)?,
                        CubicSpline::<2>::new(h)?,
                        ElasticParams::with_gravity(),
                    )?)
                }
                PlateModel::Rigid => {
                    let constraint = match spec.constraint {
                        PlateConstraint::Free => Constraint::Free,
                        PlateConstraint::Heave => Constraint::HeaveOnly,
                        PlateConstraint::Fixed => Constraint::Fixed,
                    };
                    Box::new(RigidBody::from_lattice(
                        pts,
                        dx,
                        spec.density,
                        constraint,
                        params.gravity,
                    )?)
                }
            };
            let mass: f64 = body.masses().iter().sum();
            builder = if self.heat.is_some() {
                let e = ice.enthalpy(spec.temperature, 0.0);
                builder.thermal_structure(body, Box::new(ice.clone()), vec![e; initial.len()])
            } else {
                builder.structure(body)
            };
            if let Some(period) = spec.mooring_period {
                let zeta = spec.mooring_damping_ratio.unwrap_or(1.0);
                builder = builder.moor(bodies.len(), Mooring::with_period(mass, period, zeta)?);
            }
            bodies.push(Body {
                model: spec.model,
                initial,
            });
            body_temperature.push(spec.temperature);
        }
        let simulation = builder.build()?;
        if simulation.fluid().particles.is_empty() {
            return Err(Error::invalid(
                "water.depth",
                water.depth,
                "the scene holds no water particle",
            ));
        }
        Ok(Built {
            simulation,
            layout: Layout {
                dx,
                h,
                depth: water.depth,
                rho0,
                gravity: g,
                walls,
                paddle: paddle_set,
                bodies,
                water_temperature: water.temperature,
                body_temperature,
                removed_fluid: removed,
            },
        })
    }
}
