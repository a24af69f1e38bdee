//! Dam break of a square column (n² = 1) against Martin & Moyce (1952).

use floe_isph::FluidParams;
use floe_isph::cases::{front_error, martin_moyce, reference_points};

/// Reference `(T, Z)` from `tests/reference/damBreak_MartinMoyce1952_n2eq1_front.csv`.
fn reference() -> Vec<(f64, f64)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference/damBreak_MartinMoyce1952_n2eq1_front.csv"
    );
    reference_points(&std::fs::read_to_string(path).unwrap())
}

/// Surge front for T ≤ 3.3 at 20 particles across (the CI resolution): the run completes,
/// the RMS error in Z is ≤ 10% with a release shift of at most 0.3 in T (reported; the
/// column is released at once here, the experiment's gate took a finite time to open), and
/// the mechanical energy `Σ m (|u|²/2 + g y)` never rises more than 1% above its initial
/// value (a viscous flow between walls at rest can only lose it; the allowance covers the
/// first-order time-integration error of the gravity work; measured: at most +0.02%).
/// Before the stable divergence (`floe_isph::Divergence`) this case
/// blew up at T ≈ 2 with its energy multiplied.
#[test]
fn martin_moyce_surge_front() {
    let reference = reference();
    let (mut e0, mut e_max) = (None, f64::MIN);
    let r = martin_moyce(0.2, 20, 3.35, FluidParams::water(), |_, f| {
        let p = &f.particles;
        let e: f64 = (0..p.len())
            .map(|i| p.mass[i] * (0.5 * p.velocity[i].norm_squared() + 9.81 * p.position[i][1]))
            .sum();
        e0.get_or_insert(e);
        e_max = e_max.max(e);
    })
    .unwrap();
    assert!(r.stopped.is_none(), "stopped: {:?}", r.stopped);
    let (shift, best) = front_error(&r.history, &reference, 0.3);
    let e0 = e0.unwrap();
    println!(
        "Martin & Moyce, 20 across: RMS {:.3e} unshifted, {best:.3e} with shift {shift:+.2}; \
         energy max/initial {:.5}; {:?}",
        front_error(&r.history, &reference, 0.0).1,
        e_max / e0,
        r.cost
    );
    assert!(best <= 0.10, "surge front RMS error {best}");
    assert!(e_max <= 1.01 * e0, "energy grew from {e0} to {e_max} J");
}
