//! The coupled loop is dimension-generic: a 3-D tank with a floating rigid box takes steps
//! and keeps the interface pair sums opposite to round-off.

use floe_coupling::SimulationBuilder;
use floe_elastic::{Constraint, RigidBody};
use floe_isph::{ArtificialViscosity, ConjugateGradient, Fluid, FluidParams, Isph};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, Vector, lattice};

type V3 = Vector<3>;

/// 0.2 m cube tank, 0.1 m of water (Δx = 2 cm), a 0.08 m × 0.08 m × 0.04 m box of half the
/// water's density at its draft; 5 steps.
#[test]
fn three_d_box_couples_with_opposite_pair_sums() {
    let (dx, w, d) = (0.02, 0.2, 0.1);
    let (lo, hi) = (V3::new(0.06, 0.06, 0.08), V3::new(0.14, 0.14, 0.12));
    let inside = |p: &V3| (0..3).all(|k| p[k] > lo[k] && p[k] < hi[k]);
    let water = lattice::fill_region(V3::zeros(), V3::new(w, w, d), dx, |p| !inside(p)).unwrap();
    let t = 3.0 * dx;
    let walls = lattice::fill_region(V3::repeat(-t), V3::new(w + t, w + t, 0.16), dx, |p| {
        p[0] < 0.0 || p[0] > w || p[1] < 0.0 || p[1] > w || p[2] < 0.0
    })
    .unwrap();
    let mut params = FluidParams::<3>::water();
    params.artificial_viscosity = Some(ArtificialViscosity::for_depth(9.81, d));
    let body = RigidBody::from_lattice(
        lattice::fill_box(lo, hi, dx).unwrap(),
        dx,
        500.0,
        Constraint::Free,
        params.gravity,
    )
    .unwrap();
    let isph = Isph::new(
        CubicSpline::<3>::new(1.3 * dx).unwrap(),
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
    .unwrap();
    let fluid = Fluid::new(ParticleSet::from_lattice(water, dx, 1000.0).unwrap()).unwrap();
    let mut sim = SimulationBuilder::new(isph, fluid)
        .wall(ParticleSet::from_lattice(walls, dx, 1000.0).unwrap())
        .structure(Box::new(body))
        .build()
        .unwrap();
    println!("{}", sim.modules());
    for _ in 0..5 {
        let r = sim.step().unwrap();
        let scale: f64 = sim
            .structure_forces(0)
            .unwrap()
            .iter()
            .chain(sim.fluid_interface_forces())
            .map(|f| f.norm())
            .sum();
        let residual = (r.force_on_structures + r.force_on_fluid).norm() / scale;
        println!(
            "t {:.4} s: F_z = {:.4} N, Newton residual {residual:.1e}",
            r.time, r.force_on_structures[2]
        );
        assert!(scale > 0.0);
        assert!(residual <= 1e-12, "Newton residual {residual}");
    }
}
