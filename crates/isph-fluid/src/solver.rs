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
    /// Zero-fill incomplete Cholesky, IC(0). Default.
    IncompleteCholesky,
}

/// Preconditioned conjugate gradient ([`floe_kernel::sparse::Pcg`]), warm started from `x`.
///
/// It replaced faer's `matrix_free::conjugate_gradient` with faer-precond's IC(0), which
/// spent a third of its time outside the matrix and the triangular solves (dense
/// matrix-product set-up for its one-column inner products); see `docs/ARCHITECTURE.md`.
#[derive(Debug, Clone)]
pub struct ConjugateGradient {
    pcg: Pcg,
}

impl ConjugateGradient {
    /// CG with the given preconditioner.
    pub fn new(preconditioner: Preconditioner) -> Self {
        Self {
            pcg: Pcg::new(match preconditioner {
                Preconditioner::Jacobi => PcgPreconditioner::Jacobi,
                Preconditioner::IncompleteCholesky => PcgPreconditioner::IncompleteCholesky,
            }),
        }
    }

    /// The preconditioner.
    pub fn preconditioner(&self) -> Preconditioner {
        match self.pcg.preconditioner() {
            PcgPreconditioner::Jacobi => Preconditioner::Jacobi,
            PcgPreconditioner::IncompleteCholesky => Preconditioner::IncompleteCholesky,
        }
    }
}

impl Default for ConjugateGradient {
    fn default() -> Self {
        Self::new(Preconditioner::IncompleteCholesky)
    }
}

impl PressureSolver for ConjugateGradient {
    fn name(&self) -> &'static str {
        match self.preconditioner() {
            Preconditioner::Jacobi => "CG + Jacobi",
            Preconditioner::IncompleteCholesky => "CG + IC(0)",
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
        self.pcg.solve(csr, b, x, tolerance, max_iterations)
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
