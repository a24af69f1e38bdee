//! Analytic solutions the heat cases are validated against: the error function, Gaussian
//! diffusion, the contact temperature of two semi-infinite bodies and the Neumann solution
//! of the Stefan problem.

use std::f64::consts::PI;

/// The error function `erf(x)`, to about 1e-14 absolute: Maclaurin series for `|x| < 2.5`,
/// `1 - erfc(x)` by its continued fraction beyond.
pub fn erf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x.abs() < 2.5 {
        // erf x = 2/√π Σ (-1)ⁿ x^{2n+1} / (n! (2n+1))
        let x2 = x * x;
        let mut term = x;
        let mut sum = x;
        let mut n = 0.0;
        while term.abs() > 1e-17 * sum.abs() {
            n += 1.0;
            term *= -x2 / n;
            sum += term / (2.0 * n + 1.0);
        }
        2.0 / PI.sqrt() * sum
    } else {
        x.signum() * (1.0 - erfc_cf(x.abs()))
    }
}

/// The complementary error function `erfc(x) = 1 - erf(x)`, accurate in relative terms for
/// large `x` (continued fraction for `x ≥ 2.5`).
pub fn erfc(x: f64) -> f64 {
    if x >= 2.5 { erfc_cf(x) } else { 1.0 - erf(x) }
}

/// `erfc(x)` for `x ≥ 2.5` by the continued fraction
/// `erfc x = e^{-x²}/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + ...))))`, evaluated bottom-up.
fn erfc_cf(x: f64) -> f64 {
    let mut f = x;
    for k in (1..=60).rev() {
        f = x + 0.5 * k as f64 / f;
    }
    (-x * x).exp() / (PI.sqrt() * f)
}

/// Diffusion of a Gaussian in `d` dimensions in free space: the excess temperature
/// `A (σ₀²/σ²)^{d/2} exp(-|x|²/(2σ²))`, `σ² = σ₀² + 2αt`.
pub fn gaussian(amplitude: f64, sigma0: f64, alpha: f64, t: f64, dim: usize, r2: f64) -> f64 {
    let s2 = sigma0 * sigma0 + 2.0 * alpha * t;
    amplitude * (sigma0 * sigma0 / s2).powf(0.5 * dim as f64) * (-0.5 * r2 / s2).exp()
}

/// Effusivity `e = √(k ρ c)` (J/m²/K/s^½).
pub fn effusivity(k: f64, rho: f64, c: f64) -> f64 {
    (k * rho * c).sqrt()
}

/// Contact temperature of two semi-infinite bodies at `t1`, `t2` brought into contact:
/// `(e₁T₁ + e₂T₂)/(e₁ + e₂)`, constant for `t > 0` (Carslaw & Jaeger 1959, §2.15).
pub fn contact_temperature(e1: f64, t1: f64, e2: f64, t2: f64) -> f64 {
    (e1 * t1 + e2 * t2) / (e1 + e2)
}

/// The two-phase Stefan problem of melting (Neumann's solution; Carslaw & Jaeger 1959,
/// §11.2): liquid `0 < x < s(t)`, wall held at `T_w > T_m` at `x = 0`, solid initially at
/// `T_s0 ≤ T_m`, one density. Front `s(t) = 2λ√(α_l t)`; `λ` solves
///
/// ```text
/// St_l / (e^{λ²} erf λ) - St_s / (ν e^{ν²λ²} erfc(νλ)) = λ √π,   ν = √(α_l/α_s),
/// St_l = c_l (T_w - T_m)/L,   St_s = c_s (T_m - T_s0)/L.
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neumann {
    /// Liquid diffusivity `α_l` (m²/s).
    pub alpha_l: f64,
    /// Solid diffusivity `α_s` (m²/s).
    pub alpha_s: f64,
    /// Liquid Stefan number `St_l`.
    pub stefan_l: f64,
    /// Solid Stefan number `St_s` (0: the one-phase problem, solid at `T_m`).
    pub stefan_s: f64,
    /// Wall temperature `T_w` (°C).
    pub t_wall: f64,
    /// Melting point `T_m` (°C).
    pub t_melt: f64,
    /// Initial solid temperature `T_s0` (°C).
    pub t_solid: f64,
    /// The root `λ`.
    pub lambda: f64,
}

impl Neumann {
    /// The solution for liquid `(k_l, c_l)`, solid `(k_s, c_s)`, density `rho`, latent heat
    /// `latent`, wall `t_wall`, melting point `t_melt`, initial solid `t_solid`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        liquid: (f64, f64),
        solid: (f64, f64),
        rho: f64,
        latent: f64,
        t_wall: f64,
        t_melt: f64,
        t_solid: f64,
    ) -> Self {
        let alpha_l = liquid.0 / (rho * liquid.1);
        let alpha_s = solid.0 / (rho * solid.1);
        let stefan_l = liquid.1 * (t_wall - t_melt) / latent;
        let stefan_s = solid.1 * (t_melt - t_solid) / latent;
        let lambda = neumann_lambda(stefan_l, stefan_s, (alpha_l / alpha_s).sqrt());
        Self {
            alpha_l,
            alpha_s,
            stefan_l,
            stefan_s,
            t_wall,
            t_melt,
            t_solid,
            lambda,
        }
    }

    /// Front position `s(t) = 2λ√(α_l t)` (m).
    pub fn front(&self, t: f64) -> f64 {
        2.0 * self.lambda * (self.alpha_l * t).sqrt()
    }

    /// Temperature at `x ≥ 0` and time `t > 0` (°C).
    pub fn temperature(&self, x: f64, t: f64) -> f64 {
        let s = self.front(t);
        let l = self.lambda;
        if x < s {
            self.t_wall
                - (self.t_wall - self.t_melt) * erf(x / (2.0 * (self.alpha_l * t).sqrt())) / erf(l)
        } else {
            let nu = (self.alpha_l / self.alpha_s).sqrt();
            self.t_solid
                + (self.t_melt - self.t_solid) * erfc(x / (2.0 * (self.alpha_s * t).sqrt()))
                    / erfc(nu * l)
        }
    }
}

/// The root `λ > 0` of the Neumann equation (see [`Neumann`]) with `ν = √(α_l/α_s)`, by
/// bisection to round-off (the left side minus the right decreases monotonically in `λ`).
/// `St_s = 0` gives the one-phase equation `λ e^{λ²} erf λ = St_l/√π`.
pub fn neumann_lambda(stefan_l: f64, stefan_s: f64, nu: f64) -> f64 {
    let f = |l: f64| {
        stefan_l / ((l * l).exp() * erf(l))
            - stefan_s / (nu * (nu * nu * l * l).exp() * erfc(nu * l))
            - l * PI.sqrt()
    };
    let mut hi = 1.0;
    while f(hi) > 0.0 {
        hi *= 2.0;
    }
    bisect_decreasing(f, 1e-12, hi)
}

/// The root of `f` in `[lo, hi]` by bisection to round-off (200 halvings at most, stopping at
/// `hi − lo ≤ 1e-15 hi`), for `f` decreasing through zero there (`f(lo) > 0 ≥ f(hi)`).
///
/// ```
/// let r = floe_heat::analytic::bisect_decreasing(|x| 2.0 - x * x, 0.0, 2.0);
/// assert!((r - 2f64.sqrt()).abs() < 1e-14);
/// ```
pub fn bisect_decreasing(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}
