//! The facade's error type carries each crate's errors with their messages intact.

use floe::kernel::{CellGrid, Periodicity, Vector};

#[test]
fn kernel_errors_pass_through_the_facade_naming_the_particle() {
    let run = || -> Result<(), floe::Error> {
        let mut grid = CellGrid::<2>::new(0.1, Periodicity::none())?;
        let x = [Vector::<2>::zeros(), Vector::<2>::new(f64::NAN, 1.0)];
        grid.build(&x)?;
        Ok(())
    };
    let err = run().unwrap_err();
    assert!(matches!(
        err,
        floe::Error::Kernel(floe::kernel::Error::NonFinite { index: 1, .. })
    ));
    assert_eq!(
        err.to_string(),
        "position of particle 1 is not finite: [NaN, 1.0]"
    );
}

#[test]
fn heat_errors_pass_through_the_facade() {
    let run = || -> Result<(), floe::Error> {
        floe::heat::MeltingSolid::new("ice", (2050.0, 2.22), (4182.0, 0.598), 0.0, -1.0)?;
        Ok(())
    };
    let err = run().unwrap_err();
    assert!(matches!(
        err,
        floe::Error::Heat(floe::heat::Error::InvalidMaterial {
            property: "latent heat",
            ..
        })
    ));
    assert_eq!(
        err.to_string(),
        "material `ice`: latent heat = -1 is invalid: it must be finite and >= 0"
    );
}

#[test]
fn elastic_errors_pass_through_the_facade() {
    let err: floe::Error = floe::elastic::Material::new(1e8, 0.5, 917.0)
        .unwrap_err()
        .into();
    assert!(matches!(
        err,
        floe::Error::Elastic(floe::elastic::Error::InvalidMaterial {
            name: "poisson_ratio",
            ..
        })
    ));
    assert_eq!(
        err.to_string(),
        "material constant `poisson_ratio` = 0.5 is invalid: Poisson's ratio must lie in (-1, 0.5)"
    );
}
