//! Wave analysis: linear theory gives PHYSICS.md §6's numbers for the paper's flume, and the
//! gauge fit recovers the height and length of a synthetic progressive wave.

use approx::assert_relative_eq;
use floe_scenario::analysis::{harmonic, piston_height_ratio, wave_height_and_length, wavenumber};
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
