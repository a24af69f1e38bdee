//! A scene's run into an output folder: the effective scene (`scene.toml`), probes
//! (`probes.csv`), snapshots (`particles.pvd`, `snapshots/`, `png/`), `summary.csv` and the
//! checkpoint (`checkpoint.bin`, periodically, at the end, after a failure and on an
//! interruption); after a failure everything recorded so far is written, with
//! `failure.txt` and the state at the start of the failed step (`snapshots/last_good.vtu`).
//! A run resumed from its checkpoint continues the files, bit for bit as if it had not
//! stopped.

use crate::build::{SceneKernel, SceneSimulation};
use crate::checkpoint::{self, Checkpoint};
use crate::output::{csv_text, vtu_text, write_atomic};
use crate::probes::{Costs, Recorder, last_good_frame};
use crate::{Error, Result, Scene};
use floe_coupling::{Observer, Simulation, SimulationState, StepReport};
use std::path::{Path, PathBuf};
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
    /// Whether the run stopped at its step limit ([`RunOptions::max_steps`]) before the
    /// scene's end time.
    pub stopped: bool,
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
            (
                "ppe_iterations_per_step",
                per_step(c.ppe_iterations, c.steps),
            ),
            (
                "coupling_iterations_per_step",
                per_step(c.coupling_iterations, c.steps),
            ),
            ("structure_substeps_per_step", per_step(c.substeps, c.steps)),
            ("unconverged_coupling_steps", c.unconverged.to_string()),
            ("threads", rayon::current_num_threads().to_string()),
            ("stopped_at_step_limit", self.stopped.to_string()),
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

/// `total / steps` with two decimals (0 without steps).
fn per_step(total: u64, steps: u64) -> String {
    format!("{:.2}", total as f64 / steps.max(1) as f64)
}

/// How [`run_scene_with`] starts and when it stops before the scene's end time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Continue from the output folder's checkpoint (`floe resume`) instead of from `t = 0`.
    pub resume: bool,
    /// Stop after this many steps of this run (a checkpoint is written as at the end; 0:
    /// none, the run only writes its files and checkpoint).
    pub max_steps: Option<u64>,
}

/// The message with which the step limit stops a run (not a failure).
const STEP_LIMIT: &str = "the run's step limit is reached";

/// Builds and runs `scene` from `t = 0` to its `time.t_end`, writing into `out`
/// (created); `observers` (a progress bar, …) see every step after the recorder. As
/// [`run_scene_with`] with the default [`RunOptions`].
///
/// # Errors
/// As [`run_scene_with`].
pub fn run_scene(
    scene: &Scene,
    out: &Path,
    observers: &mut [&mut dyn Observer<SceneKernel, 2>],
) -> Result<RunSummary> {
    run_scene_with(scene, out, RunOptions::default(), observers)
}

/// Builds and runs `scene` to its `time.t_end` (or for `options.max_steps` steps), writing
/// into `out` (created); `observers` (a progress bar, …) see every step after the recorder.
///
/// With `options.resume` the run continues from `out/checkpoint.bin` (written by an earlier
/// run of the same scene; `time.t_end` and `time.checkpoint_interval` may differ): the
/// simulation is built and put into the saved state ([`Simulation::restore`]), the probe
/// rows and snapshots recorded up to that state are kept and the new ones appended, so the
/// output is that of a run that never stopped.
///
/// A checkpoint is written every `time.checkpoint_interval` of simulated time, at the end,
/// when the run stops at its step limit or is stopped by an observer (SIGINT: the state
/// after the last step), and after a failed step (the state at its start).
///
/// # Errors
/// The scene's build errors and output errors; on resume [`Error::Checkpoint`] for a
/// missing, corrupt or foreign checkpoint, or probe records that do not match it. A failed
/// step is not an error of this function: the run stops, everything recorded is written with
/// `failure.txt` and `snapshots/last_good.vtu` (fluid and structures at the start of the
/// failed step), and the summary's `failure` says why.
pub fn run_scene_with(
    scene: &Scene,
    out: &Path,
    options: RunOptions,
    observers: &mut [&mut dyn Observer<SceneKernel, 2>],
) -> Result<RunSummary> {
    let start = Instant::now();
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let saved = if options.resume {
        let path = out.join(checkpoint::FILE);
        let ck = Checkpoint::read(&path)?;
        ck.check_scene(scene, &path)?;
        Some(ck)
    } else {
        None
    };
    write_atomic(&out.join("scene.toml"), scene.to_toml()?.as_bytes())?;
    match std::fs::remove_file(out.join("failure.txt")) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(Error::io(out.join("failure.txt"), e));
        }
        _ => {}
    }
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
    let interval = scene.time.checkpoint_interval;
    let saved_next = match &saved {
        Some(ck) => {
            sim.restore(&ck.simulation).map_err(|e| Error::Checkpoint {
                path: out.join(checkpoint::FILE),
                message: e.to_string(),
            })?;
            rec.resume(&ck.recorder)?;
            Some(ck.next_checkpoint).filter(|t| t.is_finite())
        }
        None => {
            rec.start(&sim)?;
            None
        }
    };
    let mut keeper = Keeper {
        path: out.join(checkpoint::FILE),
        scene: scene.name.clone(),
        hash: checkpoint::scene_hash(scene)?,
        interval,
        next: if interval > 0.0 {
            saved_next.unwrap_or(sim.time() + interval)
        } else {
            f64::INFINITY
        },
        limit: options.max_steps.map(|n| sim.steps().saturating_add(n)),
        last_good: sim.state(),
    };
    let no_steps = options.max_steps == Some(0);
    let result = if no_steps {
        Ok(0)
    } else {
        let mut recording = Recording {
            rec: &mut rec,
            keeper: &mut keeper,
        };
        let mut all: Vec<&mut dyn Observer<SceneKernel, 2>> =
            Vec::with_capacity(observers.len() + 1);
        all.push(&mut recording);
        for o in observers.iter_mut() {
            all.push(&mut **o);
        }
        sim.run(scene.time.t_end, &mut all)
    };
    // The checkpoint of where the run stopped, with the records up to that state (before
    // `finish` adds the last row and snapshot of a run stopped between probe times).
    let state = if sim.is_halted() {
        &keeper.last_good
    } else {
        keeper.last_good = sim.state();
        &keeper.last_good
    };
    rec.write_probes()?;
    keeper.write(state, &rec)?;
    rec.finish(&sim)?;
    let stopped = no_steps
        || matches!(&result, Err(floe_coupling::Error::Observer { index: 0, message, .. })
            if message == STEP_LIMIT);
    let failure = result.err().filter(|_| !stopped).map(|e| e.to_string());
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
        stopped,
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

/// Writes the run's checkpoints and stops it at its step limit; keeps the state after the
/// last good step (for the checkpoint of a failed step, whose start it is).
struct Keeper {
    path: PathBuf,
    scene: String,
    hash: u64,
    /// Periodic checkpoint interval (s; 0: none).
    interval: f64,
    /// Simulated time of the next periodic checkpoint.
    next: f64,
    /// The step count at which the run stops.
    limit: Option<u64>,
    last_good: SimulationState<2>,
}

impl Keeper {
    /// Writes the checkpoint of `state` with `rec`'s records.
    fn write(&self, state: &SimulationState<2>, rec: &Recorder) -> Result<()> {
        Checkpoint {
            scene: self.scene.clone(),
            scene_hash: self.hash,
            simulation: state.clone(),
            recorder: rec.state(),
            next_checkpoint: self.next,
        }
        .write(&self.path)
    }
}

/// The recorder and the checkpoint keeper as the run's first observer: records the step,
/// writes a periodic checkpoint when one is due (after rewriting `probes.csv`, so the
/// file holds every row the checkpoint counts), and stops the run at its step limit.
struct Recording<'a> {
    rec: &'a mut Recorder,
    keeper: &'a mut Keeper,
}

impl Observer<SceneKernel, 2> for Recording<'_> {
    fn observe(
        &mut self,
        sim: &Simulation<SceneKernel, 2>,
        report: &StepReport<2>,
    ) -> std::result::Result<(), String> {
        self.rec.observe(sim, report)?;
        let k = &mut *self.keeper;
        k.last_good = sim.state();
        if k.interval > 0.0 && report.time >= k.next - 1e-9 * report.dt {
            while k.next <= report.time + 1e-9 * report.dt {
                k.next += k.interval;
            }
            self.rec.write_probes().map_err(|e| e.to_string())?;
            k.write(&k.last_good, self.rec).map_err(|e| e.to_string())?;
        }
        if k.limit.is_some_and(|n| report.step >= n) {
            return Err(STEP_LIMIT.into());
        }
        Ok(())
    }
}
