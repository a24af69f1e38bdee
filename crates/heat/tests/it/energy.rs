//! Energy: total enthalpy of an insulated two-material box (water beside melting ice,
//! adiabatic walls) conserved to 1e-12 relative over 10⁴ steps, explicit and implicit.

use floe_heat::cases::insulated_box;
use floe_heat::{ImplicitParams, Integrator, Laplacian};

#[test]
fn explicit_conserves_energy_over_ten_thousand_steps() {
    let r = insulated_box(Integrator::Explicit, Laplacian::Plain, 10_000, 1.0).unwrap();
    println!("explicit: {r:?}");
    assert!(r.worst_drift <= 1e-12, "drift {}", r.worst_drift);
    // Heat did flow: part of the ice melted.
    assert!(r.ice_liquid_fraction > 0.05);
}

#[test]
fn implicit_conserves_energy_over_ten_thousand_steps() {
    let r = insulated_box(
        Integrator::Implicit(ImplicitParams::default()),
        Laplacian::Plain,
        10_000,
        10.0,
    )
    .unwrap();
    println!("implicit: {r:?}");
    assert!(r.worst_drift <= 1e-12, "drift {}", r.worst_drift);
    assert!(r.ice_liquid_fraction > 0.05);
}

/// The renormalised operator is symmetrised pairwise and conserves energy as well.
#[test]
fn renormalised_conserves_energy() {
    let r = insulated_box(Integrator::Explicit, Laplacian::RENORMALISED, 2_000, 1.0).unwrap();
    assert!(r.worst_drift <= 1e-12, "drift {}", r.worst_drift);
}
