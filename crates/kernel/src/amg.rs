//! Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina 1996) as a
//! preconditioner of the conjugate gradient ([`crate::sparse::Pcg`]) for the pressure Poisson
//! equation (PHYSICS.md §2): one symmetric V-cycle per application, so the preconditioned
//! iteration count does not grow with the resolution as IC(0)'s does.
//!
//! Set-up, per level `A_k` (level 0 the system's matrix), until at most
//! [`COARSEST`] unknowns are left:
//! 1. strong couplings `|a_ij| ≥ θ √(a_ii a_jj)` (`θ` = [`STRENGTH`]);
//! 2. aggregates of strongly coupled unknowns, in three passes: an unknown whose strong
//!    neighbours are all free founds an aggregate with them; a left-over unknown joins the
//!    aggregate of its strongest aggregated neighbour; what is still left founds aggregates
//!    with its free strong neighbours;
//! 3. the tentative prolongator `P̂` (1 at each unknown's aggregate: the constants, which
//!    the Laplacian nearly annihilates), smoothed by one damped Jacobi step,
//!    `P = (I − ω D⁻¹ A) P̂` with `ω = (4/3)/ρ̄` and `ρ̄ = max_i Σ_j |a_ij|/a_ii ≥ ρ(D⁻¹A)`
//!    (Gershgorin), and truncated: entries below [`TRUNCATION`] times their row's largest are
//!    dropped, the rest scaled to keep the row's sum;
//! 4. the Galerkin coarse matrix `A_{k+1} = Pᵀ A_k P`.
//!
//! The cycle: forward Gauss–Seidel on `A_k x = b` from `x = 0`, the residual restricted by
//! `Pᵀ`, the coarse correction (dense Cholesky on the coarsest level) prolonged by `P`,
//! backward Gauss–Seidel. The post-smoother is the pre-smoother's adjoint, so the cycle is a
//! symmetric positive-definite operator, as CG requires.

use crate::sparse::SymmetricCsr;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// The strength threshold `θ`. On the paper scene's PPE at Δx = 4 cm (9 480 unknowns),
/// pyamg's smoothed aggregation with these smoothers took CG 15, 10, 9, 9 and 16 iterations
/// to 1e-8 at θ = 0, 0.02, 0.05, 0.08 and 0.12 (operator complexity 1.03, 1.12, 1.15, 1.27,
/// 1.38), against IC(0)'s 64: 0.05 has the fewest iterations for the least coarse-level
/// work (this implementation: 10).
pub const STRENGTH: f64 = 0.05;

/// Prolongator truncation `τ`: a row of the smoothed `P` keeps the entries with
/// `|p_ij| ≥ τ max_j |p_ij|`, scaled to the row's sum (Stüben 2001, §A.7: the small entries
/// fill the Galerkin products without helping the interpolation). Measured on the paper
/// scene's PPE, CG to 1e-8, one thread, two runs each: at Δx = 2 cm (38 559 unknowns)
/// τ = 0, 0.05 and 0.1 took 11, 11 and 12 iterations, the set-up 54–63, 33–34 and 31–33 ms,
/// the solve 118–131, 78–84 and 104–111 ms; at 4 cm (9 480 unknowns) 10, 11, 11 iterations,
/// set-up 12.6–13.4, 9.4–9.6, 8.0–8.8 ms, solve 27.0–27.7, 23.0–23.2, 22.7–24.0 ms. On the
/// model lattice of the tests (32², 64², 128²) the iterations are 8, 8, 9 untruncated, 8, 8,
/// 10 at 0.05 and 8, 9, 11 at 0.1: 0.05 keeps the counts flat and takes 40% off the set-up.
pub const TRUNCATION: f64 = 0.05;

/// Coarsening stops at this many unknowns; the coarsest level is factored densely.
pub const COARSEST: usize = 100;

/// Coarsening also stops when a level keeps more than this fraction of its unknowns (the
/// matrix has too few strong couplings to aggregate); a coarsest level too large to factor
/// is then smoothed by [`STALLED_SWEEPS`] symmetric Gauss–Seidel sweeps (by one, and the
/// preconditioner is that sweep, when not even the finest level could be coarsened).
const STALL: f64 = 0.8;

/// The largest coarsest level factored densely (`n³/3` flops per set-up).
const DENSE_LIMIT: usize = 400;

/// Symmetric Gauss–Seidel sweeps on a stalled coarsest level too large to factor.
const STALLED_SWEEPS: usize = 4;

/// No more levels than this.
const MAX_LEVELS: usize = 16;

/// Marks an unknown not yet in an aggregate.
const FREE: usize = usize::MAX;

/// An owned matrix in compressed rows (`rows × cols`); a row's columns in the order its
/// product first met them.
#[derive(Debug, Clone, Default)]
struct Csr {
    cols: usize,
    ptr: Vec<usize>,
    idx: Vec<usize>,
    val: Vec<f64>,
}

impl Csr {
    fn rows(&self) -> usize {
        self.ptr.len().saturating_sub(1)
    }

    /// Builds `rows` rows of `cols` columns, row `i` by `row(i, acc)`, in parallel chunks of
    /// [`ROWS_PER_TASK`] rows joined in order: the result does not depend on the thread
    /// count.
    fn build<F>(&mut self, rows: usize, cols: usize, row: F)
    where
        F: Fn(usize, &mut RowBuilder) + Sync,
    {
        let chunks: Vec<RowBuilder> = (0..rows.div_ceil(ROWS_PER_TASK))
            .into_par_iter()
            .map(|c| {
                let mut b = RowBuilder {
                    ptr: vec![0],
                    idx: Vec::new(),
                    val: Vec::new(),
                    marker: vec![usize::MAX; cols],
                    start: 0,
                };
                for i in c * ROWS_PER_TASK..((c + 1) * ROWS_PER_TASK).min(rows) {
                    b.start = b.idx.len();
                    row(i, &mut b);
                    b.ptr.push(b.idx.len());
                }
                b
            })
            .collect();
        self.cols = cols;
        self.ptr.clear();
        self.ptr.push(0);
        self.idx.clear();
        self.val.clear();
        for b in chunks {
            let offset = self.idx.len();
            self.ptr.extend(b.ptr[1..].iter().map(|p| p + offset));
            self.idx.extend_from_slice(&b.idx);
            self.val.extend_from_slice(&b.val);
        }
    }

    /// As a [`SymmetricCsr`] for the cycle's sweeps and products, which, unlike
    /// [`SymmetricCsr::check`], take the columns in any order.
    fn view(&self) -> SymmetricCsr<'_> {
        SymmetricCsr {
            ptr: &self.ptr,
            idx: &self.idx,
            values: &self.val,
        }
    }
}

/// Rows per rayon task in the set-up's matrix products and the cycle's row-wise steps.
const ROWS_PER_TASK: usize = 2048;

/// One chunk of rows being built: Gustavson's sparse accumulator (`marker[c]` is where
/// column `c` went, if it went into the row begun at `start`).
struct RowBuilder {
    ptr: Vec<usize>,
    idx: Vec<usize>,
    val: Vec<f64>,
    marker: Vec<usize>,
    start: usize,
}

impl RowBuilder {
    /// Adds `v` at column `c` of the current row.
    #[inline]
    fn add(&mut self, c: usize, v: f64) {
        let m = self.marker[c];
        if m >= self.start && m != usize::MAX {
            self.val[m] += v;
        } else {
            self.marker[c] = self.idx.len();
            self.idx.push(c);
            self.val.push(v);
        }
    }

    /// Drops the current row's entries below `fraction` of its largest magnitude and scales
    /// the rest to the row's former sum (unscaled if the kept entries sum to zero).
    fn truncate(&mut self, fraction: f64) {
        let row = self.start..self.idx.len();
        let largest = self.val[row.clone()]
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let sum: f64 = self.val[row.clone()].iter().sum();
        let mut kept = self.start;
        for k in row {
            let c = self.idx[k];
            if self.val[k].abs() < fraction * largest {
                self.marker[c] = usize::MAX;
            } else {
                self.marker[c] = kept;
                self.idx[kept] = c;
                self.val[kept] = self.val[k];
                kept += 1;
            }
        }
        self.idx.truncate(kept);
        self.val.truncate(kept);
        let kept_sum: f64 = self.val[self.start..].iter().sum();
        if kept_sum != 0.0 {
            let scale = sum / kept_sum;
            self.val[self.start..].iter_mut().for_each(|v| *v *= scale);
        }
    }
}

/// One level below the finest: the prolongator from it to the level above, its transpose,
/// its matrix and the cycle's vectors.
#[derive(Debug, Clone, Default)]
struct Level {
    /// `P`: rows of the level above, columns of this one.
    p: Csr,
    /// `Pᵀ`.
    pt: Csr,
    /// `Pᵀ A P`.
    a: Csr,
    inv_diag: Vec<f64>,
    b: Vec<f64>,
    x: Vec<f64>,
    r: Vec<f64>,
}

/// A smoothed-aggregation hierarchy with its reusable buffers (see the [module](self)).
///
/// ```
/// use floe_kernel::amg::Multigrid;
/// use floe_kernel::sparse::{Pcg, PcgPreconditioner, SymmetricCsr};
/// // The 1-D Laplacian of 400 unknowns with Dirichlet ends, b = 1.
/// let n: usize = 400;
/// let (mut ptr, mut idx, mut values) = (vec![0], vec![], vec![]);
/// for i in 0..n {
///     for j in i.saturating_sub(1)..(i + 2).min(n) {
///         idx.push(j);
///         values.push(if i == j { 2.0 } else { -1.0 });
///     }
///     ptr.push(idx.len());
/// }
/// let a = SymmetricCsr { ptr: &ptr, idx: &idx, values: &values };
/// let mut amg = Multigrid::default();
/// amg.set_up(a).unwrap();
/// assert!(amg.levels() >= 2);
/// let b = vec![1.0; n];
/// let mut x = vec![0.0; n];
/// let mut pcg = Pcg::new(PcgPreconditioner::SmoothedAggregation);
/// let iterations = pcg.solve(a, &b, &mut x, 1e-10, 200).unwrap();
/// // x_i = (i + 1)(n − i)/2; CG + IC(0) would take one iteration here, plain CG 200.
/// assert!(iterations <= 12, "{iterations}");
/// assert!((x[199] - 200.0 * 201.0 / 2.0).abs() < 1e-6 * 20100.0);
/// ```
#[derive(Debug, Clone, Default)]
pub struct Multigrid {
    /// `1/a_ii` of the finest level.
    inv_diag: Vec<f64>,
    /// The coarser levels, finest first.
    levels: Vec<Level>,
    /// Dense Cholesky factor of the coarsest matrix, if it is small enough.
    coarse: Option<nalgebra::Cholesky<f64, nalgebra::Dyn>>,
    coarse_rhs: DVector<f64>,
    aggregate: Vec<usize>,
    first_pass: Vec<usize>,
    strong: Vec<bool>,
    ap: Csr,
    r0: Vec<f64>,
}

impl Multigrid {
    /// The number of levels, the finest included (1 before the first set-up or for a
    /// matrix of at most [`COARSEST`] unknowns).
    pub fn levels(&self) -> usize {
        1 + self.levels.len()
    }

    /// The unknowns of each level, finest first.
    pub fn sizes(&self, a: SymmetricCsr<'_>) -> Vec<usize> {
        std::iter::once(a.n())
            .chain(self.levels.iter().map(|l| l.a.rows()))
            .collect()
    }

    /// Builds the hierarchy of `a` (symmetric positive definite, both triangles stored),
    /// reusing the buffers of the last one.
    ///
    /// # Errors
    /// A description if a diagonal entry is not positive or the coarsest matrix has no
    /// Cholesky factor (not positive definite).
    pub fn set_up(&mut self, a: SymmetricCsr<'_>) -> Result<(), String> {
        a.inverse_diagonal_into(&mut self.inv_diag)?;
        let mut depth = 0;
        let mut n = a.n();
        while n > COARSEST && depth + 1 < MAX_LEVELS {
            if self.levels.len() <= depth {
                self.levels.push(Level::default());
            }
            let (upper, rest) = self.levels.split_at_mut(depth);
            let (fine, inv) = match upper.last() {
                Some(l) => (l.a.view(), l.inv_diag.as_slice()),
                None => (a, self.inv_diag.as_slice()),
            };
            let level = &mut rest[0];
            let nc = aggregate(
                fine,
                inv,
                &mut self.strong,
                &mut self.aggregate,
                &mut self.first_pass,
            );
            if nc == 0 || nc as f64 > STALL * n as f64 {
                break;
            }
            smoothed_prolongator(fine, inv, &self.aggregate, nc, &mut level.p);
            transpose(&level.p, &mut level.pt);
            galerkin(fine, &level.p, &level.pt, &mut self.ap, &mut level.a);
            level.a.view().inverse_diagonal_into(&mut level.inv_diag)?;
            for v in [&mut level.b, &mut level.x, &mut level.r] {
                v.clear();
                v.resize(nc, 0.0);
            }
            n = nc;
            depth += 1;
        }
        self.levels.truncate(depth);
        self.coarse = None;
        let last = self.levels.last().map_or(a, |l| l.a.view());
        if last.n() <= DENSE_LIMIT {
            let m = last.n();
            let mut dense = DMatrix::<f64>::zeros(m, m);
            for i in 0..m {
                for k in last.ptr[i]..last.ptr[i + 1] {
                    dense[(i, last.idx[k])] = last.values[k];
                }
            }
            // The Galerkin product is symmetric to round-off: factor its symmetric part.
            let dense = (&dense + dense.transpose()) * 0.5;
            self.coarse = Some(
                dense
                    .cholesky()
                    .ok_or("the coarsest multigrid matrix is not positive definite")?,
            );
            self.coarse_rhs = DVector::zeros(m);
        }
        Ok(())
    }

    /// `z = M⁻¹ r`, one V-cycle of the hierarchy set up from `a` (which must be the matrix
    /// given to [`set_up`](Self::set_up)); returns `r · z`.
    pub fn apply(&mut self, a: SymmetricCsr<'_>, r: &[f64], z: &mut [f64]) -> f64 {
        z.fill(0.0);
        if self.levels.is_empty() {
            // One level: solved by its factor if it is small, else one symmetric sweep.
            let (rhs, inv) = (&mut self.coarse_rhs, &self.inv_diag);
            solve_coarsest(self.coarse.as_ref(), rhs, a, inv, r, z, 1);
            return dot(r, z);
        }
        // Down: smooth, restrict.
        self.r0.resize(r.len(), 0.0);
        presmooth(a, &self.inv_diag, r, z, &mut self.r0);
        let depth = self.levels.len();
        for k in 0..depth {
            let (upper, rest) = self.levels.split_at_mut(k);
            let level = &mut rest[0];
            let fine_r = upper.last().map_or(self.r0.as_slice(), |l| l.r.as_slice());
            multiply(&level.pt, fine_r, &mut level.b);
            level.x.fill(0.0);
            let is_coarsest = k + 1 == depth;
            if is_coarsest {
                solve_coarsest(
                    self.coarse.as_ref(),
                    &mut self.coarse_rhs,
                    level.a.view(),
                    &level.inv_diag,
                    &level.b,
                    &mut level.x,
                    STALLED_SWEEPS,
                );
            } else {
                presmooth(
                    level.a.view(),
                    &level.inv_diag,
                    &level.b,
                    &mut level.x,
                    &mut level.r,
                );
            }
        }
        // Up: prolong, smooth.
        for k in (0..self.levels.len()).rev() {
            let (upper, rest) = self.levels.split_at_mut(k);
            let level = &rest[0];
            match upper.last_mut() {
                Some(above) => {
                    add_product(&level.p, &level.x, &mut above.x);
                    let m = above.a.view();
                    gauss_seidel(m, &above.inv_diag, &above.b, &mut above.x, true);
                }
                None => {
                    add_product(&level.p, &level.x, z);
                    gauss_seidel(a, &self.inv_diag, r, z, true);
                }
            }
        }
        dot(r, z)
    }
}

/// `x = A⁻¹ b` on the coarsest level, by its dense factor, or without one `sweeps`
/// symmetric Gauss–Seidel sweeps from `x = 0` (`rhs`: the factor's workspace).
fn solve_coarsest(
    factor: Option<&nalgebra::Cholesky<f64, nalgebra::Dyn>>,
    rhs: &mut DVector<f64>,
    a: SymmetricCsr<'_>,
    inv_diag: &[f64],
    b: &[f64],
    x: &mut [f64],
    sweeps: usize,
) {
    match factor {
        Some(c) => {
            rhs.copy_from_slice(b);
            c.solve_mut(rhs);
            x.copy_from_slice(rhs.as_slice());
        }
        None => {
            for _ in 0..sweeps {
                gauss_seidel(a, inv_diag, b, x, false);
                gauss_seidel(a, inv_diag, b, x, true);
            }
        }
    }
}

/// The aggregates of `a`'s strongly coupled unknowns into `aggregate` (one per unknown);
/// returns their number. `strong` flags each stored entry.
fn aggregate(
    a: SymmetricCsr<'_>,
    inv_diag: &[f64],
    strong: &mut Vec<bool>,
    agg: &mut Vec<usize>,
    first_pass: &mut Vec<usize>,
) -> usize {
    let n = a.n();
    strong.clear();
    for i in 0..n {
        for k in a.ptr[i]..a.ptr[i + 1] {
            let j = a.idx[k];
            // |a_ij|² ≥ θ² a_ii a_jj.
            let s = a.values[k] * a.values[k] * inv_diag[i] * inv_diag[j];
            strong.push(j != i && s >= STRENGTH * STRENGTH);
        }
    }
    let strong_of = |i: usize| {
        (a.ptr[i]..a.ptr[i + 1])
            .filter(|&k| strong[k])
            .map(|k| a.idx[k])
    };
    agg.clear();
    agg.resize(n, FREE);
    let mut count = 0;
    // 1. Unknowns whose strong neighbours are all free found aggregates.
    for i in 0..n {
        if agg[i] != FREE {
            continue;
        }
        let mut has_strong = false;
        let mut all_free = true;
        for j in strong_of(i) {
            has_strong = true;
            all_free &= agg[j] == FREE;
        }
        if has_strong && all_free {
            agg[i] = count;
            for j in strong_of(i) {
                agg[j] = count;
            }
            count += 1;
        }
    }
    // 2. The rest join the aggregate of their strongest neighbour aggregated in pass 1.
    first_pass.clone_from(agg);
    for (i, g) in agg.iter_mut().enumerate() {
        if *g != FREE {
            continue;
        }
        let best = (a.ptr[i]..a.ptr[i + 1])
            .filter(|&k| strong[k] && first_pass[a.idx[k]] != FREE)
            .max_by(|&k, &l| a.values[k].abs().total_cmp(&a.values[l].abs()));
        if let Some(k) = best {
            *g = first_pass[a.idx[k]];
        }
    }
    // 3. What is left founds aggregates with its free strong neighbours.
    for i in 0..n {
        if agg[i] != FREE {
            continue;
        }
        agg[i] = count;
        let row = a.ptr[i]..a.ptr[i + 1];
        for (&j, &s) in a.idx[row.clone()].iter().zip(&strong[row]) {
            if s && agg[j] == FREE {
                agg[j] = count;
            }
        }
        count += 1;
    }
    count
}

/// `P = (I − ω D⁻¹ A) P̂` into `p`, with `P̂_i = e_{aggregate(i)}` and `ω = (4/3)/ρ̄`,
/// `ρ̄ = max_i Σ_j |a_ij|/a_ii`, each row truncated at [`TRUNCATION`].
fn smoothed_prolongator(
    a: SymmetricCsr<'_>,
    inv_diag: &[f64],
    aggregate: &[usize],
    nc: usize,
    p: &mut Csr,
) {
    let n = a.n();
    let rho = (0..n)
        .map(|i| {
            (a.ptr[i]..a.ptr[i + 1])
                .map(|k| a.values[k].abs())
                .sum::<f64>()
                * inv_diag[i]
        })
        .fold(0.0, f64::max);
    let omega = 4.0 / 3.0 / rho;
    p.build(n, nc, |i, row| {
        row.add(aggregate[i], 1.0);
        let w = omega * inv_diag[i];
        for k in a.ptr[i]..a.ptr[i + 1] {
            row.add(aggregate[a.idx[k]], -w * a.values[k]);
        }
        row.truncate(TRUNCATION);
    });
}

/// `t = pᵀ`.
fn transpose(p: &Csr, t: &mut Csr) {
    let (rows, cols) = (p.rows(), p.cols);
    t.cols = rows;
    t.ptr.clear();
    t.ptr.resize(cols + 1, 0);
    for &c in &p.idx {
        t.ptr[c + 1] += 1;
    }
    for c in 0..cols {
        t.ptr[c + 1] += t.ptr[c];
    }
    t.idx.clear();
    t.idx.resize(p.idx.len(), 0);
    t.val.clear();
    t.val.resize(p.idx.len(), 0.0);
    let mut next = t.ptr[..cols].to_vec();
    // Rows in ascending order: each column of `t` comes out ascending.
    for i in 0..rows {
        for k in p.ptr[i]..p.ptr[i + 1] {
            let c = p.idx[k];
            t.idx[next[c]] = i;
            t.val[next[c]] = p.val[k];
            next[c] += 1;
        }
    }
}

/// `out = Pᵀ A P` (with `ap = A P` as scratch).
fn galerkin(a: SymmetricCsr<'_>, p: &Csr, pt: &Csr, ap: &mut Csr, out: &mut Csr) {
    let nc = p.cols;
    ap.build(a.n(), nc, |i, row| {
        for k in a.ptr[i]..a.ptr[i + 1] {
            let (j, aij) = (a.idx[k], a.values[k]);
            for m in p.ptr[j]..p.ptr[j + 1] {
                row.add(p.idx[m], aij * p.val[m]);
            }
        }
    });
    let ap = &*ap;
    out.build(nc, nc, |c, row| {
        for k in pt.ptr[c]..pt.ptr[c + 1] {
            let (i, pic) = (pt.idx[k], pt.val[k]);
            for m in ap.ptr[i]..ap.ptr[i + 1] {
                row.add(ap.idx[m], pic * ap.val[m]);
            }
        }
    });
}

/// One Gauss–Seidel sweep on `a x = b`, rows ascending (`backward`: descending).
fn gauss_seidel(a: SymmetricCsr<'_>, inv_diag: &[f64], b: &[f64], x: &mut [f64], backward: bool) {
    let mut relax = |i: usize| {
        let mut s = b[i];
        for k in a.ptr[i]..a.ptr[i + 1] {
            s -= a.values[k] * x[a.idx[k]];
        }
        x[i] += s * inv_diag[i];
    };
    if backward {
        (0..a.n()).rev().for_each(&mut relax);
    } else {
        (0..a.n()).for_each(&mut relax);
    }
}

/// A forward Gauss–Seidel sweep on `a x = b` from `x = 0`, `x_i = (b_i − Σ_{j<i} a_ij x_j)/a_ii`,
/// and its residual `r = b − a x`, which is `r_i = −Σ_{j>i} a_ij x_j` (row `i`'s equation
/// holds with the `x_j, j > i`, still zero).
fn presmooth(a: SymmetricCsr<'_>, inv_diag: &[f64], b: &[f64], x: &mut [f64], r: &mut [f64]) {
    for i in 0..a.n() {
        let mut s = b[i];
        for k in a.ptr[i]..a.ptr[i + 1] {
            let j = a.idx[k];
            if j < i {
                s -= a.values[k] * x[j];
            }
        }
        x[i] = s * inv_diag[i];
    }
    for_each_row(r, |i, ri| {
        let mut s = 0.0;
        for k in a.ptr[i]..a.ptr[i + 1] {
            let j = a.idx[k];
            if j > i {
                s -= a.values[k] * x[j];
            }
        }
        *ri = s;
    });
}

/// `y = m x`.
fn multiply(m: &Csr, x: &[f64], y: &mut [f64]) {
    for_each_row(y, |i, yi| *yi = row_dot(m, i, x));
}

/// `y += m x`.
fn add_product(m: &Csr, x: &[f64], y: &mut [f64]) {
    for_each_row(y, |i, yi| *yi += row_dot(m, i, x));
}

/// Row `i` of `m` times `x`.
#[inline]
fn row_dot(m: &Csr, i: usize, x: &[f64]) -> f64 {
    (m.ptr[i]..m.ptr[i + 1])
        .map(|k| m.val[k] * x[m.idx[k]])
        .sum()
}

/// `f(i, &mut y_i)` for every row `i`, in parallel chunks of [`ROWS_PER_TASK`] rows where
/// there are enough: for the cycle's steps whose rows are independent (residuals, products),
/// so the result is the same bit for bit on any number of threads. (The Gauss–Seidel sweeps
/// are sequential by nature and stay on one thread.)
fn for_each_row(y: &mut [f64], f: impl Fn(usize, &mut f64) + Sync) {
    if y.len() >= 2 * ROWS_PER_TASK {
        y.par_chunks_mut(ROWS_PER_TASK)
            .enumerate()
            .for_each(|(c, ys)| {
                for (l, yi) in ys.iter_mut().enumerate() {
                    f(c * ROWS_PER_TASK + l, yi);
                }
            });
    } else {
        for (i, yi) in y.iter_mut().enumerate() {
            f(i, yi);
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truncation drops the small entries of the current row only, keeps its sum, and
    /// leaves the accumulator consistent for the rows after it.
    #[test]
    fn truncation_keeps_the_row_sum_and_the_next_rows() {
        let mut p = Csr::default();
        p.build(2, 5, |i, row| {
            if i == 0 {
                for (c, v) in [(0, 1.0), (1, 0.5), (2, 0.01), (3, -0.02), (4, 0.3)] {
                    row.add(c, v);
                }
                row.add(1, 0.25);
                row.truncate(0.05);
            } else {
                // Columns dropped from and kept in row 0 start afresh here.
                for (c, v) in [(2, 2.0), (1, 1.0), (2, 1.0)] {
                    row.add(c, v);
                }
            }
        });
        assert_eq!(p.ptr, vec![0, 3, 5]);
        assert_eq!(p.idx, vec![0, 1, 4, 2, 1]);
        let scale = (1.0 + 0.75 + 0.01 - 0.02 + 0.3) / (1.0 + 0.75 + 0.3);
        for (v, expected) in p
            .val
            .iter()
            .zip([scale, 0.75 * scale, 0.3 * scale, 3.0, 1.0])
        {
            approx::assert_relative_eq!(*v, expected, max_relative = 1e-15);
        }
    }
}
