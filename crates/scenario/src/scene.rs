//! Scenes: the [`Scene`] struct, built in Rust or read from TOML (every table denies
//! unknown keys), and its validation before anything runs. The format is documented key by
//! key in `docs/scene-format.md`.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A 2-D wave-flume scene: a tank of water with an optional piston wave-maker at its left
/// end, an optional sloped beach at its right end, floating plates, probes and output times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name (used for output folders and `floe list`).
    pub name: String,
    /// One line saying what the scene is.
    #[serde(default)]
    pub description: String,
    /// Particle spacing and kernel.
    pub resolution: Resolution,
    /// End time and output intervals.
    pub time: Time,
    /// The tank.
    pub tank: TankSpec,
    /// The water.
    pub water: Water,
    /// The beach at the right end (none: a vertical wall).
    #[serde(default)]
    pub beach: Option<BeachSpec>,
    /// The piston wave-maker at the left end (none: a fixed wall).
    #[serde(default)]
    pub piston: Option<PistonSpec>,
    /// Floating plates (ice floes).
    #[serde(default)]
    pub plate: Vec<PlateSpec>,
    /// Heat conduction and melting (none: off).
    #[serde(default)]
    pub heat: Option<HeatSpec>,
    /// The coupling's numerics.
    #[serde(default)]
    pub coupling: CouplingSpec,
    /// Probes written as CSV time series.
    #[serde(default)]
    pub probes: Probes,
}

/// `[resolution]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resolution {
    /// Particle spacing `Δx` (m).
    pub dx: f64,
    /// Smoothing length over spacing `h/Δx` (default 1.3, PHYSICS.md §1).
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: f64,
    /// The kernel.
    #[serde(default)]
    pub kernel: KernelChoice,
}

fn default_h_over_dx() -> f64 {
    1.3
}

/// The SPH kernel of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelChoice {
    /// The M4 cubic spline (PHYSICS.md §1, the paper's eq. 16 corrected), support `2h`.
    #[default]
    CubicSpline,
}

/// `[time]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Simulated time (s).
    pub t_end: f64,
    /// Largest time step (s; the fluid's adaptive step is never longer).
    #[serde(default = "default_max_dt")]
    pub max_dt: f64,
    /// Interval between probe samples (s; 0: every step).
    #[serde(default)]
    pub probe_interval: f64,
    /// Interval between particle snapshots, VTK and PNG (s; 0: only the first and last).
    #[serde(default)]
    pub snapshot_interval: f64,
    /// Interval between periodic checkpoints (`checkpoint.bin`, s; 0: none). A checkpoint
    /// is also written at the end, after a failed step (the last good state) and on SIGINT.
    #[serde(default)]
    pub checkpoint_interval: f64,
}

fn default_max_dt() -> f64 {
    1e-2
}

/// `[tank]`: inner faces `x ∈ [0, length]`, `y ∈ [0, height]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TankSpec {
    /// Inner length (m).
    pub length: f64,
    /// Wall height (m).
    pub height: f64,
    /// Wall thickness in particle layers (at least the kernel support `2h/Δx`).
    #[serde(default = "default_layers")]
    pub wall_layers: usize,
}

fn default_layers() -> usize {
    3
}

/// `[water]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Water {
    /// Still-water depth `d` (m).
    pub depth: f64,
    /// Density `ρ₀` (kg/m³).
    #[serde(default = "default_water_density")]
    pub density: f64,
    /// Kinematic viscosity `ν` (m²/s).
    #[serde(default = "default_viscosity")]
    pub viscosity: f64,
    /// Initial temperature (°C).
    #[serde(default = "default_water_temperature")]
    pub temperature: f64,
    /// Coefficient `α` of the fluid's artificial viscosity with velocity scale `√(g d)`
    /// (`floe_isph::ArtificialViscosity`); 0 switches it off.
    #[serde(default)]
    pub artificial_viscosity: f64,
    /// Weight `β` of the density-invariant source in the pressure Poisson equation,
    /// `(1 − β) ∇·u*/Δt + β (ρ₀ − ρ*)/(ρ₀ Δt²)` (`floe_isph::PpeSource::Blend`, PHYSICS.md §2):
    /// 0 is the paper's divergence-free source alone, which lets the summation density
    /// drift (the piston flume's water compresses by several per cent over 20 s); a small
    /// `β` pulls it back to `ρ₀`.
    #[serde(default)]
    pub density_blend: f64,
    /// Whether the fluid's particle shifting (`floe_isph::Shifting`, default coefficients)
    /// is on.
    #[serde(default = "default_shifting")]
    pub shifting: bool,
}

fn default_shifting() -> bool {
    true
}

fn default_water_density() -> f64 {
    1000.0
}
fn default_viscosity() -> f64 {
    1.0e-6
}
fn default_water_temperature() -> f64 {
    20.0
}

/// `[beach]`: a plane slope rising from the floor at `toe` to the right wall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeachSpec {
    /// Where the slope leaves the floor (m).
    pub toe: f64,
    /// Slope angle (degrees).
    pub angle_deg: f64,
}

/// `[piston]`: the wave-maker paddle, its face at `x = 0` at `t = 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PistonSpec {
    /// Which motion drives it.
    pub motion: PistonMotion,
    /// Stroke amplitude `S` (m; `paper` and `ramped`).
    #[serde(default)]
    pub stroke: f64,
    /// Period `T` (s; `paper` and `ramped`).
    #[serde(default)]
    pub period: f64,
    /// Ramp length in periods (`ramped`).
    #[serde(default)]
    pub ramp_periods: f64,
    /// Displacement time series, CSV `t, x` (`csv`; relative to the scene file).
    #[serde(default)]
    pub file: String,
    /// Paddle height (m; default: the tank's height).
    #[serde(default)]
    pub height: Option<f64>,
}

/// The motions a piston can follow ([`crate::motion`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PistonMotion {
    /// The paper's eq. 15, `x = S cos(2πt/T − π)` ([`PaperPiston`](crate::motion::PaperPiston)).
    Paper,
    /// `S sin(2πt/T)` ramped in ([`RampedSinusoid`](crate::motion::RampedSinusoid)).
    Ramped,
    /// A time series from CSV ([`TimeSeries`](crate::motion::TimeSeries)).
    Csv,
}

/// `[[plate]]`: a floating plate released at its hydrostatic draft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlateSpec {
    /// Elastic (total-Lagrangian SPH) or rigid.
    pub model: PlateModel,
    /// `x` of the centre (m).
    pub centre: f64,
    /// Length (m).
    pub length: f64,
    /// Thickness (m).
    pub thickness: f64,
    /// Density (kg/m³).
    #[serde(default = "default_ice_density")]
    pub density: f64,
    /// Young's modulus `E` (Pa; elastic).
    #[serde(default = "default_youngs")]
    pub youngs_modulus: f64,
    /// Poisson's ratio (elastic).
    #[serde(default = "default_poisson")]
    pub poisson_ratio: f64,
    /// Initial temperature (°C).
    #[serde(default = "default_ice_temperature")]
    pub temperature: f64,
    /// How a rigid plate is held.
    #[serde(default)]
    pub constraint: PlateConstraint,
    /// A weak horizontal mooring of a free plate (`floe_coupling::Mooring`, PHYSICS.md §6):
    /// the surge period `T` (s) of the plate's mass on the spring, `k = M (2π/T)²`, anchored
    /// at the plate's initial centre. None (the default): the plate drifts freely.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mooring_period: Option<f64>,
    /// The mooring's damping ratio `ζ` (`c = 2 ζ √(k M)`); default 1, critical.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mooring_damping_ratio: Option<f64>,
}

fn default_ice_density() -> f64 {
    917.0
}
fn default_youngs() -> f64 {
    1e8
}
fn default_poisson() -> f64 {
    0.3
}
fn default_ice_temperature() -> f64 {
    -1.0
}

/// The plate's model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlateModel {
    /// `floe_elastic::ElasticBody` (Saint-Venant–Kirchhoff).
    Elastic,
    /// `floe_elastic::RigidBody`.
    Rigid,
}

/// How a rigid plate is held (`floe_elastic::Constraint`); an elastic plate is free.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlateConstraint {
    /// Free to translate and rotate.
    #[default]
    Free,
    /// Heave only.
    Heave,
    /// Held fixed.
    Fixed,
}

/// `[heat]`, an empty table whose presence switches on heat conduction over water and
/// plates with melting (PHYSICS.md §3; water `floe_heat::SinglePhase::water`, plates
/// `floe_heat::MeltingSolid::ice`, walls adiabatic, `floe_heat::HeatParams::default`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatSpec {}

/// `[coupling]`: force relaxation and the strong coupling's iterations
/// (`floe_coupling::CouplingIterations`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingSpec {
    /// Interface-force relaxation `ω ∈ (0, 1]` (1: none;
    /// `floe_coupling::SimulationBuilder::force_relaxation`).
    #[serde(default = "default_relaxation")]
    pub relaxation: f64,
    /// Most coupling iterations a step (1: the explicit coupling).
    #[serde(default = "default_iterations")]
    pub iterations: usize,
    /// The iterations' relative velocity tolerance.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// The iterations' interface update.
    #[serde(default)]
    pub update: UpdateSpec,
    /// The structures' velocity the iterations match.
    #[serde(default)]
    pub velocity: VelocitySpec,
    /// What a step does whose iterations end unconverged at `iterations` (left out of the
    /// written TOML at its default, so that scenes and their checkpoints' hashes from before
    /// the key stay the same).
    #[serde(default, skip_serializing_if = "UnconvergedSpec::is_default")]
    pub on_unconverged: UnconvergedSpec,
}

fn default_relaxation() -> f64 {
    1.0
}

fn default_iterations() -> usize {
    floe_coupling::CouplingIterations::default().max_iterations
}

fn default_tolerance() -> f64 {
    floe_coupling::CouplingIterations::default().tolerance
}

impl Default for CouplingSpec {
    fn default() -> Self {
        Self {
            relaxation: default_relaxation(),
            iterations: default_iterations(),
            tolerance: default_tolerance(),
            update: UpdateSpec::default(),
            velocity: VelocitySpec::default(),
            on_unconverged: UnconvergedSpec::default(),
        }
    }
}

impl CouplingSpec {
    /// The coupling iterations these keys ask for.
    ///
    /// ```
    /// use floe_scenario::scene::{CouplingSpec, UpdateSpec, VelocitySpec};
    /// let spec = CouplingSpec {
    ///     iterations: 30,
    ///     update: UpdateSpec::QuasiNewton,
    ///     velocity: VelocitySpec::Mean,
    ///     ..CouplingSpec::default()
    /// };
    /// let c = spec.iterations();
    /// assert_eq!(c.max_iterations, 30);
    /// assert_eq!(c.update, floe_coupling::InterfaceUpdate::QuasiNewton);
    /// assert_eq!(c.velocity, floe_coupling::InterfaceVelocity::StepMean);
    /// ```
    pub fn iterations(&self) -> floe_coupling::CouplingIterations {
        floe_coupling::CouplingIterations {
            max_iterations: self.iterations,
            tolerance: self.tolerance,
            update: match self.update {
                UpdateSpec::Aitken => floe_coupling::InterfaceUpdate::Aitken,
                UpdateSpec::QuasiNewton => floe_coupling::InterfaceUpdate::QuasiNewton,
            },
            velocity: match self.velocity {
                VelocitySpec::End => floe_coupling::InterfaceVelocity::EndOfStep,
                VelocitySpec::Mean => floe_coupling::InterfaceVelocity::StepMean,
            },
            on_unconverged: match self.on_unconverged {
                UnconvergedSpec::Accept => floe_coupling::Unconverged::Accept,
                UnconvergedSpec::Fail => floe_coupling::Unconverged::Fail,
            },
            ..floe_coupling::CouplingIterations::default()
        }
    }
}

/// `[coupling] on_unconverged`: `"accept"` (`floe_coupling::Unconverged::Accept`: the step is
/// taken and counted in the summary's `unconverged_coupling_steps`) or `"fail"`
/// (`Unconverged::Fail`: the run stops with an error and a checkpoint of the step before).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UnconvergedSpec {
    /// Take the step.
    #[default]
    Accept,
    /// Fail the run.
    Fail,
}

impl UnconvergedSpec {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// `[coupling] update`: `"aitken"` (`floe_coupling::InterfaceUpdate::Aitken`) or
/// `"quasi-newton"` (`InterfaceUpdate::QuasiNewton`, IQN-ILS).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UpdateSpec {
    /// Aitken's dynamic relaxation.
    #[default]
    Aitken,
    /// The interface quasi-Newton update.
    QuasiNewton,
}

/// `[coupling] velocity`: `"end"` (`floe_coupling::InterfaceVelocity::EndOfStep`) or
/// `"mean"` (`InterfaceVelocity::StepMean`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocitySpec {
    /// The structures' velocity at the step's end.
    #[default]
    End,
    /// Their mean velocity over the step.
    Mean,
}

/// `[probes]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probes {
    /// `x` of each wave gauge (m).
    #[serde(default)]
    pub gauges: Vec<f64>,
    /// `[x, y]` of each pressure probe (m).
    #[serde(default)]
    pub pressure: Vec<[f64; 2]>,
}

/// The bundled scenes (`scenes/*.toml`), by name.
pub const BUNDLED: [(&str, &str); 6] = [
    (
        "seed_wave_ice",
        include_str!("../../../scenes/seed_wave_ice.toml"),
    ),
    (
        "seed_still_water",
        include_str!("../../../scenes/seed_still_water.toml"),
    ),
    (
        "seed_wave_rigid_ice",
        include_str!("../../../scenes/seed_wave_rigid_ice.toml"),
    ),
    (
        "seed_still_rigid_ice",
        include_str!("../../../scenes/seed_still_rigid_ice.toml"),
    ),
    (
        "piston_flume",
        include_str!("../../../scenes/piston_flume.toml"),
    ),
    (
        "small_tank",
        include_str!("../../../scenes/small_tank.toml"),
    ),
];

impl Scene {
    /// Parses and validates a scene from TOML text; `source` names it in errors.
    ///
    /// # Errors
    /// [`Error::Format`] for invalid TOML, an unknown or missing key or a value of the wrong
    /// type (the message starts with the dotted key); the errors of
    /// [`validate`](Self::validate).
    ///
    /// ```
    /// use floe_scenario::Scene;
    /// let text = floe_scenario::scene::BUNDLED[0].1;
    /// let scene = Scene::from_toml(text, "seed_wave_ice").unwrap();
    /// assert_eq!(scene.tank.length, 16.0);
    /// let bad = text.replace("length = 16.0", "length = \"long\"");
    /// let err = Scene::from_toml(&bad, "bad").unwrap_err().to_string();
    /// assert!(err.contains("tank.length"), "{err}");
    /// ```
    pub fn from_toml(text: &str, source: &str) -> Result<Self> {
        let format = |message: String| Error::Format {
            path: source.into(),
            message,
        };
        let de = toml::Deserializer::parse(text).map_err(|e| format(e.to_string()))?;
        let scene: Scene = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner().to_string();
            format(if path == "." || path.is_empty() {
                inner
            } else {
                format!("`{path}`: {inner}")
            })
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// Reads a scene file, or a bundled scene by name ([`BUNDLED`]) if no such file exists.
    ///
    /// # Errors
    /// [`Error::Io`] if neither exists or the file cannot be read; as
    /// [`from_toml`](Self::from_toml).
    pub fn load(path_or_name: &str) -> Result<Self> {
        let path = Path::new(path_or_name);
        if !path.exists()
            && let Some((name, text)) = BUNDLED.iter().find(|(n, _)| *n == path_or_name)
        {
            return Self::from_toml(text, name);
        }
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let mut scene = Self::from_toml(&text, &path.display().to_string())?;
        // A CSV motion file is relative to the scene file.
        if let Some(p) = scene.piston.as_mut()
            && !p.file.is_empty()
            && Path::new(&p.file).is_relative()
            && let Some(dir) = path.parent()
        {
            p.file = dir.join(&p.file).display().to_string();
        }
        Ok(scene)
    }

    /// The scene as TOML text (the inverse of [`from_toml`](Self::from_toml)).
    ///
    /// # Errors
    /// [`Error::Format`] if serialisation fails (it does not for a valid scene).
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::Format {
            path: self.name.clone(),
            message: e.to_string(),
        })
    }

    /// The paper's scene (PHYSICS.md §6) built in Rust: basin 16 m × 4 m, depth 1.2 m,
    /// piston `S = 0.1 m`, `T = 1.5 s` (eq. 15), 18° beach from `x = 12 m`, an elastic ice
    /// plate 2 m × 0.5 m (`E = 1e8 Pa`, −1 °C) centred at `x = 10 m` on a weak horizontal
    /// mooring (surge period 10 s, critically damped), water at 20 °C, 300 s,
    /// cubic spline; at spacing `dx` (the paper: 0.01 m). Gauges every metre from 2 to 8 m
    /// (the paddle's mean position is at `x = S`), interface-force relaxation 0.5 and
    /// artificial viscosity 0.05 (the fluid's free surface needs it, `docs/ARCHITECTURE.md`).
    /// It is `scenes/seed_wave_ice.toml` with `dx` given.
    pub fn seed_wave_ice(dx: f64) -> Self {
        Self {
            name: "seed_wave_ice".into(),
            description: "The paper's scene: piston waves on an elastic ice plate in a 16 m flume with an 18° beach".into(),
            resolution: Resolution {
                dx,
                h_over_dx: 1.3,
                kernel: KernelChoice::CubicSpline,
            },
            time: Time {
                t_end: 300.0,
                max_dt: 1e-2,
                probe_interval: 0.02,
                snapshot_interval: 10.0,
                checkpoint_interval: 0.0,
            },
            tank: TankSpec {
                length: 16.0,
                height: 4.0,
                wall_layers: 3,
            },
            water: Water {
                depth: 1.2,
                density: 1000.0,
                viscosity: 1.0e-6,
                temperature: 20.0,
                artificial_viscosity: 0.05,
                density_blend: 0.05,
                shifting: true,
            },
            beach: Some(BeachSpec {
                toe: 12.0,
                angle_deg: 18.0,
            }),
            piston: Some(PistonSpec {
                motion: PistonMotion::Paper,
                stroke: 0.1,
                period: 1.5,
                ramp_periods: 0.0,
                file: String::new(),
                height: Some(2.0),
            }),
            plate: vec![PlateSpec {
                model: PlateModel::Elastic,
                centre: 10.0,
                length: 2.0,
                thickness: 0.5,
                density: 917.0,
                youngs_modulus: 1e8,
                poisson_ratio: 0.3,
                temperature: -1.0,
                constraint: PlateConstraint::Free,
                mooring_period: Some(10.0),
                mooring_damping_ratio: None,
            }],
            heat: Some(HeatSpec {}),
            coupling: CouplingSpec {
                relaxation: 0.5,
                ..CouplingSpec::default()
            },
            probes: Probes {
                gauges: vec![2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0],
                pressure: vec![[8.0, 0.6]],
            },
        }
    }

    /// Checks every value before anything runs: sizes positive and finite, ranges of the
    /// physical constants, bodies inside the tank, plates floating (lighter than water and
    /// not below the floor), `Δx` at most a quarter of the smallest body dimension, probes
    /// inside the tank.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the dotted key, the value and the rule; the first broken
    /// rule is reported.
    pub fn validate(&self) -> Result<()> {
        let check = |key: &str, value: f64, ok: bool, rule: &str| -> Result<()> {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(Error::invalid(key, value, rule))
            }
        };
        let positive = |key: &str, v: f64| check(key, v, v > 0.0, "must be > 0 (and finite)");
        if self.name.trim().is_empty() {
            return Err(Error::invalid("name", "\"\"", "must not be empty"));
        }
        let r = &self.resolution;
        positive("resolution.dx", r.dx)?;
        check(
            "resolution.h_over_dx",
            r.h_over_dx,
            (1.0..=2.0).contains(&r.h_over_dx),
            "must be in [1, 2]",
        )?;
        let t = &self.time;
        positive("time.t_end", t.t_end)?;
        positive("time.max_dt", t.max_dt)?;
        check(
            "time.probe_interval",
            t.probe_interval,
            t.probe_interval >= 0.0,
            "must be >= 0",
        )?;
        check(
            "time.snapshot_interval",
            t.snapshot_interval,
            t.snapshot_interval >= 0.0,
            "must be >= 0",
        )?;
        check(
            "time.checkpoint_interval",
            t.checkpoint_interval,
            t.checkpoint_interval >= 0.0,
            "must be >= 0",
        )?;
        let k = &self.tank;
        positive("tank.length", k.length)?;
        positive("tank.height", k.height)?;
        let support = 2.0 * r.h_over_dx;
        if (k.wall_layers as f64) < support - 1e-9 {
            return Err(Error::invalid(
                "tank.wall_layers",
                k.wall_layers,
                format!("must cover the kernel support 2h/Δx = {support}"),
            ));
        }
        let w = &self.water;
        positive("water.depth", w.depth)?;
        check(
            "water.depth",
            w.depth,
            w.depth < k.height,
            "must be below the tank's height",
        )?;
        positive("water.density", w.density)?;
        check(
            "water.viscosity",
            w.viscosity,
            w.viscosity >= 0.0,
            "must be >= 0",
        )?;
        check(
            "water.temperature",
            w.temperature,
            w.temperature >= 0.0 && w.temperature < 100.0,
            "liquid water: must be in [0, 100) °C",
        )?;
        check(
            "water.artificial_viscosity",
            w.artificial_viscosity,
            w.artificial_viscosity >= 0.0,
            "must be >= 0",
        )?;
        check(
            "water.density_blend",
            w.density_blend,
            (0.0..=1.0).contains(&w.density_blend),
            "must be in [0, 1]",
        )?;
        let quarter = |key: &str, size: f64| {
            check(
                "resolution.dx",
                r.dx,
                r.dx <= size / 4.0,
                &format!("must be at most {key} / 4 = {} m", size / 4.0),
            )
        };
        quarter("water.depth", w.depth)?;
        let mut left = 0.0;
        if let Some(p) = &self.piston {
            if p.motion != PistonMotion::Csv {
                positive("piston.stroke", p.stroke)?;
                positive("piston.period", p.period)?;
                check(
                    "piston.stroke",
                    p.stroke,
                    4.0 * p.stroke < k.length,
                    "the stroke 2S must be under half the tank's length",
                )?;
                left = 2.0 * p.stroke;
            } else if p.file.is_empty() {
                return Err(Error::invalid(
                    "piston.file",
                    "\"\"",
                    "a `csv` motion needs a file",
                ));
            }
            check(
                "piston.ramp_periods",
                p.ramp_periods,
                p.ramp_periods >= 0.0,
                "must be >= 0",
            )?;
            if let Some(h) = p.height {
                check(
                    "piston.height",
                    h,
                    h > w.depth,
                    "must be above the water's depth",
                )?;
            }
        }
        let mut right = k.length;
        if let Some(b) = &self.beach {
            check(
                "beach.toe",
                b.toe,
                b.toe > left && b.toe < k.length,
                &format!("must be inside the tank, in ({left}, {})", k.length),
            )?;
            check(
                "beach.angle_deg",
                b.angle_deg,
                b.angle_deg > 0.0 && b.angle_deg < 90.0,
                "must be in (0, 90)",
            )?;
            // Where the slope meets the still-water level.
            right = right.min(b.toe + w.depth / b.angle_deg.to_radians().tan());
        }
        for (i, p) in self.plate.iter().enumerate() {
            let key = |f: &str| format!("plate[{i}].{f}");
            positive(&key("length"), p.length)?;
            positive(&key("thickness"), p.thickness)?;
            positive(&key("density"), p.density)?;
            check(
                &key("density"),
                p.density,
                p.density < w.density,
                "must be below the water's density for the plate to float",
            )?;
            let draft = p.density / w.density * p.thickness;
            check(
                &key("thickness"),
                p.thickness,
                draft < w.depth,
                &format!(
                    "the plate's draft {draft} m reaches below the floor (depth {} m)",
                    w.depth
                ),
            )?;
            check(
                &key("thickness"),
                p.thickness,
                w.depth - draft + p.thickness < k.height,
                "the plate's top must be inside the tank",
            )?;
            let (lo, hi) = (p.centre - 0.5 * p.length, p.centre + 0.5 * p.length);
            check(
                &key("centre"),
                p.centre,
                lo > left && hi < right,
                &format!(
                    "the plate [{lo}, {hi}] must lie inside the water, x in ({left}, {right:.4})"
                ),
            )?;
            quarter(&key("thickness"), p.thickness)?;
            quarter(&key("length"), p.length)?;
            if p.model == PlateModel::Elastic {
                positive(&key("youngs_modulus"), p.youngs_modulus)?;
                check(
                    &key("poisson_ratio"),
                    p.poisson_ratio,
                    p.poisson_ratio > -1.0 && p.poisson_ratio < 0.5,
                    "must be in (-1, 0.5)",
                )?;
                if p.constraint != PlateConstraint::Free {
                    return Err(Error::invalid(
                        key("constraint"),
                        format!("{:?}", p.constraint),
                        "an elastic plate floats free",
                    ));
                }
            }
            if let Some(period) = p.mooring_period {
                check(
                    &key("mooring_period"),
                    period,
                    period > 0.0,
                    "the mooring's surge period must be > 0 s",
                )?;
                if p.constraint != PlateConstraint::Free {
                    return Err(Error::invalid(
                        key("mooring_period"),
                        period,
                        "only a free plate is moored (a held plate does not drift)",
                    ));
                }
            }
            if let Some(zeta) = p.mooring_damping_ratio {
                check(
                    &key("mooring_damping_ratio"),
                    zeta,
                    zeta >= 0.0 && p.mooring_period.is_some(),
                    "must be >= 0, with a mooring_period",
                )?;
            }
            check(
                &key("temperature"),
                p.temperature,
                p.temperature <= 0.0 && p.temperature > -273.15,
                "ice: must be in (-273.15, 0] °C",
            )?;
        }
        check(
            "coupling.relaxation",
            self.coupling.relaxation,
            self.coupling.relaxation > 0.0 && self.coupling.relaxation <= 1.0,
            "must be in (0, 1]",
        )?;
        if self.coupling.iterations == 0 {
            return Err(Error::invalid(
                "coupling.iterations",
                0,
                "must be >= 1 (1: the explicit coupling)",
            ));
        }
        positive("coupling.tolerance", self.coupling.tolerance)?;
        for (i, &x) in self.probes.gauges.iter().enumerate() {
            check(
                &format!("probes.gauges[{i}]"),
                x,
                x > left && x < k.length,
                &format!("must be inside the tank, in ({left}, {})", k.length),
            )?;
        }
        for (i, p) in self.probes.pressure.iter().enumerate() {
            for (c, name) in ["x", "y"].iter().enumerate() {
                let hi = if c == 0 { k.length } else { k.height };
                check(
                    &format!("probes.pressure[{i}].{name}"),
                    p[c],
                    p[c] > 0.0 && p[c] < hi,
                    &format!("must be inside the tank, in (0, {hi})"),
                )?;
            }
        }
        Ok(())
    }
}
