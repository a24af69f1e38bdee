//! Melting conversion (issue 6, acceptance "melting block"): an ice block held in still warm
//! water in an insulated tank. Heat flows from the water into the block's submerged faces;
//! ice particles whose liquid fraction reaches 1 leave the block and join the fluid with
//! their mass, velocity and enthalpy.
//!
//! **What is scaled for CI, and why.** The real case (ice at −1 °C in water at 20 °C, the
//! example `melting_block`) needs `L + c_ice · 1 K ≈ 3.36e5 J/kg` per ice particle: at
//! Δx = 2 mm the first face layer takes of the order of a minute of simulated time to melt,
//! tens of thousands of fluid steps. Here the block starts at the melting point with 99.5% of
//! its latent heat already supplied (`φ = 0.995`, a block that has been melting for a
//! while), so its faces melt within 2 s (measured: 28 of 180 particles, the whole bottom
//! row and both submerged side columns, in 5 steps of conversions). Conduction, conversion and every
//! conservation law are the same code; only the latent heat still to supply is smaller.
//! The block is held fixed (`Constraint::Fixed`), its top 16 mm above the water: the
//! dry part receives heat only through the ice, whose particles are all at 0 °C.

use floe_coupling::cases::{MELTING_BLOCK, MeltingBlock, melting_block};
use floe_kernel::{CubicSpline, Kernel};

/// The CI variant of the melting block (see the module documentation): Δx = 2 mm, water at
/// 20 °C, the block at 0 °C and `φ = 0.995`, 2 s.
#[test]
fn a_held_ice_block_melts_on_its_submerged_faces_conserving_mass_and_energy() {
    let dx = 0.002;
    let run = melting_block(&MeltingBlock {
        dx,
        water_temperature: 20.0,
        ice_temperature: 0.0,
        ice_liquid_fraction: 0.995,
        t_end: 2.0,
    })
    .unwrap();
    let (_, waterline, lo, hi) = MELTING_BLOCK;
    let reach = CubicSpline::<2>::new(1.3 * dx).unwrap().support_radius();
    let at = &run.converted_at;
    let count = |f: &dyn Fn(&floe_kernel::Vector<2>) -> bool| at.iter().filter(|x| f(x)).count();
    let dry = count(&|x| x[1] > waterline + reach);
    let bottom = count(&|x| x[1] < lo[1] + dx);
    let left = count(&|x| x[0] < lo[0] + dx && x[1] < waterline);
    let right = count(&|x| x[0] > hi[0] - dx && x[1] < waterline);
    let worst = |f: &dyn Fn(&floe_coupling::cases::MeltSample) -> f64| {
        run.samples.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
    };
    let (mass, energy) = (worst(&|s| s.mass_error), worst(&|s| s.energy_error));
    let melt_drop = run
        .samples
        .windows(2)
        .map(|w| w[0].melted_mass - w[1].melted_mass)
        .fold(0.0, f64::max);
    let particles = run.samples[0].particles;
    let last = run.samples.last().unwrap();
    let steps_with = run
        .samples
        .windows(2)
        .filter(|w| w[1].converted > w[0].converted)
        .count();
    println!(
        "{} steps; converted {} of {} particles (in {steps_with} steps): bottom face \
         {bottom}, left {left}, right {right}, dry top (> {reach:.4} m above the waterline) \
         {dry}; worst |ΔM|/M {mass:.2e}, |ΔE|/E {energy:.2e}; largest melted-mass drop \
         {melt_drop:.2e} kg/m of a {:.3e} kg/m block; {:.1} s",
        run.samples.len(),
        last.converted,
        run.block_particles,
        run.block_mass,
        run.wall_seconds
    );
    // Every submerged face melts; nothing beyond the water's reach does.
    assert!(bottom > 0 && left > 0 && right > 0);
    assert_eq!(dry, 0);
    assert_eq!(last.converted, at.len());
    // No particle is lost or made.
    assert!(run.samples.iter().all(|s| s.particles == particles));
    // Mass moves, never changes: the sums differ by their round-off only (≤ n ε with
    // n ≈ 900 terms, 1e-13).
    assert!(mass <= 1e-13);
    // Energy: the 1e-9 (the conduction sum is antisymmetric, conversions move `m e`).
    assert!(energy <= 1e-9);
    // The melted mass (converted plus Σ m φ of the particles still in the block) never
    // drops, beyond the round-off of its sum.
    assert!(melt_drop <= 1e-12 * run.block_mass);
}
