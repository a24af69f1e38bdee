//! Hydrostatic tank: after 10 s the pressure is `ρ g (depth)` and the water at rest.

use floe_isph::cases::{Hydrostatic, hydrostatic_tank};
use floe_isph::{ConjugateGradient, SparseCholesky};

/// The acceptance checks: pressure L2 error within `tolerance`, speed ≤ 1e-3 √(gH), no
/// free-surface particle below the surface layer.
fn check(label: &str, r: &Hydrostatic, tolerance: f64) {
    println!("{label}: {r:?}");
    assert!(
        r.pressure_l2 <= tolerance,
        "{label}: pressure L2 error {}",
        r.pressure_l2
    );
    assert!(
        r.max_speed <= 1e-3,
        "{label}: max speed {} sqrt(gH)",
        r.max_speed
    );
    assert!(
        r.lowest_surface < 1.0,
        "{label}: a free-surface particle {} dx low",
        r.lowest_surface
    );
}

#[test]
fn hydrostatic_tank_2d() {
    let r = hydrostatic_tank::<2>(1.0, 1.0, 40, 10.0, Box::new(ConjugateGradient::default()));
    check("2-D", &r.unwrap(), 0.01);
}

#[test]
fn hydrostatic_tank_3d() {
    let r = hydrostatic_tank::<3>(0.3, 0.3, 12, 10.0, Box::new(ConjugateGradient::default()));
    check("3-D", &r.unwrap(), 0.02);
}

/// The direct solver (the reference) gives the same state, to the digits the iterative
/// tolerance allows: a relative residual of 1e-8 bounds the relative pressure error by
/// `κ · 1e-8`, with `κ ≲ 1e4` for the SPH Laplacian of this 20 × 20 tank (`κ ~ (2 n/π)²`
/// times the stencil's spread of eigenvalues), so the two pressure errors may differ by
/// 1e-4. (At rest the warm-started CG stops at once once the right-hand side is steady, so
/// its pressure keeps the accuracy of its first solves; measured difference 2.5e-5.)
#[test]
fn direct_and_iterative_solvers_agree() {
    let cg =
        hydrostatic_tank::<2>(0.5, 0.5, 20, 1.0, Box::new(ConjugateGradient::default())).unwrap();
    let llt = hydrostatic_tank::<2>(0.5, 0.5, 20, 1.0, Box::new(SparseCholesky)).unwrap();
    check("LLT", &llt, 0.01);
    assert!(
        (cg.pressure_l2 - llt.pressure_l2).abs() <= 1e-4,
        "{} vs {}",
        cg.pressure_l2,
        llt.pressure_l2
    );
}
