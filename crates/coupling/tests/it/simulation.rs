//! The time loop's bookkeeping: the builder's module report, typed errors naming the step,
//! time and module, the last good state after a failure, observers.

use floe_coupling::{Error, Module, Observer, Simulation, SimulationBuilder, StepReport};
use floe_elastic::{Constraint, RigidBody};
use floe_isph::{ConjugateGradient, Fluid, FluidParams, Isph};
use floe_kernel::{CubicSpline, ParticleSet, Periodicity, Vector, lattice};

const DX: f64 = 0.02;
type V2 = Vector<2>;

/// A 0.2 m × 0.2 m tank of still water (three wall layers) with a small box floating in it.
fn scene(params: FluidParams<2>) -> SimulationBuilder<CubicSpline<2>, 2> {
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
    let fluid = Fluid::new(ParticleSet::from_lattice(water, DX, 1000.0).unwrap()).unwrap();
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
