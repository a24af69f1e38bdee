//! The incompressible SPH step at ~10⁴ and ~10⁵ fluid particles on two scenes — the still
//! 2-D tank and the dam break (a square column collapsing, in its first steps) — with the
//! iterative (floe's CG + IC(0)), the direct (sparse Cholesky) pressure solver and, as the
//! baseline floe's CG replaced, faer's matrix-free CG with faer-precond's IC(0), side by
//! side:
//!
//! - `isph_step/<scene>/N=…/<solver>/step`: one full step;
//! - `…/assemble`, `…/solve`: the PPE assembly alone and the PPE solve alone, timed inside
//!   real steps from [`StepReport`] (criterion sees only that part of each step's time);
//! - `isph_step/dam_break/N=…/cg-ic0/step/1thr`: the full step on one thread (the others
//!   run on two).
//!
//! Besides criterion's times, each full-step benchmark prints the PPE's share of the step
//! and the solver iterations per step warm-started from the last pressure, and then the
//! iterations of the same step started cold (from zero pressure).
//!
//! Run with `cargo bench --bench isph_step`; filter with e.g. `-- dam_break/N=1e4`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dyn_stack::{MemBuffer, MemStack};
use faer::matrix_free::InitialGuessStatus;
use faer::matrix_free::conjugate_gradient::{
    CgError, CgParams, conjugate_gradient, conjugate_gradient_scratch,
};
use faer::sparse::SparseColMatRef;
use faer::{MatMut, MatRef, Par};
use faer_precond::Ic0;
use floe::isph::cases::{martin_moyce_scene, tank_at_rest};
use floe::isph::{
    Boundary, ConjugateGradient, Fluid, FluidParams, Isph, PressureSolver, SparseCholesky,
    StepReport,
};
use floe::kernel::{CubicSpline, ParticleSet};
use std::time::Duration;

/// Sizes: particles over the depth of the 1 m tank, or across the 1 m column (10⁴, ~10⁵).
const SIZES: [(usize, &str); 2] = [(100, "1e4"), (316, "1e5")];

/// Makes a fresh pressure solver.
type SolverFactory = fn() -> Box<dyn PressureSolver>;

/// The solvers compared.
const SOLVERS: [(&str, SolverFactory); 3] = [
    ("cg-ic0", || Box::new(ConjugateGradient::default())),
    ("faer-cg-ic0", || Box::new(FaerCg)),
    ("cholesky", || Box::new(SparseCholesky)),
];

/// faer 0.24's `matrix_free::conjugate_gradient` with faer-precond's IC(0), sequential: the
/// PPE solver before floe's own (`floe::kernel::sparse::Pcg`), kept here as its baseline.
#[derive(Debug)]
struct FaerCg;

impl PressureSolver for FaerCg {
    fn name(&self) -> &'static str {
        "faer CG + IC(0)"
    }

    fn solve(
        &mut self,
        a: SparseColMatRef<'_, usize, f64>,
        b: &[f64],
        x: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<usize, String> {
        let pc = Ic0::try_new(a).map_err(|e| format!("IC(0): {e:?}"))?;
        let n = b.len();
        let par = Par::Seq;
        let mut buffer = MemBuffer::new(conjugate_gradient_scratch(&pc, a, 1, par));
        let params = CgParams {
            // faer 0.24.4 reports false convergence with `Zero`.
            initial_guess: InitialGuessStatus::MaybeNonZero,
            abs_tolerance: 0.0,
            rel_tolerance: tolerance,
            max_iters: max_iterations,
            ..Default::default()
        };
        let result = conjugate_gradient(
            MatMut::from_column_major_slice_mut(x, n, 1),
            &pc,
            a,
            MatRef::from_column_major_slice(b, n, 1),
            params,
            |_| {},
            par,
            MemStack::new(&mut buffer),
        );
        match result {
            Ok(info) => Ok(info.iter_count),
            Err(CgError::NoConvergence { .. }) => Ok(max_iterations),
            Err(e) => Err(format!("{e:?}")),
        }
    }
}

/// A scene: the solver, its fluid and its walls, and the fluid at the start with the time
/// since it was last restarted from it.
struct Scene {
    isph: Isph<CubicSpline<2>, 2>,
    fluid: Fluid<2>,
    walls: ParticleSet<2>,
    initial: Fluid<2>,
    elapsed: f64,
}

/// Simulated time after which a scene restarts from its initial state (s): the measured
/// steps stay within the first 0.1 s of the collapse (T = t√(g/a) ≤ 0.31 for a = 1 m),
/// which the dam break runs stably, however many steps criterion asks for.
const WINDOW: f64 = 0.1;

/// The scenes: still tank and dam-break column, `n` particles over the depth / across.
fn scene(name: &str, n: usize, solver: Box<dyn PressureSolver>) -> Scene {
    let (isph, fluid, walls) = match name {
        "tank" => tank_at_rest::<2>(1.0, 1.0, n, solver).expect("valid tank"),
        _ => martin_moyce_scene(1.0, n, FluidParams::water(), solver).expect("valid column"),
    };
    let initial = fluid.clone();
    Scene {
        isph,
        fluid,
        walls,
        initial,
        elapsed: 0.0,
    }
}

/// One adaptive step of the scene (restarted first when its window is over).
fn step(s: &mut Scene, wall_pressure: &mut [f64]) -> StepReport {
    if s.elapsed > WINDOW {
        s.fluid.clone_from(&s.initial);
        s.elapsed = 0.0;
    }
    let dt = s.isph.stable_dt(&s.fluid);
    let mut bounds = [Boundary {
        particles: &s.walls,
        acceleration: None,
        pressure: wall_pressure,
    }];
    let report = s
        .isph
        .step(&mut s.fluid, &mut bounds, dt)
        .expect("stable step");
    s.elapsed += dt;
    report
}

/// Which part of the step a benchmark times.
#[derive(Clone, Copy)]
enum Part {
    Step,
    Assemble,
    Solve,
}

impl Part {
    fn name(self) -> &'static str {
        match self {
            Part::Step => "step",
            Part::Assemble => "assemble",
            Part::Solve => "solve",
        }
    }

    fn seconds(self, r: &StepReport) -> f64 {
        match self {
            Part::Step => r.step_seconds,
            Part::Assemble => r.assemble_seconds,
            Part::Solve => r.solve_seconds,
        }
    }
}

/// Benchmarks `part` of the step of the scene `s` on `threads` threads; after a full-step
/// benchmark, prints the PPE share and the iterations warm and cold.
fn bench_part(c: &mut Criterion, id: &str, s: &mut Scene, part: Part, threads: usize) {
    let mut group = c.benchmark_group(id);
    let n = s.fluid.particles.len();
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(if n > 20_000 { 15 } else { 4 }));
    group.throughput(Throughput::Elements(n as u64));
    let mut wall_pressure = vec![0.0; s.walls.len()];
    let (mut ppe, mut total, mut iterations, mut steps) = (0.0, 0.0, 0, 0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("rayon thread pool");
    let label = match threads {
        2 => part.name().to_string(),
        _ => format!("{}/{threads}thr", part.name()),
    };
    group.bench_function(label, |b| {
        b.iter_custom(|iters| {
            let mut seconds = 0.0;
            for _ in 0..iters {
                let r = pool.install(|| step(s, &mut wall_pressure));
                seconds += part.seconds(&r);
                ppe += r.assemble_seconds + r.solve_seconds;
                total += r.step_seconds;
                iterations += r.iterations;
                steps += 1;
            }
            Duration::from_secs_f64(seconds)
        });
    });
    group.finish();
    // Skipped by a filter: no steps ran, nothing to report.
    if let (Part::Step, true) = (part, steps > 0) {
        // The same state once more, warm and then cold (pressure reset to zero).
        let (saved, elapsed) = (s.fluid.clone(), s.elapsed);
        let warm_it = step(s, &mut wall_pressure).iterations;
        s.fluid.clone_from(&saved);
        s.fluid.pressure.iter_mut().for_each(|p| *p = 0.0);
        s.elapsed = elapsed;
        let cold_it = step(s, &mut wall_pressure).iterations;
        (s.fluid, s.elapsed) = (saved, elapsed);
        println!(
            "{id}/{threads}thr: PPE share {:.0}% of the step, {:.1} solver iterations per step \
             warm ({steps} steps); one more step: {warm_it} warm vs {cold_it} cold",
            100.0 * ppe / total,
            iterations as f64 / steps as f64,
        );
    }
}

/// Every scene, size and solver: full step, assembly, solve; threads for the dam break.
fn isph_step(c: &mut Criterion) {
    for scene_name in ["tank", "dam_break"] {
        for (n, label) in SIZES {
            for (solver_name, solver) in SOLVERS {
                let id = format!("isph_step/{scene_name}/N={label}/{solver_name}");
                let mut s = scene(scene_name, n, solver());
                for part in [Part::Step, Part::Assemble, Part::Solve] {
                    bench_part(c, &id, &mut s, part, 2);
                }
                if scene_name == "dam_break" && solver_name == "cg-ic0" {
                    let mut s = scene(scene_name, n, solver());
                    bench_part(c, &id, &mut s, Part::Step, 1);
                }
            }
        }
    }
}

criterion_group!(benches, isph_step);
criterion_main!(benches);
