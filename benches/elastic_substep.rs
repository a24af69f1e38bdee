//! One elastic sub-step (kick–drift–kick with one force evaluation: deformation gradient,
//! stress, hourglass and damping terms, forces) of a free square sea-ice floe (E = 1e8 Pa, ν = 0.3,
//! Δx = 1 cm, h = 1.3 Δx, default hourglass and Kelvin–Voigt damping) at 625 particles
//! (the size of the seed scene's plate at Δx = 4 cm), 10⁴ and ~10⁵ particles, on 1 and 2
//! rayon threads, with the linear (default) and the quadratic reference gradient
//! (`GradientOrder`, which brings its own hourglass control). Criterion reports time per
//! sub-step; elements = particles, so the throughput is particle-sub-steps per second.
//!
//! Run with `cargo bench --bench elastic_substep`; filter with e.g. `-- N=1e4`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use floe::elastic::cases::ice_floe;
use floe::elastic::{ElasticParams, GradientOrder, Structure};
use std::time::Duration;

/// Floe sizes: particles per side (625, 10⁴, 99 856 particles).
const SIZES: [(usize, &str); 3] = [(25, "6e2"), (100, "1e4"), (316, "1e5")];

/// Rayon thread counts measured.
const THREADS: [usize; 2] = [1, 2];

fn elastic_substep(c: &mut Criterion) {
    for (n_side, label) in SIZES {
        let mut group = c.benchmark_group(format!("elastic_substep/N={label}"));
        group.sample_size(10);
        group.warm_up_time(Duration::from_secs(1));
        group.measurement_time(Duration::from_secs(if n_side > 200 { 10 } else { 4 }));
        group.throughput(Throughput::Elements((n_side * n_side) as u64));
        for (gradient, name) in [
            (GradientOrder::Linear, "linear"),
            (GradientOrder::Quadratic, "quadratic"),
        ] {
            let params = ElasticParams {
                gradient,
                ..ElasticParams::default()
            };
            let mut body = ice_floe(n_side, 0.01, params).expect("valid floe");
            let dt = body.stable_dt();
            for threads in THREADS {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .expect("thread pool");
                group.bench_function(format!("{name}/threads={threads}"), |b| {
                    b.iter(|| pool.install(|| body.advance(dt).expect("stable sub-step")));
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, elastic_substep);
criterion_main!(benches);
