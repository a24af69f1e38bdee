//! An ice block at −1 °C held in still water at 20 °C in an insulated tank (issue 6,
//! "melting block"; [`floe::coupling::cases::MeltingBlock`]): heat conducts from the water
//! into the submerged faces, melted ice particles join the fluid. The block's dry top,
//! 16 mm above the water, receives heat only through the ice.
//!
//! ```text
//! cargo run --release --example melting_block -- [T_END=60] [DX=0.002] [ICE_T=-1] [WATER_T=20] [OUT_DIR]
//! ```
//! Writes `melt.csv` (t, particles converted, melted mass, relative energy and mass
//! errors) and `converted.csv` (where each converted particle was when it joined the fluid),
//! and prints how many converted particles came from each face.

mod common;

use floe::coupling::cases::{MELTING_BLOCK, MeltingBlock, melting_block};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let t_end: f64 = common::arg(0, "T_END", 60.0)?;
    let dx: f64 = common::arg(1, "DX", 0.002)?;
    let ice_temperature: f64 = common::arg(2, "ICE_T", -1.0)?;
    let water_temperature: f64 = common::arg(3, "WATER_T", 20.0)?;
    let out = common::out_dir(4, "out/melting_block")?;
    let run = melting_block(&MeltingBlock {
        dx,
        water_temperature,
        ice_temperature,
        ice_liquid_fraction: 0.0,
        t_end,
    })?;
    let (_, waterline, lo, hi) = MELTING_BLOCK;
    let at = &run.converted_at;
    let count = |f: &dyn Fn(f64, f64) -> bool| at.iter().filter(|x| f(x[0], x[1])).count();
    let last = run.samples.last().ok_or("no step taken")?;
    let worst = |f: fn(&floe::coupling::cases::MeltSample) -> f64| {
        run.samples.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
    };
    println!(
        "{} steps to t = {t_end} s, {:.1} s: converted {} of {} particles, melted mass \
         {:.4e} of {:.4e} kg/m; converted from the bottom face {}, sides below the waterline {}, \
         above it {}; worst |ΔE|/E {:.2e}, |ΔM|/M {:.2e}",
        run.samples.len(),
        run.wall_seconds,
        last.converted,
        run.block_particles,
        last.melted_mass,
        run.block_mass,
        count(&|_, y| y < lo[1] + dx),
        count(&|x, y| (x < lo[0] + dx || x > hi[0] - dx) && y >= lo[1] + dx && y < waterline),
        count(&|_, y| y >= waterline),
        worst(|s| s.energy_error),
        worst(|s| s.mass_error),
    );
    common::write_csv(
        &out.join("melt.csv"),
        "t,converted,melted_mass,energy_error,mass_error",
        run.samples.iter().map(|s| {
            format!(
                "{:.5},{},{:.6e},{:.3e},{:.3e}",
                s.t, s.converted, s.melted_mass, s.energy_error, s.mass_error
            )
        }),
    )?;
    common::write_csv(
        &out.join("converted.csv"),
        "x,y",
        at.iter().map(|x| format!("{:.5},{:.5}", x[0], x[1])),
    )?;
    Ok(())
}
