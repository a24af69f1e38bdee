//! Fluid + elastic structure: a sea-ice floe (E = 1e8 Pa, ν = 0.3, ρ = 917 kg/m³) floating in
//! a small tank, coupled through `Simulation`.

use floe_coupling::{DtLimit, SimulationBuilder};
use floe_elastic::{ElasticBody, ElasticParams, Material, SaintVenantKirchhoff};
use floe_isph::{ArtificialViscosity, ConjugateGradient, Fluid, FluidParams, Isph};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, Vector, lattice};

type V2 = Vector<2>;

/// A 0.2 m × 0.04 m floe (4 particles thick) placed near its Archimedes draft in 0.15 m of
/// water, 0.3 m wide tank, Δx = 1 cm, 1 s, interface forces relaxed with `ω = 0.5` (without
/// relaxation this light floe blows up at t ≈ 0.10 s: the added-mass instability, see
/// `docs/ARCHITECTURE.md`). The floe's stable step (≈ 1e-5 s, sound speed ≈ 380 m/s) is ~900×
/// below the fluid's: it must sub-step without shortening the fluid step; the pair sums of the
/// interface forces (pressure and viscous) must cancel to round-off at every step; and once
/// the start-up transient has passed (t ∈ [0.5, 1] s) the floe must float: mean vertical
/// interface force within 2% of its weight.
#[test]
fn elastic_floe_sub_steps_under_the_fluid_step_with_opposite_interface_forces() {
    let (dx, w, d) = (0.01, 0.3, 0.15);
    let (fw, ft) = (0.2, 0.04);
    let bottom = d - 0.03; // ≈ 917/1000 · 0.04 below the surface, on the lattice
    let in_floe = |p: &V2| (p[0] - 0.5 * w).abs() < 0.5 * fw && p[1] > bottom;
    let water = lattice::fill_region(V2::zeros(), V2::new(w, d), dx, |p| !in_floe(p)).unwrap();
    let t = 3.0 * dx;
    let walls = lattice::fill_region(V2::new(-t, -t), V2::new(w + t, 0.25), dx, |p| {
        p[0] < 0.0 || p[0] > w || p[1] < 0.0
    })
    .unwrap();
    let floe_points = lattice::fill_box(
        V2::new(0.5 * w - 0.5 * fw, bottom),
        V2::new(0.5 * w + 0.5 * fw, bottom + ft),
        dx,
    )
    .unwrap();
    let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
    let model = SaintVenantKirchhoff::new(Material::sea_ice()).unwrap();
    let floe = ElasticBody::from_lattice(
        floe_points,
        dx,
        model,
        kernel,
        ElasticParams::with_gravity(),
    )
    .unwrap();
    let mut params = FluidParams::<2>::water();
    params.artificial_viscosity = Some(ArtificialViscosity::for_depth(9.81, d));
    let isph = Isph::new(
        kernel,
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
    .unwrap();
    let fluid = Fluid::new(ParticleSet::from_lattice(water, dx, 1000.0).unwrap()).unwrap();
    let mut sim = SimulationBuilder::new(isph, fluid)
        .wall(ParticleSet::from_lattice(walls, dx, 1000.0).unwrap())
        .structure(Box::new(floe))
        .force_relaxation(0.5)
        .build()
        .unwrap();
    let floe_dt = sim.structure(0).unwrap().stable_dt();
    let weight: f64 = sim.structure(0).unwrap().masses().iter().sum::<f64>() * 9.81;
    let (mut worst_newton, mut min_sub, mut steps) = (0.0_f64, usize::MAX, 0);
    let (mut lift, mut n_lift) = (0.0, 0);
    while sim.time() < 1.0 {
        let r = sim.step().unwrap();
        let scale: f64 = sim
            .structure_forces(0)
            .unwrap()
            .iter()
            .chain(sim.fluid_interface_forces())
            .map(|f| f.norm())
            .sum();
        worst_newton = worst_newton.max((r.force_on_structures + r.force_on_fluid).norm() / scale);
        assert_eq!(r.limit, DtLimit::Fluid);
        assert!(r.max_substeps as f64 >= (r.dt / floe_dt).floor(), "{r:?}");
        min_sub = min_sub.min(r.max_substeps);
        if r.time >= 0.5 {
            lift += r.force_on_structures[1] / weight;
            n_lift += 1;
        }
        steps += 1;
    }
    let lift = lift / n_lift as f64;
    println!(
        "elastic floe: {steps} fluid steps, >= {min_sub} sub-steps each (floe dt {floe_dt:.2e} \
         s), Newton residual <= {worst_newton:.1e}, mean vertical force / weight over [0.5, 1] s \
         {lift:.4}"
    );
    assert!(worst_newton <= 1e-12, "Newton residual {worst_newton}");
    assert!(min_sub >= 10, "sub-steps {min_sub}");
    assert!((lift - 1.0).abs() <= 0.02, "mean F/W {lift}");
}
