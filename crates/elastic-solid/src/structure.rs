//! What a fluid and the coupling see of a solid: the [`Structure`] trait, and the
//! prescribed [`Motion`] of driven particles.

use crate::{Result, StructureState};
use floe_kernel::{Matrix, Vector};

/// A solid body made of particles, as the fluid and the coupling see it (`DESIGN.md`, step 6
/// of one coupled step): a particle view, external per-particle forces in, `advance(dt)` with
/// its own sub-steps, its stable step, and particle removal (melting takes particles away).
///
/// Implemented by [`ElasticBody`](crate::ElasticBody) (total-Lagrangian SPH) and
/// [`RigidBody`](crate::RigidBody).
pub trait Structure<const D: usize>: Send {
    /// Number of particles.
    fn len(&self) -> usize;

    /// Whether the body has no particles (never true of a valid body).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Current positions (m).
    fn positions(&self) -> &[Vector<D>];

    /// Current velocities (m/s).
    fn velocities(&self) -> &[Vector<D>];

    /// Current particle volumes (m^D): `J V⁰` for an elastic body, `V⁰` for a rigid one.
    fn volumes(&self) -> &[f64];

    /// Particle masses (kg), constant in time.
    fn masses(&self) -> &[f64];

    /// External forces on each particle (N; per unit depth in 2-D), held constant over the
    /// next [`advance`](Self::advance) — the interface forces of the fluid. They stay as set
    /// until changed; zero them to remove them.
    fn external_forces_mut(&mut self) -> &mut [Vector<D>];

    /// Advances the body by `dt` seconds, in as many sub-steps of at most
    /// [`stable_dt`](Self::stable_dt) as needed; returns the number of sub-steps.
    ///
    /// # Errors
    /// An invalid `dt`; a run-time failure (inverted element, NaN) naming the particle.
    fn advance(&mut self, dt: f64) -> Result<usize>;

    /// The largest stable (sub-)step (s).
    fn stable_dt(&self) -> f64;

    /// Simulated time of the body (s).
    fn time(&self) -> f64;

    /// Removes the particles `indices` (in any order, duplicates allowed). The remaining
    /// particles keep their relative order, so new index `k` is the `k`-th surviving old one.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`](crate::Error::IndexOutOfRange) for a bad index (nothing is
    /// removed), [`Error::EmptyBody`](crate::Error::EmptyBody) if no particle would remain.
    fn remove_particles(&mut self, indices: &[usize]) -> Result<()>;

    /// A copy of the body's dynamic state, for checkpoints (see [`StructureState`]).
    fn state(&self) -> StructureState<D>;

    /// Puts the body back into `state`, taken by [`state`](Self::state) from a body built
    /// the same way with the same particles (after the same removals): the next
    /// [`advance`](Self::advance) calls then repeat those after the state was taken, bit
    /// for bit.
    ///
    /// # Errors
    /// [`Error::StateMismatch`](crate::Error::StateMismatch) for another kind of body's
    /// state or one of another size (nothing is changed).
    fn restore(&mut self, state: &StructureState<D>) -> Result<()>;

    /// Writes the Cauchy stress `σ = J⁻¹ P Fᵀ` of each particle into `out` (Pa) and returns
    /// `true`, for a body that has a stress field; a rigid body has none and returns `false`
    /// (the default), leaving `out` empty.
    fn cauchy_stress(&self, out: &mut Vec<Matrix<D>>) -> bool {
        out.clear();
        false
    }

    /// Total kinetic energy `Σ ½ m |v|²` (J; per unit depth in 2-D).
    fn kinetic_energy(&self) -> f64 {
        self.masses()
            .iter()
            .zip(self.velocities())
            .map(|(m, v)| 0.5 * m * v.norm_squared())
            .sum()
    }
}

/// A prescribed trajectory for driven particles: the position and velocity at time `t` of
/// the particle whose reference position is `reference`.
///
/// `velocity` must be the time derivative of `position` for the driven particles to move
/// consistently.
pub trait Motion<const D: usize>: Send + Sync {
    /// Position (m) at time `t` (s) of the particle with reference position `reference`.
    fn position(&self, reference: &Vector<D>, t: f64) -> Vector<D>;

    /// Velocity (m/s) at time `t` (s) of the particle with reference position `reference`.
    fn velocity(&self, reference: &Vector<D>, t: f64) -> Vector<D>;
}

/// A harmonic translation `x(t) = X + a sin(ω t + φ) − a sin φ`, starting at the reference
/// position: a shaken clamp, a wave-maker paddle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicTranslation<const D: usize> {
    /// Amplitude vector `a` (m).
    pub amplitude: Vector<D>,
    /// Angular frequency `ω` (rad/s).
    pub omega: f64,
    /// Phase `φ` (rad).
    pub phase: f64,
}

impl<const D: usize> Motion<D> for HarmonicTranslation<D> {
    fn position(&self, reference: &Vector<D>, t: f64) -> Vector<D> {
        reference + self.amplitude * ((self.omega * t + self.phase).sin() - self.phase.sin())
    }

    fn velocity(&self, _reference: &Vector<D>, t: f64) -> Vector<D> {
        self.amplitude * (self.omega * (self.omega * t + self.phase).cos())
    }
}
