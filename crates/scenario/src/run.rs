//! A scene's run into an output folder: the effective scene (`scene.toml`), probes
//! (`probes.csv`), snapshots (`particles.pvd`, `snapshots/`, `png/`) and `summary.csv`;
//! after a failure everything recorded so far is written, with `failure.txt` and the state
//! at the start of the failed step (`snapshots/last_good.vtu`).

use crate::build::{SceneKernel, SceneSimulation};
use crate::output::{csv_text, vtu_text, write_atomic};
use crate::probes::{Costs, Recorder, last_good_frame};
use crate::{Error, Result, Scene};
use floe_coupling::Observer;
use std::path::Path;
use std::time::Instant;

/// What a run did and cost.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// The scene's name.
    pub scene: String,
    /// Fluid, wall and structure particles.
    pub particles: (usize, usize, usize),
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached (s).
    pub time: f64,
    /// Wall time of the whole run, building included (s).
    pub wall_seconds: f64,
    /// Wall time of building the scene (s).
    pub build_seconds: f64,
    /// Module costs.
    pub costs: Costs,
    /// The error that stopped the run, if any.
    pub failure: Option<String>,
}

impl RunSummary {
    /// `(quantity, value)` rows, as written to `summary.csv` and printed by `floe run`.
    pub fn rows(&self) -> Vec<(&'static str, String)> {
        let c = &self.costs;
        let stepping = self.wall_seconds - self.build_seconds;
        vec![
            ("scene", self.scene.clone()),
            ("fluid_particles", self.particles.0.to_string()),
            ("wall_particles", self.particles.1.to_string()),
            ("structure_particles", self.particles.2.to_string()),
            ("steps", self.steps.to_string()),
            ("simulated_s", format!("{:.6}", self.time)),
            ("wall_s", format!("{:.3}", self.wall_seconds)),
            ("build_s", format!("{:.3}", self.build_seconds)),
            ("fluid_s", format!("{:.3}", c.fluid)),
            ("fluid_ppe_assemble_s", format!("{:.3}", c.assemble)),
            ("fluid_ppe_solve_s", format!("{:.3}", c.solve)),
            (
                "structures_interface_s",
                format!("{:.3}", (stepping - c.fluid - c.output).max(0.0)),
            ),
            ("output_s", format!("{:.3}", c.output)),
            ("threads", rayon::current_num_threads().to_string()),
            (
                "failure",
                self.failure
                    .clone()
                    .unwrap_or_default()
                    .replace([',', '\n'], ";"),
            ),
        ]
    }
}

/// Builds and runs `scene` to its `time.t_end`, writing into `out` (created); `observers`
/// (a progress bar, …) see every step after the recorder.
///
/// # Errors
/// The scene's build errors and output errors. A failed step is not an error of this
/// function: the run stops, everything recorded is written with `failure.txt` and
/// `snapshots/last_good.vtu` (fluid and structures at the start of the failed step), and the
/// summary's `failure` says why.
pub fn run_scene(
    scene: &Scene,
    out: &Path,
    observers: &mut [&mut dyn Observer<SceneKernel, 2>],
) -> Result<RunSummary> {
    let start = Instant::now();
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_atomic(&out.join("scene.toml"), scene.to_toml()?.as_bytes())?;
    let built = scene.build()?;
    let build_seconds = start.elapsed().as_secs_f64();
    let mut sim: SceneSimulation = built.simulation;
    let built_layout = built.layout.clone();
    let mut rec = Recorder::new(
        out,
        built.layout,
        scene.probes.clone(),
        scene.time.probe_interval,
        scene.time.snapshot_interval,
        (scene.tank.length, scene.tank.height),
    )?;
    rec.start(&sim)?;
    let result = {
        let mut all: Vec<&mut dyn Observer<SceneKernel, 2>> =
            Vec::with_capacity(observers.len() + 1);
        all.push(&mut rec);
        for o in observers.iter_mut() {
            all.push(&mut **o);
        }
        sim.run(scene.time.t_end, &mut all)
    };
    rec.finish(&sim)?;
    let failure = result.err().map(|e| e.to_string());
    if let Some(msg) = &failure {
        write_atomic(&out.join("failure.txt"), format!("{msg}\n").as_bytes())?;
        let frame = last_good_frame(&sim, &built_layout);
        write_atomic(
            &out.join("snapshots/last_good.vtu"),
            vtu_text(&frame).as_bytes(),
        )?;
    }
    let m = sim.modules();
    let summary = RunSummary {
        scene: scene.name.clone(),
        particles: (m.fluid_particles, m.wall_particles, m.structure_particles),
        steps: sim.steps(),
        time: sim.time(),
        wall_seconds: start.elapsed().as_secs_f64(),
        build_seconds,
        costs: rec.costs,
        failure,
    };
    let rows: Vec<String> = summary
        .rows()
        .iter()
        .map(|(k, v)| format!("{k},{v}"))
        .collect();
    write_atomic(
        &out.join("summary.csv"),
        csv_text("quantity,value", &rows).as_bytes(),
    )?;
    Ok(summary)
}
