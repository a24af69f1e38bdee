//! Boundary conditions: clamped particles stay put, driven particles follow their `Motion`
//! exactly, and a slowly driven block follows its drive quasi-statically.

use floe_elastic::{
    ElasticBody, ElasticParams, HarmonicTranslation, Material, Motion, SaintVenantKirchhoff,
    Structure, Support,
};
use floe_kernel::{CubicSpline, Vector, lattice};

#[test]
fn clamped_and_driven_particles_follow_their_conditions() {
    let dx = 0.01;
    let block = |params| {
        let points =
            lattice::fill_box(Vector::<2>::zeros(), Vector::<2>::new(0.1, 0.05), dx).unwrap();
        ElasticBody::from_lattice(
            points,
            dx,
            SaintVenantKirchhoff::new(Material::sea_ice()).unwrap(),
            CubicSpline::<2>::new(1.3 * dx).unwrap(),
            params,
        )
        .unwrap()
    };
    // A block clamped at its left columns under gravity: the clamped particles never move.
    let mut clamped_block = block(ElasticParams::with_gravity());
    assert_eq!(clamped_block.clamp(|x| x[0] < 2.0 * dx).unwrap(), 10);
    clamped_block.advance(5e-3).unwrap();
    let mut sagged = false;
    for i in 0..clamped_block.len() {
        let x0 = clamped_block.reference_positions()[i];
        if clamped_block.supports()[i] == Support::Clamped {
            assert_eq!(clamped_block.positions()[i], x0);
            assert_eq!(clamped_block.velocities()[i], Vector::<2>::zeros());
        } else {
            sagged |= clamped_block.positions()[i][1] < x0[1];
        }
    }
    assert!(sagged);
    let mut body = block(ElasticParams::default());
    // Left two columns driven along x at 10 Hz, 1 mm; the first axial mode is near 1 kHz.
    let motion = HarmonicTranslation {
        amplitude: Vector::<2>::new(1e-3, 0.0),
        omega: std::f64::consts::TAU * 10.0,
        phase: 0.0,
    };
    let driven = body.drive(|x| x[0] < 2.0 * dx, Box::new(motion)).unwrap();
    assert_eq!(driven, 10);
    let mut worst: f64 = 0.0;
    for _ in 0..25 {
        body.advance(1e-3).unwrap();
        let t = body.time();
        for i in 0..body.len() {
            let x0 = body.reference_positions()[i];
            let (x, v) = (body.positions()[i], body.velocities()[i]);
            match body.supports()[i] {
                Support::Clamped => unreachable!("no clamp in this body"),
                Support::Driven(_) => {
                    assert_eq!(x, motion.position(&x0, t));
                    assert_eq!(v, motion.velocity(&x0, t));
                }
                Support::Free => {
                    // Quasi-static: the block translates with the drive; what lag there is
                    // comes from the start-up transient, of order a ω/ω₁ ≈ 1e-2 a.
                    worst = worst.max((x[0] - motion.position(&x0, t)[0]).abs());
                }
            }
        }
    }
    println!("largest lag of a free particle behind the drive: {worst:.2e} m");
    assert!(worst <= 1e-5, "{worst}");
}
