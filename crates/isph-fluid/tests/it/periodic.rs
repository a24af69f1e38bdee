//! Periodic flows without walls: momentum conservation and the Taylor–Green vortex.

use floe_isph::cases::{momentum_drift, taylor_green};

/// With the symmetric pressure gradient every pair force is antisymmetric: total momentum
/// is conserved to round-off over 100 steps.
#[test]
fn momentum_conserved_in_periodic_box() {
    let drift = momentum_drift(24, 100).unwrap();
    println!("momentum drift {drift:.3e} of Σ m|u| after 100 steps");
    assert!(drift <= 1e-12, "momentum drift {drift}");
}

/// Taylor–Green vortex, Re = 100, 50 × 50: kinetic energy against `exp(-16π² t/Re)` to
/// `t = 1` within 5% (`tests/reference/taylorGreen2D_Re100_decay.csv`).
#[test]
fn taylor_green_decay() {
    let r = taylor_green(50, 100.0, 1.0).unwrap();
    println!(
        "Taylor-Green 50x50: worst KE error {:.3e}, {:?}",
        r.worst_ke_error, r.cost
    );
    assert!(
        r.worst_ke_error <= 0.05,
        "kinetic energy error {}",
        r.worst_ke_error
    );
    // The analytic decay itself, against the reference table at t = 1: KE/KE₀ = e^{-16π²/100}.
    let (t, _, exact) = *r.history.last().unwrap();
    assert!((t - 1.0).abs() < 1e-9 && (exact - 5.153825e-2 / 0.25).abs() < 1e-6);
}
