//! Parameters of the incompressible fluid, with documented defaults.

use crate::{Error, Result};
use floe_kernel::Vector;

/// Source term of the pressure Poisson equation (PHYSICS.md §2, eq. 7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PpeSource {
    /// `(1/Δt) ∇·u*` — the paper's (Cummins & Rudman 1999). Default: it keeps the
    /// hydrostatic state exact and is free of the near-surface density deficit.
    DivergenceFree,
    /// `(ρ₀ - ρ*)/(ρ₀ Δt²)` with `ρ*` the summation density at the intermediate positions
    /// (Shao & Lo 2003): corrects accumulated volume drift.
    DensityInvariant,
    /// `(1 - α)` divergence-free `+ α` density-invariant, `0 ≤ α ≤ 1`.
    Blend(f64),
}

impl PpeSource {
    /// The weight `α` of the density-invariant part: 0, 1, or the blend's `α`; the
    /// divergence-free part weighs `1 − α`.
    ///
    /// ```
    /// use floe_isph::PpeSource;
    /// assert_eq!(PpeSource::DivergenceFree.density_weight(), 0.0);
    /// assert_eq!(PpeSource::Blend(0.05).density_weight(), 0.05);
    /// ```
    pub fn density_weight(self) -> f64 {
        match self {
            Self::DivergenceFree => 0.0,
            Self::DensityInvariant => 1.0,
            Self::Blend(a) => a,
        }
    }

    /// The source whose density-invariant weight is `alpha`: the divergence-free one for
    /// `alpha = 0` (none of the density summation's cost), `Blend(alpha)` otherwise (an
    /// `alpha` outside `[0, 1]` is refused by the parameter check).
    ///
    /// ```
    /// use floe_isph::PpeSource;
    /// assert_eq!(PpeSource::with_density_weight(0.0), PpeSource::DivergenceFree);
    /// assert_eq!(PpeSource::with_density_weight(0.05), PpeSource::Blend(0.05));
    /// ```
    pub fn with_density_weight(alpha: f64) -> Self {
        if alpha == 0.0 {
            Self::DivergenceFree
        } else {
            Self::Blend(alpha)
        }
    }
}

/// Discretisation of the velocity divergence in the PPE's divergence-free source.
///
/// The corrector applies the corrected gradient `G_i P = L_i Σ_j V_j (P_j - P_i) ∇_i W_ij`,
/// whose negative adjoint (volume-weighted) is the sum form
/// `D*_i u = Σ_j V_j (L_i u_i + L_j u_j)·∇_i W_ij`. With an adjoint pair the projection
/// `u = u* - Δt/ρ₀ G P` can only remove kinetic energy; with any other divergence it need not
/// be a projection at all. `D*` itself is not Galilean invariant where the support is
/// truncated (a free surface moving normal to itself would see a divergence `~ 2 u_n/h`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Divergence {
    /// `tr(L_i Σ_j V_j (u*_j - u*_i) ⊗ ∇_i W_ij)`, walls with the normal approach
    /// `n_i n_iᵀ (u*_w - u*_i)`: exact for linear fields, the most accurate on smooth flows
    /// (Taylor–Green, 50 × 50: worst kinetic-energy error 4.5% against 5.8% with
    /// [`Stable`](Self::Stable)). Not a projection on a disordered free surface: on a
    /// dam-break state (20 across, `T = 1.2`) the one-step map `u* → u` had spectral radius
    /// 1.04 (15 growing modes on a few particles near the surge front and the surface), and
    /// the dam break blew up at `T ≈ 2`.
    Corrected,
    /// `Σ_j V_j [L_j (u*_j - ū_i) + L_i (u*_i - ū_i)]·∇_i W_ij` with `ū_i` the Shepard mean of
    /// `u*` around `i`, walls with the normal approach `n_i n_iᵀ (u*_w - ū_i)`: `D*` applied
    /// to the velocity relative to its local mean. The particle-scale part of the velocity,
    /// where the instability lives, sees the adjoint form; uniform motion is divergence-free;
    /// smooth fields get the divergence to the order of `∇L` and `Σ_j V_j ∇W_ij`. On the
    /// same dam-break state the spectral radius is 1 (to 2e-8) and the dam break runs to the
    /// end of the experiment (20 and 40 across). (Walls weighted twice, the image of the
    /// approaching fluid in `D*`'s wall truncation, did as well on the dam break but made a
    /// light elastic floe's coupling blow up.) Default: free-surface flows need it.
    Stable,
}

/// Discretisation of the pressure gradient in the corrector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PressureGradient {
    /// Kernel-gradient-corrected difference form `L_iᵀ Σ_j V_j (P_j - P_i) ∇_i W_ij`: exact for
    /// a linear pressure, so the hydrostatic state balances gravity exactly. Default.
    Corrected,
    /// Symmetric form `ρ_i Σ_j m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i W_ij`: pairwise antisymmetric,
    /// conserves linear momentum to round-off, but carries the lattice error of the plain
    /// gradient (≈1% of `g` at `h = 1.3 Δx`).
    Symmetric,
}

/// Fickian particle shifting (Lind et al. 2012; Skillen et al. 2013):
/// `δr_i = -C h |u_i| Δt ∇C_i`, `∇C_i = Σ_j V_j (1 + 0.2 (W_ij/W(Δx))⁴) ∇_i W_ij` over fluid
/// and boundary particles, its component along the surface normal removed near a free
/// surface and, within 0.75 Δx of a boundary particle, its component towards that particle
/// along the boundary's normal (the boundary's pull on `∇C` weakens so close; see
/// `docs/ARCHITECTURE.md`), limited to `max_shift · h` per step; velocities are corrected
/// to first order, `u_i += (∇u)_i δr_i`, with `∇u` the corrected gradient over the fluid
/// only, and the corrected velocity kept within the range of the neighbours' velocities
/// (each component).
/// The velocity correction re-samples the fluid's own velocity field at the shifted
/// position: with the walls' no-slip velocity in `∇u`, the shear across the first wall layer
/// (`|u|/Δx`) turned a shift of `0.1 h` into a kick of `~ 0.1 |u|` per step and fed energy
/// into the dam break's surge (+20 to +70 J per 0.3 of `T` against the column's 39 J); the
/// range limit keeps a steep or noisy `∇u` from extrapolating past the neighbours (an
/// interpolation cannot leave their range), which held the 40-across dam break past
/// `T = 2.4`, where it otherwise blew up.
///
/// The default `C = 20` is the best of 5, 10, 20, 40 on the Taylor–Green vortex (Re = 100,
/// 50 × 50, worst kinetic-energy error over `t ≤ 1`: 8.2%, 4.4%, 3.7%, 4.3%); without
/// shifting that case breaks down at `t ≈ 0.18`.
///
/// On and next to a free surface the coefficient is `C_s` ([`Shifting::surface_coefficient`],
/// by default equal to `C`). There `∇C` is large from the truncated support alone, and its
/// tangential part, applied at `C = 20` (so at the `0.1 h` limit in every step), packs
/// particles together instead of spreading them. Buchner dam break, 40 over H, at `t* = 2`, density by summation
/// of the particles off the surface (mean, 90th percentile): `C = C_s = 20` +6.1%, +23%;
/// `C = 20, C_s = 5` +0.9%, +5.1%; `C = C_s = 10` +3.3%, +10%; `C = C_s = 5` +0.5%, +1.7%;
/// no shifting +2.1%, +6.4%. The Martin & Moyce front (20 and 40 across, RMS of Z with the
/// best release shift) is 3.6% and 5.0% with `C_s = 20`, 5.3% and 6.5% with `C_s = 5`: the
/// packed surge is slower, closer to the (slow) experiment. `C_s = 5` is not the default
/// yet: it changes the coarse piston flume (`crates/scenario/tests/it/piston_flume.rs`,
/// Δx = 0.1 m) from λ = 3.67 m to 3.33 m (third-order Stokes 3.71 m, linear 3.43 m), and the
/// flume study that chose its reference was run with `C_s = 20`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shifting {
    /// The coefficient `C` away from free surfaces (dimensionless).
    pub coefficient: f64,
    /// The coefficient `C_s` on free-surface particles and their neighbours (dimensionless).
    pub surface_coefficient: f64,
    /// Largest shift per step, as a fraction of `h`.
    pub max_shift: f64,
}

impl Default for Shifting {
    fn default() -> Self {
        Self {
            coefficient: 20.0,
            surface_coefficient: 20.0,
            max_shift: 0.1,
        }
    }
}

/// Artificial viscosity of Monaghan (1992) between approaching fluid particles,
/// `Π_ij = -α h c μ_ij / ρ₀` with `μ_ij = h u_ij·r_ij / (r² + 0.01 h²)` where
/// `u_ij·r_ij < 0` (0 otherwise), added to the predictor as `-Σ_j m_j Π_ij ∇_i W_ij`.
/// Pairwise antisymmetric (momentum conserving) and dissipative; it damps motions at the
/// particle scale and vanishes as `h → 0`. Its equivalent kinematic viscosity
/// `ν_art = α h c / (2(D + 2))` enters the viscous time-step limit.
///
/// An incompressible fluid has no sound speed: `c` is a velocity scale of the flow, e.g.
/// `√(g H)` for water of depth `H`. A still tank whose particles start displaced by
/// `0.2 Δx` (1 m × 0.5 m, 20 over the depth) keeps a largest speed of 0.095 m/s over 6 s
/// with `α = 0.05`, `c = √(g H)`; without it the speeds grow from the surface layer until
/// the run fails at `t ≈ 3.6 s` (`cargo run --release --example disturbed_tank -- 20 0.2 6
/// 0.05`, and `… 6 0`): the Dirichlet free surface alone does not damp particle-scale noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialViscosity {
    /// The coefficient `α` (dimensionless).
    pub alpha: f64,
    /// The velocity scale `c` (m/s).
    pub velocity_scale: f64,
}

impl ArtificialViscosity {
    /// `α = 0.05` with `c = √(|g| H)` for water of depth `depth` (m).
    pub fn for_depth(gravity: f64, depth: f64) -> Self {
        Self {
            alpha: 0.05,
            velocity_scale: (gravity.abs() * depth).sqrt(),
        }
    }

    /// The equivalent kinematic viscosity `α h c / (2(D + 2))` (m²/s) for smoothing length
    /// `h` in `D` dimensions.
    pub fn equivalent_viscosity(&self, h: f64, dimension: usize) -> f64 {
        self.alpha * h * self.velocity_scale / (2.0 * (dimension as f64 + 2.0))
    }
}

/// Constants of the adaptive time step
/// `Δt = min(C_u h/|u|max, C_ν h²/ν, C_a √(h/|a|max), Δt_max)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepControl {
    /// Advective (CFL) constant `C_u`; default 0.2.
    pub courant: f64,
    /// Viscous constant `C_ν`; default 0.125 (Morris et al. 1997).
    pub viscous: f64,
    /// Body-force constant `C_a`; default 0.25 (Monaghan 1992).
    pub force: f64,
    /// The user's upper bound `Δt_max` (s).
    pub max: f64,
}

impl Default for TimeStepControl {
    fn default() -> Self {
        Self {
            courant: 0.2,
            viscous: 0.125,
            force: 0.25,
            max: 1e-2,
        }
    }
}

/// The step to take towards an end time `remaining` seconds away, with `stable` the stable
/// step: `stable` while the end is [`LANDING_STEPS`] or more stable steps away, then
/// `remaining / n` with `n = ⌈remaining / stable⌉`, so that the run lands on the end in equal
/// steps, none shorter than `LANDING_STEPS / (LANDING_STEPS + 1)` of the step before while
/// the stable step holds (instead of ending on whatever fraction of a step is left).
///
/// A short step kicks the fluid: the density-invariant part of the PPE source (eq. 7 with
/// [`PpeSource::DensityInvariant`] or [`PpeSource::Blend`]) scales as `1/Δt²`, so the
/// pressure of a step `k` times shorter than the last is about `k²` times larger and the
/// velocity correction `k` times. Measured: the still seed scene's last step, 2.6e-4 s after
/// steps of 0.01 s, took the fluid's kinetic energy from 6.5 to 129 J/m and its largest speed
/// from 0.3 to 1.8 m/s; the Buchner dam break at 20 over H, ending on a step 30 times shorter
/// than the one before, read a wall pressure of −237 ρgH (−1.18 ρgH where the last two steps
/// shared what was left, against about +0.5 before and after).
///
/// ```
/// use floe_isph::landing_step;
/// assert_eq!(landing_step(0.01, 0.5), 0.01);
/// assert_eq!(landing_step(0.01, 0.004), 0.004);
/// assert!((landing_step(0.01, 0.0104) - 0.0052).abs() < 1e-15);
/// assert!((landing_step(0.01, 0.0995) - 0.00995).abs() < 1e-15);
/// ```
pub fn landing_step(stable: f64, remaining: f64) -> f64 {
    if remaining >= LANDING_STEPS * stable {
        return stable;
    }
    // The relative 1e-12 keeps a whole number of steps whole despite round-off.
    let n = (remaining / stable * (1.0 - 1e-12)).ceil().max(1.0);
    remaining / n
}

/// How many stable steps before the end [`landing_step`] starts to even out the steps.
pub const LANDING_STEPS: f64 = 10.0;

/// Gauge pressure at which water at 20 °C under one atmosphere cavitates (Pa): its vapour
/// pressure 2 339 Pa less the atmosphere's 101 325 Pa ([`FluidParams::cavitation_pressure`]).
pub const CAVITATION_PRESSURE: f64 = 2_339.0 - 101_325.0;

/// Everything the projection step needs to know about the fluid and its numerics.
#[derive(Debug, Clone, PartialEq)]
pub struct FluidParams<const D: usize> {
    /// Rest density `ρ₀` (kg/m³).
    pub rest_density: f64,
    /// Kinematic viscosity `ν` (m²/s).
    pub viscosity: f64,
    /// Gravity `g` (m/s²).
    pub gravity: Vector<D>,
    /// Regularisation `ε` of `r² + ε²` in the viscous and PPE operators, as a fraction of `h`
    /// (the paper: 0.001).
    pub epsilon: f64,
    /// PPE source term.
    pub source: PpeSource,
    /// Divergence form of the divergence-free source.
    pub divergence: Divergence,
    /// Pressure-gradient form of the corrector.
    pub gradient: PressureGradient,
    /// Kernel-gradient correction is used where the smallest eigenvalue of the moment matrix
    /// `M_i` is at least this (default 0.2, the splash threshold of Marrone et al. 2010);
    /// sparser, one-sided neighbourhoods (a surge front, a splash) use the plain operator.
    pub correction_min_eigenvalue: f64,
    /// First-order consistency correction of the PPE Laplacian for the hydrostatic pressure
    /// gradient of the fluid's mean motion, `ρ₀ (g - ā)` (`ā` its mass-mean acceleration of
    /// the last step): makes the operator exact for it where the support is truncated (free
    /// surface). Default on: without it the hydrostatic pressure near the surface is ~25% too
    /// high and a tank at rest does not stay at rest.
    pub laplacian_correction: bool,
    /// Safeguard keeping fluid particles out of boundaries (see `Isph::step`, step 5).
    /// Default on; inactive for fluid at rest.
    pub no_penetration: bool,
    /// Particle shifting; `None` switches it off.
    pub shifting: Option<Shifting>,
    /// Artificial viscosity between fluid particles; `None` (default) for none.
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// Free-surface threshold on `∇·r` (default 1.5 in 2-D, 2.4 in 3-D).
    pub free_surface_threshold: f64,
    /// Relative tolerance of the pressure solve, on the true residual `|b - A p|/|b|`.
    pub tolerance: f64,
    /// Iteration cap of iterative pressure solvers.
    pub max_iterations: usize,
    /// Time-step constants.
    pub time_step: TimeStepControl,
    /// Cavitation limit (Pa, gauge): the lowest pressure the water holds. The PPE's solution
    /// is limited from below to it, `P_i ← max(P_i, p_c)`, where the water would boil
    /// rather than pull: `p_c = p_v − p_atm`, its vapour pressure less the atmosphere's above
    /// the free surface (where `P = 0`); [`CAVITATION_PRESSURE`] for water at 20 °C under one
    /// atmosphere. Default `f64::NEG_INFINITY`: the pressure is left unlimited, and an
    /// instability (the explicit coupling of a light body) stays an error rather than being
    /// cut off into a bounded but wrong motion. It acts only on particles the PPE would put
    /// under nearly an atmosphere of tension, such as water caught in a slot narrower than
    /// the kernel between a structure and a wall, with no free surface detected above it, as
    /// the two open the slot (the sloshing tank, issue 6); the count is
    /// [`StepReport::cavitating`](crate::StepReport::cavitating).
    pub cavitation_pressure: f64,
    /// Speed limit (m/s): a fluid particle faster than this stops the run with
    /// [`Error::Unstable`]. Default 100 m/s, far above any speed of
    /// the scenes floe targets (waves, dam breaks of a few metres).
    pub max_speed: f64,
    /// Domain box `(lo, hi)`: a fluid particle outside is an error. `None`: unbounded.
    pub domain: Option<(Vector<D>, Vector<D>)>,
}

impl<const D: usize> FluidParams<D> {
    /// Water at 20 °C (ρ₀ = 1000 kg/m³, ν = 1.0e-6 m²/s) under gravity `-9.81` m/s² on the
    /// last axis, with every other parameter at its default.
    pub fn water() -> Self {
        let mut gravity = Vector::<D>::zeros();
        if D > 0 {
            gravity[D - 1] = -9.81;
        }
        Self {
            rest_density: 1000.0,
            viscosity: 1.0e-6,
            gravity,
            epsilon: 0.001,
            source: PpeSource::DivergenceFree,
            divergence: Divergence::Stable,
            gradient: PressureGradient::Corrected,
            correction_min_eigenvalue: 0.2,
            laplacian_correction: true,
            no_penetration: true,
            shifting: Some(Shifting::default()),
            artificial_viscosity: None,
            free_surface_threshold: floe_kernel::operators::free_surface_threshold(D),
            tolerance: 1e-8,
            max_iterations: 2000,
            time_step: TimeStepControl::default(),
            max_speed: 100.0,
            cavitation_pressure: f64::NEG_INFINITY,
            domain: None,
        }
    }

    /// Checks every parameter.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        let check = |name, value: f64, ok: bool, rule| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(Error::InvalidParameter { name, value, rule })
            }
        };
        check(
            "rest_density",
            self.rest_density,
            self.rest_density > 0.0,
            "must be > 0",
        )?;
        check(
            "viscosity",
            self.viscosity,
            self.viscosity >= 0.0,
            "must be >= 0",
        )?;
        for k in 0..D {
            check("gravity", self.gravity[k], true, "must be finite")?;
        }
        check("epsilon", self.epsilon, self.epsilon > 0.0, "must be > 0")?;
        check(
            "correction_min_eigenvalue",
            self.correction_min_eigenvalue,
            (0.0..1.0).contains(&self.correction_min_eigenvalue),
            "must be in [0, 1)",
        )?;
        if let PpeSource::Blend(a) = self.source {
            check(
                "source blend",
                a,
                (0.0..=1.0).contains(&a),
                "must be in [0, 1]",
            )?;
        }
        check(
            "free_surface_threshold",
            self.free_surface_threshold,
            self.free_surface_threshold > 0.0 && self.free_surface_threshold < D as f64,
            "must be in (0, D)",
        )?;
        check(
            "tolerance",
            self.tolerance,
            self.tolerance > 0.0 && self.tolerance < 1.0,
            "must be in (0, 1)",
        )?;
        check(
            "max_iterations",
            self.max_iterations as f64,
            self.max_iterations > 0,
            "must be > 0",
        )?;
        if let Some(sh) = &self.shifting {
            check(
                "shifting.coefficient",
                sh.coefficient,
                sh.coefficient >= 0.0,
                "must be >= 0",
            )?;
            check(
                "shifting.surface_coefficient",
                sh.surface_coefficient,
                sh.surface_coefficient >= 0.0,
                "must be >= 0",
            )?;
            check(
                "shifting.max_shift",
                sh.max_shift,
                sh.max_shift > 0.0 && sh.max_shift <= 0.5,
                "must be in (0, 0.5]",
            )?;
        }
        if let Some(av) = &self.artificial_viscosity {
            check(
                "artificial_viscosity.alpha",
                av.alpha,
                av.alpha >= 0.0,
                "must be >= 0",
            )?;
            check(
                "artificial_viscosity.velocity_scale",
                av.velocity_scale,
                av.velocity_scale >= 0.0,
                "must be >= 0",
            )?;
        }
        if self.cavitation_pressure.is_nan() || self.cavitation_pressure >= 0.0 {
            return Err(Error::InvalidParameter {
                name: "cavitation_pressure",
                value: self.cavitation_pressure,
                rule: "must be < 0 (or -inf: no limit)",
            });
        }
        check(
            "max_speed",
            self.max_speed,
            self.max_speed > 0.0,
            "must be > 0",
        )?;
        let ts = &self.time_step;
        for (name, v) in [
            ("time_step.courant", ts.courant),
            ("time_step.viscous", ts.viscous),
            ("time_step.force", ts.force),
            ("time_step.max", ts.max),
        ] {
            check(name, v, v > 0.0, "must be > 0")?;
        }
        if let Some((lo, hi)) = &self.domain {
            for k in 0..D {
                check(
                    "domain",
                    hi[k] - lo[k],
                    hi[k] > lo[k],
                    "hi must exceed lo on every axis",
                )?;
            }
        }
        Ok(())
    }
}
