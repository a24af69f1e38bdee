//! Strong coupling ([`CouplingIterations`]) against the added-mass instability: a light box
//! (density 0.2 of the water's) floating in a tank at rest. An incompressible fluid loads it
//! with an added mass several times its own, which the explicit coupling amplifies step by
//! step (Causin, Gerbeau & Nobile 2005); iterating each step to the interface fixed point
//! removes the instability. The elastic gate compares the two interface updates.

use floe_coupling::cases::{
    ElasticGate, ElasticGateRun, FloatingBox, FloatingBoxRun, elastic_gate, floating_box,
    heave_period, heave_period_estimate, tank_heave,
};
use floe_coupling::{CouplingIterations, Error, InterfaceUpdate, Unconverged};
use floe_elastic::{ClampModel, ElasticParams, GradientOrder};
use floe_isph::PpeSource;

/// The floating box of `tests/it/floating_box.rs` (0.2 m × 0.1 m in a 0.6 m wide tank of
/// 0.2 m of water, 20 particles over the depth, free) at density ratio 0.2, released at its
/// draft rounded to the lattice, for 1.5 s, with at most `iterations` coupling iterations.
fn light_box(iterations: usize) -> (FloatingBox, floe_coupling::Result<FloatingBoxRun>) {
    light_box_with(CouplingIterations::up_to(iterations), 1.5)
}

/// [`light_box`] with the given coupling iterations, for `t_end` seconds.
fn light_box_with(
    coupling: CouplingIterations,
    t_end: f64,
) -> (FloatingBox, floe_coupling::Result<FloatingBoxRun>) {
    let case = FloatingBox {
        tank_width: 0.6,
        depth: 0.2,
        size: (0.2, 0.1),
        density_ratio: 0.2,
        initial_draft: 0.02,
        n_depth: 20,
        t_end,
        free: true,
        relaxation: 1.0,
        coupling,
        sway: None,
        lid: None,
        cavitation_pressure: f64::NEG_INFINITY,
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

/// Two iterations cannot meet a tolerance of 1e-12 on the light box: by default each step is
/// taken with its residual above the tolerance in the report; with [`Unconverged::Fail`] the
/// first step fails with a typed error naming the step, the iterations and the residual.
#[test]
fn a_coupling_that_ends_at_its_cap_is_reported_or_fails() {
    let capped = CouplingIterations {
        max_iterations: 2,
        tolerance: 1e-12,
        ..CouplingIterations::default()
    };
    let (_, run) = light_box_with(capped, 0.05);
    let run = run.expect("the capped steps are taken");
    assert!(!run.samples.is_empty());
    for s in &run.samples {
        assert!(
            s.coupling.0 == 2 && s.coupling.1 > capped.tolerance,
            "t = {}: {} iterations, residual {:e}",
            s.t,
            s.coupling.0,
            s.coupling.1
        );
    }
    let failing = CouplingIterations {
        on_unconverged: Unconverged::Fail,
        ..capped
    };
    match light_box_with(failing, 0.05).1 {
        Err(Error::CouplingNotConverged {
            step: 0,
            time,
            iterations: 2,
            residual,
            tolerance,
        }) => {
            assert_eq!(time, 0.0);
            assert!(residual > tolerance && tolerance == capped.tolerance);
        }
        other => panic!("expected the first step to fail unconverged, got {other:?}"),
    }
}

/// The elastic gate (Antoci et al. 2007; 3 particles across, `E = 7.8 MPa`, `ν = 0.47`, the
/// quadratic gradient with the face clamp, no force relaxation) for its first 0.02 s with
/// up to 40 coupling iterations a step of the given update and tolerance.
fn gate_opening(update: InterfaceUpdate, tolerance: f64) -> ElasticGateRun {
    let case = ElasticGate {
        n_thick: 3,
        youngs_modulus: 7.8e6,
        poisson_ratio: 0.47,
        t_end: 0.02,
        relaxation: 1.0,
        coupling: CouplingIterations {
            tolerance,
            update,
            ..CouplingIterations::up_to(40)
        },
        solid: ElasticParams {
            gradient: GradientOrder::Quadratic,
            hourglass: 5.0,
            clamp: ClampModel::Face,
            ..ElasticParams::default()
        },
        basin: None,
    };
    let run = elastic_gate(&case).expect("the gate case builds");
    assert_eq!(run.stopped, None);
    run
}

/// Mean coupling iterations per step.
fn mean_iterations(run: &ElasticGateRun) -> f64 {
    run.samples.iter().map(|s| s.iterations).sum::<usize>() as f64 / run.samples.len() as f64
}

/// The quasi-Newton interface update (IQN-ILS) on the elastic gate, a light structure under
/// a heavy load of water, against Aitken's relaxation converged to a relative velocity
/// tolerance of 1e-6 (the reference): at the same tolerance it finds the same fixed point
/// (tip displacement within 1e-5 of the reference's largest, ten times the 1e-6 measured)
/// in at most three quarters of the iterations (measured: 7.8 against 14.1 a step to
/// 0.03 s); at a tolerance of 1e-4 its tip stays within 1e-4 of the reference (the
/// tolerance; measured ≤ 2e-5 to 0.02 s, where Aitken at the default 1e-3 is 1.9e-4 off,
/// and 1.5e-2 off from 0.028 s on).
#[test]
fn quasi_newton_update_converges_the_gate_in_fewer_iterations() {
    let reference = gate_opening(InterfaceUpdate::Aitken, 1e-6);
    let tight = gate_opening(InterfaceUpdate::QuasiNewton, 1e-6);
    let loose = gate_opening(InterfaceUpdate::QuasiNewton, 1e-4);
    let scale = reference
        .samples
        .iter()
        .map(|s| s.dx.abs())
        .fold(0.0, f64::max);
    // The reference's tip displacement at time t, linearly interpolated between its steps.
    let at = |t: f64| {
        let s = &reference.samples;
        let k = s.partition_point(|p| p.t < t).clamp(1, s.len() - 1);
        let (a, b) = (s[k - 1], s[k]);
        let w = ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
        (a.dx + w * (b.dx - a.dx), a.dy + w * (b.dy - a.dy))
    };
    for (run, bound) in [(&tight, 1e-5), (&loose, 1e-4)] {
        for s in &run.samples {
            let (dx, dy) = at(s.t);
            assert!(
                (s.dx - dx).abs().max((s.dy - dy).abs()) <= bound * scale,
                "t = {}: tip ({:e}, {:e}) against the reference's ({dx:e}, {dy:e})",
                s.t,
                s.dx,
                s.dy
            );
        }
    }
    let (aitken, quasi_newton) = (mean_iterations(&reference), mean_iterations(&tight));
    println!(
        "iterations a step at 1e-6: Aitken {aitken:.2}, quasi-Newton {quasi_newton:.2}; \
         quasi-Newton at 1e-4: {:.2}",
        mean_iterations(&loose)
    );
    assert!(
        quasi_newton <= 0.75 * aitken,
        "quasi-Newton {quasi_newton:.2} against Aitken {aitken:.2} iterations a step"
    );
}
