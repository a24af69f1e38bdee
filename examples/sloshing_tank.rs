//! The violent-sloshing tank of issue 6 ("stability on hard cases"): a closed tank swayed at
//! its first sloshing mode's frequency, a rigid plate floating in it
//! ([`sloshing_tank`](floe::coupling::cases::sloshing_tank)). Reports how close any fluid
//! particle came to a solid particle's centre (the issue's penetration criterion: never below
//! half a spacing), how high the water rose, and the largest speeds.
//!
//! ```text
//! cargo run --release --example sloshing_tank -- [AMPLITUDE=0.025] [N_DEPTH=15] [PERIODS=100] [OUT_DIR]
//! ```
//! Writes `sloshing.csv` (t, closest approaches over Δx, highest fluid particle, largest fluid
//! and plate speeds, heights of the plate's bottom and centre, the vertical interface and
//! wall-contact forces on the plate over its weight, the coupling iterations and their last
//! residual, the fluid particles the safeguard moved out of a squeeze between two bodies)
//! and `summary.csv`.

mod common;

use floe::coupling::cases::{floating_box, sloshing_tank};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let amplitude: f64 = common::arg(0, "AMPLITUDE", 0.025)?;
    let n_depth: usize = common::arg(1, "N_DEPTH", 15)?;
    let periods: f64 = common::arg(2, "PERIODS", 100.0)?;
    let out = common::out_dir(3, "out/sloshing_tank")?;
    let case = sloshing_tank(n_depth, amplitude, periods);
    let run = floating_box(&case)?;
    let worst = |f: fn(&floe::coupling::cases::BoxSample) -> f64| {
        run.samples.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
    };
    let gap = -worst(|s| -s.gaps.min());
    let (fw, fb, bw) = (
        -worst(|s| -s.gaps.fluid_wall),
        -worst(|s| -s.gaps.fluid_solid),
        -worst(|s| -s.gaps.solid_wall),
    );
    println!(
        "A = {amplitude} m, {n_depth} over the depth ({:?} particles), {periods} periods \
         ({:.1} s): closest approach {gap:.4} Δx (fluid–wall {fw:.4}, fluid–plate \
         {fb:.4}, plate–wall {bw:.4}); highest water {:.3} m (still depth {} m, \
         lid {:.3} m); largest fluid speed {:.3} m/s, plate speed {:.3} m/s; {} steps, {:.1} s",
        run.particles,
        case.t_end,
        worst(|s| s.crest),
        case.depth,
        case.lid.unwrap_or(f64::NAN),
        worst(|s| s.max_speed),
        worst(|s| s.box_speed),
        run.samples.len(),
        run.wall_seconds
    );
    common::write_csv(
        &out.join("sloshing.csv"),
        "t,fluid_wall_gap,fluid_plate_gap,plate_wall_gap,crest,max_fluid_speed,plate_speed,plate_bottom,\
         plate_centre,fluid_force_over_weight,contact_over_weight,coupling_iterations,coupling_residual,squeezed",
        run.samples.iter().map(|s| {
            format!(
                "{:.6},{:.4},{:.4},{:.4},{:.5},{:.4},{:.4},{:.5},{:.5},{:.4},{:.4},{},{:.2e},{}",
                s.t,
                s.gaps.fluid_wall,
                s.gaps.fluid_solid,
                s.gaps.solid_wall,
                s.crest,
                s.max_speed,
                s.box_speed,
                s.bottom,
                s.centre,
                s.force_over_weight,
                s.contact_over_weight,
                s.coupling.0,
                s.coupling.1,
                s.squeezed
            )
        }),
    )?;
    common::write_csv(
        &out.join("summary.csv"),
        "amplitude,n_depth,periods,t_end,closest_over_dx,highest_water,max_fluid_speed,max_plate_speed,fluid_particles,plate_particles,steps,wall_s",
        [format!(
            "{amplitude},{n_depth},{periods},{:.4},{gap:.4},{:.5},{:.4},{:.4},{},{},{},{:.2}",
            case.t_end,
            worst(|s| s.crest),
            worst(|s| s.max_speed),
            worst(|s| s.box_speed),
            run.particles.0,
            run.particles.1,
            run.samples.len(),
            run.wall_seconds
        )],
    )?;
    Ok(())
}
