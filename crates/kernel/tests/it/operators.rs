//! SPH operators on lattices: corrected gradients exact for linear fields (jittered lattice,
//! edges included), summation density and `∇·r` in the bulk of a regular lattice, the
//! free-surface indicator at a free edge, and periodic sets without edges.

use floe_kernel::operators::{self, free_surface_threshold};
use floe_kernel::{
    CellGrid, Kernel, KernelShape, M4, Matrix, NeighbourList, Pairs, ParticleSet, Periodicity,
    SphKernel, Vector, WendlandC2, WendlandC4, lattice,
};
use proptest::prelude::*;

const DX: f64 = 0.01;
const RHO: f64 = 1000.0;

/// A block of `n` lattice cells per axis (jittered by `jitter · Δx`), its kernel at
/// `h = 1.3 Δx`, and its within-set neighbour list.
struct Block<S: KernelShape, const D: usize> {
    set: ParticleSet<D>,
    volume: Vec<f64>,
    kernel: SphKernel<S, D>,
    list: NeighbourList,
    periodicity: Periodicity<D>,
    side: f64,
}

impl<S: KernelShape, const D: usize> Block<S, D> {
    fn new(n: usize, jitter: f64, seed: u64, periodic: bool) -> Self {
        let side = n as f64 * DX;
        let mut x = lattice::fill_box(Vector::zeros(), Vector::repeat(side), DX).unwrap();
        lattice::jitter(&mut x, jitter * DX, seed);
        let set = ParticleSet::from_lattice(x, DX, RHO).unwrap();
        let kernel = SphKernel::<S, D>::new(1.3 * DX).unwrap();
        let mut periodicity = Periodicity::none();
        if periodic {
            for k in 0..D {
                periodicity = periodicity.with_axis(k, 0.0, side).unwrap();
            }
        }
        let mut grid = CellGrid::new(kernel.support_radius(), periodicity).unwrap();
        grid.build(&set.position).unwrap();
        let mut list = NeighbourList::new();
        grid.neighbours_within(&mut list);
        let mut volume = Vec::new();
        set.volumes_into(&mut volume);
        Self {
            set,
            volume,
            kernel,
            list,
            periodicity,
            side,
        }
    }

    fn pairs(&self) -> Pairs<'_, D> {
        Pairs::new(
            &self.set.position,
            &self.set.position,
            &self.list,
            &self.periodicity,
        )
        .unwrap()
    }

    /// Whether particle `i` is at least the support radius away from every face.
    fn in_bulk(&self, i: usize) -> bool {
        let margin = self.kernel.support_radius() + 0.5 * DX;
        self.set.position[i]
            .iter()
            .all(|&c| c > margin && c < self.side - margin)
    }

    /// Whether particle `i` is at least the support radius away from every face but the top
    /// one (axis `D - 1`, high side) and the bottom one.
    fn away_from_side_faces(&self, i: usize) -> bool {
        let margin = self.kernel.support_radius() + 0.5 * DX;
        self.set.position[i]
            .iter()
            .take(D - 1)
            .all(|&c| c > margin && c < self.side - margin)
    }

    fn density(&self) -> Vec<f64> {
        let mut rho = vec![0.0; self.set.len()];
        operators::add_self_density(&self.kernel, &self.set.mass, &mut rho).unwrap();
        operators::summation_density(&self.pairs(), &self.kernel, &self.set.mass, &mut rho)
            .unwrap();
        rho
    }

    fn position_divergence(&self) -> Vec<f64> {
        let mut div = vec![0.0; self.set.len()];
        operators::position_divergence(&self.pairs(), &self.kernel, &self.volume, &mut div)
            .unwrap();
        div
    }

    fn correction(&self) -> Vec<Matrix<D>> {
        let mut l = vec![Matrix::<D>::zeros(); self.set.len()];
        operators::correction_moment(&self.pairs(), &self.kernel, &self.volume, &mut l).unwrap();
        assert_eq!(operators::invert_correction(&mut l, 0.0), 0);
        l
    }
}

/// Corrected scalar gradient, vector gradient and divergence of linear fields are exact in
/// every particle of a jittered block, its edges and corners included.
fn check_linear_exact<S: KernelShape, const D: usize>(a: [f64; 3], b: [f64; 9], seed: u64) {
    let block = Block::<S, D>::new(8, 0.2, seed, false);
    let x = &block.set.position;
    let av = Vector::<D>::from_fn(|k, _| a[k]);
    let bm = Matrix::<D>::from_fn(|r, c| b[3 * r + c]);
    let f: Vec<f64> = x.iter().map(|p| av.dot(p) + 0.7).collect();
    let u: Vec<Vector<D>> = x.iter().map(|p| bm * p + av).collect();
    let l = block.correction();

    let mut g = vec![Vector::<D>::zeros(); x.len()];
    operators::gradient(&block.pairs(), &block.kernel, &block.volume, &f, &f, &mut g).unwrap();
    operators::correct_gradient(&l, &mut g).unwrap();
    let mut gu = vec![Matrix::<D>::zeros(); x.len()];
    operators::vector_gradient(
        &block.pairs(),
        &block.kernel,
        &block.volume,
        &u,
        &u,
        &mut gu,
    )
    .unwrap();
    operators::correct_vector_gradient(&l, &mut gu).unwrap();

    let scale_a = av.norm().max(1e-3);
    let scale_b = bm.norm().max(1e-3);
    for i in 0..x.len() {
        assert!(
            (g[i] - av).norm() <= 1e-10 * scale_a,
            "{} D={D} particle {i}: ∇f = {:?}",
            S::NAME,
            g[i]
        );
        assert!(
            (gu[i] - bm).norm() <= 1e-10 * scale_b,
            "{} D={D} particle {i}: ∇u = {:?}",
            S::NAME,
            gu[i]
        );
        assert!((gu[i].trace() - bm.trace()).abs() <= 1e-10 * scale_b);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn corrected_gradients_exact_for_linear_fields(
        a in prop::array::uniform3(-5.0..5.0f64),
        b in prop::array::uniform9(-5.0..5.0f64),
        seed in any::<u64>(),
    ) {
        check_linear_exact::<M4, 1>(a, b, seed);
        check_linear_exact::<M4, 2>(a, b, seed);
        check_linear_exact::<WendlandC2, 2>(a, b, seed);
        check_linear_exact::<WendlandC4, 2>(a, b, seed);
        check_linear_exact::<M4, 3>(a, b, seed);
    }
}

/// Brute-force sum `Σ_{n ∈ ℤᴰ} g(|n| Δx)` over the integer lattice offsets inside the
/// support (self term included), computed without neighbour search or operators.
fn lattice_sum<S: KernelShape, const D: usize>(
    kernel: &SphKernel<S, D>,
    g: impl Fn(f64) -> f64,
) -> f64 {
    let n = (kernel.support_radius() / DX).ceil() as i64;
    let mut idx = [-n; D];
    let mut sum = 0.0;
    'outer: loop {
        sum += g(idx
            .iter()
            .map(|&c| (c as f64 * DX).powi(2))
            .sum::<f64>()
            .sqrt());
        for c in idx.iter_mut() {
            *c += 1;
            if *c <= n {
                continue 'outer;
            }
            *c = -n;
        }
        return sum;
    }
}

/// Density `Σ m W` and position divergence `-Σ V r dW/dr` of an infinite regular lattice.
fn lattice_reference<S: KernelShape, const D: usize>(kernel: &SphKernel<S, D>) -> (f64, f64) {
    let m = RHO * DX.powi(D as i32);
    let v = DX.powi(D as i32);
    (
        lattice_sum(kernel, |r| m * kernel.w(r)),
        lattice_sum(kernel, |r| -v * kernel.grad_factor(r) * r * r),
    )
}

/// Summation density and `∇·r` on a regular block for one kernel: the bulk density is the
/// infinite-lattice sum (to round-off) and within `density_tol` of `m/Δxᴰ`; `∇·r` is the
/// infinite-lattice value, within 5% of `D` (the plain operator's lattice error at
/// `h = 1.3 Δx` is at most 3.7%, Wendland C2 in 1-D; the margin to the free-surface threshold
/// `0.75 D` is what matters), below the threshold on the outermost layer and above it one
/// layer in.
fn check_bulk_and_edge<S: KernelShape, const D: usize>(density_tol: f64) -> f64 {
    let block = Block::<S, D>::new(if D == 3 { 12 } else { 24 }, 0.0, 0, false);
    let rho = block.density();
    let div = block.position_divergence();
    let (reference, div_reference) = lattice_reference(&block.kernel);
    assert!(
        (div_reference / D as f64 - 1.0).abs() <= 0.05,
        "{} D={D}: lattice ∇·r = {div_reference}",
        S::NAME
    );
    let threshold = free_surface_threshold(D);
    let mut n_bulk = 0;
    for i in 0..block.set.len() {
        let height = block.set.position[i][D - 1];
        if block.in_bulk(i) {
            n_bulk += 1;
            assert!(
                (rho[i] / reference - 1.0).abs() <= 1e-12,
                "{} D={D}: ρ = {}",
                S::NAME,
                rho[i]
            );
            assert!(
                (div[i] / div_reference - 1.0).abs() <= 1e-12,
                "{} D={D}: ∇·r = {}",
                S::NAME,
                div[i]
            );
        } else if height > block.side - DX {
            assert!(
                div[i] < threshold,
                "{} D={D}: surface ∇·r = {}",
                S::NAME,
                div[i]
            );
        } else if height > block.side - 2.0 * DX && block.away_from_side_faces(i) {
            // Second layer below the top face, away from the other faces.
            assert!(
                div[i] > threshold,
                "{} D={D}: second-layer ∇·r = {}",
                S::NAME,
                div[i]
            );
        }
    }
    assert!(n_bulk > 0);
    let error = reference / RHO - 1.0;
    assert!(
        error.abs() <= density_tol,
        "{} D={D}: bulk density error {error}",
        S::NAME
    );
    error
}

#[test]
fn bulk_density_and_free_surface_indicator() {
    // M4 and Wendland C4: within 1% of m/Δxᴰ at h = 1.3 Δx.
    check_bulk_and_edge::<M4, 1>(0.01);
    check_bulk_and_edge::<M4, 2>(0.01);
    check_bulk_and_edge::<M4, 3>(0.01);
    check_bulk_and_edge::<WendlandC4, 1>(0.01);
    check_bulk_and_edge::<WendlandC4, 2>(0.01);
    check_bulk_and_edge::<WendlandC4, 3>(0.01);
    // Wendland C2 over-estimates the lattice density by 1.03% (1-D), 1.05% (2-D) and 0.95%
    // (3-D) at h = 1.3 Δx — a property of the kernel (Dehnen & Aly 2012), reproduced here by
    // the brute-force lattice sum; the bound documents it rather than hides it.
    let c2 = [
        check_bulk_and_edge::<WendlandC2, 1>(0.011),
        check_bulk_and_edge::<WendlandC2, 2>(0.011),
        check_bulk_and_edge::<WendlandC2, 3>(0.011),
    ];
    assert!(
        c2.iter().all(|&e| e > 0.009),
        "Wendland C2 lattice errors {c2:?}"
    );
}

/// A fully periodic block has no edge: every particle has the infinite-lattice density.
#[test]
fn periodic_block_is_uniform() {
    fn check<S: KernelShape, const D: usize>() {
        let block = Block::<S, D>::new(if D == 3 { 6 } else { 10 }, 0.0, 0, true);
        let (reference, _) = lattice_reference(&block.kernel);
        for (i, rho) in block.density().iter().enumerate() {
            assert!(
                (rho / reference - 1.0).abs() <= 1e-12,
                "{} D={D} particle {i}: ρ = {rho}",
                S::NAME
            );
        }
    }
    check::<M4, 1>();
    check::<M4, 2>();
    check::<M4, 3>();
    check::<WendlandC2, 2>();
    check::<WendlandC4, 3>();
}

/// Interpolating a constant (the Shepard sum `Σ V_j W_ij` with the self term) gives the
/// density ratio ρ/ρ₀ of the lattice sum; interpolating a vector field is component-wise.
#[test]
fn interpolation_of_constant_and_vector_fields() {
    let block = Block::<M4, 2>::new(20, 0.0, 0, false);
    let n = block.set.len();
    let ones = vec![1.0; n];
    let mut shepard = vec![block.kernel.w(0.0) * block.volume[0]; n];
    operators::interpolate(
        &block.pairs(),
        &block.kernel,
        &block.volume,
        &ones,
        &mut shepard,
    )
    .unwrap();
    let field: Vec<Vector<2>> = (0..n).map(|_| Vector::<2>::new(2.0, -3.0)).collect();
    let mut interp = vec![Vector::<2>::zeros(); n];
    operators::interpolate(
        &block.pairs(),
        &block.kernel,
        &block.volume,
        &field,
        &mut interp,
    )
    .unwrap();
    let rho = block.density();
    for i in 0..n {
        assert!((shepard[i] - rho[i] / RHO).abs() <= 1e-12);
        let expected =
            Vector::<2>::new(2.0, -3.0) * (shepard[i] - block.kernel.w(0.0) * block.volume[0]);
        assert!((interp[i] - expected).norm() <= 1e-12);
    }
}

/// Plain (uncorrected) gradient of a linear field on a regular lattice: `M_iᵀ a`, so its
/// error in the bulk is the lattice error of `∇·r`; exact again after correction.
#[test]
fn plain_gradient_error_is_the_lattice_error() {
    let block = Block::<M4, 2>::new(24, 0.0, 0, false);
    let a = Vector::<2>::new(1.5, -0.5);
    let f: Vec<f64> = block.set.position.iter().map(|p| a.dot(p)).collect();
    let mut g = vec![Vector::<2>::zeros(); block.set.len()];
    operators::gradient(&block.pairs(), &block.kernel, &block.volume, &f, &f, &mut g).unwrap();
    let div = block.position_divergence();
    for i in (0..block.set.len()).filter(|&i| block.in_bulk(i)) {
        // On a square lattice M = (∇·r / 2) I in the bulk.
        assert!((g[i] - a * (div[i] / 2.0)).norm() <= 1e-10 * a.norm());
    }
}

#[test]
fn mismatched_lengths_are_errors() {
    let block = Block::<M4, 2>::new(4, 0.0, 0, false);
    let short = vec![1.0; 3];
    let mut out = vec![0.0; block.set.len()];
    assert!(matches!(
        operators::summation_density(&block.pairs(), &block.kernel, &short, &mut out),
        Err(floe_kernel::Error::LengthMismatch { .. })
    ));
    let mut short_out = vec![0.0; 2];
    assert!(
        operators::position_divergence(
            &block.pairs(),
            &block.kernel,
            &block.volume,
            &mut short_out
        )
        .is_err()
    );
    assert!(
        Pairs::new(
            &block.set.position[..3],
            &block.set.position,
            &block.list,
            &block.periodicity
        )
        .is_err()
    );
}
