//! A 2-D rigid box floating in a tank at rest (issue 6): draft after settling against
//! Archimedes, and the heave period of its decaying oscillation about equilibrium (the box
//! is released half a spacing above its floating position) against linear potential flow in
//! the same tank.
//!
//! ```text
//! cargo run --release --example floating_box -- [DENSITY_RATIO=0.5] [N_DEPTH=20] [T_END=3] [RELAXATION=1] [OUT_DIR] [ITERATIONS=1] [FREE=1] [RELEASE=0] [BLEND=0] [MAX_DT=inf] [UPDATE=aitken] [TOLERANCE=1e-3] [VELOCITY=end]
//! ```
//! `RELEASE`: whole spacings by which the box starts above its lattice-rounded draft (a
//! larger first excursion; the water fills the lattice under it). `BLEND`: weight of the
//! density-invariant part of the PPE source (`PpeSource::Blend`; 0: divergence-free, the
//! paper's; the paper scene's flume uses 0.05). `MAX_DT`: cap on the step (s; the blended
//! source's equilibrium depends on it, `FloatingBox::max_dt`). `UPDATE`, `TOLERANCE`,
//! `VELOCITY`: the coupling iterations' interface update (`aitken` or `quasi-newton`),
//! relative tolerance and matched velocity (`end` or `mean`; `floe_coupling::CouplingIterations`).
//! Measured (`InterfacePressure::Renormalised`, issue 6; the reference for the period is
//! linear potential flow in the same closed tank, `tank_heave`: 0.711 s at ratio 0.5, 0.826 s
//! at 0.917): with the divergence-free source the draft is within 1.5% of Archimedes from 20
//! particles over the depth (released on the lattice), but after a heavily damped first period the box moves at a
//! period of the particle scale (five crossings −8.0% / −13.9% at 20 over the depth, −9.3% /
//! −34% at 40, released on the lattice). With `BLEND = 0.05` (the paper scene's source) and
//! the box released 1 cm higher (`RELEASE` 1, 2, 4 at 20, 40, 80 over the depth) it heaves
//! at the tank's period: +3.8% / −1.2% at 20, +2.0% / +2.1% at 40, +6.2% / +6.8% at 80,
//! the draft 0.8–2.2% shallower than Archimedes (not falling with the spacing); with
//! `MAX_DT = 2.25e-3` the drafts at 20, 40, 80 are within 1.1% and the heave within 4%, e.g.
//! `-- 0.917 40 6 1 out/fb 1 1 2 0.05 2.25e-3` (−0.32%, +2.6%; 2.5 min).
//! Writes `draft.csv` (t, draft, height of the box's bottom, vertical force over weight, box speed, Newton residual) and
//! `summary.csv` (draft vs Archimedes, heave period vs the estimate, cost).

mod common;
#[path = "common/coupling.rs"]
mod coupling;

use floe::coupling::cases::{
    FloatingBox, floating_box, heave_period, heave_period_estimate, tank_heave,
};
use floe::isph::PpeSource;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let ratio: f64 = common::arg(0, "DENSITY_RATIO", 0.5)?;
    let n_depth: usize = common::arg(1, "N_DEPTH", 20)?;
    let t_end: f64 = common::arg(2, "T_END", 3.0)?;
    let relaxation: f64 = common::arg(3, "RELAXATION", 1.0)?;
    let out = common::out_dir(4, "out/floating_box")?;
    let coupling = coupling::iterations(5, 10)?;
    // 0: heave only; 1: free to heave, sway and roll.
    let free: u8 = common::arg(6, "FREE", 1)?;
    let (width, depth, size) = (0.6, 0.2, (0.2, 0.1));
    let dx = depth / n_depth as f64;
    // Released on the lattice with its draft rounded to whole spacings.
    let release: u32 = common::arg(7, "RELEASE", 0)?;
    let blend: f64 = common::arg(8, "BLEND", 0.0)?;
    let max_dt: f64 = common::arg(9, "MAX_DT", f64::INFINITY)?;
    let initial_draft = ((ratio * size.1 / dx).round() - f64::from(release)) * dx;
    let case = FloatingBox {
        tank_width: width,
        depth,
        size,
        density_ratio: ratio,
        initial_draft,
        n_depth,
        t_end,
        free: free != 0,
        relaxation,
        coupling,
        sway: None,
        lid: None,
        cavitation_pressure: f64::NEG_INFINITY,
        source: PpeSource::with_density_weight(blend),
        max_dt,
    };
    let run = floating_box(&case)?;
    let settled = |f: fn(&floe::coupling::cases::BoxSample) -> f64| {
        let v: Vec<f64> = run
            .samples
            .iter()
            .filter(|s| s.t >= 2.0 / 3.0 * t_end)
            .map(f)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let draft = settled(|s| s.draft);
    let period = heave_period(&run.samples, settled(|s| s.centre));
    let estimate = heave_period_estimate(&case);
    let tank = tank_heave(&case).map_or(f64::NAN, |t| t.period);
    // The box is released above its equilibrium: its first excursion ends at the lowest
    // point after about half a period.
    let lowest = run.samples.iter().fold((f64::INFINITY, 0.0), |(b, t), s| {
        if s.bottom < b {
            (s.bottom, s.t)
        } else {
            (b, t)
        }
    });
    println!(
        "ratio {ratio}, {n_depth} over the depth ({:?} particles): draft {draft:.5} m vs \
         Archimedes {:.5} m ({:+.2}%); heave period {} vs potential flow in the tank \
         {tank:.4} s (high-frequency added-mass estimate {estimate:.4} s; twice the time of the \
         first excursion's lowest point: {:.4} s); {} steps, {:.1} s",
        run.particles,
        run.archimedes,
        100.0 * (draft / run.archimedes - 1.0),
        period.map_or("n/a".to_string(), |p| format!(
            "{p:.4} s ({:+.1}%)",
            100.0 * (p / tank - 1.0)
        )),
        2.0 * lowest.1,
        run.samples.len(),
        run.wall_seconds
    );
    common::write_csv(
        &out.join("draft.csv"),
        "t,draft,bottom,force_over_weight,box_speed,newton_residual",
        run.samples.iter().map(|s| {
            format!(
                "{:.6},{:.6e},{:.6e},{:.6},{:.4e},{:.2e}",
                s.t, s.draft, s.bottom, s.force_over_weight, s.box_speed, s.newton_residual
            )
        }),
    )?;
    common::write_csv(
        &out.join("summary.csv"),
        "density_ratio,n_depth,relaxation,blend,max_dt,draft,archimedes,heave_period,first_excursion_x2,tank_period,estimate,fluid_particles,box_particles,steps,wall_s",
        [format!(
            "{ratio},{n_depth},{relaxation},{blend},{max_dt},{draft:.6e},{:.6e},{},{:.5},{tank:.5},{estimate:.5},{},{},{},{:.2}",
            run.archimedes,
            period.map_or(f64::NAN, |p| p),
            2.0 * lowest.1,
            run.particles.0,
            run.particles.1,
            run.samples.len(),
            run.wall_seconds
        )],
    )?;
    Ok(())
}
