//! The standard 2-D dam break (Buchner 2002): column `H = 0.6 m` high and `2H` wide, tank
//! `5.366 H`; right-wall pressure at the probe P1 (`y = 0.16 m`) over `ρ g H` against
//! `t* = t √(g/H)`, next to the experiment (`tests/reference/damBreak_Buchner2002_exp_P1.csv`).
//!
//! ```text
//! cargo run --release --example dam_break_pressure -- [N_OVER_H=30] [T_END=7] [AV_ALPHA=0] [OUT_DIR]
//! ```
//! Writes `pressure_p1.csv` (t*, p* after every step) and `summary.csv` (resolution, how far
//! the run got, the error that stopped it if any, wall time). `AV_ALPHA > 0` switches on
//! the artificial viscosity with velocity scale `√(g H)`. At 30 over H the run reaches
//! t* = 7, but the pressure at P1 arrives late (t* = 2.84 against 2.49) and its plateau is
//! far below the experiment's (issue 3).

mod common;
#[path = "common/dam_break_output.rs"]
mod dam_break_output;

use floe::isph::cases::buchner;
use floe::isph::{ArtificialViscosity, FluidParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = common::arg(0, "N_OVER_H", 30)?;
    let t_end: f64 = common::arg(1, "T_END", 7.0)?;
    let alpha: f64 = common::arg(2, "AV_ALPHA", 0.0)?;
    let out = common::out_dir(3, "out/dam_break_pressure")?;
    let height = 0.6;
    let mut params = FluidParams::water();
    if alpha > 0.0 {
        let mut av = ArtificialViscosity::for_depth(9.81, height);
        av.alpha = alpha;
        params.artificial_viscosity = Some(av);
    }
    let r = buchner(height, n, 0.16, t_end, params)?;
    dam_break_output::write(
        &out,
        ("pressure_p1.csv", "t_star,p_star"),
        &r.history,
        ("n_over_h", n),
        ("t_star", t_end),
        r.stopped.as_deref(),
        &r.cost,
    )?;
    Ok(())
}
