//! Lattice errors of the plain SPH operators for every kernel, dimension and `h/Δx`, with
//! the cost (neighbours per particle, wall time of a density evaluation): the measurement
//! behind the default `h = 1.3 Δx`.
//!
//! ```text
//! cargo run --release --example kernel_lattice_study -- [OUT_DIR]
//! ```
//!
//! Each case is a fully periodic regular lattice (no edges), so every particle sees the
//! infinite-lattice sums: the density error `Σ m W / ρ₀ - 1` and the position-divergence
//! error `∇·r / D - 1`. Writes `kernels.csv`, `kernels.md` and the plot `kernels.png`
//! (default `docs/validation/`).

use floe::scenario::plot;

use floe::kernel::operators;
use floe::kernel::{
    CellGrid, Kernel, KernelShape, M4, NeighbourList, Pairs, ParticleSet, Periodicity, SphKernel,
    Vector, WendlandC2, WendlandC4, lattice,
};
use plot::{Panel, Series};
use std::fmt::Write as _;
use std::time::Instant;

const DX: f64 = 0.01;
const RHO: f64 = 1000.0;
const RATIOS: [f64; 8] = [1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.7, 2.0];
const KERNELS: [&str; 3] = [M4::NAME, WendlandC2::NAME, WendlandC4::NAME];

/// One row of the study.
struct Row {
    kernel: &'static str,
    dim: usize,
    ratio: f64,
    particles: usize,
    neighbours: f64,
    density_error: f64,
    div_r_error: f64,
    ns_per_particle: f64,
}

/// Measures one kernel in `D` dimensions at `h = ratio Δx` on a periodic lattice of `n`
/// cells per axis.
fn measure<S: KernelShape, const D: usize>(ratio: f64, n: usize) -> Result<Row, floe::Error> {
    let side = n as f64 * DX;
    let x = lattice::fill_box(Vector::<D>::zeros(), Vector::<D>::repeat(side), DX)?;
    let set = ParticleSet::from_lattice(x, DX, RHO)?;
    let kernel = SphKernel::<S, D>::new(ratio * DX)?;
    let mut periodicity = Periodicity::none();
    for k in 0..D {
        periodicity = periodicity.with_axis(k, 0.0, side)?;
    }
    let mut grid = CellGrid::new(kernel.support_radius(), periodicity)?;
    grid.build(&set.position)?;
    let mut list = NeighbourList::new();
    grid.neighbours_within(&mut list);
    let pairs = Pairs::new(&set.position, &set.position, &list, &periodicity)?;
    let mut volume = Vec::new();
    set.volumes_into(&mut volume);

    let mut rho = vec![0.0; set.len()];
    let repeats = 5;
    let start = Instant::now();
    for _ in 0..repeats {
        rho.fill(0.0);
        operators::add_self_density(&kernel, &set.mass, &mut rho)?;
        operators::summation_density(&pairs, &kernel, &set.mass, &mut rho)?;
    }
    let elapsed = start.elapsed().as_secs_f64() / repeats as f64;
    let mut div = vec![0.0; set.len()];
    operators::position_divergence(&pairs, &kernel, &volume, &mut div)?;

    // Periodic lattice: every particle is equivalent; report the worst.
    let worst = |v: &[f64], reference: f64| {
        v.iter()
            .map(|x| x / reference - 1.0)
            .fold(0.0f64, |a, e| if e.abs() > a.abs() { e } else { a })
    };
    Ok(Row {
        kernel: S::NAME,
        dim: D,
        ratio,
        particles: set.len(),
        neighbours: list.n_pairs() as f64 / set.len() as f64,
        density_error: worst(&rho, RHO),
        div_r_error: worst(&div, D as f64),
        ns_per_particle: elapsed * 1e9 / set.len() as f64,
    })
}

fn all_ratios<S: KernelShape, const D: usize>(
    n: usize,
    rows: &mut Vec<Row>,
) -> Result<(), floe::Error> {
    for ratio in RATIOS {
        rows.push(measure::<S, D>(ratio, n)?);
    }
    Ok(())
}

/// The plot of the table: density error (top row) and `∇·r` error (bottom row) in percent
/// against `h/Δx`, one panel per dimension, one series per kernel.
fn error_panels(rows: &[Row]) -> Vec<Panel> {
    let measures = [
        ("density error Σ m W/ρ₀ − 1", true),
        ("∇·r error ∇·r/D − 1", false),
    ];
    let value = |r: &Row, density: bool| {
        if density {
            r.density_error
        } else {
            r.div_r_error
        }
    };
    let mut panels = Vec::new();
    for (label, density) in measures {
        for dim in 1..=3 {
            panels.push(Panel {
                title: format!("{label}, {dim}-D"),
                x_label: "h/Δx".into(),
                y_label: "error (%)".into(),
                log_x: false,
                log_y: false,
                series: KERNELS
                    .iter()
                    .enumerate()
                    .map(|(style, &kernel)| Series {
                        name: kernel.into(),
                        points: rows
                            .iter()
                            .filter(|r| r.kernel == kernel && r.dim == dim)
                            .map(|r| (r.ratio, 100.0 * value(r, density)))
                            .collect(),
                        style,
                    })
                    .collect(),
            });
        }
    }
    panels
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or("docs/validation".into()));
    std::fs::create_dir_all(&out)?;
    let wall = Instant::now();
    let mut rows = Vec::new();
    all_ratios::<M4, 1>(4000, &mut rows)?;
    all_ratios::<WendlandC2, 1>(4000, &mut rows)?;
    all_ratios::<WendlandC4, 1>(4000, &mut rows)?;
    all_ratios::<M4, 2>(200, &mut rows)?;
    all_ratios::<WendlandC2, 2>(200, &mut rows)?;
    all_ratios::<WendlandC4, 2>(200, &mut rows)?;
    all_ratios::<M4, 3>(32, &mut rows)?;
    all_ratios::<WendlandC2, 3>(32, &mut rows)?;
    all_ratios::<WendlandC4, 3>(32, &mut rows)?;

    let mut csv = String::from(
        "kernel,dim,h_over_dx,particles,neighbours_per_particle,density_error,div_r_error,density_ns_per_particle\n",
    );
    let mut md = String::from(
        "# Kernel lattice errors\n\n\
         Generated by `cargo run --release --example kernel_lattice_study` (do not edit).\n\n\
         Plain SPH sums on a fully periodic regular lattice (every particle sees the infinite\n\
         lattice): summation-density error `Σ m W/ρ₀ - 1` and position-divergence error\n\
         `∇·r/D - 1` against `h/Δx`, with the cost — neighbours per particle and wall time of\n\
         one density evaluation per particle (one run, this machine, all threads; compare\n\
         within the table only).\n\n\
         ![Density and ∇·r lattice errors against h/Δx for each kernel in 1, 2 and 3 \
         dimensions](kernels.png)\n\n\
         | kernel | D | h/Δx | neighbours | density error | ∇·r error | density ns/particle |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{},{:.2},{:.6e},{:.6e},{:.1}",
            r.kernel,
            r.dim,
            r.ratio,
            r.particles,
            r.neighbours,
            r.density_error,
            r.div_r_error,
            r.ns_per_particle
        )?;
        writeln!(
            md,
            "| {} | {} | {:.1} | {:.1} | {:+.3}% | {:+.3}% | {:.0} |",
            r.kernel,
            r.dim,
            r.ratio,
            r.neighbours,
            100.0 * r.density_error,
            100.0 * r.div_r_error,
            r.ns_per_particle
        )?;
    }
    writeln!(
        md,
        "\nWall time of the whole study: {:.1} s on {} threads.",
        wall.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    )?;
    std::fs::write(out.join("kernels.csv"), csv)?;
    std::fs::write(out.join("kernels.md"), md)?;
    plot::line_plot(&out.join("kernels.png"), 3, &error_panels(&rows))?;
    println!(
        "wrote {}/kernels.csv, kernels.md and kernels.png",
        out.display()
    );
    Ok(())
}
