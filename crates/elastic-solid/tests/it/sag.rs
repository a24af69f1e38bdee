//! Static sag of a clamped beam under its own weight against Euler–Bernoulli,
//! `δ = q L⁴ / (8 E' I)` with the plane-strain modulus `E' = E/(1 − ν²)`.

use floe_elastic::cases::{PLATE_LENGTH, PLATE_THICKNESS, cantilever_sag};
use floe_elastic::{ElasticParams, Material, SaintVenantKirchhoff};

#[test]
fn clamped_beam_settles_to_the_euler_bernoulli_sag() {
    // The plate of Gray et al. made 10× stiffer (E = 20 MPa) so that the sag is small
    // (≈ 1.2% of L) and linear theory applies.
    let material = Material::new(2e7, 0.3975, 1000.0).unwrap();
    let r = cantilever_sag(
        6,
        PLATE_LENGTH,
        PLATE_THICKNESS,
        SaintVenantKirchhoff::new(material).unwrap(),
        ElasticParams::with_gravity(),
        6.0,
    )
    .unwrap();
    let err = r.deflection / r.theory - 1.0;
    println!(
        "sag, 6 across: {:.4e} m vs {:.4e} m ({:+.2}%), residual speed {:.1e} m/s, {:?}",
        r.deflection,
        r.theory,
        100.0 * err,
        r.residual_speed,
        r.cost
    );
    // Settled: the residual speed is tiny against the sag over a period (δ ω ≈ 0.2 m/s).
    assert!(
        r.residual_speed < 1e-4,
        "residual speed {}",
        r.residual_speed
    );
    assert!(err.abs() <= 0.05, "sag error {err}");
    // Clapeyron: at equilibrium of a linear elastic body the stored energy is half the work
    // of the load, here −½ ΔE_pot (up to the small geometric nonlinearity of a 1.2% sag).
    let last = r.samples.last().unwrap();
    let clapeyron = (last.strain + last.hourglass) / (-0.5 * last.potential);
    println!("stored energy / (−½ ΔE_pot) = {clapeyron:.6}");
    assert!((clapeyron - 1.0).abs() <= 1e-3, "{clapeyron}");
}
