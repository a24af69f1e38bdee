//! Strong coupling ([`CouplingIterations`]) against the added-mass instability: a light box
//! (density 0.2 of the water's) floating in a tank at rest. An incompressible fluid loads it
//! with an added mass several times its own, which the explicit coupling amplifies step by
//! step (Causin, Gerbeau & Nobile 2005); iterating each step to the interface fixed point
//! removes the instability.

use floe_coupling::CouplingIterations;
use floe_coupling::cases::{
    FloatingBox, FloatingBoxRun, floating_box, heave_period, heave_period_estimate, tank_heave,
};
use floe_isph::PpeSource;

/// The floating box of `tests/it/floating_box.rs` (0.2 m × 0.1 m in a 0.6 m wide tank of
/// 0.2 m of water, 20 particles over the depth, free) at density ratio 0.2, released at its
/// draft rounded to the lattice, for 1.5 s, with at most `iterations` coupling iterations.
fn light_box(iterations: usize) -> (FloatingBox, floe_coupling::Result<FloatingBoxRun>) {
    let case = FloatingBox {
        tank_width: 0.6,
        depth: 0.2,
        size: (0.2, 0.1),
        density_ratio: 0.2,
        initial_draft: 0.02,
        n_depth: 20,
        t_end: 1.5,
        free: true,
        relaxation: 1.0,
        coupling_iterations: iterations,
        sway: None,
        lid: None,
        source: PpeSource::DivergenceFree,
        max_dt: f64::INFINITY,
    };
    let run = floating_box(&case);
    (case, run)
}

/// The negative control: the explicit coupling (one iteration) of the same box fails.
#[test]
fn explicit_coupling_of_a_light_box_blows_up() {
    let (_, run) = light_box(1);
    assert!(
        run.is_err(),
        "the explicit coupling was expected to blow up"
    );
}

/// With up to 30 iterations every step converges (relative velocity residual at most the
/// default 1e-3, in fewer than 30 iterations), the box floats at Archimedes' draft within
/// 2% (issue 6's tolerance) after 1 s, and heaves with the added-mass period within 10%.
/// Newton's third law holds for the pair sums at every step.
#[test]
fn iterated_coupling_floats_a_light_box() {
    let (case, run) = light_box(30);
    let run = run.expect("the iterated coupling runs");
    let tol = CouplingIterations::default().tolerance;
    for s in &run.samples {
        assert!(
            s.coupling.0 < 30 && s.coupling.1 <= tol,
            "t = {}: {} iterations, residual {:e}",
            s.t,
            s.coupling.0,
            s.coupling.1
        );
        assert!(
            s.newton_residual < 1e-12,
            "t = {}: {:e}",
            s.t,
            s.newton_residual
        );
    }
    let late: Vec<_> = run.samples.iter().filter(|s| s.t >= 1.0).collect();
    let draft = late.iter().map(|s| s.draft).sum::<f64>() / late.len() as f64;
    let centre = late.iter().map(|s| s.centre).sum::<f64>() / late.len() as f64;
    let iterations =
        run.samples.iter().map(|s| s.coupling.0).sum::<usize>() as f64 / run.samples.len() as f64;
    let period = heave_period(&run.samples, centre).expect("the box oscillates");
    let estimate = heave_period_estimate(&case);
    let tank = tank_heave(&case).expect("a heave mode").period;
    println!(
        "draft {draft:.5} m vs {:.5} m; period {period:.4} s vs {estimate:.4} s (potential flow \
         in the tank {tank:.4} s); {iterations:.1} iterations per step",
        run.archimedes
    );
    assert!((draft / run.archimedes - 1.0).abs() < 0.02);
    assert!((period / estimate - 1.0).abs() < 0.10);
}
