//! Contact of a structure with the walls ([`wall_contact_force`](floe_coupling::wall_contact_force)):
//! a rigid box twice as dense as water, released on the floor of a tank, rests there.

use floe_coupling::CouplingIterations;
use floe_coupling::cases::{FloatingBox, floating_box};
use floe_isph::PpeSource;

/// The box of `tests/it/floating_box.rs` (0.2 m × 0.1 m, 0.6 m wide tank, 0.2 m of water, 20
/// particles over the depth, Δx = 1 cm) at density ratio 2, released with its bottom on the
/// floor, for 1 s. With a contact too soft to hold it (`ω_c Δt = 0.2`, scaled by the particle
/// mass instead of `M / n_c`) it fell through the floor's three wall layers within 0.1 s.
/// With it:
/// - it never sinks into the floor by more than half a spacing (the contact's static sinking
///   is `g_eff/ω_c²`, ≈ 0.3 Δx here);
/// - at rest over t ∈ [0.5, 1] s the forces on it balance its weight: wall contact plus
///   fluid force (downward: the water above it, none below) equals the weight within 2%, as
///   the box's momentum does not change.
#[test]
fn a_heavy_box_rests_on_the_floor() {
    let dx = 0.01;
    let run = floating_box(&FloatingBox {
        tank_width: 0.6,
        depth: 0.2,
        size: (0.2, 0.1),
        density_ratio: 2.0,
        initial_draft: 0.2,
        n_depth: 20,
        t_end: 1.0,
        free: true,
        relaxation: 1.0,
        coupling: CouplingIterations::default(),
        sway: None,
        lid: None,
        cavitation_pressure: f64::NEG_INFINITY,
        source: PpeSource::DivergenceFree,
        max_dt: f64::INFINITY,
    })
    .expect("the run");
    let deepest = run
        .samples
        .iter()
        .map(|s| s.bottom)
        .fold(f64::INFINITY, f64::min);
    assert!(
        deepest > -0.5 * dx,
        "the box sank {:.2} Δx into the floor",
        -deepest / dx
    );
    let late: Vec<_> = run.samples.iter().filter(|s| s.t >= 0.5).collect();
    let balance = late
        .iter()
        .map(|s| s.contact_over_weight + s.force_over_weight)
        .sum::<f64>()
        / late.len() as f64;
    println!(
        "deepest {:.3} Δx; (contact + fluid) / weight = {balance:.4}",
        -deepest / dx
    );
    assert!(
        (balance - 1.0).abs() < 0.02,
        "(contact + fluid) / weight = {balance}"
    );
}
