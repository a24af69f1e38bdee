//! The piston flume without ice (`scenes/piston_flume.toml`), run coarse: the waves the
//! paper's piston makes have the height of linear theory and the length of a Stokes wave of
//! that height. The study at Δx = 0.05, 0.04 and 0.03 m is in
//! `docs/validation/piston_waves.md`.

use floe_scenario::analysis::{
    gauge_records, piston_height_ratio, stokes_wavenumber, wave_height_and_length, wavenumber,
};
use floe_scenario::{Scene, run_scene};
use std::f64::consts::PI;
use std::path::Path;

/// The coarse flume: `scenes/piston_flume.toml` at Δx = 0.1 m to 10.5 s, gauges at 2, 3 and
/// 4 m, no snapshots or pressure probes.
fn coarse_scene() -> Scene {
    let mut scene = Scene::load("piston_flume").unwrap();
    scene.resolution.dx = 0.1;
    scene.time.t_end = 10.5;
    scene.time.snapshot_interval = 0.0;
    scene.probes.gauges = vec![2.0, 3.0, 4.0];
    scene.probes.pressure.clear();
    scene
}

/// One run of the coarse flume, its viscosity coefficient scaled by `1 + eps`: the wave
/// height and length `(H, λ)` fitted at the gauges over 6–10.5 s.
fn coarse_run(eps: f64) -> (f64, f64) {
    let mut scene = coarse_scene();
    scene.water.artificial_viscosity *= 1.0 + eps;
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("piston_flume_coarse_{eps:e}"));
    let _ = std::fs::remove_dir_all(&out);
    let summary = run_scene(&scene, &out, &mut []).unwrap();
    assert_eq!(summary.failure, None);
    let period = scene.piston.as_ref().unwrap().period;
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let xs = [2.0, 3.0, 4.0];
    let records = gauge_records(&csv, &xs, 6.0, 10.5).unwrap();
    // 0.02 s probes: 225 samples per gauge over the window.
    assert!(records.iter().all(|(t, _)| t.len() >= 220));
    wave_height_and_length(&xs, &records, period).unwrap()
}

/// Δx = 0.1 m (12 particles over the depth, 34 per wavelength), 10.5 s, gauges at 2, 3 and
/// 4 m (past the paddle's evanescent near field, whose share of η is under 1% beyond 2 m),
/// fitted over the three periods 6–10.5 s: after the wave front (group velocity
/// 1.27 m/s) and two periods have passed the last gauge, before anything reflected from the
/// beach (toe at 12 m) is back.
///
/// An ensemble of six runs, the mean compared. At this resolution the piston's stroke is one
/// particle spacing and the run is sensitive to round-off: scaling the viscosity
/// coefficient by `1 + 1e-12` changes one run's H by up to 10% and its λ by up to 13%
/// (eight such runs, k = 0..7: H −3.5% to +7.4% of linear theory, λ −6.1% to +7.2% of
/// Stokes; on a branch with issue 3's wall fixes, H −13.9% to +3.1%; see
/// `docs/validation/piston_waves.md`). The spread is the flow's, not the gauge's: an
/// interpolated gauge (kernel colour 0.5) gives the same figures to 1.5%. So the members
/// differ only in that factor, `1 + k·1e-12`, k = 0..5, and the test checks their means,
/// whose spread is the members' over √6.
///
/// Tolerances:
/// - mean H within 10% of linear theory (0.352 m), the tolerance. Linear theory is
///   an upper bound here (H/λ ≈ 0.1), and the gauge reads η to ±Δx/2, a cell quantisation
///   that averages out of the first harmonic (`tests/it/analysis.rs`). At Δx = 0.04 m over
///   4–8 m a single run measured −2.6%. With the divergence-free PPE source alone
///   (`water.density_blend = 0`) a run measured −30%: the water next to the paddle
///   compresses instead of lifting the surface.
/// - mean λ within 5% of the third-order Stokes wavelength of a wave of the member's
///   measured height (3.70 m for H = 0.34 m, 8% longer than the linear 3.428 m: ka ≈ 0.3 is
///   steep). Not 3%: three gauges over 2 m of a record quantised to a third of the amplitude
///   give the phase slope to a few per cent. Linear theory's λ lies 7.5% below Stokes' and
///   would fail.
#[test]
fn coarse_piston_flume_makes_linear_height_and_stokes_length() {
    let members: Vec<(f64, f64)> = std::thread::scope(|s| {
        let runs: Vec<_> = (0..6)
            .map(|k| s.spawn(move || coarse_run(k as f64 * 1e-12)))
            .collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    });
    let scene = coarse_scene();
    let piston = scene.piston.clone().unwrap();
    let (period, depth, g) = (piston.period, scene.water.depth, 9.81);
    let k = wavenumber(period, depth, g);
    let h_linear = 2.0 * piston.stroke * piston_height_ratio(k, depth);
    let (mut h_sum, mut l_sum) = (0.0, 0.0);
    for (h, lambda) in &members {
        let l_stokes = 2.0 * PI / stokes_wavenumber(period, depth, *h, g);
        println!(
            "member: H = {h:.4} m ({:+.2}% of linear), λ = {lambda:.4} m ({:+.2}% of Stokes)",
            100.0 * (h / h_linear - 1.0),
            100.0 * (lambda / l_stokes - 1.0)
        );
        h_sum += h / h_linear;
        l_sum += lambda / l_stokes;
    }
    let n = members.len() as f64;
    let (h_ratio, l_ratio) = (h_sum / n, l_sum / n);
    println!("mean: H/linear {h_ratio:.4}, λ/Stokes {l_ratio:.4}");
    assert!(
        (h_ratio - 1.0).abs() <= 0.10,
        "mean H {h_ratio:.4} of linear theory ({h_linear:.4} m)"
    );
    assert!(
        (l_ratio - 1.0).abs() <= 0.05,
        "mean λ {l_ratio:.4} of Stokes (3rd order), linear {:.4} m",
        2.0 * PI / k
    );
}
