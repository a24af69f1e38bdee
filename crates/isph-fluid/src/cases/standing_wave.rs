//! Standing waves of a closed tank: the fluid's water-wave dispersion against linear
//! theory, free of the amplitude dispersion of the steep piston waves (issue 7).

use super::{Cost, run_to, tank_walls};
use crate::{ArtificialViscosity, Fluid, FluidParams, Isph, PpeSource, Result};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, Vector, lattice};
use std::f64::consts::PI;
use std::time::Instant;

/// The water of the bundled wave scenes (`scenes/piston_flume.toml`, `seed_wave_ice.toml`):
/// [`FluidParams::water`] with the artificial viscosity `α = 0.05` at `c = √(g d)` for water
/// `depth` deep and the PPE source blended 5% density-invariant.
///
/// ```
/// use floe_isph::{PpeSource, cases::wave_params};
/// let p = wave_params(1.2);
/// assert_eq!(p.source, PpeSource::Blend(0.05));
/// let av = p.artificial_viscosity.unwrap();
/// assert_eq!(av.alpha, 0.05);
/// assert!((av.velocity_scale - (9.81f64 * 1.2).sqrt()).abs() < 1e-12);
/// ```
pub fn wave_params(depth: f64) -> FluidParams<2> {
    let water = FluidParams::<2>::water();
    FluidParams {
        source: PpeSource::Blend(0.05),
        artificial_viscosity: Some(ArtificialViscosity::for_depth(water.gravity.norm(), depth)),
        ..water
    }
}

/// The linear-theory period `2π / √(g k tanh(k d))` of standing wave `mode` of a tank
/// `length` long with water `depth` deep (`k = mode · π / length`, `mode` half wavelengths
/// across the tank).
///
/// ```
/// // The paper's flume: d = 1.2 m, T = 1.5 s, λ = 3.428 m by linear theory (PHYSICS.md §6).
/// let t = floe_isph::cases::standing_wave_period(3.428 / 2.0, 1.2, 9.81, 1);
/// assert!((t - 1.5).abs() < 1e-3);
/// ```
pub fn standing_wave_period(length: f64, depth: f64, g: f64, mode: usize) -> f64 {
    let k = mode as f64 * PI / length;
    2.0 * PI / (g * k * (k * depth).tanh()).sqrt()
}

/// Result of [`standing_wave`].
#[derive(Debug, Clone, PartialEq)]
pub struct StandingWave {
    /// `(t, X)` after every step: for an odd mode the water's horizontal centre of mass less
    /// the tank's centre (m), for an even mode the mass mean of `(x − L/2)²` less its value
    /// at rest (m²). For mode `m`, `η = a cos(k x) cos(ω t)` with `k = m π / L`, either
    /// oscillates as `cos(ω t)` to first order (for mode 1, `X = −(2 a L / (π² d)) cos(ω t)`).
    pub history: Vec<(f64, f64)>,
    /// The measured period (s): twice the slope of the zero crossings of `X` against their
    /// count (least squares over every crossing), `NaN` with fewer than three crossings.
    pub period: f64,
    /// [`standing_wave_period`] of the tank (s).
    pub linear_period: f64,
    /// The error that stopped the run before its end, if any.
    pub stopped: Option<String>,
    /// Size and cost.
    pub cost: Cost,
}

impl StandingWave {
    /// The relative error of the measured period against linear theory.
    pub fn period_error(&self) -> f64 {
        (self.period - self.linear_period) / self.linear_period
    }
}

/// Standing wave `mode` in a 2-D closed tank about `length` long (rounded to a whole number
/// of spacings) with water `depth` deep, `n_depth` particles over the depth and three wall
/// layers, released from rest with its surface at `d + a cos(mode · π x / L)`, run for
/// `periods` linear periods with `params`. The same wavelength in a tank `m` times as long
/// (mode `m`) separates the walls' share of the period error from the interior's.
///
/// The particles start on the lattice of the flat tank stretched vertically, `y → y (1 +
/// η(x)/d)`, each with the mass of its stretched cell, so the surface is smooth and the
/// water is at its rest density; the measured quantity is the horizontal centre of mass,
/// an integral over every particle, so particle noise averages out of it. A failed step
/// ends the run; the history up to it is kept and the error is reported in
/// [`StandingWave::stopped`].
///
/// # Errors
/// Invalid sizes or parameters (an amplitude not below the depth, mode 0 included).
pub fn standing_wave(
    length: f64,
    depth: f64,
    amplitude: f64,
    mode: usize,
    n_depth: usize,
    periods: f64,
    params: FluidParams<2>,
) -> Result<StandingWave> {
    if !(amplitude.is_finite() && amplitude.abs() < depth) {
        return Err(crate::Error::InvalidParameter {
            name: "amplitude",
            value: amplitude,
            rule: "must be finite and smaller than the depth",
        });
    }
    if mode == 0 {
        return Err(crate::Error::InvalidParameter {
            name: "mode",
            value: 0.0,
            rule: "must be at least 1",
        });
    }
    let dx = depth / n_depth as f64;
    let width = (length / dx).round().max(1.0) * dx;
    let (rho, g) = (params.rest_density, params.gravity.norm());
    let k = mode as f64 * PI / width;
    let water = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(width, depth), dx)?;
    let walls = ParticleSet::from_lattice(
        tank_walls::<2>(width, 1.5 * (depth + amplitude.abs()), dx, 3)?,
        dx,
        rho,
    )?;
    let mut set = ParticleSet::from_lattice(water, dx, rho)?;
    // The observable: the mass mean of `x − L/2` (odd modes) or `(x − L/2)²` (even modes),
    // less its value in the flat tank at rest.
    let weight = |x: f64| {
        let s = x - 0.5 * width;
        if mode % 2 == 1 { s } else { s * s }
    };
    let mean = |p: &ParticleSet<2>| {
        let (wm, m) = p
            .position
            .iter()
            .zip(&p.mass)
            .fold((0.0, 0.0), |(wm, m), (x, mi)| {
                (wm + mi * weight(x[0]), m + mi)
            });
        wm / m
    };
    let rest = mean(&set);
    for (x, m) in set.position.iter_mut().zip(set.mass.iter_mut()) {
        let stretch = 1.0 + amplitude * (k * x[0]).cos() / depth;
        x[1] *= stretch;
        *m *= stretch;
    }
    let mut fluid = Fluid::new(set)?;
    let mut isph = Isph::new(
        CubicSpline::<2>::new(1.3 * dx)?,
        params,
        Periodicity::none(),
        Box::new(crate::ConjugateGradient::default()),
    )?;
    let centre = |f: &Fluid<2>| mean(&f.particles) - rest;
    let linear_period = standing_wave_period(width, depth, g, mode);
    let mut history = vec![(0.0, centre(&fluid))];
    let start = Instant::now();
    let stopped = run_to(
        &mut isph,
        &mut fluid,
        Some(&walls),
        periods * linear_period,
        |s, f, _| history.push((s.time(), centre(f))),
    )
    .err()
    .map(|e| e.to_string());
    let wall_seconds = start.elapsed().as_secs_f64();
    Ok(StandingWave {
        period: period_of(&history),
        history,
        linear_period,
        stopped,
        cost: Cost::of(&isph, &fluid, walls.len(), wall_seconds),
    })
}

/// Twice the least-squares slope of the zero crossings of `x(t)` (linearly interpolated
/// between samples) against their count: the period of an oscillation about zero; `NaN`
/// with fewer than three crossings.
///
/// ```
/// let s: Vec<(f64, f64)> = (0..2000).map(|i| {
///     let t = i as f64 * 0.01;
///     (t, (2.0 * std::f64::consts::PI * t / 1.5).cos())
/// }).collect();
/// assert!((floe_isph::cases::period_of(&s) - 1.5).abs() < 1e-6);
/// ```
pub fn period_of(history: &[(f64, f64)]) -> f64 {
    let crossings: Vec<f64> = history
        .windows(2)
        .filter(|w| (w[0].1 < 0.0) != (w[1].1 < 0.0))
        .map(|w| {
            let ((t0, x0), (t1, x1)) = (w[0], w[1]);
            t0 + (t1 - t0) * x0 / (x0 - x1)
        })
        .collect();
    let n = crossings.len();
    if n < 3 {
        return f64::NAN;
    }
    let mean_k = (n - 1) as f64 / 2.0;
    let mean_t = crossings.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, t) in crossings.iter().enumerate() {
        let dk = k as f64 - mean_k;
        sxy += dk * (t - mean_t);
        sxx += dk * dk;
    }
    2.0 * sxy / sxx
}
