//! Wave analysis: linear theory gives PHYSICS.md §6's numbers for the paper's flume, the
//! gauge fit recovers the height and length of a synthetic progressive wave, and so does the
//! whole chain of particle gauges and fit on water particles under that wave's surface.

use approx::assert_relative_eq;
use floe_isph::Fluid;
use floe_kernel::{ParticleSet, Vector};
use floe_scenario::analysis::{harmonic, piston_height_ratio, wave_height_and_length, wavenumber};
use floe_scenario::probes::gauge_elevation;
use std::f64::consts::PI;

/// PHYSICS.md §6: T = 1.5 s, d = 1.2 m → k = 1.833 /m, kd = 2.200, λ = 3.428 m,
/// H/(2S) = 1.761, H = 0.352 m for S = 0.1 m (each to the digits quoted there).
#[test]
fn linear_theory_of_the_paper_flume() {
    let k = wavenumber(1.5, 1.2, 9.81);
    assert!((k - 1.833).abs() < 5e-4, "k = {k}");
    assert!((k * 1.2 - 2.200).abs() < 5e-4);
    assert!((2.0 * PI / k - 3.428).abs() < 5e-4);
    let ratio = piston_height_ratio(k, 1.2);
    assert!((ratio - 1.761).abs() < 5e-4, "{ratio}");
    assert!((2.0 * 0.1 * ratio - 0.352).abs() < 5e-4);
    // Dispersion relation satisfied to round-off; shallow-water limit k d → 0: H/2S → k d.
    let w = 2.0 * PI / 1.5;
    assert_relative_eq!(9.81 * k * (k * 1.2).tanh(), w * w, max_relative = 1e-13);
    let ks = wavenumber(60.0, 0.1, 9.81);
    assert_relative_eq!(piston_height_ratio(ks, 0.1), ks * 0.1, max_relative = 1e-3);
}

/// A progressive wave `η = H/2 cos(ωt − kx)` plus a mean level, sampled at 0.02 s over
/// whole periods at five gauges: H and λ come back to round-off (the fit is exact for a
/// pure harmonic over whole periods), and a second harmonic of 20% does not change them by
/// more than its leakage over a non-integer window (none here: 6 whole periods).
#[test]
fn gauge_fit_recovers_a_progressive_wave() {
    let (h, lambda, period) = (0.352, 3.428, 1.5);
    let (k, w) = (2.0 * PI / lambda, 2.0 * PI / period);
    let xs = [4.0, 5.0, 6.0, 7.0, 8.0];
    let t: Vec<f64> = (0..450).map(|i| 10.0 + i as f64 * 0.02).collect();
    let series: Vec<_> = xs
        .iter()
        .map(|&x| {
            let y = t
                .iter()
                .map(|&t| {
                    0.01 + 0.5 * h * (w * t - k * x).cos()
                        + 0.2 * 0.5 * h * (2.0 * (w * t - k * x)).cos()
                })
                .collect();
            (t.clone(), y)
        })
        .collect();
    let (hm, lm) = wave_height_and_length(&xs, &series, period).unwrap();
    assert_relative_eq!(hm, h, max_relative = 1e-9);
    assert_relative_eq!(lm, lambda, max_relative = 1e-9);
    let (a, phi) = harmonic(&t, &series[0].1, w).unwrap();
    assert_relative_eq!(a, 0.5 * h, max_relative = 1e-9);
    assert_relative_eq!((phi + k * 4.0).rem_euclid(2.0 * PI), 0.0, epsilon = 1e-9);
    assert!(wave_height_and_length(&xs[..1], &series[..1], period).is_err());
    assert!(harmonic(&t[..2], &series[0].1[..2], w).is_err());
}

/// The whole gauge chain on particles: water on the lattice (Δx = 1 cm) under the surface of
/// a progressive wave `η = H/2 cos(ωt − kx)` (H = 0.352 m, λ = 3.428 m, T = 1.5 s, d = 1.2 m),
/// sampled by [`gauge_elevation`] at 4–8 m every 0.02 s over four periods, then fitted by
/// [`wave_height_and_length`]. The gauge reads the lattice surface, which lies within
/// `Δx/2` (plus the slope over the `±Δx` window, `k H/2 · Δx = 3 mm`) of `η`; that
/// quantisation error is not harmonic and averages out of the first harmonic, so H comes
/// back within 2% (`Δx / H` = 2.8%, the worst case of a systematic one-cell error would be
/// about that) and λ within 0.5% (the phase of a cell-quantised record is unbiased).
#[test]
fn gauges_on_particles_measure_a_known_wave() {
    let (h, lambda, period, depth, dx) = (0.352, 3.428, 1.5, 1.2, 0.01);
    let (k, w) = (2.0 * PI / lambda, 2.0 * PI / period);
    let xs = [4.0, 5.0, 6.0, 7.0, 8.0];
    // Only the columns near the gauges: the gauge looks within Δx of x.
    let columns: Vec<f64> = xs
        .iter()
        .flat_map(|&x| (-3..3).map(move |c| x + (c as f64 + 0.5) * dx))
        .collect();
    let times: Vec<f64> = (0..300).map(|i| i as f64 * 0.02).collect();
    let mut series = vec![(Vec::new(), Vec::new()); xs.len()];
    for &t in &times {
        let points: Vec<Vector<2>> = columns
            .iter()
            .flat_map(|&x| {
                let top = depth + 0.5 * h * (w * t - k * x).cos();
                (0..)
                    .map(move |j| (j as f64 + 0.5) * dx)
                    .take_while(move |&y| y <= top)
                    .map(move |y| Vector::<2>::new(x, y))
            })
            .collect();
        let fluid = Fluid::new(ParticleSet::from_lattice(points, dx, 1000.0).unwrap()).unwrap();
        for (g, &x) in xs.iter().enumerate() {
            let eta = gauge_elevation(&fluid, x, dx, depth);
            let exact = 0.5 * h * (w * t - k * x).cos();
            assert!((eta - exact).abs() <= 0.5 * dx + 0.5 * h * k * dx + 1e-12);
            series[g].0.push(t);
            series[g].1.push(eta);
        }
    }
    let (hm, lm) = wave_height_and_length(&xs, &series, period).unwrap();
    assert_relative_eq!(hm, h, max_relative = 0.02);
    assert_relative_eq!(lm, lambda, max_relative = 0.005);
}
