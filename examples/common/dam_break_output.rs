//! The output of a dam-break example: its time series and a one-line summary (resolution,
//! how far the run got, the error that stopped it if any, size and wall time).

use floe::isph::cases::Cost;
use std::path::Path;

/// Prints how far the run got and writes `series` (`(time, value)` after every step, with
/// `header`) and `summary.csv` into `out`; `resolution` names and gives the particle count
/// along the case's length scale, `time` names its dimensionless time.
pub fn write(
    out: &Path,
    (series, header): (&str, &str),
    history: &[(f64, f64)],
    (resolution, n): (&str, usize),
    (time, t_end): (&str, f64),
    stopped: Option<&str>,
    cost: &Cost,
) -> Result<(), String> {
    let reached = history.last().map_or(0.0, |h| h.0);
    println!("{cost:?}; reached {time} = {reached:.3}");
    if let Some(e) = stopped {
        println!("stopped: {e}");
    }
    crate::common::write_csv(
        &out.join(series),
        header,
        history.iter().map(|(t, v)| format!("{t:.5},{v:.5}")),
    )?;
    crate::common::write_csv(
        &out.join("summary.csv"),
        &format!("{resolution},t_end,reached_{time},stopped,fluid_particles,steps,wall_s"),
        [format!(
            "{n},{t_end},{reached:.4},\"{}\",{},{},{:.3}",
            stopped.unwrap_or("").replace('"', "'"),
            cost.fluid_particles,
            cost.steps,
            cost.wall_seconds
        )],
    )?;
    println!("wrote {}", out.display());
    Ok(())
}
