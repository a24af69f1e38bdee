//! The hydrostatic plate of O'Connor & Rogers (2021): a 2 m water column on an elastic plate
//! 1 m × 0.05 m clamped at both ends (ρ_s = 2700 kg/m³, E = 67.5 GPa, ν = 0.3), at several
//! resolutions; mid-span deflection averaged over t ∈ [0.25, 0.5] s (a time mean over the
//! solid's sub-steps) against plate theory (−7.06·10⁻⁵ m) and against the same plate relaxed
//! dry under the same load.
//!
//! ```text
//! cargo run --release --example hydrostatic_plate -- [N_THICK=3,4,6] [RELAXATION=0.2] [T_END=0.5] [OUT_DIR] [ITERATIONS=1] [GRADIENT=linear] [ALPHA=5] [CLAMP=particles] [MAX_DT=inf] [DAMPING=0] [UPDATE=aitken] [TOLERANCE=1e-3] [VELOCITY=end]
//! ```
//! `N_THICK` is a comma-separated list of particles through the plate; `GRADIENT` the
//! plate's reference gradient, `linear` or `quadratic` (`floe_elastic::GradientOrder`),
//! `ALPHA` its hourglass coefficient, `CLAMP` its clamp, `particles` or `face` (the latter
//! with the quadratic gradient; `floe_elastic::ClampModel`), `MAX_DT` the largest coupled
//! step (s), `DAMPING` the plate's background damping `γ` in the coupled run (1/s; the first
//! mode's damping ratio is `γ/(2ω₁)`, `ω₁` = 1692 rad/s); `UPDATE`, `TOLERANCE` and
//! `VELOCITY` the coupling iterations' interface update (`aitken` or `quasi-newton`),
//! relative tolerance and matched velocity (`end` or `mean`; `floe_coupling::CouplingIterations`). `T_END = 0` relaxes only the dry
//! plate (the solid's own error, in seconds instead of minutes) and writes `dry.csv`.
//! Otherwise it writes `deflection_<n>.csv` step by step as the run goes (t, mid-span
//! deflection at the step's end and its mean over the step's solid sub-steps, interface force
//! over the column's weight, solid sub-steps, growth of the water–plate gap at mid-span in
//! spacings) and `checkpoint_<n>.bin` (the whole state, every five minutes of wall time and
//! at the end) per resolution, and `summary.csv` (resolution,
//! relaxation, step cap, damping, mean deflection, error, the dry plate's deflection and the
//! coupled run's difference from it, particles, steps, wall time).
//! Without relaxation (`RELAXATION=1`) the explicit coupling blows up at 3 particles across
//! (t ≈ 0.4 s). Run again with the same arguments into the same `OUT_DIR`, a resolution with
//! a checkpoint continues from it bit for bit (the figures are those of the whole
//! `deflection_<n>.csv`); a checkpoint of other arguments is refused.

mod common;
#[path = "common/coupling.rs"]
mod coupling;
#[path = "common/csv_stream.rs"]
mod csv_stream;
#[path = "common/resume.rs"]
mod resume;
#[path = "common/solid.rs"]
mod solid;

use floe::coupling::Simulation;
use floe::coupling::cases::{
    HydrostaticPlate, HydrostaticPlateRun, PlateSample, dry_plate_deflection,
    hydrostatic_plate_with,
};
use floe::kernel::CubicSpline;

/// The columns of `deflection_<n>.csv`.
const HEADER: &str = "t,deflection,step_mean_deflection,force_over_weight,substeps,gap";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let list: String = common::arg(0, "N_THICK", "3,4,6".to_string())?;
    let relaxation: f64 = common::arg(1, "RELAXATION", 0.2)?;
    let t_end: f64 = common::arg(2, "T_END", 0.5)?;
    let out = common::out_dir(3, "out/hydrostatic_plate")?;
    let coupling = coupling::iterations(4, 10)?;
    let max_dt: f64 = common::arg(8, "MAX_DT", f64::INFINITY)?;
    let solid = floe::elastic::ElasticParams {
        background_damping: common::arg(9, "DAMPING", 0.0)?,
        ..solid::params(5)?
    };
    let (gradient, hourglass, clamp) = (solid.gradient, solid.hourglass, solid.clamp);
    let theory = HydrostaticPlate::theory();
    let mut summary = Vec::new();
    let mut dry_rows = Vec::new();
    for n in list.split(',') {
        let n_thick: usize = n.trim().parse()?;
        let case = HydrostaticPlate {
            n_thick,
            t_end,
            relaxation,
            coupling,
            max_dt,
            solid,
        };
        if t_end == 0.0 {
            let start = std::time::Instant::now();
            let dry = dry_plate_deflection(&case)?;
            let wall = start.elapsed().as_secs_f64();
            println!(
                "{n_thick} across, {gradient:?} gradient, α = {hourglass}, {clamp:?} clamp: dry \
                 plate {dry:.4e} m \
                 ({:+.2}% from theory), {wall:.1} s",
                100.0 * (dry / theory - 1.0)
            );
            dry_rows.push(format!(
                "{n_thick},{gradient:?},{hourglass},{clamp:?},{dry:.6e},{theory:.6e},{:.5},{wall:.2}",
                dry / theory - 1.0
            ));
            continue;
        }
        // The steps are written as they come and the state every few minutes: a long run
        // that fails or is stopped keeps them, and continues from its checkpoint.
        let path = out.join(format!("deflection_{n_thick}.csv"));
        let identity = resume::identity(&HydrostaticPlate { t_end: 0.0, ..case });
        let (mut recording, resumed) = resume::Recording::open(
            &path,
            HEADER,
            &out.join(format!("checkpoint_{n_thick}.bin")),
            "hydrostatic_plate",
            identity,
            t_end,
        )?;
        let mut on_step = |sim: &Simulation<CubicSpline<2>, 2>, s: &PlateSample| {
            let row = format!(
                "{:.6},{:.6e},{:.6e},{:.6},{},{:.6}",
                s.t, s.deflection, s.step_mean_deflection, s.force_over_weight, s.substeps, s.gap
            );
            recording.row(sim, s.t, &row)
        };
        let run =
            hydrostatic_plate_with(&case, resumed.as_ref().map(|c| &c.simulation), &mut on_step)?;
        // The whole run's figures, from its whole record.
        let samples = resume::read_rows::<6>(&path)?
            .into_iter()
            .map(
                |[
                    t,
                    deflection,
                    step_mean_deflection,
                    force_over_weight,
                    substeps,
                    gap,
                ]| {
                    PlateSample {
                        t,
                        deflection,
                        force_over_weight,
                        substeps: substeps as usize,
                        step_mean_deflection,
                        gap,
                    }
                },
            )
            .collect();
        let run = HydrostaticPlateRun { samples, ..run };
        let dry = dry_plate_deflection(&case)?;
        let mean = run.mean_deflection(0.25, 0.5);
        let error = mean / theory - 1.0;
        println!(
            "{n_thick} across (Δx = {:.4} m, {} fluid, {} plate particles): mean deflection \
             {mean:.4e} m vs {theory:.4e} m ({:+.2}%), dry plate {dry:.4e} m ({:+.2}% from \
             theory; coupled vs dry {:+.2}%), {} steps, {:.1} s",
            run.dx,
            run.particles.0,
            run.particles.1,
            100.0 * error,
            100.0 * (dry / theory - 1.0),
            100.0 * (mean / dry - 1.0),
            run.samples.len(),
            run.wall_seconds
        );
        summary.push(format!(
            "{n_thick},{:.5},{relaxation},{max_dt},{},{mean:.6e},{theory:.6e},{error:.5},{dry:.6e},{:.5},{},{},{},{:.2}",
            run.dx,
            solid.background_damping,
            mean / dry - 1.0,
            run.particles.0,
            run.particles.1,
            run.samples.len(),
            run.wall_seconds
        ));
    }
    if t_end == 0.0 {
        return Ok(common::write_csv(
            &out.join("dry.csv"),
            "n_thick,gradient,alpha,clamp,dry_deflection,theory,relative_error,wall_s",
            dry_rows,
        )?);
    }
    common::write_csv(
        &out.join("summary.csv"),
        "n_thick,dx,relaxation,max_dt,damping,mean_deflection,theory,relative_error,dry_deflection,coupled_vs_dry,fluid_particles,plate_particles,steps,wall_s",
        summary,
    )?;
    Ok(())
}
