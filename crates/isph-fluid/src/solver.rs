//! Linear solvers for the pressure Poisson equation behind the [`PressureSolver`] trait.
//!
//! The PPE matrix handed to a solver is symmetric positive definite (PHYSICS.md §2: the
//! Dirichlet unknowns of the free surface eliminated, equal-mass symmetrisation, sign
//! flipped), stored as a faer compressed-sparse-column matrix with both triangles.

use faer::linalg::solvers::Solve;
use faer::sparse::SparseColMatRef;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::{MatMut, Side};
use floe_kernel::sparse::{Pcg, PcgPreconditioner, SymmetricCsr};

/// Solves `A x = b` for the PPE.
///
/// Implementations may use `x` on entry as the initial guess (warm start from the previous
/// pressure). The caller checks the true residual afterwards, so a solver only reports its
/// iteration count, or a failure it detected.
pub trait PressureSolver: Send + std::fmt::Debug {
    /// A short name for reports.
    fn name(&self) -> &'static str;

    /// Solves `a x = b` to relative residual `tolerance` within `max_iterations`.
    ///
    /// # Errors
    /// A description of what failed (not positive definite, factorisation failure).
    fn solve(
        &mut self,
        a: SparseColMatRef<'_, usize, f64>,
        b: &[f64],
        x: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<usize, String>;
}

/// Preconditioners of [`ConjugateGradient`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preconditioner {
    /// Diagonal scaling.
    Jacobi,
    /// Zero-fill incomplete Cholesky, IC(0).
    IncompleteCholesky,
    /// Smoothed-aggregation algebraic multigrid, one V-cycle
    /// ([`floe_kernel::amg::Multigrid`]).
    Multigrid,
    /// IC(0) below [`MULTIGRID_FROM`] unknowns, multigrid from there. Default.
    Automatic,
}

/// The system size from which [`Preconditioner::Automatic`] takes multigrid. CG to 1e-8 from
/// zero on the PPE's pattern (`floe_kernel::sparse::lattice_laplacian`, radius 2.6), two
/// threads (`cargo bench --bench pcg_lattice`, one run): 2 304 unknowns IC(0) 22 iterations,
/// 2.4 ms, multigrid 8, 4.5 ms; 9 216: 37 and 9 iterations, 21.3 and 17.3 ms; 36 864: 68 and
/// 9, 152 and 72 ms. IC(0)'s iterations grow with the side of the domain, multigrid's do not;
/// its set-up and serial Gauss–Seidel sweeps cost more per iteration, so it pays from a few
/// thousand unknowns. On the paper scene's PPE (the first seconds of `seed_wave_ice`, two
/// threads) CG took 59 and 10 iterations per step and the solve 17–19% less time per step
/// with multigrid at Δx = 4 cm (9 500 unknowns), 113 and 11 iterations and 41–50% less at
/// 2 cm (38 000), before the prolongator's truncation took a further 23% (4 cm) and 12%
/// (2 cm) off the multigrid solve ([`floe_kernel::amg::TRUNCATION`]).
pub const MULTIGRID_FROM: usize = 8192;

/// Preconditioned conjugate gradient ([`floe_kernel::sparse::Pcg`]), warm started from `x`.
///
/// It replaced faer's `matrix_free::conjugate_gradient` with faer-precond's IC(0), which
/// spent a third of its time outside the matrix and the triangular solves (dense
/// matrix-product set-up for its one-column inner products); see `docs/ARCHITECTURE.md`.
#[derive(Debug, Clone)]
pub struct ConjugateGradient {
    preconditioner: Preconditioner,
    /// The solver of the systems below [`MULTIGRID_FROM`] (all systems unless automatic).
    small: Pcg,
    /// The automatic choice's multigrid solver, with its own buffers.
    large: Pcg,
    /// Whether the last system went to `large`.
    last_large: bool,
}

impl ConjugateGradient {
    /// CG with the given preconditioner.
    pub fn new(preconditioner: Preconditioner) -> Self {
        let small = match preconditioner {
            Preconditioner::Jacobi => PcgPreconditioner::Jacobi,
            Preconditioner::IncompleteCholesky | Preconditioner::Automatic => {
                PcgPreconditioner::IncompleteCholesky
            }
            Preconditioner::Multigrid => PcgPreconditioner::SmoothedAggregation,
        };
        Self {
            preconditioner,
            small: Pcg::new(small),
            large: Pcg::new(PcgPreconditioner::SmoothedAggregation),
            last_large: false,
        }
    }

    /// The preconditioner.
    pub fn preconditioner(&self) -> Preconditioner {
        self.preconditioner
    }
}

impl Default for ConjugateGradient {
    /// With [`Preconditioner::Automatic`].
    fn default() -> Self {
        Self::new(Preconditioner::Automatic)
    }
}

impl PressureSolver for ConjugateGradient {
    /// The preconditioner; for the automatic choice, the one of the last system.
    fn name(&self) -> &'static str {
        let used = if self.last_large {
            PcgPreconditioner::SmoothedAggregation
        } else {
            self.small.preconditioner()
        };
        match used {
            PcgPreconditioner::Jacobi => "CG + Jacobi",
            PcgPreconditioner::IncompleteCholesky => "CG + IC(0)",
            PcgPreconditioner::SmoothedAggregation => "CG + SA-AMG",
        }
    }

    fn solve(
        &mut self,
        a: SparseColMatRef<'_, usize, f64>,
        b: &[f64],
        x: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<usize, String> {
        let (symbolic, values) = a.parts();
        // Symmetric with both triangles: the compressed columns are the compressed rows.
        let csr = SymmetricCsr {
            ptr: symbolic.col_ptr(),
            idx: symbolic.row_idx(),
            values,
        };
        self.last_large =
            self.preconditioner == Preconditioner::Automatic && b.len() >= MULTIGRID_FROM;
        let pcg = if self.last_large {
            &mut self.large
        } else {
            &mut self.small
        };
        pcg.solve(csr, b, x, tolerance, max_iterations)
    }
}

/// Sparse Cholesky factorisation `A = L Lᵀ` (faer, supernodal/simplicial with AMD
/// ordering): the reference and the fallback.
#[derive(Debug, Clone, Default)]
pub struct SparseCholesky;

impl PressureSolver for SparseCholesky {
    fn name(&self) -> &'static str {
        "sparse Cholesky"
    }

    fn solve(
        &mut self,
        a: SparseColMatRef<'_, usize, f64>,
        b: &[f64],
        x: &mut [f64],
        _tolerance: f64,
        _max_iterations: usize,
    ) -> Result<usize, String> {
        let symbolic =
            SymbolicLlt::try_new(a.symbolic(), Side::Lower).map_err(|e| format!("{e:?}"))?;
        let llt =
            Llt::try_new_with_symbolic(symbolic, a, Side::Lower).map_err(|e| format!("{e:?}"))?;
        x.copy_from_slice(b);
        let n = b.len();
        llt.solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
        Ok(1)
    }
}
