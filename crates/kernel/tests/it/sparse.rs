//! The preconditioned conjugate gradient (`floe_kernel::sparse`) against dense Cholesky.

use floe_kernel::sparse::{Pcg, PcgPreconditioner, SymmetricCsr};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// Compressed rows (both triangles) of a dense symmetric matrix, skipping zeros off the
/// diagonal.
fn compress(a: &DMatrix<f64>) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let (mut ptr, mut idx, mut val) = (vec![0], Vec::new(), Vec::new());
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            if i == j || a[(i, j)] != 0.0 {
                idx.push(j);
                val.push(a[(i, j)]);
            }
        }
        ptr.push(idx.len());
    }
    (ptr, idx, val)
}

/// A graph Laplacian on random edges plus a positive diagonal: symmetric, weakly diagonally
/// dominant with some rows strictly so, hence positive definite — the structure of the PPE
/// (`Σ_j c_ij (P_i − P_j)` with Dirichlet neighbours adding to the diagonal).
fn laplacian(n: usize, edges: &[(usize, usize, f64)], ground: &[f64]) -> DMatrix<f64> {
    let mut a = DMatrix::<f64>::zeros(n, n);
    for &(i, j, c) in edges {
        let (i, j) = (i % n, j % n);
        if i != j {
            a[(i, j)] -= c;
            a[(j, i)] -= c;
            a[(i, i)] += c;
            a[(j, j)] += c;
        }
    }
    for (i, g) in ground.iter().enumerate().take(n) {
        a[(i, i)] += g;
    }
    a
}

proptest! {
    /// Every preconditioner converges to the dense Cholesky solution, from a random start,
    /// to the requested residual; the solution then matches within the condition number's
    /// bound on the error (checked at 1e-6 relative with a residual of 1e-10).
    #[test]
    fn pcg_matches_dense_cholesky(
        n in 2usize..40,
        edges in prop::collection::vec((0usize..40, 0usize..40, 0.1f64..10.0), 1..200),
        ground in prop::collection::vec(0.05f64..2.0, 40),
        b in prop::collection::vec(-1.0f64..1.0, 40),
        x0 in prop::collection::vec(-1.0f64..1.0, 40),
        which in 0usize..3,
    ) {
        let a = laplacian(n, &edges, &ground);
        let b = &b[..n];
        let exact = a.clone().cholesky().expect("SPD").solve(&DVector::from_column_slice(b));
        let (ptr, idx, val) = compress(&a);
        let csr = SymmetricCsr { ptr: &ptr, idx: &idx, values: &val };
        let mut x = x0[..n].to_vec();
        let pc = [
            PcgPreconditioner::Jacobi,
            PcgPreconditioner::IncompleteCholesky,
            PcgPreconditioner::SmoothedAggregation,
        ][which];
        let mut pcg = Pcg::new(pc);
        let it = pcg.solve(csr, b, &mut x, 1e-10, 10 * n).unwrap();
        prop_assert!(it < 10 * n, "did not converge");
        let ax = &a * DVector::from_column_slice(&x);
        let residual = (DVector::from_column_slice(b) - ax).norm() / DVector::from_column_slice(b).norm();
        prop_assert!(residual <= 1e-9, "residual {residual}");
        let cond = {
            let e = a.clone().symmetric_eigenvalues();
            e.max() / e.min()
        };
        let err = (DVector::from_column_slice(&x) - &exact).norm() / exact.norm();
        prop_assert!(err <= 1e-9 * cond.max(1.0), "error {err}, condition {cond}");
    }
}

/// IC(0) breaks down on a positive-definite matrix whose pivots go negative on the zero-fill
/// pattern; the shifted factor still preconditions a converging CG.
#[test]
fn a_broken_down_factor_is_shifted() {
    // SPD (eigenvalues > 0) but IC(0) fails: the classic example of Kershaw's kind, a 4×4 with
    // strong couplings dropped by the zero fill (entries (1,3) and (2,4) zero).
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            3.0, -2.0, 0.0, 2.0, //
            -2.0, 3.0, -2.0, 0.0, //
            0.0, -2.0, 3.0, -2.0, //
            2.0, 0.0, -2.0, 3.0,
        ],
    );
    let eig = a.clone().symmetric_eigenvalues();
    assert!(eig.min() > 0.0, "the example must be SPD: {eig}");
    let (ptr, idx, val) = compress(&a);
    let csr = SymmetricCsr {
        ptr: &ptr,
        idx: &idx,
        values: &val,
    };
    let b = [1.0, 2.0, 3.0, 4.0];
    let mut x = [0.0; 4];
    let mut pcg = Pcg::new(PcgPreconditioner::IncompleteCholesky);
    pcg.solve(csr, &b, &mut x, 1e-12, 40).unwrap();
    assert!(pcg.shift() > 0.0, "IC(0) should have broken down");
    let exact = a.cholesky().unwrap().solve(&DVector::from_column_slice(&b));
    assert!((DVector::from_column_slice(&x) - exact).norm() < 1e-10);
}

/// Malformed input is an error, not a panic.
#[test]
fn malformed_systems_are_errors() {
    let fails = |ptr: &[usize], idx: &[usize], values: &[f64], b: &[f64], n_x: usize| {
        let csr = SymmetricCsr { ptr, idx, values };
        [
            PcgPreconditioner::Jacobi,
            PcgPreconditioner::IncompleteCholesky,
            PcgPreconditioner::SmoothedAggregation,
        ]
        .into_iter()
        .all(|pc| {
            let mut x = vec![0.0; n_x];
            Pcg::new(pc).solve(csr, b, &mut x, 1e-8, 10).is_err()
        })
    };
    // Columns 1, 0 in row 0: not ascending.
    assert!(fails(
        &[0, 2, 3],
        &[1, 0, 1],
        &[1.0, 2.0, 3.0],
        &[1.0, 1.0],
        2
    ));
    // A negative diagonal.
    assert!(fails(&[0, 1, 2], &[0, 1], &[1.0, -1.0], &[1.0, 1.0], 2));
    // Sizes that disagree.
    assert!(fails(&[0, 1], &[0], &[1.0], &[1.0, 1.0], 1));
    // Row pointers past the entries.
    assert!(fails(&[0, 3], &[0], &[1.0], &[1.0], 1));
}
