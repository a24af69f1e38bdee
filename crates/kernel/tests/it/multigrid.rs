//! Smoothed-aggregation multigrid (`floe_kernel::amg`) as CG's preconditioner: a symmetric
//! operator, solutions that meet the residual, and iteration counts that do not grow with the
//! grid, where IC(0)'s do.

use floe_kernel::amg::Multigrid;
use floe_kernel::sparse::{Pcg, PcgPreconditioner, SymmetricCsr};
use proptest::prelude::*;

/// A matrix in compressed rows, both triangles, columns ascending.
struct Rows {
    ptr: Vec<usize>,
    idx: Vec<usize>,
    val: Vec<f64>,
}

impl Rows {
    fn view(&self) -> SymmetricCsr<'_> {
        SymmetricCsr {
            ptr: &self.ptr,
            idx: &self.idx,
            values: &self.val,
        }
    }
}

/// [`floe_kernel::sparse::lattice_laplacian`], owned.
fn lattice_laplacian(k: usize, radius: f64, weight: impl Fn(usize, usize) -> f64) -> Rows {
    let (ptr, idx, val) = floe_kernel::sparse::lattice_laplacian(k, radius, weight);
    Rows { ptr, idx, val }
}

/// `|b − A x| / |b|`, computed here rather than taken from the solver.
fn relative_residual(a: SymmetricCsr<'_>, b: &[f64], x: &[f64]) -> f64 {
    let mut r2 = 0.0;
    for (i, bi) in b.iter().enumerate() {
        let ax: f64 = (a.ptr[i]..a.ptr[i + 1])
            .map(|k| a.values[k] * x[a.idx[k]])
            .sum();
        r2 += (bi - ax).powi(2);
    }
    r2.sqrt() / b.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// A deterministic pseudo-random number in [0, 1) of an integer (splitmix64).
fn hash(mut z: u64) -> f64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn iterations(a: SymmetricCsr<'_>, pc: PcgPreconditioner, tolerance: f64) -> usize {
    let b: Vec<f64> = (0..a.n()).map(|i| hash(i as u64) - 0.5).collect();
    let mut x = vec![0.0; a.n()];
    let it = Pcg::new(pc).solve(a, &b, &mut x, tolerance, 5000).unwrap();
    assert!(relative_residual(a, &b, &x) <= tolerance * (1.0 + 1e-6));
    it
}

/// Multigrid's iteration count to 1e-8 stays flat as the SPH-pattern lattice is refined
/// from 32² to 128² unknowns (16× the unknowns), while IC(0)'s grows roughly with the side
/// (its condition number grows as the side squared): the reason to have it.
#[test]
fn multigrid_iterations_do_not_grow_with_the_grid() {
    let counts: Vec<(usize, usize)> = [32, 64, 128]
        .into_iter()
        .map(|k| {
            let a = lattice_laplacian(k, 2.6, |_, _| 1.0);
            (
                iterations(a.view(), PcgPreconditioner::SmoothedAggregation, 1e-8),
                iterations(a.view(), PcgPreconditioner::IncompleteCholesky, 1e-8),
            )
        })
        .collect();
    let (amg, ic): (Vec<usize>, Vec<usize>) = counts.iter().copied().unzip();
    // Measured 32², 64², 128²: multigrid 8, 8, 10 (8, 8, 9 without the prolongator
    // truncation; levels down to 16, 64, 30 unknowns);
    // IC(0) 17, 31, 58.
    assert!(
        amg.iter().all(|&n| n <= 15),
        "multigrid {amg:?}, IC(0) {ic:?}"
    );
    assert!(amg[2] <= amg[0] + 3, "multigrid {amg:?}");
    assert!(
        ic[2] >= 3 * ic[0],
        "IC(0) {ic:?}: the lattice should be hard for it"
    );
}

/// The V-cycle is a symmetric operator, `u·M⁻¹v = v·M⁻¹u`, as CG needs; and positive.
#[test]
fn the_cycle_is_symmetric_and_positive() {
    let a = lattice_laplacian(40, 2.6, |i, j| {
        0.1 + 10.0 * hash((i as u64).wrapping_mul(7919).wrapping_add(j as u64))
    });
    let a = a.view();
    let mut mg = Multigrid::default();
    mg.set_up(a).unwrap();
    assert!(mg.levels() >= 3, "{:?}", mg.sizes(a));
    let n = a.n();
    for seed in 0..4u64 {
        let u: Vec<f64> = (0..n)
            .map(|i| hash(seed * 100_003 + i as u64) - 0.5)
            .collect();
        let v: Vec<f64> = (0..n)
            .map(|i| hash(seed * 700_001 + i as u64) - 0.5)
            .collect();
        let (mut mu, mut mv) = (vec![0.0; n], vec![0.0; n]);
        let uu = mg.apply(a, &u, &mut mu);
        mg.apply(a, &v, &mut mv);
        let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
        let (uv, vu) = (dot(&u, &mv), dot(&v, &mu));
        let scale = dot(&u, &mu).abs().max(dot(&v, &mv).abs());
        assert!((uv - vu).abs() <= 1e-12 * scale, "{uv} vs {vu}");
        assert!(uu > 0.0);
    }
}

proptest! {
    /// On lattices with random couplings (weights spanning two decades, the 5-point and the
    /// SPH pattern), multigrid-preconditioned CG meets the residual it is asked for and
    /// agrees with IC(0)-preconditioned CG's solution, to the error the residuals allow.
    #[test]
    fn multigrid_solves_random_lattices(
        k in 11usize..40,
        sph in any::<bool>(),
        seed in 0u64..1_000_000,
    ) {
        let a = lattice_laplacian(k, if sph { 2.6 } else { 1.0 }, |i, j| {
            0.1 + 10.0 * hash(seed ^ (i as u64).wrapping_mul(104_729).wrapping_add(j as u64))
        });
        let a = a.view();
        let b: Vec<f64> = (0..a.n()).map(|i| hash(seed + i as u64) - 0.5).collect();
        let mut x = vec![0.0; a.n()];
        let it = Pcg::new(PcgPreconditioner::SmoothedAggregation)
            .solve(a, &b, &mut x, 1e-10, 500)
            .unwrap();
        prop_assert!(it < 500);
        prop_assert!(relative_residual(a, &b, &x) <= 1e-10 * (1.0 + 1e-6));
        let mut y = vec![0.0; a.n()];
        Pcg::new(PcgPreconditioner::IncompleteCholesky).solve(a, &b, &mut y, 1e-12, 5000).unwrap();
        // |x − y|/|y| ≤ κ (1e-10 + 1e-12); κ measured at the largest side, 39, with these
        // weights: 1.1e3 (5-point), 2.7e2 (SPH pattern). So 1e-6 is ten times the bound.
        let diff = x.iter().zip(&y).map(|(p, q)| (p - q).powi(2)).sum::<f64>().sqrt();
        let norm = y.iter().map(|q| q * q).sum::<f64>().sqrt();
        prop_assert!(diff <= 1e-6 * norm, "difference {}", diff / norm);
    }
}

/// A matrix without strong couplings (each 1% of the diagonal, below θ = 0.05) cannot be
/// aggregated: the hierarchy stays one level, too large to factor, and the preconditioner
/// falls back to a symmetric Gauss–Seidel sweep, which for so dominant a diagonal still
/// makes CG converge in a few iterations to the residual asked for.
#[test]
fn a_matrix_without_strong_couplings_keeps_one_level() {
    let n: usize = 1000;
    let (mut ptr, mut idx, mut val) = (vec![0], Vec::new(), Vec::new());
    for i in 0..n {
        for j in i.saturating_sub(1)..(i + 2).min(n) {
            idx.push(j);
            val.push(if i == j { 1.0 } else { -0.01 });
        }
        ptr.push(idx.len());
    }
    let a = SymmetricCsr {
        ptr: &ptr,
        idx: &idx,
        values: &val,
    };
    let mut mg = Multigrid::default();
    mg.set_up(a).unwrap();
    assert_eq!(mg.levels(), 1, "{:?}", mg.sizes(a));
    let it = iterations(a, PcgPreconditioner::SmoothedAggregation, 1e-10);
    assert!(it <= 5, "{it} iterations");
}
