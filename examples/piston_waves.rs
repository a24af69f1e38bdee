//! The piston flume without ice (`scenes/piston_flume.toml`): waves of the paper's piston
//! (S = 0.1 m, T = 1.5 s) over 1.2 m of water, measured by the gauges 4–8 m from the paddle
//! and compared with linear theory (PHYSICS.md §6: H = 0.352 m, λ = 3.428 m).
//!
//! ```text
//! cargo run --release --example piston_waves -- [DX_METRES] [T_END_S] [OUT_DIR]
//! ```
//!
//! Defaults: the scene's Δx (0.04 m), 20 s, `out/piston_waves`. Writes the run's files
//! (`floe run`'s) and `waves.csv` (H and λ measured over the last four periods, theory,
//! relative errors). If a step fails, the fit uses the last four periods before it.

use floe::scenario::analysis::{piston_height_ratio, wave_height_and_length, wavenumber};
use floe::scenario::{Scene, run_scene};

mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scene = Scene::load("piston_flume")?;
    scene.resolution.dx = common::arg(0, "DX_METRES", scene.resolution.dx)?;
    scene.time.t_end = common::arg(1, "T_END_S", 20.0)?;
    let out = common::out_dir(2, "out/piston_waves")?;
    scene.validate()?;
    let summary = run_scene(&scene, &out, &mut [])?;
    if let Some(f) = &summary.failure {
        println!("the run stopped: {f}");
    }
    let piston = scene.piston.clone().ok_or("piston_flume has no piston")?;
    let (period, depth) = (piston.period, scene.water.depth);

    // Gauge records over the last four whole periods.
    let text = std::fs::read_to_string(out.join("probes.csv"))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or("empty probes.csv")?.split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let t_last = rows.last().map_or(0.0, |r| r[0]);
    let t0 = t_last - 4.0 * period;
    if t0 <= 0.0 {
        return Err(format!("only {t_last} s simulated: too short for four periods").into());
    }
    let (mut xs, mut series) = (Vec::new(), Vec::new());
    for x in [4.0, 5.0, 6.0, 7.0, 8.0] {
        let name = format!("eta_x{x}");
        let c = header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("no column {name}"))?;
        let (t, y): (Vec<f64>, Vec<f64>) = rows
            .iter()
            .filter(|r| r[0] > t0)
            .map(|r| (r[0], r[c]))
            .unzip();
        xs.push(x);
        series.push((t, y));
    }
    let (h, lambda) = wave_height_and_length(&xs, &series, period)?;
    let k = wavenumber(period, depth, 9.81);
    let (h_th, l_th) = (
        2.0 * piston.stroke * piston_height_ratio(k, depth),
        2.0 * std::f64::consts::PI / k,
    );
    let rows = [
        ("dx_m", scene.resolution.dx),
        ("window_start_s", t0),
        ("window_end_s", t_last),
        ("H_m", h),
        ("H_linear_theory_m", h_th),
        ("H_rel_error", h / h_th - 1.0),
        ("lambda_m", lambda),
        ("lambda_linear_theory_m", l_th),
        ("lambda_rel_error", lambda / l_th - 1.0),
        ("wall_s", summary.wall_seconds),
    ];
    for (k, v) in &rows {
        println!("{k:>24} = {v:.6}");
    }
    common::write_csv(
        &out.join("waves.csv"),
        "quantity,value",
        rows.iter().map(|(k, v)| format!("{k},{v}")),
    )?;
    println!("wrote {}", out.display());
    Ok(())
}
