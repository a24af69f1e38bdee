//! The oscillating cantilever plate of Gray, Monaghan & Swift (2001): period against the
//! plate formula, energy conservation without damping, no particle disorder with the default
//! damping, a large-amplitude Neo-Hookean run, and the quadratic gradient's bending without
//! hourglass control. Reference set-up and numbers:
//! `tests/reference/oscillating_plate_gray2001_theory.csv`.

use floe_elastic::cases::{PLATE_LENGTH, oscillating_plate, plate_material};
use floe_elastic::{ClampModel, ElasticParams, GradientOrder, NeoHookean, SaintVenantKirchhoff};

/// Plate-formula period of the reference file (L = 0.2 m, H = 0.02 m).
const THEORY_PERIOD: f64 = 0.25403;

#[test]
fn theory_period_matches_the_reference_file() {
    let r = oscillating_plate(
        4,
        0.01,
        SaintVenantKirchhoff::new(plate_material()).unwrap(),
        ElasticParams::default(),
        0.0,
        10,
    )
    .unwrap();
    approx::assert_relative_eq!(r.theory_period, THEORY_PERIOD, max_relative = 2e-5);
}

#[test]
fn period_within_5_percent_and_energy_conserved_without_damping() {
    let params = ElasticParams {
        kelvin_voigt: 0.0,
        ..ElasticParams::default()
    };
    let model = SaintVenantKirchhoff::new(plate_material()).unwrap();
    let r = oscillating_plate(6, 0.01, model, params, 5.0, 100).unwrap();
    println!(
        "6 across, V_f = 0.01, no damping, 5 periods: period {:.5} s (theory {:.5}, error {:+.2}%), \
         energy drift {:.2e}, max deflection {:.4} m, {:?}",
        r.period,
        r.theory_period,
        100.0 * (r.period / r.theory_period - 1.0),
        r.energy_drift,
        r.max_deflection,
        r.cost
    );
    assert!(
        (r.period / THEORY_PERIOD - 1.0).abs() <= 0.05,
        "period {} vs {THEORY_PERIOD}",
        r.period
    );
    assert!(r.energy_drift <= 0.02, "energy drift {}", r.energy_drift);
    // Linear amplitude of the reference file: A = V_f c0 / ω = 0.023056 m (small-amplitude
    // beam theory; a loose check that the mode was started right).
    assert!((r.max_deflection / 0.023056 - 1.0).abs() <= 0.1);
}

#[test]
fn default_damping_20_periods_without_particle_disorder() {
    let model = SaintVenantKirchhoff::new(plate_material()).unwrap();
    let r = oscillating_plate(6, 0.01, model, ElasticParams::default(), 20.0, 25).unwrap();
    println!(
        "6 across, default damping, 20 periods: min distance {:.3} dx, energy ratio {:.4}, \
         period {:.5} s, {:?}",
        r.min_distance, r.energy_ratio, r.period, r.cost
    );
    assert!(r.min_distance >= 0.5, "min distance {} dx", r.min_distance);
    // The damping removes energy but does not kill the physical mode.
    assert!(
        r.energy_ratio < 1.0 && r.energy_ratio > 0.5,
        "{}",
        r.energy_ratio
    );
}

#[test]
fn large_deformation_neo_hookean_stays_stable_for_10_periods() {
    let model = NeoHookean::new(plate_material()).unwrap();
    let r = oscillating_plate(6, 0.05, model, ElasticParams::default(), 10.0, 25).unwrap();
    println!(
        "6 across, V_f = 0.05, Neo-Hookean, 10 periods: max deflection {:.4} m = {:.2} L, \
         min det F {:.3}, min distance {:.3} dx, period {:.4} s, {:?}",
        r.max_deflection,
        r.max_deflection / PLATE_LENGTH,
        r.min_det_f,
        r.min_distance,
        r.period,
        r.cost
    );
    assert!(
        r.max_deflection >= 0.3 * PLATE_LENGTH,
        "{}",
        r.max_deflection
    );
    assert!(r.min_det_f > 0.0);
    assert!(r.min_distance >= 0.5);
}

/// Without hourglass control and damping, the quadratic gradient (`GradientOrder::Quadratic`)
/// against the linear one on the plate at 4 and 6 across, two periods:
/// - the linear gradient's bending is soft where the support is one-sided, at the plate's
///   surfaces (measured +34.2% and +15.9% in period); the quadratic gradient removes that
///   error (+9.4% and +5.5%: what is left falls with Δx, the clamp's first-order part and a
///   second-order part, `docs/validation/elastic.md`), so it must be below half the linear
///   one at both resolutions;
/// - at 0.9 of its own critical sub-step (shorter than the linear gradient's) the scheme
///   stays symplectic and stable: the energy drift (measured 2.9e-5 and 1.3e-5 over these two
///   periods; 1.8e-6 and 7.6e-7 at the former, 3.9 times shorter sub-step) must stay below
///   1e-4; an unstable step grows it without bound.
#[test]
fn quadratic_gradient_halves_the_bending_error_and_conserves_energy() {
    for n in [4, 6] {
        let run = |gradient| {
            let params = ElasticParams {
                kelvin_voigt: 0.0,
                hourglass: 0.0,
                gradient,
                ..ElasticParams::default()
            };
            let model = SaintVenantKirchhoff::new(plate_material()).unwrap();
            oscillating_plate(n, 0.01, model, params, 2.0, 50).unwrap()
        };
        let (linear, quadratic) = (run(GradientOrder::Linear), run(GradientOrder::Quadratic));
        let error = |r: &floe_elastic::cases::PlateRun| r.period / THEORY_PERIOD - 1.0;
        println!(
            "{n} across, alpha = 0, no damping: period error linear {:+.2}%, quadratic {:+.2}%; \
             quadratic energy drift {:.2e}, {} sub-steps against {}",
            100.0 * error(&linear),
            100.0 * error(&quadratic),
            quadratic.energy_drift,
            quadratic.cost.substeps,
            linear.cost.substeps
        );
        assert!(
            error(&quadratic).abs() < 0.5 * error(&linear).abs(),
            "{n} across: quadratic {} vs linear {}",
            error(&quadratic),
            error(&linear)
        );
        assert!(
            quadratic.energy_drift < 1e-4,
            "{n} across: drift {}",
            quadratic.energy_drift
        );
    }
}

/// The clamp face (`ClampModel::Face`) with the quadratic gradient and its hourglass control
/// (α = 5), 6 across, two periods without damping: the period within the 5% of the default
/// scheme's test (measured +2.84% over three periods, against +4.74% with the clamped
/// particles as samples), the energy conserved (drift below 1e-4; measured 1.5e-5, 8e-7 at the former 4.1 times shorter sub-step), and no
/// particle collapse at the face (closest pair at least 0.9 Δx; without hourglass control
/// the particles in front of the face fell to 0.58 Δx).
#[test]
fn clamp_face_with_quadratic_hourglass_control_is_accurate_and_stable() {
    let params = ElasticParams {
        kelvin_voigt: 0.0,
        gradient: GradientOrder::Quadratic,
        clamp: ClampModel::Face,
        ..ElasticParams::default()
    };
    let model = SaintVenantKirchhoff::new(plate_material()).unwrap();
    let r = oscillating_plate(6, 0.01, model, params, 2.0, 50).unwrap();
    let error = r.period / THEORY_PERIOD - 1.0;
    println!(
        "6 across, quadratic gradient, clamp face, alpha = 5, no damping: period error \
         {:+.2}%, energy drift {:.2e}, min distance {:.3} dx, {:?}",
        100.0 * error,
        r.energy_drift,
        r.min_distance,
        r.cost
    );
    assert!(error.abs() <= 0.05, "period error {error}");
    assert!(r.energy_drift < 1e-4, "drift {}", r.energy_drift);
    assert!(r.min_distance >= 0.9, "min distance {} dx", r.min_distance);
}
