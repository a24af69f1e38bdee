//! Validation cases of the coupling, shared by tests (and, later, examples and the
//! validation study).

use crate::{Observer, Result, Simulation, SimulationBuilder, StepReport};
use floe_elastic::{Constraint, RigidBody};
use floe_isph::{ArtificialViscosity, ConjugateGradient, Fluid, FluidParams, Isph};
use floe_kernel::{CubicSpline, Kernel, ParticleSet, Periodicity, Vector, lattice};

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
    /// Vertical interface force on the box over its weight.
    pub force_over_weight: f64,
    /// Largest fluid speed (m/s).
    pub max_speed: f64,
    /// Largest speed of a box particle (m/s).
    pub box_speed: f64,
    /// `|Σ F_solids + Σ F_fluid|` over `Σ |F|` of the pair sums, this step.
    pub newton_residual: f64,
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

struct Recorder {
    dx: f64,
    centre_x: f64,
    half_width: f64,
    weight: f64,
    samples: Vec<BoxSample>,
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
        let scale: f64 = sim
            .structure_forces(0)
            .ok_or("no box")?
            .iter()
            .chain(sim.fluid_interface_forces())
            .map(|f| f.norm())
            .sum();
        let residual = (report.force_on_structures + report.force_on_fluid).norm();
        self.samples.push(BoxSample {
            t: report.time,
            draft: level - bottom,
            bottom,
            force_over_weight: report.force_on_structures[1] / self.weight,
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
        });
        Ok(())
    }
}

/// Runs the floating box: a tank `tank_width` wide with `depth` of water (three wall
/// layers), the box centred, released at rest at `initial_draft`, water at rest with the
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
    let water = lattice::fill_region(
        Vector::<2>::zeros(),
        Vector::<2>::new(case.tank_width, case.depth),
        dx,
        |p| !in_box(p),
    )
    .map_err(|_| bad("n_depth", case.n_depth as f64))?;
    let t = 3.0 * dx;
    let walls = lattice::fill_region(
        Vector::<2>::new(-t, -t),
        Vector::<2>::new(case.tank_width + t, case.depth + bh + 4.0 * dx),
        dx,
        |p| p[0] < 0.0 || p[0] > case.tank_width || p[1] < 0.0,
    )
    .map_err(|_| bad("tank_width", case.tank_width))?;
    let box_points = lattice::fill_box(
        Vector::<2>::new(cx - 0.5 * bw, bottom),
        Vector::<2>::new(cx + 0.5 * bw, bottom + bh),
        dx,
    )
    .map_err(|_| bad("size", bw))?;
    let n_box = box_points.len();
    let mut params = FluidParams::<2>::water();
    params.artificial_viscosity = Some(ArtificialViscosity::for_depth(9.81, case.depth));
    let g = params.gravity;
    let fluid_err = |source| crate::Error::Fluid {
        step: 0,
        time: 0.0,
        module: crate::Module::Fluid,
        source,
    };
    let kernel = CubicSpline::<2>::new(1.3 * dx).map_err(|_| bad("n_depth", dx))?;
    let isph = Isph::new(
        kernel,
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
    .map_err(fluid_err)?;
    let fluid =
        Fluid::new(ParticleSet::from_lattice(water, dx, rho).map_err(|_| bad("n_depth", dx))?)
            .map_err(fluid_err)?;
    let n_fluid = fluid.particles.len();
    let constraint = if case.free {
        Constraint::Free
    } else {
        Constraint::HeaveOnly
    };
    let density = case.density_ratio * rho;
    let body =
        RigidBody::from_lattice(box_points, dx, density, constraint, g).map_err(|source| {
            crate::Error::Structure {
                step: 0,
                time: 0.0,
                module: crate::Module::Structure(0),
                source,
            }
        })?;
    let weight = body.mass() * g.norm();
    let mut sim = SimulationBuilder::new(isph, fluid)
        .wall(ParticleSet::from_lattice(walls, dx, rho).map_err(|_| bad("n_depth", dx))?)
        .structure(Box::new(body))
        .force_relaxation(case.relaxation)
        .build()?;
    let mut rec = Recorder {
        dx,
        centre_x: cx,
        half_width: 0.5 * bw,
        weight,
        samples: Vec::new(),
    };
    sim.run(case.t_end, &mut [&mut rec])?;
    Ok(FloatingBoxRun {
        archimedes: case.density_ratio * bh,
        samples: rec.samples,
        particles: (n_fluid, n_box),
        wall_seconds: start.elapsed().as_secs_f64(),
    })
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
}

/// Span, thickness, water depth and clamp length (m) of [`HydrostaticPlate`].
const PLATE: (f64, f64, f64) = (1.0, 0.05, 2.0);

impl HydrostaticPlate {
    /// The plate-theory mid-span deflection `−q L⁴/(384 D)` of a plate clamped at both ends
    /// under the uniform load `q = g (ρ_f H + ρ_s t)` (m): −7.06·10⁻⁵ m for the paper's
    /// values (plane strain: `D = E t³/(12 (1 − ν²))`).
    pub fn theory() -> f64 {
        let (l, t, depth) = PLATE;
        let (e, nu, rho_s, rho_f, g) = (67.5e9, 0.3, 2700.0, 1000.0, 9.81);
        let d = e * t.powi(3) / (12.0 * (1.0 - nu * nu));
        let q = g * (rho_f * depth + rho_s * t);
        -q * l.powi(4) / (384.0 * d)
    }
}

/// One sample of a [`HydrostaticPlate`] run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateSample {
    /// Time (s).
    pub t: f64,
    /// Mid-span deflection (m): mean vertical displacement of the plate's particles within
    /// half a spacing of `x = L/2`.
    pub deflection: f64,
    /// Vertical interface force on the plate over the column's weight `ρ_f g H L`.
    pub force_over_weight: f64,
    /// Solid sub-steps in the step.
    pub substeps: usize,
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
    /// Mean deflection over the samples with `t ∈ [t0, t1]` (m); NaN if there are none.
    pub fn mean_deflection(&self, t0: f64, t1: f64) -> f64 {
        let (s, n) = self
            .samples
            .iter()
            .filter(|s| s.t >= t0 && s.t <= t1)
            .fold((0.0, 0usize), |(s, n), p| (s + p.deflection, n + 1));
        s / n as f64
    }
}

struct PlateRecorder {
    mid: Vec<usize>,
    reference: Vec<Vector<2>>,
    weight: f64,
    samples: Vec<PlateSample>,
}

impl<K: Kernel<2>> Observer<K, 2> for PlateRecorder {
    fn observe(
        &mut self,
        sim: &Simulation<K, 2>,
        report: &StepReport<2>,
    ) -> std::result::Result<(), String> {
        let x = sim.structure(0).ok_or("no plate")?.positions();
        let deflection = self
            .mid
            .iter()
            .map(|&i| x[i][1] - self.reference[i][1])
            .sum::<f64>()
            / self.mid.len() as f64;
        self.samples.push(PlateSample {
            t: report.time,
            deflection,
            force_over_weight: report.force_on_structures[1] / self.weight,
            substeps: report.max_substeps,
        });
        Ok(())
    }
}

/// Runs the hydrostatic plate: the plate's particles at `x < 0` and `x > L` (three spacings
/// each side, under the tank's side walls) are clamped; side walls of three layers; the plate
/// is the tank's floor. Saint-Venant–Kirchhoff plate with the default [`ElasticParams`]
/// (hourglass control, Kelvin–Voigt damping) and gravity; water at rest (pressure 0) with the
/// artificial viscosity of [`ArtificialViscosity::for_depth`]; M4 kernel `h = 1.3 Δx`.
///
/// # Errors
/// Scene construction errors and any step error.
pub fn hydrostatic_plate(case: &HydrostaticPlate) -> Result<HydrostaticPlateRun> {
    use floe_elastic::{ElasticBody, ElasticParams, Material, SaintVenantKirchhoff};
    let start = std::time::Instant::now();
    let (l, thick, depth) = PLATE;
    let bad = |name: &'static str, value: f64| crate::Error::InvalidParameter {
        name,
        value,
        rule: "the hydrostatic-plate scene could not be built from this value",
    };
    if case.n_thick < 3 {
        return Err(bad("n_thick", case.n_thick as f64));
    }
    let dx = thick / case.n_thick as f64;
    let rho = 1000.0;
    let clamp = 3.0 * dx;
    let water = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(l, depth), dx)
        .map_err(|_| bad("n_thick", case.n_thick as f64))?;
    let walls = lattice::fill_region(
        Vector::<2>::new(-clamp, 0.0),
        Vector::<2>::new(l + clamp, depth + 4.0 * dx),
        dx,
        |p| p[0] < 0.0 || p[0] > l,
    )
    .map_err(|_| bad("n_thick", case.n_thick as f64))?;
    let plate = lattice::fill_box(
        Vector::<2>::new(-clamp, -thick),
        Vector::<2>::new(l + clamp, 0.0),
        dx,
    )
    .map_err(|_| bad("n_thick", case.n_thick as f64))?;
    let structure_err = |source| crate::Error::Structure {
        step: 0,
        time: 0.0,
        module: crate::Module::Structure(0),
        source,
    };
    let fluid_err = |source| crate::Error::Fluid {
        step: 0,
        time: 0.0,
        module: crate::Module::Fluid,
        source,
    };
    let kernel = CubicSpline::<2>::new(1.3 * dx).map_err(|_| bad("n_thick", dx))?;
    let model = SaintVenantKirchhoff::new(Material {
        youngs_modulus: 67.5e9,
        poisson_ratio: 0.3,
        density: 2700.0,
    })
    .map_err(structure_err)?;
    let mut body =
        ElasticBody::from_lattice(plate, dx, model, kernel, ElasticParams::with_gravity())
            .map_err(structure_err)?;
    body.clamp(|x| x[0] < 0.0 || x[0] > l);
    let reference = body.reference_positions().to_vec();
    let mid: Vec<usize> = (0..reference.len())
        .filter(|&i| (reference[i][0] - 0.5 * l).abs() <= 0.5 * dx + 1e-12)
        .collect();
    let n_plate = reference.len();
    let mut params = FluidParams::<2>::water();
    params.artificial_viscosity = Some(ArtificialViscosity::for_depth(9.81, depth));
    let isph = Isph::new(
        kernel,
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
    .map_err(fluid_err)?;
    let fluid =
        Fluid::new(ParticleSet::from_lattice(water, dx, rho).map_err(|_| bad("n_thick", dx))?)
            .map_err(fluid_err)?;
    let n_fluid = fluid.particles.len();
    let mut sim = SimulationBuilder::new(isph, fluid)
        .wall(ParticleSet::from_lattice(walls, dx, rho).map_err(|_| bad("n_thick", dx))?)
        .structure(Box::new(body))
        .force_relaxation(case.relaxation)
        .build()?;
    let mut rec = PlateRecorder {
        mid,
        reference,
        weight: rho * 9.81 * depth * l,
        samples: Vec::new(),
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
/// crossings of the box's bottom through its equilibrium height `equilibrium` (linearly
/// interpolated between samples), over the first two periods (five crossings) or as many as
/// there are; `None` with fewer than three crossings.
pub fn heave_period(samples: &[BoxSample], equilibrium: f64) -> Option<f64> {
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        let (a, b) = (w[0].bottom - equilibrium, w[1].bottom - equilibrium);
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
