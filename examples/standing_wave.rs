//! A standing wave of a closed tank at the paper's depth and wavelength (d = 1.2 m,
//! tank half the linear wavelength of T = 1.5 s, 3.428/2 m): its period against linear
//! theory, with the wave scenes' water (`cases::wave_params`). The piston waves of the
//! paper are steep and follow Stokes' dispersion; this small wave isolates the code's own.
//!
//! ```text
//! cargo run --release --example standing_wave -- [N_DEPTH=30] [AMPLITUDE=0.02] [PERIODS=8] [MODE=1] [OUT_DIR]
//! ```
//! `MODE = m` puts `m` half wavelengths of the same length in a tank `m` times as long (the
//! walls' share of the error falls as `1/m`, the interior's stays). Writes `history.csv`
//! (t, the observable of `cases::StandingWave::history`) and prints the measured period
//! beside linear theory.

mod common;

use floe::isph::cases::{standing_wave, wave_params};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = common::arg(0, "N_DEPTH", 30)?;
    let amplitude: f64 = common::arg(1, "AMPLITUDE", 0.02)?;
    let periods: f64 = common::arg(2, "PERIODS", 8.0)?;
    let mode: usize = common::arg(3, "MODE", 1)?;
    let out = common::out_dir(4, "out/standing_wave")?;
    let depth = 1.2;
    let r = standing_wave(
        mode as f64 * 3.428 / 2.0,
        depth,
        amplitude,
        mode,
        n,
        periods,
        wave_params(depth),
    )?;
    println!(
        "period {:.4} s against linear theory {:.4} s ({:+.2}%); {:?}",
        r.period,
        r.linear_period,
        100.0 * r.period_error(),
        r.cost
    );
    if let Some(e) = &r.stopped {
        println!("stopped: {e}");
    }
    common::write_csv(
        &out.join("history.csv"),
        "t,observable",
        r.history.iter().map(|(t, x)| format!("{t:.6},{x:.8e}")),
    )?;
    println!("wrote {}", out.display());
    Ok(())
}
