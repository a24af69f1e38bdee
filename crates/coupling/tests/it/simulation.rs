//! The time loop's bookkeeping: the builder's module report, typed errors naming the step,
//! time and module, the last good state after a failure, observers.

use floe_coupling::{Error, Module, Observer, Simulation, SimulationBuilder, StepReport};
use floe_elastic::{Constraint, RigidBody};
use floe_isph::{ConjugateGradient, Fluid, FluidParams, Isph};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, Permutation, Vector, lattice};

const DX: f64 = 0.02;
type V2 = Vector<2>;

/// A 0.2 m × 0.2 m tank of still water (three wall layers) with a small box floating in it.
fn scene(params: FluidParams<2>) -> SimulationBuilder<CubicSpline<2>, 2> {
    scene_with(params, |_| ())
}

/// [`scene`] with its fluid changed by `edit` before the builder takes it.
fn scene_with(
    params: FluidParams<2>,
    edit: impl FnOnce(&mut Fluid<2>),
) -> SimulationBuilder<CubicSpline<2>, 2> {
    let (w, d) = (0.2, 0.2);
    let in_box = |p: &V2| (p[0] - 0.1).abs() < 0.04 && p[1] > 0.16;
    let water = lattice::fill_region(V2::zeros(), V2::new(w, d), DX, |p| !in_box(p)).unwrap();
    let t = 3.0 * DX;
    let walls = lattice::fill_region(V2::new(-t, -t), V2::new(w + t, 0.3), DX, |p| {
        p[0] < 0.0 || p[0] > w || p[1] < 0.0
    })
    .unwrap();
    let body_points = lattice::fill_box(V2::new(0.06, 0.16), V2::new(0.14, 0.24), DX).unwrap();
    let body =
        RigidBody::from_lattice(body_points, DX, 500.0, Constraint::Free, params.gravity).unwrap();
    let isph = Isph::new(
        CubicSpline::<2>::new(1.3 * DX).unwrap(),
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
    .unwrap();
    let mut fluid = Fluid::new(ParticleSet::from_lattice(water, DX, 1000.0).unwrap()).unwrap();
    edit(&mut fluid);
    SimulationBuilder::new(isph, fluid)
        .wall(ParticleSet::from_lattice(walls, DX, 1000.0).unwrap())
        .structure(Box::new(body))
}

#[test]
fn builder_reports_the_modules_and_rejects_a_bad_step_cap() {
    let b = scene(FluidParams::water());
    let m = b.modules();
    assert_eq!(
        (m.wall_sets, m.structures, m.structure_particles),
        (1, 1, 16)
    );
    assert!(m.fluid_particles > 0 && m.wall_particles > 0);
    let text = m.to_string();
    println!("{text}");
    assert!(text.contains("structures: 1 (16 particles)"), "{text}");
    assert!(text.contains("heat: off"), "{text}");
    let err = b.max_dt(0.0).build().err().unwrap();
    assert!(
        matches!(err, Error::InvalidParameter { name: "max_dt", .. }),
        "{err}"
    );
}

/// A speed limit of 1 mm/s: the first step (speeds ~1e-10 m/s as the pressure builds) is
/// good, the second (speeds ~1e-2 m/s) fails in the fluid. The error names step 1, its start
/// time and the fluid; the last good state is that after the first step; no further step.
#[test]
fn a_failed_step_names_step_time_and_module_and_keeps_the_last_good_state() {
    let mut params = FluidParams::water();
    params.max_speed = 1e-3;
    let mut sim = scene(params).build().unwrap();
    let first = sim.step().unwrap();
    let after_first = sim.fluid().particles.clone();
    let box_after_first = sim.structure(0).unwrap().positions().to_vec();
    let err = sim.step().err().unwrap();
    println!("{err}");
    match &err {
        Error::Fluid {
            step, time, module, ..
        } => {
            assert_eq!((*step, *module), (1, Module::Fluid));
            assert_eq!(*time, first.time);
        }
        other => panic!("expected a fluid error, got {other}"),
    }
    assert!(sim.is_halted());
    let good = sim.last_good();
    assert_eq!((good.step, good.time), (1, first.time));
    assert_eq!(good.fluid, after_first);
    assert_eq!(good.structures[0].position, box_after_first);
    assert!(matches!(sim.step(), Err(Error::Halted { step: 1, .. })));
}

/// Counts calls and checks that each report's time is the simulation's; keeps each step.
struct Count(usize, Vec<f64>);

impl Observer<CubicSpline<2>, 2> for Count {
    fn observe(
        &mut self,
        sim: &Simulation<CubicSpline<2>, 2>,
        report: &StepReport<2>,
    ) -> Result<(), String> {
        self.0 += 1;
        self.1.push(report.dt);
        if report.time != sim.time() || report.step != sim.steps() {
            return Err(format!(
                "report at {} s, simulation at {} s",
                report.time,
                sim.time()
            ));
        }
        Ok(())
    }
}

/// `run` calls every observer once per step, lands on the end time exactly, and the step
/// cap bounds `Δt`; the last two steps share what is left, so that no step is shorter than
/// half the cap (a last step of round-off size would kick the fluid through the 1/Δt² of the
/// density-invariant source).
#[test]
fn run_calls_observers_after_each_step_and_lands_on_the_end_time() {
    let cap = 2e-3;
    for (t_end, n) in [(0.011, 6), (0.010_000_1, 6), (0.012, 6)] {
        let mut sim = scene(FluidParams::water()).max_dt(cap).build().unwrap();
        let (mut a, mut b) = (Count(0, Vec::new()), Count(0, Vec::new()));
        let steps = sim.run(t_end, &mut [&mut a, &mut b]).unwrap();
        assert_eq!(steps, n, "to {t_end} s");
        assert_eq!((a.0, b.0), (n as usize, n as usize));
        assert!((sim.time() - t_end).abs() <= 1e-15);
        assert!(
            a.1.iter().all(|&dt| dt <= cap && dt >= 0.5 * cap),
            "to {t_end} s: steps {:?}",
            a.1
        );
    }
}

/// The fluid side of the interface force: the fluid feels walls and solids through its PPE,
/// not through the pair forces. At rest its weight must be carried by them, so the same
/// pair formula (eq. 13) applied to the walls' extrapolated pressures plus the recorded pair
/// forces of the box on the fluid must balance the fluid's weight. The 0.2 m tank with 10
/// particles over the depth, artificial viscosity on, after 1 s: within 2% (the draft
/// tolerance of the floating box; measured 0.6–1.3% between 0.5 and 1.5 s without the
/// artificial viscosity).
#[test]
fn pair_forces_on_the_fluid_carry_its_weight_at_rest() {
    use floe_kernel::Kernel;
    let mut params = FluidParams::water();
    params.artificial_viscosity = Some(floe_isph::ArtificialViscosity::for_depth(9.81, 0.2));
    let mut sim = scene(params).build().unwrap();
    sim.run(1.0, &mut []).unwrap();
    let k = *sim.isph().kernel();
    let f = sim.fluid();
    let (xf, mf, pf) = (&f.particles.position, &f.particles.mass, &f.pressure);
    let rho0 = sim.isph().params().rest_density;
    let mut walls = V2::zeros();
    for set in sim.walls() {
        for (j, xw) in set.particles.position.iter().enumerate() {
            let vw = set.particles.volume(j);
            for (i, x) in xf.iter().enumerate() {
                let r = x - xw;
                if r.norm() < k.support_radius() {
                    walls += floe_coupling::interface_pressure_force(
                        &k,
                        mf[i] / rho0,
                        vw,
                        pf[i],
                        set.pressure[j],
                        &r,
                        r.norm(),
                    );
                }
            }
        }
    }
    let from_box = sim
        .fluid_interface_forces()
        .iter()
        .fold(V2::zeros(), |a, b| a + b);
    let weight: f64 = mf.iter().sum::<f64>() * 9.81;
    let residual = (walls[1] + from_box[1] - weight) / weight;
    println!(
        "fluid weight {weight:.3} N carried by walls {:.3} N and box {:.3} N (pair forces): \
         residual {residual:.2e}",
        walls[1], from_box[1]
    );
    assert!(residual.abs() <= 0.02, "residual {residual}");
}

/// The scene of [`scene`] with heat on (the box adiabatic), the water's temperature rising
/// from 10 °C at the left wall to 30 °C at the right, its particles stored in reverse
/// lattice order (far from the cell order), and the fluid sorted every `sort` steps.
fn heated_scene(sort: u64) -> Simulation<CubicSpline<2>, 2> {
    use floe_heat::{Heat, HeatParams, SinglePhase, ThermalMaterial};
    let water = SinglePhase::water();
    let mut enthalpy = Vec::new();
    // The pressure solved to 1e-13 (default 1e-8): the two runs then differ by round-off,
    // not by where each CG happened to stop.
    let params = FluidParams {
        tolerance: 1e-13,
        ..FluidParams::water()
    };
    let b = scene_with(params, |fluid| {
        let n = fluid.particles.len();
        let mut reverse = Permutation::new((0..n as u32).rev().collect()).unwrap();
        fluid.reorder(&mut reverse).unwrap();
        enthalpy.extend(
            fluid
                .particles
                .position
                .iter()
                .map(|x| water.enthalpy(10.0 + 100.0 * x[0], 1.0)),
        );
    });
    let kernel = CubicSpline::<2>::new(1.3 * DX).unwrap();
    let heat = Heat::new(kernel, HeatParams::default(), Periodicity::none()).unwrap();
    b.heat(heat, Box::new(water), enthalpy)
        .sort_fluid_every(sort)
        .build()
        .unwrap()
}

/// Sorting the fluid along the cells every step changes the order of the pair sums only:
/// after 10 steps every particle of the sorted run has its twin in the unsorted one (the
/// nearest, found by brute force) with the same position, velocity, pressure and enthalpy
/// to round-off, and the box is where it is in the unsorted run. A field left out of the
/// sort would put one particle's enthalpy or pressure on another (differences of kelvins
/// and pascals, not 1e-9). A sort that moved particles also stops the next fluid step from
/// taking the heat's neighbour lists, found before it.
#[test]
fn sorting_the_fluid_moves_every_field_with_its_particle() {
    let (mut sorted, mut unsorted) = (heated_scene(1), heated_scene(0));
    let mut later_fluid_steps = 0;
    for k in 0..10 {
        sorted.step_with(1e-3).unwrap();
        let report = unsorted.step_with(1e-3).unwrap();
        if k > 0 {
            later_fluid_steps += report.coupling_iterations as u64;
        }
    }
    // Unsorted, every fluid step after the first took the heat's lists of the step before
    // ([`Isph::offer_neighbours`]) instead of searching; sorted, only those after a sort that
    // changed nothing.
    assert_eq!(unsorted.isph().offered_lists_taken(), later_fluid_steps);
    assert!(sorted.isph().offered_lists_taken() <= later_fluid_steps);
    let (a, b) = (sorted.fluid(), unsorted.fluid());
    let (ea, eb) = (
        sorted.fluid_enthalpy().unwrap(),
        unsorted.fluid_enthalpy().unwrap(),
    );
    assert_eq!(a.particles.len(), b.particles.len());
    let moved = (0..a.particles.len())
        .filter(|&i| a.particles.position[i] != b.particles.position[i])
        .count();
    // The sort did reorder: most particles sit at other indices than in the unsorted run.
    assert!(moved > a.particles.len() / 2, "{moved}");
    let p_scale = 1000.0 * 9.81 * 0.2;
    for (i, x) in a.particles.position.iter().enumerate() {
        let j = (0..b.particles.len())
            .min_by(|&j, &k| {
                let dj = (b.particles.position[j] - x).norm();
                let dk = (b.particles.position[k] - x).norm();
                dj.total_cmp(&dk)
            })
            .unwrap();
        assert!((b.particles.position[j] - x).norm() < 1e-12, "particle {i}");
        let du = (b.particles.velocity[j] - a.particles.velocity[i]).norm();
        assert!(du < 1e-10, "particle {i}: |Δu| = {du:e} m/s");
        let dp = (b.pressure[j] - a.pressure[i]).abs();
        assert!(dp < 1e-9 * p_scale, "particle {i}: |ΔP| = {dp:e} Pa");
        let de = (eb[j] - ea[i]).abs();
        assert!(de < 1e-9 * eb[j].abs(), "particle {i}: |Δe| = {de:e} J/kg");
    }
    let (sa, sb) = (sorted.structure(0).unwrap(), unsorted.structure(0).unwrap());
    for (xa, xb) in sa.positions().iter().zip(sb.positions()) {
        assert!((xa - xb).norm() < 1e-12);
    }
}
