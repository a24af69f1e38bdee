//! Sparse symmetric positive-definite systems on a particle neighbour pattern: the
//! preconditioned conjugate gradient (Hestenes & Stiefel 1952) with a Jacobi or a zero-fill
//! incomplete-Cholesky preconditioner, IC(0) (Meijerink & van der Vorst 1977), for the
//! pressure Poisson equation (PHYSICS.md §2) and the implicit heat equation (§3).
//!
//! The matrix is given as [`SymmetricCsr`]: compressed rows with both triangles, each row's
//! column indices ascending, which is also the compressed-column form of the same matrix
//! (faer's `SparseColMatRef` parts can be handed over as they are).

use crate::amg::Multigrid;
use rayon::prelude::*;

/// A symmetric matrix in compressed rows holding both triangles: row `i`'s entries are
/// `values[ptr[i]..ptr[i + 1]]` at columns `idx[..]` (ascending). By symmetry these are also
/// its compressed columns.
#[derive(Debug, Clone, Copy)]
pub struct SymmetricCsr<'a> {
    /// Row starts, `n + 1` of them.
    pub ptr: &'a [usize],
    /// Column of each entry, ascending within a row.
    pub idx: &'a [usize],
    /// Value of each entry.
    pub values: &'a [f64],
}

/// Rows per rayon task in the matrix–vector product; smaller systems stay on the calling
/// thread.
const ROWS_PER_TASK: usize = 4096;

/// The CG update `x += α p`, `r −= α q`; returns `|r|²`. In parallel chunks of
/// [`ROWS_PER_TASK`] rows for large systems, the chunks' sums added in chunk order (the
/// result does not depend on the thread count).
fn update_solution(x: &mut [f64], r: &mut [f64], p: &[f64], q: &[f64], alpha: f64) -> f64 {
    let chunk = |x: &mut [f64], r: &mut [f64], p: &[f64], q: &[f64]| {
        let mut r2 = 0.0;
        for (((xi, ri), pi), qi) in x.iter_mut().zip(r).zip(p).zip(q) {
            *xi += alpha * pi;
            *ri -= alpha * qi;
            r2 += *ri * *ri;
        }
        r2
    };
    if x.len() < 2 * ROWS_PER_TASK {
        return chunk(x, r, p, q);
    }
    x.par_chunks_mut(ROWS_PER_TASK)
        .zip(r.par_chunks_mut(ROWS_PER_TASK))
        .zip(p.par_chunks(ROWS_PER_TASK).zip(q.par_chunks(ROWS_PER_TASK)))
        .map(|((x, r), (p, q))| chunk(x, r, p, q))
        .collect::<Vec<f64>>()
        .iter()
        .sum()
}

/// The CG direction update `p = z + β p`.
fn update_direction(p: &mut [f64], z: &[f64], beta: f64) {
    for (pi, zi) in p.iter_mut().zip(z) {
        *pi = zi + beta * *pi;
    }
}

impl SymmetricCsr<'_> {
    /// Number of rows.
    pub fn n(&self) -> usize {
        self.ptr.len().saturating_sub(1)
    }

    /// Checks the structure: `ptr` non-decreasing from 0 to `idx.len() == values.len()`,
    /// column indices in range and ascending within each row.
    ///
    /// # Errors
    /// A description of the first defect.
    pub fn check(&self) -> Result<(), String> {
        let n = self.n();
        if self.ptr.first().copied().unwrap_or(0) != 0
            || self.ptr.last().copied().unwrap_or(0) != self.idx.len()
            || self.idx.len() != self.values.len()
        {
            return Err("row pointers do not span the entries".into());
        }
        for i in 0..n {
            let (a, b) = (self.ptr[i], self.ptr[i + 1]);
            if a > b {
                return Err(format!("row {i}: decreasing row pointer"));
            }
            let row = &self.idx[a..b];
            if row.iter().any(|&j| j >= n) || row.windows(2).any(|w| w[0] >= w[1]) {
                return Err(format!("row {i}: columns out of range or not ascending"));
            }
        }
        Ok(())
    }

    /// `y = A x`, and returns `x · y` (the same to the bit on any number of threads).
    pub fn mul_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        let row = |i: usize| {
            let mut s = 0.0;
            for k in self.ptr[i]..self.ptr[i + 1] {
                s += self.values[k] * x[self.idx[k]];
            }
            s
        };
        if y.len() >= 2 * ROWS_PER_TASK {
            y.par_chunks_mut(ROWS_PER_TASK)
                .enumerate()
                .map(|(c, ys)| {
                    let mut dot = 0.0;
                    for (l, yi) in ys.iter_mut().enumerate() {
                        let i = c * ROWS_PER_TASK + l;
                        *yi = row(i);
                        dot += x[i] * *yi;
                    }
                    dot
                })
                // Summed in chunk order, not by rayon's reduction tree: the result does not
                // depend on the thread count.
                .collect::<Vec<f64>>()
                .iter()
                .sum()
        } else {
            let mut dot = 0.0;
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = row(i);
                dot += x[i] * *yi;
            }
            dot
        }
    }

    /// The diagonal entry of row `i` (0 if the row has none), in whatever order the row's
    /// columns come (the multigrid's coarse levels keep theirs unsorted).
    fn diagonal(&self, i: usize) -> f64 {
        let row = self.ptr[i]..self.ptr[i + 1];
        self.idx[row.clone()]
            .iter()
            .position(|&j| j == i)
            .map_or(0.0, |k| self.values[row.start + k])
    }

    /// `1/a_ii` of every row into `out`.
    ///
    /// # Errors
    /// A description of the first diagonal entry that is not positive and finite.
    pub(crate) fn inverse_diagonal_into(&self, out: &mut Vec<f64>) -> Result<(), String> {
        out.clear();
        for i in 0..self.n() {
            let d = self.diagonal(i);
            if !(d > 0.0 && d.is_finite()) {
                return Err(format!("diagonal entry {i} is {d:e}, not positive"));
            }
            out.push(1.0 / d);
        }
        Ok(())
    }
}

/// The preconditioners of [`Pcg`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PcgPreconditioner {
    /// Diagonal scaling, `M = diag(A)`.
    Jacobi,
    /// Zero-fill incomplete Cholesky `M = L Lᵀ`, `L` on the lower triangle's pattern.
    IncompleteCholesky,
    /// One symmetric V-cycle of smoothed-aggregation algebraic multigrid
    /// ([`crate::amg::Multigrid`]).
    SmoothedAggregation,
}

/// The preconditioned conjugate gradient with its reusable buffers and preconditioner
/// factors.
///
/// Per iteration: `q = A p`, `α = (r·z)/(p·q)`, `x += α p`, `r −= α q`, stop when
/// `|r| ≤ tol |b|`, `z = M⁻¹ r`, `β = (r·z)_new/(r·z)`, `p = z + β p`. The residual is the
/// recurrence's, equal to `b − A x` up to round-off.
///
/// ```
/// use floe_kernel::sparse::{Pcg, PcgPreconditioner, SymmetricCsr};
/// // The 1-D Laplacian [2 −1; −1 2 −1; −1 2] and b = A (1, 2, 3).
/// let ptr = [0, 2, 5, 7];
/// let idx = [0, 1, 0, 1, 2, 1, 2];
/// let values = [2.0, -1.0, -1.0, 2.0, -1.0, -1.0, 2.0];
/// let a = SymmetricCsr { ptr: &ptr, idx: &idx, values: &values };
/// let b = [0.0, 0.0, 4.0];
/// let mut x = [0.0; 3];
/// let mut pcg = Pcg::new(PcgPreconditioner::IncompleteCholesky);
/// let iterations = pcg.solve(a, &b, &mut x, 1e-12, 10).unwrap();
/// // IC(0) of a tridiagonal matrix is its exact Cholesky factor: one iteration.
/// assert_eq!(iterations, 1);
/// assert!((x[0] - 1.0).abs() < 1e-12 && (x[2] - 3.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Pcg {
    preconditioner: PcgPreconditioner,
    /// `1/d` of the Jacobi diagonal, or `1/L_ii` of the factor.
    inv_diag: Vec<f64>,
    /// The factor's strictly lower part in compressed rows.
    l_ptr: Vec<usize>,
    l_idx: Vec<u32>,
    l_val: Vec<f64>,
    /// Row `i` of `L` being computed, scattered (zero elsewhere).
    work: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    /// Shift `α` of the last IC(0) factor (`A + α diag(A)`; 0 unless a pivot broke down).
    shift: f64,
    /// The multigrid hierarchy of the last matrix.
    multigrid: Multigrid,
}

impl Default for Pcg {
    /// With the incomplete-Cholesky preconditioner.
    fn default() -> Self {
        Self::new(PcgPreconditioner::IncompleteCholesky)
    }
}

impl Pcg {
    /// A solver with the given preconditioner.
    pub fn new(preconditioner: PcgPreconditioner) -> Self {
        Self {
            preconditioner,
            inv_diag: Vec::new(),
            l_ptr: Vec::new(),
            l_idx: Vec::new(),
            l_val: Vec::new(),
            work: Vec::new(),
            r: Vec::new(),
            z: Vec::new(),
            p: Vec::new(),
            q: Vec::new(),
            shift: 0.0,
            multigrid: Multigrid::default(),
        }
    }

    /// The preconditioner.
    pub fn preconditioner(&self) -> PcgPreconditioner {
        self.preconditioner
    }

    /// The diagonal shift `α` of the last incomplete-Cholesky factor: 0 when IC(0) of `A`
    /// exists; otherwise the smallest of `10⁻³ · 2^k` for which `A + α diag(A)` has one
    /// (Manteuffel 1980).
    pub fn shift(&self) -> f64 {
        self.shift
    }

    /// Solves `a x = b` from the initial guess `x` to `|b − A x| ≤ tolerance |b|` within
    /// `max_iterations`; returns the iterations taken (`max_iterations` if it did not
    /// converge: the caller checks the residual).
    ///
    /// # Errors
    /// A description if the matrix is malformed, the sizes disagree, a diagonal entry is not
    /// positive, or the iteration meets `p·Ap ≤ 0` (not positive definite).
    pub fn solve(
        &mut self,
        a: SymmetricCsr<'_>,
        b: &[f64],
        x: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<usize, String> {
        let n = a.n();
        if b.len() != n || x.len() != n {
            return Err(format!(
                "sizes: matrix {n}, right-hand side {}, solution {}",
                b.len(),
                x.len()
            ));
        }
        a.check()?;
        if n > u32::MAX as usize {
            return Err(format!(
                "{n} unknowns: more than the factor's u32 indices hold"
            ));
        }
        let b_norm = norm(b);
        if b_norm == 0.0 {
            x.fill(0.0);
            return Ok(0);
        }
        match self.preconditioner {
            PcgPreconditioner::Jacobi => self.jacobi(a)?,
            PcgPreconditioner::IncompleteCholesky => self.factor(a)?,
            PcgPreconditioner::SmoothedAggregation => self.multigrid.set_up(a)?,
        }
        for v in [&mut self.r, &mut self.z, &mut self.p, &mut self.q] {
            v.clear();
            v.resize(n, 0.0);
        }
        a.mul_dot(x, &mut self.q);
        for ((r, b), q) in self.r.iter_mut().zip(b).zip(&self.q) {
            *r = b - q;
        }
        let goal = tolerance * b_norm;
        if norm(&self.r) <= goal {
            return Ok(0);
        }
        let mut rz = self.precondition(a);
        self.p.copy_from_slice(&self.z);
        for iteration in 1..=max_iterations {
            let pq = a.mul_dot(&self.p, &mut self.q);
            if pq.is_nan() || pq <= 0.0 {
                return Err(format!(
                    "p·Ap = {pq:e} at iteration {iteration}: not positive definite"
                ));
            }
            let alpha = rz / pq;
            let r2 = update_solution(x, &mut self.r, &self.p, &self.q, alpha);
            if r2.sqrt() <= goal {
                return Ok(iteration);
            }
            let rz_new = self.precondition(a);
            let beta = rz_new / rz;
            rz = rz_new;
            let z = &self.z;
            if n >= 2 * ROWS_PER_TASK {
                self.p
                    .par_chunks_mut(ROWS_PER_TASK)
                    .zip(z.par_chunks(ROWS_PER_TASK))
                    .for_each(|(p, z)| update_direction(p, z, beta));
            } else {
                update_direction(&mut self.p, z, beta);
            }
        }
        Ok(max_iterations)
    }

    /// `z = M⁻¹ r`; returns `r · z`.
    fn precondition(&mut self, a: SymmetricCsr<'_>) -> f64 {
        let (r, z) = (&self.r, &mut self.z);
        match self.preconditioner {
            PcgPreconditioner::SmoothedAggregation => self.multigrid.apply(a, r, z),
            PcgPreconditioner::Jacobi => {
                let mut rz = 0.0;
                for ((zi, ri), d) in z.iter_mut().zip(r).zip(&self.inv_diag) {
                    *zi = ri * d;
                    rz += ri * *zi;
                }
                rz
            }
            PcgPreconditioner::IncompleteCholesky => {
                let (ptr, idx, val, inv) = (&self.l_ptr, &self.l_idx, &self.l_val, &self.inv_diag);
                // L y = r, by rows.
                for i in 0..r.len() {
                    let mut s = r[i];
                    for k in ptr[i]..ptr[i + 1] {
                        s -= val[k] * z[idx[k] as usize];
                    }
                    z[i] = s * inv[i];
                }
                // Lᵀ z = y, by the columns of Lᵀ (the rows of L), last first.
                let mut rz = 0.0;
                for i in (0..r.len()).rev() {
                    let zi = z[i] * inv[i];
                    z[i] = zi;
                    rz += r[i] * zi;
                    for k in ptr[i]..ptr[i + 1] {
                        z[idx[k] as usize] -= val[k] * zi;
                    }
                }
                rz
            }
        }
    }

    /// The Jacobi preconditioner of `a`.
    fn jacobi(&mut self, a: SymmetricCsr<'_>) -> Result<(), String> {
        a.inverse_diagonal_into(&mut self.inv_diag)
    }

    /// The IC(0) factor of `a`, shifted if a pivot breaks down.
    fn factor(&mut self, a: SymmetricCsr<'_>) -> Result<(), String> {
        // The diagonal's check (the factor overwrites `inv_diag`).
        a.inverse_diagonal_into(&mut self.inv_diag)?;
        self.shift = 0.0;
        let mut shift = 0.0;
        for _ in 0..20 {
            if self.try_factor(a, shift) {
                self.shift = shift;
                return Ok(());
            }
            shift = if shift == 0.0 { 1e-3 } else { 2.0 * shift };
        }
        Err("no incomplete Cholesky factor up to a diagonal shift of 500".into())
    }

    /// IC(0) of `A + shift · diag(A)`, row by row:
    /// `L_ik = (A_ik − Σ_{j<k} L_ij L_kj)/L_kk` over the pattern of row `i` (`k < i`),
    /// `L_ii = √(A_ii (1 + shift) − Σ_{k<i} L_ik²)`; `false` if a pivot is not positive.
    fn try_factor(&mut self, a: SymmetricCsr<'_>, shift: f64) -> bool {
        let n = a.n();
        self.l_ptr.clear();
        self.l_idx.clear();
        self.l_val.clear();
        self.inv_diag.clear();
        self.work.clear();
        self.work.resize(n, 0.0);
        self.l_ptr.push(0);
        for i in 0..n {
            let row = a.ptr[i]..a.ptr[i + 1];
            let start = self.l_idx.len();
            let (mut pivot, mut squares) = (0.0, 0.0);
            for kk in row {
                let k = a.idx[kk];
                if k >= i {
                    if k == i {
                        pivot = a.values[kk] * (1.0 + shift);
                    }
                    continue;
                }
                // Σ_j L_ij L_kj over row k of L (j < k), L_ij from the scattered row i.
                let mut s = a.values[kk];
                for m in self.l_ptr[k]..self.l_ptr[k + 1] {
                    s -= self.l_val[m] * self.work[self.l_idx[m] as usize];
                }
                let l = s * self.inv_diag[k];
                self.work[k] = l;
                self.l_idx.push(k as u32);
                self.l_val.push(l);
                squares += l * l;
            }
            pivot -= squares;
            for m in start..self.l_idx.len() {
                self.work[self.l_idx[m] as usize] = 0.0;
            }
            if !(pivot > 0.0 && pivot.is_finite()) {
                return false;
            }
            self.inv_diag.push(1.0 / pivot.sqrt());
            self.l_ptr.push(self.l_idx.len());
        }
        true
    }
}

/// The model problem of the PPE solvers' tests and benchmarks: the Laplacian of a `k × k`
/// unit lattice, each point coupled to every lattice neighbour within `radius` spacings with
/// `-weight(i, j)/d²` (`weight` of the unordered pair, `i < j`, positive; `d` the
/// distance), the points beyond the lattice Dirichlet (their couplings,
/// `weight(i, usize::MAX)/d²`, added to the diagonal, as a free surface all round). Radius 1
/// is the 5-point Laplacian, 2.6 the M4 kernel's support at `h = 1.3 Δx` (about 20
/// neighbours, the PPE's pattern). Returns the compressed rows `(ptr, idx, values)` of a
/// [`SymmetricCsr`].
///
/// ```
/// use floe_kernel::sparse::{SymmetricCsr, lattice_laplacian};
/// let (ptr, idx, values) = lattice_laplacian(10, 1.0, |_, _| 1.0);
/// let a = SymmetricCsr { ptr: &ptr, idx: &idx, values: &values };
/// assert!(a.check().is_ok());
/// // An interior row of the 5-point Laplacian: 4 on the diagonal, four −1.
/// assert_eq!(&values[ptr[55]..ptr[56]], &[-1.0, -1.0, 4.0, -1.0, -1.0]);
/// ```
pub fn lattice_laplacian(
    k: usize,
    radius: f64,
    weight: impl Fn(usize, usize) -> f64,
) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let r = radius.floor() as isize;
    let side = k as isize;
    let (mut ptr, mut idx, mut val) = (vec![0], Vec::new(), Vec::new());
    let mut row = Vec::new();
    for i in 0..k * k {
        let (x, y) = ((i % k) as isize, (i / k) as isize);
        let mut diag = 0.0;
        row.clear();
        for dy in -r..=r {
            for dx in -r..=r {
                let d2 = (dx * dx + dy * dy) as f64;
                if (dx, dy) == (0, 0) || d2.sqrt() > radius {
                    continue;
                }
                let (u, v) = (x + dx, y + dy);
                let inside = (0..side).contains(&u) && (0..side).contains(&v);
                let j = if inside {
                    (v * side + u) as usize
                } else {
                    usize::MAX
                };
                let w = weight(i.min(j), i.max(j)) / d2;
                diag += w;
                if inside {
                    row.push((j, -w));
                }
            }
        }
        row.push((i, diag));
        row.sort_by_key(|e| e.0);
        for &(j, v) in &row {
            idx.push(j);
            val.push(v);
        }
        ptr.push(idx.len());
    }
    (ptr, idx, val)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
