//! Dam breaks: a square column (n² = 1) against Martin & Moyce (1952), and the standard
//! column's wall pressure (Buchner 2002) against a converged simulation.

use approx::assert_relative_eq;
use floe_isph::FluidParams;
use floe_isph::cases::{
    buchner, buchner_params, front_error, martin_moyce, mean_over, reference_points,
};

/// The points of `tests/reference/<name>` (see `reference_points`).
fn reference(name: &str) -> Vec<(f64, f64)> {
    let path = format!(
        "{}/../../tests/reference/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    reference_points(&std::fs::read_to_string(path).unwrap())
}

/// Surge front for T ≤ 3.3 at 20 particles across (the CI resolution): the run completes,
/// the RMS error in Z is ≤ 10% with a release shift of at most 0.3 in T (reported; the
/// column is released at once here, the experiment's gate took a finite time to open), and
/// the mechanical energy `Σ m (|u|²/2 + g y)` never rises more than 1% above its initial
/// value (a viscous flow between walls at rest can only lose it; the allowance covers the
/// first-order time-integration error of the gravity work; measured: at most +0.02%).
/// Before the stable divergence (`floe_isph::Divergence`) this case
/// blew up at T ≈ 2 with its energy multiplied.
#[test]
fn martin_moyce_surge_front() {
    let reference = reference("damBreak_MartinMoyce1952_n2eq1_front.csv");
    let (mut e0, mut e_max) = (None, f64::MIN);
    let r = martin_moyce(0.2, 20, 3.35, FluidParams::water(), |_, f| {
        let p = &f.particles;
        let e: f64 = (0..p.len())
            .map(|i| p.mass[i] * (0.5 * p.velocity[i].norm_squared() + 9.81 * p.position[i][1]))
            .sum();
        e0.get_or_insert(e);
        e_max = e_max.max(e);
    })
    .unwrap();
    assert!(r.stopped.is_none(), "stopped: {:?}", r.stopped);
    let (shift, best) = front_error(&r.history, &reference, 0.3);
    let e0 = e0.unwrap();
    println!(
        "Martin & Moyce, 20 across: RMS {:.3e} unshifted, {best:.3e} with shift {shift:+.2}; \
         energy max/initial {:.5}; {:?}",
        front_error(&r.history, &reference, 0.0).1,
        e_max / e0,
        r.cost
    );
    assert!(best <= 0.10, "surge front RMS error {best}");
    assert!(e_max <= 1.01 * e0, "energy grew from {e0} to {e_max} J");
}

/// The standard dam break (Buchner 2002) at 20 particles over H (the CI resolution) with
/// [`buchner_params`]: right-wall pressure near the floor, mean p* over t* ∈ [3.2, 4.5] at
/// 0.006, 0.03 and 0.06 m, against De Courcy et al. (2024)'s converged simulation (H/400; its
/// digitisation is good to about ±0.03).
///
/// One run is one sample of a flow that round-off steers: twelve runs whose column height
/// differs by a factor `1 + k·1e-12` (k = 0..11) spread from 0.93 to 1.14 at 0.006 m and from
/// 0.71 to 0.87 at 0.06 m, and two of them stop at t* = 5.2 (a particle of the run-up jet
/// thrown out of the top of the domain). So the test runs six members (k = 0..5) and checks
/// that each gets past the averaging window (t* ≥ 4.5) and that their mean at each height is
/// within 15% (the plateau tolerance) of the converged simulation. Measured: 1.039,
/// 0.974, 0.791 against 1.05, 0.98, 0.85 (−1.0%, −0.7%, −7.0%); 12 s on 2 threads. With the
/// divergence-free source alone the first member stops at t* = 4.52 (a particle through the
/// floor) and reads 22–33% low. Buchner's P1 (0.16 m) is not asserted: there every resolution is far below the
/// experiment (issue 3; `docs/validation/README.md`).
#[test]
fn buchner_wall_pressure_near_the_floor() {
    // (y, mean p*) of De Courcy et al.'s converged simulation.
    let reference = reference("damBreak_DeCourcy2024_sim_plateau.csv");
    let heights = [0.006, 0.03, 0.06];
    let members: Vec<Vec<f64>> = std::thread::scope(|s| {
        let runs: Vec<_> = (0..6)
            .map(|k| {
                s.spawn(move || {
                    let column = 0.6 * (1.0 + k as f64 * 1e-12);
                    let r = buchner(column, 20, &heights, 7.0, buchner_params()).unwrap();
                    let reached = r.history.last().map_or(0.0, |h| h.0);
                    assert!(
                        reached >= 4.5,
                        "member {k} stopped at t* = {reached}: {:?}",
                        r.stopped
                    );
                    (0..heights.len())
                        .map(|j| mean_over(&r.series(j), 3.2..=4.5))
                        .collect()
                })
            })
            .collect();
        runs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (j, y) in heights.iter().enumerate() {
        let values: Vec<f64> = members.iter().map(|m| m[j]).collect();
        let ours = values.iter().sum::<f64>() / values.len() as f64;
        let (_, theirs) = *reference
            .iter()
            .find(|(h, _)| (h - y).abs() < 1e-9)
            .expect("reference height");
        println!(
            "Buchner 20 over H, y = {y} m: members {values:.3?}, mean p* {ours:.3} against \
             {theirs:.3} ({:+.1}%)",
            100.0 * (ours / theirs - 1.0)
        );
        assert_relative_eq!(ours, theirs, max_relative = 0.15);
    }
}
