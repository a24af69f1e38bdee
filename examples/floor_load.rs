//! The load a fixed floor takes from a water column at rest, and how it depends on the gap
//! between the water and the floor: the hydrostatic plate's tank (`1 m` wide, `2 m` deep) on
//! the plate's lattice made a fixed rigid body, lowered by fractions of a spacing under the
//! water's lattice (`floe_coupling::cases::fixed_floor_load`). The interface force of
//! eq. (13) over the column's weight `ρ g H L`, over the whole floor and between the clamps
//! (`0 < x < L`), at the end of `T_END`, summed as printed (`symmetric`) and renormalised
//! (`renormalised`, the default: `floe_coupling::InterfacePressure`). The water stays at
//! rest: its wall condition does not see the gap.
//!
//! ```text
//! cargo run --release --example floor_load -- [N_THICK=4] [SHIFTS=0,0.005,0.01,0.02,0.05] [T_END=0.1] [OUT_DIR]
//! ```
//! `N_THICK` sets the spacing `Δx = 0.05 m / N_THICK` as in `hydrostatic_plate`; `SHIFTS`
//! is a comma-separated list of how far the floor is lowered, in spacings. Writes
//! `floor_load.csv` (form, shift, force over weight on the whole floor and between the
//! clamps, fluid particles, steps, wall time).

mod common;

use floe::coupling::InterfacePressure;
use floe::coupling::cases::fixed_floor_load;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n_thick: usize = common::arg(0, "N_THICK", 4)?;
    let shifts: String = common::arg(1, "SHIFTS", "0,0.005,0.01,0.02,0.05".to_string())?;
    let t_end: f64 = common::arg(2, "T_END", 0.1)?;
    let out = common::out_dir(3, "out/floor_load")?;
    let mut rows = Vec::new();
    for (name, form) in [
        ("symmetric", InterfacePressure::Symmetric),
        ("renormalised", InterfacePressure::Renormalised),
    ] {
        for shift in shifts.split(',') {
            let shift: f64 = shift.trim().parse()?;
            let start = std::time::Instant::now();
            let load = fixed_floor_load(n_thick, shift, t_end, form)?;
            let wall = start.elapsed().as_secs_f64();
            println!(
                "{name}: {n_thick} across, floor lowered {shift} Δx: force / weight {:.5} \
                 (between the clamps {:.5}), {} fluid particles, {} steps, {wall:.1} s",
                load.whole, load.between_clamps, load.fluid_particles, load.steps
            );
            rows.push(format!(
                "{name},{shift},{:.6},{:.6},{},{},{wall:.2}",
                load.whole, load.between_clamps, load.fluid_particles, load.steps
            ));
        }
    }
    common::write_csv(
        &out.join("floor_load.csv"),
        "form,shift,force_over_weight,inside_over_weight,fluid_particles,steps,wall_s",
        rows,
    )?;
    Ok(())
}
