//! The elastic body: total-Lagrangian SPH (`PHYSICS.md` §4, eqs. 8–10 and 14).
//!
//! Everything is written on the **reference** configuration `X` (Bonet & Lok 1999;
//! Ganzenmüller 2015): neighbours, volumes `V⁰`, kernel gradients `∇⁰_a W_ab` and the
//! correction `L_a` are computed once (and again for the particles a removal touches), so the
//! tensile instability of Eulerian SPH solids does not arise.
//!
//! Per pair `a → b` the body stores the corrected, volume-weighted reference gradients
//! `g_ab = V⁰_b L_a ∇⁰_a W_ab` and `g_ba = V⁰_a L_b ∇⁰_b W_ba`. Then
//! - deformation gradient (eq. 8): `F_a = Σ_b (x_b − x_a) ⊗ g_ab` (exact for any linear
//!   displacement field, edges included, because `Σ_b (X_b − X_a) ⊗ g_ab = M_a L_a = I`);
//! - stress (eqs. 9–10): `P_a = F_a S(E_a)` from a [`ConstitutiveModel`];
//! - momentum (eq. 14): `m_a dv_a/dt = Σ_b (V⁰_a P_a g_ab − V⁰_b P_b g_ba) + m_a g + f_a^ext`,
//!   which is `Σ_b V⁰_a V⁰_b (P_a L_a + P_b L_b) ∇⁰_a W_ab` rewritten with
//!   `∇⁰_b W_ba = −∇⁰_a W_ab`. It is exactly `−∂/∂x_a Σ_c V⁰_c Ψ(F_c)`: the discrete system is
//!   Hamiltonian, conserves linear and angular momentum, and with the symplectic
//!   kick–drift–kick integrator its energy error stays bounded.
//!
//! Stabilisation (both vanish for any affine motion, so patch tests are unaffected):
//! - hourglass (zero-energy mode) control after Ganzenmüller (2015, "An hourglass control
//!   algorithm for Lagrangian Smooth Particle Hydrodynamics", CMAME 286): the error of the
//!   linear prediction of each neighbour, `ε^a_ab = F_a X_ab − x_ab` (`X_ab = X_b − X_a`,
//!   `x_ab = x_b − x_a`), is penalised. Ganzenmüller projects the penalty on the bond
//!   direction and is not derived from an energy; here it is the exact gradient of the
//!   energy `Ψ_HG = ½ κ Σ_a Σ_b w_ab |ε^a_ab|²`, `κ = ½ α E`,
//!   `w_ab = V⁰_a V⁰_b W_ab / |X_ab|²` (his coefficient), so that the undamped system stays
//!   Hamiltonian (measured on the oscillating plate at α = 10, 6 particles across: total
//!   energy excursion 19% over two periods with the projected form, below 1e-4 with this
//!   one). The force is
//!   `−κ Σ_b w_ab (ε^a_ab + ε^b_ab)` (the pair term, his force without the projection) plus a
//!   stress-like term `Q_a = κ Σ_b w_ab ε^a_ab ⊗ X_ab` added to `V⁰_a P_a` in the momentum
//!   sum. `Ψ_HG` is invariant under rigid motions and zero for affine ones;
//! - Kelvin–Voigt damping, a viscous second Piola–Kirchhoff stress `S_v = τ (λ tr Ė I + 2μ Ė)`
//!   with `Ė = sym(Fᵀ Ḟ)`, `Ḟ_a = Σ_b (v_b − v_a) ⊗ g_ab` and `τ = β h / c_s`
//!   (stiffness-proportional, Rayleigh-type: a mode of frequency `ω` gets the damping ratio
//!   `ζ = τ ω / 2`, of order β for the grid-scale modes, `ω ~ c_s / h`, and small for the
//!   physical bending modes — 0.5% of the plate's energy per period at β = 0.5);
//! - optionally a background (mass-proportional) damping `−γ v`, for dynamic relaxation to a
//!   static state; off by default.
//!
//! The gradient `g_ab` may instead be the linear part of a quadratic moving-least-squares fit
//! ([`GradientOrder::Quadratic`], module [`gradient`](crate::gradient)): `F` is then exact for
//! quadratic displacement fields too, and every formula above holds with that `g_ab`, except
//! that the hourglass control penalises the residual of the quadratic prediction instead
//! (zero in bending; still the exact gradient of its energy). With it a clamp can be its face
//! ([`ClampModel::Face`]) instead of its particles.
//!
//! Time integration: kick–drift–kick (velocity Verlet, symplectic) sub-steps of at most a
//! fraction `s` of the scheme's critical step for the body linearised about its reference
//! configuration ([`ElasticBody::critical_step`]): with `ω²` the largest eigenvalue of
//! `M⁻¹K` (Lanczos on finite differences of the forces, over the free particles) and the
//! damping bounded by the Kelvin–Voigt and background terms, `2ζω = τ ω²_el + γ`
//! (`ω²_el` the same without the hourglass stiffness, which the Kelvin–Voigt stress does
//! not damp), the sub-step is stable for `ω Δt ≤ 2(√(1 + ζ²) − ζ)`. The estimate follows
//! the gradient, the hourglass stiffness, the supports and any removal. For the paper's
//! free ice plate (α = 5, β = 0.5, h = 1.3 Δx) it is `Δt_c = 0.58 h / c_s` at Δx = 8, 4
//! and 2 cm, where a scan of fixed steps found the threshold between 0.64 and 0.66
//! `h / c_s`; without damping the estimate (0.81 `h / c_s`) is the threshold itself (the
//! tests: within 3%). The sub-step had been `0.3 h / c_s`.

use crate::gradient::{
    Basis, BodyInput, GradientOrder, MAX_BASIS, QuadraticFit, QuadraticTerms, StressOutput,
};
use crate::state::{check_lengths, wrong_kind};
use crate::{ConstitutiveModel, ElasticState, Error, Motion, Result, Structure, StructureState};
use floe_kernel::{CellGrid, Kernel, Matrix, NeighbourList, Periodicity, Vector, linalg};
use rayon::prelude::*;

/// Particles per rayon task in the pair loops (each particle sums over ~20–30 neighbours).
const CHUNK: usize = 64;
/// Bodies smaller than this run their loops on the calling thread: below it rayon's hand-off
/// costs more than it saves (measured: no gain on 2 threads for 468 particles, and 17% of the
/// time in thread switches; 1.8 times faster on 2 threads for the 1280-particle quadratic
/// plate of issue 6 in tasks of 64 particles).
const PARALLEL_MIN: usize = 512;

/// What a force evaluation writes, in [`ElasticBody`]'s field order: accelerations, volumes,
/// `F`, `P`, `T` and hourglass energies.
type ForceOutputs<const D: usize> = (
    Vec<Vector<D>>,
    Vec<f64>,
    Vec<Matrix<D>>,
    Vec<Matrix<D>>,
    Vec<Matrix<D>>,
    Vec<f64>,
);

/// Numerical parameters of an [`ElasticBody`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticParams<const D: usize> {
    /// Gravity `g` (m/s²).
    pub gravity: Vector<D>,
    /// The sub-step as a fraction `s` of the estimated critical step
    /// ([`ElasticBody::critical_step`]).
    pub step_fraction: f64,
    /// Hourglass-control coefficient `α` (Ganzenmüller 2015); 0 turns it off. With the
    /// quadratic gradient it weighs the residual of the quadratic prediction.
    pub hourglass: f64,
    /// Kelvin–Voigt damping coefficient `β`: viscous time `τ = β h / c_s`; 0 turns it off.
    pub kelvin_voigt: f64,
    /// Background damping rate `γ` (1/s): an acceleration `−γ v` on every free particle, for
    /// dynamic relaxation to a static state. Not frame-indifferent; 0 (the default) for
    /// dynamics.
    pub background_damping: f64,
    /// A particle whose reference moment matrix `M_a` has its smallest eigenvalue below this
    /// (in the bulk `M_a ≈ I`; on a straight edge ≈ ½) is *detached*: too few neighbours to
    /// define `F` (an isolated particle, a line of particles after removals). It carries no
    /// stress and moves under gravity, external forces and its neighbours' stress only.
    pub min_correction_eigenvalue: f64,
    /// The reference gradient's consistency ([`GradientOrder`]); linear by default.
    pub gradient: GradientOrder,
    /// How clamped particles hold the body ([`ClampModel`]); as particles by default.
    pub clamp: ClampModel,
}

impl<const D: usize> ElasticParams<D> {
    /// The defaults, measured in the validation study (`docs/validation/elastic.md`), with
    /// gravity `(0, …, −9.81)`:
    /// - `s = 0.9` of the critical step (on the ice plate `0.53 h / c_s`, 80% of the
    ///   measured threshold; the 0.9 covers the estimate's error, below 3% without damping,
    ///   and the damped bound's);
    /// - `α = 5`: the hourglass penalty adds a stiffness that vanishes under refinement (as
    ///   `(h/H)²` for a plate of thickness `H`). Without it the coarse plate is too soft
    ///   (period +15.9% at 6 particles across, +6.7% at 10); α = 10 makes it too stiff
    ///   (−6.0%, −1.8%); α = 5 gives +2.5% and +1.9%. The value is calibrated on this plate;
    /// - `β = 0.5`: costs 0.5% of the bending mode's energy per period and damps grid-scale
    ///   modes with a damping ratio of order β (the plate shows no disorder even at β = 0; the
    ///   damping is there for noisier forcing, such as a fluid's);
    /// - no background damping; detachment below `λ_min(M) = 0.05`.
    pub fn with_gravity() -> Self {
        let mut g = Vector::<D>::zeros();
        g[D - 1] = -9.81;
        Self {
            gravity: g,
            ..Self::default()
        }
    }

    /// Checks the ranges.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the parameter.
    pub fn validate(&self) -> Result<()> {
        let check = |name, value: f64, ok: bool, rule| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(Error::InvalidParameter { name, value, rule })
            }
        };
        check(
            "step_fraction",
            self.step_fraction,
            self.step_fraction > 0.0 && self.step_fraction <= 1.0,
            "the fraction of the critical step must lie in (0, 1]",
        )?;
        check(
            "hourglass",
            self.hourglass,
            self.hourglass >= 0.0,
            "the hourglass coefficient must be >= 0",
        )?;
        check(
            "kelvin_voigt",
            self.kelvin_voigt,
            self.kelvin_voigt >= 0.0,
            "the Kelvin-Voigt coefficient must be >= 0",
        )?;
        check(
            "background_damping",
            self.background_damping,
            self.background_damping >= 0.0,
            "the background damping rate must be >= 0",
        )?;
        check(
            "min_correction_eigenvalue",
            self.min_correction_eigenvalue,
            (0.0..1.0).contains(&self.min_correction_eigenvalue),
            "the detachment threshold must lie in [0, 1)",
        )?;
        if self.clamp == ClampModel::Face && self.gradient != GradientOrder::Quadratic {
            return Err(Error::InvalidParameter {
                name: "clamp",
                value: 1.0,
                rule: "the clamp face needs the quadratic gradient (GradientOrder::Quadratic)",
            });
        }
        for (k, g) in self.gravity.iter().enumerate() {
            check("gravity", *g, true, "gravity must be finite").map_err(|e| match e {
                Error::InvalidParameter { rule, .. } => Error::InvalidParameter {
                    name: ["gravity[0]", "gravity[1]", "gravity[2]"][k.min(2)],
                    value: *g,
                    rule,
                },
                e => e,
            })?;
        }
        Ok(())
    }
}

impl<const D: usize> Default for ElasticParams<D> {
    /// As [`with_gravity`](Self::with_gravity) but without gravity.
    fn default() -> Self {
        Self {
            gravity: Vector::<D>::zeros(),
            step_fraction: 0.9,
            hourglass: 5.0,
            kelvin_voigt: 0.5,
            background_damping: 0.0,
            min_correction_eigenvalue: 0.05,
            gradient: GradientOrder::Linear,
            clamp: ClampModel::Particles,
        }
    }
}

/// How a particle of an [`ElasticBody`] moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// Moves under its forces.
    Free,
    /// Held at its reference position with zero velocity.
    Clamped,
    /// Follows the body's prescribed motion number `k` (see [`ElasticBody::drive`]).
    Driven(usize),
}

/// How the clamped particles of an [`ElasticBody`] ([`Support::Clamped`]) hold it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ClampModel {
    /// The clamped particles are ordinary members of their neighbours' gradients, held at
    /// their reference positions. The displacement field their fits see has a kink at the
    /// clamp (zero behind it, bending in front) that no polynomial fit reproduces: the
    /// particles next to the clamp under-read the bending strain, and the clamp acts as if
    /// it sat about 0.9 Δx behind its face (`docs/validation/README.md`, coupling).
    #[default]
    Particles,
    /// The clamp is its face: every particle that reaches the clamped ones fits over its
    /// unclamped neighbours and fixed samples on the face (midway between each clamped
    /// particle of the first layer and its nearest unclamped neighbour, with the clamped
    /// particle's volume), so the one-sided field in front of the clamp is fitted without
    /// the kink; the clamped particles are rigid and carry no stress. Needs
    /// [`GradientOrder::Quadratic`].
    Face,
}

/// An elastic body by total-Lagrangian SPH; see the [module documentation](self) for the
/// equations.
///
/// Generic over the kernel `K` (evaluated on the reference configuration) and the
/// constitutive model `M`.
pub struct ElasticBody<K: Kernel<D>, M: ConstitutiveModel<D>, const D: usize> {
    kernel: K,
    model: M,
    params: ElasticParams<D>,
    lambda: f64,
    mu: f64,
    sound_speed: f64,

    reference: Vec<Vector<D>>,
    volume0: Vec<f64>,
    mass: Vec<f64>,
    position: Vec<Vector<D>>,
    velocity: Vec<Vector<D>>,
    acceleration: Vec<Vector<D>>,
    external: Vec<Vector<D>>,
    volume: Vec<f64>,
    support: Vec<Support>,
    motions: Vec<Box<dyn Motion<D>>>,

    /// Reference neighbours, CSR.
    offsets: Vec<usize>,
    neighbours: Vec<u32>,
    /// `g_ab = V⁰_b L_a ∇⁰_a W_ab` per pair entry.
    g_ab: Vec<Vector<D>>,
    /// `g_ba = V⁰_a L_b ∇⁰_b W_ba` per pair entry.
    g_ba: Vec<Vector<D>>,
    /// `V⁰_a V⁰_b W_ab / |X_ab|²` per pair entry (hourglass control).
    hourglass_weight: Vec<f64>,
    /// `X_ab = X_b − X_a` per pair entry.
    pair_x: Vec<Vector<D>>,
    /// `B_a = Σ_b w_ab X_ab ⊗ X_ab` per particle (hourglass control).
    hourglass_moment: Vec<Matrix<D>>,
    /// `Σ_b g_ab` per particle (the stress force's own-particle part, linear gradient).
    gradient_sum: Vec<Vector<D>>,
    /// `Σ_b w_ab X_ab` per particle (the hourglass force's own-particle part).
    weighted_offset: Vec<Vector<D>>,
    correction: Vec<Matrix<D>>,
    detached: Vec<bool>,

    defgrad: Vec<Matrix<D>>,
    stress: Vec<Matrix<D>>,
    /// `T_a = V⁰_a P_a + Q_a` (stress times volume plus the hourglass term).
    pair_stress: Vec<Matrix<D>>,
    /// Hourglass energy of each particle.
    hourglass_energy: Vec<f64>,
    /// Per particle: carries no stress (detached, or clamped behind a clamp face).
    passive: Vec<bool>,
    /// Per particle: `Σ_f c_af` over the clamp-face samples `f` it sees (zero without).
    face_c: Vec<Basis>,
    /// Per particle: `Σ_f X_f c_af` by basis column.
    face_xc: Vec<[Vector<D>; MAX_BASIS]>,
    /// The quadratic gradient's coefficients and force terms (empty for the linear gradient).
    quadratic: QuadraticTerms<D>,
    /// The critical sub-step ([`ElasticBody::critical_step`]).
    critical_step: f64,

    time: f64,
    substeps: u64,
    forces_valid: bool,
}

impl<K: Kernel<D>, M: ConstitutiveModel<D>, const D: usize> std::fmt::Debug
    for ElasticBody<K, M, D>
{
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ElasticBody")
            .field("model", &self.model.name())
            .field("particles", &self.len())
            .field("pairs", &self.neighbours.len())
            .field("h", &self.kernel.h())
            .field("sound_speed", &self.sound_speed)
            .field("time", &self.time)
            .field("params", &self.params)
            .finish()
    }
}

impl<K: Kernel<D>, M: ConstitutiveModel<D>, const D: usize> ElasticBody<K, M, D> {
    /// A body at rest in its reference configuration: particles at `reference` with
    /// reference volumes `volumes` (m^D), masses `ρ⁰ V⁰` from the model's material, all free.
    ///
    /// # Errors
    /// [`Error::EmptyBody`]; [`Error::LengthMismatch`]; [`Error::InvalidParticle`] for a
    /// non-finite position or a non-positive volume; [`Error::InvalidMaterial`],
    /// [`Error::InvalidParameter`]; kernel errors of the neighbour search.
    pub fn new(
        reference: Vec<Vector<D>>,
        volumes: Vec<f64>,
        model: M,
        kernel: K,
        params: ElasticParams<D>,
    ) -> Result<Self> {
        let n = reference.len();
        if n == 0 {
            return Err(Error::EmptyBody {
                what: "elastic body",
            });
        }
        if volumes.len() != n {
            return Err(Error::LengthMismatch {
                what: "reference volumes",
                expected: n,
                found: volumes.len(),
            });
        }
        for (i, x) in reference.iter().enumerate() {
            if !x.iter().all(|c| c.is_finite()) {
                return Err(Error::InvalidParticle {
                    what: "reference position",
                    particle: i,
                    value: x.iter().copied().collect(),
                });
            }
        }
        for (i, &v) in volumes.iter().enumerate() {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParticle {
                    what: "reference volume",
                    particle: i,
                    value: vec![v],
                });
            }
        }
        let material = *model.material();
        material.validate()?;
        params.validate()?;

        let mut grid = CellGrid::new(kernel.support_radius(), Periodicity::none())?;
        grid.build(&reference)?;
        let mut list = NeighbourList::new();
        grid.neighbours_within(&mut list);

        let rho = material.density;
        let mass = volumes.iter().map(|v| rho * v).collect();
        let mut body = Self {
            lambda: material.lame_lambda(),
            mu: material.shear_modulus(),
            sound_speed: material.sound_speed(),
            kernel,
            model,
            params,
            position: reference.clone(),
            velocity: vec![Vector::zeros(); n],
            acceleration: vec![Vector::zeros(); n],
            external: vec![Vector::zeros(); n],
            volume: volumes.clone(),
            support: vec![Support::Free; n],
            motions: Vec::new(),
            offsets: list.offsets().to_vec(),
            neighbours: list.indices().to_vec(),
            g_ab: Vec::new(),
            g_ba: Vec::new(),
            hourglass_weight: Vec::new(),
            pair_x: Vec::new(),
            hourglass_moment: vec![Matrix::zeros(); n],
            gradient_sum: vec![Vector::zeros(); n],
            weighted_offset: vec![Vector::zeros(); n],
            correction: vec![Matrix::identity(); n],
            detached: vec![false; n],
            defgrad: vec![Matrix::identity(); n],
            stress: vec![Matrix::zeros(); n],
            pair_stress: vec![Matrix::zeros(); n],
            hourglass_energy: vec![0.0; n],
            critical_step: f64::INFINITY,
            quadratic: QuadraticTerms::default(),
            passive: vec![false; n],
            face_c: vec![[0.0; MAX_BASIS]; n],
            face_xc: vec![[Vector::zeros(); MAX_BASIS]; n],
            reference,
            volume0: volumes,
            mass,
            time: 0.0,
            substeps: 0,
            forces_valid: false,
        };
        body.hourglass_weights();
        let all: Vec<usize> = (0..n).collect();
        body.compute_corrections(&all);
        body.pair_gradients();
        body.estimate_critical_step()?;
        Ok(body)
    }

    /// A body on the lattice `points` of spacing `dx`: each particle of volume `dxᴰ`.
    ///
    /// # Errors
    /// As [`new`](Self::new); [`Error::InvalidParameter`] for a non-positive `dx`.
    pub fn from_lattice(
        points: Vec<Vector<D>>,
        dx: f64,
        model: M,
        kernel: K,
        params: ElasticParams<D>,
    ) -> Result<Self> {
        if !(dx.is_finite() && dx > 0.0) {
            return Err(Error::InvalidParameter {
                name: "dx",
                value: dx,
                rule: "the lattice spacing must be finite and > 0",
            });
        }
        let volumes = vec![dx.powi(D as i32); points.len()];
        Self::new(points, volumes, model, kernel, params)
    }

    /// Clamps every particle whose reference position satisfies `inside`; returns how many.
    /// A clamped particle is put back at its reference position at rest.
    ///
    /// # Errors
    /// As [`critical_step`](Self::critical_step)'s estimate, which the supports change.
    pub fn clamp(&mut self, inside: impl Fn(&Vector<D>) -> bool) -> Result<usize> {
        let mut n = 0;
        for i in 0..self.len() {
            if inside(&self.reference[i]) {
                self.support[i] = Support::Clamped;
                self.position[i] = self.reference[i];
                self.velocity[i] = Vector::zeros();
                n += 1;
            }
        }
        self.supports_changed()?;
        Ok(n)
    }

    /// Drives every particle whose reference position satisfies `inside` along `motion`
    /// (placed at once at its position and velocity at the current time); returns how many.
    ///
    /// # Errors
    /// As [`clamp`](Self::clamp).
    pub fn drive(
        &mut self,
        inside: impl Fn(&Vector<D>) -> bool,
        motion: Box<dyn Motion<D>>,
    ) -> Result<usize> {
        let k = self.motions.len();
        let mut n = 0;
        for i in 0..self.len() {
            if inside(&self.reference[i]) {
                self.support[i] = Support::Driven(k);
                self.position[i] = motion.position(&self.reference[i], self.time);
                self.velocity[i] = motion.velocity(&self.reference[i], self.time);
                n += 1;
            }
        }
        self.motions.push(motion);
        self.supports_changed()?;
        Ok(n)
    }

    /// After a change of supports: the clamp face moves with them, and the critical step.
    fn supports_changed(&mut self) -> Result<()> {
        if self.params.clamp == ClampModel::Face {
            self.pair_gradients();
        }
        self.forces_valid = false;
        self.estimate_critical_step()
    }

    /// Velocities, for setting an initial condition (only free particles should be changed).
    pub fn velocities_mut(&mut self) -> &mut [Vector<D>] {
        self.forces_valid = false;
        &mut self.velocity
    }

    /// Positions, for setting an initial deformed state (only free particles should be
    /// changed).
    pub fn positions_mut(&mut self) -> &mut [Vector<D>] {
        self.forces_valid = false;
        &mut self.position
    }

    /// The numerical parameters.
    pub fn params(&self) -> &ElasticParams<D> {
        &self.params
    }

    /// Changes the numerical parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] as [`ElasticParams::validate`] (nothing is changed).
    pub fn set_params(&mut self, params: ElasticParams<D>) -> Result<()> {
        params.validate()?;
        let regradient =
            params.gradient != self.params.gradient || params.clamp != self.params.clamp;
        self.params = params;
        if regradient {
            self.pair_gradients();
        }
        self.forces_valid = false;
        self.estimate_critical_step()
    }

    /// The kernel.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// The constitutive model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Longitudinal sound speed `c_s` (m/s).
    pub fn sound_speed(&self) -> f64 {
        self.sound_speed
    }

    /// Reference positions `X`.
    pub fn reference_positions(&self) -> &[Vector<D>] {
        &self.reference
    }

    /// Reference volumes `V⁰`.
    pub fn reference_volumes(&self) -> &[f64] {
        &self.volume0
    }

    /// Support (free, clamped, driven) of each particle.
    pub fn supports(&self) -> &[Support] {
        &self.support
    }

    /// Correction matrices `L_a = M_a⁻¹` (identity for detached particles).
    pub fn corrections(&self) -> &[Matrix<D>] {
        &self.correction
    }

    /// Whether each particle is detached (see
    /// [`ElasticParams::min_correction_eigenvalue`]).
    pub fn detached(&self) -> &[bool] {
        &self.detached
    }

    /// Reference neighbours of particle `i`.
    pub fn reference_neighbours(&self, i: usize) -> &[u32] {
        &self.neighbours[self.offsets[i]..self.offsets[i + 1]]
    }

    /// Deformation gradients `F` at the last force evaluation (the current positions once a
    /// step has been taken or [`update_stress`](Self::update_stress) called).
    pub fn deformation_gradients(&self) -> &[Matrix<D>] {
        &self.defgrad
    }

    /// First Piola–Kirchhoff stresses `P` (elastic plus viscous) at the last force evaluation.
    pub fn first_piola(&self) -> &[Matrix<D>] {
        &self.stress
    }

    /// Accelerations at the last force evaluation.
    pub fn accelerations(&self) -> &[Vector<D>] {
        &self.acceleration
    }

    /// Sub-steps taken so far.
    pub fn substeps(&self) -> u64 {
        self.substeps
    }

    /// The critical sub-step `Δt_c = 2(√(1 + ζ²) − ζ)/ω` of the body linearised about its
    /// reference configuration (module [`critical`](crate::critical)): `ω²` the largest
    /// eigenvalue of `M⁻¹K` over the free particles (hourglass stiffness included). The
    /// Kelvin–Voigt stress damps the elastic stiffness only, `C = τ K_el`
    /// (`τ = β h / c_s`), so no mode is damped more than `2ζω = τ ω²_el + γ`, with `ω²_el`
    /// the largest eigenvalue of `M⁻¹K_el` (the same estimate without the hourglass term)
    /// and γ the background damping; `Δt_c` takes that damping at the fastest mode.
    /// Infinite without free particles. Estimated when the body is made and again whenever
    /// its supports, parameters or particles change.
    pub fn critical_step(&self) -> f64 {
        self.critical_step
    }

    /// Estimates [`critical_step`](Self::critical_step). The moving state and everything a
    /// force evaluation writes (accelerations, volumes, `F`, stresses, hourglass energies)
    /// are put back afterwards, so that readers and the coupling see the body as it was.
    fn estimate_critical_step(&mut self) -> Result<()> {
        let saved = (
            std::mem::take(&mut self.position),
            std::mem::take(&mut self.velocity),
            std::mem::take(&mut self.external),
            self.forces_valid,
        );
        let outputs = self.force_outputs();
        let n = self.len();
        self.velocity = vec![Vector::zeros(); n];
        self.external = vec![Vector::zeros(); n];
        let tau = self.params.kelvin_voigt * self.kernel.h() / self.sound_speed;
        let result = self.largest_eigenvalue().and_then(|omega2| {
            if tau == 0.0 || self.params.hourglass == 0.0 {
                return Ok((omega2, omega2));
            }
            let hourglass = std::mem::replace(&mut self.params.hourglass, 0.0);
            let elastic2 = self.largest_eigenvalue();
            self.params.hourglass = hourglass;
            Ok((omega2, elastic2?))
        });
        (
            self.position,
            self.velocity,
            self.external,
            self.forces_valid,
        ) = saved;
        (
            self.acceleration,
            self.volume,
            self.defgrad,
            self.stress,
            self.pair_stress,
            self.hourglass_energy,
        ) = outputs;
        let (omega2, elastic2) = result?;
        let damping = tau * elastic2 + self.params.background_damping;
        self.critical_step = crate::critical::damped_limit(omega2, damping);
        Ok(())
    }

    /// Copies of everything a force evaluation writes: accelerations, volumes, `F`, `P`, `T`
    /// and hourglass energies.
    fn force_outputs(&self) -> ForceOutputs<D> {
        (
            self.acceleration.clone(),
            self.volume.clone(),
            self.defgrad.clone(),
            self.stress.clone(),
            self.pair_stress.clone(),
            self.hourglass_energy.clone(),
        )
    }

    /// The largest eigenvalue of `M⁻¹K` over the free particles with the current parameters:
    /// Lanczos on `M⁻¹K u = −(a(X + εu) − a(X))/ε` at rest (velocities and external forces
    /// zero: the caller's), `ε` a millionth of `h` at the largest displacement, from a fixed
    /// pseudo-random start on the free particles. Leaves the positions at a perturbed
    /// reference state.
    fn largest_eigenvalue(&mut self) -> Result<f64> {
        let free: Vec<bool> = self.support.iter().map(|s| *s == Support::Free).collect();
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let start: Vec<Vector<D>> = free
            .iter()
            .map(|&f| {
                Vector::<D>::from_fn(|_, _| {
                    seed = seed
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    if f {
                        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        let h = self.kernel.h();
        self.position.clone_from(&self.reference);
        self.forces()?;
        let rest = self.acceleration.clone();
        let mass = self.mass.clone();
        crate::critical::largest_eigenvalue(&mass, start, |u, out| {
            let largest = u.iter().map(|u| u.norm()).fold(0.0, f64::max);
            let eps = 1e-6 * h / largest;
            for ((x, x0), u) in self.position.iter_mut().zip(&self.reference).zip(u) {
                *x = x0 + u * eps;
            }
            self.forces()?;
            out.clear();
            out.extend(
                self.acceleration
                    .iter()
                    .zip(&rest)
                    .zip(&free)
                    .map(|((a, a0), &f)| if f { (a0 - a) / eps } else { Vector::zeros() }),
            );
            Ok(())
        })
    }

    /// Evaluates `F`, the stresses and the accelerations at the current positions and
    /// velocities (done by [`advance`](Structure::advance) itself; call it to inspect a state
    /// you have set).
    ///
    /// # Errors
    /// [`Error::InvertedElement`] or [`Error::NonFinite`] naming the first bad particle.
    pub fn update_stress(&mut self) -> Result<()> {
        self.forces()
    }

    /// Elastic strain energy `Σ_a V⁰_a Ψ(F_a)` at the last force evaluation (J; per unit
    /// depth in 2-D); detached particles, and clamped ones behind a clamp face, carry none.
    pub fn strain_energy(&self) -> f64 {
        (0..self.len())
            .filter(|&a| !self.passive[a])
            .map(|a| self.volume0[a] * self.model.energy_density(&self.defgrad[a]))
            .sum()
    }

    /// Energy of the hourglass control, `½ κ Σ_a Σ_b w_ab |F_a X_ab − x_ab|²` (J; per unit
    /// depth in 2-D), at the last force evaluation: the conserved total of an undamped body is
    /// kinetic + strain + hourglass (+ potential) energy.
    pub fn hourglass_energy(&self) -> f64 {
        self.hourglass_energy.iter().sum()
    }

    /// Gravitational potential energy `−Σ m g·x` (J; per unit depth in 2-D).
    pub fn potential_energy(&self) -> f64 {
        let g = self.params.gravity;
        -self
            .mass
            .iter()
            .zip(&self.position)
            .map(|(m, x)| m * g.dot(x))
            .sum::<f64>()
    }

    /// Total linear momentum `Σ m v`.
    pub fn momentum(&self) -> Vector<D> {
        self.mass
            .iter()
            .zip(&self.velocity)
            .fold(Vector::zeros(), |p, (m, v)| p + v * *m)
    }

    // --- set-up -------------------------------------------------------------------------

    /// `V⁰_a V⁰_b W_ab / |X_ab|²` of every pair entry.
    fn hourglass_weights(&mut self) {
        let n = self.len();
        let mut w = Vec::with_capacity(self.neighbours.len());
        for a in 0..n {
            for &b in &self.neighbours[self.offsets[a]..self.offsets[a + 1]] {
                let b = b as usize;
                let r = (self.reference[b] - self.reference[a]).norm();
                w.push(if r > 0.0 {
                    self.volume0[a] * self.volume0[b] * self.kernel.w(r) / (r * r)
                } else {
                    0.0
                });
            }
        }
        self.hourglass_weight = w;
    }

    /// Recomputes `M_a`, `L_a` and the detached flag of the particles `which`.
    fn compute_corrections(&mut self, which: &[usize]) {
        for &a in which {
            let mut m = Matrix::<D>::zeros();
            for &b in &self.neighbours[self.offsets[a]..self.offsets[a + 1]] {
                let b = b as usize;
                let r_ab = self.reference[a] - self.reference[b];
                let gf = self.kernel.grad_factor(r_ab.norm());
                m -= r_ab * r_ab.transpose() * (self.volume0[b] * gf);
            }
            let ok = linalg::symmetric_min_eigenvalue(&m) >= self.params.min_correction_eigenvalue;
            match linalg::inverse(&m).filter(|_| ok) {
                Some((l, _)) => {
                    self.correction[a] = l;
                    self.detached[a] = false;
                }
                None => {
                    self.correction[a] = Matrix::identity();
                    self.detached[a] = true;
                }
            }
        }
    }

    /// `g_ab`, `g_ba` and `X_ab` of every pair entry, the hourglass moments `B_a` and the
    /// sub-step scale, from the current corrections (and, for [`GradientOrder::Quadratic`],
    /// each particle's quadratic fit).
    fn pair_gradients(&mut self) {
        let n = self.len();
        let np = self.neighbours.len();
        self.g_ab.resize(np, Vector::zeros());
        self.g_ba.resize(np, Vector::zeros());
        self.pair_x.resize(np, Vector::zeros());
        let faces = self.clamp_face_samples();
        let clamped = |b: usize| self.support[b] == Support::Clamped;
        // With a clamp face, the particles that see it fit over their unclamped neighbours
        // and the face; the clamped particles are rigid and carry no stress.
        let on_face = |a: usize| !faces.is_empty() && !faces[a].is_empty();
        let skip = |a: usize, b: usize| on_face(a) && clamped(b);
        self.passive = (0..n)
            .map(|a| self.detached[a] || (!faces.is_empty() && clamped(a)))
            .collect();
        let fits: Vec<Option<QuadraticFit>> = match self.params.gradient {
            GradientOrder::Linear => Vec::new(),
            GradientOrder::Quadratic => (0..n)
                .map(|a| {
                    let nbr = &self.neighbours[self.offsets[a]..self.offsets[a + 1]];
                    let near = nbr
                        .iter()
                        .map(|&b| b as usize)
                        .filter(|&b| !skip(a, b))
                        .map(|b| (self.reference[b], self.volume0[b]))
                        .chain(faces.get(a).into_iter().flatten().copied());
                    (!self.passive[a])
                        .then(|| QuadraticFit::new(&self.kernel, &self.reference[a], near))
                        .flatten()
                })
                .collect(),
        };
        self.face_c = vec![[0.0; MAX_BASIS]; n];
        self.face_xc = vec![[Vector::zeros(); MAX_BASIS]; n];
        let quadratic = !fits.is_empty();
        let h = self.kernel.h();
        let linear_part = |g: Vector<D>| {
            let mut c = [0.0; MAX_BASIS];
            for i in 0..D {
                c[i] = g[i] * h;
            }
            c
        };
        self.quadratic.clear_pairs();
        for a in 0..n {
            let mut moment = Matrix::<D>::zeros();
            let (mut gradient_sum, mut weighted_offset) = (Vector::<D>::zeros(), Vector::zeros());
            for k in self.offsets[a]..self.offsets[a + 1] {
                let b = self.neighbours[k] as usize;
                let r_ab = self.reference[a] - self.reference[b];
                let grad_a = r_ab * self.kernel.grad_factor(r_ab.norm()); // ∇⁰_a W_ab
                let linear = self.correction[a] * grad_a * self.volume0[b];
                self.g_ab[k] = linear;
                self.g_ba[k] = -(self.correction[b] * grad_a) * self.volume0[a];
                if quadratic {
                    let w = self.kernel.w(r_ab.norm());
                    let c_ab = match &fits[a] {
                        Some(_) if skip(a, b) => [0.0; MAX_BASIS],
                        Some(fit) => fit.coefficients(&-r_ab, self.volume0[b], w),
                        None => linear_part(linear),
                    };
                    let c_ba = match &fits[b] {
                        Some(_) if skip(b, a) => [0.0; MAX_BASIS],
                        Some(fit) => fit.coefficients(&r_ab, self.volume0[a], w),
                        None => linear_part(self.g_ba[k]),
                    };
                    self.g_ab[k] = Vector::<D>::from_fn(|i, _| c_ab[i] / h);
                    self.g_ba[k] = Vector::<D>::from_fn(|i, _| c_ba[i] / h);
                    self.quadratic.push_pair(c_ab, c_ba);
                }
                self.pair_x[k] = -r_ab;
                moment += r_ab * r_ab.transpose() * self.hourglass_weight[k];
                gradient_sum += self.g_ab[k];
                weighted_offset -= r_ab * self.hourglass_weight[k];
            }
            if let (Some(Some(fit)), Some(samples)) = (fits.get(a), faces.get(a)) {
                for (x_f, v_f) in samples {
                    let r = x_f - self.reference[a];
                    let c = fit.coefficients(&r, *v_f, self.kernel.w(r.norm()));
                    for ((fc, fxc), c) in self.face_c[a].iter_mut().zip(&mut self.face_xc[a]).zip(c)
                    {
                        *fc += c;
                        *fxc += x_f * c;
                    }
                }
            }
            self.hourglass_moment[a] = moment;
            self.gradient_sum[a] = gradient_sum;
            self.weighted_offset[a] = weighted_offset;
        }
        if quadratic {
            self.quadratic
                .finish(&self.offsets, &self.neighbours, &self.face_c);
        }
    }

    /// The clamp's face as fit samples `(X_f, V⁰_f)` of each particle within the kernel's
    /// support of it, for [`ClampModel::Face`] (empty otherwise): a face point midway
    /// between each clamped particle and its nearest unclamped neighbour where that one is
    /// also its nearest neighbour of all (the first layer of the clamp), with the clamped
    /// particle's volume.
    fn clamp_face_samples(&self) -> Vec<Vec<(Vector<D>, f64)>> {
        let n = self.len();
        if self.params.clamp != ClampModel::Face || !self.support.contains(&Support::Clamped) {
            return Vec::new();
        }
        let radius = self.kernel.support_radius();
        let list = |a: usize| &self.neighbours[self.offsets[a]..self.offsets[a + 1]];
        let mut samples = vec![Vec::new(); n];
        for b in (0..n).filter(|&b| self.support[b] == Support::Clamped) {
            let dist = |c: &u32| (self.reference[*c as usize] - self.reference[b]).norm();
            let nearest = list(b).iter().map(dist).fold(f64::INFINITY, f64::min);
            let free = list(b)
                .iter()
                .filter(|&&c| self.support[c as usize] != Support::Clamped)
                .min_by(|c, d| dist(c).total_cmp(&dist(d)));
            let Some(&c) = free.filter(|c| dist(c) <= nearest * (1.0 + 1e-9)) else {
                continue;
            };
            let c = c as usize;
            let face = (self.reference[b] + self.reference[c]) * 0.5;
            let mut near: Vec<usize> = list(b).iter().chain(list(c)).map(|&a| a as usize).collect();
            near.push(c);
            near.sort_unstable();
            near.dedup();
            for a in near {
                if self.support[a] != Support::Clamped && (self.reference[a] - face).norm() < radius
                {
                    samples[a].push((face, self.volume0[b]));
                }
            }
        }
        samples
    }

    // --- dynamics -----------------------------------------------------------------------

    /// `F`, `P` and accelerations at the current state.
    fn forces(&mut self) -> Result<()> {
        let time = self.time;
        let tau = self.params.kelvin_voigt * self.kernel.h() / self.sound_speed;
        let kappa = 0.5 * self.params.hourglass * self.model.material().youngs_modulus;
        let (lambda, mu) = (self.lambda, self.mu);
        let model = &self.model;
        let h = self.kernel.h();
        let quadratic = self.params.gradient == GradientOrder::Quadratic;
        let parallel = self.len() >= PARALLEL_MIN;

        // The first Piola–Kirchhoff stress with the Kelvin–Voigt term, and det F; an inverted
        // or non-finite particle is an error.
        let stress = |a: usize, f: &Matrix<D>, fdot: &Matrix<D>| {
            let det = linalg::determinant(f);
            if det <= 0.0 {
                return Err(Error::InvertedElement {
                    time,
                    particle: a,
                    det,
                    f: f.iter().copied().collect(),
                });
            }
            let mut p = model.first_piola(f);
            if tau > 0.0 {
                let ft_fdot = f.transpose() * fdot;
                let edot = (ft_fdot + ft_fdot.transpose()) * 0.5;
                let sv =
                    (Matrix::<D>::identity() * (lambda * edot.trace()) + edot * (2.0 * mu)) * tau;
                p += f * sv;
            }
            if !p.iter().all(|c| c.is_finite()) {
                return Err(Error::NonFinite {
                    time,
                    what: "stress",
                    particle: a,
                    value: p.iter().copied().collect(),
                });
            }
            Ok((p, det))
        };
        let input = BodyInput {
            offsets: &self.offsets,
            neighbours: &self.neighbours,
            weight: &self.hourglass_weight,
            pair_x: &self.pair_x,
            x: &self.position,
            v: &self.velocity,
            volume0: &self.volume0,
            passive: &self.passive,
            face_xc: &self.face_xc,
            face_c: &self.face_c,
            h,
            kappa,
            rate: tau > 0.0,
        };
        let out = StressOutput {
            defgrad: &mut self.defgrad,
            stress: &mut self.stress,
            volume: &mut self.volume,
            pair_stress: &mut self.pair_stress,
            energy: &mut self.hourglass_energy,
        };
        let bad = if quadratic {
            self.quadratic
                .evaluate(&input, out, stress, CHUNK, parallel)
        } else {
            Self::linear_stress(
                &input,
                &self.g_ab,
                &self.hourglass_moment,
                out,
                &stress,
                parallel,
            )
        };
        if let Some(e) = bad {
            self.forces_valid = false;
            return Err(e);
        }

        // Accelerations: m_a a_a = Σ_b (T_a g_ab − T_b g_ba) − κ Σ_b w_ab ([a] ε^a_ab +
        // [b] ε^b_ab) + m_a g + f_a^ext, with ε^c_ab = F_c X_ab − x_ab and [c] = 1 unless c
        // is detached; for the quadratic gradient [`QuadraticTerms::force`] gives the first
        // two terms.
        let quadratic_terms = &self.quadratic;
        let (offsets, nbr, g_ba) = (&self.offsets, &self.neighbours, &self.g_ba);
        let (gradient_sum, weighted_offset) = (&self.gradient_sum, &self.weighted_offset);
        let (hw, pair_x, x, detached) = (
            &self.hourglass_weight,
            &self.pair_x,
            &self.position,
            &self.passive,
        );
        let (defgrad, pair_stress) = (&self.defgrad, &self.pair_stress);
        let (mass, external) = (&self.mass, &self.external);
        let gravity = self.params.gravity;
        let pass2 = |(c, acc): (usize, &mut [Vector<D>])| {
            for (l, out) in acc.iter_mut().enumerate() {
                let a = c * CHUNK + l;
                let f = if quadratic {
                    quadratic_terms.force(&input, a)
                } else {
                    // The own-particle parts by the reference sums: Σ_b T_a g_ab =
                    // T_a Σ_b g_ab, Σ_b w_ab (F_a X_ab − x_ab) = F_a Σ_b w_ab X_ab − Σ_b w_ab x_ab.
                    // The sums in plain arrays, as in `linear_stress`.
                    let mut f: [f64; D] = (pair_stress[a] * gradient_sum[a]).into();
                    let (mut eps_b, mut wx) = ([0.0; D], [0.0; D]);
                    let xa = x[a];
                    for k in offsets[a]..offsets[a + 1] {
                        let b = nbr[k] as usize;
                        sub_from(&mut f, &(pair_stress[b] * g_ba[k]));
                        if kappa > 0.0 {
                            let wxab = (x[b] - xa) * hw[k];
                            add_to(&mut wx, &wxab);
                            if !detached[b] {
                                add_to(&mut eps_b, &(defgrad[b] * (pair_x[k] * hw[k]) - wxab));
                            }
                        }
                    }
                    let (mut f, mut eps_b, wx) = (
                        Vector::<D>::from(f),
                        Vector::<D>::from(eps_b),
                        Vector::<D>::from(wx),
                    );
                    if kappa > 0.0 {
                        if !detached[a] {
                            eps_b += defgrad[a] * weighted_offset[a] - wx;
                        }
                        f -= eps_b * kappa;
                    }
                    f
                };
                *out = (f + external[a]) / mass[a] + gravity;
            }
        };
        if parallel {
            self.acceleration
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(pass2);
        } else {
            self.acceleration
                .chunks_mut(CHUNK)
                .enumerate()
                .for_each(pass2);
        }
        self.forces_valid = true;
        Ok(())
    }

    /// The linear gradient's deformation gradient, stress (from `stress`), current volume,
    /// the stress-like `T_a = V⁰_a P_a + Q_a` and the hourglass energy of every particle
    /// into `out`; the first bad particle is reported.
    fn linear_stress<S>(
        input: &BodyInput<'_, D>,
        g_ab: &[Vector<D>],
        moment: &[Matrix<D>],
        out: StressOutput<'_, D>,
        stress: &S,
        parallel: bool,
    ) -> Option<Error>
    where
        S: Fn(usize, &Matrix<D>, &Matrix<D>) -> Result<(Matrix<D>, f64)> + Sync,
    {
        let (offsets, nbr) = (input.offsets, input.neighbours);
        let (hw, pair_x) = (input.weight, input.pair_x);
        let (x, v) = (input.x, input.v);
        let (detached, volume0) = (input.passive, input.volume0);
        let (kappa, rate) = (input.kappa, input.rate);
        let pass1 = |c: usize,
                     fs: &mut [Matrix<D>],
                     ps: &mut [Matrix<D>],
                     vols: &mut [f64],
                     ts: &mut [Matrix<D>],
                     es: &mut [f64]|
         -> Option<Error> {
            for l in 0..fs.len() {
                let a = c * CHUNK + l;
                if detached[a] {
                    fs[l] = Matrix::identity();
                    ps[l] = Matrix::zeros();
                    ts[l] = Matrix::zeros();
                    es[l] = 0.0;
                    vols[l] = volume0[a];
                    continue;
                }
                // F_a, Ḟ_a and the hourglass sums C_a = Σ_b w_ab x_ab ⊗ X_ab and
                // s_a = Σ_b w_ab |x_ab|².
                // Summed in plain arrays: with nalgebra's matrices as the sums the compiler
                // kept one on the stack, a store-to-load chain through every pair; the arrays
                // take 26–46% off a sub-step of 10⁴ particles and 10–40% off one of 625 (one
                // and two threads, `cargo bench --bench elastic_substep`), with the same
                // result to the bit.
                let (mut f, mut fdot, mut c_hg) = ([[0.0; D]; D], [[0.0; D]; D], [[0.0; D]; D]);
                let mut s_hg = 0.0;
                let (xa, va) = (x[a], v[a]);
                for k in offsets[a]..offsets[a + 1] {
                    let b = nbr[k] as usize;
                    let (dx, g) = (x[b] - xa, g_ab[k]);
                    outer_add(&mut f, &dx, &g);
                    if rate {
                        outer_add(&mut fdot, &(v[b] - va), &g);
                    }
                    if kappa > 0.0 {
                        outer_add(&mut c_hg, &dx, &(pair_x[k] * hw[k]));
                        s_hg += hw[k] * dx.norm_squared();
                    }
                }
                let matrix = |m: &[[f64; D]; D]| Matrix::<D>::from_fn(|i, j| m[i][j]);
                let (f, fdot, c_hg) = (matrix(&f), matrix(&fdot), matrix(&c_hg));
                let (p, det) = match stress(a, &f, &fdot) {
                    Ok(pd) => pd,
                    Err(e) => return Some(e),
                };
                // Hourglass: Q_a = κ Σ_b w_ab ε_ab ⊗ X_ab = κ (F_a B_a − C_a) and the
                // energy ½ κ Σ_b w_ab |ε_ab|² = ½ κ (F:(F B) − 2 F:C + s).
                let (mut q, mut e) = (Matrix::<D>::zeros(), 0.0);
                if kappa > 0.0 {
                    let fb = f * moment[a];
                    q = fb - c_hg;
                    e = (f.dot(&fb) - 2.0 * f.dot(&c_hg) + s_hg).max(0.0);
                }
                fs[l] = f;
                ps[l] = p;
                ts[l] = p * volume0[a] + q * kappa;
                es[l] = 0.5 * kappa * e;
                vols[l] = volume0[a] * det;
            }
            None
        };
        if parallel {
            out.defgrad
                .par_chunks_mut(CHUNK)
                .zip(out.stress.par_chunks_mut(CHUNK))
                .zip(out.volume.par_chunks_mut(CHUNK))
                .zip(out.pair_stress.par_chunks_mut(CHUNK))
                .zip(out.energy.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, ((((fs, ps), vols), ts), es))| pass1(c, fs, ps, vols, ts, es))
                .find_first(|e| e.is_some())
                .flatten()
        } else {
            out.defgrad
                .chunks_mut(CHUNK)
                .zip(out.stress.chunks_mut(CHUNK))
                .zip(out.volume.chunks_mut(CHUNK))
                .zip(out.pair_stress.chunks_mut(CHUNK))
                .zip(out.energy.chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, ((((fs, ps), vols), ts), es))| pass1(c, fs, ps, vols, ts, es))
                .find(|e| e.is_some())
                .flatten()
        }
    }

    /// One kick–drift–kick sub-step of length `h`.
    fn substep(&mut self, h: f64) -> Result<()> {
        if !self.forces_valid {
            self.forces()?;
        }
        let gamma = self.params.background_damping;
        let half = 0.5 * h;
        // Kick (half) and drift of free particles (light loops: sequential, memory-bound).
        for ((v, x), (a, s)) in self
            .velocity
            .iter_mut()
            .zip(self.position.iter_mut())
            .zip(self.acceleration.iter().zip(&self.support))
        {
            if *s == Support::Free {
                *v += (a - *v * gamma) * half;
                *x += *v * h;
            }
        }
        let t1 = self.time + h;
        for i in 0..self.len() {
            if let Support::Driven(k) = self.support[i] {
                self.position[i] = self.motions[k].position(&self.reference[i], t1);
                self.velocity[i] = self.motions[k].velocity(&self.reference[i], t1);
            }
        }
        self.time = t1;
        self.forces()?;
        for (v, (a, s)) in self
            .velocity
            .iter_mut()
            .zip(self.acceleration.iter().zip(&self.support))
        {
            if *s == Support::Free {
                *v += (a - *v * gamma) * half;
            }
        }
        self.substeps += 1;
        Ok(())
    }
}

impl<K: Kernel<D>, M: ConstitutiveModel<D>, const D: usize> Structure<D> for ElasticBody<K, M, D> {
    fn len(&self) -> usize {
        self.reference.len()
    }

    fn positions(&self) -> &[Vector<D>] {
        &self.position
    }

    fn velocities(&self) -> &[Vector<D>] {
        &self.velocity
    }

    fn volumes(&self) -> &[f64] {
        &self.volume
    }

    fn masses(&self) -> &[f64] {
        &self.mass
    }

    fn external_forces_mut(&mut self) -> &mut [Vector<D>] {
        self.forces_valid = false;
        &mut self.external
    }

    /// Advances by `dt` in `⌈dt / stable_dt⌉` equal kick–drift–kick sub-steps.
    fn advance(&mut self, dt: f64) -> Result<usize> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "dt",
                value: dt,
                rule: "the step must be finite and >= 0",
            });
        }
        if dt == 0.0 {
            return Ok(0);
        }
        for (i, f) in self.external.iter().enumerate() {
            if !f.iter().all(|c| c.is_finite()) {
                return Err(Error::NonFinite {
                    time: self.time,
                    what: "external force",
                    particle: i,
                    value: f.iter().copied().collect(),
                });
            }
        }
        let n = (dt / self.stable_dt() * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        for _ in 0..n {
            self.substep(h)?;
        }
        Ok(n)
    }

    /// `σ_a = P_a F_aᵀ / det F_a` (the elastic and Kelvin–Voigt stress of the last force
    /// evaluation; detached particles carry none).
    fn cauchy_stress(&self, out: &mut Vec<Matrix<D>>) -> bool {
        out.clear();
        out.extend(self.stress.iter().zip(&self.defgrad).map(|(p, f)| {
            let j = linalg::determinant(f);
            if j > 0.0 {
                p * f.transpose() / j
            } else {
                Matrix::zeros()
            }
        }));
        true
    }

    /// `s Δt_c` ([`ElasticParams::step_fraction`], [`ElasticBody::critical_step`]).
    fn stable_dt(&self) -> f64 {
        self.params.step_fraction * self.critical_step
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn state(&self) -> StructureState<D> {
        StructureState::Elastic(ElasticState {
            time: self.time,
            substeps: self.substeps,
            position: self.position.clone(),
            velocity: self.velocity.clone(),
            acceleration: self.acceleration.clone(),
            external: self.external.clone(),
            volume: self.volume.clone(),
            deformation_gradient: self.defgrad.clone(),
            stress: self.stress.clone(),
            pair_stress: self.pair_stress.clone(),
            hourglass_energy: self.hourglass_energy.clone(),
            support: self.support.clone(),
        })
    }

    /// Restores the moving state; the forces are recomputed at the next sub-step (as after
    /// [`external_forces_mut`](Structure::external_forces_mut), which the coupling calls
    /// before every advance), so the restored accelerations matter only to readers.
    fn restore(&mut self, state: &StructureState<D>) -> Result<()> {
        let StructureState::Elastic(s) = state else {
            return Err(wrong_kind("elastic", state));
        };
        check_lengths(
            "elastic",
            self.len(),
            &[
                ("position", s.position.len()),
                ("velocity", s.velocity.len()),
                ("acceleration", s.acceleration.len()),
                ("external", s.external.len()),
                ("volume", s.volume.len()),
                ("deformation_gradient", s.deformation_gradient.len()),
                ("stress", s.stress.len()),
                ("pair_stress", s.pair_stress.len()),
                ("hourglass_energy", s.hourglass_energy.len()),
                ("support", s.support.len()),
            ],
        )?;
        if s.support != self.support {
            return Err(Error::StateMismatch {
                body: "elastic",
                what: "its particles are clamped or driven differently".into(),
            });
        }
        self.time = s.time;
        self.substeps = s.substeps;
        self.position.clone_from(&s.position);
        self.velocity.clone_from(&s.velocity);
        self.acceleration.clone_from(&s.acceleration);
        self.external.clone_from(&s.external);
        self.volume.clone_from(&s.volume);
        self.defgrad.clone_from(&s.deformation_gradient);
        self.stress.clone_from(&s.stress);
        self.pair_stress.clone_from(&s.pair_stress);
        self.hourglass_energy.clone_from(&s.hourglass_energy);
        self.forces_valid = false;
        Ok(())
    }

    /// Removes particles and keeps the body consistent: the reference neighbour lists lose
    /// the removed particles, the particles that lost a neighbour get their moment matrix
    /// `M_a`, correction `L_a` and detached flag recomputed, and the pair gradients are
    /// rebuilt. A body split in pieces goes on as several bodies in one; a particle left with
    /// too few neighbours becomes detached.
    fn remove_particles(&mut self, indices: &[usize]) -> Result<()> {
        let n = self.len();
        let mut remove = vec![false; n];
        for &i in indices {
            if i >= n {
                return Err(Error::IndexOutOfRange {
                    what: "remove particles",
                    index: i,
                    len: n,
                });
            }
            remove[i] = true;
        }
        let keep = remove.iter().filter(|r| !**r).count();
        if keep == 0 {
            return Err(Error::EmptyBody {
                what: "remove particles",
            });
        }
        if keep == n {
            return Ok(());
        }
        let mut new_index = vec![u32::MAX; n];
        let mut k = 0u32;
        for i in 0..n {
            if !remove[i] {
                new_index[i] = k;
                k += 1;
            }
        }
        // Neighbour lists of the survivors, and which of them lost a neighbour.
        let mut offsets = Vec::with_capacity(keep + 1);
        offsets.push(0);
        let mut nbr = Vec::with_capacity(self.neighbours.len());
        let mut weight = Vec::with_capacity(self.neighbours.len());
        let mut affected = Vec::new();
        for a in (0..n).filter(|&a| !remove[a]) {
            let mut lost = false;
            for k in self.offsets[a]..self.offsets[a + 1] {
                let b = self.neighbours[k] as usize;
                if remove[b] {
                    lost = true;
                } else {
                    nbr.push(new_index[b]);
                    weight.push(self.hourglass_weight[k]);
                }
            }
            if lost {
                affected.push(new_index[a] as usize);
            }
            offsets.push(nbr.len());
        }
        self.offsets = offsets;
        self.neighbours = nbr;
        self.hourglass_weight = weight;
        fn compact<T: Copy>(v: &mut Vec<T>, remove: &[bool]) {
            let mut k = 0;
            for i in 0..v.len() {
                if !remove[i] {
                    v[k] = v[i];
                    k += 1;
                }
            }
            v.truncate(k);
        }
        compact(&mut self.reference, &remove);
        compact(&mut self.volume0, &remove);
        compact(&mut self.mass, &remove);
        compact(&mut self.position, &remove);
        compact(&mut self.velocity, &remove);
        compact(&mut self.acceleration, &remove);
        compact(&mut self.external, &remove);
        compact(&mut self.volume, &remove);
        compact(&mut self.support, &remove);
        compact(&mut self.correction, &remove);
        compact(&mut self.detached, &remove);
        compact(&mut self.defgrad, &remove);
        compact(&mut self.stress, &remove);
        compact(&mut self.pair_stress, &remove);
        compact(&mut self.hourglass_energy, &remove);
        compact(&mut self.hourglass_moment, &remove);
        compact(&mut self.gradient_sum, &remove);
        compact(&mut self.weighted_offset, &remove);
        self.compute_corrections(&affected);
        self.pair_gradients();
        self.forces_valid = false;
        self.estimate_critical_step()
    }
}

/// `m += u ⊗ w`, entry by entry (`m_ij += u_i w_j`, the order of nalgebra's `m += u * wᵀ`).
#[inline(always)]
fn outer_add<const D: usize>(m: &mut [[f64; D]; D], u: &Vector<D>, w: &Vector<D>) {
    for (i, row) in m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e += u[i] * w[j];
        }
    }
}

/// `a += u`, entry by entry.
#[inline(always)]
fn add_to<const D: usize>(a: &mut [f64; D], u: &Vector<D>) {
    for (e, v) in a.iter_mut().zip(u.iter()) {
        *e += v;
    }
}

/// `a -= u`, entry by entry.
#[inline(always)]
fn sub_from<const D: usize>(a: &mut [f64; D], u: &Vector<D>) {
    for (e, v) in a.iter_mut().zip(u.iter()) {
        *e -= v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Material, SaintVenantKirchhoff};
    use floe_kernel::{CubicSpline, lattice};

    type Plate = ElasticBody<CubicSpline<2>, SaintVenantKirchhoff, 2>;

    /// A free (or left-clamped) ice plate of 20 × 5 particles, each particle moved by a
    /// pseudo-random 1e-9 Δx: small enough to stay linear.
    fn perturbed_plate(params: ElasticParams<2>, clamped: bool) -> Plate {
        let dx = 0.02;
        let points = lattice::fill_box([0.0, 0.0].into(), [0.4, 0.1].into(), dx).unwrap();
        let model = SaintVenantKirchhoff::new(Material::new(1e8, 0.3, 917.0).unwrap()).unwrap();
        let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
        let mut body = ElasticBody::from_lattice(points, dx, model, kernel, params).unwrap();
        if clamped {
            body.clamp(|x| x[0] < 2.0 * dx).unwrap();
        }
        let mut seed = 7_u64;
        for (x, s) in body.position.iter_mut().zip(&body.support) {
            for c in x.iter_mut() {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                if *s == Support::Free {
                    *c += 1e-9 * dx * ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5);
                }
            }
        }
        body.forces_valid = false;
        body
    }

    /// Largest displacement from the reference after `n` sub-steps of `Δt_c · factor`, over
    /// the largest at the start (infinite once it has grown a thousandfold or failed).
    fn growth(mut body: Plate, factor: f64, n: usize) -> f64 {
        let amplitude = |b: &Plate| {
            b.position
                .iter()
                .zip(&b.reference)
                .map(|(x, x0)| (x - x0).norm())
                .fold(0.0, f64::max)
        };
        let start = amplitude(&body);
        let h = body.critical_step() * factor;
        for _ in 0..n {
            if body.substep(h).is_err() || amplitude(&body) > 1e3 * start {
                return f64::INFINITY;
            }
        }
        amplitude(&body) / start
    }

    /// Without damping the estimate is the stability threshold itself (`ω_max Δt = 2`):
    /// 3% below it the perturbation stays bounded for 3000 sub-steps, 3% above it grows a
    /// thousandfold — for the linear and the quadratic gradient, free and clamped.
    #[test]
    fn the_critical_step_is_the_stability_threshold_without_damping() {
        for gradient in [GradientOrder::Linear, GradientOrder::Quadratic] {
            for clamped in [false, true] {
                let params = ElasticParams {
                    kelvin_voigt: 0.0,
                    gradient,
                    ..ElasticParams::default()
                };
                let case = format!("{gradient:?}, clamped {clamped}");
                let below = growth(perturbed_plate(params, clamped), 0.97, 3000);
                assert!(below < 10.0, "{case}: grew {below} at 0.97 Δt_c");
                let above = growth(perturbed_plate(params, clamped), 1.03, 3000);
                assert!(above.is_infinite(), "{case}: only {above} at 1.03 Δt_c");
            }
        }
    }

    /// Re-estimating (here through `set_params`, which also marks the forces for
    /// re-evaluation) leaves the body's state and every force output as they were, bit for
    /// bit, and follows the parameters: without damping the step is longer.
    #[test]
    fn estimating_the_critical_step_leaves_the_state_alone() {
        let params = ElasticParams::with_gravity();
        let mut body = perturbed_plate(params, true);
        body.velocity[37] = Vector::<2>::new(0.3, -0.2);
        body.advance(2e-4).unwrap();
        let snapshot = |b: &Plate| (b.position.clone(), b.velocity.clone(), b.force_outputs());
        let before = snapshot(&body);
        let damped = body.critical_step();
        body.set_params(ElasticParams {
            kelvin_voigt: 0.0,
            ..params
        })
        .unwrap();
        assert!(snapshot(&body) == before);
        assert!(
            body.critical_step() > 1.2 * damped, // measured 1.40
            "{} vs {damped}",
            body.critical_step()
        );
    }

    /// With the Kelvin–Voigt damping the estimate is on the safe side: at `Δt_c` the
    /// perturbation decays.
    #[test]
    fn the_damped_critical_step_is_stable() {
        for gradient in [GradientOrder::Linear, GradientOrder::Quadratic] {
            let params = ElasticParams {
                gradient,
                ..ElasticParams::default()
            };
            let ratio = growth(perturbed_plate(params, false), 1.0, 3000);
            assert!(ratio < 1.0, "{gradient:?}: grew {ratio} at Δt_c");
        }
    }
}
