//! # floe-kernel — the SPH core of floe
//!
//! What every physics module of floe stands on, usable on its own:
//!
//! - [`kernel`]: smoothing kernels behind the [`Kernel`] trait — the M4 cubic spline of the
//!   paper (Meylan, Tran-Duc & Thamwattana, eq. 16, corrected), Wendland C2 and C4 — in 1, 2
//!   and 3 dimensions;
//! - [`particles`]: a structure-of-arrays [`ParticleSet`] and lattice fills ([`lattice`]);
//! - [`neighbours`]: a cell grid built by counting sort in O(N) ([`CellGrid`]) producing CSR
//!   [`NeighbourList`]s within a set or between two sets, with optional periodic axes
//!   ([`Periodicity`]), in parallel with rayon and without allocation once warmed up;
//! - [`reorder`]: permutations that reorder particle fields along cells for locality;
//! - [`operators`]: gather-loop SPH operators — summation density, interpolation, gradient,
//!   divergence, the kernel-gradient correction matrix `L_i` and the position divergence `∇·r`;
//! - [`linalg`]: small dense `D × D` helpers (inverse, determinant);
//! - [`sparse`]: the preconditioned conjugate gradient on symmetric compressed rows, with
//!   Jacobi, IC(0) and smoothed-aggregation multigrid ([`amg`]) preconditioners.
//!
//! Dimension is a const generic `D`; vectors are nalgebra [`Vector<D>`], SI units throughout.
//!
//! ```
//! use floe_kernel::{CellGrid, CubicSpline, Kernel, NeighbourList, Pairs, Periodicity, ParticleSet};
//! use floe_kernel::{lattice, operators};
//!
//! // A 1 m × 0.5 m block of water on a 2 cm lattice, h = 1.3 Δx.
//! let dx = 0.02;
//! let points = lattice::fill_box([0.0, 0.0].into(), [1.0, 0.5].into(), dx).unwrap();
//! let water = ParticleSet::<2>::from_lattice(points, dx, 1000.0).unwrap();
//! let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
//!
//! let periodicity = Periodicity::none();
//! let mut grid = CellGrid::new(kernel.support_radius(), periodicity).unwrap();
//! grid.build(&water.position).unwrap();
//! let mut list = NeighbourList::new();
//! grid.neighbours_within(&mut list);
//!
//! let pairs = Pairs::new(&water.position, &water.position, &list, &periodicity).unwrap();
//! let mut rho = vec![0.0; water.len()];
//! operators::add_self_density(&kernel, &water.mass, &mut rho).unwrap();
//! operators::summation_density(&pairs, &kernel, &water.mass, &mut rho).unwrap();
//! // Deep inside the block the summation density is the lattice density to ~1%.
//! let centre = water.position.iter().position(|x| (x - nalgebra::Vector2::new(0.51, 0.25)).norm() < 1e-9).unwrap();
//! assert!((rho[centre] / 1000.0 - 1.0).abs() < 0.01);
//! ```

#![warn(missing_docs)]

pub mod amg;
pub mod error;
pub mod kernel;
pub mod lattice;
pub mod linalg;
pub mod neighbours;
pub mod operators;
pub mod particles;
pub mod periodic;
pub mod reorder;
pub mod sparse;

pub use error::{Error, Result};
pub use kernel::{
    CubicSpline, Kernel, KernelShape, M4, SphKernel, WendlandC2, WendlandC2Kernel, WendlandC4,
    WendlandC4Kernel,
};
pub use neighbours::{CellGrid, NeighbourList};
pub use operators::Pairs;
pub use particles::ParticleSet;
pub use periodic::Periodicity;
pub use reorder::Permutation;

/// A `D`-dimensional vector of `f64` (positions in m, velocities in m/s, ...).
pub type Vector<const D: usize> = nalgebra::SVector<f64, D>;

/// A `D × D` matrix of `f64` (correction matrices, velocity gradients, stresses, ...).
pub type Matrix<const D: usize> = nalgebra::SMatrix<f64, D, D>;

/// Elements per rayon task in light element-wise loops: below a few thousand elements per
/// task, rayon's per-element overhead costs more than the work (measured 5× slower than a
/// sequential loop for a finiteness check over 10⁶ positions).
pub(crate) const LIGHT_CHUNK: usize = 4096;

/// Runs `f` on a thread of rayon's global pool (on this thread if it is one already) and
/// returns its result. The parallel loops inside then start from a worker: a loop of one
/// task runs inline, and two callers (two simulations on two threads) each keep a worker
/// busy, where from any other thread every loop hands itself over to the pool and waits —
/// a cost per loop that small problems, with dozens of loops a step, pay many times over.
/// Wrap a whole step in it, not a single loop.
///
/// ```
/// let on_worker = floe_kernel::in_pool(|| rayon::current_thread_index().is_some());
/// assert!(on_worker);
/// ```
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| f())
}

/// The largest particle set supported: neighbour indices are `u32` and one bit is kept free
/// for in-place permutations.
pub const MAX_PARTICLES: usize = (u32::MAX / 2) as usize;
