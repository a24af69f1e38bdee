//! A 2-D rigid box floating in a tank at rest (issue 6): draft after settling against
//! Archimedes, and the heave period of its decaying oscillation about equilibrium (the box
//! is released half a spacing above its floating position) against linear potential flow in
//! the same tank.
//!
//! ```text
//! cargo run --release --example floating_box -- [DENSITY_RATIO=0.5] [N_DEPTH=20] [T_END=3] [RELAXATION=1] [OUT_DIR] [ITERATIONS=1] [FREE=1] [RELEASE=0]
//! ```
//! `RELEASE`: whole spacings by which the box starts above its lattice-rounded draft (a
//! larger first excursion; the water fills the lattice under it).
//! Measured (release, `InterfacePressure::Renormalised`, issue 6): the box oscillates about
//! its equilibrium at a heave period of 0.654 s at 20 particles over the depth and 0.645 s at
//! 40 (ratio 0.5; 0.712 s at 0.917), 8.0% and 9.3% (13.9%) under linear potential flow in the
//! same tank, 0.711 s (0.827 s) (`tank_heave`; the high-frequency added-mass estimate, which
//! leaves out the frequency and the tank, gives 0.794 s and 0.918 s), and the oscillation
//! decays slowly in the closed tank (±1.4 mm over t ∈ [2, 3] s after ±5.7 mm in the first
//! second). With the symmetric sum of eq. 13 (`InterfacePressure::Symmetric`) the box did not
//! oscillate: after its first excursion it crept back over ~2 s without crossing the
//! equilibrium, held by that sum's dependence on the water–box gap.
//!
//! Writes `draft.csv` (t, draft, height of the box's bottom, vertical force over weight, box speed, Newton residual) and
//! `summary.csv` (draft vs Archimedes, heave period vs the estimate, cost).

mod common;

use floe::coupling::cases::{
    FloatingBox, floating_box, heave_period, heave_period_estimate, tank_heave,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let ratio: f64 = common::arg(0, "DENSITY_RATIO", 0.5)?;
    let n_depth: usize = common::arg(1, "N_DEPTH", 20)?;
    let t_end: f64 = common::arg(2, "T_END", 3.0)?;
    let relaxation: f64 = common::arg(3, "RELAXATION", 1.0)?;
    let out = common::out_dir(4, "out/floating_box")?;
    let coupling_iterations: usize = common::arg(5, "ITERATIONS", 1)?;
    // 0: heave only; 1: free to heave, sway and roll.
    let free: u8 = common::arg(6, "FREE", 1)?;
    let (width, depth, size) = (0.6, 0.2, (0.2, 0.1));
    let dx = depth / n_depth as f64;
    // Released on the lattice with its draft rounded to whole spacings.
    let release: u32 = common::arg(7, "RELEASE", 0)?;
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
        coupling_iterations,
        sway: None,
        lid: None,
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
        "density_ratio,n_depth,relaxation,draft,archimedes,heave_period,first_excursion_x2,tank_period,estimate,fluid_particles,box_particles,steps,wall_s",
        [format!(
            "{ratio},{n_depth},{relaxation},{draft:.6e},{:.6e},{},{:.5},{tank:.5},{estimate:.5},{},{},{},{:.2}",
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
