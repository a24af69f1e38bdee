//! The elastic gate of Antoci, Gallati & Sibilla (2007): a 0.1 m × 0.14 m water column
//! pushes open a rubber gate 0.079 m × 0.005 m clamped at its top (ρ_s = 1100 kg/m³).
//! Default material: the paper's own `E = 12 MPa`, `ν = 0.4`. The experiment's gate-tip
//! peaks, read from the paper's plots, are ≈ 40 mm horizontal and 12–15 mm vertical;
//! another SPH code gives 45.8 mm / 19.6 mm at E = 7.8 MPa.
//!
//! ```text
//! cargo run --release --example elastic_gate -- [N_THICK=3] [E=12e6] [NU=0.4] [T_END=0.4] [RELAXATION=0.3] [OUT_DIR] [ITERATIONS=1] [GRADIENT=linear] [ALPHA=5] [CLAMP=particles] [BASIN=open] [UPDATE=aitken] [TOLERANCE=1e-3] [VELOCITY=end]
//! ```
//! `GRADIENT`, `ALPHA` and `CLAMP` are the gate's reference gradient, hourglass coefficient
//! and clamp model as in the `hydrostatic_plate` example; `BASIN` the `x` (m) of a wall that
//! closes the floor for long runs (`open`: the experiment's floor, ending at 0.5 m);
//! `UPDATE` (`aitken` or `quasi-newton`), `TOLERANCE` and `VELOCITY` (`end` or `mean`) the
//! coupling iterations' interface update, relative velocity tolerance and the structure's
//! velocity they match (`floe_coupling::CouplingIterations`).
//! Writes `tip.csv` (t, horizontal and vertical tip displacement, closest approaches; a row
//! per step, written as the run goes so that a stopped run keeps what it reached),
//! `checkpoint.bin` (the whole state, every five minutes of wall time and at the end) and
//! `summary.csv` (peaks and closest approaches over the whole `tip.csv`, how far the run got,
//! the error that stopped it if any, cost). Run again with the same arguments into the same
//! `OUT_DIR`, it continues from the checkpoint bit for bit (a larger `T_END` extends a run);
//! a checkpoint of other arguments is refused.
//!
//! ```text
//! cargo run --release --example elastic_gate -- --plot PNG LABEL=RUN_DIR [LABEL=RUN_DIR ...]
//! ```
//! draws the tip displacements of earlier runs (their `tip.csv`) over time, with the
//! experiment's and the other SPH code's peaks as levels.

mod common;
#[path = "common/coupling.rs"]
mod coupling;
#[path = "common/csv_stream.rs"]
mod csv_stream;
use floe::scenario::plot;
#[path = "common/resume.rs"]
mod resume;
#[path = "common/solid.rs"]
mod solid;

use floe::coupling::Simulation;
use floe::coupling::cases::{ElasticGate, GateSample, elastic_gate_with};
use floe::kernel::CubicSpline;
use std::path::Path;

/// The columns of `tip.csv`.
const TIP_HEADER: &str = "t,dx,dy,coupling_iterations,fluid_gate_gap,fluid_wall_gap,gate_wall_gap";

/// The experiment's peak tip displacements read from Antoci et al.'s plots (mm; the vertical
/// one the middle of its 12–15 mm) and another SPH code's at `E = 7.8 MPa`.
const PEAKS: [(&str, f64, f64); 2] = [
    ("experiment", 40.0, 13.5),
    ("other SPH, 7.8 MPa", 45.8, 19.6),
];

/// `--plot PNG LABEL=DIR …`: the runs' `tip.csv` as two panels (horizontal, vertical).
fn plot_runs(png: &str, runs: &[String]) -> Result<(), Box<dyn std::error::Error>> {
    let mut panels = ["horizontal", "vertical"].map(|what| plot::Panel {
        title: format!("Elastic gate: {what} tip displacement"),
        x_label: "t (s)".into(),
        y_label: format!("{what} displacement (mm)"),
        log_x: false,
        log_y: false,
        series: Vec::new(),
    });
    let mut t_end = 0.0_f64;
    for (style, run) in runs.iter().enumerate() {
        let (label, dir) = run
            .split_once('=')
            .ok_or_else(|| format!("'{run}': give LABEL=RUN_DIR"))?;
        let mut columns = [Vec::new(), Vec::new()];
        for [t, dx, dy, ..] in resume::read_rows::<7>(&Path::new(dir).join("tip.csv"))? {
            t_end = t_end.max(t);
            columns[0].push((t, 1e3 * dx));
            columns[1].push((t, 1e3 * dy));
        }
        for (panel, points) in panels.iter_mut().zip(columns) {
            panel.series.push(plot::Series {
                name: label.to_string(),
                points,
                style,
            });
        }
    }
    for (k, (name, px, py)) in PEAKS.iter().enumerate() {
        for (panel, level) in panels.iter_mut().zip([px, py]) {
            panel.series.push(plot::Series {
                name: format!("{name} peak"),
                points: vec![(0.0, *level), (t_end, *level)],
                style: runs.len() + k,
            });
        }
    }
    plot::line_plot(Path::new(png), 2, &panels)?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--plot") {
        let png = args.get(1).ok_or("--plot needs the PNG's path")?;
        return plot_runs(png, &args[2..]);
    }
    let n_thick: usize = common::arg(0, "N_THICK", 3)?;
    let youngs_modulus: f64 = common::arg(1, "E", 12e6)?;
    let poisson_ratio: f64 = common::arg(2, "NU", 0.4)?;
    let t_end: f64 = common::arg(3, "T_END", 0.4)?;
    let relaxation: f64 = common::arg(4, "RELAXATION", 0.3)?;
    let out = common::out_dir(5, "out/elastic_gate")?;
    let solid = solid::params(7)?;
    let basin = match common::arg(10, "BASIN", "open".to_string())?.as_str() {
        "open" => None,
        x => Some(
            x.parse::<f64>()
                .map_err(|e| format!("BASIN = '{x}': {e} (give metres or open)"))?,
        ),
    };
    let coupling = coupling::iterations(6, 11)?;
    let case = ElasticGate {
        n_thick,
        youngs_modulus,
        poisson_ratio,
        t_end,
        relaxation,
        coupling,
        solid,
        basin,
    };
    let tip_path = out.join("tip.csv");
    let identity = resume::identity(&ElasticGate { t_end: 0.0, ..case });
    let (mut recording, resumed) = resume::Recording::open(
        &tip_path,
        TIP_HEADER,
        &out.join("checkpoint.bin"),
        "elastic_gate",
        identity,
        t_end,
    )?;
    let resumed_from = resumed.as_ref().map_or(0.0, |c| c.simulation.time);
    let mut on_step = |sim: &Simulation<CubicSpline<2>, 2>, s: &GateSample| {
        let row = format!(
            "{:.6},{:.6e},{:.6e},{},{:.4},{:.4},{:.4}",
            s.t, s.dx, s.dy, s.iterations, s.gaps.fluid_solid, s.gaps.fluid_wall, s.gaps.solid_wall
        );
        recording.row(sim, s.t, &row)
    };
    let run = elastic_gate_with(&case, resumed.as_ref().map(|c| &c.simulation), &mut on_step)?;
    // The whole run's figures, from its whole record.
    let tip = resume::read_rows::<7>(&tip_path)?;
    let fold =
        |k: usize, start: f64, f: fn(f64, f64) -> f64| tip.iter().map(|r| r[k]).fold(start, f);
    let (px, py) = (fold(1, 0.0, f64::max), fold(2, 0.0, f64::max));
    let reached = tip.last().map_or(0.0, |r| r[0]);
    let iterations = fold(3, 0.0, |a, b| a + b) / tip.len().max(1) as f64;
    let max_iterations = fold(3, 0.0, f64::max);
    let (fluid_gate, fluid_wall) = (fold(4, 1.0, f64::min), fold(5, 1.0, f64::min));
    println!(
        "{n_thick} across, E = {youngs_modulus:.3e} Pa, ν = {poisson_ratio}, ω = {relaxation}, \
         {:?} gradient, α = {}, {:?} clamp ({:?} particles): reached t = {reached:.4} s; \
         peak tip displacement {:.1} mm horizontal, {:.1} mm vertical; coupling iterations ({:?}, tolerance {:e}) {iterations:.1} per step (most \
         {max_iterations}); closest water to gate {fluid_gate:.3} Δx, to walls {fluid_wall:.3} Δx; {:.1} s from t = {resumed_from:.4} s{}",
        solid.gradient,
        solid.hourglass,
        solid.clamp,
        run.particles,
        1e3 * px,
        1e3 * py,
        coupling.update,
        coupling.tolerance,
        run.wall_seconds,
        run.stopped
            .as_deref()
            .map_or(String::new(), |e| format!("; stopped: {e}"))
    );
    common::write_csv(
        &out.join("summary.csv"),
        "n_thick,E,nu,relaxation,update,tolerance,gradient,alpha,clamp,basin,t_end,reached_t,peak_dx,peak_dy,closest_fluid_gate,closest_fluid_wall,stopped,fluid_particles,gate_particles,resumed_from_t,wall_s",
        [format!(
            "{n_thick},{youngs_modulus},{poisson_ratio},{relaxation},{:?},{:e},{:?},{},{:?},{},{t_end},{reached:.5},{px:.6e},{py:.6e},{fluid_gate:.4},{fluid_wall:.4},\"{}\",{},{},{resumed_from:.5},{:.2}",
            coupling.update,
            coupling.tolerance,
            solid.gradient,
            solid.hourglass,
            solid.clamp,
            basin.map_or("open".to_string(), |x| x.to_string()),
            run.stopped.as_deref().unwrap_or("").replace('"', "'"),
            run.particles.0,
            run.particles.1,
            run.wall_seconds
        )],
    )?;
    Ok(())
}
