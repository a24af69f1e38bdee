//! Parameters of the heat solver, with documented defaults.

use crate::{Error, Result};

/// Mean conductivity `k̄_ij` of a pair in the conduction sum (PHYSICS.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ConductivityMean {
    /// `k̄_ij = 4 k_i k_j / (k_i + k_j)` (twice the harmonic mean; 0 if both are 0): the
    /// flux is continuous across an interface between materials (Cleary & Monaghan 1999).
    /// Default.
    #[default]
    Harmonic,
    /// `k̄_ij = k_i + k_j`, the paper's form (Meylan, Tran-Duc & Thamwattana, eq. 12).
    Arithmetic,
}

impl ConductivityMean {
    /// `k̄_ij` of conductivities `ki`, `kj`; symmetric bit for bit (`k̄(a, b) == k̄(b, a)`).
    #[inline]
    pub fn combine(self, ki: f64, kj: f64) -> f64 {
        match self {
            Self::Harmonic => {
                let s = ki + kj;
                if s > 0.0 { 4.0 * (ki * kj) / s } else { 0.0 }
            }
            Self::Arithmetic => ki + kj,
        }
    }
}

/// The discrete Laplacian of the conduction sum.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Laplacian {
    /// The Cleary & Monaghan (1999) form with the `1/r` the paper's eq. 12 lacks:
    /// `ρ_i de_i/dt = Σ_j V_j k̄_ij (T_i - T_j) (r_ij·∇_i W_ij)/(r² + ε²)`. Pairwise
    /// antisymmetric: energy is conserved to round-off. On a lattice at fixed `h/Δx` it
    /// carries a lattice error of about 1–2% that refinement does not remove. Default.
    #[default]
    Plain,
    /// The plain sum with each pair scaled by `c_ij = (s_i + s_j)/2`,
    /// `s_i = D / tr M̃_i`, `M̃_i = -Σ_j V_j (1/r)(dW/dr) r²/(r² + ε²) r_ij ⊗ r_ij` — the
    /// kernel-gradient correction moment of `floe-kernel` with the same `ε` weighting as the
    /// sum. For a quadratic field the plain sum gives `H : M̃_i` (`H` the Hessian), so the
    /// scaled sum is exact for quadratics wherever `M̃_i ∝ I` (a lattice interior, any
    /// `h/Δx`): it removes the lattice error. `s_i` is clamped to `[1/max_scale, max_scale]`.
    ///
    /// This is a scalar renormalisation, kept symmetric so that it stays **exactly
    /// conservative**; it is not the full tensor correction of Fatehi & Manzari (2011) or
    /// Schwaiger (2008), which is consistent on disordered particles but not conservative.
    Renormalised {
        /// Bound on the scale factor `s_i` (≥ 1); 2 lets a particle on a 1-D edge, with half
        /// its support, get twice the plain conductance.
        max_scale: f64,
    },
}

impl Laplacian {
    /// [`Laplacian::Renormalised`] with `max_scale = 2`.
    pub const RENORMALISED: Self = Self::Renormalised { max_scale: 2.0 };
}

/// Linear solver of the implicit step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ImplicitSolver {
    /// Sparse Cholesky factorisation (faer, symbolic factorisation reused while the pattern
    /// is unchanged). Default: exact to round-off.
    Cholesky,
    /// Conjugate gradient preconditioned by IC(0) (`floe_kernel::sparse::Pcg`), warm-started from
    /// the previous temperatures, to relative residual `tolerance`.
    ConjugateGradient {
        /// Relative residual `|b - A x|/|b|` to reach.
        tolerance: f64,
        /// Iteration bound.
        max_iterations: usize,
    },
}

/// Settings of the implicit (backward Euler) step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitParams {
    /// The linear solver.
    pub solver: ImplicitSolver,
    /// Phase change makes `T(e)` non-linear; each backward-Euler step iterates Newton steps
    /// on `T(e)` (tangent slope at the latest iterate, 0 inside a melting range) until
    /// `max_i |T(e_i) - T*_i| ≤ temperature_tolerance` (K), plus, for CG,
    /// `10 · tolerance · (1 + max |T|)` (what an inexact solve leaves). Default 1e-9 K.
    pub temperature_tolerance: f64,
    /// Bound on those iterations per step; default 50.
    pub max_iterations: usize,
}

impl Default for ImplicitParams {
    fn default() -> Self {
        Self {
            solver: ImplicitSolver::Cholesky,
            temperature_tolerance: 1e-9,
            max_iterations: 50,
        }
    }
}

/// Time integration of the enthalpy.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Integrator {
    /// Forward Euler with sub-steps at the stability limit. Default.
    #[default]
    Explicit,
    /// Backward Euler: one sparse symmetric positive definite solve per iteration; no step
    /// limit.
    Implicit(ImplicitParams),
}

/// Parameters of [`Heat`](crate::Heat).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatParams {
    /// Pair conductivity; default harmonic.
    pub mean: ConductivityMean,
    /// Discrete Laplacian; default plain (conservative).
    pub laplacian: Laplacian,
    /// `ε = eta · h` in `1/(r² + ε²)`; default 0.1 (`ε² = 0.01 h²`, the paper's fluid value
    /// of the viscous term squared).
    pub eta: f64,
    /// The constant `C` of the explicit stability limit `Δt ≤ C ρ c h²/k`. Default 0.15:
    /// the forward-Euler update stays monotone (maximum principle) if
    /// `Δt Σ_j K_ij/(m_i c_i) ≤ 1`, which on M4 cubic-spline lattices with `h/Δx ∈ [1, 2]`
    /// holds for `C ≤ 0.176` (3-D, `h = 2Δx`; 0.28–0.50 in 1-D, 0.20–0.30 in 2-D).
    pub stability: f64,
    /// Split an explicit step above the limit into equal sub-steps (default `true`);
    /// `false` makes such a step an error.
    pub substep: bool,
    /// Explicit or implicit.
    pub integrator: Integrator,
}

impl Default for HeatParams {
    fn default() -> Self {
        Self {
            mean: ConductivityMean::Harmonic,
            laplacian: Laplacian::Plain,
            eta: 0.1,
            stability: 0.15,
            substep: true,
            integrator: Integrator::Explicit,
        }
    }
}

impl HeatParams {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the parameter.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, value, rule| Err(Error::InvalidParameter { name, value, rule });
        if !(self.eta.is_finite() && self.eta > 0.0) {
            return bad("eta", self.eta, "it must be finite and > 0");
        }
        if !(self.stability.is_finite() && self.stability > 0.0) {
            return bad("stability", self.stability, "it must be finite and > 0");
        }
        if let Laplacian::Renormalised { max_scale } = self.laplacian {
            if !(max_scale.is_finite() && max_scale >= 1.0) {
                return bad("max_scale", max_scale, "it must be finite and >= 1");
            }
        }
        if let Integrator::Implicit(p) = self.integrator {
            if !(p.temperature_tolerance.is_finite() && p.temperature_tolerance > 0.0) {
                return bad(
                    "temperature_tolerance",
                    p.temperature_tolerance,
                    "it must be finite and > 0",
                );
            }
            if p.max_iterations == 0 {
                return bad("max_iterations", 0.0, "it must be >= 1");
            }
            if let ImplicitSolver::ConjugateGradient {
                tolerance,
                max_iterations,
            } = p.solver
            {
                if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
                    return bad("tolerance", tolerance, "it must be in (0, 1)");
                }
                if max_iterations == 0 {
                    return bad("max_iterations", 0.0, "it must be >= 1");
                }
            }
        }
        Ok(())
    }
}
