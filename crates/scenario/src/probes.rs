//! Probes and the run recorder: wave gauges (free-surface elevation at `x`), pressure probes
//! (Shepard interpolation), paddle and plate motion, energies, written as CSV time series;
//! particle snapshots as ParaView and PNG files ([`crate::output`]).

use crate::build::{Layout, SceneKernel, SceneSimulation};
use crate::output::{ParticleFrame, Phase, csv_text, png_bytes, pvd_text, vtu_text, write_atomic};
use crate::plot;
use crate::scene::Probes;
use crate::{Error, Result};
use floe_coupling::{Observer, Simulation, StepReport};
use floe_heat::ThermalMaterial;
use floe_isph::Fluid;
use floe_kernel::{Kernel, Vector};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Free-surface elevation `η` at `x` (m above the still-water level `depth`): the highest
/// fluid particle centre within `Δx` of `x`, plus `Δx/2` (the top of its cell), minus
/// `depth`; zero for water at rest on the lattice, NaN where no water is within `Δx` of `x`.
pub fn gauge_elevation(fluid: &Fluid<2>, x: f64, dx: f64, depth: f64) -> f64 {
    let top = fluid
        .particles
        .position
        .iter()
        .filter(|p| (p[0] - x).abs() <= dx)
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max);
    if top.is_finite() {
        top + 0.5 * dx - depth
    } else {
        f64::NAN
    }
}

/// Pressure at `point` by Shepard interpolation of the fluid's pressure,
/// `P(x) = Σ_j V_j P_j W(x − x_j) / Σ_j V_j W(x − x_j)` (exact for a constant field, no
/// deficit at the surface); NaN where no fluid particle is within the kernel's support.
pub fn pressure_at<K: Kernel<2>>(fluid: &Fluid<2>, kernel: &K, point: &Vector<2>) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    let support = kernel.support_radius();
    let p = &fluid.particles;
    for j in 0..p.len() {
        let r = (point - p.position[j]).norm();
        if r < support {
            let vw = p.mass[j] / p.density[j] * kernel.w(r);
            num += vw * fluid.pressure[j];
            den += vw;
        }
    }
    if den > 0.0 { num / den } else { f64::NAN }
}

/// Rigid motion of a particle body from its initial positions `x0` to `x`: the mass-free
/// centroid displacement, the best-fit rotation angle
/// `θ = atan2(Σ r⁰ × r, Σ r⁰ · r)` (2-D Procrustes, `r` relative to the centroids) and the
/// largest distance of a particle from that rigid motion (the bending of an elastic plate;
/// round-off for a rigid one). Returns `(displacement, θ, bend)`.
pub fn rigid_fit(x0: &[Vector<2>], x: &[Vector<2>]) -> (Vector<2>, f64, f64) {
    let n = x0.len().min(x.len());
    let (c0, c) = (centroid(&x0[..n]), centroid(&x[..n]));
    let (mut cross, mut dot) = (0.0, 0.0);
    for (p0, p) in x0.iter().zip(x) {
        let (a, b) = (p0 - c0, p - c);
        cross += a[0] * b[1] - a[1] * b[0];
        dot += a.dot(&b);
    }
    let theta = cross.atan2(dot);
    let (s, co) = theta.sin_cos();
    let bend = x0
        .iter()
        .zip(x)
        .map(|(p0, p)| {
            let a = p0 - c0;
            let fit = c + Vector::<2>::new(co * a[0] - s * a[1], s * a[0] + co * a[1]);
            (p - fit).norm()
        })
        .fold(0.0, f64::max);
    (c - c0, theta, bend)
}

/// Temperature and liquid fraction from a thermal law and enthalpies, or the constant
/// `(temperature, phi)` where heat is off; appended to the frame with `phase` and `set`.
fn extend_thermal(
    f: &mut ParticleFrame,
    m: usize,
    law: Option<(&dyn ThermalMaterial, &[f64])>,
    constant: (f64, f64),
    phase: Phase,
    set: i32,
) {
    match law {
        Some((mat, e)) if e.len() == m => {
            f.temperature.extend(e.iter().map(|&e| mat.temperature(e)));
            f.liquid_fraction
                .extend(e.iter().map(|&e| mat.liquid_fraction(e)));
        }
        _ => {
            f.temperature.extend(std::iter::repeat_n(constant.0, m));
            f.liquid_fraction.extend(std::iter::repeat_n(constant.1, m));
        }
    }
    f.phase.extend(std::iter::repeat_n(phase, m));
    f.set.extend(std::iter::repeat_n(set, m));
    let n = f.position.len();
    f.free_surface.resize(n, false);
    f.stress.resize(n, [0.0; 3]);
    f.force.resize(n, Vector::zeros());
    f.pressure.resize(n, 0.0);
}

/// The mean of `points` (zero for none).
fn centroid(points: &[Vector<2>]) -> Vector<2> {
    points.iter().fold(Vector::<2>::zeros(), |a, p| a + p) / points.len().max(1) as f64
}

/// All particles of the simulation as one frame: fluid, walls (the paddle's marked), then
/// plates. With heat on, temperatures and liquid fractions come from each set's thermal law
/// and enthalpy; walls are adiabatic and drawn at the water's initial temperature. Without
/// heat, every set keeps its initial temperature.
pub fn frame(sim: &SceneSimulation, layout: &Layout) -> ParticleFrame {
    let mut f = ParticleFrame::default();
    let fl = sim.fluid();
    let n = fl.particles.len();
    f.position.extend_from_slice(&fl.particles.position);
    f.velocity.extend_from_slice(&fl.particles.velocity);
    f.pressure.extend_from_slice(&fl.pressure);
    f.density.extend_from_slice(&fl.particles.density);
    f.force.extend_from_slice(sim.fluid_interface_forces());
    f.free_surface.extend_from_slice(&fl.free_surface);
    let water = sim.fluid_material().zip(sim.fluid_enthalpy());
    extend_thermal(
        &mut f,
        n,
        water,
        (layout.water_temperature, 1.0),
        Phase::Water,
        0,
    );
    let mut set = 1;
    let mut sigma = Vec::new();
    for (k, w) in sim.walls().iter().enumerate() {
        let m = w.particles.len();
        f.position.extend_from_slice(&w.particles.position);
        f.velocity.extend_from_slice(&w.particles.velocity);
        f.pressure.extend_from_slice(&w.pressure);
        f.density.extend_from_slice(&w.particles.density);
        let phase = if layout.paddle == Some(k) {
            Phase::Paddle
        } else {
            Phase::Wall
        };
        extend_thermal(&mut f, m, None, (layout.water_temperature, 0.0), phase, set);
        set += 1;
    }
    for i in 0..sim.n_structures() {
        let Some(s) = sim.structure(i) else { continue };
        let m = s.len();
        f.position.extend_from_slice(s.positions());
        f.velocity.extend_from_slice(s.velocities());
        f.pressure
            .extend_from_slice(sim.structure_pressure(i).unwrap_or(&[]));
        f.density
            .extend(s.masses().iter().zip(s.volumes()).map(|(m, v)| m / v));
        f.force
            .extend_from_slice(sim.structure_forces(i).unwrap_or(&[]));
        if s.cauchy_stress(&mut sigma) {
            f.stress.resize(f.position.len() - m, [0.0; 3]);
            f.stress
                .extend(sigma.iter().map(|s| [s[(0, 0)], s[(1, 1)], s[(0, 1)]]));
        }
        let law = sim.structure_material(i).zip(sim.structure_enthalpy(i));
        let t0 = layout
            .body_temperature
            .get(i)
            .copied()
            .unwrap_or(layout.water_temperature);
        extend_thermal(&mut f, m, law, (t0, 0.0), Phase::Ice, set);
        set += 1;
    }
    f
}

/// The simulation's last good state ([`Simulation::last_good`], the start of a failed
/// step) as a frame: fluid then structures (walls are not in the snapshot), temperatures
/// from the snapshot's enthalpies where heat is on. Written after a failed step so that the
/// state before the failure is kept.
pub fn last_good_frame(sim: &SceneSimulation, layout: &Layout) -> ParticleFrame {
    let snap = sim.last_good();
    let mut f = ParticleFrame::default();
    let sets = std::iter::once((
        &snap.fluid,
        Phase::Water,
        &snap.fluid_enthalpy,
        sim.fluid_material(),
    ))
    .chain(snap.structures.iter().enumerate().map(|(i, s)| {
        let e = snap
            .structure_enthalpy
            .get(i)
            .unwrap_or(&snap.fluid_enthalpy);
        (s, Phase::Ice, e, sim.structure_material(i))
    }));
    for (set, (p, phase, e, law)) in sets.enumerate() {
        f.position.extend_from_slice(&p.position);
        f.velocity.extend_from_slice(&p.velocity);
        f.density.extend_from_slice(&p.density);
        if set == 0 {
            f.pressure.extend_from_slice(&snap.pressure);
        }
        let t0 = match phase {
            Phase::Water => layout.water_temperature,
            _ => layout
                .body_temperature
                .get(set - 1)
                .copied()
                .unwrap_or(layout.water_temperature),
        };
        let phi = if phase == Phase::Water { 1.0 } else { 0.0 };
        extend_thermal(
            &mut f,
            p.len(),
            law.zip(Some(e.as_slice())),
            (t0, phi),
            phase,
            set as i32,
        );
    }
    f
}

/// What a run cost, by module (s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Costs {
    /// Fluid steps (`floe_isph::StepReport::step_seconds`), PPE included.
    pub fluid: f64,
    /// Of which PPE assembly.
    pub assemble: f64,
    /// Of which PPE solve.
    pub solve: f64,
    /// Probes and output files (the recorder's own time).
    pub output: f64,
    /// Steps taken.
    pub steps: u64,
    /// PPE iterations, summed over the steps (`floe_isph::StepReport::iterations`).
    pub ppe_iterations: u64,
    /// Coupling iterations, summed over the steps
    /// (`floe_coupling::StepReport::coupling_iterations`).
    pub coupling_iterations: u64,
    /// The structures' sub-steps, summed over the steps (the largest of any structure per
    /// step, `floe_coupling::StepReport::max_substeps`).
    pub substeps: u64,
    /// Steps taken with their coupling iterations unconverged at the cap
    /// (`floe_coupling::StepReport::coupling_converged` false).
    pub unconverged: u64,
}

/// What a [`Recorder`] carries over into a resumed run (saved in the checkpoint): how many
/// rows of `probes.csv` belong to the saved state, when the next probe row and snapshot are
/// due, the snapshot series so far, and the references of the energy and melt columns.
#[derive(Debug, Clone, PartialEq)]
pub struct RecorderState {
    /// Rows of `probes.csv` (after its header) recorded up to the saved state.
    pub rows: u64,
    /// Simulated time of the next probe row (s).
    pub next_probe: f64,
    /// Simulated time of the next snapshot (s).
    pub next_snapshot: f64,
    /// The `particles.pvd` series: time and file of each snapshot.
    pub pvd: Vec<(f64, String)>,
    /// Fluid potential energy of the first row (the `fluid_potential` column's zero).
    pub energy0: Option<f64>,
    /// Melted ice mass of the last step (kg per unit depth).
    pub melted: f64,
}

/// The panels of `png/curves.png` from the rows of `probes.csv`: the free-surface elevation
/// at each wave gauge (`eta_x*`) against time, and the melted ice mass (`melted_mass`).
fn curves(header: &str, rows: &[String]) -> Vec<plot::Panel> {
    let names: Vec<&str> = header.split(',').collect();
    let values: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            r.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let column = |k: usize| -> Vec<(f64, f64)> {
        values
            .iter()
            .filter_map(|v| Some((*v.first()?, *v.get(k)?)))
            .filter(|(t, y)| t.is_finite() && y.is_finite())
            .collect()
    };
    let series = |prefix: &str| -> Vec<plot::Series> {
        names
            .iter()
            .enumerate()
            .filter(|(_, n)| n.starts_with(prefix))
            .enumerate()
            .map(|(style, (k, n))| plot::Series {
                name: match n.strip_prefix("eta_x") {
                    Some(x) => format!("gauge at x = {x} m"),
                    None => n.replace('_', " "),
                },
                points: column(k),
                style,
            })
            .collect()
    };
    let panel = |title: &str, y_label: &str, series| plot::Panel {
        title: title.to_string(),
        x_label: "t (s)".to_string(),
        y_label: y_label.to_string(),
        log_x: false,
        log_y: false,
        series,
    };
    vec![
        panel("free surface at the wave gauges", "η (m)", series("eta_x")),
        panel("melted ice", "melted mass (kg/m)", series("melted_mass")),
    ]
}

/// The observer of a scene's run: samples the probes every `probe_interval`, writes a
/// snapshot (`snapshots/particles_NNNNN.vtu`, `png/frame_NNNNN.png`, the `particles.pvd`
/// series) every `snapshot_interval`, and rewrites `probes.csv` and its curves
/// (`png/curves.png`: the wave gauges and the melted mass against time) with each snapshot,
/// before each checkpoint and at [`finish`](Self::finish). Every file is written atomically.
pub struct Recorder {
    out: PathBuf,
    layout: Layout,
    probes: Probes,
    probe_interval: f64,
    snapshot_interval: f64,
    next_probe: f64,
    next_snapshot: f64,
    rows: Vec<String>,
    header: String,
    pvd: Vec<(f64, String)>,
    energy0: Option<f64>,
    /// Melted ice mass of the last step (kg per unit depth; converted plus partly melted).
    melted: f64,
    box_lo: Vector<2>,
    box_hi: Vector<2>,
    /// Costs so far.
    pub costs: Costs,
}

impl Recorder {
    /// A recorder writing into `out` (created, with `snapshots/` and `png/`).
    ///
    /// # Errors
    /// [`Error::Io`] if the folders cannot be created.
    pub fn new(
        out: &Path,
        layout: Layout,
        probes: Probes,
        probe_interval: f64,
        snapshot_interval: f64,
        tank: (f64, f64),
    ) -> Result<Self> {
        for d in [out.to_path_buf(), out.join("snapshots"), out.join("png")] {
            std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
        }
        let mut header = String::from("t,step,dt");
        for x in &probes.gauges {
            header.push_str(&format!(",eta_x{x}"));
        }
        for p in &probes.pressure {
            header.push_str(&format!(",p_x{}_y{}", p[0], p[1]));
        }
        if layout.paddle.is_some() {
            header.push_str(",paddle_x");
        }
        for i in 0..layout.bodies.len() {
            header.push_str(&format!(
                ",plate{i}_dx,plate{i}_dy,plate{i}_angle,plate{i}_bend,plate{i}_force_x,plate{i}_force_y,plate{i}_mass"
            ));
        }
        header.push_str(",melted_mass,fluid_kinetic,fluid_potential,structure_kinetic,max_speed");
        let margin = (layout.dx * 4.0).max(0.05);
        Ok(Self {
            out: out.to_path_buf(),
            box_lo: Vector::<2>::new(-margin, -margin),
            box_hi: Vector::<2>::new(tank.0 + margin, (2.0 * layout.depth).min(tank.1) + margin),
            layout,
            probes,
            probe_interval,
            snapshot_interval,
            next_probe: 0.0,
            next_snapshot: 0.0,
            rows: Vec::new(),
            header,
            pvd: Vec::new(),
            energy0: None,
            melted: 0.0,
            costs: Costs::default(),
        })
    }

    /// One row of probe values at the simulation's current state.
    fn sample(&mut self, sim: &SceneSimulation, step: u64, dt: f64) {
        let l = &self.layout;
        let fluid = sim.fluid();
        let mut row = format!("{:.9e},{step},{dt:.6e}", sim.time());
        for &x in &self.probes.gauges {
            row.push_str(&format!(
                ",{:.6e}",
                gauge_elevation(fluid, x, l.dx, l.depth)
            ));
        }
        for p in &self.probes.pressure {
            let v = pressure_at(fluid, sim.isph().kernel(), &Vector::<2>::new(p[0], p[1]));
            row.push_str(&format!(",{v:.6e}"));
        }
        if let Some(k) = l.paddle {
            let face = sim.walls()[k]
                .particles
                .position
                .iter()
                .map(|p| p[0])
                .fold(f64::NEG_INFINITY, f64::max);
            row.push_str(&format!(",{:.6e}", face + 0.5 * l.dx));
        }
        let mut ke_s = 0.0;
        for (i, b) in l.bodies.iter().enumerate() {
            let Some(s) = sim.structure(i) else { continue };
            let force = sim
                .structure_forces(i)
                .unwrap_or(&[])
                .iter()
                .fold(Vector::<2>::zeros(), |a, f| a + f);
            ke_s += s.kinetic_energy();
            let mass: f64 = s.masses().iter().sum();
            // After melting removed particles, the pairing with the initial positions is
            // lost: the centroid's displacement is still defined, angle and bending are not.
            let (d, theta, bend) = if s.len() == b.initial.len() {
                rigid_fit(&b.initial, s.positions())
            } else {
                (
                    centroid(s.positions()) - centroid(&b.initial),
                    f64::NAN,
                    f64::NAN,
                )
            };
            row.push_str(&format!(
                ",{:.6e},{:.6e},{theta:.6e},{bend:.6e},{:.6e},{:.6e},{mass:.6e}",
                d[0], d[1], force[0], force[1]
            ));
        }
        row.push_str(&format!(",{:.6e}", self.melted));
        let p = &fluid.particles;
        let ke: f64 = (0..p.len())
            .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
            .sum();
        let pe: f64 = (0..p.len())
            .map(|i| p.mass[i] * l.gravity * p.position[i][1])
            .sum();
        let pe0 = *self.energy0.get_or_insert(pe);
        let vmax = p.velocity.iter().map(|v| v.norm()).fold(0.0, f64::max);
        row.push_str(&format!(",{ke:.6e},{:.6e},{ke_s:.6e},{vmax:.6e}", pe - pe0));
        self.rows.push(row);
    }

    /// Writes snapshot number `k` of the current state (VTU, PNG) and the series.
    fn snapshot(&mut self, sim: &SceneSimulation) -> Result<()> {
        let k = self.pvd.len();
        let f = frame(sim, &self.layout);
        let name = format!("snapshots/particles_{k:05}.vtu");
        write_atomic(&self.out.join(&name), vtu_text(&f).as_bytes())?;
        self.pvd.push((sim.time(), name));
        write_atomic(
            &self.out.join("particles.pvd"),
            pvd_text(&self.pvd).as_bytes(),
        )?;
        let png = png_bytes(&f, self.layout.dx, self.box_lo, self.box_hi, 1600)?;
        write_atomic(&self.out.join(format!("png/frame_{k:05}.png")), &png)?;
        self.write_csv()
    }

    /// Rewrites `probes.csv` and the curves drawn from it, `png/curves.png`.
    fn write_csv(&self) -> Result<()> {
        write_atomic(
            &self.out.join("probes.csv"),
            csv_text(&self.header, &self.rows).as_bytes(),
        )?;
        let path = self.out.join("png/curves.png");
        plot::line_plot(&path, 2, &curves(&self.header, &self.rows)).map_err(|e| Error::Io {
            path,
            source: std::io::Error::other(e),
        })
    }

    /// Records the initial state (a probe row and snapshot 0).
    ///
    /// # Errors
    /// [`Error::Io`] for a file that cannot be written.
    pub fn start(&mut self, sim: &SceneSimulation) -> Result<()> {
        let t0 = Instant::now();
        self.sample(sim, sim.steps(), 0.0);
        self.next_probe = sim.time() + self.probe_interval;
        self.next_snapshot = sim.time() + self.snapshot_interval;
        self.snapshot(sim)?;
        self.costs.output += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// Writes the last probe row and snapshot (if not yet written at this time) and
    /// `probes.csv`; called at the end of a run and after a failure, so that nothing
    /// recorded is lost.
    ///
    /// # Errors
    /// [`Error::Io`] for a file that cannot be written.
    pub fn finish(&mut self, sim: &SceneSimulation) -> Result<()> {
        let t = sim.time();
        if !self
            .rows
            .last()
            .is_some_and(|r| r.starts_with(&format!("{t:.9e},")))
        {
            self.sample(sim, sim.steps(), 0.0);
        }
        if self.pvd.last().is_none_or(|(s, _)| *s < t) {
            self.snapshot(sim)?;
        }
        self.write_csv()
    }

    /// The header of `probes.csv`.
    pub fn header(&self) -> &str {
        &self.header
    }

    /// What a resumed run needs to carry on recording (see [`RecorderState`]).
    pub fn state(&self) -> RecorderState {
        RecorderState {
            rows: self.rows.len() as u64,
            next_probe: self.next_probe,
            next_snapshot: self.next_snapshot,
            pvd: self.pvd.clone(),
            energy0: self.energy0,
            melted: self.melted,
        }
    }

    /// Rewrites `probes.csv` with every row so far (before a checkpoint, so that the file
    /// on disk always holds the rows a checkpoint counts).
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be written.
    pub fn write_probes(&self) -> Result<()> {
        self.write_csv()
    }

    /// Carries on from `state` instead of [`start`](Self::start): the first `state.rows`
    /// rows of the output folder's `probes.csv` are kept (rows written after the state was
    /// saved — the last row of an interrupted run — are dropped, so that none is
    /// duplicated), the snapshot series and the next probe and snapshot times are taken
    /// from `state`; the next snapshot overwrites any file numbered after the series.
    ///
    /// # Errors
    /// [`Error::Checkpoint`] (naming `probes.csv`) if the file is missing, has another
    /// header or fewer rows than `state` counts.
    pub fn resume(&mut self, state: &RecorderState) -> Result<()> {
        let path = self.out.join("probes.csv");
        let bad = |message: String| Error::Checkpoint {
            path: path.clone(),
            message,
        };
        let text = std::fs::read_to_string(&path)
            .map_err(|e| bad(format!("cannot read the probes of the run: {e}")))?;
        let mut lines = text.lines();
        if lines.next() != Some(self.header.as_str()) {
            return Err(bad("its header is not this scene's".into()));
        }
        let want = usize::try_from(state.rows).unwrap_or(usize::MAX);
        self.rows = lines.take(want).map(str::to_owned).collect();
        if self.rows.len() < want {
            return Err(bad(format!(
                "{} rows, the checkpoint counts {}",
                self.rows.len(),
                state.rows
            )));
        }
        self.next_probe = state.next_probe;
        self.next_snapshot = state.next_snapshot;
        self.pvd.clone_from(&state.pvd);
        self.energy0 = state.energy0;
        self.melted = state.melted;
        Ok(())
    }
}

impl Observer<SceneKernel, 2> for Recorder {
    fn observe(
        &mut self,
        sim: &Simulation<SceneKernel, 2>,
        report: &StepReport<2>,
    ) -> std::result::Result<(), String> {
        let t0 = Instant::now();
        self.costs.fluid += report.fluid.step_seconds;
        self.costs.assemble += report.fluid.assemble_seconds;
        self.costs.solve += report.fluid.solve_seconds;
        self.costs.steps += 1;
        self.costs.ppe_iterations += report.fluid.iterations as u64;
        self.costs.coupling_iterations += report.coupling_iterations as u64;
        self.costs.substeps += report.max_substeps as u64;
        self.costs.unconverged += u64::from(!report.coupling_converged);
        if let Some(h) = &report.heat {
            self.melted = h.melted_mass;
        }
        let eps = 1e-9 * report.dt;
        if report.time >= self.next_probe - eps {
            self.sample(sim, report.step, report.dt);
            while self.next_probe <= report.time + eps {
                self.next_probe += self.probe_interval.max(f64::MIN_POSITIVE);
                if self.probe_interval == 0.0 {
                    break;
                }
            }
        }
        if self.snapshot_interval > 0.0 && report.time >= self.next_snapshot - eps {
            self.snapshot(sim).map_err(|e| e.to_string())?;
            while self.next_snapshot <= report.time + eps {
                self.next_snapshot += self.snapshot_interval;
            }
        }
        self.costs.output += t0.elapsed().as_secs_f64();
        Ok(())
    }
}
