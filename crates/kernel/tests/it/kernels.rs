//! Properties of every kernel in every dimension: normalisation and first moment by
//! quadrature, zero mean gradient, positivity, compact support, gradient against a finite
//! difference of W.

use floe_kernel::{Kernel, KernelShape, M4, SphKernel, Vector, WendlandC2, WendlandC4};
use proptest::prelude::*;
use std::f64::consts::PI;

/// Surface of the unit sphere in D dimensions: 2, 2π, 4π.
fn unit_sphere(dim: usize) -> f64 {
    match dim {
        1 => 2.0,
        2 => 2.0 * PI,
        3 => 4.0 * PI,
        _ => unreachable!(),
    }
}

/// Composite Gauss–Legendre (5 points per panel) of `f` on `[a, b]`.
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let width = (b - a) / panels as f64;
    (0..panels)
        .map(|p| {
            let mid = a + (p as f64 + 0.5) * width;
            X.iter()
                .zip(&W)
                .map(|(x, w)| w * f(mid + 0.5 * width * x))
                .sum::<f64>()
                * 0.5
                * width
        })
        .sum()
}

/// Radial quadrature of `g(r) r^{D-1}` over the support, split at `h` where the M4 pieces
/// join (so that each panel integrates a smooth function).
fn radial<K: Kernel<D>, const D: usize>(k: &K, g: impl Fn(f64) -> f64) -> f64 {
    let f = |r: f64| g(r) * r.powi(D as i32 - 1);
    unit_sphere(D) * (gauss(f, 0.0, k.h(), 64) + gauss(f, k.h(), k.support_radius(), 64))
}

/// `∫ ∇W · e dt` along the chord `x(t) = p + t e` through the whole support, by Gauss
/// quadrature split where the integrand is not smooth (closest approach, `|x| = h`). By
/// Fubini, chords in every direction and offset make up `∫ ∇W dV`; each must vanish, since
/// it equals `W(end) - W(start)` with both ends outside the support.
fn chord_integral<K: Kernel<D>, const D: usize>(k: &K, p: &Vector<D>, e: &Vector<D>) -> f64 {
    let t0 = -p.dot(e);
    let b2 = (p + e * t0).norm_squared();
    let reach = |r: f64| (r * r - b2).max(0.0).sqrt();
    let (th, tr) = (reach(k.h()), reach(k.support_radius()) + 0.1 * k.h());
    let f = |t: f64| k.grad_w(&(p + e * t)).dot(e);
    let mut cuts = vec![t0 - tr, t0 - th, t0, t0 + th, t0 + tr];
    cuts.dedup();
    cuts.windows(2).map(|w| gauss(f, w[0], w[1], 32)).sum()
}

/// All the checks for one kernel shape in one dimension, at smoothing length `h`, with a
/// probe point `x` (components in [-1, 1], scaled to the support) and lattice offset `c`.
fn check_kernel<S: KernelShape, const D: usize>(h: f64, x: [f64; 3], c: [f64; 3]) {
    let k = SphKernel::<S, D>::new(h).unwrap();
    assert_eq!(k.support_radius(), 2.0 * h);

    // ∫ W dV = 1.
    let norm = radial(&k, |r| k.w(r));
    assert!((norm - 1.0).abs() <= 1e-6, "{} D={D}: ∫W = {norm}", S::NAME);

    // ∫ x ⊗ ∇W dV = -I, i.e. (S_D / D) ∫ r^D dW/dr dr = -1: checks the scale of dW/dr.
    let moment = radial(&k, |r| r * k.dw_dr(r)) / D as f64;
    assert!(
        (moment + 1.0).abs() <= 1e-6,
        "{} D={D}: first moment {moment}",
        S::NAME
    );

    // ∫ ∇W dV = 0, chord by chord, relative to the kernel's scale W(0).
    let offset = Vector::<D>::from_fn(|a, _| c[a]) * h;
    let mut dir = Vector::<D>::from_fn(|a, _| x[a] + 0.5 * c[a] + 0.1);
    dir /= dir.norm();
    let chord = chord_integral(&k, &offset, &dir);
    assert!(
        chord.abs() <= 1e-9 * k.w(0.0),
        "{} D={D}: chord ∫∇W·e = {chord}",
        S::NAME
    );

    // Positivity and compact support.
    let p = Vector::<D>::from_fn(|a, _| x[a]) * (1.2 * h);
    let r = p.norm();
    assert!(k.w(r) >= 0.0);
    assert_eq!(k.w(2.0 * h), 0.0);
    assert_eq!(k.w(r + 2.0 * h), 0.0);
    assert_eq!(k.dw_dr(r + 2.0 * h), 0.0);
    assert_eq!(k.grad_w(&(p * (1.0 + 2.0 * h / r.max(1e-300)))).norm(), 0.0);

    // ∇W against a central difference of W(|x|); (1/r)dW/dr consistent with dW/dr.
    let step = 1e-5 * h;
    let grad = k.grad_w(&p);
    let scale = S::sigma(D).unwrap() / h.powi(D as i32 + 1);
    for a in 0..D {
        let mut e = Vector::<D>::zeros();
        e[a] = step;
        let fd = (k.w((p + e).norm()) - k.w((p - e).norm())) / (2.0 * step);
        assert!(
            (fd - grad[a]).abs() <= 1e-6 * scale,
            "{} D={D}: ∂W/∂x{a} = {} vs finite difference {fd}",
            S::NAME,
            grad[a]
        );
    }
    assert!((k.grad_factor(r) * r - k.dw_dr(r)).abs() <= 1e-12 * scale);
}

fn check_all<const D: usize>(h: f64, x: [f64; 3], c: [f64; 3]) {
    check_kernel::<M4, D>(h, x, c);
    check_kernel::<WendlandC2, D>(h, x, c);
    check_kernel::<WendlandC4, D>(h, x, c);
}

fn unit3() -> impl Strategy<Value = [f64; 3]> {
    [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn kernels_1d(h in 1e-3..10.0f64, x in unit3(), c in unit3()) {
        check_all::<1>(h, x, c);
    }

    #[test]
    fn kernels_2d(h in 1e-3..10.0f64, x in unit3(), c in unit3()) {
        check_all::<2>(h, x, c);
    }

    #[test]
    fn kernels_3d(h in 1e-3..10.0f64, x in unit3(), c in unit3()) {
        check_all::<3>(h, x, c);
    }
}

/// The M4 normalisations against `tests/reference/cubic_spline_kernel_constants.csv`
/// (7 significant digits): form A is ours; form B, `2/3 - q² + q³/2 = (2/3) f_A`, must have
/// `σ_B = 3/2 σ_A`.
#[test]
fn m4_constants_match_reference_table() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference/cubic_spline_kernel_constants.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let h = 0.37;
    let sigma = |dim: &str| match dim {
        "1" => SphKernel::<M4, 1>::new(h).unwrap().w(0.0) * h,
        "2" => SphKernel::<M4, 2>::new(h).unwrap().w(0.0) * h * h,
        "3" => SphKernel::<M4, 3>::new(h).unwrap().w(0.0) * h * h * h,
        _ => unreachable!(),
    };
    let mut checked = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let cols: Vec<&str> = line.split(',').collect();
        let value: f64 = cols[3].parse().unwrap();
        let ours = match cols[0] {
            "A" => sigma(cols[1]),
            "B" => 1.5 * sigma(cols[1]),
            _ => continue,
        };
        assert!((ours - value).abs() <= 1e-7, "{line}: ours {ours}");
        checked += 1;
    }
    assert_eq!(checked, 6);
}

#[test]
fn bad_smoothing_length_and_dimension_are_errors() {
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            SphKernel::<M4, 2>::new(h),
            Err(floe_kernel::Error::InvalidSmoothingLength { .. })
        ));
    }
    assert!(matches!(
        SphKernel::<WendlandC2, 4>::new(1.0),
        Err(floe_kernel::Error::UnsupportedDimension { dim: 4 })
    ));
}
