//! A weak horizontal mooring for a floating structure (PHYSICS.md §6: the paper does not say
//! how its plate is held; a free plate in a 16 m flume is carried onto the beach by the wave
//! drift force within the 300 s of the study).

use crate::{Error, Result};
use floe_kernel::Vector;

/// A linear spring and dashpot on a structure's centre of mass, acting in the horizontal
/// directions only (all axes but the last, which is vertical):
///
/// `F = −k (x̄ + ½ Δt v̄ − x̄₀)_h − c (v̄ + ½ Δt ā)_h`,
///
/// with `x̄`, `v̄` the mass-weighted mean position and velocity of the structure's particles at
/// the start of the step, `ā` the mean acceleration over the last step and `x̄₀` the anchor,
/// the centre of mass when the simulation is built. The force is held over the coupled step
/// `Δt` (the structure sub-steps under it); taking spring and dashpot at the step's predicted
/// midpoint makes that second-order accurate, where the start-of-step force would lag by
/// `½ Δt` (for the spring, a negative damping `−k Δt/2` that feeds the oscillation). The force is shared out
/// in proportion to the particle masses, `F_a = (m_a / M) F`: a uniform acceleration that
/// neither strains an elastic body nor exerts a torque about the centre of mass, so the
/// mooring holds the mean position and leaves heave, pitch and bending free.
///
/// ```
/// use floe_coupling::Mooring;
/// // A 917 kg (per metre) plate on a spring of 20 s period, critically damped.
/// let m = Mooring::with_period(917.0, 20.0, 1.0).unwrap();
/// let omega = std::f64::consts::TAU / 20.0;
/// assert!((m.stiffness - 917.0 * omega * omega).abs() < 1e-9);
/// assert!((m.damping - 2.0 * 917.0 * omega).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mooring {
    /// Spring stiffness `k` (N/m; per unit depth in 2-D).
    pub stiffness: f64,
    /// Dashpot coefficient `c` (N s/m; per unit depth in 2-D).
    pub damping: f64,
}

impl Mooring {
    /// The spring that gives a body of mass `mass` alone (no added mass) the surge period
    /// `period`, `k = M (2π/T)²`, with damping ratio `ζ = damping_ratio`, `c = 2 ζ √(k M)`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `mass > 0`, `period > 0` and `ζ ≥ 0`, all finite.
    pub fn with_period(mass: f64, period: f64, damping_ratio: f64) -> Result<Self> {
        let bad = |name, value| Error::InvalidParameter {
            name,
            value,
            rule: "mooring: mass > 0, period > 0, damping ratio >= 0, all finite",
        };
        if !(mass > 0.0 && mass.is_finite()) {
            return Err(bad("mooring mass", mass));
        }
        if !(period > 0.0 && period.is_finite()) {
            return Err(bad("mooring period", period));
        }
        if !(damping_ratio >= 0.0 && damping_ratio.is_finite()) {
            return Err(bad("mooring damping ratio", damping_ratio));
        }
        let omega = std::f64::consts::TAU / period;
        let stiffness = mass * omega * omega;
        Ok(Self {
            stiffness,
            damping: 2.0 * damping_ratio * (stiffness * mass).sqrt(),
        })
    }

    /// Checks that `k` and `c` are finite and `≥ 0`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the coefficient.
    pub fn validate(&self) -> Result<()> {
        for (name, value) in [
            ("mooring stiffness", self.stiffness),
            ("mooring damping", self.damping),
        ] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    rule: "must be finite and >= 0",
                });
            }
        }
        Ok(())
    }

    /// Writes the mooring force over a step `dt` on each particle into `out` (resized to the
    /// body) and returns the total `F`, from the particles' masses and their positions,
    /// velocities and accelerations (`[x, v, a]`); `anchor`'s vertical component is not used.
    ///
    /// ```
    /// use floe_coupling::Mooring;
    /// use floe_kernel::Vector;
    /// let m = Mooring { stiffness: 10.0, damping: 0.0 };
    /// let x = [Vector::<2>::new(1.0, 0.0), Vector::<2>::new(2.0, 1.0)];
    /// let v = [Vector::<2>::zeros(); 2];
    /// let mut out = Vec::new();
    /// // Centre of mass at x = 1.75 (masses 1 and 3), anchored at 1.5: F = −2.5 N.
    /// let anchor = Vector::<2>::new(1.5, 7.0);
    /// let total = m.forces(&[1.0, 3.0], [&x, &v, &v], &anchor, 0.01, &mut out);
    /// assert_eq!(total, Vector::<2>::new(-2.5, 0.0));
    /// assert_eq!(out[1], Vector::<2>::new(-1.875, 0.0));
    /// ```
    pub fn forces<const D: usize>(
        &self,
        masses: &[f64],
        [positions, velocities, accelerations]: [&[Vector<D>]; 3],
        anchor: &Vector<D>,
        dt: f64,
        out: &mut Vec<Vector<D>>,
    ) -> Vector<D> {
        out.clear();
        let total_mass: f64 = masses.iter().sum();
        if total_mass <= 0.0 {
            out.resize(masses.len(), Vector::zeros());
            return Vector::zeros();
        }
        let v = centre_of_mass(masses, velocities);
        let mut force = -(centre_of_mass(masses, positions) + v * (0.5 * dt) - anchor)
            * self.stiffness
            - (v + centre_of_mass(masses, accelerations) * (0.5 * dt)) * self.damping;
        force[D - 1] = 0.0;
        out.extend(masses.iter().map(|m| force * (m / total_mass)));
        force
    }
}

/// The mass-weighted mean `Σ m_a x_a / Σ m_a` of `x` (positions or velocities).
pub(super) fn centre_of_mass<const D: usize>(masses: &[f64], x: &[Vector<D>]) -> Vector<D> {
    let total: f64 = masses.iter().sum();
    x.iter()
        .zip(masses)
        .fold(Vector::<D>::zeros(), |acc, (x, m)| acc + x * *m)
        / total
}
