//! The conduction operator: Gaussian diffusion against the analytic solution (plain and
//! renormalised Laplacian, explicit and implicit), the lattice error on a quadratic field,
//! the maximum principle at the explicit limit, and pairwise antisymmetry.

use approx::assert_relative_eq;
use floe_heat::cases::{GaussianCase, gaussian};
use floe_heat::{
    Heat, HeatParams, ImplicitParams, ImplicitSolver, Integrator, Laplacian, MeltingSolid,
    SinglePhase, ThermalMaterial, ThermalSet,
};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, Vector, lattice};
use proptest::prelude::*;

/// Acceptance: 50 particles over the profile (±3σ₀), default h = 1.3 Δx, explicit.
#[test]
fn gaussian_1d_and_2d_plain_within_2_percent() {
    let case = GaussianCase::default();
    let r1 = gaussian::<1>(case).unwrap();
    let r2 = gaussian::<2>(case).unwrap();
    println!("plain: 1-D {:.3e}, 2-D {:.3e}", r1.l2_error, r2.l2_error);
    assert!(r1.l2_error <= 0.02, "1-D plain L2 error {}", r1.l2_error);
    assert!(r2.l2_error <= 0.02, "2-D plain L2 error {}", r2.l2_error);
}

#[test]
fn gaussian_1d_and_2d_renormalised_within_half_a_percent() {
    let case = GaussianCase {
        laplacian: Laplacian::RENORMALISED,
        ..GaussianCase::default()
    };
    let r1 = gaussian::<1>(case).unwrap();
    let r2 = gaussian::<2>(case).unwrap();
    println!(
        "renormalised: 1-D {:.3e}, 2-D {:.3e}",
        r1.l2_error, r2.l2_error
    );
    assert!(
        r1.l2_error <= 0.005,
        "1-D renormalised L2 error {}",
        r1.l2_error
    );
    assert!(
        r2.l2_error <= 0.005,
        "2-D renormalised L2 error {}",
        r2.l2_error
    );
}

/// The renormalised operator removes the lattice error that makes the plain one miss 0.5%
/// at h = 1.2 Δx and 2 Δx (1-D).
#[test]
fn renormalised_beats_plain_off_the_default_smoothing_length() {
    for h in [1.2, 2.0] {
        let plain = gaussian::<1>(GaussianCase {
            h_over_dx: h,
            ..GaussianCase::default()
        })
        .unwrap();
        let corrected = gaussian::<1>(GaussianCase {
            h_over_dx: h,
            laplacian: Laplacian::RENORMALISED,
            ..GaussianCase::default()
        })
        .unwrap();
        assert!(
            corrected.l2_error < 0.5 * plain.l2_error && corrected.l2_error <= 0.005,
            "h = {h} dx: renormalised {} vs plain {}",
            corrected.l2_error,
            plain.l2_error
        );
    }
}

#[test]
fn implicit_gaussian_matches_and_solvers_agree() {
    let mut errors = Vec::new();
    for solver in [
        ImplicitSolver::Cholesky,
        ImplicitSolver::ConjugateGradient {
            tolerance: 1e-12,
            max_iterations: 500,
        },
    ] {
        let r = gaussian::<2>(GaussianCase {
            integrator: Integrator::Implicit(ImplicitParams {
                solver,
                ..ImplicitParams::default()
            }),
            steps: 40,
            ..GaussianCase::default()
        })
        .unwrap();
        assert!(r.l2_error <= 0.02, "{solver:?}: {}", r.l2_error);
        errors.push(r.l2_error);
    }
    assert_relative_eq!(errors[0], errors[1], max_relative = 1e-6);
}

/// `∇²(x²) = 2` on a lattice interior (particles whose neighbours' neighbours are all
/// inside: the pair scale averages `s_i` and `s_j`): the plain sum carries the lattice
/// error, the renormalised one is exact.
#[test]
fn renormalised_laplacian_is_exact_for_a_quadratic_on_a_lattice() {
    let dx = 1e-3;
    let pts = lattice::fill_box::<2>([0.0, 0.0].into(), [0.03, 0.03].into(), dx).unwrap();
    let particles = ParticleSet::<2>::from_lattice(pts, dx, 1000.0).unwrap();
    let water = SinglePhase::water();
    for (h, laplacian) in [
        (1.2, Laplacian::Plain),
        (1.2, Laplacian::RENORMALISED),
        (2.0, Laplacian::Plain),
        (2.0, Laplacian::RENORMALISED),
    ] {
        let mut e: Vec<f64> = particles
            .position
            .iter()
            .map(|x| water.enthalpy(10.0 + ((x[0] - 0.015) / dx).powi(2), 1.0))
            .collect();
        let params = HeatParams {
            laplacian,
            ..HeatParams::default()
        };
        let kernel = CubicSpline::<2>::new(h * dx).unwrap();
        let mut heat = Heat::new(kernel, params, Periodicity::none()).unwrap();
        let sets = [ThermalSet::new(&particles, &mut e, &water)];
        let rates = heat.heating_rates(&sets).unwrap();
        let mut worst: f64 = 0.0;
        for (i, x) in particles.position.iter().enumerate() {
            let interior = 0.015 - 2.0 * (2.0 * h * dx) - 0.5 * dx;
            if (x - Vector::<2>::new(0.015, 0.015)).amax() < interior {
                let lap = rates[0][i] / (0.598 * particles.volume(i)) * dx * dx;
                worst = worst.max((lap / 2.0 - 1.0).abs());
            }
        }
        println!("h = {h} dx, {laplacian:?}: worst relative error {worst:.3e}");
        match laplacian {
            Laplacian::Plain => assert!(worst > 1e-3, "plain lattice error {worst}"),
            _ => assert!(worst < 1e-10, "renormalised error {worst}"),
        }
    }
}

/// Forward Euler at the reported limit keeps a checkerboard within its initial bounds
/// (maximum principle) in 1-D, 2-D and 3-D, plain and renormalised, h = 1.3 and 2 Δx.
fn max_principle<const D: usize>(side: usize) {
    let dx = 1e-3;
    let pts = lattice::fill_box(
        Vector::<D>::zeros(),
        Vector::<D>::repeat(side as f64 * dx),
        dx,
    )
    .unwrap();
    let particles = ParticleSet::<D>::from_lattice(pts, dx, 917.0).unwrap();
    let ice = MeltingSolid::ice();
    for h in [1.3, 2.0] {
        for laplacian in [Laplacian::Plain, Laplacian::RENORMALISED] {
            let mut e: Vec<f64> = particles
                .position
                .iter()
                .map(|x| {
                    let parity: i64 = x.iter().map(|c| (c / dx).floor() as i64).sum();
                    ice.enthalpy(if parity % 2 == 0 { -10.0 } else { -1.0 }, 0.0)
                })
                .collect();
            let params = HeatParams {
                laplacian,
                substep: false,
                ..HeatParams::default()
            };
            let mut heat = Heat::new(
                CubicSpline::<D>::new(h * dx).unwrap(),
                params,
                Periodicity::none(),
            )
            .unwrap();
            let mut sets = [ThermalSet::new(&particles, &mut e, &ice)];
            let (dt, _) = heat.stable_dt(&sets).unwrap();
            for _ in 0..30 {
                heat.step(&mut sets, dt).unwrap();
            }
            for i in 0..particles.len() {
                let t = sets[0].temperature(i);
                assert!(
                    (-10.0 - 1e-9..=-1.0 + 1e-9).contains(&t),
                    "D = {D}, h = {h} dx, {laplacian:?}: T = {t} at particle {i}"
                );
            }
        }
    }
}

#[test]
fn explicit_limit_keeps_the_maximum_principle() {
    max_principle::<1>(40);
    max_principle::<2>(16);
    max_principle::<3>(8);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// `K_ij = K_ji` bit for bit across two materials and sets, and the heating rates sum to
    /// zero (energy conserved) up to round-off.
    #[test]
    fn conduction_is_pairwise_antisymmetric(
        seed in 0u64..1000,
        t_water in 0.0f64..30.0,
        t_ice in -30.0f64..0.0,
        renormalised in any::<bool>(),
        arithmetic in any::<bool>(),
    ) {
        let dx = 1e-3;
        let mut xa = lattice::fill_box::<2>([0.0, 0.0].into(), [0.008, 0.008].into(), dx).unwrap();
        let mut xb = lattice::fill_box::<2>([0.008, 0.0].into(), [0.016, 0.008].into(), dx).unwrap();
        lattice::jitter(&mut xa, 0.3 * dx, seed);
        lattice::jitter(&mut xb, 0.3 * dx, seed + 1);
        let pa = ParticleSet::<2>::from_lattice(xa, dx, 1000.0).unwrap();
        let mut pb = ParticleSet::<2>::from_lattice(xb, dx, 917.0).unwrap();
        for (k, m) in pb.mass.iter_mut().enumerate() {
            *m *= 1.0 + 0.1 * ((k * 7 % 5) as f64 / 5.0);
        }
        let (water, ice) = (SinglePhase::water(), MeltingSolid::ice());
        let mut ea: Vec<f64> = (0..pa.len()).map(|k| water.enthalpy(t_water + (k % 3) as f64, 1.0)).collect();
        let mut eb: Vec<f64> = (0..pb.len()).map(|k| ice.enthalpy(t_ice + (k % 4) as f64, 0.0)).collect();
        let params = HeatParams {
            laplacian: if renormalised { Laplacian::RENORMALISED } else { Laplacian::Plain },
            mean: if arithmetic { floe_heat::ConductivityMean::Arithmetic } else { floe_heat::ConductivityMean::Harmonic },
            ..HeatParams::default()
        };
        let mut heat = Heat::new(CubicSpline::<2>::new(1.3 * dx).unwrap(), params, Periodicity::none()).unwrap();
        let sets = [ThermalSet::new(&pa, &mut ea, &water), ThermalSet::new(&pb, &mut eb, &ice)];
        for (a, b) in [(0, 0), (0, 1), (1, 1)] {
            let ab = heat.conductances(&sets, a, b).unwrap();
            let ba = heat.conductances(&sets, b, a).unwrap();
            prop_assert_eq!(ab.len(), ba.len());
            let mut lookup = std::collections::HashMap::new();
            for &(i, j, k) in &ba { lookup.insert((j, i), k); }
            for &(i, j, k) in &ab {
                prop_assert!(k >= 0.0);
                prop_assert_eq!(lookup.get(&(i, j)).copied(), Some(k));
            }
        }
        let rates = heat.heating_rates(&sets).unwrap();
        let sum: f64 = rates.iter().flatten().sum();
        let scale: f64 = rates.iter().flatten().map(|r| r.abs()).sum();
        prop_assert!(sum.abs() <= 1e-13 * scale, "sum {} scale {}", sum, scale);
    }
}

/// Without phase change backward Euler is linear: one chord iteration, for the direct solve
/// and for CG (whose inexactness must not keep the chord iteration going), and both agree.
#[test]
fn implicit_step_without_phase_change_is_one_solve() {
    let water = SinglePhase::water();
    let dx = 1e-3;
    let mut x = lattice::fill_box::<2>([0.0, 0.0].into(), [0.03, 0.03].into(), dx).unwrap();
    lattice::jitter(&mut x, 0.1 * dx, 9);
    let p = ParticleSet::<2>::from_lattice(x, dx, 1000.0).unwrap();
    let mut results = Vec::new();
    for solver in [
        ImplicitSolver::Cholesky,
        ImplicitSolver::ConjugateGradient {
            tolerance: 1e-10,
            max_iterations: 500,
        },
    ] {
        let mut e: Vec<f64> = p
            .position
            .iter()
            .map(|x| water.enthalpy(20.0 + 500.0 * x[0], 1.0))
            .collect();
        let params = HeatParams {
            integrator: Integrator::Implicit(ImplicitParams {
                solver,
                ..ImplicitParams::default()
            }),
            ..HeatParams::default()
        };
        let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
        let mut heat = Heat::new(kernel, params, Periodicity::none()).unwrap();
        let mut sets = [ThermalSet::new(&p, &mut e, &water)];
        let (limit, _) = heat.stable_dt(&sets).unwrap();
        let r = heat.step(&mut sets, 10.0 * limit).unwrap();
        assert_eq!(r.iterations, 1, "{solver:?}: {r:?}");
        assert!(r.solver_iterations < 50, "{solver:?}: {r:?}");
        results.push(
            (0..p.len())
                .map(|i| sets[0].temperature(i))
                .collect::<Vec<_>>(),
        );
    }
    for (a, b) in results[0].iter().zip(&results[1]) {
        assert!((a - b).abs() < 1e-7, "{a} vs {b}");
    }
}
