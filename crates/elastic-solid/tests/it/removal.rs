//! Particle removal from an elastic body: no spurious motion at rest, corrections equal to a
//! fresh body's, and a body split in two keeps working.

use approx::assert_relative_eq;
use floe_elastic::cases::{PLATE_THICKNESS, clamped_plate, plate_material};
use floe_elastic::{ElasticBody, ElasticParams, SaintVenantKirchhoff, Structure};
use floe_kernel::{CubicSpline, Vector, lattice};

/// Deterministic pseudo-random choice of about `fraction` of `0..n` (SplitMix64).
fn random_subset(n: usize, fraction: f64, seed: u64) -> Vec<usize> {
    (0..n)
        .filter(|&i| {
            let mut z = (i as u64 ^ seed).wrapping_add(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            ((z >> 11) as f64 / (1u64 << 53) as f64) < fraction
        })
        .collect()
}

fn free_plate() -> ElasticBody<CubicSpline<2>, SaintVenantKirchhoff, 2> {
    let dx = PLATE_THICKNESS / 6.0;
    let points = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.2, 0.02), dx).unwrap();
    let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
    ElasticBody::from_lattice(
        points,
        dx,
        SaintVenantKirchhoff::new(plate_material()).unwrap(),
        kernel,
        ElasticParams::default(),
    )
    .unwrap()
}

#[test]
fn removing_a_random_tenth_at_rest_creates_no_motion() {
    let mut body = free_plate();
    let n0 = body.len();
    let remove = random_subset(n0, 0.1, 42);
    assert!(remove.len() > n0 / 20 && remove.len() < n0 / 5);
    body.remove_particles(&remove).unwrap();
    assert_eq!(body.len(), n0 - remove.len());
    let dt = body.stable_dt();
    let mut vmax: f64 = 0.0;
    for _ in 0..100 {
        body.advance(dt).unwrap();
        vmax = body
            .velocities()
            .iter()
            .map(|v| v.norm())
            .fold(vmax, f64::max);
    }
    println!(
        "removed {} of {n0}; {} detached; max speed over 100 sub-steps {vmax:.2e} m/s",
        remove.len(),
        body.detached().iter().filter(|d| **d).count()
    );
    assert!(vmax <= 1e-8, "max speed {vmax}");
}

#[test]
fn corrections_after_removal_equal_those_of_a_fresh_body() {
    let mut body = free_plate();
    let remove = random_subset(body.len(), 0.1, 7);
    body.remove_particles(&remove).unwrap();
    let dx = PLATE_THICKNESS / 6.0;
    let fresh = ElasticBody::from_lattice(
        body.reference_positions().to_vec(),
        dx,
        SaintVenantKirchhoff::new(plate_material()).unwrap(),
        CubicSpline::<2>::new(1.3 * dx).unwrap(),
        ElasticParams::default(),
    )
    .unwrap();
    for i in 0..body.len() {
        let mut a: Vec<u32> = body.reference_neighbours(i).to_vec();
        let mut b: Vec<u32> = fresh.reference_neighbours(i).to_vec();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b, "neighbours of {i}");
        assert_eq!(body.detached()[i], fresh.detached()[i]);
        assert_relative_eq!(
            body.corrections()[i],
            fresh.corrections()[i],
            max_relative = 1e-12
        );
    }
}

#[test]
fn a_plate_cut_in_two_keeps_working() {
    // A clamped plate loses three columns at mid-length: the clamped half stays, the free
    // half falls under gravity as a free elastic body, with no inverted element.
    let params = ElasticParams::<2>::with_gravity();
    let (mut body, dx) = clamped_plate(
        6,
        0.2,
        PLATE_THICKNESS,
        SaintVenantKirchhoff::new(plate_material()).unwrap(),
        params,
    )
    .unwrap();
    // Let it sag for a while, then cut three columns (wider than the kernel support 2.6 dx).
    for _ in 0..20 {
        body.advance(1e-3).unwrap();
    }
    let cut: Vec<usize> = (0..body.len())
        .filter(|&i| (body.reference_positions()[i][0] - 0.1).abs() < 1.6 * dx)
        .collect();
    body.remove_particles(&cut).unwrap();
    let right: Vec<usize> = (0..body.len())
        .filter(|&i| body.reference_positions()[i][0] > 0.1)
        .collect();
    // The free piece has no neighbour across the cut: its internal forces cancel in pairs,
    // so its centre of mass accelerates at exactly g.
    let centre_velocity = |body: &ElasticBody<CubicSpline<2>, SaintVenantKirchhoff, 2>| {
        right.iter().map(|&i| body.velocities()[i][1]).sum::<f64>() / right.len() as f64
    };
    let v0 = centre_velocity(&body);
    let t0 = body.time();
    for _ in 0..50 {
        body.advance(1e-3).unwrap();
    }
    let t = body.time() - t0;
    let dv = centre_velocity(&body) - v0;
    println!(
        "free piece: centre velocity change {dv:.6} m/s in {t:.3} s (-g t = {:.6})",
        -9.81 * t
    );
    approx::assert_relative_eq!(dv, -9.81 * t, max_relative = 1e-9);
    // And it still deforms elastically (it is not a rigid body): some strain energy.
    assert!(body.strain_energy() > 0.0);
    assert!(
        body.deformation_gradients()
            .iter()
            .all(|f| f.determinant() > 0.0)
    );
}

#[test]
fn an_isolated_particle_is_detached_and_falls_freely() {
    // Remove every particle within the kernel support of one corner particle but itself: it
    // has no neighbour left, cannot define F, and becomes a detached point mass.
    let dx = PLATE_THICKNESS / 6.0;
    let points = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.05, 0.02), dx).unwrap();
    let mut body = ElasticBody::from_lattice(
        points,
        dx,
        SaintVenantKirchhoff::new(plate_material()).unwrap(),
        CubicSpline::<2>::new(1.3 * dx).unwrap(),
        ElasticParams::with_gravity(),
    )
    .unwrap();
    let corner = body.len() - 1;
    let xc = body.reference_positions()[corner];
    let reach = 2.6 * dx;
    let remove: Vec<usize> = (0..body.len())
        .filter(|&i| i != corner && (body.reference_positions()[i] - xc).norm() < reach)
        .collect();
    body.remove_particles(&remove).unwrap();
    let k = body.len() - 1; // the corner particle keeps its place at the end
    assert!(body.detached()[k]);
    assert!(body.reference_neighbours(k).is_empty());
    let y0 = body.positions()[k][1];
    for _ in 0..20 {
        body.advance(1e-3).unwrap();
    }
    let t = body.time();
    approx::assert_relative_eq!(
        y0 - body.positions()[k][1],
        0.5 * 9.81 * t * t,
        max_relative = 1e-10
    );
    // The rest of the body is still an elastic body under gravity.
    assert!(body.strain_energy() > 0.0);
}
