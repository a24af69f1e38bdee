//! Water-wave dispersion: standing waves of a closed tank against linear theory, at the
//! paper's depth and wavelength (issue 7's λ question).

use floe_isph::cases::{standing_wave, wave_params};

/// The standing wave of the paper's wavelength (linear theory: λ = 3.428 m for T = 1.5 s at
/// d = 1.2 m) at Δx = 4 cm, the scenes' resolution, with the wave scenes' water, eight
/// periods, in a tank of half a wavelength (mode 1) and of one wavelength (mode 2). Both
/// run to the end and their periods lie above linear theory by `e_m = e_i + e_w / m`: an
/// interior part `e_i` that a progressive wave shares and a part `e_w` from the two walls
/// that halves with twice the tank. The interior part `2 e_2 − e_1` must be within 1.66%:
/// the 3% in λ at fixed period, since `d ln ω / d ln k = ½ (1 + 2kd / sinh 2kd) =
/// 0.554` here. Measured: e_1 = +1.94%, e_2 = +1.03%, interior +0.12% (`cargo run --release
/// --example standing_wave -- 30 0.02 8 M`). Each mode's own period must be finite and
/// within 3%, a bound on the walls' part rather than the tolerance: that part is
/// about 0.7 Δx of extra tank length per wall and falls with Δx (+1.0% at 2 cm for mode 1).
#[test]
fn standing_wave_dispersion_at_the_scenes_resolution() {
    let run = |mode: usize| {
        let r = standing_wave(
            mode as f64 * 3.428 / 2.0,
            1.2,
            0.02,
            mode,
            30,
            8.0,
            wave_params(1.2),
        )
        .unwrap();
        assert!(r.stopped.is_none(), "mode {mode} stopped: {:?}", r.stopped);
        let e = r.period_error();
        println!(
            "standing wave mode {mode}: period {:.4} s against linear {:.4} s ({:+.2}%)",
            r.period,
            r.linear_period,
            100.0 * e
        );
        assert!(e.abs() < 0.03, "mode {mode}: period error {e:.4}");
        e
    };
    let (e1, e2) = std::thread::scope(|s| {
        let one = s.spawn(|| run(1));
        let two = s.spawn(|| run(2));
        (one.join().unwrap(), two.join().unwrap())
    });
    let interior = 2.0 * e2 - e1;
    println!("interior part {:+.2}%", 100.0 * interior);
    assert!(
        interior.abs() < 0.0166,
        "interior period error {interior:.4}"
    );
}
