//! Compressed-sparse-row neighbour lists.

/// Neighbour lists in compressed sparse row form: the neighbours of target `i` are
/// `indices[offsets[i]..offsets[i + 1]]`, indices into the source set.
///
/// Filled by [`CellGrid`](super::CellGrid); keeps its buffers between fills.
/// [`clone_from`](Clone::clone_from) reuses the destination's buffers.
#[derive(Debug, Default)]
pub struct NeighbourList {
    pub(super) offsets: Vec<usize>,
    pub(super) indices: Vec<u32>,
    pub(super) n_sources: usize,
    /// Per-chunk scratch of the parallel fill, kept to avoid reallocation.
    pub(super) chunks: Vec<Vec<u32>>,
}

impl Clone for NeighbourList {
    fn clone(&self) -> Self {
        let mut list = Self::new();
        list.clone_from(self);
        list
    }

    /// Copies the lists into `self`'s buffers (not the fill's scratch).
    fn clone_from(&mut self, source: &Self) {
        self.offsets.clone_from(&source.offsets);
        self.indices.clone_from(&source.indices);
        self.n_sources = source.n_sources;
    }
}

impl NeighbourList {
    /// An empty list (no targets).
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of target particles.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether there are no targets.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of particles in the source set the indices refer to.
    pub fn n_sources(&self) -> usize {
        self.n_sources
    }

    /// Total number of (target, source) pairs.
    pub fn n_pairs(&self) -> usize {
        self.indices.len()
    }

    /// The source indices neighbouring target `i`.
    #[inline]
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i]..self.offsets[i + 1]]
    }

    /// CSR row offsets (`len() + 1` entries, the first 0).
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// CSR column indices, `n_pairs()` entries.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Writes into `out` the lists the other way round: for each source `j` of `self`
    /// ([`n_sources`](Self::n_sources) of them), the targets `i` whose list holds `j`, in
    /// ascending order. Being closer than a radius is symmetric, so the transpose of
    /// [`CellGrid::neighbours_of`](super::CellGrid::neighbours_of)`(targets)` over a grid of
    /// the sources is the search for the sources' neighbours among the targets, pair for pair
    /// (each list in ascending order rather than the grid's cell order); it costs one pass over
    /// the pairs instead of a query per source. A counting sort, `O(pairs + sources)`.
    ///
    /// ```
    /// use floe_kernel::{CellGrid, NeighbourList, Periodicity, Vector};
    /// let targets = [Vector::<2>::new(0.0, 0.0), Vector::<2>::new(0.5, 0.0)];
    /// let sources = [Vector::<2>::new(0.3, 0.0), Vector::<2>::new(5.0, 0.0)];
    /// let mut grid = CellGrid::new(0.4, Periodicity::none()).unwrap();
    /// grid.build(&sources).unwrap();
    /// let mut list = NeighbourList::new();
    /// grid.neighbours_of(&targets, &mut list).unwrap();
    /// let mut back = NeighbourList::new();
    /// list.transpose_into(&mut back);
    /// assert_eq!(back.len(), 2);
    /// assert_eq!(back.neighbours(0), &[0, 1]); // both targets lie within 0.4 of source 0
    /// assert!(back.neighbours(1).is_empty());
    /// ```
    pub fn transpose_into(&self, out: &mut NeighbourList) {
        let m = self.n_sources;
        out.n_sources = self.len();
        out.offsets.clear();
        out.offsets.resize(m + 1, 0);
        for &j in &self.indices {
            out.offsets[j as usize + 1] += 1;
        }
        for j in 0..m {
            out.offsets[j + 1] += out.offsets[j];
        }
        out.indices.clear();
        out.indices.resize(self.indices.len(), 0);
        // offsets[j] serves as row j's cursor, ending at row j + 1's start; shifted back below.
        for i in 0..self.len() {
            for &j in self.neighbours(i) {
                let at = &mut out.offsets[j as usize];
                out.indices[*at] = i as u32;
                *at += 1;
            }
        }
        for j in (1..=m).rev() {
            out.offsets[j] = out.offsets[j - 1];
        }
        out.offsets[0] = 0;
    }
}
