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
//!   Its weights are larger at surfaces, and so is the body's highest frequency: the
//!   critical sub-step ([`ElasticBody::critical_step`](crate::ElasticBody::critical_step))
//!   comes out shorter than with the linear gradient. Its hourglass control
//!   (`QuadraticHourglass`) penalises the residual of the quadratic prediction, which
//!   bending does not make (the linear control penalises bending: with it this gradient
//!   came out stiff).
//!
//! With the quadratic gradient a clamp may also be its face
//! ([`ClampModel::Face`](crate::ClampModel::Face)): the particles in front of it fit over
//! fixed samples on the face, `F_a = Σ_b x_ab ⊗ g_ab + Σ_f (X_f − x_a) ⊗ g_af`.

use crate::Error;
use floe_kernel::{Kernel, Matrix, Vector};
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

/// The quadratic gradient's stress and hourglass forces, evaluated together.
///
/// Hourglass control: the residual of the quadratic prediction of each neighbour,
/// `ε_ab = G_a m(X_ab) − x_ab` with the fitted coefficients
/// `G_a = Σ_b x_ab ⊗ c_ab + Σ_f (X_f − x_a) ⊗ c_af` (`D × (D + D(D+1)/2)`; its linear part is
/// `h F_a`), is penalised by the energy `Ψ_HG = ½ κ Σ_a Σ_b w_ab |ε_ab|²`. `ε` vanishes for
/// every quadratic motion, bending included, where the linear control's `F_a X_ab − x_ab`
/// does not. Its exact gradient is, per pair, `R_a c_ab − R_b c_ba − κ w_ab (ε_ab − ε_ba)`
/// with `R_a = κ Σ_b w_ab ε_ab ⊗ m(X_ab)`, plus `R_a Σ_f c_af` through the clamp face, so
/// the system stays Hamiltonian.
///
/// The stress term `Σ_b (T_a g_ab − T_b g_ba)` (`T_a = V⁰_a P_a`, `g_ab = c_ab,1..D / h`) has
/// the same form, so both are one matrix per particle, `Z_a = [T_a / h, 0] + R_a`, and the
/// force is
/// `m_a a_a = Z_a s_a − Σ_b Z_b c_ba + κ Σ_b w_ab (ε_ba − ε_ab)`, `s_a = Σ_b c_ab + Σ_f c_af`
/// (a reference constant). The residuals `ε_ab` of [`evaluate`](Self::evaluate) are kept for
/// the force, which reads `ε_ba` at the reverse entry `b → a`.
#[derive(Debug, Clone, Default)]
pub(crate) struct QuadraticTerms<const D: usize> {
    /// `c_ab` per pair entry `a → b` (for a particle without a quadratic fit:
    /// `(h g_ab, 0)`, which makes its residual the linear one).
    c_ab: Vec<Basis>,
    /// `c_ba` per pair entry `a → b`: `b`'s coefficient of `a`.
    c_ba: Vec<Basis>,
    /// Per pair entry `a → b`: the index of the entry `b → a`.
    reverse: Vec<usize>,
    /// `s_a = Σ_b c_ab + Σ_f c_af` per particle.
    sum_c: Vec<Basis>,
    /// `ε_ab` per pair entry (zero where `a` is passive), from the last evaluation.
    eps: Vec<Vector<D>>,
    /// `Z_a` per particle, from the last evaluation.
    z: Vec<Columns<D>>,
}

/// What the force evaluation reads of the body ([`QuadraticTerms`] and the linear
/// gradient's stress pass).
pub(crate) struct BodyInput<'a, const D: usize> {
    pub(crate) offsets: &'a [usize],
    pub(crate) neighbours: &'a [u32],
    /// `w_ab` per pair entry.
    pub(crate) weight: &'a [f64],
    /// `X_ab` per pair entry.
    pub(crate) pair_x: &'a [Vector<D>],
    pub(crate) x: &'a [Vector<D>],
    pub(crate) v: &'a [Vector<D>],
    pub(crate) volume0: &'a [f64],
    /// Per particle: carries no stress.
    pub(crate) passive: &'a [bool],
    /// Per particle: `Σ_f X_f c_af` by basis column.
    pub(crate) face_xc: &'a [Columns<D>],
    /// Per particle: `Σ_f c_af` over its fixed (clamp-face) samples.
    pub(crate) face_c: &'a [Basis],
    pub(crate) h: f64,
    pub(crate) kappa: f64,
    /// Whether the stress needs the rate `Ḟ` (Kelvin–Voigt damping on).
    pub(crate) rate: bool,
}

/// The per-particle results of the stress pass ([`QuadraticTerms::evaluate`] or the linear
/// gradient's): the body's arrays.
pub(crate) struct StressOutput<'a, const D: usize> {
    /// `F_a`.
    pub(crate) defgrad: &'a mut [Matrix<D>],
    /// `P_a`.
    pub(crate) stress: &'a mut [Matrix<D>],
    /// `V_a = V⁰_a det F_a`.
    pub(crate) volume: &'a mut [f64],
    /// `T_a = V⁰_a P_a` (plus the linear gradient's hourglass term `κ (F_a B_a − C_a)`).
    pub(crate) pair_stress: &'a mut [Matrix<D>],
    /// The hourglass energy `½ κ Σ_b w_ab |ε_ab|²` (`ε_ab` the gradient's own residual).
    pub(crate) energy: &'a mut [f64],
}

/// A chunk of [`QuadraticTerms::evaluate`]'s work: its first particle, its slice of the
/// output, of `Z` and of the pair entries' `ε`.
type Task<'s, const D: usize> = (
    usize,
    StressOutput<'s, D>,
    &'s mut [Columns<D>],
    &'s mut [Vector<D>],
);

/// One particle's slots in [`StressOutput`] and in the terms' own arrays.
struct Slot<'s, const D: usize> {
    defgrad: &'s mut Matrix<D>,
    stress: &'s mut Matrix<D>,
    volume: &'s mut f64,
    pair_stress: &'s mut Matrix<D>,
    energy: &'s mut f64,
    z: &'s mut Columns<D>,
    /// `ε_ab` of the particle's pair entries.
    eps: &'s mut [Vector<D>],
}

impl<const D: usize> QuadraticTerms<D> {
    /// Clears the per-pair coefficients before the body refills them with
    /// [`push_pair`](Self::push_pair).
    pub(crate) fn clear_pairs(&mut self) {
        self.c_ab.clear();
        self.c_ba.clear();
    }

    /// Appends the pair entry `a → b` with coefficients `c_ab`, `c_ba`.
    pub(crate) fn push_pair(&mut self, c_ab: Basis, c_ba: Basis) {
        self.c_ab.push(c_ab);
        self.c_ba.push(c_ba);
    }

    /// After the last [`push_pair`](Self::push_pair): indexes the reverse of every pair entry
    /// of the (symmetric) CSR neighbour list and sums `s_a` with the face coefficients
    /// `face_c`.
    ///
    /// # Panics
    /// If the list is not symmetric; the body's reference lists always are.
    pub(crate) fn finish(&mut self, offsets: &[usize], neighbours: &[u32], face_c: &[Basis]) {
        self.reverse.clear();
        self.sum_c.clear();
        for a in 0..offsets.len() - 1 {
            let mut sum = face_c[a];
            for k in offsets[a]..offsets[a + 1] {
                let b = neighbours[k] as usize;
                let back = neighbours[offsets[b]..offsets[b + 1]]
                    .iter()
                    .position(|&c| c as usize == a)
                    .expect("reference neighbour lists are symmetric");
                self.reverse.push(offsets[b] + back);
                for (s, c) in sum.iter_mut().zip(&self.c_ab[k]) {
                    *s += c;
                }
            }
            self.sum_c.push(sum);
        }
    }

    /// Everything of particle `a` into `out`: `G_a` and `Ḟ_a` in one pass over its pairs,
    /// `F_a = G_a,1..D / h`, the stress `P_a` and `det F_a` from `stress`, then the residuals
    /// `ε_ab`, `Z_a` and the hourglass energy (all zero, `F_a = I`, if passive).
    fn particle<S>(
        c_ab: &[Basis],
        input: &BodyInput<'_, D>,
        stress: &S,
        a: usize,
        out: Slot<'_, D>,
    ) -> Option<Error>
    where
        S: Fn(usize, &Matrix<D>, &Matrix<D>) -> Result<(Matrix<D>, f64), Error>,
    {
        let z = out.z;
        *z = [Vector::zeros(); MAX_BASIS];
        if input.passive[a] {
            out.eps.fill(Vector::zeros());
            *out.defgrad = Matrix::identity();
            *out.stress = Matrix::zeros();
            *out.pair_stress = Matrix::zeros();
            *out.energy = 0.0;
            *out.volume = input.volume0[a];
            return None;
        }
        let nb = basis_len(D);
        let range = input.offsets[a]..input.offsets[a + 1];
        let (xa, va) = (input.x[a], input.v[a]);
        let mut g = [Vector::zeros(); MAX_BASIS];
        let mut g_dot = [Vector::zeros(); D];
        for (j, (g, (xc, c))) in g
            .iter_mut()
            .zip(input.face_xc[a].iter().zip(&input.face_c[a]))
            .take(nb)
            .enumerate()
        {
            *g = xc - xa * *c;
            if j < D {
                g_dot[j] = -va * *c;
            }
        }
        for k in range.clone() {
            let b = input.neighbours[k] as usize;
            let (dx, c) = (input.x[b] - xa, &c_ab[k]);
            for (g, c) in g.iter_mut().zip(c).take(nb) {
                *g += dx * *c;
            }
            if input.rate {
                let dv = input.v[b] - va;
                for (g, c) in g_dot.iter_mut().zip(c) {
                    *g += dv * *c;
                }
            }
        }
        let f = Matrix::<D>::from_fn(|i, j| g[j][i] / input.h);
        let f_dot = Matrix::<D>::from_fn(|i, j| g_dot[j][i] / input.h);
        let (p, det) = match stress(a, &f, &f_dot) {
            Ok(pd) => pd,
            Err(e) => return Some(e),
        };
        let t = p * input.volume0[a];
        let mut e = 0.0;
        if input.kappa > 0.0 {
            for (k, out) in range.zip(out.eps.iter_mut()) {
                let dx = input.x[input.neighbours[k] as usize] - xa;
                let m = basis(&input.pair_x[k], input.h);
                let eps = (0..nb).fold(-dx, |p, j| p + g[j] * m[j]);
                let w = input.weight[k];
                e += w * eps.norm_squared();
                for (z, m) in z.iter_mut().zip(&m).take(nb) {
                    *z += eps * (input.kappa * w * m);
                }
                *out = eps;
            }
        } else {
            out.eps.fill(Vector::zeros());
        }
        for (j, z) in z.iter_mut().enumerate().take(D) {
            *z += t.column(j) / input.h;
        }
        *out.defgrad = f;
        *out.stress = p;
        *out.pair_stress = t;
        *out.volume = input.volume0[a] * det;
        *out.energy = 0.5 * input.kappa * e;
        None
    }

    /// [`particle`](Self::particle) for every particle, in parallel (by chunks of `chunk`
    /// particles) when `parallel`; the first error met is returned.
    pub(crate) fn evaluate<S>(
        &mut self,
        input: &BodyInput<'_, D>,
        out: StressOutput<'_, D>,
        stress: S,
        chunk: usize,
        parallel: bool,
    ) -> Option<Error>
    where
        S: Fn(usize, &Matrix<D>, &Matrix<D>) -> Result<(Matrix<D>, f64), Error> + Sync,
    {
        let n = input.x.len();
        self.z.resize(n, [Vector::zeros(); MAX_BASIS]);
        self.eps.resize(input.neighbours.len(), Vector::zeros());
        // One task per chunk of particles, with the contiguous run of its pair entries.
        let mut rest = self.eps.as_mut_slice();
        let mut tasks = Vec::with_capacity(n.div_ceil(chunk));
        let chunks = out
            .defgrad
            .chunks_mut(chunk)
            .zip(out.stress.chunks_mut(chunk))
            .zip(out.volume.chunks_mut(chunk))
            .zip(out.pair_stress.chunks_mut(chunk))
            .zip(out.energy.chunks_mut(chunk))
            .zip(self.z.chunks_mut(chunk));
        for (c, (((((defgrad, stress), volume), pair_stress), energy), z)) in chunks.enumerate() {
            let start = c * chunk;
            let pairs = input.offsets[start + z.len()] - input.offsets[start];
            let (eps, tail) = rest.split_at_mut(pairs);
            rest = tail;
            let out = StressOutput {
                defgrad,
                stress,
                volume,
                pair_stress,
                energy,
            };
            tasks.push((start, out, z, eps));
        }
        let c_ab = &self.c_ab;
        let work = |(start, out, z, eps): Task<'_, D>| {
            let first = input.offsets[start];
            for (l, z) in z.iter_mut().enumerate() {
                let a = start + l;
                let pairs = input.offsets[a] - first..input.offsets[a + 1] - first;
                let slot = Slot {
                    defgrad: &mut out.defgrad[l],
                    stress: &mut out.stress[l],
                    volume: &mut out.volume[l],
                    pair_stress: &mut out.pair_stress[l],
                    energy: &mut out.energy[l],
                    z,
                    eps: &mut eps[pairs],
                };
                if let Some(err) = Self::particle(c_ab, input, &stress, a, slot) {
                    return Some(err);
                }
            }
            None
        };
        if parallel {
            tasks
                .into_par_iter()
                .map(work)
                .find_first(Option::is_some)
                .flatten()
        } else {
            tasks.into_iter().map(work).find(Option::is_some).flatten()
        }
    }

    /// The stress and hourglass force on `a`,
    /// `Z_a s_a − Σ_b Z_b c_ba + κ Σ_b w_ab (ε_ba − ε_ab)`, after
    /// [`evaluate`](Self::evaluate).
    #[inline]
    pub(crate) fn force(&self, input: &BodyInput<'_, D>, a: usize) -> Vector<D> {
        let nb = basis_len(D);
        let mut f = (0..nb).fold(Vector::zeros(), |p, j| p + self.z[a][j] * self.sum_c[a][j]);
        let mut hg = Vector::<D>::zeros();
        for k in input.offsets[a]..input.offsets[a + 1] {
            let b = input.neighbours[k] as usize;
            let (z_b, c_ba) = (&self.z[b], &self.c_ba[k]);
            f -= (0..nb).fold(Vector::zeros(), |p, j| p + z_b[j] * c_ba[j]);
            hg += (self.eps[self.reverse[k]] - self.eps[k]) * input.weight[k];
        }
        f + hg * input.kappa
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
