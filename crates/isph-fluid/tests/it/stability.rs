//! Hard stability case: a still tank whose particles start off the lattice.

use floe_isph::cases::disturbed_tank;
use floe_isph::{ArtificialViscosity, FluidParams};

/// 20 particles over 0.5 m of water, every particle displaced by up to 0.2 Δx, 6 s. The
/// displacements release at most their potential energy, which bounds the speeds at the
/// settling scale `√(2 g · 0.2 Δx)` = 0.31 m/s; with the artificial viscosity the largest
/// speed must stay below it for the whole run and the water must come back to rest
/// (largest speed over the last second ≤ 5% of it). Without it the same run becomes
/// unstable at t ≈ 3.6 s (docs: `ArtificialViscosity`).
#[test]
fn disturbed_tank_settles_with_artificial_viscosity() {
    let (depth, n, jitter) = (0.5, 20, 0.2);
    let mut params = FluidParams::<2>::water();
    params.artificial_viscosity = Some(ArtificialViscosity::for_depth(9.81, depth));
    let r = disturbed_tank(1.0, depth, n, jitter, 6.0, params).unwrap();
    assert_eq!(r.stopped, None);
    let settling = (2.0 * 9.81 * jitter * depth / n as f64).sqrt();
    let worst = r.max_speed.iter().map(|m| m.1).fold(0.0, f64::max);
    let last = r
        .max_speed
        .iter()
        .filter(|m| m.0 >= 5.0)
        .map(|m| m.1)
        .fold(0.0, f64::max);
    println!(
        "disturbed tank: worst {worst:.3e} m/s, last second {last:.3e} m/s, settling scale \
         {settling:.3e} m/s; {:?}",
        r.cost
    );
    assert!(worst < settling, "largest speed {worst} m/s");
    assert!(
        last <= 0.05 * settling,
        "speed in the last second {last} m/s"
    );
}

/// A 0.1 m layer (20 over the depth) sliding at 2 m/s over a fixed floor, shifting off,
/// 0.4 s: the exact flow stays parallel and only loses energy to the wall. The kinetic
/// energy must never exceed its value after the first step (to 1e-9 relative, round-off of
/// the sums), and the vertical speeds, set off by the start (the pressure jumps from 0 to
/// hydrostatic in the first step), must not grow: their largest value over the last 0.1 s
/// must not exceed that over the first 0.1 s. With the full wall-relative velocity in the
/// divergence source (the earlier scheme) they grew from 1.1e-2 to 1.5e-2 m/s.
#[test]
fn layer_sliding_over_a_floor_stays_parallel() {
    let speed = 2.0;
    let mut params = FluidParams::<2>::water();
    params.shifting = None;
    let r = floe_isph::cases::sliding_layer(0.1, 20, speed, 0.4, params).unwrap();
    let window = |a: f64, b: f64| {
        r.normal_speed
            .iter()
            .filter(|m| m.0 > a && m.0 <= b)
            .map(|m| m.1)
            .fold(0.0, f64::max)
    };
    let (early, late) = (window(0.0, 0.1), window(0.3, 0.4));
    println!(
        "sliding layer: max |v| {early:.3e} m/s over the first 0.1 s, {late:.3e} m/s over the \
         last; energy growth {:.3e}; {:?}",
        r.energy_growth - 1.0,
        r.cost
    );
    assert_eq!(r.stopped, None);
    assert!(
        late <= early,
        "vertical speeds grew from {early} to {late} m/s"
    );
    assert!(
        r.energy_growth <= 1.0 + 1e-9,
        "energy growth {}",
        r.energy_growth
    );
}
