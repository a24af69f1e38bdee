//! The cavitation limit of the pressure ([`FluidParams::cavitation_pressure`]).

use floe_isph::cases::tank_at_rest;
use floe_isph::{Boundary, CAVITATION_PRESSURE, ConjugateGradient, Error, FluidParams, Isph};
use floe_kernel::{CubicSpline, Periodicity};

/// One step of a 1 m × 0.5 m tank of water (20 particles over the depth) from rest under
/// gravity turned upwards, with the given cavitation limit: the water is pulled off the
/// floor, and the PPE puts it under tension, `P = ρ g (y − y_s)` below the free surface
/// `y_s` (−4.9 kPa at the floor). Returns the fluid's pressures and the step's count of
/// limited particles.
fn pulled_off_the_floor(limit: f64) -> (Vec<f64>, usize) {
    let (depth, n) = (0.5, 20);
    let dx = depth / n as f64;
    let (_, mut fluid, walls) =
        tank_at_rest::<2>(1.0, depth, n, Box::new(ConjugateGradient::default())).unwrap();
    let mut params = FluidParams::<2>::water();
    params.gravity[1] = 9.81;
    params.cavitation_pressure = limit;
    let mut isph = Isph::new(
        CubicSpline::<2>::new(1.3 * dx).unwrap(),
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
    .unwrap();
    let mut wall_pressure = vec![0.0; walls.len()];
    let mut bounds = [Boundary {
        particles: &walls,
        acceleration: None,
        pressure: &mut wall_pressure,
    }];
    let dt = isph.stable_dt(&fluid);
    let report = isph.step(&mut fluid, &mut bounds, dt).unwrap();
    (fluid.pressure, report.cavitating)
}

/// Unlimited, the tension follows the hydrostatic law with its sign turned: at the lowest
/// particles, half a spacing above the floor, `−ρ g (y_s − y)` with `y_s` the free-surface
/// particles' centres, half a spacing below the water's top: `−ρ g (d − Δx)` = −4.66 kPa,
/// within 2% (measured −4 659.8 Pa); with a limit of −2 kPa every pressure is the
/// unlimited one raised to the limit, exactly (the limit acts after the solve, on the same
/// system), and the step counts the particles it raised; at water's own limit (20 °C:
/// −99 kPa) this tension is left alone, bit for bit. The default is no limit.
#[test]
fn the_cavitation_limit_raises_tension_below_it_and_nothing_else() {
    let (free, none) = pulled_off_the_floor(f64::NEG_INFINITY);
    assert_eq!(none, 0);
    let lowest = free.iter().copied().fold(f64::INFINITY, f64::min);
    let hydrostatic = -1000.0 * 9.81 * (0.5 - 0.5 / 20.0);
    assert!(
        (lowest / hydrostatic - 1.0).abs() <= 0.02,
        "lowest unlimited pressure {lowest} Pa against {hydrostatic} Pa"
    );
    let limit = -2.0e3;
    let (limited, count) = pulled_off_the_floor(limit);
    let below = free.iter().filter(|&&p| p < limit).count();
    println!(
        "lowest unlimited pressure {lowest:.1} Pa; {below} of {} particles below {limit} Pa, \
         {count} limited",
        free.len()
    );
    assert!(below > 0 && count == below);
    for (p, q) in free.iter().zip(&limited) {
        assert_eq!(*q, p.max(limit));
    }
    let (water, count) = pulled_off_the_floor(CAVITATION_PRESSURE);
    assert_eq!((water, count), (free, 0));
    assert_eq!(
        FluidParams::<2>::water().cavitation_pressure,
        f64::NEG_INFINITY
    );
}

/// A cavitation limit that is not a tension (≥ 0) or not a number is refused by name.
#[test]
fn a_cavitation_limit_must_be_a_tension() {
    for bad in [0.0, 1.0e3, f64::NAN, f64::INFINITY] {
        let mut params = FluidParams::<2>::water();
        params.cavitation_pressure = bad;
        match params.validate() {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "cavitation_pressure"),
            other => panic!("{bad}: {other:?}"),
        }
    }
}
