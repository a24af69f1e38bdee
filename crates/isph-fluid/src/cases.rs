//! Validation cases of the fluid, shared by the crate's tests, the examples and the
//! validation study (`docs/validation/`): each builds its scene, runs it and reports its
//! error together with its resolution and wall time.

use crate::{
    Boundary, ConjugateGradient, Divergence, Fluid, FluidParams, Isph, PpeSource, PressureGradient,
    PressureSolver, Result,
};
use floe_kernel::{CubicSpline, Kernel, ParticleSet, Periodicity, Vector, lattice};
use std::f64::consts::PI;
use std::time::Instant;

mod standing_wave;
pub use standing_wave::{
    StandingWave, period_of, standing_wave, standing_wave_period, wave_params,
};

/// Cost of a case run: size, steps and wall time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Wall time of the time loop (s).
    pub wall_seconds: f64,
}

impl Cost {
    /// The cost of a run of `isph` on `fluid` beside `boundary_particles` wall particles.
    fn of<const D: usize>(
        isph: &Isph<CubicSpline<D>, D>,
        fluid: &Fluid<D>,
        boundary_particles: usize,
        wall_seconds: f64,
    ) -> Self {
        Self {
            fluid_particles: fluid.particles.len(),
            boundary_particles,
            steps: isph.steps(),
            wall_seconds,
        }
    }
}

/// Wall particles of a tank `[0, width]ᴰ⁻¹ × [0, height]` on a lattice of spacing `dx`:
/// `layers` layers below the floor and outside each side wall. Each layer sits a whole
/// number of half spacings from its wall surface (`-(k + ½) dx` and `width + (k + ½) dx`), so
/// the surfaces are exactly at `0` and `width` also where `width` is not a multiple of `dx`
/// (one lattice from `-layers·dx` would put the far wall up to a spacing too far out).
fn tank_walls<const D: usize>(
    width: f64,
    height: f64,
    dx: f64,
    layers: usize,
) -> Result<Vec<Vector<D>>> {
    let t = layers as f64 * dx;
    // Lattice coordinates per axis: from -t up to the far wall, then the far wall's layers.
    let along = |end: f64, far_layers: usize| -> Result<Vec<f64>> {
        let line = lattice::fill_box(
            Vector::<1>::repeat(-t),
            Vector::<1>::repeat(end + 0.5 * dx),
            dx,
        )?;
        let mut c: Vec<f64> = line.iter().map(|x| x[0]).filter(|&x| x < end).collect();
        c.extend((0..far_layers).map(|k| end + (k as f64 + 0.5) * dx));
        Ok(c)
    };
    let horizontal = along(width, layers)?;
    let vertical = along(height, 0)?;
    let axes: Vec<&[f64]> = (0..D)
        .map(|k| {
            if k + 1 < D {
                &horizontal[..]
            } else {
                &vertical[..]
            }
        })
        .collect();
    let mut points = Vec::new();
    let mut idx = [0usize; D];
    'lattice: loop {
        let x = Vector::<D>::from_fn(|k, _| axes[k][idx[k]]);
        if (0..D - 1).any(|k| x[k] < 0.0 || x[k] > width) || x[D - 1] < 0.0 {
            points.push(x);
        }
        for k in 0..D {
            idx[k] += 1;
            if idx[k] < axes[k].len() {
                continue 'lattice;
            }
            idx[k] = 0;
        }
        break;
    }
    Ok(points)
}

/// Advances `fluid` to `t_end` with the adaptive step, the boundaries at rest, calling
/// `observe` with the wall pressures after every step.
fn run_to<const D: usize>(
    isph: &mut Isph<CubicSpline<D>, D>,
    fluid: &mut Fluid<D>,
    walls: Option<&ParticleSet<D>>,
    t_end: f64,
    mut observe: impl FnMut(&Isph<CubicSpline<D>, D>, &Fluid<D>, &[f64]),
) -> Result<(Vec<f64>, f64)> {
    let start = Instant::now();
    let mut wall_pressure = vec![0.0; walls.map_or(0, |w| w.len())];
    while isph.time() < t_end * (1.0 - 1e-12) {
        let dt = crate::landing_step(isph.stable_dt(fluid), t_end - isph.time());
        match walls {
            Some(w) => {
                let mut b = [Boundary {
                    particles: w,
                    acceleration: None,
                    pressure: &mut wall_pressure,
                }];
                isph.step(fluid, &mut b, dt)?;
            }
            None => {
                isph.step(fluid, &mut [], dt)?;
            }
        }
        observe(isph, fluid, &wall_pressure);
    }
    Ok((wall_pressure, start.elapsed().as_secs_f64()))
}

/// The still tank of [`hydrostatic_tank`] before it runs: the solver, the water and the
/// wall particles (also the scene of the fluid benchmarks).
///
/// # Errors
/// Invalid sizes (lattice errors).
pub fn tank_at_rest<const D: usize>(
    width: f64,
    depth: f64,
    n_depth: usize,
    solver: Box<dyn PressureSolver>,
) -> Result<(Isph<CubicSpline<D>, D>, Fluid<D>, ParticleSet<D>)> {
    let dx = depth / n_depth as f64;
    let rho = 1000.0;
    let mut size = Vector::<D>::repeat(width);
    size[D - 1] = depth;
    let water = lattice::fill_box(Vector::zeros(), size, dx)?;
    let walls = ParticleSet::from_lattice(tank_walls::<D>(width, 1.3 * depth, dx, 3)?, dx, rho)?;
    let params = FluidParams::<D>::water();
    let isph = Isph::new(
        CubicSpline::<D>::new(1.3 * dx)?,
        params,
        Periodicity::none(),
        solver,
    )?;
    let fluid = Fluid::new(ParticleSet::from_lattice(water, dx, rho)?)?;
    Ok((isph, fluid, walls))
}

/// Result of [`hydrostatic_tank`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatic {
    /// Relative L2 error of the pressure against `ρ g (depth)`, fluid and the wall
    /// particles below the surface with fluid around, depth measured from the free-surface
    /// particles (where the model imposes `P = 0`, half a spacing below the water's edge).
    pub pressure_l2: f64,
    /// Largest speed over `√(g H)`.
    pub max_speed: f64,
    /// Depth of the lowest free-surface particle below the surface layer, in `Δx`.
    pub lowest_surface: f64,
    /// Size and cost.
    pub cost: Cost,
}

/// A tank of water `width` wide (each horizontal axis) and `depth` deep at rest, `n_depth`
/// particles over the depth, three wall layers, run for `t_end` seconds.
///
/// # Errors
/// Any error of the step.
pub fn hydrostatic_tank<const D: usize>(
    width: f64,
    depth: f64,
    n_depth: usize,
    t_end: f64,
    solver: Box<dyn PressureSolver>,
) -> Result<Hydrostatic> {
    let (mut isph, mut fluid, walls) = tank_at_rest::<D>(width, depth, n_depth, solver)?;
    let (rho, g) = (isph.params().rest_density, isph.params().gravity.norm());
    let dx = depth / n_depth as f64;
    let (wall_pressure, wall_seconds) =
        run_to(&mut isph, &mut fluid, Some(&walls), t_end, |_, _, _| {})?;

    let x = &fluid.particles.position;
    let surface: Vec<f64> = (0..x.len())
        .filter(|&i| fluid.free_surface[i])
        .map(|i| x[i][D - 1])
        .collect();
    let y_s = surface.iter().sum::<f64>() / surface.len().max(1) as f64;
    let lowest = surface.iter().copied().fold(f64::INFINITY, f64::min);
    let (mut e2, mut p2) = (0.0, 0.0);
    let mut add = |p: f64, height: f64| {
        let reference = rho * g * (y_s - height).max(0.0);
        e2 += (p - reference).powi(2);
        p2 += reference * reference;
    };
    for (i, xi) in x.iter().enumerate() {
        add(fluid.pressure[i], xi[D - 1]);
    }
    let reach = isph.kernel().support_radius();
    for (j, xw) in walls.position.iter().enumerate() {
        if xw[D - 1] <= y_s && x.iter().any(|xf| (xf - xw).norm() < reach) {
            add(wall_pressure[j], xw[D - 1]);
        }
    }
    let vmax = fluid
        .particles
        .velocity
        .iter()
        .map(|u| u.norm())
        .fold(0.0, f64::max);
    Ok(Hydrostatic {
        pressure_l2: (e2 / p2).sqrt(),
        max_speed: vmax / (g * depth).sqrt(),
        lowest_surface: (y_s - lowest) / dx,
        cost: Cost::of(&isph, &fluid, walls.len(), wall_seconds),
    })
}

/// Largest fluid speed over time in a still tank whose particles start displaced from the
/// lattice: a hard stability case. The water is at rest and the exact solution stays at
/// rest; the disorder releases at most the potential energy of the displacements, so speeds
/// of order `√(2 g · jitter)` are physical and growth beyond that is a numerical
/// instability.
#[derive(Debug, Clone, PartialEq)]
pub struct DisturbedTank {
    /// `(t, max |u|)` after every step (s, m/s).
    pub max_speed: Vec<(f64, f64)>,
    /// The error that stopped the run early, if any.
    pub stopped: Option<String>,
    /// Size and cost.
    pub cost: Cost,
}

/// The 2-D still tank of [`tank_at_rest`] (`width × depth`, `n_depth` particles over the
/// depth) with every fluid particle displaced by up to `jitter · Δx` per axis, run for
/// `t_end` seconds with `params`. A failed step ends the run and is reported in
/// [`DisturbedTank::stopped`].
///
/// # Errors
/// Invalid sizes or parameters.
pub fn disturbed_tank(
    width: f64,
    depth: f64,
    n_depth: usize,
    jitter: f64,
    t_end: f64,
    params: FluidParams<2>,
) -> Result<DisturbedTank> {
    let (_, mut fluid, walls) = tank_at_rest::<2>(
        width,
        depth,
        n_depth,
        Box::new(ConjugateGradient::default()),
    )?;
    let dx = depth / n_depth as f64;
    let mut isph = Isph::new(
        CubicSpline::<2>::new(1.3 * dx)?,
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )?;
    lattice::jitter(&mut fluid.particles.position, jitter * dx, 7);
    let mut max_speed = Vec::new();
    let start = Instant::now();
    let stopped = run_to(&mut isph, &mut fluid, Some(&walls), t_end, |s, f, _| {
        let u = f.particles.velocity.iter().map(|u| u.norm());
        max_speed.push((s.time(), u.fold(0.0, f64::max)));
    })
    .err()
    .map(|e| e.to_string());
    let wall_seconds = start.elapsed().as_secs_f64();
    Ok(DisturbedTank {
        max_speed,
        stopped,
        cost: Cost::of(&isph, &fluid, walls.len(), wall_seconds),
    })
}

/// Result of [`sliding_layer`].
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingLayer {
    /// `(t, max |v|)` after every step (s, m/s): the largest vertical speed; the exact flow
    /// stays parallel (0).
    pub normal_speed: Vec<(f64, f64)>,
    /// Largest kinetic energy after the first step over the kinetic energy after it: the
    /// exact flow only loses energy to the wall, so this is ≤ 1.
    pub energy_growth: f64,
    /// The error that stopped the run early, if any.
    pub stopped: Option<String>,
    /// Size and cost.
    pub cost: Cost,
}

/// A 2-D water layer `depth` deep, periodic along the floor (1 m), `n_depth` particles over
/// the depth, sliding at `speed` over a fixed floor (three wall layers) for `t_end` seconds
/// with `params`: wall slip in the divergence source and the free surface at speed.
///
/// # Errors
/// Invalid sizes or parameters.
pub fn sliding_layer(
    depth: f64,
    n_depth: usize,
    speed: f64,
    t_end: f64,
    params: FluidParams<2>,
) -> Result<SlidingLayer> {
    let (length, dx) = (1.0, depth / n_depth as f64);
    let rho = params.rest_density;
    let water = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(length, depth), dx)?;
    let floor = lattice::fill_box(
        Vector::<2>::new(0.0, -3.0 * dx),
        Vector::<2>::new(length, 0.0),
        dx,
    )?;
    let walls = ParticleSet::from_lattice(floor, dx, rho)?;
    let mut set = ParticleSet::from_lattice(water, dx, rho)?;
    set.velocity.iter_mut().for_each(|u| u[0] = speed);
    let mut fluid = Fluid::new(set)?;
    let mut isph = Isph::new(
        CubicSpline::<2>::new(1.3 * dx)?,
        params,
        Periodicity::none().with_axis(0, 0.0, length)?,
        Box::new(ConjugateGradient::default()),
    )?;
    let (mut normal_speed, mut first, mut largest) = (Vec::new(), None, 0.0f64);
    let start = Instant::now();
    let stopped = run_to(&mut isph, &mut fluid, Some(&walls), t_end, |s, f, _| {
        let p = &f.particles;
        let energy: f64 = (0..p.len())
            .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
            .sum();
        let e0 = *first.get_or_insert(energy);
        largest = largest.max(energy / e0);
        let v = p.velocity.iter().map(|u| u[1].abs()).fold(0.0, f64::max);
        normal_speed.push((s.time(), v));
    })
    .err()
    .map(|e| e.to_string());
    Ok(SlidingLayer {
        normal_speed,
        energy_growth: largest,
        stopped,
        cost: Cost::of(&isph, &fluid, walls.len(), start.elapsed().as_secs_f64()),
    })
}

/// A fully periodic unit box of `n × n` particles at velocity `u0(x)`, no gravity.
fn periodic_box(
    n: usize,
    viscosity: f64,
    gradient: PressureGradient,
    shifting: bool,
    u0: impl Fn(&Vector<2>) -> Vector<2>,
) -> Result<(Isph<CubicSpline<2>, 2>, Fluid<2>)> {
    let dx = 1.0 / n as f64;
    let x = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::repeat(1.0), dx)?;
    let mut set = ParticleSet::from_lattice(x, dx, 1000.0)?;
    for (u, x) in set.velocity.iter_mut().zip(&set.position) {
        *u = u0(x);
    }
    let mut params = FluidParams::<2>::water();
    params.gravity = Vector::<2>::zeros();
    params.viscosity = viscosity;
    params.gradient = gradient;
    // No free surface and no walls: the corrected divergence is the more accurate one here
    // (Taylor–Green 50 × 50: 4.5% against 5.8% with the stable form; see `Divergence`).
    params.divergence = Divergence::Corrected;
    if !shifting {
        params.shifting = None;
    }
    params.time_step.max = 1.0;
    let periodicity = Periodicity::none()
        .with_axis(0, 0.0, 1.0)?
        .with_axis(1, 0.0, 1.0)?;
    let kernel = CubicSpline::<2>::new(1.3 * dx)?;
    let isph = Isph::new(
        kernel,
        params,
        periodicity,
        Box::new(ConjugateGradient::default()),
    )?;
    Ok((isph, Fluid::new(set)?))
}

/// Total-momentum drift `|Σ m u(t) - Σ m u(0)| / Σ m |u(0)|` over `steps` steps of a periodic
/// box with a mean flow plus a vortical perturbation, symmetric pressure gradient, no
/// shifting (its velocity correction is not momentum-conserving).
///
/// # Errors
/// Any error of the step.
pub fn momentum_drift(n: usize, steps: usize) -> Result<f64> {
    let (mut isph, mut fluid) = periodic_box(n, 1e-3, PressureGradient::Symmetric, false, |x| {
        Vector::<2>::new(0.3 + (2.0 * PI * x[1]).sin(), 0.1 * (2.0 * PI * x[0]).cos())
    })?;
    let momentum = |f: &Fluid<2>| -> Vector<2> {
        f.particles
            .velocity
            .iter()
            .zip(&f.particles.mass)
            .map(|(u, m)| u * *m)
            .sum()
    };
    let p0 = momentum(&fluid);
    let scale: f64 = fluid
        .particles
        .velocity
        .iter()
        .zip(&fluid.particles.mass)
        .map(|(u, m)| u.norm() * m)
        .sum();
    for _ in 0..steps {
        let dt = isph.stable_dt(&fluid);
        isph.step(&mut fluid, &mut [], dt)?;
    }
    Ok((momentum(&fluid) - p0).norm() / scale)
}

/// Result of [`taylor_green`].
#[derive(Debug, Clone, PartialEq)]
pub struct TaylorGreen {
    /// Largest relative error of the kinetic energy against `exp(-16π² t/Re)` over the run.
    pub worst_ke_error: f64,
    /// `(t, KE/KE₀ simulated, KE/KE₀ exact)` after every step.
    pub history: Vec<(f64, f64, f64)>,
    /// Size and cost.
    pub cost: Cost,
}

/// The Taylor–Green vortex `u = (-cos 2πx sin 2πy, sin 2πx cos 2πy)` in the periodic unit
/// box at Reynolds number `re` (ν = 1/Re), `n × n` particles, to `t_end`.
///
/// # Errors
/// Any error of the step.
pub fn taylor_green(n: usize, re: f64, t_end: f64) -> Result<TaylorGreen> {
    let (mut isph, mut fluid) =
        periodic_box(n, 1.0 / re, PressureGradient::Corrected, true, |x| {
            Vector::<2>::new(
                -(2.0 * PI * x[0]).cos() * (2.0 * PI * x[1]).sin(),
                (2.0 * PI * x[0]).sin() * (2.0 * PI * x[1]).cos(),
            )
        })?;
    let ke = |f: &Fluid<2>| {
        f.particles
            .velocity
            .iter()
            .map(|u| u.norm_squared())
            .sum::<f64>()
    };
    let ke0 = ke(&fluid);
    let mut history = Vec::new();
    let (_, wall_seconds) = run_to(&mut isph, &mut fluid, None, t_end, |s, f, _| {
        let t = s.time();
        history.push((t, ke(f) / ke0, (-16.0 * PI * PI * t / re).exp()));
    })?;
    let worst_ke_error = history
        .iter()
        .map(|&(_, s, e)| (s / e - 1.0).abs())
        .fold(0.0, f64::max);
    Ok(TaylorGreen {
        worst_ke_error,
        history,
        cost: Cost::of(&isph, &fluid, 0, wall_seconds),
    })
}

/// Result of [`poiseuille`].
#[derive(Debug, Clone, PartialEq)]
pub struct Poiseuille {
    /// Relative L2 error of the velocity against `u(y) = F/(2ν) y (L - y)`.
    pub profile_l2: f64,
    /// `(y, u_x simulated, u_x exact)` of every particle at the end.
    pub profile: Vec<(f64, f64, f64)>,
    /// Size and cost.
    pub cost: Cost,
}

/// Body-force-driven Poiseuille flow with the parameters of Morris, Fox & Zhu (1997):
/// channel `L = 1 mm`, ν = 1e-6 m²/s, F = 2e-4 m/s² (u_max = 2.5e-5 m/s), `n` particles
/// across, periodic over `10 Δx`, three no-slip wall layers each side, run to `t_end`.
///
/// # Errors
/// Any error of the step.
pub fn poiseuille(n: usize, t_end: f64) -> Result<Poiseuille> {
    let (l, nu, f) = (1e-3, 1e-6, 2e-4);
    let dx = l / n as f64;
    let lx = 10.0 * dx;
    let rho = 1000.0;
    let water = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(lx, l), dx)?;
    let walls = lattice::fill_region(
        Vector::<2>::new(0.0, -3.0 * dx),
        Vector::<2>::new(lx, l + 3.0 * dx),
        dx,
        |x| x[1] < 0.0 || x[1] > l,
    )?;
    let walls = ParticleSet::from_lattice(walls, dx, rho)?;
    let mut fluid = Fluid::new(ParticleSet::from_lattice(water, dx, rho)?)?;
    let mut params = FluidParams::<2>::water();
    params.viscosity = nu;
    params.gravity = Vector::<2>::new(f, 0.0);
    params.time_step.max = 1.0;
    let periodicity = Periodicity::none().with_axis(0, 0.0, lx)?;
    let kernel = CubicSpline::<2>::new(1.3 * dx)?;
    let mut isph = Isph::new(
        kernel,
        params,
        periodicity,
        Box::new(ConjugateGradient::default()),
    )?;
    let (_, wall_seconds) = run_to(&mut isph, &mut fluid, Some(&walls), t_end, |_, _, _| {})?;
    let profile: Vec<(f64, f64, f64)> = fluid
        .particles
        .position
        .iter()
        .zip(&fluid.particles.velocity)
        .map(|(x, u)| (x[1], u[0], f / (2.0 * nu) * x[1] * (l - x[1])))
        .collect();
    let e2: f64 = profile
        .iter()
        .zip(&fluid.particles.velocity)
        .map(|(p, u)| (p.1 - p.2).powi(2) + u[1].powi(2))
        .sum();
    let r2: f64 = profile.iter().map(|p| p.2 * p.2).sum();
    Ok(Poiseuille {
        profile_l2: (e2 / r2).sqrt(),
        profile,
        cost: Cost::of(&isph, &fluid, walls.len(), wall_seconds),
    })
}

/// Result of [`martin_moyce`].
#[derive(Debug, Clone, PartialEq)]
pub struct DamBreakFront {
    /// `(T, Z)`: time `t √(g/a)` and surge front `x/a` after every step.
    pub history: Vec<(f64, f64)>,
    /// The error that stopped the run before `t_end`, if any.
    pub stopped: Option<String>,
    /// Size and cost.
    pub cost: Cost,
}

/// The scene of [`martin_moyce`] at its release: a square water column `a × a` at rest in
/// the corner of a tank `6a` long and `2a` high (three wall layers), `n` particles across,
/// the solver with `params` (its domain set to the tank) and `solver` (also the scene of the
/// fluid benchmarks).
///
/// # Errors
/// Invalid sizes (lattice errors) or parameters.
pub fn martin_moyce_scene(
    a: f64,
    n: usize,
    params: FluidParams<2>,
    solver: Box<dyn PressureSolver>,
) -> Result<(Isph<CubicSpline<2>, 2>, Fluid<2>, ParticleSet<2>)> {
    column_in_tank(
        (a, a),
        (6.0 * a, 2.0 * a, 6.0 * a),
        a / n as f64,
        params,
        solver,
    )
}

/// A water column `width × height` at rest in the left corner of a tank `(length, top)`
/// (three wall layers) on a lattice of spacing `dx`, and the solver with `params` (its
/// domain set to the tank, up to `ceiling`) and `solver`.
fn column_in_tank(
    (width, height): (f64, f64),
    (length, top, ceiling): (f64, f64, f64),
    dx: f64,
    mut params: FluidParams<2>,
    solver: Box<dyn PressureSolver>,
) -> Result<(Isph<CubicSpline<2>, 2>, Fluid<2>, ParticleSet<2>)> {
    let rho = params.rest_density;
    let water = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(width, height), dx)?;
    let walls = ParticleSet::from_lattice(tank_walls::<2>(length, top, dx, 3)?, dx, rho)?;
    let fluid = Fluid::new(ParticleSet::from_lattice(water, dx, rho)?)?;
    let t = 3.0 * dx;
    params.domain = Some((
        Vector::<2>::new(-t, -t),
        Vector::<2>::new(length + t, ceiling),
    ));
    let isph = Isph::new(
        CubicSpline::<2>::new(1.3 * dx)?,
        params,
        Periodicity::none(),
        solver,
    )?;
    Ok((isph, fluid, walls))
}

/// Collapse of a square water column `a × a` (n² = 1, Martin & Moyce 1952) in a tank `6a`
/// long ([`martin_moyce_scene`]), `n` particles across, to `T = t_end √(g/a)`, calling
/// `observe` after every step. The front is the largest `x` of the fluid plus half a
/// spacing. A failed step ends the run; the history up to it is kept and the error is
/// reported in [`DamBreakFront::stopped`].
///
/// # Errors
/// Invalid sizes or parameters.
pub fn martin_moyce(
    a: f64,
    n: usize,
    t_end: f64,
    params: FluidParams<2>,
    mut observe: impl FnMut(&Isph<CubicSpline<2>, 2>, &Fluid<2>),
) -> Result<DamBreakFront> {
    let dx = a / n as f64;
    let g = params.gravity.norm();
    let (mut isph, mut fluid, walls) =
        martin_moyce_scene(a, n, params, Box::new(ConjugateGradient::default()))?;
    let scale = (g / a).sqrt();
    let mut history = vec![(0.0, 1.0)];
    let start = Instant::now();
    let stopped = run_to(
        &mut isph,
        &mut fluid,
        Some(&walls),
        t_end / scale,
        |s, f, _| {
            let front = f
                .particles
                .position
                .iter()
                .map(|x| x[0])
                .fold(f64::MIN, f64::max)
                + 0.5 * dx;
            history.push((s.time() * scale, front / a));
            observe(s, f);
        },
    )
    .err()
    .map(|e| e.to_string());
    Ok(DamBreakFront {
        history,
        stopped,
        cost: Cost::of(&isph, &fluid, walls.len(), start.elapsed().as_secs_f64()),
    })
}

/// Reference points `(x, y)` from the text of a CSV file: lines starting with `#` and lines
/// whose first two fields are not numbers (headers) are skipped.
pub fn reference_points(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut c = l.split(',').map(|v| v.trim().parse::<f64>());
            match (c.next(), c.next()) {
                (Some(Ok(x)), Some(Ok(y))) => Some((x, y)),
                _ => None,
            }
        })
        .collect()
}

/// Mean of the values of a time series `(t, v)` whose time lies in `window` (0 where none
/// does): the dam breaks' pressure plateau, `t* ∈ [3.2, 4.5]` for Buchner's set-up.
///
/// ```
/// let series = [(3.0, 9.0), (3.2, 1.0), (4.0, 2.0), (4.5, 3.0), (5.0, 9.0)];
/// assert_eq!(floe_isph::cases::mean_over(&series, 3.2..=4.5), 2.0);
/// assert_eq!(floe_isph::cases::mean_over(&series, 6.0..=7.0), 0.0);
/// ```
pub fn mean_over(series: &[(f64, f64)], window: std::ops::RangeInclusive<f64>) -> f64 {
    let (sum, count) = series
        .iter()
        .filter(|(t, _)| window.contains(t))
        .fold((0.0, 0usize), |(s, c), &(_, v)| (s + v, c + 1));
    sum / count.max(1) as f64
}

/// The surge front's error against a reference `(T, Z)`: the relative RMS error
/// `√(mean ((Z(T_k − s) − Z_k)/Z_k)²)` of the history linearly interpolated, minimised over
/// release shifts `s` in steps of 0.01 within `±max_shift`; returns `(s, error)`
/// (`(0, ∞)` for an empty history or reference).
pub fn front_error(history: &[(f64, f64)], reference: &[(f64, f64)], max_shift: f64) -> (f64, f64) {
    if history.len() < 2 || reference.is_empty() {
        return (0.0, f64::INFINITY);
    }
    let at = |t: f64| {
        let k = history
            .partition_point(|&(ti, _)| ti < t)
            .clamp(1, history.len() - 1);
        let ((t0, z0), (t1, z1)) = (history[k - 1], history[k]);
        z0 + (z1 - z0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
    };
    let rms = |shift: f64| {
        let sum: f64 = reference
            .iter()
            .map(|&(t, z)| ((at(t - shift) - z) / z).powi(2))
            .sum();
        (sum / reference.len() as f64).sqrt()
    };
    let steps = (max_shift / 0.01).round() as i64;
    (-steps..=steps)
        .map(|k| k as f64 * 0.01)
        .map(|s| (s, rms(s)))
        .fold((0.0, f64::INFINITY), |a, x| if x.1 < a.1 { x } else { a })
}

/// Result of [`buchner`].
#[derive(Debug, Clone, PartialEq)]
pub struct DamBreakPressure {
    /// Heights of the probes on the right wall (m), in the order they were asked for.
    pub heights: Vec<f64>,
    /// `(t*, p*)` after every step: time `t √(g/H)` and the right-wall pressure over `ρ g H`
    /// at each probe, in the order of [`heights`](Self::heights).
    pub history: Vec<(f64, Vec<f64>)>,
    /// The error that stopped the run before `t_end`, if any.
    pub stopped: Option<String>,
    /// Size and cost.
    pub cost: Cost,
}

impl DamBreakPressure {
    /// The time series `(t*, p*)` of probe `k` (an index into
    /// [`heights`](Self::heights)); empty for an index past the last probe.
    ///
    /// ```
    /// use floe_isph::cases::{Cost, DamBreakPressure};
    /// let r = DamBreakPressure {
    ///     heights: vec![0.16, 0.06],
    ///     history: vec![(0.0, vec![0.0, 0.0]), (0.1, vec![0.2, 0.5])],
    ///     stopped: None,
    ///     cost: Cost { fluid_particles: 1, boundary_particles: 0, steps: 1, wall_seconds: 0.0 },
    /// };
    /// assert_eq!(r.series(1), vec![(0.0, 0.0), (0.1, 0.5)]);
    /// assert!(r.series(2).is_empty());
    /// ```
    pub fn series(&self, k: usize) -> Vec<(f64, f64)> {
        if k >= self.heights.len() {
            return Vec::new();
        }
        self.history.iter().map(|(t, p)| (*t, p[k])).collect()
    }
}

/// The fluid parameters of the wall-impact validation ([`buchner`]): water
/// ([`FluidParams::water`]) with the PPE source blended 5% density-invariant
/// ([`PpeSource::Blend`]`(0.05)`, the bundled scenes' `water.density_blend`).
///
/// The divergence-free source alone (the default) holds no memory of compression: where the
/// surge turns up the right wall, the particles pressed into the corner raise no pressure of
/// their own, the no-penetration safeguard takes out their approach velocity instead, and the
/// wall pressure comes out low. Measured (`dam_break_pressure`, mean p* over t* ∈ [3.2, 4.5],
/// 30 particles over H): at 0.006 / 0.03 / 0.06 / 0.16 m above the floor 0.899 / 0.813 /
/// 0.622 / 0.112 with the divergence-free source, 1.137 / 1.035 / 0.805 / 0.213 with this
/// blend, against De Courcy et al. (2024)'s converged simulation 1.05 / 0.98 / 0.85 / 0.31.
/// At 20 over H the divergence-free run loses a particle through the floor at t* = 4.52;
/// the blend runs to t* = 7 (in 10 of 12 runs perturbed at round-off; the other two throw a
/// particle of the run-up jet out of the top of the domain at t* = 5.2). A weight of 0.3 or
/// more is worse (0.5 blows up).
///
/// ```
/// use floe_isph::{FluidParams, PpeSource, cases::buchner_params};
/// let p = buchner_params();
/// assert_eq!(p.source, PpeSource::Blend(0.05));
/// assert_eq!(p.rest_density, FluidParams::<2>::water().rest_density);
/// ```
pub fn buchner_params() -> FluidParams<2> {
    FluidParams {
        source: PpeSource::Blend(0.05),
        ..FluidParams::water()
    }
}

/// The standard 2-D dam break of Buchner (2002): a column `H` high and `2H` wide in the left
/// corner of a tank `5.366 H` long and `3 H` high (three wall layers), `n` particles over
/// `H`, run to `t* = t_end √(g/H)`. Each probe is the pressure on the right wall at one of
/// `heights`: the boundary pressures of the wall's first layer, linearly interpolated in
/// height (a point probe at the wall surface). Buchner's sensor P1 is at 0.16 m; De Courcy
/// et al. (2024, CMAME 420, 116700) report a converged simulation at 0.006, 0.03, 0.06 and
/// 0.16 m. A failed step ends the run; the history up to it is kept and the error is
/// reported in [`DamBreakPressure::stopped`].
///
/// # Errors
/// Invalid sizes or parameters; no probe height.
pub fn buchner(
    height: f64,
    n: usize,
    heights: &[f64],
    t_end: f64,
    params: FluidParams<2>,
) -> Result<DamBreakPressure> {
    if heights.is_empty() {
        return Err(crate::Error::InvalidParameter {
            name: "heights",
            value: 0.0,
            rule: "needs at least one probe",
        });
    }
    let dx = height / n as f64;
    let (rho, g) = (params.rest_density, params.gravity.norm());
    let (length, top) = (5.366 * height, 3.0 * height);
    let (mut isph, mut fluid, walls) = column_in_tank(
        (2.0 * height, height),
        (length, top, 2.0 * top),
        dx,
        params,
        Box::new(ConjugateGradient::default()),
    )?;
    // The right wall's first layer, by height.
    let mut layer: Vec<(f64, usize)> = (0..walls.len())
        .filter(|&j| {
            let x = walls.position[j];
            x[0] > length && x[0] < length + dx && x[1] > 0.0
        })
        .map(|j| (walls.position[j][1], j))
        .collect();
    layer.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Each probe: the two wall particles around it and the second one's weight.
    let probes: Vec<(usize, usize, f64)> = heights
        .iter()
        .map(|&y| {
            let k = layer
                .partition_point(|&(h, _)| h < y)
                .clamp(1, layer.len() - 1);
            let ((y0, j0), (y1, j1)) = (layer[k - 1], layer[k]);
            (j0, j1, ((y - y0) / (y1 - y0)).clamp(0.0, 1.0))
        })
        .collect();
    let (scale_t, scale_p) = ((g / height).sqrt(), rho * g * height);
    let mut history = vec![(0.0, vec![0.0; probes.len()])];
    let start = Instant::now();
    let stopped = run_to(
        &mut isph,
        &mut fluid,
        Some(&walls),
        t_end / scale_t,
        |s, _, p| {
            let values = probes
                .iter()
                .map(|&(j0, j1, w)| (p[j0] * (1.0 - w) + p[j1] * w) / scale_p)
                .collect();
            history.push((s.time() * scale_t, values));
        },
    )
    .err()
    .map(|e| e.to_string());
    Ok(DamBreakPressure {
        heights: heights.to_vec(),
        history,
        stopped,
        cost: Cost::of(&isph, &fluid, walls.len(), start.elapsed().as_secs_f64()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut v: Vec<Vector<2>>) -> Vec<Vector<2>> {
        v.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        v
    }

    /// Where the width is a whole number of spacings the walls are the cells of one lattice
    /// from `-layers·dx` outside the tank (brute-force reference).
    #[test]
    fn tank_walls_are_one_lattice_for_whole_widths() {
        let (width, height, dx) = (1.0, 0.6, 0.05);
        let t = 3.0 * dx;
        let reference = lattice::fill_region(
            Vector::<2>::new(-t, -t),
            Vector::<2>::new(width + t, height),
            dx,
            |x| x[0] < 0.0 || x[0] > width || x[1] < 0.0,
        )
        .unwrap();
        let walls = tank_walls::<2>(width, height, dx, 3).unwrap();
        assert_eq!(walls.len(), reference.len());
        for (a, b) in sorted(walls).iter().zip(sorted(reference).iter()) {
            assert!((a - b).norm() < 1e-12, "{a} against {b}");
        }
    }

    /// The Buchner tank at 40 over H (`5.366 H` is 214.64 spacings): the far wall's first layer
    /// is half a spacing behind `width`, each of its layers is a full column, and no two wall
    /// particles are closer than half a spacing.
    #[test]
    fn far_wall_starts_at_its_surface() {
        let (width, height, dx) = (5.366 * 0.6, 1.8, 0.6 / 40.0);
        let walls = tank_walls::<2>(width, height, dx, 3).unwrap();
        let first = walls
            .iter()
            .filter(|x| x[0] > width)
            .map(|x| x[0])
            .fold(f64::INFINITY, f64::min);
        assert!(
            (first - (width + 0.5 * dx)).abs() < 1e-12,
            "first layer at {first}"
        );
        let rows = (height / dx).round() as usize + 3;
        for k in 0..3 {
            let x = width + (k as f64 + 0.5) * dx;
            let column = walls.iter().filter(|p| (p[0] - x).abs() < 1e-9).count();
            assert_eq!(column, rows, "layer {k}");
        }
        let closest = walls
            .iter()
            .enumerate()
            .flat_map(|(i, a)| walls[i + 1..].iter().map(move |b| (a - b).norm()))
            .fold(f64::INFINITY, f64::min);
        assert!(closest >= 0.5 * dx, "closest pair {closest}");
    }
}
