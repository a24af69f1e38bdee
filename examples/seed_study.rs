//! The paper's study (Meylan, Tran-Duc & Thamwattana, section 4; issue 8): the seed scene
//! with waves and in still water, with elastic and with rigid ice, at several Δx, for 300 s.
//! Writes `docs/validation/seed-study.md` with its tables, `seed-study.csv` and PNG figures.
//!
//! ```text
//! cargo run --release --example seed_study -- [--dx 0.08,0.04,0.02] [--t-end 300]
//!     [--scenes seed_wave_ice,seed_still_water,seed_wave_rigid_ice,seed_still_rigid_ice]
//!     [--out out/seed-study] [--doc docs/validation] [--threads N] [--no-run]
//!     [--wall-limit SECONDS]
//! ```
//!
//! Every run lives in `OUT/dx<Δx>/<scene>/` (a `floe run` folder). A run that has reached
//! `--t-end` for the same scene is analysed as it is; a run that stopped early continues from
//! its checkpoint (written every 10 s of simulated time), so an interrupted study loses at
//! most 10 s of each run; a folder of another scene is run again from the start. SIGINT
//! (Ctrl-C) stops the run in progress after its step, with its checkpoint saved, and starts
//! no other: the study then writes its document from what it has.
//! `--no-run` analyses what is there and lists what is missing. The study's cost is the sum
//! of its runs' wall times (`study_run.csv` in each folder).
//!
//! What the document says of a run comes from the run's record,
//! `DOC/seed-study/runs/dx<Δx>_<scene>.toml` (committed with the document): a run's numbers,
//! its cost, the commit it ran from and the machine it ran on. Analysing a folder writes its record, unless the
//! record there reached further; a run whose record reached `--t-end` (or failed) is not run
//! again: delete its record to run it again. So the study can be grown run by run on machines
//! that do not keep the folders, and `--no-run` on a clean clone writes the document again
//! from the records alone.
//!
//! Measured per run: wave height and length at the gauges 4–8 m from the paddle (in front of
//! the plate) against linear theory and the paper; melted mass (kg per metre of flume width)
//! at 100, 200 and 300 s and its ratio waves/still; where the ice melts (the top layer's share
//! of `Σ φ m` in the ice); plate drift, heave, pitch and bending; particles, steps and wall
//! time. The conduction-only reference for still water is the planar two-phase Stefan
//! solution for ice at −1 °C in water at 20 °C (far field), over the plate's submerged
//! faces.

use clap::Parser;
use floe::coupling::{Observer, StepReport};
use floe::heat::analytic::{bisect_decreasing, erfc};
use floe::kernel::Vector;
use floe::scenario::analysis::{
    gauge_records, piston_height_ratio, stokes_wavenumber, wave_height_and_length, wavenumber,
};
use floe::scenario::build::{SceneKernel, SceneSimulation};
use floe::scenario::checkpoint::scene_hash;
use floe::scenario::output::{ParticleFrame, Phase, png_bytes, write_atomic};
use floe::scenario::scene::PlateModel;
use floe::scenario::{Checkpoint, RunOptions, Scene, run_scene_with};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use floe::scenario::plot;

type Failure = Box<dyn std::error::Error>;

/// The study's command line.
#[derive(Parser, Debug)]
#[command(about = "The paper's study: waves vs still water, elastic vs rigid ice, vs Δx")]
struct Args {
    /// Particle spacings (m), comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [0.08, 0.04, 0.02])]
    dx: Vec<f64>,
    /// Simulated time of every run (s).
    #[arg(long, default_value_t = 300.0)]
    t_end: f64,
    /// Bundled scenes (or scene files), comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [
        "seed_wave_ice".to_string(), "seed_still_water".to_string(),
        "seed_wave_rigid_ice".to_string(), "seed_still_rigid_ice".to_string()])]
    scenes: Vec<String>,
    /// Folder of the runs.
    #[arg(long, default_value = "out/seed-study")]
    out: PathBuf,
    /// Folder of the document, its CSV and figures.
    #[arg(long, default_value = "docs/validation")]
    doc: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Analyse the runs that are there; run nothing.
    #[arg(long)]
    no_run: bool,
    /// Stop running after this many seconds of wall time (a machine or job that is lent for
    /// a while): the run in progress saves its checkpoint and is recorded as far as it got;
    /// the next study continues it from its folder, or runs it again where the folder is gone.
    #[arg(long)]
    wall_limit: Option<f64>,
}

/// The failure text of a run stopped by `--wall-limit`: such a run did not fail.
const STOPPED: &str = "stopped at the study's wall-time limit";
/// The failure text of a run stopped by SIGINT (Ctrl-C): such a run did not fail either.
const INTERRUPT: &str = "stopped by SIGINT";

/// Set by the SIGINT handler: the run in progress stops after its step, saves its checkpoint
/// and is recorded as far as it got; no further run starts.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Why a run was stopped by the study rather than ended by itself: the wall-time limit
/// passed, or SIGINT came.
fn stop_reason(deadline: Option<Instant>) -> Option<&'static str> {
    if INTERRUPTED.load(Ordering::SeqCst) {
        Some(INTERRUPT)
    } else if deadline.is_some_and(|d| Instant::now() >= d) {
        Some(STOPPED)
    } else {
        None
    }
}

/// Simulated time between checkpoints of a study run (s).
const CHECKPOINT_INTERVAL: f64 = 10.0;
/// The times at which melt and pictures are reported (s), as in the paper's Figure 1.
const REPORT_TIMES: [f64; 4] = [0.0, 100.0, 200.0, 300.0];
/// Gauges in front of the plate used for H and λ (m from the paddle), as in the flume study.
const WAVE_GAUGES: [f64; 5] = [4.0, 5.0, 6.0, 7.0, 8.0];
/// The paper's measured wave (H, λ) in m.
const PAPER_WAVE: (f64, f64) = (0.32, 3.44);
/// The paper's melt ratio waves/still at 300 s.
const PAPER_RATIO: f64 = 1.78;

fn main() -> Result<(), Failure> {
    let args = Args::parse();
    let deadline = args
        .wall_limit
        .map(|s| Instant::now() + std::time::Duration::from_secs_f64(s.max(0.0)));
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()?;
    }
    if let Err(e) = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst)) {
        eprintln!("warning: no SIGINT handler ({e}): Ctrl-C will stop the study unsaved");
    }
    std::fs::create_dir_all(args.doc.join("seed-study"))?;
    let mut runs = Vec::new();
    for &dx in &args.dx {
        for name in &args.scenes {
            let mut scene = Scene::load(name)?;
            scene.resolution.dx = dx;
            scene.time.t_end = args.t_end;
            scene.time.checkpoint_interval = CHECKPOINT_INTERVAL;
            scene.validate()?;
            let dir = args.out.join(format!("dx{dx}")).join(&scene.name);
            let path = args.doc.join(Record::file(&scene));
            let kept = Record::read(&path, &scene);
            let done = kept
                .as_ref()
                .is_ok_and(|r| !r.failure.is_empty() || r.reached >= args.t_end * (1.0 - 1e-12));
            if !args.no_run && !done && stop_reason(deadline).is_none() {
                ensure_run(&scene, &dir, deadline)?;
            }
            match (analyse(&scene, &dir, &args.doc), kept) {
                (Ok(fresh), Ok(old)) if old.reached > fresh.reached + 1e-9 => {
                    println!(
                        "{}: kept the record {} (it reached {} s, the folder {} s)",
                        dir.display(),
                        path.display(),
                        old.reached,
                        fresh.reached
                    );
                    runs.push(old.result(&scene));
                }
                (Ok(fresh), _) => {
                    fresh.write(&path)?;
                    runs.push(Record::read(&path, &scene)?.result(&scene));
                }
                (Err(_), Ok(old)) => runs.push(old.result(&scene)),
                (Err(e), Err(r)) => {
                    println!("{}: not analysed ({e}), and no record ({r})", dir.display())
                }
            }
        }
    }
    write_csv(&args.doc.join("seed-study.csv"), &runs)?;
    plots(&args.doc, &runs)?;
    write_doc(&args, &runs)?;
    println!("wrote {}", args.doc.join("seed-study.md").display());
    Ok(())
}

/// What a folder holds for `scene`, if it is a run of this scene (the same scene apart from
/// its end time and checkpoint interval): the simulated time reached and whether the run
/// failed, from its `summary.csv`, or from its checkpoint when a killed run left none.
fn reached(scene: &Scene, dir: &Path) -> Result<Option<(f64, bool)>, Failure> {
    let Ok(text) = std::fs::read_to_string(dir.join("scene.toml")) else {
        return Ok(None);
    };
    let there = Scene::from_toml(&text, &scene.name)?;
    if scene_hash(&there)? != scene_hash(scene)? {
        return Ok(None);
    }
    if let Ok(summary) = Summary::read(dir) {
        let failed = !summary.failure().is_empty();
        return Ok(Some((summary.get("simulated_s")?, failed)));
    }
    let checkpoint = dir.join("checkpoint.bin");
    Ok(Checkpoint::read(&checkpoint)
        .ok()
        .filter(|c| c.check_scene(scene, &checkpoint).is_ok())
        .map(|c| (c.simulation.time, false)))
}

/// Runs `scene` into `dir` unless it is already there: continues from the checkpoint of a
/// run of the same scene that stopped early, starts again otherwise. Adds the wall time to
/// `study_run.csv`.
/// With a `deadline` the run stops there (see `--wall-limit`).
fn ensure_run(scene: &Scene, dir: &Path, deadline: Option<Instant>) -> Result<(), Failure> {
    let t_end = scene.time.t_end;
    let checkpoint = dir.join("checkpoint.bin");
    let (resume, before) = match reached(scene, dir)? {
        Some((t, failed)) if failed || t >= t_end * (1.0 - 1e-12) => return Ok(()),
        Some(_)
            if Checkpoint::read(&checkpoint)
                .is_ok_and(|c| c.check_scene(scene, &checkpoint).is_ok()) =>
        {
            // A run killed before it wrote its summary leaves no record of its wall time: the
            // study's cost then counts only what it ran itself.
            let before = StudyRun::read(dir)
                .or_else(|_| StudyRun::from_summary(dir))
                .unwrap_or_default();
            (true, before)
        }
        _ => (false, StudyRun::default()),
    };
    println!(
        "{}: {} at Δx = {} m to {t_end} s",
        scene.name,
        if resume { "continuing" } else { "running" },
        scene.resolution.dx
    );
    let start = Instant::now();
    let (commit, machine) = (checkout_commit(), machine());
    let mut progress = Progress {
        next: 0.0,
        start,
        before: before.clone(),
        commit: commit.clone(),
        machine: machine.clone(),
        dir: dir.to_path_buf(),
        deadline,
    };
    let summary = run_scene_with(
        scene,
        dir,
        RunOptions {
            resume,
            max_steps: None,
        },
        &mut [&mut progress],
    )?;
    before
        .add(
            start.elapsed().as_secs_f64(),
            rayon::current_num_threads(),
            &commit,
            &machine,
        )
        .write(dir)?;
    match summary.failure {
        Some(f) if f.contains(STOPPED) || f.contains(INTERRUPT) => {
            println!("{}: {f}", scene.name)
        }
        Some(f) => println!("{}: the run failed: {f}", scene.name),
        None => {}
    }
    Ok(())
}

/// Prints the simulated and wall time every 10 s of simulated time, and records the wall
/// time so far in `study_run.csv` (so that a killed run's cost is known to within 10 s of
/// simulated time when it is continued).
/// Past its `deadline`, or on SIGINT, it stops the run.
struct Progress {
    next: f64,
    start: Instant,
    before: StudyRun,
    /// The checkout's commit ([`checkout_commit`]).
    commit: String,
    /// This [`machine`].
    machine: String,
    dir: PathBuf,
    deadline: Option<Instant>,
}

impl Observer<SceneKernel, 2> for Progress {
    fn observe(&mut self, sim: &SceneSimulation, _: &StepReport<2>) -> Result<(), String> {
        if let Some(why) = stop_reason(self.deadline) {
            return Err(why.to_string());
        }
        if sim.time() >= self.next {
            println!(
                "  t = {:7.2} s, {} steps, {:.0} s of wall time",
                sim.time(),
                sim.steps(),
                self.start.elapsed().as_secs_f64()
            );
            self.before
                .clone()
                .add(
                    self.start.elapsed().as_secs_f64(),
                    rayon::current_num_threads(),
                    &self.commit,
                    &self.machine,
                )
                .write(&self.dir)
                .map_err(|e| e.to_string())?;
            self.next = 10.0 * ((sim.time() / 10.0).floor() + 1.0);
        }
        Ok(())
    }
}

/// A run's `summary.csv` (`quantity,value`).
struct Summary(BTreeMap<String, String>);

impl Summary {
    fn read(dir: &Path) -> Result<Self, Failure> {
        Self::read_file(&dir.join("summary.csv"))
    }

    /// Any `quantity,value` file.
    fn read_file(path: &Path) -> Result<Self, Failure> {
        let text = std::fs::read_to_string(path)?;
        Ok(Self(
            text.lines()
                .skip(1)
                .filter_map(|l| l.split_once(','))
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
        ))
    }

    fn text(&self, key: &str) -> &str {
        self.0.get(key).map_or("", String::as_str)
    }

    /// Why the run ended early: empty for a run that reached its end or was stopped by
    /// `--wall-limit` or SIGINT.
    fn failure(&self) -> &str {
        match self.text("failure") {
            f if f.contains(STOPPED) || f.contains(INTERRUPT) => "",
            f => f,
        }
    }

    fn get(&self, key: &str) -> Result<f64, Failure> {
        Ok(self
            .0
            .get(key)
            .ok_or(format!("no {key} in the quantity,value file"))?
            .parse()?)
    }
}

/// The wall time a study run has cost over all its segments (`study_run.csv`).
#[derive(Debug, Clone, Default)]
struct StudyRun {
    wall_s: f64,
    segments: usize,
    threads: usize,
    /// `git describe` of the checkout each segment ran from, `+`-joined where they differ.
    commit: String,
    /// The [`machine`] each segment ran on, `+`-joined where they differ.
    machine: String,
}

impl StudyRun {
    fn read(dir: &Path) -> Result<Self, Failure> {
        let s = Summary::read_file(&dir.join("study_run.csv"))?;
        Ok(Self {
            wall_s: s.get("wall_s")?,
            segments: s.get("segments")? as usize,
            threads: s.get("threads")? as usize,
            commit: match s.text("commit") {
                "" => "unknown".to_string(),
                c => c.to_string(),
            },
            machine: s.text("machine").to_string(),
        })
    }

    /// A run made by `floe run` alone: its summary's wall time and threads.
    fn from_summary(dir: &Path) -> Result<Self, Failure> {
        let s = Summary::read(dir)?;
        Ok(Self {
            wall_s: s.get("wall_s")?,
            segments: 1,
            threads: s.get("threads")? as usize,
            commit: "unknown".to_string(),
            machine: String::new(),
        })
    }

    /// This study run with one more segment of `wall_s` on `threads`, run from commit
    /// `now` on `machine`.
    fn add(self, wall_s: f64, threads: usize, now: &str, machine: &str) -> Self {
        Self {
            wall_s: self.wall_s + wall_s,
            segments: self.segments + 1,
            threads: self.threads.max(threads),
            commit: joined(self.commit, now),
            machine: joined(self.machine, machine),
        }
    }

    fn write(&self, dir: &Path) -> Result<(), Failure> {
        let text = format!(
            "quantity,value\nwall_s,{}\nsegments,{}\nthreads,{}\ncommit,{}\nmachine,{}\n",
            self.wall_s, self.segments, self.threads, self.commit, self.machine
        );
        Ok(write_atomic(&dir.join("study_run.csv"), text.as_bytes())?)
    }
}

/// `so_far` with `now` appended after a `+` unless it already ends with it.
fn joined(so_far: String, now: &str) -> String {
    if so_far.is_empty() || so_far == now {
        now.to_string()
    } else if so_far.ends_with(&format!("+{now}")) {
        so_far
    } else {
        format!("{so_far}+{now}")
    }
}

/// `git describe --always --dirty` of the working directory's checkout, `unknown` outside one.
fn checkout_commit() -> String {
    std::process::Command::new("git")
        .args(["describe", "--always", "--dirty"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map_or("unknown".to_string(), |c| c.trim().to_string())
}

/// A run's `probes.csv`: the header and the rows that parse.
struct Probes {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
    text: String,
}

impl Probes {
    fn read(dir: &Path) -> Result<Self, Failure> {
        let text = std::fs::read_to_string(dir.join("probes.csv"))?;
        let mut lines = text.lines();
        let header = lines
            .next()
            .ok_or("probes.csv is empty")?
            .split(',')
            .map(str::to_string)
            .collect::<Vec<_>>();
        let rows = lines
            .filter_map(|l| {
                l.split(',')
                    .map(|v| v.parse().ok())
                    .collect::<Option<Vec<f64>>>()
            })
            .filter(|r| r.len() == header.len())
            .collect();
        Ok(Self { header, rows, text })
    }

    /// The column `name`.
    fn column(&self, name: &str) -> Result<Vec<f64>, Failure> {
        let c = self
            .header
            .iter()
            .position(|h| h == name)
            .ok_or(format!("no column {name} in probes.csv"))?;
        Ok(self.rows.iter().map(|r| r[c]).collect())
    }

    /// The value of `name` in the last row at or before `t`; `None` past the last row.
    fn at(&self, name: &str, t: f64) -> Result<Option<f64>, Failure> {
        let (time, y) = (self.column("t")?, self.column(name)?);
        if time.last().is_none_or(|&l| l < t - 1e-9) {
            return Ok(None);
        }
        Ok(time.iter().rposition(|&s| s <= t + 1e-9).map(|k| y[k]))
    }
}

/// One run's measured quantities as the repository keeps them, in
/// `<doc>/seed-study/runs/dx<Δx>_<scene>.toml`: the document is written from these records,
/// so that a run's folder (snapshots and probes, hundreds of MB at fine Δx) need not outlive
/// the machine it ran on, and a study can grow run by run over several machines. Numbers are
/// kept to six significant digits.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Record {
    /// [`scene_hash`] of the scene run, in hex: a record of another scene is not used.
    scene: String,
    /// `git describe` of the checkout that ran it (`+`-joined over continued segments).
    commit: String,
    /// The [`machine`] it ran on (`+`-joined over continued segments; empty in records
    /// written before the field).
    #[serde(default)]
    machine: String,
    /// Fluid, wall and ice particles.
    particles: [usize; 3],
    steps: f64,
    /// Simulated time reached (s).
    reached: f64,
    /// Wall time over all segments (s) and the most threads a segment had.
    wall_s: f64,
    threads: usize,
    /// The fluid step's share of the wall time.
    fluid_share: f64,
    /// The failure that ended the run, empty if none.
    failure: String,
    /// `[t0, t1, H, λ]` of the gauges 4–8 m over the window `[t0, t1]`.
    waves: Vec<[f64; 4]>,
    /// `[t, melted mass (kg/m)]` at the [`REPORT_TIMES`] reached.
    melt: Vec<[f64; 2]>,
    /// `[t, top layer's share, Σ φ m (kg/m)]` at the [`REPORT_TIMES`] with a snapshot.
    top_share: Vec<[f64; 3]>,
    /// `[t, melted mass]`, one point per second.
    melt_series: Vec<[f64; 2]>,
    /// `[t, drift, heave, pitch (degrees), bend]`, one point per 0.1 s.
    track: Vec<[f64; 5]>,
    /// The pictures around the plate at the [`REPORT_TIMES`] (files in the doc folder).
    pictures: Vec<Picture>,
}

/// A picture of a [`Record`]: its time (s) and file, relative to the doc folder.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Picture {
    t: f64,
    file: String,
}

impl Record {
    /// The record's file for `scene`, relative to the doc folder.
    fn file(scene: &Scene) -> PathBuf {
        Path::new("seed-study/runs").join(format!("dx{}_{}.toml", scene.resolution.dx, scene.name))
    }

    /// The record at `path`, if it is one of `scene`.
    fn read(path: &Path, scene: &Scene) -> Result<Self, Failure> {
        let record: Self = toml::from_str(&std::fs::read_to_string(path)?)?;
        if record.scene != format!("{:016x}", scene_hash(scene)?) {
            return Err(format!("{} is a record of another scene", path.display()).into());
        }
        Ok(record)
    }

    fn write(&self, path: &Path) -> Result<(), Failure> {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        Ok(write_atomic(path, toml::to_string(self)?.as_bytes())?)
    }

    /// Every number to six significant digits.
    fn rounded(mut self) -> Self {
        fn r(x: &mut f64) {
            *x = format!("{x:.5e}").parse().unwrap_or(*x);
        }
        for x in [
            &mut self.steps,
            &mut self.reached,
            &mut self.wall_s,
            &mut self.fluid_share,
        ] {
            r(x);
        }
        let rows = (self.waves.iter_mut().flatten())
            .chain(self.melt.iter_mut().flatten())
            .chain(self.top_share.iter_mut().flatten())
            .chain(self.melt_series.iter_mut().flatten())
            .chain(self.track.iter_mut().flatten());
        rows.for_each(r);
        self
    }

    /// The record as the study's result for `scene` (the scene it is a record of).
    fn result(self, scene: &Scene) -> RunResult {
        let at = |t: f64| self.melt.iter().find(|m| m[0] == t).map(|m| m[1]);
        let share = |t: f64| {
            (self.top_share.iter())
                .find(|s| s[0] == t)
                .map(|s| (s[1], s[2]))
        };
        RunResult {
            scene: scene.clone(),
            commit: self.commit.clone(),
            machine: self.machine.clone(),
            particles: self.particles,
            steps: self.steps,
            reached: self.reached,
            wall_s: self.wall_s,
            threads: self.threads,
            fluid_share: self.fluid_share,
            waves: self
                .waves
                .iter()
                .map(|w| ((w[0], w[1]), w[2], w[3]))
                .collect(),
            melt: REPORT_TIMES.iter().map(|&t| at(t)).collect(),
            top_share: REPORT_TIMES.iter().map(|&t| share(t)).collect(),
            melt_series: self.melt_series.iter().map(|m| (m[0], m[1])).collect(),
            track: self.track,
            pictures: self.pictures.into_iter().map(|p| (p.t, p.file)).collect(),
            failure: self.failure,
        }
    }
}

/// One run's measured quantities.
struct RunResult {
    scene: Scene,
    /// `git describe` of the checkout that ran it.
    commit: String,
    /// The machine it ran on ([`Record::machine`]).
    machine: String,
    particles: [usize; 3],
    steps: f64,
    reached: f64,
    wall_s: f64,
    threads: usize,
    fluid_share: f64,
    failure: String,
    /// (window, H, λ) of the gauges 4–8 m: 6–12 s and the last four periods.
    waves: Vec<((f64, f64), f64, f64)>,
    /// Melted mass (kg/m) at [`REPORT_TIMES`].
    melt: Vec<Option<f64>>,
    /// The top layer's share of `Σ φ m` of the ice, and `Σ φ m` (kg/m), at [`REPORT_TIMES`].
    top_share: Vec<Option<(f64, f64)>>,
    /// Melted mass against time, one point per second.
    melt_series: Vec<(f64, f64)>,
    /// Plate track (t, drift, heave, pitch in degrees, bend), one point per 0.1 s.
    track: Vec<[f64; 5]>,
    /// Pictures around the plate at [`REPORT_TIMES`]: (time, file name in the doc folder).
    pictures: Vec<(f64, String)>,
}

impl RunResult {
    fn waves(&self) -> bool {
        self.scene.piston.is_some()
    }

    fn elastic(&self) -> bool {
        self.scene
            .plate
            .first()
            .is_some_and(|p| p.model == PlateModel::Elastic)
    }

    fn dx(&self) -> f64 {
        self.scene.resolution.dx
    }

    fn label(&self) -> String {
        format!(
            "{}, {} ice, Δx = {} cm",
            if self.waves() { "waves" } else { "still" },
            if self.elastic() { "elastic" } else { "rigid" },
            self.dx() * 100.0
        )
    }

    /// µs of wall time per particle per step.
    fn cost(&self) -> f64 {
        1e6 * self.wall_s / (self.steps * self.particles.iter().sum::<usize>() as f64)
    }
}

/// Everything measured from the run in `dir`, as its record.
fn analyse(scene: &Scene, dir: &Path, doc: &Path) -> Result<Record, Failure> {
    if reached(scene, dir)?.is_none() {
        return Err("no run of this scene".into());
    }
    let summary = Summary::read(dir)?;
    let cost = StudyRun::read(dir).or_else(|_| StudyRun::from_summary(dir))?;
    let probes = Probes::read(dir)?;
    let reached = summary.get("simulated_s")?;
    let mut waves = Vec::new();
    if let Some(p) = &scene.piston {
        let mut windows = vec![(6.0, 12.0)];
        if reached >= 30.0 {
            windows.push((reached - 4.0 * p.period, reached));
        }
        for w in windows.into_iter().filter(|w| w.1 <= reached + 1e-9) {
            let records = gauge_records(&probes.text, &WAVE_GAUGES, w.0, w.1)?;
            let (h, l) = wave_height_and_length(&WAVE_GAUGES, &records, p.period)?;
            waves.push((w, h, l));
        }
    }
    let melt = REPORT_TIMES
        .iter()
        .map(|&t| probes.at("melted_mass", t))
        .collect::<Result<Vec<_>, _>>()?;
    let time = probes.column("t")?;
    let decimate = |names: &[&str], every: f64| -> Result<Vec<Vec<f64>>, Failure> {
        let cols = names
            .iter()
            .map(|n| probes.column(n))
            .collect::<Result<Vec<_>, _>>()?;
        let mut next = 0.0;
        let mut out = Vec::new();
        for (k, &t) in time.iter().enumerate() {
            if t >= next - 1e-9 {
                let mut row = vec![t];
                row.extend(cols.iter().map(|c| c[k]));
                out.push(row);
                next += every;
            }
        }
        Ok(out)
    };
    let melt_series = decimate(&["melted_mass"], 1.0)?
        .into_iter()
        .map(|r| [r[0], r[1]])
        .collect();
    let track = decimate(
        &["plate0_dx", "plate0_dy", "plate0_angle", "plate0_bend"],
        0.1,
    )?
    .into_iter()
    .map(|r| [r[0], r[1], r[2], r[3].to_degrees(), r[4]])
    .collect();
    let snapshots = snapshot_files(dir)?;
    let (mut top_share, mut pictures) = (Vec::new(), Vec::new());
    for &t in &REPORT_TIMES {
        let Some((ts, file)) = snapshots
            .iter()
            .filter(|(s, _)| (s - t).abs() < 0.5 * scene.time.snapshot_interval.max(1e-3))
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
        else {
            top_share.push(None);
            continue;
        };
        let frame = read_vtu(&dir.join(file))?;
        top_share.push(top_layer_share(&frame, scene));
        let name = format!(
            "seed-study/dx{}_{}_t{:03}.png",
            scene.resolution.dx,
            scene.name,
            ts.round() as i64
        );
        write_atomic(&doc.join(&name), &plate_picture(&frame, scene)?)?;
        pictures.push((*ts, name));
    }
    Ok(Record {
        scene: format!("{:016x}", scene_hash(scene)?),
        commit: cost.commit,
        machine: cost.machine,
        particles: [
            summary.get("fluid_particles")? as usize,
            summary.get("wall_particles")? as usize,
            summary.get("structure_particles")? as usize,
        ],
        steps: summary.get("steps")?,
        reached,
        wall_s: cost.wall_s,
        threads: cost.threads,
        fluid_share: summary.get("fluid_s")? / summary.get("wall_s")?,
        failure: summary.failure().to_string(),
        waves: waves.iter().map(|&((a, b), h, l)| [a, b, h, l]).collect(),
        melt: REPORT_TIMES
            .iter()
            .zip(&melt)
            .filter_map(|(&t, m)| Some([t, (*m)?]))
            .collect(),
        top_share: REPORT_TIMES
            .iter()
            .zip(&top_share)
            .filter_map(|(&t, s)| s.map(|(a, b)| [t, a, b]))
            .collect(),
        melt_series,
        track,
        pictures: pictures
            .into_iter()
            .map(|(t, file)| Picture { t, file })
            .collect(),
    }
    .rounded())
}

/// `(time, file)` of the snapshots in `dir/particles.pvd` (files relative to `dir`).
fn snapshot_files(dir: &Path) -> Result<Vec<(f64, String)>, Failure> {
    let text = std::fs::read_to_string(dir.join("particles.pvd"))?;
    let attr = |line: &str, key: &str| -> Option<String> {
        let rest = &line[line.find(&format!("{key}=\""))? + key.len() + 2..];
        Some(rest[..rest.find('"')?].to_string())
    };
    Ok(text
        .lines()
        .filter_map(|l| Some((attr(l, "timestep")?.parse().ok()?, attr(l, "file")?)))
        .collect())
}

/// The positions, temperatures, liquid fractions and phases of a snapshot (`.vtu`, ASCII, as
/// written by `floe`).
fn read_vtu(path: &Path) -> Result<ParticleFrame, Failure> {
    let text = std::fs::read_to_string(path)?;
    let array = |name: &str| -> Result<Vec<f64>, Failure> {
        let key = format!("Name=\"{name}\"");
        let at = text
            .find(&key)
            .ok_or(format!("{}: no array {name}", path.display()))?;
        let body = &text[at..];
        let start = body.find('>').ok_or("bad DataArray")? + 1;
        let end = body.find("</DataArray>").ok_or("bad DataArray")?;
        Ok(body[start..end]
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()?)
    };
    let (xyz, temperature) = (array("position")?, array("temperature")?);
    let (phi, phase) = (array("liquid_fraction")?, array("phase")?);
    let n = temperature.len();
    if xyz.len() != 3 * n || phi.len() != n || phase.len() != n {
        return Err(format!("{}: arrays of different lengths", path.display()).into());
    }
    let phase = phase
        .iter()
        .map(|&p| match p as i32 {
            0 => Phase::Water,
            2 => Phase::Paddle,
            3 => Phase::Ice,
            _ => Phase::Wall,
        })
        .collect();
    Ok(ParticleFrame {
        position: xyz
            .chunks(3)
            .map(|c| Vector::<2>::new(c[0], c[1]))
            .collect(),
        temperature,
        liquid_fraction: phi,
        phase,
        ..ParticleFrame::default()
    })
}

/// The top layer's share of the ice's `Σ φ m`, and `Σ φ m` (kg/m): the ice particles within
/// half a spacing of the highest layer across the plate (its long axis from the particles'
/// covariance), with `m = ρ_ice Δx²`. `None` without ice.
fn top_layer_share(frame: &ParticleFrame, scene: &Scene) -> Option<(f64, f64)> {
    let ice: Vec<(Vector<2>, f64)> = (0..frame.position.len())
        .filter(|&i| frame.phase[i] == Phase::Ice)
        .map(|i| (frame.position[i], frame.liquid_fraction[i]))
        .collect();
    if ice.is_empty() {
        return None;
    }
    let n = ice.len() as f64;
    let c = ice.iter().map(|p| p.0).sum::<Vector<2>>() / n;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (p, _) in &ice {
        let d = p - c;
        sxx += d[0] * d[0];
        syy += d[1] * d[1];
        sxy += d[0] * d[1];
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let normal = Vector::<2>::new(-theta.sin(), theta.cos());
    let eta: Vec<f64> = ice.iter().map(|(p, _)| (p - c).dot(&normal)).collect();
    let top = eta.iter().copied().fold(f64::NEG_INFINITY, f64::max) - 0.5 * scene.resolution.dx;
    let mass = scene.plate[0].density * scene.resolution.dx.powi(2);
    let total: f64 = ice.iter().map(|(_, phi)| phi * mass).sum();
    let upper: f64 = ice
        .iter()
        .zip(&eta)
        .filter(|(_, e)| **e > top)
        .map(|((_, phi), _)| phi * mass)
        .sum();
    Some((if total > 0.0 { upper / total } else { 0.0 }, total))
}

/// A picture of the 5 m × 1.6 m around the plate, coloured by temperature and phase like
/// the paper's Figure 1 (`png_bytes`).
fn plate_picture(frame: &ParticleFrame, scene: &Scene) -> Result<Vec<u8>, Failure> {
    let ice: Vec<Vector<2>> = (0..frame.position.len())
        .filter(|&i| frame.phase[i] == Phase::Ice)
        .map(|i| frame.position[i])
        .collect();
    let x = if ice.is_empty() {
        scene
            .plate
            .first()
            .map_or(0.5 * scene.tank.length, |p| p.centre)
    } else {
        ice.iter().map(|p| p[0]).sum::<f64>() / ice.len() as f64
    };
    let d = scene.water.depth;
    let (lo, hi) = (
        Vector::<2>::new(x - 2.5, d - 0.8),
        Vector::<2>::new(x + 2.5, d + 0.8),
    );
    Ok(png_bytes(frame, scene.resolution.dx, lo, hi, 1000)?)
}

/// The melted thickness `s(t) = 2λ√(α_w t)` (m) of planar ice at `T_s0 < T_m` in contact with
/// still water whose far field is at `T_∞ > T_m` (conduction only, the melt joining the
/// water; Carslaw & Jaeger 1959 §11.2 with the liquid on the unbounded side): water
/// `T = T_∞ − (T_∞ − T_m) erfc(−ξ)/erfc(−λ)`, ice
/// `T = T_s0 + (T_m − T_s0) erfc(νξ)/erfc(νλ)`, `ξ = x/(2√(α_w t))`, `ν = √(α_w/α_i)`, and the
/// Stefan condition `ρ_i L ṡ = q_w − q_i` at the front gives
///
/// ```text
/// λ√π = k_w (T_∞ − T_m)/(ρ_i L α_w) · e^{−λ²}/erfc(−λ)
///     − k_i (T_m − T_s0)/(ρ_i L √(α_i α_w)) · e^{−ν²λ²}/erfc(νλ),
/// ```
///
/// solved by bisection (PHYSICS.md §3 values). A still tank exchanges heat by conduction
/// only here (the fluid has no thermal buoyancy), so this is the still-water reference per
/// unit area of submerged face.
fn conduction_melt_depth(t: f64, t_water: f64, t_ice: f64) -> f64 {
    use floe::heat::material::*;
    let alpha_w = WATER_CONDUCTIVITY / (WATER_DENSITY * WATER_HEAT_CAPACITY);
    let alpha_i = ICE_CONDUCTIVITY / (ICE_DENSITY * ICE_HEAT_CAPACITY);
    let nu = (alpha_w / alpha_i).sqrt();
    let rho_l = ICE_DENSITY * ICE_LATENT_HEAT;
    // Fluxes at the front, times √(π t) / (ρ_i L √α_w), as functions of λ.
    let water = WATER_CONDUCTIVITY * (t_water - ICE_MELTING_POINT) / (rho_l * alpha_w);
    let ice = ICE_CONDUCTIVITY * (ICE_MELTING_POINT - t_ice) / (rho_l * (alpha_i * alpha_w).sqrt());
    let f = |l: f64| {
        water * (-l * l).exp() / erfc(-l)
            - ice * (-nu * nu * l * l).exp() / erfc(nu * l)
            - l * PI.sqrt()
    };
    2.0 * bisect_decreasing(f, 0.0, 1.0) * (alpha_w * t).sqrt()
}

/// The still-water conduction reference of melted mass (kg/m) at `t`: the planar melt depth
/// over the plate's submerged faces (bottom and both sides to the Archimedes draft).
fn conduction_melt_mass(scene: &Scene, t: f64) -> Option<f64> {
    let p = scene.plate.first()?;
    let draft = p.density / scene.water.density * p.thickness;
    let depth = conduction_melt_depth(t, scene.water.temperature, p.temperature);
    Some(p.density * depth * (p.length + 2.0 * draft))
}

/// Plate motion over a run: final drift (m), mean heave (m), heave and pitch (degrees)
/// standard deviations over the last 30 s, and the largest bending (m) over the run.
fn plate_motion(r: &RunResult) -> Option<PlateMotion> {
    let last = r.track.last()?;
    let tail: Vec<&[f64; 5]> = r.track.iter().filter(|p| p[0] >= last[0] - 30.0).collect();
    let n = tail.len() as f64;
    let mean = |k: usize| tail.iter().map(|p| p[k]).sum::<f64>() / n;
    let std = |k: usize| {
        let m = mean(k);
        (tail.iter().map(|p| (p[k] - m).powi(2)).sum::<f64>() / n).sqrt()
    };
    Some(PlateMotion {
        drift: last[1],
        level: mean(2),
        heave: std(2),
        pitch: std(3),
        bend: r.track.iter().map(|p| p[4]).fold(0.0, f64::max),
    })
}

/// What [`plate_motion`] measures.
struct PlateMotion {
    drift: f64,
    level: f64,
    heave: f64,
    pitch: f64,
    bend: f64,
}

impl PlateMotion {
    /// Afloat, submerged (its mean level over the last 30 s sunk by more than the freeboard
    /// `H (1 − ρ_i/ρ_w)`), or out of the tank.
    fn state(&self, scene: &Scene) -> String {
        let Some(p) = scene.plate.first() else {
            return String::new();
        };
        let freeboard = p.thickness * (1.0 - p.density / scene.water.density);
        if self.level.abs() > scene.tank.height {
            "left the tank".into()
        } else if self.level < -freeboard {
            format!(
                "submerged (top {:.0} cm under)",
                100.0 * (-self.level - freeboard)
            )
        } else {
            "afloat".into()
        }
    }
}

/// Formats an optional number, `—` for none.
fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |v| format!("{v:.digits$}"))
}

/// `seed-study.csv`: one row per run.
fn write_csv(path: &Path, runs: &[RunResult]) -> Result<(), Failure> {
    let header = "scene,dx_m,waves,elastic,fluid_particles,wall_particles,ice_particles,steps,\
reached_s,wall_s,threads,us_per_particle_step,fluid_share,H_6_12s_m,lambda_6_12s_m,H_last_m,\
lambda_last_m,melt_100s_kg_per_m,melt_200s_kg_per_m,melt_300s_kg_per_m,top_share_300s,\
drift_m,heave_std_m,pitch_std_deg,max_bend_m,failure";
    let rows = runs.iter().map(|r| {
        let wave = |k: usize| r.waves.get(k).map(|w| (w.1, w.2));
        let (h0, h1) = (wave(0), wave(1));
        let m = plate_motion(r).map(|m| (m.drift, m.heave, m.pitch, m.bend));
        let e = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6e}"));
        format!(
            "{},{},{},{},{},{},{},{},{},{:.1},{},{:.3},{:.3},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.scene.name,
            r.dx(),
            r.waves(),
            r.elastic(),
            r.particles[0],
            r.particles[1],
            r.particles[2],
            r.steps,
            r.reached,
            r.wall_s,
            r.threads,
            r.cost(),
            r.fluid_share,
            e(h0.map(|w| w.0)),
            e(h0.map(|w| w.1)),
            e(h1.map(|w| w.0)),
            e(h1.map(|w| w.1)),
            e(r.melt[1]),
            e(r.melt[2]),
            e(r.melt[3]),
            e(r.top_share[3].map(|s| s.0)),
            e(m.map(|m| m.0)),
            e(m.map(|m| m.1)),
            e(m.map(|m| m.2)),
            e(m.map(|m| m.3)),
            r.failure.replace(',', ";"),
        )
    });
    let mut text = format!("{header}\n");
    for row in rows {
        text.push_str(&row);
        text.push('\n');
    }
    Ok(write_atomic(path, text.as_bytes())?)
}

/// `seed_study_melt.png` (melted mass against time, and the still-water conduction
/// reference) and `seed_study_plate.png` (drift, heave, pitch, bending against time).
fn plots(doc: &Path, runs: &[RunResult]) -> Result<(), Failure> {
    use plot::{Panel, Series};
    let style = |r: &RunResult| usize::from(r.waves()) + 2 * usize::from(!r.elastic());
    let name = |r: &RunResult| r.label();
    let every = |pts: &[(f64, f64)], dt: f64| -> Vec<(f64, f64)> {
        let mut next = 0.0;
        pts.iter()
            .filter(|p| {
                let keep = p.0 >= next - 1e-9;
                if keep {
                    next += dt;
                }
                keep
            })
            .copied()
            .collect()
    };
    let mut melt = Vec::new();
    for r in runs {
        melt.push(Series {
            name: name(r),
            points: every(&r.melt_series, 10.0),
            style: style(r) + 4 * usize::from(r.dx() < 0.06),
        });
    }
    if let Some(r) = runs.iter().find(|r| !r.waves()) {
        let t_end = runs.iter().map(|r| r.reached).fold(0.0, f64::max);
        melt.push(Series {
            name: "still water, conduction (planar Stefan)".into(),
            points: (0..=30)
                .map(|k| k as f64 * t_end / 30.0)
                .filter_map(|t| Some((t, conduction_melt_mass(&r.scene, t)?)))
                .collect(),
            style: 5,
        });
    }
    plot::line_plot(
        &doc.join("seed_study_melt.png"),
        1,
        &[Panel {
            title: "Melted mass Σ φ m of the ice plate".into(),
            x_label: "t (s)".into(),
            y_label: "kg per m of width".into(),
            log_x: false,
            log_y: false,
            series: melt,
        }],
    )?;
    // Drift over the whole run; heave, pitch and bending over its last 15 s.
    let panel = |title: &str, y: &str, k: usize, only_elastic: bool, tail: bool| Panel {
        title: title.into(),
        x_label: "t (s)".into(),
        y_label: y.into(),
        log_x: false,
        log_y: false,
        series: runs
            .iter()
            .filter(|r| r.waves() && (!only_elastic || r.elastic()))
            .map(|r| Series {
                name: name(r),
                points: if tail {
                    r.track
                        .iter()
                        .filter(|p| p[0] >= r.reached - 15.0)
                        .map(|p| (p[0], p[k]))
                        .collect()
                } else {
                    every(
                        &r.track.iter().map(|p| (p[0], p[k])).collect::<Vec<_>>(),
                        5.0,
                    )
                },
                style: style(r) + 4 * usize::from(r.dx() < 0.06),
            })
            .collect(),
    };
    plot::line_plot(
        &doc.join("seed_study_plate.png"),
        2,
        &[
            panel("Plate drift (centroid)", "x − x₀ (m)", 1, false, false),
            panel("Heave, last 15 s", "y − y₀ (m)", 2, false, true),
            panel("Pitch, last 15 s", "degrees", 3, false, true),
            panel(
                "Bending, last 15 s",
                "deviation from rigid (m)",
                4,
                true,
                true,
            ),
        ],
    )?;
    Ok(())
}

/// The machine: CPU model and core count (Linux), for the document.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("model name"))
                .map(|l| l.trim_start_matches([' ', '\t', ':']).to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, usize::from);
    format!("{cpu} ({cores} cores)")
}

/// `seed-study.md`.
fn write_doc(args: &Args, runs: &[RunResult]) -> Result<(), Failure> {
    let mut md = String::new();
    let w = &mut md;
    let dxs = args
        .dx
        .iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(",");
    writeln!(
        w,
        "# The paper's study: waves against still water, elastic against rigid ice\n"
    )?;
    writeln!(
        w,
        "Written by `cargo run --release --example seed_study -- --dx {dxs} --t-end {}` \
         (issue 8); do not edit by hand. The scene is the paper's (Meylan, Tran-Duc & \
         Thamwattana, section 4; PHYSICS.md §6): a 16 m flume, 1.2 m of water at 20 °C, the \
         piston `x(t) = S cos(2πt/T − π)` with S = 0.1 m and T = 1.5 s, an 18° beach and a \
         2 m × 0.5 m ice plate at −1 °C (E = 1e8 Pa), for 300 s. The paper does not say how \
         its plate is held; with waves ours is on a weak horizontal mooring (a critically \
         damped spring of 10 s surge period on its centre of mass, `plate.mooring_period`), \
         which leaves heave, pitch and bending free but stops the wave drift that otherwise \
         carries it onto the beach within the 300 s. The still-water twin has no piston and \
         a free plate (no drift force to hold); the rigid variants replace the elastic plate \
         by a rigid one. Each run's machine is in the table of runs; this page was \
         written on {}.\n",
        args.t_end,
        machine()
    )?;
    let missing: Vec<String> = args
        .dx
        .iter()
        .flat_map(|d| args.scenes.iter().map(move |s| (d, s)))
        .filter(|(d, s)| {
            !runs.iter().any(|r| {
                (r.dx() - **d).abs() < 1e-12
                    && r.scene.name == **s
                    && r.reached >= args.t_end - 1e-6
            })
        })
        .map(|(d, s)| format!("{s} at Δx = {d} m"))
        .collect();
    if !missing.is_empty() {
        writeln!(
            w,
            "**Not yet run to {} s:** {}. The tables show what the runs reached.\n",
            args.t_end,
            missing.join("; ")
        )?;
    }

    writeln!(w, "## Runs and their cost\n")?;
    writeln!(
        w,
        "| case | Δx (m) | fluid / wall / ice particles | steps | reached (s) | wall time | threads | µs per particle-step | fluid share | commit | machine |"
    )?;
    writeln!(w, "|---|---|---|---|---|---|---|---|---|---|---|")?;
    for r in runs {
        writeln!(
            w,
            "| {} | {} | {} / {} / {} | {} | {:.1}{} | {:.0} s ({:.1} h) | {} | {:.2} | {:.0}% | {} | {} |",
            r.label(),
            r.dx(),
            r.particles[0],
            r.particles[1],
            r.particles[2],
            r.steps,
            r.reached,
            if r.failure.is_empty() {
                ""
            } else {
                " (failed)"
            },
            r.wall_s,
            r.wall_s / 3600.0,
            r.threads,
            r.cost(),
            100.0 * r.fluid_share,
            r.commit,
            if r.machine.is_empty() {
                "not recorded"
            } else {
                &r.machine
            }
        )?;
    }
    writeln!(
        w,
        "\nThe fluid share is the fluid step's part of the wall time (neighbours, PPE, \
         shifting); the rest is the ice (its sub-steps), the interface, heat and output. Wall \
         times are those of the runs as they ran: where runs shared the machine with others \
         (the threads column says how many each had), compare the µs per particle-step and \
         the fluid share rather than the wall times of two runs.\n"
    )?;
    for r in runs.iter().filter(|r| !r.failure.is_empty()) {
        writeln!(
            w,
            "- {} failed at {:.2} s: {}",
            r.label(),
            r.reached,
            r.failure
        )?;
    }

    waves_section(w, runs)?;
    melt_section(w, runs)?;
    planar_section(w, args.t_end)?;
    plate_section(w, runs)?;
    cost_section(w, runs)?;
    convergence_section(w, runs)?;
    write_atomic(&args.doc.join("seed-study.md"), md.as_bytes())?;
    Ok(())
}

/// Wave height and length in front of the plate.
fn waves_section(w: &mut String, runs: &[RunResult]) -> Result<(), Failure> {
    let Some(p) = runs.iter().find_map(|r| r.scene.piston.clone()) else {
        return Ok(());
    };
    let depth = runs[0].scene.water.depth;
    let k = wavenumber(p.period, depth, 9.81);
    let (h_lin, l_lin) = (2.0 * p.stroke * piston_height_ratio(k, depth), 2.0 * PI / k);
    writeln!(w, "\n## Waves in front of the plate\n")?;
    writeln!(
        w,
        "H (twice the mean first-harmonic amplitude) and λ (from the phase slope) over the \
         gauges at 4–8 m, as in the flume study (`piston_waves.md`). Linear theory: \
         H = {h_lin:.3} m, λ = {l_lin:.3} m; the paper measured H = {} m, λ = {} m. The third-order \
         Stokes wavelength of the measured H is given too: these waves are steep (ka ≈ 0.3). \
         The window 6–12 s is the incident wave before reflections from the plate and the beach \
         are back at the gauges; the last window is the last four periods of the run.\n",
        PAPER_WAVE.0, PAPER_WAVE.1
    )?;
    writeln!(
        w,
        "| case | window (s) | H (m) | vs linear | vs paper | λ (m) | vs linear | vs paper | vs Stokes(H) |"
    )?;
    writeln!(w, "|---|---|---|---|---|---|---|---|---|")?;
    for r in runs.iter().filter(|r| r.waves()) {
        for &((t0, t1), h, l) in &r.waves {
            let ls = 2.0 * PI / stokes_wavenumber(p.period, depth, h, 9.81);
            writeln!(
                w,
                "| {} | {t0:.1}–{t1:.1} | {h:.3} | {:+.1}% | {:+.1}% | {l:.3} | {:+.1}% | {:+.1}% | {:+.1}% |",
                r.label(),
                100.0 * (h / h_lin - 1.0),
                100.0 * (h / PAPER_WAVE.0 - 1.0),
                100.0 * (l / l_lin - 1.0),
                100.0 * (l / PAPER_WAVE.1 - 1.0),
                100.0 * (l / ls - 1.0),
            )?;
        }
    }
    Ok(())
}

/// Melted mass, the ratio waves/still, where the ice melts, and the pictures.
fn melt_section(w: &mut String, runs: &[RunResult]) -> Result<(), Failure> {
    writeln!(w, "\n## Melting\n")?;
    writeln!(
        w,
        "Melted mass = converted particles plus `Σ φ m` of the partly melted ones (PHYSICS.md \
         §3), in kg per metre of flume width. The still-water reference is conduction only (the \
         fluid has no thermal buoyancy): the planar two-phase Stefan solution for ice at −1 °C \
         against water at 20 °C far away, over the submerged faces (bottom and sides to the \
         draft); corners and the plate's settling make it an estimate.\n\n\
         ![melted mass](seed_study_melt.png)\n"
    )?;
    writeln!(
        w,
        "| case | at 100 s | at 200 s | at 300 s | at the end | top layer's share at 300 s |"
    )?;
    writeln!(w, "|---|---|---|---|---|---|")?;
    for r in runs {
        let end = r
            .melt_series
            .last()
            .map_or("—".into(), |(t, m)| format!("{m:.4} ({t:.0} s)"));
        writeln!(
            w,
            "| {} | {} | {} | {} | {end} | {} |",
            r.label(),
            opt(r.melt[1], 4),
            opt(r.melt[2], 4),
            opt(r.melt[3], 4),
            r.top_share[3].map_or("—".into(), |(s, m)| if m > 0.0 {
                format!("{:.0}%", 100.0 * s)
            } else {
                "no melt".into()
            }),
        )?;
    }
    if let Some(r) = runs.iter().find(|r| !r.waves()) {
        writeln!(
            w,
            "| still water, conduction reference | {} | {} | {} | | 0% (dry top) |",
            opt(conduction_melt_mass(&r.scene, 100.0), 4),
            opt(conduction_melt_mass(&r.scene, 200.0), 4),
            opt(conduction_melt_mass(&r.scene, 300.0), 4),
        )?;
    }
    writeln!(
        w,
        "\n**Ratio waves / still** (the paper: {PAPER_RATIO} at 300 s):\n"
    )?;
    writeln!(w, "| ice | Δx (m) | at 100 s | at 200 s | at 300 s |")?;
    writeln!(w, "|---|---|---|---|---|")?;
    for r in runs.iter().filter(|r| r.waves()) {
        let Some(s) = runs
            .iter()
            .find(|s| !s.waves() && s.elastic() == r.elastic() && (s.dx() - r.dx()).abs() < 1e-12)
        else {
            continue;
        };
        let ratio = |k: usize| match (r.melt[k], s.melt[k]) {
            (Some(a), Some(b)) if b > 0.0 => format!("{:.2}", a / b),
            (Some(a), Some(_)) if a > 0.0 => "still: no melt".into(),
            (Some(_), Some(_)) => "no melt".into(),
            _ => "—".into(),
        };
        writeln!(
            w,
            "| {} | {} | {} | {} | {} |",
            if r.elastic() { "elastic" } else { "rigid" },
            r.dx(),
            ratio(1),
            ratio(2),
            ratio(3)
        )?;
    }
    let alpha_w = 0.598 / (1000.0 * 4182.0);
    writeln!(
        w,
        "\nWhy the melt depends on Δx: the thermal boundary layer over 300 s is \
         √(α_w t) = {:.1} mm in water, and the conduction melt depth is {:.1} mm, both well \
         below every Δx here (and below the paper's 1 cm). SPH conducts heat across the \
         interface over about one spacing: the flux is about k ΔT/Δx instead of \
         k ΔT/√(π α t), and an ice particle must take ρ_i Δx² (c_i ΔT + L φ) of heat before it \
         counts as melted, a heat that grows as Δx². Coarse runs therefore melt too little, \
         and the melt grows under refinement until Δx resolves the boundary layer; the ratio \
         waves/still at a Δx above it is a ratio of under-resolved fluxes, which is why it is \
         reported per Δx with its trend and not as one number.\n",
        1e3 * (alpha_w * 300.0f64).sqrt(),
        1e3 * conduction_melt_depth(300.0, 20.0, -1.0)
    )?;
    writeln!(
        w,
        "### Pictures around the plate (temperature: blue cold, white 0 °C, red warm; ice lighter)\n"
    )?;
    for r in runs {
        if r.pictures.is_empty() {
            continue;
        }
        writeln!(w, "{}:\n", r.label())?;
        let row = |cell: &dyn Fn(f64, &str) -> String| {
            let cells: Vec<String> = r.pictures.iter().map(|(t, f)| cell(*t, f)).collect();
            format!("| {} |", cells.join(" | "))
        };
        writeln!(w, "{}", row(&|t, _| format!("t = {t:.0} s")))?;
        writeln!(w, "|{}", "---|".repeat(r.pictures.len()))?;
        writeln!(w, "{}\n", row(&|t, f| format!("![t = {t:.0} s]({f})")))?;
    }
    Ok(())
}

/// Plate motion and bending.
fn plate_section(w: &mut String, runs: &[RunResult]) -> Result<(), Failure> {
    writeln!(w, "\n## Plate motion\n")?;
    writeln!(
        w,
        "With waves the plate is on its weak surge mooring (above), which holds its drift \
         towards the beach; in still water it floats free, and what moves it there is the \
         water's spurious motion (issue 3). Heave and pitch are standard deviations over the last \
         30 s (the mean heave is the plate's mean level against its start; it is submerged when \
         it has sunk by more than its 4.15 cm freeboard); bending is the largest distance of an ice particle from the plate's best rigid \
         motion over the run (round-off for rigid ice).\n\n![plate motion](seed_study_plate.png)\n"
    )?;
    writeln!(
        w,
        "| case | state at the end | drift at the end (m) | mean heave (m) | heave (m) | pitch (°) | largest bending (m) |"
    )?;
    writeln!(w, "|---|---|---|---|---|---|---|")?;
    for r in runs {
        if let Some(m) = plate_motion(r) {
            writeln!(
                w,
                "| {} | {} | {:.3} | {:.3} | {:.4} | {:.2} | {:.2e} |",
                r.label(),
                m.state(&r.scene),
                m.drift,
                m.level,
                m.heave,
                m.pitch,
                m.bend
            )?;
        }
    }
    Ok(())
}

/// Elastic against rigid ice, and convergence with Δx.
fn cost_section(w: &mut String, runs: &[RunResult]) -> Result<(), Failure> {
    writeln!(w, "\n## Elastic against rigid ice\n")?;
    writeln!(
        w,
        "| case | Δx (m) | melt at the end, elastic / rigid | wall time, elastic / rigid |"
    )?;
    writeln!(w, "|---|---|---|---|")?;
    for e in runs.iter().filter(|r| r.elastic()) {
        let Some(r) = runs
            .iter()
            .find(|r| !r.elastic() && r.waves() == e.waves() && (r.dx() - e.dx()).abs() < 1e-12)
        else {
            continue;
        };
        let last = |x: &RunResult| x.melt_series.last().map_or(0.0, |p| p.1);
        let melt = if last(r) > 0.0 {
            format!("{:.2}", last(e) / last(r))
        } else {
            format!("{:.3} / {:.3} kg/m", last(e), last(r))
        };
        writeln!(
            w,
            "| {} | {} | {melt} | {:.2} |",
            if e.waves() { "waves" } else { "still" },
            e.dx(),
            e.wall_s / r.wall_s
        )?;
    }
    Ok(())
}

/// Planar melting in 1-D at the study's resolutions: water at `T_∞` on `x < 0` and ice at
/// `T_s0` on `x > 0` (each at its own density, `floe-heat`'s default operator and explicit
/// integrator, `h = 1.3 Δx`, insulated ends far from the front), run for `t_end`. Returns
/// the melted mass per unit area `Σ φ m` (kg/m²), to be compared with
/// `ρ_i s(t_end)` of [`conduction_melt_depth`], and the wall time.
fn planar_melt(dx: f64, t_end: f64, t_water: f64, t_ice: f64) -> Result<(f64, f64), Failure> {
    use floe::heat::material::{ICE_DENSITY, WATER_DENSITY};
    use floe::heat::{Heat, HeatParams, MeltingSolid, SinglePhase, ThermalMaterial, ThermalSet};
    use floe::kernel::{CubicSpline, ParticleSet, Periodicity, lattice};
    let reach = (4.0 * 1.2e-6 * t_end).sqrt().max(8.0 * dx);
    let n = (reach / dx).ceil() * dx;
    let water_set = ParticleSet::<1>::from_lattice(
        lattice::fill_box([-n].into(), [0.0].into(), dx)?,
        dx,
        WATER_DENSITY,
    )?;
    let ice_set = ParticleSet::<1>::from_lattice(
        lattice::fill_box([0.0].into(), [n].into(), dx)?,
        dx,
        ICE_DENSITY,
    )?;
    let (water, ice) = (SinglePhase::water(), MeltingSolid::ice());
    let mut e_water = vec![water.enthalpy(t_water, 1.0); water_set.len()];
    let mut e_ice = vec![ice.enthalpy(t_ice, 0.0); ice_set.len()];
    let mut heat = Heat::new(
        CubicSpline::<1>::new(1.3 * dx)?,
        HeatParams::default(),
        Periodicity::none(),
    )?;
    let start = Instant::now();
    let mut sets = [
        ThermalSet::new(&water_set, &mut e_water, &water),
        ThermalSet::new(&ice_set, &mut e_ice, &ice),
    ];
    heat.update_neighbours(&sets)?;
    heat.step(&mut sets, t_end)?;
    let melted = (0..ice_set.len())
        .map(|i| ice.liquid_fraction(sets[1].enthalpy[i]) * ice_set.mass[i])
        .sum();
    Ok((melted, start.elapsed().as_secs_f64()))
}

/// The 1-D planar melt against Δx (the resolution the melt needs).
fn planar_section(w: &mut String, t_end: f64) -> Result<(), Failure> {
    let exact = floe::heat::material::ICE_DENSITY * conduction_melt_depth(t_end, 20.0, -1.0);
    writeln!(
        w,
        "\n### What resolution the melt needs: planar melting in 1-D\n"
    )?;
    writeln!(
        w,
        "The same heat operator in 1-D: water at 20 °C against ice at −1 °C, no flow, for \
         {t_end} s ([`planar_melt`](../../examples/seed_study.rs)); exact melted mass \
         ρ_i s = {exact:.3} kg/m² (the similarity solution above). This is the still-water \
         case's submerged face without the plate, the corners or the fluid's motion.\n"
    )?;
    writeln!(
        w,
        "| Δx (mm) | melted Σ φ m (kg/m²) | of the exact | wall time (ms) |"
    )?;
    writeln!(w, "|---|---|---|---|")?;
    let mut within = None;
    for dx in [0.08, 0.04, 0.02, 0.01, 0.005, 0.0025, 0.00125] {
        let (m, wall) = planar_melt(dx, t_end, 20.0, -1.0)?;
        let ratio = m / exact;
        if (ratio - 1.0).abs() <= 0.1 && within.is_none() {
            within = Some(dx);
        } else if (ratio - 1.0).abs() > 0.1 {
            within = None;
        }
        writeln!(
            w,
            "| {} | {m:.4} | {:.1}% | {:.1} |",
            dx * 1e3,
            100.0 * ratio,
            wall * 1e3
        )?;
    }
    match within {
        Some(dx) => writeln!(
            w,
            "\nThe planar melt is within 10% of the exact from Δx = {} mm down; coarser \
             spacings melt too little (none where one spacing of ice takes more heat than \
             the face conducts in {t_end} s).",
            dx * 1e3
        )?,
        None => writeln!(
            w,
            "\nThe planar melt is not within 10% of the exact at any Δx here."
        )?,
    }
    Ok(())
}

/// Each case's quantities side by side over Δx (coarse to fine).
fn convergence_section(w: &mut String, runs: &[RunResult]) -> Result<(), Failure> {
    let mut dxs: Vec<f64> = runs.iter().map(RunResult::dx).collect();
    dxs.sort_by(|a, b| b.total_cmp(a));
    dxs.dedup();
    writeln!(w, "\n## Convergence with Δx\n")?;
    let head: Vec<String> = dxs
        .iter()
        .map(|d| format!("Δx = {} cm", d * 100.0))
        .collect();
    writeln!(w, "| case | quantity | {} |", head.join(" | "))?;
    writeln!(w, "|---|---|{}", "---|".repeat(dxs.len()))?;
    // Each scene once, in the order of its first run (runs are ordered by Δx, then scene).
    let mut names: Vec<&str> = Vec::new();
    for r in runs {
        if !names.contains(&r.scene.name.as_str()) {
            names.push(&r.scene.name);
        }
    }
    type Quantity = (&'static str, fn(&RunResult) -> Option<f64>, usize);
    let quantities: [Quantity; 6] = [
        ("H over 6–12 s (m)", |r| r.waves.first().map(|w| w.1), 3),
        ("λ over 6–12 s (m)", |r| r.waves.first().map(|w| w.2), 3),
        (
            "melt at the end (kg/m)",
            |r| r.melt_series.last().map(|p| p.1),
            4,
        ),
        ("reached (s)", |r| Some(r.reached), 1),
        (
            "drift at the end (m)",
            |r| plate_motion(r).map(|m| m.drift),
            2,
        ),
        ("wall time (h)", |r| Some(r.wall_s / 3600.0), 2),
    ];
    for name in names {
        for (label, get, digits) in &quantities {
            let cells: Vec<String> = dxs
                .iter()
                .map(|d| {
                    let run = runs
                        .iter()
                        .find(|r| r.scene.name == name && (r.dx() - d).abs() < 1e-12);
                    opt(run.and_then(get), *digits)
                })
                .collect();
            if cells.iter().all(|c| c == "—") {
                continue;
            }
            writeln!(w, "| {name} | {label} | {} |", cells.join(" | "))?;
        }
    }
    Ok(())
}
