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
//!   largest `Σ_b |g_ab|` of the linear scheme to that of this one. Its hourglass control
//!   (`QuadraticHourglass`) penalises the residual of the quadratic prediction, which
//!   bending does not make (the linear control penalises bending: with it this gradient
//!   came out stiff).
//!
//! With the quadratic gradient a clamp may also be its face
//! ([`ClampModel::Face`](crate::ClampModel::Face)): the particles in front of it fit over
//! fixed samples on the face, `F_a = Σ_b x_ab ⊗ g_ab + Σ_f (X_f − x_a) ⊗ g_af`.

use floe_kernel::{Kernel, Vector};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// The longest quadratic basis (3-D: 3 linear and 6 quadratic monomials).
pub(crate) const MAX_BASIS: usize = 9;

/// Coefficients or basis values, the first `D + D(D+1)/2` entries used.
pub(crate) type Basis = [f64; MAX_BASIS];

/// Per particle: a `D × (D + D(D+1)/2)` matrix by basis column.
type Columns<const D: usize> = [Vector<D>; MAX_BASIS];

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

/// The number of entries of the quadratic basis in `D` dimensions.
const fn basis_len(d: usize) -> usize {
    d + d * (d + 1) / 2
}

/// The quadratic basis `m(X) = [X_i / h, X_i X_j / h² (i ≤ j)]`.
fn basis<const D: usize>(x: &Vector<D>, h: f64) -> Basis {
    let s = x / h;
    let mut m = [0.0; MAX_BASIS];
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
        let nb = basis_len(D);
        let mut moment = DMatrix::<f64>::zeros(nb, nb);
        for (x_b, v_b) in neighbours {
            let r = x_b - x_a;
            let m = DVector::from_column_slice(&basis(&r, h)[..nb]);
            moment += &m * m.transpose() * (v_b * kernel.w(r.norm()));
        }
        let eig = moment.clone().symmetric_eigen().eigenvalues;
        let (lo, hi) = (eig.min(), eig.max());
        if !(hi > 0.0 && lo >= QUADRATIC_MIN_RCOND * hi) {
            return None;
        }
        moment.try_inverse().map(|inverse| Self { inverse, h })
    }

    /// The fit's coefficients of the neighbour at `x_ab = X_b − X_a` with volume `v_b` and
    /// kernel value `w_ab`: `c_ab = M_a⁻¹ m(X_ab) V⁰_b W_ab`.
    pub(crate) fn coefficients<const D: usize>(
        &self,
        x_ab: &Vector<D>,
        v_b: f64,
        w_ab: f64,
    ) -> Basis {
        let nb = basis_len(D);
        let c = &self.inverse * DVector::from_column_slice(&basis(x_ab, self.h)[..nb]);
        let mut out = [0.0; MAX_BASIS];
        for (o, c) in out.iter_mut().zip(c.iter()) {
            *o = c * v_b * w_ab;
        }
        out
    }
}

/// The hourglass control of the quadratic gradient: the residual of the quadratic
/// prediction of each neighbour, `ε_ab = G_a m(X_ab) − x_ab` with the fitted coefficients
/// `G_a = Σ_b x_ab ⊗ c_ab` (`D × (D + D(D+1)/2)`; its linear part is `h F_a`), is penalised
/// by the energy `Ψ_HG = ½ κ Σ_a Σ_b w_ab |ε_ab|²`. `ε` vanishes for every quadratic motion,
/// bending included, where the linear control's `F_a X_ab − x_ab` does not. The force is
/// its exact gradient, per pair `R_a c_ab − R_b c_ba − κ w_ab (ε_ab − ε_ba)` with
/// `R_a = κ Σ_b w_ab ε_ab ⊗ m(X_ab)`, so the system stays Hamiltonian.
///
/// The basis values `m(X_ab)` are kept per pair entry (the reference does not move) and the
/// residuals `ε_ab` of [`evaluate`](Self::evaluate) are kept for the force, which reads
/// `ε_ba` at the reverse entry `b → a`.
#[derive(Debug, Clone, Default)]
pub(crate) struct QuadraticHourglass<const D: usize> {
    /// `c_ab` per pair entry `a → b` (for a particle without a quadratic fit:
    /// `(h g_ab, 0)`, which makes its residual the linear one).
    pub(crate) c_ab: Vec<Basis>,
    /// `c_ba` per pair entry `a → b`: `b`'s coefficient of `a`.
    pub(crate) c_ba: Vec<Basis>,
    /// `m(X_ab)` per pair entry.
    m_ab: Vec<Basis>,
    /// Per pair entry `a → b`: the index of the entry `b → a`.
    reverse: Vec<usize>,
    /// `ε_ab` per pair entry (zero where `a` is detached), from the last evaluation.
    eps: Vec<Vector<D>>,
    /// `G_a` per particle.
    g: Vec<Columns<D>>,
    /// `R_a` per particle.
    r: Vec<Columns<D>>,
}

/// What [`QuadraticHourglass`] reads of the body.
pub(crate) struct HourglassInput<'a, const D: usize> {
    pub(crate) offsets: &'a [usize],
    pub(crate) neighbours: &'a [u32],
    /// `w_ab` per pair entry.
    pub(crate) weight: &'a [f64],
    pub(crate) x: &'a [Vector<D>],
    pub(crate) detached: &'a [bool],
    /// Per particle: `Σ_f c_af` over its fixed (clamp-face) samples.
    pub(crate) face_c: &'a [Basis],
    /// Per particle: `Σ_f X_f c_af` by basis column.
    pub(crate) face_xc: &'a [Columns<D>],
    pub(crate) kappa: f64,
}

impl<const D: usize> QuadraticHourglass<D> {
    /// Clears the per-pair coefficients before the body refills them with
    /// [`push_pair`](Self::push_pair).
    pub(crate) fn clear_pairs(&mut self) {
        self.c_ab.clear();
        self.c_ba.clear();
        self.m_ab.clear();
    }

    /// Appends the pair entry `a → b` with reference separation `X_ab` and coefficients
    /// `c_ab`, `c_ba`; `h` is the kernel's.
    pub(crate) fn push_pair(&mut self, x_ab: &Vector<D>, h: f64, c_ab: Basis, c_ba: Basis) {
        self.m_ab.push(basis(x_ab, h));
        self.c_ab.push(c_ab);
        self.c_ba.push(c_ba);
    }

    /// Indexes the reverse of every pair entry of the (symmetric) CSR neighbour list.
    ///
    /// # Panics
    /// If the list is not symmetric; the body's reference lists always are.
    pub(crate) fn index_reverse(&mut self, offsets: &[usize], neighbours: &[u32]) {
        self.reverse.clear();
        for a in 0..offsets.len() - 1 {
            for &b in &neighbours[offsets[a]..offsets[a + 1]] {
                let b = b as usize;
                let back = neighbours[offsets[b]..offsets[b + 1]]
                    .iter()
                    .position(|&c| c as usize == a)
                    .expect("reference neighbour lists are symmetric");
                self.reverse.push(offsets[b] + back);
            }
        }
    }

    /// `G_a`, `R_a` and the energy `½ κ Σ_b w_ab |ε_ab|²` of particle `a` (all zero if
    /// detached), its residuals `ε_ab` into `eps` (its pair entries).
    fn particle(
        c_ab: &[Basis],
        m_ab: &[Basis],
        input: &HourglassInput<'_, D>,
        a: usize,
        eps: &mut [Vector<D>],
    ) -> (Columns<D>, Columns<D>, f64) {
        let (mut g, mut r, mut e) = (
            [Vector::zeros(); MAX_BASIS],
            [Vector::zeros(); MAX_BASIS],
            0.0,
        );
        if input.detached[a] {
            eps.fill(Vector::zeros());
            return (g, r, e);
        }
        let nb = basis_len(D);
        let range = input.offsets[a]..input.offsets[a + 1];
        for ((g, xc), c) in g
            .iter_mut()
            .zip(&input.face_xc[a])
            .zip(&input.face_c[a])
            .take(nb)
        {
            *g = xc - input.x[a] * *c;
        }
        for k in range.clone() {
            let dx = input.x[input.neighbours[k] as usize] - input.x[a];
            for (g, c) in g.iter_mut().zip(&c_ab[k]).take(nb) {
                *g += dx * *c;
            }
        }
        for (k, out) in range.zip(eps) {
            let dx = input.x[input.neighbours[k] as usize] - input.x[a];
            let m = &m_ab[k];
            let eps = (0..nb).fold(-dx, |p, j| p + g[j] * m[j]);
            let w = input.weight[k];
            e += w * eps.norm_squared();
            for (r, m) in r.iter_mut().zip(m).take(nb) {
                *r += eps * (input.kappa * w * m);
            }
            *out = eps;
        }
        (g, r, 0.5 * input.kappa * e)
    }

    /// `G_a`, `R_a`, `ε_ab` of every particle and its hourglass energy into `energy`; in
    /// parallel (by chunks of `chunk` particles) when `parallel`.
    pub(crate) fn evaluate(
        &mut self,
        input: &HourglassInput<'_, D>,
        energy: &mut [f64],
        chunk: usize,
        parallel: bool,
    ) {
        let n = input.x.len();
        let zero = [Vector::zeros(); MAX_BASIS];
        self.g.resize(n, zero);
        self.r.resize(n, zero);
        self.eps.resize(input.neighbours.len(), Vector::zeros());
        // One task per chunk of particles, with the contiguous run of its pair entries.
        let mut rest = self.eps.as_mut_slice();
        let mut tasks = Vec::with_capacity(n.div_ceil(chunk));
        for (c, ((g, r), e)) in self
            .g
            .chunks_mut(chunk)
            .zip(self.r.chunks_mut(chunk))
            .zip(energy.chunks_mut(chunk))
            .enumerate()
        {
            let start = c * chunk;
            let pairs = input.offsets[start + g.len()] - input.offsets[start];
            let (eps, tail) = rest.split_at_mut(pairs);
            rest = tail;
            tasks.push((start, g, r, e, eps));
        }
        let (c_ab, m_ab) = (&self.c_ab, &self.m_ab);
        let work = |(start, g, r, e, eps): (
            usize,
            &mut [Columns<D>],
            &mut [Columns<D>],
            &mut [f64],
            &mut [Vector<D>],
        )| {
            let first = input.offsets[start];
            for (a, ((g, r), e)) in (start..).zip(g.iter_mut().zip(r).zip(e)) {
                let pairs = input.offsets[a] - first..input.offsets[a + 1] - first;
                (*g, *r, *e) = Self::particle(c_ab, m_ab, input, a, &mut eps[pairs]);
            }
        };
        if parallel {
            tasks.into_par_iter().for_each(work);
        } else {
            tasks.into_iter().for_each(work);
        }
    }

    /// The hourglass force on `a` through its fixed samples, `R_a Σ_f c_af`, after
    /// [`evaluate`](Self::evaluate).
    pub(crate) fn face_force(&self, input: &HourglassInput<'_, D>, a: usize) -> Vector<D> {
        (0..basis_len(D)).fold(Vector::zeros(), |p, j| {
            p + self.r[a][j] * input.face_c[a][j]
        })
    }

    /// The hourglass force on `a` from its pair entry `k` (to `b`),
    /// `R_a c_ab − κ w_ab ε_ab − R_b c_ba + κ w_ab ε_ba` (a detached particle's terms are
    /// zero), after [`evaluate`](Self::evaluate).
    pub(crate) fn pair_force(
        &self,
        input: &HourglassInput<'_, D>,
        a: usize,
        k: usize,
    ) -> Vector<D> {
        let b = input.neighbours[k] as usize;
        let nb = basis_len(D);
        let w = input.weight[k];
        let mut f = Vector::<D>::zeros();
        if !input.detached[a] {
            f += (0..nb).fold(Vector::zeros(), |p, j| p + self.r[a][j] * self.c_ab[k][j]);
            f -= self.eps[k] * (input.kappa * w);
        }
        if !input.detached[b] {
            f -= (0..nb).fold(Vector::zeros(), |p, j| p + self.r[b][j] * self.c_ba[k][j]);
            f += self.eps[self.reverse[k]] * (input.kappa * w);
        }
        f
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
                let c = fit.coefficients(&r, *v_b, kernel.w(r.norm()));
                let g = nalgebra::Vector2::new(c[0], c[1]) / kernel.h();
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
