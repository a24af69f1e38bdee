//! The standard 2-D dam break (Buchner 2002): column `H = 0.6 m` high and `2H` wide, tank
//! `5.366 H`; right-wall pressure over `ρ g H` against `t* = t √(g/H)` at Buchner's probe P1
//! (`y = 0.16 m`, next to the experiment, `tests/reference/damBreak_Buchner2002_exp_P1.csv`)
//! and at the three lower heights where De Courcy et al. (2024) report a converged
//! simulation (`tests/reference/damBreak_DeCourcy2024_sim_plateau.csv`).
//!
//! ```text
//! cargo run --release --example dam_break_pressure -- [N_OVER_H=30] [T_END=7] [AV_ALPHA=0] [OUT_DIR] [DENSITY_BLEND=0.05]
//! ```
//! Writes `pressure_p1.csv` (t*, p* at P1 after every step), `pressure_wall.csv` (t*, p* at
//! every probe height) and `summary.csv` (resolution, how far the run got, the error that
//! stopped it if any, wall time), and prints the mean p* over t* ∈ [3.2, 4.5] at each height
//! beside the references. `AV_ALPHA > 0` switches on the artificial viscosity with velocity
//! scale `√(g H)`. `DENSITY_BLEND` is the weight of the density-invariant PPE source
//! (`buchner_params`' 0.05 by default; 0 for the divergence-free source alone). The plateau at
//! P1 is far below the experiment's (issue 3).

mod common;
#[path = "common/dam_break_output.rs"]
mod dam_break_output;

use floe::isph::cases::{buchner, buchner_params, mean_over, reference_points};
use floe::isph::{ArtificialViscosity, PpeSource};

/// Probe heights (m): Buchner's P1, then De Courcy et al.'s three lower sensors.
const HEIGHTS: [f64; 4] = [0.16, 0.006, 0.03, 0.06];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = common::arg(0, "N_OVER_H", 30)?;
    let t_end: f64 = common::arg(1, "T_END", 7.0)?;
    let alpha: f64 = common::arg(2, "AV_ALPHA", 0.0)?;
    let out = common::out_dir(3, "out/dam_break_pressure")?;
    let mut params = buchner_params();
    let blend: f64 = common::arg(4, "DENSITY_BLEND", params.source.density_weight())?;
    let height = 0.6;
    // 0 is the divergence-free source; anything else is checked by `FluidParams::validate`.
    params.source = PpeSource::with_density_weight(blend);
    if alpha > 0.0 {
        let mut av = ArtificialViscosity::for_depth(9.81, height);
        av.alpha = alpha;
        params.artificial_viscosity = Some(av);
    }
    let r = buchner(height, n, &HEIGHTS, t_end, params)?;
    let header: Vec<String> = HEIGHTS.iter().map(|y| format!("p_star_y{y:.3}")).collect();
    common::write_csv(
        &out.join("pressure_wall.csv"),
        &format!("t_star,{}", header.join(",")),
        r.history.iter().map(|(t, p)| {
            let values: Vec<String> = p.iter().map(|v| format!("{v:.5}")).collect();
            format!("{t:.5},{}", values.join(","))
        }),
    )?;
    let reference = |name: &str| {
        let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference"))
            .join(name);
        std::fs::read_to_string(&path)
            .map(|text| reference_points(&text))
            .map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let experiment = mean_over(&reference("damBreak_Buchner2002_exp_P1.csv")?, 3.2..=4.5);
    let simulation = reference("damBreak_DeCourcy2024_sim_plateau.csv")?;
    println!("mean p* over t* in [3.2, 4.5]:");
    for (k, y) in HEIGHTS.iter().enumerate() {
        let ours = mean_over(&r.series(k), 3.2..=4.5);
        let other = simulation.iter().find(|(h, _)| (h - y).abs() < 1e-9);
        let beside = if k == 0 {
            format!(", Buchner (2002) experiment {experiment:.3}")
        } else {
            String::new()
        };
        match other {
            Some(&(_, p)) => println!(
                "  y = {y:.3} m: {ours:.3} (De Courcy et al. 2024, H/400: {p:.2}, {:+.0}%{beside})",
                100.0 * (ours - p) / p
            ),
            None => println!("  y = {y:.3} m: {ours:.3}{beside}"),
        }
    }
    dam_break_output::write(
        &out,
        ("pressure_p1.csv", "t_star,p_star"),
        &r.series(0),
        ("n_over_h", n),
        ("t_star", t_end),
        r.stopped.as_deref(),
        &r.cost,
    )?;
    Ok(())
}
