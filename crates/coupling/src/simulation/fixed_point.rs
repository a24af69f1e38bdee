//! The interface fixed point of the strong coupling: how each coupling iteration turns the
//! structures' response into the next boundary velocities ([`InterfaceUpdate`]).

use floe_kernel::Vector;

/// How a coupling iteration updates the interface velocity `v_b` from the structures'
/// response `ṽ = H(v_b)` (the structures' end-of-step velocities under the forces of a fluid
/// step that saw `v_b`), with the residual `r = ṽ − v_b`
/// ([`CouplingIterations`](super::CouplingIterations)). Both start a step with
/// `v_b⁽¹⁾ = v_b⁽⁰⁾ + ω₀ r₀`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InterfaceUpdate {
    /// Aitken's dynamic relaxation (Küttler & Wall 2008): `v_b ← v_b + ω_k r_k` with
    /// `ω_k = −ω_{k−1} r_{k−1}·(r_k − r_{k−1}) / |r_k − r_{k−1}|²`, kept in `(0, 1]`. One
    /// scalar fitted to the residual's dominant mode.
    #[default]
    Aitken,
    /// The interface quasi-Newton method with a least-squares model of the inverse Jacobian
    /// (IQN-ILS; Degroote, Bathe & Vierendeels 2009): with the differences
    /// `V = [r_{i+1} − r_i]` and `W = [ṽ_{i+1} − ṽ_i]` of the step's earlier iterations,
    /// `c = argmin |V c + r_k|₂` and `v_b ← ṽ_k + W c`. It solves for every mode the earlier
    /// iterations explored at once and takes the plain fixed-point step `ṽ` in the rest;
    /// columns that are (to 1e-8 of their length) combinations of newer ones are left out.
    QuasiNewton,
}

/// Which velocity of the structures the coupling iterations match to the boundary velocity
/// `v_b` the fluid step saw ([`CouplingIterations`](super::CouplingIterations)): the
/// response `ṽ` of the fixed point `v_b = ṽ(v_b)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InterfaceVelocity {
    /// The velocity at the step's end, `ṽ = vⁿ⁺¹`.
    #[default]
    EndOfStep,
    /// The mean over the step, `ṽ = (xⁿ⁺¹ − xⁿ)/Δt`: the boundary then moves, over the
    /// fluid's step, by what the structure's sub-steps moved it. A stiff structure whose
    /// fastest modes the fluid's step does not resolve has an end-of-step velocity that
    /// swings with them, and no fixed point is found; their mean over the step is smooth.
    StepMean,
}

/// What a step whose coupling iterations end at
/// [`max_iterations`](super::CouplingIterations::max_iterations) with the residual above the
/// tolerance does ([`CouplingIterations::on_unconverged`](super::CouplingIterations)).
///
/// Halving the step is not offered: the Dirichlet–Neumann iteration's contraction under an
/// incompressible fluid's added mass does not depend on `Δt` (Causin, Gerbeau & Nobile 2005),
/// so a smaller step converges no better; more iterations, a smaller `ω₀`, the quasi-Newton
/// update or the step-mean velocity do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Unconverged {
    /// Take the step as the last iteration left it; its
    /// [`StepReport::coupling_converged`](super::StepReport::coupling_converged) is `false`.
    #[default]
    Accept,
    /// Fail with [`Error::CouplingNotConverged`](crate::Error::CouplingNotConverged); the
    /// simulation keeps the state before the step.
    Fail,
}

impl std::str::FromStr for InterfaceVelocity {
    type Err = String;

    /// `end` or `mean`.
    ///
    /// ```
    /// use floe_coupling::InterfaceVelocity;
    /// assert_eq!("mean".parse(), Ok(InterfaceVelocity::StepMean));
    /// assert_eq!("end".parse(), Ok(InterfaceVelocity::EndOfStep));
    /// assert!("start".parse::<InterfaceVelocity>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "end" => Ok(Self::EndOfStep),
            "mean" => Ok(Self::StepMean),
            _ => Err(format!("'{s}' is not an interface velocity (end or mean)")),
        }
    }
}

impl std::str::FromStr for InterfaceUpdate {
    type Err = String;

    /// `aitken` or `quasi-newton`.
    ///
    /// ```
    /// use floe_coupling::InterfaceUpdate;
    /// assert_eq!("quasi-newton".parse(), Ok(InterfaceUpdate::QuasiNewton));
    /// assert_eq!("aitken".parse(), Ok(InterfaceUpdate::Aitken));
    /// assert!("newton".parse::<InterfaceUpdate>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "aitken" => Ok(Self::Aitken),
            "quasi-newton" => Ok(Self::QuasiNewton),
            _ => Err(format!(
                "'{s}' is not an interface update (aitken or quasi-newton)"
            )),
        }
    }
}

/// Relative length below which a difference column adds nothing to the least-squares model
/// (after its projection on the newer ones).
const DEPENDENT: f64 = 1e-8;

/// One step's iteration history and its update rule: [`next`](Self::next) takes the guess
/// `x = v_b⁽ᵏ⁾` and the response `y = ṽ⁽ᵏ⁾` of iteration `k` (a velocity per solid
/// particle, in a fixed order) and returns `v_b⁽ᵏ⁺¹⁾`. Dot products sum per particle.
#[derive(Debug, Clone)]
pub(super) struct FixedPoint<const D: usize> {
    update: InterfaceUpdate,
    initial_relaxation: f64,
    /// The last iteration's residual and response, and Aitken's `ω` then.
    last: Option<(Field<D>, Field<D>, f64)>,
    /// The quasi-Newton differences `(r_{i+1} − r_i, ṽ_{i+1} − ṽ_i)`, oldest first.
    columns: Vec<(Field<D>, Field<D>)>,
}

/// A velocity per solid particle.
type Field<const D: usize> = Vec<Vector<D>>;

impl<const D: usize> FixedPoint<D> {
    /// A step's fixed point with no iteration yet.
    pub(super) fn new(update: InterfaceUpdate, initial_relaxation: f64) -> Self {
        Self {
            update,
            initial_relaxation,
            last: None,
            columns: Vec::new(),
        }
    }

    /// The next guess `v_b⁽ᵏ⁺¹⁾` from the guess `x` and the response `y` of this iteration.
    pub(super) fn next(&mut self, x: &[Vector<D>], y: &[Vector<D>]) -> Field<D> {
        let r = difference(y, x);
        let (next, omega) = match (self.update, self.last.take()) {
            (_, None) => (
                relaxed(x, &r, self.initial_relaxation),
                self.initial_relaxation,
            ),
            (InterfaceUpdate::Aitken, Some((r_last, _, omega_last))) => {
                let omega = aitken(&r, &r_last, omega_last).unwrap_or(self.initial_relaxation);
                (relaxed(x, &r, omega), omega)
            }
            (InterfaceUpdate::QuasiNewton, Some((r_last, y_last, omega))) => {
                self.columns
                    .push((difference(&r, &r_last), difference(y, &y_last)));
                (self.quasi_newton(y, &r), omega)
            }
        };
        self.last = Some((r, y.to_vec(), omega));
        next
    }

    /// `y + W c` with `c = argmin |V c + r|₂`, by modified Gram–Schmidt (twice) over the
    /// columns of `V`, newest first, leaving out dependent ones.
    fn quasi_newton(&self, y: &[Vector<D>], r: &[Vector<D>]) -> Field<D> {
        // Q's columns, R's columns (over the kept columns), and which columns were kept.
        let mut q: Vec<Field<D>> = Vec::new();
        let mut rr: Vec<Vec<f64>> = Vec::new();
        let mut kept: Vec<usize> = Vec::new();
        for (j, (v, _)) in self.columns.iter().enumerate().rev() {
            let length = norm(v);
            if length == 0.0 || !length.is_finite() {
                continue;
            }
            let mut u = v.clone();
            let mut coefficients = vec![0.0; q.len()];
            for _ in 0..2 {
                for (qi, c) in q.iter().zip(&mut coefficients) {
                    let p = dot(qi, &u);
                    *c += p;
                    u.iter_mut().zip(qi).for_each(|(u, q)| *u -= q * p);
                }
            }
            let rest = norm(&u);
            if rest <= DEPENDENT * length {
                continue;
            }
            u.iter_mut().for_each(|u| *u /= rest);
            coefficients.push(rest);
            q.push(u);
            rr.push(coefficients);
            kept.push(j);
        }
        // R c = Qᵀ (−r), back substitution (R's column k holds its rows 0..=k).
        let mut c: Vec<f64> = q.iter().map(|qi| -dot(qi, r)).collect();
        for k in (0..c.len()).rev() {
            c[k] /= rr[k][k];
            for i in 0..k {
                c[i] -= rr[k][i] * c[k];
            }
        }
        let mut next = y.to_vec();
        for (&j, ck) in kept.iter().zip(&c) {
            next.iter_mut()
                .zip(&self.columns[j].1)
                .for_each(|(n, w)| *n += w * *ck);
        }
        next
    }
}

/// `x + ω r`.
fn relaxed<const D: usize>(x: &[Vector<D>], r: &[Vector<D>], omega: f64) -> Field<D> {
    x.iter().zip(r).map(|(x, r)| x + r * omega).collect()
}

/// Aitken's `ω_k = −ω_{k−1} r_{k−1}·(r_k − r_{k−1}) / |r_k − r_{k−1}|²`, capped at 1;
/// `None` where it is not positive and finite.
fn aitken<const D: usize>(r: &[Vector<D>], r_last: &[Vector<D>], omega_last: f64) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for (rk, rp) in r.iter().zip(r_last) {
        let d = rk - rp;
        num += rp.dot(&d);
        den += d.norm_squared();
    }
    let w = -omega_last * num / den;
    (w.is_finite() && w > 0.0).then(|| w.min(1.0))
}

/// `a − b` per particle.
fn difference<const D: usize>(a: &[Vector<D>], b: &[Vector<D>]) -> Field<D> {
    a.iter().zip(b).map(|(a, b)| a - b).collect()
}

/// `Σ_a a_a · b_a`.
fn dot<const D: usize>(a: &[Vector<D>], b: &[Vector<D>]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a.dot(b)).sum()
}

/// `√(Σ_a |a_a|²)`.
fn norm<const D: usize>(a: &[Vector<D>]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The affine map `H(x) = A x + b` over three particles in 1-D.
    fn affine(a: &[[f64; 3]; 3], b: [f64; 3]) -> impl Fn(&[Vector<1>]) -> Field<1> {
        move |x| {
            (0..3)
                .map(|i| Vector::<1>::new((0..3).map(|j| a[i][j] * x[j][0]).sum::<f64>() + b[i]))
                .collect()
        }
    }

    /// The fixed point `x = H(x)` of an affine map, iterated from `x = 0` with the given
    /// update: the iterations until `|H(x) − x| ≤ 1e-10 |b|` (at most 200).
    fn iterations(update: InterfaceUpdate, a: &[[f64; 3]; 3], b: [f64; 3]) -> usize {
        let h = affine(a, b);
        let size = b.iter().map(|b| b * b).sum::<f64>().sqrt();
        let mut fp = FixedPoint::new(update, 0.5);
        let mut x = vec![Vector::<1>::zeros(); 3];
        for k in 1..=200 {
            let y = h(&x);
            if norm(&difference(&y, &x)) <= 1e-10 * size {
                return k;
            }
            x = fp.next(&x, &y);
        }
        200
    }

    /// An added-mass-like map: the plain iteration diverges (eigenvalues −3, −1.5, 0.5), one
    /// relaxation cannot suit all three modes, and the quasi-Newton model of three columns
    /// is exact, so it converges within the dimension plus the relaxed first step and one
    /// more (exact arithmetic: 5 iterations; Gram–Schmidt at round-off may need one more).
    #[test]
    fn quasi_newton_solves_an_affine_map_in_its_dimension() {
        let a = [[-3.0, 0.0, 0.0], [0.0, -1.5, 0.0], [0.0, 0.0, 0.5]];
        let b = [1.0, 2.0, -1.0];
        let qn = iterations(InterfaceUpdate::QuasiNewton, &a, b);
        let aitken = iterations(InterfaceUpdate::Aitken, &a, b);
        assert!(qn <= 6, "quasi-Newton took {qn} iterations");
        assert!(aitken > qn, "Aitken {aitken} against quasi-Newton {qn}");
    }

    /// With a non-symmetric map the quasi-Newton update lands on the fixed point, checked
    /// against the direct solution of `(I − A) x = b`.
    #[test]
    fn quasi_newton_lands_on_the_fixed_point() {
        let a = [[-2.0, 1.0, 0.5], [0.3, -1.0, 0.2], [0.0, 0.7, 0.4]];
        let b = [0.5, -1.0, 2.0];
        let h = affine(&a, b);
        let mut fp = FixedPoint::new(InterfaceUpdate::QuasiNewton, 0.5);
        let mut x = vec![Vector::<1>::zeros(); 3];
        for _ in 0..8 {
            let y = h(&x);
            x = fp.next(&x, &y);
        }
        let m = nalgebra::Matrix3::from_fn(|i, j| f64::from(u8::from(i == j)) - a[i][j]);
        let exact = m.lu().solve(&nalgebra::Vector3::from(b)).expect("regular");
        for i in 0..3 {
            approx::assert_relative_eq!(x[i][0], exact[i], max_relative = 1e-9);
        }
    }

    /// Aitken's relaxation reproduces its formula and keeps ω in (0, 1].
    #[test]
    fn aitken_relaxation_follows_its_formula() {
        let v = |a: f64| vec![Vector::<2>::new(a, 0.0)];
        let r_last = v(1.0);
        // −ω r_{k−1}·(r_k − r_{k−1}) / |r_k − r_{k−1}|² = −0.5 · (−1.5) / 2.25 = 1/3.
        approx::assert_relative_eq!(aitken(&v(-0.5), &r_last, 0.5).unwrap(), 1.0 / 3.0);
        assert_eq!(aitken(&v(2.0), &r_last, 0.5), None);
        assert_eq!(aitken(&v(0.9), &r_last, 0.5), Some(1.0));
        assert_eq!(aitken(&r_last, &r_last, 0.5), None);
    }
}
