//! Checkpoints for the case examples that run for hours (`elastic_gate`,
//! `hydrostatic_plate`): the simulation's whole state and how many rows of the step-by-step
//! CSV it goes with, written as `floe_scenario::Checkpoint`s, and refused when read back
//! for a case with other arguments.

use floe::coupling::Simulation;
use floe::kernel::CubicSpline;
use floe::scenario::Checkpoint;
use floe::scenario::checkpoint::fnv1a;
use floe::scenario::probes::RecorderState;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::csv_stream::CsvStream;

/// Wall time between checkpoints (s).
const EVERY: f64 = 300.0;

/// A long run's step-by-step CSV and its checkpoints: a row a step, and the simulation's
/// state after the row every [`EVERY`] seconds of wall time and at the end time.
pub struct Recording {
    csv: CsvStream,
    checkpoint: PathBuf,
    scene: &'static str,
    identity: u64,
    t_end: f64,
    rows: u64,
    last_save: Instant,
}

impl Recording {
    /// Opens the CSV at `csv` with `header` for a run of `scene` with `identity` to `t_end`:
    /// continued after the rows of the checkpoint at `checkpoint` if there is one of this
    /// case (returned, for the run to restore), created afresh otherwise.
    pub fn open(
        csv: &Path,
        header: &str,
        checkpoint: &Path,
        scene: &'static str,
        identity: u64,
        t_end: f64,
    ) -> Result<(Self, Option<Checkpoint>), String> {
        let resumed = load(checkpoint, scene, identity)?;
        let rows = resumed.as_ref().map_or(0, |c| c.recorder.rows);
        let stream = match &resumed {
            Some(c) => {
                println!(
                    "{}: continuing from the checkpoint at t = {:.5} s ({rows} rows)",
                    csv.display(),
                    c.simulation.time
                );
                CsvStream::resume(csv, header, rows)?
            }
            None => CsvStream::create(csv, header)?,
        };
        let recording = Self {
            csv: stream,
            checkpoint: checkpoint.to_path_buf(),
            scene,
            identity,
            t_end,
            rows,
            last_save: Instant::now(),
        };
        Ok((recording, resumed))
    }

    /// Appends `row`, the step of `sim` that ended at `t`, and checkpoints `sim` when due.
    pub fn row(
        &mut self,
        sim: &Simulation<CubicSpline<2>, 2>,
        t: f64,
        row: &str,
    ) -> Result<(), String> {
        self.csv.row(row)?;
        self.rows += 1;
        if t >= self.t_end * (1.0 - 1e-12) || self.last_save.elapsed().as_secs_f64() >= EVERY {
            checkpoint(self.scene, self.identity, sim, self.rows)
                .write(&self.checkpoint)
                .map_err(|e| e.to_string())?;
            self.last_save = Instant::now();
        }
        Ok(())
    }
}

/// The checkpoint identity of a case: a hash of its `Debug` form, which the caller gives with
/// the end time zeroed (a longer run continues a shorter one).
pub fn identity(case: &impl std::fmt::Debug) -> u64 {
    fnv1a(format!("{case:?}").as_bytes())
}

/// The checkpoint of `sim`, a run of `scene` with `identity`, after `rows` rows of its CSV.
fn checkpoint(
    scene: &str,
    identity: u64,
    sim: &Simulation<CubicSpline<2>, 2>,
    rows: u64,
) -> Checkpoint {
    Checkpoint {
        scene: scene.into(),
        scene_hash: identity,
        simulation: sim.state(),
        recorder: RecorderState {
            rows,
            next_probe: f64::INFINITY,
            next_snapshot: f64::INFINITY,
            pvd: Vec::new(),
            energy0: None,
            melted: 0.0,
        },
        next_checkpoint: f64::INFINITY,
    }
}

/// The checkpoint in `path` if there is one, refused unless it is of `scene` with `identity`.
fn load(path: &Path, scene: &str, identity: u64) -> Result<Option<Checkpoint>, String> {
    if !path.exists() {
        return Ok(None);
    }
    let saved = Checkpoint::read(path).map_err(|e| e.to_string())?;
    if saved.scene != scene || saved.scene_hash != identity {
        return Err(format!(
            "{} is the checkpoint of another run (scene '{}', other arguments than T_END): \
             remove it or choose another OUT_DIR",
            path.display(),
            saved.scene
        ));
    }
    Ok(Some(saved))
}

/// The rows of a CSV of `N` numbers a row (after its header line) as arrays.
pub fn read_rows<const N: usize>(path: &Path) -> Result<Vec<[f64; N]>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    text.lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|e| format!("{}: '{line}': {e}", path.display()))?;
            v.try_into()
                .map_err(|_| format!("{}: '{line}': {N} numbers expected", path.display()))
        })
        .collect()
}
