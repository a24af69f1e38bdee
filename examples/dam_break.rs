//! Dam break of a square water column (n² = 1) against Martin & Moyce (1952): surge front
//! `Z = x/a` over `T = t √(g/a)`.
//!
//! ```text
//! cargo run --release --example dam_break -- [N_ACROSS=20] [T_END=3.35] [OUT_DIR]
//! ```
//! Writes `front.csv` (T, Z after every step) and `summary.csv` (resolution, how far the run
//! got, the error that stopped it if any, wall time). At 20, 40 and 80 across the run
//! reaches T = 3.3 (RMS error in Z 3.2%, 3.2%, 5.1% with the best release shift).

mod common;
#[path = "common/dam_break_output.rs"]
mod dam_break_output;

use floe::isph::FluidParams;
use floe::isph::cases::martin_moyce;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = common::arg(0, "N_ACROSS", 20)?;
    let t_end: f64 = common::arg(1, "T_END", 3.35)?;
    let out = common::out_dir(2, "out/dam_break")?;
    let r = martin_moyce(0.2, n, t_end, FluidParams::water(), |_, _| {})?;
    dam_break_output::write(
        &out,
        ("front.csv", "T,Z"),
        &r.history,
        ("n_across", n),
        ("T", t_end),
        r.stopped.as_deref(),
        &r.cost,
    )?;
    Ok(())
}
