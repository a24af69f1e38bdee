//! Two materials in contact (ice-like and water-like, no phase change): the interface
//! temperature against the analytic contact temperature `(e₁T₁ + e₂T₂)/(e₁ + e₂)`.

use floe_heat::cases::contact;
use floe_heat::{ConductivityMean, Laplacian};

#[test]
fn interface_temperature_within_2_percent_harmonic_and_arithmetic() {
    for mean in [ConductivityMean::Harmonic, ConductivityMean::Arithmetic] {
        let r = contact(20, mean, Laplacian::Plain).unwrap();
        println!(
            "{mean:?}: interface {:.4} °C, analytic {:.4} °C, error {:.3e} of T1 - T2, profile L2 {:.3e}",
            r.interface, r.analytic, r.relative_error, r.profile_l2
        );
        assert!(r.relative_error <= 0.02, "{mean:?}: {}", r.relative_error);
        assert!(r.profile_l2 <= 0.02, "{mean:?}: profile {}", r.profile_l2);
    }
}

/// The harmonic mean is flux-continuous at the interface: it is closer to the analytic
/// contact temperature than the paper's arithmetic mean.
#[test]
fn harmonic_mean_beats_arithmetic_at_the_interface() {
    let h = contact(20, ConductivityMean::Harmonic, Laplacian::Plain).unwrap();
    let a = contact(20, ConductivityMean::Arithmetic, Laplacian::Plain).unwrap();
    assert!(h.relative_error < a.relative_error);
    assert!(h.profile_l2 < a.profile_l2);
}
