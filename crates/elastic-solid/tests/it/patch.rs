//! Patch tests: affine deformations of the reference lattice give a uniform deformation
//! gradient and the exact stress in every particle, edges and corners included (the
//! kernel-gradient correction `L_a` makes `F` exact for linear fields); rigid rotations give
//! zero stress; internal forces conserve linear and angular momentum. The quadratic gradient
//! (`GradientOrder::Quadratic`) makes `F` exact for quadratic fields as well.

use approx::assert_relative_eq;
use floe_elastic::{
    ClampModel, ConstitutiveModel, ElasticBody, ElasticParams, GradientOrder, Material, NeoHookean,
    SaintVenantKirchhoff, Structure,
};
use floe_kernel::{CubicSpline, Kernel, Matrix, Vector, lattice};
use proptest::prelude::*;

fn material() -> Material {
    Material::new(1e8, 0.3, 917.0).unwrap()
}

/// A 12 × 7 block (2-D) or 6 × 5 × 4 block (3-D) on a 1 cm lattice, h = 1.3 Δx.
fn block<M: ConstitutiveModel<D>, const D: usize>(model: M) -> ElasticBody<CubicSpline<D>, M, D> {
    block_with(model, ElasticParams::default())
}

/// [`block`] with the parameters `params`.
fn block_with<M: ConstitutiveModel<D>, const D: usize>(
    model: M,
    params: ElasticParams<D>,
) -> ElasticBody<CubicSpline<D>, M, D> {
    let dx = 0.01;
    let hi = if D == 2 {
        Vector::<D>::from_fn(|k, _| [0.12, 0.07][k])
    } else {
        Vector::<D>::from_fn(|k, _| [0.06, 0.05, 0.04][k])
    };
    let points = lattice::fill_box(Vector::<D>::zeros(), hi, dx).unwrap();
    let kernel = CubicSpline::<D>::new(1.3 * dx).unwrap();
    ElasticBody::from_lattice(points, dx, model, kernel, params).unwrap()
}

/// Deforms `body` by `x = A X + b` and checks `F = A` and `P = P(A)` everywhere.
fn check_affine<K: Kernel<D>, M: ConstitutiveModel<D>, const D: usize>(
    body: &mut ElasticBody<K, M, D>,
    a: Matrix<D>,
) {
    let shift = Vector::<D>::repeat(0.37);
    let reference = body.reference_positions().to_vec();
    for (x, x0) in body.positions_mut().iter_mut().zip(&reference) {
        *x = a * x0 + shift;
    }
    body.update_stress().unwrap();
    let exact = body.model().first_piola(&a);
    for (i, (f, p)) in body
        .deformation_gradients()
        .iter()
        .zip(body.first_piola())
        .enumerate()
    {
        assert!(
            (f - a).amax() <= 1e-10,
            "particle {i}: F = {f} differs from A = {a}"
        );
        assert!(
            (p - exact).amax() <= 1e-10 * exact.amax(),
            "particle {i}: P = {p} differs from {exact}"
        );
    }
    // The Cauchy stress of the output: σ = P(A) Aᵀ / det A, symmetric.
    let mut sigma = Vec::new();
    assert!(body.cauchy_stress(&mut sigma));
    let exact_sigma = exact * a.transpose() / floe_kernel::linalg::determinant(&a);
    assert!((exact_sigma - exact_sigma.transpose()).amax() <= 1e-9 * exact_sigma.amax());
    for (i, s) in sigma.iter().enumerate() {
        assert!(
            (s - exact_sigma).amax() <= 1e-10 * exact_sigma.amax(),
            "particle {i}: σ = {s} differs from {exact_sigma}"
        );
    }
}

#[test]
fn uniform_stretch_2d_gives_exact_stress_everywhere() {
    let a = Matrix::<2>::new(1.01, 0.0, 0.0, 0.995);
    check_affine(
        &mut block(SaintVenantKirchhoff::new(material()).unwrap()),
        a,
    );
    check_affine(&mut block(NeoHookean::new(material()).unwrap()), a);
}

#[test]
fn uniform_shear_2d_gives_exact_stress_everywhere() {
    let a = Matrix::<2>::new(1.0, 0.02, 0.0, 1.0);
    check_affine(
        &mut block(SaintVenantKirchhoff::new(material()).unwrap()),
        a,
    );
    check_affine(&mut block(NeoHookean::new(material()).unwrap()), a);
}

#[test]
fn general_affine_map_3d_gives_exact_stress_everywhere() {
    let a = Matrix::<3>::new(1.01, 0.02, -0.01, 0.0, 0.99, 0.03, 0.01, 0.0, 1.02);
    check_affine(
        &mut block(SaintVenantKirchhoff::new(material()).unwrap()),
        a,
    );
    check_affine(&mut block(NeoHookean::new(material()).unwrap()), a);
}

#[test]
fn stress_formulas_match_plane_strain_lame_form() {
    // S = λ tr E I + 2 μ E for a stretch: E = diag(e1, e2), plane strain.
    let m = material();
    let svk = SaintVenantKirchhoff::new(m).unwrap();
    let f = Matrix::<2>::new(1.02, 0.0, 0.0, 0.99);
    let (e1, e2) = (0.5 * (1.02f64.powi(2) - 1.0), 0.5 * (0.99f64.powi(2) - 1.0));
    let (l, mu) = (m.lame_lambda(), m.shear_modulus());
    let s = ConstitutiveModel::<2>::second_piola(&svk, &f);
    assert_relative_eq!(
        s[(0, 0)],
        l * (e1 + e2) + 2.0 * mu * e1,
        max_relative = 1e-14
    );
    assert_relative_eq!(
        s[(1, 1)],
        l * (e1 + e2) + 2.0 * mu * e2,
        max_relative = 1e-14
    );
    // Neo-Hookean agrees with Saint-Venant–Kirchhoff to first order in strain.
    let nh = NeoHookean::new(m).unwrap();
    let small = Matrix::<2>::new(1.0 + 1e-6, 2e-7, 0.0, 1.0 - 5e-7);
    let p_svk = ConstitutiveModel::<2>::first_piola(&svk, &small);
    let p_nh = ConstitutiveModel::<2>::first_piola(&nh, &small);
    assert_relative_eq!(
        p_svk,
        p_nh,
        max_relative = 1e-5,
        epsilon = 1e-6 * m.youngs_modulus * 1e-6
    );
}

/// Deforms a block by the quadratic field `x_i = X_i + Σ_j A_ij X_j + Σ_jk C_ijk X_j X_k`
/// and returns the largest error of `F` against `∂x/∂X` over all particles and over the
/// surface-free interior (particles at least two spacings inside).
fn quadratic_field_error<const D: usize>(gradient: GradientOrder) -> (f64, f64) {
    let params = ElasticParams {
        gradient,
        ..ElasticParams::default()
    };
    let mut body = block_with::<_, D>(SaintVenantKirchhoff::new(material()).unwrap(), params);
    let a = Matrix::<D>::from_fn(|i, j| 0.01 * (1.0 + i as f64 - 0.7 * j as f64));
    // C_ijk = C_ikj, about 0.3 per metre: a strain change of 1% across the block.
    let c = |i: usize, j: usize, k: usize| 0.3 * ((i + 2 * (j + k)) as f64 * 0.9).sin();
    let reference = body.reference_positions().to_vec();
    for (x, x0) in body.positions_mut().iter_mut().zip(&reference) {
        *x = x0 + a * x0;
        for i in 0..D {
            for j in 0..D {
                for k in 0..D {
                    x[i] += c(i, j, k) * x0[j] * x0[k];
                }
            }
        }
    }
    body.update_stress().unwrap();
    let hi = reference.iter().fold(Vector::<D>::zeros(), |m, x| m.sup(x));
    let (mut all, mut inner) = (0.0_f64, 0.0_f64);
    for (f, x0) in body.deformation_gradients().iter().zip(&reference) {
        let exact = Matrix::<D>::from_fn(|i, j| {
            let grad: f64 = (0..D).map(|k| 2.0 * c(i, j, k) * x0[k]).sum();
            f64::from(u8::from(i == j)) + a[(i, j)] + grad
        });
        let e = (f - exact).amax();
        all = all.max(e);
        if (0..D).all(|k| x0[k] > 0.015 && x0[k] < hi[k] - 0.015) {
            inner = inner.max(e);
        }
    }
    (all, inner)
}

#[test]
fn quadratic_gradient_makes_f_exact_for_quadratic_fields_at_surfaces_too() {
    // The quadratic gradient reproduces ∂x/∂X to round-off at every particle, corners
    // included; the linear gradient is exact in the interior of a lattice (by symmetry) but
    // not at the surfaces, where it reads the strain at its support's centroid: an error of
    // order C Δx, 0.3 · 0.01 = 3e-3 here.
    let (quad_2d, _) = quadratic_field_error::<2>(GradientOrder::Quadratic);
    let (quad_3d, _) = quadratic_field_error::<3>(GradientOrder::Quadratic);
    let (lin_2d, lin_inner_2d) = quadratic_field_error::<2>(GradientOrder::Linear);
    let (lin_3d, _) = quadratic_field_error::<3>(GradientOrder::Linear);
    println!(
        "quadratic field, max |F - grad x|: quadratic {quad_2d:.2e} (2-D), {quad_3d:.2e} (3-D); \
         linear {lin_2d:.2e} (2-D, interior {lin_inner_2d:.2e}), {lin_3d:.2e} (3-D)"
    );
    assert!(quad_2d <= 1e-10 && quad_3d <= 1e-10, "{quad_2d} {quad_3d}");
    assert!(lin_2d >= 1e-3 && lin_3d >= 1e-3, "{lin_2d} {lin_3d}");
    assert!(lin_inner_2d <= 1e-10, "{lin_inner_2d}");
}

/// The quadratic field of [`quadratic_field_error`] on the 2-D block with the hourglass
/// control on (α = 5): its energy over the strain energy.
fn hourglass_share_of_quadratic_motion(gradient: GradientOrder) -> f64 {
    let params = ElasticParams {
        gradient,
        ..ElasticParams::default()
    };
    let mut body = block_with::<_, 2>(SaintVenantKirchhoff::new(material()).unwrap(), params);
    let reference = body.reference_positions().to_vec();
    for (x, x0) in body.positions_mut().iter_mut().zip(&reference) {
        // Bending and stretching: u = (0.01 X + 0.3 X Y, 0.005 Y + 0.2 X²).
        *x = x0
            + Vector::<2>::new(
                0.01 * x0[0] + 0.3 * x0[0] * x0[1],
                0.005 * x0[1] + 0.2 * x0[0] * x0[0],
            );
    }
    body.update_stress().unwrap();
    body.hourglass_energy() / body.strain_energy()
}

#[test]
fn quadratic_hourglass_control_costs_no_energy_in_bending() {
    // The quadratic gradient's control penalises the residual of the quadratic prediction,
    // zero for any quadratic motion; the linear gradient's control penalises F X_ab − x_ab,
    // which a bending field does not make zero (an earlier prototype that paired the
    // quadratic gradient with that control came out 1.9% stiff on the dry plate at 8
    // across).
    let quadratic = hourglass_share_of_quadratic_motion(GradientOrder::Quadratic);
    let linear = hourglass_share_of_quadratic_motion(GradientOrder::Linear);
    println!(
        "hourglass energy / strain energy in bending: quadratic {quadratic:.2e}, linear {linear:.2e}"
    );
    assert!(quadratic <= 1e-20, "{quadratic}");
    assert!(linear >= 1e-4, "{linear}");
}

/// The 2-D block clamped at `X < 0.03 m` and deformed by a quadratic field that vanishes
/// on the clamp's face `X = 0.03`: the largest error of `F` over the free particles.
fn clamped_field_error(clamp: ClampModel) -> f64 {
    let params = ElasticParams {
        gradient: GradientOrder::Quadratic,
        clamp,
        ..ElasticParams::default()
    };
    let mut body = block_with::<_, 2>(SaintVenantKirchhoff::new(material()).unwrap(), params);
    body.clamp(|x| x[0] < 0.03).unwrap();
    let reference = body.reference_positions().to_vec();
    // u = s (a + b s + c Y), s = X − 0.03 ≥ 0.
    let (a, b, c) = ([0.01, 0.02], [0.3, -0.1], [0.2, 0.4]);
    for (x, x0) in body.positions_mut().iter_mut().zip(&reference) {
        let s = x0[0] - 0.03;
        if s > 0.0 {
            *x += Vector::<2>::from_fn(|i, _| s * (a[i] + b[i] * s + c[i] * x0[1]));
        }
    }
    body.update_stress().unwrap();
    let mut worst = 0.0_f64;
    for (f, x0) in body.deformation_gradients().iter().zip(&reference) {
        let s = x0[0] - 0.03;
        if s > 0.0 {
            let exact = Matrix::<2>::from_fn(|i, j| {
                let grad = if j == 0 {
                    a[i] + 2.0 * b[i] * s + c[i] * x0[1]
                } else {
                    c[i] * s
                };
                f64::from(u8::from(i == j)) + grad
            });
            worst = worst.max((f - exact).amax());
        }
    }
    worst
}

#[test]
fn clamp_face_makes_f_exact_in_front_of_the_clamp() {
    // The field is zero behind the clamp and quadratic in front of it, with a kink at the
    // face: the clamped particles as samples misread the strain of the particles next to
    // them (by about the strain jump, 1e-2 here); the face's samples do not.
    let face = clamped_field_error(ClampModel::Face);
    let particles = clamped_field_error(ClampModel::Particles);
    println!(
        "clamped quadratic field, max |F - grad x|: face {face:.2e}, particles {particles:.2e}"
    );
    assert!(face <= 1e-10, "{face}");
    assert!(particles >= 1e-3, "{particles}");
}

#[test]
fn internal_forces_conserve_linear_and_angular_momentum() {
    for gradient in [GradientOrder::Linear, GradientOrder::Quadratic] {
        internal_forces_conserve_momentum(gradient);
    }
}

fn internal_forces_conserve_momentum(gradient: GradientOrder) {
    // Any deformation, hourglass control on: Σ f = 0 and Σ x × f = 0 (round-off).
    let params = ElasticParams {
        gradient,
        ..ElasticParams::default()
    };
    let mut body = block_with::<_, 2>(SaintVenantKirchhoff::new(material()).unwrap(), params);
    let reference = body.reference_positions().to_vec();
    for (i, (x, x0)) in body.positions_mut().iter_mut().zip(&reference).enumerate() {
        let s = (i as f64 * 0.7).sin();
        *x = x0 + Vector::<2>::new(1e-3 * s, 2e-3 * (x0[0] * 40.0).sin() + 5e-4 * s * s);
    }
    body.update_stress().unwrap();
    let (mut f, mut torque, mut scale) = (Vector::<2>::zeros(), 0.0, 0.0);
    for ((a, m), x) in body
        .accelerations()
        .iter()
        .zip(body.masses())
        .zip(body.positions())
    {
        let fi = a * *m;
        f += fi;
        torque += x[0] * fi[1] - x[1] * fi[0];
        scale += fi.norm();
    }
    assert!(
        f.norm() <= 1e-12 * scale,
        "{gradient:?}: net force {f} vs {scale}"
    );
    assert!(
        torque.abs() <= 1e-12 * scale,
        "{gradient:?}: net torque {torque} vs {scale}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn rigid_rotation_of_any_angle_gives_zero_stress(theta in -std::f64::consts::PI..std::f64::consts::PI) {
        let (s, c) = theta.sin_cos();
        let r = Matrix::<2>::new(c, -s, s, c);
        let e = material().youngs_modulus;
        for neo in [false, true] {
            let mut body_svk;
            let mut body_nh;
            let (f, p, acc): (Vec<Matrix<2>>, Vec<Matrix<2>>, Vec<Vector<2>>) = if neo {
                body_nh = block::<_, 2>(NeoHookean::new(material()).unwrap());
                let x0 = body_nh.reference_positions().to_vec();
                for (x, x0) in body_nh.positions_mut().iter_mut().zip(&x0) { *x = r * x0; }
                body_nh.update_stress().unwrap();
                (body_nh.deformation_gradients().to_vec(), body_nh.first_piola().to_vec(), body_nh.accelerations().to_vec())
            } else {
                body_svk = block::<_, 2>(SaintVenantKirchhoff::new(material()).unwrap());
                let x0 = body_svk.reference_positions().to_vec();
                for (x, x0) in body_svk.positions_mut().iter_mut().zip(&x0) { *x = r * x0; }
                body_svk.update_stress().unwrap();
                (body_svk.deformation_gradients().to_vec(), body_svk.first_piola().to_vec(), body_svk.accelerations().to_vec())
            };
            for i in 0..f.len() {
                prop_assert!((f[i] - r).amax() <= 1e-10, "particle {}: F = {}", i, f[i]);
                prop_assert!(p[i].amax() <= 1e-10 * e, "particle {}: P = {}", i, p[i]);
                // No force either (hourglass included): acceleration ≪ E/(ρ Δx) = 1e7 m/s².
                prop_assert!(acc[i].norm() <= 1e-9 * 1e7, "particle {}: a = {}", i, acc[i]);
            }
        }
    }
}
