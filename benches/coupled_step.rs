//! The coupled step of `floe-coupling` ([`Simulation::step`]):
//!
//! - `coupled_step/fluid_only/N=…/isph` and `…/simulation`: the still 2-D tank
//!   ([`tank_at_rest`], 1 m × 1 m) stepped by [`Isph::step`] directly and through a
//!   [`Simulation`] with the same wall set and nothing else switched on — the cost of the
//!   coupling's bookkeeping when every other module is off (issue 6: within 3%);
//! - `coupled_step/full/N=…/step`: fluid + an elastic ice floe (E = 1e8 Pa, 0.4 m × 0.05 m,
//!   floating at its draft, interface forces relaxed with ω = 0.5) + heat (water at 20 °C,
//!   ice at −1 °C) in a 1 m × 0.5 m tank; after the benchmark, each module's share of the
//!   step (fluid, structure sub-steps, heat, the coupling's own work) from the step reports.
//!
//! `N` is the number of fluid particles, about 10⁴ by default; set `COUPLED_STEP_N=1e5` for
//! the 10⁵ run. Scenes restart from their initial state every 0.2 s of simulated time.
//! Run with `cargo bench --bench coupled_step`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use floe::coupling::cases::water_tank;
use floe::coupling::{Simulation, SimulationBuilder};
use floe::elastic::{ElasticBody, ElasticParams, Material, SaintVenantKirchhoff};
use floe::heat::{Heat, HeatParams, MeltingSolid, SinglePhase, ThermalMaterial};
use floe::isph::cases::tank_at_rest;
use floe::isph::{Boundary, ConjugateGradient, Fluid, Isph, StepReport};
use floe::kernel::{CubicSpline, ParticleSet, Periodicity, Vector, lattice};
use std::time::Duration;

type V2 = Vector<2>;
/// Simulated time after which a scene restarts (s).
const WINDOW: f64 = 0.2;

/// Fluid particles wanted: 1e4, or `COUPLED_STEP_N`.
fn target() -> (usize, String) {
    let n = std::env::var("COUPLED_STEP_N")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(1e4);
    (n as usize, format!("{n:.0e}"))
}

/// The still tank, `n_depth` over its 1 m depth, for `Isph` directly and for a `Simulation`.
fn tank(n_depth: usize) -> (Isph<CubicSpline<2>, 2>, Fluid<2>, ParticleSet<2>) {
    tank_at_rest::<2>(1.0, 1.0, n_depth, Box::new(ConjugateGradient::default()))
        .expect("valid tank")
}

/// One step of `Isph` directly, returning its report.
fn isph_step(
    isph: &mut Isph<CubicSpline<2>, 2>,
    fluid: &mut Fluid<2>,
    walls: &ParticleSet<2>,
    pressure: &mut [f64],
) -> StepReport {
    let dt = isph.stable_dt(fluid);
    let mut bounds = [Boundary {
        particles: walls,
        acceleration: None,
        pressure,
    }];
    isph.step(fluid, &mut bounds, dt).expect("stable step")
}

fn fluid_only(c: &mut Criterion) {
    let (n, label) = target();
    let n_depth = (n as f64).sqrt().round() as usize;
    let mut group = c.benchmark_group(format!("coupled_step/fluid_only/N={label}"));
    group.sample_size(20);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(if n > 20_000 { 20 } else { 5 }));
    group.throughput(Throughput::Elements(n as u64));
    let (mut isph, initial, walls) = tank(n_depth);
    let mut fluid = initial.clone();
    let mut pressure = vec![0.0; walls.len()];
    group.bench_function("isph", |b| {
        b.iter_custom(|iters| {
            let start = std::time::Instant::now();
            for _ in 0..iters {
                if isph.time() > WINDOW {
                    (isph, fluid, _) = tank(n_depth);
                }
                isph_step(&mut isph, &mut fluid, &walls, &mut pressure);
            }
            start.elapsed()
        })
    });
    let build = || {
        let (isph, fluid, walls) = tank(n_depth);
        SimulationBuilder::new(isph, fluid)
            .wall(walls)
            .build()
            .expect("valid simulation")
    };
    let mut sim = build();
    group.bench_function("simulation", |b| {
        b.iter_custom(|iters| {
            let start = std::time::Instant::now();
            for _ in 0..iters {
                if sim.time() > WINDOW {
                    sim = build();
                }
                sim.step().expect("stable step");
            }
            start.elapsed()
        })
    });
    group.finish();
    // Paired: the two alternate step by step, so that the machine's load (2 shared cores)
    // hits both alike; the ratio of their median step times.
    let (mut isph, mut fluid, walls) = tank(n_depth);
    let mut sim = build();
    let (mut direct, mut through) = (Vec::new(), Vec::new());
    for _ in 0..60 {
        if sim.time() > WINDOW {
            (isph, fluid, _) = tank(n_depth);
            sim = build();
        }
        let start = std::time::Instant::now();
        isph_step(&mut isph, &mut fluid, &walls, &mut pressure);
        direct.push(start.elapsed().as_secs_f64());
        let start = std::time::Instant::now();
        sim.step().expect("stable step");
        through.push(start.elapsed().as_secs_f64());
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (d, t) = (median(&mut direct), median(&mut through));
    println!(
        "fluid only, {} particles, 60 paired steps: median step Isph::step {:.2} ms, \
         Simulation::step {:.2} ms, ratio {:.4}",
        fluid.particles.len(),
        1e3 * d,
        1e3 * t,
        t / d
    );
}

/// The full scene: `n` fluid particles about, a 2:1 tank 0.5 m deep, an elastic floe with
/// heat.
fn full_scene(n: usize) -> Simulation<CubicSpline<2>, 2> {
    let (w, d) = (1.0, 0.5);
    let dx = (w * d / n as f64).sqrt();
    let (fw, ft) = (0.4, 0.05);
    let draft = (0.917 * ft / dx).round() * dx;
    let bottom = d - draft;
    let in_floe = |p: &V2| (p[0] - 0.5 * w).abs() < 0.5 * fw && p[1] > bottom;
    let tank = water_tank(w, d, d + 0.1, dx, true, in_floe).expect("valid tank");
    let floe_points = lattice::fill_box(
        V2::new(0.5 * w - 0.5 * fw, bottom),
        V2::new(0.5 * w + 0.5 * fw, bottom + ft),
        dx,
    )
    .expect("valid floe");
    let model = SaintVenantKirchhoff::new(Material::sea_ice()).expect("valid ice");
    let floe = ElasticBody::from_lattice(
        floe_points,
        dx,
        model,
        tank.kernel,
        ElasticParams::with_gravity(),
    )
    .expect("valid floe");
    let n_floe = floe.reference_positions().len();
    let n_fluid = tank.fluid.particles.len();
    let (h2o, ice) = (SinglePhase::water(), MeltingSolid::ice());
    let heat = Heat::new(tank.kernel, HeatParams::default(), Periodicity::none()).expect("heat");
    let (e_ice, e_water) = (ice.enthalpy(-1.0, 0.0), h2o.enthalpy(20.0, 1.0));
    SimulationBuilder::new(tank.isph, tank.fluid)
        .wall(tank.walls)
        .thermal_structure(Box::new(floe), Box::new(ice), vec![e_ice; n_floe])
        .heat(heat, Box::new(h2o), vec![e_water; n_fluid])
        .force_relaxation(0.5)
        .build()
        .expect("valid simulation")
}

fn full(c: &mut Criterion) {
    let (n, label) = target();
    let mut sim = full_scene(n);
    let particles = sim.fluid().particles.len();
    let mut group = c.benchmark_group(format!("coupled_step/full/N={label}"));
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(if n > 20_000 { 30 } else { 8 }));
    group.throughput(Throughput::Elements(particles as u64));
    // Seconds: whole step, fluid, structures, heat; steps.
    let mut shares = [0.0; 4];
    let mut steps = 0usize;
    group.bench_function("step", |b| {
        b.iter_custom(|iters| {
            let mut seconds = 0.0;
            for _ in 0..iters {
                if sim.time() > WINDOW {
                    sim = full_scene(n);
                }
                let r = sim.step().expect("stable step");
                seconds += r.step_seconds;
                shares[0] += r.step_seconds;
                shares[1] += r.fluid.step_seconds;
                shares[2] += r.structure_seconds;
                shares[3] += r.heat.map_or(0.0, |h| h.step_seconds);
                steps += 1;
            }
            Duration::from_secs_f64(seconds)
        })
    });
    group.finish();
    let [total, fluid, structures, heat] = shares;
    println!(
        "full coupled step, {particles} fluid particles, {steps} steps: {:.2} ms per step; \
         fluid {:.1}%, structure sub-steps {:.1}%, heat {:.1}%, coupling (interface forces, \
         views, conversion) {:.1}%",
        1e3 * total / steps as f64,
        100.0 * fluid / total,
        100.0 * structures / total,
        100.0 * heat / total,
        100.0 * (total - fluid - structures - heat) / total
    );
}

criterion_group!(benches, fluid_only, full);
criterion_main!(benches);
