//! Body-force-driven Poiseuille flow (Morris, Fox & Zhu 1997): steady profile.

use floe_isph::cases::poiseuille;

#[test]
fn poiseuille_steady_profile() {
    // Steady state: the slowest transient decays as exp(-π² ν t / L²), below 1e-4 at t = 1 s.
    let r = poiseuille(20, 1.0).unwrap();
    println!(
        "Poiseuille, 20 particles across: L2 error {:.3e}, {:?}",
        r.profile_l2, r.cost
    );
    assert!(r.profile_l2 <= 0.01, "profile error {}", r.profile_l2);
}
