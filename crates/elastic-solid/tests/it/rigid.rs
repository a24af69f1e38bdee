//! Rigid bodies: torque-free rotation conserves angular momentum and energy; a body under
//! gravity falls by g t²/2; removal updates mass, centre and inertia exactly as a
//! recomputation from the remaining particles; constraints.

use approx::assert_relative_eq;
use floe_elastic::{Constraint, RigidBody, Structure};
use floe_kernel::{Vector, lattice};
use nalgebra::{Matrix3, Vector3};

/// Angular momentum and kinetic energy summed over the particles.
fn particle_momentum_energy<const D: usize>(body: &RigidBody<D>) -> (Vector3<f64>, f64) {
    let c = body.centre();
    let (mut l, mut e) = (Vector3::zeros(), 0.0);
    for ((x, v), m) in body
        .positions()
        .iter()
        .zip(body.velocities())
        .zip(body.masses())
    {
        let r = Vector3::from_fn(|i, _| if i < D { x[i] - c[i] } else { 0.0 });
        let u = Vector3::from_fn(|i, _| if i < D { v[i] } else { 0.0 });
        l += r.cross(&u) * *m;
        e += 0.5 * m * u.norm_squared();
    }
    (l, e)
}

#[test]
fn free_rotation_2d_conserves_angular_momentum_and_energy() {
    let points = lattice::fill_region(
        Vector::<2>::new(0.0, 0.0),
        Vector::<2>::new(0.5, 0.2),
        0.01,
        |x| x[0] + 2.0 * x[1] < 0.6,
    )
    .unwrap();
    let mut body =
        RigidBody::from_lattice(points, 0.01, 917.0, Constraint::Free, Vector::zeros()).unwrap();
    body.set_angular_velocity(Vector3::new(0.0, 0.0, 3.0));
    body.set_centre_velocity(Vector::<2>::new(0.1, -0.2));
    let (l0, e0) = particle_momentum_energy(&body);
    for _ in 0..1000 {
        body.advance(1e-3).unwrap();
    }
    let (l1, e1) = particle_momentum_energy(&body);
    assert_relative_eq!(l1, l0, max_relative = 1e-10);
    assert_relative_eq!(e1, e0, max_relative = 1e-10);
    assert_relative_eq!(body.angle(), 3.0, max_relative = 1e-12);
}

#[test]
fn free_rotation_3d_asymmetric_top_conserves_angular_momentum_and_energy() {
    // A brick with three different moments, spun about a direction off its principal axes.
    let points = lattice::fill_box(
        Vector::<3>::new(0.0, 0.0, 0.0),
        Vector::<3>::new(0.4, 0.2, 0.1),
        0.02,
    )
    .unwrap();
    let mut body =
        RigidBody::from_lattice(points, 0.02, 917.0, Constraint::Free, Vector::zeros()).unwrap();
    body.set_angular_velocity(Vector3::new(1.0, 2.0, 3.0));
    let (l0, e0) = particle_momentum_energy(&body);
    for _ in 0..2000 {
        body.advance(1e-3).unwrap();
    }
    let (l1, e1) = particle_momentum_energy(&body);
    println!(
        "3-D top: |ΔL|/|L| = {:.2e}, ΔE/E = {:.2e}",
        (l1 - l0).norm() / l0.norm(),
        e1 / e0 - 1.0
    );
    assert_relative_eq!(l1, l0, max_relative = 1e-10);
    assert_relative_eq!(e1, e0, max_relative = 1e-10);
    // The body did tumble (the angular velocity is not constant for an asymmetric top).
    let w1 = body.angular_velocity();
    assert!((w1 - Vector3::new(1.0, 2.0, 3.0)).norm() > 0.1);
}

#[test]
fn body_under_gravity_falls_by_half_g_t_squared() {
    let g = Vector::<2>::new(0.0, -9.81);
    let points = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.3, 0.1), 0.01).unwrap();
    let mut body = RigidBody::from_lattice(points, 0.01, 917.0, Constraint::Free, g).unwrap();
    let x0 = body.positions().to_vec();
    let c0 = body.centre();
    let dt = 1e-3;
    for _ in 0..500 {
        body.advance(dt).unwrap();
    }
    let t = body.time();
    assert_relative_eq!(t, 0.5, max_relative = 1e-13);
    assert_relative_eq!(
        body.centre()[1] - c0[1],
        -0.5 * 9.81 * t * t,
        max_relative = 1e-12
    );
    for (x, x0) in body.positions().iter().zip(&x0) {
        assert_relative_eq!(x[1] - x0[1], -0.5 * 9.81 * t * t, max_relative = 1e-12);
        assert!((x[0] - x0[0]).abs() <= 1e-15);
    }
}

#[test]
fn removal_updates_mass_centre_and_inertia_as_a_recomputation() {
    for d3 in [false, true] {
        let check = |mass: f64,
                     centre: Vec<f64>,
                     inertia: Matrix3<f64>,
                     fresh: (f64, Vec<f64>, Matrix3<f64>)| {
            assert_relative_eq!(mass, fresh.0, max_relative = 1e-14);
            for (a, b) in centre.iter().zip(&fresh.1) {
                assert!((a - b).abs() <= 1e-13, "centre {centre:?} vs {:?}", fresh.1);
            }
            assert_relative_eq!(
                inertia,
                fresh.2,
                max_relative = 1e-12,
                epsilon = 1e-14 * fresh.2.norm()
            );
        };
        if d3 {
            let points =
                lattice::fill_box(Vector::<3>::zeros(), Vector::<3>::new(0.3, 0.2, 0.1), 0.02)
                    .unwrap();
            let mut body =
                RigidBody::from_lattice(points, 0.02, 917.0, Constraint::Free, Vector::zeros())
                    .unwrap();
            body.set_angular_velocity(Vector3::new(0.5, -1.0, 2.0));
            for _ in 0..50 {
                body.advance(1e-2).unwrap();
            }
            let remove: Vec<usize> = (0..body.len())
                .filter(|i| i % 3 == 0 || i % 7 == 1)
                .collect();
            let w = body.angular_velocity();
            body.remove_particles(&remove).unwrap();
            let fresh = RigidBody::new(
                body.positions().to_vec(),
                body.volumes().to_vec(),
                917.0,
                Constraint::Free,
                Vector::zeros(),
            )
            .unwrap();
            check(
                body.mass(),
                body.centre().iter().copied().collect(),
                body.inertia_world(),
                (
                    fresh.mass(),
                    fresh.centre().iter().copied().collect(),
                    fresh.inertia_world(),
                ),
            );
            assert_relative_eq!(body.angular_velocity(), w, max_relative = 1e-12);
            // Particle velocities are those of the same rigid motion.
            let v_before: Vec<_> = body.velocities().to_vec();
            let c = body.centre();
            for (x, v) in body.positions().iter().zip(&v_before) {
                let r = Vector3::new(x[0] - c[0], x[1] - c[1], x[2] - c[2]);
                let u = Vector3::new(
                    body.centre_velocity()[0],
                    body.centre_velocity()[1],
                    body.centre_velocity()[2],
                ) + w.cross(&r);
                assert!((u - Vector3::new(v[0], v[1], v[2])).norm() <= 1e-12);
            }
        } else {
            let points =
                lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.4, 0.1), 0.01).unwrap();
            let mut body =
                RigidBody::from_lattice(points, 0.01, 917.0, Constraint::Free, Vector::zeros())
                    .unwrap();
            body.set_angular_velocity(Vector3::new(0.0, 0.0, 1.5));
            for _ in 0..50 {
                body.advance(1e-2).unwrap();
            }
            let remove: Vec<usize> = (0..body.len()).filter(|i| i % 5 == 0 || *i < 40).collect();
            body.remove_particles(&remove).unwrap();
            let fresh = RigidBody::new(
                body.positions().to_vec(),
                body.volumes().to_vec(),
                917.0,
                Constraint::Free,
                Vector::zeros(),
            )
            .unwrap();
            check(
                body.mass(),
                body.centre().iter().copied().collect(),
                body.inertia_world(),
                (
                    fresh.mass(),
                    fresh.centre().iter().copied().collect(),
                    fresh.inertia_world(),
                ),
            );
            assert_relative_eq!(body.angular_velocity()[2], 1.5, max_relative = 1e-12);
        }
    }
}

#[test]
fn constraints_fixed_heave_only_and_mooring() {
    let g = Vector::<2>::new(0.0, -9.81);
    let points = lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.2, 0.1), 0.01).unwrap();
    // Fixed: nothing moves whatever the forces.
    let mut fixed =
        RigidBody::from_lattice(points.clone(), 0.01, 917.0, Constraint::Fixed, g).unwrap();
    fixed.external_forces_mut()[0] = Vector::<2>::new(5.0, 3.0);
    fixed.advance(0.1).unwrap();
    assert_eq!(fixed.positions(), &points[..]);
    // Heave only: a sideways, off-centre push moves it vertically only.
    let mut heave =
        RigidBody::from_lattice(points.clone(), 0.01, 917.0, Constraint::HeaveOnly, g).unwrap();
    heave.external_forces_mut()[0] = Vector::<2>::new(5.0, 3.0);
    heave.advance(0.1).unwrap();
    assert_eq!(heave.angle(), 0.0);
    for (x, x0) in heave.positions().iter().zip(&points) {
        assert!((x[0] - x0[0]).abs() <= 1e-16);
        assert!(x[1] < x0[1]);
    }
    // Mooring: a spring at the centre, no gravity: harmonic with period 2π √(M/k).
    let k = 50.0;
    let body = RigidBody::from_lattice(
        points.clone(),
        0.01,
        917.0,
        Constraint::Free,
        Vector::zeros(),
    )
    .unwrap();
    let anchor = body.centre() - Vector::<2>::new(0.05, 0.0);
    let mut moored = RigidBody::from_lattice(
        points,
        0.01,
        917.0,
        Constraint::Mooring {
            anchor,
            attachment: Vector::zeros(),
            stiffness: k,
        },
        Vector::zeros(),
    )
    .unwrap();
    let period = std::f64::consts::TAU * (moored.mass() / k).sqrt();
    let x0 = moored.centre()[0];
    for _ in 0..100 {
        moored.advance(period / 100.0).unwrap();
    }
    // Velocity Verlet's phase error is O((ω h)²) ≈ 1e-3 per period at 100 steps per period.
    assert!(
        (moored.centre()[0] - x0).abs() <= 2e-3 * 0.05,
        "{}",
        moored.centre()[0] - x0
    );
    assert_eq!(moored.angle(), 0.0);
}
