//! The PPE's conjugate gradient with IC(0) against smoothed-aggregation multigrid
//! (`floe::kernel::sparse::Pcg`) on the SPH-pattern model problem
//! ([`lattice_laplacian`], radius 2.6 spacings) of 48², 96² and 192² unknowns, solved from
//! zero to 1e-8 (each benchmark prints its iteration count). `MULTIGRID_FROM`
//! (`floe::isph`) is set from these.
//!
//! Run with `cargo bench --bench pcg_lattice`; filter with e.g. `-- N=9216`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use floe::kernel::sparse::{Pcg, PcgPreconditioner, SymmetricCsr, lattice_laplacian};
use std::time::Duration;

fn pcg_lattice(c: &mut Criterion) {
    for k in [48usize, 96, 192] {
        let (ptr, idx, values) = lattice_laplacian(k, 2.6, |_, _| 1.0);
        let a = SymmetricCsr {
            ptr: &ptr,
            idx: &idx,
            values: &values,
        };
        let n = a.n();
        // A right-hand side without structure: a multiplicative hash of the row index.
        let b: Vec<f64> = (0..n)
            .map(|i| ((i * 2_654_435_761) % 1000) as f64 / 1000.0 - 0.5)
            .collect();
        let mut group = c.benchmark_group(format!("pcg_lattice/N={n}"));
        group.sample_size(10);
        group.warm_up_time(Duration::from_secs(1));
        group.measurement_time(Duration::from_secs(3));
        group.throughput(Throughput::Elements(n as u64));
        for (label, pc) in [
            ("ic0", PcgPreconditioner::IncompleteCholesky),
            ("sa-amg", PcgPreconditioner::SmoothedAggregation),
        ] {
            let mut pcg = Pcg::new(pc);
            let mut x = vec![0.0; n];
            let iterations = pcg.solve(a, &b, &mut x, 1e-8, 5000).expect("SPD");
            println!("pcg_lattice/N={n}/{label}: {iterations} iterations");
            group.bench_function(label, |bench| {
                bench.iter(|| {
                    x.fill(0.0);
                    pcg.solve(a, &b, &mut x, 1e-8, 5000).expect("SPD")
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, pcg_lattice);
criterion_main!(benches);
