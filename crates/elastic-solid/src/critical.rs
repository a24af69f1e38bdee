//! The critical step of the kick–drift–kick sub-step ([`ElasticBody`](crate::ElasticBody)).
//!
//! Linearised about its reference configuration, the body is `M ü + C u̇ + K u = 0`. The
//! sub-step evaluates the damping with the half-kicked velocity, so one mode of frequency
//! `ω` and damping ratio `ζ` (`2ζω = c`) advances `(u, h v)` by the matrix
//! `[[1 − Ω², 1 − 2ζΩ], [−Ω², 1 − 2ζΩ]]`, `Ω = ω Δt`: trace `2 − Ω² − 2ζΩ`, determinant
//! `1 − 2ζΩ`. Its eigenvalues stay in the unit disc (Jury's test) while
//! `Ω ≤ 2(√(1 + ζ²) − ζ)`; without damping this is the familiar `ω Δt ≤ 2`.
//!
//! `ω²_max`, the largest eigenvalue of `M⁻¹K`, comes from Lanczos iterations in the mass
//! inner product (`M⁻¹K` is self-adjoint there because the forces are the gradient of an
//! energy), the eigenvalue of the tridiagonal matrix by Sturm-sequence bisection. A Ritz
//! value never exceeds the true eigenvalue; the iterations stop when it changes by less
//! than [`RITZ_TOLERANCE`] between checks.

use floe_kernel::Vector;

/// Lanczos steps at most.
pub const MAX_LANCZOS_STEPS: usize = 200;
/// Relative change of the largest Ritz value, between checks ten steps apart, that stops
/// the iterations.
pub const RITZ_TOLERANCE: f64 = 1e-4;

/// `2(√(1 + ζ²) − ζ) / ω` with `2ζω = damping` (1/s): the largest stable sub-step for the
/// mode `ω = √omega2`. Infinite for `omega2 = 0`.
///
/// ```
/// use floe_elastic::critical::damped_limit;
/// assert!((damped_limit(4.0, 0.0) - 1.0).abs() < 1e-15); // ω = 2: Δt ≤ 2/ω
/// // ζ = 0.75 at ω = 1: 2(1.25 − 0.75) = 1
/// assert!((damped_limit(1.0, 1.5) - 1.0).abs() < 1e-15);
/// ```
pub fn damped_limit(omega2: f64, damping: f64) -> f64 {
    if omega2 <= 0.0 {
        return f64::INFINITY;
    }
    let omega = omega2.sqrt();
    let zeta = damping / (2.0 * omega);
    2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / omega
}

/// The largest eigenvalue of an operator `A` self-adjoint in `⟨u, w⟩ = Σ_a m_a u_a·w_a`, by
/// Lanczos from `start` (zero where `A` is not to act: those entries stay zero if `apply`
/// keeps them so). `apply(u, out)` writes `A u`. Zero for a zero `start`.
///
/// # Errors
/// Whatever `apply` returns.
pub fn largest_eigenvalue<const D: usize, E>(
    mass: &[f64],
    start: Vec<Vector<D>>,
    mut apply: impl FnMut(&[Vector<D>], &mut Vec<Vector<D>>) -> Result<(), E>,
) -> Result<f64, E> {
    let dot = |u: &[Vector<D>], w: &[Vector<D>]| -> f64 {
        u.iter()
            .zip(w)
            .zip(mass)
            .map(|((u, w), m)| m * u.dot(w))
            .sum()
    };
    let norm = dot(&start, &start).sqrt();
    if norm == 0.0 || !norm.is_finite() {
        return Ok(0.0);
    }
    let mut q: Vec<Vector<D>> = start.iter().map(|u| u / norm).collect();
    let mut previous = vec![Vector::<D>::zeros(); q.len()];
    let mut w = Vec::with_capacity(q.len());
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let mut last = 0.0;
    for step in 1..=MAX_LANCZOS_STEPS {
        apply(&q, &mut w)?;
        let b_prev = beta.last().copied().unwrap_or(0.0);
        for (w, p) in w.iter_mut().zip(&previous) {
            *w -= p * b_prev;
        }
        let a = dot(&w, &q);
        for (w, q) in w.iter_mut().zip(&q) {
            *w -= q * a;
        }
        alpha.push(a);
        let b = dot(&w, &w).sqrt();
        if step % 10 == 0 || b <= 1e-12 * a.abs() {
            let ritz = tridiagonal_largest(&alpha, &beta);
            if b <= 1e-12 * a.abs() || (ritz - last).abs() <= RITZ_TOLERANCE * ritz.abs() {
                return Ok(ritz);
            }
            last = ritz;
        }
        beta.push(b);
        std::mem::swap(&mut previous, &mut q);
        q.clear();
        q.extend(w.iter().map(|w| w / b));
    }
    Ok(tridiagonal_largest(&alpha, &beta[..alpha.len() - 1]))
}

/// The largest eigenvalue of the symmetric tridiagonal matrix with diagonal `a` and
/// off-diagonal `b` (`b.len() + 1 == a.len()`), by bisection on the Sturm count (the
/// negative pivots of `T − x I`) inside the Gershgorin bounds.
///
/// ```
/// use floe_elastic::critical::tridiagonal_largest;
/// // [[2, 1], [1, 2]] has eigenvalues 1 and 3.
/// assert!((tridiagonal_largest(&[2.0, 2.0], &[1.0]) - 3.0).abs() < 1e-12);
/// ```
pub fn tridiagonal_largest(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len();
    let radius = |i: usize| {
        let left = if i > 0 { b[i - 1].abs() } else { 0.0 };
        let right = if i + 1 < n { b[i].abs() } else { 0.0 };
        left + right
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, a) in a.iter().enumerate() {
        lo = lo.min(a - radius(i));
        hi = hi.max(a + radius(i));
    }
    // Eigenvalues below x.
    let below = |x: f64| {
        let (mut count, mut d) = (0, 1.0);
        for i in 0..n {
            let off = if i > 0 { b[i - 1] * b[i - 1] } else { 0.0 };
            d = a[i] - x - if i > 0 { off / d } else { 0.0 };
            if d == 0.0 {
                d = -f64::EPSILON * (x.abs() + f64::MIN_POSITIVE);
            }
            if d < 0.0 {
                count += 1;
            }
        }
        count
    };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if below(mid) == n {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of `n` masses `m` between fixed ends, springs `k`: `M⁻¹K` has the eigenvalues
    /// `(4k/m) sin²(jπ / (2(n + 1)))`, the largest ones a tight cluster (a hard case).
    #[test]
    fn lanczos_finds_the_largest_eigenvalue_of_a_spring_chain() {
        let (n, m, k) = (400, 2.0, 3.0);
        let mass = vec![m; n];
        let start: Vec<Vector<1>> = (0..n)
            .map(|i| Vector::<1>::new(((i * 7919) % 101) as f64 / 101.0 - 0.5))
            .collect();
        let lambda = largest_eigenvalue(&mass, start, |u, out| {
            out.clear();
            out.extend((0..n).map(|i| {
                let left = if i > 0 { u[i - 1][0] } else { 0.0 };
                let right = if i + 1 < n { u[i + 1][0] } else { 0.0 };
                Vector::<1>::new(k * (2.0 * u[i][0] - left - right) / m)
            }));
            Ok::<(), ()>(())
        })
        .unwrap();
        let s = (n as f64 * std::f64::consts::PI / (2.0 * (n + 1) as f64)).sin();
        let exact = 4.0 * k / m * s * s;
        // A Ritz value never exceeds the eigenvalue; the step is `2/ω`, so a relative
        // error e in λ is e/2 in the step, well inside the body's 0.9 fraction.
        assert!(lambda <= exact * (1.0 + 1e-12), "{lambda} > {exact}");
        approx::assert_relative_eq!(lambda, exact, max_relative = 2e-3);
    }

    #[test]
    fn the_damped_limit_is_the_jury_bound() {
        // At the limit the one-mode amplification matrix has an eigenvalue of modulus one,
        // just below it none above, just above one outside the unit disc.
        let spectral_radius = |omega: f64, zeta: f64, dt: f64| {
            let o = omega * dt;
            let (tr, det) = (2.0 - o * o - 2.0 * zeta * o, 1.0 - 2.0 * zeta * o);
            let disc = tr * tr - 4.0 * det;
            if disc >= 0.0 {
                ((tr.abs() + disc.sqrt()) / 2.0).max(((tr.abs() - disc.sqrt()) / 2.0).abs())
            } else {
                det.sqrt()
            }
        };
        for (omega, damping) in [(1.0, 0.0), (3.0e4, 1.8e4), (50.0, 6.5)] {
            let dt = damped_limit(omega * omega, damping);
            let zeta = damping / (2.0 * omega);
            assert!(spectral_radius(omega, zeta, dt * (1.0 - 1e-6)) <= 1.0 + 1e-9);
            assert!(spectral_radius(omega, zeta, dt * (1.0 + 1e-3)) > 1.0 + 1e-6);
        }
        assert_eq!(damped_limit(0.0, 1.0), f64::INFINITY);
    }
}
