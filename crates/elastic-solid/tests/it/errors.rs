//! Invalid input and run-time failures are typed errors naming the value or the particle,
//! never panics.

use floe_elastic::{
    Constraint, ElasticBody, ElasticParams, Error, Material, NeoHookean, RigidBody,
    SaintVenantKirchhoff, Structure,
};
use floe_kernel::{CubicSpline, Vector, lattice};

#[test]
fn invalid_materials_are_rejected() {
    for (e, nu, rho, name) in [
        (0.0, 0.3, 917.0, "youngs_modulus"),
        (-1e8, 0.3, 917.0, "youngs_modulus"),
        (f64::NAN, 0.3, 917.0, "youngs_modulus"),
        (1e8, 0.5, 917.0, "poisson_ratio"),
        (1e8, -1.0, 917.0, "poisson_ratio"),
        (1e8, 0.7, 917.0, "poisson_ratio"),
        (1e8, 0.3, 0.0, "density"),
        (1e8, 0.3, -5.0, "density"),
    ] {
        match Material::new(e, nu, rho) {
            Err(Error::InvalidMaterial { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{e} {nu} {rho}: {other:?}"),
        }
        let m = Material {
            youngs_modulus: e,
            poisson_ratio: nu,
            density: rho,
        };
        assert!(SaintVenantKirchhoff::new(m).is_err());
        assert!(NeoHookean::new(m).is_err());
    }
    let msg = Material::new(1e8, 0.5, 917.0).unwrap_err().to_string();
    assert_eq!(
        msg,
        "material constant `poisson_ratio` = 0.5 is invalid: Poisson's ratio must lie in (-1, 0.5)"
    );
}

fn body(
    points: Vec<Vector<2>>,
) -> floe_elastic::Result<ElasticBody<CubicSpline<2>, SaintVenantKirchhoff, 2>> {
    ElasticBody::from_lattice(
        points,
        0.01,
        SaintVenantKirchhoff::new(Material::sea_ice()).unwrap(),
        CubicSpline::<2>::new(0.013).unwrap(),
        ElasticParams::default(),
    )
}

fn block() -> Vec<Vector<2>> {
    lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.1, 0.05), 0.01).unwrap()
}

#[test]
fn empty_bodies_and_bad_particles_are_rejected() {
    assert!(matches!(body(Vec::new()), Err(Error::EmptyBody { .. })));
    assert!(matches!(
        RigidBody::<2>::new(
            Vec::new(),
            Vec::new(),
            917.0,
            Constraint::Free,
            Vector::zeros()
        ),
        Err(Error::EmptyBody { .. })
    ));
    let mut p = block();
    p[3][1] = f64::NAN;
    assert!(matches!(
        body(p),
        Err(Error::InvalidParticle { particle: 3, .. })
    ));
    assert!(matches!(
        RigidBody::<2>::from_lattice(block(), 0.01, 0.0, Constraint::Free, Vector::zeros()),
        Err(Error::InvalidMaterial {
            name: "density",
            ..
        })
    ));
    let bad = ElasticParams::<2> {
        step_fraction: 2.0,
        ..ElasticParams::default()
    };
    assert!(matches!(
        ElasticBody::from_lattice(
            block(),
            0.01,
            SaintVenantKirchhoff::new(Material::sea_ice()).unwrap(),
            CubicSpline::<2>::new(0.013).unwrap(),
            bad
        ),
        Err(Error::InvalidParameter {
            name: "step_fraction",
            ..
        })
    ));
}

#[test]
fn inverted_element_names_the_particle() {
    let mut b = body(block()).unwrap();
    // Flip the right part of the block upside down: its particles have det F = -1.
    let reference = b.reference_positions().to_vec();
    for (x, x0) in b.positions_mut().iter_mut().zip(&reference) {
        if x0[0] > 0.06 {
            x[1] = 0.05 - x0[1];
        }
    }
    match b.update_stress() {
        Err(Error::InvertedElement {
            particle, det, f, ..
        }) => {
            assert!(det <= 0.0);
            assert_eq!(det, f[0] * f[3] - f[1] * f[2]);
            // In the flipped part or within a kernel support (0.026 m) of it.
            assert!(reference[particle][0] > 0.06 - 0.026, "particle {particle}");
            // No particle of lower index is in the flipped part.
            assert!((0..particle).all(|i| reference[i][0] <= 0.06 || reference[i][1] > 0.005));
        }
        other => panic!("{other:?}"),
    }
    // A mirrored body has det F = -1 everywhere: particle 0 is named.
    let mut b = body(block()).unwrap();
    for x in b.positions_mut() {
        x[0] = -x[0];
    }
    assert!(matches!(
        b.update_stress(),
        Err(Error::InvertedElement { particle: 0, .. })
    ));
}

#[test]
fn nan_state_and_bad_requests_are_errors() {
    let mut b = body(block()).unwrap();
    b.positions_mut()[11][0] = f64::NAN;
    match b.advance(1e-5) {
        Err(Error::NonFinite { particle, .. }) => {
            assert!(particle == 11 || b.reference_neighbours(11).contains(&(particle as u32)))
        }
        other => panic!("{other:?}"),
    }
    let mut b = body(block()).unwrap();
    b.external_forces_mut()[4] = Vector::<2>::new(f64::INFINITY, 0.0);
    assert!(matches!(
        b.advance(1e-5),
        Err(Error::NonFinite { particle: 4, .. })
    ));
    let mut b = body(block()).unwrap();
    assert!(matches!(
        b.advance(-1.0),
        Err(Error::InvalidParameter { name: "dt", .. })
    ));
    let n = b.len();
    assert!(matches!(
        b.remove_particles(&[1, n]),
        Err(Error::IndexOutOfRange { index, .. }) if index == n
    ));
    assert_eq!(b.len(), n);
    let all: Vec<usize> = (0..n).collect();
    assert!(matches!(
        b.remove_particles(&all),
        Err(Error::EmptyBody { .. })
    ));
    let mut r =
        RigidBody::from_lattice(block(), 0.01, 917.0, Constraint::Free, Vector::zeros()).unwrap();
    assert!(matches!(
        r.remove_particles(&all),
        Err(Error::EmptyBody { .. })
    ));
    assert!(matches!(
        r.advance(f64::NAN),
        Err(Error::InvalidParameter { .. })
    ));
}
