//! The load a fixed floor takes from a water column at rest, and how it depends on the gap
//! between the water and the floor: the hydrostatic plate's tank (`1 m` wide, `2 m` deep) on
//! the plate's lattice made a fixed rigid body, lowered by fractions of a spacing under the
//! water's lattice. The interface force of eq. (13) (`floe_coupling::interface_pressure_force`)
//! over the column's weight `ρ g H L`, over the whole floor and between the clamps
//! (`0 < x < L`), at the end of `T_END` (the water stays at rest: its wall condition does not
//! see the gap).
//!
//! ```text
//! cargo run --release --example floor_load -- [N_THICK=4] [SHIFTS=0,0.005,0.01,0.02] [T_END=0.1] [OUT_DIR]
//! ```
//! `N_THICK` sets the spacing `Δx = 0.05 m / N_THICK` as in `hydrostatic_plate`; `SHIFTS`
//! is a comma-separated list of how far the floor is lowered, in spacings. Writes
//! `floor_load.csv` (shift, force over weight on the whole floor and between the clamps,
//! fluid particles, steps, wall time).

mod common;

use floe::coupling::SimulationBuilder;
use floe::coupling::cases::water_tank;
use floe::elastic::{Constraint, RigidBody};
use floe::kernel::{Vector, lattice};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n_thick: usize = common::arg(0, "N_THICK", 4)?;
    let shifts: String = common::arg(1, "SHIFTS", "0,0.005,0.01,0.02".to_string())?;
    let t_end: f64 = common::arg(2, "T_END", 0.1)?;
    let out = common::out_dir(3, "out/floor_load")?;
    let (l, thick, depth) = (1.0, 0.05, 2.0);
    let dx = thick / n_thick as f64;
    let weight = 1000.0 * 9.81 * depth * l;
    let mut rows = Vec::new();
    for shift in shifts.split(',') {
        let shift: f64 = shift.trim().parse()?;
        let start = std::time::Instant::now();
        let floor = lattice::fill_box(
            Vector::<2>::new(-3.0 * dx, -thick - shift * dx),
            Vector::<2>::new(l + 3.0 * dx, -shift * dx),
            dx,
        )?;
        let g = Vector::<2>::new(0.0, -9.81);
        let body = RigidBody::from_lattice(floor, dx, 2700.0, Constraint::Fixed, g)?;
        let tank = water_tank(l, depth, depth + 4.0 * dx, dx, false, |_| false)?;
        let n_fluid = tank.fluid.particles.len();
        let mut sim = SimulationBuilder::new(tank.isph, tank.fluid)
            .wall(tank.walls)
            .structure(Box::new(body))
            .build()?;
        let steps = sim.run(t_end, &mut [])?;
        let x = sim.structure(0).ok_or("no floor")?.positions();
        let f = sim.structure_forces(0).ok_or("no floor")?;
        let whole: f64 = f.iter().map(|f| f[1]).sum();
        let inside: f64 = x
            .iter()
            .zip(f)
            .filter(|(x, _)| x[0] > 0.0 && x[0] < l)
            .map(|(_, f)| f[1])
            .sum();
        let wall = start.elapsed().as_secs_f64();
        println!(
            "{n_thick} across (Δx = {dx:.5} m), floor lowered {shift} Δx: force / weight {:.5} \
             (between the clamps {:.5}), {n_fluid} fluid particles, {steps} steps, {wall:.1} s",
            -whole / weight,
            -inside / weight
        );
        rows.push(format!(
            "{shift},{:.6},{:.6},{n_fluid},{steps},{wall:.2}",
            -whole / weight,
            -inside / weight
        ));
    }
    common::write_csv(
        &out.join("floor_load.csv"),
        "shift,force_over_weight,inside_over_weight,fluid_particles,steps,wall_s",
        rows,
    )?;
    Ok(())
}
