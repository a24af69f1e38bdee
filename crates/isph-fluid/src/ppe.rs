//! Assembly of the pressure Poisson equation (PHYSICS.md §2, eq. 7) as a sparse symmetric
//! positive-definite system on the neighbour pattern.
//!
//! With `c_ij = 4 (m_i + m_j)/(ρ_i + ρ_j)² · (-r_ij·∇_i W_ij)/(r² + ε²) ≥ 0` (the paper's
//! `8 m_j/(ρ_i + ρ_j)²` symmetrised in the masses; identical for equal masses), eq. (7) reads
//! `Σ_j c_ij (P_i - P_j) = -s_i` for every fluid particle that is not on the free surface.
//! Free-surface particles are Dirichlet (`P = 0`) and drop out. A wall particle `w` enters
//! through the local Neumann condition `P_w = P_i + ρ₀ (g - a_w)·(r_w - r_i)` (hydrostatic
//! and wall-acceleration pressure difference, as in Adami et al. 2012), a known term moved to
//! the right-hand side, so the matrix couples fluid unknowns only and stays symmetric.

use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use floe_kernel::NeighbourList;
use rayon::prelude::*;

/// Rows per parallel work item of the assembly.
const ROW_BLOCK: usize = 256;

/// Marker of a particle that is not an unknown (Dirichlet).
pub(crate) const DIRICHLET: usize = usize::MAX;

/// The PPE system `A p = b` over the unknown fluid particles, with reusable buffers.
#[derive(Debug, Clone, Default)]
pub struct PpeSystem {
    /// Unknown index of each fluid particle, or [`DIRICHLET`].
    pub(crate) unknown: Vec<usize>,
    /// Fluid particle of each unknown.
    pub(crate) particle: Vec<usize>,
    pub(crate) col_ptr: Vec<usize>,
    pub(crate) row_idx: Vec<usize>,
    pub(crate) values: Vec<f64>,
    pub(crate) rhs: Vec<f64>,
    pub(crate) solution: Vec<f64>,
    /// Scratch of the group search: visited flags and the current group.
    group: Vec<bool>,
    members: Vec<usize>,
}

impl PpeSystem {
    /// Number of unknowns.
    pub fn len(&self) -> usize {
        self.particle.len()
    }

    /// Whether there are no unknowns.
    pub fn is_empty(&self) -> bool {
        self.particle.is_empty()
    }

    /// Numbers the unknowns: every fluid particle with `dirichlet[i] == false`.
    pub(crate) fn number_unknowns(&mut self, dirichlet: &[bool]) {
        self.unknown.clear();
        self.particle.clear();
        for &d in dirichlet {
            if d {
                self.unknown.push(DIRICHLET);
            } else {
                self.unknown.push(self.particle.len());
                self.particle.push(self.unknown.len() - 1);
            }
        }
    }

    /// Makes every connected group of non-Dirichlet particles solvable. A group that touches
    /// no Dirichlet particle (a closed or periodic fluid, or a pocket trapped by walls) has a
    /// singular block with the constants as null space: its right-hand side `b` is made
    /// compatible (zero sum over the group) and its first particle pinned (set Dirichlet), so
    /// that every equation of the group, the pinned one's included, holds. Returns the number
    /// of groups pinned.
    pub(crate) fn pin_floating_groups(
        &mut self,
        list: &NeighbourList,
        dirichlet: &mut [bool],
        b: &mut [f64],
    ) -> usize {
        let n = dirichlet.len();
        self.group.clear();
        self.group.resize(n, false);
        let mut pinned = 0;
        for start in 0..n {
            if dirichlet[start] || self.group[start] {
                continue;
            }
            // Breadth-first over non-Dirichlet neighbours; `anchored` once a Dirichlet
            // particle is adjacent.
            self.members.clear();
            self.members.push(start);
            self.group[start] = true;
            let mut anchored = false;
            let mut k = 0;
            while k < self.members.len() {
                let i = self.members[k];
                k += 1;
                for &j in list.neighbours(i) {
                    let j = j as usize;
                    if dirichlet[j] {
                        anchored = true;
                    } else if !self.group[j] {
                        self.group[j] = true;
                        self.members.push(j);
                    }
                }
            }
            if !anchored {
                let mean =
                    self.members.iter().map(|&i| b[i]).sum::<f64>() / self.members.len() as f64;
                for &i in &self.members {
                    b[i] -= mean;
                }
                dirichlet[start] = true;
                pinned += 1;
            }
        }
        pinned
    }

    /// Assembles the matrix on the neighbour pattern `list`: row `u` (fluid particle `i`)
    /// holds `-c_ij` for every neighbour `j` that is an unknown and the diagonal `Σ_j c_ij`
    /// over all neighbours (Dirichlet ones included), with `c_ij = coefficient(i, j)`;
    /// columns ascending. In parallel over blocks of rows: a first pass counts each row's
    /// entries, a second fills the rows in place (the same matrix, bit for bit, on any
    /// number of threads).
    pub(crate) fn assemble(
        &mut self,
        list: &NeighbourList,
        coefficient: impl Fn(usize, usize) -> f64 + Sync,
    ) {
        let n = self.particle.len();
        let (unknown, particle) = (&self.unknown, &self.particle);
        self.col_ptr.clear();
        self.col_ptr.push(0);
        self.col_ptr.par_extend(particle.par_iter().map(|&i| {
            1 + list
                .neighbours(i)
                .iter()
                .filter(|&&j| unknown[j as usize] != DIRICHLET)
                .count()
        }));
        for u in 0..n {
            self.col_ptr[u + 1] += self.col_ptr[u];
        }
        let nnz = self.col_ptr[n];
        self.row_idx.resize(nnz, 0);
        self.values.resize(nnz, 0.0);
        // Disjoint slices of the output per block of rows.
        let col_ptr = &self.col_ptr;
        let mut blocks = Vec::with_capacity(n.div_ceil(ROW_BLOCK));
        let (mut idx, mut val) = (&mut self.row_idx[..], &mut self.values[..]);
        for first in (0..n).step_by(ROW_BLOCK) {
            let rows = first..(first + ROW_BLOCK).min(n);
            let len = col_ptr[rows.end] - col_ptr[first];
            let (block_idx, rest_idx) = std::mem::take(&mut idx).split_at_mut(len);
            let (block_val, rest_val) = std::mem::take(&mut val).split_at_mut(len);
            (idx, val) = (rest_idx, rest_val);
            blocks.push((rows, block_idx, block_val));
        }
        blocks.into_par_iter().for_each_init(
            Vec::new,
            |entries: &mut Vec<(usize, f64)>, (rows, idx, val)| {
                let mut at = 0;
                for u in rows {
                    let i = particle[u];
                    entries.clear();
                    let mut diagonal = 0.0;
                    for &j in list.neighbours(i) {
                        let j = j as usize;
                        let c = coefficient(i, j);
                        diagonal += c;
                        if unknown[j] != DIRICHLET {
                            entries.push((unknown[j], -c));
                        }
                    }
                    // The lists of cell-sorted particles come mostly in ascending order
                    // already: sort only where they do not, then put the diagonal in place
                    // (the columns are distinct, so the row is the same either way).
                    if !entries.is_sorted_by_key(|e| e.0) {
                        entries.sort_unstable_by_key(|e| e.0);
                    }
                    let diagonal_at = entries.partition_point(|e| e.0 < u);
                    entries.insert(diagonal_at, (u, diagonal));
                    for &(col, v) in entries.iter() {
                        idx[at] = col;
                        val[at] = v;
                        at += 1;
                    }
                }
            },
        );
    }

    /// The matrix as a faer CSC view (symmetric: the CSR rows built are its columns).
    pub(crate) fn matrix(&self) -> SparseColMatRef<'_, usize, f64> {
        let n = self.particle.len();
        let symbolic =
            SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        SparseColMatRef::new(symbolic, &self.values)
    }

    /// True relative residual `|b - A x| / |b|` of the current solution (0 for `b = 0` and an
    /// exact solution).
    pub(crate) fn relative_residual(&self) -> f64 {
        let mut r2 = 0.0;
        let mut b2 = 0.0;
        for u in 0..self.particle.len() {
            let mut ax = 0.0;
            for k in self.col_ptr[u]..self.col_ptr[u + 1] {
                ax += self.values[k] * self.solution[self.row_idx[k]];
            }
            r2 += (self.rhs[u] - ax).powi(2);
            b2 += self.rhs[u].powi(2);
        }
        if b2 == 0.0 {
            r2.sqrt()
        } else {
            (r2 / b2).sqrt()
        }
    }
}
