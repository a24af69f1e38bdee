//! The linear potential-flow heave of a box floating in a closed tank: the reference for the
//! floating box's heave period ([`super::tank_heave`]). A finite-volume solution of the same
//! problem (session 18, 2.5 mm cells) agrees with it to 0.3% on the periods of the
//! floating-box cases.
//!
//! Heave at frequency `ω` with unit velocity, the tank `2ℓ` wide and `D` deep, the box `2b`
//! wide at draft `T` in its middle (symmetric about `x = 0`, solved on `x ≥ 0`); linear free
//! surface `φ_z = K φ`, `K = ω²/g`; no flux through the walls, the floor and the box's
//! sides; `φ_z = 1` on the box's bottom. Matched eigenfunction expansions:
//!
//! - under the box (`0 ≤ x ≤ b`, `−D ≤ z ≤ −T`, depth `d = D − T`):
//!   `φ = ((z + D)² − x²)/(2d) + Σ_n a_n cosh(λ_n x)/cosh(λ_n b) cos(λ_n (z + D))`, `λ_n = nπ/d`;
//! - beside it (`b ≤ x ≤ ℓ`): `φ = Σ_m c_m χ_m(x)/χ_m(b) Z_m(z)`, with the propagating mode
//!   `Z_0 = cosh(k_0 (z + D))`, `K = k_0 tanh(k_0 D)`, `χ_0 = cos(k_0 (x − ℓ))`, and the
//!   evanescent ones `Z_m = cos(k_m (z + D))`, `K = −k_m tan(k_m D)`, `χ_m = cosh(k_m (x − ℓ))`;
//! - at `x = b`: `φ` continuous over `−D ≤ z ≤ −T` (projected on `cos(λ_n (z + D))`), `φ_x`
//!   continuous there and zero on the box's side (projected on `Z_m` over the depth).
//!
//! The added mass is `A(ω) = ρ ∫ φ(x, −T) dx` over the bottom, and the natural frequencies
//! solve `ω² (M + A(ω)) = ρ g 2b` (`M` the box's mass per length). In a closed tank `A` is
//! real (nothing radiates away) and has poles at the sloshing frequencies with the box held.

use nalgebra::{DMatrix, DVector};

/// `sin(x L)/x`, `L` at `x = 0`.
fn sinc(x: f64, length: f64) -> f64 {
    if (x * length).abs() < 1e-12 {
        length
    } else {
        (x * length).sin() / x
    }
}

/// The root of an increasing `f` on `(lo, hi)` by bisection.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The heave added mass per unit length (kg/m) of a box of beam `2b` and draft `t` in the
/// middle of a closed tank `2ℓ` wide and `depth` deep, at frequency `omega` (rad/s), with
/// `modes` terms in each expansion (module docs). `NaN` at a sloshing frequency.
pub(super) fn added_mass(
    half_width: f64,
    depth: f64,
    b: f64,
    t: f64,
    omega: f64,
    modes: usize,
) -> f64 {
    let (rho, g) = (1000.0, 9.81);
    let (l, big_d) = (half_width, depth);
    let d = big_d - t;
    let k_fs = omega * omega / g;
    let k0 = bisect(0.0, k_fs + 1.0 / big_d + 1.0, |k| {
        k * (k * big_d).tanh() - k_fs
    });
    // Outer vertical modes over s = z + D ∈ [0, D], normalised by their value's scale.
    let k: Vec<f64> = (0..modes)
        .map(|m| {
            if m == 0 {
                k0
            } else {
                let (lo, hi) = (
                    (m as f64 - 0.5) * std::f64::consts::PI / big_d,
                    m as f64 * std::f64::consts::PI / big_d,
                );
                bisect(lo + 1e-12 / big_d, hi, |k| k * (k * big_d).tan() + k_fs)
            }
        })
        .collect();
    // cosh(k₀ s)/cosh(k₀ D) and sinh(k₀ s)/cosh(k₀ D) without overflow.
    let e = |x: f64| x.exp();
    let norm = 1.0 + e(-2.0 * k0 * big_d);
    let cosh0 = |s: f64| (e(k0 * (s - big_d)) + e(-k0 * (s + big_d))) / norm;
    let sinh0 = |s: f64| (e(k0 * (s - big_d)) - e(-k0 * (s + big_d))) / norm;
    // L_nm = ∫₀ᵈ cos(λ_n s) Z_m(s) ds.
    let projection = |lam: f64, m: usize| {
        if m == 0 {
            (k0 * sinh0(d) * (lam * d).cos() + lam * cosh0(d) * (lam * d).sin())
                / (k0 * k0 + lam * lam)
        } else {
            0.5 * (sinc(k[m] - lam, d) + sinc(k[m] + lam, d))
        }
    };
    // N_m = ∫₀ᴰ Z_m², P_m = ∫₀ᵈ Z_m.
    let norm_sq = |m: usize| {
        if m == 0 {
            0.5 * big_d * (1.0 - (k0 * big_d).tanh().powi(2)) + 0.5 * (k0 * big_d).tanh() / k0
        } else {
            0.5 * big_d + (2.0 * k[m] * big_d).sin() / (4.0 * k[m])
        }
    };
    let mean = |m: usize| if m == 0 { sinh0(d) / k0 } else { sinc(k[m], d) };
    // χ_m'(b)/χ_m(b).
    let ratio: Vec<f64> = (0..modes)
        .map(|m| {
            if m == 0 {
                k[0] * (k[0] * (l - b)).tan()
            } else {
                -k[m] * (k[m] * (l - b)).tanh()
            }
        })
        .collect();
    let lambda = |n: usize| n as f64 * std::f64::consts::PI / d;
    // Unknowns: a_0 … a_{N−1}, then c_0 … c_{N−1}.
    let n = modes;
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let mut r = DVector::<f64>::zeros(2 * n);
    for i in 0..n {
        let lam = lambda(i);
        for m in 0..n {
            let l_im = projection(lam, m);
            // Continuity of φ, projected on Y_i: Σ_m c_m L_im − a_i ‖Y_i‖² = Q_i.
            a[(i, n + m)] = l_im;
            // Continuity of φ_x, projected on Z_m: c_m r_m N_m − Σ_i a_i λ_i tanh(λ_i b) L_im.
            a[(n + m, i)] = -lam * (lam * b).tanh() * l_im;
        }
        a[(i, i)] = -if i == 0 { d } else { 0.5 * d };
        // Q_i = ∫₀ᵈ (s² − b²)/(2d) cos(λ_i s) ds.
        r[i] = if i == 0 {
            (d * d * d / 3.0 - b * b * d) / (2.0 * d)
        } else {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            sign / (lam * lam)
        };
    }
    for m in 0..n {
        a[(n + m, n + m)] = ratio[m] * norm_sq(m);
        r[n + m] = -(b / d) * mean(m);
    }
    let Some(x) = a.lu().solve(&r) else {
        return f64::NAN;
    };
    // ∫₀ᵇ φ(x, −T) dx: the particular part and the inner modes (Y_n(d) = (−1)ⁿ).
    let mut integral = (d * d * b - b.powi(3) / 3.0) / (2.0 * d);
    for i in 0..n {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        let width = if i == 0 {
            b
        } else {
            (lambda(i) * b).tanh() / lambda(i)
        };
        integral += x[i] * sign * width;
    }
    2.0 * rho * integral
}

/// The lowest natural heave frequency (rad/s) and the added mass there (kg/m) of a box of
/// beam `2b`, draft `t` and mass `mass` per length in the middle of a closed tank `2ℓ`
/// wide and `depth` deep: the lowest root of `ω² (M + A(ω)) − ρ g 2b`, bracketed on a scan
/// of `ω` and bisected (a sign change at a pole of `A` is told apart by the size of the
/// residual there). `None` if the scan finds none.
pub(super) fn lowest_heave(
    half_width: f64,
    depth: f64,
    b: f64,
    t: f64,
    mass: f64,
    modes: usize,
) -> Option<(f64, f64)> {
    let stiffness = 1000.0 * 9.81 * 2.0 * b;
    let f = |w: f64| w * w * (mass + added_mass(half_width, depth, b, t, w, modes)) - stiffness;
    let top = 4.0 * (stiffness / mass).sqrt();
    let steps = 400;
    let mut lo = (0.01 * top, f(0.01 * top));
    for i in 2..=steps {
        let w = top * i as f64 / steps as f64;
        let hi = (w, f(w));
        if lo.1.is_finite() && hi.1.is_finite() && lo.1 < 0.0 && hi.1 >= 0.0 {
            let root = bisect(lo.0, hi.0, f);
            if f(root).abs() < 1e-6 * stiffness {
                return Some((root, added_mass(half_width, depth, b, t, root, modes)));
            }
        }
        lo = hi;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Low-frequency limit: in a closed tank the water the box lifts comes from the free
    /// surface beside it, whose level falls by `2b ζ/(2ℓ − 2b)`; the pressure under the box
    /// falls with it, a stiffness `ρ g (2b)²/(2ℓ − 2b)` that the added mass carries as
    /// `ω² A(ω) → −ρ g (2b)²/(2ℓ − 2b)` (the test's box: −981 N/m² at `ω → 0`).
    #[test]
    fn low_frequency_added_mass_is_the_free_surface_s_stiffness() {
        let (l, depth, b, t) = (0.3, 0.2, 0.1, 0.05);
        let stiffness = 1000.0 * 9.81 * (2.0 * b) * (2.0 * b) / (2.0 * (l - b));
        for w in [0.05, 0.1] {
            let a = added_mass(l, depth, b, t, w, 30);
            assert!(
                (w * w * a / -stiffness - 1.0).abs() < 0.01,
                "ω = {w}: ω² A = {}",
                w * w * a
            );
        }
    }

    /// The expansions converge: 20 and 40 modes agree to 0.2% on the added mass at the
    /// floating box's heave frequency, and the lowest heave frequencies to 0.05%.
    #[test]
    fn added_mass_converges_with_the_modes() {
        let (l, depth, b, t) = (0.3, 0.2, 0.1, 0.05);
        let (a20, a40) = (
            added_mass(l, depth, b, t, 8.8, 20),
            added_mass(l, depth, b, t, 8.8, 40),
        );
        assert!((a20 / a40 - 1.0).abs() < 2e-3, "{a20} vs {a40}");
        let (w20, _) = lowest_heave(l, depth, b, t, 10.0, 20).unwrap();
        let (w40, _) = lowest_heave(l, depth, b, t, 10.0, 40).unwrap();
        assert!((w20 / w40 - 1.0).abs() < 5e-4, "{w20} vs {w40}");
    }
}
