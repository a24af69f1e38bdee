//! The cell-grid neighbour lists against a brute-force O(N²) search: exactly the same pairs,
//! for random sets in 1-D, 2-D and 3-D, periodic axes, two different sets, empty sets, all
//! particles in one cell and a particle far outside the others' bounding box; the transpose
//! of a two-set list against the brute force the other way round.

use floe_kernel::{CellGrid, Error, NeighbourList, Periodicity, Permutation, Vector};
use proptest::prelude::*;

/// Brute-force neighbours of every target among `sources` (`skip_self`: same set).
fn brute_force<const D: usize>(
    targets: &[Vector<D>],
    sources: &[Vector<D>],
    radius: f64,
    periodicity: &Periodicity<D>,
    skip_self: bool,
) -> Vec<Vec<u32>> {
    targets
        .iter()
        .enumerate()
        .map(|(i, x)| {
            (0..sources.len())
                .filter(|&j| !(skip_self && i == j))
                .filter(|&j| {
                    periodicity.displacement(x, &sources[j]).norm_squared() < radius * radius
                })
                .map(|j| j as u32)
                .collect()
        })
        .collect()
}

/// The lists of `list`, each sorted, for comparison with the brute force.
fn sorted_lists(list: &NeighbourList) -> Vec<Vec<u32>> {
    (0..list.len())
        .map(|i| {
            let mut v = list.neighbours(i).to_vec();
            v.sort_unstable();
            v
        })
        .collect()
}

/// Builds the grid on `sources` and checks the within-set and the two-set lists.
fn check<const D: usize>(
    sources: &[Vector<D>],
    targets: &[Vector<D>],
    radius: f64,
    periodicity: Periodicity<D>,
) -> CellGrid<D> {
    let mut grid = CellGrid::new(radius, periodicity).unwrap();
    grid.build(sources).unwrap();
    let mut list = NeighbourList::new();
    grid.neighbours_within(&mut list);
    assert_eq!(list.len(), sources.len());
    assert_eq!(list.n_sources(), sources.len());
    assert_eq!(
        sorted_lists(&list),
        brute_force(sources, sources, radius, &periodicity, true)
    );
    grid.neighbours_of(targets, &mut list).unwrap();
    assert_eq!(list.len(), targets.len());
    assert_eq!(
        sorted_lists(&list),
        brute_force(targets, sources, radius, &periodicity, false)
    );
    // No pair twice.
    assert!(
        sorted_lists(&list)
            .iter()
            .all(|v| v.windows(2).all(|w| w[0] < w[1]))
    );
    // Transposed, the sources' neighbours among the targets, each list ascending.
    let mut back = NeighbourList::new();
    list.transpose_into(&mut back);
    assert_eq!(back.len(), sources.len());
    assert_eq!(back.n_sources(), targets.len());
    let back: Vec<Vec<u32>> = (0..back.len())
        .map(|j| back.neighbours(j).to_vec())
        .collect();
    assert_eq!(
        back,
        brute_force(sources, targets, radius, &periodicity, false)
    );
    grid
}

fn points<const D: usize>(max: usize, extent: f64) -> impl Strategy<Value = Vec<Vector<D>>> {
    prop::collection::vec(prop::array::uniform::<_, D>(-extent..extent), 0..max)
        .prop_map(|v| v.into_iter().map(Vector::<D>::from).collect())
}

/// A periodicity over [-1, 1) on the axes whose flag is set.
fn periodic<const D: usize>(flags: [bool; D]) -> Periodicity<D> {
    let mut p = Periodicity::none();
    for (k, &f) in flags.iter().enumerate() {
        if f {
            p = p.with_axis(k, -1.0, 1.0).unwrap();
        }
    }
    p
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn random_sets_1d(s in points::<1>(200, 1.0), t in points::<1>(50, 1.5), r in 0.01..0.5f64, p in any::<bool>()) {
        check(&s, &t, r, periodic([p]));
    }

    #[test]
    fn random_sets_2d(s in points::<2>(300, 1.0), t in points::<2>(60, 1.5), r in 0.02..0.5f64, p in any::<[bool; 2]>()) {
        check(&s, &t, r, periodic(p));
    }

    #[test]
    fn random_sets_3d(s in points::<3>(300, 1.0), t in points::<3>(60, 1.5), r in 0.05..0.6f64, p in any::<[bool; 3]>()) {
        check(&s, &t, r, periodic(p));
    }

    /// A radius close to half the period: 2 cells per periodic axis, where the three
    /// neighbouring cells of a point alias; each pair must still appear once.
    #[test]
    fn short_periods(s in points::<2>(100, 1.0), r in 0.34..1.0f64) {
        check(&s, &s, r, periodic([true, true]));
    }

    /// Every particle in one cell.
    #[test]
    fn one_cell(s in points::<3>(150, 0.05), t in points::<3>(20, 0.1)) {
        check(&s, &t, 0.2, Periodicity::none());
    }

    /// One particle very far from the others: the grid falls back to hashing and stays
    /// exact.
    #[test]
    fn far_particle(mut s in points::<2>(200, 1.0).prop_filter("non-empty", |s| !s.is_empty()), far in 1e3..1e12f64, t in points::<2>(20, 1.0)) {
        s.push(Vector::<2>::new(far, -far));
        s.push(Vector::<2>::new(far + 0.01, -far));
        let mut t = t;
        t.push(Vector::<2>::new(far, -far + 0.02));
        let grid = check(&s, &t, 0.1, Periodicity::none());
        prop_assert!(grid.is_hashed());
    }

    /// Reordering the set along the cells permutes the lists accordingly.
    #[test]
    fn reorder_along_cells(s in points::<2>(300, 1.0)) {
        let mut grid = CellGrid::new(0.2, Periodicity::none()).unwrap();
        grid.build(&s).unwrap();
        let mut before = NeighbourList::new();
        grid.neighbours_within(&mut before);
        let mut order = Permutation::identity(0);
        grid.cell_order_into(&mut order);
        let mut t = s.clone();
        order.apply(&mut t).unwrap();
        grid.build(&t).unwrap();
        let mut after = NeighbourList::new();
        grid.neighbours_within(&mut after);
        let mut rank = vec![0u32; s.len()];
        for (k, &o) in order.as_slice().iter().enumerate() {
            rank[o as usize] = k as u32;
        }
        for (k, &o) in order.as_slice().iter().enumerate() {
            let mut mapped: Vec<u32> = before.neighbours(o as usize).iter().map(|&j| rank[j as usize]).collect();
            mapped.sort_unstable();
            let mut got = after.neighbours(k).to_vec();
            got.sort_unstable();
            prop_assert_eq!(mapped, got);
        }
    }
}

#[test]
fn empty_sets() {
    let none: Vec<Vector<2>> = Vec::new();
    let some = vec![Vector::<2>::new(0.0, 0.0), Vector::<2>::new(0.05, 0.0)];
    check(&none, &none, 0.1, Periodicity::none());
    check(&none, &some, 0.1, Periodicity::none());
    check(&some, &none, 0.1, Periodicity::none());
}

#[test]
fn same_lists_whatever_the_thread_count_and_after_rebuilds() {
    let mut x =
        floe_kernel::lattice::fill_box::<2>([0.0, 0.0].into(), [1.0, 1.0].into(), 0.01).unwrap();
    floe_kernel::lattice::jitter(&mut x, 0.002, 3);
    let lists = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut grid = CellGrid::new(0.026, Periodicity::none()).unwrap();
            let mut list = NeighbourList::new();
            // Build twice into the same buffers: the second build must not be affected by
            // what the first left behind.
            grid.build(&x[..5000]).unwrap();
            grid.neighbours_within(&mut list);
            grid.build(&x).unwrap();
            grid.neighbours_within(&mut list);
            (list.offsets().to_vec(), list.indices().to_vec())
        })
    };
    let one = lists(1);
    assert_eq!(one, lists(2));
    assert_eq!(one, lists(3));
    assert_eq!(one.0.len(), x.len() + 1);
}

#[test]
fn non_finite_positions_are_errors_naming_the_particle() {
    let mut x = vec![Vector::<2>::new(0.0, 0.0); 10];
    x[7] = Vector::<2>::new(0.1, f64::NAN);
    x[8] = Vector::<2>::new(f64::INFINITY, 0.0);
    let mut grid = CellGrid::new(0.1, Periodicity::none()).unwrap();
    match grid.build(&x) {
        Err(Error::NonFinite {
            index: 7,
            what: "position",
            ..
        }) => {}
        other => panic!("expected an error naming particle 7, got {other:?}"),
    }
    grid.build(&x[..5]).unwrap();
    let mut list = NeighbourList::new();
    match grid.neighbours_of(&x[6..], &mut list) {
        Err(Error::NonFinite {
            index: 1,
            what: "query position",
            ..
        }) => {}
        other => panic!("expected an error naming target 1, got {other:?}"),
    }
}

#[test]
fn invalid_radius_and_period_are_errors() {
    assert!(matches!(
        CellGrid::<2>::new(0.0, Periodicity::none()),
        Err(Error::InvalidRadius { .. })
    ));
    assert!(matches!(
        CellGrid::<2>::new(f64::NAN, Periodicity::none()),
        Err(Error::InvalidRadius { .. })
    ));
    let p = Periodicity::<2>::none().with_axis(1, 0.0, 0.3).unwrap();
    assert!(matches!(
        CellGrid::new(0.2, p),
        Err(Error::InvalidPeriod { axis: 1, .. })
    ));
    assert!(Periodicity::<2>::none().with_axis(2, 0.0, 1.0).is_err());
    assert!(Periodicity::<2>::none().with_axis(0, 1.0, 1.0).is_err());
}
