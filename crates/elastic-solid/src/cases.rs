//! Validation cases of the solids, shared by the crate's tests, the examples and the study
//! `docs/validation/elastic.md`: each builds its scene, runs it and reports its measured
//! figures with its resolution and wall time.
//!
//! The plate is the clamped cantilever of Gray, Monaghan & Swift (2001, "SPH elastic
//! dynamics", CMAME 190): `L = 0.2 m` free length, `H = 0.02 m` thick, clamped over
//! `0.06 m`, `E = 2 MPa`, `ν = 0.3975`, `ρ = 1000 kg/m³`, started with the transverse
//! velocity of its first bending mode, `v_y(x) = V_f c₀ f(x)/f(L)`, `c₀ = √(K/ρ)`.

use crate::{ConstitutiveModel, ElasticBody, ElasticParams, Material, Result, Structure, Support};
use floe_kernel::{CellGrid, CubicSpline, Kernel, NeighbourList, Periodicity, Vector, lattice};
use std::time::Instant;

/// Free length of the plate (m).
pub const PLATE_LENGTH: f64 = 0.2;
/// Thickness of the plate (m).
pub const PLATE_THICKNESS: f64 = 0.02;
/// Depth of the clamped root (m).
pub const CLAMP_DEPTH: f64 = 0.06;
/// `k L` of the first bending mode of a cantilever (root of `1 + cos kL cosh kL = 0`).
pub const FIRST_MODE_KL: f64 = 1.875_104_068_711_961;
/// Smoothing length over particle spacing used by the cases.
pub const H_OVER_DX: f64 = 1.3;

/// The plate's material: `E = 2e6 Pa`, `ν = 0.3975`, `ρ = 1000 kg/m³`.
pub fn plate_material() -> Material {
    Material {
        youngs_modulus: 2e6,
        poisson_ratio: 0.3975,
        density: 1000.0,
    }
}

/// Angular frequency of the first bending mode of a plane-strain plate of thickness `h_t`
/// and free length `l`: `ω² = E H² k⁴ / (12 ρ (1 − ν²))` (Gray, Monaghan & Swift 2001).
pub fn plate_omega(material: &Material, l: f64, h_t: f64) -> f64 {
    let k = FIRST_MODE_KL / l;
    (material.plate_modulus() * h_t * h_t * k.powi(4) / (12.0 * material.density)).sqrt()
}

/// The first cantilever mode shape normalised to 1 at the tip, `f(x)/f(L)`, with
/// `f(x) = (cos kL + cosh kL)(cosh kx − cos kx) + (sin kL − sinh kL)(sinh kx − sin kx)`.
pub fn first_mode(x: f64, l: f64) -> f64 {
    let kl = FIRST_MODE_KL;
    let k = kl / l;
    let f = |x: f64| {
        (kl.cos() + kl.cosh()) * ((k * x).cosh() - (k * x).cos())
            + (kl.sin() - kl.sinh()) * ((k * x).sinh() - (k * x).sin())
    };
    f(x) / f(l)
}

/// A clamped plate on a lattice of `n_across` particles through the thickness: particles at
/// `x < 0` are clamped; returns the body and the spacing.
///
/// # Errors
/// Invalid sizes or parameters.
pub fn clamped_plate<M: ConstitutiveModel<2>>(
    n_across: usize,
    length: f64,
    thickness: f64,
    model: M,
    params: ElasticParams<2>,
) -> Result<(ElasticBody<CubicSpline<2>, M, 2>, f64)> {
    let dx = thickness / n_across as f64;
    let points = lattice::fill_box(
        Vector::<2>::new(-CLAMP_DEPTH, 0.0),
        Vector::<2>::new(length, thickness),
        dx,
    )?;
    let kernel = CubicSpline::<2>::new(H_OVER_DX * dx)?;
    let mut body = ElasticBody::from_lattice(points, dx, model, kernel, params)?;
    body.clamp(|x| x[0] < 0.0)?;
    Ok((body, dx))
}

/// Indices of the particles of the plate's free end (reference `x > L − Δx`).
fn tip_particles<K: Kernel<2>, M: ConstitutiveModel<2>>(
    body: &ElasticBody<K, M, 2>,
    length: f64,
    dx: f64,
) -> Vec<usize> {
    (0..body.len())
        .filter(|&i| body.reference_positions()[i][0] > length - dx)
        .collect()
}

/// Mean position of `which`.
fn mean_position(x: &[Vector<2>], which: &[usize]) -> Vector<2> {
    which.iter().fold(Vector::<2>::zeros(), |s, &i| s + x[i]) / which.len() as f64
}

/// Smallest distance between any two particles (all pairs closer than `radius`; `radius`
/// if none is).
///
/// # Errors
/// Neighbour search errors (a non-finite position).
pub fn min_distance(x: &[Vector<2>], radius: f64) -> Result<f64> {
    let mut grid = CellGrid::new(radius, Periodicity::none())?;
    grid.build(x)?;
    let mut list = NeighbourList::new();
    grid.neighbours_within(&mut list);
    let mut d = radius;
    for (i, xi) in x.iter().enumerate() {
        for &j in list.neighbours(i) {
            d = d.min((xi - x[j as usize]).norm());
        }
    }
    Ok(d)
}

/// Size and cost of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// Particles.
    pub particles: usize,
    /// Sub-steps taken.
    pub substeps: u64,
    /// Wall time of the time loop (s).
    pub wall_seconds: f64,
}

/// One sample of a plate run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateSample {
    /// Time (s).
    pub t: f64,
    /// Mean position of the tip particles (m).
    pub tip: Vector<2>,
    /// Kinetic energy (J/m).
    pub kinetic: f64,
    /// Strain energy (J/m).
    pub strain: f64,
    /// Hourglass-control energy (J/m).
    pub hourglass: f64,
}

impl PlateSample {
    /// Kinetic + strain + hourglass energy, the conserved total without damping (J/m).
    pub fn total_energy(&self) -> f64 {
        self.kinetic + self.strain + self.hourglass
    }
}

/// Result of [`oscillating_plate`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlateRun {
    /// Particles through the thickness.
    pub n_across: usize,
    /// Particle spacing (m).
    pub dx: f64,
    /// `V_f`.
    pub vf: f64,
    /// Period from the beam formula (s).
    pub theory_period: f64,
    /// Period measured from the tip's zero crossings (s; NaN with fewer than two).
    pub period: f64,
    /// Largest tip deflection `|y_tip − y_tip(0)|` (m).
    pub max_deflection: f64,
    /// Largest relative deviation of the total energy from its initial value.
    pub energy_drift: f64,
    /// Total energy at the end over the initial one.
    pub energy_ratio: f64,
    /// Smallest particle distance seen at the samples, over `Δx`.
    pub min_distance: f64,
    /// Smallest `det F` over all particles at the samples.
    pub min_det_f: f64,
    /// Samples, every `T/sample_per_period`.
    pub samples: Vec<PlateSample>,
    /// Size and cost.
    pub cost: Cost,
}

/// Runs the Gray, Monaghan & Swift (2001) oscillating plate for `periods` theoretical
/// periods with `n_across` particles through the thickness, initial velocity amplitude `vf`,
/// the constitutive `model` and `params`; samples `samples_per_period` times per period (the
/// solid's own sub-steps in between, as under a fluid step of that length).
///
/// # Errors
/// Any error of the body (an inverted element names its particle).
pub fn oscillating_plate<M: ConstitutiveModel<2>>(
    n_across: usize,
    vf: f64,
    model: M,
    params: ElasticParams<2>,
    periods: f64,
    samples_per_period: usize,
) -> Result<PlateRun> {
    let material = *model.material();
    let (mut body, dx) = clamped_plate(n_across, PLATE_LENGTH, PLATE_THICKNESS, model, params)?;
    let c0 = (material.bulk_modulus() / material.density).sqrt();
    let theory_period =
        std::f64::consts::TAU / plate_omega(&material, PLATE_LENGTH, PLATE_THICKNESS);
    for i in 0..body.len() {
        if body.supports()[i] == Support::Free {
            let x = body.reference_positions()[i][0];
            body.velocities_mut()[i][1] = vf * c0 * first_mode(x, PLATE_LENGTH);
        }
    }
    body.update_stress()?;
    let tip = tip_particles(&body, PLATE_LENGTH, dx);
    let y0 = mean_position(body.positions(), &tip)[1];
    let sample = |body: &ElasticBody<CubicSpline<2>, M, 2>| PlateSample {
        t: body.time(),
        tip: mean_position(body.positions(), &tip),
        kinetic: body.kinetic_energy(),
        strain: body.strain_energy(),
        hourglass: body.hourglass_energy(),
    };
    let mut samples = vec![sample(&body)];
    let e0 = samples[0].total_energy();
    let dt = theory_period / samples_per_period as f64;
    let n_samples = (periods * samples_per_period as f64).round() as usize;
    let (mut min_d, mut min_det) = (f64::INFINITY, f64::INFINITY);
    let start = Instant::now();
    for _ in 0..n_samples {
        body.advance(dt)?;
        samples.push(sample(&body));
        min_d = min_d.min(min_distance(body.positions(), dx)?);
        min_det = body
            .deformation_gradients()
            .iter()
            .map(|f| f.determinant())
            .fold(min_det, f64::min);
    }
    let wall_seconds = start.elapsed().as_secs_f64();

    // Zero crossings of the tip deflection (after t = 0), linearly interpolated.
    let mut crossings = Vec::new();
    for w in samples.windows(2).skip(1) {
        let (a, b) = (w[0].tip[1] - y0, w[1].tip[1] - y0);
        if (a < 0.0) != (b < 0.0) {
            crossings.push(w[0].t + (w[1].t - w[0].t) * a / (a - b));
        }
    }
    let period = if crossings.len() >= 2 {
        2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
    } else {
        f64::NAN
    };
    let energy_drift = samples
        .iter()
        .map(|s| (s.total_energy() / e0 - 1.0).abs())
        .fold(0.0, f64::max);
    let last = samples[samples.len() - 1];
    Ok(PlateRun {
        n_across,
        dx,
        vf,
        theory_period,
        period,
        max_deflection: samples
            .iter()
            .map(|s| (s.tip[1] - y0).abs())
            .fold(0.0, f64::max),
        energy_drift,
        energy_ratio: last.total_energy() / e0,
        min_distance: min_d / dx,
        min_det_f: min_det,
        samples,
        cost: Cost {
            particles: body.len(),
            substeps: body.substeps(),
            wall_seconds,
        },
    })
}

/// One sample of a sag run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagSample {
    /// Time (s).
    pub t: f64,
    /// Tip deflection (m, positive downwards), mean of the tip particles.
    pub deflection: f64,
    /// Kinetic energy (J/m).
    pub kinetic: f64,
    /// Strain energy (J/m).
    pub strain: f64,
    /// Hourglass-control energy (J/m).
    pub hourglass: f64,
    /// Gravitational potential energy relative to the start (J/m).
    pub potential: f64,
}

/// Result of [`cantilever_sag`].
#[derive(Debug, Clone, PartialEq)]
pub struct SagRun {
    /// Particles through the thickness.
    pub n_across: usize,
    /// Euler–Bernoulli tip deflection `q L⁴ / (8 E' I)` (m), `E' = E/(1 − ν²)` (plane strain),
    /// `q = ρ g H`, `I = H³/12`.
    pub theory: f64,
    /// Settled tip deflection (m, positive downwards), mean of the tip particles.
    pub deflection: f64,
    /// Largest particle speed at the end (m/s): how well it has settled.
    pub residual_speed: f64,
    /// Samples, 50 per period of the first mode.
    pub samples: Vec<SagSample>,
    /// Size and cost.
    pub cost: Cost,
}

/// A clamped beam of length `length` and thickness `thickness` under gravity `g` settles by
/// dynamic relaxation (background damping `γ = ω₁`, the first mode's frequency, i.e. half
/// critical, for `periods` periods of that mode) to its static sag.
///
/// # Errors
/// Any error of the body.
pub fn cantilever_sag<M: ConstitutiveModel<2>>(
    n_across: usize,
    length: f64,
    thickness: f64,
    model: M,
    mut params: ElasticParams<2>,
    periods: f64,
) -> Result<SagRun> {
    let material = *model.material();
    let g = params.gravity.norm();
    let omega = plate_omega(&material, length, thickness);
    params.background_damping = omega;
    let (mut body, dx) = clamped_plate(n_across, length, thickness, model, params)?;
    let tip = tip_particles(&body, length, dx);
    let y0 = mean_position(body.positions(), &tip)[1];
    let q = material.density * g * thickness;
    let inertia = thickness.powi(3) / 12.0;
    let theory = q * length.powi(4) / (8.0 * material.plate_modulus() * inertia);
    let period = std::f64::consts::TAU / omega;
    let dt = period / 50.0;
    let n = (periods * 50.0).round() as usize;
    let mut samples = Vec::with_capacity(n + 1);
    let p0 = body.potential_energy();
    let start = Instant::now();
    for _ in 0..n {
        body.advance(dt)?;
        samples.push(SagSample {
            t: body.time(),
            deflection: y0 - mean_position(body.positions(), &tip)[1],
            kinetic: body.kinetic_energy(),
            strain: body.strain_energy(),
            hourglass: body.hourglass_energy(),
            potential: body.potential_energy() - p0,
        });
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    Ok(SagRun {
        n_across,
        theory,
        deflection: samples.last().map_or(0.0, |s| s.deflection),
        residual_speed: body
            .velocities()
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max),
        samples,
        cost: Cost {
            particles: body.len(),
            substeps: body.substeps(),
            wall_seconds,
        },
    })
}

/// A free square floe of the paper's sea ice ([`Material::sea_ice`], Saint-Venant–Kirchhoff)
/// of `n_side × n_side` particles at spacing `dx` with the solid's parameters `params`
/// (the default's: no gravity), with a small smooth velocity field (so that the damping
/// terms do work): the scene of the sub-step benchmark.
///
/// # Errors
/// Invalid sizes.
pub fn ice_floe(
    n_side: usize,
    dx: f64,
    params: ElasticParams<2>,
) -> Result<ElasticBody<CubicSpline<2>, crate::SaintVenantKirchhoff, 2>> {
    let side = n_side as f64 * dx;
    let points = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::repeat(side), dx)?;
    let kernel = CubicSpline::<2>::new(H_OVER_DX * dx)?;
    let model = crate::SaintVenantKirchhoff::new(Material::sea_ice())?;
    let mut body = ElasticBody::from_lattice(points, dx, model, kernel, params)?;
    let reference = body.reference_positions().to_vec();
    for (v, x) in body.velocities_mut().iter_mut().zip(&reference) {
        let k = std::f64::consts::TAU / side;
        *v = Vector::<2>::new((k * x[1]).sin(), (k * x[0]).cos()) * 1e-3;
    }
    Ok(body)
}
