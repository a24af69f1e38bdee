//! The reference gradient `g_ab` of the elastic body: the first-order corrected kernel
//! gradient, or a quadratically consistent moving-least-squares (MLS) gradient.
//!
//! Both give the deformation gradient as `F_a = Σ_b (x_b − x_a) ⊗ g_ab` (`PHYSICS.md` §4,
//! eq. 8), and the body's momentum equation and hourglass energy take any `g_ab`; only the
//! consistency differs:
//! - **linear**: `g_ab = V⁰_b L_a ∇⁰_a W_ab` (Bonet & Lok 1999), `F` exact for linear
//!   displacement fields. Where the support is one-sided (the surfaces of a plate) the strain
//!   of a bending field (a quadratic displacement) comes out at the support's centroid rather
//!   than at the particle: an `O(Δx/H)` error in the surface fibre's strain, which makes a
//!   thin plate soft (issue 6's dry clamped plate, `docs/validation/README.md`);
//! - **quadratic**: fit `x_b − x_a ≈ c · m(X_ab)` over the neighbours by weighted least
//!   squares, with the basis `m(X) = [X_i / h, X_i X_j / h² (i ≤ j)]` (`D + D(D+1)/2`
//!   entries) and the weights `V⁰_b W_ab`; the gradient is the linear part of the fit:
//!   `g_ab = (M_a⁻¹ m(X_ab))_{1..D} V⁰_b W_ab / h`, `M_a = Σ_b V⁰_b W_ab m(X_ab) m(X_ab)ᵀ`.
//!   `F` is then exact for any quadratic displacement field, surfaces and corners included.
//!   Its weights are larger at surfaces, so the body scales its sub-step by the ratio of the
//!   largest `Σ_b |g_ab|` of the linear scheme to that of this one.

use floe_kernel::{Kernel, Vector};
use nalgebra::{DMatrix, DVector};

/// The consistency of an [`ElasticBody`](crate::ElasticBody)'s reference gradient; see the
/// [module documentation](self).
///
/// Pure bending, `u = (−κ X Y, κ X²/2)`, is quadratic: with the quadratic gradient every
/// particle reads `F = [[1 − κY, −κX], [κX, 1]]`, those on the surfaces too.
/// ```
/// use floe_elastic::{ElasticBody, ElasticParams, GradientOrder, Material, SaintVenantKirchhoff};
/// use floe_kernel::{CubicSpline, Vector, lattice};
///
/// let dx = 0.01;
/// let points = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.1, 0.03), dx).unwrap();
/// let model = SaintVenantKirchhoff::new(Material::new(1e8, 0.3, 917.0).unwrap()).unwrap();
/// let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
/// let params = ElasticParams { gradient: GradientOrder::Quadratic, ..ElasticParams::default() };
/// let mut body = ElasticBody::from_lattice(points, dx, model, kernel, params).unwrap();
/// let kappa = 0.5;
/// let reference = body.reference_positions().to_vec();
/// for (x, x0) in body.positions_mut().iter_mut().zip(&reference) {
///     *x = x0 + Vector::<2>::new(-kappa * x0[0] * x0[1], 0.5 * kappa * x0[0] * x0[0]);
/// }
/// body.update_stress().unwrap();
/// for (f, x0) in body.deformation_gradients().iter().zip(&reference) {
///     assert!((f[(0, 0)] - (1.0 - kappa * x0[1])).abs() < 1e-12);
///     assert!((f[(0, 1)] + kappa * x0[0]).abs() < 1e-12);
///     assert!((f[(1, 0)] - kappa * x0[0]).abs() < 1e-12);
///     assert!((f[(1, 1)] - 1.0).abs() < 1e-12);
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GradientOrder {
    /// `g_ab = V⁰_b L_a ∇⁰_a W_ab`: `F` exact for linear displacement fields.
    #[default]
    Linear,
    /// The linear part of a quadratic MLS fit: `F` exact for quadratic displacement fields.
    /// A particle whose quadratic moment matrix is singular (reciprocal condition number
    /// below [`QUADRATIC_MIN_RCOND`]) keeps the linear gradient.
    Quadratic,
}

/// The smallest reciprocal condition number `λ_min / λ_max` of the quadratic moment matrix
/// `M_a` for which [`GradientOrder::Quadratic`] is used at a particle; below it (too few or
/// collinear neighbours) the particle keeps the linear gradient. In the bulk of a 2-D
/// square lattice with the cubic spline at `h = 1.3 Δx` the ratio is 0.25, at a corner of a
/// block 0.017 (the unit test's block, measured).
pub const QUADRATIC_MIN_RCOND: f64 = 1e-6;

/// The quadratic basis `m(X) = [X_i / h, X_i X_j / h² (i ≤ j)]`.
fn basis<const D: usize>(x: &Vector<D>, h: f64) -> DVector<f64> {
    let s = x / h;
    let mut m = DVector::zeros(D + D * (D + 1) / 2);
    let mut k = D;
    for i in 0..D {
        m[i] = s[i];
        for j in i..D {
            m[k] = s[i] * s[j];
            k += 1;
        }
    }
    m
}

/// The quadratic MLS fit of one particle `a`: `M_a⁻¹` and the kernel's `h`.
pub(crate) struct QuadraticFit {
    inverse: DMatrix<f64>,
    h: f64,
}

impl QuadraticFit {
    /// The fit of the particle at `x_a` with neighbours `(X_b, V⁰_b)`, or `None` where its
    /// moment matrix is too ill-conditioned (see [`QUADRATIC_MIN_RCOND`]).
    pub(crate) fn new<K: Kernel<D>, const D: usize>(
        kernel: &K,
        x_a: &Vector<D>,
        neighbours: impl Iterator<Item = (Vector<D>, f64)>,
    ) -> Option<Self> {
        let h = kernel.h();
        let nb = D + D * (D + 1) / 2;
        let mut moment = DMatrix::<f64>::zeros(nb, nb);
        for (x_b, v_b) in neighbours {
            let r = x_b - x_a;
            let m = basis(&r, h);
            moment += &m * m.transpose() * (v_b * kernel.w(r.norm()));
        }
        let eig = moment.clone().symmetric_eigen().eigenvalues;
        let (lo, hi) = (eig.min(), eig.max());
        if !(hi > 0.0 && lo >= QUADRATIC_MIN_RCOND * hi) {
            return None;
        }
        moment.try_inverse().map(|inverse| Self { inverse, h })
    }

    /// `g_ab = (M_a⁻¹ m(X_ab))_{1..D} V⁰_b W_ab / h` for the neighbour at `x_ab = X_b − X_a`
    /// with volume `v_b` and kernel value `w_ab`.
    pub(crate) fn gradient<const D: usize>(
        &self,
        x_ab: &Vector<D>,
        v_b: f64,
        w_ab: f64,
    ) -> Vector<D> {
        let c = &self.inverse * basis(x_ab, self.h);
        Vector::<D>::from_fn(|i, _| c[i]) * (v_b * w_ab / self.h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use floe_kernel::{CubicSpline, lattice};

    /// `Σ_b g_ab ⊗ X_ab = I` and `Σ_b g_ab X_ab,i X_ab,j = 0` at every particle of a small
    /// block, corners included: the fit reproduces the linear and the quadratic monomials.
    #[test]
    fn quadratic_gradient_reproduces_linear_and_quadratic_monomials() {
        let dx = 0.01;
        let points =
            lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.06, 0.04), dx).unwrap();
        let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
        let radius = kernel.support_radius();
        let v = dx * dx;
        for x_a in &points {
            let near: Vec<_> = points
                .iter()
                .filter(|x| (*x - x_a).norm() < radius)
                .map(|x| (*x, v))
                .collect();
            let fit = QuadraticFit::new(&kernel, x_a, near.iter().copied()).unwrap();
            let mut linear = nalgebra::Matrix2::<f64>::zeros();
            let mut quadratic = [nalgebra::Vector2::<f64>::zeros(); 3];
            for (x_b, v_b) in &near {
                let r = x_b - x_a;
                let g = fit.gradient(&r, *v_b, kernel.w(r.norm()));
                linear += r * g.transpose();
                for (q, m) in quadratic
                    .iter_mut()
                    .zip([r[0] * r[0], r[0] * r[1], r[1] * r[1]])
                {
                    *q += g * m;
                }
            }
            assert!(
                (linear - nalgebra::Matrix2::identity()).amax() < 1e-10,
                "{linear}"
            );
            for q in quadratic {
                assert!(q.norm() < 1e-10 * dx, "Σ_b g_ab X_i X_j = {q} at {x_a}");
            }
        }
    }
}
