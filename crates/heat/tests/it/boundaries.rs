//! Boundary conditions, melting reports and typed errors of the heat solver.

use approx::assert_relative_eq;
use floe_heat::{
    Error, Heat, HeatParams, ImplicitParams, Integrator, MeltingSolid, SinglePhase,
    ThermalBoundary, ThermalMaterial, ThermalSet, total_enthalpy,
};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, lattice};

const DX: f64 = 1e-3;

fn row(lo: f64, hi: f64, rho: f64) -> ParticleSet<1> {
    ParticleSet::from_lattice(
        lattice::fill_box([lo].into(), [hi].into(), DX).unwrap(),
        DX,
        rho,
    )
    .unwrap()
}

fn solver(params: HeatParams) -> Heat<CubicSpline<1>, 1> {
    Heat::new(
        CubicSpline::<1>::new(1.3 * DX).unwrap(),
        params,
        Periodicity::none(),
    )
    .unwrap()
}

#[test]
fn adiabatic_and_fixed_sets_are_never_changed_and_adiabatic_passes_no_heat() {
    let (water, ice) = (SinglePhase::water(), MeltingSolid::ice());
    let body = row(0.0, 0.02, 917.0);
    let hot_wall = row(-0.003, 0.0, 1000.0);
    let insulator = row(0.02, 0.023, 1000.0);
    for integrator in [
        Integrator::Explicit,
        Integrator::Implicit(ImplicitParams::default()),
    ] {
        let run = |with_insulator: bool| {
            let mut e = vec![ice.enthalpy(-5.0, 0.0); body.len()];
            let mut e_hot = vec![water.enthalpy(30.0, 1.0); hot_wall.len()];
            let mut e_ins = vec![water.enthalpy(80.0, 1.0); insulator.len()];
            let (hot0, ins0) = (e_hot.clone(), e_ins.clone());
            let mut heat = solver(HeatParams {
                integrator,
                ..HeatParams::default()
            });
            let mut sets = vec![
                ThermalSet::new(&body, &mut e, &ice),
                ThermalSet::new(&hot_wall, &mut e_hot, &water)
                    .with_boundary(ThermalBoundary::FixedTemperature),
            ];
            if with_insulator {
                sets.push(
                    ThermalSet::new(&insulator, &mut e_ins, &water)
                        .with_boundary(ThermalBoundary::Adiabatic),
                );
            }
            let r = heat.step(&mut sets, 5.0).unwrap();
            // Heat entered from the fixed set: the ice next to it warmed.
            assert!(r.energy_change > 0.0);
            assert!(sets[0].temperature(0) > -5.0);
            assert_eq!(sets[1].enthalpy, &hot0[..]);
            if with_insulator {
                assert_eq!(sets[2].enthalpy, &ins0[..]);
            }
            drop(sets);
            e
        };
        // The 80 °C adiabatic set next to the far end changes nothing.
        assert_eq!(run(true), run(false), "{integrator:?}");
    }
}

#[test]
fn prescribed_heat_input_enters_exactly_and_melting_is_reported() {
    let ice = MeltingSolid::ice();
    let body = row(0.0, 0.01, 917.0);
    let mut e = vec![ice.enthalpy(-0.5, 0.0); body.len()];
    // A flux of 2e5 W/m² into the first particle (1-D: the area is 1).
    let mut q = vec![0.0; body.len()];
    q[0] = 2e5;
    let mut heat = solver(HeatParams::default());
    let mut sets = [ThermalSet::new(&body, &mut e, &ice).with_heat_input(&q)];
    let e0 = total_enthalpy(&sets);
    let mut melted_seen = false;
    let mut last = None;
    for _ in 0..40 {
        let r = heat.step(&mut sets, 0.1).unwrap();
        assert_relative_eq!(r.heat_input, 2e5 * 0.1, max_relative = 1e-12);
        assert_relative_eq!(r.energy_change, r.heat_input, max_relative = 1e-9);
        melted_seen |= r.melted_particles > 0;
        last = Some(r);
    }
    let r = last.unwrap();
    assert_relative_eq!(total_enthalpy(&sets) - e0, 2e5 * 4.0, max_relative = 1e-9);
    assert!(melted_seen);
    assert!(heat.melted().iter().all(|p| p.set == 0));
    assert!(heat.melted().iter().any(|p| p.particle == 0));
    // Melted mass = Σ m min(φ, 1), plus what the coupling has already converted.
    let expected: f64 = (0..body.len())
        .map(|i| body.mass[i] * ice.liquid_fraction(sets[0].enthalpy[i]))
        .sum();
    assert_relative_eq!(r.melted_mass, expected, max_relative = 1e-12);
    heat.record_converted_mass(0.5);
    let r2 = heat.step(&mut sets, 1e-3).unwrap();
    assert!(r2.melted_mass > expected + 0.5 - 1e-9);
}

#[test]
fn bad_input_is_a_typed_error_naming_set_particle_and_value() {
    let (water, ice) = (SinglePhase::water(), MeltingSolid::ice());
    let body = row(0.0, 0.01, 917.0);
    let mut e = vec![ice.enthalpy(-1.0, 0.0); body.len()];

    // ρ ≤ 0.
    let mut bad = body.clone();
    bad.density[3] = 0.0;
    let mut heat = solver(HeatParams::default());
    let err = heat
        .step(&mut [ThermalSet::new(&bad, &mut e, &ice)], 1.0)
        .unwrap_err();
    assert_eq!(
        err,
        Error::NonPositive {
            set: 0,
            particle: 3,
            what: "density",
            value: 0.0
        }
    );
    assert_eq!(
        err.to_string(),
        "set 0, particle 3: density = 0 is invalid: it must be finite and > 0"
    );

    // NaN enthalpy (a NaN temperature).
    let mut e_nan = e.clone();
    e_nan[5] = f64::NAN;
    let err = heat
        .step(&mut [ThermalSet::new(&body, &mut e_nan, &ice)], 1.0)
        .unwrap_err();
    assert!(matches!(
        err,
        Error::NonFinite {
            set: 0,
            particle: 5,
            what: "enthalpy",
            ..
        }
    ));

    // A step above the explicit limit without sub-stepping.
    let mut strict = solver(HeatParams {
        substep: false,
        ..HeatParams::default()
    });
    let mut sets = [ThermalSet::new(&body, &mut e, &ice)];
    let (limit, _) = strict.stable_dt(&sets).unwrap();
    let err = strict.step(&mut sets, 2.0 * limit).unwrap_err();
    assert!(
        matches!(err, Error::StepAboveLimit { dt, limit: l, .. } if dt == 2.0 * limit && l == limit),
        "{err:?}"
    );
    assert!(strict.step(&mut sets, limit).is_ok());

    // Non-positive or NaN step, mismatched lengths, a bad heat input.
    assert_eq!(
        strict.step(&mut sets, 0.0).unwrap_err(),
        Error::InvalidStep { dt: 0.0 }
    );
    assert!(matches!(
        strict.step(&mut sets, f64::NAN),
        Err(Error::InvalidStep { .. })
    ));
    let mut short = vec![0.0; body.len() - 1];
    assert!(matches!(
        strict.step(&mut [ThermalSet::new(&body, &mut short, &water)], 1e-3),
        Err(Error::LengthMismatch {
            set: 0,
            what: "enthalpies",
            ..
        })
    ));
    let q = vec![f64::INFINITY; body.len()];
    assert!(matches!(
        strict.step(
            &mut [ThermalSet::new(&body, &mut e, &ice).with_heat_input(&q)],
            1e-3
        ),
        Err(Error::NonFinite {
            what: "heat input",
            particle: 0,
            ..
        })
    ));

    // Non-physical parameters.
    for params in [
        HeatParams {
            eta: 0.0,
            ..HeatParams::default()
        },
        HeatParams {
            stability: -1.0,
            ..HeatParams::default()
        },
    ] {
        assert!(matches!(
            Heat::new(
                CubicSpline::<1>::new(DX).unwrap(),
                params,
                Periodicity::none()
            ),
            Err(Error::InvalidParameter { .. })
        ));
    }
}

/// Same input, same thread count: bit-identical output; and the parallel path (≥ 4096
/// particles) equals the sequential one of a single thread.
#[test]
fn results_do_not_depend_on_the_thread_count() {
    let water = SinglePhase::water();
    let pts = lattice::fill_box::<2>([0.0, 0.0].into(), [0.08, 0.08].into(), DX).unwrap();
    let body = ParticleSet::<2>::from_lattice(pts, DX, 1000.0).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut e: Vec<f64> = body
                .position
                .iter()
                .map(|x| water.enthalpy(10.0 + 100.0 * x[0] * x[1], 1.0))
                .collect();
            let mut heat = Heat::new(
                CubicSpline::<2>::new(1.3 * DX).unwrap(),
                HeatParams::default(),
                Periodicity::none(),
            )
            .unwrap();
            let mut sets = [ThermalSet::new(&body, &mut e, &water)];
            heat.step(&mut sets, 2.0).unwrap();
            e
        })
    };
    assert!(body.len() >= 4096);
    assert_eq!(run(1), run(2));
}
