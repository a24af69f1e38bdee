//! Particle sets, lattice fills and permutations.

use floe_kernel::{Error, ParticleSet, Permutation, Vector, lattice};
use proptest::prelude::*;

proptest! {
    /// Applying a permutation in place equals the gather `new[k] = old[order[k]]`, and
    /// leaves the permutation itself unchanged (it can be applied to every field).
    #[test]
    fn permutation_in_place_equals_gather(order in Just((0..500u32).collect::<Vec<_>>()).prop_shuffle(), len in 0usize..500) {
        let order: Vec<u32> = order.into_iter().filter(|&o| (o as usize) < len).collect();
        let data: Vec<u64> = (0..len as u64).map(|v| v * 7 + 1).collect();
        let expected: Vec<u64> = order.iter().map(|&o| data[o as usize]).collect();
        let mut p = Permutation::new(order.clone()).unwrap();
        let mut got = data.clone();
        p.apply(&mut got).unwrap();
        prop_assert_eq!(&got, &expected);
        prop_assert_eq!(p.as_slice(), &order[..]);
    }

    /// The lattice fill of a box: the right count per axis, spacing Δx, inside the box.
    #[test]
    fn box_fill(nx in 0usize..30, ny in 0usize..30, dx in 1e-3..1.0f64, x0 in -5.0..5.0f64) {
        let lo = Vector::<2>::new(x0, -x0);
        let hi = lo + Vector::<2>::new(nx as f64 * dx, ny as f64 * dx);
        let p = lattice::fill_box(lo, hi, dx).unwrap();
        prop_assert_eq!(p.len(), nx * ny);
        for x in &p {
            prop_assert!((0..2).all(|k| x[k] > lo[k] && x[k] < hi[k]));
        }
        if nx > 1 && ny > 0 {
            prop_assert!(((p[1] - p[0]).norm() - dx).abs() < 1e-9 * dx.max(x0.abs()));
        }
    }
}

#[test]
fn invalid_permutations_are_errors() {
    assert!(matches!(
        Permutation::new(vec![0, 0]),
        Err(Error::InvalidPermutation { .. })
    ));
    assert!(matches!(
        Permutation::new(vec![0, 2]),
        Err(Error::InvalidPermutation { .. })
    ));
    let mut p = Permutation::identity(3);
    assert!(matches!(
        p.apply(&mut [1, 2]),
        Err(Error::LengthMismatch { .. })
    ));
}

#[test]
fn from_lattice_mass_and_volume() {
    let dx = 0.02;
    let x = lattice::fill_box::<3>(Vector::zeros(), Vector::repeat(0.1), dx).unwrap();
    let set = ParticleSet::from_lattice(x, dx, 917.0).unwrap();
    assert_eq!(set.len(), 125);
    let total_mass: f64 = set.mass.iter().sum();
    assert!((total_mass - 917.0 * 1e-3).abs() < 1e-12);
    assert!((set.volume(3) - dx.powi(3)).abs() < 1e-18);
}

#[test]
fn invalid_particle_data_are_errors_naming_the_particle() {
    let mut set = ParticleSet::<2>::new();
    for i in 0..4 {
        set.push(
            Vector::<2>::new(i as f64, 0.0),
            Vector::zeros(),
            1.0,
            1000.0,
        );
    }
    assert!(set.validate().is_ok());
    set.density[2] = 0.0;
    assert_eq!(
        set.validate(),
        Err(Error::NonPositive {
            what: "density",
            index: 2,
            value: 0.0
        })
    );
    set.density[2] = 1000.0;
    set.velocity[1] = Vector::<2>::new(f64::NAN, 0.0);
    assert!(matches!(
        set.validate(),
        Err(Error::NonFinite {
            what: "velocity",
            index: 1,
            ..
        })
    ));
    set.mass.pop();
    assert!(matches!(
        set.validate(),
        Err(Error::LengthMismatch { what: "mass", .. })
    ));
    assert!(ParticleSet::<2>::from_lattice(vec![], 0.0, 1000.0).is_err());
    assert!(ParticleSet::<2>::from_lattice(vec![], 0.1, -1.0).is_err());
}

#[test]
fn invalid_lattices_are_errors() {
    let lo = Vector::<2>::zeros();
    assert!(lattice::fill_box(lo, Vector::<2>::new(1.0, 1.0), 0.0).is_err());
    assert!(lattice::fill_box(lo, Vector::<2>::new(1.0, -1.0), 0.1).is_err());
    assert!(lattice::fill_box(lo, Vector::<2>::new(f64::NAN, 1.0), 0.1).is_err());
    assert!(matches!(
        lattice::fill_box(lo, Vector::<2>::new(1e6, 1e6), 1e-3),
        Err(Error::TooManyParticles { .. })
    ));
}
